//! polyroll-optimize: objectives over a genome in [0, 1]^d, the report's genetic algorithms,
//! CMA-ES and Nelder-Mead. The methods land with the optimize issue.

pub use polyroll_model as model;

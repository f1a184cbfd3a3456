//! SVG plots (plotters): one function per figure, each returning the SVG text.

mod figure4;

pub use figure4::{Figure4, figure4_svg};

//! One file per subcommand: its arguments (clap) and a `run` that calls the libraries and
//! prints or writes the results. Errors bubble up as `anyhow::Error`; `main` prints them as one
//! line and exits with status 2.

pub mod analyze;
pub mod demo;
mod demo_parts;
pub mod geometry;
pub mod optimize;
pub mod output;
pub mod play;
pub mod presets;
pub mod schedule;
pub mod servos;
pub mod simulate;
pub mod source;
pub mod sweep;
pub mod validate;
pub mod workers;

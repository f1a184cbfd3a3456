//! SVG plots (plotters): one function per figure, each returning the SVG text.

mod figure4;
mod hardware_sweep;
mod heatmap;
mod play;
mod servos;
mod trajectory;

pub use figure4::{Figure4, figure4_svg};
pub use hardware_sweep::hardware_sweep_svg;
pub use heatmap::{MapData, map_svg};
pub use play::play_svg;
pub use servos::servos_svg;
pub use trajectory::trajectory_svg;
pub mod validation;

//! SVG plots (plotters): one function per figure, each returning the SVG text.

//! Frames: geometry from exact vertex sets and mass models. (Being written.)

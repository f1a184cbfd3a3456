//! The report's analytical model. (Being written.)

//! Comparisons shared by the unit tests: values that algebra alone separates from the expected
//! one are compared to 1e-12 relative (round-off of a few dozen operations).

#![allow(dead_code)]

use glam::{DMat3, DVec3};

/// Relative tolerance of an algebraic comparison.
pub const TOL: f64 = 1e-12;

/// `got` equals `want` to TOL relative (absolute below 1).
pub fn close(what: &str, got: f64, want: f64) {
    assert!(
        (got - want).abs() <= TOL * want.abs().max(1.0),
        "{what}: got {got:.16}, expected {want:.16}"
    );
}

/// The same for vectors, in length.
pub fn close_v(what: &str, got: DVec3, want: DVec3) {
    assert!(
        (got - want).length() <= TOL * want.length().max(1.0),
        "{what}: got {got:?}, expected {want:?}"
    );
}

/// The same for matrices, entrywise against the largest entry.
pub fn close_m(what: &str, got: DMat3, want: DMat3) {
    let scale = want
        .to_cols_array()
        .iter()
        .fold(0.0f64, |a, x| a.max(x.abs()));
    let err = (got - want)
        .to_cols_array()
        .iter()
        .fold(0.0f64, |a, x| a.max(x.abs()));
    assert!(err <= TOL * scale, "{what}: got {got:?}, expected {want:?}");
}

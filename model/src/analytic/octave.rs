//! The few MATLAB/Octave language rules the faithful port depends on, each written once.
//!
//! The listings were run in GNU Octave 7.3.0 to make the fixtures (`tests/fixtures/octave/`);
//! every rule below was checked there (the tags `Q1`..`Q14` refer to `quirk_checks.m`):
//!
//! | rule | here |
//! |---|---|
//! | `x^2`, `x.^p` on a *scalar* call the C library `pow` (not `x*x`) | [`pow`] |
//! | `v.^2` on a *matrix* is `v.*v` | written as `v * v` at the call site |
//! | `0:h:T` has Octave's tolerant element count; `t(i) == (i-1)*h` [Q10] | [`colon_elements`] |
//! | `max`/`min` skip NaN, return NaN only if all are NaN; ties keep the first [Q7] | [`SkipNan`], [`min_skip_nan`] |
//! | `cross(A, B)` works along the first dimension of length 3 (rows when N = 3) [Q9] | [`cross_listing`] |
//! | `if v` is true iff `v` is non-empty and every element is non-zero [Q1, Q6] | [`if_all`] |
//! | `find(x == min(x))` returns every tie; `-0 == 0` [Q4] | [`find_min_ties`] |
//!
//! These helpers are crate-private: they exist only so that the port can follow the listing
//! operation by operation and reproduce Octave to the last bit.

use std::hint::black_box;

/// Octave's scalar power `x^y` / `x.^y`: the C library's `pow`.
///
/// Octave evaluates a scalar power with `std::pow`, which glibc does not round like `x*x`
/// (16 of 20000 random squares differ in the last bit, 5045 of 20000 cubes differ from
/// `x*x*x`). LLVM would fold `powf(x, 2.0)` into `x*x`, so the exponent goes through
/// [`black_box`] to force the library call.
pub(crate) fn pow(x: f64, y: f64) -> f64 {
    x.powf(black_box(y))
}

/// The elements of Octave's range `0:inc:limit` (as a column), for `inc > 0`, `limit >= 0`.
///
/// Element count: Octave 7's `xnumel_internal` (Hagerty's FL5 tolerant floor of
/// `(limit - base + inc) / inc` with tolerance `3 eps`, then a one-step correction if the last
/// element is within `3 eps` of the limit). For the listings' grids this is
/// `floor(2 pi tsnum) + 1` (checked in Octave for 1501 omegas, [Q10]). Elements: `i * inc`,
/// the final one clipped to `limit` (Octave's `final_value`).
pub(crate) fn colon_elements(inc: f64, limit: f64) -> impl ExactSizeIterator<Item = f64> {
    debug_assert!(inc > 0.0 && inc.is_finite() && limit >= 0.0 && limit.is_finite());
    let n = colon_len(0.0, inc, limit);
    (0..n).map(move |i| {
        let t = i as f64 * inc;
        if i + 1 == n && t > limit { limit } else { t }
    })
}

/// Octave 7 `range<double>` element count for `base:inc:limit` with `inc > 0`, `limit >= base`.
fn colon_len(base: f64, inc: f64, limit: f64) -> usize {
    let ct = 3.0 * f64::EPSILON;
    let tmp = tolerant_floor((limit - base + inc) / inc, ct);
    let mut n = if tmp > 0.0 { tmp as i64 } else { 0 };
    if !tolerant_eq(base + (n - 1) as f64 * inc, limit, ct) {
        if tolerant_eq(base + (n - 2) as f64 * inc, limit, ct) {
            n -= 1;
        } else if tolerant_eq(base + n as f64 * inc, limit, ct) {
            n += 1;
        }
    }
    n.max(0) as usize
}

/// Hagerty's FL5 tolerant floor, as in Octave's `xtfloor`.
fn tolerant_floor(x: f64, ct: f64) -> f64 {
    let q = if x < 0.0 { 1.0 - ct } else { 1.0 };
    let rmax = q / (2.0 - ct);
    let mut t1 = 1.0 + x.floor();
    t1 = (ct / q) * t1.abs();
    t1 = t1.min(rmax);
    t1 = t1.max(ct);
    t1 = (x + t1).floor();
    if x <= 0.0 || (t1 - x) < rmax {
        t1
    } else {
        t1 - 1.0
    }
}

/// Octave's `xteq`: `|u - v| < max(|u|, |v|) * ct`.
fn tolerant_eq(u: f64, v: f64, ct: f64) -> bool {
    (u - v).abs() < u.abs().max(v.abs()) * ct
}

/// `max(x)` of a column: NaN entries are skipped, NaN only if every entry is NaN (or the column
/// is empty — MATLAB would return `[]`, the callers treat that as NaN); `+Inf` wins; on ties
/// the first is kept.
/// `min(x)` of a column, with [`SkipNan`]'s rules.
pub(crate) fn min_skip_nan(x: &[f64]) -> f64 {
    let mut m = SkipNan::new();
    x.iter().for_each(|&v| m.push(v));
    m.min
}

/// Running `max(x)` and `min(x)` of a column fed in order, with MATLAB's rules: NaN
/// skipped (NaN only if every entry is NaN, or none was fed), the first of equal values kept (so `[0, -0]` gives `0`, `[-0, 0]` gives `-0`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct SkipNan {
    /// The maximum so far (NaN while every entry was NaN).
    pub(crate) max: f64,
    /// The minimum so far.
    pub(crate) min: f64,
}

impl SkipNan {
    pub(crate) fn new() -> Self {
        Self {
            max: f64::NAN,
            min: f64::NAN,
        }
    }

    /// Feeds `v` to the maximum only (the minimum is then not meaningful).
    #[inline]
    pub(crate) fn push_max(&mut self, v: f64) {
        if !v.is_nan() && (self.max.is_nan() || v > self.max) {
            self.max = v;
        }
    }

    #[inline]
    pub(crate) fn push(&mut self, v: f64) {
        if !v.is_nan() {
            if self.max.is_nan() || v > self.max {
                self.max = v;
            }
            if self.min.is_nan() || v < self.min {
                self.min = v;
            }
        }
    }
}

/// `find(x == min(x))` as 0-based indices: every index equal to the NaN-skipping minimum
/// (`-0 == 0`); empty if every entry is NaN.
pub(crate) fn find_min_ties(x: &[f64]) -> Vec<usize> {
    let m = min_skip_nan(x);
    x.iter()
        .enumerate()
        .filter(|&(_, &v)| v == m)
        .map(|(i, _)| i)
        .collect()
}

/// MATLAB's `if` on an array: true iff it is non-empty and no element is zero (or NaN, which a
/// comparison never yields here).
pub(crate) fn if_all(conditions: impl IntoIterator<Item = bool>) -> bool {
    let mut any = false;
    for c in conditions {
        if !c {
            return false;
        }
        any = true;
    }
    any
}

/// `cross(A, B)` for two N x 3 arrays stored as rows, following `cross.m`: the product is taken
/// along the *first* dimension of length 3. For N != 3 that is row-wise; for exactly N = 3 rows
/// it runs down the columns, so row `i` of the result holds component `i` of the column-wise
/// products [Q9]. Component formula as in `cross.m`: `(x2 y3 - x3 y2, x3 y1 - x1 y3, x1 y2 - x2 y1)`.
pub(crate) fn cross_listing(a: &[[f64; 3]], b: &[[f64; 3]]) -> Vec<[f64; 3]> {
    debug_assert_eq!(a.len(), b.len());
    let n = a.len();
    if n == 3 {
        // Along dimension 1: column j of the result is cross(A(:, j), B(:, j)).
        let mut out = [[0.0; 3]; 3];
        for j in 0..3 {
            let x = [a[0][j], a[1][j], a[2][j]];
            let y = [b[0][j], b[1][j], b[2][j]];
            let z = cross3(x, y);
            for (i, zi) in z.iter().enumerate() {
                out[i][j] = *zi;
            }
        }
        out.to_vec()
    } else {
        a.iter().zip(b).map(|(x, y)| cross3(*x, *y)).collect()
    }
}

pub(crate) fn cross3(x: [f64; 3], y: [f64; 3]) -> [f64; 3] {
    [
        x[1] * y[2] - x[2] * y[1],
        x[2] * y[0] - x[0] * y[2],
        x[0] * y[1] - x[1] * y[0],
    ]
}

#[cfg(test)]
mod tests {
    fn colon_elements_vec(inc: f64, limit: f64) -> Vec<f64> {
        colon_elements(inc, limit).collect()
    }

    fn max_of(x: &[f64]) -> f64 {
        let mut m = SkipNan::new();
        x.iter().for_each(|&v| m.push(v));
        m.max
    }

    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn range_count_matches_floor_2_pi_tsnum_plus_one() {
        for tsnum in [10.0_f64, 100.0] {
            for k in 0..=1500 {
                let omega = 11.5 + 1.5 * k as f64 / 1500.0;
                let t = colon_elements_vec(1.0 / (tsnum * omega), 2.0 * PI / omega);
                assert_eq!(t.len(), (2.0 * PI * tsnum).floor() as usize + 1);
            }
        }
    }

    #[test]
    fn range_includes_an_exact_limit() {
        assert_eq!(colon_elements_vec(0.1, 1.0).len(), 11);
        assert_eq!(
            colon_elements_vec(0.25, 1.0),
            vec![0.0, 0.25, 0.5, 0.75, 1.0]
        );
        assert_eq!(colon_elements_vec(2.0, 1.0), vec![0.0]);
    }

    #[test]
    fn max_min_skip_nan_and_keep_inf() {
        assert_eq!(max_of(&[1.0, f64::NAN, 3.0]), 3.0);
        assert_eq!(max_of(&[f64::NAN, 1.0, f64::INFINITY]), f64::INFINITY);
        assert!(max_of(&[f64::NAN, f64::NAN]).is_nan());
        assert_eq!(min_skip_nan(&[f64::NAN, 2.0, -1.0]), -1.0);
    }

    #[test]
    fn ties_and_nan_in_find_min() {
        assert_eq!(find_min_ties(&[0.0, -0.0, 0.0, 0.0]), vec![0, 1, 2, 3]);
        let pt = [0.2, f64::NAN, 0.6, 0.6];
        let ptt: Vec<f64> = pt
            .iter()
            .map(|&x| f64::from(u8::from(x > 0.5)) * (x - 10.0))
            .collect();
        assert_eq!(find_min_ties(&ptt), vec![2, 3]);
        assert!(find_min_ties(&[f64::NAN]).is_empty());
    }

    #[test]
    fn if_on_arrays_means_all_and_nonempty() {
        assert!(if_all([true, true]));
        assert!(!if_all([true, false]));
        assert!(!if_all(std::iter::empty()));
        // [-1, -0] < 0 is [true, false]: the listing's `if r<0` is not taken.
        assert!(!if_all([-1.0_f64, -0.0].map(|r| r < 0.0)));
    }

    #[test]
    fn cross_of_three_rows_runs_down_columns() {
        let a = [[8.0, 1.0, 6.0], [3.0, 5.0, 7.0], [4.0, 9.0, 2.0]];
        let b = [[8.0, 3.0, 4.0], [1.0, 5.0, 9.0], [6.0, 7.0, 2.0]];
        let by_rows: Vec<[f64; 3]> = a.iter().zip(&b).map(|(x, y)| cross3(*x, *y)).collect();
        assert_ne!(cross_listing(&a, &b), by_rows);
        let four = [a[0], a[1], a[2], a[0]];
        let four_b = [b[0], b[1], b[2], b[0]];
        assert_eq!(cross_listing(&four, &four_b)[1], cross3(a[1], b[1]));
    }

    #[test]
    fn scalar_pow_is_the_library_pow() {
        // The value itself is whatever libm gives; what matters is that it is not folded.
        let x = 1.234_567_f64;
        assert_eq!(pow(x, 2.0), x.powf(black_box(2.0)));
        assert!((pow(x, 3.0) - x * x * x).abs() <= 4.0 * f64::EPSILON * x * x * x);
    }
}

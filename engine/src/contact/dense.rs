//! A dense LU solve in place (partial pivoting) with scratch kept between calls: the small
//! systems of the fast path, the semismooth Newton iteration and the primal solver. Systems up
//! to SMALL_DIM unknowns (a face or two of contacts: 3 rows each) are eliminated directly;
//! faer's blocked, recursive LU pays a fixed cost that dominates there (measured 855 ns for
//! d = 9, where elimination takes about a fifth of it), and takes the larger ones.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting as lu;
use faer::{MatMut, Par};

/// Largest system eliminated directly rather than by faer.
const SMALL_DIM: usize = 16;

/// A d x d system A x = b, A column-major in `a`, b in `rhs` (overwritten with x).
#[derive(Default)]
pub(crate) struct DenseLu {
    /// A, column-major, d x d (overwritten by its factors).
    pub a: Vec<f64>,
    /// b, then x.
    pub rhs: Vec<f64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    mem: Option<MemBuffer>,
    mem_dim: usize,
}

impl DenseLu {
    /// Grows every buffer for systems up to d x d (no allocation in later solves).
    pub fn reserve(&mut self, d: usize) {
        self.a.reserve(d * d);
        self.rhs.reserve(d);
        self.perm.reserve(d);
        self.perm_inv.reserve(d);
        self.grow_scratch(d);
    }

    /// faer's LU scratch for systems up to d x d.
    fn grow_scratch(&mut self, d: usize) {
        if self.mem.is_none() || self.mem_dim < d {
            let req =
                lu::factor::lu_in_place_scratch::<usize, f64>(d, d, Par::Seq, Default::default())
                    .or(lu::solve::solve_in_place_scratch::<usize, f64>(
                        d,
                        1,
                        Par::Seq,
                    ));
            self.mem = Some(MemBuffer::new(req));
            self.mem_dim = d;
        }
    }

    /// Sizes `a` (zeroed) and `rhs` (cleared) for a d x d system.
    pub fn reset(&mut self, d: usize) {
        self.a.clear();
        self.a.resize(d * d, 0.0);
        self.rhs.clear();
    }

    /// Factors `a` and solves in place: `rhs` becomes x. False if a pivot is zero or
    /// non-finite (relative to 1e-14), in which case `rhs` holds no answer (the small path has
    /// begun eliminating it).
    pub fn solve(&mut self, d: usize) -> bool {
        if d == 0 {
            return true;
        }
        debug_assert_eq!(self.a.len(), d * d);
        debug_assert_eq!(self.rhs.len(), d);
        if d <= SMALL_DIM {
            return self.solve_small(d);
        }
        self.solve_faer(d)
    }

    /// [`DenseLu::solve`] by faer's LU, for any d.
    fn solve_faer(&mut self, d: usize) -> bool {
        self.grow_scratch(d);
        self.perm.clear();
        self.perm.resize(d, 0);
        self.perm_inv.clear();
        self.perm_inv.resize(d, 0);
        let Some(mem) = self.mem.as_mut() else {
            return false;
        };
        let stack = MemStack::new(mem);
        let mut a = MatMut::from_column_major_slice_mut(&mut self.a[..], d, d);
        let (_, perm) = lu::factor::lu_in_place(
            a.as_mut(),
            &mut self.perm,
            &mut self.perm_inv,
            Par::Seq,
            stack,
            Default::default(),
        );
        let diag_ok = (0..d)
            .all(|k| a[(k, k)].abs() > 1e-14 * (1.0 + a[(k, k)].abs()) && a[(k, k)].is_finite());
        if !diag_ok {
            return false;
        }
        let rhs = MatMut::from_column_major_slice_mut(&mut self.rhs[..], d, 1);
        lu::solve::solve_in_place(a.as_ref(), a.as_ref(), perm, rhs, Par::Seq, stack);
        self.rhs.iter().all(|x| x.is_finite())
    }

    /// Gaussian elimination with partial pivoting on `a` (column-major), forward
    /// substitution on `rhs` as it goes, then back substitution: the same pivoting and the
    /// same zero-pivot test as the faer path. Each size has its own copy with the dimension
    /// and each step's column constants, so that the compiler drops the bounds checks and
    /// unrolls every loop: the icosahedron gait's systems (mostly 6 x 6 and 9 x 9, the
    /// contacts of an edge or a face) take a third fewer instructions with the dimension a
    /// constant than a variable, and the gait's solves at 1/60 s another 14 % fewer with the
    /// columns constant too. The arithmetic, and so every result, is the same for all sizes.
    fn solve_small(&mut self, d: usize) -> bool {
        let (a, b) = (&mut self.a[..d * d], &mut self.rhs[..d]);
        // One arm per size, with the columns listed so that each elimination step is inlined
        // with its column index a constant too: every loop then has a constant trip count and
        // is unrolled (the loop counters cost as many instructions as the arithmetic).
        macro_rules! sized {
            ($($n:literal: [$($c:literal)*])*) => {
                match d {
                    $($n => {
                        let (a, b) = (&mut a[..$n * $n], &mut b[..$n]);
                        $(if !eliminate_column::<$n>(a, b, $c) {
                            return false;
                        })*
                        back_substitute::<$n>(a, b)
                    })*
                    _ => false,
                }
            };
        }
        sized!(
            1: [0]
            2: [0 1]
            3: [0 1 2]
            4: [0 1 2 3]
            5: [0 1 2 3 4]
            6: [0 1 2 3 4 5]
            7: [0 1 2 3 4 5 6]
            8: [0 1 2 3 4 5 6 7]
            9: [0 1 2 3 4 5 6 7 8]
            10: [0 1 2 3 4 5 6 7 8 9]
            11: [0 1 2 3 4 5 6 7 8 9 10]
            12: [0 1 2 3 4 5 6 7 8 9 10 11]
            13: [0 1 2 3 4 5 6 7 8 9 10 11 12]
            14: [0 1 2 3 4 5 6 7 8 9 10 11 12 13]
            15: [0 1 2 3 4 5 6 7 8 9 10 11 12 13 14]
            16: [0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15]
        )
    }
}

/// Elimination step c of a D x D system (`a` column-major, entry (i, j) at j D + i; `b` the
/// right-hand side, eliminated as it goes): the pivot by partial pivoting in column c, rows
/// c and p swapped (columns c.. of `a`, and `b`), the multipliers l_i = a_ic / a_cc stored
/// below the pivot and every later column j less l a_cj. False on a zero or non-finite pivot
/// (relative to 1e-14). Inlined with c a constant.
#[inline(always)]
fn eliminate_column<const D: usize>(a: &mut [f64], b: &mut [f64], c: usize) -> bool {
    let (a, b) = (&mut a[..D * D], &mut b[..D]);
    let mut p = c;
    for i in c + 1..D {
        if a[c * D + i].abs() > a[c * D + p].abs() {
            p = i;
        }
    }
    let pivot = a[c * D + p];
    if !(pivot.abs() > 1e-14 * (1.0 + pivot.abs()) && pivot.is_finite()) {
        return false;
    }
    if p != c {
        for j in c..D {
            a.swap(j * D + c, j * D + p);
        }
        b.swap(c, p);
    }
    let inv = 1.0 / pivot;
    for i in c + 1..D {
        a[c * D + i] *= inv;
    }
    for j in c + 1..D {
        let acj = a[j * D + c];
        if acj != 0.0 {
            for i in c + 1..D {
                a[j * D + i] -= a[c * D + i] * acj;
            }
        }
    }
    let bc = b[c];
    for i in c + 1..D {
        b[i] -= a[c * D + i] * bc;
    }
    true
}

/// Back substitution on the eliminated D x D system: `b` becomes x. False if x is not
/// finite.
#[inline(always)]
fn back_substitute<const D: usize>(a: &[f64], b: &mut [f64]) -> bool {
    let (a, b) = (&a[..D * D], &mut b[..D]);
    for c in (0..D).rev() {
        let mut v = b[c];
        for j in c + 1..D {
            v -= a[j * D + c] * b[j];
        }
        b[c] = v / a[c * D + c];
    }
    b.iter().all(|x| x.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A d x d matrix (column-major) from a fixed generator, its diagonal small so that every
    /// column pivots, and a right-hand side.
    fn system(d: usize, seed: u64) -> (Vec<f64>, Vec<f64>) {
        let mut state = seed;
        let mut next = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut a: Vec<f64> = (0..d * d).map(|_| next()).collect();
        for k in 0..d {
            a[k * d + k] *= 1e-3;
        }
        let b = (0..d).map(|_| next()).collect();
        (a, b)
    }

    /// Every size of the small path solves A x = b to round-off (|A x - b| below 1e-12 of
    /// |A| |x| + |b|) and gives faer's answer to 1e-10 (both pivot partially; the
    /// elimination orders differ), and the sizes beyond it go to faer; a singular system
    /// (two equal columns) is refused on both paths.
    #[test]
    fn the_small_path_solves_every_size_like_faer() {
        for d in 1..=SMALL_DIM + 4 {
            for seed in 0..20u64 {
                let (a, b) = system(d, 1000 * d as u64 + seed);
                let mut lu = DenseLu::default();
                lu.reserve(d);
                lu.reset(d);
                lu.a.copy_from_slice(&a);
                lu.rhs.extend_from_slice(&b);
                assert!(lu.solve(d), "d {d}, seed {seed}");
                let x = lu.rhs.clone();
                for i in 0..d {
                    let ax: f64 = (0..d).map(|j| a[j * d + i] * x[j]).sum();
                    let scale: f64 =
                        (0..d).map(|j| (a[j * d + i] * x[j]).abs()).sum::<f64>() + b[i].abs();
                    assert!((ax - b[i]).abs() <= 1e-12 * scale, "d {d}, row {i}");
                }
                lu.reset(d);
                lu.a.copy_from_slice(&a);
                lu.rhs.extend_from_slice(&b);
                assert!(lu.solve_faer(d));
                for (xs, xf) in x.iter().zip(&lu.rhs) {
                    assert!((xs - xf).abs() <= 1e-10 * (1.0 + xf.abs()), "d {d}");
                }
            }
            if d > 1 {
                let (mut a, b) = system(d, 7);
                let (first, rest) = a.split_at_mut(d);
                rest[..d].copy_from_slice(first);
                for faer in [false, true] {
                    let mut lu = DenseLu::default();
                    lu.reset(d);
                    lu.a.copy_from_slice(&a);
                    lu.rhs.extend_from_slice(&b);
                    let solved = if faer { lu.solve_faer(d) } else { lu.solve(d) };
                    assert!(!solved, "d {d}: a singular system solved (faer {faer})");
                }
            }
        }
    }
}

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
    /// same zero-pivot test as the faer path.
    fn solve_small(&mut self, d: usize) -> bool {
        let (a, b) = (&mut self.a[..d * d], &mut self.rhs[..d]);
        for c in 0..d {
            let mut p = c;
            for i in c + 1..d {
                if a[c * d + i].abs() > a[c * d + p].abs() {
                    p = i;
                }
            }
            let pivot = a[c * d + p];
            if !(pivot.abs() > 1e-14 * (1.0 + pivot.abs()) && pivot.is_finite()) {
                return false;
            }
            if p != c {
                for j in c..d {
                    a.swap(j * d + c, j * d + p);
                }
                b.swap(c, p);
            }
            // Column c below the pivot becomes the multipliers l_i = a_ic / a_cc; every later
            // column j loses l a_cj (contiguous, column-major).
            let (left, right) = a.split_at_mut((c + 1) * d);
            let l = &mut left[c * d + c + 1..(c + 1) * d];
            let inv = 1.0 / pivot;
            l.iter_mut().for_each(|x| *x *= inv);
            for col in right.chunks_exact_mut(d) {
                let acj = col[c];
                if acj != 0.0 {
                    for (x, li) in col[c + 1..].iter_mut().zip(l.iter()) {
                        *x -= li * acj;
                    }
                }
            }
            let bc = b[c];
            for (x, li) in b[c + 1..].iter_mut().zip(l.iter()) {
                *x -= li * bc;
            }
        }
        for c in (0..d).rev() {
            let mut v = b[c];
            for j in c + 1..d {
                v -= a[j * d + c] * b[j];
            }
            b[c] = v / a[c * d + c];
        }
        b.iter().all(|x| x.is_finite())
    }
}

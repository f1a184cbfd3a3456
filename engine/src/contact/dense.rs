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
    /// same zero-pivot test as the faer path. Each size has its own copy with the dimension a
    /// constant, so that the compiler drops the bounds checks and unrolls the short inner
    /// loops: the icosahedron gait's systems (mostly 6 x 6 and 9 x 9, the contacts of an edge
    /// or a face) take a third fewer instructions than with the dimension a variable. The
    /// arithmetic, and so every result, is the same for all sizes.
    fn solve_small(&mut self, d: usize) -> bool {
        let (a, b) = (&mut self.a[..d * d], &mut self.rhs[..d]);
        macro_rules! sized {
            ($($n:literal)*) => {
                match d {
                    $($n => eliminate::<$n>(a, b),)*
                    _ => false,
                }
            };
        }
        sized!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16)
    }
}

/// [`DenseLu::solve_small`] for a D x D system: `a` column-major (entry (i, j) at j D + i),
/// `b` overwritten with x. False on a zero or non-finite pivot.
fn eliminate<const D: usize>(a: &mut [f64], b: &mut [f64]) -> bool {
    let (a, b) = (&mut a[..D * D], &mut b[..D]);
    for c in 0..D {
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
        // Column c below the pivot becomes the multipliers l_i = a_ic / a_cc; every later
        // column j loses l a_cj.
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
    }
    for c in (0..D).rev() {
        let mut v = b[c];
        for j in c + 1..D {
            v -= a[j * D + c] * b[j];
        }
        b[c] = v / a[c * D + c];
    }
    b.iter().all(|x| x.is_finite())
}

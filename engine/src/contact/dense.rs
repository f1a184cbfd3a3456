//! A dense LU solve in place (faer, partial pivoting) with scratch kept between calls: the
//! small systems of the fast path and of the semismooth Newton iteration.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting as lu;
use faer::{MatMut, Par};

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
    /// non-finite (relative to 1e-14), in which case `rhs` is unchanged.
    pub fn solve(&mut self, d: usize) -> bool {
        if d == 0 {
            return true;
        }
        debug_assert_eq!(self.a.len(), d * d);
        debug_assert_eq!(self.rhs.len(), d);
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
}

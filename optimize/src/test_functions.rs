//! Standard test functions as objectives, shared by this crate's tests, the benchmarks and the docs.
//!
//! Each is a minimisation problem f(x) >= 0 with f(x*) = 0, offered for maximisation as -f(x)
//! (see [`crate::Objective`]) over a genome decoded linearly into its usual box. The optimum is
//! x* = (1, ..., 1) for all three, away from the box's centre (gene 0.5), so a method that starts
//! at the centre does not start at the answer:
//!
//! | function | box | f | optimum gene |
//! |---|---|---|---|
//! | [`Sphere`] | [-5.12, 5.12]^d | sum (x_i - 1)^2 | 0.5977 |
//! | [`Rosenbrock`] | [-2.048, 2.048]^d | sum 100 (x_{i+1} - x_i^2)^2 + (1 - x_i)^2 | 0.7441 |
//! | [`Rastrigin`] | [-5.12, 5.12]^d | 10 d + sum (z_i^2 - 10 cos 2 pi z_i), z = x - 1 | 0.5977 |
//!
//! Rastrigin has a local minimum near every integer lattice point of z (about 10^d of them in the
//! box), the nearest ones to the optimum scoring f ~ 1 per displaced coordinate.

use std::f64::consts::TAU;

use crate::bounds::Bounds;
use crate::error::{Result, ensure};
use crate::objective::Objective;

macro_rules! test_function {
    ($name:ident, $doc:literal, $lo:expr, $hi:expr, $min_d:expr) => {
        #[doc = $doc]
        #[derive(Debug, Clone)]
        pub struct $name {
            bounds: Bounds,
        }

        impl $name {
            /// The function in `dimension` variables.
            pub fn new(dimension: usize) -> Result<Self> {
                ensure(
                    dimension >= $min_d,
                    concat!(stringify!($name), " dimension"),
                    dimension,
                    concat!("must be >= ", stringify!($min_d)),
                )?;
                Ok(Self {
                    bounds: Bounds::uniform("x", dimension, $lo, $hi, "")?,
                })
            }

            /// The box the genes decode into.
            pub fn bounds(&self) -> &Bounds {
                &self.bounds
            }

            /// Genes of the optimum x* = (1, ..., 1).
            pub fn optimum_genes(&self) -> Vec<f64> {
                vec![(1.0 - $lo) / ($hi - $lo); self.bounds.dimension()]
            }
        }

        impl Objective for $name {
            fn dimension(&self) -> usize {
                self.bounds.dimension()
            }
            fn evaluate(&self, genes: &[f64], _rng_seed: u64) -> std::result::Result<f64, String> {
                let x = self.bounds.decode(genes).map_err(|e| e.to_string())?;
                Ok(-Self::value(&x))
            }
        }
    };
}

test_function!(
    Sphere,
    "f(x) = sum (x_i - 1)^2 over [-5.12, 5.12]^d.",
    -5.12,
    5.12,
    1
);
test_function!(
    Rosenbrock,
    "f(x) = sum 100 (x_{i+1} - x_i^2)^2 + (1 - x_i)^2 over [-2.048, 2.048]^d (d >= 2).",
    -2.048,
    2.048,
    2
);
test_function!(
    Rastrigin,
    "f(x) = 10 d + sum (z_i^2 - 10 cos(2 pi z_i)), z = x - 1, over [-5.12, 5.12]^d.",
    -5.12,
    5.12,
    1
);

impl Sphere {
    /// f(x), to be minimised.
    pub fn value(x: &[f64]) -> f64 {
        x.iter().map(|v| (v - 1.0) * (v - 1.0)).sum()
    }
}

impl Rosenbrock {
    /// f(x), to be minimised.
    pub fn value(x: &[f64]) -> f64 {
        x.windows(2)
            .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2))
            .sum()
    }
}

impl Rastrigin {
    /// f(x), to be minimised.
    pub fn value(x: &[f64]) -> f64 {
        x.iter()
            .map(|v| {
                let z = v - 1.0;
                z * z - 10.0 * (TAU * z).cos() + 10.0
            })
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn optima_score_zero() {
        let s = Sphere::new(10).unwrap();
        assert!(s.evaluate(&s.optimum_genes(), 0).unwrap().abs() < 1e-24);
        let r = Rosenbrock::new(4).unwrap();
        assert!(r.evaluate(&r.optimum_genes(), 0).unwrap().abs() < 1e-24);
        let q = Rastrigin::new(4).unwrap();
        assert!(q.evaluate(&q.optimum_genes(), 0).unwrap().abs() < 1e-12);
        assert!(Rosenbrock::new(1).is_err());
    }
}

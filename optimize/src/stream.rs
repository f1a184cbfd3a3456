//! Seeded random streams: (run seed, generation, index, purpose) => an independent ChaCha8 stream.
//!
//! Every random draw of every method comes from a stream keyed by *what it is for*, never from a
//! generator shared across individuals or threads. The 256-bit ChaCha key is the four 64-bit words
//! (seed, generation, index, purpose) in little-endian order; ChaCha being a pseudo-random function
//! of its key, distinct keys give independent streams. Consequences:
//! - the result does not depend on the number of threads or the order evaluations finish in;
//! - a checkpoint needs no generator state: the run seed and the generation counter re-create
//!   every stream a resumed run will draw from.

use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// What a stream is used for: the fourth word of its key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u64)]
pub(crate) enum Purpose {
    /// The seed handed to [`crate::Objective::evaluate`] for individual `index`.
    Objective = 1,
    /// Genes of initial individual `index`.
    Init = 2,
    /// Parents, crossover and mutation of child `index`.
    Breed = 3,
    /// The normal vector z_k of CMA-ES sample `index`.
    Sample = 4,
    /// The orientation of a Nelder-Mead restart simplex.
    Restart = 5,
}

/// The stream of `index`'s `purpose` in `generation` of the run seeded `seed`.
pub(crate) fn stream(seed: u64, generation: u64, index: u64, purpose: Purpose) -> ChaCha8Rng {
    let mut key = [0u8; 32];
    for (chunk, word) in key
        .chunks_exact_mut(8)
        .zip([seed, generation, index, purpose as u64])
    {
        chunk.copy_from_slice(&word.to_le_bytes());
    }
    ChaCha8Rng::from_seed(key)
}

/// The `rng_seed` passed to the objective for individual `index` of `generation`.
///
/// Public so that an evaluation can be reproduced outside a run; [`crate::Individual::seed`]
/// already stores it.
pub fn individual_seed(run_seed: u64, generation: u64, index: u64) -> u64 {
    stream(run_seed, generation, index, Purpose::Objective).next_u64()
}

/// Uniform in [0, 1) with 53 random bits.
pub(crate) fn unit(rng: &mut ChaCha8Rng) -> f64 {
    rng.random::<f64>()
}

/// Uniform index in [0, n); n >= 1 (validated by the callers' parameters).
pub(crate) fn index_below(rng: &mut ChaCha8Rng, n: usize) -> usize {
    debug_assert!(n >= 1);
    rng.random_range(0..n)
}

/// A standard normal N(0, 1) deviate by the Marsaglia polar method (its second deviate is
/// discarded, so each call consumes a whole number of draws and streams stay simple to reason about).
pub(crate) fn normal(rng: &mut ChaCha8Rng) -> f64 {
    loop {
        let u = 2.0 * unit(rng) - 1.0;
        let v = 2.0 * unit(rng) - 1.0;
        let s = u * u + v * v;
        if s > 0.0 && s < 1.0 {
            return u * (-2.0 * s.ln() / s).sqrt();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distinct_keys_give_distinct_streams() {
        let a = stream(1, 2, 3, Purpose::Breed).next_u64();
        assert_ne!(a, stream(1, 2, 3, Purpose::Init).next_u64());
        assert_ne!(a, stream(1, 2, 4, Purpose::Breed).next_u64());
        assert_ne!(a, stream(1, 3, 3, Purpose::Breed).next_u64());
        assert_ne!(a, stream(2, 2, 3, Purpose::Breed).next_u64());
        assert_eq!(a, stream(1, 2, 3, Purpose::Breed).next_u64());
    }

    #[test]
    fn normal_has_unit_variance() {
        let mut rng = stream(9, 0, 0, Purpose::Sample);
        let n = 200_000;
        let (mut sum, mut sum2) = (0.0, 0.0);
        for _ in 0..n {
            let z = normal(&mut rng);
            sum += z;
            sum2 += z * z;
        }
        let mean = sum / n as f64;
        let var = sum2 / n as f64 - mean * mean;
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.01, "variance {var}");
    }
}

//! Bisection on a simulated outcome: the threshold value of a parameter (an amplitude, a spin, a
//! slope) at which a rollout's yes/no outcome changes. Every evaluation is a rollout; the closed
//! form only places the initial bracket, whose two ends are checked in the engine first.

use super::Check;
use crate::error::ModelError;

/// The result of [`bisect`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bisection {
    /// The midpoint of the final bracket (the estimate of the threshold), or `None` when the
    /// outcome did not change across the bracket, even widened.
    pub estimate: Option<f64>,
    /// Times the bracket was widened (0 if the outcome changed across the initial one).
    pub widenings: usize,
    /// The final bracket [lo, hi]: the outcome is false at lo and true at hi.
    pub bracket: (f64, f64),
    /// The outcome at the initial lower end.
    pub outcome_at_lo: bool,
    /// The outcome at the initial upper end.
    pub outcome_at_hi: bool,
    /// Rollouts run (2 + the bisection steps).
    pub evaluations: usize,
}

/// Most times [`bisect`] widens a bracket across which the outcome does not change.
pub const MAX_WIDENINGS: usize = 3;

/// Bisects `outcome` (false below the threshold, true above) on [lo, hi] for `steps` halvings:
/// checks both ends first; if the outcome is the same at both, the bracket moves past the end
/// with the wrong outcome, twice its width further each time, up to [`MAX_WIDENINGS`] times
/// (so that a threshold outside the expected range is still measured). The final bracket has
/// width (hi - lo) / 2^steps and its midpoint is the estimate (error at most half that width).
pub fn bisect(
    lo: f64,
    hi: f64,
    steps: usize,
    mut outcome: impl FnMut(f64) -> Result<bool, ModelError>,
) -> Result<Bisection, ModelError> {
    debug_assert!(lo < hi);
    let outcome_at_lo = outcome(lo)?;
    let outcome_at_hi = outcome(hi)?;
    let mut evaluations = 2;
    let (mut a, mut b) = (lo, hi);
    let (mut at_a, mut at_b) = (outcome_at_lo, outcome_at_hi);
    let mut widenings = 0;
    while (at_a || !at_b) && widenings < MAX_WIDENINGS {
        let w = b - a;
        widenings += 1;
        evaluations += 1;
        if at_a {
            // True already at the lower end: the threshold lies below.
            (a, b, at_b) = (a - 2.0 * w, a, at_a);
            at_a = outcome(a)?;
        } else {
            (a, b, at_a) = (b, b + 2.0 * w, at_b);
            at_b = outcome(b)?;
        }
    }
    if at_a || !at_b {
        return Ok(Bisection {
            estimate: None,
            widenings,
            bracket: (a, b),
            outcome_at_lo,
            outcome_at_hi,
            evaluations,
        });
    }
    for _ in 0..steps {
        let mid = 0.5 * (a + b);
        evaluations += 1;
        if outcome(mid)? {
            b = mid;
        } else {
            a = mid;
        }
    }
    Ok(Bisection {
        estimate: Some(0.5 * (a + b)),
        widenings,
        bracket: (a, b),
        outcome_at_lo,
        outcome_at_hi,
        evaluations,
    })
}

/// The checks of a threshold found by bisection: `number` (the estimate against the closed
/// form), noted when the outcome did not change across the bracket, then the outcomes at the
/// bracket's lower and upper ends (`labels`), named `names.0` below the threshold and
/// `names.1` above it.
pub(crate) fn threshold_checks(
    b: &Bisection,
    number: Check,
    names: (&str, &str),
    labels: (String, String),
) -> Vec<Check> {
    let name = |above: bool| if above { names.1 } else { names.0 };
    let number = if b.estimate.is_none() {
        number.noted("the outcome does not change across the bracket")
    } else {
        number
    };
    vec![
        number,
        Check::outcome(labels.0, names.0, name(b.outcome_at_lo)),
        Check::outcome(labels.1, names.1, name(b.outcome_at_hi)),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_a_threshold_to_half_the_final_width() {
        let b = bisect(0.0, 1.0, 10, |x| Ok(x > 0.3141)).unwrap();
        let x = b.estimate.unwrap();
        assert!((x - 0.3141).abs() <= 0.5 / 1024.0);
        assert_eq!(b.evaluations, 12);
        assert!(b.bracket.0 <= 0.3141 && 0.3141 <= b.bracket.1);
    }

    #[test]
    fn widens_a_bracket_that_does_not_straddle() {
        let b = bisect(0.0, 1.0, 10, |x| Ok(x > 2.0)).unwrap();
        assert!(!b.outcome_at_hi && b.widenings == 1);
        assert!((b.estimate.unwrap() - 2.0).abs() <= 1.5 / 1024.0);
        let b = bisect(0.0, 1.0, 10, |x| Ok(x > -0.5)).unwrap();
        assert!(b.outcome_at_lo && b.widenings == 1);
        assert!((b.estimate.unwrap() + 0.5).abs() <= 1.5 / 1024.0);
        let b = bisect(0.0, 1.0, 10, |x| Ok(x > 1e6)).unwrap();
        assert!(b.estimate.is_none() && b.widenings == MAX_WIDENINGS);
        assert_eq!(b.evaluations, 2 + MAX_WIDENINGS);
    }
}

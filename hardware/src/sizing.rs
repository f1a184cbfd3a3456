//! Sizing: the largest drive amplitude the servos can follow at the drive's frequency, and the
//! pulley radius that makes the requested amplitude feasible.
//!
//! This file owns two one-dimensional searches over [`Schedule::build`] + [`Feasibility::of`]
//! (the report's "Future Work": "increasing the diameter of the pulley would be advantageous").
//!
//! - Amplitude: the drive's radii scaled by `s` (frequency, shape, phase and centre fixed); the
//!   largest `s` in `[0, s_max]` whose schedule is feasible, found by bisection. It is limited by
//!   the servo speed, by the mapping's string range (more travel than 0..=1023 ticks covers),
//!   or by `s_max` (the room inside the frame, `r_i - r_m`).
//! - Pulley radius: with a pulley map of radius `r_p`, a move of `dL` metres takes
//!   `dL / (r_p dtheta)` ticks, so the needed speed falls as `1 / r_p`; the smallest `r_p` whose
//!   schedule is feasible, bracketed by halving/doubling and then bisected. Larger pulleys need
//!   more torque (`T r_p`); that is reported by the closed-loop check, not limited here.
//!
//! Feasibility is monotone in both knobs up to tick rounding; the searches return the feasible
//! end of their final bracket, so the value returned is always feasible.

use serde::Serialize;

use crate::drive_path::DrivePath;
use crate::error::{HardwareError, check_non_negative};
use crate::feasibility::Feasibility;
use crate::kinematics::StringGeometry;
use crate::mapping::StringMapping;
use crate::schedule::{Schedule, ScheduleOptions, length_bounds, sample_cycle};

/// Bisection steps: 2^-48 of the bracket, far below a tick's worth of amplitude or radius.
const BISECTION_STEPS: usize = 48;
/// Most halvings or doublings when bracketing a pulley radius (2^60 either way).
const BRACKET_STEPS: usize = 60;

/// What stops a larger amplitude (or a smaller pulley).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Limit {
    /// A move would need more than the servo's speed ceiling.
    Speed,
    /// The string travel would exceed what 0..=1023 ticks cover.
    Range,
    /// The amplitude search reached its upper bound (the room inside the frame).
    Room,
}

/// Why a schedule candidate is not feasible, or `None` if it is.
fn limit_of(
    geometry: &StringGeometry,
    path: &DrivePath,
    options: &ScheduleOptions,
) -> Result<Option<Limit>, HardwareError> {
    // The range check first, so that an out-of-range length reads as a limit, not an error.
    let (_, _, lengths) = sample_cycle(geometry, path, options.steps_per_cycle.max(2));
    let (min_m, max_m) = length_bounds(&lengths);
    let range_m = options.mapping.string_range_m();
    // Half a tick of slack, as in the rounding of `TickMap::position`.
    if max_m - min_m >= range_m + 0.5 * options.mapping.metres_per_tick() {
        return Ok(Some(Limit::Range));
    }
    let schedule = Schedule::build(geometry, path, options)?;
    Ok((!Feasibility::of(&schedule).feasible).then_some(Limit::Speed))
}

/// The amplitude search's result.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AmplitudeSearch {
    /// The largest feasible amplitude max(|r1|, |r2|), in m.
    pub amplitude_m: f64,
    /// The factor on the drive's radii, dimensionless.
    pub scale: f64,
    /// What stops it growing.
    pub limited_by: Limit,
}

/// The largest `s` in `[0, max_scale]` (finite, >= 0) with a feasible schedule for
/// `path.scaled(s)`, and what limits it. The drive must move (r1 or r2 non-zero).
pub fn max_feasible_amplitude(
    geometry: &StringGeometry,
    path: &DrivePath,
    options: &ScheduleOptions,
    max_scale: f64,
) -> Result<AmplitudeSearch, HardwareError> {
    check_non_negative("max amplitude scale", max_scale, "")?;
    if path.amplitude_m() <= 0.0 {
        return Err(HardwareError::InvalidSchedule {
            reason: "drive.r1 and drive.r2 are both 0: there is no amplitude to scale".into(),
        });
    }
    let options = ScheduleOptions {
        cycles: 1,
        ..options.clone()
    };
    let result = |scale: f64, limited_by| AmplitudeSearch {
        amplitude_m: scale * path.amplitude_m(),
        scale,
        limited_by,
    };
    let Some(mut hi_limit) = limit_of(geometry, &path.scaled(max_scale)?, &options)? else {
        return Ok(result(max_scale, Limit::Room));
    };
    // Invariant: `lo` feasible (s = 0 does not move), `hi` not, failing on `hi_limit`.
    let (mut lo, mut hi) = (0.0, max_scale);
    for _ in 0..BISECTION_STEPS {
        let mid = 0.5 * (lo + hi);
        match limit_of(geometry, &path.scaled(mid)?, &options)? {
            None => lo = mid,
            Some(limit) => (hi, hi_limit) = (mid, limit),
        }
    }
    Ok(result(lo, hi_limit))
}

/// The pulley search's result.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PulleySizing {
    /// The smallest pulley radius that makes the schedule feasible, in m.
    pub radius_m: f64,
    /// What fails just below it.
    pub limited_by: Limit,
}

/// The smallest pulley radius (m) that makes `path` feasible with `options` (its mapping
/// replaced by a pulley map); the search starts from the options' effective radius.
pub fn pulley_radius_needed(
    geometry: &StringGeometry,
    path: &DrivePath,
    options: &ScheduleOptions,
) -> Result<PulleySizing, HardwareError> {
    let limit_at = |radius_m: f64| -> Result<Option<Limit>, HardwareError> {
        let candidate = ScheduleOptions {
            cycles: 1,
            mapping: StringMapping::pulley(radius_m)?,
            ..options.clone()
        };
        limit_of(geometry, path, &candidate)
    };
    // Bracket [lo, hi] with lo infeasible (failing on `lo_limit`) and hi feasible, by doubling
    // or halving from the options' own radius.
    let start = options.mapping.effective_pulley_radius_m();
    let (mut lo, mut hi, mut lo_limit) = match limit_at(start)? {
        Some(limit) => {
            let (mut lo, mut lo_limit, mut hi) = (start, limit, 2.0 * start);
            let mut steps = 0;
            while let Some(limit) = limit_at(hi)? {
                (lo, lo_limit, hi) = (hi, limit, 2.0 * hi);
                steps += 1;
                if steps == BRACKET_STEPS {
                    return Err(HardwareError::InvalidSchedule {
                        reason: format!(
                            "no pulley radius up to {hi:.3e} m makes the schedule feasible"
                        ),
                    });
                }
            }
            (lo, hi, lo_limit)
        }
        None => {
            let (mut hi, mut lo) = (start, 0.5 * start);
            let mut steps = 0;
            loop {
                if let Some(limit) = limit_at(lo)? {
                    break (lo, hi, limit);
                }
                (hi, lo) = (lo, 0.5 * lo);
                steps += 1;
                if steps == BRACKET_STEPS {
                    // The drive does not move the strings measurably: any pulley works.
                    return Ok(PulleySizing {
                        radius_m: hi,
                        limited_by: Limit::Range,
                    });
                }
            }
        }
    };
    for _ in 0..BISECTION_STEPS {
        let mid = 0.5 * (lo + hi);
        match limit_at(mid)? {
            None => hi = mid,
            Some(limit) => (lo, lo_limit) = (mid, limit),
        }
    }
    Ok(PulleySizing {
        radius_m: hi,
        limited_by: lo_limit,
    })
}

/// The largest factor `s` on the drive's radii that keeps the mass's target inside a sphere of
/// radius `room_m` (m, > |p0|) about the frame centroid, `max_t |p0 + s q(t)| <= room`, from
/// 720 samples of a cycle (the model checks 360): the amplitude search's `s_max`.
pub fn room_scale(path: &DrivePath, room_m: f64) -> Result<f64, HardwareError> {
    let centre = path.centre_m();
    if !(room_m.is_finite() && room_m > centre.length()) {
        return Err(HardwareError::invalid_value(
            "room_m",
            room_m,
            "finite and > |p0| (the ellipse centre must lie inside the room)",
            "m",
        ));
    }
    let start = path.start_time_s();
    let offsets: Vec<_> = (0..720)
        // (The ellipse unturned: a face sequence only rotates p0 + s q, which keeps its length.)
        .map(|i| {
            path.ellipse()
                .offset(start + i as f64 / 720.0 * path.period_s())
        })
        .collect();
    let reach = |scale: f64| {
        offsets
            .iter()
            .map(|q| (centre + *q * scale).length())
            .fold(0.0, f64::max)
    };
    // |p0 + s q| is convex in s and below the room at s = 0: bracket, then bisect.
    let mut hi = 1.0;
    while reach(hi) <= room_m {
        hi *= 2.0;
        if hi > 1e12 {
            return Ok(hi); // the drive does not move: any scale fits
        }
    }
    let mut lo = 0.0;
    for _ in 0..BISECTION_STEPS {
        let mid = 0.5 * (lo + hi);
        if reach(mid) <= room_m {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(lo)
}

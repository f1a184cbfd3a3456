//! Schedule to RoboPlus `.mtn`: the steps as poses on chained pages that loop.
//!
//! This file owns the translation of a [`Schedule`] into a [`Motion`] (the format itself lives in
//! [`crate::mtn`]). Each step becomes a pose: the goals of the enabled servo IDs (0..=25), Pause
//! 0 and Time = the step time quantised to 8 ms, which must fall in 0.072..=2.04 s (an error
//! otherwise: e.g. 2.25 Hz with 2 steps is 0.222 s -> 28 units = 0.224 s, fine; with 8 steps,
//! 0.056 s, too short). The CM-5 computes the speeds from Time, so the schedule's Moving Speeds
//! are not stored. Poses go on pages of at most 7 steps, each page's `next` the following one and
//! the last page's the first ([`split_cycle_into_pages`]), so playing page 1 loops the schedule.
//!
//! Quantising the step time changes the played period to `K * Time`; [`MtnTiming`] reports it.

use serde::Serialize;

use crate::error::HardwareError;
use crate::mtn::{MTN_SERVO_COUNT, Motion, Step, StepTime, split_cycle_into_pages};
use crate::schedule::Schedule;
use crate::units::Ticks;

/// How the `.mtn`'s 8 ms time grid changes the schedule's timing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MtnTiming {
    /// The schedule's step time, in s.
    pub step_s: f64,
    /// The step time written (a multiple of 8 ms), in s.
    pub quantised_step_s: f64,
    /// The step time in 8 ms units.
    pub step_units: u8,
    /// The played drive frequency `1 / (K * quantised_step_s)`, in Hz.
    pub played_frequency_hz: f64,
    /// The schedule's drive frequency, in Hz.
    pub frequency_hz: f64,
}

/// The step-time quantisation of `schedule` for a `.mtn`; an error if the step time rounds
/// outside 0.072..=2.04 s.
pub fn mtn_timing(schedule: &Schedule) -> Result<MtnTiming, HardwareError> {
    let time = StepTime::from_seconds(schedule.step_s())?;
    Ok(MtnTiming {
        step_s: schedule.step_s(),
        quantised_step_s: time.seconds(),
        step_units: time.units(),
        played_frequency_hz: 1.0 / (schedule.steps_per_cycle() as f64 * time.seconds()),
        frequency_hz: schedule.path().frequency_hz(),
    })
}

/// The schedule as a motion of looping pages named `"{name}_{k}"`; servo IDs must be 0..=25.
pub fn schedule_to_motion(schedule: &Schedule, name: &str) -> Result<Motion, HardwareError> {
    let timing = mtn_timing(schedule)?;
    let pages = schedule
        .steps()
        .len()
        .div_ceil(crate::mtn::MAX_STEPS_PER_PAGE);
    if pages > crate::mtn::MAX_PAGES {
        return Err(HardwareError::out_of_range(
            "mtn pages (steps_per_cycle x cycles / 7)",
            pages as f64,
            1.0,
            crate::mtn::MAX_PAGES as f64,
            "pages",
        ));
    }
    let ids: Vec<u8> = schedule.servo_ids().iter().map(|id| id.get()).collect();
    if let Some(&id) = ids.iter().find(|&&id| usize::from(id) >= MTN_SERVO_COUNT) {
        return Err(HardwareError::out_of_range(
            "mtn servo_id",
            f64::from(id),
            0.0,
            (MTN_SERVO_COUNT - 1) as f64,
            "",
        ));
    }
    let poses = schedule
        .steps()
        .iter()
        .map(|step| {
            let positions: Vec<(u8, Ticks)> = ids.iter().copied().zip(step.goals.clone()).collect();
            Step::from_ids(&positions, 0.0, timing.quantised_step_s)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let pages = split_cycle_into_pages(&poses, name, 1)?;
    Motion::for_servos(&ids, pages)
}

/// The poses of a motion, page after page: for each step, the goals of `servo_ids` (in that
/// order). An ID that the motion does not enable is an error.
pub fn motion_poses(motion: &Motion, servo_ids: &[u8]) -> Result<Vec<Vec<Ticks>>, HardwareError> {
    motion
        .pages()
        .iter()
        .flat_map(|page| &page.steps)
        .map(|step| {
            servo_ids
                .iter()
                .map(|&id| {
                    step.positions
                        .get(usize::from(id))
                        .copied()
                        .flatten()
                        .ok_or_else(|| HardwareError::InvalidMotion {
                            reason: format!("servo ID {id} is not enabled in the motion"),
                        })
                })
                .collect()
        })
        .collect()
}

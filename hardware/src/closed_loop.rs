//! Closed-loop check: the `strings` model driven by the schedule as the servos execute it,
//! compared with the same model driven by the exact string lengths of the drive.
//!
//! This file owns the question "does the prototype still do what the drive intends once real
//! servos play the schedule?". Two rollouts of the same robot, same step and duration:
//!
//! - intended: the model's own string lengths `L_i(t)` from the continuous drive path (ideal
//!   actuators);
//! - executed: `L_i(t)` from [`ServoPlayback`] (K steps per cycle, quantised ticks, speed-limited
//!   at the ceiling, arriving late when too slow).
//!
//! Until the first command both runs are the same (the playback follows the drive exactly).
//! Over a window of whole drive periods starting two periods after the schedule's first step,
//! the moving mass's motion in frame coordinates is compared by [`Tracking::compare`] (RMS,
//! static offset, phase lag and amplitude ratio at the drive frequency), and the executed
//! anchor-to-exit distances with the exact ones:
//!
//! ```text
//! string RMS       sqrt(mean_{t,i} (D_i,exec(t) - D_i(c(t)))^2)  kinematic     [m]
//! ```
//!
//! The model has no damping unless `mass.damping` is set, so a difference in the free
//! oscillation started by the first commands persists: it shows in the RMS, not at the drive
//! frequency. "Rolls" means the frame ends on a different face than it started, net
//! (`faces_net != 0`). The largest string tension times the pulley radius is compared with
//! ROBOTIS' recommended load (1/5 of the stall torque).

use std::sync::Arc;

use polyroll_model::engine::{ModelBuilder, PairKind};
use polyroll_model::rollout;
use polyroll_model::suspension::{StringLengths, StringSchedule, Suspension};
use polyroll_model::{Robot, Summary};
use serde::Serialize;

use crate::cosim::{CoSimReport, co_simulate};
use crate::error::HardwareError;
use crate::kinematics::StringGeometry;
use crate::playback::ServoPlayback;
use crate::schedule::Schedule;
use crate::servo_model::ControlSettings;
use crate::tracking::Tracking;

/// Drive periods skipped after the schedule's first step before comparing.
pub const SETTLE_PERIODS: f64 = 2.0;

/// What one rollout did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunOutcome {
    /// Net face changes (forward minus backward).
    pub faces_net: i64,
    /// All face changes.
    pub face_changes: u64,
    /// Contact-free intervals longer than 2 steps.
    pub hops: u64,
    /// Displacement of the frame centroid, m.
    pub displacement_m: [f64; 3],
    /// False if the mass ever left the frame.
    pub mass_contained: bool,
    /// Hops above 1 cm of clearance.
    pub hops_above_1cm: u64,
    /// Largest string tension, N.
    pub max_string_tension_n: f64,
    /// What the optimizer means by rolling: at least [`ROLLS_MIN_NET_FACES_PER_30S`] net faces
    /// forward per 30 s, no hop above 1 cm, and the mass inside the frame.
    pub rolls: bool,
}

/// Net faces forward per 30 s that count as rolling (scaled to the rollout's duration).
pub const ROLLS_MIN_NET_FACES_PER_30S: f64 = 10.0;

impl RunOutcome {
    /// The outcome of a rollout with `summary`.
    pub fn of(summary: &Summary) -> Self {
        Self {
            faces_net: summary.faces_net,
            face_changes: summary.face_changes,
            hops: summary.hops,
            displacement_m: summary.displacement_m,
            mass_contained: summary.mass_contained,
            hops_above_1cm: summary.hops_above_1cm,
            max_string_tension_n: summary.max_spring_force_n,
            rolls: summary.faces_net as f64
                >= ROLLS_MIN_NET_FACES_PER_30S * summary.duration_s / 30.0
                && summary.hops_above_1cm == 0
                && summary.mass_contained,
        }
    }
}

/// The closed-loop comparison. Its top-level `faces_net`, `face_changes`, `hops_above_1cm`,
/// `mass_contained` and `rolls` are the executed run's.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClosedLoopReport {
    /// Net faces of the executed run.
    pub faces_net: i64,
    /// Face changes of the executed run.
    pub face_changes: u64,
    /// Hops above 1 cm of the executed run.
    pub hops_above_1cm: u64,
    /// The mass stayed inside the frame in the executed run.
    pub mass_contained: bool,
    /// The executed run rolls (see [`RunOutcome::rolls`]).
    pub rolls: bool,
    /// The model with ideal string lengths.
    pub intended: RunOutcome,
    /// The model with the servos playing the schedule.
    pub executed: RunOutcome,
    /// RMS distance between the executed and intended mass positions (frame coordinates), m.
    pub tracking_rms_m: f64,
    /// Distance between the mean executed and mean intended mass positions, m: the static part
    /// of the tracking error (a different sag or equilibrium).
    pub mean_offset_m: f64,
    /// RMS of the tracking error's component at the drive frequency, m.
    pub drive_frequency_rms_m: f64,
    /// Phase lag of the executed mass motion behind the intended one at the drive frequency,
    /// rad.
    pub phase_lag_rad: f64,
    /// The same in s.
    pub phase_lag_s: f64,
    /// Fundamental amplitude, executed over intended, dimensionless.
    pub amplitude_ratio: f64,
    /// RMS of executed minus intended anchor-to-exit distances, m (kinematic, no dynamics).
    pub string_rms_m: f64,
    /// The comparison window [start, end], model time, s.
    pub window_s: [f64; 2],
    /// Largest string tension of the executed run times the pulley radius, N m.
    pub pulley_torque_nm: f64,
    /// ROBOTIS' recommended maximum load at the supply voltage, N m.
    pub recommended_torque_nm: f64,
    /// The two-way co-simulation: the servo model moving each horn under its string's
    /// tension ([`crate::cosim`]), with the schedule's servo and default compliance.
    pub cosim: CoSimReport,
}

/// `robot` with its strings' lengths supplied by `lengths` instead of the drive: the same
/// bodies, initial state, springs, contacts, gravity and contact tuning, and one force callback,
/// the drive with `lengths` as its schedule. Needs `mass.suspension = "strings"`.
pub fn robot_with_string_lengths(
    robot: &Robot,
    lengths: Arc<dyn StringLengths>,
) -> Result<Robot, HardwareError> {
    let mut drive = robot
        .drive
        .clone()
        .ok_or_else(|| HardwareError::InvalidSchedule {
            reason: "the robot has no drive".into(),
        })?;
    match &mut drive.suspension {
        Suspension::Strings { schedule, .. } => *schedule = Some(StringSchedule(lengths)),
        Suspension::Spring { .. } => {
            return Err(HardwareError::InvalidSchedule {
                reason: "the closed-loop check needs mass.suspension = \"strings\"".into(),
            });
        }
    }
    // The robot's model holds the drive-derived callback; rebuild it with the scheduled one.
    let model = &robot.model;
    let engine_err =
        |err: polyroll_model::engine::BuildError| HardwareError::Model(err.to_string());
    let mut builder = ModelBuilder::new()
        .gravity(model.gravity())
        .map_err(engine_err)?
        .contact_params(model.contact_params().clone())
        .map_err(engine_err)?;
    for (body, initial) in model.bodies().iter().zip(&robot.state.bodies) {
        builder
            .add_body(body.clone(), *initial)
            .map_err(engine_err)?;
    }
    for spring in model.springs() {
        builder.add_spring(spring.clone()).map_err(engine_err)?;
    }
    for pair in model.pairs() {
        let (a, b) = (
            polyroll_model::engine::BodyId(pair.a),
            polyroll_model::engine::BodyId(pair.b),
        );
        match pair.kind {
            PairKind::PolyhedronHalfSpace | PairKind::SphereHalfSpace => {
                builder.add_contact(a, b, pair.friction, pair.restitution)
            }
            PairKind::SphereInPolyhedron => builder.add_containment(a, b, pair.friction),
        }
        .map_err(engine_err)?;
    }
    builder.add_callback(Arc::new(drive.clone()));
    let (model, state) = builder.build();
    Ok(Robot {
        drive: Some(drive),
        model: Arc::new(model),
        state,
        ..robot.clone()
    })
}

/// Runs both rollouts of `robot` (`mass.suspension = "strings"`) and compares them (see the
/// module docs). The configured duration must cover the window: at least the schedule's first
/// step plus three drive periods.
pub fn closed_loop_check(
    robot: &Robot,
    schedule: &Schedule,
) -> Result<ClosedLoopReport, HardwareError> {
    let period = schedule.period_s();
    let omega = schedule.path().omega_rad_per_s();
    let start = schedule.start_drive_time_s() + SETTLE_PERIODS * period;
    let too_short = || HardwareError::InvalidSchedule {
        reason: format!(
            "sim.duration = {} s is too short for the closed-loop check: it needs at least \
             {:.3} s (first step at {:.3} s, {SETTLE_PERIODS} periods to settle, 1 to compare)",
            robot.config.sim.duration,
            start + period,
            schedule.start_drive_time_s()
        ),
    };
    // Before anything runs: the rollouts end at sim.duration at the latest.
    if robot.config.sim.duration < start + period {
        return Err(too_short());
    }
    let playback = Arc::new(ServoPlayback::for_robot(schedule, robot)?);
    let geometry = StringGeometry::from_robot(robot)?;
    let executed_robot = robot_with_string_lengths(robot, playback.clone())?;
    let intended = rollout::run(robot, true)?;
    let executed = rollout::run(&executed_robot, true)?;

    let last = intended.trajectory.last().map_or(0.0, |s| s.t);
    let whole_periods = ((last - start) / period).floor();
    if whole_periods < 1.0 {
        return Err(too_short());
    }
    let window_s = [start, start + whole_periods * period];
    let axes = |t: f64| {
        schedule
            .path()
            .sequence()
            .map_or(glam::DQuat::IDENTITY, |s| s.turn(t))
    };
    let tracking = Tracking::compare(
        &intended.trajectory,
        &executed.trajectory,
        omega,
        window_s,
        axes,
    );

    // Kinematic string error over the same samples: executed (quantised, speed-limited) against
    // the exact anchor-to-exit distances of the drive path.
    let n = geometry.string_count();
    let (mut executed_d, mut intended_d) = (vec![0.0; n], vec![0.0; n]);
    let (mut string_squared, mut string_count) = (0.0, 0usize);
    for sample in intended
        .trajectory
        .iter()
        .filter(|s| s.t >= window_s[0] && s.t < window_s[1])
    {
        playback.distances_m(sample.t, &mut executed_d);
        schedule
            .path()
            .string_distances_m(&geometry, sample.t, &mut intended_d);
        for (e, i) in executed_d.iter().zip(&intended_d) {
            string_squared += (e - i).powi(2);
            string_count += 1;
        }
    }
    let cosim = co_simulate(
        robot,
        schedule,
        &schedule.options().servo,
        ControlSettings::default(),
        None,
    )?;
    let executed_outcome = RunOutcome::of(&executed.summary);
    let servo = &schedule.options().servo;
    Ok(ClosedLoopReport {
        faces_net: executed_outcome.faces_net,
        face_changes: executed_outcome.face_changes,
        hops_above_1cm: executed_outcome.hops_above_1cm,
        mass_contained: executed_outcome.mass_contained,
        rolls: executed_outcome.rolls,
        intended: RunOutcome::of(&intended.summary),
        tracking_rms_m: tracking.rms_m,
        mean_offset_m: tracking.mean_offset_m,
        drive_frequency_rms_m: tracking.drive_frequency_rms_m,
        phase_lag_rad: tracking.phase_lag_rad,
        phase_lag_s: tracking.phase_lag_rad / omega,
        amplitude_ratio: tracking.amplitude_ratio,
        string_rms_m: (string_squared / string_count.max(1) as f64).sqrt(),
        window_s,
        pulley_torque_nm: executed_outcome.max_string_tension_n
            * schedule.tick_map().mapping().effective_pulley_radius_m(),
        recommended_torque_nm: servo.recommended_max_load_nm(),
        cosim,
        executed: executed_outcome,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// "Rolls" is the optimizer's: >= 10 net faces forward per 30 s, no hop above 1 cm, the
    /// mass inside; one backward face, or a hop, is not rolling.
    #[test]
    fn rolls_means_ten_net_faces_per_30_s_without_hops_with_the_mass_inside() {
        let base = Summary {
            duration_s: 30.0,
            faces_net: 10,
            mass_contained: true,
            ..Summary::default()
        };
        assert!(RunOutcome::of(&base).rolls);
        for s in [
            Summary {
                faces_net: 9,
                ..base.clone()
            },
            Summary {
                faces_net: -1,
                ..base.clone()
            },
            Summary {
                hops_above_1cm: 1,
                ..base.clone()
            },
            Summary {
                mass_contained: false,
                ..base.clone()
            },
            Summary {
                duration_s: 60.0,
                faces_net: 19,
                ..base.clone()
            },
        ] {
            assert!(!RunOutcome::of(&s).rolls, "{s:?}");
        }
        assert!(
            RunOutcome::of(&Summary {
                duration_s: 60.0,
                faces_net: 20,
                ..base
            })
            .rolls
        );
    }
}

//! Two-way co-simulation: the `strings` model with each string's length set by its servo's horn,
//! and each horn moved by the servo model ([`crate::servo_model`]) under its string's tension.
//!
//! The closed-loop check's playback ([`crate::playback`]) is one-way: the horns follow the
//! commands at their Moving Speed whatever the strings pull. Here the loop is closed, stepping
//! the rigid bodies and the servos alternately (an explicit co-simulation, one step of lag):
//!
//! ```text
//! step k (h = sim.dt):  world.step(h) with L_i = D(p_i) - L_s0 - T0/k_s held over the step
//!                       T_i = string tension at t_k+1 (0 when slack)
//!                       tau_ext,i = -T_i r_p        (the string unwinds the pulley: toward fewer ticks)
//!                       p_i <- servo_i.step(h, goal_i(t), tau_ext,i)   (split at command instants)
//! ```
//!
//! with D(p) = L_min + (1023 - p) m/tick the schedule's inverse map and r_p its effective pulley
//! radius (m/tick x ticks/rad). Commands are the schedule's steps at the playback's instants:
//! command m at t_m = t0 - dt + m dt sets step (m mod K)'s goal and Moving Speed. Before the
//! first command the strings follow the drive exactly, as in the playback, and each horn starts
//! at the exact pose of step K - 1. Counted: strings that go slack (a taut string whose tension
//! falls to zero), servo-steps stalled (driven, yet not moving toward the goal: the string holds
//! or back-drives the horn), servo-steps at the Moving Speed cap, and horns that reach an end
//! of their travel (0 or 1023 ticks). With a servo that the load cannot slow (a huge stall
//! torque) the horns move as the playback's do, which the tests check.
//!
//! (robot with strings, schedule, servo settings) => (rollout summary, servo counts)

use std::sync::{Arc, Mutex};

use polyroll_model::engine::World;
use polyroll_model::metrics::Metrics;
use polyroll_model::suspension::StringLengths;
use polyroll_model::{Robot, Summary};
use serde::Serialize;

use crate::closed_loop::{RunOutcome, robot_with_string_lengths};
use crate::error::HardwareError;
use crate::playback::{ServoPlayback, string_offset_m};
use crate::schedule::Schedule;
use crate::servo::ServoSpec;
use crate::servo_model::{ControlSettings, ServoModel};
use crate::units::{POSITION_RANGE_RAD, TICKS_MAX};

/// What the co-simulation did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoSimReport {
    /// The servo-driven rollout's outcome (faces, hops, containment, `rolls`).
    pub outcome: RunOutcome,
    /// Its rolling fitness (the `sim` objective's, [`polyroll_model::Summary::fitness`]).
    pub fitness: f64,
    /// Times a taut string went slack.
    pub slack_events: u64,
    /// Servo-steps (one servo, one step) stalled: driven but not moving toward the goal.
    pub stalled_servo_steps: u64,
    /// Servo-steps whose speed the Moving Speed register capped.
    pub speed_limited_servo_steps: u64,
    /// Servo-steps with the horn at an end of its travel (0 or 1023 ticks).
    pub at_travel_end_servo_steps: u64,
    /// Servo-steps after the first command (the denominator of the counts above).
    pub servo_steps: u64,
    /// Largest load torque on a horn, N m (tension x pulley radius).
    pub max_load_torque_nm: f64,
    /// Largest distance between a horn and its goal once the command has had a whole step to
    /// reach it (at each command instant), ticks.
    pub max_goal_error_ticks: f64,
}

/// The strings' lengths as the horns set them, shared between the co-simulation loop (which
/// writes them after each step) and the model's drive (which reads them during the step).
#[derive(Debug)]
struct HornLengths {
    playback: ServoPlayback,
    /// Model string lengths L_i (m), held over the current step.
    current: Mutex<Vec<f64>>,
    /// Their reeling rates dL_i/dt (m/s) over the last step, -(m/tick) (p_new - p_old) / h:
    /// what the strings' damper sees the horns reel, held with the lengths.
    rates: Mutex<Vec<f64>>,
}

impl StringLengths for HornLengths {
    fn lengths(&self, t: f64, out: &mut [f64]) {
        if self.playback.before_first_command(t) {
            self.playback.lengths(t, out);
        } else {
            let current = self
                .current
                .lock()
                .unwrap_or_else(|poisoned| poisoned.into_inner());
            out.copy_from_slice(&current);
        }
    }

    fn rates(&self, t: f64, out: &mut [f64]) {
        if self.playback.before_first_command(t) {
            self.playback.rates(t, out);
        } else {
            let rates = self
                .rates
                .lock()
                .unwrap_or_else(|poisoned| poisoned.into_inner());
            out.copy_from_slice(&rates);
        }
    }
}

/// The co-simulation's horn trajectory, for the tests: the horn positions (ticks) after each
/// step, and the step's end time.
pub type HornLog = Vec<(f64, Vec<f64>)>;

/// Co-simulates `robot` (`mass.suspension = "strings"`) driven by `schedule` on servos of
/// `spec` with the compliance `settings` (their Moving Speed comes from each command), for the
/// robot's configured duration and step. With `log`, records the horn positions.
pub fn co_simulate(
    robot: &Robot,
    schedule: &Schedule,
    spec: &ServoSpec,
    settings: ControlSettings,
    mut log: Option<&mut HornLog>,
) -> Result<CoSimReport, HardwareError> {
    crate::design::fixed_loop_reference(&robot.config)?;
    let playback = ServoPlayback::for_robot(schedule, robot)?;
    let offset = string_offset_m(robot)?;
    let n = playback.servo_count();
    let first = playback.first_command_s();
    let mut horns = vec![0.0; n];
    playback.positions_ticks(first, &mut horns);
    let tick_map = *schedule.tick_map();
    let model_lengths = |horns: &[f64], out: &mut [f64]| {
        for (l, p) in out.iter_mut().zip(horns) {
            *l = tick_map.length_m(*p) - offset;
        }
    };
    let mut lengths = vec![0.0; n];
    model_lengths(&horns, &mut lengths);
    let shared = Arc::new(HornLengths {
        playback,
        current: Mutex::new(lengths.clone()),
        rates: Mutex::new(vec![0.0; n]),
    });
    let driven = robot_with_string_lengths(robot, shared.clone())?;
    let drive = driven
        .drive
        .clone()
        .ok_or_else(|| HardwareError::InvalidSchedule {
            reason: "the robot has no drive".into(),
        })?;
    let mut servos = horns
        .iter()
        .map(|&p| ServoModel::new(*spec, settings, p.clamp(0.0, f64::from(TICKS_MAX))))
        .collect::<Result<Vec<_>, _>>()?;
    // Effective pulley radius: metres of string per radian of horn.
    let radius = tick_map.mapping().metres_per_tick() * f64::from(TICKS_MAX) / POSITION_RANGE_RAD;

    let dt = driven.config.sim.dt;
    let per_tick = tick_map.mapping().metres_per_tick();
    let steps = (driven.config.sim.duration / dt).round() as u64;
    let (step_s, k) = (schedule.step_s(), schedule.steps().len());
    let mut world = World::new(driven.model.clone(), driven.state.clone())
        .map_err(|e| HardwareError::Model(e.to_string()))?;
    let mut metrics = Metrics::new(&driven, world.state());
    let mut tensions = vec![0.0; n];
    let mut taut = vec![false; n];
    let mut report = Counts::default();
    let start = std::time::Instant::now();
    for _ in 0..steps {
        let t0 = world.state().time;
        let stats = *world
            .step(dt)
            .map_err(|e| HardwareError::Model(e.to_string()))?;
        let t1 = world.state().time;
        metrics.record(&driven, world.state(), dt, &stats);
        drive.string_tensions(t1, world.state(), &mut tensions);
        for (i, &tension) in tensions.iter().enumerate() {
            if taut[i] && tension <= 0.0 {
                report.slack_events += 1;
            }
            taut[i] = tension > 0.0;
            report.max_load_torque_nm = report.max_load_torque_nm.max(tension * radius);
        }
        if t1 <= first {
            continue;
        }
        // Advance the horns over [max(t0, first), t1], split at the command instants.
        let mut t = t0.max(first);
        while t < t1 - 1e-12 {
            let m = ((t - first) / step_s + 1e-9).floor();
            let boundary = first + (m + 1.0) * step_s;
            // A boundary within rounding of the step's end ends the command in this step.
            let ends = boundary <= t1 + 1e-9 * step_s;
            let next = if ends { boundary } else { t1 };
            let step = &schedule.steps()[(m as usize) % k];
            for (i, servo) in servos.iter_mut().enumerate() {
                let goal = f64::from(step.goals[i].get());
                servo.set_moving_speed(step.speeds[i].get());
                let s = servo.step(next - t, goal, -tensions[i] * radius);
                let p = servo.position_ticks();
                report.stalled_servo_steps += u64::from(s.stalled);
                report.speed_limited_servo_steps += u64::from(s.speed_limited);
                report.at_travel_end_servo_steps +=
                    u64::from(p <= 0.0 || p >= f64::from(TICKS_MAX));
                report.servo_steps += 1;
                if ends {
                    // The command ends: it had its whole step to reach this goal.
                    report.max_goal_error_ticks = report.max_goal_error_ticks.max((goal - p).abs());
                }
            }
            t = next;
        }
        {
            let mut rates = shared
                .rates
                .lock()
                .unwrap_or_else(|poisoned| poisoned.into_inner());
            for ((h, servo), r) in horns.iter_mut().zip(&servos).zip(rates.iter_mut()) {
                let p = servo.position_ticks();
                *r = -(p - *h) / dt * per_tick;
                *h = p;
            }
        }
        model_lengths(&horns, &mut lengths);
        shared
            .current
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .copy_from_slice(&lengths);
        if let Some(log) = log.as_deref_mut() {
            log.push((t1, horns.clone()));
        }
    }
    let summary: Summary =
        metrics.finish(&driven, world.state(), dt, start.elapsed().as_secs_f64());
    Ok(CoSimReport {
        outcome: RunOutcome::of(&summary),
        fitness: summary.fitness,
        slack_events: report.slack_events,
        stalled_servo_steps: report.stalled_servo_steps,
        speed_limited_servo_steps: report.speed_limited_servo_steps,
        at_travel_end_servo_steps: report.at_travel_end_servo_steps,
        servo_steps: report.servo_steps,
        max_load_torque_nm: report.max_load_torque_nm,
        max_goal_error_ticks: report.max_goal_error_ticks,
    })
}

/// The counters of [`CoSimReport`] while the loop runs.
#[derive(Default)]
struct Counts {
    slack_events: u64,
    stalled_servo_steps: u64,
    speed_limited_servo_steps: u64,
    at_travel_end_servo_steps: u64,
    servo_steps: u64,
    max_load_torque_nm: f64,
    max_goal_error_ticks: f64,
}

/// The horns over the last whole schedule cycle of a co-simulation (`co_simulate` with the
/// schedule's own servo and the default compliance): (time in the cycle, s, from the cycle's
/// first command; each servo's horn position, ticks), one sample per model step. The cycle's
/// time matches the schedule's step times (step j at j T / K). For the intended-vs-executed
/// plot of `schedule --plot`.
pub fn executed_cycle(
    robot: &Robot,
    schedule: &Schedule,
) -> Result<Vec<(f64, Vec<f64>)>, HardwareError> {
    let mut log = HornLog::new();
    co_simulate(
        robot,
        schedule,
        &schedule.options().servo,
        ControlSettings::default(),
        Some(&mut log),
    )?;
    let (start, period) = (schedule.start_drive_time_s(), schedule.period_s());
    let end = log.last().map_or(start, |(t, _)| *t);
    let cycles = ((end - start) / period).floor();
    if cycles < 1.0 {
        return Err(HardwareError::InvalidSchedule {
            reason: format!(
                "sim.duration = {} s holds no whole schedule cycle after its first command at \
                 {start:.3} s (period {period:.3} s)",
                robot.config.sim.duration
            ),
        });
    }
    let from = start + (cycles - 1.0) * period;
    Ok(log
        .into_iter()
        .filter(|(t, _)| *t >= from && *t <= from + period)
        .map(|(t, horns)| (t - from, horns))
        .collect())
}

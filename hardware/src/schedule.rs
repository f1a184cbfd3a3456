//! The servo schedule: the drive sampled into steps, a Goal Position and a Moving Speed per step
//! and servo.
//!
//! This file owns the step from a drive path to register values:
//!
//! ```text
//! t0           first time >= drive start + dt with phase w t + theta0 = 0 (mod 2 pi)  [s, model]
//! dt = T / K   step time, K steps per cycle, T = 2 pi / w                          [s]
//! t_j = j dt   time of step j = 0 .. K C - 1 from the schedule start (model time t0 + t_j)
//! D_ij         anchor-to-exit distance of servo i at step j (kinematics)           [m]
//! p_ij         Goal Position, D_ij through Eq. 13 or the pulley map, L_min = min_ij D_ij  [ticks]
//! u_ij         Moving Speed = ceil(K_u |p_ij - p_i,j-1| / dt), >= 1                [0.111 rpm]
//! ```
//!
//! Step `j` means "be at `p_ij` at `t_j`": its command (goal and speed) is sent at `t_j - dt`,
//! when the servos are at step `j - 1`, and its speed is the slowest that covers the distance in
//! `dt`, so every servo arrives together. The cycle loops: step 0's predecessor is step `K - 1`.
//! `K_u` = [`SPEED_UNITS_PER_TICK_PER_S`] = 0.4403 (the e-Manual's rule).
//!
//! A move that needs more than the register's 1023 units is commanded at 1023 and is infeasible
//! (see [`crate::feasibility`]: any need above the servo's real ceiling is); the unrounded need is
//! kept per step and servo. Speed 0 ("no speed control") is only written when asked for with
//! [`SpeedCommand::NoSpeedControl`].

use serde::Serialize;

use crate::drive_path::DrivePath;
use crate::error::HardwareError;
use crate::kinematics::StringGeometry;
use crate::mapping::{StringMapping, TickMap};
use crate::protocol::ServoId;
use crate::servo::ServoSpec;
use crate::units::{SPEED_UNITS_MAX, SPEED_UNITS_PER_TICK_PER_S, SpeedUnits, Ticks};

/// Which Moving Speed the schedule writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SpeedCommand {
    /// The slowest speed that reaches the goal in one step time, so that all servos arrive
    /// together (never 0).
    Synchronised,
    /// Register value 0 for every step: each servo moves as fast as it can (no arrival
    /// synchronisation). Only on request.
    NoSpeedControl,
}

/// Largest steps per cycle K (the design's `servos.steps_per_cycle` allows the same).
pub const MAX_STEPS_PER_CYCLE: usize = polyroll_model::config::MAX_STEPS_PER_CYCLE;
/// Largest number of cycles C.
pub const MAX_CYCLES: usize = 100_000;
/// Largest K x C: the steps a schedule holds.
pub const MAX_TOTAL_STEPS: usize = 100_000;

/// How to sample the drive and command the servos.
#[derive(Debug, Clone, PartialEq)]
pub struct ScheduleOptions {
    /// K, steps per drive cycle; >= 2. The report used 2.
    pub steps_per_cycle: usize,
    /// C, cycles in the schedule; >= 1 (the schedule is periodic; players loop it).
    pub cycles: usize,
    /// The servo on each string, in string order; one per string, distinct.
    pub servo_ids: Vec<ServoId>,
    /// String length to ticks.
    pub mapping: StringMapping,
    /// The servo (voltage and load derating set its speed ceiling).
    pub servo: ServoSpec,
    /// Which Moving Speed to write.
    pub speed_command: SpeedCommand,
}

impl ScheduleOptions {
    /// Defaults for `servo_count` strings: the report's 2 steps per cycle, 1 cycle, IDs 1..=n,
    /// Eq. 13, an AX-12+ at 11.1 V unloaded, synchronised speeds. `servo_count` must be in
    /// 1..=253.
    pub fn new(servo_count: usize) -> Result<Self, HardwareError> {
        let servo_ids = (1..=servo_count)
            .map(|id| {
                u8::try_from(id)
                    .map_err(|_| {
                        HardwareError::out_of_range(
                            "servo_count",
                            servo_count as f64,
                            1.0,
                            f64::from(ServoId::MAX_SERVO_ID),
                            "servos",
                        )
                    })
                    .and_then(ServoId::new)
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            steps_per_cycle: 2,
            cycles: 1,
            servo_ids,
            mapping: StringMapping::ReportEq13,
            servo: ServoSpec::ax12(),
            speed_command: SpeedCommand::Synchronised,
        })
    }
}

/// One step of the schedule.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScheduleStep {
    /// t_j, time of the step from the schedule start, in s.
    pub time_s: f64,
    /// The same instant in the model's time (t0 + t_j), in s.
    pub drive_time_s: f64,
    /// Anchor-to-exit distance D_ij of each servo's string, in m.
    pub lengths_m: Vec<f64>,
    /// Goal Position of each servo, in ticks.
    pub goals: Vec<Ticks>,
    /// Moving Speed of each servo for the move from the previous step, in speed units.
    pub speeds: Vec<SpeedUnits>,
    /// Unrounded speed that move needs, `K_u |dp| / dt`, in speed units (may exceed 1023).
    pub speed_needed_units: Vec<f64>,
}

/// A validated schedule: every goal in 0..=1023, every speed a register value.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    options: ScheduleOptions,
    path: DrivePath,
    tick_map: TickMap,
    start_drive_time_s: f64,
    step_s: f64,
    steps: Vec<ScheduleStep>,
}

/// Samples one loop of the path (one drive cycle, or the N m cycles of a face sequence):
/// `(t0, dt, D[j][i])` for j in 0..K x loop cycles, dt = T / K.
pub(crate) fn sample_cycle(
    geometry: &StringGeometry,
    path: &DrivePath,
    steps_per_cycle: usize,
) -> (f64, f64, Vec<Vec<f64>>) {
    let step_s = path.period_s() / steps_per_cycle as f64;
    // The first command goes out one step before step 0, after the drive has started.
    let start = path.phase_zero_time_s(path.start_time_s() + step_s);
    let lengths = (0..steps_per_cycle * path.loop_cycles())
        .map(|j| {
            let mut row = vec![0.0; geometry.string_count()];
            path.string_distances_m(geometry, start + j as f64 * step_s, &mut row);
            row
        })
        .collect();
    (start, step_s, lengths)
}

/// `min_ij D_ij` and `max_ij D_ij`, in m.
pub(crate) fn length_bounds(lengths: &[Vec<f64>]) -> (f64, f64) {
    lengths
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &d| {
            (lo.min(d), hi.max(d))
        })
}

impl Schedule {
    /// Samples `path` with `geometry`'s strings and commands the servos. Errors: K < 2, C < 1,
    /// a servo ID count that differs from the string count, repeated IDs, and a string length
    /// outside the mapping's range (an `OutOfRange` error naming the servo, the step and the
    /// length in m).
    pub fn build(
        geometry: &StringGeometry,
        path: &DrivePath,
        options: &ScheduleOptions,
    ) -> Result<Self, HardwareError> {
        validate_options(geometry, path, options)?;
        // k steps repeat: one drive cycle's, or a face sequence's whole loop.
        let (start_drive_time_s, step_s, cycle_lengths) =
            sample_cycle(geometry, path, options.steps_per_cycle);
        let k = cycle_lengths.len();
        let (min_length_m, _) = length_bounds(&cycle_lengths);
        let tick_map = TickMap::new(options.mapping, min_length_m)?;

        // Goals of one cycle (the cycle repeats exactly: the same numbers every cycle).
        let cycle_goals = cycle_lengths
            .iter()
            .enumerate()
            .map(|(j, row)| {
                row.iter()
                    .zip(&options.servo_ids)
                    .map(|(&length, id)| {
                        let field = format!(
                            "string length of servo ID {} at step {j} (t = {:.4} s)",
                            id.get(),
                            j as f64 * step_s
                        );
                        tick_map.position(length, &field)
                    })
                    .collect::<Result<Vec<_>, _>>()
            })
            .collect::<Result<Vec<_>, _>>()?;

        // Speeds of one cycle: from the previous step (cyclically) in one step time.
        let cycle_speeds = (0..k)
            .map(|j| {
                let previous = &cycle_goals[(j + k - 1) % k];
                cycle_goals[j]
                    .iter()
                    .zip(previous)
                    .map(|(goal, from)| command_speed(goal.abs_diff(*from), step_s, options))
                    .collect::<Result<Vec<_>, _>>()
            })
            .collect::<Result<Vec<_>, _>>()?;

        let steps = (0..k * options.cycles)
            .map(|j| {
                let time_s = j as f64 * step_s;
                let (speeds, needed): (Vec<_>, Vec<_>) =
                    cycle_speeds[j % k].iter().copied().unzip();
                ScheduleStep {
                    time_s,
                    drive_time_s: start_drive_time_s + time_s,
                    lengths_m: cycle_lengths[j % k].clone(),
                    goals: cycle_goals[j % k].clone(),
                    speeds,
                    speed_needed_units: needed,
                }
            })
            .collect();
        Ok(Self {
            options: options.clone(),
            path: path.clone(),
            tick_map,
            start_drive_time_s,
            step_s,
            steps,
        })
    }

    /// The options the schedule was built with.
    pub fn options(&self) -> &ScheduleOptions {
        &self.options
    }

    /// The servo IDs, in string order.
    pub fn servo_ids(&self) -> &[ServoId] {
        &self.options.servo_ids
    }

    /// The drive path it samples.
    pub fn path(&self) -> &DrivePath {
        &self.path
    }

    /// The length-to-ticks map, with L_min.
    pub fn tick_map(&self) -> &TickMap {
        &self.tick_map
    }

    /// Model time of step 0, t0, in s.
    pub fn start_drive_time_s(&self) -> f64 {
        self.start_drive_time_s
    }

    /// Step time dt = T / K, in s.
    pub fn step_s(&self) -> f64 {
        self.step_s
    }

    /// The period the steps repeat with, in s: the drive period T, or a face sequence's loop of
    /// N m drive periods.
    pub fn period_s(&self) -> f64 {
        self.path.loop_period_s()
    }

    /// Steps in one repeat of the schedule: K, or K N m for a face sequence.
    pub fn steps_per_loop(&self) -> usize {
        self.options.steps_per_cycle * self.path.loop_cycles()
    }

    /// Steps per cycle K.
    pub fn steps_per_cycle(&self) -> usize {
        self.options.steps_per_cycle
    }

    /// The steps, K C of them (K N m C for a face sequence).
    pub fn steps(&self) -> &[ScheduleStep] {
        &self.steps
    }

    /// Number of servos.
    pub fn servo_count(&self) -> usize {
        self.options.servo_ids.len()
    }

    /// `(id, goal, speed)` of every servo at step `j`: one SYNC_WRITE's worth.
    pub fn commands(&self, j: usize) -> Vec<(ServoId, Ticks, SpeedUnits)> {
        let step = &self.steps[j];
        self.options
            .servo_ids
            .iter()
            .zip(step.goals.iter().zip(&step.speeds))
            .map(|(&id, (&goal, &speed))| (id, goal, speed))
            .collect()
    }
}

fn validate_options(
    geometry: &StringGeometry,
    path: &DrivePath,
    options: &ScheduleOptions,
) -> Result<(), HardwareError> {
    // Real upper bounds, checked before anything is allocated: a schedule of MAX_TOTAL_STEPS
    // steps of 12 servos holds about 30 MB.
    if !(2..=MAX_STEPS_PER_CYCLE).contains(&options.steps_per_cycle) {
        return Err(HardwareError::out_of_range(
            "steps_per_cycle",
            options.steps_per_cycle as f64,
            2.0,
            MAX_STEPS_PER_CYCLE as f64,
            "steps",
        ));
    }
    if !(1..=MAX_CYCLES).contains(&options.cycles) {
        return Err(HardwareError::out_of_range(
            "cycles",
            options.cycles as f64,
            1.0,
            MAX_CYCLES as f64,
            "cycles",
        ));
    }
    let total = options.steps_per_cycle * path.loop_cycles() * options.cycles;
    if total > MAX_TOTAL_STEPS {
        return Err(HardwareError::out_of_range(
            if path.loop_cycles() > 1 {
                "steps_per_cycle x loop cycles x cycles"
            } else {
                "steps_per_cycle x cycles"
            },
            total as f64,
            2.0,
            MAX_TOTAL_STEPS as f64,
            "steps",
        ));
    }
    let ids = &options.servo_ids;
    if ids.len() != geometry.string_count() {
        return Err(HardwareError::InvalidSchedule {
            reason: format!(
                "{} servo IDs for {} strings: give one ID per string",
                ids.len(),
                geometry.string_count()
            ),
        });
    }
    for (index, id) in ids.iter().enumerate() {
        if id.is_broadcast() {
            return Err(HardwareError::InvalidSchedule {
                reason: "the broadcast ID 0xFE cannot drive a string".into(),
            });
        }
        if ids[..index].contains(id) {
            return Err(HardwareError::InvalidSchedule {
                reason: format!("servo ID {id} is listed twice"),
            });
        }
    }
    Ok(())
}

/// The Moving Speed register for a move of `distance_ticks` in `step_s`, and the unrounded need.
fn command_speed(
    distance_ticks: u16,
    step_s: f64,
    options: &ScheduleOptions,
) -> Result<(SpeedUnits, f64), HardwareError> {
    let needed = SPEED_UNITS_PER_TICK_PER_S * f64::from(distance_ticks) / step_s;
    let register = match options.speed_command {
        SpeedCommand::NoSpeedControl => SpeedUnits::no_speed_control(),
        // Beyond the register: command the fastest value; the need stays on record and the step
        // is infeasible (the usable ceiling is at most the register's 1023 units).
        SpeedCommand::Synchronised if needed > f64::from(SPEED_UNITS_MAX) => SpeedUnits::MAX,
        SpeedCommand::Synchronised => SpeedUnits::for_move(distance_ticks, step_s)?,
    };
    Ok((register, needed))
}

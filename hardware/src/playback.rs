//! Servo playback: the string lengths a schedule really produces when AX-12+ servos execute it.
//!
//! This file owns the servo execution model of the closed-loop check. The controller sends
//! command `m = 0, 1, 2, ...` (step `m mod N` of the schedule, looping) at model time
//! `t_m = t0 + (m - 1) dt`, one step time before its step time. Each servo then turns its horn
//! from wherever it is toward the new goal `g` at its Moving Speed, limited by the ceiling:
//!
//! ```text
//! rate   = min(u, u_max) / K_u          [ticks/s]  (u = 0, no speed control: u_max)
//! p(tau) = p_m + sign(g - p_m) min(|g - p_m|, rate tau),   tau = t - t_m in [0, dt)
//! ```
//!
//! and holds there once it arrives; a servo that has not arrived when the next command comes
//! starts the next move from where it is (the lag accumulates, as on the prototype). The horn
//! position the string sees is quantised to whole ticks, `round(p)`, and becomes an
//! anchor-to-exit distance through the schedule's inverse map, `D = L_min + (1023 - p) m/tick`.
//! The model's servo-set string length is that minus the spring's rest length and pretension
//! stretch, `L = D - L_s0 - T0 / k_s` ([`polyroll_model::suspension`]).
//!
//! Before the first command the strings follow the drive exactly, as in the model: the first
//! command goes out at `t0 - dt >= ` the drive's start, when the exact path is at step `K - 1`'s
//! pose, so the servos take over from where the ideal strings are (unquantised) and a
//! comparison with the ideal run sees only what the servos change. Bus time (0.7 ms per packet)
//! and the servo's acceleration and compliance are not modelled.

use polyroll_model::Robot;
use polyroll_model::suspension::{StringLengths, Suspension};

use crate::drive_path::DrivePath;
use crate::error::{HardwareError, check_finite, check_positive};
use crate::feasibility::usable_ceiling_units;
use crate::kinematics::StringGeometry;
use crate::mapping::TickMap;
use crate::schedule::Schedule;
use crate::units::SPEED_UNITS_PER_TICK_PER_S;

/// A schedule as the servos execute it, over a finite horizon.
#[derive(Debug, Clone)]
pub struct ServoPlayback {
    servo_count: usize,
    step_count: usize,
    step_s: f64,
    first_command_s: f64,
    geometry: StringGeometry,
    path: DrivePath,
    tick_map: TickMap,
    string_offset_m: f64,
    /// Goal of step j, servo i, at `j * servo_count + i`, in ticks.
    goals: Vec<f64>,
    /// Horn rate toward the goal of step j, servo i, in ticks/s.
    rates: Vec<f64>,
    /// Horn position when command m arrives, servo i, at `m * servo_count + i`, in ticks
    /// (unquantised); the first row is the exact pose of step K - 1.
    command_start: Vec<f64>,
}

impl ServoPlayback {
    /// Plays `schedule` (built for `geometry`'s strings) from model time `t0 - dt` until
    /// `horizon_s` (s, > t0 - dt; later times continue the last command). `string_offset_m` =
    /// `L_s0 + T0 / k_s` (m, finite) turns anchor-to-exit distances into the model's string
    /// lengths.
    pub fn new(
        schedule: &Schedule,
        geometry: &StringGeometry,
        string_offset_m: f64,
        horizon_s: f64,
    ) -> Result<Self, HardwareError> {
        if geometry.string_count() != schedule.servo_count() {
            return Err(HardwareError::InvalidSchedule {
                reason: format!(
                    "the schedule drives {} servos, the geometry has {} strings",
                    schedule.servo_count(),
                    geometry.string_count()
                ),
            });
        }
        check_finite("string_offset_m", string_offset_m, "m")?;
        let first_command_s = schedule.start_drive_time_s() - schedule.step_s();
        check_positive(
            "playback horizon after the first command",
            horizon_s - first_command_s,
            "s",
        )?;
        let servo_count = schedule.servo_count();
        let steps = schedule.steps();
        let ceiling = usable_ceiling_units(&schedule.options().servo);
        let goals: Vec<f64> = steps
            .iter()
            .flat_map(|s| s.goals.iter().map(|g| f64::from(g.get())))
            .collect();
        let rates: Vec<f64> = steps
            .iter()
            .flat_map(|s| {
                s.speeds.iter().map(|u| {
                    let units = if u.is_no_speed_control() {
                        ceiling
                    } else {
                        f64::from(u.get()).min(ceiling)
                    };
                    units / SPEED_UNITS_PER_TICK_PER_S
                })
            })
            .collect();
        let mut playback = Self {
            servo_count,
            step_count: steps.len(),
            step_s: schedule.step_s(),
            first_command_s,
            geometry: geometry.clone(),
            path: schedule.path().clone(),
            tick_map: *schedule.tick_map(),
            string_offset_m,
            goals,
            rates,
            command_start: Vec::new(),
        };
        // Integrate the commands to the horizon: command m starts where m - 1 left off.
        let commands = ((horizon_s - first_command_s) / playback.step_s).ceil() as usize + 1;
        // Command 0 finds the strings at step K - 1's exact (unquantised) pose.
        // (The last step of the loop: K - 1, or K N m - 1 for a face sequence.)
        let k = schedule.steps_per_loop();
        let mut position: Vec<f64> = steps[k - 1]
            .lengths_m
            .iter()
            .map(|&d| playback.tick_map.position_ticks_f64(d))
            .collect();
        playback.command_start.reserve(commands * servo_count);
        for m in 0..commands {
            playback.command_start.extend_from_slice(&position);
            for (i, p) in position.iter_mut().enumerate() {
                *p = playback.advance(m, i, *p, playback.step_s);
            }
        }
        Ok(playback)
    }

    /// Plays `schedule` on `robot`'s strings (`mass.suspension = "strings"`) for its configured
    /// duration.
    pub fn for_robot(schedule: &Schedule, robot: &Robot) -> Result<Self, HardwareError> {
        let offset = string_offset_m(robot)?;
        let geometry = StringGeometry::from_robot(robot)?;
        Self::new(schedule, &geometry, offset, robot.config.sim.duration)
    }

    /// Horn position of servo `i` `tau` seconds (0..=dt) into command `m`, from `start` ticks.
    fn advance(&self, m: usize, i: usize, start: f64, tau: f64) -> f64 {
        let step = m % self.step_count;
        let goal = self.goals[step * self.servo_count + i];
        let travel = self.rates[step * self.servo_count + i] * tau;
        let gap = goal - start;
        if gap.abs() <= travel {
            goal
        } else {
            start + travel.copysign(gap)
        }
    }

    /// True before the first command, while the strings follow the drive exactly.
    pub fn before_first_command(&self, t: f64) -> bool {
        t < self.first_command_s
    }

    /// Model time of the first command, `t0 - dt`, in s.
    pub fn first_command_s(&self) -> f64 {
        self.first_command_s
    }

    /// Unquantised horn positions at model time `t` (s), in ticks, into `out` (one per servo);
    /// before the first command, the positions of the exact lengths.
    pub fn positions_ticks(&self, t: f64, out: &mut [f64]) {
        debug_assert_eq!(out.len(), self.servo_count);
        let since = t - self.first_command_s;
        if since < 0.0 {
            self.path.string_distances_m(&self.geometry, t, out);
            for p in out.iter_mut() {
                *p = self.tick_map.position_ticks_f64(*p);
            }
            return;
        }
        let commands = self.command_start.len() / self.servo_count;
        let m = ((since / self.step_s).floor() as usize).min(commands - 1);
        let tau = since - m as f64 * self.step_s;
        let row = &self.command_start[m * self.servo_count..(m + 1) * self.servo_count];
        for (i, (p, &start)) in out.iter_mut().zip(row).enumerate() {
            *p = self.advance(m, i, start, tau);
        }
    }

    /// Anchor-to-exit distances D_i at model time `t` (s), in m, into `out`: from the quantised
    /// horn positions, or before the first command the exact ones.
    pub fn distances_m(&self, t: f64, out: &mut [f64]) {
        if self.before_first_command(t) {
            self.path.string_distances_m(&self.geometry, t, out);
            return;
        }
        self.positions_ticks(t, out);
        for d in out.iter_mut() {
            *d = self.tick_map.length_m(d.round());
        }
    }

    /// Number of servos.
    pub fn servo_count(&self) -> usize {
        self.servo_count
    }
}

/// `L_s0 + T0 / k_s` of `robot`'s strings (m): an anchor-to-exit distance minus it is the
/// model's servo-set string length. An error unless `mass.suspension = "strings"`.
pub fn string_offset_m(robot: &Robot) -> Result<f64, HardwareError> {
    match robot.drive.as_ref().map(|d| &d.suspension) {
        Some(Suspension::Strings {
            stiffness,
            rest_length,
            pretension,
            ..
        }) => Ok(rest_length + pretension / stiffness),
        _ => Err(HardwareError::InvalidSchedule {
            reason: "the closed loop needs mass.suspension = \"strings\"".into(),
        }),
    }
}

impl StringLengths for ServoPlayback {
    fn lengths(&self, t: f64, out: &mut [f64]) {
        self.distances_m(t, out);
        for length in out.iter_mut() {
            *length -= self.string_offset_m;
        }
    }

    /// The horns' reeling rates dL_i/dt = -(m/tick) dp_i/dt, from the unquantised horn motion
    /// (piecewise linear: a central difference of it is the horn's speed, or the mean of two
    /// across a command's end). The quantised lengths step by a tick at a time; their difference
    /// would be a spike of one tick over 2 us, which the strings' damper would turn into a
    /// tension spike no horn makes. Before the first command, the exact path's rates.
    fn rates(&self, t: f64, out: &mut [f64]) {
        let h = polyroll_model::suspension::RATE_STEP_S;
        // Scratch on the stack for up to 32 servos (no allocation in a model step).
        let (mut stack, mut heap) = ([0.0f64; 32], Vec::new());
        let before: &mut [f64] = if out.len() <= stack.len() {
            &mut stack[..out.len()]
        } else {
            heap.resize(out.len(), 0.0);
            &mut heap
        };
        if self.before_first_command(t - h) {
            // One-sided at the drive's start, where the path steps from p0 onto the ellipse (a
            // difference across it would be a rate of the step over 2 us).
            let start = self.path.start_time_s();
            let (a, b) = if t - h < start && start <= t + h {
                (start, t + h)
            } else {
                (t - h, t + h)
            };
            self.path.string_distances_m(&self.geometry, a, before);
            self.path.string_distances_m(&self.geometry, b, out);
            for (r, l) in out.iter_mut().zip(before.iter()) {
                *r = (*r - l) / (b - a);
            }
            return;
        }
        self.positions_ticks(t - h, before);
        self.positions_ticks(t + h, out);
        let per_tick = self.tick_map.mapping().metres_per_tick();
        for (r, b) in out.iter_mut().zip(before.iter()) {
            *r = -(*r - b) / (2.0 * h) * per_tick;
        }
    }
}

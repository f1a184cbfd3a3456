//! Feasibility of a schedule: can every servo make every move in its step time?
//!
//! This file owns the comparison of each move's needed speed with the servo's real ceiling (the
//! report's prototype failed here: "the motion of the servos was restricted by their speed given
//! this higher natural frequency"). The usable ceiling is
//!
//! ```text
//! u_max = min(omega_0 V / V_rated * eta / 0.111 rpm, 1023)    [speed units]
//! ```
//!
//! ([`ServoSpec::speed_ceiling_units`], at the servo's supply voltage `V` and load derating
//! `eta`, capped by the register). Step `j` is infeasible when some servo needs
//! `K_u |dp| / dt > u_max` (unrounded need, see [`crate::schedule`]). Per servo the report gives
//! the range used, the peak need and the margin `1 - peak / u_max` (negative: too slow).

use serde::Serialize;

use crate::protocol::ServoId;
use crate::schedule::Schedule;
use crate::servo::ServoSpec;
use crate::units::{DEG_PER_TICK, RPM_PER_SPEED_UNIT, SPEED_UNITS_MAX};

/// One move that the servo cannot make in time.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpeedViolation {
    /// Step index j.
    pub step: usize,
    /// Time of the step from the schedule start, in s.
    pub time_s: f64,
    /// The servo.
    pub servo_id: u8,
    /// Speed the move needs, in speed units.
    pub needed_units: f64,
    /// The usable ceiling, in speed units.
    pub ceiling_units: f64,
}

/// What one servo does over the schedule.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ServoUsage {
    /// The servo.
    pub servo_id: u8,
    /// Lowest goal, in ticks.
    pub min_ticks: u16,
    /// Highest goal, in ticks.
    pub max_ticks: u16,
    /// `max - min`, in ticks.
    pub range_ticks: u16,
    /// The range as a horn angle, in degrees.
    pub range_deg: f64,
    /// The string travel the range stands for, in m.
    pub string_travel_m: f64,
    /// Largest speed any of its moves needs, in speed units.
    pub peak_speed_needed_units: f64,
    /// The same in rpm.
    pub peak_speed_needed_rpm: f64,
    /// The usable ceiling, in speed units.
    pub speed_available_units: f64,
    /// The same in rpm.
    pub speed_available_rpm: f64,
    /// `1 - peak / available`, dimensionless: > 0 spare, < 0 too slow.
    pub margin: f64,
    /// Steps at which this servo is too slow.
    pub infeasible_steps: usize,
}

/// The feasibility report of a schedule.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Feasibility {
    /// True when every move fits under the ceiling.
    pub feasible: bool,
    /// The usable speed ceiling u_max, in speed units.
    pub speed_ceiling_units: f64,
    /// The same in rpm.
    pub speed_ceiling_rpm: f64,
    /// Supply voltage the ceiling is for, in V.
    pub supply_voltage_v: f64,
    /// Load derating the ceiling is for, dimensionless.
    pub load_derating: f64,
    /// Largest need over all steps and servos, in speed units.
    pub max_speed_units_needed: f64,
    /// Indices of the infeasible steps, ascending.
    pub infeasible_steps: Vec<usize>,
    /// Every move above the ceiling.
    pub violations: Vec<SpeedViolation>,
    /// Per servo, in string order.
    pub servos: Vec<ServoUsage>,
}

/// The usable speed ceiling of `servo`, in speed units: its real ceiling, capped at 1023.
pub fn usable_ceiling_units(servo: &ServoSpec) -> f64 {
    servo.speed_ceiling_units().min(f64::from(SPEED_UNITS_MAX))
}

impl Feasibility {
    /// Checks every move of `schedule` against its servo's ceiling.
    pub fn of(schedule: &Schedule) -> Self {
        let servo = &schedule.options().servo;
        let ceiling = usable_ceiling_units(servo);
        let metres_per_tick = schedule.tick_map().mapping().metres_per_tick();
        let mut violations = Vec::new();
        let mut infeasible_steps = Vec::new();
        for (j, step) in schedule.steps().iter().enumerate() {
            let before = violations.len();
            for (id, &needed) in schedule.servo_ids().iter().zip(&step.speed_needed_units) {
                if needed > ceiling {
                    violations.push(SpeedViolation {
                        step: j,
                        time_s: step.time_s,
                        servo_id: id.get(),
                        needed_units: needed,
                        ceiling_units: ceiling,
                    });
                }
            }
            if violations.len() > before {
                infeasible_steps.push(j);
            }
        }
        let servos = schedule
            .servo_ids()
            .iter()
            .enumerate()
            .map(|(i, id)| usage(schedule, i, *id, ceiling, metres_per_tick, &violations))
            .collect::<Vec<_>>();
        let max_needed = servos
            .iter()
            .map(|s| s.peak_speed_needed_units)
            .fold(0.0, f64::max);
        Self {
            feasible: violations.is_empty(),
            speed_ceiling_units: ceiling,
            speed_ceiling_rpm: ceiling * RPM_PER_SPEED_UNIT,
            supply_voltage_v: servo.supply_voltage_v(),
            load_derating: servo.params().load_derating,
            max_speed_units_needed: max_needed,
            infeasible_steps,
            violations,
            servos,
        }
    }
}

fn usage(
    schedule: &Schedule,
    i: usize,
    id: ServoId,
    ceiling: f64,
    metres_per_tick: f64,
    violations: &[SpeedViolation],
) -> ServoUsage {
    let goals = schedule.steps().iter().map(|s| s.goals[i].get());
    let min_ticks = goals.clone().min().unwrap_or(0);
    let max_ticks = goals.max().unwrap_or(0);
    let range_ticks = max_ticks - min_ticks;
    let peak = schedule
        .steps()
        .iter()
        .map(|s| s.speed_needed_units[i])
        .fold(0.0, f64::max);
    ServoUsage {
        servo_id: id.get(),
        min_ticks,
        max_ticks,
        range_ticks,
        range_deg: f64::from(range_ticks) * DEG_PER_TICK,
        string_travel_m: f64::from(range_ticks) * metres_per_tick,
        peak_speed_needed_units: peak,
        peak_speed_needed_rpm: peak * RPM_PER_SPEED_UNIT,
        speed_available_units: ceiling,
        speed_available_rpm: ceiling * RPM_PER_SPEED_UNIT,
        margin: 1.0 - peak / ceiling,
        infeasible_steps: violations.iter().filter(|v| v.servo_id == id.get()).count(),
    }
}

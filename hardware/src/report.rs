//! The schedule report: feasibility, sizing and the closed-loop check of one schedule, as JSON
//! and as text.
//!
//! This file owns the assembly of everything `polyroll schedule` prints, so that the command is
//! a thin shell: [`ScheduleReport::build`] runs the feasibility check ([`Feasibility::of`]), the
//! two sizing searches ([`max_feasible_amplitude`], [`pulley_radius_needed`]), the `.mtn` timing
//! and, when asked, the closed-loop rollouts ([`closed_loop_check`]); [`ScheduleReport::to_text`]
//! renders the per-servo table.

use polyroll_model::Robot;
use serde::Serialize;

use crate::closed_loop::{ClosedLoopReport, closed_loop_check};
use crate::drive_path::DrivePath;
use crate::error::HardwareError;
use crate::export_mtn::{MtnTiming, mtn_timing};
use crate::feasibility::{Feasibility, ServoUsage};
use crate::kinematics::StringGeometry;
use crate::mapping::StringMapping;
use crate::protocol::bus_time_s;
use crate::schedule::Schedule;
use crate::sizing::{Limit, max_feasible_amplitude, pulley_radius_needed, room_scale};

/// The AX-12+ default bus speed, in bit/s (1 Mbps).
pub const DEFAULT_BAUD_BPS: f64 = 1_000_000.0;

/// Everything known about one schedule (`polyroll schedule --json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScheduleReport {
    /// Number of servos.
    pub servos: usize,
    /// Number of steps (K C).
    pub steps: usize,
    /// K, steps per drive cycle.
    pub steps_per_cycle: usize,
    /// C, cycles.
    pub cycles: usize,
    /// Step time dt, in s.
    pub step_s: f64,
    /// Drive frequency, in Hz.
    pub frequency_hz: f64,
    /// Requested drive amplitude max(|r1|, |r2|), in m.
    pub amplitude_m: f64,
    /// The length-to-ticks map.
    pub mapping: StringMapping,
    /// Its effective pulley radius, in m.
    pub pulley_radius_m: f64,
    /// True when every move fits under the speed ceiling.
    pub feasible: bool,
    /// Peak torque the strings ask of a servo (largest tension x pulley radius, from the
    /// closed-loop run), in N m; None without it.
    pub torque_needed_nm: Option<f64>,
    /// The servo's stall torque at the supply, in N m: above it the schedule is infeasible.
    pub torque_ceiling_nm: f64,
    /// ROBOTIS' recommended continuous load, 1/5 of the stall torque, in N m: above it, a
    /// warning.
    pub torque_recommended_nm: f64,
    /// Largest speed any move needs, in speed units.
    pub max_speed_units_needed: f64,
    /// The usable speed ceiling, in speed units.
    pub speed_ceiling_units: f64,
    /// The ceiling in rpm.
    pub speed_ceiling_rpm: f64,
    /// Speed margin 1 - need / ceiling (0.1: 10 % of the ceiling to spare; < 0: too slow).
    pub speed_margin: f64,
    /// Torque margin 1 - torque needed / stall torque; None without the closed-loop run.
    pub torque_margin: Option<f64>,
    /// Drive cycles in one loop of the schedule: 1, or the face sequence's N m.
    pub loop_cycles: usize,
    /// Supply voltage, in V.
    pub supply_voltage_v: f64,
    /// Load derating, dimensionless.
    pub load_derating: f64,
    /// Indices of the infeasible steps.
    pub infeasible_steps: Vec<usize>,
    /// The largest feasible amplitude at the drive's frequency, in m.
    pub max_feasible_amplitude_m: f64,
    /// What limits it.
    pub amplitude_limited_by: Limit,
    /// The smallest pulley radius that makes the requested amplitude feasible, in m.
    pub pulley_radius_needed_m: f64,
    /// What fails just below it.
    pub pulley_limited_by: Limit,
    /// Closed-loop tracking RMS (see [`ClosedLoopReport`]), in m; `None` if not run.
    pub tracking_rms_m: Option<f64>,
    /// The closed-loop check, if run.
    pub closed_loop: Option<ClosedLoopReport>,
    /// Taut strings that went slack in the co-simulation (see [`crate::cosim`]); `None` if the
    /// closed loop was not run.
    pub slack_events: Option<u64>,
    /// Why the closed-loop check was not run, if it was not.
    pub closed_loop_note: Option<String>,
    /// Why the schedule is not the design's whole drive, if it is not: a drive turned by a
    /// sensed face or heading (a design without strings, whose anchors serve the kinematics;
    /// a strings design with one is refused).
    pub drive_note: Option<String>,
    /// The `.mtn` timing, if the step time fits the format.
    pub mtn: Option<MtnTiming>,
    /// Why it does not, if it does not.
    pub mtn_note: Option<String>,
    /// Time one SYNC_WRITE packet takes at 1 Mbps, in s.
    pub packet_bus_time_s: f64,
    /// Per servo, in string order.
    pub per_servo: Vec<ServoUsage>,
}

/// Whether and how to run the closed-loop check.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ClosedLoop {
    /// Run it on the robot (which must use `mass.suspension = "strings"`).
    Run,
    /// Skip it, with the reason to print.
    Skip(String),
}

impl ScheduleReport {
    /// Checks `schedule` (built from `robot`'s strings and drive) and sizes its drive and pulley;
    /// runs the closed-loop check if asked.
    pub fn build(
        robot: &Robot,
        schedule: &Schedule,
        closed_loop: &ClosedLoop,
    ) -> Result<Self, HardwareError> {
        let geometry = StringGeometry::from_robot(robot)?;
        let path = DrivePath::from_robot(robot)?;
        let feasibility = Feasibility::of(schedule);
        let options = schedule.options();
        let room_m = robot.geometry.inradius() - robot.moving_mass.map_or(0.0, |(_, r)| r);
        let amplitude =
            max_feasible_amplitude(&geometry, &path, options, room_scale(&path, room_m)?)?;
        let pulley = pulley_radius_needed(&geometry, &path, options)?;
        let (closed, note) = match closed_loop {
            ClosedLoop::Run => (Some(closed_loop_check(robot, schedule)?), None),
            ClosedLoop::Skip(reason) => (None, Some(reason.clone())),
        };
        let (mtn, mtn_note) = match mtn_timing(schedule) {
            Ok(timing) => (Some(timing), None),
            Err(err) => (None, Some(err.to_string())),
        };
        let packet_bytes = 5 * schedule.servo_count() + 8;
        let torque_needed = closed.as_ref().map(|c| c.pulley_torque_nm);
        let torque_ceiling = options.servo.stall_torque_nm();
        Ok(Self {
            servos: schedule.servo_count(),
            steps: schedule.steps().len(),
            steps_per_cycle: schedule.steps_per_cycle(),
            cycles: options.cycles,
            step_s: schedule.step_s(),
            frequency_hz: path.frequency_hz(),
            amplitude_m: path.amplitude_m(),
            mapping: options.mapping,
            pulley_radius_m: options.mapping.effective_pulley_radius_m(),
            feasible: feasibility.feasible && torque_needed.is_none_or(|t| t <= torque_ceiling),
            torque_needed_nm: torque_needed,
            torque_ceiling_nm: torque_ceiling,
            torque_recommended_nm: options.servo.recommended_max_load_nm(),
            max_speed_units_needed: feasibility.max_speed_units_needed,
            speed_ceiling_units: feasibility.speed_ceiling_units,
            speed_ceiling_rpm: feasibility.speed_ceiling_rpm,
            speed_margin: 1.0
                - feasibility.max_speed_units_needed / feasibility.speed_ceiling_units,
            torque_margin: torque_needed.map(|t| 1.0 - t / torque_ceiling),
            loop_cycles: path.loop_cycles(),
            supply_voltage_v: feasibility.supply_voltage_v,
            load_derating: feasibility.load_derating,
            infeasible_steps: feasibility.infeasible_steps,
            max_feasible_amplitude_m: amplitude.amplitude_m,
            amplitude_limited_by: amplitude.limited_by,
            pulley_radius_needed_m: pulley.radius_m,
            pulley_limited_by: pulley.limited_by,
            tracking_rms_m: closed.as_ref().map(|c| c.tracking_rms_m),
            slack_events: closed.as_ref().map(|c| c.cosim.slack_events),
            closed_loop: closed,
            closed_loop_note: note,
            drive_note: crate::design::sensed_reference(&robot.config).map(|r| {
                format!(
                    "drive.reference = {r:?}: this is the drive's loop in the frame's axes, for \
                     its kinematics and speeds; the design turns the loop by a sensed face or \
                     heading, which a fixed schedule cannot do"
                )
            }),
            mtn,
            mtn_note,
            packet_bus_time_s: bus_time_s(packet_bytes, DEFAULT_BAUD_BPS)?,
            per_servo: feasibility.servos,
        })
    }

    /// The report as text: a summary, the per-servo table, sizing and the closed-loop check.
    pub fn to_text(&self) -> String {
        let mut out = Vec::new();
        out.push(format!(
            "schedule: {} servos, {} steps ({} per cycle x {} cycles), step {:.4} s, drive \
             {:.4} Hz, amplitude {:.4} m",
            self.servos,
            self.steps,
            self.steps_per_cycle,
            self.cycles,
            self.step_s,
            self.frequency_hz,
            self.amplitude_m
        ));
        if let Some(note) = &self.drive_note {
            out.push(format!("  note: {note}"));
        }
        out.push(format!("  mapping: {}", self.mapping.describe()));
        out.push(format!(
            "  servo ceiling: {:.1} units = {:.2} rpm at {:.1} V, load derating {:.2}",
            self.speed_ceiling_units,
            self.speed_ceiling_rpm,
            self.supply_voltage_v,
            self.load_derating
        ));
        out.push(format!(
            "  {:>4} {:>6} {:>6} {:>7} {:>8} {:>9} {:>9} {:>9} {:>9} {:>8}",
            "id", "min", "max", "range", "range", "peak", "peak", "avail", "avail", "margin"
        ));
        out.push(format!(
            "  {:>4} {:>6} {:>6} {:>7} {:>8} {:>9} {:>9} {:>9} {:>9} {:>8}",
            "", "ticks", "ticks", "ticks", "deg", "units", "rpm", "units", "rpm", ""
        ));
        for s in &self.per_servo {
            out.push(format!(
                "  {:>4} {:>6} {:>6} {:>7} {:>8.1} {:>9.1} {:>9.2} {:>9.1} {:>9.2} {:>7.0}%{}",
                s.servo_id,
                s.min_ticks,
                s.max_ticks,
                s.range_ticks,
                s.range_deg,
                s.peak_speed_needed_units,
                s.peak_speed_needed_rpm,
                s.speed_available_units,
                s.speed_available_rpm,
                100.0 * s.margin,
                if s.margin < 0.0 { "  TOO SLOW" } else { "" }
            ));
        }
        if let Some(t) = self.torque_needed_nm {
            let verdict = if t > self.torque_ceiling_nm {
                "INFEASIBLE: above the stall torque"
            } else if t > self.torque_recommended_nm {
                "warning: above ROBOTIS' recommended 1/5 of the stall torque"
            } else {
                "ok"
            };
            out.push(format!(
                "torque: {t:.3} N m needed, stall {:.3} N m, recommended {:.3} N m ({verdict})",
                self.torque_ceiling_nm, self.torque_recommended_nm
            ));
        }
        let speed_ok = self.max_speed_units_needed <= self.speed_ceiling_units;
        if self.feasible {
            out.push(format!(
                "FEASIBLE: peak need {:.1} of {:.1} units ({:.1} % speed margin{})",
                self.max_speed_units_needed,
                self.speed_ceiling_units,
                100.0 * self.speed_margin,
                self.torque_margin.map_or(String::new(), |m| format!(
                    ", {:.1} % torque margin",
                    100.0 * m
                ))
            ));
        } else if speed_ok {
            out.push(format!(
                "INFEASIBLE on torque: {:.3} N m > stall {:.3} N m",
                self.torque_needed_nm.unwrap_or(f64::NAN),
                self.torque_ceiling_nm
            ));
        } else {
            let shown: Vec<String> = self
                .infeasible_steps
                .iter()
                .take(12)
                .map(usize::to_string)
                .collect();
            out.push(format!(
                "INFEASIBLE: peak need {:.1} units > ceiling {:.1} units; {} of {} steps too fast \
                 (steps {}{})",
                self.max_speed_units_needed,
                self.speed_ceiling_units,
                self.infeasible_steps.len(),
                self.steps,
                shown.join(" "),
                if self.infeasible_steps.len() > 12 {
                    " ..."
                } else {
                    ""
                }
            ));
        }
        out.push(format!(
            "  largest feasible amplitude at {:.4} Hz: {:.4} m ({:.0}% of the requested; limited \
             by {})",
            self.frequency_hz,
            self.max_feasible_amplitude_m,
            100.0 * self.max_feasible_amplitude_m / self.amplitude_m.max(f64::MIN_POSITIVE),
            limit_name(self.amplitude_limited_by)
        ));
        out.push(format!(
            "  pulley radius needed for the requested amplitude: {:.2} mm (now {:.2} mm; below \
             it: {})",
            self.pulley_radius_needed_m * 1e3,
            self.pulley_radius_m * 1e3,
            limit_name(self.pulley_limited_by)
        ));
        match (&self.mtn, &self.mtn_note) {
            (Some(m), _) => out.push(format!(
                "  .mtn: step time {:.3} s ({} x 8 ms), plays at {:.4} Hz",
                m.quantised_step_s, m.step_units, m.played_frequency_hz
            )),
            (None, Some(note)) => out.push(format!("  .mtn: not possible: {note}")),
            (None, None) => {}
        }
        out.push(format!(
            "  SYNC_WRITE: {} bytes per packet, {:.2} ms at 1 Mbps",
            5 * self.servos + 8,
            self.packet_bus_time_s * 1e3
        ));
        match (&self.closed_loop, &self.closed_loop_note) {
            (Some(c), _) => {
                out.push(format!(
                    "closed loop (window {:.2}..{:.2} s): tracking RMS {:.4} m (mean offset \
                     {:.4} m, at the drive frequency {:.4} m), phase lag {:+.3} rad ({:+.4} s), \
                     amplitude ratio {:.3}, string RMS {:.4} m",
                    c.window_s[0],
                    c.window_s[1],
                    c.tracking_rms_m,
                    c.mean_offset_m,
                    c.drive_frequency_rms_m,
                    c.phase_lag_rad,
                    c.phase_lag_s,
                    c.amplitude_ratio,
                    c.string_rms_m
                ));
                for (name, run) in [("intended", &c.intended), ("executed", &c.executed)] {
                    out.push(format!(
                        "  {name}: faces net {:+}, face changes {}, hops {}, rolls {}, max \
                         tension {:.1} N",
                        run.faces_net,
                        run.face_changes,
                        run.hops,
                        if run.rolls { "yes" } else { "no" },
                        run.max_string_tension_n
                    ));
                }
                let co = &c.cosim;
                out.push(format!(
                    "  co-simulated (servo model under the strings' load): faces net {:+}, face \
                     changes {}, rolls {}, slack events {}, stalled {} / speed-capped {} of {} \
                     servo-steps, largest goal error {:.1} ticks, largest load {:.3} N m",
                    co.outcome.faces_net,
                    co.outcome.face_changes,
                    if co.outcome.rolls { "yes" } else { "no" },
                    co.slack_events,
                    co.stalled_servo_steps,
                    co.speed_limited_servo_steps,
                    co.servo_steps,
                    co.max_goal_error_ticks,
                    co.max_load_torque_nm
                ));
                out.push(format!(
                    "  pulley torque {:.3} N m (recommended max {:.3} N m)",
                    c.pulley_torque_nm, c.recommended_torque_nm
                ));
            }
            (None, Some(note)) => out.push(format!("closed loop: not run: {note}")),
            (None, None) => {}
        }
        let mut text = out.join("\n");
        text.push('\n');
        text
    }
}

fn limit_name(limit: Limit) -> &'static str {
    match limit {
        Limit::Speed => "servo speed",
        Limit::Range => "string range of 0..1023 ticks",
        Limit::Room => "room inside the frame",
    }
}

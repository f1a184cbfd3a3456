//! The AX-12+ as it moves: a DC motor behind its 254:1 gearbox, driven by its position
//! controller, under a load torque. The first piece of the servo-in-the-loop co-simulation.
//!
//! ```text
//! supply V:        omega_0(V) = omega_0,12 V / 12     tau_s(V) = tau_s,12 V / 12   (59 rpm, 1.5 N m)
//! controller:      e = goal - theta (ticks)
//!                  |e| <= margin           u = 0
//!                  otherwise               u = sign(e) min(tau_lim, punch + (|e| - margin) / slope (tau_lim - punch))
//!                                          (punch, tau_lim as fractions of the stall torque: register / 1023)
//! motor + load:    u tau_s + tau_ext - (tau_s / omega_0) omega = 0
//!                  => omega = omega_0 (u + tau_ext / tau_s)        (the torque-speed line, scaled by u)
//! speed limit:     |omega| <= Moving Speed x 0.111 rpm   (register 0: no limit)
//! position:        theta <- theta + omega h, stopping at the goal rather than crossing it
//! ```
//!
//! The motor is quasi-static: its electrical and mechanical time constants (milliseconds, not
//! given by ROBOTIS) are shorter than the steps used, so the speed is the one at which the motor
//! torque balances the load. With `u = 1` and an opposing load tau this is the manual's line
//! omega_max(tau) = omega_0 (1 - tau / tau_s). Assumptions where the manual is silent, kept to
//! what the tests can check:
//! - the compliance slope register is the width, in ticks, of the torque ramp beyond the margin
//!   (the manual's figure draws it so; the register's 7 levels are 2 .. 128);
//! - punch and torque limit are fractions of the stall torque at the supply (register / 1023);
//! - no gearbox friction and no backlash: a load larger than the motor's torque back-drives the
//!   horn along the same line (the real 254:1 gearbox resists more).
//!
//! `tau_ext` is the load's torque on the horn, in N m, positive toward increasing ticks (a string
//! pulling the horn toward lower ticks gives a negative value).

use crate::error::HardwareError;
use crate::servo::ServoSpec;
use crate::units::{POSITION_RANGE_RAD, RPM_PER_SPEED_UNIT, TICKS_MAX};

/// Ticks per radian of the horn.
const TICKS_PER_RAD: f64 = TICKS_MAX as f64 / POSITION_RANGE_RAD;

/// The control-table fields that shape the motion (AX-12+ defaults: margin 1, slope 32, punch
/// 32, torque limit 1023, Moving Speed 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlSettings {
    /// Compliance margin, in ticks (0..=255), both directions.
    pub margin: u8,
    /// Compliance slope, in ticks (1..=254), both directions.
    pub slope: u8,
    /// Punch, 0..=1023 (fraction of the stall torque x 1023).
    pub punch: u16,
    /// Torque limit, 0..=1023.
    pub torque_limit: u16,
    /// Moving Speed, 0..=1023 (0: no speed limit).
    pub moving_speed: u16,
}

impl Default for ControlSettings {
    fn default() -> Self {
        Self {
            margin: 1,
            slope: 32,
            punch: 32,
            torque_limit: 1023,
            moving_speed: 0,
        }
    }
}

/// What one step did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoStep {
    /// The horn's speed over the step, in rad/s (positive toward increasing ticks).
    pub speed_rad_s: f64,
    /// The controller's command u, a signed fraction of the stall torque.
    pub command: f64,
    /// The Moving Speed register capped the speed.
    pub speed_limited: bool,
    /// Outside the margin, yet not moving toward the goal: the load holds or back-drives it.
    pub stalled: bool,
}

/// One servo's state and parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct ServoModel {
    spec: ServoSpec,
    settings: ControlSettings,
    theta_ticks: f64,
}

impl ServoModel {
    /// A servo of `spec` with `settings`, its horn at `ticks` (0..=1023).
    pub fn new(
        spec: ServoSpec,
        settings: ControlSettings,
        ticks: f64,
    ) -> Result<Self, HardwareError> {
        crate::error::check_range("position", ticks, 0.0, f64::from(TICKS_MAX), "ticks")?;
        if settings.slope == 0 || settings.slope == 255 {
            return Err(HardwareError::out_of_range(
                "compliance_slope",
                f64::from(settings.slope),
                1.0,
                254.0,
                "ticks",
            ));
        }
        for (name, v) in [
            ("punch", settings.punch),
            ("torque_limit", settings.torque_limit),
            ("moving_speed", settings.moving_speed),
        ] {
            crate::error::check_range(name, f64::from(v), 0.0, 1023.0, "")?;
        }
        Ok(Self {
            spec,
            settings,
            theta_ticks: ticks,
        })
    }

    /// Writes the Moving Speed register (0..=1023 units; 0: no speed limit), as each command
    /// of a schedule does.
    pub fn set_moving_speed(&mut self, units: u16) {
        self.settings.moving_speed = units.min(1023);
    }

    /// The horn's position, in ticks (continuous).
    pub fn position_ticks(&self) -> f64 {
        self.theta_ticks
    }

    /// No-load speed at the supply, in rad/s.
    pub fn no_load_speed_rad_s(&self) -> f64 {
        let p = self.spec.params();
        p.no_load_speed_rpm * p.supply_voltage_v / p.rated_voltage_v * std::f64::consts::TAU / 60.0
    }

    /// The controller's command for a position error of `error` ticks.
    pub fn command(&self, error: f64) -> f64 {
        let s = &self.settings;
        let margin = f64::from(s.margin);
        if error.abs() <= margin {
            return 0.0;
        }
        let (punch, limit) = (
            f64::from(s.punch) / 1023.0,
            f64::from(s.torque_limit) / 1023.0,
        );
        let ramp = punch.min(limit) + (error.abs() - margin) / f64::from(s.slope) * (limit - punch);
        error.signum() * ramp.clamp(0.0, limit)
    }

    /// Advances `h` seconds toward `goal` (ticks) under the load torque `tau_ext` (N m).
    pub fn step(&mut self, h: f64, goal: f64, tau_ext: f64) -> ServoStep {
        let error = goal - self.theta_ticks;
        let u = self.command(error);
        let (omega_0, tau_s) = (self.no_load_speed_rad_s(), self.spec.stall_torque_nm());
        let mut omega = omega_0 * (u + tau_ext / tau_s);
        let mut speed_limited = false;
        if self.settings.moving_speed > 0 {
            let cap =
                f64::from(self.settings.moving_speed) * RPM_PER_SPEED_UNIT * std::f64::consts::TAU
                    / 60.0;
            if omega.abs() > cap {
                omega = omega.signum() * cap;
                speed_limited = true;
            }
        }
        let mut delta = omega * h * TICKS_PER_RAD;
        // Driven toward the goal, the horn stops there instead of crossing it.
        if u != 0.0 && delta.signum() == error.signum() && delta.abs() > error.abs() {
            delta = error;
        }
        let before = self.theta_ticks;
        self.theta_ticks = (self.theta_ticks + delta).clamp(0.0, f64::from(TICKS_MAX));
        let moved = (self.theta_ticks - before) / TICKS_PER_RAD / h;
        ServoStep {
            speed_rad_s: moved,
            command: u,
            speed_limited,
            stalled: u != 0.0 && moved * error.signum() <= 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn servo(volts: f64, settings: ControlSettings) -> ServoModel {
        let spec = ServoSpec::ax12().with_supply_voltage(volts).unwrap();
        ServoModel::new(spec, settings, 100.0).unwrap()
    }

    /// The datasheet points: 59 rpm no-load and 1.5 N m stall at 12 V, scaled with the supply.
    #[test]
    fn no_load_speed_and_stall_torque_follow_the_datasheet_at_9_11_1_and_12_v() {
        for v in [9.0, 11.1, 12.0] {
            let mut s = servo(v, ControlSettings::default());
            let free = s.step(1e-3, 1000.0, 0.0).speed_rad_s;
            let rpm = free * 60.0 / std::f64::consts::TAU;
            assert!((rpm - 59.0 * v / 12.0).abs() < 1e-9, "{v} V: {rpm} rpm");
            // At the stall torque the horn stands still; just below it, it creeps forward.
            let tau_s = 1.5 * v / 12.0;
            let mut s = servo(v, ControlSettings::default());
            assert!(s.step(1e-3, 1000.0, -tau_s).speed_rad_s.abs() < 1e-12);
            assert!(s.step(1e-3, 1000.0, -0.99 * tau_s).speed_rad_s > 0.0);
        }
    }

    /// Under a constant opposing load the speed is the torque-speed line's, and the Moving
    /// Speed register caps it below that.
    #[test]
    fn a_constant_load_settles_on_the_torque_speed_line() {
        let mut s = servo(11.1, ControlSettings::default());
        let (w0, ts) = (
            59.0 * 11.1 / 12.0 * std::f64::consts::TAU / 60.0,
            1.5 * 11.1 / 12.0,
        );
        for _ in 0..100 {
            let step = s.step(1e-3, 1000.0, -0.3);
            assert!((step.speed_rad_s - w0 * (1.0 - 0.3 / ts)).abs() < 1e-9);
        }
        let capped = ControlSettings {
            moving_speed: 100,
            ..ControlSettings::default()
        };
        let mut s = servo(11.1, capped);
        let step = s.step(1e-3, 1000.0, -0.3);
        assert!(step.speed_limited);
        assert!((step.speed_rad_s - 100.0 * 0.111 * std::f64::consts::TAU / 60.0).abs() < 1e-9);
    }

    /// Inside the compliance margin a load below the punch cannot move the horn past the margin;
    /// a larger load deflects it to where the ramp's torque balances the load.
    #[test]
    fn the_compliance_margin_holds_a_load_below_the_punch() {
        let settings = ControlSettings {
            margin: 4,
            ..ControlSettings::default()
        };
        let ts = 1.5 * 11.1 / 12.0;
        let punch = 32.0 / 1023.0 * ts;
        let mut s = ServoModel::new(
            ServoSpec::ax12().with_supply_voltage(11.1).unwrap(),
            settings,
            512.0,
        )
        .unwrap();
        for _ in 0..2000 {
            s.step(1e-3, 512.0, -0.9 * punch);
        }
        assert!(
            (s.position_ticks() - 512.0).abs() <= 4.0 + 1.0,
            "{}",
            s.position_ticks()
        );
        // A load of 0.3 N m: u tau_s = 0.3 at |e| = margin + (0.3 / tau_s - punch) / (1 - punch) slope.
        let mut s = ServoModel::new(
            ServoSpec::ax12().with_supply_voltage(11.1).unwrap(),
            settings,
            512.0,
        )
        .unwrap();
        for _ in 0..5000 {
            s.step(1e-4, 512.0, -0.3);
        }
        let p = 32.0 / 1023.0;
        let want = 4.0 + (0.3 / ts - p) / (1.0 - p) * 32.0;
        assert!(
            (512.0 - s.position_ticks() - want).abs() < 0.5,
            "{} vs {want}",
            512.0 - s.position_ticks()
        );
    }

    #[test]
    fn the_horn_stops_at_its_goal_and_bad_settings_are_refused() {
        let mut s = servo(12.0, ControlSettings::default());
        for _ in 0..1000 {
            s.step(1e-2, 300.0, 0.0);
        }
        assert!((s.position_ticks() - 300.0).abs() <= 1.0);
        let spec = ServoSpec::ax12();
        let bad = ControlSettings {
            slope: 0,
            ..ControlSettings::default()
        };
        assert!(ServoModel::new(spec, bad, 0.0).is_err());
        assert!(ServoModel::new(spec, ControlSettings::default(), 2000.0).is_err());
    }
}

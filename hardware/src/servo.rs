//! `ServoSpec`: the AX-12+ servo's ratings, its supply and load, and the speed ceiling they imply.
//!
//! This file owns the question "how fast can this servo really turn?". The Moving Speed register
//! goes up to 1023 units (113.55 rpm), but the motor's no-load speed is 59 rpm at 12 V, and lower
//! at 11.1 V or under load: register values above the ceiling do not move the horn any faster.
//! The report's prototype was speed-limited exactly here ("Control" and "Results" sections).
//!
//! Construction validates once ([`ServoSpec::new`] from plain, serialisable [`ServoParams`]);
//! queries then trust the stored values.

use serde::{Deserialize, Serialize};

use crate::error::{HardwareError, check_positive, check_range};
use crate::units::{
    DEG_PER_TICK, POSITION_RANGE_DEG, RPM_PER_SPEED_UNIT, SPEED_UNITS_MAX,
    SPEED_UNITS_PER_TICK_PER_S, SpeedUnits,
};

/// Plain servo parameters, as written in a config file; validated by [`ServoSpec::new`].
///
/// `Default` is the Dynamixel AX-12+ (AX-12A) on the prototype's 3-cell 11.1 V Li-Po battery,
/// unloaded (derating 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ServoParams {
    /// Output-shaft no-load speed at `rated_voltage_v`, in rpm; > 0. AX-12+: 59 rpm.
    pub no_load_speed_rpm: f64,
    /// Output-shaft stall torque at `rated_voltage_v`, in N m; > 0. AX-12+: 1.5 N m.
    pub stall_torque_nm: f64,
    /// Voltage at which the speed and torque ratings hold, in V; > 0. AX-12+: 12 V.
    pub rated_voltage_v: f64,
    /// Lowest allowed supply voltage, in V; > 0. AX-12+: 9 V.
    pub min_supply_voltage_v: f64,
    /// Highest allowed supply voltage, in V; >= `min_supply_voltage_v`. AX-12+: 12 V.
    pub max_supply_voltage_v: f64,
    /// The supply voltage in use, in V; within `min_supply_voltage_v..=max_supply_voltage_v`.
    /// Default 11.1 V (ROBOTIS' recommendation, and the prototype's battery).
    pub supply_voltage_v: f64,
    /// Fraction of the no-load speed reachable under the servo's actual load, dimensionless;
    /// in (0, 1]. 1 means unloaded.
    pub load_derating: f64,
    /// Gear reduction, motor turns per output turn, dimensionless; > 0. AX-12+: 254.
    pub gear_ratio: f64,
}

impl Default for ServoParams {
    fn default() -> Self {
        Self {
            no_load_speed_rpm: 59.0,
            stall_torque_nm: 1.5,
            rated_voltage_v: 12.0,
            min_supply_voltage_v: 9.0,
            max_supply_voltage_v: 12.0,
            supply_voltage_v: ServoSpec::RECOMMENDED_SUPPLY_VOLTAGE_V,
            load_derating: 1.0,
            gear_ratio: 254.0,
        }
    }
}

/// A validated servo specification (see [`ServoParams`] for the meaning and unit of each value).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServoSpec {
    params: ServoParams,
}

impl ServoSpec {
    /// ROBOTIS' recommended AX-12+ supply voltage, in V.
    pub const RECOMMENDED_SUPPLY_VOLTAGE_V: f64 = 11.1;
    /// Angular range of the position register, in degrees (ticks 0..=1023).
    pub const POSITION_RANGE_DEG: f64 = POSITION_RANGE_DEG;
    /// The unreachable dead zone of the horn angle, in degrees: `300..360`.
    pub const DEAD_ZONE_DEG: (f64, f64) = (POSITION_RANGE_DEG, 360.0);
    /// ROBOTIS' advice: loads of at most this fraction of the stall torque for stable motion.
    pub const RECOMMENDED_LOAD_FRACTION: f64 = 0.2;

    /// Validates `params`; each error names the offending field, its value and its allowed range.
    pub fn new(params: ServoParams) -> Result<Self, HardwareError> {
        check_positive("no_load_speed_rpm", params.no_load_speed_rpm, "rpm")?;
        check_positive("stall_torque_nm", params.stall_torque_nm, "N m")?;
        check_positive("rated_voltage_v", params.rated_voltage_v, "V")?;
        check_positive("min_supply_voltage_v", params.min_supply_voltage_v, "V")?;
        check_positive("gear_ratio", params.gear_ratio, "")?;
        check_positive("max_supply_voltage_v", params.max_supply_voltage_v, "V")?;
        if params.max_supply_voltage_v < params.min_supply_voltage_v {
            return Err(HardwareError::invalid_value(
                "max_supply_voltage_v",
                params.max_supply_voltage_v,
                ">= min_supply_voltage_v",
                "V",
            ));
        }
        check_range(
            "supply_voltage_v",
            params.supply_voltage_v,
            params.min_supply_voltage_v,
            params.max_supply_voltage_v,
            "V",
        )?;
        if !(params.load_derating > 0.0 && params.load_derating <= 1.0) {
            return Err(HardwareError::invalid_value(
                "load_derating",
                params.load_derating,
                "in (0, 1]",
                "",
            ));
        }
        Ok(Self { params })
    }

    /// The AX-12+ at the recommended 11.1 V, unloaded (`ServoParams::default()`).
    pub fn ax12() -> Self {
        Self {
            params: ServoParams::default(),
        }
    }

    /// The servos of a hardware sweep by name, each at 11.1 V unloaded, from the ROBOTIS
    /// e-Manual's figures at 12 V (`reference/hardware.md`; verify before use):
    /// - `ax12`: AX-12+ / AX-12A, 59 rpm, 1.5 N m, 9-12 V, 254:1;
    /// - `ax18a`: AX-18A, 97 rpm, 1.8 N m, 9-12 V, 254:1 (the same protocol and 300 deg horn);
    /// - `mx28`: MX-28 with Protocol 1.0 firmware, 55 rpm, 2.5 N m, 10-14.8 V, 193:1.
    ///
    /// Assumed: the MX-28 keeps the AX's position units here (1024 ticks over 300 deg); its
    /// 4096 ticks over 360 deg would only refine the goals, while a sweep compares the speed
    /// and torque ceilings, which this spec sets.
    pub fn named(name: &str) -> Result<Self, HardwareError> {
        let base = ServoParams::default();
        let params = match name {
            "ax12" => base,
            "ax18a" => ServoParams {
                no_load_speed_rpm: 97.0,
                stall_torque_nm: 1.8,
                ..base
            },
            "mx28" => ServoParams {
                no_load_speed_rpm: 55.0,
                stall_torque_nm: 2.5,
                min_supply_voltage_v: 10.0,
                max_supply_voltage_v: 14.8,
                gear_ratio: 193.0,
                ..base
            },
            other => {
                return Err(HardwareError::InvalidSchedule {
                    reason: format!("servo {other:?}: allowed {}", Self::NAMES.join(", ")),
                });
            }
        };
        Self::new(params)
    }

    /// The names [`ServoSpec::named`] takes.
    pub const NAMES: [&'static str; 3] = ["ax12", "ax18a", "mx28"];

    /// The same servo at another supply voltage, in V (within the allowed supply range).
    pub fn with_supply_voltage(self, supply_voltage_v: f64) -> Result<Self, HardwareError> {
        Self::new(ServoParams {
            supply_voltage_v,
            ..self.params
        })
    }

    /// The same servo with another load derating factor, dimensionless, in (0, 1].
    pub fn with_load_derating(self, load_derating: f64) -> Result<Self, HardwareError> {
        Self::new(ServoParams {
            load_derating,
            ..self.params
        })
    }

    /// The validated parameters.
    pub fn params(&self) -> &ServoParams {
        &self.params
    }

    /// The supply voltage in use, in V.
    pub fn supply_voltage_v(&self) -> f64 {
        self.params.supply_voltage_v
    }

    /// Output no-load speed at `voltage_v`, in rpm: `omega_0 * V / V_rated`.
    ///
    /// This is the DC-motor approximation: a permanent-magnet DC motor's no-load speed is
    /// proportional to its terminal voltage (back-EMF = k_e * omega balances the supply), ignoring
    /// friction and the controller's drop. `voltage_v` must be within the allowed supply range.
    pub fn no_load_speed_rpm(&self, voltage_v: f64) -> Result<f64, HardwareError> {
        self.check_voltage(voltage_v)?;
        Ok(self.params.no_load_speed_rpm * voltage_v / self.params.rated_voltage_v)
    }

    /// Output speed ceiling at `voltage_v`, in rpm: the no-load speed (DC-motor approximation,
    /// linear in voltage, see [`ServoSpec::no_load_speed_rpm`]) times the load derating factor.
    /// `voltage_v` must be within the allowed supply range.
    pub fn speed_ceiling_rpm(&self, voltage_v: f64) -> Result<f64, HardwareError> {
        Ok(self.no_load_speed_rpm(voltage_v)? * self.params.load_derating)
    }

    /// The speed ceiling at the configured supply voltage and derating, in speed units (0.111 rpm
    /// each), unrounded: register values above it do not make the horn move faster.
    /// AX-12+ at 12 V, unloaded: `59 / 0.111 = 531.5` units.
    pub fn speed_ceiling_units(&self) -> f64 {
        let ceiling_rpm = self.params.no_load_speed_rpm * self.params.supply_voltage_v
            / self.params.rated_voltage_v
            * self.params.load_derating;
        ceiling_rpm / RPM_PER_SPEED_UNIT
    }

    /// The furthest the horn can travel in `duration_s` at the speed ceiling, in ticks
    /// (`ceiling_units * T / K`, unrounded). `duration_s`, in s, must be finite and > 0.
    pub fn max_travel_ticks(&self, duration_s: f64) -> Result<f64, HardwareError> {
        check_positive("move_duration_s", duration_s, "s")?;
        Ok(self.speed_ceiling_units() * duration_s / SPEED_UNITS_PER_TICK_PER_S)
    }

    /// The furthest the horn can turn in `duration_s` at the speed ceiling, in degrees.
    pub fn max_travel_deg(&self, duration_s: f64) -> Result<f64, HardwareError> {
        Ok(self.max_travel_ticks(duration_s)? * DEG_PER_TICK)
    }

    /// The Moving Speed that covers `distance_ticks` in `duration_s` (the e-Manual rule
    /// `ceil(0.4403 D / T)`, see [`SpeedUnits::for_move`]), checked against this servo's speed
    /// ceiling: a move the motor cannot make in time is an `OutOfRange` error on
    /// `moving_speed_units` whose `max` is the ceiling.
    pub fn speed_for_move(
        &self,
        distance_ticks: u16,
        duration_s: f64,
    ) -> Result<SpeedUnits, HardwareError> {
        let speed = SpeedUnits::for_move(distance_ticks, duration_s)?;
        let required_units = SPEED_UNITS_PER_TICK_PER_S * f64::from(distance_ticks) / duration_s;
        let ceiling_units = self.speed_ceiling_units().min(f64::from(SPEED_UNITS_MAX));
        if required_units > ceiling_units {
            return Err(HardwareError::out_of_range(
                "moving_speed_units",
                required_units,
                0.0,
                ceiling_units,
                "speed units",
            ));
        }
        Ok(speed)
    }

    /// Stall torque at the configured supply voltage, in N m: `tau_s * V / V_rated` (DC-motor
    /// approximation: stall current, hence torque, proportional to voltage).
    pub fn stall_torque_nm(&self) -> f64 {
        self.params.stall_torque_nm * self.params.supply_voltage_v / self.params.rated_voltage_v
    }

    /// ROBOTIS' recommended maximum steady load at the configured supply voltage, in N m:
    /// one fifth of [`ServoSpec::stall_torque_nm`].
    pub fn recommended_max_load_nm(&self) -> f64 {
        Self::RECOMMENDED_LOAD_FRACTION * self.stall_torque_nm()
    }

    /// True if a horn angle, in degrees, lies in the dead zone 300..360 deg (modulo 360 deg).
    pub fn in_dead_zone(angle_deg: f64) -> bool {
        let wrapped = angle_deg.rem_euclid(360.0);
        wrapped > Self::DEAD_ZONE_DEG.0 && wrapped < Self::DEAD_ZONE_DEG.1
    }

    fn check_voltage(&self, voltage_v: f64) -> Result<(), HardwareError> {
        check_range(
            "supply_voltage_v",
            voltage_v,
            self.params.min_supply_voltage_v,
            self.params.max_supply_voltage_v,
            "V",
        )?;
        Ok(())
    }
}

impl Default for ServoSpec {
    fn default() -> Self {
        Self::ax12()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_valid_and_ceiling_is_linear_in_voltage() {
        let spec = ServoSpec::new(ServoParams::default()).unwrap();
        assert_eq!(spec, ServoSpec::ax12());
        assert!((spec.speed_ceiling_rpm(12.0).unwrap() - 59.0).abs() < 1e-12);
        assert!((spec.speed_ceiling_rpm(9.0).unwrap() - 44.25).abs() < 1e-12);
        // 11.1 V: 59 * 11.1 / 12 = 54.575 rpm = 491.67 units.
        assert!((spec.speed_ceiling_units() - 54.575 / 0.111).abs() < 1e-9);
        assert!(spec.speed_ceiling_rpm(12.5).is_err());
        assert!(spec.speed_ceiling_rpm(8.9).is_err());
    }

    #[test]
    fn derating_scales_the_ceiling() {
        let spec = ServoSpec::ax12()
            .with_supply_voltage(12.0)
            .unwrap()
            .with_load_derating(0.5)
            .unwrap();
        assert!((spec.speed_ceiling_rpm(12.0).unwrap() - 29.5).abs() < 1e-12);
        assert!((spec.no_load_speed_rpm(12.0).unwrap() - 59.0).abs() < 1e-12);
        assert_eq!(
            ServoSpec::ax12()
                .with_load_derating(0.0)
                .unwrap_err()
                .field(),
            Some("load_derating")
        );
        assert!(ServoSpec::ax12().with_load_derating(1.01).is_err());
        assert!(ServoSpec::ax12().with_load_derating(f64::NAN).is_err());
    }

    #[test]
    fn dead_zone() {
        assert!(!ServoSpec::in_dead_zone(0.0));
        assert!(!ServoSpec::in_dead_zone(300.0));
        assert!(ServoSpec::in_dead_zone(330.0));
        assert!(ServoSpec::in_dead_zone(-10.0));
    }

    #[test]
    fn torque_advice() {
        let spec = ServoSpec::ax12().with_supply_voltage(12.0).unwrap();
        assert!((spec.stall_torque_nm() - 1.5).abs() < 1e-12);
        assert!((spec.recommended_max_load_nm() - 0.3).abs() < 1e-12);
    }
}

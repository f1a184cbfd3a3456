//! AX-12+ register units: position [`Ticks`] and [`SpeedUnits`], with checked conversions.
//!
//! This file owns the conversions between SI (or degrees / rpm at the edges) and the two AX-12+
//! registers the prototype drives: Goal Position (address 30) and Moving Speed (address 32).
//! Every conversion validates its input and returns a [`HardwareError`] naming the field, the
//! value and the allowed range: nothing is clamped.
//!
//! Facts (ROBOTIS e-Manual, AX-12A page; `docs/hardware.md`):
//! - position: 0..=1023 over 0..=300 deg, so one tick is `300/1023 = 0.29326` deg; 512 is the
//!   centre (`150 deg * 1023/300 = 511.5`, which rounds to 512). 300..360 deg is a dead zone.
//! - moving speed: 1..=1023, 0.111 rpm per unit (1023 = 113.55 rpm); 0 means "no speed control,
//!   as fast as possible" and is only produced by [`SpeedUnits::no_speed_control`].
//!
//! The speed rule (derived below at [`SPEED_UNITS_PER_TICK_PER_S`]): to cover `D` ticks in `T`
//! seconds the Moving Speed register needs `u = ceil(K * D / T)` with `K = 0.4403`.

use serde::{Deserialize, Serialize};

use crate::error::{HardwareError, check_positive, check_range};

/// Largest position register value (ticks); the smallest is 0.
pub const TICKS_MAX: u16 = 1023;

/// Angular range covered by position ticks 0..=1023, in degrees.
pub const POSITION_RANGE_DEG: f64 = 300.0;

/// Position resolution, in degrees per tick: `300 deg / 1023 ticks = 0.293255` deg/tick.
pub const DEG_PER_TICK: f64 = POSITION_RANGE_DEG / TICKS_MAX as f64;

/// Angular range covered by position ticks 0..=1023, in radians (300 deg = 5.23599 rad).
pub const POSITION_RANGE_RAD: f64 = POSITION_RANGE_DEG * std::f64::consts::PI / 180.0;

/// Largest Moving Speed register value with speed control (speed units); the smallest is 1.
pub const SPEED_UNITS_MAX: u16 = 1023;

/// Moving Speed resolution, in rpm per speed unit (e-Manual: "about 0.111 rpm").
pub const RPM_PER_SPEED_UNIT: f64 = 0.111;

/// `K`, in speed units per (tick/s): the Moving Speed that moves the horn by one tick per second.
///
/// Derivation: one tick per second is `DEG_PER_TICK` deg/s `= (300/1023)/360` rev/s
/// `= (300/1023)/360 * 60` rpm `= 0.0488759` rpm, and one speed unit is 0.111 rpm, so
///
/// `K = (300/1023) / 360 * 60 / 0.111 = 0.440323` units per tick/s,
///
/// the e-Manual's 0.4403. Hence "speed to cover D ticks in T s" is `ceil(K * D / T)`.
pub const SPEED_UNITS_PER_TICK_PER_S: f64 = DEG_PER_TICK / 360.0 * 60.0 / RPM_PER_SPEED_UNIT;

/// Converts a rotational speed from rpm to rad/s (`* 2 pi / 60`).
pub fn rpm_to_rad_per_s(rpm: f64) -> f64 {
    rpm * std::f64::consts::TAU / 60.0
}

/// Converts a rotational speed from rad/s to rpm (`* 60 / (2 pi)`).
pub fn rad_per_s_to_rpm(rad_per_s: f64) -> f64 {
    rad_per_s * 60.0 / std::f64::consts::TAU
}

/// An AX-12+ position register value (Goal or Present Position), in ticks; always in 0..=1023.
///
/// Tick `p` is the horn angle `p * 300/1023` deg, measured from the clockwise end of the 300 deg
/// range. Deserialising checks the range like [`Ticks::new`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(try_from = "u16", into = "u16")]
pub struct Ticks(u16);

impl Ticks {
    /// Tick 0 (0 deg), the clockwise end of the range.
    pub const MIN: Ticks = Ticks(0);
    /// Tick 1023 (300 deg), the counter-clockwise end of the range.
    pub const MAX: Ticks = Ticks(TICKS_MAX);
    /// Tick 512, the centre (150.15 deg; the nearest tick to 150 deg).
    pub const CENTER: Ticks = Ticks(512);

    /// A position from its raw register value, in ticks; must be in 0..=1023.
    pub fn new(raw: u16) -> Result<Self, HardwareError> {
        if raw <= TICKS_MAX {
            Ok(Self(raw))
        } else {
            Err(HardwareError::out_of_range(
                "position_ticks",
                f64::from(raw),
                0.0,
                f64::from(TICKS_MAX),
                "ticks",
            ))
        }
    }

    /// The nearest tick to a real-valued position, in ticks; `ticks` must be in 0..=1023
    /// (a fractional value such as Eq. 13's `1023 - 1023/0.09 m * (L - min L)` rounds to the
    /// nearest tick, halves away from zero).
    pub fn from_ticks_f64(ticks: f64) -> Result<Self, HardwareError> {
        check_range("position_ticks", ticks, 0.0, f64::from(TICKS_MAX), "ticks")?;
        Ok(Self::from_checked_f64(ticks))
    }

    /// The nearest tick to a horn angle, in degrees; `degrees` must be in 0..=300
    /// (300..360 deg is the servo's dead zone).
    pub fn from_degrees(degrees: f64) -> Result<Self, HardwareError> {
        check_range("position_deg", degrees, 0.0, POSITION_RANGE_DEG, "deg")?;
        // `deg * 1023 / 300` rather than `deg / DEG_PER_TICK`: exact for 150 deg (511.5, which
        // rounds to the centre 512), where dividing by the rounded step gives 511.4999...
        Ok(Self::from_checked_f64(
            degrees * f64::from(TICKS_MAX) / POSITION_RANGE_DEG,
        ))
    }

    /// The nearest tick to a horn angle, in radians; `radians` must be in 0..=5.23599 (300 deg).
    pub fn from_radians(radians: f64) -> Result<Self, HardwareError> {
        check_range("position_rad", radians, 0.0, POSITION_RANGE_RAD, "rad")?;
        Ok(Self::from_checked_f64(
            radians / POSITION_RANGE_RAD * f64::from(TICKS_MAX),
        ))
    }

    /// Rounds a value already checked to lie in 0..=1023 (up to floating-point noise far below
    /// half a tick) to the nearest tick.
    fn from_checked_f64(ticks: f64) -> Self {
        let rounded = ticks.round();
        debug_assert!((0.0..=f64::from(TICKS_MAX)).contains(&rounded));
        Self(rounded as u16)
    }

    /// The raw register value, in ticks (0..=1023).
    pub fn get(self) -> u16 {
        self.0
    }

    /// The horn angle, in degrees (0..=300).
    pub fn to_degrees(self) -> f64 {
        f64::from(self.0) * POSITION_RANGE_DEG / f64::from(TICKS_MAX)
    }

    /// The horn angle, in radians (0..=5.23599).
    pub fn to_radians(self) -> f64 {
        f64::from(self.0) / f64::from(TICKS_MAX) * POSITION_RANGE_RAD
    }

    /// The distance between two positions, in ticks (0..=1023).
    pub fn abs_diff(self, other: Ticks) -> u16 {
        self.0.abs_diff(other.0)
    }
}

impl TryFrom<u16> for Ticks {
    type Error = HardwareError;

    fn try_from(raw: u16) -> Result<Self, Self::Error> {
        Self::new(raw)
    }
}

impl From<Ticks> for u16 {
    fn from(ticks: Ticks) -> u16 {
        ticks.0
    }
}

/// An AX-12+ Moving Speed register value, in speed units of 0.111 rpm: 1..=1023, or 0 for
/// "no speed control" (only from [`SpeedUnits::no_speed_control`] or, when decoding bytes,
/// [`SpeedUnits::from_register`]).
///
/// No conversion from a speed ever yields 0: the servo would then move as fast as it can, the
/// opposite of a slow command. Deserialising accepts 1..=1023 only, like [`SpeedUnits::new`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(try_from = "u16", into = "u16")]
pub struct SpeedUnits(u16);

impl SpeedUnits {
    /// The slowest controlled speed: 1 unit = 0.111 rpm.
    pub const MIN: SpeedUnits = SpeedUnits(1);
    /// The fastest register value: 1023 units = 113.55 rpm (above the motor's no-load speed).
    pub const MAX: SpeedUnits = SpeedUnits(SPEED_UNITS_MAX);

    /// A controlled speed from its register value, in speed units; must be in 1..=1023.
    pub fn new(units: u16) -> Result<Self, HardwareError> {
        if (1..=SPEED_UNITS_MAX).contains(&units) {
            Ok(Self(units))
        } else {
            Err(HardwareError::out_of_range(
                "moving_speed_units",
                f64::from(units),
                1.0,
                f64::from(SPEED_UNITS_MAX),
                "speed units",
            ))
        }
    }

    /// Register value 0: "no speed control", the servo moves as fast as it can.
    pub fn no_speed_control() -> Self {
        Self(0)
    }

    /// Decodes a register value read from a servo or a packet, in speed units; must be in
    /// 0..=1023, where 0 decodes to [`SpeedUnits::no_speed_control`]. Not for commands: use
    /// [`SpeedUnits::new`] or the speed conversions, which never yield 0.
    pub fn from_register(units: u16) -> Result<Self, HardwareError> {
        if units == 0 {
            Ok(Self::no_speed_control())
        } else {
            Self::new(units)
        }
    }

    /// True for register value 0, "no speed control".
    pub fn is_no_speed_control(self) -> bool {
        self.0 == 0
    }

    /// The raw register value, in speed units (0..=1023).
    pub fn get(self) -> u16 {
        self.0
    }

    /// The nearest register value to a horn speed, in rpm; `rpm` must be in 0.111..=113.553
    /// (1..=1023 units).
    pub fn from_rpm(rpm: f64) -> Result<Self, HardwareError> {
        let max_rpm = f64::from(SPEED_UNITS_MAX) * RPM_PER_SPEED_UNIT;
        check_range("moving_speed_rpm", rpm, RPM_PER_SPEED_UNIT, max_rpm, "rpm")?;
        Ok(Self::from_checked_f64(rpm / RPM_PER_SPEED_UNIT))
    }

    /// The nearest register value to a horn speed, in rad/s; `rad_per_s` must be in
    /// 0.011624..=11.8913 (1..=1023 units).
    pub fn from_rad_per_s(rad_per_s: f64) -> Result<Self, HardwareError> {
        let min = rpm_to_rad_per_s(RPM_PER_SPEED_UNIT);
        let max = rpm_to_rad_per_s(f64::from(SPEED_UNITS_MAX) * RPM_PER_SPEED_UNIT);
        check_range("moving_speed_rad_per_s", rad_per_s, min, max, "rad/s")?;
        Ok(Self::from_checked_f64(
            rad_per_s_to_rpm(rad_per_s) / RPM_PER_SPEED_UNIT,
        ))
    }

    /// The slowest register value whose speed covers `distance_ticks` in `duration_s`:
    /// `u = ceil(K * D / T)` with `K` = [`SPEED_UNITS_PER_TICK_PER_S`] (the e-Manual's 0.4403).
    ///
    /// `duration_s`, in s, must be finite and > 0. For `D = 0` every speed suffices and the
    /// slowest, 1 unit, is returned (never 0, which would mean "as fast as possible"). A move
    /// that needs more than 1023 units is an error; this does not check the motor's real,
    /// lower ceiling (see `ServoSpec::speed_for_move`).
    pub fn for_move(distance_ticks: u16, duration_s: f64) -> Result<Self, HardwareError> {
        check_positive("move_duration_s", duration_s, "s")?;
        let required_units = SPEED_UNITS_PER_TICK_PER_S * f64::from(distance_ticks) / duration_s;
        check_range(
            "moving_speed_units",
            required_units,
            0.0,
            f64::from(SPEED_UNITS_MAX),
            "speed units",
        )?;
        // ceil() of a value in 0..=1023 lies in 0..=1023; only D = 0 gives 0 (see doc).
        let units = (required_units.ceil() as u16).max(1);
        Ok(Self(units))
    }

    /// Rounds a value already checked to lie in 1..=1023 to the nearest unit.
    fn from_checked_f64(units: f64) -> Self {
        let rounded = units.round();
        debug_assert!((1.0..=f64::from(SPEED_UNITS_MAX)).contains(&rounded));
        Self(rounded as u16)
    }

    /// The commanded horn speed, in rpm; `None` for "no speed control".
    pub fn to_rpm(self) -> Option<f64> {
        (!self.is_no_speed_control()).then(|| f64::from(self.0) * RPM_PER_SPEED_UNIT)
    }

    /// The commanded horn speed, in rad/s; `None` for "no speed control".
    pub fn to_rad_per_s(self) -> Option<f64> {
        self.to_rpm().map(rpm_to_rad_per_s)
    }

    /// The commanded horn speed, in ticks/s (`u / K`); `None` for "no speed control".
    pub fn to_ticks_per_s(self) -> Option<f64> {
        (!self.is_no_speed_control()).then(|| f64::from(self.0) / SPEED_UNITS_PER_TICK_PER_S)
    }
}

impl TryFrom<u16> for SpeedUnits {
    type Error = HardwareError;

    /// Same as [`SpeedUnits::new`]: 0 is rejected.
    fn try_from(units: u16) -> Result<Self, Self::Error> {
        Self::new(units)
    }
}

impl From<SpeedUnits> for u16 {
    fn from(speed: SpeedUnits) -> u16 {
        speed.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speed_rule_constant_matches_the_e_manual_to_three_digits() {
        // e-Manual: "about 0.4403".
        assert!(
            (SPEED_UNITS_PER_TICK_PER_S - 0.4403).abs() < 5e-5,
            "K = {SPEED_UNITS_PER_TICK_PER_S}"
        );
        assert_eq!(
            format!("{SPEED_UNITS_PER_TICK_PER_S:.4}"),
            "0.4403",
            "K rounds to 0.4403"
        );
    }

    #[test]
    fn centre_is_512_and_ends_are_exact() {
        assert_eq!(Ticks::from_degrees(150.0).unwrap(), Ticks::CENTER);
        assert_eq!(Ticks::from_degrees(0.0).unwrap(), Ticks::MIN);
        assert_eq!(Ticks::from_degrees(300.0).unwrap(), Ticks::MAX);
        assert_eq!(Ticks::from_radians(POSITION_RANGE_RAD).unwrap(), Ticks::MAX);
        assert!((Ticks::MAX.to_degrees() - 300.0).abs() < 1e-12);
        assert!((Ticks::MAX.to_radians() - POSITION_RANGE_RAD).abs() < 1e-12);
        assert!((DEG_PER_TICK - 0.2933).abs() < 1e-4);
    }

    #[test]
    fn speed_unit_ends() {
        assert!((SpeedUnits::MAX.to_rpm().unwrap() - 113.553).abs() < 1e-9);
        assert_eq!(SpeedUnits::from_rpm(113.553).unwrap(), SpeedUnits::MAX);
        assert_eq!(SpeedUnits::from_rpm(0.111).unwrap(), SpeedUnits::MIN);
        assert_eq!(SpeedUnits::no_speed_control().to_rpm(), None);
        assert_eq!(
            SpeedUnits::from_register(0),
            Ok(SpeedUnits::no_speed_control())
        );
        assert!(SpeedUnits::new(0).is_err());
        assert!(SpeedUnits::try_from(0).is_err());
    }
}

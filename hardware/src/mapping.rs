//! From string length to servo position: the report's Eq. 13 and a pulley of given radius.
//!
//! This file owns the map `L -> p` between an anchor-to-exit distance `L` (m, see
//! [`crate::kinematics`]) and a Goal Position `p` (ticks). Both maps take the shortest length
//! over every string and every step, `L_min`, as fully contracted, tick 1023 (report,
//! "Control": "The minimum length of all of the strings over all times was subtracted ... Thus
//! the number 1023 represented the fully contracted string while 0 represented the fully
//! extended string"):
//!
//! ```text
//! Eq. 13:  p = 1023 - (1023 / 0.09 m) (L - L_min)
//! pulley:  p = 1023 - (L - L_min) / (r_p * dtheta),   dtheta = (300 deg / 1023) in rad
//! ```
//!
//! The pulley map follows from winding: turning the horn by `theta` (rad) takes up `r_p theta`
//! of string. Eq. 13 is the pulley map with `r_p = 0.09 m / (300 deg) = 17.19 mm` (0.09 m of
//! string over the full 300 deg). A length whose position falls outside 0..=1023 (more string
//! travel than the pulley covers in 300 deg) is an error naming the length and the range, never
//! clamped.

use serde::Serialize;

use crate::error::{HardwareError, check_finite, check_positive};
use crate::units::{POSITION_RANGE_RAD, TICKS_MAX, Ticks};

/// The report's Eq. 13 scale: 0.09 m of string for the full 1023 ticks (300 deg), in m.
pub const REPORT_STRING_RANGE_M: f64 = 0.09;

/// Horn angle per tick, in rad: `(300 deg / 1023)` = 0.0051183 rad.
pub const RAD_PER_TICK: f64 = POSITION_RANGE_RAD / TICKS_MAX as f64;

/// How string length becomes position ticks.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum StringMapping {
    /// The report's Eq. 13: 0.09 m of string per 1023 ticks, exactly as printed.
    ReportEq13,
    /// A pulley of radius `radius_m` (m, finite and > 0; build with
    /// [`StringMapping::pulley`]): string taken up = `r_p * angle`.
    Pulley {
        /// Pulley radius r_p at the string, in m.
        radius_m: f64,
    },
}

impl StringMapping {
    /// A pulley of radius `radius_m`, in m; in (0, 0.5] (the design's `servos.pulley_radius`
    /// allows the same).
    pub fn pulley(radius_m: f64) -> Result<Self, HardwareError> {
        check_positive("pulley_radius_m", radius_m, "m")?;
        let max = polyroll_model::config::MAX_PULLEY_RADIUS_M;
        if radius_m > max {
            return Err(HardwareError::out_of_range(
                "pulley_radius_m",
                radius_m,
                0.0,
                max,
                "m",
            ));
        }
        Ok(Self::Pulley { radius_m })
    }

    /// String length per tick, in m/tick: 0.09 / 1023 = 8.798e-5 for Eq. 13, `r_p dtheta` for a
    /// pulley.
    pub fn metres_per_tick(&self) -> f64 {
        match self {
            Self::ReportEq13 => REPORT_STRING_RANGE_M / f64::from(TICKS_MAX),
            Self::Pulley { radius_m } => radius_m * RAD_PER_TICK,
        }
    }

    /// String travel over the full 0..=1023 ticks, in m: 0.09 for Eq. 13, `r_p * 300 deg`.
    pub fn string_range_m(&self) -> f64 {
        match self {
            Self::ReportEq13 => REPORT_STRING_RANGE_M,
            Self::Pulley { radius_m } => radius_m * POSITION_RANGE_RAD,
        }
    }

    /// The pulley radius this map stands for, in m: 0.09 m / (300 deg in rad) = 0.017189 m for
    /// Eq. 13.
    pub fn effective_pulley_radius_m(&self) -> f64 {
        match self {
            Self::ReportEq13 => REPORT_STRING_RANGE_M / POSITION_RANGE_RAD,
            Self::Pulley { radius_m } => *radius_m,
        }
    }

    /// A one-line description, e.g. `"Eq. 13 (0.09 m per 1023 ticks, r_p = 17.19 mm)"`.
    pub fn describe(&self) -> String {
        match self {
            Self::ReportEq13 => format!(
                "report Eq. 13 (0.09 m per 1023 ticks, effective r_p = {:.2} mm)",
                self.effective_pulley_radius_m() * 1e3
            ),
            Self::Pulley { radius_m } => format!(
                "pulley r_p = {:.2} mm ({:.4} m per 300 deg)",
                radius_m * 1e3,
                self.string_range_m()
            ),
        }
    }
}

/// A [`StringMapping`] with its reference `L_min`: the complete `L <-> p` map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TickMap {
    mapping: StringMapping,
    min_length_m: f64,
}

impl TickMap {
    /// The map with `min_length_m` (L_min, in m, finite) at tick 1023. A pulley radius is
    /// checked again here (finite and > 0).
    pub fn new(mapping: StringMapping, min_length_m: f64) -> Result<Self, HardwareError> {
        if let StringMapping::Pulley { radius_m } = mapping {
            check_positive("pulley_radius_m", radius_m, "m")?;
        }
        check_finite("min_length_m", min_length_m, "m")?;
        Ok(Self {
            mapping,
            min_length_m,
        })
    }

    /// The mapping.
    pub fn mapping(&self) -> StringMapping {
        self.mapping
    }

    /// L_min, the length at tick 1023, in m.
    pub fn min_length_m(&self) -> f64 {
        self.min_length_m
    }

    /// The longest length that still maps into range (tick 0), in m.
    pub fn max_length_m(&self) -> f64 {
        self.min_length_m + self.mapping.string_range_m()
    }

    /// The unrounded position of length `length_m` (m), in ticks (Eq. 13 or the pulley map;
    /// may lie outside 0..=1023).
    pub fn position_ticks_f64(&self, length_m: f64) -> f64 {
        let extension_m = length_m - self.min_length_m;
        match self.mapping {
            // Eq. 13 exactly as printed: 1023 - (1023 / 0.09 m) [L - minimum].
            StringMapping::ReportEq13 => {
                f64::from(TICKS_MAX) - f64::from(TICKS_MAX) / REPORT_STRING_RANGE_M * extension_m
            }
            StringMapping::Pulley { radius_m } => {
                f64::from(TICKS_MAX) - extension_m / (radius_m * RAD_PER_TICK)
            }
        }
    }

    /// The nearest tick to the position of `length_m` (m). A length outside
    /// `L_min..=L_min + range` is an `OutOfRange` error on `field` (in m), never clamped.
    pub fn position(&self, length_m: f64, field: &str) -> Result<Ticks, HardwareError> {
        let ticks = self.position_ticks_f64(length_m);
        // Half a tick of slack each side: those still round into 0..=1023.
        if (-0.5..1023.5).contains(&ticks) {
            Ticks::from_ticks_f64(ticks.clamp(0.0, f64::from(TICKS_MAX)))
        } else {
            Err(HardwareError::out_of_range(
                field,
                length_m,
                self.min_length_m,
                self.max_length_m(),
                "m",
            ))
        }
    }

    /// The length at position `ticks` (ticks, any real value), in m: the inverse map,
    /// `L = L_min + (1023 - p) * metres_per_tick`.
    pub fn length_m(&self, ticks: f64) -> f64 {
        self.min_length_m + (f64::from(TICKS_MAX) - ticks) * self.mapping.metres_per_tick()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq13_effective_radius() {
        let r = StringMapping::ReportEq13.effective_pulley_radius_m();
        assert!((r - 0.017188733853924696).abs() < 1e-15);
        let pulley = StringMapping::pulley(r).unwrap();
        assert!(
            (pulley.metres_per_tick() - StringMapping::ReportEq13.metres_per_tick()).abs() < 1e-18
        );
    }

    #[test]
    fn inverse_round_trips() {
        let map = TickMap::new(StringMapping::pulley(0.02).unwrap(), 0.2).unwrap();
        for p in [0.0, 1.0, 511.5, 1023.0] {
            assert!((map.position_ticks_f64(map.length_m(p)) - p).abs() < 1e-9);
        }
    }
}

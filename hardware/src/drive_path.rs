//! The drive path: where the moving mass's centre should be at each time, in frame coordinates.
//!
//! This file owns `c(t) = p0 + q(t)`, the report's Eq. 2 ellipse about its centre `p0`
//! ([`polyroll_model::drive::Ellipse`]) in the frame's body coordinates, as the model's `strings`
//! suspension uses it to set its string lengths. The schedule samples this path; the amplitude
//! search scales its radii.
//!
//! With the open-loop face sequence (`drive.reference = "sequence"`,
//! [`polyroll_model::face_sequence`]) the path is turned cycle by cycle through the faces the
//! loop assumes, `c(t) = Q_j(t) (p0 + q(t))`, and repeats after its N m drive cycles: the loop.
//!
//! Phase: `alpha(t) = w t + theta0`. Schedules start at a time where `alpha = 0 (mod 2 pi)`,
//! the end of the ellipse's first radius `r1`, so that two steps per cycle on a straight-line
//! ellipse (`r2 = 0`) are its two extremes, as in the report's prototype ("Two timesteps were
//! chosen, and the motion proceeded to oscillate between these two in a straight line").

use std::f64::consts::TAU;

use glam::DVec3;
use polyroll_model::Robot;
use polyroll_model::drive::Ellipse;
use polyroll_model::face_sequence::FaceSequence;
use polyroll_model::suspension::{Suspension, Trim};

use crate::kinematics::StringGeometry;

use crate::error::{HardwareError, check_finite, check_non_negative, check_positive};

/// The intended path of the moving mass's centre, body frame of the frame.
#[derive(Debug, Clone, PartialEq)]
pub struct DrivePath {
    centre_m: DVec3,
    ellipse: Ellipse,
    /// The open-loop face sequence, if the drive turns through one.
    sequence: Option<FaceSequence>,
    /// Per-servo trims of the strings' lengths, one per string or none
    /// (`mass.strings.trims`).
    trims: Vec<Trim>,
}

impl DrivePath {
    /// A path about `centre_m` (p0, body frame, m, finite) along `ellipse` (its `omega` in rad/s
    /// finite and > 0, its radii in m finite).
    pub fn new(centre_m: DVec3, ellipse: Ellipse) -> Result<Self, HardwareError> {
        for (axis, value) in ["x", "y", "z"].into_iter().zip(centre_m.to_array()) {
            check_finite(&format!("drive centre {axis}"), value, "m")?;
        }
        check_positive("drive omega", ellipse.omega, "rad/s")?;
        for (name, value) in [
            ("drive r1", ellipse.r1),
            ("drive r2", ellipse.r2),
            ("drive phi", ellipse.phi),
            ("drive theta0", ellipse.theta0),
            ("drive start_time", ellipse.start_time),
        ] {
            check_finite(name, value, "")?;
        }
        Ok(Self {
            centre_m,
            ellipse,
            sequence: None,
            trims: Vec::new(),
        })
    }

    /// The same path turned through the open-loop face `sequence`.
    pub fn with_sequence(self, sequence: FaceSequence) -> Self {
        Self {
            sequence: Some(sequence),
            ..self
        }
    }

    /// The drive of a robot with a moving mass: its ellipse, and its face sequence if
    /// `drive.reference = "sequence"`. (A face or heading reference is read as the frame's
    /// axes: the kinematics of a spring design; a strings design with one has no schedule,
    /// which `schedule_design` and `co_simulate` refuse.)
    pub fn from_robot(robot: &Robot) -> Result<Self, HardwareError> {
        let drive = robot
            .drive
            .as_ref()
            .ok_or_else(|| HardwareError::InvalidSchedule {
                reason: "the configuration has no [mass] and [drive]: nothing to schedule".into(),
            })?;
        let mut path = Self::new(drive.centre, drive.ellipse)?;
        if let Some(sequence) = drive
            .face_reference
            .as_ref()
            .and_then(|r| r.sequence.clone())
        {
            path = path.with_sequence(sequence);
        }
        if let Suspension::Strings { trims, .. } = &drive.suspension {
            path.trims = trims.clone();
        }
        Ok(path)
    }

    /// The anchor-to-exit distances D_i the servos set at time `t` (s), in m, into `out`: those
    /// of the mass centre's target c(t) ([`StringGeometry::lengths_m`]), plus each servo's
    /// trim a_i cos(w t + theta0 + phi_i) if the design has trims.
    pub fn string_distances_m(&self, geometry: &StringGeometry, t: f64, out: &mut [f64]) {
        geometry.lengths_m(self.mass_centre_m(t), out);
        let phase = self.ellipse.phase(t);
        for (d, trim) in out.iter_mut().zip(&self.trims) {
            *d += trim.at(phase, self.ellipse.omega).0;
        }
    }

    /// The face sequence the path turns through, if any.
    pub fn sequence(&self) -> Option<&FaceSequence> {
        self.sequence.as_ref()
    }

    /// Drive cycles before the path repeats: 1, or N m for a face sequence.
    pub fn loop_cycles(&self) -> usize {
        self.sequence.as_ref().map_or(1, FaceSequence::loop_cycles)
    }

    /// The period the path repeats with, in s: T, or N m T for a face sequence.
    pub fn loop_period_s(&self) -> f64 {
        self.period_s() * self.loop_cycles() as f64
    }

    /// Ellipse centre p0, body frame, in m.
    pub fn centre_m(&self) -> DVec3 {
        self.centre_m
    }

    /// The ellipse q(t).
    pub fn ellipse(&self) -> &Ellipse {
        &self.ellipse
    }

    /// Angular frequency w, in rad/s.
    pub fn omega_rad_per_s(&self) -> f64 {
        self.ellipse.omega
    }

    /// Drive period T = 2 pi / w, in s.
    pub fn period_s(&self) -> f64 {
        TAU / self.ellipse.omega
    }

    /// Drive frequency f = w / (2 pi), in Hz.
    pub fn frequency_hz(&self) -> f64 {
        self.ellipse.omega / TAU
    }

    /// Amplitude max(|r1|, |r2|): the largest distance of c(t) from p0, in m.
    pub fn amplitude_m(&self) -> f64 {
        self.ellipse.reach()
    }

    /// Time the drive starts, in s (the model holds the mass's target at p0 before).
    pub fn start_time_s(&self) -> f64 {
        self.ellipse.start_time
    }

    /// The mass centre's target c(t) = p0 + q(t), body frame, in m (p0 before the start time),
    /// turned by Q_j(t) for a face sequence.
    pub fn mass_centre_m(&self, t: f64) -> DVec3 {
        let c = self.centre_m + self.ellipse.offset(t);
        match &self.sequence {
            Some(s) => s.turn(t) * c,
            None => c,
        }
    }

    /// The first time at or after `after_s` (s) where the phase `w t + theta0` is a multiple of
    /// 2 pi (c(t) at the end of r1), in s.
    pub fn phase_zero_time_s(&self, after_s: f64) -> f64 {
        let omega = self.ellipse.omega;
        let cycles = ((omega * after_s + self.ellipse.theta0) / TAU).ceil();
        let t = (cycles * TAU - self.ellipse.theta0) / omega;
        // Rounding can land a hair before `after_s`; step one period on if so.
        if t < after_s { t + TAU / omega } else { t }
    }

    /// The same path with both radii multiplied by `factor` (finite, >= 0): the amplitude
    /// search's knob. Frequency, angle, phase, centre and the servos' trims are unchanged.
    pub fn scaled(&self, factor: f64) -> Result<Self, HardwareError> {
        check_non_negative("amplitude scale", factor, "")?;
        let mut ellipse = self.ellipse;
        ellipse.r1 *= factor;
        ellipse.r2 *= factor;
        Ok(Self {
            ellipse,
            ..self.clone()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path() -> DrivePath {
        DrivePath::new(
            DVec3::new(0.0, 0.0, 0.01),
            Ellipse {
                omega: 14.137166941154069,
                r1: 0.02,
                r2: 0.0,
                phi: 0.2,
                theta0: 1.5 * std::f64::consts::PI,
                heading: 0.0,
                start_time: 1.0,
            },
        )
        .unwrap()
    }

    #[test]
    fn phase_zero_is_the_end_of_r1() {
        let p = path();
        let t0 = p.phase_zero_time_s(p.start_time_s());
        assert!(t0 >= 1.0 && t0 < 1.0 + p.period_s());
        let expected = p.centre_m() + DVec3::new(0.02 * 0.2f64.cos(), 0.0, 0.02 * 0.2f64.sin());
        assert!((p.mass_centre_m(t0) - expected).length() < 1e-12);
        assert!((p.frequency_hz() - 2.25).abs() < 1e-12);
    }

    #[test]
    fn scaling_scales_the_offset() {
        let p = path();
        let s = p.scaled(0.5).unwrap();
        let t = 1.3;
        let q = p.mass_centre_m(t) - p.centre_m();
        let qs = s.mass_centre_m(t) - s.centre_m();
        assert!((qs - 0.5 * q).length() < 1e-15);
        assert!(p.scaled(-1.0).is_err());
    }
}

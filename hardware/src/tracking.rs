//! Tracking: how closely one recorded motion of the moving mass follows another.
//!
//! This file owns the comparison of two trajectories sampled at the same times (two rollouts of
//! the same robot at the same step and sample rate). Both are reduced to the moving mass
//! relative to the frame in frame coordinates, `r(t) = R_f^T (p_m - p_f)` (m), and compared over
//! a window of whole drive periods:
//!
//! ```text
//! tracking RMS     sqrt(mean_t |r_exec(t) - r_int(t)|^2)                      [m]
//! mean offset      |mean_t (r_exec(t) - r_int(t))|: the static part            [m]
//! fundamental      X = (2 / N) sum_t r(t) e^{-i w t}  (complex amplitude 3-vector at w)
//! drive-frequency  |X_exec - X_int| / sqrt(2): the RMS of the error's component at the
//!   RMS            drive frequency (no static offset, no free oscillation)     [m]
//! phase lag        -arg(sum_axes X_exec conj(X_int)), in (-pi, pi]            [rad]
//! amplitude ratio  |X_exec| / |X_int|
//! ```
//!
//! For `r_int = a cos(w t)` and `r_exec = b cos(w t - phi)` along one axis over whole periods:
//! lag `phi`, ratio `b / a`. A positive lag means the executed motion trails.
//!
//! A face sequence turns the drive's axes by Q_j(t) each cycle (`drive.reference =
//! "sequence"`), so that r(t) is periodic only over the whole loop and its component at w
//! averages out; both motions are then taken in the drive's axes, `Q_j(t)^-1 r(t)`, where they
//! are periodic at w again ([`Tracking::compare`]'s `axes`).

use glam::{DQuat, DVec3};
use polyroll_model::rollout::Sample;
use serde::Serialize;

/// The comparison of an executed motion with an intended one.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Tracking {
    /// Samples compared.
    pub samples: usize,
    /// RMS distance between the executed and intended mass positions, m.
    pub rms_m: f64,
    /// Distance between their means, m.
    pub mean_offset_m: f64,
    /// RMS of the difference's component at the drive frequency, m.
    pub drive_frequency_rms_m: f64,
    /// Phase lag of the executed motion at the drive frequency, rad, in (-pi, pi].
    pub phase_lag_rad: f64,
    /// Fundamental amplitude, executed over intended.
    pub amplitude_ratio: f64,
}

impl Tracking {
    /// Compares `executed` with `intended` (the same sample times, paired in order) over the
    /// samples with `window_s[0] <= t < window_s[1]` (s, whole periods of `omega`, rad/s), in
    /// the drive's axes `axes(t)` (frame coordinates: identity for a frame-fixed drive, Q_j(t)
    /// for a face sequence).
    pub fn compare(
        intended: &[Sample],
        executed: &[Sample],
        omega: f64,
        window_s: [f64; 2],
        axes: impl Fn(f64) -> DQuat,
    ) -> Self {
        let pairs = intended.iter().zip(executed).map(|(a, b)| {
            debug_assert!((a.t - b.t).abs() < 1e-9);
            let undo = axes(a.t).conjugate();
            (a.t, undo * mass_in_frame(a), undo * mass_in_frame(b))
        });
        Self::compare_positions(pairs, omega, window_s)
    }

    /// The same from `(t, r_int(t), r_exec(t))` triples (s, m, m).
    pub fn compare_positions(
        pairs: impl IntoIterator<Item = (f64, DVec3, DVec3)>,
        omega: f64,
        window_s: [f64; 2],
    ) -> Self {
        let (mut squared, mut count, mut offset_sum) = (0.0, 0usize, DVec3::ZERO);
        let (mut x_int, mut x_exec) = ([Complex::ZERO; 3], [Complex::ZERO; 3]);
        for (t, r_int, r_exec) in pairs
            .into_iter()
            .filter(|(t, _, _)| *t >= window_s[0] && *t < window_s[1])
        {
            squared += (r_exec - r_int).length_squared();
            offset_sum += r_exec - r_int;
            count += 1;
            let phasor = Complex::from_angle(-omega * t);
            for axis in 0..3 {
                x_int[axis] = x_int[axis] + phasor.scale(r_int[axis]);
                x_exec[axis] = x_exec[axis] + phasor.scale(r_exec[axis]);
            }
        }
        let n = count.max(1) as f64;
        let cross = (0..3).fold(Complex::ZERO, |sum, axis| {
            sum + x_exec[axis] * x_int[axis].conj()
        });
        let norm = |x: &[Complex; 3]| x.iter().map(|c| c.norm_squared()).sum::<f64>().sqrt();
        let difference =
            [0, 1, 2].map(|axis| (x_exec[axis] + x_int[axis].scale(-1.0)).scale(2.0 / n));
        Self {
            samples: count,
            rms_m: (squared / n).sqrt(),
            mean_offset_m: (offset_sum / n).length(),
            drive_frequency_rms_m: norm(&difference) / std::f64::consts::SQRT_2,
            phase_lag_rad: -cross.arg(),
            amplitude_ratio: norm(&x_exec) / norm(&x_int),
        }
    }
}

/// The moving mass relative to the frame, frame coordinates, m.
pub fn mass_in_frame(sample: &Sample) -> DVec3 {
    let [w, x, y, z] = sample.orientation;
    let orientation = DQuat::from_xyzw(x, y, z, w);
    orientation.conjugate() * (DVec3::from_array(sample.mass) - DVec3::from_array(sample.position))
}

/// A complex number, for the lock-in sums.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Complex {
    re: f64,
    im: f64,
}

impl Complex {
    const ZERO: Complex = Complex { re: 0.0, im: 0.0 };

    fn from_angle(angle: f64) -> Self {
        Self {
            re: angle.cos(),
            im: angle.sin(),
        }
    }

    fn scale(self, factor: f64) -> Self {
        Self {
            re: self.re * factor,
            im: self.im * factor,
        }
    }

    fn conj(self) -> Self {
        Self {
            re: self.re,
            im: -self.im,
        }
    }

    fn norm_squared(self) -> f64 {
        self.re * self.re + self.im * self.im
    }

    fn arg(self) -> f64 {
        self.im.atan2(self.re)
    }
}

impl std::ops::Add for Complex {
    type Output = Complex;
    fn add(self, other: Complex) -> Complex {
        Complex {
            re: self.re + other.re,
            im: self.im + other.im,
        }
    }
}

impl std::ops::Mul for Complex {
    type Output = Complex;
    fn mul(self, other: Complex) -> Complex {
        Complex {
            re: self.re * other.re - self.im * other.im,
            im: self.re * other.im + self.im * other.re,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_form_lag_ratio_and_offset() {
        // Intended: 0.02 cos(w t) along x. Executed: 0.015 cos(w t - 0.3) + 0.004 along z.
        let omega = 2.0 * std::f64::consts::PI * 1.5;
        let (lag, ratio, offset) = (0.3, 0.75, 0.004);
        let pairs = (0..4000).map(|i| {
            let t = f64::from(i) * 1e-3;
            let intended = DVec3::new(0.02 * (omega * t).cos(), 0.0, 0.0);
            let executed = DVec3::new(ratio * 0.02 * (omega * t - lag).cos(), 0.0, offset);
            (t, intended, executed)
        });
        let period = std::f64::consts::TAU / omega;
        let window = [0.5, 0.5 + 4.0 * period];
        let tracking = Tracking::compare_positions(pairs, omega, window);
        assert!((tracking.phase_lag_rad - lag).abs() < 1e-3, "{tracking:?}");
        assert!(
            (tracking.amplitude_ratio - ratio).abs() < 1e-3,
            "{tracking:?}"
        );
        assert!(
            (tracking.mean_offset_m - offset).abs() < 1e-5,
            "{tracking:?}"
        );
        // The difference at w: |0.015 e^{-0.3 i} - 0.02| / sqrt(2).
        let (re, im) = (0.015 * lag.cos() - 0.02, -0.015 * lag.sin());
        let expected = (re * re + im * im).sqrt() / std::f64::consts::SQRT_2;
        assert!(
            (tracking.drive_frequency_rms_m - expected).abs() < 1e-5,
            "{tracking:?}"
        );
        // RMS^2 = offset^2 + (drive-frequency RMS)^2 for a pure sinusoid plus a constant.
        let rms = (offset * offset + expected * expected).sqrt();
        assert!((tracking.rms_m - rms).abs() < 1e-5, "{tracking:?}");
    }
}

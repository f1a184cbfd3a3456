//! `suspension_frequency`: the natural frequency of the moving mass on its `body` spring
//! (undamped), released 1 cm from its rest point at the frame's centroid by a
//! [`step_drive`](super::scenes::step_drive), measured from the crossings of the mass's x
//! relative to the frame over about 4 periods (0.5 %):
//! - frame held: on ground with friction 2 (it neither slides nor tips): sqrt(k / m_m);
//! - frame free: on frictionless ground, the spring pulling at the centroid (no moment, so the
//!   frame slides without turning): sqrt(k (1/m_f + 1/m_m)).
//!
//! At large steps the tolerance widens by (w h)^2 / 24, the frequency error of semi-implicit
//! Euler itself (0.67 % at w = 24 rad/s and h = 1/60 s), with that reason printed.

use super::closed_form::{free_frequency, held_frequency};
use super::probe::{Probe, crossing_frequency};
use super::scenes::{self, Frame, SprungMass};
use super::{Case, Check, Family, Level, Tolerance};
use crate::error::ModelError;
use serde_json::json;
use std::f64::consts::TAU;

const FRAME: Frame = Frame::prism(8, 0.25);
const FRAME_MASS: f64 = 1.0;
const MOVING_MASS: f64 = 0.5;
const AMPLITUDE: f64 = 0.01;
const REST: f64 = 0.02;
const PERIODS: f64 = 4.25;

/// (held, stiffness N/m, quick): 12 and 24 rad/s held; 12 and 24 rad/s free.
const SPECS: [(bool, f64, bool); 4] = [
    (true, 72.0, true),
    (true, 288.0, false),
    (false, 48.0, true),
    (false, 192.0, false),
];

pub(super) const PANEL: &str = "suspension";
pub(super) const HELD: &str = "frame held: sqrt(k / m_m)";
pub(super) const FREE: &str = "frame free: sqrt(k (1/m_f + 1/m_m))";

/// The analytic curves, (label, (k, w) points) for k in [0, 320] N/m.
pub(super) fn curve(label: &str) -> Option<Vec<(f64, f64)>> {
    let f: fn(f64) -> f64 = match label {
        HELD => |k| held_frequency(k, MOVING_MASS),
        FREE => |k| free_frequency(k, FRAME_MASS, MOVING_MASS),
        _ => return None,
    };
    Some(
        (0..=40)
            .map(|i| {
                let k = 320.0 * i as f64 / 40.0;
                (k, f(k))
            })
            .collect(),
    )
}

pub(super) fn cases(level: Level) -> Result<Vec<Case>, ModelError> {
    Ok(SPECS
        .iter()
        .filter(|s| s.2 || level == Level::Full)
        .map(|&(held, k, _)| case(held, k))
        .collect())
}

/// 0.5 %; at large steps 0.5 % + (w h)^2 / 24: semi-implicit Euler's oscillator runs at
/// (2/h) asin(w h / 2) = w (1 + (w h)^2 / 24 + ...).
fn tolerance(omega: f64, dt: f64) -> Tolerance {
    let discrete = (omega * dt).powi(2) / 24.0;
    Tolerance::relative(0.005).at_large_steps(
        dt,
        0.005 + discrete,
        &format!(
            "drift-kick-drift (like semi-implicit Euler) oscillates at (2/h) asin(w h / 2), {:.2} % fast here",
            100.0 * discrete
        ),
    )
}

fn case(held: bool, stiffness: f64) -> Case {
    let (omega, mu, series) = if held {
        (held_frequency(stiffness, MOVING_MASS), 2.0, HELD)
    } else {
        (
            free_frequency(stiffness, FRAME_MASS, MOVING_MASS),
            0.0,
            FREE,
        )
    };
    let duration = REST + PERIODS * TAU / omega;
    let sprung = SprungMass {
        mass: MOVING_MASS,
        radius: 0.02,
        stiffness,
        damping: 0.0,
    };
    let config = scenes::with_mass(
        FRAME,
        FRAME_MASS,
        mu,
        sprung,
        scenes::step_drive([-AMPLITUDE, 0.0], AMPLITUDE, REST),
        duration,
    );
    let parameters = json!({
        "frame": FRAME,
        "frame_mass_kg": FRAME_MASS,
        "spring": sprung,
        "ground_friction": mu,
        "amplitude_m": AMPLITUDE,
        "release_time_s": REST,
        "measured_periods": PERIODS,
        "measured": "crossings of the mass's x relative to the frame's centroid (world x)",
    });
    let run_config = config.clone();
    Case::new(
        Family::SuspensionFrequency,
        format!("{}_k{stiffness}", if held { "held" } else { "free" }),
        parameters,
        Some(config),
        move |ctx| {
            let robot = ctx.robot(&run_config)?;
            let probe = Probe::new(&robot);
            let mut world = Probe::world(&robot)?;
            let (mut t, mut x) = (Vec::new(), Vec::new());
            for _ in 0..ctx.steps(duration) {
                ctx.step(&mut world)?;
                let s = world.state();
                if s.time > REST {
                    t.push(s.time);
                    x.push(probe.mass_relative(s).x);
                }
            }
            let measured = crossing_frequency(&t, &x).unwrap_or(f64::NAN);
            Ok(vec![
                Check::number(
                    format!(
                        "natural frequency, frame {}",
                        if held { "held" } else { "free" }
                    ),
                    "rad/s",
                    omega,
                    measured,
                    tolerance(omega, ctx.dt),
                )
                .plotted(PANEL, series, stiffness),
            ])
        },
    )
}

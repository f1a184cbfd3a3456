//! `static_tip`: the moving mass moved slowly sideways inside a frame at rest; the mass offset
//! at which a bottom-face vertex behind the front edge first lifts vs p_x* = e_x M / m_m (1 %).
//!
//! The rest point of a stiff, near-critically damped `body` spring sweeps along x from
//! 0.96 p_x* to 1.04 p_x*, crossing p_x* at 4 mm/s with zero acceleration (the mass is
//! quasi-static: its inertial moment there is below 1e-4 of the gravity moment). The measured
//! offset is the mass's own x in frame coordinates when the highest bottom-face vertex has risen
//! [`LIFT_THRESHOLD`] (1 um): after the combined centre of mass passes over E the tipping moment
//! grows linearly in time, so that lift takes about 0.03 s, i.e. an overshoot of about 0.1 mm
//! (0.1 %).

use super::probe::{LIFT_THRESHOLD, Probe};
use super::scenes::{self, Frame, SprungMass};
use super::{Case, Check, Family, Level, Tolerance};
use crate::analytic::closed_form::static_tip_limit_x;
use crate::error::ModelError;
use serde_json::json;
use std::f64::consts::PI;

/// A frame and its masses.
struct Spec {
    frame: Frame,
    frame_mass: f64,
    moving_mass: f64,
    quick: bool,
}

const SPECS: [Spec; 3] = [
    Spec {
        frame: Frame::prism(8, 0.25),
        frame_mass: 0.5,
        moving_mass: 1.5,
        quick: true,
    },
    Spec {
        frame: Frame::prism(6, 0.3),
        frame_mass: 0.4,
        moving_mass: 1.6,
        quick: false,
    },
    Spec {
        frame: Frame::Icosahedron { edge_length: 0.3 },
        frame_mass: 0.6,
        moving_mass: 1.0,
        quick: true,
    },
];

/// The sweep covers p_x* (1 +- this).
const SWEEP_HALF_RANGE: f64 = 0.04;
/// Speed of the rest point at p_x*, m/s.
const SWEEP_SPEED: f64 = 4e-3;
/// The spring's natural frequency sqrt(k / m_m), rad/s, and damping ratio.
const SPRING_OMEGA: f64 = 40.0;
const SPRING_DAMPING_RATIO: f64 = 0.7;
/// Ground friction (enough that nothing slides).
const MU: f64 = 2.0;

/// The figure's panel and curve.
pub(super) const PANEL: &str = "static_tip";
pub(super) const SERIES: &str = "p_x* / e_x = M / m_m";

pub(super) fn cases(level: Level) -> Result<Vec<Case>, ModelError> {
    SPECS
        .iter()
        .filter(|s| s.quick || level == Level::Full)
        .map(case)
        .collect()
}

fn case(spec: &Spec) -> Result<Case, ModelError> {
    let geometry = spec.frame.geometry()?;
    let (mf, mm) = (spec.frame_mass, spec.moving_mass);
    let e_x = geometry.front_edge().0;
    let p_star = static_tip_limit_x(e_x, mf, mm);
    let half = SWEEP_HALF_RANGE * p_star;
    let omega = SWEEP_SPEED / half;
    let duration = PI / omega;
    let sprung = SprungMass {
        mass: mm,
        radius: 0.02,
        stiffness: mm * SPRING_OMEGA * SPRING_OMEGA,
        damping: 2.0 * SPRING_DAMPING_RATIO * mm * SPRING_OMEGA,
    };
    let config = scenes::with_mass(
        spec.frame,
        mf,
        MU,
        sprung,
        scenes::sweep_drive([p_star, 0.0], half, omega),
        duration,
    );
    let parameters = json!({
        "frame": spec.frame,
        "frame_mass_kg": mf,
        "moving_mass_kg": mm,
        "front_edge_x_m": e_x,
        "inradius_m": geometry.inradius(),
        "ground_friction": MU,
        "spring": sprung,
        "sweep_m": [p_star - half, p_star + half],
        "sweep_speed_at_limit_m_per_s": SWEEP_SPEED,
        "lift_threshold_m": LIFT_THRESHOLD,
        "measured": "the mass's x in frame coordinates when a bottom-face vertex has lifted",
    });
    let total_ratio = (mf + mm) / mm;
    let quantity = format!(
        "mass offset p_x at which the back {} lifts",
        geometry.back_feature().name()
    );
    let run_config = config.clone();
    Ok(Case::new(
        Family::StaticTip,
        spec.frame.name(),
        parameters,
        Some(config),
        move |ctx| {
            let robot = ctx.robot(&run_config)?;
            let probe = Probe::new(&robot);
            let mut world = Probe::world(&robot)?;
            let mut at = f64::NAN;
            for _ in 0..ctx.steps(duration) {
                ctx.step(&mut world)?;
                if probe.lift(world.state()) > LIFT_THRESHOLD {
                    at = probe.mass_in_frame(world.state()).x;
                    break;
                }
            }
            let check = Check::number(quantity.clone(), "m", p_star, at, Tolerance::relative(0.01))
                .plotted_at(PANEL, SERIES, total_ratio, at / e_x);
            Ok(vec![if at.is_nan() {
                check.noted("no vertex lifted during the sweep")
            } else {
                check
            }])
        },
    ))
}

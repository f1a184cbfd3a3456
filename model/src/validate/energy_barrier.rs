//! `energy_barrier`: a uniform solid prism at rest on a face of flat ground, set turning about
//! its front edge at spin w: the smallest w that rolls it over the edge, found by bisection on
//! the rollouts, vs 1/2 I_E w*^2 = m g (R - r_i) (1 %); and, at the bracket's ends (1 % below
//! and above w*), that it rocks back and rolls over.
//!
//! A rollout "rolls over" once the face the frame rests on changes (the centroid passed over
//! the edge); it "rocks back" once its spin turns negative.

use super::bisect::{bisect, threshold_checks};
use super::closed_form::{G, RimlessWheel};
use super::probe::Probe;
use super::scenes::{self, Frame};
use super::{Case, Check, Context, Family, Level, Tolerance};
use crate::analytic::TipGeometry;
use crate::analytic::closed_form::energy_barrier;
use crate::config::Config;
use crate::error::ModelError;
use serde_json::json;

const EDGE: f64 = 0.2;
const MASS: f64 = 1.0;
const MU: f64 = 1.5;
/// Longest rollout, s (a spin within 0.1 % of w* decides in about 1 s).
const LIMIT: f64 = 4.0;
/// The bracket, in units of w*.
const BRACKET: (f64, f64) = (0.99, 1.01);

/// (sides, quick).
const SPECS: [(usize, bool); 5] = [(4, false), (5, false), (6, true), (8, false), (10, false)];

pub(super) const PANEL: &str = "energy_barrier";
pub(super) const SERIES: &str = "w* = sqrt(2 m g (R - r_i) / I_E)";

fn wheel(sides: usize) -> RimlessWheel {
    RimlessWheel {
        sides,
        edge_length: EDGE,
    }
}

/// w* of the n-gon from the closed-form geometry (R, r_i of the regular polygon), rad/s.
fn roll_over_spin(sides: usize) -> Result<f64, ModelError> {
    let w = wheel(sides);
    let tip = TipGeometry::new(EDGE / 2.0, -EDGE / 2.0, w.inradius(), w.spoke())?;
    Ok(w.roll_over_spin(MASS, energy_barrier(&tip, MASS, G)))
}

/// w*(n), n = 4..=12 (a triangle set turning fast enough lifts off its edge).
pub(super) fn curve() -> Vec<(f64, f64)> {
    (4..=12)
        .filter_map(|n| roll_over_spin(n).ok().map(|w| (n as f64, w)))
        .collect()
}

pub(super) fn cases(level: Level) -> Result<Vec<Case>, ModelError> {
    SPECS
        .iter()
        .filter(|(_, quick)| *quick || level == Level::Full)
        .map(|&(sides, _)| case(sides))
        .collect()
}

fn config(sides: usize, w0: f64) -> Result<Config, ModelError> {
    let frame = Frame::prism(sides, EDGE);
    let mut c = scenes::passive(frame, MASS, 0.0, MU, LIMIT);
    scenes::set_pivoting(&mut c, &frame.geometry()?, w0);
    Ok(c)
}

/// Whether the prism set turning at `w0` rolls over its front edge.
fn rolls_over(ctx: &mut Context, sides: usize, w0: f64) -> Result<bool, ModelError> {
    let robot = ctx.robot(&config(sides, w0)?)?;
    let probe = Probe::new(&robot);
    let mut world = Probe::world(&robot)?;
    let bottom = robot.geometry.bottom_face();
    for _ in 0..ctx.steps(LIMIT) {
        ctx.step(&mut world)?;
        let s = world.state();
        if robot
            .geometry
            .face_index(s.bodies[robot.frame.0].orientation, robot.ground_normal)
            != bottom
        {
            return Ok(true);
        }
        if probe.spin(s) < 0.0 {
            return Ok(false);
        }
    }
    Ok(false)
}

fn case(sides: usize) -> Result<Case, ModelError> {
    let w = wheel(sides);
    let w_star = roll_over_spin(sides)?;
    let parameters = json!({
        "frame": Frame::prism(sides, EDGE),
        "mass_kg": MASS,
        "friction": MU,
        "circumradius_m": w.spoke(),
        "inradius_m": w.inradius(),
        "edge_inertia_kg_m2": MASS * w.edge_inertia_per_mass(),
        "barrier_j": 0.5 * MASS * w.edge_inertia_per_mass() * w_star * w_star,
        "bracket_rad_per_s": [BRACKET.0 * w_star, BRACKET.1 * w_star],
        "varies": "the spin w about the front edge: sim.initial_angular_velocity[1] = w, \
                   sim.initial_velocity = w (r_i, 0, e_x)",
    });
    Ok(Case::new(
        Family::EnergyBarrier,
        Frame::prism(sides, EDGE).name(),
        parameters,
        Some(config(sides, w_star)?),
        move |ctx| {
            let steps = match ctx.level {
                Level::Quick => 5,
                Level::Full => 7,
            };
            let b = bisect(BRACKET.0 * w_star, BRACKET.1 * w_star, steps, |w0| {
                rolls_over(ctx, sides, w0)
            })?;
            let number = Check::number(
                "smallest spin about the edge that rolls it over",
                "rad/s",
                w_star,
                b.estimate.unwrap_or(f64::NAN),
                Tolerance::relative(0.01),
            )
            .plotted(PANEL, SERIES, sides as f64);
            Ok(threshold_checks(
                &b,
                number,
                ("rocks back", "rolls over"),
                (
                    format!("outcome at {} w*", BRACKET.0),
                    format!("outcome at {} w*", BRACKET.1),
                ),
            ))
        },
    ))
}

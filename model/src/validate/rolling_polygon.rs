//! `rolling_polygon`: passive uniform solid prisms (n = 6, 8, 10, 12) rolling down slopes
//! across the rimless wheel's valid window, from 0.5 deg above the smallest slope with a
//! steady cycle to where the stance normal force would vanish (friction 1.2 covers stance and
//! impact).
//!
//! - Steady speed along the slope vs v = l / T (1 % at 1 ms, 2 % at larger steps). Each
//!   rollout starts at rest on a face with a push that just vaults the first edge: a spin
//!   about the front edge 2 % above the one whose energy lifts the centroid over it,
//!   1/2 I_E w^2 = m g R (1 - cos(alpha - gamma)). The speed is the mean over 20 face changes
//!   after the approach to the cycle has settled (it is geometric, ratio eta^2 per face: the
//!   settling faces bring it within 0.1 %).
//! - Impact ratio eta = w+ / w- (0.5 %): measured at each localised impact as
//!   sqrt(T+ / T-), T the kinetic energy just before and after (for a body turning about an
//!   edge T = 1/2 I_E w^2); with an engine that does not localise impacts, from the spin at the
//!   ends of the steps whose normal impulse exceeds twice the weight's, 2 m g h.
//! - The smallest slope for continuous rolling, by bisection on the slope (3 %): each rollout
//!   starts at the post-impact spin of the steady cycle at the bracket's upper end and "keeps
//!   rolling" if it completes enough face changes without ever turning back; and the
//!   outcomes 0.5 deg below (stops) and above (keeps rolling) the closed form, which an engine
//!   that loses or gains energy fails.

use super::bisect::{bisect, threshold_checks};
use super::closed_form::{G, RimlessWheel};
use super::probe::Probe;
use super::scenes::{self, Frame};
use super::{Case, Check, Context, Family, Level, Tolerance};
use crate::error::ModelError;
use serde_json::json;

const EDGE: f64 = 0.2;
const MASS: f64 = 1.0;
const MU: f64 = 1.2;

/// Sides of the steady-speed and minimum-slope cases, and whether the quick level runs them.
const SIDES: [(usize, bool); 4] = [(6, false), (8, true), (10, false), (12, false)];

/// Steady-speed slopes of an n-gon, deg: 0.5 above the smallest slope with a cycle, the middle
/// of the window, and 0.5 below the largest slope without a hop (the quick level runs the
/// middle one).
fn speed_slopes(sides: usize) -> [f64; 3] {
    let w = wheel(sides);
    let (lo, hi) = (
        w.min_slope().to_degrees() + 0.5,
        w.max_slope_without_hop().to_degrees() - 0.5,
    );
    let round = |x: f64| (x * 100.0).round() / 100.0;
    [round(lo), round(0.5 * (lo + hi)), round(hi)]
}

/// Relative tolerance of the steady speed at step `dt`: 1 % at 1 ms and below, 2 % above.
fn speed_tolerance(dt: f64) -> f64 {
    if dt <= 1.0001e-3 { 0.01 } else { 0.02 }
}

/// The minimum-slope bracket: the closed form +- this, deg (below: at most half the closed
/// form, so the slope stays downhill).
const BRACKET_DEG: f64 = 0.5;

pub(super) const SPEED_PANEL: &str = "rolling_speed";
pub(super) const ETA_PANEL: &str = "rolling_eta";
pub(super) const ETA_SERIES: &str = "eta = (I_c + m R^2 cos 2 alpha) / I_E";
pub(super) const MIN_SLOPE_PANEL: &str = "rolling_min_slope";
pub(super) const MIN_SLOPE_SERIES: &str = "smallest slope with a steady cycle";

fn wheel(sides: usize) -> RimlessWheel {
    RimlessWheel {
        sides,
        edge_length: EDGE,
    }
}

/// The speed curve label of the n-gon.
fn speed_series(sides: usize) -> String {
    format!("n = {sides}")
}

/// The analytic steady speed vs slope (deg) over the valid window, for `label`.
pub(super) fn speed_curve(label: &str) -> Option<Vec<(f64, f64)>> {
    let &(sides, _) = SIDES.iter().find(|s| speed_series(s.0) == label)?;
    let w = wheel(sides);
    let (lo, hi) = (
        w.min_slope().to_degrees() + 0.05,
        w.max_slope_without_hop().to_degrees().min(25.0),
    );
    Some(
        (0..=40)
            .filter_map(|i| {
                let s = lo + (hi - lo) * i as f64 / 40.0;
                w.steady_cycle(s.to_radians()).map(|c| (s, c.speed))
            })
            .collect(),
    )
}

/// eta(n), n = 4..=12.
pub(super) fn eta_curve() -> Vec<(f64, f64)> {
    (4..=12)
        .map(|n| (n as f64, wheel(n).impact_ratio()))
        .collect()
}

/// The smallest slope (deg) vs n, n = 6..=12.
pub(super) fn min_slope_curve() -> Vec<(f64, f64)> {
    (6..=12)
        .map(|n| (n as f64, wheel(n).min_slope().to_degrees()))
        .collect()
}

pub(super) fn cases(level: Level) -> Result<Vec<Case>, ModelError> {
    let mut out = Vec::new();
    for &(sides, quick) in &SIDES {
        for (k, slope) in speed_slopes(sides).into_iter().enumerate() {
            if (quick && k == 1) || level == Level::Full {
                out.push(speed_case(sides, slope)?);
            }
        }
    }
    for &(sides, quick) in &SIDES {
        if quick || level == Level::Full {
            out.push(min_slope_case(sides)?);
        }
    }
    Ok(out)
}

fn config(
    sides: usize,
    slope_deg: f64,
    w0: f64,
    duration: f64,
) -> Result<crate::Config, ModelError> {
    let frame = Frame::prism(sides, EDGE);
    let mut c = scenes::passive(frame, MASS, slope_deg, MU, duration);
    scenes::set_pivoting(&mut c, &frame.geometry()?, w0);
    Ok(c)
}

/// What a rolling rollout recorded: face changes (time s, position along the slope m) and
/// impact ratios w+/w- in the order of the impacts.
struct Rolling {
    changes: Vec<(f64, f64)>,
    impacts: Vec<f64>,
    turned_back: bool,
}

/// Rolls `config` until `faces` face changes, a turn back (spin < 0), or `limit` s.
fn roll(
    ctx: &mut Context,
    config: &crate::Config,
    faces: usize,
    limit: f64,
) -> Result<Rolling, ModelError> {
    let robot = ctx.robot(config)?;
    let probe = Probe::new(&robot);
    let mut world = Probe::world(&robot)?;
    let weight_impulse = MASS * G * ctx.dt;
    let mut face = robot.geometry.bottom_face();
    let mut out = Rolling {
        changes: Vec::new(),
        impacts: Vec::new(),
        turned_back: false,
    };
    let (mut spin_before, mut in_impact) = (probe.spin(world.state()), false);
    let mut spin_prev = spin_before;
    while out.changes.len() < faces && world.state().time < limit {
        let stats = ctx.step(&mut world)?;
        let s = world.state();
        let spin = probe.spin(s);
        if stats.impacts > 0 {
            // Localised: the kinetic energy just before and after, T = 1/2 I_E w^2.
            let [before, after] = stats.impact_kinetic;
            out.impacts.push((after / before).sqrt());
        } else {
            // Not localised (an engine without it): the spin at the ends of the impulsive
            // steps.
            let impulsive = world.step_normal_impulse() > 2.0 * weight_impulse;
            if impulsive && !in_impact {
                spin_before = spin_prev;
            }
            if !impulsive && in_impact {
                out.impacts.push(spin_prev / spin_before);
            }
            in_impact = impulsive;
        }
        spin_prev = spin;
        if spin < 0.0 {
            out.turned_back = true;
            break;
        }
        let f = robot
            .geometry
            .face_index(s.bodies[robot.frame.0].orientation, robot.ground_normal);
        if f != face {
            face = f;
            out.changes.push((s.time, probe.along_slope(s).0));
        }
    }
    Ok(out)
}

/// The spin about the front edge that lifts the centroid over it with 2 % to spare, rad/s:
/// 1/2 I_E w^2 = m g R (1 - cos(alpha - gamma)) on slope `gamma` (rad).
fn vaulting_spin(w: &RimlessWheel, gamma: f64) -> f64 {
    let barrier = MASS * G * w.spoke() * (1.0 - (w.alpha() - gamma).cos());
    1.02 * w.roll_over_spin(MASS, barrier)
}

/// Faces for the approach to the steady cycle (geometric, ratio eta^2 per face, in w^2) to
/// come within 0.1 % of the speed from a start at rest: eta^(2k) <= 2e-3, at least 4.
fn settling_faces(w: &RimlessWheel) -> usize {
    let eta2 = w.impact_ratio().powi(2);
    ((2e-3f64).ln() / eta2.ln()).ceil().max(4.0) as usize
}

fn speed_case(sides: usize, slope_deg: f64) -> Result<Case, ModelError> {
    let w = wheel(sides);
    let gamma = slope_deg.to_radians();
    let cycle = w.steady_cycle(gamma).ok_or_else(|| {
        ModelError::Inconsistent(format!(
            "no steady cycle for n = {sides} at {slope_deg} deg"
        ))
    })?;
    let eta = w.impact_ratio();
    let w0 = vaulting_spin(&w, gamma);
    let (settle, measure) = (settling_faces(&w), 20);
    // The first faces are slower than the cycle's: allow three periods a face, plus a second.
    let limit = 3.0 * (settle + measure) as f64 * cycle.period + 1.0;
    let c = config(sides, slope_deg, w0, limit)?;
    let parameters = json!({
        "frame": Frame::prism(sides, EDGE),
        "mass_kg": MASS,
        "slope_deg": slope_deg,
        "friction": MU,
        "initial_spin_rad_per_s": w0,
        "steady_w_before_rad_per_s": cycle.w_before,
        "steady_w_after_rad_per_s": cycle.w_after,
        "step_period_s": cycle.period,
        "settling_faces": settle,
        "measured_faces": measure,
        "valid_slopes_deg": [w.min_slope().to_degrees(), w.max_slope_without_hop().to_degrees()],
        "measured": "from rest with a push 2 % above the one that vaults the first edge: mean \
                     speed over the measured faces after the settling ones; w+/w- at each \
                     impact after them",
    });
    let run_config = c.clone();
    Ok(Case::new(
        Family::RollingPolygon,
        format!("n{sides}_slope{slope_deg}"),
        parameters,
        Some(c),
        move |ctx| {
            let r = roll(ctx, &run_config, settle + measure + 1, limit)?;
            let speed = if r.changes.len() > settle + measure {
                let (t0, x0) = r.changes[settle];
                let (t1, x1) = r.changes[settle + measure];
                (x1 - x0) / (t1 - t0)
            } else {
                f64::NAN
            };
            let ratios: Vec<f64> = r.impacts.iter().skip(settle).copied().collect();
            let eta_sim = if ratios.is_empty() {
                f64::NAN
            } else {
                ratios.iter().sum::<f64>() / ratios.len() as f64
            };
            let mut speed_check = Check::number(
                "steady speed along the slope",
                "m/s",
                cycle.speed,
                speed,
                Tolerance::relative(speed_tolerance(ctx.dt)),
            )
            .plotted(SPEED_PANEL, &speed_series(sides), slope_deg);
            if speed.is_nan() {
                speed_check = speed_check.noted(format!(
                    "only {} face changes{}",
                    r.changes.len(),
                    if r.turned_back { ", turned back" } else { "" }
                ));
            }
            let mut eta_check = Check::number(
                format!("impact ratio w+/w- (mean of {} impacts)", ratios.len()),
                "",
                eta,
                eta_sim,
                Tolerance::relative(0.005),
            )
            .plotted(ETA_PANEL, ETA_SERIES, sides as f64);
            if ratios.is_empty() {
                eta_check =
                    eta_check.noted(format!("no impact after the first {settle} face changes"));
            }
            Ok(vec![speed_check, eta_check])
        },
    ))
}

fn min_slope_case(sides: usize) -> Result<Case, ModelError> {
    let w = wheel(sides);
    let gamma_min = w.min_slope().to_degrees();
    let (lo, hi) = (
        gamma_min - BRACKET_DEG.min(0.5 * gamma_min),
        gamma_min + BRACKET_DEG,
    );
    let start = w
        .steady_cycle(hi.to_radians())
        .ok_or_else(|| ModelError::Inconsistent(format!("no steady cycle at {hi} deg")))?;
    let eta2 = w.impact_ratio().powi(2);
    // Enough faces for the spin to approach the cycle 50 times closer than it started.
    let faces = (50f64.ln() / (1.0 / eta2).ln()).ceil() as usize + 3;
    let limit = 4.0 * faces as f64 * start.period + 2.0;
    let c = config(sides, gamma_min, start.w_after, limit)?;
    let parameters = json!({
        "frame": Frame::prism(sides, EDGE),
        "mass_kg": MASS,
        "friction": MU,
        "initial_spin_rad_per_s": start.w_after,
        "bracket_deg": [lo, hi],
        "faces_to_keep_rolling": faces,
        "time_limit_s": limit,
        "varies": "ground.slope_deg (and sim.initial_velocity, the same spin about the edge)",
    });
    Ok(Case::new(
        Family::RollingPolygon,
        format!("n{sides}_min_slope"),
        parameters,
        Some(c),
        move |ctx| {
            let steps = match ctx.level {
                Level::Quick => 6,
                Level::Full => 7,
            };
            let b = bisect(lo, hi, steps, |slope| {
                let c = config(sides, slope, start.w_after, limit)?;
                let r = roll(ctx, &c, faces, limit)?;
                Ok(!r.turned_back && r.changes.len() >= faces)
            })?;
            let number = Check::number(
                "smallest slope for continuous rolling",
                "deg",
                gamma_min,
                b.estimate.unwrap_or(f64::NAN),
                Tolerance::relative(0.03),
            )
            .plotted(MIN_SLOPE_PANEL, MIN_SLOPE_SERIES, sides as f64);
            Ok(threshold_checks(
                &b,
                number,
                ("stops", "keeps rolling"),
                (
                    format!("outcome at {lo:.2} deg ({:.2} deg below)", gamma_min - lo),
                    format!("outcome at {hi:.2} deg ({BRACKET_DEG} deg above)"),
                ),
            ))
        },
    ))
}

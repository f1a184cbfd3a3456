//! `rolling_polygon`: passive uniform solid prisms (n = 5, 6, 8, 10) rolling down slopes inside
//! the rimless wheel's valid window (a steady cycle exists and the stance normal force stays
//! positive; friction 1.2 covers stance and impact). Each rollout starts at the steady cycle's
//! post-impact state: the prism on a face, turning at w0 about its front edge.
//!
//! - Steady speed along the slope, the mean over the face changes after the first few, vs
//!   v = l / T (2 %).
//! - Impact ratio eta = w+ / w-: the spin about the axis just before and just after each impact
//!   (the impact steps are those whose normal impulse exceeds twice the weight's, m g h), vs
//!   (I_c + m R^2 cos 2 alpha) / I_E (2 %).
//! - The smallest slope for continuous rolling, by bisection on the slope (± 0.3 deg): each
//!   rollout starts at the post-impact spin of the steady cycle at the bracket's upper end and
//!   "keeps rolling" if it completes enough face changes (the spin's approach to the cycle is
//!   geometric, ratio eta^2 per step) without ever turning back; and, at the bracket's lower end,
//!   1.5 deg below the closed form, that it stops.

use super::bisect::bisect;
use super::closed_form::{G, RimlessWheel};
use super::probe::Probe;
use super::scenes::{self, Frame};
use super::{Case, Check, Context, Family, Level, Tolerance};
use crate::error::ModelError;
use serde_json::json;

const EDGE: f64 = 0.2;
const MASS: f64 = 1.0;
const MU: f64 = 1.2;

/// Steady-speed cases: (sides, slope deg, quick). The valid windows (a cycle exists / the
/// stance normal force stays positive) are n = 5: 12.3-15.8 deg, 6: 6.6-16.5, 8: 2.6-15.7,
/// 10: 1.3-14.2. The slopes keep 3 deg or more above the lower end (the pentagon's window is
/// narrower): there the speed depends steeply on the energy the stance keeps, and the engine's
/// first-order losses (about 1 % at 1 ms) grow to 2-3 % within 1.5 deg of it.
const SPEEDS: [(usize, f64, bool); 9] = [
    (5, 14.0, false),
    (6, 10.0, false),
    (6, 13.0, false),
    (8, 6.0, false),
    (8, 10.0, true),
    (8, 13.0, false),
    (10, 5.0, false),
    (10, 8.0, false),
    (10, 11.0, false),
];

/// Minimum-slope cases: (sides, quick).
const MIN_SLOPES: [(usize, bool); 4] = [(5, false), (6, false), (8, true), (10, false)];

/// The minimum-slope bracket: the closed form +- this, deg (below: at most half the closed
/// form, so the slope stays downhill).
const BRACKET_DEG: f64 = 1.5;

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
    let &(sides, _, _) = SPEEDS.iter().find(|s| speed_series(s.0) == label)?;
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

/// The smallest slope (deg) vs n, n = 5..=12.
pub(super) fn min_slope_curve() -> Vec<(f64, f64)> {
    (5..=12)
        .map(|n| (n as f64, wheel(n).min_slope().to_degrees()))
        .collect()
}

pub(super) fn cases(level: Level) -> Result<Vec<Case>, ModelError> {
    let mut out = Vec::new();
    for &(sides, slope, quick) in &SPEEDS {
        if quick || level == Level::Full {
            out.push(speed_case(sides, slope)?);
        }
    }
    for &(sides, quick) in &MIN_SLOPES {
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
/// impacts (spin just before, just after, rad/s).
struct Rolling {
    changes: Vec<(f64, f64)>,
    impacts: Vec<(f64, f64)>,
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
        world.step(ctx.dt)?;
        let s = world.state();
        let spin = probe.spin(s);
        let normal = world.step_normal_impulse();
        let impulsive = normal > 2.0 * weight_impulse;
        if impulsive && !in_impact {
            spin_before = spin_prev;
        }
        if !impulsive && in_impact {
            out.impacts.push((spin_before, spin_prev));
        }
        in_impact = impulsive;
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

fn speed_case(sides: usize, slope_deg: f64) -> Result<Case, ModelError> {
    let w = wheel(sides);
    let cycle = w.steady_cycle(slope_deg.to_radians()).ok_or_else(|| {
        ModelError::Inconsistent(format!(
            "no steady cycle for n = {sides} at {slope_deg} deg"
        ))
    })?;
    let eta = w.impact_ratio();
    let c = config(sides, slope_deg, cycle.w_after, 30.0)?;
    let parameters = json!({
        "frame": Frame::prism(sides, EDGE),
        "mass_kg": MASS,
        "slope_deg": slope_deg,
        "friction": MU,
        "initial_spin_rad_per_s": cycle.w_after,
        "steady_w_before_rad_per_s": cycle.w_before,
        "step_period_s": cycle.period,
        "valid_slopes_deg": [w.min_slope().to_degrees(), w.max_slope_without_hop().to_degrees()],
        "measured": "mean speed between face changes after the first few; spin before and after each impact step",
    });
    let run_config = c.clone();
    Ok(Case::new(
        Family::RollingPolygon,
        format!("n{sides}_slope{slope_deg}"),
        parameters,
        Some(c),
        move |ctx| {
            let (settle, measure) = match ctx.level {
                Level::Quick => (4, 10),
                Level::Full => (5, 20),
            };
            let limit = 3.0 * (settle + measure) as f64 * cycle.period + 1.0;
            let r = roll(ctx, &run_config, settle + measure + 1, limit)?;
            let speed = if r.changes.len() > settle + 1 {
                let (t0, x0) = r.changes[settle];
                let (t1, x1) = r.changes[r.changes.len() - 1];
                (x1 - x0) / (t1 - t0)
            } else {
                f64::NAN
            };
            let ratios: Vec<f64> = r
                .impacts
                .iter()
                .skip(settle)
                .map(|(before, after)| after / before)
                .collect();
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
                Tolerance::relative(0.02),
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
                Tolerance::relative(0.02),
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
                Level::Quick => 4,
                Level::Full => 5,
            };
            let b = bisect(lo, hi, steps, |slope| {
                let c = config(sides, slope, start.w_after, limit)?;
                let r = roll(ctx, &c, faces, limit)?;
                Ok(!r.turned_back && r.changes.len() >= faces)
            })?;
            let name = |rolls: bool| if rolls { "keeps rolling" } else { "stops" };
            let mut number = Check::number(
                "smallest slope for continuous rolling",
                "deg",
                gamma_min,
                b.estimate.unwrap_or(f64::NAN),
                Tolerance::absolute(0.3),
            )
            .plotted(MIN_SLOPE_PANEL, MIN_SLOPE_SERIES, sides as f64);
            if b.estimate.is_none() {
                number = number.noted("the outcome does not change across the bracket");
            }
            Ok(vec![
                number,
                Check::outcome(
                    format!("outcome at {lo:.2} deg ({:.2} deg below)", gamma_min - lo),
                    "stops",
                    name(b.outcome_at_lo),
                ),
                Check::outcome(
                    format!("outcome at {hi:.2} deg ({BRACKET_DEG} deg above)"),
                    "keeps rolling",
                    name(b.outcome_at_hi),
                ),
            ])
        },
    ))
}

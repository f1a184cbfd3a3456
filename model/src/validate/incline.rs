//! `incline`: a uniform solid prism released at rest on a face of an incline, over a grid of
//! slopes and friction coefficients for n = 4, 6, 8. Checks, per grid point:
//! - the outcome (stick / slide / tip) against [`incline_outcome`], including "slides without
//!   tipping above theta_tip" (tan(theta) > mu, mu < tan(theta_tip)) and "tips while sliding"
//!   (mu > tan(theta_tip));
//! - where it slides without tipping, the acceleration along the slope, from the velocity after
//!   1 s, vs g (sin(theta) - mu cos(theta)) (1 %);
//! - where it sticks, the creep: the largest displacement of the centroid along the slope over
//!   the rollout, vs 0 (absolute, 1 um).
//!
//! Outcome of a rollout: "tip" if the frame turned more than 0.05 rad, else "slide" if the
//! centroid moved more than 0.1 mm along the slope, else "stick".

use super::closed_form::{InclineOutcome, incline_outcome, sliding_acceleration};
use super::probe::Probe;
use super::scenes::{self, Frame};
use super::{Case, Check, Family, Level, Tolerance};
use crate::error::ModelError;
use serde_json::json;
use std::f64::consts::PI;

/// Per prism: its sides, the slopes of the grid (deg) crossed with the two friction
/// coefficients, and one extra point that slides and tips (slope deg, mu > tan(theta_tip)).
struct Grid {
    sides: usize,
    slopes_deg: [f64; 4],
    mus: [f64; 2],
    slide_and_tip: (f64, f64),
}

const GRIDS: [Grid; 3] = [
    Grid {
        sides: 4,
        slopes_deg: [20.0, 38.0, 52.0, 58.0],
        mus: [0.6, 1.8],
        slide_and_tip: (58.0, 1.15),
    },
    Grid {
        sides: 6,
        slopes_deg: [15.0, 25.0, 35.0, 42.0],
        mus: [0.35, 1.0],
        slide_and_tip: (42.0, 0.65),
    },
    Grid {
        sides: 8,
        slopes_deg: [10.0, 18.0, 27.0, 33.0],
        mus: [0.25, 0.8],
        slide_and_tip: (33.0, 0.5),
    },
];

const EDGE: f64 = 0.2;
const MASS: f64 = 1.0;
const DURATION: f64 = 1.0;
/// Turned more than this (rad): tipped.
const TIP_ANGLE: f64 = 0.05;
/// Moved more than this along the slope (m): slid.
const SLIDE_DISTANCE: f64 = 1e-4;
/// Creep allowed while sticking, m.
const CREEP: f64 = 1e-6;

pub(super) const ACCEL_PANEL: &str = "incline_accel";

/// The outcome-map panel of the n-gon.
pub(super) fn map_panel(sides: usize) -> String {
    format!("incline_n{sides}")
}

fn accel_series(mu: f64) -> String {
    format!("mu = {mu}")
}

pub(super) fn cases(level: Level) -> Result<Vec<Case>, ModelError> {
    let mut out = Vec::new();
    for grid in &GRIDS {
        let mut points: Vec<(f64, f64)> = grid
            .mus
            .iter()
            .flat_map(|&mu| grid.slopes_deg.iter().map(move |&s| (s, mu)))
            .collect();
        points.push(grid.slide_and_tip);
        for (slope, mu) in points {
            // Quick: the hexagon's whole grid and the other prisms' sliding tips.
            let quick = grid.sides == 6 || (slope, mu) == grid.slide_and_tip;
            if quick || level == Level::Full {
                out.push(case(grid.sides, slope, mu));
            }
        }
    }
    Ok(out)
}

/// The analytic boundaries of the n-gon's outcome map, (label, (mu, slope deg) points), for mu
/// in [0, mu_max].
pub(super) fn boundaries(sides: usize, mu_max: f64) -> Vec<(String, Vec<(f64, f64)>)> {
    let tip = PI / sides as f64;
    let (tip_deg, mu_tip) = (tip.to_degrees(), tip.tan());
    let stick_slide = (0..=30)
        .map(|i| {
            let mu = mu_tip * i as f64 / 30.0;
            (mu, mu.atan().to_degrees())
        })
        .collect();
    vec![
        ("stick | slide: tan(theta) = mu".into(), stick_slide),
        (
            "stick | tip: theta = theta_tip".into(),
            vec![(mu_tip, tip_deg), (mu_max.max(mu_tip), tip_deg)],
        ),
        (
            "slide | tip while sliding: mu = tan(theta_tip)".into(),
            vec![(mu_tip, tip_deg), (mu_tip, 60.0)],
        ),
    ]
}

/// The analytic sliding acceleration vs slope (deg) for the curve labelled `label`.
pub(super) fn accel_curve(label: &str) -> Option<Vec<(f64, f64)>> {
    let mu = GRIDS
        .iter()
        .flat_map(|g| g.mus)
        .find(|mu| accel_series(*mu) == label)?;
    let from = mu.atan().to_degrees();
    Some(
        (0..=30)
            .map(|i| {
                let s = from + (60.0 - from) * i as f64 / 30.0;
                (s, sliding_acceleration(s.to_radians(), mu))
            })
            .collect(),
    )
}

fn case(sides: usize, slope_deg: f64, mu: f64) -> Case {
    let frame = Frame::prism(sides, EDGE);
    let tip_angle = PI / sides as f64;
    let slope = slope_deg.to_radians();
    let expected = incline_outcome(slope, mu, tip_angle);
    let config = scenes::passive(frame, MASS, slope_deg, mu, DURATION);
    let a_exact = sliding_acceleration(slope, mu);
    let parameters = json!({
        "frame": frame,
        "mass_kg": MASS,
        "slope_deg": slope_deg,
        "friction": mu,
        "tip_angle_deg": tip_angle.to_degrees(),
        "duration_s": DURATION,
        "tip_if_turned_rad": TIP_ANGLE,
        "slide_if_moved_m": SLIDE_DISTANCE,
    });
    let run_config = config.clone();
    Case::new(
        Family::Incline,
        format!("n{sides}_slope{slope_deg}_mu{mu}"),
        parameters,
        Some(config),
        move |ctx| {
            let robot = ctx.robot(&run_config)?;
            let probe = Probe::new(&robot);
            let mut world = Probe::world(&robot)?;
            let (mut tilt, mut creep) = (0.0f64, 0.0f64);
            for _ in 0..ctx.steps(DURATION) {
                ctx.step(&mut world)?;
                tilt = tilt.max(probe.tilt(world.state()));
                creep = creep.max(probe.along_slope(world.state()).0.abs());
            }
            let (_, v) = probe.along_slope(world.state());
            let observed = if tilt > TIP_ANGLE {
                InclineOutcome::Tip
            } else if creep > SLIDE_DISTANCE {
                InclineOutcome::Slide
            } else {
                InclineOutcome::Stick
            };
            let mut checks = vec![
                Check::outcome(
                    format!("outcome at {slope_deg} deg, mu = {mu}"),
                    expected.name(),
                    observed.name(),
                )
                .plotted_at(&map_panel(sides), observed.name(), mu, slope_deg),
            ];
            match expected {
                InclineOutcome::Slide => checks.push(
                    Check::number(
                        "sliding acceleration along the slope",
                        "m/s^2",
                        a_exact,
                        v / world.state().time,
                        Tolerance::relative(0.01),
                    )
                    .plotted(ACCEL_PANEL, &accel_series(mu), slope_deg),
                ),
                InclineOutcome::Stick => checks.push(Check::number(
                    "creep along the slope while sticking",
                    "m",
                    0.0,
                    creep,
                    Tolerance::absolute(CREEP),
                )),
                InclineOutcome::Tip => {}
            }
            Ok(checks)
        },
    )
}

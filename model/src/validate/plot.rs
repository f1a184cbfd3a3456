//! The data of one figure per family: panels with the analytic curves (sampled from the closed
//! forms) and the simulated points of a [`Report`], each marked with its step size and whether
//! it passed. Drawing them (SVG) is the CLI's job.

use super::report::Report;
use super::{Family, energy_barrier, incline, rolling_polygon, static_tip, step_label};
use super::{suspension_frequency, tip_onset};

/// A polyline of the analytic closed form.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// Its label (the series name of the points on it).
    pub label: String,
    /// (x, y) samples.
    pub points: Vec<(f64, f64)>,
}

/// One simulated point.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// The curve it belongs to (or, in an outcome map, the observed outcome).
    pub series: String,
    /// Step size label, "1 ms".
    pub step: String,
    /// The case's name.
    pub case: String,
    /// Abscissa.
    pub x: f64,
    /// Ordinate (simulated).
    pub y: f64,
    /// Whether its row passed.
    pub pass: bool,
}

/// One panel of a figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Title.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// The analytic curves.
    pub curves: Vec<Curve>,
    /// The simulated points.
    pub markers: Vec<Marker>,
}

/// A family's figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// The family.
    pub family: Family,
    /// Its title.
    pub title: String,
    /// Its panels.
    pub panels: Vec<Panel>,
}

/// The figures of the families present in `report`, one per family, each with the panels that
/// have points.
pub fn figures(report: &Report) -> Vec<Figure> {
    let mut out = Vec::new();
    for family in Family::ALL {
        let rows: Vec<_> = report
            .cases
            .iter()
            .filter(|c| c.family == family.name())
            .filter_map(|c| c.plot.as_ref().map(|p| (c, p)))
            .collect();
        if rows.is_empty() {
            continue;
        }
        let mut keys: Vec<&str> = Vec::new();
        for (_, p) in &rows {
            if !keys.contains(&p.panel.as_str()) {
                keys.push(&p.panel);
            }
        }
        let panels = keys
            .into_iter()
            .map(|key| {
                let markers: Vec<Marker> = rows
                    .iter()
                    .filter(|(_, p)| p.panel == key)
                    .map(|(c, p)| Marker {
                        series: p.series.clone(),
                        step: step_label(c.dt),
                        case: c.name.clone(),
                        x: p.x,
                        y: p.y,
                        pass: c.pass,
                    })
                    .collect();
                let mut series: Vec<&str> = Vec::new();
                for m in &markers {
                    if !series.contains(&m.series.as_str()) {
                        series.push(&m.series);
                    }
                }
                let (title, x_label, y_label, curves) = layout(key, &series, &markers);
                Panel {
                    title,
                    x_label: x_label.into(),
                    y_label: y_label.into(),
                    curves,
                    markers,
                }
            })
            .collect();
        out.push(Figure {
            family,
            title: family.title().into(),
            panels,
        });
    }
    out
}

fn curves_of(series: &[&str], f: impl Fn(&str) -> Option<Vec<(f64, f64)>>) -> Vec<Curve> {
    series
        .iter()
        .filter_map(|s| {
            f(s).map(|points| Curve {
                label: s.to_string(),
                points,
            })
        })
        .collect()
}

/// Title, axis labels and analytic curves of the panel `key` with points on `series`.
fn layout(
    key: &str,
    series: &[&str],
    markers: &[Marker],
) -> (String, &'static str, &'static str, Vec<Curve>) {
    let one = |label: &str, points: Vec<(f64, f64)>| {
        vec![Curve {
            label: label.into(),
            points,
        }]
    };
    match key {
        static_tip::PANEL => (
            "Mass offset at which the back edge lifts".into(),
            "M / m_m",
            "p_x* / e_x",
            one(static_tip::SERIES, vec![(1.0, 1.0), (2.2, 2.2)]),
        ),
        tip_onset::PANEL => (
            "Amplitude of the resonant oscillation at which an edge lifts".into(),
            "omega (rad/s)",
            "A (m)",
            curves_of(series, tip_onset::curve),
        ),
        incline::ACCEL_PANEL => (
            "Sliding acceleration down the slope".into(),
            "slope (deg)",
            "a (m/s^2)",
            curves_of(series, incline::accel_curve),
        ),
        rolling_polygon::SPEED_PANEL => (
            "Rimless wheel: steady speed along the slope".into(),
            "slope (deg)",
            "v (m/s)",
            curves_of(series, rolling_polygon::speed_curve),
        ),
        rolling_polygon::ETA_PANEL => (
            "Rimless wheel: impact ratio".into(),
            "sides n",
            "eta = w+ / w-",
            one(rolling_polygon::ETA_SERIES, rolling_polygon::eta_curve()),
        ),
        rolling_polygon::MIN_SLOPE_PANEL => (
            "Rimless wheel: smallest slope for continuous rolling".into(),
            "sides n",
            "slope (deg)",
            one(
                rolling_polygon::MIN_SLOPE_SERIES,
                rolling_polygon::min_slope_curve(),
            ),
        ),
        energy_barrier::PANEL => (
            "Smallest spin about the edge that rolls a prism over".into(),
            "sides n",
            "w* (rad/s)",
            one(energy_barrier::SERIES, energy_barrier::curve()),
        ),
        suspension_frequency::PANEL => (
            "Natural frequency of the moving mass".into(),
            "k (N/m)",
            "omega (rad/s)",
            curves_of(series, suspension_frequency::curve),
        ),
        k if k.starts_with("incline_n") => {
            let sides: usize = k["incline_n".len()..].parse().unwrap_or(4);
            let mu_max = markers.iter().map(|m| m.x).fold(0.0, f64::max) * 1.1;
            let curves = incline::boundaries(sides, mu_max)
                .into_iter()
                .map(|(label, points)| Curve { label, points })
                .collect();
            (
                format!("Outcome map, n = {sides} (points: the observed outcome)"),
                "mu",
                "slope (deg)",
                curves,
            )
        }
        _ => (key.into(), "x", "y", Vec::new()),
    }
}

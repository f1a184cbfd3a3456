//! The figure of one validation family (`polyroll validate --out`): each panel draws the
//! analytic curves as lines and the simulated points as markers, one marker shape per step size
//! (circle, triangle, square, ...), a point whose row failed crossed out in red. The data
//! (curves sampled from the closed forms, points from the rollouts) come from
//! `polyroll_model::validate::plot`; no physics here.

use plotters::prelude::*;
use polyroll_model::validate::plot::{Figure, Marker, Panel};

const PANEL_SIZE: (u32, u32) = (620, 440);

/// Curve and point colours (matplotlib's tab10 without its red, which marks failed rows).
const COLOURS: [RGBColor; 9] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// Renders `figure` as SVG text: its panels on a grid of up to two columns.
pub fn validation_svg(figure: &Figure) -> anyhow::Result<String> {
    let n = figure.panels.len().max(1);
    let cols = n.min(2);
    let rows = n.div_ceil(cols);
    let size = (PANEL_SIZE.0 * cols as u32, PANEL_SIZE.1 * rows as u32 + 40);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE)?;
        let root = root.titled(&figure.title, ("sans-serif", 22))?;
        let areas = root.split_evenly((rows, cols));
        // Step sizes in order of appearance: one marker shape each.
        let mut steps: Vec<&str> = Vec::new();
        for m in figure.panels.iter().flat_map(|p| &p.markers) {
            if !steps.contains(&m.step.as_str()) {
                steps.push(&m.step);
            }
        }
        for (panel, area) in figure.panels.iter().zip(areas.iter()) {
            draw_panel(area, panel, &steps)?;
        }
        root.present()?;
    }
    Ok(svg)
}

/// The plotting range of `values`, padded by 8 % below and `top` (a fraction of the span)
/// above, and never empty.
fn range(values: impl Iterator<Item = f64>, top: f64) -> std::ops::Range<f64> {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return 0.0..1.0;
    }
    let span = if hi - lo < 1e-12 {
        hi.abs().max(1e-3)
    } else {
        hi - lo
    };
    (lo - 0.08 * span)..(hi + top * span)
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    panel: &Panel,
    steps: &[&str],
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let xs = panel
        .curves
        .iter()
        .flat_map(|c| c.points.iter().map(|p| p.0))
        .chain(panel.markers.iter().map(|m| m.x));
    let ys = panel
        .curves
        .iter()
        .flat_map(|c| c.points.iter().map(|p| p.1))
        .chain(panel.markers.iter().map(|m| m.y));
    // Colours: one per curve; markers take their curve's colour, or one of their own (the
    // outcomes of an outcome map).
    let mut labels: Vec<&str> = panel.curves.iter().map(|c| c.label.as_str()).collect();
    for m in &panel.markers {
        if !labels.contains(&m.series.as_str()) {
            labels.push(&m.series);
        }
    }
    // Room above the data for the legend (upper left): its entries take a fraction f of the
    // plot's height, so the range grows by 1.08 f / (1 - f) of the data's span.
    let entries = labels.len() + steps.len() + usize::from(panel.markers.iter().any(|m| !m.pass));
    let plot_height = PANEL_SIZE.1 as f64 - 100.0;
    let f = ((18 * entries + 14) as f64 / plot_height).min(0.7);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 16))
        .margin(12)
        .x_label_area_size(38)
        .y_label_area_size(62)
        .build_cartesian_2d(range(xs, 0.08), range(ys, 1.08 * f / (1.0 - f)))?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .light_line_style(BLACK.mix(0.05))
        .draw()?;
    let colour = |label: &str| {
        let i = labels.iter().position(|l| *l == label).unwrap_or(0);
        COLOURS[i % COLOURS.len()]
    };
    for curve in &panel.curves {
        let c = colour(&curve.label);
        chart
            .draw_series(LineSeries::new(
                curve
                    .points
                    .iter()
                    .copied()
                    .filter(|p| p.0.is_finite() && p.1.is_finite()),
                c.stroke_width(2),
            ))?
            .label(curve.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    }
    let finite = |m: &&Marker| m.x.is_finite() && m.y.is_finite();
    for (k, step) in steps.iter().enumerate() {
        let points: Vec<&Marker> = panel
            .markers
            .iter()
            .filter(|m| m.step == *step)
            .filter(finite)
            .collect();
        if points.is_empty() {
            continue;
        }
        let shape = |m: &Marker| -> DynElement<'static, DB, (f64, f64)> {
            let style = colour(&m.series).filled();
            let at = (m.x, m.y);
            match k % 3 {
                0 => Circle::new(at, 5, style).into_dyn(),
                1 => TriangleMarker::new(at, 7, style).into_dyn(),
                _ => Rectangle::new([at, at], style.stroke_width(9)).into_dyn(),
            }
        };
        let series_label = format!("simulated, h = {step}");
        let legend_shape = k % 3;
        chart
            .draw_series(points.iter().map(|m| shape(m)))?
            .label(series_label)
            .legend(move |(x, y)| -> DynElement<'static, DB, (i32, i32)> {
                let style = BLACK.filled();
                match legend_shape {
                    0 => Circle::new((x + 10, y), 5, style).into_dyn(),
                    1 => TriangleMarker::new((x + 10, y), 7, style).into_dyn(),
                    _ => Rectangle::new([(x + 6, y - 4), (x + 14, y + 4)], style).into_dyn(),
                }
            });
    }
    let failed: Vec<&Marker> = panel
        .markers
        .iter()
        .filter(|m| !m.pass)
        .filter(finite)
        .collect();
    if !failed.is_empty() {
        chart
            .draw_series(
                failed
                    .iter()
                    .map(|m| Cross::new((m.x, m.y), 8, RED.stroke_width(2))),
            )?
            .label("row failed")
            .legend(|(x, y)| Cross::new((x + 10, y), 6, RED.stroke_width(2)));
    }
    // In an outcome map the points' colours are the outcomes: list them too.
    for label in labels.iter().skip(panel.curves.len()) {
        let c = colour(label);
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
            .label(format!("observed: {label}"))
            .legend(move |(x, y)| Circle::new((x + 10, y), 5, c.filled()));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font(("sans-serif", 12))
        .draw()?;
    Ok(())
}

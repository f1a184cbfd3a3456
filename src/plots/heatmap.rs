//! A sweep's map: one metric over a 2D grid as coloured cells (viridis-like scale with its
//! colour bar; failed rollouts grey), or over a 1D grid as a line, with the design's own point
//! marked.

use plotters::prelude::*;

/// What a map shows.
pub struct MapData<'a> {
    /// The metric's name (the `simulate --json` key).
    pub metric: &'a str,
    /// Axis keys and their values (one or two axes).
    pub axes: Vec<(&'a str, Vec<f64>)>,
    /// The metric per grid point, the first axis fastest; NaN where the rollout failed.
    pub values: Vec<f64>,
    /// The design's own value of each axis, where the configuration has it.
    pub design: Vec<Option<f64>>,
    /// The title's prefix (the preset or file).
    pub title: String,
}

/// Five stops of matplotlib's viridis, interpolated linearly.
fn viridis(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = t.clamp(0.0, 1.0) * 4.0;
    let i = (t.floor() as usize).min(3);
    let f = t - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |x: f64, y: f64| (x + (y - x) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Cell edges around grid values: midpoints between neighbours, half a step beyond the ends.
fn edges(v: &[f64]) -> Vec<f64> {
    if v.len() == 1 {
        return vec![v[0] - 0.5, v[0] + 0.5];
    }
    let mut e = Vec::with_capacity(v.len() + 1);
    e.push(v[0] - (v[1] - v[0]) / 2.0);
    for w in v.windows(2) {
        e.push((w[0] + w[1]) / 2.0);
    }
    let n = v.len();
    e.push(v[n - 1] + (v[n - 1] - v[n - 2]) / 2.0);
    e
}

/// Renders the map as SVG text.
pub fn map_svg(map: &MapData<'_>) -> anyhow::Result<String> {
    let finite: Vec<f64> = map
        .values
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .collect();
    let (lo, hi) = finite
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
    let span = (hi - lo).max(1e-12);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (820, 640)).into_drawing_area();
        root.fill(&WHITE)?;
        let (main, bar) = root.split_horizontally(700);
        let caption = format!("{}: {}", map.title, map.metric);
        match map.axes.as_slice() {
            [(xkey, xs), (ykey, ys)] => {
                let (ex, ey) = (edges(xs), edges(ys));
                let mut chart = ChartBuilder::on(&main)
                    .caption(caption, ("sans-serif", 20))
                    .margin(10)
                    .x_label_area_size(40)
                    .y_label_area_size(60)
                    .build_cartesian_2d(ex[0]..ex[xs.len()], ey[0]..ey[ys.len()])?;
                chart
                    .configure_mesh()
                    .disable_mesh()
                    .x_desc(*xkey)
                    .y_desc(*ykey)
                    .draw()?;
                chart.draw_series((0..ys.len()).flat_map(|j| {
                    let (ex, ey) = (&ex, &ey);
                    (0..xs.len()).map(move |i| {
                        let v = map.values[j * xs.len() + i];
                        let colour = if v.is_finite() {
                            viridis((v - lo) / span)
                        } else {
                            RGBColor(170, 170, 170)
                        };
                        Rectangle::new([(ex[i], ey[j]), (ex[i + 1], ey[j + 1])], colour.filled())
                    })
                }))?;
                if let (Some(x), Some(y)) = (map.design[0], map.design[1]) {
                    chart
                        .draw_series(std::iter::once(Cross::new((x, y), 9, RED.stroke_width(3))))?
                        .label("the design")
                        .legend(|(x, y)| Cross::new((x, y), 5, RED.stroke_width(2)));
                    chart
                        .configure_series_labels()
                        .background_style(WHITE.mix(0.8))
                        .border_style(BLACK)
                        .draw()?;
                }
            }
            [(xkey, xs)] => {
                let ex = edges(xs);
                let pad = 0.05 * span;
                let mut chart = ChartBuilder::on(&main)
                    .caption(caption, ("sans-serif", 20))
                    .margin(10)
                    .x_label_area_size(40)
                    .y_label_area_size(60)
                    .build_cartesian_2d(ex[0]..ex[xs.len()], (lo - pad)..(hi + pad))?;
                chart
                    .configure_mesh()
                    .x_desc(*xkey)
                    .y_desc(map.metric)
                    .draw()?;
                let points: Vec<(f64, f64)> = xs
                    .iter()
                    .zip(&map.values)
                    .filter(|(_, v)| v.is_finite())
                    .map(|(x, v)| (*x, *v))
                    .collect();
                chart.draw_series(LineSeries::new(points.clone(), &BLUE))?;
                chart.draw_series(points.iter().map(|&p| Circle::new(p, 3, BLUE.filled())))?;
                if let Some(x) = map.design[0] {
                    chart.draw_series(LineSeries::new(
                        vec![(x, lo - pad), (x, hi + pad)],
                        RED.stroke_width(2),
                    ))?;
                }
            }
            _ => anyhow::bail!("a map has one or two axes"),
        }
        // The colour bar: the metric's range, bottom to top.
        let mut scale = ChartBuilder::on(&bar)
            .margin_top(40)
            .margin_bottom(50)
            .margin_right(10)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..1.0, lo..(lo + span))?;
        scale
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_label_style(("sans-serif", 13))
            .y_desc(map.metric)
            .draw()?;
        scale.draw_series((0..100).map(|k| {
            let (a, b) = (
                lo + span * k as f64 / 100.0,
                lo + span * (k + 1) as f64 / 100.0,
            );
            Rectangle::new([(0.0, a), (1.0, b)], viridis(k as f64 / 99.0).filled())
        }))?;
        root.present()?;
    }
    Ok(svg)
}

//! The hardware sweep: each variant's best worst-case fitness as a bar, beside the fitness from
//! which a worst case rolls (10 net faces forward in 30 s, no hop, no slip).

use plotters::prelude::*;
use polyroll_optimize::hardware_sweep::{HardwareRow, ROLLING_FITNESS};

/// Renders the sweep as SVG text.
pub fn hardware_sweep_svg(rows: &[HardwareRow]) -> anyhow::Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 120 + 32 * rows.len() as u32))
            .into_drawing_area();
        root.fill(&WHITE)?;
        let finite = rows
            .iter()
            .map(|r| r.best_fitness)
            .filter(|f| f.is_finite());
        let lo = finite.clone().fold(0.0f64, f64::min).max(-40.0);
        let hi = finite.fold(ROLLING_FITNESS, f64::max) * 1.1;
        let n = rows.len().max(1);
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "best worst-case fitness per hardware change (net faces / min)",
                ("sans-serif", 18),
            )
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(150)
            .build_cartesian_2d(lo..hi, (0..n - 1).into_segmented())?;
        chart
            .configure_mesh()
            .disable_y_mesh()
            .y_label_formatter(&|y| match y {
                SegmentValue::CenterOf(i) => {
                    rows.get(*i).map(|r| r.name.clone()).unwrap_or_default()
                }
                _ => String::new(),
            })
            .x_desc("fitness (the prototype objective's worst case)")
            .draw()?;
        chart.draw_series(rows.iter().enumerate().map(|(i, r)| {
            let f = r.best_fitness.clamp(lo, hi);
            let colour = if r.rolls() { GREEN } else { BLUE };
            let top = if i + 1 < n {
                SegmentValue::Exact(i + 1)
            } else {
                SegmentValue::Last
            };
            Rectangle::new(
                [(0.0, SegmentValue::Exact(i)), (f, top)],
                colour.mix(0.6).filled(),
            )
        }))?;
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![
                    (ROLLING_FITNESS, SegmentValue::Exact(0)),
                    (ROLLING_FITNESS, SegmentValue::Last),
                ],
                RED.stroke_width(2),
            )))?
            .label("rolls: 10 net faces in 30 s")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        root.present()?;
    }
    Ok(svg)
}

//! The optimizer's history, like the report's Figure 9: best and mean fitness per generation.

use crate::error::{OptimizeError, Result};
use crate::record::GenerationRecord;
use plotters::prelude::*;

/// Renders the history as SVG text.
pub fn history_svg(history: &[GenerationRecord]) -> Result<String> {
    let mut svg = String::new();
    draw(history, &mut svg).map_err(|e| OptimizeError::Run(format!("history.svg: {e}")))?;
    Ok(svg)
}

fn draw(
    history: &[GenerationRecord],
    svg: &mut String,
) -> std::result::Result<(), Box<dyn std::error::Error>> {
    {
        let root = SVGBackend::with_string(svg, (800, 400)).into_drawing_area();
        root.fill(&WHITE)?;
        let n = history.len().max(2) as f64;
        let vals: Vec<f64> = history
            .iter()
            .flat_map(|r| [r.best, r.mean])
            .filter(|v| v.is_finite())
            .collect();
        let (lo, hi) = vals
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(*v), b.max(*v))
            });
        let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
        let pad = 0.05 * (hi - lo).max(1e-9);
        let mut chart = ChartBuilder::on(&root)
            .caption("fitness per generation", ("sans-serif", 20))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..n, (lo - pad)..(hi + pad))?;
        chart
            .configure_mesh()
            .x_desc("generation")
            .y_desc("fitness")
            .draw()?;
        let series = |f: fn(&GenerationRecord) -> f64| -> Vec<(f64, f64)> {
            history
                .iter()
                .filter(|r| f(r).is_finite())
                .map(|r| (r.generation as f64, f(r)))
                .collect()
        };
        chart
            .draw_series(LineSeries::new(series(|r| r.best), &BLUE))?
            .label("best ever")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
        chart
            .draw_series(LineSeries::new(series(|r| r.mean), &RED))?
            .label("generation mean")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        root.present()?;
    }
    Ok(())
}

//! Figure 4 of the report: moments about the front and back edges and the friction needed over
//! one period, with the friction provided and the zero-moment line.

use plotters::prelude::*;

/// The series of one period: time (s), moment about the front edge M_E and the back edge M_B
/// (N m), friction needed (-), and the friction provided mu.
pub struct Figure4<'a> {
    /// Time, s.
    pub t: &'a [f64],
    /// Moment about the front edge, N m.
    pub front: &'a [f64],
    /// Moment about the back edge, N m.
    pub back: &'a [f64],
    /// Friction coefficient needed.
    pub mu_needed: &'a [f64],
    /// Friction coefficient provided.
    pub mu: f64,
    /// Title.
    pub title: &'a str,
}

/// Renders Figure 4 as SVG text.
pub fn figure4_svg(f: &Figure4) -> anyhow::Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 520)).into_drawing_area();
        root.fill(&WHITE)?;
        let (areas_top, areas_bottom) = root.split_vertically(300);
        let t_max = f.t.last().copied().unwrap_or(1.0).max(1e-9);
        let finite = |v: &[f64]| {
            v.iter()
                .copied()
                .filter(|x| x.is_finite())
                .collect::<Vec<_>>()
        };
        let moments: Vec<f64> = finite(f.front).into_iter().chain(finite(f.back)).collect();
        let (lo, hi) = moments
            .iter()
            .fold((0.0f64, 0.0f64), |(a, b), x| (a.min(*x), b.max(*x)));
        let pad = 0.05 * (hi - lo).max(1e-9);
        let mut chart = ChartBuilder::on(&areas_top)
            .caption(f.title, ("sans-serif", 20))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..t_max, (lo - pad)..(hi + pad))?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc("moment (N m)")
            .draw()?;
        let line = |v: &[f64]| -> Vec<(f64, f64)> {
            f.t.iter()
                .zip(v)
                .filter(|(_, y)| y.is_finite())
                .map(|(a, b)| (*a, *b))
                .collect()
        };
        chart
            .draw_series(LineSeries::new(line(f.front), &BLUE))?
            .label("M_E front edge (< 0 tips forward)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
        chart
            .draw_series(LineSeries::new(line(f.back), &RED))?
            .label("M_B back edge (> 0 tips backward)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
        chart.draw_series(LineSeries::new(vec![(0.0, 0.0), (t_max, 0.0)], &BLACK))?;
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        let mus = finite(f.mu_needed);
        let mu_hi = mus
            .iter()
            .fold(f.mu, |a, b| a.max(*b))
            .min(10.0 * f.mu.max(0.1))
            * 1.1;
        let mut chart2 = ChartBuilder::on(&areas_bottom)
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..t_max, 0.0..mu_hi.max(1e-3))?;
        chart2
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc("friction needed")
            .draw()?;
        chart2
            .draw_series(LineSeries::new(
                line(f.mu_needed)
                    .into_iter()
                    .map(|(x, y)| (x, y.min(mu_hi)))
                    .collect::<Vec<_>>(),
                &GREEN,
            ))?
            .label("mu needed")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], GREEN));
        chart2
            .draw_series(LineSeries::new(
                vec![(0.0, f.mu), (t_max, f.mu)],
                GREEN.mix(0.5),
            ))?
            .label("mu provided")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], GREEN.mix(0.5)));
        chart2
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        root.present()?;
    }
    Ok(svg)
}

//! What the servos did during `polyroll play`: goal and present position per servo over time,
//! and the tracking error.

use plotters::prelude::*;
use polyroll_hardware::play::LogRow;

/// Renders the play log as SVG text: one panel of positions, one of errors.
pub fn play_svg(rows: &[LogRow]) -> anyhow::Result<String> {
    let mut ids: Vec<u8> = rows.iter().map(|r| r.id).collect();
    ids.sort_unstable();
    ids.dedup();
    let t_max = rows.iter().map(|r| r.t_s).fold(0.0, f64::max).max(1e-3);
    let err_max = rows
        .iter()
        .map(|r| (f64::from(r.present_position) - f64::from(r.goal)).abs())
        .fold(1.0, f64::max);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 700)).into_drawing_area();
        root.fill(&WHITE)?;
        let (top, bottom) = root.split_vertically(420);
        let mut chart = ChartBuilder::on(&top)
            .caption(
                "goal (dashed) and present position per servo",
                ("sans-serif", 18),
            )
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..t_max, 0.0..1023.0)?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc("ticks")
            .draw()?;
        let mut errors = ChartBuilder::on(&bottom)
            .caption("present - goal", ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..t_max, -err_max..err_max)?;
        errors
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc("ticks")
            .draw()?;
        for (k, id) in ids.iter().enumerate() {
            let colour = Palette99::pick(k).to_rgba();
            let mine: Vec<&LogRow> = rows.iter().filter(|r| r.id == *id).collect();
            chart.draw_series(DashedLineSeries::new(
                mine.iter().map(|r| (r.t_s, f64::from(r.goal))),
                4,
                3,
                colour.stroke_width(1),
            ))?;
            chart
                .draw_series(LineSeries::new(
                    mine.iter().map(|r| (r.t_s, f64::from(r.present_position))),
                    colour.stroke_width(2),
                ))?
                .label(format!("servo {id}"))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], colour));
            errors.draw_series(LineSeries::new(
                mine.iter()
                    .map(|r| (r.t_s, f64::from(r.present_position) - f64::from(r.goal))),
                colour.stroke_width(1),
            ))?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        root.present()?;
    }
    Ok(svg)
}

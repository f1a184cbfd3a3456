//! A rollout's trajectory: the frame centroid and the moving mass in the x-z plane, and the roll
//! angle and the face index over time.

use plotters::prelude::*;
use polyroll_model::rollout::Sample;

/// Renders the two panels as SVG text; `roll` is the roll angle (rad) per sample.
pub fn trajectory_svg(samples: &[Sample], roll: &[f64], title: &str) -> anyhow::Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 640)).into_drawing_area();
        root.fill(&WHITE)?;
        let (top, bottom) = root.split_vertically(320);
        let xs = samples
            .iter()
            .flat_map(|s| [s.position[0], s.mass[0]])
            .filter(|v| v.is_finite());
        let zs = samples
            .iter()
            .flat_map(|s| [s.position[2], s.mass[2]])
            .filter(|v| v.is_finite());
        let (x0, x1) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        let (z0, z1) = zs.fold((0.0f64, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        let (x0, x1) = if x0.is_finite() {
            (x0 - 0.05, x1 + 0.05)
        } else {
            (-1.0, 1.0)
        };
        let z1 = if z1.is_finite() { z1 + 0.05 } else { 1.0 };
        let mut c = ChartBuilder::on(&top)
            .caption(title, ("sans-serif", 20))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(50)
            .build_cartesian_2d(x0..x1, z0..z1)?;
        c.configure_mesh().x_desc("x (m)").y_desc("z (m)").draw()?;
        c.draw_series(LineSeries::new(
            samples.iter().map(|s| (s.position[0], s.position[2])),
            &RED,
        ))?
        .label("frame centroid")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
        c.draw_series(LineSeries::new(
            samples
                .iter()
                .filter(|s| s.mass[0].is_finite())
                .map(|s| (s.mass[0], s.mass[2])),
            &GREEN,
        ))?
        .label("moving mass")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], GREEN));
        c.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        let t1 = samples.last().map(|s| s.t).unwrap_or(1.0).max(1e-9);
        let (r0, r1) = roll
            .iter()
            .fold((0.0f64, 0.0f64), |(a, b), v| (a.min(*v), b.max(*v)));
        let faces = samples.iter().map(|s| s.face).max().unwrap_or(1).max(1) as f64;
        let mut c2 = ChartBuilder::on(&bottom)
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(50)
            .right_y_label_area_size(50)
            .build_cartesian_2d(0.0..t1, (r0 - 0.1)..(r1 + 0.1))?
            .set_secondary_coord(0.0..t1, -0.5..(faces + 0.5));
        c2.configure_mesh()
            .x_desc("time (s)")
            .y_desc("roll angle (rad)")
            .draw()?;
        c2.configure_secondary_axes().y_desc("face").draw()?;
        c2.draw_series(LineSeries::new(
            samples.iter().zip(roll).map(|(s, r)| (s.t, *r)),
            &BLUE,
        ))?
        .label("roll angle")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
        c2.draw_secondary_series(LineSeries::new(
            samples.iter().map(|s| (s.t, s.face as f64)),
            BLACK.mix(0.5),
        ))?
        .label("face index")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.mix(0.5)));
        c2.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        root.present()?;
    }
    Ok(svg)
}

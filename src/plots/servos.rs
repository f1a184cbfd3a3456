//! Servo positions over one cycle of a schedule, and the speed each move needs against the
//! servo's ceiling; with the co-simulation's horns (`executed_cycle`), what the servos did
//! beside what they were told: the executed positions as lines over the goals (dots), and each
//! servo's executed peak speed beside the peak its moves need.

use plotters::prelude::*;
use polyroll_hardware::Schedule;
use polyroll_hardware::units::SPEED_UNITS_PER_TICK_PER_S;

/// Each servo's peak speed over `executed` (time s, horn ticks), in Moving Speed units: the
/// largest |dp/dt| between consecutive samples.
fn executed_peaks(executed: &[(f64, Vec<f64>)], servos: usize) -> Vec<f64> {
    let mut peak = vec![0.0f64; servos];
    for w in executed.windows(2) {
        let dt = w[1].0 - w[0].0;
        if dt <= 0.0 {
            continue;
        }
        for (i, p) in peak.iter_mut().enumerate() {
            let rate = (w[1].1[i] - w[0].1[i]).abs() / dt;
            *p = p.max(SPEED_UNITS_PER_TICK_PER_S * rate);
        }
    }
    peak
}

/// Renders the two panels as SVG text; `ceiling` in Moving Speed units; `executed` the horns
/// over one cycle (time in the cycle s, ticks per servo), if co-simulated.
pub fn servos_svg(
    schedule: &Schedule,
    ceiling: f64,
    executed: Option<&[(f64, Vec<f64>)]>,
    title: &str,
) -> anyhow::Result<String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 600)).into_drawing_area();
        root.fill(&WHITE)?;
        let (top, bottom) = root.split_vertically(300);
        let steps = schedule.steps();
        let k = steps.len().max(1);
        let period = schedule.period_s();
        // One cycle, closed: the last point repeats the first at t = period.
        let t_of = |j: usize| j as f64 * period / k as f64;
        let mut c = ChartBuilder::on(&top)
            .caption(title, ("sans-serif", 20))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..period.max(1e-9), 0.0..1023.0)?;
        c.configure_mesh()
            .x_desc("time in the cycle (s)")
            .y_desc(if executed.is_some() {
                "goal (dots), executed (lines), ticks"
            } else {
                "goal position (ticks)"
            })
            .draw()?;
        for i in 0..schedule.servo_count() {
            let colour = Palette99::pick(i).to_rgba();
            let pts: Vec<(f64, f64)> = (0..=k)
                .map(|j| (t_of(j), steps[j % k].goals[i].get() as f64))
                .collect();
            let label = format!("servo {}", schedule.servo_ids()[i].get());
            match executed {
                // Goals as dots, the horns as executed as the line.
                Some(horns) => {
                    // At most about 1000 points a servo (a 1 ms step over a 10-cycle loop
                    // has 5600): the drawing is the same, the file ten times smaller.
                    let every = horns.len().div_ceil(1000).max(1);
                    let line: Vec<(f64, f64)> = horns
                        .iter()
                        .step_by(every)
                        .chain(horns.last())
                        .map(|(t, h)| (*t, h[i]))
                        .collect();
                    c.draw_series(LineSeries::new(line, colour.stroke_width(2)))?
                        .label(label)
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
                }
                None => {
                    c.draw_series(LineSeries::new(pts.clone(), colour.stroke_width(2)))?
                        .label(label)
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
                }
            }
            c.draw_series(pts.iter().map(|p| Circle::new(*p, 3, colour.filled())))?;
        }
        c.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        let n = schedule.servo_count();
        let done = executed.map(|e| executed_peaks(e, n));
        let need_max = steps
            .iter()
            .flat_map(|s| s.speed_needed_units.iter().copied())
            .chain(done.iter().flatten().copied())
            .fold(ceiling, f64::max)
            * 1.1;
        let mut c2 = ChartBuilder::on(&bottom)
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(50)
            .build_cartesian_2d(0.5..(n as f64 + 0.5), 0.0..need_max)?;
        c2.configure_mesh()
            .x_desc("servo (index)")
            .y_desc("Moving Speed (units)")
            .draw()?;
        let peak: Vec<f64> = (0..n)
            .map(|i| {
                steps
                    .iter()
                    .map(|s| s.speed_needed_units[i])
                    .fold(0.0, f64::max)
            })
            .collect();
        c2.draw_series(peak.iter().enumerate().map(|(i, p)| {
            let x = i as f64 + 1.0;
            let style = if *p > ceiling {
                RED.filled()
            } else {
                BLUE.filled()
            };
            Rectangle::new([(x - 0.3, 0.0), (x + 0.3, *p)], style)
        }))?
        .label("peak speed needed (red: above the ceiling)")
        .legend(|(x, y)| Rectangle::new([(x, y - 4), (x + 12, y + 4)], BLUE.filled()));
        if let Some(done) = &done {
            c2.draw_series(done.iter().enumerate().map(|(i, p)| {
                let x = i as f64 + 1.0;
                Rectangle::new([(x - 0.12, 0.0), (x + 0.12, *p)], GREEN.mix(0.8).filled())
            }))?
            .label("peak speed executed (co-simulated)")
            .legend(|(x, y)| Rectangle::new([(x, y - 4), (x + 12, y + 4)], GREEN.filled()));
        }
        c2.draw_series(LineSeries::new(
            vec![(0.5, ceiling), (n as f64 + 0.5, ceiling)],
            BLACK.stroke_width(2),
        ))?
        .label(format!("ceiling {ceiling:.0} units"))
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
        c2.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        root.present()?;
    }
    Ok(svg)
}

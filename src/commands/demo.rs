//! `polyroll demo`: the tour a newcomer runs first. Each part calls the libraries, prints one
//! short block and writes its files into the report folder.

use crate::plots::{Figure4, figure4_svg, trajectory_svg};
use anyhow::Context;
use clap::Args;
use polyroll_model::analytic::{faithful, series_csv};
use polyroll_model::frame::{FrameGeometry, FrameShape};
use polyroll_model::presets::preset;
use polyroll_model::{Robot, rollout};
use std::path::Path;
use std::process::ExitCode;

/// Arguments of `polyroll demo`.
#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Folder for the demo's report files.
    #[arg(long, default_value = "polyroll-demo")]
    pub out: std::path::PathBuf,
}

/// Runs the demo.
pub fn run(args: &DemoArgs) -> anyhow::Result<ExitCode> {
    let out = &args.out;
    super::output::check_dir("--out", out)?;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let start = std::time::Instant::now();
    println!(
        "polyroll {} demo -> {}/",
        env!("CARGO_PKG_VERSION"),
        out.display()
    );
    let mut summary: Vec<(String, String)> = Vec::new();
    geometry(out, &mut summary)?;
    analysis(out, &mut summary)?;
    report_octagon(out, &mut summary)?;
    rolling_gaits(out, &mut summary)?;
    super::demo_parts::validation(out, &mut summary)?;
    super::demo_parts::optimizer(out, &mut summary)?;
    super::demo_parts::schedule(out, &mut summary)?;
    super::demo_parts::map(out, &mut summary)?;
    println!("\nsummary");
    for (k, v) in &summary {
        println!("  {k:44} {v}");
    }
    println!(
        "done in {:.1} s; open {}/index.html",
        start.elapsed().as_secs_f64(),
        out.display()
    );
    super::demo_parts::index(out, &summary)?;
    Ok(ExitCode::SUCCESS)
}

/// 1. The report's frames with the corrected Table 1.
fn geometry(out: &Path, summary: &mut Vec<(String, String)>) -> anyhow::Result<()> {
    println!("\n1. geometry of the report's frames (edge 0.25 m), derived from their vertices");
    println!(
        "   {:14} {:>10} {:>10} {:>12} {:>12}   Table 1 (X, Y)",
        "frame", "r_i (m)", "e_x (m)", "tip angle", "R (m)"
    );
    let mut rows = Vec::new();
    let shapes = [
        FrameShape::Prism {
            sides: 8,
            length: 0.3,
        },
        FrameShape::Tetrahedron,
        FrameShape::Cube,
        FrameShape::Octahedron,
        FrameShape::Dodecahedron,
        FrameShape::Icosahedron,
    ];
    let mut wrong = 0;
    for s in shapes {
        let g = FrameGeometry::new(&s, 0.25)?;
        let (ex, _) = g.front_edge();
        let table = polyroll_model::frame::report::table1_front_edge(&s, 0.25);
        let agrees = (table.0 - ex).abs() < 1e-9 && (table.1 + g.inradius()).abs() < 1e-9;
        if !agrees {
            wrong += 1;
        }
        println!(
            "   {:14} {:>10.4} {:>10.4} {:>10.2} deg {:>10.4}   ({:.4}, {:.4}) {}",
            s.name(),
            g.inradius(),
            ex,
            g.tip_angle_rad().to_degrees(),
            g.rolling_radius(),
            table.0,
            table.1,
            if agrees { "right" } else { "WRONG" }
        );
        rows.push(serde_json::json!({
            "frame": s.name(), "inradius_m": g.inradius(), "front_edge_x_m": ex,
            "tip_angle_deg": g.tip_angle_rad().to_degrees(), "rolling_radius_m": g.rolling_radius(),
            "report_table1": [table.0, table.1], "report_agrees": agrees,
        }));
    }
    std::fs::write(
        out.join("geometry.json"),
        serde_json::to_string_pretty(&rows)?,
    )?;
    summary.push((
        "Table 1 rows wrong (of 6)".into(),
        format!("{wrong} (see README, Errata)"),
    ));
    Ok(())
}

/// 2. The report's analytical check on its own example (the single-value listing).
fn analysis(out: &Path, summary: &mut Vec<(String, String)>) -> anyhow::Result<()> {
    println!("\n2. the report's analytical check on its own example (single-value MATLAB listing)");
    let r = faithful::single_value(&faithful::SingleValueInputs::report())?;
    println!(
        "   tip check {:.4}, max friction needed {:.3} vs mu 0.5 -> friction check {:.3}, work {:.3}",
        r.tip_check, r.max_mu_needed, r.friction_check, r.work
    );
    println!(
        "   energy check: dEm {:.2} J vs dEf {:.4} J ({}), but the real barrier is 0.41 J for l = 0.25 m",
        r.delta_em[0],
        r.delta_ef,
        if r.energy_check_works {
            "works"
        } else {
            "does not work"
        }
    );
    std::fs::write(out.join("analysis_series.csv"), series_csv(&r))?;
    let front: Vec<f64> = r.series.mef.iter().map(|m| -m).collect();
    std::fs::write(
        out.join("figure4.svg"),
        figure4_svg(&Figure4 {
            t: &r.series.t,
            front: &front,
            back: &r.series.meb,
            mu_needed: &r.series.mu_needed,
            mu: 0.5,
            title: "Figure 4: the report's single-value example (faithful)",
        })?,
    )?;
    summary.push((
        "report's example: work (needs > 0)".into(),
        format!(
            "{:.3} (slips: friction needed {:.2})",
            r.work, r.max_mu_needed
        ),
    ));
    Ok(())
}

/// Runs a preset with overrides, writes its trajectory plot, returns the summary.
pub(super) fn run_preset(
    out: &Path,
    name: &str,
    overrides: &[String],
    file: &str,
) -> anyhow::Result<(polyroll_model::Summary, Robot, rollout::Rollout)> {
    let config = preset(name, overrides)?;
    let robot = Robot::build(&config)?;
    let r = rollout::run(&robot, true)?;
    let roll: Vec<f64> = r.trajectory.iter().map(|s| s.roll_angle_rad).collect();
    std::fs::write(
        out.join(format!("{file}.svg")),
        trajectory_svg(
            &r.trajectory,
            &roll,
            &format!("{name} {}", overrides.join(" ")),
        )?,
    )?;
    std::fs::write(
        out.join(format!("{file}.csv")),
        rollout::trajectory_csv(&r.trajectory),
    )?;
    Ok((r.summary.clone(), robot, r))
}

/// 3. The report's octagon (Table 4) at mu 0.5 and 0.7: what really happens.
fn report_octagon(out: &Path, summary: &mut Vec<(String, String)>) -> anyhow::Result<()> {
    println!("\n3. the report's octagon (Table 4, its C++ decoding), 30 s at h = 1 ms");
    for mu in [0.5, 0.7] {
        let (s, _, _) = run_preset(
            out,
            "seed-octagon-table4",
            &[format!("ground.friction={mu}"), "sim.dt=0.001".into()],
            &format!("table4_mu{mu}"),
        )?;
        println!(
            "   mu {mu}: moved {:+.2} m, faces net {:+} ({} changes), slip ratio {:.2}, {} hops \
             ({} above 1 cm), mass inside the frame: {}",
            s.displacement_m[0],
            s.faces_net,
            s.face_changes,
            s.slip_ratio,
            s.hops,
            s.hops_above_1cm,
            s.mass_contained
        );
        summary.push((
            format!("report's octagon at mu {mu}: x, slip, hops > 1 cm"),
            format!(
                "{:+.2} m, {:.2}, {}",
                s.displacement_m[0], s.slip_ratio, s.hops_above_1cm
            ),
        ));
    }
    Ok(())
}

/// 4. The rolling gaits.
fn rolling_gaits(out: &Path, summary: &mut Vec<(String, String)>) -> anyhow::Result<()> {
    println!("\n4. gaits that roll (30 s at h = 1 ms, mu 0.5)");
    for (name, file) in [
        ("octagon-rolling", "octagon_rolling"),
        ("icosahedron-rolling", "icosahedron_rolling"),
    ] {
        let (s, robot, r) = run_preset(out, name, &[], file)?;
        println!(
            "   {name}: moved {:+.2} m, faces net {:+}, slip ratio {:.3}, hops above 1 cm {}, \
             mass inside: {}, {:.2} s wall",
            s.displacement_m[0],
            s.faces_net,
            s.slip_ratio,
            s.hops_above_1cm,
            s.mass_contained,
            s.wall_time_s
        );
        super::demo_parts::replay(out, file, name, &robot, &r)?;
        summary.push((
            format!("{name}: faces net in 30 s"),
            format!("{:+} ({:+.1} m)", s.faces_net, s.displacement_m[0]),
        ));
    }
    Ok(())
}

//! The demo's later parts (validation, optimizer, schedule, replay, index page), kept apart so
//! that each grows with its issue.

use std::path::Path;

/// Runs a subcommand's `run` with command-line words, as a user would type them.
fn invoke<A: clap::Args>(
    words: &[&str],
    run: impl Fn(&A) -> anyhow::Result<std::process::ExitCode>,
) -> anyhow::Result<std::process::ExitCode> {
    #[derive(clap::Parser)]
    struct Wrapper<A: clap::Args> {
        #[command(flatten)]
        args: A,
    }
    use clap::Parser;
    let w = Wrapper::<A>::try_parse_from(std::iter::once("polyroll").chain(words.iter().copied()))?;
    run(&w.args)
}

/// 5. `polyroll validate --quick`.
pub fn validation(out: &Path, summary: &mut Vec<(String, String)>) -> anyhow::Result<()> {
    println!("\n5. validation against closed forms: polyroll validate --quick");
    let dir = out.join("validation");
    let dir_s = dir.to_string_lossy().into_owned();
    let code = invoke(&["--quick", "--out", &dir_s], super::validate::run)?;
    let ok = code == std::process::ExitCode::SUCCESS;
    summary.push((
        "validate --quick (h = 1 ms)".into(),
        if ok {
            "all pass".into()
        } else {
            "FAILURES (see above)".into()
        },
    ));
    Ok(())
}

/// 6. A short optimizer run: the report's GA on its own analytical objective.
pub fn optimizer(out: &Path, summary: &mut Vec<(String, String)>) -> anyhow::Result<()> {
    println!(
        "\n6. the report's GA on its analytical objective (200 / 40 breeders, 20 generations)"
    );
    let dir = out.join("optimize_analytic");
    let dir_s = dir.to_string_lossy().into_owned();
    invoke(
        &[
            "--objective",
            "analytic",
            "--method",
            "ga",
            "--generations",
            "20",
            "--population",
            "200",
            "--seed",
            "1",
            "--quiet",
            "--out",
            &dir_s,
        ],
        super::optimize::run,
    )?;
    summary.push((
        "report GA, analytic objective".into(),
        "history in optimize_analytic/history.svg".into(),
    ));
    Ok(())
}

/// 7. The AX-12+ schedule for the prototype, with its feasibility report.
pub fn schedule(out: &Path, summary: &mut Vec<(String, String)>) -> anyhow::Result<()> {
    println!("\n7. AX-12+ schedule for the prototype (the report's 2 poses at 2.25 Hz)");
    let file = out.join("prototype_schedule.csv");
    let file_s = file.to_string_lossy().into_owned();
    let plot_s = out
        .join("prototype_servos.svg")
        .to_string_lossy()
        .into_owned();
    let code = invoke(
        &[
            "--preset",
            "prototype-icosahedron",
            "--format",
            "csv",
            "--allow-infeasible",
            "--no-closed-loop",
            "--out",
            &file_s,
            "--plot",
            &plot_s,
        ],
        super::schedule::run,
    )?;
    summary.push((
        "prototype AX-12+ schedule".into(),
        if code == std::process::ExitCode::SUCCESS {
            "written (see the feasibility report above)".into()
        } else {
            "failed".into()
        },
    ));
    Ok(())
}

/// Sides of the demo's map: faces per 30 s of `octagon-rolling` over omega x r1.
pub const MAP_SIDE: usize = 20;

/// 8. Where the octagon's gait rolls: `polyroll sweep` over (drive.omega, drive.r1).
pub fn map(out: &Path, summary: &mut Vec<(String, String)>) -> anyhow::Result<()> {
    println!(
        "\n8. where octagon-rolling rolls: faces per 30 s over drive.omega x drive.r1 ({MAP_SIDE} x {MAP_SIDE} rollouts)"
    );
    let dir = out.join("map_octagon");
    let dir_s = dir.to_string_lossy().into_owned();
    let grid = format!("drive.omega=7:12:{MAP_SIDE},drive.r1=0.05:0.14:{MAP_SIDE}");
    let start = std::time::Instant::now();
    invoke(
        &[
            "--preset",
            "octagon-rolling",
            "--grid",
            &grid,
            "--metric",
            "faces_net",
            "--quiet",
            "--out",
            &dir_s,
        ],
        super::sweep::run,
    )?;
    summary.push((
        "map: faces over omega x r1".into(),
        format!(
            "map_octagon/map_faces_net.svg ({:.0} s)",
            start.elapsed().as_secs_f64()
        ),
    ));
    Ok(())
}

/// The 3D replay of a rollout: `{file}_replay.html`.
pub fn replay(
    out: &Path,
    file: &str,
    name: &str,
    robot: &polyroll_model::Robot,
    rollout: &polyroll_model::rollout::Rollout,
) -> anyhow::Result<()> {
    let scene =
        crate::replay::scene_from_rollout(robot, &rollout.trajectory, format!("demo: {name}"));
    std::fs::write(
        out.join(format!("{file}_replay.html")),
        crate::replay::replay_html(&scene),
    )?;
    Ok(())
}

/// index.html linking every file of the report folder.
pub fn index(out: &Path, summary: &[(String, String)]) -> anyhow::Result<()> {
    let mut files: Vec<String> = std::fs::read_dir(out)?
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n != "index.html")
        .collect();
    files.sort();
    let esc = |s: &str| {
        s.replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;")
    };
    let mut html = String::from(
        "<!doctype html><meta charset=utf-8><title>polyroll demo</title>\
         <style>body{font-family:sans-serif;max-width:60em;margin:2em auto}td{padding:2px 8px}\
         img{max-width:100%;border:1px solid #ccc;margin:8px 0}</style><h1>polyroll demo</h1><table>",
    );
    for (k, v) in summary {
        html.push_str(&format!("<tr><td>{}</td><td>{}</td></tr>", esc(k), esc(v)));
    }
    html.push_str("</table><h2>Files</h2><ul>");
    for f in &files {
        html.push_str(&format!("<li><a href=\"{0}\">{0}</a></li>", esc(f)));
    }
    html.push_str("</ul>");
    for f in files.iter().filter(|f| f.ends_with(".svg")) {
        html.push_str(&format!("<h3>{0}</h3><img src=\"{0}\">", esc(f)));
    }
    std::fs::write(out.join("index.html"), html)?;
    Ok(())
}

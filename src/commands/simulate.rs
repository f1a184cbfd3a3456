//! `polyroll simulate`: one rollout, its summary and trajectory.

use super::source::ConfigSource;
use anyhow::Context;
use clap::Args;
use polyroll_model::{Robot, rollout};
use std::process::ExitCode;

/// Arguments of `polyroll simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub source: ConfigSource,
    /// Time step h, in s (overrides sim.dt; `1/60` is accepted).
    #[arg(long, value_name = "S", value_parser = step)]
    pub dt: Option<f64>,
    /// Simulated duration, in s (overrides sim.duration).
    #[arg(long, value_name = "S")]
    pub duration: Option<f64>,
    /// Print the summary as one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Write trajectory.csv, trajectory.svg and summary.json to this folder.
    #[arg(long, value_name = "DIR")]
    pub out: Option<std::path::PathBuf>,
    /// Stop with an error once the rollout has taken this many wall-clock seconds.
    #[arg(long, value_name = "S")]
    pub max_wall_seconds: Option<f64>,
    /// Write a self-contained 3D replay (one HTML file; open it in a browser) to this file.
    #[arg(long, value_name = "FILE.html")]
    pub replay: Option<std::path::PathBuf>,
}

/// A number or a fraction (`1/60`); its range is sim.dt's, checked with the configuration.
fn step(text: &str) -> Result<f64, String> {
    polyroll_model::config::parse_number(text)
        .ok_or_else(|| format!("{text:?} is not a number or a fraction like 1/60"))
}

/// A number as a TOML value, so that the configuration's own range check reports it (NaN
/// and infinities in TOML's spelling; finite values in Rust's, which always has a '.' or an
/// exponent and reads back exactly).
fn toml_number(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{v:?}")
    }
}

/// Whether two paths name the same place, as written (`run` and `run/` and `./run`).
fn same_path(a: &std::path::Path, b: &std::path::Path) -> bool {
    let norm = |p: &std::path::Path| {
        p.components()
            .filter(|c| !matches!(c, std::path::Component::CurDir))
            .collect::<std::path::PathBuf>()
    };
    norm(a) == norm(b)
}

/// Runs the command.
pub fn run(args: &SimulateArgs) -> anyhow::Result<ExitCode> {
    if let Some(dir) = &args.out {
        super::output::check_dir("--out", dir)?;
    }
    if let Some(file) = &args.replay {
        // A replay inside the --out folder that this run creates: that folder was checked.
        let in_new_out = args
            .out
            .as_ref()
            .is_some_and(|dir| !dir.exists() && file.parent().is_some_and(|p| same_path(p, dir)));
        if !in_new_out {
            super::output::check_file("--replay", file)?;
        }
    }
    let mut source = args.source.clone();
    if let Some(dt) = args.dt {
        source.overrides.push(format!("sim.dt={}", toml_number(dt)));
    }
    if let Some(d) = args.duration {
        source
            .overrides
            .push(format!("sim.duration={}", toml_number(d)));
    }
    if let Some(w) = args.max_wall_seconds
        && !(w > 0.0 && w <= 1e6)
    {
        anyhow::bail!("--max-wall-seconds {w} is out of range: allowed (0, 1000000]");
    }
    let config = source.load()?;
    let robot = Robot::build(&config)?;
    // A rate the user asked for that the step cannot give (the default rate is simply capped).
    if config.sim.sample_rate != polyroll_model::config::DEFAULT_SAMPLE_RATE
        && config.sim.sample_rate * config.sim.dt > 1.0 + 1e-9
    {
        eprintln!(
            "warning: sim.sample_rate = {} Hz is above 1 / sim.dt = {} Hz: the trajectory is \
             sampled every step instead",
            config.sim.sample_rate,
            1.0 / config.sim.dt
        );
    }
    if (args.out.is_some() || args.replay.is_some())
        && config.sim.sample_rate * config.sim.duration < 1.0
    {
        eprintln!(
            "warning: sim.sample_rate = {} Hz takes no trajectory sample after t = 0 in \
             sim.duration = {} s (the next is at 1 / sim.sample_rate)",
            config.sim.sample_rate, config.sim.duration
        );
    }
    tracing::info!(
        dt = config.sim.dt,
        duration = config.sim.duration,
        "rollout starts"
    );
    // A progress bar on a terminal once the run looks longer than a few seconds.
    let bar = std::io::IsTerminal::is_terminal(&std::io::stderr()).then(|| {
        let b = indicatif::ProgressBar::hidden();
        b.set_length(1000);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:30} {percent:>3}% simulated, eta {eta}")
                .expect("valid template"),
        );
        b
    });
    let mut on_progress = |done: f64, wall: f64| {
        if let Some(b) = &bar {
            if b.is_hidden() && wall / done.max(1e-9) > 3.0 {
                b.set_draw_target(indicatif::ProgressDrawTarget::stderr());
            }
            b.set_position((done * 1000.0) as u64);
        }
    };
    let mut watch = rollout::Watch {
        max_wall_s: args.max_wall_seconds,
        progress: Some(&mut on_progress),
    };
    let result = rollout::run_watched(
        &robot,
        config.sim.dt,
        config.sim.duration,
        args.out.is_some() || args.replay.is_some(),
        &mut watch,
    );
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let result = result?;
    tracing::info!(
        wall_s = result.summary.wall_time_s,
        steps = result.summary.steps,
        fast_path = result.summary.fast_path_fraction,
        "rollout done"
    );
    let s = &result.summary;
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        std::fs::write(
            dir.join("trajectory.csv"),
            rollout::trajectory_csv(&result.trajectory),
        )?;
        std::fs::write(dir.join("summary.json"), serde_json::to_string_pretty(s)?)?;
        let roll: Vec<f64> = result.trajectory.iter().map(|x| x.roll_angle_rad).collect();
        let title = match &source.preset {
            Some(p) => format!("trajectory: {p}"),
            None => "trajectory".to_string(),
        };
        std::fs::write(
            dir.join("trajectory.svg"),
            crate::plots::trajectory_svg(&result.trajectory, &roll, &title)?,
        )?;
    }
    if let Some(path) = &args.replay {
        let title = match &source.preset {
            Some(p) => format!("simulate: {p}"),
            None => "simulate".to_string(),
        };
        let scene = crate::replay::scene_from_rollout(&robot, &result.trajectory, title);
        std::fs::write(path, crate::replay::replay_html(&scene))
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(s)?);
    } else {
        // (The simulated time summed step by step, shown to 1 ns: 2 s, not 1.9999999999999978 s.)
        println!(
            "{} s at h = {} s ({} steps, {:.2} s wall)",
            (s.duration_s * 1e9).round() / 1e9,
            s.dt,
            s.steps,
            s.wall_time_s
        );
        println!(
            "  displacement [{:+.3}, {:+.3}, {:+.3}] m, roll {:+.2} rad, rotation {:.2} rad",
            s.displacement_m[0],
            s.displacement_m[1],
            s.displacement_m[2],
            s.roll_angle_rad,
            s.rotation_angle_rad
        );
        println!(
            "  faces net {:+}, face changes {}, slip ratio {:.2}",
            s.faces_net, s.face_changes, s.slip_ratio
        );
        println!(
            "  airborne {:.2} s, hops {} ({} above 1 cm), max clearance {:.4} m",
            s.airborne_time_s, s.hops, s.hops_above_1cm, s.max_clearance_m
        );
        println!(
            "  mass excursion {:.4} m, contained {}, max spring force {:.1} N",
            s.max_mass_excursion_m, s.mass_contained, s.max_spring_force_n
        );
        println!(
            "  fitness: report Eq. 12 {:.4} (exact angle {:.4}), polyroll {:.3}",
            s.fitness_seed_eq12, s.fitness_seed_eq12_exact_angle, s.fitness
        );
    }
    Ok(ExitCode::SUCCESS)
}

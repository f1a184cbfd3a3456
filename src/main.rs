//! `polyroll`: the command-line program. A thin shell over the library crates: it parses
//! arguments, reads configurations, prints and writes files; no physics lives here.

mod commands;
mod plots;
mod replay;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Simulate, optimize and drive resonant rolling polyhedra.
#[derive(Debug, Parser)]
#[command(name = "polyroll", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// The main job: a tour of what polyroll does.
    Demo(commands::demo::DemoArgs),
    /// Geometry of a frame: radii, volume, dihedral angle, edge positions (the report's Table 1).
    Geometry(commands::geometry::GeometryArgs),
    /// The report's analytical model (MATLAB listings): moments, friction needed, checks.
    Analyze(commands::analyze::AnalyzeArgs),
    /// Simulate a design in the engine: Euler-free metrics, trajectory.
    Simulate(commands::simulate::SimulateArgs),
    /// List the built-in presets.
    Presets(commands::presets::PresetsArgs),
    /// Validate the engine against closed forms (tip limits, incline, rolling, energy).
    Validate(commands::validate::ValidateArgs),
    /// Optimize a design or gait (GA, CMA-ES, Nelder-Mead).
    Optimize(commands::optimize::OptimizeArgs),
    /// The AX-12+ servos on a serial port: scan, set fields, or emulate a bus on a pty.
    Servos(commands::servos::ServosArgs),
    /// Stream a schedule to the servos, log what they did, stop safely.
    Play(commands::play::PlayArgs),
    /// A 1D or 2D grid of rollouts over config fields: sweep.csv and one map per metric.
    Sweep(commands::sweep::SweepArgs),
    /// AX-12+ servo schedules for the prototype (CSV, RoboPlus .mtn, SYNC_WRITE packets).
    Schedule(commands::schedule::ScheduleArgs),
}

fn main() -> ExitCode {
    // `polyroll ... | head`: stdout closed early is not a crash. Rust ignores SIGPIPE, so the
    // next print panics; end quietly, with the shell's status for a broken pipe (128 + 13).
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let text = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        if text.starts_with("failed printing to stdout") && text.contains("Broken pipe") {
            std::process::exit(141);
        }
        default_hook(info);
    }));
    // Verbosity as RUST_LOG says (e.g. RUST_LOG=info or RUST_LOG=polyroll=debug); quiet otherwise.
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("warn")),
        )
        .with_writer(std::io::stderr)
        .init();
    // Negative numbers are values, not flags (`--set` aside, e.g. `--dt -1` must reach the
    // range check and its message).
    fn negatives(c: clap::Command) -> clap::Command {
        c.allow_negative_numbers(true).mut_subcommands(negatives)
    }
    let parsed = negatives(<Cli as clap::CommandFactory>::command())
        .try_get_matches()
        .and_then(|m| <Cli as clap::FromArgMatches>::from_arg_matches(&m));
    let cli = match parsed {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                let _ = e.print();
                return ExitCode::from(2);
            }
            // One line, like every other error: the parser's first line without its usage block.
            let text = e.to_string();
            let first = text.lines().next().unwrap_or("invalid arguments");
            eprintln!("{first} (see --help)");
            return ExitCode::from(2);
        }
    };
    tracing::debug!(?cli, "arguments");
    let result = match &cli.command {
        Command::Demo(a) => commands::demo::run(a),
        Command::Geometry(a) => commands::geometry::run(a),
        Command::Analyze(a) => commands::analyze::run(a),
        Command::Simulate(a) => commands::simulate::run(a),
        Command::Presets(a) => commands::presets::run(a),
        Command::Validate(a) => commands::validate::run(a),
        Command::Optimize(a) => commands::optimize::run(a),
        Command::Schedule(a) => commands::schedule::run(a),
        Command::Sweep(a) => commands::sweep::run(a),
        Command::Servos(a) => commands::servos::run(a),
        Command::Play(a) => commands::play::run(a),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

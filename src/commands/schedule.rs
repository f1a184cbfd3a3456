//! `polyroll schedule`: AX-12+ commands for a design's drive (CSV, RoboPlus `.mtn`, SYNC_WRITE
//! packets) with a feasibility report, sizing and the closed-loop check.
//!
//! A thin shell over `polyroll-hardware`: it loads the configuration, builds the robot, turns the
//! options into a `ScheduleOptions`, and prints the library's `ScheduleReport`. Output: with
//! `--out FILE` the export goes to the file (a syncwrite export writes FILE and FILE.txt, its hex
//! dump) and the report to stdout; without it the export goes to stdout (the hex dump for
//! syncwrite) and the text report to stderr; `--json` prints the report as JSON on stdout (and
//! writes the export only with `--out`). Exit status 1 if the schedule is infeasible (nothing is
//! written) unless `--allow-infeasible`.

use super::source::ConfigSource;
use anyhow::{Context, bail};
use clap::{Args, ValueEnum};
use polyroll_hardware::{
    DesignSchedule, Schedule, ScheduleRequest, ServoId, schedule_design, schedule_to_csv,
    schedule_to_hex_dump, schedule_to_motion, schedule_to_syncwrite_bytes, string_count,
};
use std::process::ExitCode;

/// Export formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// t_s, then goal and speed per servo ID.
    Csv,
    /// RoboPlus Motion pages (at most 7 steps each, chained to loop).
    Mtn,
    /// Dynamixel Protocol 1.0 SYNC_WRITE packets (binary, plus a hex dump).
    Syncwrite,
}

/// How the schedule is cut from the design: servos, pulleys, supply, steps (shared by
/// `schedule` and `play`).
#[derive(Debug, Args, Clone)]
pub struct ScheduleShape {
    /// Number of servos; must match the strings (12 for an icosahedron, 4 for the octagon).
    #[arg(long, value_name = "N")]
    pub servos: Option<usize>,
    /// Servo IDs in string order: a range `1..12` (inclusive) or a list `1,2,3,4`.
    #[arg(long, value_name = "IDS")]
    pub ids: Option<String>,
    /// The servo: ax12 (the prototype's AX-12+), ax18a or mx28 (default: the design's
    /// `[servos]`, else ax12).
    #[arg(long, value_name = "NAME")]
    pub servo: Option<String>,
    /// Pulley radius at the string, in m (default: the design's `[servos]`, else the report's
    /// Eq. 13, 0.09 m per 1023 ticks).
    #[arg(long, value_name = "M")]
    pub pulley_radius: Option<f64>,
    /// Supply voltage, in V, within the servo's range (default: the design's `[servos]`, else
    /// 11.1; 9-12 for the AX servos).
    #[arg(long, value_name = "V")]
    pub voltage: Option<f64>,
    /// Load derating: fraction of the no-load speed reachable under load, in (0, 1].
    #[arg(long, value_name = "ETA", default_value_t = 1.0)]
    pub load_derating: f64,
    /// Steps per drive cycle (default: the design's `[servos]`, else the report's 2; .mtn
    /// needs a step time >= 0.072 s).
    #[arg(long, value_name = "K")]
    pub steps_per_cycle: Option<usize>,
    /// Drive cycles in the export, or loops of a face sequence (players loop it).
    #[arg(long, value_name = "C", default_value_t = 1)]
    pub cycles: usize,
    /// Exit radius of the strings on the moving mass, in m (default: mass.strings.exit_radius,
    /// or the mass radius for a design without strings).
    #[arg(long, value_name = "M")]
    pub exit_radius: Option<f64>,
    /// Write Moving Speed 0 ("no speed control": each servo as fast as it can).
    #[arg(long)]
    pub no_speed_control: bool,
}

/// Arguments of `polyroll schedule`.
#[derive(Debug, Args)]
pub struct ScheduleArgs {
    #[command(flatten)]
    pub source: ConfigSource,
    #[command(flatten)]
    pub shape: ScheduleShape,
    /// Export format.
    #[arg(long, value_enum, default_value_t = Format::Csv)]
    pub format: Format,
    /// Write the export to this file (syncwrite: also FILE.txt, the hex dump).
    #[arg(long, value_name = "FILE")]
    pub out: Option<std::path::PathBuf>,
    /// Print the report as one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Write the export and exit 0 even if the servos are too slow for it.
    #[arg(long)]
    pub allow_infeasible: bool,
    /// Also write the servo positions over one cycle and the speeds needed as SVG; for a strings
    /// design (closed loop run), with the co-simulated horns of the last whole cycle: executed
    /// positions over the goals, executed peak speeds beside those needed.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<std::path::PathBuf>,
    /// Skip the closed-loop rollouts (faster).
    #[arg(long)]
    pub no_closed_loop: bool,
}

/// Parses `1..12`, `1..=12` or `1,2,3`.
pub fn parse_ids(text: &str) -> anyhow::Result<Vec<ServoId>> {
    let raw: Vec<u8> = if let Some((lo, hi)) = text.split_once("..") {
        let hi = hi.strip_prefix('=').unwrap_or(hi);
        let id = |v: &str, what: &str| -> anyhow::Result<u8> {
            v.trim()
                .parse::<u8>()
                .ok()
                .filter(|&i| i <= ServoId::MAX_SERVO_ID)
                .with_context(|| {
                    format!(
                        "--ids {text}: range {what} {:?} is out of range: allowed 0..=253",
                        v.trim()
                    )
                })
        };
        let (lo, hi) = (id(lo, "start")?, id(hi, "end")?);
        if lo > hi {
            bail!("--ids {text}: the range start {lo} is above its end {hi}");
        }
        (lo..=hi).collect()
    } else {
        text.split(',')
            .map(|id| {
                id.trim()
                    .parse::<u8>()
                    .ok()
                    .filter(|&i| i <= ServoId::MAX_SERVO_ID)
                    .with_context(|| {
                        format!("--ids {text}: {id:?} is out of range: allowed 0..=253")
                    })
            })
            .collect::<anyhow::Result<_>>()?
    };
    raw.into_iter()
        .map(|id| ServoId::new(id).with_context(|| format!("--ids {text}")))
        .collect()
}

/// Loads the design and cuts its schedule as `shape` says.
pub fn build(
    source: &ConfigSource,
    shape: &ScheduleShape,
    closed_loop: bool,
) -> anyhow::Result<DesignSchedule> {
    let config = source.load()?;
    if let Some(servos) = shape.servos {
        let count = string_count(&config, shape.exit_radius)?;
        if servos != count {
            bail!(
                "--servos {servos}: this design has {count} strings (12 for an icosahedron's \
                 vertices, 4 for the octagon's alternate sides)"
            );
        }
    }
    let request = ScheduleRequest {
        ids: shape.ids.as_deref().map(parse_ids).transpose()?,
        servo: shape.servo.clone(),
        pulley_radius_m: shape.pulley_radius,
        voltage_v: shape.voltage,
        load_derating: shape.load_derating,
        steps_per_cycle: shape.steps_per_cycle,
        cycles: shape.cycles,
        exit_radius_m: shape.exit_radius,
        no_speed_control: shape.no_speed_control,
        closed_loop,
    };
    schedule_design(&config, &request).map_err(|e| flag_error(e, shape))
}

/// Prefixes an error of the schedule's request with the command-line flag its field came
/// from, when that flag was given (else the value is the design's, and the field name says
/// so).
fn flag_error(e: polyroll_hardware::HardwareError, shape: &ScheduleShape) -> anyhow::Error {
    use polyroll_hardware::HardwareError as E;
    let field = match &e {
        E::OutOfRange { field, .. } | E::InvalidValue { field, .. } => field.as_str(),
        _ => "",
    };
    let flag = match field {
        "pulley_radius_m" if shape.pulley_radius.is_some() => Some("--pulley-radius"),
        "supply_voltage_v" if shape.voltage.is_some() => Some("--voltage"),
        "steps_per_cycle" if shape.steps_per_cycle.is_some() => Some("--steps-per-cycle"),
        "exit_radius_m" if shape.exit_radius.is_some() => Some("--exit-radius"),
        "load_derating" => Some("--load-derating"),
        "cycles" => Some("--cycles"),
        _ => None,
    };
    match flag {
        Some(f) => anyhow::anyhow!("{f}: {e}"),
        // A string whose length changes by more than the servo's travel covers (the report's
        // Eq. 13: 0.09 m per 1023 ticks), as a body-suspension design's would.
        None if field.starts_with("string length of servo") => anyhow::anyhow!(
            "{e}: the design's strings change length by more than the servos' travel; \
             --pulley-radius R (or servos.pulley_radius) sets the travel to R x 300 deg"
        ),
        None => anyhow::anyhow!(e),
    }
}

/// Runs the command.
pub fn run(args: &ScheduleArgs) -> anyhow::Result<ExitCode> {
    if let Some(f) = &args.out {
        super::output::check_file("--out", f)?;
        if args.format == Format::Syncwrite {
            let mut txt = f.clone().into_os_string();
            txt.push(".txt");
            super::output::check_file("--out (its hex dump)", std::path::Path::new(&txt))?;
        }
    }
    if let Some(f) = &args.plot {
        super::output::check_file("--plot", f)?;
    }
    let DesignSchedule {
        schedule,
        report,
        servo,
        servo_name,
        robot,
    } = build(&args.source, &args.shape, !args.no_closed_loop)?;
    let write = report.feasible || args.allow_infeasible;
    if let Some(path) = args.plot.as_ref().filter(|_| write) {
        // With the closed loop run (a strings design), the horns as the co-simulated servos
        // moved them over the last whole cycle, beside the goals.
        // (Goals alone, with a warning, if the duration holds no whole cycle to show.)
        let executed = report
            .closed_loop
            .is_some()
            .then(|| polyroll_hardware::executed_cycle(&robot, &schedule))
            .and_then(|r| {
                r.map_err(|e| eprintln!("warning: --plot shows the goals only: {e}"))
                    .ok()
            });
        let svg = crate::plots::servos_svg(
            &schedule,
            servo.speed_ceiling_units(),
            executed.as_deref(),
            &format!(
                "{} schedule: {}",
                match servo_name.as_str() {
                    "ax18a" => "AX-18A",
                    "mx28" => "MX-28",
                    _ => "AX-12+",
                },
                match report.loop_cycles {
                    1 => "one cycle".to_string(),
                    n => format!("one loop of {n} drive cycles (the face sequence)"),
                }
            ),
        )?;
        std::fs::write(path, svg).with_context(|| format!("writing {}", path.display()))?;
    }

    if write && (args.out.is_some() || !args.json) {
        export(args, &schedule)?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else if args.out.is_some() {
        print!("{}", report.to_text());
    } else {
        eprint!("{}", report.to_text());
    }
    if !report.feasible && !args.allow_infeasible {
        eprintln!("infeasible: nothing written (give --allow-infeasible to write it anyway)");
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}

/// Writes the export to `--out` or stdout.
fn export(args: &ScheduleArgs, schedule: &Schedule) -> anyhow::Result<()> {
    let text = match args.format {
        Format::Csv => schedule_to_csv(schedule),
        Format::Mtn => schedule_to_motion(schedule, "polyroll")
            .context("the .mtn export")?
            .to_mtn_string(),
        Format::Syncwrite => {
            let dump = schedule_to_hex_dump(schedule)?;
            if let Some(path) = &args.out {
                std::fs::write(path, schedule_to_syncwrite_bytes(schedule)?)
                    .with_context(|| format!("writing {}", path.display()))?;
                let mut hex_path = path.clone().into_os_string();
                hex_path.push(".txt");
                std::fs::write(&hex_path, dump)
                    .with_context(|| format!("writing {}", hex_path.to_string_lossy()))?;
                return Ok(());
            }
            dump
        }
    };
    match &args.out {
        Some(path) => {
            std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))
        }
        None => {
            print!("{text}");
            Ok(())
        }
    }
}

//! `polyroll play`: stream a schedule to the servos on a serial port, read back what they did,
//! and stop safely.

use super::schedule::{ScheduleShape, build};
use super::servos::PortArgs;
use super::source::ConfigSource;
use anyhow::{Context, bail};
use clap::Args;
use polyroll_hardware::play::{LogRow, PlayOptions, Playlist, play};
use polyroll_hardware::{parse_schedule_csv, protocol::bus_time_s};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Arguments of `polyroll play`.
#[derive(Debug, Args)]
pub struct PlayArgs {
    #[command(flatten)]
    pub port: PortArgs,
    #[command(flatten)]
    pub source: ConfigSource,
    #[command(flatten)]
    pub shape: ScheduleShape,
    /// A schedule CSV (as `schedule --format csv` writes it) instead of a design.
    #[arg(long, value_name = "FILE.csv", conflicts_with_all = ["config", "preset"])]
    pub schedule: Option<std::path::PathBuf>,
    /// Play even if the schedule is infeasible for the servos.
    #[arg(long)]
    pub allow_infeasible: bool,
    /// Print the packets and their timing; open no port.
    #[arg(long)]
    pub dry_run: bool,
    /// Write the log (t, id, goal, present position, speed, load, voltage, temperature) as CSV.
    #[arg(long, value_name = "FILE.csv")]
    pub log: Option<std::path::PathBuf>,
    /// Write goal vs present position per servo, and the tracking error, as SVG.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<std::path::PathBuf>,
    /// Turn the torque off after a stop (default: the servos hold their position).
    #[arg(long)]
    pub torque_off: bool,
}

fn playlist(args: &PlayArgs) -> anyhow::Result<Playlist> {
    if let Some(file) = &args.schedule {
        // The CSV fixes the servos, their IDs and the steps: the flags that cut a schedule from
        // a design have nothing to act on (the servo, its supply and derating still say which
        // speeds it reaches, for the check below).
        let s = &args.shape;
        for (given, flag) in [
            (s.servos.is_some(), "--servos"),
            (s.ids.is_some(), "--ids"),
            (s.pulley_radius.is_some(), "--pulley-radius"),
            (s.steps_per_cycle.is_some(), "--steps-per-cycle"),
            (s.exit_radius.is_some(), "--exit-radius"),
            (s.no_speed_control, "--no-speed-control"),
        ] {
            if given {
                bail!(
                    "{flag} does not apply to --schedule (the CSV gives the servos, their IDs and \
                     every step)"
                );
            }
        }
        let text =
            std::fs::read_to_string(file).with_context(|| format!("reading {}", file.display()))?;
        let csv = parse_schedule_csv(&text).with_context(|| file.display().to_string())?;
        let cycles = u32::try_from(args.shape.cycles)
            .ok()
            .filter(|c| (1..=100_000).contains(c))
            .with_context(|| {
                format!(
                    "--cycles {} is out of range: allowed 1..=100000",
                    args.shape.cycles
                )
            })?;
        let list = Playlist::from_csv(&csv, cycles).map_err(anyhow::Error::msg)?;
        let name = s.servo.clone().unwrap_or_else(|| "ax12".into());
        let servo = polyroll_hardware::ServoSpec::named(&name)
            .and_then(|v| {
                v.with_supply_voltage(
                    s.voltage
                        .unwrap_or(polyroll_hardware::ServoSpec::RECOMMENDED_SUPPLY_VOLTAGE_V),
                )
            })
            .and_then(|v| v.with_load_derating(s.load_derating))
            .context("the servo of --schedule's check (--servo, --voltage, --load-derating)")?;
        if let Some((step, id, need, ceiling)) = list.first_too_fast(&servo)
            && !args.allow_infeasible
        {
            bail!(
                "--schedule: step {step}, servo {id} needs {need:.0} speed units, above the \
                 {ceiling:.0} that {name} reaches at {} V (--servo and --voltage name the servo \
                 the CSV was cut for): the schedule is infeasible for the servos; give \
                 --allow-infeasible to play it anyway",
                servo.supply_voltage_v()
            );
        }
        return Ok(list);
    }
    let built = build(&args.source, &args.shape, false)?;
    if !built.report.feasible && !args.allow_infeasible {
        bail!(
            "the schedule is infeasible for the servos (see `polyroll schedule` with the same \
             options); give --allow-infeasible to play it anyway"
        );
    }
    Ok(Playlist::from_schedule(&built.schedule))
}

/// Runs the command.
pub fn run(args: &PlayArgs) -> anyhow::Result<ExitCode> {
    if let Some(f) = &args.log {
        super::output::check_file("--log", f)?;
    }
    if let Some(f) = &args.plot {
        super::output::check_file("--plot", f)?;
    }
    let list = playlist(args)?;
    if args.dry_run {
        let packet_s = bus_time_s(list.packet(0).encoded_len(), f64::from(args.port.baud))?;
        println!(
            "dry run: {} steps of {:.4} s to servos {:?}; each SYNC_WRITE {} bytes, {:.3} ms on the bus",
            list.steps.len(),
            list.step_s,
            list.servo_ids.iter().map(|i| i.get()).collect::<Vec<_>>(),
            list.packet(0).encoded_len(),
            packet_s * 1e3
        );
        for k in 0..list.steps.len() {
            let hex: Vec<String> = list
                .packet(k)
                .encode()
                .iter()
                .map(|b| format!("{b:02X}"))
                .collect();
            println!("t={:.6} {}", k as f64 * list.step_s, hex.join(" "));
        }
        return Ok(ExitCode::SUCCESS);
    }
    // The port first: a missing or unopenable one leaves no log file behind.
    let mut bus = args.port.open()?;
    let mut log_writer = match &args.log {
        Some(path) => {
            let mut w = csv::Writer::from_path(path)
                .with_context(|| format!("writing {}", path.display()))?;
            w.write_record([
                "t_s",
                "id",
                "goal",
                "present_position",
                "present_speed",
                "present_load",
                "voltage_v",
                "temperature_c",
                "read_t_s",
            ])?;
            Some(w)
        }
        None => None,
    };
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        let _ = ctrlc::set_handler(move || stop.store(true, Ordering::Relaxed));
    }
    let mut rows: Vec<LogRow> = Vec::new();
    let mut write_error = None;
    let report = play(
        &mut bus,
        &list,
        &PlayOptions {
            torque_off_at_stop: args.torque_off,
            ..PlayOptions::default()
        },
        &stop,
        &mut |row| {
            if let Some(w) = &mut log_writer
                && let Err(e) = w.write_record([
                    format!("{:.6}", row.t_s),
                    row.id.to_string(),
                    row.goal.to_string(),
                    row.present_position.to_string(),
                    row.present_speed.to_string(),
                    row.present_load.to_string(),
                    format!("{:.1}", row.voltage_v),
                    row.temperature_c.to_string(),
                    format!("{:.6}", row.read_t_s),
                ])
            {
                write_error.get_or_insert(e.to_string());
            }
            rows.push(row.clone());
        },
    );
    let report = match report {
        Ok(r) => r,
        Err(e) => {
            // A play that stopped before its first step leaves no header-only log behind.
            if rows.is_empty()
                && let Some(path) = &args.log
            {
                drop(log_writer);
                let _ = std::fs::remove_file(path);
            }
            bail!(e);
        }
    };
    if let Some(w) = &mut log_writer {
        w.flush()?;
    }
    if let Some(e) = write_error {
        bail!("writing the log: {e}");
    }
    if let Some(path) = &args.plot {
        std::fs::write(path, crate::plots::play_svg(&rows)?)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    let b = report.bus;
    println!(
        "{} steps streamed, {} deadline misses (largest lateness {:.2} ms), {} reads; bus: {} \
         packets, {} retries, {} timeouts, {} bad replies",
        report.steps,
        report.deadline_misses,
        report.max_lateness_s * 1e3,
        report.reads,
        b.sent,
        b.retries,
        b.timeouts,
        b.bad_replies
    );
    if let Some(reason) = report.stopped {
        bail!(
            "stopped after {} steps: {reason}; the servos were left {}",
            report.steps,
            if args.torque_off {
                "with torque off"
            } else {
                "holding their positions"
            }
        );
    }
    Ok(ExitCode::SUCCESS)
}

//! `polyroll servos`: the AX-12+ servos on a serial port (`scan`, `set`), and an emulated bus
//! on a pseudo-terminal for rehearsals and tests (`emulate`).

use anyhow::{Context, bail};
use clap::{Args, Subcommand};
use polyroll_hardware::bus::{Bus, BusConfig, open_port};
use polyroll_hardware::control_table as ct;
use polyroll_hardware::emulator::{Emulator, Faults, serve};
use polyroll_hardware::{ServoId, ServoSpec};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// The bus options shared by every command that opens a port.
#[derive(Debug, Args, Clone)]
pub struct PortArgs {
    /// The serial port: /dev/ttyUSB0 (USB2Dynamixel / U2D2), or the path `servos emulate` prints
    /// (required, except by `play --dry-run`).
    #[arg(long, value_name = "DEV")]
    pub port: Option<String>,
    /// Baud rate, in bit/s (AX-12+ default 1000000).
    #[arg(long, default_value_t = 1_000_000)]
    pub baud: u32,
    /// Retries after a timeout or a bad checksum (0..=10).
    #[arg(long, default_value_t = 2)]
    pub retries: u32,
    /// Allowance for the adapter's latency, in ms (FTDI's latency timer is 16 ms by default).
    #[arg(long, value_name = "MS", default_value_t = 20.0)]
    pub latency_ms: f64,
}

impl PortArgs {
    /// Opens the bus, checking the options first.
    pub fn open(&self) -> anyhow::Result<Bus<Box<dyn serialport::SerialPort>>> {
        if !(9600..=4_500_000).contains(&self.baud) {
            bail!(
                "--baud {} is out of range: allowed 9600..=4500000",
                self.baud
            );
        }
        if self.retries > 10 {
            bail!("--retries {} is out of range: allowed 0..=10", self.retries);
        }
        if !(0.0..=1000.0).contains(&self.latency_ms) {
            bail!(
                "--latency-ms {} is out of range: allowed 0..=1000",
                self.latency_ms
            );
        }
        let path = self
            .port
            .as_deref()
            .context("--port DEV is required: the servos' serial port, e.g. /dev/ttyUSB0 (`play --dry-run` needs none)")?;
        let port = open_port(path, self.baud)?;
        Ok(Bus::new(
            port,
            BusConfig {
                baud: self.baud,
                latency_s: self.latency_ms / 1e3,
                retries: self.retries,
                ..BusConfig::default()
            },
        ))
    }
}

/// Arguments of `polyroll servos`.
#[derive(Debug, Args)]
pub struct ServosArgs {
    #[command(subcommand)]
    pub command: ServosCommand,
}

/// The `servos` subcommands.
#[derive(Debug, Subcommand)]
pub enum ServosCommand {
    /// PING each ID and read model, firmware, angle limits, voltage and temperature.
    Scan(ScanArgs),
    /// Write control-table fields of some servos (range-checked).
    Set(SetArgs),
    /// Emulate AX-12+ servos on a pseudo-terminal and print its path.
    Emulate(EmulateArgs),
}

/// Arguments of `servos scan`.
#[derive(Debug, Args)]
pub struct ScanArgs {
    #[command(flatten)]
    pub port: PortArgs,
    /// IDs to try: `1..12` (inclusive) or `1,2,3`.
    #[arg(long, default_value = "1..12")]
    pub ids: String,
    /// Print the table as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of `servos set`.
#[derive(Debug, Args)]
pub struct SetArgs {
    #[command(flatten)]
    pub port: PortArgs,
    /// IDs to write: `1..12` or `1,2,3`.
    #[arg(long)]
    pub ids: String,
    /// Compliance slope, both directions (1..=254; the AX-12+ uses 2, 4, 8, 16, 32, 64, 128).
    #[arg(long)]
    pub compliance_slope: Option<u16>,
    /// Compliance margin, both directions, in ticks (0..=255).
    #[arg(long)]
    pub compliance_margin: Option<u16>,
    /// Punch (0..=1023).
    #[arg(long)]
    pub punch: Option<u16>,
    /// Torque limit (0..=1023).
    #[arg(long)]
    pub torque_limit: Option<u16>,
    /// Moving Speed (1..=1023; 0, "no speed control", is refused).
    #[arg(long)]
    pub moving_speed: Option<u16>,
    /// Torque on or off.
    #[arg(long, value_name = "on|off")]
    pub torque: Option<String>,
    /// Goal Position, in ticks (within each servo's CW/CCW angle limits).
    #[arg(long)]
    pub goal: Option<u16>,
}

/// Arguments of `servos emulate`.
#[derive(Debug, Args)]
pub struct EmulateArgs {
    /// Serve on a new pseudo-terminal and print its path (the only transport).
    #[arg(long)]
    pub pty: bool,
    /// Emulated IDs: `1..12` or `1,2,3`.
    #[arg(long, default_value = "1..12")]
    pub ids: String,
    /// Supply voltage, in V (9-12): it sets the speed ceiling (59 rpm x V / 12).
    #[arg(long, default_value_t = ServoSpec::RECOMMENDED_SUPPLY_VOLTAGE_V)]
    pub voltage: f64,
    /// Faults: `drop:N`, `corrupt:N`, `late:N[@S]`, `overload:ID[@AFTER]` (comma separated).
    #[arg(long, default_value = "")]
    pub fault: String,
    /// Stop after this many seconds (default: until Ctrl-C).
    #[arg(long, value_name = "S")]
    pub for_seconds: Option<f64>,
    /// Stop when standard input reaches its end (for scripts and tests that drive the emulator).
    #[arg(long)]
    pub stop_on_stdin_eof: bool,
    /// Write every instruction packet received, as hex lines, to this file at the end.
    #[arg(long, value_name = "FILE")]
    pub record: Option<std::path::PathBuf>,
}

/// Parses IDs like `schedule --ids`.
fn ids(text: &str) -> anyhow::Result<Vec<ServoId>> {
    super::schedule::parse_ids(text)
}

/// Runs the command.
pub fn run(args: &ServosArgs) -> anyhow::Result<ExitCode> {
    match &args.command {
        ServosCommand::Scan(a) => scan(a),
        ServosCommand::Set(a) => set(a),
        ServosCommand::Emulate(a) => emulate(a),
    }
}

fn scan(args: &ScanArgs) -> anyhow::Result<ExitCode> {
    let ids = ids(&args.ids)?;
    let mut bus = args.port.open()?;
    let mut found = Vec::new();
    for id in &ids {
        if bus.ping(*id)? {
            found.push(bus.identify(*id)?);
        }
    }
    if found.is_empty() {
        bail!(
            "no servo answered on {} at {} baud (IDs {}..={}): check the supply, the wiring \
             and --baud",
            args.port.port.as_deref().unwrap_or_default(),
            args.port.baud,
            ids.first().map_or(0, |i| i.get()),
            ids.last().map_or(0, |i| i.get())
        );
    }
    if args.json {
        let out = serde_json::json!({ "servos": found, "bus": {
            "sent": bus.stats().sent, "retries": bus.stats().retries,
            "timeouts": bus.stats().timeouts, "bad_replies": bus.stats().bad_replies } });
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!(
            "{:>4} {:>6} {:>9} {:>9} {:>9} {:>8} {:>6}",
            "id", "model", "firmware", "cw limit", "ccw limit", "voltage", "temp"
        );
        for s in &found {
            println!(
                "{:>4} {:>6} {:>9} {:>9} {:>9} {:>6.1} V {:>4} C",
                s.id,
                s.model_number,
                s.firmware,
                s.cw_limit,
                s.ccw_limit,
                s.voltage_v,
                s.temperature_c
            );
        }
        println!(
            "{} servos found on {}",
            found.len(),
            args.port.port.as_deref().unwrap_or_default()
        );
    }
    Ok(ExitCode::SUCCESS)
}

fn set(args: &SetArgs) -> anyhow::Result<ExitCode> {
    let ids = ids(&args.ids)?;
    let check = |name: &str, v: Option<u16>, lo: u16, hi: u16| -> anyhow::Result<()> {
        if let Some(v) = v
            && !(lo..=hi).contains(&v)
        {
            bail!("--{name} {v} is out of range: allowed {lo}..={hi}");
        }
        Ok(())
    };
    check("compliance-slope", args.compliance_slope, 1, 254)?;
    check("compliance-margin", args.compliance_margin, 0, 255)?;
    check("punch", args.punch, 0, 1023)?;
    check("torque-limit", args.torque_limit, 0, 1023)?;
    check("moving-speed", args.moving_speed, 1, 1023)?;
    check("goal", args.goal, 0, 1023)?;
    let torque = match args.torque.as_deref() {
        None => None,
        Some("on") => Some(1u8),
        Some("off") => Some(0u8),
        Some(other) => bail!("--torque {other:?}: allowed on, off"),
    };
    if [
        args.compliance_slope,
        args.compliance_margin,
        args.punch,
        args.torque_limit,
        args.moving_speed,
        args.goal,
    ]
    .iter()
    .all(Option::is_none)
        && torque.is_none()
    {
        bail!(
            "servos set: nothing to write; give at least one of --compliance-slope, \
             --compliance-margin, --punch, --torque-limit, --moving-speed, --torque, --goal"
        );
    }
    let mut bus = args.port.open()?;
    for id in ids {
        let info = bus.identify(id)?;
        if let Some(g) = args.goal
            && !(info.cw_limit..=info.ccw_limit).contains(&g)
        {
            bail!(
                "--goal {g} for servo {id} is out of range: allowed {}..={} (its angle limits)",
                info.cw_limit,
                info.ccw_limit
            );
        }
        let byte = |v: u16| [v as u8];
        if let Some(v) = args.compliance_slope {
            bus.write(id, ct::CW_COMPLIANCE_SLOPE, &[byte(v)[0], byte(v)[0]])?;
        }
        if let Some(v) = args.compliance_margin {
            bus.write(id, ct::CW_COMPLIANCE_MARGIN, &[byte(v)[0], byte(v)[0]])?;
        }
        if let Some(v) = args.punch {
            bus.write(id, ct::PUNCH, &v.to_le_bytes())?;
        }
        if let Some(v) = args.torque_limit {
            bus.write(id, ct::TORQUE_LIMIT, &v.to_le_bytes())?;
        }
        if let Some(v) = args.moving_speed {
            bus.write(id, ct::MOVING_SPEED, &v.to_le_bytes())?;
        }
        if let Some(t) = torque {
            bus.write(id, ct::TORQUE_ENABLE, &[t])?;
        }
        if let Some(g) = args.goal {
            bus.write(id, ct::GOAL_POSITION, &g.to_le_bytes())?;
        }
        println!("servo {id}: written");
    }
    Ok(ExitCode::SUCCESS)
}

fn emulate(args: &EmulateArgs) -> anyhow::Result<ExitCode> {
    if !args.pty {
        bail!("servos emulate: give --pty (the emulator serves on a pseudo-terminal)");
    }
    let ids: Vec<u8> = ids(&args.ids)?.into_iter().map(|i| i.get()).collect();
    if let Some(f) = &args.record {
        super::output::check_file("--record", f)?;
    }
    let faults = Faults::parse(&args.fault).map_err(anyhow::Error::msg)?;
    if let Some(s) = args.for_seconds
        && !(s > 0.0 && s <= 86_400.0)
    {
        bail!("--for-seconds {s} is out of range: allowed (0, 86400]");
    }
    let mut emulator = Emulator::new(&ids, args.voltage, faults).map_err(anyhow::Error::msg)?;
    let (mut master, slave) = serialport::TTYPort::pair().context("opening a pseudo-terminal")?;
    let path = serialport::SerialPort::name(&slave).context("the pseudo-terminal has no name")?;
    println!("{path}");
    use std::io::Write;
    std::io::stdout().flush()?;
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        let _ = ctrlc::set_handler(move || stop.store(true, Ordering::Relaxed));
    }
    if let Some(s) = args.for_seconds {
        let stop = stop.clone();
        std::thread::spawn(move || {
            std::thread::sleep(std::time::Duration::from_secs_f64(s));
            stop.store(true, Ordering::Relaxed);
        });
    }
    if args.stop_on_stdin_eof {
        let stop = stop.clone();
        std::thread::spawn(move || {
            let _ = std::io::copy(&mut std::io::stdin(), &mut std::io::sink());
            stop.store(true, Ordering::Relaxed);
        });
    }
    // The slave stays open here so that the pseudo-terminal survives clients that come and go.
    let result = serve(&mut master, &mut emulator, &stop);
    drop(slave);
    if let Some(file) = &args.record {
        let text: String = emulator
            .received
            .iter()
            .map(|p| {
                let hex: Vec<String> = p.iter().map(|b| format!("{b:02X}")).collect();
                hex.join(" ") + "\n"
            })
            .collect();
        std::fs::write(file, text).with_context(|| format!("writing {}", file.display()))?;
    }
    result.context("serving the emulated bus")?;
    Ok(ExitCode::SUCCESS)
}

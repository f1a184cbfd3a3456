//! `polyroll servos` and `polyroll play` against the AX-12+ emulator through a real
//! pseudo-terminal (`servos emulate --pty`): scan finds exactly the emulated servos; play logs
//! every step of every servo, the positions follow the goals within the emulated speed limit,
//! and the packets on the wire are `schedule --format syncwrite`'s bytes; injected faults end in
//! the documented behaviour.

mod common;

use common::{polyroll, scratch};

use std::io::{BufRead, BufReader};
use std::process::{Child, ChildStdin, Command, Stdio};

/// An emulator process; dropping it closes its stdin, which stops it.
struct Emulated {
    child: Child,
    stdin: Option<ChildStdin>,
    path: String,
}

impl Emulated {
    fn start(ids: &str, fault: &str, record: Option<&std::path::Path>) -> Self {
        let mut args = vec![
            "servos".to_string(),
            "emulate".into(),
            "--pty".into(),
            "--stop-on-stdin-eof".into(),
            "--ids".into(),
            ids.into(),
            "--fault".into(),
            fault.into(),
        ];
        if let Some(r) = record {
            args.push("--record".into());
            args.push(r.to_string_lossy().into_owned());
        }
        let mut child = Command::new(env!("CARGO_BIN_EXE_polyroll"))
            .args(&args)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .expect("emulator starts");
        let mut line = String::new();
        BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut line)
            .unwrap();
        let path = line.trim().to_string();
        assert!(path.starts_with("/dev/"), "emulator printed {path:?}");
        let stdin = child.stdin.take();
        Self { child, stdin, path }
    }

    /// Stops the emulator and waits for it (its --record file is then written).
    fn finish(mut self) {
        drop(self.stdin.take());
        let status = self.child.wait().unwrap();
        assert!(status.success());
    }
}

impl Drop for Emulated {
    fn drop(&mut self) {
        drop(self.stdin.take());
        let _ = self.child.wait();
    }
}

#[test]
fn scan_finds_exactly_the_emulated_servos_with_model_12() {
    let emu = Emulated::start("1..12", "", None);
    let (code, out, err) = polyroll(&[
        "servos", "scan", "--port", &emu.path, "--ids", "1..15", "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    let servos = j["servos"].as_array().unwrap();
    let ids: Vec<u64> = servos.iter().map(|s| s["id"].as_u64().unwrap()).collect();
    assert_eq!(ids, (1..=12).collect::<Vec<u64>>());
    assert!(servos.iter().all(|s| s["model_number"] == 12));
    assert!(servos.iter().all(|s| s["voltage_v"] == 11.1));
    emu.finish();
}

#[test]
fn dropped_corrupted_and_late_replies_are_retried_then_succeed() {
    for (fault, counter) in [
        ("drop:1", "timeouts"),
        ("corrupt:1", "bad_replies"),
        ("late:1@0.05", "timeouts"),
    ] {
        let emu = Emulated::start("1..3", fault, None);
        let (code, out, err) = polyroll(&[
            "servos", "scan", "--port", &emu.path, "--ids", "1..3", "--json",
        ]);
        assert_eq!(code, 0, "{fault}: {err}");
        let j: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(j["servos"].as_array().unwrap().len(), 3, "{fault}");
        assert!(j["bus"]["retries"].as_u64().unwrap() >= 1, "{fault}: {out}");
        assert!(j["bus"][counter].as_u64().unwrap() >= 1, "{fault}: {out}");
        emu.finish();
    }
}

#[test]
fn play_logs_every_step_follows_the_goals_and_sends_the_export_bytes() {
    let dir = scratch_dir("play");
    let record = dir.join("wire.txt");
    let log = dir.join("run.csv");
    let bin = dir.join("schedule.bin");
    let emu = Emulated::start("1..12", "", Some(&record));
    let common = [
        "--preset",
        "prototype-icosahedron",
        "--cycles",
        "3",
        "--steps-per-cycle",
        "4",
    ];
    let mut args = vec!["play", "--port", &emu.path, "--allow-infeasible"];
    args.extend(common);
    let log_s = log.to_string_lossy().into_owned();
    args.extend(["--log", &log_s]);
    let (code, out, err) = polyroll(&args);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("12 steps streamed"), "{out}");
    emu.finish();

    // Every step of every servo is logged.
    let mut csv = csv::Reader::from_path(&log).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .records()
        .map(|r| r.unwrap().iter().map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 12 * 12);
    // The present position moves toward the goal no faster than the emulated ceiling
    // (59 rpm x 11.1 / 12 = 54.6 rpm = 1117 ticks/s), between consecutive reads of a servo.
    let ticks_per_s = 54.575 * 6.0 / (300.0 / 1023.0);
    const JITTER_S: f64 = 0.02;
    for id in 1..=12 {
        let mine: Vec<&Vec<f64>> = rows.iter().filter(|r| r[1] == f64::from(id)).collect();
        assert_eq!(mine.len(), 12);
        for w in mine.windows(2) {
            // Between two reads the servo chases the earlier step's goal, then (after the
            // later step's packet) the later one.
            let (p0, p1, g0, goal) = (w[0][3], w[1][3], w[0][2], w[1][2]);
            let dt = w[1][8] - w[0][8];
            // The log's times are when each reply arrived at the host, the emulator moves on its
            // own clock: up to JITTER_S of scheduling delay on a loaded 2-core machine between
            // the two, plus 2 ticks of rounding.
            assert!(
                (p1 - p0).abs() <= ticks_per_s * (dt + JITTER_S) + 2.0,
                "servo {id}: {p0} -> {p1} in {dt} s"
            );
            let (lo, hi) = (p0.min(g0).min(goal) - 2.0, p0.max(g0).max(goal) + 2.0);
            assert!(
                lo <= p1 && p1 <= hi,
                "servo {id}: {p0} -> {p1}, goal {goal}"
            );
        }
    }

    // The SYNC_WRITE packets on the wire are the export's bytes.
    let mut sargs = vec![
        "schedule",
        "--format",
        "syncwrite",
        "--allow-infeasible",
        "--no-closed-loop",
    ];
    sargs.extend(common);
    let bin_s = bin.to_string_lossy().into_owned();
    sargs.extend(["--out", &bin_s]);
    let (code, _, err) = polyroll(&sargs);
    assert_eq!(code, 0, "{err}");
    let export: Vec<u8> = std::fs::read(&bin).unwrap();
    let wire: Vec<u8> = std::fs::read_to_string(&record)
        .unwrap()
        .lines()
        .filter(|l| l.starts_with("FF FF FE"))
        .flat_map(|l| {
            l.split(' ')
                .map(|b| u8::from_str_radix(b, 16).unwrap())
                .collect::<Vec<u8>>()
        })
        .collect();
    assert_eq!(wire, export);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_overload_stops_the_play_naming_the_servo_and_the_others_hold() {
    let dir = scratch_dir("overload");
    let log = dir.join("run.csv");
    let log_s = log.to_string_lossy().into_owned();
    // Servo 5 overloads after 40 of its instructions: well into the streaming.
    let emu = Emulated::start("1..12", "overload:5@40", None);
    let (code, out, err) = polyroll(&[
        "play",
        "--port",
        &emu.path,
        "--allow-infeasible",
        "--preset",
        "prototype-icosahedron",
        "--cycles",
        "20",
        "--log",
        &log_s,
    ]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(err.contains("servo 5 reports overload"), "{err}");
    assert!(err.contains("holding their positions"), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    emu.finish();
}

#[test]
fn a_missing_servo_is_named_and_nothing_moves() {
    let emu = Emulated::start("1..11", "", None);
    let (code, _, err) = polyroll(&[
        "play",
        "--port",
        &emu.path,
        "--allow-infeasible",
        "--preset",
        "prototype-icosahedron",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("servo 12: no reply to READ"), "{err}");
    emu.finish();
}

#[test]
fn bad_options_exit_2_with_one_line() {
    for (args, needle) in [
        (
            vec![
                "servos",
                "scan",
                "--port",
                "/dev/null-nothing",
                "--baud",
                "5",
            ],
            "--baud 5 is out of range",
        ),
        (
            vec!["servos", "scan", "--port", "/dev/polyroll-no-such-port"],
            "/dev/polyroll-no-such-port",
        ),
        (
            vec![
                "servos",
                "set",
                "--port",
                "/dev/x",
                "--ids",
                "1",
                "--moving-speed",
                "0",
            ],
            "--moving-speed 0 is out of range: allowed 1..=1023",
        ),
        (
            vec!["servos", "emulate", "--pty", "--fault", "melt:1"],
            "--fault \"melt\"",
        ),
        (
            vec![
                "play",
                "--preset",
                "prototype-icosahedron",
                "--allow-infeasible",
            ],
            "--port DEV is required",
        ),
        (
            vec![
                "play",
                "--preset",
                "prototype-icosahedron",
                "--port",
                "/dev/x",
            ],
            "infeasible",
        ),
    ] {
        let (code, out, err) = polyroll(&args);
        assert_eq!(code, 2, "{args:?}: {out}{err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn ctrl_c_stops_the_play_safely() {
    let emu = Emulated::start("1..12", "", None);
    let child = Command::new(env!("CARGO_BIN_EXE_polyroll"))
        .args([
            "play",
            "--port",
            &emu.path,
            "--allow-infeasible",
            "--preset",
            "prototype-icosahedron",
            "--cycles",
            "200",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Into the streaming (the approach takes a few seconds), then SIGINT.
    std::thread::sleep(std::time::Duration::from_secs(6));
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("interrupted") && err.contains("holding their positions"),
        "{err}"
    );
    emu.finish();
}

/// A scratch folder, created (removed when the guard drops).
fn scratch_dir(name: &str) -> common::Scratch {
    let dir = scratch(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A schedule CSV is checked against the servo it is played on (it holds no servo model): the
/// report's prototype schedule is refused for the AX-12+ unless --allow-infeasible, the
/// AX-18A schedule of prototype-rolling plays on the AX-18A, and the flags that cut a schedule
/// from a design are refused beside it.
#[test]
fn a_schedule_csv_is_checked_against_the_servo_it_plays_on() {
    let dir = scratch_dir("csv-check");
    let cut = |preset: &str, name: &str| {
        let file = dir.join(name);
        let (code, _, err) = polyroll(&[
            "schedule",
            "--preset",
            preset,
            "--no-closed-loop",
            "--allow-infeasible",
            "--out",
            &file.to_string_lossy(),
        ]);
        assert!(code == 0 || code == 1, "{err}");
        file.to_string_lossy().into_owned()
    };
    let slow = cut("prototype-icosahedron", "report.csv");
    let (code, _, err) = polyroll(&["play", "--dry-run", "--schedule", &slow]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("infeasible") && err.contains("ax12"), "{err}");
    let (code, _, err) = polyroll(&[
        "play",
        "--dry-run",
        "--schedule",
        &slow,
        "--allow-infeasible",
    ]);
    assert_eq!(code, 0, "{err}");
    let fast = cut("prototype-rolling", "rolling.csv");
    let (code, _, err) = polyroll(&["play", "--dry-run", "--schedule", &fast, "--servo", "ax18a"]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = polyroll(&["play", "--dry-run", "--schedule", &fast]);
    assert_eq!(code, 2, "AX-12+ too slow for the AX-18A schedule: {err}");
    let (code, _, err) = polyroll(&[
        "play",
        "--dry-run",
        "--schedule",
        &fast,
        "--servo",
        "ax18a",
        "--ids",
        "20..31",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--ids does not apply to --schedule"), "{err}");
}

/// A bus where no servo answers is an error, not "0 servos found" and exit 0; a play that
/// stops before its first step (the servos do not answer) leaves no header-only log.
#[test]
fn no_servo_answering_is_an_error_and_leaves_no_log() {
    let dir = scratch_dir("silent-bus");
    let emu = Emulated::start("1..3", "", None);
    let (code, _, err) = polyroll(&["servos", "scan", "--port", &emu.path, "--ids", "20..22"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("no servo answered"), "{err}");
    let log = dir.join("run.csv");
    let (code, _, err) = polyroll(&[
        "play",
        "--port",
        &emu.path,
        "--preset",
        "prototype-rolling",
        "--ids",
        "20..31",
        "--cycles",
        "1",
        "--log",
        &log.to_string_lossy(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(!log.exists(), "a header-only log was left: {err}");
    let (code, out, err) = polyroll(&["servos", "scan", "--port", &emu.path, "--ids", "1..3"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("3 servos found"), "{out}");
    emu.finish();
}

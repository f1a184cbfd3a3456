//! Bad input, generated: every numeric field of two presets (one with a body suspension, one
//! with strings) given NaN, infinities, 1e308 where the field has a finite range, the wrong type
//! and arrays of the wrong length; unknown keys; duplicate keys in a file; and bad counts,
//! ranges and paths for every subcommand. Each must exit 2 with one line on stderr that names
//! what was wrong, and write nothing. All failures are collected and reported together.

mod common;

use common::polyroll;

/// One bad input: the words, and a text the one-line error must contain.
struct Case {
    args: Vec<String>,
    needle: String,
}

fn case(args: &[&str], needle: &str) -> Case {
    Case {
        args: args.iter().map(|s| s.to_string()).collect(),
        needle: needle.to_string(),
    }
}

/// The numeric leaves (path, is_array_len) of a preset's configuration.
fn leaves(v: &serde_json::Value, prefix: &str, out: &mut Vec<(String, Option<usize>)>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                let p = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                leaves(x, &p, out);
            }
        }
        serde_json::Value::Number(_) => out.push((prefix.to_string(), None)),
        serde_json::Value::Array(a) if a.iter().all(|x| x.is_number()) && !a.is_empty() => {
            out.push((prefix.to_string(), Some(a.len())))
        }
        _ => {}
    }
}

/// Fields whose range is all finite reals (1e308 is a legal, if silly, value there).
const UNBOUNDED: [&str; 0] = [];

fn config_cases(scratch: &str) -> Vec<Case> {
    let mut cases = Vec::new();
    for preset in ["octagon-rolling", "prototype-icosahedron"] {
        let config = polyroll_model::presets::preset(preset, &[]).unwrap();
        let json = serde_json::to_value(&config).unwrap();
        let mut found = Vec::new();
        leaves(&json, "", &mut found);
        for (path, array) in found {
            let mut bad: Vec<String> = match array {
                None => ["nan", "inf", "-inf", "\"0.3\"", "true", "[1, 2]"]
                    .map(String::from)
                    .to_vec(),
                // The [robust] lists have any length >= 1; the vectors have a fixed one.
                Some(n) if path.starts_with("robust.") => vec![
                    "[]".to_string(),
                    "\"x\"".to_string(),
                    format!("[{}]", vec!["nan"; n].join(", ")),
                ],
                Some(n) => vec![
                    format!("[{}]", vec!["1"; n + 1].join(", ")),
                    "[]".to_string(),
                    "\"x\"".to_string(),
                    format!("[{}]", vec!["nan"; n].join(", ")),
                ],
            };
            if array.is_none() && !UNBOUNDED.contains(&path.as_str()) {
                bad.push("1e308".to_string());
            }
            for value in bad {
                let set = format!("{path}={value}");
                // A short run where the input is wrongly accepted (--duration would override
                // a bad sim.duration, so that field goes without it).
                let short = if path == "sim.duration" {
                    "sim.dt=0.001"
                } else {
                    "sim.duration=0.01"
                };
                cases.push(Case {
                    args: [
                        "simulate",
                        "--preset",
                        preset,
                        "--max-wall-seconds",
                        "5",
                        "--out",
                        scratch,
                        "--set",
                        short,
                        "--set",
                        &set,
                    ]
                    .map(String::from)
                    .to_vec(),
                    needle: path.clone(),
                });
            }
        }
        for section in ["frame", "ground", "mass", "drive", "sim"] {
            let key = format!("{section}.no_such_field");
            cases.push(Case {
                args: ["simulate", "--preset", preset, "--set", &format!("{key}=1")]
                    .map(String::from)
                    .to_vec(),
                needle: "no_such_field".into(),
            });
        }
    }
    cases
}

fn command_cases(scratch: &str) -> Vec<Case> {
    let s = scratch;
    let sched = |extra: &[&str], needle: &str| {
        let mut a = vec![
            "schedule",
            "--preset",
            "prototype-icosahedron",
            "--no-closed-loop",
            "--allow-infeasible",
            "--out",
        ];
        let file = format!("{s}.csv");
        a.push(&file);
        a.extend(extra);
        case(&a, needle)
    };
    let mut c = vec![
        sched(&["--cycles", "0"], "cycles"),
        sched(&["--cycles", "1000000000000000000"], "cycles"),
        sched(
            &["--cycles", "4294967295", "--format", "syncwrite"],
            "cycles",
        ),
        sched(&["--steps-per-cycle", "1"], "steps_per_cycle"),
        sched(&["--steps-per-cycle", "1000000000"], "steps_per_cycle"),
        sched(&["--format", "mtn", "--cycles", "1000"], "pages"),
        sched(&["--pulley-radius", "-1"], "pulley"),
        sched(&["--pulley-radius", "nan"], "pulley"),
        sched(&["--voltage", "5"], "voltage"),
        sched(&["--voltage", "13"], "voltage"),
        sched(&["--voltage", "nan"], "voltage"),
        sched(&["--load-derating", "0"], "derating"),
        sched(
            &["--load-derating", "2"],
            "--load-derating: load_derating = 2 is invalid",
        ),
        sched(&["--servos", "5"], "--servos 5"),
        sched(&["--ids", "1..5"], "servo IDs"),
        sched(&["--ids", "250..261"], "--ids"),
        sched(&["--ids", "x"], "--ids"),
        sched(&["--exit-radius", "-1"], "exit"),
        case(&["geometry", "--shape", "nope"], "nope"),
        case(&["geometry", "--shape", "prism", "--edge", "-1"], "edge"),
        case(&["geometry", "--shape", "prism", "--edge", "nan"], "edge"),
        case(&["geometry", "--shape", "prism", "--sides", "2"], "sides"),
        case(&["geometry", "--shape", "prism", "--sides", "65"], "sides"),
        case(&["geometry", "--shape", "prism", "--length", "0"], "length"),
        case(&["analyze", "--seed-genes", "0.5,0.5"], "12"),
        case(
            &[
                "analyze",
                "--seed-genes",
                "0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,nan",
            ],
            "g12",
        ),
        case(&["analyze", "--preset", "nope"], "nope"),
        case(
            &["analyze", "--config", "/no/such/file.toml"],
            "/no/such/file.toml",
        ),
        case(
            &["simulate", "--config", "/no/such/file.toml"],
            "/no/such/file.toml",
        ),
        case(&["simulate", "--preset", "nope"], "nope"),
        case(
            &["simulate", "--preset", "octagon-rolling", "--dt", "0"],
            "sim.dt",
        ),
        case(
            &["simulate", "--preset", "octagon-rolling", "--dt", "-1"],
            "sim.dt",
        ),
        case(
            &[
                "simulate",
                "--preset",
                "octagon-rolling",
                "--duration",
                "-1",
            ],
            "sim.duration",
        ),
        case(
            &[
                "simulate",
                "--preset",
                "octagon-rolling",
                "--max-wall-seconds",
                "0",
            ],
            "--max-wall-seconds",
        ),
        case(
            &[
                "simulate",
                "--preset",
                "octagon-rolling",
                "--set",
                "ground.friction=0.5\nframe.sides=99",
            ],
            "line breaks",
        ),
        case(
            &["simulate", "--preset", "octagon-rolling", "--set", "nokey"],
            "nokey",
        ),
        case(
            &[
                "simulate",
                "--preset",
                "prototype-icosahedron",
                "--set",
                "frame.mass=1e-6",
                "--set",
                "mass.mass=1000",
            ],
            "mass.mass / frame mass",
        ),
        case(
            &[
                "simulate",
                "--preset",
                "octagon-rolling",
                "--replay",
                "/proc/x.html",
            ],
            "--replay",
        ),
        case(&["validate", "--dt", "0"], "dt"),
        case(&["validate", "--dt", "-1"], "dt"),
        case(&["validate", "--dt", "1/0"], "dt"),
        case(&["validate", "--dt", "abc"], "dt"),
        case(&["validate", "--case", "no_such_case"], "no_such_case"),
        case(&["validate", "--out", "/proc/x"], "--out"),
        case(
            &[
                "optimize",
                "--objective",
                "analytic",
                "--budget",
                "0",
                "--out",
                s,
            ],
            "--budget 0 is out of range: allowed >= 1",
        ),
        case(
            &[
                "optimize",
                "--preset",
                "octagon-rolling",
                "--budget",
                "4",
                "--population",
                "8",
                "--out",
                s,
            ],
            "--budget 4 is below the 8 evaluations of cmaes's first generation",
        ),
        case(
            &[
                "optimize",
                "--objective",
                "analytic",
                "--generations",
                "0",
                "--out",
                s,
            ],
            "--generations 0 is out of range: allowed >= 1",
        ),
        case(
            &[
                "optimize",
                "--objective",
                "analytic",
                "--method",
                "ga",
                "--population",
                "1",
                "--out",
                s,
            ],
            "population",
        ),
        case(
            &[
                "optimize",
                "--objective",
                "analytic",
                "--method",
                "grid4",
                "--rounds",
                "2",
                "--max-evaluations",
                "100",
                "--out",
                s,
            ],
            "4^12",
        ),
        case(
            &[
                "optimize",
                "--objective",
                "analytic",
                "--threads",
                "0",
                "--out",
                s,
            ],
            "--threads",
        ),
        case(
            &[
                "optimize",
                "--objective",
                "analytic",
                "--genes",
                "drive.omega=1:2",
                "--out",
                s,
            ],
            "--genes",
        ),
        case(
            &[
                "optimize",
                "--preset",
                "octagon-rolling",
                "--genes",
                "drive.omega=0:2000",
                "--out",
                s,
            ],
            "drive.omega",
        ),
        case(
            &[
                "optimize",
                "--preset",
                "octagon-rolling",
                "--genes",
                "drive.omega=1:2,drive.omega=2:3",
                "--out",
                s,
            ],
            "twice",
        ),
        case(
            &[
                "optimize",
                "--preset",
                "octagon-rolling",
                "--genes",
                "drive.omega=2:1",
                "--out",
                s,
            ],
            "drive.omega",
        ),
        case(
            &[
                "optimize",
                "--preset",
                "octagon-rolling",
                "--genes",
                "nope=1:2",
                "--out",
                s,
            ],
            "nope",
        ),
        case(
            &[
                "optimize",
                "--preset",
                "octagon-rolling",
                "--genes",
                "drive.omega",
                "--out",
                s,
            ],
            "drive.omega",
        ),
        case(&["optimize", "--resume", "--out", s], "run.json"),
        case(
            &["optimize", "--objective", "analytic", "--out", "/proc/x"],
            "--out",
        ),
        case(
            &[
                "sweep",
                "--preset",
                "octagon-rolling",
                "--grid",
                "drive.omega=1:2:0",
                "--out",
                s,
            ],
            "1..=1000",
        ),
        case(
            &[
                "sweep",
                "--preset",
                "octagon-rolling",
                "--grid",
                "drive.omega=2:1:3",
                "--out",
                s,
            ],
            "lo = 2 > hi = 1",
        ),
        case(
            &[
                "sweep",
                "--preset",
                "octagon-rolling",
                "--grid",
                "drive.nope=1:2:3",
                "--out",
                s,
            ],
            "nope",
        ),
        case(
            &[
                "sweep",
                "--preset",
                "octagon-rolling",
                "--grid",
                "ground.friction=-1:1:3",
                "--out",
                s,
            ],
            "ground.friction",
        ),
        case(
            &[
                "sweep",
                "--preset",
                "octagon-rolling",
                "--grid",
                "sim.dt=0:0.01:3",
                "--out",
                s,
            ],
            "sim.dt",
        ),
        case(
            &[
                "sweep",
                "--preset",
                "octagon-rolling",
                "--grid",
                "drive.omega=8:9:2",
                "--metric",
                "nope",
                "--out",
                s,
            ],
            "--metric",
        ),
        case(
            &[
                "sweep",
                "--preset",
                "octagon-rolling",
                "--grid",
                "drive.omega=8:9:2",
                "--out",
                "/proc/x",
            ],
            "--out",
        ),
        case(
            &[
                "servos",
                "scan",
                "--port",
                "/dev/polyroll-none",
                "--ids",
                "5..2",
            ],
            "--ids",
        ),
        case(
            &[
                "servos",
                "scan",
                "--port",
                "/dev/polyroll-none",
                "--ids",
                "0..300",
            ],
            "--ids",
        ),
        case(
            &[
                "servos",
                "scan",
                "--port",
                "/dev/polyroll-none",
                "--baud",
                "0",
            ],
            "--baud",
        ),
        case(
            &[
                "servos",
                "scan",
                "--port",
                "/dev/polyroll-none",
                "--retries",
                "11",
            ],
            "--retries",
        ),
        case(
            &["servos", "scan", "--port", "/dev/polyroll-none"],
            "/dev/polyroll-none",
        ),
        case(
            &[
                "servos", "set", "--port", "/dev/x", "--ids", "1", "--goal", "2000",
            ],
            "--goal",
        ),
        case(
            &[
                "servos",
                "set",
                "--port",
                "/dev/x",
                "--ids",
                "1",
                "--compliance-slope",
                "0",
            ],
            "--compliance-slope",
        ),
        case(
            &[
                "servos", "set", "--port", "/dev/x", "--ids", "1", "--torque", "maybe",
            ],
            "--torque",
        ),
        case(
            &["servos", "emulate", "--pty", "--fault", "drop:x"],
            "--fault",
        ),
        case(
            &["servos", "emulate", "--pty", "--voltage", "20"],
            "voltage",
        ),
        case(&["servos", "emulate"], "--pty"),
        case(
            &[
                "play",
                "--preset",
                "prototype-icosahedron",
                "--allow-infeasible",
            ],
            "--port",
        ),
        case(
            &["play", "--dry-run", "--preset", "prototype-icosahedron"],
            "infeasible",
        ),
        case(
            &["play", "--dry-run", "--schedule", "/no/such.csv"],
            "/no/such.csv",
        ),
        case(
            &[
                "play",
                "--dry-run",
                "--preset",
                "prototype-icosahedron",
                "--allow-infeasible",
                "--log",
                "/proc/x.csv",
            ],
            "--log",
        ),
        // Values that used to slip through, each its own message.
        case(
            &["simulate", "--preset", "octagon-rolling", "--dt", "nan"],
            "sim.dt = NaN",
        ),
        case(
            &[
                "simulate",
                "--preset",
                "octagon-rolling",
                "--duration",
                "1e20",
            ],
            "sim.duration = 1e20",
        ),
        case(
            &[
                "simulate",
                "--preset",
                "octagon-rolling",
                "--duration",
                "0.0001",
            ],
            "half a step",
        ),
        case(
            &[
                "simulate",
                "--preset",
                "octagon-rolling",
                "--duration",
                "2",
                "--set",
                "mass.stiffness=1e4",
                "--set",
                "sim.dt=1/60",
                "--set",
                "sim.scheme=euler",
            ],
            "stability limit",
        ),
        case(
            &[
                "sweep",
                "--preset",
                "octagon-rolling",
                "--grid",
                "drive.omega=7:8:2",
                "--threads",
                "2000",
                "--out",
                s,
            ],
            "--threads = 2000",
        ),
        case(
            &[
                "optimize",
                "--objective",
                "analytic",
                "--threads",
                "2000",
                "--out",
                s,
            ],
            "--threads = 2000",
        ),
        case(
            &[
                "optimize",
                "--objective",
                "sim",
                "--preset",
                "prototype-icosahedron",
                "--genes",
                "mass.strings.trim_amplitude.13=0:0.01",
                "--budget",
                "4",
                "--population",
                "2",
                "--set",
                "sim.duration=0.5",
                "--out",
                s,
            ],
            "trim_amplitude.13",
        ),
        case(
            &["geometry", "--shape", "icosahedron", "--edge", "1e200"],
            "--edge",
        ),
        sched(&["--pulley-radius", "0.6"], "--pulley-radius"),
        case(
            &[
                "schedule",
                "--preset",
                "prototype-icosahedron",
                "--set",
                "sim.duration=1",
            ],
            "too short for the closed-loop check",
        ),
        case(
            &[
                "analyze",
                "--preset",
                "octagon-rolling",
                "--seed-genes",
                "0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5",
            ],
            "--seed-genes",
        ),
        case(&["analyze", "--seed-genes", "0.5,0.5"], "2 given"),
        case(
            &[
                "analyze",
                "--seed-genes",
                "-0.1,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5",
            ],
            "g1 = -0.1",
        ),
        case(
            &["servos", "set", "--port", "/dev/null", "--ids", "1"],
            "nothing to write",
        ),
        case(
            &[
                "schedule",
                "--preset",
                "octagon-rolling",
                "--no-closed-loop",
            ],
            "--pulley-radius",
        ),
        case(&["demo", "--out", "/proc/x"], "--out"),
        case(&["frobnicate"], "frobnicate"),
        case(&["simulate", "--no-such-flag"], "--no-such-flag"),
    ];
    // Each subcommand's numeric flags with a value that is not a number.
    for words in [
        vec!["geometry", "--shape", "cube", "--edge", "many"],
        vec!["simulate", "--preset", "octagon-rolling", "--dt", "many"],
        vec![
            "simulate",
            "--preset",
            "octagon-rolling",
            "--duration",
            "many",
        ],
        vec![
            "schedule",
            "--preset",
            "prototype-icosahedron",
            "--cycles",
            "many",
        ],
        vec![
            "schedule",
            "--preset",
            "prototype-icosahedron",
            "--voltage",
            "many",
        ],
        vec![
            "optimize",
            "--objective",
            "analytic",
            "--seed",
            "many",
            "--out",
            s,
        ],
        vec![
            "optimize",
            "--objective",
            "analytic",
            "--budget",
            "many",
            "--out",
            s,
        ],
        vec![
            "sweep",
            "--preset",
            "octagon-rolling",
            "--grid",
            "a=1:2:2",
            "--threads",
            "many",
            "--out",
            s,
        ],
        vec!["servos", "scan", "--port", "/dev/x", "--baud", "many"],
        vec![
            "play",
            "--dry-run",
            "--preset",
            "prototype-icosahedron",
            "--retries",
            "many",
        ],
        vec!["validate", "--quick", "--dt", "many"],
    ] {
        let flag = words[words.len() - 2 - if words.contains(&"--out") { 2 } else { 0 }];
        c.push(case(&words, flag));
    }
    c
}

fn duplicate_key_case(dir: &std::path::Path) -> Case {
    let file = dir.join("dup.toml");
    let text = polyroll_model::presets::preset("octagon-rolling", &[])
        .unwrap()
        .to_toml()
        .replacen("[ground]\n", "[ground]\nfriction = 0.4\n", 1);
    std::fs::write(&file, text).unwrap();
    Case {
        args: vec![
            "simulate".into(),
            "--config".into(),
            file.display().to_string(),
        ],
        needle: "friction".into(),
    }
}

#[test]
fn every_bad_input_exits_2_with_one_line_naming_it_and_writes_nothing() {
    let base = std::env::temp_dir().join(format!("polyroll-fuzz-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    std::fs::create_dir_all(&base).unwrap();
    let scratch = base.join("out");
    let s = scratch.to_string_lossy().into_owned();
    let mut cases = config_cases(&s);
    cases.extend(command_cases(&s));
    cases.push(duplicate_key_case(&base));
    assert!(cases.len() >= 300, "only {} cases", cases.len());
    let mut failures = Vec::new();
    let file = std::path::PathBuf::from(format!("{s}.csv"));
    for c in &cases {
        let _ = std::fs::remove_dir_all(&scratch);
        let _ = std::fs::remove_file(&file);
        let (code, out, err) = polyroll(&c.args);
        let line = err.trim();
        let problem = if code != 2 {
            Some(format!("exit {code}"))
        } else if line.lines().count() != 1 {
            Some(format!("{} lines", line.lines().count()))
        } else if !line.contains(&c.needle) {
            Some(format!("does not name {:?}", c.needle))
        } else if scratch.exists() || file.exists() {
            Some(format!("wrote {} or {}", scratch.display(), file.display()))
        } else {
            None
        };
        if let Some(p) = problem {
            failures.push(format!("{:?}: {p}: {}{}", c.args, out.trim(), line));
        }
    }
    let _ = std::fs::remove_dir_all(&base);
    assert!(
        failures.is_empty(),
        "{} of {} bad inputs mishandled:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

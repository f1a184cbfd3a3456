//! The reliability cases reported by name (besides the generated ones of `cli_fuzz.rs`): a
//! failed command writes nothing, a design the solver cannot handle is refused, a rollout
//! stops at its wall-clock budget, a sample rate above 1/dt warns, and errors are one line.

mod common;

use common::{polyroll, scratch};

fn one_line(err: &str) -> &str {
    let line = err.trim();
    assert_eq!(line.lines().count(), 1, "{err}");
    line
}

#[test]
fn a_failing_output_path_is_found_before_anything_is_written() {
    let out = scratch("o");
    let o = out.to_string_lossy().into_owned();
    let (code, _, err) = polyroll(&[
        "simulate",
        "--preset",
        "octagon-rolling",
        "--out",
        &o,
        "--replay",
        "/proc/x.html",
    ]);
    assert_eq!(code, 2);
    assert!(one_line(&err).contains("--replay /proc/x.html"), "{err}");
    assert!(!out.exists(), "simulate wrote {o} before failing");
    let (code, _, err) = polyroll(&[
        "schedule",
        "--preset",
        "prototype-icosahedron",
        "--format",
        "syncwrite",
        "--allow-infeasible",
        "--no-closed-loop",
        "--out",
        "/proc/x.bin",
    ]);
    assert_eq!(code, 2);
    assert!(one_line(&err).contains("/proc/x.bin"), "{err}");
    let (code, _, err) = polyroll(&["validate", "--quick", "--out", "/proc/x"]);
    assert_eq!(code, 2);
    assert!(one_line(&err).contains("--out /proc/x"), "{err}");
}

#[test]
fn mass_ratios_the_solver_cannot_handle_are_refused_and_budgets_stop_runs() {
    for sets in [
        ["frame.mass=1e-6", "mass.mass=1000"],
        ["frame.mass=1000", "mass.mass=1e-9"],
    ] {
        let (code, _, err) = polyroll(&[
            "simulate",
            "--preset",
            "prototype-icosahedron",
            "--set",
            sets[0],
            "--set",
            sets[1],
        ]);
        assert_eq!(code, 2, "{sets:?}");
        assert!(one_line(&err).contains("mass.mass / frame mass"), "{err}");
    }
    let (code, _, err) = polyroll(&[
        "simulate",
        "--preset",
        "octagon-rolling",
        "--max-wall-seconds",
        "0.02",
    ]);
    assert_eq!(code, 2);
    assert!(
        one_line(&err).contains("wall-clock budget of 0.02 s"),
        "{err}"
    );
}

#[test]
fn silent_cases_now_speak() {
    let (code, _, err) = polyroll(&[
        "simulate",
        "--preset",
        "octagon-rolling",
        "--set",
        "sim.duration=0.05",
        "--set",
        "sim.sample_rate=5000",
    ]);
    assert_eq!(code, 0);
    assert!(
        one_line(&err).starts_with("warning: sim.sample_rate = 5000 Hz"),
        "{err}"
    );
    // [mass.strings] on a design whose suspension ignores it.
    let strings = "mass.strings={anchors = \"vertices\", spring_stiffness = 300.0, \
                   spring_rest_length = 0.05, exit_radius = 0.02, pretension = 1.0}";
    let (code, _, err) = polyroll(&["simulate", "--preset", "octagon-rolling", "--set", strings]);
    assert_eq!(code, 2);
    assert!(
        one_line(&err).contains("only with mass.suspension = \"strings\""),
        "{err}"
    );
    let (code, _, err) = polyroll(&[
        "simulate",
        "--preset",
        "octagon-rolling",
        "--set",
        "frame.inertia=[1, 2]",
    ]);
    assert_eq!(code, 2);
    assert!(
        one_line(&err).contains("frame.inertia: expected a model name"),
        "{err}"
    );
    // A run-away rollout is printed once, with the stability limit it crossed: at w = 1000
    // rad/s the default spring k = m_m w^2 (Eq. 4) puts the limit 2 / w' at the 1 ms step.
    let (code, _, err) = polyroll(&[
        "simulate",
        "--preset",
        "octagon-rolling",
        "--set",
        "drive.omega=1000",
        "--set",
        "sim.duration=2",
    ]);
    assert_eq!(code, 2);
    let line = one_line(&err);
    assert_eq!(line.matches("diverged").count(), 1, "{line}");
    assert_eq!(line.matches("stability limit").count(), 1, "{line}");
}

#[test]
fn fractions_are_accepted_wherever_a_step_is() {
    let run = |extra: &[&str]| {
        let mut a = vec![
            "simulate",
            "--preset",
            "octagon-rolling",
            "--duration",
            "2",
            "--json",
        ];
        a.extend(extra);
        let (code, out, err) = polyroll(&a);
        assert_eq!(code, 0, "{extra:?}: {err}");
        let mut j: serde_json::Value = serde_json::from_str(&out).unwrap();
        j["wall_time_s"] = 0.into();
        j
    };
    let decimal = run(&["--set", &format!("sim.dt={:?}", 1.0f64 / 60.0)]);
    assert_eq!(run(&["--dt", "1/60"]), decimal);
    assert_eq!(run(&["--set", "sim.dt=1/60"]), decimal);
    assert_eq!(decimal["dt"], 1.0 / 60.0);
    let (code, _, err) = polyroll(&["simulate", "--preset", "octagon-rolling", "--dt", "1/0"]);
    assert_eq!(code, 2);
    assert!(
        one_line(&err).contains("sim.dt = inf is out of range"),
        "{err}"
    );
}

#[test]
fn a_range_error_in_a_config_file_gives_its_line() {
    let dir = scratch("file");
    std::fs::create_dir_all(&dir).unwrap();
    let (code, toml, _) = polyroll(&["presets", "--show", "octagon-rolling"]);
    assert_eq!(code, 0);
    let bad = toml.replacen("friction = 0.5", "friction = -3", 1);
    let line = bad
        .lines()
        .position(|l| l.trim() == "friction = -3")
        .unwrap()
        + 1;
    let file = dir.join("bad.toml");
    std::fs::write(&file, bad).unwrap();
    let f = file.to_string_lossy().into_owned();
    let (code, _, err) = polyroll(&["simulate", "--config", &f]);
    assert_eq!(code, 2);
    assert!(
        one_line(&err).contains(&format!(
            "line {line}: ground.friction = -3 is out of range"
        )),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_schedule_over_the_stall_torque_is_infeasible_on_torque() {
    let run = |r: &str| {
        let (code, out, err) = polyroll(&[
            "schedule",
            "--preset",
            "prototype-icosahedron",
            "--pulley-radius",
            r,
            "--json",
        ]);
        let j: serde_json::Value = serde_json::from_str(&out).unwrap_or_else(|_| panic!("{err}"));
        (code, j)
    };
    // 30 mm: fast enough, and above 1/5 of the stall torque (a warning, still feasible).
    let (code, j) = run("0.03");
    assert_eq!(code, 0);
    let need = j["torque_needed_nm"].as_f64().unwrap();
    assert!(j["feasible"].as_bool().unwrap());
    assert!(need > j["torque_recommended_nm"].as_f64().unwrap());
    assert!(need < j["torque_ceiling_nm"].as_f64().unwrap());
    // 200 mm: slow enough, but the strings need more than the stall torque.
    let (code, j) = run("0.2");
    assert_eq!(code, 1);
    assert!(!j["feasible"].as_bool().unwrap());
    assert!(j["max_speed_units_needed"].as_f64() <= j["speed_ceiling_units"].as_f64());
    assert!(j["torque_needed_nm"].as_f64() > j["torque_ceiling_nm"].as_f64());
    let c = &j["closed_loop"];
    assert_eq!(c["rolls"], c["executed"]["rolls"]);
    assert_eq!(c["faces_net"], c["executed"]["faces_net"]);
    for key in [
        "face_changes",
        "hops_above_1cm",
        "mass_contained",
        "tracking_rms_m",
    ] {
        assert!(!c[key].is_null(), "closed_loop.{key}");
    }
    assert!(!c["rolls"].as_bool().unwrap());
}

/// The README's `simulate --out run/ --replay run/replay.html`: the replay goes into the folder
/// that the same run creates (checked as that folder, not refused for not existing yet).
#[test]
fn a_replay_inside_the_new_out_folder_is_written_there() {
    let out = scratch("replay-in-out");
    let o = format!("{}/", out.display());
    let replay = out.join("replay.html");
    let (code, _, err) = polyroll(&[
        "simulate",
        "--preset",
        "octagon-rolling",
        "--duration",
        "0.2",
        "--out",
        &o,
        "--replay",
        &replay.to_string_lossy(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(replay.is_file() && out.join("summary.json").is_file());
    // A replay in another folder that does not exist is still refused.
    let elsewhere = scratch("replay-elsewhere");
    let (code, _, err) = polyroll(&[
        "simulate",
        "--preset",
        "octagon-rolling",
        "--duration",
        "0.2",
        "--out",
        &elsewhere.to_string_lossy(),
        "--replay",
        &out.join("missing").join("replay.html").to_string_lossy(),
    ]);
    assert_eq!(code, 2);
    assert!(one_line(&err).contains("does not exist"), "{err}");
    assert!(!elsewhere.exists());
}

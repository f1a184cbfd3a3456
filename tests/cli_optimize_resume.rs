//! `polyroll optimize --resume` takes the run's settings from its run.json and refuses any given
//! again with another value, and a corrupt checkpoint; a run in which every evaluation failed
//! exits 1 without best.toml; bad input writes nothing.

mod common;

use common::{polyroll, scratch};

#[test]
fn resume_refuses_changed_settings_and_corrupt_checkpoints() {
    let dir = scratch("analytic");
    let d = dir.to_string_lossy().into_owned();
    let base = [
        "optimize",
        "--objective",
        "analytic",
        "--method",
        "ga",
        "--generations",
        "3",
        "--population",
        "20",
        "--seed",
        "3",
        "--quiet",
        "--out",
    ];
    let mut args = base.to_vec();
    args.push(&d);
    let (code, _, err) = polyroll(&args);
    assert_eq!(code, 0, "{err}");
    for (extra, needle) in [
        (vec!["--seed", "4"], "--seed 4 differs from the run's 3"),
        (
            vec!["--method", "cmaes"],
            "--method cmaes differs from the run's ga",
        ),
        (
            vec!["--generations", "5"],
            "--generations 5 differs from the run's 3",
        ),
        (
            vec!["--population", "10"],
            "--population 10 differs from the run's 20",
        ),
        (
            vec!["--objective", "sim"],
            "--objective sim differs from the run's analytic",
        ),
    ] {
        let mut a = vec!["optimize", "--resume", "--quiet", "--out", &d];
        a.extend(extra.iter());
        let (code, _, err) = polyroll(&a);
        assert_eq!(code, 2, "{extra:?}: {err}");
        assert!(err.contains(needle), "{extra:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
    // The same settings, or none, resume.
    let (code, _, err) = polyroll(&[
        "optimize", "--resume", "--quiet", "--seed", "3", "--out", &d,
    ]);
    assert_eq!(code, 0, "{err}");
    // A checkpoint whose genomes have the wrong length is corrupt.
    let cp = dir.join("checkpoint.json");
    let mut json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&cp).unwrap()).unwrap();
    json["dimension"] = 11.into();
    std::fs::write(&cp, json.to_string()).unwrap();
    let (code, _, err) = polyroll(&["optimize", "--resume", "--quiet", "--out", &d]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("checkpoint") || err.contains("dimension"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn resume_refuses_another_design() {
    let dir = scratch("sim");
    let d = dir.to_string_lossy().into_owned();
    let (code, _, err) = polyroll(&[
        "optimize",
        "--objective",
        "sim",
        "--method",
        "nelder-mead",
        "--preset",
        "octagon-rolling",
        "--set",
        "sim.duration=0.5",
        "--genes",
        "drive.omega=8:10",
        "--budget",
        "6",
        "--quiet",
        "--out",
        &d,
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = polyroll(&[
        "optimize",
        "--resume",
        "--set",
        "ground.friction=0.9",
        "--quiet",
        "--out",
        &d,
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--set ground.friction=0.9 differs"), "{err}");
    let (code, _, err) = polyroll(&["optimize", "--resume", "--quiet", "--out", &d]);
    assert_eq!(code, 0, "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_run_where_every_evaluation_fails_exits_1_without_best_toml() {
    let dir = scratch("failing");
    let d = dir.to_string_lossy().into_owned();
    // Every drive radius r1 in 0.5-0.6 m reaches beyond the frame: every robot fails to build.
    let (code, _, err) = polyroll(&[
        "optimize",
        "--objective",
        "sim",
        "--method",
        "cmaes",
        "--preset",
        "octagon-rolling",
        "--genes",
        "drive.r1=0.5:0.6",
        "--generations",
        "2",
        "--quiet",
        "--out",
        &d,
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("every one of the") && err.contains("drive.r1"),
        "{err}"
    );
    assert!(!dir.join("best.toml").exists());
    assert!(dir.join("history.csv").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_input_creates_no_output_folder() {
    for args in [
        vec![
            "optimize",
            "--objective",
            "analytic",
            "--genes",
            "drive.omega=1:2",
        ],
        vec!["optimize", "--objective", "sim", "--preset", "nope"],
        vec![
            "optimize",
            "--objective",
            "sim",
            "--preset",
            "octagon-rolling",
            "--genes",
            "x=1:2",
        ],
        vec![
            "optimize",
            "--objective",
            "analytic",
            "--method",
            "grid4",
            "--population",
            "4",
        ],
        vec!["optimize", "--objective", "analytic", "--threads", "0"],
        vec!["optimize", "--resume"],
    ] {
        let dir = scratch("bad");
        let d = dir.to_string_lossy().into_owned();
        let mut a = args.clone();
        a.extend(["--quiet", "--out", &d]);
        let (code, out, err) = polyroll(&a);
        assert_eq!(code, 2, "{args:?}: {out}{err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(!dir.exists(), "{args:?} created {}", dir.display());
    }
}

#[test]
fn individuals_are_appended_and_a_resumed_run_writes_the_same_files() {
    let (a, b) = (scratch("whole5"), scratch("cut3"));
    let run = |dir: &std::path::Path, generations: &str, extra: &[&str]| {
        let d = dir.to_string_lossy().into_owned();
        let mut args = vec![
            "optimize",
            "--objective",
            "analytic",
            "--method",
            "fga",
            "--population",
            "12",
            "--seed",
            "5",
            "--quiet",
            "--out",
            &d,
        ];
        if !extra.contains(&"--resume") {
            args.extend(["--generations", generations]);
        }
        args.extend(extra);
        let (code, _, err) = polyroll(&args);
        assert_eq!(code, 0, "{err}");
    };
    run(&a, "5", &[]);
    run(&b, "3", &[]);
    // Raise the budget (a documented edit of both files), and add a row of a generation the
    // checkpoint does not have, as a run killed after its last checkpoint would leave.
    for (file, key) in [("checkpoint.json", "settings"), ("run.json", "")] {
        let path = b.join(file);
        let mut j: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        if key.is_empty() {
            j["generations"] = 5.into();
        } else {
            j[key]["budget"]["max_generations"] = 5.into();
        }
        std::fs::write(&path, j.to_string()).unwrap();
    }
    let ind = b.join("individuals.csv");
    let mut text = std::fs::read_to_string(&ind).unwrap();
    text.push_str("3,1,0,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5\n");
    std::fs::write(&ind, text).unwrap();
    run(&b, "5", &["--resume"]);
    let read = |d: &std::path::Path, f: &str| std::fs::read_to_string(d.join(f)).unwrap();
    assert_eq!(read(&a, "individuals.csv"), read(&b, "individuals.csv"));
    assert_eq!(read(&a, "individuals.csv").lines().count(), 1 + 5 * 12);
    assert_eq!(read(&a, "best.toml"), read(&b, "best.toml"));
    let _ = (std::fs::remove_dir_all(&a), std::fs::remove_dir_all(&b));
}

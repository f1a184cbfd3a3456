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
    // individuals.csv's gene columns hold the fields' values in their units (the optimizer's
    // own genes are in [0, 1]): every drive.omega within its bounds 8..10 rad/s.
    let individuals = std::fs::read_to_string(dir.join("individuals.csv")).unwrap();
    let mut lines = individuals.lines();
    assert_eq!(lines.next(), Some("generation,seed,fitness,drive.omega"));
    let omegas: Vec<f64> = lines
        .map(|l| l.rsplit(',').next().unwrap().parse().unwrap())
        .collect();
    assert!(!omegas.is_empty());
    assert!(
        omegas.iter().all(|w| (8.0..=10.0).contains(w)),
        "{omegas:?}"
    );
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
    // Every spring of 1e4-2e4 N/m has its explicit stability limit below the 1/60 s Euler step
    // (0.0122 s at 1e4 N/m): every robot builds, every rollout diverges.
    let (code, _, err) = polyroll(&[
        "optimize",
        "--objective",
        "sim",
        "--method",
        "cmaes",
        "--preset",
        "octagon-rolling",
        "--set",
        "sim.scheme=\"euler\"",
        "--set",
        "sim.dt=1/60",
        "--set",
        "sim.duration=1",
        "--genes",
        "mass.stiffness=1e4:2e4",
        "--generations",
        "2",
        "--quiet",
        "--out",
        &d,
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("every one of the") && err.contains("diverged"),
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

/// `--method hybrid` gives the GA two thirds of the budget and the local search the rest (its
/// default GA share once equalled the whole default budget, and the local search never ran).
#[test]
fn a_hybrid_run_ends_with_its_local_search() {
    for (budget, ga, local) in [(None, 20, 10), (Some("9"), 6, 3)] {
        let dir = scratch("hybrid");
        let d = dir.to_string_lossy().into_owned();
        let mut args = vec!["optimize", "--objective", "analytic", "--method", "hybrid"];
        if let Some(g) = budget {
            args.extend(["--generations", g]);
        }
        args.extend(["--quiet", "--out", &d]);
        let (code, _, err) = polyroll(&args);
        assert_eq!(code, 0, "{err}");
        let history = std::fs::read_to_string(dir.join("history.csv")).unwrap();
        let count = |m: &str| {
            history
                .lines()
                .filter(|l| l.contains(&format!(",{m},")))
                .count()
        };
        assert_eq!(
            (count("ga"), count("nelder-mead")),
            (ga, local),
            "{history}"
        );
    }
}

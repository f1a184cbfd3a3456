//! `polyroll optimize --method grid4` through the command line: rounds in history.csv, the best
//! of each round in individuals.csv, a loadable best.toml, resume, and the refusal of a budget
//! that cannot hold the rounds asked for (with the counts).

mod common;

use common::{polyroll, scratch};

fn run(dir: &str, rounds: &str, extra: &[&str]) -> (i32, String, String) {
    let mut args = vec![
        "optimize",
        "--objective",
        "sim",
        "--method",
        "grid4",
        "--preset",
        "octagon-rolling",
        "--set",
        "sim.duration=2",
        "--set",
        "sim.dt=0.002",
        "--genes",
        "drive.omega=8:11,drive.r1=0.06:0.12",
        "--rounds",
        rounds,
        "--quiet",
        "--json",
        "--out",
        dir,
    ];
    args.extend(extra);
    polyroll(&args)
}

#[test]
fn two_rounds_write_their_records_and_resume_to_the_same_third() {
    let dir = scratch("rounds");
    let d = dir.to_string_lossy().into_owned();
    let (code, out, err) = run(&d, "2", &[]);
    assert_eq!(code, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(j["evaluations"], 32);
    assert_eq!(j["generations"], 2);
    let history = std::fs::read_to_string(dir.join("history.csv")).unwrap();
    let rows: Vec<&str> = history.lines().skip(1).collect();
    assert_eq!(rows.len(), 2);
    assert!(rows.iter().all(|r| r.contains(",grid4,")));
    let individuals = std::fs::read_to_string(dir.join("individuals.csv")).unwrap();
    assert_eq!(
        individuals.lines().count(),
        3,
        "a header and each round's best"
    );
    let best = std::fs::read_to_string(dir.join("best.toml")).unwrap();
    assert!(best.contains("omega"));
    // Resume: raise the checkpoint's budget to 3 rounds (a documented edit), continue, and
    // compare with an uninterrupted 3-round run.
    let cp_path = dir.join("checkpoint.json");
    let mut cp: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&cp_path).unwrap()).unwrap();
    cp["settings"]["budget"]["max_generations"] = 3.into();
    std::fs::write(&cp_path, cp.to_string()).unwrap();
    let key_path = dir.join("run.json");
    let mut key: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&key_path).unwrap()).unwrap();
    key["generations"] = 3.into();
    std::fs::write(&key_path, key.to_string()).unwrap();
    let (code, resumed, err) = run(&d, "3", &["--resume"]);
    assert_eq!(code, 0, "{err}");
    let whole = scratch("whole");
    let w = whole.to_string_lossy().into_owned();
    let (code, full, err) = run(&w, "3", &[]);
    assert_eq!(code, 0, "{err}");
    let (a, b): (serde_json::Value, serde_json::Value) = (
        serde_json::from_str(&resumed).unwrap(),
        serde_json::from_str(&full).unwrap(),
    );
    assert_eq!(a["best_fitness"], b["best_fitness"]);
    assert_eq!(a["best_genes"], b["best_genes"]);
    let _ = (
        std::fs::remove_dir_all(&dir),
        std::fs::remove_dir_all(&whole),
    );
}

#[test]
fn a_budget_below_the_rounds_is_refused_with_the_count() {
    let dir = scratch("budget");
    let d = dir.to_string_lossy().into_owned();
    let (code, _, err) = run(&d, "3", &["--max-evaluations", "40"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("3 rounds x 4^2 = 48 evaluations exceed --max-evaluations 40"),
        "{err}"
    );
    assert_eq!(err.trim().lines().count(), 1);
    let (code, _, err) = run(&d, "1", &["--population", "10"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--population does not apply to grid4"),
        "{err}"
    );
}

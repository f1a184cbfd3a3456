//! A checkpoint written through JSON resumes to exactly the run that was never interrupted:
//! identical history, best and counters, bit for bit (wall-clock times aside).

mod common;

use std::ops::ControlFlow;

use common::{NoisyFailingSphere, all_methods, quiet_deliberate_panics};
use polyroll_optimize::{
    Budget, Checkpoint, Method, Optimizer, RunResult, RunSettings, StopReason, optimize, resume,
};

const GENERATIONS: u64 = 10;

fn settings() -> RunSettings {
    RunSettings::new(5, Budget::generations(GENERATIONS)).recording_individuals()
}

fn uninterrupted(objective: &NoisyFailingSphere, method: &Method) -> RunResult {
    optimize(objective, method.clone(), settings()).unwrap()
}

/// Runs `first` generations, checkpoints, goes through JSON, resumes to the end.
fn interrupted_after(objective: &NoisyFailingSphere, method: &Method, first: u64) -> RunResult {
    let mut run = Optimizer::new(objective, method.clone(), settings()).unwrap();
    for _ in 0..first {
        run.step(objective).unwrap().expect("a generation");
    }
    let checkpoint = run.checkpoint();
    let json = checkpoint.to_json().unwrap();
    let parsed = Checkpoint::from_json(&json).unwrap();
    assert_eq!(parsed, checkpoint, "the JSON round trip is exact");
    resume(objective, parsed).unwrap()
}

#[test]
fn run_5_checkpoint_resume_5_equals_run_10_for_every_method() {
    quiet_deliberate_panics();
    let objective = NoisyFailingSphere::new(4);
    for (name, method) in all_methods() {
        let full = uninterrupted(&objective, &method);
        assert_eq!(full.generations, GENERATIONS, "{name}");
        let resumed = interrupted_after(&objective, &method, 5);
        assert!(
            resumed.same_outcome(&full),
            "{name}: resumed {:?}\nfull {:?}",
            resumed.history,
            full.history
        );
        assert_eq!(resumed.best_genes, full.best_genes, "{name}");
        assert_eq!(
            resumed.best_fitness.to_bits(),
            full.best_fitness.to_bits(),
            "{name}"
        );
    }
}

#[test]
fn resuming_after_any_generation_gives_the_same_run() {
    // Every cut point, across the hybrids' phase switches and the restarts of CMA-ES and
    // Nelder-Mead (made frequent by loose tolerances in `all_methods`).
    quiet_deliberate_panics();
    let objective = NoisyFailingSphere::new(4);
    for (name, method) in all_methods() {
        let full = uninterrupted(&objective, &method);
        for first in 1..GENERATIONS {
            let resumed = interrupted_after(&objective, &method, first);
            assert!(resumed.same_outcome(&full), "{name} cut after {first}");
        }
    }
}

#[test]
fn a_run_stopped_from_its_callback_resumes_from_the_checkpoint_file() {
    let objective = NoisyFailingSphere::new(4);
    let (_, method) = all_methods().remove(0);
    let full = uninterrupted(&objective, &method);

    let path = std::env::temp_dir().join(format!("polyroll-resume-{}.json", std::process::id()));
    let mut run = Optimizer::new(&objective, method, settings()).unwrap();
    let partial = run
        .run_with(&objective, |progress| {
            progress.checkpoint().save(&path).unwrap();
            if progress.record().generation == 3 {
                ControlFlow::Break(()) // "killed" after generation 3
            } else {
                ControlFlow::Continue(())
            }
        })
        .unwrap();
    assert_eq!(partial.stop_reason, StopReason::Interrupted);
    assert_eq!(partial.generations, 4);

    let checkpoint = Checkpoint::load(&path).unwrap();
    std::fs::remove_file(&path).unwrap();
    let checkpoint_wall_s = checkpoint.wall_s;
    let resumed = resume(&objective, checkpoint).unwrap();
    assert!(resumed.same_outcome(&full));
    assert_eq!(resumed.stop_reason, StopReason::MaxGenerations);
    // wall-clock time adds up over sessions
    assert!(resumed.wall_s >= checkpoint_wall_s);
    assert!(resumed.history[4].wall_s >= checkpoint_wall_s);
}

#[test]
fn a_finished_run_resumes_to_itself_and_a_raised_budget_continues_it() {
    let objective = NoisyFailingSphere::new(4);
    let (_, method) = all_methods().remove(0);
    let mut run = Optimizer::new(&objective, method.clone(), settings()).unwrap();
    let done = run.run(&objective).unwrap();
    let again = resume(&objective, run.checkpoint()).unwrap();
    assert!(again.same_outcome(&done));

    // Raising the budget of the finished checkpoint continues it to the longer run.
    let mut longer = run.checkpoint();
    longer.settings.budget = Budget::generations(15);
    let continued = resume(&objective, longer).unwrap();
    let mut settings15 = settings();
    settings15.budget = Budget::generations(15);
    let straight = optimize(&objective, method, settings15).unwrap();
    assert!(continued.same_outcome(&straight));
}

#[test]
fn a_checkpoint_with_an_impossible_cmaes_state_is_rejected_as_corrupt() {
    let objective = NoisyFailingSphere::new(3);
    let method = Method::Cmaes(polyroll_optimize::CmaesParams::default());
    let mut run = Optimizer::new(&objective, method, settings()).unwrap();
    for _ in 0..3 {
        run.step(&objective).unwrap();
    }
    let good: serde_json::Value =
        serde_json::from_str(&run.checkpoint().to_json().unwrap()).unwrap();
    for (edit, needle) in [
        ("sigma", "sigma"),
        ("covariance", "covariance"),
        ("mean", "mean"),
    ] {
        let mut j = good.clone();
        match edit {
            "sigma" => j["state"]["sigma"] = 1e308.into(),
            // Off-diagonal entry changed alone: C is no longer B D^2 B^T (nor symmetric).
            "covariance" => j["state"]["covariance"][1] = 5.0.into(),
            _ => j["state"]["mean"] = serde_json::json!([0.5, 0.5]),
        }
        let cp = Checkpoint::from_json(&j.to_string()).unwrap();
        let e = resume(&objective, cp).unwrap_err().to_string();
        assert!(e.contains(needle), "{edit}: {e}");
    }
}

//! A failed evaluation — an `Err`, a NaN or infinite fitness, a panic — scores the finite penalty,
//! is counted by kind, and never aborts the run.

mod common;

use common::quiet_deliberate_panics;
use polyroll_optimize::{
    Budget, FailureKind, FnObjective, GaParams, Guarded, Method, Objective, RunSettings, optimize,
};

#[test]
fn guarded_maps_every_failure_to_the_penalty() {
    quiet_deliberate_panics();
    let objective = FnObjective::new(1, |g: &[f64], _| match g[0] {
        x if x < 0.25 => Err("diverged".to_string()),
        x if x < 0.5 => Ok(f64::NAN),
        x if x < 0.75 => Ok(f64::INFINITY),
        x if x < 0.9 => panic!("deliberate panic"),
        x => Ok(x),
    });
    let guard = Guarded::new(&objective, -50.0).unwrap();
    let kind = |g: f64| guard.evaluate(&[g], 0).failure.map(|f| f.kind);
    assert_eq!(kind(0.1), Some(FailureKind::Error));
    assert_eq!(kind(0.3), Some(FailureKind::NonFinite));
    assert_eq!(kind(0.6), Some(FailureKind::NonFinite));
    assert_eq!(kind(0.8), Some(FailureKind::Panic));
    assert_eq!(kind(0.95), None);
    assert_eq!(guard.evaluate(&[0.1], 0).fitness, -50.0);
    assert_eq!(
        guard.evaluate(&[0.8], 0).failure.unwrap().message,
        "deliberate panic"
    );
    assert_eq!(guard.evaluate(&[0.95], 0).fitness, 0.95);
    assert!(Guarded::new(&objective, f64::NAN).is_err());
}

#[test]
fn a_run_with_failures_completes_and_counts_them() {
    quiet_deliberate_panics();
    // Half the box fails, in three ways; the optimum (g0 = 0.9) is in the good half.
    let objective = FnObjective::new(2, |g: &[f64], _| {
        if g[0] < 0.2 {
            Err(format!("rollout diverged at g0 = {:.3}", g[0]))
        } else if g[0] < 0.35 {
            Ok(f64::NAN)
        } else if g[0] < 0.5 {
            panic!("deliberate panic in the objective")
        } else {
            Ok(-(g[0] - 0.9).powi(2) - (g[1] - 0.4).powi(2))
        }
    });
    let settings = RunSettings::new(4, Budget::generations(20)).with_penalty(-1e3);
    let result = optimize(&objective, Method::Ga(GaParams::report()), settings).unwrap();
    let f = &result.failures;
    assert!(f.errors > 0 && f.non_finite > 0 && f.panics > 0, "{f:?}");
    assert_eq!(f.total, f.errors + f.non_finite + f.panics);
    assert!(f.first_message.is_some());
    assert_eq!(result.history.last().unwrap().failures, f.total);
    assert_eq!(result.evaluations, 200 * 20);
    // the failures ranked last, the GA found the optimum in the good half
    assert!(result.best_fitness > -1e-3, "{}", result.best_fitness);
    assert!(
        objective
            .evaluate(&result.best_genes, result.best.seed)
            .is_ok()
    );
}

#[test]
fn penalties_keep_the_statistics_finite() {
    let always_fails = FnObjective::new(3, |_: &[f64], _| Err("no".to_string()));
    let result = optimize(
        &always_fails,
        Method::Ga(GaParams::report()),
        RunSettings::new(1, Budget::generations(3)),
    )
    .unwrap();
    assert_eq!(result.best_fitness, -1e6);
    assert_eq!(result.failures.total, 600);
    assert!(
        result
            .history
            .iter()
            .all(|r| r.mean == -1e6 && r.stdev == 0.0)
    );
    assert_eq!(result.failures.first_message.as_deref(), Some("error: no"));
}

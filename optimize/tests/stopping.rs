//! Why a run ends: generations, evaluations (never exceeded), a target fitness, convergence.

use polyroll_optimize::test_functions::Sphere;
use polyroll_optimize::{
    Budget, CmaesParams, FgaParams, GaParams, Method, NelderMeadParams, RunSettings, StopReason,
    optimize,
};

#[test]
fn a_generation_budget_runs_exactly_that_many() {
    let sphere = Sphere::new(3).unwrap();
    let r = optimize(
        &sphere,
        Method::Fga(FgaParams::default()),
        RunSettings::new(1, Budget::generations(7)),
    )
    .unwrap();
    assert_eq!(r.stop_reason, StopReason::MaxGenerations);
    assert_eq!((r.generations, r.evaluations, r.history.len()), (7, 700, 7));
    let gens: Vec<u64> = r.history.iter().map(|h| h.generation).collect();
    assert_eq!(gens, (0..7).collect::<Vec<_>>());
    // best is the best ever: it never decreases
    assert!(r.history.windows(2).all(|w| w[1].best >= w[0].best));
}

#[test]
fn an_evaluation_budget_is_never_exceeded() {
    let sphere = Sphere::new(5).unwrap();
    for (method, budget) in [
        (Method::Ga(GaParams::report()), 1_099),
        (Method::Cmaes(CmaesParams::default()), 1_001),
        (Method::NelderMead(NelderMeadParams::default()), 1_000),
    ] {
        let r = optimize(
            &sphere,
            method,
            RunSettings::new(1, Budget::evaluations(budget)),
        )
        .unwrap();
        assert_eq!(r.stop_reason, StopReason::MaxEvaluations);
        assert!(r.evaluations <= budget);
        assert!(
            r.evaluations + 200 > budget,
            "{} of {budget}",
            r.evaluations
        );
    }
}

#[test]
fn a_target_fitness_stops_the_run() {
    let sphere = Sphere::new(3).unwrap();
    let r = optimize(
        &sphere,
        Method::Cmaes(CmaesParams::default()),
        RunSettings::new(1, Budget::evaluations(10_000).with_target(-1e-3)),
    )
    .unwrap();
    assert_eq!(r.stop_reason, StopReason::TargetReached);
    assert!(r.best_fitness >= -1e-3);
    assert!(r.history[r.history.len() - 2].best < -1e-3);
}

#[test]
fn local_methods_without_restarts_stop_when_converged() {
    let sphere = Sphere::new(3).unwrap();
    let nm = optimize(
        &sphere,
        Method::NelderMead(NelderMeadParams {
            max_restarts: 0,
            ..NelderMeadParams::default()
        }),
        RunSettings::new(1, Budget::evaluations(100_000)),
    )
    .unwrap();
    assert!(matches!(&nm.stop_reason, StopReason::Converged(d) if d.contains("nelder-mead")));
    assert!(nm.best_fitness > -1e-12);
    let cma = optimize(
        &sphere,
        Method::Cmaes(CmaesParams {
            max_restarts: 0,
            ..CmaesParams::default()
        }),
        RunSettings::new(1, Budget::evaluations(100_000)),
    )
    .unwrap();
    assert!(matches!(&cma.stop_reason, StopReason::Converged(d) if d.contains("cmaes")));
    assert!(cma.evaluations < 100_000);
}

#[test]
fn every_method_handles_a_single_gene() {
    let line = Sphere::new(1).unwrap();
    for method in [
        Method::Ga(GaParams::report()),
        Method::Fga(FgaParams::default()),
        Method::Cmaes(CmaesParams::default()),
        Method::NelderMead(NelderMeadParams::default()),
        Method::Hybrid(Default::default()),
    ] {
        let name = method.name();
        let r = optimize(
            &line,
            method,
            RunSettings::new(2, Budget::evaluations(8_000)),
        )
        .unwrap();
        assert!(r.best_fitness > -1e-2, "{name}: {}", r.best_fitness);
    }
}

//! Each method reaches the optimum of sphere (10-D), Rosenbrock (4-D) and Rastrigin (4-D) — all
//! maximised as -f, optimum f(x*) = 0 at x* = (1, ..., 1) — to a stated tolerance on f within a
//! stated budget of evaluations, for seeds 1, 2 and 3.
//!
//! The settings are honest ones, not tuned per seed. The GAs run with the report's parameters: a
//! GA's precision is bounded by its mutation width (the MATLAB GA moves every gene by up to
//! +-0.05 of the box, 0.5 units here; FGA by +-0.05 with probability 0.3), so their tolerances are
//! coarse and on Rastrigin they say "at or next to the global basin". CMA-ES and Nelder-Mead start
//! far from the optimum, at genes 0.1 (x = -4.1 for sphere and Rastrigin, five of Rastrigin's
//! lattice cells from x* in every coordinate). The hybrid refines the report's GA's best with
//! Nelder-Mead. `cargo test -- --nocapture` prints the table.

use polyroll_optimize::test_functions::{Rastrigin, Rosenbrock, Sphere};
use polyroll_optimize::{
    Budget, CmaesParams, FgaParams, GaParams, HybridParams, Method, NelderMeadParams, Objective,
    RunSettings, optimize,
};

/// genes 0.1 in every coordinate: the far start of the local methods
fn far(d: usize) -> Option<Vec<f64>> {
    Some(vec![0.1; d])
}

fn method(name: &str, d: usize) -> Method {
    match name {
        "ga" => Method::Ga(GaParams::report()),
        "fga" => Method::Fga(FgaParams::default()),
        "cmaes" => Method::Cmaes(CmaesParams {
            initial_mean: far(d),
            ..CmaesParams::default()
        }),
        "nelder-mead" => Method::NelderMead(NelderMeadParams {
            initial_point: far(d),
            ..NelderMeadParams::default()
        }),
        "hybrid" => Method::Hybrid(HybridParams::default()),
        other => unreachable!("{other}"),
    }
}

/// (method, budget in evaluations, tolerance on f) for one function.
type Case = (&'static str, u64, f64);

fn check(function: &str, objective: &dyn Objective, cases: &[Case]) {
    let d = objective.dimension();
    let mut failures = Vec::new();
    for &(name, budget, tolerance) in cases {
        let mut reached = Vec::new();
        for seed in 1..=3 {
            let settings = RunSettings::new(seed, Budget::evaluations(budget));
            let result = optimize(objective, method(name, d), settings).expect("valid settings");
            assert!(result.evaluations <= budget);
            assert_eq!(result.failures.total, 0);
            reached.push(-result.best_fitness);
        }
        let worst = reached.iter().copied().fold(0.0, f64::max);
        println!(
            "| {name:11} | {function:14} | {budget:6} | {} | {tolerance:.0e} |",
            reached
                .iter()
                .map(|f| format!("{f:.2e}"))
                .collect::<Vec<_>>()
                .join(" ")
        );
        if worst > tolerance {
            failures.push(format!(
                "{name} on {function}: f = {reached:?} > {tolerance:e} in {budget} evaluations"
            ));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn sphere_10d() {
    check(
        "sphere 10-D",
        &Sphere::new(10).unwrap(),
        &[
            ("ga", 40_000, 0.2),
            ("fga", 40_000, 0.1),
            ("cmaes", 4_000, 1e-8),
            ("nelder-mead", 3_000, 1e-8),
            ("hybrid", 10_000, 1e-8),
        ],
    );
}

#[test]
fn rosenbrock_4d() {
    check(
        "Rosenbrock 4-D",
        &Rosenbrock::new(4).unwrap(),
        &[
            ("ga", 40_000, 0.5),
            ("fga", 40_000, 1.0),
            ("cmaes", 5_000, 1e-8),
            ("nelder-mead", 2_000, 1e-8),
            ("hybrid", 10_000, 1e-8),
        ],
    );
}

#[test]
fn rastrigin_4d() {
    check(
        "Rastrigin 4-D",
        &Rastrigin::new(4).unwrap(),
        &[
            ("ga", 40_000, 2.0),
            ("fga", 40_000, 0.1),
            ("cmaes", 40_000, 1e-8),
            ("nelder-mead", 20_000, 1e-8),
            ("hybrid", 20_000, 1e-8),
        ],
    );
}

//! Ask/tell gives the run that `Optimizer::run` gives: the same history (every generation's
//! best, mean, stdev, evaluation count; the wall time aside), the same best genes and the same individuals, bit for
//! bit, for every method (grid4's streamed round included), when the caller tells the same
//! fitness values. A failed evaluation told as `Err` is scored and counted as the run would.

use polyroll_optimize::test_functions::Rosenbrock;
use polyroll_optimize::{
    AskTell, Budget, CmaesParams, FgaParams, GaParams, Grid4Params, HybridParams, Method,
    NelderMeadParams, Objective, Optimizer, RunSettings,
};

fn methods() -> Vec<(&'static str, Method, Budget)> {
    vec![
        (
            "ga",
            Method::Ga(GaParams::default()),
            Budget::generations(6),
        ),
        (
            "fga",
            Method::Fga(FgaParams::default()),
            Budget::generations(6),
        ),
        (
            "cmaes",
            Method::Cmaes(CmaesParams {
                population: Some(8),
                ..CmaesParams::default()
            }),
            Budget::evaluations(200),
        ),
        (
            "nelder-mead",
            Method::NelderMead(NelderMeadParams::default()),
            Budget::evaluations(150),
        ),
        (
            "hybrid",
            Method::Hybrid(HybridParams::default()),
            Budget::evaluations(300),
        ),
        (
            "grid4",
            Method::Grid4(Grid4Params::default()),
            Budget::generations(2),
        ),
    ]
}

/// `f` with one failure in twenty (an error message), as a rollout that diverges would.
fn with_failures(f: &Rosenbrock, genes: &[f64], seed: u64) -> Result<f64, String> {
    if seed % 20 == 3 {
        Err(format!("diverged at seed {seed}"))
    } else {
        f.evaluate(genes, seed)
    }
}

#[test]
fn ask_tell_is_the_run() {
    let f = Rosenbrock::new(3).unwrap();
    let failing = polyroll_optimize::FnObjective::new(3, |g: &[f64], s| with_failures(&f, g, s));
    for (name, method, budget) in methods() {
        let settings = RunSettings {
            record_individuals: true,
            ..RunSettings::new(11, budget)
        };
        let mut direct = Optimizer::new(&failing, method.clone(), settings.clone()).unwrap();
        let direct_result = direct.run(&failing).unwrap();

        let run = Optimizer::new(&failing, method, settings).unwrap();
        let mut at = AskTell::start(run);
        let mut asked = 0;
        while let Some(batch) = at.ask().unwrap() {
            asked += batch.len();
            let fitness = batch
                .iter()
                .map(|(g, s)| with_failures(&f, g, *s))
                .collect();
            at.tell(fitness).unwrap();
        }
        let (result, told) = at.finish();
        let result = result.unwrap();
        assert_eq!(asked as u64, told.evaluations(), "{name}");
        // Everything but the wall time.
        let timeless = |o: &Optimizer| -> Vec<_> {
            o.history()
                .iter()
                .map(|r| polyroll_optimize::GenerationRecord {
                    wall_s: 0.0,
                    ..r.clone()
                })
                .collect()
        };
        assert_eq!(timeless(&told), timeless(&direct), "{name}: history");
        assert_eq!(
            result.best_genes, direct_result.best_genes,
            "{name}: best genes"
        );
        assert_eq!(
            result.best_fitness.to_bits(),
            direct_result.best_fitness.to_bits(),
            "{name}"
        );
        assert_eq!(
            result.individuals, direct_result.individuals,
            "{name}: individuals"
        );
        assert_eq!(told.failures(), direct.failures(), "{name}: failures");
    }
}

#[test]
fn ask_tell_refuses_a_wrong_tell_and_ends_when_dropped() {
    let f = Rosenbrock::new(2).unwrap();
    let run = Optimizer::new(
        &f,
        Method::Cmaes(CmaesParams::default()),
        RunSettings::new(1, Budget::evaluations(100)),
    )
    .unwrap();
    let mut at = AskTell::start(run);
    let batch = at.ask().unwrap().expect("a first batch");
    assert!(at.ask().is_err(), "asked twice without telling");
    assert!(
        at.tell(vec![Ok(0.0)]).is_err() || batch.len() == 1,
        "a tell of the wrong length"
    );
    at.tell(batch.iter().map(|(g, s)| f.evaluate(g, *s)).collect())
        .unwrap();
    assert!(at.tell(vec![]).is_err(), "a tell without an ask");
    drop(at); // the run thread ends instead of waiting forever
}

/// A caller that gives up (drops the run mid-generation, or finishes it early) gets no
/// generation recorded after it: the run thread's remaining batches fail, and the observer
/// (which writes a run's folder) is not called for them. Generations told in full are.
#[test]
fn a_run_given_up_records_no_generation_it_did_not_evaluate() {
    use std::sync::Arc;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let f = Rosenbrock::new(3).unwrap();
    for finish_early in [false, true] {
        let settings = RunSettings::new(5, Budget::generations(6));
        let method = Method::Cmaes(polyroll_optimize::CmaesParams {
            population: Some(6),
            ..Default::default()
        });
        let optimizer = Optimizer::new(&f, method, settings).unwrap();
        let observed = Arc::new(AtomicUsize::new(0));
        let seen = Arc::clone(&observed);
        let mut run = AskTell::start_observing(optimizer, move |_| {
            seen.fetch_add(1, Ordering::SeqCst);
            std::ops::ControlFlow::Continue(())
        });
        // Two generations told in full, then a batch asked and never told.
        for _ in 0..2 {
            let batch = run.ask().unwrap().unwrap();
            let scores = batch.iter().map(|(g, s)| f.evaluate(g, *s)).collect();
            run.tell(scores).unwrap();
        }
        assert!(run.ask().unwrap().is_some());
        if finish_early {
            let (_, optimizer) = run.finish();
            assert_eq!(
                optimizer.generation(),
                3,
                "the third generation ends, failed"
            );
        } else {
            drop(run);
        }
        assert_eq!(
            observed.load(Ordering::SeqCst),
            2,
            "finish early: {finish_early}"
        );
    }
}

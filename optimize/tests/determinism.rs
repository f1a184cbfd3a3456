//! The same seed gives the same run on 1 and on 2 threads: every random draw comes from a stream
//! keyed by (seed, generation, index, purpose), and every batch is collected in index order.
//! Also pins the outcome of one run with a golden fingerprint.

mod common;

use common::{NoisyFailingSphere, all_methods, quiet_deliberate_panics};
use polyroll_optimize::test_functions::Sphere;
use polyroll_optimize::{Budget, GaParams, Method, RunResult, RunSettings, optimize};

fn run_on_threads(threads: usize, method: &Method, seed: u64) -> RunResult {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let objective = NoisyFailingSphere::new(4);
    let settings = RunSettings::new(seed, Budget::generations(40).with_evaluations(3_000))
        .recording_individuals();
    pool.install(|| optimize(&objective, method.clone(), settings))
        .unwrap()
}

#[test]
fn one_and_two_threads_give_the_same_history_for_every_method() {
    quiet_deliberate_panics();
    for (name, method) in all_methods() {
        let one = run_on_threads(1, &method, 11);
        let two = run_on_threads(2, &method, 11);
        assert!(
            one.same_outcome(&two),
            "{name}: 1 thread {:?} vs 2 threads {:?}",
            one.history.last(),
            two.history.last()
        );
        assert_eq!(one.fingerprint(), two.fingerprint(), "{name}");
        assert_eq!(one.individuals, two.individuals, "{name}");
        assert_eq!(one.failures, two.failures, "{name}");
        assert!(
            one.history.len() >= 5,
            "{name} ran {} generations",
            one.history.len()
        );
    }
}

#[test]
fn failures_are_counted_the_same_on_any_thread_count() {
    quiet_deliberate_panics();
    // The report's GA samples the whole box, so it hits every failing corner.
    let method = Method::Ga(GaParams::report());
    let one = run_on_threads(1, &method, 3);
    let two = run_on_threads(2, &method, 3);
    assert!(one.failures.errors > 0 && one.failures.non_finite > 0 && one.failures.panics > 0);
    assert_eq!(one.failures, two.failures);
}

#[test]
fn a_different_seed_gives_a_different_run() {
    let method = Method::Ga(GaParams::report());
    let a = run_on_threads(2, &method, 1);
    let b = run_on_threads(2, &method, 2);
    assert_ne!(a.fingerprint(), b.fingerprint());
}

/// Golden value: the report's GA on the 3-D sphere, seed 7, 5 generations. Only IEEE arithmetic
/// (no libm) is involved, so this holds on every platform; a change means the streams, the GA or
/// the records changed — update it deliberately.
#[test]
fn golden_fingerprint_of_the_report_ga() {
    let sphere = Sphere::new(3).unwrap();
    let result = optimize(
        &sphere,
        Method::Ga(GaParams::report()),
        RunSettings::new(7, Budget::generations(5)),
    )
    .unwrap();
    assert_eq!(result.evaluations, 1_000);
    println!(
        "fingerprint {:#018x}, best {:e}",
        result.fingerprint(),
        result.best_fitness
    );
    assert_eq!(result.fingerprint(), GOLDEN);
}

const GOLDEN: u64 = 0xcf40_ec21_f5a8_5305;

//! The report's shrinking 4-value grid: the box it keeps round by round on separable quadratics
//! whose maximiser is known (in the middle, at an edge, at a corner), checked against ranges
//! computed by hand with exact fractions and against a brute-force enumeration written here;
//! the same run on 1 and 2 threads; resume equals an uninterrupted run. Memory: `grid4_memory.rs`.

mod common;

use polyroll_optimize::{
    Budget, Checkpoint, FnObjective, Grid4Params, Method, MethodState, Optimizer, RunSettings,
    optimize, resume,
};
/// f(g) = -sum_j (g_j - c_j)^2: separable, maximised at c.
fn quadratic(c: Vec<f64>) -> FnObjective<impl Fn(&[f64], u64) -> Result<f64, String> + Sync> {
    let d = c.len();
    FnObjective::new(d, move |g: &[f64], _| {
        Ok(-g
            .iter()
            .zip(&c)
            .map(|(x, c)| (x - c) * (x - c))
            .sum::<f64>())
    })
}

/// The box after each of `rounds` rounds.
fn boxes(objective: &dyn polyroll_optimize::Objective, rounds: u64) -> Vec<Vec<[f64; 2]>> {
    let settings = RunSettings::new(1, Budget::generations(rounds));
    let mut run =
        Optimizer::new(objective, Method::Grid4(Grid4Params::default()), settings).unwrap();
    let mut out = Vec::new();
    while run.step(objective).unwrap().is_some() {
        let MethodState::Grid4(s) = run.state() else {
            panic!("grid4 state")
        };
        out.push(s.lo.iter().zip(&s.hi).map(|(&a, &b)| [a, b]).collect());
    }
    out
}

fn assert_box(got: &[[f64; 2]], want: &[[f64; 2]], what: &str) {
    for (j, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g[0] - w[0]).abs() < 1e-12 && (g[1] - w[1]).abs() < 1e-12,
            "{what}, gene {j}: got [{}, {}], want [{}, {}]",
            g[0],
            g[1],
            w[0],
            w[1]
        );
    }
}

/// Gene ranges by hand (values v_k = lo + (hi - lo) k / 3; the nearest to c wins):
/// - c = 0.4 (middle): {0, 1/3, 2/3, 1} -> 1/3, middle -> [0, 2/3];
///   {0, 2/9, 4/9, 2/3} -> 4/9 -> [2/9, 2/3]; {2/9, 10/27, 14/27, 2/3} -> 10/27 -> [2/9, 14/27].
/// - c = 0.95 (edge, then middle): -> 1, edge -> [2/3, 1]; {2/3, 7/9, 8/9, 1} -> 1 -> [8/9, 1];
///   {8/9, 25/27, 26/27, 1} -> 26/27 (0.963) -> [25/27, 1].
/// - c = 0 and c = 1 (a corner): [0, 1/3], [0, 1/9], [0, 1/27] and [2/3, 1], [8/9, 1], [26/27, 1].
#[test]
fn the_box_shrinks_as_the_report_says_for_middle_edge_and_corner_optima() {
    let got = boxes(&quadratic(vec![0.4, 0.95, 0.0, 1.0]), 3);
    let want = [
        [
            [0.0, 2.0 / 3.0],
            [2.0 / 3.0, 1.0],
            [0.0, 1.0 / 3.0],
            [2.0 / 3.0, 1.0],
        ],
        [
            [2.0 / 9.0, 2.0 / 3.0],
            [8.0 / 9.0, 1.0],
            [0.0, 1.0 / 9.0],
            [8.0 / 9.0, 1.0],
        ],
        [
            [2.0 / 9.0, 14.0 / 27.0],
            [25.0 / 27.0, 1.0],
            [0.0, 1.0 / 27.0],
            [26.0 / 27.0, 1.0],
        ],
    ];
    assert_eq!(got.len(), 3);
    for (round, (g, w)) in got.iter().zip(&want).enumerate() {
        assert_box(g, w, &format!("round {}", round + 1));
    }
    // Widths: 2/3 for a middle value, 1/3 for an edge value, every round.
    let w = |b: &[f64; 2]| b[1] - b[0];
    assert!(
        (w(&got[2][0]) - 8.0 / 27.0).abs() < 1e-12,
        "middle three times"
    );
    assert!(
        (w(&got[2][1]) - 2.0 / 27.0).abs() < 1e-12,
        "edge, edge, middle"
    );
    assert!(
        (w(&got[2][2]) - 1.0 / 27.0).abs() < 1e-12,
        "edge three times"
    );
}

/// The rule by brute force, independently of the crate: every combination in a nested loop,
/// the first best in the documented order (gene 1 the fastest digit), then shrink.
fn brute_force_rounds(f: &dyn Fn(&[f64]) -> f64, d: usize, rounds: usize) -> Vec<Vec<[f64; 2]>> {
    let mut b = vec![[0.0, 1.0]; d];
    let mut out = Vec::new();
    let value = |r: [f64; 2], k: usize| match k {
        0 => r[0],
        3 => r[1],
        _ => r[0] + (r[1] - r[0]) * k as f64 / 3.0,
    };
    for _ in 0..rounds {
        let mut best: Option<(f64, Vec<usize>)> = None;
        for i in 0..4usize.pow(d as u32) {
            let ks: Vec<usize> = (0..d).map(|j| (i / 4usize.pow(j as u32)) % 4).collect();
            let g: Vec<f64> = ks
                .iter()
                .enumerate()
                .map(|(j, &k)| value(b[j], k))
                .collect();
            let fit = f(&g);
            if best.as_ref().is_none_or(|(bf, _)| fit > *bf) {
                best = Some((fit, ks));
            }
        }
        let ks = best.unwrap().1;
        b = ks
            .iter()
            .enumerate()
            .map(|(j, &k)| match k {
                0 => [value(b[j], 0), value(b[j], 1)],
                3 => [value(b[j], 2), value(b[j], 3)],
                _ => [value(b[j], k - 1), value(b[j], k + 1)],
            })
            .collect();
        out.push(b.clone());
    }
    out
}

#[test]
fn a_non_separable_function_follows_the_brute_force_enumeration() {
    // Coupled and multimodal, with exact ties on the inert gene 3 (first value wins).
    let f = |g: &[f64]| {
        (7.0 * g[0]).sin() * (5.0 * g[1] + g[0]).cos() - (g[2] - 0.3 * g[0]).powi(2) + 0.0 * g[3]
    };
    let objective = FnObjective::new(4, move |g: &[f64], _| Ok(f(g)));
    let got = boxes(&objective, 6);
    let want = brute_force_rounds(&f, 4, 6);
    for (round, (g, w)) in got.iter().zip(&want).enumerate() {
        assert_box(g, w, &format!("round {}", round + 1));
    }
    // The inert gene keeps its first value: [0, 1/3^r].
    assert!((got[5][3][1] - 1.0 / 729.0).abs() < 1e-15);
}

fn run_on(threads: usize, d: usize, rounds: u64) -> polyroll_optimize::RunResult {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let objective = common::NoisyFailingSphere::new(d);
    let settings = RunSettings::new(9, Budget::generations(rounds)).recording_individuals();
    pool.install(|| optimize(&objective, Method::Grid4(Grid4Params::default()), settings))
        .unwrap()
}

#[test]
fn one_and_two_threads_give_the_same_rounds() {
    common::quiet_deliberate_panics();
    // 4^7 = 16 384 evaluations a round: 16 blocks, so both threads share every round, and the
    // noisy, failing sphere makes the seeds and the failure accounting matter.
    let one = run_on(1, 7, 3);
    let two = run_on(2, 7, 3);
    assert!(one.same_outcome(&two));
    assert_eq!(one.fingerprint(), two.fingerprint());
    assert_eq!(one.failures, two.failures);
    assert!(one.failures.total > 0, "the failing corners are sampled");
    assert_eq!(one.evaluations, 3 * 16_384);
    for (a, b) in one.history.iter().zip(&two.history) {
        assert_eq!(a.mean.to_bits(), b.mean.to_bits());
        assert_eq!(a.stdev.to_bits(), b.stdev.to_bits());
    }
}

#[test]
fn resume_after_a_round_equals_the_uninterrupted_run() {
    let objective = quadratic(vec![0.31, 0.77, 0.5, 0.02, 0.9]);
    let settings = RunSettings::new(4, Budget::generations(5)).recording_individuals();
    let method = Method::Grid4(Grid4Params::default());
    let full = optimize(&objective, method.clone(), settings.clone()).unwrap();
    for cut in 1..5 {
        let mut run = Optimizer::new(&objective, method.clone(), settings.clone()).unwrap();
        for _ in 0..cut {
            run.step(&objective).unwrap().unwrap();
        }
        let json = run.checkpoint().to_json().unwrap();
        let resumed = resume(&objective, Checkpoint::from_json(&json).unwrap()).unwrap();
        assert!(resumed.same_outcome(&full), "cut after round {cut}");
    }
}

#[test]
fn too_many_genes_or_a_budget_below_one_round_are_refused_with_the_count() {
    let big = FnObjective::new(25, |_: &[f64], _| Ok(0.0));
    let e = Optimizer::new(
        &big,
        Method::Grid4(Grid4Params::default()),
        RunSettings::new(1, Budget::generations(1)),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("grid4") && e.contains("25") && e.contains("24"),
        "{e}"
    );
    let six = FnObjective::new(6, |_: &[f64], _| Ok(0.0));
    let e = Optimizer::new(
        &six,
        Method::Grid4(Grid4Params::default()),
        RunSettings::new(1, Budget::evaluations(4000)),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("4096") && e.contains("4000"), "{e}");
}

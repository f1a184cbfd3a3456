//! `World::step` of every preset, built through the model (`polyroll_model::Robot`, as
//! `polyroll simulate` builds it), at 1 ms and 1/60 s: a window of consecutive steps from a
//! snapshot taken after 2 s, so that every path the preset meets (fast path, Newton, primal,
//! clarabel, localised impacts) is in the measure. And the contact solve on problems harvested
//! from the icosahedron gait at 1/60 s, by contact count and kind (stick, slide, mixed), on each
//! path: `auto` (fast path, then Newton, then the primal lagged cone, then clarabel), `newton`
//! (no fast path), `primal` (the primal lagged cone alone) and `clarabel`.
//!
//!     cargo bench -p polyroll-benches --bench preset_step

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use polyroll_benches::{harvest, preset_names, preset_world};
use polyroll_engine::{ContactParams, ImpulseSolver};
use std::hint::black_box;
use std::time::Duration;

fn preset_steps(c: &mut Criterion) {
    let mut g = c.benchmark_group("preset_step");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    for name in preset_names() {
        for (label, dt, window) in [("1ms", 1e-3, 1000usize), ("60hz", 1.0 / 60.0, 120)] {
            let mut world = preset_world(name, dt, 2.0);
            let start = world.state().clone();
            g.throughput(Throughput::Elements(window as u64));
            g.bench_function(format!("{name}_{label}_x{window}"), |b| {
                b.iter_batched(
                    || start.clone(),
                    |s| {
                        world.set_state(s).expect("state");
                        world.run(black_box(dt), window).expect("steps");
                    },
                    BatchSize::SmallInput,
                );
            });
        }
    }
    g.finish();
}

fn solve_by_kind(c: &mut Criterion) {
    let mut g = c.benchmark_group("contact_solve_by_kind");
    g.warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(1));
    let problems = harvest("icosahedron-rolling", 1.0 / 60.0, 20.0);
    let default = ContactParams::default();
    let paths = [
        ("auto", default.clone()),
        (
            "newton",
            ContactParams {
                fast_path: false,
                ..default.clone()
            },
        ),
        (
            "primal",
            ContactParams {
                fast_path: false,
                newton: false,
                ..default.clone()
            },
        ),
        (
            "clarabel",
            ContactParams {
                fast_path: false,
                newton: false,
                primal: false,
                ..default
            },
        ),
    ];
    for (n, kind, problem, memory) in &problems {
        for (path, params) in &paths {
            let mut solver = ImpulseSolver::new();
            if solver.solve(problem, params, memory).is_err() {
                continue;
            }
            g.bench_function(format!("{path}_{n}_contacts_{}", kind.name()), |b| {
                b.iter(|| {
                    solver
                        .solve(black_box(problem), params, memory)
                        .expect("solve")
                });
            });
        }
    }
    g.finish();
}

criterion_group!(benches, preset_steps, solve_by_kind);
criterion_main!(benches);

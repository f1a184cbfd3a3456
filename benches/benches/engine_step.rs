//! Engine benchmarks: `World::step` on the resting octagon (the robot's own steps are measured
//! through the model, `preset_step`), and the impulse solve alone with 1, 2, 4 and 8 contacts on the fast path and on clarabel (fast path
//! and Newton off).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use polyroll_benches::{resting_octagon, resting_problem, settled};
use polyroll_engine::{ContactParams, ImpulseSolver};
use std::hint::black_box;

fn step_benches(c: &mut Criterion) {
    let h = 1e-3;
    let mut g = c.benchmark_group("step");
    let resting = settled(&resting_octagon(), h, 100);
    let snapshot = resting.state().clone();
    let mut world = resting;
    g.throughput(Throughput::Elements(1));
    g.bench_function("octagon_resting_1ms", |b| {
        b.iter(|| {
            world.step(black_box(h)).expect("step");
        });
        world.set_state(snapshot.clone()).expect("state");
    });
    g.finish();
}

fn solve_benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("contact_solve");
    for n in [1usize, 2, 4, 8] {
        for (label, fast) in [("fast_path", true), ("clarabel", false)] {
            let params = ContactParams {
                fast_path: fast,
                newton: fast,
                ..ContactParams::default()
            };
            let (problem, memory) = resting_problem(n, params.clone());
            let mut solver = ImpulseSolver::new();
            solver.solve(&problem, &params, &memory).expect("solve");
            g.bench_function(format!("{label}_{n}_contacts"), |b| {
                b.iter(|| {
                    solver
                        .solve(black_box(&problem), &params, &memory)
                        .expect("solve")
                });
            });
        }
    }
    g.finish();
}

criterion_group!(benches, step_benches, solve_benches);
criterion_main!(benches);

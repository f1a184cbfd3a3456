//! Engine benchmarks: `World::step` on the resting octagon and the rolling robot scene, and the
//! impulse solve alone with 1, 2, 4 and 8 contacts on the fast path and on clarabel (fast path
//! and Newton off).

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use polyroll_benches::{resting_octagon, resting_problem, robot, settled};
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
    // The robot rolling: 2000 consecutive steps from a snapshot taken once it rolls.
    let rolling = settled(&robot(), h, 3000);
    let start = rolling.state().clone();
    let mut world = rolling;
    let window = 2000u64;
    g.throughput(Throughput::Elements(window));
    g.sample_size(20);
    g.bench_function("robot_rolling_1ms_x2000", |b| {
        b.iter_batched(
            || start.clone(),
            |s| {
                world.set_state(s).expect("state");
                world.run(h, window as usize).expect("steps");
            },
            BatchSize::SmallInput,
        );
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

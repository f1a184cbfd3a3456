//! Throughput of the `sim` objective: evaluations per second of 30 s rollouts of the
//! `octagon-rolling` preset, evaluated in parallel (rayon) on 1 and on 2 threads.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use polyroll_model::presets::preset;
use polyroll_optimize::Objective;
use polyroll_optimize::objectives::{SimObjective, SimScore, default_sim_genes};
use rayon::prelude::*;
use std::hint::black_box;

fn sim_throughput(c: &mut Criterion) {
    let base = preset("octagon-rolling", &[]).expect("preset");
    let objective = SimObjective::new(base, default_sim_genes(), SimScore::Nominal);
    let d = objective.dimension();
    // A small population around the middle of the genome.
    let population: Vec<Vec<f64>> = (0..4)
        .map(|i| (0..d).map(|j| 0.4 + 0.05 * ((i + j) % 4) as f64).collect())
        .collect();
    let mut g = c.benchmark_group("sim_objective_30s");
    g.sample_size(10);
    g.throughput(Throughput::Elements(population.len() as u64));
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool");
        g.bench_function(format!("{threads}_threads"), |b| {
            b.iter(|| {
                pool.install(|| {
                    let f: Vec<f64> = population
                        .par_iter()
                        .map(|genes| objective.evaluate(black_box(genes), 0).unwrap_or(f64::NAN))
                        .collect();
                    black_box(f)
                })
            });
        });
    }
    g.finish();
}

criterion_group!(benches, sim_throughput);
criterion_main!(benches);

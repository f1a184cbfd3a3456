//! Throughput of the `analytic` objective (the report's `rolling_check_general`): evaluations
//! per second over a batch of 10 000 random genomes on 1 and 2 threads, through the listing's
//! array form (`rolling_check_general`, which also builds the report's series) and through the
//! objective's one-pass `general_fitness` (the same double); and over a grid4-like batch, in
//! which omega (gene 12) takes 4 values in runs, as in a round of `--method grid4`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use polyroll_model::analytic::{general_fitness, rolling_check_general};
use rayon::prelude::*;
use std::hint::black_box;

const BATCH: usize = 10_000;

fn genomes() -> Vec<[f64; 12]> {
    let mut x: u64 = 0x2545_F491_4F6C_DD1D;
    (0..BATCH)
        .map(|_| {
            [0; 12].map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                (x >> 11) as f64 / (1u64 << 53) as f64
            })
        })
        .collect()
}

fn analytic_throughput(c: &mut Criterion) {
    let population = genomes();
    let mut grid_like = genomes();
    for (i, g) in grid_like.iter_mut().enumerate() {
        g[11] = (i * 4 / BATCH) as f64 / 3.0;
    }
    let mut g = c.benchmark_group("analytic_objective");
    g.sample_size(10);
    g.throughput(Throughput::Elements(BATCH as u64));
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool");
        g.bench_function(format!("listing_arrays/{threads}_threads"), |b| {
            b.iter(|| {
                pool.install(|| {
                    let f: f64 = population
                        .par_iter()
                        .map(|g| rolling_check_general(black_box(g)).map_or(0.0, |r| r.fitness))
                        .sum();
                    black_box(f)
                })
            });
        });
        g.bench_function(format!("one_pass/{threads}_threads"), |b| {
            b.iter(|| {
                pool.install(|| {
                    let f: f64 = population
                        .par_iter()
                        .map(|g| general_fitness(black_box(g)).unwrap_or(0.0))
                        .sum();
                    black_box(f)
                })
            });
        });
        g.bench_function(format!("one_pass_grid4_order/{threads}_threads"), |b| {
            b.iter(|| {
                pool.install(|| {
                    let f: f64 = grid_like
                        .par_iter()
                        .map(|g| general_fitness(black_box(g)).unwrap_or(0.0))
                        .sum();
                    black_box(f)
                })
            });
        });
    }
    g.finish();
}

criterion_group!(benches, analytic_throughput);
criterion_main!(benches);

//! Every contact solve of a preset's rollout, recorded once and replayed through the standalone
//! solver: a solver change measured on the same problems, without the chaos that moves the
//! rollout (and so the problems) when the answers move within the solver's tolerance.
//!
//!     cargo run --release -p polyroll-benches --example solve_replay -- \
//!         record icosahedron-rolling 1/60 30 solves.json
//!     cargo run --release -p polyroll-benches --example solve_replay -- replay solves.json
//!
//! `replay` prints the solves, the share each path finished, the Newton steps and fast-path
//! attempts, and the time a solve; then, by number of contacts and path (Newton's answers
//! split by whether its factored form finished them), the share of the solves and of the
//! solve time; under valgrind's callgrind, the instructions of
//! `ImpulseSolver::solve` divided by the solves are the figure to compare between builds.

use polyroll_benches::preset_world;
use polyroll_engine::{ContactParams, ImpulseSolver, RecordedSolve, SolvePath};
use std::collections::BTreeMap;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.iter().map(String::as_str).collect::<Vec<_>>()[..] {
        ["record", preset, dt, duration, file] => record(preset, dt, duration, file),
        ["replay", file] => replay(file),
        _ => Err("usage: solve_replay record PRESET DT DURATION FILE | replay FILE".into()),
    }
}

/// A step or duration as "1/60" or "0.001", in s (the CLI's reading of a number).
fn seconds(text: &str) -> Result<f64, Box<dyn std::error::Error>> {
    match polyroll_model::config::parse_number(text) {
        Some(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("{text}: a step or duration must be a positive number of seconds").into()),
    }
}

fn record(
    preset: &str,
    dt: &str,
    duration: &str,
    file: &str,
) -> Result<(), Box<dyn std::error::Error>> {
    let (dt, duration) = (seconds(dt)?, seconds(duration)?);
    // A preset that does not exist is an error naming the presets, not the helper's panic.
    polyroll_model::presets::preset(preset, &[])?;
    let mut world = preset_world(preset, dt, 0.0);
    world.record_solves(true);
    world.run(dt, (duration / dt).round() as usize)?;
    let solves = world.take_recorded_solves();
    std::fs::write(file, serde_json::to_string(&solves)?).map_err(|e| format!("{file}: {e}"))?;
    println!(
        "{preset} h = {dt} s, {duration} s: {} solves recorded to {file}",
        solves.len()
    );
    Ok(())
}

fn replay(file: &str) -> Result<(), Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(file).map_err(|e| format!("{file}: {e}"))?;
    let solves: Vec<RecordedSolve> =
        serde_json::from_str(&text).map_err(|e| format!("{file}: not recorded solves: {e}"))?;
    let params = ContactParams::default();
    let mut solver = ImpulseSolver::new();
    let mut paths = [0usize; 4];
    let (mut newton, mut attempts) = (0u64, 0u64);
    // (contacts, path) => (solves, ns): where the solve time goes.
    let mut kinds: BTreeMap<(usize, usize), (usize, u128)> = BTreeMap::new();
    let clock = Instant::now();
    for s in &solves {
        let start = Instant::now();
        let stats = solver.solve(&s.problem, &params, &s.warm_start)?;
        let ns = start.elapsed().as_nanos();
        let path = match stats.path {
            SolvePath::NoContact | SolvePath::FastPath => 0,
            SolvePath::Newton => 1,
            SolvePath::Primal => 2,
            SolvePath::Clarabel => 3,
        };
        paths[path] += 1;
        newton += u64::from(stats.newton_iterations);
        attempts += u64::from(stats.fast_path_attempts);
        // Newton's answers split by whether the factored iteration had to finish them.
        let kind = match path {
            1 if stats.factored_iterations > 0 => 2,
            1 => 1,
            p if p >= 2 => p + 1,
            p => p,
        };
        let entry = kinds.entry((s.problem.contacts.len(), kind)).or_default();
        entry.0 += 1;
        entry.1 += ns;
    }
    let n = solves.len().max(1) as f64;
    let share = |k: usize| 100.0 * paths[k] as f64 / n;
    println!(
        "{} solves: fast path {:.1} %, Newton {:.1} %, primal {:.1} %, clarabel {:.1} %; \
         {newton} Newton steps, {attempts} fast-path attempts; {:.2} us a solve",
        solves.len(),
        share(0),
        share(1),
        share(2),
        share(3),
        1e6 * clock.elapsed().as_secs_f64() / n
    );
    let total_ns = kinds.values().map(|(_, ns)| ns).sum::<u128>().max(1) as f64;
    println!("by contacts and path: solves (share of the solves, of the solve time), mean us");
    const NAMES: [&str; 5] = ["fast path", "Newton", "factored", "primal", "clarabel"];
    for (&(contacts, kind), &(count, ns)) in &kinds {
        println!(
            "  {contacts} {}, {}: {count} ({:.1} %, {:.1} %), {:.2} us",
            if contacts == 1 { "contact" } else { "contacts" },
            NAMES[kind],
            100.0 * count as f64 / n,
            100.0 * ns as f64 / total_ns,
            1e-3 * ns as f64 / count as f64
        );
    }
    Ok(())
}

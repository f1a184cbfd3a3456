//! Where a rollout's time goes, step by step: the engine's stages (forces, detection, assembly,
//! solve, integration, impact localisation) and the model's per-step metrics, for a preset at a
//! step size, on one core:
//!
//!     cargo run --release -p polyroll-model --example stage_profile -- PRESET [DT] [DURATION] [untimed]
use polyroll_engine::World;
use polyroll_model::metrics::Metrics;
use polyroll_model::{Robot, presets};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("icosahedron-rolling", String::as_str);
    let dt: f64 = match args.get(2) {
        Some(s) if s.contains('/') => {
            let (a, b) = s.split_once('/').ok_or("dt")?;
            a.parse::<f64>()? / b.parse::<f64>()?
        }
        Some(s) => s.parse()?,
        None => 1.0 / 60.0,
    };
    let duration: f64 = args.get(3).map_or(Ok(30.0), |s| s.parse())?;
    let config = presets::preset(name, &[])?;
    let robot = Robot::build(&config)?;
    let mut world = World::new(robot.model.clone(), robot.state.clone())?;
    // `untimed` leaves the stage clock off, as in a rollout (for instruction counts).
    world.set_stage_timing(args.get(4).map(String::as_str) != Some("untimed"));
    let mut metrics = Metrics::new(&robot, world.state());
    let steps = (duration / dt).round() as u64;
    let (mut step_ns, mut metrics_ns) = (0u64, 0u64);
    let mut t = [0u64; 7];
    let (mut substeps, mut solves, mut impacts, mut contact_steps) = (0u64, 0u64, 0u64, 0u64);
    for _ in 0..steps {
        let c = Instant::now();
        let stats = *world.step(dt)?;
        step_ns += c.elapsed().as_nanos() as u64;
        let c = Instant::now();
        metrics.record(&robot, world.state(), dt, &stats);
        metrics_ns += c.elapsed().as_nanos() as u64;
        let s = &stats.times;
        for (a, b) in t.iter_mut().zip([
            s.check_ns,
            s.forces_ns,
            s.contacts_ns,
            s.assemble_ns,
            s.solve_ns,
            s.integrate_ns,
            s.impacts_ns,
        ]) {
            *a += b;
        }
        substeps += stats.substeps as u64;
        solves += stats.solves as u64;
        impacts += stats.impacts as u64;
        contact_steps += u64::from(stats.contacts > 0);
    }
    let per = |ns: u64| ns as f64 / steps as f64 / 1000.0;
    println!(
        "{name} h = {dt:.6} s, {steps} steps: {:.0} steps/s (step only)",
        1e9 * steps as f64 / step_ns as f64
    );
    println!(
        "  per step (us): step {:.2}, metrics {:.2}",
        per(step_ns),
        per(metrics_ns)
    );
    for (label, ns) in [
        "check",
        "forces",
        "contacts",
        "assemble",
        "solve",
        "integrate",
        "impacts",
    ]
    .iter()
    .zip(t)
    {
        println!("    {label:10} {:.2}", per(ns));
    }
    println!(
        "  per step: substeps {:.2}, solves {:.2}, impacts {:.3}; steps with contact {:.1} %",
        substeps as f64 / steps as f64,
        solves as f64 / steps as f64,
        impacts as f64 / steps as f64,
        100.0 * contact_steps as f64 / steps as f64
    );
    Ok(())
}

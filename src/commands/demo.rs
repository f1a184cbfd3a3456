//! `polyroll demo`: the tour a newcomer runs first.

use clap::Args;
use polyroll_engine::{SolvePath, World, scenes::RobotScene};
use std::process::ExitCode;

/// Arguments of `polyroll demo`.
#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Folder for the demo's report files.
    #[arg(long, default_value = "polyroll-demo")]
    pub out: std::path::PathBuf,
}

/// Runs the demo (for now: the engine's robot scene, timed).
pub fn run(_args: &DemoArgs) -> anyhow::Result<ExitCode> {
    println!("polyroll {} — demo", env!("CARGO_PKG_VERSION"));
    println!("The engine is in place; the robot model, validation, optimizer and hardware");
    println!("schedules land with their issues. Engine check:");
    let scene = RobotScene::default().build()?;
    let mut world = World::new(scene.model, scene.state)?;
    let h = 1e-3;
    let steps = 10_000;
    let start = std::time::Instant::now();
    let (mut fast, mut clarabel) = (0usize, 0usize);
    for _ in 0..steps {
        match world.step(h)?.solve.path {
            SolvePath::FastPath => fast += 1,
            SolvePath::Clarabel => clarabel += 1,
            SolvePath::NoContact => {}
        }
    }
    let wall = start.elapsed().as_secs_f64();
    let x = world.state().bodies[scene.frame.0].position;
    println!(
        "  octagon with a driven moving mass, {steps} steps of 1 ms: frame moved {:+.3} m in x, \
         {:.0} steps/s; steps on the fast path {:.1} %, on clarabel {:.2} %, airborne the rest",
        x.x,
        steps as f64 / wall,
        100.0 * fast as f64 / steps as f64,
        100.0 * clarabel as f64 / steps as f64
    );
    Ok(ExitCode::SUCCESS)
}

//! `polyroll`: the command-line program. A thin shell over the library crates: it parses
//! arguments, reads configurations, prints and writes files; no physics lives here.

use clap::{Parser, Subcommand};

/// Simulate, optimize and drive resonant rolling polyhedra.
#[derive(Debug, Parser)]
#[command(name = "polyroll", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// The main job: a tour of what polyroll does (grows as the project lands its pieces).
    Demo,
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Demo => {
            demo();
            std::process::ExitCode::SUCCESS
        }
    }
}

/// The demo, for now: the engine's resting and sliding checks, printed.
fn demo() {
    println!("polyroll {} — demo", env!("CARGO_PKG_VERSION"));
    println!("The engine is in place; the robot model, validation, optimizer and hardware");
    println!("schedules land with their issues. Engine check:");
    match polyroll_engine::scenes::RobotScene::default().build() {
        Ok(scene) => {
            let mut world = match polyroll_engine::World::new(scene.model, scene.state) {
                Ok(w) => w,
                Err(e) => {
                    eprintln!("error: {e}");
                    return;
                }
            };
            let h = 1e-3;
            let start = std::time::Instant::now();
            let steps = 10_000;
            let (mut fast, mut clarabel) = (0usize, 0usize);
            for _ in 0..steps {
                match world.step(h) {
                    Ok(s) if s.solve.path == polyroll_engine::SolvePath::FastPath => fast += 1,
                    Ok(s) if s.solve.path == polyroll_engine::SolvePath::Clarabel => clarabel += 1,
                    Ok(_) => {}
                    Err(e) => {
                        eprintln!("error: {e}");
                        return;
                    }
                }
            }
            let wall = start.elapsed().as_secs_f64();
            let x = world.state().bodies[scene.frame.0].position;
            println!(
                "  octagon with a driven moving mass, {steps} steps of 1 ms: frame moved \
                 {:+.3} m in x, {:.0} steps/s; steps on the fast path {:.1} %, on clarabel {:.2} %, \
                 airborne the rest",
                x.x,
                steps as f64 / wall,
                100.0 * fast as f64 / steps as f64,
                100.0 * clarabel as f64 / steps as f64
            );
        }
        Err(e) => eprintln!("error: {e}"),
    }
}

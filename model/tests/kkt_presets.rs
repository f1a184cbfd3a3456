//! Every contact solve of every preset, at h = 1 ms and 1/60 s, answers exact Coulomb friction:
//! its Alart-Curnier natural residual (a velocity, zero exactly at the solution) is within the
//! solvers' tolerance of zero, whichever path produced it (fast path, Newton, primal, clarabel);
//! and clarabel, the fallback, solves at most 3 % of the steps with contact.

use polyroll_engine::{SolvePath, World};
use polyroll_model::Robot;
use polyroll_model::presets::{PRESETS, preset};

/// The natural residual allowed, relative to the largest free contact velocity |r|: ten times
/// the solvers' own relative tolerances (1e-6 on slip speed and direction in the fast path and
/// on the residual in Newton, 1e-6 on the normal impulses in the lagged-cone fixed point, which
/// moves the friction bound by mu 1e-6 of the largest impulse), for the conversion between
/// impulse and velocity scales across contacts of unequal Delassus entries.
const KKT_TOLERANCE: f64 = 1e-5;

/// The most steps with contact that clarabel may solve: the 3 %.
const MAX_CLARABEL_SHARE: f64 = 0.03;

#[derive(Default, Debug)]
struct Tally {
    contact_steps: u64,
    clarabel_steps: u64,
    worst: f64,
    worst_path: Option<SolvePath>,
}

fn audit(name: &str, dt: f64, seconds: f64) -> Tally {
    let c = preset(name, &[format!("sim.dt={dt}")]).unwrap();
    let robot = Robot::build(&c).unwrap();
    let mut world = World::new(robot.model.clone(), robot.state.clone()).unwrap();
    world.set_kkt_audit(true);
    let mut t = Tally::default();
    for _ in 0..(seconds / dt).round() as usize {
        let s = *world.step(dt).unwrap();
        if s.solves == 0 {
            continue;
        }
        t.contact_steps += 1;
        t.clarabel_steps += u64::from(s.clarabel_solves > 0);
        if s.max_kkt_residual > t.worst {
            t.worst = s.max_kkt_residual;
            t.worst_path = Some(s.solve.path);
        }
    }
    t
}

#[test]
fn every_solve_of_every_preset_is_exact_coulomb() {
    for (name, _, _) in PRESETS {
        for (dt, seconds) in [(1e-3, 5.0), (1.0 / 60.0, 30.0)] {
            let t = audit(name, dt, seconds);
            println!("{name} dt {dt}: {t:?}");
            assert!(
                t.contact_steps > 0,
                "{name} dt {dt}: never touched the ground"
            );
            assert!(
                t.worst <= KKT_TOLERANCE,
                "{name} dt {dt}: KKT residual {:.2e} of |r| (path {:?}) above {KKT_TOLERANCE:e}",
                t.worst,
                t.worst_path
            );
            let share = t.clarabel_steps as f64 / t.contact_steps as f64;
            assert!(
                share <= MAX_CLARABEL_SHARE,
                "{name} dt {dt}: clarabel solved {} of {} steps with contact ({:.1} %)",
                t.clarabel_steps,
                t.contact_steps,
                100.0 * share
            );
        }
    }
}

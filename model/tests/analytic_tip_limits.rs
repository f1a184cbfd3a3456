//! The analytical tip limits of physics.md against rollouts: the frame's back edge does not lift
//! just below the limit and does lift just above it.
//! - Static: the moving mass held at p_x tips the frame iff p_x > e_x M / m_m.
//! - Dynamic: with the spring tuned k = m_m w^2 (Eq. 4) and anchored at d in the frame, the mass
//!   hangs g / w^2 below d and oscillates q_x = A cos(w t); the moment about the front edge is
//!   then exactly linear in q and the frame tips iff A > A_f = g (M e_x - m_m d_x) /
//!   (m_m w^2 (r_i + d_y)). (For a mass that instead tracks a moving rest point rigidly, the
//!   gravity moment of the displaced mass adds g to the denominator's w^2 (r_i + d_y) / ...:
//!   A = g (M e_x - m_m d_x) / (m_m (g + w^2 (r_i + d_y))); physics.md's form is the resonant
//!   one, and the test reproduces that setup.)
//!
//! The closed forms are the library's (`analytic::closed_form`, `validate::closed_form`), the
//! scenes `validate::scenes`; `polyroll validate` runs the same limits by bisection.

use polyroll_engine::World;
use polyroll_model::Robot;
use polyroll_model::analytic::closed_form::static_tip_limit_x;
use polyroll_model::validate::closed_form::{resonant_onset_amplitude, tip_geometry};
use polyroll_model::validate::scenes::{self, Frame, SprungMass};

const FRAME: Frame = Frame::prism(8, 0.25);
const MF: f64 = 0.5;
const MM: f64 = 1.5;

/// A `body` suspension with a stiff spring (w_k rad/s) and near-critical damping, so that the
/// mass tracks its rest point, held at `(dx, dy)` in the frame.
fn robot(dx: f64, dy: f64, wk: f64, dt: f64) -> Robot {
    let sprung = SprungMass {
        mass: MM,
        radius: 0.04,
        stiffness: MM * wk * wk,
        damping: 1.4 * MM * wk,
    };
    let drive = scenes::step_drive([dx, dy], 0.0, 0.0);
    let mut c = scenes::with_mass(FRAME, MF, 2.0, sprung, drive, 3.0);
    c.sim.dt = dt;
    Robot::build(&c).unwrap()
}

/// Largest lift of the frame's lowest-but-one vertex ring: the rotation angle of the frame, rad,
/// after letting the mass settle for `settle` s with the drive running.
fn max_tilt(robot: &Robot, dt: f64, settle: f64, duration: f64) -> f64 {
    let mut w = World::new(robot.model.clone(), robot.state.clone()).unwrap();
    let mut tilt = 0.0f64;
    while w.state().time < duration {
        w.step(dt).unwrap();
        if w.state().time > settle {
            let q = w.state().bodies[robot.frame.0].orientation;
            tilt = tilt.max(q.angle_between(glam::DQuat::IDENTITY));
        }
    }
    tilt
}

#[test]
fn static_tip_at_ex_m_over_mm() {
    let ex = FRAME.geometry().unwrap().front_edge().0;
    let p_star = static_tip_limit_x(ex, MF, MM);
    for dt in [5e-4, 1e-3] {
        for (ratio, tips) in [(0.98, false), (1.02, true)] {
            // The rest point sits p_x from the centroid; the mass hangs g / w_k^2 below it.
            let r = robot(ratio * p_star, 0.0, 60.0, dt);
            let tilt = max_tilt(&r, dt, 0.5, 3.0);
            assert_eq!(
                tilt > 1e-3,
                tips,
                "dt {dt}: p_x = {ratio} p*: tilt {tilt} rad"
            );
        }
    }
}

#[test]
fn dynamic_tip_onset_at_a_f() {
    let geometry = tip_geometry(&FRAME.geometry().unwrap()).unwrap();
    for dt in [5e-4, 1e-3] {
        for (omega, dx, dy) in [(8.0, 0.0, 0.0), (10.0, 0.02, -0.03), (12.0, -0.02, 0.03)] {
            // Forward about the front edge, backward about the back edge (e_x -> -e_x): the
            // oscillation swings both ways, so the smaller limit is the onset.
            let a_f = resonant_onset_amplitude(&geometry, MF, MM, omega, [dx, dy]).unwrap();
            for (ratio, tips) in [(0.98, false), (1.02, true)] {
                // Free oscillation: no drive, k = m_m w^2, the mass released A ahead of its
                // sagged rest position at rest (q_x = A cos w t).
                let mut r = robot(dx, dy, omega, dt);
                r.model = strip_damping(&r, omega);
                let mass = r.mass.unwrap().0;
                r.state.bodies[mass].position.x += ratio * a_f;
                let tilt = max_tilt(&r, dt, 0.0, 2.0);
                assert_eq!(
                    tilt > 1e-5,
                    tips,
                    "dt {dt}, w {omega}, d ({dx}, {dy}): A = {ratio} A_f = {} m: tilt {tilt} rad",
                    ratio * a_f
                );
            }
        }
    }
}

/// The robot's model rebuilt with an undamped spring k = m_m w^2.
fn strip_damping(r: &Robot, omega: f64) -> std::sync::Arc<polyroll_engine::Model> {
    let mut c = r.config.clone();
    let mm = c.mass.as_mut().unwrap();
    mm.damping = 0.0;
    mm.stiffness = Some(MM * omega * omega);
    Robot::build(&c).unwrap().model
}

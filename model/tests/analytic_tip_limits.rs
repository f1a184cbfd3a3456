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

use polyroll_engine::World;
use polyroll_model::Robot;
use polyroll_model::config::from_toml_str;
use std::f64::consts::PI;

const G: f64 = 9.81;
const N: usize = 8;
const L: f64 = 0.25;
const MF: f64 = 0.5;
const MM: f64 = 1.5;

fn inradius() -> f64 {
    L / (2.0 * (PI / N as f64).tan())
}

/// A `body` suspension with a stiff spring (w_k rad/s) and near-critical damping, so that the
/// mass tracks its rest point; drive amplitude `a` (m) at `omega` (rad/s) about `(dx, dy)`.
fn robot(dx: f64, dy: f64, a: f64, omega: f64, wk: f64, dt: f64) -> Robot {
    let k = MM * wk * wk;
    let c = 1.4 * MM * wk;
    let text = format!(
        r#"
[frame]
shape = "prism"
sides = {N}
edge_length = {L}
length = 0.3
mass = {MF}
[ground]
friction = 2.0
[mass]
mass = {MM}
radius = 0.04
stiffness = {k}
damping = {c}
suspension = "body"
[drive]
omega = {omega}
r1 = {a}
offset = [{dx}, {dy}]
theta0 = 0.0
start_time = 0.0
[sim]
dt = {dt}
duration = 3.0
"#
    );
    Robot::build(&from_toml_str(&text, &[]).unwrap()).unwrap()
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
    let ex = L / 2.0;
    let p_star = ex * (MF + MM) / MM;
    for dt in [5e-4, 1e-3] {
        for (ratio, tips) in [(0.98, false), (1.02, true)] {
            // The rest point sits p_x from the centroid; the mass hangs g / w_k^2 below it.
            let r = robot(ratio * p_star, 0.0, 0.0, 10.0, 60.0, dt);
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
    let (ri, ex) = (inradius(), L / 2.0);
    let m = MF + MM;
    for dt in [5e-4, 1e-3] {
        for (omega, dx, dy) in [(8.0, 0.0, 0.0), (10.0, 0.02, -0.03), (12.0, -0.02, 0.03)] {
            // Forward about the front edge, backward about the back edge (e_x -> -e_x): the
            // oscillation swings both ways, so the smaller limit is the onset.
            let a_front = G * (m * ex - MM * dx) / (MM * omega * omega * (ri + dy));
            let a_back = G * (m * ex + MM * dx) / (MM * omega * omega * (ri + dy));
            let a_f = a_front.min(a_back);
            for (ratio, tips) in [(0.98, false), (1.02, true)] {
                // Free oscillation: no drive, k = m_m w^2, the mass released A ahead of its
                // sagged rest position at rest (q_x = A cos w t).
                let mut r = robot(dx, dy, 0.0, omega, omega, dt);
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

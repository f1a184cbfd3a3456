//! Rolling against closed forms (physics.md): a passive regular prism down a slope reaches the
//! rimless-wheel steady speed.

use polyroll_engine::World;
use polyroll_model::Robot;
use polyroll_model::config::from_toml_str;
use std::f64::consts::PI;

const G: f64 = 9.81;

/// A prism on a slope, set pivoting about its front bottom edge at `w0` rad/s: the centroid
/// moves with w0 x (centroid - edge) = w0 (r_i, 0, e_x) in the slope's frame.
fn prism(n: usize, l: f64, slope_deg: f64, w0: f64, dt: f64) -> Robot {
    let (ri, ex) = (l / (2.0 * (PI / n as f64).tan()), l / 2.0);
    let q = glam::DQuat::from_rotation_y(slope_deg.to_radians());
    let v = q * glam::DVec3::new(w0 * ri, 0.0, w0 * ex);
    let (vx, vz) = (v.x, v.z);
    let text = format!(
        r#"
[frame]
shape = "prism"
sides = {n}
edge_length = {l}
length = 0.3
mass = 1.0
inertia = "solid"
[ground]
friction = 1.2
slope_deg = {slope_deg}
[sim]
dt = {dt}
initial_velocity = [{vx}, 0.0, {vz}]
initial_angular_velocity = [0.0, {w0}, 0.0]
"#
    );
    Robot::build(&from_toml_str(&text, &[]).unwrap()).unwrap()
}

/// Steady rimless-wheel speed along the slope, m/s (physics.md), and the post-impact w0.
fn rimless_wheel_speed(n: usize, l: f64, gamma: f64) -> (f64, f64) {
    let a = PI / n as f64;
    let r = l / (2.0 * a.sin());
    let ic = r * r * (1.0 + 2.0 * a.cos().powi(2)) / 6.0; // per unit mass
    let ie = ic + r * r;
    let eta = (ic + r * r * (2.0 * a).cos()) / ie;
    assert!(
        2.0 * eta * eta * a.sin() * gamma.sin() >= (1.0 - eta * eta) * (1.0 - (a - gamma).cos()),
        "no steady cycle"
    );
    let k = 4.0 * G * r * a.sin() * gamma.sin() / ie;
    let w1 = (k / (1.0 - eta * eta)).sqrt();
    let w0 = eta * w1;
    let c = 2.0 * G * r / ie;
    // T = integral of d th / w(th), th from gamma - alpha to gamma + alpha (Simpson).
    let (lo, hi, m) = (gamma - a, gamma + a, 20_000);
    let f = |th: f64| 1.0 / (w0 * w0 + c * ((gamma - a).cos() - th.cos())).sqrt();
    let hstep = (hi - lo) / m as f64;
    let mut s = f(lo) + f(hi);
    for i in 1..m {
        s += f(lo + i as f64 * hstep) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    let period = s * hstep / 3.0;
    (l / period, w0)
}

/// Mean speed along the slope over the faces rolled after `settle` face changes.
fn simulated_speed(n: usize, l: f64, slope_deg: f64, dt: f64) -> f64 {
    let gamma = slope_deg.to_radians();
    let (_, w0) = rimless_wheel_speed(n, l, gamma);
    let robot = prism(n, l, slope_deg, w0, dt);
    let mut w = World::new(robot.model.clone(), robot.state.clone()).unwrap();
    let dir = glam::DVec3::new(gamma.cos(), 0.0, -gamma.sin());
    let mut face = robot.geometry.bottom_face();
    let mut changes = Vec::new();
    while changes.len() < 40 && w.state().time < 20.0 {
        w.step(dt).unwrap();
        let s = &w.state().bodies[robot.frame.0];
        let f = robot
            .geometry
            .face_index(s.orientation, robot.ground_normal);
        if f != face {
            face = f;
            changes.push((w.state().time, s.position.dot(dir)));
        }
    }
    assert!(changes.len() >= 40, "rolled only {} faces", changes.len());
    let (t0, x0) = changes[15];
    let (t1, x1) = changes[39];
    (x1 - x0) / (t1 - t0)
}

#[test]
fn passive_octagon_reaches_rimless_wheel_speed() {
    // Within 2 % at 0.5 ms and 1 ms. The error is first order in h (each impact is resolved
    // within one step, and contact closes speculatively): about 2.8 % at 2 ms on the gentler
    // slope and more at 1/60 s, which is checked against a looser bound to catch regressions.
    for (dt, tol) in [(5e-4, 0.02), (1e-3, 0.02), (1.0 / 60.0, 0.3)] {
        for slope in [6.0, 10.0] {
            let (v_exact, _) = rimless_wheel_speed(8, 0.2, f64::to_radians(slope));
            let v = simulated_speed(8, 0.2, slope, dt);
            let err = (v - v_exact).abs() / v_exact;
            eprintln!(
                "dt {dt}, slope {slope} deg: {v:.4} vs {v_exact:.4} m/s ({:.2} %)",
                100.0 * err
            );
            assert!(err < tol, "dt {dt}, slope {slope}: {v} vs {v_exact} m/s");
        }
    }
}

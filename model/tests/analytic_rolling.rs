//! Rolling against closed forms (physics.md): a passive regular prism down a slope reaches the
//! rimless-wheel steady speed.

use polyroll_engine::World;
use polyroll_model::Robot;
use polyroll_model::validate::closed_form::RimlessWheel;
use polyroll_model::validate::scenes::{self, Frame};

/// A uniform solid prism (1 kg, 0.3 m long, friction 1.2) on a slope, set pivoting about its
/// front bottom edge at `w0` rad/s: the centroid moves with w0 x (centroid - edge) =
/// w0 (r_i, 0, e_x) in the slope's frame ([`scenes::set_pivoting`]).
/// `gap_tolerance` is the impact localisation's (`sim.gap_tolerance`), m.
fn prism(n: usize, l: f64, slope_deg: f64, w0: f64, dt: f64, gap_tolerance: f64) -> Robot {
    let frame = Frame::prism(n, l);
    let mut c = scenes::passive(frame, 1.0, slope_deg, 1.2, 10.0);
    scenes::set_pivoting(&mut c, &frame.geometry().unwrap(), w0);
    c.sim.dt = dt;
    c.sim.gap_tolerance = gap_tolerance;
    Robot::build(&c).unwrap()
}

/// Steady rimless-wheel speed along the slope, m/s (physics.md), and the post-impact w0.
fn rimless_wheel_speed(n: usize, l: f64, gamma: f64) -> (f64, f64) {
    let wheel = RimlessWheel {
        sides: n,
        edge_length: l,
    };
    let cycle = wheel.steady_cycle(gamma).expect("no steady cycle");
    (cycle.speed, cycle.w_after)
}

/// Mean speed along the slope over the faces rolled after `settle` face changes.
fn simulated_speed(n: usize, l: f64, slope_deg: f64, dt: f64, gap_tolerance: f64) -> f64 {
    let gamma = slope_deg.to_radians();
    let (_, w0) = rimless_wheel_speed(n, l, gamma);
    let robot = prism(n, l, slope_deg, w0, dt, gap_tolerance);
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
    // The pivot-exact midpoint step keeps the pivot phase's energy and takes exactly the
    // plastic impact's share at each localised impact, so the steady speed is the closed form's
    // at any step up to the impact instant's localisation tolerance: the claim (validate's
    // tolerance, docs/validation.md) is 1 % at 0.5 ms and 1 ms and 2 % at 1/60 s. Measured:
    // below 0.01 % and 0.02 %.
    for (dt, tol) in [(5e-4, 0.01), (1e-3, 0.01), (1.0 / 60.0, 0.02)] {
        for slope in [6.0, 10.0] {
            let (v_exact, _) = rimless_wheel_speed(8, 0.2, f64::to_radians(slope));
            let v = simulated_speed(8, 0.2, slope, dt, 1e-6);
            let err = (v - v_exact).abs() / v_exact;
            eprintln!(
                "dt {dt}, slope {slope} deg: {v:.4} vs {v_exact:.4} m/s ({:.2} %)",
                100.0 * err
            );
            assert!(err < tol, "dt {dt}, slope {slope}: {v} vs {v_exact} m/s");
        }
    }
}

#[test]
fn a_looser_impact_localisation_keeps_the_rimless_wheel_speed() {
    // `sim.gap_tolerance` g lets the localisation stop with the next edge up to g from the
    // ground (or into it): the impact's configuration is then off by an angle of about
    // g / (edge length) = 5e-4 rad at g = 1e-4 m, and the plastic impact's energy share
    // (cos^2 of the edge angle's change) by about as much relative. The steady speed then
    // stays within the same claim as at the default tolerance.
    for (dt, tol) in [(1e-3, 0.01), (1.0 / 60.0, 0.02)] {
        for gap in [1e-5, 1e-4] {
            let (v_exact, _) = rimless_wheel_speed(8, 0.2, f64::to_radians(8.0));
            let v = simulated_speed(8, 0.2, 8.0, dt, gap);
            let err = (v - v_exact).abs() / v_exact;
            eprintln!(
                "dt {dt}, gap tolerance {gap} m: {v:.4} vs {v_exact:.4} m/s ({:.3} %)",
                100.0 * err
            );
            assert!(err < tol, "dt {dt}, gap {gap}: {v} vs {v_exact} m/s");
        }
    }
}

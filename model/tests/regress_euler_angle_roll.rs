//! Regression: the report's simulator measured the roll with Euler angles ("twice the actual
//! angle"). polyroll integrates the roll from the angular velocity; it must stay exact through
//! many full turns: equal to the faces rolled times 2 pi / n (to within the current face's
//! rocking), where the report's way — summing differences of the XYZ Euler angle — wraps.

use polyroll_engine::World;
use polyroll_model::config::from_toml_str;
use polyroll_model::{Robot, rollout};
use std::f64::consts::PI;

fn rolling_hexagon(dt: f64) -> Robot {
    // A hexagon set pivoting about its front edge at 4 rad/s on a 12 degree slope.
    let (n, l, w0, slope) = (6usize, 0.2, 4.0, 12f64.to_radians());
    let (ri, ex) = (l / (2.0 * (PI / n as f64).tan()), l / 2.0);
    let v = glam::DQuat::from_rotation_y(slope) * glam::DVec3::new(w0 * ri, 0.0, w0 * ex);
    let text = format!(
        "[frame]\nshape = \"prism\"\nsides = {n}\nedge_length = {l}\nlength = 0.3\nmass = 1.0\n\
         [ground]\nfriction = 1.2\nslope_deg = 12.0\n\
         [sim]\ndt = {dt}\nduration = 6.0\ninitial_velocity = [{}, 0.0, {}]\n\
         initial_angular_velocity = [0.0, {w0}, 0.0]\n",
        v.x, v.z
    );
    Robot::build(&from_toml_str(&text, &[]).unwrap()).unwrap()
}

#[test]
fn regress_euler_angle_roll() {
    for dt in [1e-3, 1.0 / 60.0] {
        let robot = rolling_hexagon(dt);
        let s = rollout::run(&robot, false).unwrap().summary;
        let step = 2.0 * PI / 6.0;
        assert!(
            s.faces_net >= 12,
            "dt {dt}: rolled only {} faces",
            s.faces_net
        );
        let expected = s.faces_net as f64 * step;
        assert!(
            (s.roll_angle_rad - expected).abs() < step,
            "dt {dt}: roll {} rad vs faces {} * 2 pi / n = {expected} rad",
            s.roll_angle_rad,
            s.faces_net
        );
        // In its plane, the 3D rotation angle equals the roll angle.
        assert!((s.rotation_angle_rad - s.roll_angle_rad).abs() < 0.01 * s.roll_angle_rad);

        // The report's measure (this test only: no Euler angles in polyroll itself): sum the
        // step-to-step differences of an Euler angle of the frame. Its y angle lives in
        // [-pi/2, pi/2] and folds back at the extremes, so the sum loses whole turns.
        let mut w = World::new(robot.model.clone(), robot.state.clone()).unwrap();
        let euler_y = |q: glam::DQuat| q.to_euler(glam::EulerRot::XYZ).1;
        let mut prev = euler_y(w.state().bodies[robot.frame.0].orientation);
        let mut euler_total = 0.0;
        for _ in 0..(6.0 / dt).round() as usize {
            w.step(dt).unwrap();
            let e = euler_y(w.state().bodies[robot.frame.0].orientation);
            euler_total += e - prev;
            prev = e;
        }
        assert!(
            (euler_total - s.roll_angle_rad).abs() > PI,
            "dt {dt}: the Euler-angle sum {euler_total} should have lost turns (roll {})",
            s.roll_angle_rad
        );
    }
}

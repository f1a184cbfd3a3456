//! Contact against closed forms: a box resting on a face, a box on an incline (stick, slide,
//! stop), and the tipping force of a prism pushed at its top edge. Each at h = 1 ms and 1/60 s.

use glam::DVec3;
use polyroll_engine::{State, World, Wrench, scenes};
use std::f64::consts::PI;
use std::sync::Arc;

const G: f64 = 9.81;
const STEPS: [f64; 2] = [1e-3, 1.0 / 60.0];
const BOX: DVec3 = DVec3::new(0.4, 0.3, 0.2);

/// `steps` steps of `h`, asserting that every contact solve converged (fast path, Newton, or
/// clarabel's lagged-cone fixed point to its tolerance).
fn run_converged(w: &mut World, h: f64, steps: usize) {
    for _ in 0..steps {
        let not_converged = w.step(h).unwrap().not_converged;
        assert_eq!(
            not_converged,
            0,
            "h = {h}: a contact solve did not converge at t = {}",
            w.state().time
        );
    }
}

#[test]
fn resting_box_does_not_creep_and_carries_its_weight() {
    for h in STEPS {
        let scene = scenes::box_on_ground(1.3, BOX, 0.5).unwrap();
        let x0 = scene.state.bodies[scene.frame.0].position;
        let mut w = World::new(scene.model.clone(), scene.state).unwrap();
        for step in 0..(10.0 / h).round() as usize {
            run_converged(&mut w, h, 1);
            if step >= 10 {
                let total: f64 = w.workspace().impulses().chunks(3).map(|c| c[0]).sum();
                let weight = 1.3 * G * h;
                assert!(
                    (total - weight).abs() <= 1e-6 * weight,
                    "h = {h}: normal impulses {total} vs m g h = {weight}"
                );
            }
        }
        let x = w.state().bodies[scene.frame.0].position;
        assert!(
            (x - x0).length() < 1e-6,
            "h = {h}: crept {:e} m",
            (x - x0).length()
        );
    }
}

/// Position along the slope's downhill direction.
fn along_slope(state: &State, body: usize, slope: f64) -> (f64, f64) {
    let dir = DVec3::new(slope.cos(), 0.0, -slope.sin());
    let b = &state.bodies[body];
    (b.position.dot(dir), b.velocity.dot(dir))
}

#[test]
fn incline_sticks_below_friction_angle() {
    let (mu, slope) = (0.5, 20f64.to_radians());
    for h in STEPS {
        let scene = scenes::box_on_incline(1.0, BOX, slope, mu).unwrap();
        let (s0, _) = along_slope(&scene.state, scene.frame.0, slope);
        let mut w = World::new(scene.model.clone(), scene.state).unwrap();
        run_converged(&mut w, h, (2.0 / h).round() as usize);
        let (s1, _) = along_slope(w.state(), scene.frame.0, slope);
        assert!((s1 - s0).abs() < 1e-6, "h = {h}: drifted {:e} m", s1 - s0);
    }
}

#[test]
fn incline_slides_with_coulomb_acceleration() {
    let (mu, slope) = (0.5, 35f64.to_radians());
    let a_exact = G * (slope.sin() - mu * slope.cos());
    for h in STEPS {
        let scene = scenes::box_on_incline(1.0, BOX, slope, mu).unwrap();
        let mut w = World::new(scene.model.clone(), scene.state).unwrap();
        let n = (1.0 / h).round() as usize;
        run_converged(&mut w, h, n);
        let (_, v) = along_slope(w.state(), scene.frame.0, slope);
        let a = v / (n as f64 * h);
        let err = (a - a_exact).abs() / a_exact;
        assert!(err < 0.01, "h = {h}: a = {a} vs {a_exact} m/s^2 ({err:e})");
    }
}

#[test]
fn sliding_box_stops_after_v0_squared_over_2_mu_g() {
    let (mu, v0) = (0.5, 2.0);
    let d_exact = v0 * v0 / (2.0 * mu * G);
    for h in STEPS {
        let scene = scenes::box_on_ground(1.0, BOX, mu).unwrap();
        let mut state = scene.state.clone();
        state.bodies[scene.frame.0].velocity = DVec3::new(v0, 0.0, 0.0);
        let x0 = state.bodies[scene.frame.0].position.x;
        let mut w = World::new(scene.model.clone(), state).unwrap();
        run_converged(&mut w, h, (1.0 / h).round() as usize);
        let b = w.state().bodies[scene.frame.0];
        assert!(
            b.velocity.x.abs() < 1e-9,
            "h = {h}: still moving at {}",
            b.velocity.x
        );
        let d = b.position.x - x0;
        // The midpoint scheme moves with the mean of the velocities before and after each
        // kick: under constant friction its stop distance is v0^2 / (2 mu g) to within the
        // last step's travel, at any step.
        let err = (d - d_exact).abs() / d_exact;
        assert!(err < 0.01, "h = {h}: stopped after {d} m vs {d_exact} m");
    }
}

#[test]
fn sliding_box_never_hops() {
    for h in STEPS {
        let scene = scenes::box_on_ground(1.0, BOX, 0.5).unwrap();
        let mut state = scene.state.clone();
        state.bodies[scene.frame.0].velocity = DVec3::new(2.0, 0.0, 0.0);
        let z0 = state.bodies[scene.frame.0].position.z;
        let mut w = World::new(scene.model.clone(), state).unwrap();
        let mut rise = 0.0f64;
        for _ in 0..(1.0 / h).round() as usize {
            run_converged(&mut w, h, 1);
            rise = rise.max(w.state().bodies[scene.frame.0].position.z - z0);
        }
        assert!(rise < 1e-4, "h = {h}: rose {rise:e} m while sliding");
    }
}

/// A hexagonal prism (side l, inradius r_i) pushed toward +x at its top back edge with force F
/// tips about its front bottom edge when F 2 r_i > m g l / 2: F* = m g l / (4 r_i).
fn pushed_prism_rotation(h: f64, force_ratio: f64) -> f64 {
    let (n, l, len, m, mu) = (6, 0.2, 0.3, 1.0, 1.0);
    let ri = l / (2.0 * (PI / n as f64).tan());
    let f_tip = m * G * l / (4.0 * ri);
    let scene = scenes::prism_on_incline(n, l, len, m, 0.0, mu).unwrap();
    let frame = scene.frame.0;
    let force = DVec3::new(force_ratio * f_tip, 0.0, 0.0);
    let point = DVec3::new(-l / 2.0, 0.0, ri);
    let push = move |_t: f64, s: &State, wr: &mut [Wrench]| {
        let arm = s.bodies[frame].orientation * point;
        wr[frame].add_at(force, arm);
    };
    let model = (*scene.model).clone().with_callback(Arc::new(push));
    let mut w = World::new(Arc::new(model), scene.state.clone()).unwrap();
    let mut max_angle = 0.0f64;
    for _ in 0..(2.0 / h).round() as usize {
        run_converged(&mut w, h, 1);
        let q = w.state().bodies[frame].orientation;
        max_angle = max_angle.max(q.angle_between(glam::DQuat::IDENTITY));
    }
    max_angle
}

#[test]
fn prism_tips_only_above_the_analytic_force() {
    for h in STEPS {
        let below = pushed_prism_rotation(h, 0.98);
        assert!(
            below < 1e-3,
            "h = {h}: tipped at 0.98 F* (rotated {below} rad)"
        );
        let above = pushed_prism_rotation(h, 1.02);
        assert!(
            above > 0.05,
            "h = {h}: did not tip at 1.02 F* (rotated {above} rad)"
        );
    }
}

/// A box dropped flat from rest, its bottom `d` m above the ground: (impacts localised over
/// 1 s, kinetic energy just before and just after the last one, J).
fn dropped_box(d: f64, h: f64) -> (u32, [f64; 2]) {
    let scene = scenes::box_on_ground(1.3, BOX, 0.5).unwrap();
    let mut state = scene.state.clone();
    state.bodies[scene.frame.0].position.z += d;
    let mut w = World::new(scene.model.clone(), state).unwrap();
    let (mut impacts, mut kinetic) = (0, [f64::NAN; 2]);
    for _ in 0..(1.0 / h).round() as usize {
        let stats = w.step(h).unwrap();
        assert_eq!(stats.not_converged, 0);
        if stats.impacts > 0 {
            impacts += stats.impacts;
            kinetic = stats.impact_kinetic;
        }
    }
    let rest = scene.state.bodies[scene.frame.0].position;
    let x = w.state().bodies[scene.frame.0].position;
    assert!(
        (x - rest).length() < 1e-5,
        "d = {d}, h = {h}: rests {x} vs {rest}"
    );
    (impacts, kinetic)
}

#[test]
fn a_landing_is_localised_only_when_it_touches_faster_than_the_impact_speed() {
    let slow = polyroll_engine::Stepping::default().impact_speed;
    for h in STEPS {
        // Touching at sqrt(2 g d) = 0.63 m/s: the instant is found inside the step, where the
        // box carries all of m g d, and the plastic impact of its four corners takes it all.
        let d = 0.02;
        let (impacts, [before, after]) = dropped_box(d, h);
        assert_eq!(impacts, 1, "h = {h}");
        let fall = 1.3 * G * d;
        assert!(
            (before - fall).abs() <= 1e-3 * fall,
            "h = {h}: {before} J before the impact vs m g d = {fall} J"
        );
        assert!(
            after <= 1e-9 * fall,
            "h = {h}: {after} J after a plastic impact"
        );
        // A corner a few um up touches at sqrt(2 g d) = 0.01 m/s, below the impact speed,
        // although its free speed at the end of a 1/60 s step (g h = 0.16 m/s) is above it:
        // the speculative contact lands it, with no localisation.
        let d = 5e-6;
        assert!((2.0 * G * d).sqrt() < slow && G / 60.0 > slow);
        assert_eq!(dropped_box(d, h).0, 0, "h = {h}");
    }
}

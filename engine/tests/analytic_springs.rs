//! Springs: a mass on a spring oscillates with period 2 pi sqrt(m / k); two free bodies on a
//! spring with angular frequency sqrt(k (1/m1 + 1/m2)). Both within 0.5 %.

use glam::DVec3;
use polyroll_engine::{Attachment, Body, BodyState, ModelBuilder, Spring, World};
use std::f64::consts::PI;
use std::sync::Arc;

/// Mean period of `signal` from its upward zero crossings (linear interpolation), in s.
fn mean_period(signal: &[f64], h: f64) -> f64 {
    let mut crossings = Vec::new();
    for (i, w) in signal.windows(2).enumerate() {
        if w[0] < 0.0 && w[1] >= 0.0 {
            crossings.push((i as f64 + w[0] / (w[0] - w[1])) * h);
        }
    }
    assert!(crossings.len() >= 3, "too few oscillations");
    (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64
}

fn spring_mass(h: f64) {
    let (m, k) = (1.0, 100.0);
    let mut b = ModelBuilder::new().gravity(DVec3::ZERO).unwrap();
    let p = b
        .add_body(
            Body::point_mass("mass", m, None).unwrap(),
            BodyState::at(DVec3::new(0.6, 0.0, 0.0)),
        )
        .unwrap();
    b.add_spring(
        Spring::new(
            Attachment::body(p, DVec3::ZERO),
            Attachment::world(DVec3::ZERO),
            0.5,
            k,
            0.0,
        )
        .unwrap(),
    )
    .unwrap();
    let (model, state) = b.build();
    let mut w = World::new(Arc::new(model), state).unwrap();
    let mut vx = Vec::new();
    for _ in 0..(10.0 / h) as usize {
        w.step(h).unwrap();
        vx.push(w.state().bodies[p.0].velocity.x);
    }
    let period = mean_period(&vx, h);
    let exact = 2.0 * PI * (m / k).sqrt();
    let err = (period - exact).abs() / exact;
    assert!(
        err < 5e-3,
        "h = {h}: period {period} s vs {exact} s ({err:e})"
    );
}

fn two_bodies(h: f64) {
    let (m1, m2, k) = (1.0, 3.0, 200.0);
    let mut b = ModelBuilder::new().gravity(DVec3::ZERO).unwrap();
    let a = b
        .add_body(
            Body::point_mass("a", m1, None).unwrap(),
            BodyState::at(DVec3::new(-0.3, 0.0, 0.0)),
        )
        .unwrap();
    let c = b
        .add_body(
            Body::point_mass("b", m2, None).unwrap(),
            BodyState::at(DVec3::new(0.3, 0.0, 0.0)),
        )
        .unwrap();
    b.add_spring(
        Spring::new(
            Attachment::body(a, DVec3::ZERO),
            Attachment::body(c, DVec3::ZERO),
            0.5,
            k,
            0.0,
        )
        .unwrap(),
    )
    .unwrap();
    let (model, state) = b.build();
    let mut w = World::new(Arc::new(model), state).unwrap();
    let mut rel = Vec::new();
    for _ in 0..(10.0 / h) as usize {
        w.step(h).unwrap();
        let s = &w.state().bodies;
        rel.push(s[c.0].velocity.x - s[a.0].velocity.x);
    }
    let omega = 2.0 * PI / mean_period(&rel, h);
    let exact = (k * (1.0 / m1 + 1.0 / m2)).sqrt();
    let err = (omega - exact).abs() / exact;
    assert!(
        err < 5e-3,
        "h = {h}: {omega} rad/s vs {exact} rad/s ({err:e})"
    );
}

#[test]
fn spring_mass_period_1ms() {
    spring_mass(1e-3);
}
#[test]
fn spring_mass_period_60hz() {
    spring_mass(1.0 / 60.0);
}
#[test]
fn two_body_frequency_1ms() {
    two_bodies(1e-3);
}
#[test]
fn two_body_frequency_60hz() {
    two_bodies(1.0 / 60.0);
}

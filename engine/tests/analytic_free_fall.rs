//! Free fall equals each scheme's exact discrete prediction, to round-off:
//! - midpoint (drift-kick-drift, position Verlet) is exact for constant force:
//!   v_N = v0 + N h g, x_N = x0 + N h v0 + (N h)^2 g / 2;
//! - semi-implicit Euler moves with the end-of-step velocity:
//!   v_N = v0 + N h g, x_N = x0 + N h v0 + h^2 g N (N + 1) / 2.

use glam::DVec3;
use polyroll_engine::{Body, BodyState, MassProperties, ModelBuilder, Scheme, Stepping, World};
use std::sync::Arc;

fn check(h: f64, scheme: Scheme) {
    let mut b = ModelBuilder::new()
        .stepping(Stepping {
            scheme,
            ..Stepping::default()
        })
        .unwrap();
    let v0 = DVec3::new(0.3, -0.2, 4.0);
    let x0 = DVec3::new(1.0, 2.0, 3.0);
    let point = b
        .add_body(
            Body::point_mass("point", 0.7, None).unwrap(),
            BodyState {
                velocity: v0,
                ..BodyState::at(x0)
            },
        )
        .unwrap();
    let mp = MassProperties::solid_box(2.0, DVec3::new(0.1, 0.2, 0.3)).unwrap();
    let rigid = b
        .add_body(
            Body::dynamic("box", mp, None).unwrap(),
            BodyState {
                velocity: v0,
                ..BodyState::at(x0)
            },
        )
        .unwrap();
    let (model, state) = b.build();
    let mut world = World::new(Arc::new(model), state).unwrap();
    let g = DVec3::new(0.0, 0.0, -9.81);
    let n = (2.0 / h).round() as usize;
    world.run(h, n).unwrap();
    let nf = n as f64;
    let v_exact = v0 + nf * h * g;
    let x_exact = match scheme {
        Scheme::Midpoint => x0 + nf * h * v0 + (nf * h).powi(2) * g / 2.0,
        Scheme::Euler => x0 + nf * h * v0 + h * h * g * nf * (nf + 1.0) / 2.0,
    };
    for id in [point, rigid] {
        let s = world.state().bodies[id.0];
        assert!(
            (s.velocity - v_exact).length() <= 1e-12 * v_exact.length(),
            "h = {h}: v = {:?}, exact {:?}",
            s.velocity,
            v_exact
        );
        assert!(
            (s.position - x_exact).length() <= 1e-12 * x_exact.length(),
            "h = {h}, {scheme:?}: x = {:?}, exact {:?}",
            s.position,
            x_exact
        );
    }
}

#[test]
fn free_fall_matches_discrete_prediction_at_1ms() {
    check(1e-3, Scheme::Midpoint);
    check(1e-3, Scheme::Euler);
}

#[test]
fn free_fall_matches_discrete_prediction_at_60hz() {
    check(1.0 / 60.0, Scheme::Midpoint);
    check(1.0 / 60.0, Scheme::Euler);
}

//! Torque-free asymmetric body: world angular momentum L = I_w w is conserved, kinetic energy
//! never grows, and the intermediate-axis (Dzhanibekov) flip appears.

use glam::{DMat3, DVec3};
use polyroll_engine::{Body, BodyId, BodyState, MassProperties, ModelBuilder, World};
use std::sync::Arc;

/// Principal moments 1, 2, 3 kg m^2; spin 5 rad/s about the intermediate (y) axis, perturbed.
fn spinning_body() -> (World, BodyId) {
    let mut b = ModelBuilder::new().gravity(DVec3::ZERO).unwrap();
    let mp = MassProperties::new(
        1.0,
        DVec3::ZERO,
        DMat3::from_diagonal(DVec3::new(1.0, 2.0, 3.0)),
    )
    .unwrap();
    let id = b
        .add_body(
            Body::dynamic("asymmetric", mp, None).unwrap(),
            BodyState {
                angular_velocity: DVec3::new(0.01, 5.0, 0.01),
                ..BodyState::at(DVec3::ZERO)
            },
        )
        .unwrap();
    let (model, state) = b.build();
    (World::new(Arc::new(model), state).unwrap(), id)
}

fn run(h: f64, l_tol: f64, max_energy_loss: f64) {
    let (mut world, id) = spinning_body();
    let model = world.model().clone();
    let l0 = model.angular_momentum(world.state(), id);
    let mut e_prev = model.kinetic_energy(world.state());
    let e0 = e_prev;
    let mut max_l_err = 0.0f64;
    let mut flipped = false;
    let n = (10.0 / h).round() as usize;
    for _ in 0..n {
        world.step(h).unwrap();
        let s = &world.state().bodies[id.0];
        let l = model.angular_momentum(world.state(), id);
        max_l_err = max_l_err.max((l - l0).length() / l0.length());
        let e = model.kinetic_energy(world.state());
        assert!(
            e <= e_prev * (1.0 + 1e-13),
            "h = {h}: kinetic energy grew from {e_prev} to {e} J"
        );
        e_prev = e;
        // Body-frame angular velocity about the intermediate axis changes sign on a flip.
        let omega_body = s.orientation.inverse() * s.angular_velocity;
        flipped |= omega_body.y < -2.5;
    }
    assert!(
        max_l_err <= l_tol,
        "h = {h}: angular momentum drifted by {max_l_err:e} (relative)"
    );
    assert!(flipped, "h = {h}: no intermediate-axis flip in 10 s");
    // Energy may only decrease: backward Lie-Euler is first order and dissipates O(h |w|)
    // per unit time, so the loss over 10 s depends on the step.
    let loss = 1.0 - e_prev / e0;
    eprintln!("h = {h}: kinetic energy lost {:.3} % in 10 s", 100.0 * loss);
    assert!(
        loss < max_energy_loss,
        "h = {h}: energy fell from {e0} to {e_prev} J"
    );
}

#[test]
fn momentum_conserved_energy_never_grows_at_1ms() {
    run(1e-3, 1e-9, 0.03);
}

#[test]
fn momentum_conserved_energy_never_grows_at_60hz() {
    run(1.0 / 60.0, 1e-9, 0.4);
}

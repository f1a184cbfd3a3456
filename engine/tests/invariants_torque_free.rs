//! Torque-free asymmetric body: world angular momentum L = I_w w is conserved, the kinetic
//! energy is kept (midpoint scheme: the implicit midpoint rule keeps it exactly; Euler scheme:
//! backward Lie-Euler never lets it grow but loses it at first order), and the
//! intermediate-axis (Dzhanibekov) flip appears.

use glam::{DMat3, DVec3};
use polyroll_engine::{
    Body, BodyId, BodyState, MassProperties, ModelBuilder, Scheme, Stepping, World,
};
use std::sync::Arc;

/// Principal moments 1, 2, 3 kg m^2; spin 5 rad/s about the intermediate (y) axis, perturbed.
fn spinning_body(scheme: Scheme) -> (World, BodyId) {
    let mut b = ModelBuilder::new()
        .gravity(DVec3::ZERO)
        .unwrap()
        .stepping(Stepping {
            scheme,
            ..Stepping::default()
        })
        .unwrap();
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

/// Runs 10 s; returns (largest relative drift of L, largest relative change of the energy,
/// whether the energy ever grew, whether it flipped).
fn run(h: f64, scheme: Scheme) -> (f64, f64, bool, bool) {
    let (mut world, id) = spinning_body(scheme);
    let model = world.model().clone();
    let l0 = model.angular_momentum(world.state(), id);
    let e0 = model.kinetic_energy(world.state());
    let mut e_prev = e0;
    let (mut max_l_err, mut max_e_err, mut grew, mut flipped) = (0.0f64, 0.0f64, false, false);
    let n = (10.0 / h).round() as usize;
    for _ in 0..n {
        world.step(h).unwrap();
        let s = &world.state().bodies[id.0];
        let l = model.angular_momentum(world.state(), id);
        max_l_err = max_l_err.max((l - l0).length() / l0.length());
        let e = model.kinetic_energy(world.state());
        max_e_err = max_e_err.max((e - e0).abs() / e0);
        grew |= e > e_prev * (1.0 + 1e-13);
        e_prev = e;
        // Body-frame angular velocity about the intermediate axis changes sign on a flip.
        let omega_body = s.orientation.inverse() * s.angular_velocity;
        flipped |= omega_body.y < -2.5;
    }
    eprintln!("h = {h}, {scheme:?}: |dL|/L <= {max_l_err:.2e}, |dE|/E <= {max_e_err:.2e} in 10 s");
    (max_l_err, max_e_err, grew, flipped)
}

#[test]
fn midpoint_keeps_momentum_and_energy_at_both_steps() {
    // The implicit midpoint rule keeps a torque-free body's kinetic energy exactly (it is a
    // quadratic invariant of the rule); what remains is its fixed point's tolerance and
    // round-off, 1e-13-1e-11 over the 10 s: the check is 1e-8, whatever the step.
    for (h, e_tol) in [(1e-3, 1e-8), (1.0 / 60.0, 1e-8)] {
        let (l_err, e_err, _, flipped) = run(h, Scheme::Midpoint);
        assert!(
            l_err <= 1e-9,
            "h = {h}: angular momentum drifted by {l_err:e}"
        );
        assert!(
            e_err <= e_tol,
            "h = {h}: energy changed by {e_err:e} (relative)"
        );
        assert!(flipped, "h = {h}: no intermediate-axis flip in 10 s");
    }
}

#[test]
fn euler_keeps_momentum_and_never_gains_energy() {
    // Backward Lie-Euler never gains energy and dissipates O(h |w|^2) per unit time: its
    // energy loss over 10 s halves with h (first order). Measured at 1 ms and 0.5 ms, the ratio
    // of the losses must be 2 within 15 % (1 for a zeroth-order error, 4 for second order); at
    // 1/60 s it must still never gain.
    let mut losses = Vec::new();
    for h in [1e-3, 5e-4, 1.0 / 60.0] {
        let (l_err, e_err, grew, flipped) = run(h, Scheme::Euler);
        assert!(
            l_err <= 1e-9,
            "h = {h}: angular momentum drifted by {l_err:e}"
        );
        assert!(!grew, "h = {h}: kinetic energy grew");
        assert!(flipped, "h = {h}: no intermediate-axis flip in 10 s");
        losses.push(e_err);
    }
    let order_ratio = losses[0] / losses[1];
    assert!(
        (order_ratio - 2.0).abs() <= 0.3,
        "energy loss at 1 ms / at 0.5 ms = {order_ratio:.3} (losses {:.3e}, {:.3e}): not first order",
        losses[0],
        losses[1]
    );
}

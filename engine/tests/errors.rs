//! Bad input is an error that names the field, never a panic; numerical failure inside `step`
//! is a typed error and leaves the state untouched.

use glam::{DMat3, DVec3};
use polyroll_engine::{
    Body, BodyState, BuildError, ConvexPolyhedron, MassProperties, ModelBuilder, Shape, StepError,
    World, scenes,
};

#[test]
fn bad_mass_and_inertia_are_named() {
    let e = MassProperties::new(-1.0, DVec3::ZERO, DMat3::IDENTITY).unwrap_err();
    assert!(e.to_string().contains("mass = -1"), "{e}");
    let e = MassProperties::new(
        1.0,
        DVec3::ZERO,
        DMat3::from_diagonal(DVec3::new(1.0, 1.0, 3.0)),
    )
    .unwrap_err();
    assert!(e.to_string().contains("triangle inequality"), "{e}");
    let e = MassProperties::new(1.0, DVec3::new(f64::NAN, 0.0, 0.0), DMat3::IDENTITY).unwrap_err();
    assert!(e.to_string().contains("center_of_mass"), "{e}");
    let e = Body::point_mass("m", 0.0, None).unwrap_err();
    assert!(e.to_string().contains("m.mass = 0"), "{e}");
    assert!(matches!(
        Shape::sphere(-0.1),
        Err(BuildError::OutOfRange { .. })
    ));
}

#[test]
fn degenerate_hull_is_rejected() {
    let flat: Vec<DVec3> = (0..6)
        .map(|i| DVec3::new(i as f64, (i * i) as f64, 0.0))
        .collect();
    let e = ConvexPolyhedron::from_points(&flat).unwrap_err();
    assert!(e.to_string().contains("coplanar"), "{e}");
}

#[test]
fn non_finite_state_is_a_step_error_and_state_is_kept() {
    let scene = scenes::box_on_ground(1.0, DVec3::splat(0.2), 0.5).unwrap();
    let mut w = World::new(scene.model, scene.state).unwrap();
    w.step(1e-3).unwrap();
    w.state_mut().bodies[1].velocity.x = f64::NAN;
    let before = w.state().clone();
    match w.step(1e-3) {
        Err(StepError::NonFinite { body, quantity, .. }) => {
            assert!(
                body.contains("box") && quantity == "velocity",
                "{body} {quantity}"
            );
        }
        other => panic!("expected a non-finite error, got {other:?}"),
    }
    assert_eq!(w.state().step, before.step);
    assert!(matches!(w.step(0.0), Err(StepError::BadTimeStep(_))));
}

#[test]
fn bad_builder_input_is_named() {
    let mut b = ModelBuilder::new();
    let e = b
        .add_body(
            Body::point_mass("p", 1.0, None).unwrap(),
            BodyState::at(DVec3::new(0.0, f64::INFINITY, 0.0)),
        )
        .unwrap_err();
    assert!(e.to_string().contains("position"), "{e}");
    let g = b
        .add_body(
            Body::fixed("ground", Some(Shape::incline(0.0).unwrap())),
            BodyState::at(DVec3::ZERO),
        )
        .unwrap();
    let p = b
        .add_body(
            Body::point_mass("p", 1.0, None).unwrap(),
            BodyState::at(DVec3::Z),
        )
        .unwrap();
    let e = b.add_contact(p, g, 0.5, 0.0).unwrap_err();
    assert!(
        e.to_string()
            .contains("no contact between shapes none and half-space"),
        "{e}"
    );
    let e = b.add_contact(p, g, -0.5, 0.0).unwrap_err();
    assert!(e.to_string().contains("friction = -0.5"), "{e}");
}

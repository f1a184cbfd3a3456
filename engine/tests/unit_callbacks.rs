//! What a force callback reports reaches the step's statistics
//! (`ForceCallback::apply_and_report` -> `StepStats::applied_peak`): the largest figure of the
//! step's force evaluations, which the midpoint scheme makes at t0 + h/2 and the Euler scheme at
//! t0. A callback that reports the time it was called at shows where, at two step sizes; a plain
//! closure reports 0.

use glam::DVec3;
use polyroll_engine::{
    Body, BodyState, ForceCallback, ModelBuilder, Scheme, State, Stepping, World, Wrench,
};
use std::sync::Arc;

/// Pushes the body with 1 N along +x and reports the time of the call, s.
struct ReportsTime;

impl ForceCallback for ReportsTime {
    fn apply(&self, _t: f64, _state: &State, wrenches: &mut [Wrench]) {
        wrenches[0].force += DVec3::X;
    }
    fn apply_and_report(&self, t: f64, state: &State, wrenches: &mut [Wrench]) -> f64 {
        self.apply(t, state, wrenches);
        t
    }
}

fn world(scheme: Scheme, callback: Arc<dyn ForceCallback>) -> World {
    let mut b = ModelBuilder::new()
        .stepping(Stepping {
            scheme,
            ..Stepping::default()
        })
        .unwrap();
    b.add_body(
        Body::point_mass("point", 0.5, None).unwrap(),
        BodyState::at(DVec3::new(0.0, 0.0, 5.0)),
    )
    .unwrap();
    b.add_callback(callback);
    let (model, state) = b.build();
    World::new(Arc::new(model), state).unwrap()
}

#[test]
fn applied_peak_is_the_figure_of_the_steps_force_evaluation() {
    for h in [1e-3, 1.0 / 60.0] {
        for (scheme, at) in [(Scheme::Midpoint, 0.5), (Scheme::Euler, 0.0)] {
            let mut w = world(scheme, Arc::new(ReportsTime));
            for k in 0..20 {
                let t0 = k as f64 * h;
                let peak = w.step(h).unwrap().applied_peak;
                let expected = t0 + at * h;
                assert!(
                    (peak - expected).abs() <= 1e-15 * (1.0 + expected),
                    "h = {h}, {scheme:?}, step {k}: reported {peak}, evaluated at {expected}"
                );
            }
            // The callback's force was applied: v = t / m after 20 steps.
            let v = w.state().bodies[0].velocity.x;
            assert!((v - 20.0 * h / 0.5).abs() < 1e-12, "h = {h}: v = {v}");
        }
    }
    let plain = |_: f64, _: &State, w: &mut [Wrench]| w[0].force += DVec3::X;
    let mut w = world(Scheme::Midpoint, Arc::new(plain));
    assert_eq!(w.step(1e-3).unwrap().applied_peak, 0.0);
}

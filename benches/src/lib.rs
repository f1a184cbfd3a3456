//! polyroll-benches: criterion benchmarks (see `benches/`) and the scenes they share.

use glam::{DQuat, DVec3};
use polyroll_engine::scenes::{self, Scene};
use polyroll_engine::{
    Body, BodyState, ContactParams, ImpulseProblem, MassProperties, ModelBuilder, Shape, World,
};
use std::sync::Arc;

/// The resting octagonal prism (side 0.25 m, length 0.3 m, 1 kg, mu 0.8).
pub fn resting_octagon() -> Scene {
    scenes::prism_on_incline(8, 0.25, 0.3, 1.0, 0.0, 0.8).expect("valid scene")
}

/// A settled world of `scene` after `steps` steps of `h`.
pub fn settled(scene: &Scene, h: f64, steps: usize) -> World {
    let mut w = World::new(scene.model.clone(), scene.state.clone()).expect("valid world");
    w.run(h, steps).expect("scene steps");
    w
}

/// An impulse problem with `contacts` resting contacts (1, 2, 4 or 8): a sphere, a prism on an
/// edge held by a symmetric push... (a tetrahedron's edge), a box, two boxes. Returns the
/// problem and the memory of the previous step (warm start).
pub fn resting_problem(
    contacts: usize,
    params: ContactParams,
) -> (ImpulseProblem, Vec<polyroll_engine::ContactMemory>) {
    let mut b = ModelBuilder::new()
        .contact_params(params)
        .expect("valid params");
    let ground = b
        .add_body(
            Body::fixed("ground", Some(Shape::incline(0.0).expect("flat"))),
            BodyState::at(DVec3::ZERO),
        )
        .expect("ground");
    let size = DVec3::new(0.4, 0.3, 0.2);
    let add_box = |b: &mut ModelBuilder, x: f64| {
        let pts: Vec<DVec3> = (0..8)
            .map(|i| {
                DVec3::new(
                    if i & 1 == 0 { -0.2 } else { 0.2 },
                    if i & 2 == 0 { -0.15 } else { 0.15 },
                    if i & 4 == 0 { -0.1 } else { 0.1 },
                )
            })
            .collect();
        let poly = polyroll_engine::ConvexPolyhedron::from_points(&pts).expect("box");
        let body = Body::dynamic(
            "box",
            MassProperties::solid_box(1.0, size).expect("mass"),
            Some(Shape::Polyhedron(poly)),
        )
        .expect("body");
        b.add_body(body, BodyState::at(DVec3::new(x, 0.0, 0.1)))
            .expect("box")
    };
    match contacts {
        1 => {
            let s = b
                .add_body(
                    Body::point_mass("ball", 1.0, Some(0.1)).expect("ball"),
                    BodyState::at(DVec3::new(0.0, 0.0, 0.1)),
                )
                .expect("ball");
            b.add_contact(s, ground, 0.8, 0.0).expect("contact");
        }
        2 => {
            // An octagonal prism balanced exactly on one edge (rotated by pi/8).
            let body = scenes::solid_prism("prism", 8, 0.25, 0.3, 1.0).expect("prism");
            let r = 0.25 / (2.0 * (std::f64::consts::PI / 8.0).sin());
            let p = b
                .add_body(
                    body,
                    BodyState {
                        orientation: DQuat::from_rotation_y(std::f64::consts::PI / 8.0),
                        ..BodyState::at(DVec3::new(0.0, 0.0, r))
                    },
                )
                .expect("prism");
            b.add_contact(p, ground, 0.8, 0.0).expect("contact");
        }
        4 => {
            let bx = add_box(&mut b, 0.0);
            b.add_contact(bx, ground, 0.8, 0.0).expect("contact");
        }
        8 => {
            for x in [-0.5, 0.5] {
                let bx = add_box(&mut b, x);
                b.add_contact(bx, ground, 0.8, 0.0).expect("contact");
            }
        }
        n => panic!("no resting problem with {n} contacts"),
    }
    let (model, state) = b.build();
    let mut w = World::new(Arc::new(model), state).expect("world");
    w.run(1e-3, 5).expect("steps");
    let memory = w.state().contacts.clone();
    w.step(1e-3).expect("step");
    assert_eq!(
        w.stats().contacts,
        contacts,
        "scene has the wrong contact count"
    );
    (w.impulse_problem(), memory)
}

/// The names of the built-in presets.
pub fn preset_names() -> Vec<&'static str> {
    polyroll_model::presets::PRESETS
        .iter()
        .map(|(n, _, _)| *n)
        .collect()
}

/// The robot of preset `name` at step `dt`, built through the model (as `polyroll simulate`
/// builds it), stepped for `settle` s: its world and its step.
pub fn preset_world(name: &str, dt: f64, settle: f64) -> World {
    let config = polyroll_model::presets::preset(name, &[format!("sim.dt={dt}")]).expect("preset");
    let robot = polyroll_model::Robot::build(&config).expect("robot");
    let mut w = World::new(robot.model.clone(), robot.state.clone()).expect("world");
    w.run(dt, (settle / dt).round() as usize).expect("steps");
    w
}

/// The modes of a solved contact set: every pushing contact sticks, every one slides (its
/// friction at the cone's edge), or both.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Kind {
    /// Every pushing contact sticks.
    Stick,
    /// Every pushing contact slides.
    Slide,
    /// Some stick, some slide.
    Mixed,
}

impl Kind {
    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Stick => "stick",
            Kind::Slide => "slide",
            Kind::Mixed => "mixed",
        }
    }
}

/// The kind of the impulses `lambda` (3 per contact) of `problem`, if any contact pushes.
pub fn kind_of(problem: &ImpulseProblem, lambda: &[f64]) -> Option<Kind> {
    let (mut stick, mut slide) = (0, 0);
    for (c, l) in problem.contacts.iter().zip(lambda.chunks(3)) {
        if l[0] <= 0.0 {
            continue;
        }
        if c.friction > 0.0 && l[1].hypot(l[2]) >= c.friction * l[0] * (1.0 - 1e-6) {
            slide += 1;
        } else {
            stick += 1;
        }
    }
    match (stick, slide) {
        (0, 0) => None,
        (_, 0) => Some(Kind::Stick),
        (0, _) => Some(Kind::Slide),
        _ => Some(Kind::Mixed),
    }
}

/// Impulse problems met while stepping preset `name` at `dt` for `duration` s (after 2 s),
/// the first of each (contact count, kind), with the warm start the step had.
pub fn harvest(
    name: &str,
    dt: f64,
    duration: f64,
) -> Vec<(
    usize,
    Kind,
    ImpulseProblem,
    Vec<polyroll_engine::ContactMemory>,
)> {
    let mut w = preset_world(name, dt, 2.0);
    let mut out: Vec<(
        usize,
        Kind,
        ImpulseProblem,
        Vec<polyroll_engine::ContactMemory>,
    )> = Vec::new();
    for _ in 0..(duration / dt).round() as usize {
        let memory = w.state().contacts.clone();
        w.step(dt).expect("step");
        let problem = w.impulse_problem();
        let n = problem.contacts.len();
        if let Some(kind) = kind_of(&problem, w.workspace().impulses()) {
            if !out.iter().any(|(m, k, _, _)| *m == n && *k == kind) {
                out.push((n, kind, problem, memory));
            }
        }
    }
    out.sort_by_key(|(n, k, _, _)| (*n, *k as usize));
    out
}

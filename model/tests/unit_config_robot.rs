//! `config.rs`, `robot.rs` and `presets.rs` against the documentation (docs/configuration.md:
//! defaults and ranges), closed forms (inertias, radii, the sag m g / k) and the report's
//! listings (the presets' values).
//!
//! Tolerance 1e-12 relative for computed values (a few operations on O(1) numbers); values the
//! presets write to 5 significant figures are compared to half a unit of their last digit.

mod common;

use common::{TOL, close, close_m};

use glam::{DMat3, DQuat, DVec3};
use polyroll_model::config::{InertiaValue, MassValue, SeedQuirks, from_toml_str, parse_number};
use polyroll_model::engine::STANDARD_GRAVITY;
use polyroll_model::presets::{PRESETS, preset, preset_text};
use polyroll_model::suspension::Suspension;
use polyroll_model::{ModelError, Robot};
use std::f64::consts::{PI, TAU};

/// The smallest complete design: an octagon with a moving mass and a drive.
const BASE: &str = r#"
[frame]
shape = "prism"
sides = 8
edge_length = 0.25
length = 0.3
mass = 1.0
[mass]
mass = 1.2
radius = 0.05
[drive]
omega = 12.0
r1 = 0.05
"#;

/// Loads and builds `text` with `sets`.
fn build(text: &str, sets: &[&str]) -> Result<Robot, ModelError> {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    from_toml_str(text, &sets).and_then(|c| Robot::build(&c))
}

fn error(text: &str, sets: &[&str]) -> String {
    match build(text, sets) {
        Ok(_) => panic!("accepted {sets:?}"),
        Err(e) => e.to_string(),
    }
}

/// Every default of docs/configuration.md, for the fields BASE leaves out: friction 0.7, slope
/// 0, inertia "solid", stiffness m_m w^2 (Eq. 4: 1.2 kg * 12^2 = 172.8 N/m), damping 0,
/// suspension "seed" with every quirk on, r2 0, phi 0, offset [0, 0], offset_axial 0, heading 0,
/// reference "frame", theta0 3 pi/2, start 1 s, encoding "absolute", dt 1 ms, duration 10 s,
/// no initial velocities, 100 Hz samples, scheme midpoint; and for `[mass.strings]`: anchors
/// "vertices", rest length 0, exit radius 0, pretension 5 N.
#[test]
fn defaults_are_the_documented_ones() {
    let c = from_toml_str(BASE, &[]).unwrap();
    assert_eq!(c.ground.friction, 0.7);
    assert_eq!(c.ground.slope_deg, 0.0);
    assert_eq!(c.frame.inertia, InertiaValue::Model("solid".into()));
    let m = c.mass.as_ref().unwrap();
    assert_eq!(m.stiffness, None);
    assert_eq!(m.damping, 0.0);
    assert_eq!(m.suspension, "seed");
    let all_on = SeedQuirks {
        sag_added: true,
        torque_arm_without_ellipse: true,
        world_fixed_rest_point: true,
        offset_gene_along_axis: true,
        unit_length_in_fitness: true,
    };
    assert_eq!(m.quirks, all_on);
    assert!(m.strings.is_none());
    let d = c.drive.as_ref().unwrap();
    assert_eq!(
        (d.r2, d.phi, d.offset, d.offset_axial, d.heading),
        (0.0, 0.0, [0.0; 2], 0.0, 0.0)
    );
    assert_eq!(d.reference, "frame");
    close("theta0", d.theta0, 3.0 * PI / 2.0);
    assert_eq!(d.start_time, 1.0);
    assert_eq!(d.encoding, "absolute");
    let s = &c.sim;
    assert_eq!((s.dt, s.duration, s.sample_rate), (0.001, 10.0, 100.0));
    assert_eq!(
        (s.initial_velocity, s.initial_angular_velocity),
        ([0.0; 3], [0.0; 3])
    );
    assert_eq!(s.scheme, "midpoint");
    assert_eq!(
        (s.localize_impacts, s.gap_tolerance, s.impact_speed),
        (true, 1e-6, 0.05)
    );
    assert!(c.robust.is_none());

    let r = Robot::build(&c).unwrap();
    let engine = polyroll_model::engine::Stepping::default();
    let st = r.model.stepping();
    assert_eq!(
        (st.localize_impacts, st.gap_tolerance, st.impact_speed),
        (
            engine.localize_impacts,
            engine.gap_tolerance,
            engine.impact_speed
        )
    );
    let Some(Suspension::Spring {
        stiffness, damping, ..
    }) = r.drive.as_ref().map(|d| &d.suspension)
    else {
        panic!("a spring suspension")
    };
    close("k = m w^2 (Eq. 4)", *stiffness, 1.2 * 144.0);
    assert_eq!(*damping, 0.0);

    let strings = from_toml_str(
        BASE,
        &[
            "mass.suspension=\"strings\"".into(),
            "mass.strings.spring_stiffness=100".into(),
        ],
    )
    .unwrap();
    let st = strings.mass.unwrap().strings.unwrap();
    assert_eq!(st.anchors, "vertices");
    assert_eq!(
        (st.spring_rest_length, st.exit_radius, st.pretension),
        (0.0, 0.0, 5.0)
    );
}

/// The documented ranges are enforced at their ends: a closed end is accepted (the design
/// builds), a value just outside is refused with "<field> = <value> is out of range: allowed
/// <range>", the printed value being the one given and the range containing the violated bound.
#[test]
fn ranges_are_enforced_at_their_documented_ends() {
    let tau = format!("{TAU}");
    let accepted: Vec<Vec<String>> = [
        vec!["ground.friction=0"],
        vec!["ground.friction=10"],
        vec!["ground.slope_deg=-60"],
        vec!["ground.slope_deg=60"],
        vec!["frame.sides=3", "drive.r1=0.01"],
        vec!["frame.sides=64"],
        vec!["frame.edge_length=10"],
        vec!["frame.mass=1000"],
        vec!["frame.length=100"],
        vec!["mass.damping=0"],
        vec!["mass.damping=1e4"],
        vec!["mass.stiffness=1e6"],
        vec!["mass.mass=1000", "frame.mass=1000"],
        vec!["drive.omega=1000"],
        vec!["drive.start_time=0"],
        vec!["drive.start_time=1e4"],
        vec!["sim.dt=1e-5"],
        vec!["sim.dt=0.05"],
        vec!["sim.duration=1e5"],
        vec!["sim.gap_tolerance=1e-12"],
        vec!["sim.gap_tolerance=1e-3"],
        vec!["sim.impact_speed=0"],
        vec!["sim.impact_speed=100"],
        vec!["sim.localize_impacts=false"],
    ]
    .into_iter()
    .map(|v| v.into_iter().map(String::from).collect())
    .chain([
        vec![format!("drive.phi={tau}")],
        vec![format!("drive.phi=-{tau}")],
    ])
    .collect();
    for sets in &accepted {
        let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
        build(BASE, &sets).unwrap_or_else(|e| panic!("{sets:?} refused: {e}"));
    }
    for (set, field, value, bound) in [
        ("ground.friction=-0.001", "ground.friction", -0.001, "[0,"),
        ("ground.friction=10.001", "ground.friction", 10.001, "10]"),
        ("ground.slope_deg=60.5", "ground.slope_deg", 60.5, "60]"),
        ("frame.sides=2", "frame.sides", 2.0, "[3,"),
        ("frame.sides=65", "frame.sides", 65.0, "64]"),
        ("frame.edge_length=0", "frame.edge_length", 0.0, "10]"),
        ("frame.edge_length=10.5", "frame.edge_length", 10.5, "10]"),
        ("frame.mass=0", "frame.mass", 0.0, "1000]"),
        ("frame.mass=1000.5", "frame.mass", 1000.5, "1000]"),
        ("mass.damping=-1", "mass.damping", -1.0, "[0,"),
        ("mass.damping=10001", "mass.damping", 10001.0, "10000]"),
        ("mass.stiffness=0", "mass.stiffness", 0.0, "(0,"),
        (
            "mass.stiffness=1000001",
            "mass.stiffness",
            1000001.0,
            "1e6]",
        ),
        ("drive.phi=6.3", "drive.phi", 6.3, "rad"),
        ("drive.start_time=-0.5", "drive.start_time", -0.5, "[0,"),
        ("sim.dt=0.051", "sim.dt", 0.051, "0.05]"),
        ("sim.dt=9e-6", "sim.dt", 9e-6, "[1e-5,"),
        ("sim.duration=0", "sim.duration", 0.0, "100000]"),
        ("sim.sample_rate=0", "sim.sample_rate", 0.0, "Hz"),
        ("sim.gap_tolerance=0", "sim.gap_tolerance", 0.0, "[1e-12,"),
        (
            "sim.gap_tolerance=0.002",
            "sim.gap_tolerance",
            0.002,
            "0.001] m",
        ),
        ("sim.impact_speed=-0.1", "sim.impact_speed", -0.1, "[0,"),
        (
            "sim.impact_speed=101",
            "sim.impact_speed",
            101.0,
            "100] m/s",
        ),
        ("mass.radius=0.31", "mass.radius", 0.31, "(0,"),
    ] {
        let e = error(BASE, &[set]);
        let (head, allowed) = e
            .split_once(" is out of range: allowed ")
            .unwrap_or_else(|| panic!("{set}: {e}"));
        let (name, printed) = head
            .split_once(" = ")
            .unwrap_or_else(|| panic!("{set}: {e}"));
        assert_eq!(name, field, "{set}: {e}");
        assert_eq!(printed.parse::<f64>().ok(), Some(value), "{set}: {e}");
        assert!(allowed.contains(bound), "{set}: {e}");
    }
    // mass.radius must stay below r_i = l (1 + sqrt 2) / 2, which the error states.
    let e = error(BASE, &["mass.radius=0.31"]);
    let r_i = 0.25 * (1.0 + 2f64.sqrt()) / 2.0;
    assert!(e.contains(&format!("{r_i}")), "{e}");
}

/// Errors of structure name what is wrong: a mass without a drive and the reverse, strings
/// without their `[mass.strings]` and a `[mass.strings]` that a spring suspension would ignore,
/// prism-only fields, unknown names (listing the allowed ones), and a moving mass outside the
/// [1e-3, 1e3] ratio to the frame mass.
#[test]
fn structural_errors_name_what_is_wrong() {
    let no_drive = &BASE[..BASE.find("[drive]").unwrap()];
    assert!(error(no_drive, &[]).contains("a [mass] needs a [drive]"));
    let no_mass = BASE.replace("[mass]\nmass = 1.2\nradius = 0.05\n", "");
    assert!(error(&no_mass, &[]).contains("a [drive] needs a [mass]"));
    assert!(error(BASE, &["mass.suspension=\"strings\""]).contains("mass.strings is required"));
    let e = error(BASE, &["mass.strings.spring_stiffness=100"]);
    assert!(
        e.starts_with("mass.strings = set is out of range") && e.contains("seed"),
        "{e}"
    );
    assert!(error(&BASE.replace("sides = 8\n", ""), &[]).contains("frame.sides is required"));
    let cube = BASE.replace("shape = \"prism\"", "shape = \"cube\"");
    assert!(error(&cube, &[]).contains("apply to prisms only"));
    let e = error(BASE, &["frame.shape=\"sphere\""]);
    assert!(
        e.contains("frame.shape = sphere") && e.contains("icosahedron"),
        "{e}"
    );
    let e = error(BASE, &["drive.encoding=\"polar\""]);
    assert!(
        e.contains("drive.encoding = polar") && e.contains("report_cpp"),
        "{e}"
    );
    let e = error(BASE, &["drive.reference=\"ground\""]);
    assert!(
        e.contains("drive.reference = ground") && e.contains("heading"),
        "{e}"
    );
    let e = error(BASE, &["mass.mass=0.0009"]);
    assert!(e.starts_with("mass.mass / frame mass = 9.000e-4"), "{e}");
    build(BASE, &["mass.mass=0.001"]).unwrap();
    let e = error(
        BASE,
        &[
            "mass.suspension=\"strings\"",
            "mass.strings.spring_stiffness=100",
            "mass.strings.anchors=\"alternate_sides\"",
            "frame.shape=\"cube\"",
            "frame.sides=8",
        ],
    );
    assert!(e.contains("prisms only"), "{e}");
}

/// Numbers as a user writes them: `1/60` is 1.0 / 60.0 exactly (as `--dt 1/60`), `1e-3` and
/// ` 0.5 ` decimals; overrides reach the field they name.
#[test]
fn numbers_and_overrides() {
    assert_eq!(parse_number("1/60"), Some(1.0 / 60.0));
    assert_eq!(parse_number("1e-3"), Some(0.001));
    assert_eq!(parse_number(" 0.5 "), Some(0.5));
    assert_eq!(parse_number("a/b"), None);
    let c = from_toml_str(
        BASE,
        &[
            "sim.dt=1/60".into(),
            "ground.friction=0.33".into(),
            "mass.quirks.sag_added=false".into(),
            "frame.mass=\"report_law\"".into(),
        ],
    )
    .unwrap();
    assert_eq!(c.sim.dt, 1.0 / 60.0);
    assert_eq!(c.value_at("ground.friction"), Some(0.33));
    assert!(!c.mass.as_ref().unwrap().quirks.sag_added);
    assert_eq!(c.frame.mass, MassValue::Law("report_law".into()));
}

/// What `Robot::build` makes of BASE with an offset p0 = (0.02, 0, -0.01) m and k given:
/// - the frame body weighs 1 kg, the moving-mass body 1.2 kg, the spring k = 150 N/m as given;
/// - the solid octagon's inertia (physics.md): about its axis I_c = m R^2 (1 + 2 cos^2 alpha)/6,
///   R = l / (2 sin alpha), alpha = pi/8; about x and z I_c / 2 + m L^2 / 12 (a regular
///   polygon's in-plane second moments are equal; L = 0.3 m the length);
/// - the frame rests on its bottom face with its centroid at (0, 0, r_i), r_i = l/(2 tan alpha);
/// - the mass starts where it hangs, m g / k below its rest point: (0, 0, r_i) + p0 -
///   (0, 0, 1.2 g / 150);
/// - `report_law`: m_f = n (0.037 + 0.368 l) = 8 (0.037 + 0.092) = 1.032 kg.
#[test]
fn robot_bodies_inertia_and_start() {
    let r = build(BASE, &["drive.offset=[0.02, -0.01]", "mass.stiffness=150"]).unwrap();
    let bodies = r.model.bodies();
    let (f, m) = (r.frame.0, r.mass.unwrap().0);
    assert_eq!(bodies[f].mass(), 1.0);
    assert_eq!(bodies[m].mass(), 1.2);
    assert_eq!(r.frame_mass, 1.0);
    assert_eq!(r.moving_mass, Some((1.2, 0.05)));
    let Some(Suspension::Spring { stiffness, .. }) = r.drive.as_ref().map(|d| &d.suspension) else {
        panic!("spring")
    };
    assert_eq!(*stiffness, 150.0);
    let (l, len, alpha) = (0.25, 0.3, PI / 8.0);
    let big_r = l / (2.0 * alpha.sin());
    let i_axis = big_r * big_r * (1.0 + 2.0 * alpha.cos().powi(2)) / 6.0;
    let i_side = i_axis / 2.0 + len * len / 12.0;
    close_m(
        "solid octagon inertia",
        bodies[f].inertia(),
        DMat3::from_diagonal(DVec3::new(i_side, i_axis, i_side)),
    );
    let r_i = l / (2.0 * alpha.tan());
    let x_f = r.state.bodies[f].position;
    assert!((x_f - DVec3::new(0.0, 0.0, r_i)).length() < TOL, "{x_f:?}");
    assert_eq!(r.state.bodies[f].orientation, DQuat::IDENTITY);
    let want = DVec3::new(0.02, 0.0, r_i - 0.01 - 1.2 * STANDARD_GRAVITY / 150.0);
    let x_m = r.state.bodies[m].position;
    assert!((x_m - want).length() < TOL, "{x_m:?} vs {want:?}");
    let law = build(BASE, &["frame.mass=\"report_law\""]).unwrap();
    close("report_law", law.frame_mass, 1.032);
    close(
        "report_law body",
        law.model.bodies()[law.frame.0].mass(),
        1.032,
    );
}

/// On a slope gamma = 10 deg the frame rests on the incline: turned by R_y(gamma), centroid at
/// r_i (sin gamma, 0, cos gamma), the ground's normal (sin gamma, 0, cos gamma); its bottom
/// face's 4 vertices lie on the ground plane n . x = 0.
#[test]
fn robot_on_a_slope() {
    let passive = &BASE[..BASE.find("[mass]").unwrap()];
    let r = build(passive, &["ground.slope_deg=10"]).unwrap();
    let g = 10f64.to_radians();
    let n = DVec3::new(g.sin(), 0.0, g.cos());
    assert!((r.ground_normal - n).length() < TOL);
    let b = &r.state.bodies[r.frame.0];
    let r_i = 0.25 * (1.0 + 2f64.sqrt()) / 2.0;
    assert!((b.position - n * r_i).length() < TOL, "{:?}", b.position);
    assert!((b.orientation.dot(DQuat::from_rotation_y(g)) - 1.0).abs() < TOL);
    let on_ground = r
        .geometry
        .vertices()
        .iter()
        .filter(|v| b.point_to_world(**v).dot(n).abs() < TOL)
        .count();
    assert_eq!(on_ground, 4);
}

/// The prototype (`prototype-icosahedron`): 12 strings to the 12 vertices, each at the
/// circumradius R = l sqrt(10 + 2 sqrt 5) / 4 with its exit direction along it; the springs'
/// 0.7 lb/in = 0.7 * 39.37 * 4.448 N/m (the listing's conversion) = 122.58 N/m (5 figures);
/// the mass starts m g / k_z below the centre with k_z = sum k_s u_z^2 = 4 k_s (the 12 unit
/// vertex directions of an icosahedron have sum u u^T = 12/3 I). Its "rods" frame (30 rods of
/// l, m/30 each) has the isotropic inertia 2/3 of the sum of m_rod (|a|^2 + |b|^2 + a.b)/3
/// over the rods, with |a| = |b| = R and a.b = R^2 - l^2/2: I = 2/3 m (R^2 - l^2/6).
#[test]
fn prototype_strings_and_rod_frame() {
    let r = Robot::build(&preset("prototype-icosahedron", &[]).unwrap()).unwrap();
    let d = r.drive.as_ref().unwrap();
    let Suspension::Strings {
        anchors,
        exits,
        exit_radius,
        stiffness,
        rest_length,
        pretension,
        ..
    } = &d.suspension
    else {
        panic!("strings")
    };
    let l = 0.3;
    let big_r = l * (10.0 + 2.0 * 5f64.sqrt()).sqrt() / 4.0;
    assert_eq!(anchors.len(), 12);
    for (a, u) in anchors.iter().zip(exits) {
        close("anchor radius", a.length(), big_r);
        assert!((*u - *a / big_r).length() < TOL);
    }
    let lb_in = 0.7 * 39.37 * 4.448;
    assert!((stiffness - lb_in).abs() <= 0.005, "{stiffness} vs {lb_in}");
    assert_eq!((*rest_length, *exit_radius, *pretension), (0.03, 0.06, 5.0));
    let sum_zz: f64 = exits.iter().map(|u| u.z * u.z).sum();
    close("sum u_z^2", sum_zz, 4.0);
    let r_i = r.geometry.inradius();
    let phi = (1.0 + 5f64.sqrt()) / 2.0;
    close("icosahedron r_i", r_i, phi * phi * l / (2.0 * 3f64.sqrt()));
    let x_m = r.state.bodies[r.mass.unwrap().0].position;
    let want = DVec3::new(0.0, 0.0, r_i - 1.644 * STANDARD_GRAVITY / (4.0 * stiffness));
    assert!((x_m - want).length() < TOL, "{x_m:?} vs {want:?}");
    let i = 2.0 / 3.0 * 0.70 * (big_r * big_r - l * l / 6.0);
    close_m(
        "rods inertia",
        r.model.bodies()[r.frame.0].inertia(),
        DMat3::from_diagonal(DVec3::splat(i)),
    );
}

/// `alternate_sides` on an octagon: the mid-length points of every second longitudinal edge,
/// so 4 anchors at the polygon's circumradius R = l / (2 sin(pi/8)) in the plane y = 0, a
/// quarter turn apart.
#[test]
fn alternate_side_anchors() {
    let r = build(
        BASE,
        &[
            "mass.suspension=\"strings\"",
            "mass.strings.spring_stiffness=100",
            "mass.strings.anchors=\"alternate_sides\"",
        ],
    )
    .unwrap();
    let Some(Suspension::Strings { anchors, .. }) = r.drive.as_ref().map(|d| &d.suspension) else {
        panic!("strings")
    };
    let big_r = 0.25 / (2.0 * (PI / 8.0).sin());
    assert_eq!(anchors.len(), 4);
    for (k, a) in anchors.iter().enumerate() {
        assert_eq!(a.y, 0.0);
        close("radius", a.length(), big_r);
        let next = anchors[(k + 1) % 4];
        close("quarter turn", a.dot(next) / (big_r * big_r), 0.0);
    }
}

/// The presets are the seven the documentation lists, in its order; each parses, builds and
/// survives a TOML round trip unchanged; an unknown name is refused with the list.
#[test]
fn presets_listed_parse_build_and_round_trip() {
    let names: Vec<&str> = PRESETS.iter().map(|(n, _, _)| *n).collect();
    assert_eq!(
        names,
        [
            "seed-octagon-table4",
            "seed-icosahedron-manual",
            "seed-matlab-single",
            "prototype-icosahedron",
            "octagon-rolling",
            "icosahedron-rolling",
            "prototype-rolling",
        ]
    );
    for name in names.iter().copied() {
        let c = preset(name, &[]).unwrap_or_else(|e| panic!("{name}: {e}"));
        Robot::build(&c).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(
            from_toml_str(&c.to_toml(), &[]).unwrap(),
            c,
            "{name} round trip"
        );
    }
    let e = preset_text("octagon").unwrap_err().to_string();
    for name in names {
        assert!(e.contains(name), "{e}");
    }
}

/// `seed-icosahedron-manual` holds the manual icosahedron listing's values: l = 0.3 m,
/// mm = 1.4 + 0.122 * 2 kg, mf = 0.70 kg, mu = 0.7, rm = 0.12 m, w = 2.25 * 2 pi rad/s,
/// theta = 3 pi/2, 1/60 s steps for 50 s, damping 0.1 * (p_old - p) per step = 0.1/60 N s/m
/// (to the preset's 5 figures).
#[test]
fn manual_icosahedron_preset_is_the_listing() {
    let c = preset("seed-icosahedron-manual", &[]).unwrap();
    let m = c.mass.as_ref().unwrap();
    let d = c.drive.as_ref().unwrap();
    assert_eq!(c.frame.edge_length, 0.3);
    close("mm", m.mass, 1.4 + 0.122 * 2.0);
    assert_eq!(c.frame.mass, MassValue::Kg(0.70));
    assert_eq!((c.ground.friction, m.radius), (0.7, 0.12));
    close("omega", d.omega, 2.25 * TAU);
    close("theta", d.theta0, 3.0 * PI / 2.0);
    close("dt", c.sim.dt, 1.0 / 60.0);
    assert_eq!(c.sim.duration, 50.0);
    assert!((m.damping - 0.1 / 60.0).abs() <= 0.5e-7, "{}", m.damping);
}

/// The same listing's stiffness: `4*0.7*(39.37*4.448)` = 490.329728 N/m (4 x 0.7 lb/in; the
/// preset wrote 490.30 until this test found it).
#[test]
fn manual_icosahedron_stiffness_is_the_listing() {
    let c = preset("seed-icosahedron-manual", &[]).unwrap();
    let k = c.mass.unwrap().stiffness.unwrap();
    let listing = 4.0 * 0.7 * (39.37 * 4.448);
    assert!((k - listing).abs() <= 0.005, "{k} vs {listing}");
}

/// docs (robot.rs): "the mass starts where it hangs: g m / k below its rest point". With the
/// `body` suspension the rest point is x_f + R p0 (the offset turns with the frame), so on a
/// slope gamma = 10 deg, where the frame starts turned by R = R_y(gamma), a mass with p0 =
/// (0.05, 0, 0) should start at x_f + R_y(gamma) p0 - (0, 0, m g / k).
#[test]
fn the_mass_starts_below_its_rest_point_on_a_slope() {
    let r = build(
        BASE,
        &[
            "mass.suspension=\"body\"",
            "mass.stiffness=150",
            "drive.offset=[0.05, 0.0]",
            "ground.slope_deg=10",
        ],
    )
    .unwrap();
    let g = 10f64.to_radians();
    let x_f = r.state.bodies[r.frame.0].position;
    let want = x_f + DQuat::from_rotation_y(g) * DVec3::new(0.05, 0.0, 0.0)
        - DVec3::new(0.0, 0.0, 1.2 * STANDARD_GRAVITY / 150.0);
    let x_m = r.state.bodies[r.mass.unwrap().0].position;
    assert!((x_m - want).length() < TOL, "{x_m:?} vs {want:?}");
}

/// `sim.localize_impacts`, `sim.gap_tolerance` and `sim.impact_speed` reach the engine's
/// stepping as given, for the midpoint scheme.
#[test]
fn the_impact_localisation_fields_reach_the_engine() {
    let r = build(
        BASE,
        &[
            "sim.localize_impacts=false",
            "sim.gap_tolerance=2.5e-5",
            "sim.impact_speed=0.2",
        ],
    )
    .unwrap();
    let st = r.model.stepping();
    assert!(!st.localize_impacts);
    assert_eq!((st.gap_tolerance, st.impact_speed), (2.5e-5, 0.2));
}

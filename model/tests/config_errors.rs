//! Configuration errors name the field, its value and the allowed range; presets load.

use polyroll_model::config::from_toml_str;
use polyroll_model::presets::{PRESETS, preset};
use polyroll_model::{ModelError, Robot};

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
suspension = "body"
[drive]
omega = 12.0
r1 = 0.05
"#;

fn err(text: &str, sets: &[&str]) -> String {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    match from_toml_str(text, &sets).and_then(|c| Robot::build(&c).map(|_| ())) {
        Ok(()) => panic!("accepted: {sets:?}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn every_preset_loads_and_builds() {
    for (name, _, _) in PRESETS {
        let c = preset(name, &[]).unwrap_or_else(|e| panic!("{name}: {e}"));
        Robot::build(&c).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}

#[test]
fn base_builds() {
    Robot::build(&from_toml_str(BASE, &[]).unwrap()).unwrap();
}

#[test]
fn unknown_and_missing_keys_are_named() {
    let e = err(BASE, &["ground.frictoin=0.5"]);
    assert!(e.contains("frictoin"), "{e}");
    let e = err(&BASE.replace("edge_length = 0.25\n", ""), &[]);
    assert!(e.contains("edge_length"), "{e}");
}

#[test]
fn out_of_range_values_name_field_value_and_range() {
    for (set, field) in [
        ("ground.friction=-0.1", "ground.friction = -0.1"),
        ("frame.sides=2", "frame.sides = 2"),
        ("mass.stiffness=0", "mass.stiffness = 0"),
        ("sim.dt=nan", "sim.dt = NaN"),
        ("mass.radius=0.5", "mass.radius = 0.5"),
        ("mass.suspension=\"springs\"", "mass.suspension = springs"),
    ] {
        let e = err(BASE, &[set]);
        assert!(e.contains(field) && e.contains("allowed"), "{set}: {e}");
    }
}

#[test]
fn an_ellipse_leaving_the_frame_is_inconsistent() {
    let e = err(BASE, &["drive.r1=0.3"]);
    assert!(
        e.contains("inconsistent design") && e.contains("r_i - r_m"),
        "{e}"
    );
}

#[test]
fn overrides_apply() {
    let c = from_toml_str(
        BASE,
        &["ground.friction=0.33".into(), "sim.dt=0.002".into()],
    )
    .unwrap();
    assert_eq!(c.ground.friction, 0.33);
    assert_eq!(c.sim.dt, 0.002);
    assert!(matches!(
        from_toml_str(BASE, &["nonsense".into()]),
        Err(ModelError::Config(_))
    ));
}

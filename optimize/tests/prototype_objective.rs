//! The `prototype` objective: a schedule within every limit (with the 10 % margin) scores what
//! its co-simulated rollout scores; one that asks more speed than the servos have loses 20 per
//! unit of relative excess, the excess computed from the datasheet ceiling (492 units at
//! 11.1 V); and a drive whose strings need more travel than Eq. 13's 0.09 m has no schedule.

use polyroll_hardware::servo_model::ControlSettings;
use polyroll_hardware::{
    DrivePath, Feasibility, Schedule, ScheduleOptions, StringGeometry, co_simulate,
};
use polyroll_model::presets::preset;
use polyroll_model::{Config, Robot};
use polyroll_optimize::objectives::{PROTOTYPE_MARGIN, PrototypeHardware, prototype_fitness};

fn prototype(overrides: &[&str]) -> Config {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    preset("prototype-icosahedron", &o).unwrap()
}

/// (co-simulated fitness, speed units needed) of `config` with the objective's hardware.
fn parts(config: &Config) -> (f64, f64) {
    let hw = PrototypeHardware::default();
    let robot = Robot::build(config).unwrap();
    let geometry = StringGeometry::from_robot(&robot).unwrap();
    let path = DrivePath::from_robot(&robot).unwrap();
    let mut options = ScheduleOptions::new(geometry.string_count()).unwrap();
    options.steps_per_cycle = hw.steps_per_cycle;
    let schedule = Schedule::build(&geometry, &path, &options).unwrap();
    let need = Feasibility::of(&schedule).max_speed_units_needed;
    let run = co_simulate(
        &robot,
        &schedule,
        &hw.servo,
        ControlSettings::default(),
        None,
    )
    .unwrap();
    (run.fitness, need)
}

#[test]
fn within_the_limits_the_score_is_the_rollouts() {
    // A slow, small drive: 3 rad/s, 10 mm.
    let c = prototype(&["drive.omega=3", "drive.r1=0.01", "sim.duration=10"]);
    let (fitness, need) = parts(&c);
    assert!(need < PROTOTYPE_MARGIN * 491.6, "needs {need} units");
    let score = prototype_fitness(&c, &PrototypeHardware::default()).unwrap();
    assert_eq!(score, fitness);
}

#[test]
fn too_fast_a_schedule_loses_20_per_unit_of_excess_speed() {
    // The report's 2.25 Hz and 20 mm with four poses a cycle.
    let c = prototype(&["sim.duration=10"]);
    let (fitness, need) = parts(&c);
    // The AX-12+ ceiling at 11.1 V: 59 rpm x 11.1 / 12 = 54.575 rpm = 491.67 units.
    let ceiling = 59.0 * 11.1 / 12.0 / 0.111;
    let excess = need / (PROTOTYPE_MARGIN * ceiling) - 1.0;
    assert!(excess > 0.5, "needs {need} units");
    let score = prototype_fitness(&c, &PrototypeHardware::default()).unwrap();
    // The torque term may add to the speed's (the load is below 90 % of 1/5 stall here).
    assert!(
        (score - (fitness - 20.0 * excess)).abs() < 1e-6 * excess.max(1.0),
        "score {score}, rollout {fitness}, speed excess {excess}"
    );
}

#[test]
fn a_drive_beyond_the_strings_travel_has_no_schedule() {
    // r1 = 0.12 m: the strings would need far more than 0.09 m.
    let c = prototype(&["drive.r1=0.12", "drive.omega=5", "sim.duration=10"]);
    let score = prototype_fitness(&c, &PrototypeHardware::default()).unwrap();
    assert!(score <= -40.0, "{score}");
}

/// The prototype objective scores the servos' one fixed loop: a design whose drive turns with a
/// sensor (face or heading reference) is refused with the field and the allowed values, not
/// scored as if the loop could follow it (the open-loop face sequence is a fixed loop, taken);
/// the strings suspension is required.
#[test]
fn the_prototype_objective_refuses_what_a_fixed_loop_cannot_play() {
    use polyroll_optimize::objectives::SimObjective;
    for reference in ["face", "heading"] {
        let c = prototype(&[&format!("drive.reference=\"{reference}\"")]);
        let e = SimObjective::for_kind(c, "prototype", None).unwrap_err();
        assert!(
            e.contains(&format!(
                "drive.reference is \"{reference}\", it must be \"frame\" or \"sequence\""
            )),
            "{e}"
        );
    }
    assert!(SimObjective::for_kind(prototype(&[]), "prototype", None).is_ok());
    let sequence = prototype(&["drive.reference=\"sequence\""]);
    assert!(SimObjective::for_kind(sequence, "prototype", None).is_ok());
    let body = preset("seed-matlab-single", &[]).unwrap();
    let e = SimObjective::for_kind(body, "prototype", None).unwrap_err();
    assert!(e.contains("mass.suspension is \"body\""), "{e}");
}

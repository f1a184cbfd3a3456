//! Feasibility and sizing: a schedule that needs more speed than the servo has is flagged; the
//! report's own prototype case (2.25 Hz, two poses per cycle, its 0.7 lb/in springs, Eq. 13's
//! 0.09 m per 1023 ticks) comes out speed-limited, as the report found; the amplitude and pulley
//! searches return the boundary of feasibility.

mod common;

use common::{line_drive, parts, prototype, schedule, two_strings};
use polyroll_hardware::units::SPEED_UNITS_PER_TICK_PER_S;
use polyroll_hardware::{
    Feasibility, Limit, Schedule, ScheduleOptions, ServoSpec, StringMapping,
    max_feasible_amplitude, pulley_radius_needed,
};

#[test]
fn report_prototype_is_speed_limited() {
    // The report: "the motion of the servos was restricted by their speed given this higher
    // natural frequency ... more amplitude was not possible". Two poses per cycle at 2.25 Hz
    // leave 0.222 s per move; the AX-12+ at 11.1 V turns at most 491.7 units (54.6 rpm), i.e.
    // 248 ticks in 0.222 s, while the 0.02 m line needs 421 ticks on the servos most aligned
    // with it.
    let robot = prototype(&[]);
    let schedule = schedule(&robot, 2, 1);
    assert!((schedule.path().frequency_hz() - 2.25).abs() < 1e-12);
    assert!((schedule.step_s() - 1.0 / 4.5).abs() < 1e-12);
    assert_eq!(schedule.tick_map().mapping(), StringMapping::ReportEq13);
    let springs = robot
        .config
        .mass
        .as_ref()
        .unwrap()
        .strings
        .as_ref()
        .unwrap();
    assert!((springs.spring_stiffness - 122.58).abs() < 1e-9); // 0.7 lb/in
    let feasibility = Feasibility::of(&schedule);
    assert!(!feasibility.feasible);
    assert_eq!(feasibility.infeasible_steps, vec![0, 1]);
    assert!((feasibility.speed_ceiling_units - 59.0 * 11.1 / 12.0 / 0.111).abs() < 1e-9);
    let widest = feasibility
        .servos
        .iter()
        .map(|s| s.range_ticks)
        .max()
        .unwrap();
    assert!((400..=440).contains(&widest), "{widest}");
    let expected = SPEED_UNITS_PER_TICK_PER_S * f64::from(widest) / schedule.step_s();
    assert!((feasibility.max_speed_units_needed - expected).abs() < 1e-9);
    assert!(feasibility.max_speed_units_needed > 1.6 * feasibility.speed_ceiling_units);
    // The servos facing the drive's line are too slow, those across it are not.
    let too_slow = feasibility.servos.iter().filter(|s| s.margin < 0.0).count();
    assert!((2..12).contains(&too_slow), "{too_slow}");
    // At 12 V (the reference's 268 ticks per half-cycle) it is still too slow.
    let (geometry, path, mut options) = parts(&robot, 2);
    options.servo = ServoSpec::ax12().with_supply_voltage(12.0).unwrap();
    let at_12_v = Feasibility::of(&Schedule::build(&geometry, &path, &options).unwrap());
    assert!(!at_12_v.feasible);
    assert!((at_12_v.speed_ceiling_units - 531.53).abs() < 0.01);
}

#[test]
fn report_prototype_sizing() {
    // The largest feasible amplitude is about 248/421 of 0.02 m, and the pulley that makes
    // 0.02 m feasible is about 421/248 of Eq. 13's 17.19 mm (the report's Future Work).
    let robot = prototype(&[]);
    let (geometry, path, options) = parts(&robot, 2);
    let amplitude = max_feasible_amplitude(&geometry, &path, &options, 5.0).unwrap();
    assert_eq!(amplitude.limited_by, Limit::Speed);
    assert!(
        (0.010..0.013).contains(&amplitude.amplitude_m),
        "{amplitude:?}"
    );
    let at = |scale: f64| {
        let scaled = path.scaled(scale).unwrap();
        Feasibility::of(&Schedule::build(&geometry, &scaled, &options).unwrap()).feasible
    };
    assert!(at(amplitude.scale));
    assert!(!at(amplitude.scale * 1.01));

    let pulley = pulley_radius_needed(&geometry, &path, &options).unwrap();
    assert_eq!(pulley.limited_by, Limit::Speed);
    assert!((0.027..0.031).contains(&pulley.radius_m), "{pulley:?}");
    let with_radius = |radius: f64| {
        let options = ScheduleOptions {
            mapping: StringMapping::pulley(radius).unwrap(),
            ..options.clone()
        };
        Feasibility::of(&Schedule::build(&geometry, &path, &options).unwrap()).feasible
    };
    assert!(with_radius(pulley.radius_m));
    assert!(!with_radius(pulley.radius_m * 0.99));
}

#[test]
fn a_schedule_faster_than_the_servo_is_flagged() {
    // Two strings, 0.02 m line, 455 ticks per move. At T = 2 s (dt = 1 s) it needs 200 units:
    // feasible. At T = 0.5 s (dt = 0.25 s) it needs 801: infeasible at every step and servo.
    let geometry = two_strings();
    let options = ScheduleOptions::new(2).unwrap();
    let slow =
        Schedule::build(&geometry, &line_drive(0.02, std::f64::consts::PI), &options).unwrap();
    let report = Feasibility::of(&slow);
    assert!(report.feasible && report.violations.is_empty());
    assert!(report.servos.iter().all(|s| s.margin > 0.5));

    let fast = Schedule::build(
        &geometry,
        &line_drive(0.02, 4.0 * std::f64::consts::PI),
        &options,
    )
    .unwrap();
    let report = Feasibility::of(&fast);
    assert!(!report.feasible);
    assert_eq!(report.infeasible_steps, vec![0, 1]);
    assert_eq!(report.violations.len(), 4);
    for violation in &report.violations {
        assert!((violation.needed_units - SPEED_UNITS_PER_TICK_PER_S * 455.0 * 4.0).abs() < 1e-9);
        assert!(violation.needed_units > violation.ceiling_units);
    }
    // The register holds the need itself (802 <= 1023): the motor just cannot do it.
    assert_eq!(fast.steps()[0].speeds[0].get(), 802);
    assert!(report.servos.iter().all(|s| s.margin < 0.0));
}

#[test]
fn load_derating_and_voltage_lower_the_ceiling() {
    // 455 ticks in 1 s needs 200.3 units. Unloaded at 11.1 V the ceiling is 491.7: fine; a
    // derating of 0.4 leaves 196.7: too slow.
    let geometry = two_strings();
    let path = line_drive(0.02, std::f64::consts::PI);
    let mut options = ScheduleOptions::new(2).unwrap();
    assert!(Feasibility::of(&Schedule::build(&geometry, &path, &options).unwrap()).feasible);
    options.servo = ServoSpec::ax12().with_load_derating(0.4).unwrap();
    let derated = Feasibility::of(&Schedule::build(&geometry, &path, &options).unwrap());
    assert!(!derated.feasible);
    assert!((derated.speed_ceiling_units - 0.4 * 491.666_666).abs() < 1e-3);
    options.servo = ServoSpec::ax12().with_supply_voltage(9.0).unwrap();
    let low = Feasibility::of(&Schedule::build(&geometry, &path, &options).unwrap());
    assert!((low.speed_ceiling_units - 59.0 * 0.75 / 0.111).abs() < 1e-9);
}

#[test]
fn a_register_overflow_is_commanded_at_1023_and_flagged() {
    // T = 0.1 s, dt = 0.05 s: 455 ticks need 4007 units, beyond the register.
    let geometry = two_strings();
    let options = ScheduleOptions::new(2).unwrap();
    let schedule = Schedule::build(
        &geometry,
        &line_drive(0.02, 20.0 * std::f64::consts::PI),
        &options,
    )
    .unwrap();
    let step = &schedule.steps()[0];
    assert_eq!(step.speeds[0].get(), 1023);
    assert!(step.speed_needed_units[0] > 4000.0);
    assert!(!Feasibility::of(&schedule).feasible);
}

#[test]
fn more_steps_need_more_peak_speed() {
    // Two poses make a triangle wave (peak speed 4 A / T); many steps approach the sine's
    // w A = 2 pi A / T: fine sampling needs about pi / 2 times the speed.
    let robot = prototype(&[]);
    let two = Feasibility::of(&schedule(&robot, 2, 1)).max_speed_units_needed;
    let many = Feasibility::of(&schedule(&robot, 64, 1)).max_speed_units_needed;
    let ratio = many / two;
    assert!((1.4..1.7).contains(&ratio), "{ratio}");
}

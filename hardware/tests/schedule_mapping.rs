//! String length to ticks: the report's Eq. 13 on hand-computed examples, the pulley map, goals
//! never outside 0..=1023 for any valid schedule, and an out-of-range length is an error.

mod common;

use common::{line_drive, parts, prototype, two_strings};
use polyroll_hardware::mapping::{RAD_PER_TICK, REPORT_STRING_RANGE_M};
use polyroll_hardware::units::SPEED_UNITS_PER_TICK_PER_S;
use polyroll_hardware::{
    HardwareError, Schedule, ScheduleOptions, SpeedCommand, StringMapping, TickMap,
};

#[test]
fn eq13_by_hand() {
    // Eq. 13: p = 1023 - (1023 / 0.09 m) (L - min), min = 0.2 m.
    let map = TickMap::new(StringMapping::ReportEq13, 0.2).unwrap();
    let cases = [
        (0.2, 1023.0, 1023), // the shortest string: fully contracted
        (0.23, 682.0, 682),  // 1023 - 1023/0.09 * 0.03 = 1023 - 341
        (0.245, 511.5, 512), // 1023 - 511.5; halves round away from zero
        (0.26, 341.0, 341),  // 1023 - 682
        (0.29, 0.0, 0),      // 0.09 m of string: fully extended
    ];
    for (length, exact, tick) in cases {
        let p = map.position_ticks_f64(length);
        assert!(
            (p - exact).abs() < 1e-9,
            "{length} m -> {p}, expected {exact}"
        );
        assert_eq!(map.position(length, "L").unwrap().get(), tick, "{length} m");
        // The inverse gives the length back.
        assert!((map.length_m(exact) - length).abs() < 1e-12);
    }
    assert_eq!(map.max_length_m(), 0.2 + REPORT_STRING_RANGE_M);
}

#[test]
fn out_of_range_length_is_an_error_not_a_clamp() {
    let map = TickMap::new(StringMapping::ReportEq13, 0.2).unwrap();
    for bad in [0.2901, 0.35, 0.1999, 0.1, f64::NAN] {
        let err = map
            .position(bad, "string length of servo ID 3")
            .unwrap_err();
        match &err {
            HardwareError::OutOfRange {
                field,
                min,
                max,
                unit,
                ..
            } => {
                assert_eq!(field, "string length of servo ID 3");
                assert_eq!((*min, *max, *unit), (0.2, 0.2 + 0.09, "m"));
            }
            other => panic!("{bad} m: unexpected {other}"),
        }
    }
}

#[test]
fn pulley_map_winds_r_times_angle() {
    // r_p = 20 mm: one tick (300/1023 deg = 5.118e-3 rad) takes up 0.10237 mm of string.
    let mapping = StringMapping::pulley(0.02).unwrap();
    assert!((mapping.metres_per_tick() - 0.02 * RAD_PER_TICK).abs() < 1e-18);
    let map = TickMap::new(mapping, 0.25).unwrap();
    // 90 deg of horn = 306.9 ticks takes up r_p pi / 2 = 31.416 mm.
    let quarter = 0.02 * std::f64::consts::FRAC_PI_2;
    let p = map.position_ticks_f64(0.25 + quarter);
    assert!((p - (1023.0 - 1023.0 * 90.0 / 300.0)).abs() < 1e-9, "{p}");
    // Eq. 13 is the pulley map at r_p = 0.09 m / (300 deg).
    let eq13 = StringMapping::ReportEq13;
    let same = TickMap::new(
        StringMapping::pulley(eq13.effective_pulley_radius_m()).unwrap(),
        0.2,
    )
    .unwrap();
    let report = TickMap::new(eq13, 0.2).unwrap();
    for length in [0.2, 0.21, 0.2345, 0.29] {
        assert!((same.position_ticks_f64(length) - report.position_ticks_f64(length)).abs() < 1e-9);
    }
    assert!(StringMapping::pulley(0.0).is_err());
    assert!(StringMapping::pulley(-0.01).is_err());
}

#[test]
fn hand_computed_two_string_schedule() {
    // Mass on a line along x, amplitude 0.02 m, T = 2 s, two steps per cycle (dt = 1 s).
    // Step 0 at x = +0.02: strings 0.23 and 0.27 m; step 1 at x = -0.02: 0.27 and 0.23 m.
    // min = 0.23 -> 1023; 0.27 -> 1023 - 1023/0.09 * 0.04 = 568.33 -> 568.
    // Speed: 455 ticks in 1 s: ceil(0.440323 * 455) = ceil(200.35) = 201.
    let geometry = two_strings();
    let path = line_drive(0.02, std::f64::consts::PI);
    let options = ScheduleOptions::new(2).unwrap();
    let schedule = Schedule::build(&geometry, &path, &options).unwrap();
    assert_eq!(schedule.step_s(), 1.0);
    assert!((schedule.start_drive_time_s() - 2.0).abs() < 1e-12);
    let steps = schedule.steps();
    assert_eq!(steps.len(), 2);
    let goals: Vec<Vec<u16>> = steps
        .iter()
        .map(|s| s.goals.iter().map(|g| g.get()).collect())
        .collect();
    assert_eq!(goals, vec![vec![1023, 568], vec![568, 1023]]);
    for step in steps {
        let speeds: Vec<u16> = step.speeds.iter().map(|s| s.get()).collect();
        assert_eq!(speeds, vec![201, 201]);
        for needed in &step.speed_needed_units {
            assert!((needed - SPEED_UNITS_PER_TICK_PER_S * 455.0).abs() < 1e-9);
        }
    }
    assert!((steps[0].lengths_m[0] - 0.23).abs() < 1e-12);
    assert!((steps[0].lengths_m[1] - 0.27).abs() < 1e-12);
}

#[test]
fn goals_stay_in_0_to_1023_for_every_valid_schedule() {
    // Sweep amplitude scale, steps per cycle and mapping on the prototype: every schedule that
    // builds has its goals in range, touches 1023 (the shortest string), and every one that
    // does not build fails with a named out-of-range string length.
    let robot = prototype(&[]);
    let (geometry, path, base) = parts(&robot, 2);
    let mut built = 0;
    let mut rejected = 0;
    for mapping in [
        StringMapping::ReportEq13,
        StringMapping::pulley(0.005).unwrap(),
        StringMapping::pulley(0.03).unwrap(),
    ] {
        for k in [2, 3, 5, 8, 13] {
            for scale_percent in (0..=400).step_by(25) {
                let scaled = path.scaled(f64::from(scale_percent) / 100.0).unwrap();
                let options = ScheduleOptions {
                    steps_per_cycle: k,
                    mapping,
                    ..base.clone()
                };
                match Schedule::build(&geometry, &scaled, &options) {
                    Ok(schedule) => {
                        built += 1;
                        let all: Vec<u16> = schedule
                            .steps()
                            .iter()
                            .flat_map(|s| s.goals.iter().map(|g| g.get()))
                            .collect();
                        assert!(all.iter().all(|&g| g <= 1023));
                        assert_eq!(all.iter().max(), Some(&1023));
                        for step in schedule.steps() {
                            assert!(step.speeds.iter().all(|s| s.get() >= 1));
                        }
                    }
                    Err(err) => {
                        rejected += 1;
                        assert!(
                            err.field()
                                .is_some_and(|f| f.starts_with("string length of servo ID")),
                            "{err}"
                        );
                    }
                }
            }
        }
    }
    assert!(
        built > 100 && rejected > 10,
        "built {built}, rejected {rejected}"
    );
}

#[test]
fn eq13_rejects_more_than_0_09_m_of_travel() {
    // The prototype's 0.02 m line needs about 0.037 m of string; 3x needs over 0.09 m.
    let robot = prototype(&[]);
    let (geometry, path, options) = parts(&robot, 2);
    assert!(Schedule::build(&geometry, &path.scaled(2.0).unwrap(), &options).is_ok());
    let err = Schedule::build(&geometry, &path.scaled(3.0).unwrap(), &options).unwrap_err();
    assert!(
        matches!(err, HardwareError::OutOfRange { unit: "m", .. }),
        "{err}"
    );
    assert!(
        err.to_string().contains("string length of servo ID"),
        "{err}"
    );
}

#[test]
fn speed_zero_only_when_asked() {
    // A drive along x leaves strings perpendicular to it almost still: their moves are 0 or 1
    // tick, still commanded at speed >= 1 unless "no speed control" is asked for.
    let robot = prototype(&[]);
    let (geometry, path, mut options) = parts(&robot, 8);
    let schedule = Schedule::build(&geometry, &path, &options).unwrap();
    let slowest = schedule
        .steps()
        .iter()
        .flat_map(|s| s.speeds.iter().map(|u| u.get()))
        .min()
        .unwrap();
    assert!(slowest >= 1);
    options.speed_command = SpeedCommand::NoSpeedControl;
    let fast = Schedule::build(&geometry, &path, &options).unwrap();
    assert!(
        fast.steps()
            .iter()
            .all(|s| s.speeds.iter().all(|u| u.is_no_speed_control()))
    );
}

#[test]
fn options_are_validated() {
    let geometry = two_strings();
    let path = line_drive(0.02, 3.0);
    let mut options = ScheduleOptions::new(2).unwrap();
    options.steps_per_cycle = 1;
    assert_eq!(
        Schedule::build(&geometry, &path, &options)
            .unwrap_err()
            .field(),
        Some("steps_per_cycle")
    );
    let mut options = ScheduleOptions::new(3).unwrap();
    assert!(Schedule::build(&geometry, &path, &options).is_err()); // 3 IDs, 2 strings
    options.servo_ids.pop();
    options.servo_ids[1] = options.servo_ids[0];
    assert!(Schedule::build(&geometry, &path, &options).is_err()); // repeated ID
}

//! Register units and the servo speed ceiling: tick sweeps, named range errors, the e-Manual speed
//! rule, and the report's speed-limited prototype case.

use polyroll_hardware::units::{
    DEG_PER_TICK, POSITION_RANGE_RAD, RPM_PER_SPEED_UNIT, SPEED_UNITS_PER_TICK_PER_S,
    rad_per_s_to_rpm, rpm_to_rad_per_s,
};
use polyroll_hardware::{HardwareError, ServoParams, ServoSpec, SpeedUnits, Ticks};

#[test]
fn ticks_never_leave_0_to_1023_for_any_degree_input() {
    // Sweep -400..=700 deg in 0.001 deg steps, plus non-finite inputs.
    let mut accepted = 0;
    for step in -400_000..=700_000 {
        let degrees = f64::from(step) * 1e-3;
        match Ticks::from_degrees(degrees) {
            Ok(ticks) => {
                accepted += 1;
                assert!(ticks.get() <= 1023, "{degrees} deg -> {}", ticks.get());
                assert!((0.0..=300.0).contains(&degrees));
                // Rounded to the nearest tick: within half a tick of the input.
                assert!((ticks.to_degrees() - degrees).abs() <= 0.5 * DEG_PER_TICK + 1e-12);
            }
            Err(err) => {
                assert!(!(0.0..=300.0).contains(&degrees), "{degrees} deg rejected");
                assert_eq!(err.field(), Some("position_deg"));
            }
        }
    }
    assert_eq!(accepted, 300_001);
    for bad in [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        300.000_001,
        -1e-9,
    ] {
        assert!(Ticks::from_degrees(bad).is_err(), "{bad}");
        assert!(Ticks::from_radians(bad.to_radians()).is_err(), "{bad}");
    }
}

#[test]
fn every_tick_round_trips_through_degrees_and_radians() {
    for raw in 0..=1023 {
        let ticks = Ticks::new(raw).unwrap();
        assert_eq!(Ticks::from_degrees(ticks.to_degrees()).unwrap(), ticks);
        assert_eq!(Ticks::from_radians(ticks.to_radians()).unwrap(), ticks);
        assert_eq!(Ticks::from_ticks_f64(f64::from(raw)).unwrap(), ticks);
    }
    assert!(Ticks::new(1024).is_err());
    assert!(Ticks::from_radians(POSITION_RANGE_RAD + 1e-9).is_err());
    assert_eq!(Ticks::from_ticks_f64(1022.6).unwrap(), Ticks::MAX);
    assert_eq!(
        Ticks::from_ticks_f64(1023.2).unwrap_err().field(),
        Some("position_ticks")
    );
}

#[test]
fn out_of_range_errors_name_field_value_and_range() {
    let cases: Vec<(HardwareError, &str, &str, &str)> = vec![
        (
            Ticks::from_degrees(310.0).unwrap_err(),
            "position_deg",
            "310",
            "0..=300 deg",
        ),
        (
            Ticks::new(2000).unwrap_err(),
            "position_ticks",
            "2000",
            "0..=1023 ticks",
        ),
        (
            SpeedUnits::new(0).unwrap_err(),
            "moving_speed_units",
            "0",
            "1..=1023",
        ),
        (
            SpeedUnits::new(1024).unwrap_err(),
            "moving_speed_units",
            "1024",
            "1..=1023",
        ),
        (
            SpeedUnits::from_rpm(120.0).unwrap_err(),
            "moving_speed_rpm",
            "120",
            "113.553 rpm",
        ),
        (
            SpeedUnits::from_rpm(0.0).unwrap_err(),
            "moving_speed_rpm",
            "0",
            "0.111..=",
        ),
        (
            ServoSpec::ax12().with_supply_voltage(13.0).unwrap_err(),
            "supply_voltage_v",
            "13",
            "9..=12 V",
        ),
    ];
    for (err, field, value, range) in cases {
        assert_eq!(err.field(), Some(field), "{err}");
        let text = err.to_string();
        assert!(text.contains(field), "{text}");
        assert!(text.contains(value), "{text}");
        assert!(text.contains(range), "{text}");
    }
}

#[test]
fn speed_conversions() {
    // 1023 units = about 114 rpm (hardware.md).
    assert!((SpeedUnits::MAX.to_rpm().unwrap() - 114.0).abs() < 0.5);
    for raw in 1..=1023 {
        let speed = SpeedUnits::new(raw).unwrap();
        let rpm = speed.to_rpm().unwrap();
        assert_eq!(SpeedUnits::from_rpm(rpm).unwrap(), speed);
        assert_eq!(
            SpeedUnits::from_rad_per_s(speed.to_rad_per_s().unwrap()).unwrap(),
            speed
        );
        // u / K ticks per second is the same speed as u * 0.111 rpm.
        let ticks_per_s = speed.to_ticks_per_s().unwrap();
        let rpm_from_ticks = ticks_per_s * DEG_PER_TICK / 360.0 * 60.0;
        assert!((rpm_from_ticks - rpm).abs() < 1e-9);
    }
    assert!((rad_per_s_to_rpm(rpm_to_rad_per_s(59.0)) - 59.0).abs() < 1e-12);
    assert!((rpm_to_rad_per_s(60.0) - std::f64::consts::TAU).abs() < 1e-12);
    assert!(SpeedUnits::from_rad_per_s(-1.0).is_err());
    assert!(SpeedUnits::no_speed_control().to_ticks_per_s().is_none());
}

#[test]
fn speed_rule_constant_is_derived_not_magic() {
    let derived = (300.0 / 1023.0) / 360.0 * 60.0 / RPM_PER_SPEED_UNIT;
    assert_eq!(SPEED_UNITS_PER_TICK_PER_S, derived);
    assert!((SPEED_UNITS_PER_TICK_PER_S - 0.4403).abs() < 0.5e-4);
}

#[test]
fn speed_rule_examples() {
    let units = |distance, duration| SpeedUnits::for_move(distance, duration).unwrap().get();
    // 300 deg (1023 ticks) in 1 s is 50 rpm = 450.45 units -> 451.
    assert_eq!(units(1023, 1.0), 451);
    // 512 ticks in 2 s: 0.4403 * 256 = 112.72 -> 113.
    assert_eq!(units(512, 2.0), 113);
    // 100 ticks in 0.1 s: 440.32 -> 441.
    assert_eq!(units(100, 0.1), 441);
    // 1 tick in 10 s: 0.044 -> 1 (ceil, never 0).
    assert_eq!(units(1, 10.0), 1);
    // No move: the slowest controlled speed, never "no speed control".
    assert_eq!(units(0, 0.5), 1);
    // The result always covers the distance in time, and one unit less would not.
    for distance in [1u16, 7, 100, 268, 511, 1023] {
        for duration in [0.25, 0.5, 1.0, 2.04] {
            let Ok(speed) = SpeedUnits::for_move(distance, duration) else {
                continue;
            };
            let covered = speed.to_ticks_per_s().unwrap() * duration;
            assert!(covered >= f64::from(distance) - 1e-9);
            if speed.get() > 1 {
                let slower = f64::from(speed.get() - 1) / SPEED_UNITS_PER_TICK_PER_S * duration;
                assert!(slower < f64::from(distance));
            }
        }
    }
    // Faster than the register allows: an error naming the field, not a clamp to 1023.
    let err = SpeedUnits::for_move(1023, 0.3).unwrap_err();
    assert_eq!(err.field(), Some("moving_speed_units"));
    assert!(err.to_string().contains("1023"), "{err}");
    assert_eq!(
        SpeedUnits::for_move(10, 0.0).unwrap_err().field(),
        Some("move_duration_s")
    );
}

#[test]
fn ceiling_at_12_v_is_about_531_units() {
    // hardware.md: "values above about 531 do not move it faster" (59 rpm / 0.111).
    let servo = ServoSpec::ax12().with_supply_voltage(12.0).unwrap();
    assert!((servo.speed_ceiling_units() - 531.5).abs() < 0.1);
    assert!((servo.speed_ceiling_rpm(12.0).unwrap() - 59.0).abs() < 1e-12);
    // At the recommended 11.1 V the ceiling is lower.
    assert!(ServoSpec::ax12().speed_ceiling_units() < servo.speed_ceiling_units());
}

#[test]
fn report_prototype_two_poses_per_cycle_at_2_25_hz_allow_about_268_units() {
    // docs/hardware.md: two poses per cycle at the report's 2.25 Hz drive give a half-cycle
    // of 0.222 s, which allows about 268 units (79 deg) before the 59 rpm ceiling.
    let drive_hz: f64 = 2.25;
    let half_cycle_s = 1.0 / drive_hz / 2.0;
    assert!((half_cycle_s - 0.222).abs() < 1e-3);
    let servo = ServoSpec::new(ServoParams {
        supply_voltage_v: 12.0,
        ..ServoParams::default()
    })
    .unwrap();
    let max_ticks = servo.max_travel_ticks(half_cycle_s).unwrap();
    assert!((max_ticks - 268.0).abs() <= 2.0, "{max_ticks}");
    let max_deg = servo.max_travel_deg(half_cycle_s).unwrap();
    assert!((max_deg - 79.0).abs() <= 1.0, "{max_deg}");
    // Independently: 59 rpm = 354 deg/s, for 0.2222 s, in ticks of 300/1023 deg.
    let closed_form = 59.0 * 6.0 * half_cycle_s / (300.0 / 1023.0);
    assert!((max_ticks - closed_form).abs() < 1e-9);

    // A 268-tick swing fits; a 300-tick swing needs more than the motor can give.
    assert!(servo.speed_for_move(268, half_cycle_s).is_ok());
    let err = servo.speed_for_move(300, half_cycle_s).unwrap_err();
    assert_eq!(err.field(), Some("moving_speed_units"));
    // On the prototype's 11.1 V battery the feasible swing shrinks to about 248 ticks.
    let battery = ServoSpec::ax12().max_travel_ticks(half_cycle_s).unwrap();
    assert!((battery - 248.0).abs() < 1.0, "{battery}");
}

#[test]
fn servo_params_load_from_json_and_are_validated() {
    let params: ServoParams = serde_json::from_str(r#"{"supply_voltage_v": 12.0}"#).unwrap();
    assert_eq!(params.no_load_speed_rpm, 59.0);
    assert!(ServoSpec::new(params).is_ok());
    let bad: ServoParams = serde_json::from_str(r#"{"load_derating": 1.5}"#).unwrap();
    assert_eq!(
        ServoSpec::new(bad).unwrap_err().field(),
        Some("load_derating")
    );
    let crossed: ServoParams =
        serde_json::from_str(r#"{"min_supply_voltage_v": 12.0, "max_supply_voltage_v": 9.0}"#)
            .unwrap();
    assert!(ServoSpec::new(crossed).is_err());
    assert!(serde_json::from_str::<ServoParams>(r#"{"volts": 12.0}"#).is_err());

    // Register newtypes deserialise through their checked constructors.
    assert_eq!(serde_json::from_str::<Ticks>("512").unwrap(), Ticks::CENTER);
    assert!(serde_json::from_str::<Ticks>("1024").is_err());
    assert!(serde_json::from_str::<SpeedUnits>("0").is_err());
    assert_eq!(serde_json::to_string(&Ticks::MAX).unwrap(), "1023");
}

/// The sweep's servos carry the e-Manual's figures at 12 V (reference/hardware.md), scaled with
/// the supply as the DC-motor model scales them: AX-18A 97 rpm and 1.8 N m, MX-28 55 rpm and
/// 2.5 N m at 12 V; at 11.1 V 89.7 rpm / 1.665 N m and 50.9 rpm / 2.3125 N m. An unknown name
/// lists the allowed ones.
#[test]
fn the_sweep_servos_have_their_datasheet_figures() {
    for (name, rpm, nm) in [
        ("ax12", 59.0, 1.5),
        ("ax18a", 97.0, 1.8),
        ("mx28", 55.0, 2.5),
    ] {
        let s = ServoSpec::named(name).unwrap();
        assert!(
            (s.no_load_speed_rpm(12.0).unwrap() - rpm).abs() < 1e-12,
            "{name}"
        );
        assert!((s.no_load_speed_rpm(11.1).unwrap() - rpm * 11.1 / 12.0).abs() < 1e-12);
        assert_eq!(s.supply_voltage_v(), 11.1);
        assert!(
            (s.stall_torque_nm() - nm * 11.1 / 12.0).abs() < 1e-12,
            "{name}"
        );
    }
    assert_eq!(ServoSpec::named("ax12").unwrap(), ServoSpec::ax12());
    // The MX-28 takes up to 14.8 V, the AX servos 12 V.
    assert!(
        ServoSpec::named("mx28")
            .unwrap()
            .with_supply_voltage(14.8)
            .is_ok()
    );
    assert!(
        ServoSpec::named("ax18a")
            .unwrap()
            .with_supply_voltage(14.8)
            .is_err()
    );
    let e = ServoSpec::named("xl320").unwrap_err().to_string();
    assert!(e.contains("ax12, ax18a, mx28"), "{e}");
}

//! Servo playback and the closed-loop check: a feasible servo arrives at each goal by its step
//! time, a too-slow one lags at its ceiling; the rebuilt robot with exact string lengths
//! reproduces the model; and a slow feasible drive played by the servos tracks the intended
//! mass motion within 1 mm RMS.

mod common;

use std::sync::Arc;

use common::{line_drive, parts, prototype, two_strings};
use polyroll_hardware::feasibility::usable_ceiling_units;
use polyroll_hardware::units::SPEED_UNITS_PER_TICK_PER_S;
use polyroll_hardware::{
    DrivePath, Feasibility, Schedule, ScheduleOptions, ServoPlayback, StringGeometry,
    closed_loop_check, robot_with_string_lengths,
};
use polyroll_model::rollout;
use polyroll_model::suspension::StringLengths;

#[test]
fn feasible_servos_arrive_at_every_step_time() {
    let geometry = two_strings();
    let path = line_drive(0.02, std::f64::consts::PI); // dt = 1 s, 455-tick moves at 201 units
    let schedule = Schedule::build(&geometry, &path, &ScheduleOptions::new(2).unwrap()).unwrap();
    let playback = ServoPlayback::new(&schedule, &geometry, 0.0, 20.0).unwrap();
    let mut p = [0.0; 2];
    for m in 1..12 {
        let step = &schedule.steps()[m % 2];
        // Command m goes out at t0 + (m - 1) dt and is reached by t0 + m dt (201 >= 200.35).
        let t = schedule.start_drive_time_s() + m as f64 * schedule.step_s() - 1e-9;
        playback.positions_ticks(t, &mut p);
        for (position, goal) in p.iter().zip(&step.goals) {
            assert!(
                (position - f64::from(goal.get())).abs() < 0.01,
                "m {m}: {position}"
            );
        }
    }
    // Halfway through the move from step 0 (1023, 568) to step 1 (568, 1023) the horn has
    // covered half of it at the constant rate 201 / K_u ticks/s.
    let t = schedule.start_drive_time_s() + 2.5 * schedule.step_s();
    playback.positions_ticks(t, &mut p);
    let expected = 1023.0 - 0.5 * 201.0 / SPEED_UNITS_PER_TICK_PER_S;
    assert!((p[0] - expected).abs() < 1e-6, "{} vs {expected}", p[0]);
}

#[test]
fn a_too_slow_servo_lags_at_its_ceiling() {
    // T = 0.5 s: 455 ticks in 0.25 s need 801 units; the horn turns at 491.7 / K_u = 1116.6
    // ticks/s, so it covers 279 ticks per step and never reaches a goal.
    let geometry = two_strings();
    let path = line_drive(0.02, 4.0 * std::f64::consts::PI);
    let schedule = Schedule::build(&geometry, &path, &ScheduleOptions::new(2).unwrap()).unwrap();
    assert!(!Feasibility::of(&schedule).feasible);
    let playback = ServoPlayback::new(&schedule, &geometry, 0.0, 10.0).unwrap();
    let rate = usable_ceiling_units(&schedule.options().servo) / SPEED_UNITS_PER_TICK_PER_S;
    let mut before = [0.0; 2];
    let mut after = [0.0; 2];
    let t = schedule.start_drive_time_s() + 3.0 * schedule.step_s();
    playback.positions_ticks(t + 0.01, &mut before);
    playback.positions_ticks(t + 0.11, &mut after);
    assert!(((after[0] - before[0]).abs() - 0.1 * rate).abs() < 1e-6);
    // The swing settles to a triangle of +-rate dt / 2 about the middle.
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for i in 0..2000 {
        let t = 5.0 + f64::from(i) * 1e-3;
        playback.positions_ticks(t, &mut before);
        lo = lo.min(before[0]);
        hi = hi.max(before[0]);
    }
    assert!(
        (hi - lo - rate * schedule.step_s()).abs() < 1.5,
        "{lo}..{hi}"
    );
    // The string lengths come from whole ticks.
    let mut d = [0.0; 2];
    playback.distances_m(5.0123, &mut d);
    let ticks = 1023.0 - (d[0] - schedule.tick_map().min_length_m()) / (0.09 / 1023.0);
    assert!((ticks - ticks.round()).abs() < 1e-6);
}

/// The model's own string lengths, supplied from outside.
#[derive(Debug)]
struct ExactLengths {
    geometry: StringGeometry,
    path: DrivePath,
    offset_m: f64,
}

impl StringLengths for ExactLengths {
    fn lengths(&self, t: f64, out: &mut [f64]) {
        self.geometry.lengths_m(self.path.mass_centre_m(t), out);
        for l in out.iter_mut() {
            *l -= self.offset_m;
        }
    }
}

#[test]
fn exact_external_lengths_reproduce_the_model() {
    let robot = prototype(&["sim.duration=4"]);
    let (geometry, path, _) = parts(&robot, 2);
    let strings = robot
        .config
        .mass
        .as_ref()
        .unwrap()
        .strings
        .as_ref()
        .unwrap();
    let exact = ExactLengths {
        geometry,
        path,
        offset_m: strings.spring_rest_length + strings.pretension / strings.spring_stiffness,
    };
    let rebuilt = robot_with_string_lengths(&robot, Arc::new(exact)).unwrap();
    let a = rollout::run(&robot, true).unwrap();
    let b = rollout::run(&rebuilt, true).unwrap();
    let worst = a
        .trajectory
        .iter()
        .zip(&b.trajectory)
        .map(|(x, y)| {
            (0..3)
                .map(|k| {
                    (x.mass[k] - y.mass[k])
                        .abs()
                        .max((x.position[k] - y.position[k]).abs())
                })
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    // Only rounding differs (|A - (c + u r)| against |A - c - u r|), amplified over 4 s of
    // contact dynamics to about 2e-8 m.
    assert!(worst < 1e-6, "{worst}");
    assert_eq!(a.summary.face_changes, b.summary.face_changes);
}

#[test]
fn slow_feasible_drive_tracks_within_1_mm() {
    // The prototype's line at 0.48 Hz (w = 3 rad/s), 16 steps per cycle: feasible with a wide
    // margin. `mass.stiffness` only sets the model's initial sag (Eq. 4's m w^2 would start the
    // mass 1.1 m low at this frequency); 490 N/m is about the 12 strings' stiffness.
    let robot = prototype(&["drive.omega=3.0", "mass.stiffness=490", "sim.duration=12"]);
    let (geometry, path, mut options) = parts(&robot, 16);
    options.cycles = 1;
    let schedule = Schedule::build(&geometry, &path, &options).unwrap();
    assert!(Feasibility::of(&schedule).feasible);
    let report = closed_loop_check(&robot, &schedule).unwrap();
    assert!(report.tracking_rms_m < 1e-3, "{report:#?}");
    assert!(report.string_rms_m < 3e-4, "{report:#?}");
    assert!(report.phase_lag_rad.abs() < 0.02, "{report:#?}");
    assert!((report.amplitude_ratio - 1.0).abs() < 0.05, "{report:#?}");
    assert!(report.executed.mass_contained && report.intended.mass_contained);
    assert_eq!(report.executed.faces_net, report.intended.faces_net);
    let window = report.window_s[1] - report.window_s[0];
    assert!(window >= 2.0 * schedule.period_s() - 1e-9, "{window}");
}

#[test]
fn too_short_a_rollout_is_an_error() {
    let robot = prototype(&["sim.duration=1.5"]);
    let (geometry, path, options) = parts(&robot, 2);
    let schedule = Schedule::build(&geometry, &path, &options).unwrap();
    let err = closed_loop_check(&robot, &schedule).unwrap_err();
    assert!(err.to_string().contains("sim.duration"), "{err}");
}

//! Shared builders for the schedule tests: the prototype preset, the octagon converted to
//! strings, and a hand-computable two-string geometry.

#![allow(dead_code)]

use glam::DVec3;
use polyroll_hardware::{
    DrivePath, Schedule, ScheduleOptions, StringGeometry, StringMapping, with_string_suspension,
};
use polyroll_model::drive::Ellipse;
use polyroll_model::{Robot, presets};

/// The `prototype-icosahedron` preset with `overrides`, built.
pub fn prototype(overrides: &[&str]) -> Robot {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let config = presets::preset("prototype-icosahedron", &overrides).unwrap();
    Robot::build(&config).unwrap()
}

/// The report's octagon (Table 4) with strings to every second side: 4 servos.
pub fn octagon() -> Robot {
    let config = presets::preset("seed-octagon-table4", &[]).unwrap();
    let config = with_string_suspension(&config, Some(0.08)).unwrap();
    Robot::build(&config).unwrap()
}

/// Geometry, path and default options (K steps per cycle) of a robot.
pub fn parts(
    robot: &Robot,
    steps_per_cycle: usize,
) -> (StringGeometry, DrivePath, ScheduleOptions) {
    let geometry = StringGeometry::from_robot(robot).unwrap();
    let path = DrivePath::from_robot(robot).unwrap();
    let mut options = ScheduleOptions::new(geometry.string_count()).unwrap();
    options.steps_per_cycle = steps_per_cycle;
    (geometry, path, options)
}

/// The schedule of a robot with K steps per cycle and C cycles (Eq. 13, 11.1 V).
pub fn schedule(robot: &Robot, steps_per_cycle: usize, cycles: usize) -> Schedule {
    let (geometry, path, mut options) = parts(robot, steps_per_cycle);
    options.cycles = cycles;
    Schedule::build(&geometry, &path, &options).unwrap()
}

/// The octagon's schedule with K steps per cycle and C cycles on 30 mm pulleys (its large
/// ellipse needs about 0.1 m of string, more than Eq. 13's 0.09 m).
pub fn octagon_schedule(steps_per_cycle: usize, cycles: usize) -> Schedule {
    let (geometry, path, mut options) = parts(&octagon(), steps_per_cycle);
    options.cycles = cycles;
    options.mapping = StringMapping::pulley(0.03).unwrap();
    Schedule::build(&geometry, &path, &options).unwrap()
}

/// Two strings along x: anchors at x = +-0.3 m, exits +-x at r_e = 0.05 m. At rest both are
/// 0.25 m long; the mass at x = +a makes them 0.25 - a and 0.25 + a.
pub fn two_strings() -> StringGeometry {
    StringGeometry::new(
        vec![DVec3::new(0.3, 0.0, 0.0), DVec3::new(-0.3, 0.0, 0.0)],
        vec![DVec3::X, -DVec3::X],
        0.05,
    )
    .unwrap()
}

/// A straight-line drive along x of amplitude `r1_m`, angular frequency `omega`, starting at 0
/// with phase 0 (so step 0 is at x = +r1).
pub fn line_drive(r1_m: f64, omega: f64) -> DrivePath {
    DrivePath::new(
        DVec3::ZERO,
        Ellipse {
            omega,
            r1: r1_m,
            r2: 0.0,
            phi: 0.0,
            theta0: 0.0,
            heading: 0.0,
            start_time: 0.0,
        },
    )
    .unwrap()
}

//! A schedule of the open-loop face sequence (`drive.reference = "sequence"`): one fixed loop of
//! N m drive cycles that the servos repeat, the same strings the model sets; and the strings'
//! damper fed the horns' reeling rate, not the quantised lengths' tick steps.

mod common;

use common::{parts, prototype};
use polyroll_hardware::{DrivePath, Schedule, ServoPlayback, StringMapping};
use polyroll_model::suspension::StringLengths;

const SEQUENCE: &str = "drive.reference=\"sequence\"";

/// The loop: the icosahedron's sequence closes after 10 faces, so K = 4 poses a cycle make 40
/// steps that repeat with 10 drive periods; every step's mass target is the model's (the rest
/// point of the drive, in frame coordinates, for the frame at rest), so the strings the
/// servos set are the ones the model's `strings` suspension sets.
#[test]
fn the_schedule_is_one_loop_of_the_sequence() {
    let robot = prototype(&[
        SEQUENCE,
        "drive.r1=0.01",
        "drive.r2=0.008",
        "drive.offset=[0.01, -0.01]",
        "drive.switch_phase=1.0",
    ]);
    let (geometry, path, mut options) = parts(&robot, 4);
    assert_eq!(path.loop_cycles(), 10);
    assert!((path.loop_period_s() - 10.0 * path.period_s()).abs() < 1e-12);
    options.mapping = StringMapping::pulley(0.03).unwrap();
    let schedule = Schedule::build(&geometry, &path, &options).unwrap();
    assert_eq!(schedule.steps().len(), 40);
    assert_eq!(schedule.steps_per_loop(), 40);
    assert!((schedule.period_s() - path.loop_period_s()).abs() < 1e-12);
    let drive = robot.drive.as_ref().unwrap();
    let mut state = robot.state.clone();
    let frame = robot.frame.0;
    let mut turned = 0;
    for step in schedule.steps() {
        state.time = step.drive_time_s;
        // The model's target for the frame at its rest pose, frame coordinates (identity).
        let model = drive.rest_point(step.drive_time_s, &state) - state.bodies[frame].position;
        let ours = path.mass_centre_m(step.drive_time_s);
        assert!(
            (model - ours).length() < 1e-12,
            "t = {}: model {model}, schedule {ours}",
            step.drive_time_s
        );
        let unturned = path.centre_m() + path.ellipse().offset(step.drive_time_s);
        turned += usize::from((ours - unturned).length() > 1e-6);
    }
    // Every step but those of face 0 (about 4 of the 40) is turned.
    assert!(turned >= 34, "only {turned} of 40 steps turned from face 0");
    // The loop repeats: a second loop's targets are the first's.
    let t = schedule.steps()[7].drive_time_s;
    let later = path.mass_centre_m(t + path.loop_period_s());
    assert!((later - path.mass_centre_m(t)).length() < 1e-12);
}

/// Without a sequence the path is one drive cycle, as before.
#[test]
fn a_frame_drive_is_a_loop_of_one_cycle() {
    let robot = prototype(&[]);
    let path = DrivePath::from_robot(&robot).unwrap();
    assert_eq!(path.loop_cycles(), 1);
    assert!(path.sequence().is_none());
    assert_eq!(path.loop_period_s(), path.period_s());
}

/// The playback's reeling rate is the horns' speed: bounded by the fastest command's rate in
/// metres per second, not a tick over the central difference's 2 us (at a 50 mm pulley one tick
/// is 0.26 mm: 128 m/s), and not the step from p0 onto the ellipse at the drive's start.
#[test]
fn the_playback_reels_at_the_horns_speed() {
    let robot = prototype(&[SEQUENCE, "drive.r1=0.03", "mass.damping=5.0"]);
    let (geometry, path, mut options) = parts(&robot, 4);
    options.mapping = StringMapping::pulley(0.05).unwrap();
    let schedule = Schedule::build(&geometry, &path, &options).unwrap();
    let playback = ServoPlayback::for_robot(&schedule, &robot).unwrap();
    // Horn ceiling: 1023 units x 0.111 rpm (the register's top, above any servo's), at 50 mm.
    let top = 1023.0 * 0.111 * std::f64::consts::TAU / 60.0 * 0.05;
    let n = geometry.string_count();
    let mut rates = vec![0.0; n];
    let mut worst = 0.0f64;
    let start = path.start_time_s();
    for k in 0..4000 {
        let t = start - 0.2 + k as f64 * 1.3e-3;
        playback.rates(t, &mut rates);
        worst = rates.iter().fold(worst, |w, r| w.max(r.abs()));
    }
    assert!(worst > 0.0, "the horns never moved");
    assert!(
        worst <= top,
        "reeling at {worst} m/s, above any horn's {top} m/s"
    );
}

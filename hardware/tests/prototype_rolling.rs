//! The shipped prototype gait (`prototype-rolling`): what `polyroll schedule --preset
//! prototype-rolling --json` must show in all four conditions (mu 0.5 / 0.7, h 1 ms / 1/60 s):
//! feasible on speed and on torque with at least 10 % to spare, and rolling (at least 10 net
//! faces forward in 30 s, no hop above 1 cm, the mass inside) both in the playback and in the
//! two-way co-simulation, whose horns the servo model moves under the strings' tension.
//! The design's `[servos]` (AX-18A at 11.1 V, 95 mm pulleys, 7 poses a cycle) is what the
//! schedule is cut for; the .mtn plays it at the simulated frequency (80 ms steps, whole 8 ms
//! units).

use polyroll_hardware::{ScheduleRequest, schedule_design};
use polyroll_model::presets::preset;

#[test]
fn the_prototype_gait_is_feasible_and_rolls_in_all_four_conditions() {
    for mu in ["0.5", "0.7"] {
        for h in ["0.001", "0.016666666666666666"] {
            let sets = vec![format!("ground.friction={mu}"), format!("sim.dt={h}")];
            let config = preset("prototype-rolling", &sets).unwrap();
            let built = schedule_design(&config, &ScheduleRequest::default()).unwrap();
            let r = &built.report;
            let at = format!("mu {mu}, h {h}");
            assert!(r.feasible, "{at}: infeasible");
            assert!(
                r.speed_margin >= 0.1,
                "{at}: speed margin {}",
                r.speed_margin
            );
            let torque = r.torque_margin.unwrap();
            assert!(torque >= 0.1, "{at}: torque margin {torque}");
            assert_eq!(r.loop_cycles, 10, "{at}");
            let c = r.closed_loop.as_ref().unwrap();
            assert!(c.rolls, "{at}: the playback does not roll: {c:?}");
            assert!(c.faces_net >= 10 && c.hops_above_1cm == 0, "{at}");
            // Tracking in the drive's axes (turned face by face with the sequence, where the
            // motion is periodic at w): the executed mass follows the intended one in phase
            // and amplitude. (In the frame's own axes the loop's turns average the component
            // at w out: a ratio of 592 and an arbitrary phase.)
            assert!(c.phase_lag_rad.abs() < 0.3, "{at}: lag {}", c.phase_lag_rad);
            assert!(
                (c.amplitude_ratio - 1.0).abs() < 0.2,
                "{at}: ratio {}",
                c.amplitude_ratio
            );
            let co = &c.cosim.outcome;
            assert!(co.rolls, "{at}: the co-simulation does not roll: {co:?}");
            assert!(co.faces_net >= 10 && co.hops_above_1cm == 0, "{at}");
            let mtn = r.mtn.as_ref().unwrap();
            assert!(
                (mtn.played_frequency_hz - r.frequency_hz).abs() < 1e-4 * r.frequency_hz,
                "{at}: the .mtn plays at {} Hz, the gait is {} Hz",
                mtn.played_frequency_hz,
                r.frequency_hz
            );
        }
    }
}

/// The same gait on the prototype's own AX-12+ servos (every other setting of the preset) is
/// refused as too slow: the hardware change is needed.
#[test]
fn the_as_built_servo_is_too_slow_for_it() {
    let config = preset("prototype-rolling", &[]).unwrap();
    let request = ScheduleRequest {
        servo: Some("ax12".into()),
        closed_loop: false,
        ..ScheduleRequest::default()
    };
    let built = schedule_design(&config, &request).unwrap();
    assert!(!built.report.feasible);
    assert!(
        built.report.speed_margin < 0.0,
        "{}",
        built.report.speed_margin
    );
}

//! The two-way co-simulation: with a servo the strings cannot slow (stall torque 10^6 N m, the
//! controller at full command beyond a zero margin) the horns move exactly as the one-way
//! playback's; with the real AX-12+ the strings' load slows and stalls them, which is counted;
//! and the co-simulated robot reports what its rollout did.

mod common;

use common::{prototype, schedule};
use polyroll_hardware::servo::{ServoParams, ServoSpec};
use polyroll_hardware::servo_model::ControlSettings;
use polyroll_hardware::{ServoPlayback, co_simulate};

/// A servo whose torque no string can resist: the AX-12+'s speeds, 10^6 N m of stall torque.
fn unloadable() -> ServoSpec {
    ServoSpec::new(ServoParams {
        stall_torque_nm: 1e6,
        ..ServoParams::default()
    })
    .unwrap()
}

/// Full command beyond the goal (margin 0, punch = torque limit = 1023): u = +-1.
fn full_command() -> ControlSettings {
    ControlSettings {
        margin: 0,
        punch: 1023,
        ..ControlSettings::default()
    }
}

/// The playback's horns move at min(Moving Speed, ceiling) toward each goal and stop there; so
/// does a servo model at u = 1 whose load changes its speed by T r_p / tau_s (12 N x 0.017 m /
/// 10^6 N m = 2e-7 of it, 1e-4 ticks over a step): the horn positions agree to 0.01 ticks at
/// every step of the co-simulation, through the slow (feasible) and the too-fast schedules.
#[test]
fn an_unloadable_servo_moves_as_the_playback() {
    for (omega, name) in [("3.0", "slow"), ("14.14", "the report's 2.25 Hz")] {
        let robot = prototype(&[&format!("drive.omega={omega}"), "sim.duration=6"]);
        let schedule = schedule(&robot, 4, 1);
        let playback = ServoPlayback::for_robot(&schedule, &robot).unwrap();
        let mut log = Vec::new();
        let report = co_simulate(
            &robot,
            &schedule,
            &unloadable(),
            full_command(),
            Some(&mut log),
        )
        .unwrap();
        assert!(report.servo_steps > 0, "{name}: the servos never ran");
        assert_eq!(report.stalled_servo_steps, 0, "{name}: {report:?}");
        let mut expected = vec![0.0; playback.servo_count()];
        let mut worst = 0.0f64;
        for (t, horns) in &log {
            if playback.before_first_command(*t) {
                continue;
            }
            playback.positions_ticks(*t, &mut expected);
            for (a, b) in horns.iter().zip(&expected) {
                worst = worst.max((a - b).abs());
            }
        }
        assert!(
            worst <= 0.01,
            "{name}: horns {worst} ticks from the playback's"
        );
    }
}

/// The real AX-12+ (1.39 N m stall at 11.1 V, margin 1, slope 32, punch 32) under the
/// prototype's strings at the report's 2.25 Hz: the strings' load (tension x the 17.2 mm
/// effective pulley, below the stall torque) slows the horns along the torque-speed line and the
/// compliance ramp slows them near each goal, so they end each command farther from its goal
/// than the unloadable servo does on the same schedule.
#[test]
fn the_real_servo_lags_more_than_an_unloadable_one() {
    let robot = prototype(&["sim.duration=6"]);
    let schedule = schedule(&robot, 2, 1);
    let real = co_simulate(
        &robot,
        &schedule,
        &schedule.options().servo,
        ControlSettings::default(),
        None,
    )
    .unwrap();
    let ideal = co_simulate(&robot, &schedule, &unloadable(), full_command(), None).unwrap();
    assert!(
        real.max_goal_error_ticks > ideal.max_goal_error_ticks + 1.0,
        "real {real:?}\nideal {ideal:?}"
    );
    let stall = schedule.options().servo.stall_torque_nm();
    assert!(
        real.max_load_torque_nm > 0.0 && real.max_load_torque_nm < stall,
        "{real:?}"
    );
    assert!(real.outcome.mass_contained, "{real:?}");
}

/// `executed_cycle` (the plot's horns): the last whole cycle of the co-simulation, its times
/// from 0 to the period. For a slow schedule (3 rad/s, 4 steps a cycle, well within the speed
/// ceiling) the servos reach each goal within its step: at every step's end (j T / K, j = 1..K)
/// each horn is inside the compliance ramp around that step's goal; a
/// duration without a whole cycle is an error naming sim.duration.
#[test]
fn the_executed_cycle_is_the_last_whole_cycle_and_reaches_slow_goals() {
    use polyroll_hardware::executed_cycle;
    let robot = prototype(&["drive.omega=3.0", "sim.duration=8"]);
    let slow = schedule(&robot, 4, 1);
    let cycle = executed_cycle(&robot, &slow).unwrap();
    let period = slow.period_s();
    let (first, last) = (cycle.first().unwrap().0, cycle.last().unwrap().0);
    assert!((0.0..2e-3).contains(&first), "{first}");
    assert!(last <= period && last > period - 2e-3, "{last} vs {period}");
    assert!(cycle.windows(2).all(|w| w[1].0 > w[0].0));
    let steps = slow.steps();
    let k = steps.len();
    let mut worst = 0.0f64;
    for j in 1..=k {
        let t = j as f64 * period / k as f64;
        let (_, horns) = cycle
            .iter()
            .min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs()))
            .unwrap();
        for (h, goal) in horns.iter().zip(&steps[j % k].goals) {
            worst = worst.max((h - f64::from(goal.get())).abs());
        }
    }
    // Within the compliance ramp (the margin, 1 tick, plus the slope, 32) the torque and so
    // the speed fall toward the goal, and the strings' load slows the horn further: a horn
    // ends a slow step inside that ramp, not a move away (the moves are longer than it, so a
    // cycle misaligned by a step would fail).
    let longest = (0..k)
        .flat_map(|j| {
            steps[j]
                .goals
                .iter()
                .zip(&steps[(j + 1) % k].goals)
                .map(|(a, b)| (f64::from(a.get()) - f64::from(b.get())).abs())
        })
        .fold(0.0f64, f64::max);
    assert!(longest > 66.0, "moves of {longest} ticks cannot tell");
    assert!(
        worst <= 33.0,
        "a horn ends a slow step {worst} ticks from its goal, beyond the compliance ramp"
    );
    let short = prototype(&["drive.omega=3.0", "sim.duration=2.5"]);
    let e = executed_cycle(&short, &schedule(&short, 4, 1))
        .unwrap_err()
        .to_string();
    assert!(e.contains("sim.duration"), "{e}");
}

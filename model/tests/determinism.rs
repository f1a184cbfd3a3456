//! A rollout is a pure function of its configuration: same input, same output, bit for bit.

use polyroll_model::presets::preset;
use polyroll_model::{Robot, rollout};

#[test]
fn same_config_same_summary_bits() {
    let c = preset("seed-octagon-table4", &["sim.duration=5".into()]).unwrap();
    let a = rollout::run(&Robot::build(&c).unwrap(), true).unwrap();
    let b = rollout::run(&Robot::build(&c).unwrap(), true).unwrap();
    let bits = |r: &rollout::Rollout| {
        let mut s = r.summary.clone();
        s.wall_time_s = 0.0;
        format!("{:?}", s)
    };
    assert_eq!(bits(&a), bits(&b));
    assert_eq!(
        rollout::trajectory_csv(&a.trajectory),
        rollout::trajectory_csv(&b.trajectory)
    );
}

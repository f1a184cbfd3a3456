//! Per-servo trims (`mass.strings.trims`): the schedule's anchor-to-exit distance of string K
//! is the untrimmed one plus a_K cos(w t + theta0 + phi_K) at every step, the other strings'
//! are unchanged (the playback and the co-simulation start from these distances).

mod common;

use common::{parts, prototype};
use polyroll_hardware::Schedule;

#[test]
fn a_trim_moves_its_servos_lengths_alone() {
    let trims = "mass.strings.trims=[[0.0, 0.0], [0.0, 0.0], [0.006, -1.1]]";
    let plain = prototype(&["drive.r1=0.01"]);
    let trimmed = prototype(&["drive.r1=0.01", trims]);
    let (geometry, path, options) = parts(&plain, 8);
    let (_, trimmed_path, _) = parts(&trimmed, 8);
    let a = Schedule::build(&geometry, &path, &options).unwrap();
    let b = Schedule::build(&geometry, &trimmed_path, &options).unwrap();
    let e = path.ellipse();
    for (sa, sb) in a.steps().iter().zip(b.steps()) {
        let t = sa.drive_time_s;
        for i in 0..12 {
            let want = if i == 2 {
                sa.lengths_m[i] + 0.006 * (e.omega * t + e.theta0 - 1.1).cos()
            } else {
                sa.lengths_m[i]
            };
            assert!(
                (sb.lengths_m[i] - want).abs() < 1e-12,
                "t {t}, string {i}: {} vs {want}",
                sb.lengths_m[i]
            );
        }
    }
}

//! The shipped rolling gaits keep rolling: at least 20 net faces forward (octagon) and 10 face
//! changes along +x (icosahedron) in 30 s, no hop above 1 cm, the moving mass inside the frame,
//! at mu 0.5 and 0.7 and h 1 ms and 1/60 s.

use polyroll_model::presets::preset;
use polyroll_model::{Robot, rollout};

fn check(name: &str, min_faces: i64) {
    for mu in [0.5, 0.7] {
        for dt in [1e-3, 1.0 / 60.0] {
            let c = preset(
                name,
                &[format!("ground.friction={mu}"), format!("sim.dt={dt}")],
            )
            .unwrap();
            let s = rollout::run(&Robot::build(&c).unwrap(), false)
                .unwrap()
                .summary;
            let tag = format!("{name} mu {mu} dt {dt}");
            assert!(s.faces_net >= min_faces, "{tag}: {} net faces", s.faces_net);
            assert!(
                s.displacement_m[0] > 0.0,
                "{tag}: moved {:?}",
                s.displacement_m
            );
            assert_eq!(
                s.hops_above_1cm, 0,
                "{tag}: {} hops above 1 cm",
                s.hops_above_1cm
            );
            assert!(s.mass_contained, "{tag}: the mass left the frame");
        }
    }
}

#[test]
fn octagon_rolling_rolls() {
    check("octagon-rolling", 20);
}

#[test]
fn icosahedron_rolling_rolls() {
    check("icosahedron-rolling", 10);
}

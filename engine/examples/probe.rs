//! Scratch probe (not a test): prints a few behaviours.
use glam::DVec3;
use polyroll_engine::{SolvePath, World, scenes};

fn main() {
    for h in [1e-3, 1.0 / 60.0] {
        let s = scenes::box_on_ground(1.0, DVec3::new(0.4, 0.3, 0.2), 0.5).unwrap();
        let mut w = World::new(s.model.clone(), s.state.clone()).unwrap();
        let steps = (1.0 / h) as usize;
        let mut fast = 0;
        let mut sum_n = 0.0;
        for _ in 0..steps {
            let st = *w.step(h).unwrap();
            if st.solve.path == SolvePath::FastPath {
                fast += 1;
            }
            sum_n = w
                .workspace()
                .impulses()
                .chunks(3)
                .map(|c| c[0])
                .sum::<f64>();
        }
        let b = w.state().bodies[1];
        println!(
            "rest h={h}: z={:.12} x={:.3e} fast={fast}/{steps} sum_n/(mgh)={:.12}",
            b.position.z,
            b.position.x,
            sum_n / (9.81 * h)
        );
        // sliding
        let mut st = s.state.clone();
        st.bodies[1].velocity = DVec3::new(2.0, 0.0, 0.0);
        let mut w = World::new(s.model.clone(), st).unwrap();
        let mut maxz: f64 = 0.0;
        let mut iters = 0;
        let mut clar = 0;
        let t0 = std::time::Instant::now();
        for _ in 0..steps {
            let stt = *w.step(h).unwrap();
            if stt.solve.path == SolvePath::Clarabel {
                clar += 1;
                iters += stt.solve.fixed_point_iterations;
            }
            maxz = maxz.max(w.state().bodies[1].position.z - 0.1);
        }
        let b = w.state().bodies[1];
        println!(
            "slide h={h}: x={:.6} (expected {:.6}) vx={:.3e} max rise={:.3e} clarabel steps={clar} fp iters={iters} wall={:?}",
            b.position.x,
            4.0 / (2.0 * 0.5 * 9.81),
            b.velocity.x,
            maxz,
            t0.elapsed()
        );
    }
}

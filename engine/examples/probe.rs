//! Scratch probe (not a test): statistics of the robot scene.
use polyroll_engine::{SolvePath, World, scenes};

fn main() {
    for h in [1e-3, 1.0 / 60.0] {
        let s = scenes::RobotScene::default().build().unwrap();
        let mut w = World::new(s.model.clone(), s.state.clone()).unwrap();
        let steps = (20.0 / h) as usize;
        let (mut fast, mut clar, mut none, mut fp, mut unconv, mut retries) = (0, 0, 0, 0u64, 0, 0);
        let mut max_fp = 0;
        let t0 = std::time::Instant::now();
        let mut clar_ns = 0u64;
        for _ in 0..steps {
            let st = *w.step(h).unwrap();
            match st.solve.path {
                SolvePath::FastPath => fast += 1,
                SolvePath::Clarabel => {
                    clar += 1;
                    clar_ns += st.times.solve_ns;
                }
                SolvePath::NoContact => none += 1,
            }
            fp += st.solve.fixed_point_iterations as u64;
            max_fp = max_fp.max(st.solve.fixed_point_iterations);
            if st.solve.path == SolvePath::Clarabel && !st.solve.fixed_point_converged {
                unconv += 1;
            }
            retries += st.solve.robust_retries;
        }
        let el = t0.elapsed().as_secs_f64();
        let b = w.state().bodies[1];
        println!(
            "h={h:.4}: x={:.3} steps/s={:.0} fast={fast} clarabel={clar} none={none} fp/clar={:.2} max_fp={max_fp} unconverged={unconv} retries={retries} clarabel us/step={:.1}",
            b.position.x,
            steps as f64 / el,
            fp as f64 / clar.max(1) as f64,
            clar_ns as f64 / 1e3 / clar.max(1) as f64
        );
    }
}

//! A world that records its solves hands out exactly the problems it solved: replayed through
//! the standalone `ImpulseSolver` from the recorded warm start, each gives the step's impulses
//! bit for bit, and there is one record per solve the step statistics count (sub-steps,
//! localisation trials and impacts included). This is what lets a rollout's solves be measured
//! against another build of the solver on the same problems.

use polyroll_engine::scenes::DrivenMassScene;
use polyroll_engine::{ContactParams, ImpulseSolver, World};

#[test]
fn a_recorded_solve_replays_to_the_steps_impulses_bit_for_bit() {
    for h in [1e-3, 1.0 / 60.0] {
        let scene = DrivenMassScene::default().build().expect("scene");
        let mut world = World::new(scene.model.clone(), scene.state.clone()).expect("world");
        world.record_solves(true);
        let params = ContactParams::default();
        let mut solver = ImpulseSolver::new();
        let (mut solves, mut replayed, mut impacts) = (0u64, 0usize, 0u32);
        for _ in 0..(3.0 / h) as usize {
            let stats = *world.step(h).expect("step");
            solves += u64::from(stats.solves);
            impacts += stats.impacts;
            let recorded = world.take_recorded_solves();
            assert_eq!(recorded.len(), stats.solves as usize, "h = {h}");
            replayed += recorded.len();
            // The step's last solve is the one whose impulses the workspace keeps.
            if let Some(last) = recorded.last() {
                solver
                    .solve(&last.problem, &params, &last.warm_start)
                    .expect("replay");
                assert_eq!(solver.impulses(), world.workspace().impulses(), "h = {h}");
            }
        }
        assert!(
            solves > 0 && replayed as u64 == solves,
            "h = {h}: {solves} solves"
        );
        assert!(impacts > 0, "h = {h}: the scene should have impacts");
        world.record_solves(false);
        world.step(h).expect("step");
        assert!(world.take_recorded_solves().is_empty());
    }
}

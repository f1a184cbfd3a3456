//! Determinism: the same inputs give the same state bit for bit, and a cloned state continues
//! exactly as the original (the warm start is part of the state).

use polyroll_engine::{World, scenes};

fn run(steps: usize) -> World {
    let scene = scenes::DrivenMassScene::default().build().unwrap();
    let mut w = World::new(scene.model, scene.state).unwrap();
    w.run(1e-3, steps).unwrap();
    w
}

#[test]
fn same_input_same_bits() {
    assert_eq!(run(3000).state().bit_hash(), run(3000).state().bit_hash());
}

#[test]
fn cloned_state_continues_identically() {
    let mut a = run(1500);
    let snapshot = a.state().clone();
    a.run(1e-3, 1500).unwrap();
    let scene = scenes::DrivenMassScene::default().build().unwrap();
    let mut b = World::new(scene.model, snapshot).unwrap();
    b.run(1e-3, 1500).unwrap();
    assert_eq!(a.state().bit_hash(), b.state().bit_hash());
}

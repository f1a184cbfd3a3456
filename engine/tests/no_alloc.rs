//! No heap allocation inside `World::step` once the buffers have grown (counting allocator).
//!
//! One exception is outside this project's code: clarabel 0.11 resets its internal sub-timer
//! map at the start of every `solve()` (dropping the nested timers, whose maps are then
//! re-created), which costs a few small allocations per QP solve; clarabel has no setting that
//! turns its timers off. The test therefore attributes every allocation by its backtrace and
//! requires zero allocations outside clarabel's timers, on every path.
#![allow(unsafe_code)]

use polyroll_engine::{SolvePath, World, scenes};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

struct Counting;
static COUNTING: AtomicBool = AtomicBool::new(false);
static CLARABEL_TIMERS: AtomicUsize = AtomicUsize::new(0);
static OTHER: AtomicUsize = AtomicUsize::new(0);
thread_local! {
    static INSIDE: Cell<bool> = const { Cell::new(false) };
}

fn record() {
    if !COUNTING.load(Ordering::Relaxed) || INSIDE.with(|i| i.replace(true)) {
        return;
    }
    let trace = std::backtrace::Backtrace::force_capture().to_string();
    if trace.contains("clarabel::timers") {
        CLARABEL_TIMERS.fetch_add(1, Ordering::Relaxed);
    } else {
        if OTHER.fetch_add(1, Ordering::Relaxed) < 3 {
            eprintln!("allocation inside step:\n{trace}");
        }
    }
    INSIDE.with(|i| i.set(false));
}

// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        record();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        record();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn step_does_not_allocate_after_warm_up() {
    // The rolling robot scene exercises every path: no contact, fast path and clarabel.
    let scene = scenes::RobotScene::default().build().unwrap();
    let mut world = World::new(scene.model, scene.state).unwrap();
    let h = 1e-3;
    for _ in 0..6000 {
        world.step(h).unwrap();
    }
    let mut paths = [0usize; 3];
    let mut qp_solves = 0;
    COUNTING.store(true, Ordering::SeqCst);
    for _ in 0..3000 {
        let s = world.step(h).unwrap();
        paths[s.solve.path as usize] += 1;
        qp_solves += s.solve.fixed_point_iterations as usize;
    }
    COUNTING.store(false, Ordering::SeqCst);
    let other = OTHER.load(Ordering::SeqCst);
    let timers = CLARABEL_TIMERS.load(Ordering::SeqCst);
    assert!(
        paths[SolvePath::Clarabel as usize] > 0,
        "clarabel path not exercised: {paths:?}"
    );
    assert!(
        paths[SolvePath::FastPath as usize] > 0,
        "fast path not exercised: {paths:?}"
    );
    assert_eq!(
        other, 0,
        "{other} allocations in 3000 steps (paths {paths:?})"
    );
    eprintln!(
        "paths {paths:?}: {timers} allocations inside clarabel's timers over {qp_solves} QP solves"
    );
    assert!(
        timers <= 4 * qp_solves,
        "{timers} timer allocations for {qp_solves} solves"
    );
}

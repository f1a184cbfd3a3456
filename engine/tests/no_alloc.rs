//! No heap allocation inside `World::step` once the buffers have grown (counting allocator).
//!
//! One exception is outside this project's code: clarabel 0.11 resets its internal sub-timer
//! map at the start of every `solve()` (dropping the nested timers, whose maps are then
//! re-created), which costs a few small allocations per QP solve; clarabel has no setting that
//! turns its timers off. The test therefore attributes every allocation by its backtrace and
//! requires zero allocations outside clarabel's timers, on every path.
#![allow(unsafe_code)]

use polyroll_engine::{ContactParams, SolvePath, World, scenes};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::Arc;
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

/// Runs the driven-mass scene with `params` (4000 warm-up steps of 1 ms, 1500 counted, then
/// the same at 1/60 s) and returns the steps per costliest solve path, the QP solves, and the
/// allocations outside clarabel's timers.
fn count(params: ContactParams, steps: &[f64]) -> ([usize; 5], usize, usize) {
    let scene = scenes::DrivenMassScene::default().build().unwrap();
    let model = Arc::new((*scene.model).clone().with_contact_params(params));
    let mut world = World::new(model, scene.state).unwrap();
    let mut paths = [0usize; 5];
    let mut qp_solves = 0;
    OTHER.store(0, Ordering::SeqCst);
    for &h in steps {
        for _ in 0..4000 {
            world.step(h).unwrap();
        }
        COUNTING.store(true, Ordering::SeqCst);
        for _ in 0..1500 {
            let s = world.step(h).unwrap();
            paths[s.solve.path as usize] += 1;
            qp_solves += s.qp_solves as usize;
        }
        COUNTING.store(false, Ordering::SeqCst);
    }
    (paths, qp_solves, OTHER.load(Ordering::SeqCst))
}

const BOTH: &[f64] = &[1e-3, 1.0 / 60.0];

#[test]
fn step_does_not_allocate_after_warm_up() {
    // Every path: the default solve (no contact, fast path, Newton), Newton alone, the primal
    // lagged cone alone, clarabel alone; at 1 ms and at 1/60 s (impacts localised inside steps). Clarabel alone runs at
    // 1 ms only: at 1/60 s it stops with InsufficientProgress on some 8-contact problems,
    // which the default solve never gives it alone (it keeps Newton's iterate then).
    let default = ContactParams::default();
    let cases = [
        ("default", default.clone(), SolvePath::FastPath, BOTH),
        (
            "newton",
            ContactParams {
                fast_path: false,
                ..default.clone()
            },
            SolvePath::Newton,
            BOTH,
        ),
        (
            "primal",
            ContactParams {
                fast_path: false,
                newton: false,
                ..default.clone()
            },
            SolvePath::Primal,
            BOTH,
        ),
        (
            "clarabel",
            ContactParams {
                fast_path: false,
                newton: false,
                primal: false,
                ..default
            },
            SolvePath::Clarabel,
            &[1e-3],
        ),
    ];
    for (name, params, path, steps) in cases {
        let timers_before = CLARABEL_TIMERS.load(Ordering::SeqCst);
        let (paths, qp_solves, other) = count(params, steps);
        let timers = CLARABEL_TIMERS.load(Ordering::SeqCst) - timers_before;
        assert!(
            paths[path as usize] > 0,
            "{name}: {path:?} not exercised: {paths:?}"
        );
        assert_eq!(
            other, 0,
            "{name}: {other} allocations in 3000 steps (paths {paths:?})"
        );
        eprintln!(
            "{name}: paths {paths:?}: {timers} allocations inside clarabel's timers over \
             {qp_solves} QP solves"
        );
        assert!(
            timers <= 4 * qp_solves,
            "{name}: {timers} timer allocations for {qp_solves} solves"
        );
    }
}

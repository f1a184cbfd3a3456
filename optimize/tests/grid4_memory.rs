//! A grid4 round holds nothing per combination: the heap's peak during a round of 4^10
//! evaluations stays under a fixed bound. Alone in its test binary, so that no other test's
//! allocations are counted.
#![allow(unsafe_code)]

use polyroll_optimize::{Budget, FnObjective, Grid4Params, Method, Optimizer, RunSettings};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Tracks the bytes currently allocated and their peak since the last reset.
struct Tracking;
static CURRENT: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

fn note(now: usize) {
    PEAK.fetch_max(now, Ordering::Relaxed);
}

// SAFETY: forwards to the system allocator; only counts bytes.
unsafe impl GlobalAlloc for Tracking {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note(CURRENT.fetch_add(layout.size(), Ordering::Relaxed) + layout.size());
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        CURRENT.fetch_sub(layout.size(), Ordering::Relaxed);
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if new_size > layout.size() {
            note(CURRENT.fetch_add(new_size - layout.size(), Ordering::Relaxed) + new_size);
        } else {
            CURRENT.fetch_sub(layout.size() - new_size, Ordering::Relaxed);
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Tracking = Tracking;

#[test]
fn memory_stays_bounded_while_4_to_the_10_combinations_are_evaluated() {
    // 4^10 = 1 048 576 evaluations. Holding each combination's genes and fitness (88 bytes of
    // doubles) would take 92 MB; the streamed round may hold one window of block summaries.
    let objective = FnObjective::new(10, |g: &[f64], _| {
        Ok(-g.iter().map(|x| (x - 0.2) * (x - 0.2)).sum::<f64>())
    });
    let settings = RunSettings::new(1, Budget::generations(1));
    let mut run =
        Optimizer::new(&objective, Method::Grid4(Grid4Params::default()), settings).unwrap();
    let before = CURRENT.load(Ordering::SeqCst);
    PEAK.store(before, Ordering::SeqCst);
    let mut reports = 0u64;
    run.step_observing(&objective, &mut |done, total| {
        assert!(done <= total);
        reports += 1;
    })
    .unwrap()
    .unwrap();
    let growth = PEAK.load(Ordering::SeqCst) - before;
    assert!(
        growth < 1 << 20,
        "a round of 4^10 grew the heap by {growth} bytes (bound 1 MiB)"
    );
    assert_eq!(run.evaluations(), 1 << 20);
    assert_eq!(
        reports, 16,
        "one progress report per window of 64 x 1024 evaluations"
    );
}

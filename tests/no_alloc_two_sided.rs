//! Nothing allocates inside the Newton loop after the first iteration with
//! the two-sided elimination on two threads, on either thread: a global
//! counting allocator (this binary has one test, so nothing else runs while
//! it counts) measures whole `Newton::solve` calls as `tests/no_alloc.rs`
//! does per thread.

use rodcore::assembly::System;
use rodcore::model::Model;
use rodcore::newton::{Elimination, LinearChoice, Newton, Options, SolveError, Strategy};
use spanrod::kernels::Generated;
use spanrod_cli::bench::scenes;
use std::alloc::{GlobalAlloc, Layout, System as Heap};
use std::sync::atomic::{AtomicUsize, Ordering};

mod support;
use support::models::nudge;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { Heap.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { Heap.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { Heap.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

fn solve_allocations(model: &Model, start: &[f64], max_iterations: usize) -> usize {
    let mut system = System::new(model.clone(), &Generated);
    // The smallest positive tolerance: no residual reaches it, so every
    // iteration runs.
    let options = Options::default()
        .with_strategy(Strategy::Direct)
        .with_tolerance(f64::MIN_POSITIVE)
        .and_then(|o| o.with_threads(2))
        .expect("valid options")
        .with_max_iterations(max_iterations)
        .with_linear(LinearChoice::Banded)
        .with_elimination(Elimination::TwoSided);
    let mut newton = Newton::new(&mut system, options).expect("analysis");
    assert_eq!(newton.elimination_threads(), Some(2));
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let result = newton.solve(start);
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    match result {
        Err(SolveError::NotConverged { report, .. }) => {
            assert_eq!(report.iterations.len(), max_iterations + 1, "{report:?}");
        }
        Err(e) => panic!("expected to stop at the iteration limit, got {e}"),
        Ok(_) => panic!("tolerance 0 cannot converge"),
    }
    after - before
}

#[test]
fn two_sided_newton_iterations_after_the_first_do_not_allocate_on_either_thread() {
    let models = [
        ("helix", scenes::helix(64).model),
        (
            "landing_string_scene",
            scenes::landing_string_scene(64)
                .expect("examples/landing_string.toml")
                .model,
        ),
    ];
    for (name, model) in models {
        let solution = rodcore::solution::solve(model.clone(), &Generated, Options::default())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let mut x = solution.x;
        nudge(&mut x, 1e-4);
        let one = solve_allocations(&model, &x, 0);
        let many = solve_allocations(&model, &x, 5);
        assert!(one > 0, "{name}: the counting allocator saw nothing");
        assert_eq!(
            many.saturating_sub(one),
            0,
            "{name}: iterations 2..=6 allocated {} times (a 1-iteration solve: {one})",
            many.saturating_sub(one)
        );
    }
}

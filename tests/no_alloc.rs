//! Nothing allocates inside the Newton loop after the first iteration.
//!
//! A counting global allocator (per thread, so that parallel tests do not
//! interfere) measures whole `Newton::solve` calls that stop after
//! `max_iterations + 1` iterations (tolerance 0, so none converges early; the
//! line search backtracks in full once the residual is at rounding level). Every
//! call does the same work outside the loop (start copy, report, the error it
//! returns), so the difference between a 1-iteration and a (k + 1)-iteration
//! call is what iterations 2 ..= k + 1 allocate: it must be zero. The
//! pieces of an iteration are also counted on their own (evaluation, each
//! linear solver's factorisation and solve), from outside `Newton`.

use rodcore::assembly::System;
use rodcore::model::Model;
use rodcore::newton::banded::BandedSolver;
use rodcore::newton::linear::LinearSolver;
use rodcore::newton::{LinearChoice, Newton, Options, SolveError, Strategy};
use spanrod::kernels::Generated;
use spanrod_cli::bench::scenes;
use std::alloc::{GlobalAlloc, Layout, System as Heap};
use std::cell::Cell;

mod support;
use support::models::{nudge, pinned_pinned};

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    // `try_with`: the thread-local may already be gone while a thread exits.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { Heap.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { Heap.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { Heap.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

/// Models, each with a regular start near its solution (solved, then nudged
/// by up to 1.2e-3 in every unknown), so that full-load Newton steps are sane.
fn cases() -> Vec<(&'static str, Model, Vec<f64>)> {
    let models = vec![
        ("helix", scenes::helix(40).model),
        (
            "landing_string_scene",
            scenes::landing_string_scene(40)
                .expect("examples/landing_string.toml")
                .model,
        ),
        ("pinned_pinned", pinned_pinned(16)),
    ];
    models
        .into_iter()
        .map(|(name, model)| {
            let solution = rodcore::solution::solve(model.clone(), &Generated, Options::default())
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            let mut x = solution.x;
            nudge(&mut x, 1e-4);
            (name, model, x)
        })
        .collect()
}

/// Allocations of one `Newton::solve` that runs `max_iterations + 1` iterations
/// at full load (the `Newton` and its buffers are built before counting).
fn solve_allocations(
    model: &Model,
    start: &[f64],
    linear: LinearChoice,
    max_iterations: usize,
) -> usize {
    let mut system = System::new(model.clone(), &Generated);
    // The smallest positive tolerance: no residual reaches it, so every
    // iteration runs.
    let options = Options::default()
        .with_strategy(Strategy::Direct)
        .with_tolerance(f64::MIN_POSITIVE)
        .expect("valid options")
        .with_max_iterations(max_iterations)
        .with_linear(linear);
    let mut newton = Newton::new(&mut system, options).expect("analysis");
    let before = allocations();
    let result = newton.solve(start);
    let after = allocations();
    match result {
        Err(SolveError::NotConverged { report, .. }) => {
            assert_eq!(report.iterations.len(), max_iterations + 1, "{report:?}");
        }
        Err(e) => panic!("expected to stop at the iteration limit, got {e}"),
        Ok(_) => panic!("tolerance 0 cannot converge"),
    }
    after - before
}

/// (allocations of iterations 2 ..= k + 1, allocations of a 1-iteration solve).
fn loop_allocations(linear: LinearChoice) -> Vec<(&'static str, usize, usize)> {
    cases()
        .into_iter()
        .map(|(name, model, start)| {
            let one = solve_allocations(&model, &start, linear, 0);
            let many = solve_allocations(&model, &start, linear, 5);
            (name, many.saturating_sub(one), one)
        })
        .collect()
}

#[test]
fn banded_newton_iterations_after_the_first_do_not_allocate() {
    for (name, extra, one) in loop_allocations(LinearChoice::Banded) {
        // The counter sees the solve's own allocations (start copy, report).
        assert!(one > 0, "{name}: the counting allocator saw nothing");
        assert_eq!(
            extra, 0,
            "{name}: iterations 2..=6 allocated {extra} times (a 1-iteration solve: {one})"
        );
    }
}

#[test]
fn faer_newton_iterations_after_the_first_do_not_allocate() {
    for (name, extra, one) in loop_allocations(LinearChoice::Faer) {
        // The counter sees the solve's own allocations (start copy, report).
        assert!(one > 0, "{name}: the counting allocator saw nothing");
        assert_eq!(
            extra, 0,
            "{name}: iterations 2..=6 allocated {extra} times (a 1-iteration solve: {one})"
        );
    }
}

/// Allocations made by `iterate` on its second and third calls.
fn steady_allocations(mut iterate: impl FnMut()) -> usize {
    iterate();
    let before = allocations();
    iterate();
    iterate();
    allocations() - before
}

/// Buffers of one iteration at the landing-string proxy's start state.
struct Iteration {
    system: System<'static>,
    x: Vec<f64>,
    res: Vec<f64>,
    trial: Vec<f64>,
    dx: Vec<f64>,
    vals: Vec<f64>,
}

fn iteration() -> Iteration {
    let scene = scenes::landing_string(40, scenes::LANDING_OFFSET);
    let system = System::new(scene.model.clone(), &Generated);
    let n = system.unknowns();
    let nnz = system.nnz();
    Iteration {
        system,
        x: scene.start,
        res: vec![0.0; n],
        trial: vec![0.0; n],
        dx: vec![0.0; n],
        vals: vec![0.0; nnz],
    }
}

#[test]
fn evaluation_and_the_banded_solver_do_not_allocate() {
    let mut it = iteration();
    let evaluate = steady_allocations(|| {
        it.system
            .evaluate(&it.x, 0.5, &mut it.res, Some(&mut it.vals));
        it.system.evaluate(&it.x, 0.5, &mut it.trial, None);
    });
    let s = &it.system;
    let mut banded = BandedSolver::new(s.model().layout(), s.row_ptr(), s.col_idx())
        .expect("the layout's pattern");
    let banded_count = steady_allocations(|| {
        banded.factor(&it.vals).expect("nonsingular");
        it.dx.copy_from_slice(&it.res);
        banded.solve(&mut it.dx);
    });
    // As `Newton` runs it: assembled into the windows, eliminated with the
    // step's forward substitution, then the back substitution.
    let fused_count = steady_allocations(|| {
        let mut sink = banded.assembly_forward();
        it.system.evaluate_into(&it.x, 0.5, &mut it.res, &mut sink);
        sink.finish().expect("nonsingular");
        assert!(banded.solve_forwarded(&mut it.dx));
    });
    assert_eq!(
        (evaluate, banded_count, fused_count),
        (0, 0, 0),
        "allocations in two steady iterations: (evaluate, banded, banded fused)"
    );
}

#[test]
fn the_faer_solver_does_not_allocate() {
    let mut it = iteration();
    it.system
        .evaluate(&it.x, 0.5, &mut it.res, Some(&mut it.vals));
    let s = &it.system;
    let mut faer = LinearSolver::new(s.unknowns(), s.row_ptr(), s.col_idx()).expect("analysis");
    let faer_count = steady_allocations(|| {
        faer.factor(&it.vals).expect("nonsingular");
        it.dx.copy_from_slice(&it.res);
        faer.solve(&mut it.dx);
    });
    assert_eq!(faer_count, 0, "allocations in two steady faer iterations");
}

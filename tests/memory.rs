//! What a solve holds in memory, counted by the allocator, and the lazily
//! derived parts of a solver re-derived when its model changes.
//!
//! A counting global allocator (per thread, so that parallel tests do not
//! interfere) tracks the bytes live and their peak. The peak of a whole
//! solve of a long rod (system, solver and load path) over what was live
//! before it is held to 1.5 times the band's factors and one copy of the
//! unknowns (`benches/README.md`, "Memory"): a per-entry map, a second copy
//! of the Jacobian's values or a copy of the pattern the banded solver does
//! not read would break it (each is 720 to 1440 bytes an element against
//! the band's 4144).

use rodcore::assembly::System;
use rodcore::ends::{Condition, Direction, EndInput, LoadFrame, Preset};
use rodcore::model::Model;
use rodcore::newton::banded::BandedSolver;
use rodcore::newton::{Crossing, Newton, Options};
use rodcore::rod::{Rod, Section};
use spanrod::Problem;
use spanrod::kernels::Generated;
use std::alloc::{GlobalAlloc, Layout, System as Heap};
use std::cell::Cell;

struct Counting;

thread_local! {
    static LIVE: Cell<usize> = const { Cell::new(0) };
    static PEAK: Cell<usize> = const { Cell::new(0) };
}

fn grow(bytes: usize) {
    // `try_with`: the thread-locals may already be gone while a thread exits.
    let _ = LIVE.try_with(|l| {
        l.set(l.get() + bytes);
        let _ = PEAK.try_with(|p| p.set(p.get().max(l.get())));
    });
}

fn shrink(bytes: usize) {
    let _ = LIVE.try_with(|l| l.set(l.get().saturating_sub(bytes)));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        grow(layout.size());
        unsafe { Heap.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        grow(layout.size());
        unsafe { Heap.alloc_zeroed(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        shrink(layout.size());
        unsafe { Heap.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        grow(new_size);
        shrink(layout.size());
        unsafe { Heap.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

/// A cantilever with a tip load across it and along it, `elements` midpoint
/// elements, section `section`.
fn cantilever(elements: usize, section: Section, across: f64, along: f64) -> Model {
    let rod = Rod::uniform(10.0, elements, section).expect("rod");
    let q = [1.0, 0.0, 0.0, 0.0];
    let load = |value| Condition::Load {
        value,
        frame: LoadFrame::Dead,
    };
    Problem::new(rod)
        .p0(EndInput::new([0.0; 3], q, Some(Preset::Clamped)))
        .pl(EndInput::new([0.0; 3], q, Some(Preset::Free))
            .with(Direction::X, load(across))
            .with(Direction::Z, load(along)))
        .model()
        .expect("cantilever model")
}

/// The peak of the bytes live during a load-path solve of a 2000-element
/// cantilever (`System::new`, `Newton::new`, `Newton::solve`) with section
/// `section`, over what was live before, over the band's factors and one
/// copy of the unknowns.
fn peak_over_band(section: Section) -> f64 {
    let elements = 2000;
    let model = cantilever(elements, section, 3.0, -1.0);
    let start = rodcore::start::strategy(&model).0;
    let band = {
        let system = System::new(model.clone(), &Generated);
        let solver = BandedSolver::new(system.model().layout(), system.row_ptr(), system.col_idx())
            .expect("a banded pattern");
        8 * (solver.stored_values() + system.unknowns())
    };
    let before = LIVE.with(|l| l.get());
    PEAK.with(|p| p.set(before));
    let mut system = System::new(model, &Generated);
    let mut newton = Newton::new(&mut system, Options::default()).expect("analysis");
    let (x, report) = newton.solve(&start).expect("the load path");
    let peak = PEAK.with(|p| p.get()) - before;
    drop(newton);
    assert!(x.iter().all(|v| v.is_finite()) && report.iterations.len() > 1);
    peak as f64 / band as f64
}

/// A solve holds within 1.5 times the band's factors and one copy of the
/// unknowns, sections with `A != B` (no lateral sector).
#[test]
fn a_solve_holds_little_more_than_the_band() {
    let ratio = peak_over_band(Section {
        a: 100.0,
        b: 150.0,
        c: 80.0,
    });
    assert!(ratio <= 1.5, "the peak is {ratio:.2} times the band");
}

/// The same with `A = B`, where the solver derives the lateral sector's
/// plan: a cantilever bent at its first load step has one straight point
/// (the unloaded state), so the plan never takes a determinant and holds
/// nothing per element beyond copies of that state (two of 14 doubles a
/// node, 0.054 of the band). Its peak is held to 1.5 times the band, as the
/// `A != B` solve's is, and to the `A != B` solve's plus 0.1 of the band (a
/// per-entry map of the pattern alone is 0.4).
#[test]
fn an_isotropic_solve_holds_no_more_than_an_anisotropic_one() {
    let aniso = peak_over_band(Section {
        a: 100.0,
        b: 150.0,
        c: 80.0,
    });
    let iso = peak_over_band(Section::isotropic(100.0, 80.0));
    assert!(
        iso <= 1.5,
        "the peak is {iso:.3} times the band with A = B ({aniso:.3} with A != B)"
    );
    assert!(
        iso <= aniso + 0.1,
        "the peak is {iso:.3} times the band with A = B, {aniso:.3} with A != B"
    );
}

/// The lateral sector's plan is derived on first use and again after
/// `Newton::set_model`: a solver that followed an anisotropic column (no
/// plan: `A != B`) and is given the isotropic one (`A = B`, whose two
/// bending modes cross zero together past the Euler load) counts the pair
/// crossing as a new solver does, with the same state bit for bit.
#[test]
fn the_sector_plan_follows_the_model() {
    // Euler load of the cantilever column: pi^2 EI / (4 L^2) = 2.47 N at
    // EI = 100 N m^2, L = 10 m; 3 N along the axis passes it.
    let column = |section| cantilever(16, section, 0.0, -3.0);
    let (aniso, iso) = (
        column(Section {
            a: 100.0,
            b: 150.0,
            c: 80.0,
        }),
        column(Section::isotropic(100.0, 80.0)),
    );
    let start = |m: &Model| rodcore::start::strategy(m).0;
    let mut system = System::new(aniso.clone(), &Generated);
    let mut live = Newton::new(&mut system, Options::default()).expect("analysis");
    live.solve(&start(&aniso)).expect("the anisotropic column");
    live.set_model(iso.clone()).expect("the same structure");
    let (x_live, live_report) = live.solve(&start(&iso)).expect("the isotropic column");
    let mut fresh_system = System::new(iso.clone(), &Generated);
    let mut fresh = Newton::new(&mut fresh_system, Options::default()).expect("analysis");
    let (x_fresh, fresh_report) = fresh.solve(&start(&iso)).expect("the isotropic column");
    let pairs = |r: &rodcore::newton::SolveReport| {
        r.sign_changes
            .iter()
            .filter(|c| c.crossing == Crossing::PairedEigenvalues)
            .count()
    };
    assert!(pairs(&fresh_report) > 0, "the column passes its Euler load");
    assert_eq!(pairs(&live_report), pairs(&fresh_report));
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&x_live), bits(&x_fresh));
}

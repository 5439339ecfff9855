//! Measurements: element kernels, the phases of one Newton iteration driven
//! from outside `Newton` (in the order it runs them), full solves and sweeps.
//! Every figure is the median of repetitions, in seconds.

use super::scenes::Scene;
use crate::check::{self, Rng, Special};
use rodcore::assembly::{ELEMENT_BLOCK, JacobianSink, System};
use rodcore::kernel::{ElementTerm, KernelSet};
use rodcore::layout::{ELEMENT_INPUTS, NODE_UNKNOWNS};
use rodcore::newton::banded::BandedSolver;
use rodcore::newton::linear::LinearSolver;
use rodcore::newton::{Newton, SolveError, trial_point};
use rodcore::solution::solve_from;
use std::hint::black_box;
use std::ops::Range;
use std::time::Instant;

/// Median of `v` (sorted in place); NaN for an empty slice.
pub fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Seconds this thread has run on a CPU, or `None` where the OS does not
/// say. Unlike wall time it leaves out the time the thread waited for a CPU
/// on a loaded machine (not the slowdown from sharing caches and memory
/// bandwidth). On 64-bit Linux it is `clock_gettime(CLOCK_THREAD_CPUTIME_ID)`,
/// to the nanosecond; `schedstat`, read before, advanced in 4 ms ticks on the
/// bench machine, a few per cent of an iteration at n = 40960 and useless
/// for small meshes. Elsewhere on Linux: `schedstat`.
pub fn thread_cpu_seconds() -> Option<f64> {
    #[cfg(all(target_os = "linux", target_pointer_width = "64"))]
    {
        #[repr(C)]
        struct Timespec {
            tv_sec: i64,
            tv_nsec: i64,
        }
        unsafe extern "C" {
            fn clock_gettime(clock: i32, ts: *mut Timespec) -> i32;
        }
        const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
        let mut ts = Timespec {
            tv_sec: 0,
            tv_nsec: 0,
        };
        // SAFETY: `ts` is a valid, writable `struct timespec` (two 64-bit
        // fields on 64-bit Linux) for the duration of the call, and the clock
        // id is Linux's CLOCK_THREAD_CPUTIME_ID; the call writes only `ts`.
        if unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut ts) } == 0 {
            return Some(ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9);
        }
    }
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

/// Median seconds of one call of `f`, timed in `reps` batches of `batch` calls.
pub fn time_call(mut f: impl FnMut(), batch: usize, reps: usize) -> f64 {
    let mut t: Vec<f64> = (0..reps)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..batch {
                f();
            }
            start.elapsed().as_secs_f64() / batch as f64
        })
        .collect();
    median(&mut t)
}

/// Seconds per element evaluation: (residual + Jacobian, residual alone).
/// The Jacobian is timed as the assembly asks for it: `add_block`, added into
/// a dense 14 × 28 block (for the reference, its dense `eval` added there).
pub fn element_seconds(
    set: &dyn KernelSet,
    term: ElementTerm,
    batch: usize,
    reps: usize,
) -> (f64, f64) {
    let mut rng = Rng::new(7);
    let (x, p) = check::element_state(&mut rng, term, Special::None);
    let k = set.element(term);
    let mut res = [0.0; 14];
    let mut block = [0.0; ELEMENT_INPUTS * NODE_UNKNOWNS];
    let simd = rodcore::kernel::Simd::detect();
    let both = time_call(
        || (k.add_block)(simd, black_box(&x), black_box(&p), &mut res, &mut block),
        batch,
        reps,
    );
    let residual = time_call(
        || (k.residual)(black_box(&x), black_box(&p), &mut res),
        batch,
        reps,
    );
    (both, residual)
}

/// Seconds per element of the kernel's lane copies (four different
/// elements per call, the time over four), timed as `element_seconds` times
/// the scalar copies: the block copy (`set_block_lanes` or
/// `add_block_lanes`) and `residual_lanes`; `None` for a kernel without them.
pub fn element_lane_seconds(
    set: &dyn KernelSet,
    term: ElementTerm,
    batch: usize,
    reps: usize,
) -> Option<(f64, f64)> {
    use rodcore::kernel::LANES;
    let k = set.element(term);
    let lanes = k.set_block_lanes.or(k.add_block_lanes)?;
    let residual_lanes = k.residual_lanes?;
    let simd = rodcore::kernel::Simd::detect();
    let mut rng = Rng::new(7);
    let states: Vec<_> = (0..LANES)
        .map(|_| check::element_state(&mut rng, term, Special::None))
        .collect();
    let xs: [&[f64; ELEMENT_INPUTS]; LANES] = std::array::from_fn(|l| &states[l].0);
    let ps: [&[f64]; LANES] = std::array::from_fn(|l| &states[l].1[..]);
    let mut res = [[0.0; NODE_UNKNOWNS]; LANES];
    let mut blocks = [[0.0; ELEMENT_INPUTS * NODE_UNKNOWNS]; LANES];
    let both = time_call(
        || {
            let [b0, b1, b2, b3] = &mut blocks;
            lanes(
                simd,
                black_box(xs),
                black_box(ps),
                &mut res,
                [b0, b1, b2, b3],
            );
        },
        batch.div_ceil(LANES),
        reps,
    );
    let residual = time_call(
        || residual_lanes(simd, black_box(xs), black_box(ps), &mut res),
        batch.div_ceil(LANES),
        reps,
    );
    Some((both / LANES as f64, residual / LANES as f64))
}

/// The linear solver of an iteration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Linear {
    /// faer's simplicial sparse LU, COLAMD (`rodcore::newton::linear`, what `Newton` uses).
    Faer,
    /// The almost-block-diagonal LU (`rodcore::newton::banded`).
    Banded,
}

impl Linear {
    pub fn name(self) -> &'static str {
        match self {
            Linear::Faer => "faer",
            Linear::Banded => "banded",
        }
    }
}

/// Either linear solver behind one interface.
pub enum Solver {
    Faer(Box<LinearSolver>),
    Banded(Box<BandedSolver>),
}

impl Solver {
    /// Analyses the system's pattern.
    pub fn new(linear: Linear, system: &System) -> Result<Solver, String> {
        match linear {
            Linear::Faer => {
                LinearSolver::new(system.unknowns(), system.row_ptr(), system.col_idx())
                    .map(|s| Solver::Faer(Box::new(s)))
                    .map_err(|e| format!("faer analysis failed: {e:?}"))
            }
            Linear::Banded => {
                BandedSolver::new(system.model().layout(), system.row_ptr(), system.col_idx())
                    .map(|s| Solver::Banded(Box::new(s)))
                    .map_err(|e| e.to_string())
            }
        }
    }

    /// Factors; returns the sign of `det J`.
    pub fn factor(&mut self, vals: &[f64]) -> Result<f64, String> {
        match self {
            Solver::Faer(s) => s.factor(vals),
            Solver::Banded(s) => s.factor(vals),
        }
        .map_err(|e| format!("factorisation failed: {e:?}"))
    }

    pub fn solve(&mut self, rhs: &mut [f64]) {
        match self {
            Solver::Faer(s) => s.solve(rhs),
            Solver::Banded(s) => s.solve(rhs),
        }
    }

    /// Residual and Jacobian at `x` into the solver's input: the CSR values for
    /// faer, the panels for the banded LU (assembled straight into them, not
    /// eliminated).
    pub fn assemble(&mut self, system: &mut System, x: &[f64], res: &mut [f64], vals: &mut [f64]) {
        match self {
            Solver::Faer(_) => system.evaluate(x, 1.0, res, Some(vals)),
            Solver::Banded(s) => system.evaluate_into(x, 1.0, res, &mut s.assembly(false)),
        }
    }

    /// Factors what [`Solver::assemble`] wrote.
    pub fn factor_assembled(&mut self, vals: &[f64]) -> Result<f64, String> {
        match self {
            Solver::Faer(s) => s.factor(vals),
            Solver::Banded(s) => s.factor_assembled(),
        }
        .map_err(|e| format!("factorisation failed: {e:?}"))
    }

    /// Residual and Jacobian at `x`, factored, as `Newton` does it: the banded
    /// LU eliminates each window as soon as its element is written.
    pub fn evaluate_factor(
        &mut self,
        system: &mut System,
        x: &[f64],
        res: &mut [f64],
        vals: &mut [f64],
    ) -> Result<f64, String> {
        match self {
            Solver::Faer(s) => {
                system.evaluate(x, 1.0, res, Some(vals));
                s.factor(vals)
            }
            Solver::Banded(s) => {
                let mut sink = s.assembly_forward();
                system.evaluate_into(x, 1.0, res, &mut sink);
                sink.finish()
            }
        }
        .map_err(|e| format!("factorisation failed: {e:?}"))
    }

    /// [`Solver::evaluate_factor`] then [`Solver::step`], as `Newton` runs
    /// them, with the seconds of each part: the kernels and their assembly,
    /// the factorisation (for the banded LU the time spent inside the
    /// elimination that the assembly feeds window by window, measured
    /// around each hand-over, plus its last window), and the step.
    pub fn timed_evaluate_factor_step(
        &mut self,
        system: &mut System,
        x: &[f64],
        res: &mut [f64],
        vals: &mut [f64],
        dx: &mut [f64],
    ) -> Result<(f64, f64, f64), String> {
        let t0 = Instant::now();
        let (kernels, factor) = match self {
            Solver::Faer(s) => {
                system.evaluate(x, 1.0, res, Some(vals));
                let t1 = Instant::now();
                s.factor(vals)
                    .map_err(|e| format!("factorisation failed: {e:?}"))?;
                ((t1 - t0).as_secs_f64(), t1.elapsed().as_secs_f64())
            }
            Solver::Banded(s) => {
                let mut sink = Stopwatch {
                    sink: s.assembly_forward(),
                    inside: 0.0,
                };
                system.evaluate_into(x, 1.0, res, &mut sink);
                let assembled = t0.elapsed().as_secs_f64();
                let Stopwatch { sink, inside } = sink;
                let t1 = Instant::now();
                sink.finish()
                    .map_err(|e| format!("factorisation failed: {e:?}"))?;
                (assembled - inside, inside + t1.elapsed().as_secs_f64())
            }
        };
        let t2 = Instant::now();
        self.step(res, dx);
        Ok((kernels, factor, t2.elapsed().as_secs_f64()))
    }

    /// The Newton step `dx = -J⁻¹ res` after [`Solver::evaluate_factor`] at
    /// `res`, as `Newton` takes it: the banded LU reduced `-res` during the
    /// elimination and only substitutes back.
    pub fn step(&mut self, res: &[f64], dx: &mut [f64]) {
        if let Solver::Banded(s) = self
            && s.solve_forwarded(dx)
        {
            return;
        }
        for (d, r) in dx.iter_mut().zip(res) {
            *d = -r;
        }
        self.solve(dx);
    }
}

/// Passes the assembly on to a sink (the banded elimination) and adds up the
/// seconds spent inside it, so that the interleaved iteration can be split
/// into the kernels' part and the elimination's. The clock is read twice per
/// hand-over (about 20 ns each, against about 2.5 µs of work per element).
struct Stopwatch<S> {
    sink: S,
    inside: f64,
}

impl<S: JacobianSink> JacobianSink for Stopwatch<S> {
    fn end_row(&mut self, row: usize, entries: Range<usize>, vals: &[f64], res: f64) {
        let t = Instant::now();
        self.sink.end_row(row, entries, vals, res);
        self.inside += t.elapsed().as_secs_f64();
    }

    fn element(&mut self, e: usize, block: &[f64; ELEMENT_BLOCK], res: &[f64; NODE_UNKNOWNS]) {
        let t = Instant::now();
        self.sink.element(e, block, res);
        self.inside += t.elapsed().as_secs_f64();
    }

    fn element_destination(&mut self, e: usize) -> Option<&mut [f64; ELEMENT_BLOCK]> {
        self.sink.element_destination(e)
    }

    fn destination_in_cache(&self) -> bool {
        self.sink.destination_in_cache()
    }

    fn element_written(&mut self, e: usize, res: &[f64; NODE_UNKNOWNS]) {
        let t = Instant::now();
        self.sink.element_written(e, res);
        self.inside += t.elapsed().as_secs_f64();
    }
}

/// Seconds of each phase of one Newton iteration.
#[derive(Clone, Copy, Debug, Default, serde::Serialize)]
pub struct Split {
    /// Kernel evaluation and assembly: the residual with the Jacobian, plus the
    /// residual alone at the trial point of the line search (one, a full step).
    pub kernels: f64,
    /// Of `kernels`: the element kernels alone (the same calls into scratch
    /// buffers, no scatter, no scaling, end rows left out); the rest is assembly.
    pub kernel_evaluation: f64,
    /// Numeric factorisation.
    pub factor: f64,
    /// Triangular solves (one right-hand side).
    pub solve: f64,
    /// Symbolic analysis, once per pattern (not part of an iteration).
    pub symbolic: f64,
    /// One whole iteration timed as `Newton` runs it (residual + Jacobian and
    /// factorisation, solve, residual at the full step). For the banded LU the
    /// assembly and the elimination are interleaved window by window, so this
    /// is less than the sum of the phases above, which are timed apart.
    pub newton_iteration: f64,
    /// `newton_iteration` as time on the CPU (see [`thread_cpu_seconds`]).
    pub newton_iteration_cpu: Option<f64>,
    /// The iteration as `Newton` runs it, split from inside: kernel
    /// evaluation and assembly (for the banded LU, the assembly's time
    /// outside the elimination it feeds), plus the residual at the full
    /// step. No copy into a factor store is made, as in `Newton`.
    pub newton_kernels: f64,
    /// The factorisation inside that iteration (banded: the window-by-window
    /// elimination with the step's forward substitution).
    pub newton_factor: f64,
    /// The step inside that iteration (banded: the back substitution).
    pub newton_solve: f64,
}

impl Split {
    /// One iteration as the sum of the phases timed apart: kernels,
    /// factorisation and solve.
    pub fn iteration(&self) -> f64 {
        self.kernels + self.factor + self.solve
    }

    /// Fraction of an iteration spent on kernel evaluation and assembly.
    pub fn kernel_share(&self) -> f64 {
        self.kernels / self.iteration()
    }

    /// [`Split::kernel_share`] of the iteration as `Newton` runs it, split
    /// from inside ([`Split::newton_kernels`]).
    pub fn kernel_share_in_newton(&self) -> f64 {
        self.newton_kernels / (self.newton_kernels + self.newton_factor + self.newton_solve)
    }
}

/// Seconds of the element kernels alone at `x`: for every element term of
/// every element, residual + Jacobian (`add_block`, as the assembly calls it)
/// and then the residual alone, into scratch buffers.
pub fn kernel_evaluation(system: &System, set: &dyn KernelSet, x: &[f64], reps: usize) -> f64 {
    let model = &system.model();
    let layout = model.layout();
    let mut params = Vec::with_capacity(32);
    let mut res = [0.0; NODE_UNKNOWNS];
    let mut dense = [0.0; ELEMENT_INPUTS * NODE_UNKNOWNS];
    let simd = rodcore::kernel::Simd::detect();
    let mut t = Vec::new();
    for _ in 0..reps.max(1) {
        let start = Instant::now();
        for (b, block) in model.blocks().iter().enumerate() {
            let k = set.element(block.term());
            for (i, &e) in block.elements().iter().enumerate() {
                model.element_params(b, i, 1.0, &mut params);
                let o = layout.node_offset(e);
                let Ok(xl) = <&[f64; ELEMENT_INPUTS]>::try_from(&x[o..o + ELEMENT_INPUTS]) else {
                    continue;
                };
                (k.add_block)(simd, xl, &params, &mut res, &mut dense);
                (k.residual)(xl, &params, &mut res);
            }
        }
        t.push(start.elapsed().as_secs_f64());
        black_box((&res, &dense));
    }
    median(&mut t)
}

/// Times the phases of a Newton iteration at state `x`, `reps` times, in the
/// order `Newton` runs them: evaluate residual + Jacobian, factor, solve for
/// the step, evaluate the residual at the full step.
pub fn iteration_split(
    system: &mut System,
    set: &dyn KernelSet,
    x: &[f64],
    linear: Linear,
    reps: usize,
) -> Result<Split, String> {
    let n = system.unknowns();
    let mut symbolic = Vec::new();
    // Large patterns: one analysis is enough (and costs seconds with faer).
    let symbolic_reps = if n > 100_000 { 1 } else { reps.clamp(1, 5) };
    for _ in 0..symbolic_reps {
        let t = Instant::now();
        let s = Solver::new(linear, system)?;
        symbolic.push(t.elapsed().as_secs_f64());
        drop(black_box(s));
    }
    let mut solver = Solver::new(linear, system)?;
    let (mut res, mut trial, mut dx, mut x_try) =
        (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut vals = vec![0.0; system.nnz()];
    let (mut tk, mut tf, mut ts, mut tn) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for _ in 0..reps.max(1) {
        let t0 = Instant::now();
        solver.assemble(system, x, &mut res, &mut vals);
        let t1 = Instant::now();
        solver.factor_assembled(&vals)?;
        let t2 = Instant::now();
        for (d, r) in dx.iter_mut().zip(&res) {
            *d = -r;
        }
        solver.solve(&mut dx);
        let t3 = Instant::now();
        trial_point(x, 1.0, &dx, system.col_scale(), &mut x_try);
        system.evaluate(&x_try, 1.0, &mut trial, None);
        let t4 = Instant::now();
        tk.push((t1 - t0).as_secs_f64() + (t4 - t3).as_secs_f64());
        tf.push((t2 - t1).as_secs_f64());
        ts.push((t3 - t2).as_secs_f64());
        black_box(&trial);
    }
    let mut tc = Vec::new();
    for _ in 0..reps.max(1) {
        let c0 = thread_cpu_seconds();
        let t0 = Instant::now();
        solver.evaluate_factor(system, x, &mut res, &mut vals)?;
        solver.step(&res, &mut dx);
        trial_point(x, 1.0, &dx, system.col_scale(), &mut x_try);
        system.evaluate(&x_try, 1.0, &mut trial, None);
        tn.push(t0.elapsed().as_secs_f64());
        if let (Some(c0), Some(c1)) = (c0, thread_cpu_seconds()) {
            tc.push(c1 - c0);
        }
        black_box(&trial);
    }
    let (mut ik, mut ifa, mut is) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..reps.max(1) {
        let (k, f, st) =
            solver.timed_evaluate_factor_step(system, x, &mut res, &mut vals, &mut dx)?;
        let t0 = Instant::now();
        trial_point(x, 1.0, &dx, system.col_scale(), &mut x_try);
        system.evaluate(&x_try, 1.0, &mut trial, None);
        ik.push(k + t0.elapsed().as_secs_f64());
        ifa.push(f);
        is.push(st);
        black_box(&trial);
    }
    Ok(Split {
        newton_kernels: median(&mut ik),
        newton_factor: median(&mut ifa),
        newton_solve: median(&mut is),
        kernels: median(&mut tk),
        kernel_evaluation: kernel_evaluation(system, set, x, reps),
        factor: median(&mut tf),
        solve: median(&mut ts),
        symbolic: median(&mut symbolic),
        newton_iteration: median(&mut tn),
        newton_iteration_cpu: (!tc.is_empty()).then(|| median(&mut tc)),
    })
}

/// Median wall seconds of one Newton iteration at `x` (full load) as
/// `Newton` runs it with `options` ([`Newton::iteration`]: residual and
/// Jacobian, factorisation, step, the residual at the full step), after one
/// untimed iteration; the median time on the CPU of the calling thread (see
/// [`thread_cpu_seconds`]; with two threads, the caller's half and the
/// serial parts, not the helper's half); and the threads of its two-sided
/// elimination (`None`: top-down).
pub fn newton_iteration_seconds(
    system: &mut System,
    x: &[f64],
    options: rodcore::newton::Options,
    reps: usize,
) -> Result<(f64, Option<f64>, Option<usize>), String> {
    let mut newton = Newton::new(system, options).map_err(|e| e.to_string())?;
    let threads = newton.elimination_threads();
    newton
        .iteration(x, 1.0)
        .map_err(|e| format!("factorisation failed: {e:?}"))?;
    let (mut t, mut c) = (Vec::new(), Vec::new());
    for _ in 0..reps.max(1) {
        let c0 = thread_cpu_seconds();
        let t0 = Instant::now();
        let r = newton.iteration(x, 1.0);
        t.push(t0.elapsed().as_secs_f64());
        if let (Some(c0), Some(c1)) = (c0, thread_cpu_seconds()) {
            c.push(c1 - c0);
        }
        black_box(r.map_err(|e| format!("factorisation failed: {e:?}"))?);
    }
    Ok((
        median(&mut t),
        (!c.is_empty()).then(|| median(&mut c)),
        threads,
    ))
}

/// The converged state of a scene.
pub fn converge(scene: &Scene, set: &dyn KernelSet) -> Result<Vec<f64>, SolveError> {
    solve_from(scene.model.clone(), set, scene.options, &scene.start).map(|s| s.x)
}

/// Median seconds of a full solve of the scene with `Newton` (analysis
/// included), and the Newton iterations it took.
pub fn solve_seconds(
    scene: &Scene,
    set: &dyn KernelSet,
    reps: usize,
) -> Result<(f64, usize), SolveError> {
    let mut t = Vec::new();
    let mut iterations = 0;
    for _ in 0..reps.max(1) {
        let start = Instant::now();
        let mut system = System::new(scene.model.clone(), set);
        let mut newton = Newton::new(&mut system, scene.options)?;
        let (_, report) = newton.solve(&scene.start)?;
        t.push(start.elapsed().as_secs_f64());
        iterations = report.iterations.len();
    }
    Ok((median(&mut t), iterations))
}

/// A warm-started sweep of the landing-string proxy's bottom offset: `count`
/// solves, each from the previous solution, one `Newton` (so one symbolic
/// analysis) for all. Returns solves per second and Newton iterations in all.
pub fn sweep(
    elements: usize,
    set: &dyn KernelSet,
    count: usize,
) -> Result<(f64, usize), SolveError> {
    let scene = super::scenes::landing_string(elements, super::scenes::LANDING_OFFSET);
    let x0 = converge(&scene, set)?;
    // The points' models are built before the clock starts, as `spanrod sweep`
    // builds its scenes before solving; each point then gives the live solver
    // its model (`Newton::set_model` derives the system's values again).
    let models = (0..count)
        .map(|i| {
            let offset = super::scenes::LANDING_OFFSET + 0.1 * (i + 1) as f64;
            super::scenes::landing_string(elements, offset).model
        })
        .collect::<Vec<_>>();
    let mut system = System::new(scene.model.clone(), set);
    let mut newton = Newton::new(&mut system, rodcore::solution::direct())?;
    let mut x = x0;
    let mut iterations = 0;
    let start = Instant::now();
    for model in models {
        newton
            .set_model(model)
            .expect("the proxy's offsets change values only");
        let (next, report) = newton.solve(&x)?;
        iterations += report.iterations.len();
        x = next;
    }
    Ok((count as f64 / start.elapsed().as_secs_f64(), iterations))
}

/// Median seconds of a plain Newton solve (full steps, no line search, at full
/// load) of a scene that converges that way from its start (the helix from its
/// exact field), with either linear solver and the same driver (the
/// evaluation and factorisation of each as `Newton` runs them), analysis
/// included; and the iterations it took.
pub fn direct_solve_seconds(
    scene: &Scene,
    set: &dyn KernelSet,
    linear: Linear,
    reps: usize,
) -> Result<(f64, usize), String> {
    let mut t = Vec::new();
    let mut iterations = 0;
    for _ in 0..reps.max(1) {
        let start = Instant::now();
        let mut system = System::new(scene.model.clone(), set);
        let n = system.unknowns();
        let mut solver = Solver::new(linear, &system)?;
        let mut x = scene.start.clone();
        let (mut res, mut dx, mut vals) = (vec![0.0; n], vec![0.0; n], vec![0.0; system.nnz()]);
        let mut converged = false;
        for it in 0..=scene.options.max_iterations() {
            let factored = solver.evaluate_factor(&mut system, &x, &mut res, &mut vals);
            let norm = res.iter().fold(0.0f64, |m, r| m.max(r.abs()));
            if !norm.is_finite() {
                return Err(format!("{}: non-finite residual", scene.name));
            }
            if norm <= scene.options.tolerance() {
                iterations = it;
                converged = true;
                break;
            }
            factored?;
            solver.step(&res, &mut dx);
            for i in 0..n {
                x[i] += dx[i] * system.col_scale()[i];
            }
        }
        if !converged {
            return Err(format!("{}: plain Newton did not converge", scene.name));
        }
        t.push(start.elapsed().as_secs_f64());
        black_box(&x);
    }
    Ok((median(&mut t), iterations))
}

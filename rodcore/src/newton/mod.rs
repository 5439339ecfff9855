//! The damped Newton solver and the load path.
//!
//! By default the load path is followed from the start state (loads and
//! prescribed values ramped from their start values): that is the equilibrium a
//! real rod reaches, whereas a direct solve at full load can land on an unstable
//! branch. Each load step is a damped Newton solve with a backtracking line search
//! on the scaled residual; steps adapt (halved on failure, grown when Newton is
//! quick); the critical points the path crosses are located and classified
//! and counted into the answer's [`Stability`] (`docs/solver.md`). The same
//! solver runs with any [`KernelSet`](crate::kernel::KernelSet).

mod active_set;
pub mod banded;
mod branch;
mod continuation;
pub use active_set::ACTIVE_SET_WINDOW;
use active_set::ActiveSetWatch;
pub use continuation::{
    FOLLOWED_MAX_STEP, HALF_WAVE_RESOLUTION, NATURAL_TURN_COS, QUICK_STEP_ITERATIONS, SURVEY_NEAR,
};
mod factor;
pub mod linear;
mod options;
pub mod report;
pub mod sector;
pub mod worker;

use crate::assembly::{Part, Scratch, System};
use crate::error::StructureChange;
use crate::model::Model;
use factor::{CsrValues, Halves, Linear, analyse};
use linear::LinearError;
pub use options::{Branch, Elimination, LinearChoice, Options, Strategy};
pub use report::{
    Attempt, BranchSwitch, CriticalKind, Crossing, Iteration, LOCATE_TOLERANCE, Progress,
    SignChange, SolveError, SolveReport, Stability, StopReason, Switching, Undetermined,
};
use sector::SectorPlan;
use std::time::Instant;
use worker::Worker;

/// A Newton run at one load factor that ended without converging while
/// contact rows still switched ([`Newton::newton`]).
struct Unsettled {
    /// The run's load factor.
    lambda: f64,
    /// The nodes whose rows switched in its last iterations.
    nodes: Vec<Switching>,
    /// The iterations the solve's report held when the run ended: the
    /// failure a solve returns is this run's only if none came after.
    iterations: usize,
}

/// Below this many elements [`Elimination::Auto`] stays top-down: handing
/// work to the second thread costs a few microseconds, a whole iteration of
/// a short rod not much more.
pub const TWO_SIDED_MIN_ELEMENTS: usize = 256;

/// Where the state is looked at for an axisymmetric one
/// ([`sector`]): the solver's `guess`, or another buffer.
enum At<'a> {
    Guess,
    State(&'a [f64]),
}

fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(
        0.0f64,
        |m, x| if x.is_nan() { f64::NAN } else { m.max(x.abs()) },
    )
}

/// `out = x + (factor · dx) · col_scale`, entry by entry: the trial point of
/// a scaled step. One pass over zipped slices, so the loop has no bounds
/// checks and vectorises (indexing through `self` reloaded every length in
/// every pass: about 1 % of the landing string's iteration). `factor = 1`
/// gives the same bits as `x + dx · col_scale`.
pub fn trial_point(x: &[f64], factor: f64, dx: &[f64], col_scale: &[f64], out: &mut [f64]) {
    for (((o, x), d), s) in out.iter_mut().zip(x).zip(dx).zip(col_scale) {
        *o = x + factor * d * s;
    }
}

fn two_norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The crossing seen between two converged points: a sign change of `det J`,
/// or else a pair of eigenvalues that passed through it together, which the
/// lateral sector's determinant sees on an axisymmetric path ([`sector`]).
fn crossing(sign: f64, sign_now: f64, eigen_crossed: bool) -> Option<Crossing> {
    if sign_now != sign {
        Some(Crossing::Determinant)
    } else if eigen_crossed {
        Some(Crossing::PairedEigenvalues)
    } else {
        None
    }
}

/// The solver's [`SectorPlan`], derived from the model on first use
/// ([`Newton::eigen_crossed`]) and dropped with the model it was derived
/// from ([`Newton::set_model`]).
enum Sector {
    NotDerived,
    /// `None`: the model cannot have an axisymmetric state.
    Derived(Option<Box<SectorPlan>>),
}

enum Fail {
    TurnedBack,
    Singular,
    NotConverged,
    /// A load step from the last point's state whose residual ran away
    /// ([`GiveUp::Diverged`]): to a caller, not converged.
    Diverged,
    NonFinite,
    /// The continuation took `MAX_CONTINUATION_STEPS` steps without reaching
    /// full load; every point it reached had converged.
    StepLimit,
}

/// The factor by which `Newton::along_smoothing` lowers the smoothing
/// from one level to the next.
pub const SMOOTHING_REDUCTION: f64 = 10.0;

/// The smallest smoothing `Newton::along_smoothing` tries, relative to
/// the model's largest (`Model::contact_smoothing`).
pub const SMOOTHING_FLOOR: f64 = 1e-14;

/// The line-search factor at which a load step's corrector from a secant
/// predictor gives up (`Newton::load_path`): a Newton step cut this far is
/// not in the corrector's region of fast convergence.
pub const STEP_DAMPING_FLOOR: f64 = 1.0 / 8.0;

/// The growth of the scaled residual, over its value where the run began,
/// at which a load step from the last point's state (no predictor) gives
/// up (`Newton::load_path`). Such a step's line search takes its smallest
/// step when no step reduces the residual, since near a fold the residual
/// may have to rise before it falls; a rise to a thousand times the start
/// has been seen on runs that then converged (a slack mooring line's first
/// step, from the unloaded elastica to the hanging line), while a run
/// whose residual grew a million-fold had left the start's basin and
/// spent the rest of its iterations without converging. The cut step
/// ([`DIVERGED_STEP_CUT`]) is cheaper.
pub const DIVERGED_RESIDUAL_GROWTH: f64 = 1e6;

/// When a running Newton run gives up before its iteration budget is
/// spent (`Newton::load_path` sets it around one run).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum GiveUp {
    /// Runs its whole budget: start solves, corrections, branch switches,
    /// and every run on a model with contact smoothing (whose levels each
    /// take a Newton solve).
    Never,
    /// A load step's corrector from a secant predictor: at the
    /// first iteration whose line search cuts the step to
    /// [`STEP_DAMPING_FLOOR`] or less.
    Damped,
    /// A load step from the last point's state: at the first iteration
    /// whose residual has grown beyond [`DIVERGED_RESIDUAL_GROWTH`] times
    /// the run's first ([`Fail::Diverged`]; the step is then cut by
    /// [`DIVERGED_STEP_CUT`]).
    Diverged,
}

/// The factor by which the load path cuts a step given up as diverged
/// (`GiveUp::Diverged`), where a failed step is otherwise halved: a
/// residual that ran away a million-fold says the step reached far beyond
/// the start's basin, not just past its edge, and the halved step's attempt
/// often fails as well, after more iterations (on the slack mooring line,
/// `docs/solver.md`, a halved step stalled for all its 25).
pub const DIVERGED_STEP_CUT: f64 = 0.25;

/// Full Newton steps a run on contact rows takes without a sufficient
/// decrease of the residual below its best iterate's before it goes back
/// to that iterate and backtracks from it (`Newton::newton_rows`, the
/// watchdog). The rows are piecewise smooth: a step that changes the
/// active set is the right one even where the residual rises on the way
/// (semi-smooth Newton's full steps settle the branches; the backtracking
/// line search, which sees only the rise, cuts them to a few per cent).
/// A fairlead moved 10 m from a converged mooring line on a rigid seabed
/// (`examples/mooring_seabed.toml`) went from 52 damped iterations without
/// converging to 7 full ones, its residual rising two thousandfold for two
/// of them.
pub const WATCHDOG_STEPS: usize = 5;

/// Continuation steps of one load path before it is given up
/// ([`SolveError::StepLimit`]).
pub const MAX_CONTINUATION_STEPS: usize = 400;

/// A Newton solver bound to one assembled system: the pattern is analysed once
/// and the buffers are reused by every iteration and every later solve.
pub struct Newton<'s, 'k> {
    pub(crate) system: &'s mut System<'k>,
    linear: Linear,
    res: Vec<f64>,
    trial: Vec<f64>,
    vals: CsrValues,
    dx: Vec<f64>,
    x_try: Vec<f64>,
    /// The best iterate of the running Newton run and its residual, where a
    /// run on contact rows goes back to when its full steps do not pay
    /// ([`WATCHDOG_STEPS`]).
    x_best: Vec<f64>,
    res_best: Vec<f64>,
    /// Continuation buffers: the previous converged point, the predictor, the
    /// unit secant (scaled unknowns), and the bordered solves' right-hand sides.
    x_prev: Vec<f64>,
    guess: Vec<f64>,
    tangent: Vec<f64>,
    d_lambda: Vec<f64>,
    /// The blocks of the lateral sector, when the model can have an
    /// axisymmetric state (every section with `A = B`, [`SectorPlan::new`]),
    /// where bending modes cross zero in pairs; derived the first time a
    /// load path with stability tracking looks at a state, so that a solve
    /// that never looks (plain Newton, tracking off) does not pay for it.
    sector: Sector,
    /// The state at the upper end of a bracket being refined
    /// (`Newton::locate`).
    bracket: Vec<f64>,
    /// The two-sided elimination's second thread and scratch, when it runs.
    halves: Option<Halves>,
    /// On a branch switched onto at a repeated eigenvalue: the eigenvector
    /// of `J`'s neutral eigenvalue (the rotation of the buckled shape about
    /// the symmetry axis), followed by inverse iteration
    /// (`Newton::without_neutral`).
    neutral: Option<Vec<f64>>,
    pub(crate) options: Options,
    /// Called after each iteration ([`Newton::observe`]); it sees copies, never
    /// the solver's state.
    observer: Option<&'s dyn Fn(&Progress)>,
    /// Iterations this solver has run since it was built (or since
    /// [`Newton::set_iterations_done`]): what the observer is told.
    done: usize,
    /// The last iterates of the running Newton run, on a model with
    /// contact rows ([`active_set`]).
    watch: ActiveSetWatch,
    /// The latest [`Newton::newton`] run, when it did not converge with
    /// contact rows still switching: what [`SolveError::ContactUnsettled`]
    /// is made of. `None` when the latest run converged or failed
    /// otherwise.
    unsettled: Option<Unsettled>,
    /// The latest Newton run on the rows ([`Newton::newton_rows`]) converged
    /// at an iterate it had just evaluated and factored: the factors in use
    /// are the Jacobian's at its solution and `res` is its residual there.
    /// Cleared when a run starts; read right after the run that set it.
    factors_at_solution: bool,
    /// When the running Newton run gives up early ([`GiveUp`]). Set around
    /// one run of a load step, [`GiveUp::Never`] otherwise.
    give_up: GiveUp,
}

impl<'s, 'k> Newton<'s, 'k> {
    /// A solver for `system` with `options`: analyses the Jacobian pattern once
    /// (block-banded LU, or faer's sparse LU); an error when the pattern cannot be
    /// analysed.
    pub fn new(system: &'s mut System<'k>, options: Options) -> Result<Self, SolveError> {
        let n = system.unknowns();
        let (linear, halves) = analyse(system, &options)?;
        let nnz = system.nnz();
        let watch = ActiveSetWatch::new(system);
        Ok(Newton {
            watch,
            unsettled: None,
            factors_at_solution: false,
            give_up: GiveUp::Never,
            sector: Sector::NotDerived,
            system,
            linear,
            res: vec![0.0; n],
            trial: vec![0.0; n],
            vals: CsrValues::new(nnz),
            dx: vec![0.0; n],
            x_try: vec![0.0; n],
            x_best: vec![0.0; n],
            res_best: vec![0.0; n],
            x_prev: vec![0.0; n],
            guess: vec![0.0; n],
            tangent: vec![0.0; n],
            d_lambda: vec![0.0; n],
            bracket: vec![0.0; n],
            halves,
            neutral: None,
            options,
            observer: None,
            done: 0,
        })
    }

    /// Calls `observer` after every Newton iteration of every later solve with
    /// the iteration's load fraction, the iterations run so far
    /// ([`Newton::iterations_done`]) and its scaled residual. The observer
    /// cannot reach the solver: the solve computes what it computes without one.
    pub fn observe(&mut self, observer: &'s dyn Fn(&Progress)) {
        self.observer = Some(observer);
    }

    /// Newton iterations this solver has run, over all its solves (the
    /// discarded ones included).
    pub fn iterations_done(&self) -> usize {
        self.done
    }

    /// Sets the count [`Newton::iterations_done`] continues from (a caller
    /// tallying several solvers' work).
    pub fn set_iterations_done(&mut self, done: usize) {
        self.done = done;
    }

    /// Records one iteration in `report` and tells the observer.
    fn record(&mut self, report: &mut SolveReport, it: Iteration) {
        report.iterations.push(it);
        self.done += 1;
        if let Some(observer) = self.observer {
            observer(&Progress {
                lambda: it.lambda,
                iterations: self.done,
                residual: it.residual,
            });
        }
    }

    /// The assembled system the solver works on.
    pub fn system(&self) -> &System<'k> {
        self.system
    }

    /// The model the solver works on.
    pub fn model(&self) -> &Model {
        self.system.model()
    }

    /// The solver's settings.
    pub fn options(&self) -> &Options {
        &self.options
    }

    /// Gives the live solver a new model of the same structure (other loads,
    /// stiffnesses, end values or effect parameters). Everything cached from
    /// the model is derived again ([`System::set_model`], and the solver's own
    /// per-model choices), and the pattern's analysis is kept; afterwards the
    /// solver computes what a new solver built from `model` computes. A model
    /// of another structure is refused ([`StructureChange`]) and the solver
    /// keeps its model.
    pub fn set_model(&mut self, model: Model) -> Result<(), StructureChange> {
        self.system.set_model(model)?;
        self.sector = Sector::NotDerived;
        if let Some(h) = self.halves.as_mut() {
            h.scratch = [self.system.scratch(), self.system.scratch()];
        }
        Ok(())
    }

    /// Replaces the solver's settings. Settings that choose the factorisation
    /// (`linear`, `elimination`, `threads`) analyse the pattern again when they
    /// change, as [`Newton::new`] does.
    pub fn set_options(&mut self, options: Options) -> Result<(), SolveError> {
        let same_analysis = options.linear == self.options.linear
            && options.elimination == self.options.elimination
            && options.threads.min(2) == self.options.threads.min(2);
        if !same_analysis {
            (self.linear, self.halves) = analyse(self.system, &options)?;
        }
        self.options = options;
        Ok(())
    }

    /// Whether the two-sided elimination runs, and on how many threads.
    pub fn elimination_threads(&self) -> Option<usize> {
        self.halves
            .as_ref()
            .map(|h| if h.worker.is_some() { 2 } else { 1 })
    }

    /// One Newton iteration at `x` and `lambda` as [`Newton`] runs it
    /// (residual and Jacobian, factorisation, step, the line search's first
    /// trial: the residual at the full step), leaving `x` as it is; for
    /// benchmarks and tests. Returns the 2-norm of the trial residual; the
    /// step is [`Newton::last_step`].
    pub fn iteration(&mut self, x: &[f64], lambda: f64) -> Result<f64, LinearError> {
        self.linear.evaluate_factor(
            self.system,
            x,
            lambda,
            &mut self.res,
            &mut self.vals,
            &mut self.halves,
        )?;
        self.linear.step(&self.res, &mut self.dx, &self.halves);
        trial_point(x, 1.0, &self.dx, &self.system.col_scale, &mut self.x_try);
        self.trial_residual(lambda);
        Ok(two_norm(&self.trial))
    }

    /// The residual and Jacobian at `x` and `lambda`, factored, as a Newton
    /// iteration begins (and as a solve from a converged state checks it);
    /// for benchmarks, which time what a solve spends beyond its
    /// iterations. Returns the infinity norm of the scaled residual.
    pub fn factor_at(&mut self, x: &[f64], lambda: f64) -> Result<f64, LinearError> {
        self.linear.evaluate_factor(
            self.system,
            x,
            lambda,
            &mut self.res,
            &mut self.vals,
            &mut self.halves,
        )?;
        Ok(inf_norm(&self.res))
    }

    /// The scaled step of the last [`Newton::iteration`] (or Newton iteration).
    pub fn last_step(&self) -> &[f64] {
        &self.dx
    }

    /// The residual at `x_try` into `trial`: by halves on two threads when
    /// the two-sided elimination runs (the same numbers as one evaluation).
    fn trial_residual(&mut self, lambda: f64) {
        let from = match (&self.linear, &self.halves) {
            (Linear::Banded(b, _), Some(_)) => b.two_sided_split(),
            _ => None,
        };
        let (Some(from), Some(h)) = (from, self.halves.as_mut()) else {
            self.system
                .evaluate(&self.x_try, lambda, &mut self.trial, None);
            return;
        };
        self.system.count_part_evaluations();
        let sys: &System = self.system;
        let x = &self.x_try;
        let (top, bottom) = self.trial.split_at_mut(sys.part_row(from));
        let [s0, s1] = &mut h.scratch;
        Halves::join(
            &h.worker,
            || {
                let part = Part::Top { elements: from };
                sys.evaluate_part::<banded::Assembly>(s0, x, lambda, part, top, None)
            },
            || {
                let part = Part::Bottom { from };
                sys.evaluate_part::<banded::Assembly>(s1, x, lambda, part, bottom, None)
            },
        );
    }

    /// Newton at fixed `lambda`; returns the sign of `det J` at the solution
    /// (from the last factorisation: when the residual measured after a step is
    /// within tolerance, the point is not factored again). On a model with
    /// seabed contact, when Newton on the rows at `lambda` does not converge,
    /// it follows the smoothing down to the rows' from the same start
    /// ([`Newton::along_smoothing`]).
    fn newton(
        &mut self,
        x: &mut [f64],
        lambda: f64,
        report: &mut SolveReport,
    ) -> Result<f64, Fail> {
        self.unsettled = None;
        let result = self.newton_smoothed(x, lambda, report);
        // The switches seen in this run (plain, or a level of the
        // smoothing) are its diagnosis only if it failed to converge.
        match (&result, self.unsettled.as_mut()) {
            (Err(Fail::NotConverged), Some(u)) => u.iterations = report.iterations.len(),
            _ => self.unsettled = None,
        }
        result
    }

    /// [`Newton::newton`]'s run: plain Newton on the rows at `lambda`,
    /// then along the smoothing where that fails on a model with contact.
    fn newton_smoothed(
        &mut self,
        x: &mut [f64],
        lambda: f64,
        report: &mut SolveReport,
    ) -> Result<f64, Fail> {
        let mu0 = self.system.model.contact_smoothing();
        if mu0 <= 0.0 {
            return self.newton_rows(x, lambda, report);
        }
        let start = x.to_vec();
        match self.newton_rows(x, lambda, report) {
            Err(Fail::NotConverged | Fail::Singular) => {}
            done => return done,
        }
        x.copy_from_slice(&start);
        let followed = self.along_smoothing(x, lambda, mu0, report);
        self.system.smoothing_override = None;
        followed
    }

    /// Newton at load factor `lambda` along the smoothing of the contact
    /// rows: from `mu0` (N, the model's largest) down by
    /// [`SMOOTHING_REDUCTION`] per level, each level solved from the last,
    /// to the rows' own smoothing at `lambda` (`target`, [`System::path_mu`]).
    /// Where `target > 0` (inside a smoothed load path) the last solve is
    /// on the path's rows themselves. Where `target = 0` (at full load, or
    /// on a rigid path) the rows are the exact complementarity conditions
    /// and the levels go on until a level's root solves them to the
    /// tolerance: at a root of the rows smoothed by `mu` each exact row is
    /// within `mu` of zero, so the smoothing steers the iterates and is not
    /// in the equations accepted. Semi-smooth Newton on nearly exact rows
    /// cycles where many nodes have both gap and force near zero (a
    /// grounded run's alternating mode, `docs/contact.md`) or where a lift
    /// moves the touchdown by many nodes at once, switching branches from
    /// iteration to iteration; the smoothed rows have no branch. Fails when
    /// a level does not converge or `mu` falls below `mu0` times
    /// [`SMOOTHING_FLOOR`].
    fn along_smoothing(
        &mut self,
        x: &mut [f64],
        lambda: f64,
        mu0: f64,
        report: &mut SolveReport,
    ) -> Result<f64, Fail> {
        let target = self.system.path_mu(lambda);
        let mut mu = mu0;
        while mu > target && mu >= mu0 * SMOOTHING_FLOOR {
            self.system.smoothing_override = Some(mu);
            self.newton_rows(x, lambda, report)?;
            self.system.smoothing_override = None;
            if target == 0.0
                && let Some(sign) = self.solves_rows(x, lambda, report)
            {
                return Ok(sign);
            }
            mu /= SMOOTHING_REDUCTION;
        }
        if target > 0.0 {
            return self.newton_rows(x, lambda, report);
        }
        Err(Fail::NotConverged)
    }

    /// The sign of `det J` at `x` when the rows there (at load factor
    /// `lambda`) are within the tolerance of [`Newton::newton_rows`] and
    /// balanced; the check recorded as a converged iteration. `None` when
    /// they are not (or the Jacobian is singular).
    fn solves_rows(&mut self, x: &[f64], lambda: f64, report: &mut SolveReport) -> Option<f64> {
        let tol = if lambda < 1.0 {
            self.path_tolerance()
        } else {
            self.options.tolerance
        };
        let factored = self.linear.evaluate_factor(
            self.system,
            x,
            lambda,
            &mut self.res,
            &mut self.vals,
            &mut self.halves,
        );
        let norm = inf_norm(&self.res);
        report.residual = norm;
        let s = factored.ok()?;
        if !(self.meets(x, &self.res, norm, tol) && self.balanced(x, &self.res, lambda)) {
            return None;
        }
        self.record(report, Iteration::converged(lambda, norm));
        Some(self.without_neutral(s))
    }

    /// Newton at fixed `lambda` on the rows as the system evaluates them;
    /// returns the sign of `det J` at the solution ([`Newton::newton`]).
    fn newton_rows(
        &mut self,
        x: &mut [f64],
        lambda: f64,
        report: &mut SolveReport,
    ) -> Result<f64, Fail> {
        let tol = if lambda < 1.0 {
            self.path_tolerance()
        } else {
            self.options.tolerance
        };
        // One record per iteration: reserved here, so the loop does not allocate.
        report.iterations.reserve(self.options.max_iterations + 1);
        self.watch.clear();
        self.factors_at_solution = false;
        let mut sign = None;
        // The residual where the run began ([`GiveUp::Diverged`]).
        let mut first = f64::INFINITY;
        // The watchdog ([`WATCHDOG_STEPS`]): on contact rows, in plain
        // Newton from a caller's state (a warm start), full steps are taken where backtracking
        // would cut them, for up to that many iterations; the run goes back
        // to its best iterate (`x_best`, its scaled residual's 2-norm
        // `best`) when none of them has decreased the residual sufficiently
        // below it, when the residual has run away (non-finite, or grown by
        // [`DIVERGED_RESIDUAL_GROWTH`] over the best) or the Jacobian is
        // singular on the way, and backtracks from there for the rest of the
        // run (`spent`): one excursion per run, so that a run whose full
        // steps do not pay loses at most [`WATCHDOG_STEPS`] iterations.
        let watchdog =
            self.system.model.surface().is_some() && self.options.strategy == Strategy::Direct;
        let mut best = f64::INFINITY;
        let mut excursion = 0usize;
        let mut spent = false;
        for k in 0..=self.options.max_iterations {
            if watchdog && k > 0 {
                let r = two_norm(&self.res);
                if r.is_finite() && r <= (1.0 - 1e-4) * best {
                    excursion = 0;
                } else if excursion >= WATCHDOG_STEPS
                    || !r.is_finite()
                    || r > DIVERGED_RESIDUAL_GROWTH * best
                {
                    x.copy_from_slice(&self.x_best);
                    self.res.copy_from_slice(&self.res_best);
                    excursion = 0;
                    spent = true;
                }
            }
            self.watch.push(x);
            if k > 0 {
                // The line search left the residual at the new x in `res`.
                let norm = inf_norm(&self.res);
                report.residual = norm;
                if !norm.is_finite() {
                    return Err(Fail::NonFinite);
                }
                if self.give_up == GiveUp::Diverged && norm > DIVERGED_RESIDUAL_GROWTH * first {
                    return Err(Fail::Diverged);
                }
                if let Some(s) = sign
                    && self.meets(x, &self.res, norm, tol)
                    && self.balanced(x, &self.res, lambda)
                {
                    self.record(report, Iteration::converged(lambda, norm));
                    return Ok(self.without_neutral(s));
                }
            }
            let factored = self.linear.evaluate_factor(
                self.system,
                x,
                lambda,
                &mut self.res,
                &mut self.vals,
                &mut self.halves,
            );
            let norm = inf_norm(&self.res);
            report.residual = norm;
            if !norm.is_finite() {
                return Err(Fail::NonFinite);
            }
            if k == 0 {
                first = norm;
            }
            let s = match factored {
                Ok(s) => s,
                Err(LinearError::Singular { .. }) | Err(LinearError::Failed) if excursion > 0 => {
                    // The excursion reached a singular Jacobian: back to
                    // its best iterate, whose factors were regular.
                    self.record(
                        report,
                        Iteration {
                            lambda,
                            residual: norm,
                            step: f64::NAN,
                            damping: 0.0,
                        },
                    );
                    x.copy_from_slice(&self.x_best);
                    self.res.copy_from_slice(&self.res_best);
                    excursion = 0;
                    spent = true;
                    continue;
                }
                Err(LinearError::Singular { .. }) | Err(LinearError::Failed) => {
                    self.record(
                        report,
                        Iteration {
                            lambda,
                            residual: norm,
                            step: f64::NAN,
                            damping: 0.0,
                        },
                    );
                    return Err(Fail::Singular);
                }
            };
            sign = Some(s);
            if self.meets(x, &self.res, norm, tol) && self.balanced(x, &self.res, lambda) {
                self.record(report, Iteration::converged(lambda, norm));
                self.factors_at_solution = true;
                return Ok(self.without_neutral(s));
            }
            self.linear.step(&self.res, &mut self.dx, &self.halves);
            let step = inf_norm(&self.dx);
            if !step.is_finite() {
                return Err(Fail::Singular);
            }
            // Backtracking on the scaled residual's 2-norm.
            let r0 = two_norm(&self.res);
            if watchdog && excursion == 0 {
                best = r0;
                self.x_best.copy_from_slice(x);
                self.res_best.copy_from_slice(&self.res);
            }
            let mut alpha = 1.0;
            loop {
                trial_point(x, alpha, &self.dx, &self.system.col_scale, &mut self.x_try);
                self.trial_residual(lambda);
                let r1 = two_norm(&self.trial);
                if r1.is_finite() && r1 <= (1.0 - 1e-4 * alpha) * r0 {
                    break;
                }
                if watchdog && !spent && alpha == 1.0 && r1.is_finite() {
                    excursion += 1;
                    break;
                }
                alpha *= 0.5;
                if alpha < 1.0 / 256.0 {
                    // Take the smallest step anyway: near a fold the residual may
                    // have to rise before it falls.
                    break;
                }
            }
            self.record(
                report,
                Iteration {
                    lambda,
                    residual: norm,
                    step,
                    damping: alpha,
                },
            );
            if self.give_up == GiveUp::Damped && alpha <= STEP_DAMPING_FLOOR {
                // A predictor this far from the path's point (or beyond a
                // fold, where the natural step has no solution) costs the
                // step's whole budget in damped steps that do not converge:
                // a shorter step is cheaper.
                return Err(Fail::NotConverged);
            }
            x.copy_from_slice(&self.x_try);
            std::mem::swap(&mut self.res, &mut self.trial);
        }
        // The last iterate, after the last step, is one the branches are
        // decided at too.
        self.watch.push(x);
        if excursion > 0 {
            // A run that ends in a watchdog's excursion leaves its best
            // iterate, as a run that backtracks does.
            x.copy_from_slice(&self.x_best);
            self.res.copy_from_slice(&self.res_best);
        }
        let nodes = self.watch.switching(self.system, lambda);
        if !nodes.is_empty() {
            self.unsettled = Some(Unsettled {
                lambda,
                nodes,
                iterations: report.iterations.len(),
            });
        }
        Err(Fail::NotConverged)
    }

    /// `e` as [`SolveError::ContactUnsettled`] when it is a
    /// [`SolveError::NotConverged`] whose last Newton run (no iteration
    /// after it in the report) ended with contact rows switching.
    fn name_unsettled(&mut self, e: SolveError) -> SolveError {
        match (e, self.unsettled.take()) {
            (SolveError::NotConverged { lambda, report }, Some(u))
                if u.iterations == report.iterations.len() =>
            {
                SolveError::ContactUnsettled {
                    lambda,
                    at: u.lambda,
                    nodes: u.nodes,
                    window: ACTIVE_SET_WINDOW,
                    report,
                }
            }
            (e, _) => e,
        }
    }

    /// The sign of `det J` at the state `x` and load factor `lambda`, from
    /// a factorisation there (without the neutral eigenvalue of a branch
    /// that has one). Assembled and factored as a Newton iteration is (the
    /// banded solver's panels, not the CSR values it never reads: a survey
    /// of the load path factors at many states).
    fn sign_at(&mut self, x: &[f64], lambda: f64) -> Result<f64, Fail> {
        match self.linear.evaluate_factor(
            self.system,
            x,
            lambda,
            &mut self.res,
            &mut self.vals,
            &mut self.halves,
        ) {
            Ok(s) => Ok(self.without_neutral(s)),
            Err(_) => Err(Fail::Singular),
        }
    }

    /// The first half of the convergence test: every row of the scaled
    /// residual `res` (inf-norm `norm`) at state `x` is within `tol`, or,
    /// in a soil contact's force and moment rows, within the rounding of
    /// the soil's force there ([`Newton::soil_rounding`]) where that is
    /// larger. The soil's force `k (h/2) max(0, -g)` at a node changes by
    /// `k (h/2) ulp(z)` when the node moves by one unit in the last place,
    /// so with a soil far stiffer than the loads' scale no state reaches a
    /// smaller residual in those rows (a mooring line on `k = 1e8 N/m²`
    /// stalled at a scaled residual of 2.6e-10, on `1e9` at 2.6e-9, against
    /// a tolerance of 1e-10). Without soil, `norm <= tol`.
    fn meets(&self, x: &[f64], res: &[f64], norm: f64, tol: f64) -> bool {
        if norm <= tol {
            return true;
        }
        let model = &self.system.model;
        let Some((surface, k)) = model.surface().and_then(|s| s.stiffness().map(|k| (s, k))) else {
            return false;
        };
        if !norm.is_finite() {
            return false;
        }
        let layout = model.layout;
        let scale = &self.system.row_scale;
        // Each row above `tol` must be a soil row within its rounding.
        res.iter().enumerate().all(|(i, r)| {
            if r.abs() <= tol {
                return true;
            }
            let Some((e, j)) = layout
                .element_of_row(i)
                .filter(|&(e, j)| (8..14).contains(&j) && model.has_contact(e))
            else {
                return false;
            };
            let (force, moment) = self.soil_rounding(surface, x, e, k);
            let limit = if j < 11 { force } else { moment } / scale[i];
            r.abs() <= limit
        })
    }

    /// The rounding (N, N m) of the soil's force on element `e` of
    /// `surface`, of stiffness `k`, at state `x`, in its force rows and its
    /// moment rows: each node's `k (h/2) max(0, -g)` with `g` resolved to
    /// `4 ε (|r|∞ + |z - g|)` (`z - g` the surface's height under the node
    /// where it is horizontal, the size of the gap's other term), summed
    /// over the element's two nodes; in the moment rows times half the
    /// chord's length (the force's arm about the midpoint).
    fn soil_rounding(
        &self,
        surface: &crate::contact::Surface,
        x: &[f64],
        e: usize,
        k: f64,
    ) -> (f64, f64) {
        let model = &self.system.model;
        let layout = model.layout;
        let h = model.rod.element_length(e);
        let node = |i: usize| {
            let o = layout.node_offset(i);
            [x[o], x[o + 1], x[o + 2]]
        };
        let (ra, rb) = (node(e), node(e + 1));
        let resolution = |r: [f64; 3]| {
            let size = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            4.0 * f64::EPSILON * (size + (r[2] - surface.gap(r)).abs())
        };
        let force = k * 0.5 * h * (resolution(ra) + resolution(rb));
        let chord = crate::vec3::norm(std::array::from_fn(|j| rb[j] - ra[j]));
        (force, 0.5 * chord * force)
    }

    /// The second half of the convergence test at full load: the force and
    /// moment rows of the residual `res` (scaled) at state `x`, unscaled, are
    /// within `tolerance` of the applied loads' size as well as of the
    /// stiffness's (the scaled test). With a rod far stiffer than its loads
    /// (`A / L²` above the force scale of the loads) the scaled residual of
    /// the unloaded state is below `tolerance`; this test refuses it. The
    /// reference is the larger of the applied loads ([`Model::applied_loads`])
    /// and the state's own internal force and moment (its largest `|n|`, and
    /// the largest bending stiffness times the largest `|w|` and `|w0|`), so
    /// that it is never below the rounding of the rows' own terms. `true`
    /// below full load and for a model without loads.
    fn balanced(&self, x: &[f64], res: &[f64], lambda: f64) -> bool {
        let model = &self.system.model;
        let applied = model.applied;
        if lambda < 1.0 || (applied.force == 0.0 && applied.moment == 0.0) {
            return true;
        }
        let [force, moment] = load_references(model, x);
        let tol = self.options.tolerance;
        let scale = &self.system.row_scale;
        self.system.load_rows().all(|(i, is_moment)| {
            let limit = tol * if is_moment { moment } else { force };
            (res[i] * scale[i]).abs() <= limit
        })
    }

    /// The stability of the end of a load path that began at a stable
    /// unloaded state (`docs/solver.md`, "Stability"): the number of
    /// unstable directions is the sum of the changes its critical points
    /// make ([`CriticalKind::change`]), unless a load is not conservative or
    /// the path stepped across critical points.
    fn path_stability(&self, report: &SolveReport) -> Stability {
        if let Some(load) = self.system.model.non_conservative() {
            return Stability::Undetermined(Undetermined::NonConservative(load));
        }
        if report.crossings_relaxed {
            return Stability::Undetermined(Undetermined::CrossingsRelaxed);
        }
        // The half-waves of a free column: a seabed or a wellbore holds the
        // rod against the modes they count.
        if report.half_wave_rise >= HALF_WAVE_RESOLUTION && self.system.model.surface().is_none() {
            return Stability::Undetermined(Undetermined::CrossingsUnresolved {
                half_waves: report.half_wave_rise.floor() as usize,
            });
        }
        // On the branch of a repeated eigenvalue the sign of det J carries
        // the neutral rotation's rounding: a simple bifurcation seen there
        // cannot be told from it.
        let noisy = report.branch_switches.iter().any(|s| {
            s.kind == CriticalKind::RepeatedEigenvalue
                && report.sign_changes[s.after.min(report.sign_changes.len())..]
                    .iter()
                    .any(|c| c.kind == CriticalKind::SimpleBifurcation)
        });
        if noisy {
            return Stability::Undetermined(Undetermined::NeutralBranch);
        }
        let mut count = 0i64;
        let mut switches = report.branch_switches.iter().peekable();
        for (i, c) in report.sign_changes.iter().enumerate() {
            count += c.kind.change();
            while let Some(s) = switches.next_if(|s| s.after == i + 1) {
                count += s.change;
            }
            if count < 0 {
                return Stability::Undetermined(Undetermined::Inconsistent);
            }
        }
        Stability::from_count(count)
    }

    /// The tolerance of the load path's points short of full load
    /// ([`Options::path_tolerance`]).
    fn path_tolerance(&self) -> f64 {
        self.options.path_tolerance.max(self.options.tolerance)
    }

    /// Whether the load path counts the answer's stability
    /// ([`Options::with_stability_tracking`]).
    fn tracking(&self) -> bool {
        self.options.stability_tracking
    }

    /// The crossing seen between the last accepted point (sign `sign`) and
    /// the one just computed ([`crossing`]); none when the stability is not
    /// tracked.
    fn crossing_seen(&self, sign: f64, sign_now: f64, eigen_crossed: bool) -> Option<Crossing> {
        if self.tracking() {
            crossing(sign, sign_now, eigen_crossed)
        } else {
            None
        }
    }

    /// Whether a pair of eigenvalues of `J` passed through zero between the
    /// last accepted point and the state `at` at load factor `lambda`: the
    /// lateral sector's determinant turned its phase, both states being
    /// axisymmetric ([`sector`]). `false` when the model cannot have such a
    /// state, the stability is not tracked, or either state is not one.
    fn eigen_crossed(&mut self, at: At<'_>, lambda: f64) -> bool {
        if !self.tracking() {
            return false;
        }
        if let Sector::NotDerived = self.sector {
            self.sector = Sector::Derived(SectorPlan::new(self.system).map(Box::new));
        }
        let Sector::Derived(Some(plan)) = &mut self.sector else {
            return false;
        };
        if self.neutral.is_some() {
            // On a branch switched onto at a pair: the symmetry is broken,
            // crossings there are simple and `det J` (without the neutral
            // eigenvalue) sees them.
            plan.forget_last();
            return false;
        }
        let x = match at {
            At::Guess => &self.guess[..],
            At::State(x) => x,
        };
        plan.look(self.system, x, lambda)
    }

    /// The point just computed is accepted on the path.
    fn commit_sector(&mut self) {
        // A plan not yet derived has looked at nothing: the one derived
        // later starts with nothing accepted, as this one would hold.
        if self.tracking()
            && let Sector::Derived(Some(plan)) = &mut self.sector
        {
            plan.commit();
        }
    }

    /// Solves from `start` to full load; `x` holds the result.
    pub fn solve(&mut self, start: &[f64]) -> Result<(Vec<f64>, SolveReport), SolveError> {
        let t0 = Instant::now();
        let mut report = SolveReport::new();
        let mut x = start.to_vec();
        let fail = |f: Fail, lambda: f64, report: SolveReport, linear: &Linear| {
            failure(f, lambda, report, linear, t0)
        };
        match self.options.strategy {
            Strategy::Direct => {
                match self.newton(&mut x, 1.0, &mut report) {
                    Ok(s) => report.det_sign = s,
                    Err(f) => {
                        let e = fail(f, 1.0, report, &self.linear);
                        return Err(self.name_unsettled(e));
                    }
                }
                report.path.push(1.0);
                report.stability = if self.tracking() {
                    Stability::Undetermined(Undetermined::NoLoadPath)
                } else {
                    Stability::Undetermined(Undetermined::NotTracked)
                };
            }
            Strategy::LoadPath => {
                let mut result = self.load_path(&mut x, &mut report);
                if result.is_err() && report.crossing_rejections > 0 {
                    // The path that stops at every critical point (folds into
                    // arclength continuation, shortens steps across crossings)
                    // did not reach full load. Follow it again with long steps
                    // allowed across crossings: an equilibrium reached that way
                    // may lie on another branch, and the report says so
                    // (`crossings_relaxed`, and the crossings it records).
                    let saved = self.options.crossing_step;
                    self.options.crossing_step = f64::INFINITY;
                    let mut retry = SolveReport::new();
                    retry.crossings_relaxed = true;
                    x.copy_from_slice(start);
                    let second = self.load_path(&mut x, &mut retry);
                    self.options.crossing_step = saved;
                    if second.is_ok() {
                        retry.rejected_steps += report.rejected_steps;
                        retry.crossing_rejections = report.crossing_rejections;
                        report = retry;
                        result = second;
                    }
                }
                match result {
                    Ok(s) => report.det_sign = s,
                    Err((f, lambda)) => {
                        let e = fail(f, lambda, report, &self.linear);
                        return Err(self.name_unsettled(e));
                    }
                }
                report.stability = if self.tracking() {
                    self.path_stability(&report)
                } else {
                    Stability::Undetermined(Undetermined::NotTracked)
                };
            }
        }
        self.converged(x, report, t0)
    }

    /// The converged state and its report, or `Coordination` when the
    /// both-pinned gauge torque did not vanish.
    fn converged(
        &self,
        x: Vec<f64>,
        report: SolveReport,
        t0: Instant,
    ) -> Result<(Vec<f64>, SolveReport), SolveError> {
        let mut report = finish(report, &self.linear, StopReason::Converged, t0);
        report.elimination_threads = self.elimination_threads();
        if let Some(t) = self.system.model.layout.tau_index() {
            let torque = x[t];
            if torque.abs() > 1e-8 * self.system.model.scales.moment {
                let model = &self.system.model;
                let unloaded = [&model.ends.p0, &model.ends.pl].iter().all(|spec| {
                    spec.conditions[3..].iter().all(|c| {
                        !matches!(c, crate::ends::Condition::Load { value, .. } if *value != 0.0)
                    })
                });
                let coarse_mesh = (model.scheme != crate::scheme::Scheme::Midpoint && unloaded)
                    .then_some(model.scheme);
                return Err(SolveError::Coordination {
                    torque,
                    coarse_mesh,
                    report: Box::new(report),
                });
            }
        }
        Ok((x, report))
    }

    /// Newton at full load from `start`, a point close to the solution (the
    /// correction of a predicted solve, `solution::solve`), keeping the
    /// Jacobian's factors while the residual contracts fast: a step with kept
    /// factors is taken when the residual after it is at most
    /// [`REUSE_CONTRACTION`] times the one before (2-norms); otherwise the
    /// Jacobian is evaluated and factored again at the same point and a Newton
    /// step is taken from there. Every step is a full step: a Newton step that
    /// does not decrease the residual is `NotConverged`, as is not converging
    /// within `options.max_iterations` Newton steps (Jacobians) and as many
    /// steps with kept factors. From a point that close each
    /// step is a small fraction of the one before, so the state converges next
    /// to where the first Newton step led (the same equilibrium as Newton's).
    /// `report.factorizations` counts the Jacobians factored. A start that
    /// already meets the test is not accepted before one step has been taken
    /// from it: the step is kept when it reduces the residual or when its end
    /// meets the test too (the norm then sits at rounding in other rows).
    pub fn correct(&mut self, start: &[f64]) -> Result<(Vec<f64>, SolveReport), SolveError> {
        let t0 = Instant::now();
        let mut report = SolveReport::new();
        let mut x = start.to_vec();
        if let Err(f) = self.newton_keeping_factors(&mut x, &mut report) {
            return Err(failure(f, 1.0, report, &self.linear, t0));
        }
        report.path.push(1.0);
        self.converged(x, report, t0)
    }

    /// The iteration of [`Newton::correct`]; `x` holds the result.
    fn newton_keeping_factors(
        &mut self,
        x: &mut [f64],
        report: &mut SolveReport,
    ) -> Result<(), Fail> {
        let (tol, lambda) = (self.options.tolerance, 1.0);
        report.iterations.reserve(self.options.max_iterations + 1);
        // Whether the factors are those of the Jacobian at `x` (then the
        // elimination already reduced `-res` and `step` applies).
        let mut fresh = false;
        let mut factored = false;
        // Newton steps (Jacobians factored) and steps with kept factors, each
        // at most `max_iterations`.
        let (mut jacobians, mut kept) = (0, 0);
        // Whether a step has been taken from the start.
        let mut stepped = false;
        let most = self.options.max_iterations;
        loop {
            if factored && !fresh && kept == most {
                factored = false;
            }
            if !factored {
                if jacobians == most {
                    return Err(Fail::NotConverged);
                }
                jacobians += 1;
                let result = self.linear.evaluate_factor(
                    self.system,
                    x,
                    lambda,
                    &mut self.res,
                    &mut self.vals,
                    &mut self.halves,
                );
                if !inf_norm(&self.res).is_finite() {
                    return Err(Fail::NonFinite);
                }
                if result.is_err() {
                    return Err(Fail::Singular);
                }
                (fresh, factored) = (true, true);
            }
            let norm = inf_norm(&self.res);
            report.residual = norm;
            if !norm.is_finite() {
                return Err(Fail::NonFinite);
            }
            let met = self.meets(x, &self.res, norm, tol) && self.balanced(x, &self.res, lambda);
            // The start (the predictor's end) is not accepted as it is: a
            // deformation far below `tolerance` times `L` (a very stiff rod)
            // leaves the other scheme's residual below the tolerance there,
            // and one Newton step gives the model's own solution.
            if met && stepped {
                self.record(report, Iteration::converged(lambda, norm));
                return Ok(());
            }
            if fresh {
                self.linear.step(&self.res, &mut self.dx, &self.halves);
            } else {
                for (d, r) in self.dx.iter_mut().zip(&self.res) {
                    *d = -r;
                }
                self.linear.solve(&mut self.dx);
            }
            let step = inf_norm(&self.dx);
            if !step.is_finite() {
                return Err(Fail::Singular);
            }
            trial_point(x, 1.0, &self.dx, &self.system.col_scale, &mut self.x_try);
            self.trial_residual(lambda);
            let (r0, r1) = (two_norm(&self.res), two_norm(&self.trial));
            let enough = if fresh { 1.0 - 1e-4 } else { REUSE_CONTRACTION };
            if !(r1.is_finite() && r1 <= enough * r0) {
                if met {
                    // The start met the test and the step does not reduce the
                    // residual's norm, which rounding in other rows dominates:
                    // the step is kept if its end meets the test too.
                    let end = inf_norm(&self.trial);
                    if self.meets(&self.x_try, &self.trial, end, tol)
                        && self.balanced(&self.x_try, &self.trial, lambda)
                    {
                        x.copy_from_slice(&self.x_try);
                        std::mem::swap(&mut self.res, &mut self.trial);
                        self.record(report, Iteration::converged(lambda, end));
                    } else {
                        self.record(report, Iteration::converged(lambda, norm));
                    }
                    return Ok(());
                }
                if fresh {
                    // A damped step would be needed: not close enough.
                    return Err(Fail::NotConverged);
                }
                // The kept factors stopped contracting fast: Newton from here.
                factored = false;
                continue;
            }
            self.record(
                report,
                Iteration {
                    lambda,
                    residual: norm,
                    step,
                    damping: 1.0,
                },
            );
            x.copy_from_slice(&self.x_try);
            std::mem::swap(&mut self.res, &mut self.trial);
            stepped = true;
            if !fresh {
                kept += 1;
            }
            fresh = false;
        }
    }
}

/// The references of the convergence test's force and moment rows at full
/// load (`Newton::balanced`), `[F, M]`: `F` the largest of the applied
/// force, the applied moment over the length and the state's largest
/// internal force (N); `M` the largest of the applied moment, `F L` and the
/// state's internal moment (N m) ([`internal_size`], [`Model::applied_loads`]).
pub(crate) fn load_references(model: &Model, x: &[f64]) -> [f64; 2] {
    let applied = model.applied;
    let (force, moment) = internal_size(model, x);
    let length = model.scales.length;
    let force = applied.force.max(applied.moment / length).max(force);
    let moment = applied.moment.max(force * length).max(moment);
    [force, moment]
}

/// The size of a state's internal loads: the largest `|n|` over the nodes
/// (N), and the largest bending stiffness times the largest curvature-twist
/// `|w| = 2 |Q| / |q|` plus `|w0|` (N m).
pub(crate) fn internal_size(model: &Model, x: &[f64]) -> (f64, f64) {
    let layout = model.layout;
    let (mut force, mut w) = (0.0f64, 0.0f64);
    for i in 0..layout.nodes() {
        let o = layout.node_offset(i);
        let n = [x[o + 11], x[o + 12], x[o + 13]];
        force = force.max(crate::vec3::norm(n));
        let q = two_norm(&x[o + 3..o + 7]);
        if q > 0.0 {
            w = w.max(2.0 * two_norm(&x[o + 7..o + 11]) / q);
        }
    }
    let w0 = model
        .effects
        .iter()
        .find_map(|e| e.intrinsic_curvature())
        .map_or(0.0, crate::vec3::norm);
    (force, model.rod.max_bending() * (w + w0))
}

/// A step of [`Newton::correct`] with kept factors is taken when it reduces
/// the residual's 2-norm at least this much. Measured on the bench cantilever
/// (hermite6 and hermite4, n = 5 .. 12, from the midpoint path's end) each such
/// step reduced the residual's infinity norm 150 to 3200 times, so 3 steps
/// (4 at n = 5) converge, and the correction factors one Jacobian instead of
/// Newton's 2; on the 3D cantilever of `cli/tests/predictor.rs` with weight and
/// intrinsic curvature (first residual 0.35 to 0.64) it factors 3 instead of
/// 4 to 5 and takes 5 to 7 steps instead of 4 to 5.
pub const REUSE_CONTRACTION: f64 = 0.05;

/// The report of a finished solve.
fn finish(mut report: SolveReport, linear: &Linear, stop: StopReason, t0: Instant) -> SolveReport {
    report.factorizations = linear.factorizations();
    report.stop = stop;
    report.seconds = t0.elapsed().as_secs_f64();
    report
}

/// The error of a failed solve, carrying its report.
fn failure(f: Fail, lambda: f64, report: SolveReport, linear: &Linear, t0: Instant) -> SolveError {
    let stop = match f {
        Fail::Singular => StopReason::Singular,
        Fail::NonFinite => StopReason::NonFinite,
        Fail::TurnedBack => StopReason::TurnedBack,
        Fail::NotConverged | Fail::Diverged => StopReason::MaxIterations,
        Fail::StepLimit => StopReason::StepLimit,
    };
    let report = Box::new(finish(report, linear, stop, t0));
    match f {
        Fail::Singular => SolveError::Singular { lambda, report },
        Fail::NonFinite => SolveError::NonFinite { lambda, report },
        Fail::TurnedBack => SolveError::PathTurnedBack { lambda, report },
        Fail::NotConverged | Fail::Diverged => SolveError::NotConverged { lambda, report },
        Fail::StepLimit => SolveError::StepLimit {
            lambda,
            steps: MAX_CONTINUATION_STEPS,
            report,
        },
    }
}

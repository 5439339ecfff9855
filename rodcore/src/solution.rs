//! Solving a model and reading the equilibrium off the solved state.
//!
//! [`solve`] is the entry point most callers want: the type's starting strategy
//! (with its fallbacks), the load path, and a [`Solution`] that knows how to turn
//! the raw unknowns into per-node results. A Newton run that does not converge is
//! a [`SolveError`] carrying the full report, never a shape.

use crate::assembly::System;
use crate::kernel::KernelSet;
use crate::model::Model;
use crate::newton::{Attempt, Newton, Options, Progress, SolveError, SolveReport, Strategy};
use crate::quat;
use crate::scheme::Scheme;
use crate::start::{self, StartKind};
use crate::stiffness::{Stiffness, StiffnessError};
use crate::values::EndValues;

/// The equilibrium at one node, SI units. Internal force and moment are the
/// action of the part beyond `s` on the part before `s` (`docs/theory.md` section 2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NodeResult {
    /// Arc length (m).
    pub s: f64,
    /// Position (m).
    pub r: [f64; 3],
    /// Unit attitude quaternion (w, x, y, z), body to inertial.
    pub q: [f64; 4],
    /// Internal force (N) and moment (N m), inertial axes.
    pub force: [f64; 3],
    /// Internal moment (N m), inertial axes.
    pub moment: [f64; 3],
    /// The same in body axes (d1, d2, d3).
    pub force_body: [f64; 3],
    /// Internal moment in body axes (N m).
    pub moment_body: [f64; 3],
    /// Curvature-twist `w`, body axes (1/m).
    pub curvature: [f64; 3],
}

impl NodeResult {
    /// The unit tangent `d3` (inertial axes): the body axis the rod runs along.
    pub fn tangent(&self) -> [f64; 3] {
        crate::quat::director(self.q, 2)
    }
}

/// A converged equilibrium.
#[derive(Clone, Debug)]
pub struct Solution {
    /// The model that was solved.
    pub model: Model,
    /// The raw unknowns in the layout of `docs/discretisation.md`.
    pub x: Vec<f64>,
    /// The record of the solve (with a predictor, the path's iterations first, then the
    /// correction's).
    pub report: SolveReport,
    /// The start the solve began from (`None`: a state the caller gave).
    pub start: Option<StartKind>,
    /// Set when the load path was followed with another scheme's elements
    /// than the model's (see [`solve`]): that path's record and the
    /// correction's. `report` then holds both, the path's iterations first.
    pub predictor: Option<Predictor>,
}

/// How a Hermite model was solved by [`solve`]: the load path followed with the
/// midpoint elements on the same nodes, then Newton at full load with the
/// model's own elements from that path's end ([`Newton::correct`]).
#[derive(Clone, Debug)]
pub struct Predictor {
    /// The scheme of the elements the load path was followed with.
    pub scheme: Scheme,
    /// That path's own record. Its critical points (`sign_changes`) are those
    /// of the predictor scheme's discrete problem, not of the model's.
    pub path: SolveReport,
    /// The correction: the model's scheme, Newton at `lambda = 1` keeping the
    /// Jacobian's factors while they contract (`factorizations` counts the
    /// Jacobians it factored).
    pub correction: SolveReport,
}

impl Solution {
    /// Per-node results, P0 first.
    pub fn nodes(&self) -> Vec<NodeResult> {
        let model = &self.model;
        let layout = model.layout;
        let s = model.rod.node_s();
        (0..layout.nodes())
            .map(|i| {
                let o = layout.node_offset(i);
                let x = &self.x[o..o + 14];
                let at = crate::values::node_moment(model, &self.x, i);
                let (q, w, moment_body) = (at.q, at.curvature, at.body);
                let force = [x[11], x[12], x[13]];
                NodeResult {
                    s: s[i],
                    r: [x[0], x[1], x[2]],
                    q,
                    force,
                    moment: at.inertial,
                    force_body: quat::rotate_inverse(q, force),
                    moment_body,
                    curvature: w,
                }
            })
            .collect()
    }

    /// End poses and the loads the supports apply (inertial axes).
    pub fn end_values(&self) -> EndValues {
        EndValues::of(&self.model, &self.x)
    }

    /// The stiffness of the equilibrium at its ends with `set`'s kernels
    /// ([`crate::stiffness`]: the loads the supports apply against the
    /// prescribed end displacements and small rotations, from the exact
    /// Jacobian factored once).
    pub fn stiffness(
        &self,
        set: &dyn KernelSet,
    ) -> Result<crate::stiffness::Stiffness, crate::stiffness::StiffnessError> {
        crate::stiffness::stiffness(&self.model, &self.x, set)
    }

    /// The `count` lowest natural modes of small vibrations about the
    /// equilibrium with `set`'s kernels and the rod's `inertia`
    /// ([`crate::modes`]).
    pub fn modes(
        &self,
        set: &dyn KernelSet,
        inertia: impl Into<crate::modes::RodInertia>,
        count: usize,
    ) -> Result<crate::modes::Modes, crate::modes::ModesError> {
        crate::modes::modes(&self.model, &self.x, set, inertia, count)
    }

    /// Whether the both-pinned roll gauge was closed with the extra torque unknown.
    pub fn gauge(&self) -> bool {
        self.model.layout.gauge
    }
}

/// Newton steps (Jacobians factored) the correction of a predicted solve may
/// take, and as many steps with kept factors ([`Newton::correct`]: the
/// factors are kept while each step reduces the residual at least 20 times);
/// more, or a step that would need damping, means the predictor's end is not
/// in the model's own basin of quadratic convergence, and the model's own
/// load path is followed instead. On the bench cantilever (n = 6 .. 12,
/// hermite6) the correction takes 3 steps (4 at n = 5) with one Jacobian
/// (plain Newton took 2 steps with 2).
pub const CORRECTION_ITERATIONS: usize = 6;

/// Solves `model` with `set` from the type's starting strategy: the first choice,
/// then its fallbacks, each along the load path (or directly, if
/// `options.strategy` says so), then the boundary-condition homotopy from each
/// end. Every start tried is in the report ([`SolveReport::starts`], with its
/// outcome and work). When every start fails, the error returned is that of
/// the start whose load path converged at the largest load fraction (the first
/// of equals): it got furthest, so its error names what stops the path; the
/// homotopy's errors are not chosen, since its load fraction ramps the end
/// conditions, not the loads. The error's report lists every start too.
///
/// A Hermite model along the load path is solved in two stages, because one
/// Hermite element's residual and Jacobian cost 13 (hermite4) to 33 (hermite6)
/// midpoint elements' (`benches/README.md`) and following the path takes about
/// 2.5 times the iterations of one Newton solve (15 against 6 on the bench
/// cantilever):
/// the path is followed with the midpoint elements on the same nodes (same
/// rod, ends and effects, [`solve_on_own_path`]), then the model's own equations
/// are solved at full load from that equilibrium by Newton steps that keep the
/// Jacobian's factors while the residual falls at least 20 times a step
/// ([`Newton::correct`]; the correction). The correction is accepted only if
/// every step is a full step and it converges within [`CORRECTION_ITERATIONS`]:
/// from a point that close, it reaches the model's equilibrium next to the
/// predictor's, on the same branch. Otherwise (or if the predictor fails) the model's own load path
/// is followed, as [`solve_on_own_path`] does. The critical points reported
/// along a predicted path are the midpoint discretisation's; the returned
/// [`Solution::predictor`] says that this was done.
pub fn solve(model: Model, set: &dyn KernelSet, options: Options) -> Result<Solution, SolveError> {
    solve_run(model, set, options, &mut Run::new(None))
}

/// What [`solve_with_stiffness`] returns: [`solve`]'s answer and its end
/// stiffness.
#[derive(Clone, Debug)]
pub struct Stiffened {
    /// [`solve`]'s answer.
    pub solution: Solution,
    /// The end stiffness of the answer: [`Solution::stiffness`] of it, bit
    /// for bit.
    pub stiffness: Result<Stiffness, StiffnessError>,
    /// The wall time the stiffness took (s), a part of the call's: what a
    /// caller that times the solve alone takes off.
    pub stiffness_seconds: f64,
}

/// [`solve`] (or [`solve_observed`], with `observer`) and the end stiffness
/// of its answer ([`Solution::stiffness`]), computed by the solver that found
/// the answer before it is dropped: its system and its banded solver serve
/// the stiffness's Jacobian at the answer (assembled and factored there
/// afresh, so the numbers are [`Solution::stiffness`]'s), instead of a
/// system and a band derived again from the same model.
pub fn solve_with_stiffness(
    model: Model,
    set: &dyn KernelSet,
    options: Options,
    observer: Option<&dyn Fn(&Progress)>,
) -> Result<Stiffened, SolveError> {
    let mut run = Run::new(observer);
    run.stiffness = Some(None);
    let solution = solve_run(model, set, options, &mut run)?;
    let (stiffness, stiffness_seconds) = match run.stiffness.flatten() {
        Some(found) => found,
        // Every answer is taken on a live solver; should one be missed,
        // the stiffness is the same numbers from a new one.
        None => {
            let t0 = std::time::Instant::now();
            let k = solution.stiffness(set);
            (k, t0.elapsed().as_secs_f64())
        }
    };
    Ok(Stiffened {
        solution,
        stiffness,
        stiffness_seconds,
    })
}

/// The critical mode of `model` at its state `x` at full load (a critical
/// point of the load path, or a point within `LOCATE_TOLERANCE` of one):
/// the null vector of the Jacobian there
/// ([`crate::newton::Newton::critical_mode`]), in the unknowns' units.
/// `Ok(None)` when the Jacobian cannot be factored at `x`.
pub fn critical_mode(
    model: Model,
    set: &dyn KernelSet,
    x: &[f64],
) -> Result<Option<Vec<f64>>, SolveError> {
    let mut system = System::new(model, set);
    let mut newton = Newton::new(&mut system, Options::default())?;
    Ok(newton.critical_mode(x, 1.0))
}

/// [`solve`], calling `observer` after every Newton iteration of every start
/// with the load fraction, the iterations so far over all starts and the scaled
/// residual ([`Progress`]). The observer sees copies: the solve computes what
/// [`solve`] computes. Its last call's count is the report's
/// [`SolveReport::iterations_all_starts`].
pub fn solve_observed(
    model: Model,
    set: &dyn KernelSet,
    options: Options,
    observer: &dyn Fn(&Progress),
) -> Result<Solution, SolveError> {
    solve_run(model, set, options, &mut Run::new(Some(observer)))
}

fn solve_run(
    model: Model,
    set: &dyn KernelSet,
    options: Options,
    run: &mut Run<'_>,
) -> Result<Solution, SolveError> {
    if model.scheme != Scheme::Midpoint
        && options.strategy == Strategy::LoadPath
        && let Some(solution) = solve_predicted(&model, set, options, run)
    {
        return Ok(solution);
    }
    own_path(model, set, options, run)
}

/// What one solve has done so far: its observer, the iterations run by every
/// solver it built, and the starts it tried.
struct Run<'a> {
    observer: Option<&'a dyn Fn(&Progress)>,
    done: usize,
    starts: Vec<Attempt>,
    /// `Some` when the answer's end stiffness is wanted
    /// ([`solve_with_stiffness`]): then, once found, the stiffness and the
    /// seconds it took, from the solver that found the answer
    /// ([`Run::answer`]). `None` too while a solve nested in this one runs
    /// (a predictor's path, an isotropic companion's), whose answer is not
    /// the answer.
    stiffness: Option<Option<(Result<Stiffness, StiffnessError>, f64)>>,
}

impl<'a> Run<'a> {
    fn new(observer: Option<&'a dyn Fn(&Progress)>) -> Self {
        Run {
            observer,
            done: 0,
            starts: Vec::new(),
            stiffness: None,
        }
    }

    /// `answer`, the solve's, as it is; when its end stiffness is wanted
    /// and it is a solution, the stiffness is taken first from `newton`,
    /// the solver that found it ([`Newton::end_stiffness`]).
    fn answer(
        &mut self,
        newton: &mut Newton<'_, '_>,
        answer: Result<Solution, SolveError>,
    ) -> Result<Solution, SolveError> {
        if let (Some(slot), Ok(solution)) = (&mut self.stiffness, &answer) {
            let t0 = std::time::Instant::now();
            let k = newton.end_stiffness(&solution.x);
            *slot = Some((k, t0.elapsed().as_secs_f64()));
        }
        answer
    }

    /// Runs `nested`, a solve whose answer is not this run's (a predictor's
    /// path, an isotropic companion's), with the end stiffness not taken.
    fn nested<T>(&mut self, nested: impl FnOnce(&mut Self) -> T) -> T {
        let wanted = self.stiffness.take();
        let result = nested(self);
        self.stiffness = wanted;
        result
    }

    /// `newton` counts on from this run's total and tells its observer.
    fn watch<'s>(&self, newton: &mut Newton<'s, '_>)
    where
        'a: 's,
    {
        newton.set_iterations_done(self.done);
        if let Some(o) = self.observer {
            newton.observe(o);
        }
    }

    /// Records a start that ended with `done` iterations run in all.
    /// Records start `name`'s outcome after `done` iterations. A solution,
    /// and a converged state that does not balance its loads (the loads are
    /// wrong, not the start: no other start is tried), end the solve
    /// (`Some`), with every start tried in their report; any other error is
    /// kept in `telling` when it got further than the one held there.
    fn settle(
        &mut self,
        name: String,
        done: usize,
        result: Result<Solution, SolveError>,
        telling: &mut Option<SolveError>,
    ) -> Option<Result<Solution, SolveError>> {
        self.note(name, done, result.as_ref().map(|s| &s.report));
        match result {
            Ok(mut solution) => {
                solution.report.starts = self.starts.clone();
                Some(Ok(solution))
            }
            Err(mut e @ SolveError::Unbalanced { .. }) => {
                if let Some(r) = e.report_mut() {
                    r.starts = self.starts.clone();
                }
                Some(Err(e))
            }
            Err(e) => {
                if telling.as_ref().is_none_or(|t| further(&e, t)) {
                    *telling = Some(e);
                }
                None
            }
        }
    }

    fn note(&mut self, start: String, done: usize, result: Result<&SolveReport, &SolveError>) {
        let report = match result {
            Ok(r) => Some(r),
            Err(e) => e.report(),
        };
        let error = result.err().map(|e| e.to_string().replace('\n', " "));
        self.push(start, done, error, report);
    }

    fn push(
        &mut self,
        start: String,
        done: usize,
        error: Option<String>,
        report: Option<&SolveReport>,
    ) {
        self.starts.push(Attempt {
            start,
            error,
            iterations: done.saturating_sub(self.done),
            load_steps: report.map_or(0, |r| r.path.len()),
            reached: report.map_or(0.0, reached),
        });
        self.done = done;
    }
}

/// The largest load fraction a report's path converged at (0 when none).
fn reached(report: &SolveReport) -> f64 {
    report.path.iter().copied().fold(0.0, f64::max)
}

/// Whether the start that failed with `e` got further along its load path
/// than the one that failed with `than`: it converged at a larger load
/// fraction. An error without a report got nowhere.
fn further(e: &SolveError, than: &SolveError) -> bool {
    let reach = |e: &SolveError| e.report().map_or(-1.0, reached);
    reach(e) > reach(than)
}

/// `solution` if it balances its loads ([`crate::equilibrium::check`]; it
/// met the convergence tolerance `tolerance`), otherwise
/// [`SolveError::Unbalanced`] with its report.
fn balanced(
    solution: Solution,
    set: &dyn KernelSet,
    tolerance: f64,
) -> Result<Solution, SolveError> {
    match crate::equilibrium::check(
        &solution.model,
        &solution.x,
        set,
        solution.report.residual,
        tolerance,
    ) {
        Ok(()) => Ok(solution),
        Err(imbalance) => Err(SolveError::Unbalanced {
            imbalance,
            report: Box::new(solution.report),
        }),
    }
}

/// The two-stage solve of [`solve`]; `None` when either stage fails, the
/// correction is not accepted or its answer does not balance its loads. The
/// predictor's starts are recorded in `run` as `midpoint_` and their names,
/// the correction as `correction`.
fn solve_predicted(
    model: &Model,
    set: &dyn KernelSet,
    options: Options,
    run: &mut Run<'_>,
) -> Option<Solution> {
    let predictor =
        Model::new(model.rod.clone(), model.ends.clone(), model.effects.clone()).ok()?;
    if predictor.layout != model.layout {
        return None;
    }
    let first = run.starts.len();
    let path = run.nested(|run| own_path(predictor, set, options, run));
    for a in &mut run.starts[first..] {
        a.start = format!("midpoint_{}", a.start);
    }
    let path = path.ok()?;
    let correct = Options {
        strategy: Strategy::Direct,
        max_iterations: options.max_iterations.min(CORRECTION_ITERATIONS),
        ..options
    };
    let mut system = System::new(model.clone(), set);
    let mut newton = Newton::new(&mut system, correct).ok()?;
    run.watch(&mut newton);
    // Full steps only, the Jacobian kept while it contracts (`Newton::correct`).
    let corrected = newton.correct(&path.x).and_then(|(x, c)| {
        newton.options = options;
        check_free_mode(&mut newton, x, c)
    });
    let done = newton.iterations_done();
    let (x, correction) = match corrected {
        Ok(v) => v,
        Err(e) => {
            run.note("correction".into(), done, Err(&e));
            return None;
        }
    };
    let mut report = path.report.clone();
    report.iterations.extend_from_slice(&correction.iterations);
    report.factorizations += correction.factorizations;
    report.stop = correction.stop;
    report.residual = correction.residual;
    report.seconds += correction.seconds;
    // The path's count holds for the correction's answer, next to the path's
    // end; the sign of `det J` of another scheme's Jacobian is not the
    // path's, and the correction keeps none.
    report.det_sign = correction.det_sign;
    if let Err(imbalance) =
        crate::equilibrium::check(model, &x, set, correction.residual, options.tolerance)
    {
        let message = format!("the corrected state does not balance its loads: {imbalance}");
        run.push(
            "correction".into(),
            done,
            Some(message.replace('\n', " ")),
            Some(&correction),
        );
        return None;
    }
    run.note("correction".into(), done, Ok(&correction));
    report.starts = run.starts.clone();
    let solution = Solution {
        model: model.clone(),
        x,
        report,
        start: path.start,
        predictor: Some(Predictor {
            scheme: Scheme::Midpoint,
            path: path.report,
            correction,
        }),
    };
    run.answer(&mut newton, Ok(solution)).ok()
}

/// [`solve`] with the model's own elements all along the load path (what
/// [`solve`] falls back to for a Hermite model, and what it does for every
/// other).
pub fn solve_on_own_path(
    model: Model,
    set: &dyn KernelSet,
    options: Options,
) -> Result<Solution, SolveError> {
    own_path(model, set, options, &mut Run::new(None))
}

/// [`solve_on_own_path`], recording its starts and work in `run`.
fn own_path(
    model: Model,
    set: &dyn KernelSet,
    options: Options,
    run: &mut Run<'_>,
) -> Result<Solution, SolveError> {
    let candidates = start::candidates(&model);
    // On a seabed the rod laid on it; in a wellbore the rod along the well
    // path.
    let (laid, resting) = match start::along_well(&model) {
        Some(x0) => (Some(x0), StartKind::AlongWell),
        None => (start::laid(&model), StartKind::Laid),
    };
    let mut system = System::new(model, set);
    let mut newton = Newton::new(&mut system, options)?;
    // The error to return if every start fails: the one that got furthest.
    let mut telling: Option<SolveError> = None;
    // On a seabed, first the rod laid on it under the full distributed loads
    // (`docs/contact.md`, "Load path"), the end conditions ramped: along the
    // exact contact rows (each load step's solve along the smoothing where
    // plain semi-smooth Newton fails, `Newton::along_smoothing`), then along
    // the rows smoothed over the whole path. The laid line's active set is
    // nearly its answer's, and the smoothing, a force of the rows' scale at
    // every node near the surface, moved the line along the path far more
    // than its weight did. In a wellbore the rod along the well path,
    // smoothed first.
    let order = match resting {
        StartKind::AlongWell => [false, true],
        _ => [true, false],
    };
    if let Some(x0) = laid {
        for rigid in order {
            run.watch(&mut newton);
            newton.system.hold_distributed_loads = true;
            newton.system.rigid_contact_path = rigid;
            let result = newton.solve(&x0);
            newton.system.hold_distributed_loads = false;
            newton.system.rigid_contact_path = false;
            let result = checked(&mut newton, result, resting, false, set);
            let name = match (resting, rigid) {
                (StartKind::AlongWell, false) => "along_well",
                (StartKind::AlongWell, true) => "along_well_rigid",
                (_, false) => "laid",
                (_, true) => "laid_rigid",
            };
            let done = newton.iterations_done();
            if let Some(answer) = run.settle(name.into(), done, result, &mut telling) {
                return run.answer(&mut newton, answer);
            }
        }
    }
    for (x0, kind) in candidates {
        run.watch(&mut newton);
        let result = newton.solve(&x0);
        let result = checked(&mut newton, result, kind, true, set);
        let done = newton.iterations_done();
        if let Some(answer) = run.settle(kind.name().into(), done, result, &mut telling) {
            return run.answer(&mut newton, answer);
        }
    }
    // A both-pinned rod with A != B: from its isotropic companion's
    // equilibrium (`start::isotropic_companion`), Newton at full load.
    if let Some(companion) = start::isotropic_companion(&newton.system.model) {
        let skip = companion.layout.node_offset(0);
        let first = run.starts.len();
        let grown = run.nested(|run| own_path(companion, set, options, run));
        for a in &mut run.starts[first..] {
            a.start = format!("isotropic_{}", a.start);
        }
        if let Ok(c) = grown {
            run.watch(&mut newton);
            newton.options.strategy = Strategy::Direct;
            let result = newton.solve(&c.x[skip..]);
            newton.options = options;
            let result = checked(
                &mut newton,
                result,
                StartKind::IsotropicCompanion,
                false,
                set,
            );
            // Its error is not the one to report: the path that failed is
            // the scene's own (or its companion's, recorded above).
            let name = StartKind::IsotropicCompanion.name().into();
            let done = newton.iterations_done();
            if let Some(answer) = run.settle(name, done, result, &mut None) {
                return run.answer(&mut newton, answer);
            }
        }
    }
    // A slack line between two prescribed end positions whose load paths
    // from the stress-free starts (and the isotropic companion's) failed:
    // from the catenary of its weight, the distributed loads held and the
    // end rows ramped from its values (`start::hanging`); its stability is
    // not vouched for.
    if let Some(x0) = start::hanging(&newton.system.model) {
        run.watch(&mut newton);
        newton.system.hold_distributed_loads = true;
        let result = newton.solve(&x0);
        newton.system.hold_distributed_loads = false;
        let result = checked(&mut newton, result, StartKind::Hanging, false, set);
        let done = newton.iterations_done();
        // Its load fraction ramps the end rows, not the loads: its error
        // is not the one to report, as for the homotopy.
        let name = StartKind::Hanging.name().into();
        if let Some(answer) = run.settle(name, done, result, &mut None) {
            return run.answer(&mut newton, answer);
        }
    }
    // Last resort: a boundary-condition homotopy. Solve the cantilever grown from
    // the strategy's end under the full distributed loads, then ramp the real end
    // rows from their values on it to their targets with the loads held.
    let first = start::anchor_end(&newton.system.model);
    let layout = newton.system.model.layout;
    for end in [first, first.other()] {
        let name = match end {
            crate::ends::End::P0 => "homotopy_p0",
            crate::ends::End::PL => "homotopy_pl",
        };
        let Some(c) = start::cantilever(&newton.system.model, end) else {
            continue;
        };
        let x0 = start::stress_free(&c, end);
        let mut sys = System::new(c, set);
        let Ok(mut n1) = Newton::new(&mut sys, options) else {
            continue;
        };
        run.watch(&mut n1);
        let grown = n1.solve(&x0);
        let done = n1.iterations_done();
        let xc = match grown {
            Ok((xc, _)) => xc,
            Err(e) => {
                let message = format!("the cantilever it starts from: {e}");
                run.push(
                    name.into(),
                    done,
                    Some(message.replace('\n', " ")),
                    e.report(),
                );
                continue;
            }
        };
        // The cantilever has no gauge unknown; the real model may (tau = 0).
        let mut x1 = vec![0.0; layout.unknowns()];
        let o = layout.node_offset(0);
        x1[o..].copy_from_slice(&xc);
        // The cantilever's iterations belong to this start.
        newton.set_iterations_done(done);
        if let Some(o) = run.observer {
            newton.observe(o);
        }
        newton.system.hold_distributed_loads = true;
        let result = newton.solve(&x1);
        newton.system.hold_distributed_loads = false;
        let result = checked(&mut newton, result, StartKind::Homotopy, false, set);
        run.note(
            name.into(),
            newton.iterations_done(),
            result.as_ref().map(|s| &s.report),
        );
        match result {
            Ok(mut solution) => {
                solution.report.starts = run.starts.clone();
                return run.answer(&mut newton, Ok(solution));
            }
            Err(mut e @ SolveError::Unbalanced { .. }) => {
                if let Some(r) = e.report_mut() {
                    r.starts = run.starts.clone();
                }
                return Err(e);
            }
            Err(_) => {}
        }
    }
    let mut error = name_free_mode(
        &newton.system.model,
        telling.unwrap_or(SolveError::Analysis),
    );
    if let Some(r) = error.report_mut() {
        r.starts = run.starts.clone();
    }
    Err(error)
}

/// The first load step of [`follow_end_values`] (of the load factor).
pub const FOLLOW_FIRST_STEP: f64 = 1.0 / 1024.0;

/// Follows the live solver's model from `start`, an equilibrium of a model of
/// the same structure with other end values (a sweep's previous point), to
/// its own end conditions: the load path with the distributed loads held at
/// full value and the end rows ramped from their values at `start` to their
/// targets, on the rigid contact rows. Every point of that path is an
/// equilibrium of the model with intermediate end values, so it is a
/// continuation in the end values; on a seabed the active set changes along
/// it node by node where plain Newton from `start` would have to change it
/// all in one step. The first load step is [`FOLLOW_FIRST_STEP`]: the
/// path's first step has no secant predictor, and from an equilibrium whose
/// active set must change its Newton steps are damped to a few per cent
/// (a step of 1/4 took 26 damped iterations and failed, on the 1 km line of
/// `spanrod bench --only contact`), where later steps start from the
/// secant's prediction. The solver's options are restored before returning.
pub fn follow_end_values(
    newton: &mut Newton<'_, '_>,
    start: &[f64],
) -> Result<(Vec<f64>, SolveReport), SolveError> {
    let options = newton.options;
    newton.options.strategy = Strategy::LoadPath;
    newton.options.initial_step = FOLLOW_FIRST_STEP.clamp(options.min_step, options.max_step);
    newton.system.hold_distributed_loads = true;
    newton.system.rigid_contact_path = true;
    let result = newton.solve(start);
    newton.system.hold_distributed_loads = false;
    newton.system.rigid_contact_path = false;
    newton.options = options;
    result
}

/// Solves `model` from a state the caller gives (a warm start), with plain
/// Newton at full load unless `options.strategy` asks for the load path.
pub fn solve_from(
    model: Model,
    set: &dyn KernelSet,
    options: Options,
    start: &[f64],
) -> Result<Solution, SolveError> {
    let expected = model.layout.unknowns();
    if start.len() != expected {
        return Err(SolveError::StartLength {
            expected,
            got: start.len(),
        });
    }
    let mut system = System::new(model, set);
    let mut newton = Newton::new(&mut system, options)?;
    let (x, mut report) = match newton
        .solve(start)
        .and_then(|(x, r)| check_free_mode(&mut newton, x, r))
    {
        Ok(v) => v,
        Err(e) => return Err(name_free_mode(&newton.system.model, e)),
    };
    start_not_unloaded(&mut report);
    balanced(
        Solution {
            model: newton.system.model.clone(),
            x,
            report,
            start: None,
            predictor: None,
        },
        set,
        newton.options.tolerance,
    )
}

/// A load path that began at a state other than the model's unloaded start
/// (a caller's state, the homotopy's cantilever) counts from a state whose
/// stability is not known: the count's verdict is replaced, unless it is
/// already undetermined for another reason.
/// A start's result checked as every start's is ([`check_free_mode`],
/// [`balanced`]), named by `kind`; a path that did not begin at the unloaded
/// rod (`unloaded` false) cannot vouch for its stability
/// ([`start_not_unloaded`]).
fn checked(
    newton: &mut Newton<'_, '_>,
    result: Result<(Vec<f64>, SolveReport), SolveError>,
    kind: StartKind,
    unloaded: bool,
    set: &dyn KernelSet,
) -> Result<Solution, SolveError> {
    let (x, mut report) = result.and_then(|(x, r)| check_free_mode(newton, x, r))?;
    if !unloaded {
        start_not_unloaded(&mut report);
    }
    balanced(
        Solution {
            model: newton.system.model.clone(),
            x,
            report,
            start: Some(kind),
            predictor: None,
        },
        set,
        newton.options.tolerance,
    )
}

fn start_not_unloaded(report: &mut SolveReport) {
    use crate::newton::{Stability, Undetermined};
    if !matches!(report.stability, Stability::Undetermined(_)) {
        report.stability = Stability::Undetermined(Undetermined::StartNotUnloaded);
    }
}

/// A singular Jacobian where the model leaves a rigid motion free becomes the
/// error that names it.
fn name_free_mode(model: &Model, error: SolveError) -> SolveError {
    match (error, model.free_mode()) {
        (SolveError::Singular { lambda, report }, Some(mode)) => SolveError::FreeMode {
            mode,
            lambda,
            report,
        },
        (e, _) => e,
    }
}

/// A converged state of a model that leaves a rigid motion free is not an
/// answer: the same motion of it is another equilibrium, so the Jacobian is
/// singular there even when rounding hides it from the pivots. Verified by
/// moving the solution along the mode and evaluating the residual again.
fn check_free_mode(
    newton: &mut Newton<'_, '_>,
    x: Vec<f64>,
    report: SolveReport,
) -> Result<(Vec<f64>, SolveReport), SolveError> {
    let model = &newton.system.model;
    let Some(mode) = model.free_mode() else {
        return Ok((x, report));
    };
    let Some((a, chord)) = model.spin_axis() else {
        return Ok((x, report));
    };
    let g = quat::axis_angle(chord, 1e-2);
    let layout = model.layout;
    let mut moved = x.clone();
    for i in 0..layout.nodes() {
        let o = layout.node_offset(i);
        let r = [x[o] - a[0], x[o + 1] - a[1], x[o + 2] - a[2]];
        let r = quat::rotate(g, r);
        let q = quat::mul(g, [x[o + 3], x[o + 4], x[o + 5], x[o + 6]]);
        let dq = quat::mul(g, [x[o + 7], x[o + 8], x[o + 9], x[o + 10]]);
        let n = quat::rotate(g, [x[o + 11], x[o + 12], x[o + 13]]);
        for k in 0..3 {
            moved[o + k] = r[k] + a[k];
            moved[o + 11 + k] = n[k];
        }
        moved[o + 3..o + 7].copy_from_slice(&q);
        moved[o + 7..o + 11].copy_from_slice(&dq);
    }
    // Solve again from the moved state: a restrained spin comes back, a free
    // one stays where it was put (another equilibrium).
    let shift = |y: &[f64]| {
        (0..layout.nodes())
            .map(|i| {
                let o = layout.node_offset(i);
                (0..3)
                    .map(|k| (y[o + k] - x[o + k]).powi(2))
                    .sum::<f64>()
                    .sqrt()
            })
            .fold(0.0f64, f64::max)
    };
    let moved_by = shift(&moved);
    // A shape on the spin's axis (a straight rod between its pins) is not
    // moved by the spin beyond rounding: what it turns is the material roll
    // alone, which the gauge row or a restraint holds (else the solve would
    // have met a singular Jacobian).
    if moved_by <= 1e-12 * model.rod().length() {
        return Ok((x, report));
    }
    // The moved state may already be an equilibrium (the residual is invariant
    // when no gauge row pins the roll): then the mode is free.
    let mut res = vec![0.0; x.len()];
    newton.system.evaluate(&moved, 1.0, &mut res, None);
    let residual = res.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if moved_by > 0.0 && residual <= 1e3 * newton.options.tolerance {
        return Err(SolveError::FreeMode {
            mode,
            lambda: 1.0,
            report: Box::new(report),
        });
    }
    let saved = newton.options;
    newton.options.strategy = crate::newton::Strategy::Direct;
    let again = newton.solve(&moved);
    newton.options = saved;
    let stays = match &again {
        Ok((y, _)) => moved_by > 0.0 && shift(y) > 0.5 * moved_by,
        // Singular a small rigid rotation away: the structural free mode shows.
        Err(SolveError::Singular { .. }) => true,
        Err(_) => false,
    };
    if stays {
        return Err(SolveError::FreeMode {
            mode,
            lambda: 1.0,
            report: Box::new(report),
        });
    }
    Ok((x, report))
}

/// Options for a warm start: plain Newton at full load.
pub fn direct() -> Options {
    Options {
        strategy: Strategy::Direct,
        ..Options::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn failed(path: &[f64]) -> SolveError {
        let mut report = SolveReport::new();
        report.path = path.to_vec();
        SolveError::Singular {
            lambda: path.last().copied().unwrap_or(0.0),
            report: Box::new(report),
        }
    }

    #[test]
    fn the_error_kept_is_the_start_that_got_furthest() {
        let first = failed(&[]);
        let second = failed(&[0.0, 0.25, 0.5]);
        let third = failed(&[0.0, 0.25]);
        assert!(further(&second, &first));
        assert!(!further(&third, &second));
        // Among equals the first is kept.
        assert!(!further(&failed(&[]), &first));
        assert!(!further(&SolveError::Analysis, &first));
    }
}

//! The damped Newton solver and the load path.
//!
//! By default the load path is followed from the start state (loads and
//! prescribed values ramped from their start values): that is the equilibrium a
//! real rod reaches, whereas a direct solve at full load can land on an unstable
//! branch. Each load step is a damped Newton solve with a backtracking line search
//! on the scaled residual; steps adapt (halved on failure, grown when Newton is
//! quick); the sign of `det J` is tracked along the path. The same solver runs
//! with any [`KernelSet`](crate::kernel::KernelSet).

pub mod banded;
pub mod linear;
pub mod report;

use crate::assembly::System;
use linear::{LinearError, LinearSolver};
pub use report::{Iteration, SignChange, SolveError, SolveReport, StopReason};
use std::time::Instant;

/// How to reach full load.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Strategy {
    /// Follow the load path from the start state (the default).
    LoadPath,
    /// Plain Newton at full load from the given start.
    Direct,
}

/// Solver settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Convergence: scaled residual (infinity norm) below this.
    pub tolerance: f64,
    /// Newton iterations per load step.
    pub max_iterations: usize,
    pub strategy: Strategy,
    /// First load step, and the smallest one tried before giving up.
    pub initial_step: f64,
    pub min_step: f64,
    pub max_step: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            tolerance: 1e-10,
            max_iterations: 25,
            strategy: Strategy::LoadPath,
            initial_step: 0.25,
            min_step: 1.0 / 4096.0,
            max_step: 0.5,
        }
    }
}

fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(
        0.0f64,
        |m, x| if x.is_nan() { f64::NAN } else { m.max(x.abs()) },
    )
}

fn two_norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

enum Fail {
    Singular,
    NotConverged,
    NonFinite,
}

/// A Newton solver bound to one assembled system: the pattern is analysed once
/// and the buffers are reused by every iteration and every later solve.
pub struct Newton<'s, 'k> {
    pub system: &'s mut System<'k>,
    linear: LinearSolver,
    res: Vec<f64>,
    trial: Vec<f64>,
    vals: Vec<f64>,
    dx: Vec<f64>,
    x_try: Vec<f64>,
    pub options: Options,
}

impl<'s, 'k> Newton<'s, 'k> {
    pub fn new(system: &'s mut System<'k>, options: Options) -> Result<Self, SolveError> {
        let n = system.unknowns();
        let linear = LinearSolver::new(n, &system.row_ptr, &system.col_idx)
            .map_err(|_| SolveError::Analysis)?;
        let nnz = system.nnz();
        Ok(Newton {
            system,
            linear,
            res: vec![0.0; n],
            trial: vec![0.0; n],
            vals: vec![0.0; nnz],
            dx: vec![0.0; n],
            x_try: vec![0.0; n],
            options,
        })
    }

    /// Newton at fixed `lambda`; returns the sign of `det J` at the solution.
    fn newton(
        &mut self,
        x: &mut [f64],
        lambda: f64,
        report: &mut SolveReport,
    ) -> Result<f64, Fail> {
        let tol = self.options.tolerance;
        for _ in 0..=self.options.max_iterations {
            self.system
                .evaluate(x, lambda, &mut self.res, Some(&mut self.vals));
            let norm = inf_norm(&self.res);
            report.residual = norm;
            if !norm.is_finite() {
                return Err(Fail::NonFinite);
            }
            let sign = match self.linear.factor(&self.vals) {
                Ok(s) => s,
                Err(LinearError::Singular { .. }) | Err(LinearError::Failed) => {
                    report.iterations.push(Iteration {
                        lambda,
                        residual: norm,
                        step: f64::NAN,
                        damping: 0.0,
                    });
                    return Err(Fail::Singular);
                }
            };
            if norm <= tol {
                report.iterations.push(Iteration {
                    lambda,
                    residual: norm,
                    step: 0.0,
                    damping: 0.0,
                });
                return Ok(sign);
            }
            for (d, r) in self.dx.iter_mut().zip(&self.res) {
                *d = -r;
            }
            self.linear.solve(&mut self.dx);
            let step = inf_norm(&self.dx);
            if !step.is_finite() {
                return Err(Fail::Singular);
            }
            // Backtracking on the scaled residual's 2-norm.
            let r0 = two_norm(&self.res);
            let mut alpha = 1.0;
            loop {
                for i in 0..x.len() {
                    self.x_try[i] = x[i] + alpha * self.dx[i] * self.system.col_scale[i];
                }
                self.system
                    .evaluate(&self.x_try, lambda, &mut self.trial, None);
                let r1 = two_norm(&self.trial);
                if r1.is_finite() && r1 <= (1.0 - 1e-4 * alpha) * r0 {
                    break;
                }
                alpha *= 0.5;
                if alpha < 1.0 / 256.0 {
                    // Take the smallest step anyway: near a fold the residual may
                    // have to rise before it falls.
                    break;
                }
            }
            report.iterations.push(Iteration {
                lambda,
                residual: norm,
                step,
                damping: alpha,
            });
            x.copy_from_slice(&self.x_try);
        }
        Err(Fail::NotConverged)
    }

    /// Solves from `start` to full load; `x` holds the result.
    pub fn solve(&mut self, start: &[f64]) -> Result<(Vec<f64>, SolveReport), SolveError> {
        let t0 = Instant::now();
        let mut report = SolveReport::new();
        let mut x = start.to_vec();
        let finish = |mut report: SolveReport, linear: &LinearSolver, stop: StopReason| {
            report.factorizations = linear.factorizations;
            report.stop = stop;
            report.seconds = t0.elapsed().as_secs_f64();
            report
        };
        let fail =
            |f: Fail, lambda: f64, report: SolveReport, linear: &LinearSolver| -> SolveError {
                match f {
                    Fail::Singular => SolveError::Singular {
                        lambda,
                        report: Box::new(finish(report, linear, StopReason::Singular)),
                    },
                    Fail::NonFinite => SolveError::NonFinite {
                        lambda,
                        report: Box::new(finish(report, linear, StopReason::NonFinite)),
                    },
                    Fail::NotConverged => SolveError::NotConverged {
                        lambda,
                        report: Box::new(finish(report, linear, StopReason::MaxIterations)),
                    },
                }
            };
        match self.options.strategy {
            Strategy::Direct => {
                if let Err(f) = self.newton(&mut x, 1.0, &mut report) {
                    return Err(fail(f, 1.0, report, &self.linear));
                }
                report.path.push(1.0);
            }
            Strategy::LoadPath => {
                self.system.anchor_start(&x);
                let mut sign = match self.newton(&mut x, 0.0, &mut report) {
                    Ok(s) => s,
                    Err(f) => return Err(fail(f, 0.0, report, &self.linear)),
                };
                report.path.push(0.0);
                let (mut lambda, mut prev): (f64, Option<(f64, Vec<f64>)>) = (0.0, None);
                let mut dl = self.options.initial_step;
                let mut guess = x.clone();
                while lambda < 1.0 {
                    let target = (lambda + dl).min(1.0);
                    // Secant predictor from the last two converged points.
                    guess.copy_from_slice(&x);
                    if let Some((lp, xp)) = &prev {
                        let t = (target - lambda) / (lambda - lp);
                        for i in 0..guess.len() {
                            guess[i] += t * (x[i] - xp[i]);
                        }
                    }
                    let before = report.iterations.len();
                    match self.newton(&mut guess, target, &mut report) {
                        Ok(s) => {
                            if s != sign {
                                report.sign_changes.push(SignChange {
                                    from_lambda: lambda,
                                    to_lambda: target,
                                });
                                sign = s;
                            }
                            prev = Some((lambda, std::mem::replace(&mut x, guess.clone())));
                            lambda = target;
                            report.path.push(lambda);
                            if report.iterations.len() - before <= 5 {
                                dl = (dl * 2.0).min(self.options.max_step);
                            }
                        }
                        Err(f) => {
                            report.rejected_steps += 1;
                            dl *= 0.5;
                            if dl < self.options.min_step {
                                return Err(fail(f, target, report, &self.linear));
                            }
                        }
                    }
                }
            }
        }
        if let Some(t) = self.system.model.layout.tau_index() {
            let torque = x[t];
            if torque.abs() > 1e-8 * self.system.model.scales.moment {
                let report = finish(report, &self.linear, StopReason::Converged);
                return Err(SolveError::Coordination {
                    torque,
                    report: Box::new(report),
                });
            }
        }
        Ok((x, finish(report, &self.linear, StopReason::Converged)))
    }
}

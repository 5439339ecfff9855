//! The factorisation of the Newton steps: faer's LU or the block-banded LU
//! (with faer's second opinion on a small pivot), and the two-sided
//! elimination's second thread.

use super::banded::BandedSolver;
use super::linear::LinearSolver;
use super::*;

/// The second thread and the per-thread kernel scratch of a two-sided
/// elimination.
pub(super) struct Halves {
    /// `None`: both halves on the calling thread.
    pub(super) worker: Option<Worker>,
    pub(super) scratch: [Scratch; 2],
}

impl Halves {
    /// Runs `a` here and `b` on the worker (or both here, `a` first).
    pub(super) fn join<A: FnOnce(), B: FnOnce() + Send>(worker: &Option<Worker>, a: A, b: B) {
        match worker {
            Some(w) => {
                w.join(a, b);
            }
            None => {
                a();
                b();
            }
        }
    }
}

/// The Jacobian's values in the pattern's CSR order, for faer's LU and the
/// paths that assemble them (a sign at a point, a critical direction, faer's
/// second opinion). The banded LU takes the assembled rows straight into its
/// windows and never reads them, so the buffer is allocated the first time
/// it is written to (`deref_mut`), not with the solver: 180 doubles an
/// element of a midpoint rod, a third of the band's factors. Every read
/// follows a write ([`System::evaluate`] into it); before the first the
/// values are an empty slice.
pub(super) struct CsrValues {
    nnz: usize,
    values: Vec<f64>,
}

impl CsrValues {
    pub(super) fn new(nnz: usize) -> CsrValues {
        CsrValues {
            nnz,
            values: Vec::new(),
        }
    }
}

impl std::ops::Deref for CsrValues {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        &self.values
    }
}

impl std::ops::DerefMut for CsrValues {
    fn deref_mut(&mut self) -> &mut [f64] {
        if self.values.len() != self.nnz {
            self.values = vec![0.0; self.nnz];
        }
        &mut self.values
    }
}

/// The factorisation in use, behind one interface.
pub(super) enum Linear {
    Faer(Box<LinearSolver>),
    Banded(Box<BandedSolver>, Option<SecondOpinion>),
}

/// faer's LU behind the banded one (`LinearChoice::Auto`). The banded solver
/// pivots within windows of the band, so on a badly conditioned matrix (a taut
/// cable with a stiffness ratio T L² / A of 1e10) it can meet a pivot below
/// `linear::PIVOT_RTOL` where partial pivoting over whole columns does not.
/// A matrix is only called singular when faer agrees; until then faer's
/// factors serve. Its symbolic analysis is made the first time it is needed.
pub(super) struct SecondOpinion {
    faer: Option<Box<LinearSolver>>,
    /// The last factorisation is faer's (the banded one met a small pivot).
    active: bool,
    /// How many factorisations faer took over.
    taken: usize,
}

impl SecondOpinion {
    /// After the banded factorisation `result`: a singular pivot hands the
    /// factorisation to faer, if there is a second opinion (faer needs the
    /// CSR values the panels bypassed, so the Jacobian is assembled again);
    /// anything else makes the banded factors the ones in use.
    pub(super) fn after_banded(
        second: &mut Option<SecondOpinion>,
        result: Result<f64, LinearError>,
        system: &mut System,
        x: &[f64],
        lambda: f64,
        res: &mut [f64],
        vals: &mut CsrValues,
    ) -> Result<f64, LinearError> {
        match (result, second) {
            (Err(LinearError::Singular { .. }), Some(o)) => {
                system.evaluate(x, lambda, res, Some(vals));
                o.factor(system, vals)
            }
            (r, o) => {
                if let Some(o) = o {
                    o.active = false;
                }
                r
            }
        }
    }

    pub(super) fn factor(&mut self, system: &System, vals: &[f64]) -> Result<f64, LinearError> {
        if self.faer.is_none() {
            let l = LinearSolver::new(system.unknowns(), &system.row_ptr, system.col_idx())
                .map_err(|_| LinearError::Failed)?;
            self.faer = Some(Box::new(l));
        }
        let faer = self.faer.as_mut().ok_or(LinearError::Failed)?;
        let sign = faer.factor(vals)?;
        self.active = true;
        self.taken += 1;
        Ok(sign)
    }
}

impl Linear {
    pub(super) fn factor(&mut self, system: &System, vals: &[f64]) -> Result<f64, LinearError> {
        match self {
            Linear::Faer(l) => l.factor(vals),
            Linear::Banded(b, second) => match (b.factor(vals), second) {
                (Err(LinearError::Singular { .. }), Some(o)) => o.factor(system, vals),
                (r, o) => {
                    if let Some(o) = o {
                        o.active = false;
                    }
                    r
                }
            },
        }
    }

    pub(super) fn solve(&mut self, rhs: &mut [f64]) {
        match self {
            Linear::Faer(l) => l.solve(rhs),
            Linear::Banded(_, Some(o)) if o.active => {
                if let Some(f) = o.faer.as_mut() {
                    f.solve(rhs)
                }
            }
            Linear::Banded(b, _) => b.solve(rhs),
        }
    }

    /// Residual and Jacobian at `x`, factored: the banded solver takes the
    /// assembled rows straight into its panels and eliminates each window as
    /// its element is written; faer factors the CSR values.
    pub(super) fn evaluate_factor(
        &mut self,
        system: &mut System,
        x: &[f64],
        lambda: f64,
        res: &mut [f64],
        vals: &mut CsrValues,
        halves: &mut Option<Halves>,
    ) -> Result<f64, LinearError> {
        match self {
            Linear::Faer(l) => {
                system.evaluate(x, lambda, res, Some(vals));
                l.factor(vals)
            }
            Linear::Banded(b, second) if halves.is_some() && b.two_sided_split().is_some() => {
                let Some(h) = halves.as_mut() else {
                    return Err(LinearError::Failed);
                };
                let from = b.two_sided_split().unwrap_or(0);
                system.count_part_evaluations();
                let sys: &System = system;
                let (res_top, res_bottom) = res.split_at_mut(sys.part_row(from));
                let [s0, s1] = &mut h.scratch;
                let worker = &h.worker;
                let result = b.two_sided_assembly(|mut top, mut bottom| {
                    Halves::join(
                        worker,
                        || {
                            let part = Part::Top { elements: from };
                            sys.evaluate_part(s0, x, lambda, part, res_top, Some(&mut top));
                        },
                        || {
                            let part = Part::Bottom { from };
                            sys.evaluate_part(s1, x, lambda, part, res_bottom, Some(&mut bottom));
                        },
                    )
                });
                SecondOpinion::after_banded(second, result, system, x, lambda, res, vals)
            }
            Linear::Banded(b, second) => {
                let mut sink = b.assembly_forward();
                system.evaluate_into(x, lambda, res, &mut sink);
                let result = sink.finish();
                SecondOpinion::after_banded(second, result, system, x, lambda, res, vals)
            }
        }
    }

    /// The Newton step `dx = -J⁻¹ res` after [`Linear::evaluate_factor`]
    /// at `res`: the banded solver reduced `-res` while it eliminated, so only
    /// the back substitution is left.
    pub(super) fn step(&mut self, res: &[f64], dx: &mut [f64], halves: &Option<Halves>) {
        if let Linear::Banded(b, second) = self
            && !second.as_ref().is_some_and(|o| o.active)
        {
            if let Some(h) = halves
                && b.solve_forwarded_two_sided(dx, |top, bottom| {
                    Halves::join(&h.worker, || top.run(), || bottom.run())
                })
            {
                return;
            }
            if b.solve_forwarded(dx) {
                return;
            }
        }
        for (d, r) in dx.iter_mut().zip(res) {
            *d = -r;
        }
        self.solve(dx);
    }

    pub(super) fn factorizations(&self) -> usize {
        match self {
            Linear::Faer(l) => l.factorizations,
            Linear::Banded(b, o) => b.factorizations + o.as_ref().map_or(0, |o| o.taken),
        }
    }
}

/// The factorisation for `system` under `options`: the pattern's analysis and,
/// when the two-sided elimination runs, its second thread and scratch.
pub(super) fn analyse(
    system: &System,
    options: &Options,
) -> Result<(Linear, Option<Halves>), SolveError> {
    let n = system.unknowns();
    let faer = |system: &System| {
        LinearSolver::new(n, &system.row_ptr, system.col_idx())
            .map(|l| Linear::Faer(Box::new(l)))
            .map_err(|_| SolveError::Analysis)
    };
    let banded = |system: &System, second: bool| {
        system.banded_solver().map(|b| {
            let second = second.then_some(SecondOpinion {
                faer: None,
                active: false,
                taken: 0,
            });
            Linear::Banded(Box::new(b), second)
        })
    };
    let mut linear = match options.linear {
        LinearChoice::Faer => faer(system)?,
        LinearChoice::Banded => banded(system, false).map_err(|_| SolveError::Analysis)?,
        LinearChoice::Auto => match banded(system, true) {
            Ok(l) => l,
            Err(_) => faer(system)?,
        },
    };
    let two_sided = match options.elimination {
        Elimination::TopDown => false,
        Elimination::TwoSided => true,
        Elimination::Auto => {
            options.threads >= 2 && system.model.layout.elements >= TWO_SIDED_MIN_ELEMENTS
        }
    };
    let enabled = match &mut linear {
        Linear::Banded(b, _) => two_sided && b.enable_two_sided(),
        Linear::Faer(_) => false,
    };
    let halves = enabled.then(|| Halves {
        // No second thread to be had: both halves on this one.
        worker: if options.threads >= 2 {
            Worker::new()
        } else {
            None
        },
        scratch: [system.scratch(), system.scratch()],
    });
    Ok((linear, halves))
}

impl Newton<'_, '_> {
    /// The end stiffness of the solver's model at its equilibrium `x`
    /// ([`crate::stiffness::stiffness`], bit for bit: `tests/stiffness.rs`),
    /// assembled by the solver's own system and factored by its banded
    /// solver where it has one, so that neither is derived again. The
    /// Jacobian is assembled and factored at `x` and full load whatever the
    /// solver last factored (its factors are overwritten: for a solve that
    /// is done), on the model's own rows: the load path's settings of the
    /// system (distributed loads held, rigid contact rows, a smoothing
    /// override) are set aside for it and put back after.
    pub(crate) fn end_stiffness(
        &mut self,
        x: &[f64],
    ) -> Result<crate::stiffness::Stiffness, crate::stiffness::StiffnessError> {
        let system = &mut *self.system;
        let held = (
            std::mem::take(&mut system.hold_distributed_loads),
            std::mem::take(&mut system.rigid_contact_path),
            system.smoothing_override.take(),
        );
        let banded = match &mut self.linear {
            Linear::Banded(b, _) => Some(&mut **b),
            Linear::Faer(_) => None,
        };
        let stiffness = crate::stiffness::stiffness_on(system, banded, x);
        (
            system.hold_distributed_loads,
            system.rigid_contact_path,
            system.smoothing_override,
        ) = held;
        // The factors in use are the stiffness's now.
        self.factors_at_solution = false;
        stiffness
    }
}

//! Linearised critical loads: the eigenproblem of the Jacobian linearised in
//! the load fraction about a prestressed reference state (`docs/solver.md`,
//! "Critical loads").
//!
//! About an equilibrium `x0` of `model` at load fraction `λ0`, the Jacobian
//! along the load path is approximated to first order,
//! `J(λ) ≈ J0 + (λ - λ0) J1`, with `J1 = dJ/dλ` the derivative along the
//! path: `∂J/∂x · dx/dλ + ∂J/∂λ`, where `dx/dλ = -J0⁻¹ ∂r/∂λ` (one solve
//! with the factors of `J0`). A critical point of that linear family is a
//! `μ = λ - λ0` with `(J0 + μ J1) φ = 0`, that is `J0⁻¹ J1 φ = -(1/μ) φ`: the
//! smallest positive `μ` are the largest negative eigenvalues of `J0⁻¹ J1`,
//! found by subspace iteration with the factors of `J0` (`crate::eigen`).
//! `J` is not symmetric in this formulation (the unknowns carry the internal
//! force and the attitude's derivative), so Ritz values may be complex: they
//! are skipped and counted ([`Linearised::complex`]), as are the real ones
//! at negative `μ` (the loads reversed, [`Linearised::negative`]).
//!
//! The estimate is exact when the prebuckling state moves linearly with the
//! load fraction and `J` depends linearly on it (a straight column under an
//! end load: the internal force grows in proportion and `J` is linear in
//! it); it departs from the nonlinear critical point as far as the
//! prebuckling deformation is not linear in `λ` (a column standing under its
//! own weight shortens non-uniformly, a rod that bends before it buckles).

use std::fmt;

use crate::assembly::System;
use crate::eigen;
use crate::kernel::KernelSet;
use crate::model::Model;
use crate::newton::banded::BandedSolver;
use crate::newton::linear::{LinearError, LinearSolver};

/// Why the linearised critical loads could not be computed.
#[derive(Clone, Debug, PartialEq)]
pub enum BucklingError {
    /// No critical load was asked for, or more than the subspace can hold.
    Count {
        /// The count asked.
        count: usize,
        /// The largest allowed.
        max: usize,
    },
    /// A state is not one of the model's layout.
    State {
        /// Which state (`"start"`, `"reference"`).
        which: &'static str,
        /// The state's length.
        got: usize,
        /// The model's unknowns.
        expected: usize,
    },
    /// The reference state is not an equilibrium at its load fraction: its
    /// scaled residual exceeds [`REFERENCE_TOLERANCE`], or Newton's
    /// iterations from it do not bring it below [`TOLERANCE`].
    NotEquilibrium {
        /// The load fraction of the reference.
        lambda: f64,
        /// The largest scaled residual (dimensionless).
        residual: f64,
    },
    /// The Jacobian at the reference is singular: the reference is itself a
    /// critical point, or the model has a free mode there.
    Singular(LinearError),
    /// The loads do not move the reference state (`dx/dλ = 0`): no load to
    /// multiply.
    NoLoad,
    /// The subspace iteration did not settle to [`EIGEN_TOLERANCE`] within
    /// [`MAX_ITERATIONS`].
    Unsettled {
        /// Iterations run.
        iterations: usize,
    },
}

impl fmt::Display for BucklingError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BucklingError::Count { count, max } => write!(
                f,
                "linearised buckling: {count} critical loads asked; from 1 to {max}"
            ),
            BucklingError::State {
                which,
                got,
                expected,
            } => write!(
                f,
                "linearised buckling: a {which} state of {got} unknowns for a model of {expected}"
            ),
            BucklingError::NotEquilibrium { lambda, residual } => write!(
                f,
                "linearised buckling: the reference state is not an equilibrium at load fraction {lambda} (scaled residual {residual:e})"
            ),
            BucklingError::Singular(e) => write!(
                f,
                "linearised buckling: the Jacobian at the reference state is singular ({e:?}): a critical point or a free mode"
            ),
            BucklingError::NoLoad => write!(
                f,
                "linearised buckling: the loads do not move the reference state (dx/dλ = 0)"
            ),
            BucklingError::Unsettled { iterations } => write!(
                f,
                "linearised buckling: the critical loads did not settle to {EIGEN_TOLERANCE:e} relative in {iterations} subspace iterations"
            ),
        }
    }
}

impl std::error::Error for BucklingError {}

/// One linearised critical point.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearisedCritical {
    /// The load fraction `λ0 + μ` at which `J0 + μ J1` is singular.
    pub lambda: f64,
    /// Its null vector `φ`, in the unknowns' units (unscaled), of unit
    /// largest scaled entry; its sign is arbitrary.
    pub mode: Vec<f64>,
}

/// The lowest linearised critical points about a reference state.
#[derive(Clone, Debug, PartialEq)]
pub struct Linearised {
    /// The reference's load fraction `λ0`.
    pub reference_lambda: f64,
    /// The reference state, corrected to [`TOLERANCE`] at `λ0`.
    pub reference: Vec<f64>,
    /// The critical points found, ascending in `λ`, at `λ > λ0`.
    pub critical: Vec<LinearisedCritical>,
    /// The step `ε` in load fraction of the central difference for `J1`.
    pub step: f64,
    /// Subspace iterations run (every critical `λ` settled to
    /// [`EIGEN_TOLERANCE`] relative between the last two, or to the
    /// round-off floor `settled` states).
    pub iterations: usize,
    /// The largest relative change of a critical `λ`'s `-1/ν` between two
    /// passes that the loads are good to (at most [`EIGEN_TOLERANCE`], or the
    /// round-off floor when the solve with `J0` jitters above it).
    pub settled: f64,
    /// Ritz values with an imaginary part among the lowest, skipped.
    pub complex: usize,
    /// Real Ritz values at `μ < 0` (critical under the reversed loads) among
    /// the lowest, skipped.
    pub negative: usize,
}

/// The largest scaled residual a reference state may carry before it is
/// corrected: the load path's tolerance on its points (`Options`'
/// `path_tolerance`), with room for the scales of another load multiplier.
pub const REFERENCE_TOLERANCE: f64 = 1e-6;
/// The scaled residual the reference is corrected to (`Options`' default
/// `tolerance`).
pub const TOLERANCE: f64 = 1e-10;
/// Newton iterations at most for the correction.
pub const CORRECTION_ITERATIONS: usize = 10;
/// The largest change of a scaled unknown along the central difference for
/// `J1`: `ε · max|dx_s/dλ| = DIFFERENCE_STEP`. Near the cube root of the
/// rounding unit, where the truncation error (`O(DIFFERENCE_STEP²)`
/// relative) and the rounding error (`O(u / DIFFERENCE_STEP)`) of a central
/// difference balance: about 1e-10 each.
pub const DIFFERENCE_STEP: f64 = 1e-5;
/// Relative change of the critical `λ` between two iterations at which the
/// subspace iteration stops.
pub const EIGEN_TOLERANCE: f64 = 1e-12;
/// Subspace iterations at most.
pub const MAX_ITERATIONS: usize = 300;
/// Critical loads at most.
pub const MAX_COUNT: usize = 50;

/// The `count` lowest linearised critical load fractions of `model` above the
/// reference `x0` at load fraction `lambda0`, on the load path that starts at
/// `start` (the ramped end rows anchored there, as the load path anchors
/// them; `x0 = start` and `lambda0 = 0` for the unloaded reference).
///
/// `J1` is the central difference of the exact generated Jacobian along the
/// path's tangent `(dx/dλ, 1)`:
/// `J1 ≈ (J(x0 + ε ẋ, λ0 + ε) - J(x0 - ε ẋ, λ0 - ε)) / 2ε`, with
/// `ε = DIFFERENCE_STEP / max|ẋ_s|` (`ẋ_s` the scaled `dx/dλ`). Central
/// rather than the secant `J` between two solved states: it needs no second
/// Newton solve (two Jacobian evaluations and the factors of `J0` already
/// made), it is the tangent of the path at the reference (the secant's
/// slope is that of a chord, whose error grows with its length, `O(Δλ)`),
/// and its own error is `O(ε²)` truncation plus `O(u/ε)` rounding, about
/// 1e-10 relative to `J1`, far below the linearisation's.
/// `∂r/∂λ` is the central difference of the residual in `λ` with step
/// `1e-3`: exact to rounding where the loads ramp linearly.
pub fn linearised(
    model: &Model,
    set: &dyn KernelSet,
    start: &[f64],
    x0: &[f64],
    lambda0: f64,
    count: usize,
) -> Result<Linearised, BucklingError> {
    if count == 0 || count > MAX_COUNT {
        return Err(BucklingError::Count {
            count,
            max: MAX_COUNT,
        });
    }
    let mut system = System::new(model.clone(), set);
    let n = system.unknowns();
    for (which, x) in [("start", start), ("reference", x0)] {
        if x.len() != n {
            return Err(BucklingError::State {
                which,
                got: x.len(),
                expected: n,
            });
        }
    }
    system.anchor_start(start);
    let cs = system.col_scale().to_vec();
    let mut lu = Factors::new(&system)?;
    let mut res = vec![0.0; n];
    let mut j0 = vec![0.0; system.nnz()];
    let largest = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));

    // The reference, corrected by Newton at λ0 (a state solved for another
    // multiplier carries that model's scaled residual, not this one's).
    let mut x = x0.to_vec();
    let mut iterations = 0;
    loop {
        system.evaluate(&x, lambda0, &mut res, Some(&mut j0));
        let r = largest(&res);
        if !r.is_finite() || (iterations == 0 && r > REFERENCE_TOLERANCE) {
            return Err(BucklingError::NotEquilibrium {
                lambda: lambda0,
                residual: r,
            });
        }
        lu.factor(&system, &j0).map_err(BucklingError::Singular)?;
        if r <= TOLERANCE {
            break;
        }
        if iterations == CORRECTION_ITERATIONS {
            return Err(BucklingError::NotEquilibrium {
                lambda: lambda0,
                residual: r,
            });
        }
        lu.solve(&mut res);
        for i in 0..n {
            x[i] -= res[i] * cs[i];
        }
        iterations += 1;
    }

    // dx/dλ (scaled): J0 ẋ_s = -∂r_s/∂λ.
    let h = 1e-3;
    let mut up = vec![0.0; n];
    let mut down = vec![0.0; n];
    system.evaluate(&x, lambda0 + h, &mut up, None);
    system.evaluate(&x, lambda0 - h, &mut down, None);
    let mut rate: Vec<f64> = up
        .iter()
        .zip(&down)
        .map(|(u, d)| -(u - d) / (2.0 * h))
        .collect();
    lu.solve(&mut rate);
    let size = largest(&rate);
    if !(size.is_finite() && size > 0.0) {
        return Err(BucklingError::NoLoad);
    }
    let step = DIFFERENCE_STEP / size;

    // J1 by the central difference along (ẋ, 1).
    let along = |sign: f64| -> Vec<f64> {
        x.iter()
            .zip(&rate)
            .zip(&cs)
            .map(|((x, d), c)| x + sign * step * d * c)
            .collect()
    };
    let mut jp = vec![0.0; system.nnz()];
    let mut jm = vec![0.0; system.nnz()];
    system.evaluate(&along(1.0), lambda0 + step, &mut res, Some(&mut jp));
    system.evaluate(&along(-1.0), lambda0 - step, &mut res, Some(&mut jm));
    let j1: Vec<f64> = jp
        .iter()
        .zip(&jm)
        .map(|(p, m)| (p - m) / (2.0 * step))
        .collect();

    // The scaled operator J0_s⁻¹ J1_s (both scaled alike, so its
    // eigenvalues are those of the unscaled pencil).
    let (row_ptr, col_idx) = (system.row_ptr().to_vec(), system.col_idx().to_vec());
    let apply = |v: &[f64], out: &mut [f64]| {
        for i in 0..n {
            let mut s = 0.0;
            for k in row_ptr[i]..row_ptr[i + 1] {
                s += j1[k] * v[col_idx[k]];
            }
            out[i] = s;
        }
        lu.solve(out);
    };
    let ritz = eigen::subspace(
        n,
        count,
        apply,
        |nu| -1.0 / nu,
        EIGEN_TOLERANCE,
        MAX_ITERATIONS,
    );
    if !ritz.converged {
        return Err(BucklingError::Unsettled {
            iterations: ritz.iterations,
        });
    }
    let critical = ritz
        .pairs
        .iter()
        .map(|(nu, y)| {
            let big = largest(y);
            let f = if big > 0.0 { 1.0 / big } else { 1.0 };
            LinearisedCritical {
                lambda: lambda0 - 1.0 / nu,
                mode: y.iter().zip(&cs).map(|(v, c)| v * f * c).collect(),
            }
        })
        .collect();
    Ok(Linearised {
        reference_lambda: lambda0,
        reference: x,
        critical,
        step,
        iterations: ritz.iterations,
        settled: ritz.settled,
        complex: ritz.complex,
        negative: ritz.wrong_sign,
    })
}

/// The factors of `J0`: the block-banded LU the load path uses where the
/// pattern allows it (a solve costs a fraction of faer's on a rod), faer's
/// sparse LU otherwise, or when the banded one meets a pivot it counts as
/// zero (it pivots only within windows of the band; faer decides then, its
/// symbolic analysis made only then).
enum Factors {
    Banded(Box<BandedSolver>, Option<Box<LinearSolver>>),
    Faer(Box<LinearSolver>),
}

impl Factors {
    fn new(system: &System) -> Result<Factors, BucklingError> {
        Ok(
            match BandedSolver::new(system.model().layout(), system.row_ptr(), system.col_idx()) {
                Ok(b) => Factors::Banded(Box::new(b), None),
                Err(_) => Factors::Faer(Self::faer(system).map_err(BucklingError::Singular)?),
            },
        )
    }

    fn faer(system: &System) -> Result<Box<LinearSolver>, LinearError> {
        LinearSolver::new(system.unknowns(), system.row_ptr(), system.col_idx()).map(Box::new)
    }

    fn factor(&mut self, system: &System, vals: &[f64]) -> Result<(), LinearError> {
        match self {
            Factors::Banded(b, faer) => {
                if b.factor(vals).is_ok() {
                    *faer = None;
                    return Ok(());
                }
                let mut f = Self::faer(system)?;
                f.factor(vals)?;
                *faer = Some(f);
                Ok(())
            }
            Factors::Faer(faer) => faer.factor(vals).map(|_| ()),
        }
    }

    fn solve(&mut self, rhs: &mut [f64]) {
        match self {
            Factors::Banded(_, Some(faer)) => faer.solve(rhs),
            Factors::Banded(b, None) => b.solve(rhs),
            Factors::Faer(faer) => faer.solve(rhs),
        }
    }
}

//! The sparse linear solve of each Newton step: faer's simplicial LU with partial
//! pivoting, the column ordering (symbolic analysis) computed once per pattern and
//! reused for every factorisation, the numeric storage and scratch memory reused,
//! and the sign of the determinant read off the pivots.
//!
//! The assembled values are the CSR of `J`, i.e. the CSC of `Jᵀ`; faer factors
//! `Jᵀ` and the step solves with its transpose.

/// Pivots below this fraction of the largest count as zero.
pub const PIVOT_RTOL: f64 = 1e-14;

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::perm::PermRef;
use faer::sparse::linalg::lu::simplicial::{self, SimplicialLu};
use faer::sparse::linalg::lu::{LuSymbolicParams, SymbolicLu, factorize_symbolic_lu};
use faer::sparse::linalg::{LuError, SupernodalThreshold};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, MatMut, Par};

/// A numerical failure of the factorisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LinearError {
    /// No nonzero pivot was found: the Jacobian is singular.
    Singular {
        /// Index of the elimination step (pivot) at which it was detected.
        index: usize,
    },
    /// Anything else faer reports (out of memory).
    Failed,
}

/// Factor-and-solve state for one sparsity pattern.
pub struct LinearSolver {
    pattern: SymbolicSparseColMat<usize>,
    symbolic: SymbolicLu<usize>,
    lu: SimplicialLu<usize, f64>,
    row_perm: Vec<usize>,
    row_perm_inv: Vec<usize>,
    mem: MemBuffer,
    /// Scratch of [`perm_sign`], kept so that `factor` does not allocate it.
    seen: Vec<bool>,
    col_perm_sign: f64,
    /// Factorisations done.
    pub factorizations: usize,
}

/// Sign of a permutation from its cycle lengths; `seen` is scratch of the
/// same length.
fn perm_sign(fwd: &[usize], seen: &mut [bool]) -> f64 {
    seen.fill(false);
    let mut sign = 1.0;
    for i in 0..fwd.len() {
        if seen[i] {
            continue;
        }
        let mut len = 0;
        let mut j = i;
        while !seen[j] {
            seen[j] = true;
            j = fwd[j];
            len += 1;
        }
        if len % 2 == 0 {
            sign = -sign;
        }
    }
    sign
}

impl LinearSolver {
    /// Analyses the pattern given as CSR of `J` (`row_ptr`, `col_idx`, sorted).
    pub fn new(
        n: usize,
        row_ptr: &[usize],
        col_idx: &[usize],
    ) -> Result<LinearSolver, LinearError> {
        let pattern =
            SymbolicSparseColMat::new_checked(n, n, row_ptr.to_vec(), None, col_idx.to_vec());
        let params = LuSymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SIMPLICIAL,
            ..Default::default()
        };
        let symbolic =
            factorize_symbolic_lu(pattern.as_ref(), params).map_err(|_| LinearError::Failed)?;
        let fwd = symbolic.col_perm().arrays().0.to_vec();
        let mut seen = vec![false; n];
        let col_perm_sign = perm_sign(&fwd, &mut seen);
        let req = StackReq::any_of(&[
            simplicial::factorize_simplicial_numeric_lu_scratch::<usize, f64>(n, n),
            simplicial::solve_in_place_scratch::<usize, f64>(n, 1, Par::Seq),
        ]);
        Ok(LinearSolver {
            pattern,
            symbolic,
            lu: SimplicialLu::new(),
            row_perm: vec![0; n],
            row_perm_inv: vec![0; n],
            mem: MemBuffer::new(req),
            seen,
            col_perm_sign,
            factorizations: 0,
        })
    }

    /// Factors the matrix with these values (CSR of `J`); returns the sign of
    /// `det J` (`+1`, `-1`).
    pub fn factor(&mut self, vals: &[f64]) -> Result<f64, LinearError> {
        let a = SparseColMatRef::new(self.pattern.as_ref(), vals);
        let stack = MemStack::new(&mut self.mem);
        self.factorizations += 1;
        simplicial::factorize_simplicial_numeric_lu(
            &mut self.row_perm,
            &mut self.row_perm_inv,
            &mut self.lu,
            a,
            self.symbolic.col_perm(),
            stack,
        )
        .map_err(|e| match e {
            LuError::SymbolicSingular { index } => LinearError::Singular { index },
            LuError::Generic(_) => LinearError::Failed,
        })?;
        let u = self.lu.u_factor_unsorted();
        let (cp, ri, val) = (u.col_ptr(), u.row_idx(), u.val());
        let mut sign = perm_sign(&self.row_perm, &mut self.seen) * self.col_perm_sign;
        let (mut smallest, mut largest, mut at) = (f64::INFINITY, 0.0f64, 0);
        for j in 0..cp.len().saturating_sub(1) {
            let mut diag = 0.0;
            for k in cp[j]..cp[j + 1] {
                if ri[k] == j {
                    diag = val[k];
                }
            }
            if diag == 0.0 || !diag.is_finite() {
                return Err(LinearError::Singular { index: j });
            }
            if diag.abs() < smallest {
                smallest = diag.abs();
                at = j;
            }
            largest = largest.max(diag.abs());
            if diag < 0.0 {
                sign = -sign;
            }
        }
        // A pivot at rounding level relative to the largest: the matrix is
        // singular in exact arithmetic (the system is scaled, so pivots are O(1)
        // when it is not). Solving with it would return a step of noise.
        if smallest <= PIVOT_RTOL * largest {
            return Err(LinearError::Singular { index: at });
        }
        Ok(sign)
    }

    /// Solves `J x = rhs` in place with the last factorisation.
    pub fn solve(&mut self, rhs: &mut [f64]) {
        let n = rhs.len();
        let stack = MemStack::new(&mut self.mem);
        let rp = PermRef::new_checked(&self.row_perm, &self.row_perm_inv, n);
        let m = MatMut::from_column_major_slice_mut(rhs, n, 1);
        self.lu.solve_transpose_in_place_with_conj(
            rp,
            self.symbolic.col_perm(),
            Conj::No,
            m,
            Par::Seq,
            stack,
        );
    }
}

//! The hand-written num-dual reference implementation of the rod's discrete
//! residuals, independent of the symbolic model in `rodgen`.
//!
//! The equations are written once, generic over the number type, from the vector
//! forms of `docs/discretisation.md`: evaluated with `f64` they give the residual,
//! with fixed-size forward duals (`DualSVec64<28>` for elements, `DualSVec64<15>` for
//! end rows) the exact Jacobian. Fixed-size duals keep the evaluation free of heap
//! allocation, so comparing the generated kernels' speed against this set is fair.
//! Jacobians are returned on dense patterns: the reference does not know, and must
//! not assume, which entries are structurally zero.

mod element;
mod end;
pub(crate) mod hermite;
mod math;
#[cfg(test)]
mod tests;

pub use element::element_residual;
pub use end::end_residual;

use nalgebra::SVector;
use num_dual::{DualSVec64, gradient, jacobian};

use crate::kernel::{ElementKernel, ElementTerm, EndRow, EndRowKernel, KernelSet, Simd};
use crate::layout::{ELEMENT_INPUTS, END_INPUTS, NODE_UNKNOWNS};

/// The reference kernel set (`KernelSet::name() == "reference"`).
#[derive(Clone, Copy, Debug, Default)]
pub struct Reference;

impl Reference {
    /// The kernel of one element term, with a `'static` lifetime.
    pub fn element_kernel(term: ElementTerm) -> &'static ElementKernel {
        &ELEMENT_KERNELS[term as usize]
    }

    /// The kernel of one end row, with a `'static` lifetime.
    pub fn end_row_kernel(row: EndRow) -> &'static EndRowKernel {
        &END_ROW_KERNELS[row as usize]
    }
}

impl KernelSet for Reference {
    fn name(&self) -> &'static str {
        "reference"
    }

    fn element(&self, term: ElementTerm) -> &ElementKernel {
        Self::element_kernel(term)
    }

    fn end_row(&self, row: EndRow) -> &EndRowKernel {
        Self::end_row_kernel(row)
    }
}

const ELEMENT_NNZ: usize = NODE_UNKNOWNS * ELEMENT_INPUTS;

/// Every `(row, column)` of the 14 x 28 element block, row-major.
const fn dense_element_pattern() -> [(u8, u8); ELEMENT_NNZ] {
    let mut out = [(0u8, 0u8); ELEMENT_NNZ];
    let mut k = 0;
    while k < ELEMENT_NNZ {
        out[k] = ((k / ELEMENT_INPUTS) as u8, (k % ELEMENT_INPUTS) as u8);
        k += 1;
    }
    out
}

/// Every column `0..15` of an end row.
const fn dense_end_pattern() -> [u8; END_INPUTS] {
    let mut out = [0u8; END_INPUTS];
    let mut k = 0;
    while k < END_INPUTS {
        out[k] = k as u8;
        k += 1;
    }
    out
}

static ELEMENT_PATTERN: [(u8, u8); ELEMENT_NNZ] = dense_element_pattern();
static END_PATTERN: [u8; END_INPUTS] = dense_end_pattern();

/// The kernel-interface `eval` of term `ElementTerm::ALL[T]`.
///
/// The term is a const generic index because kernels are plain `fn` pointers: each
/// index stamps out one monomorphic function, and the `match` inside
/// [`element_residual`] folds away.
fn element_eval<const T: usize>(
    x: &[f64; ELEMENT_INPUTS],
    p: &[f64],
    res: &mut [f64; NODE_UNKNOWNS],
    jac: &mut [f64],
) {
    let term = ElementTerm::ALL[T];
    let (value, jm) = jacobian(
        |xd: SVector<DualSVec64<ELEMENT_INPUTS>, ELEMENT_INPUTS>| {
            let xa: [DualSVec64<ELEMENT_INPUTS>; ELEMENT_INPUTS] = std::array::from_fn(|i| xd[i]);
            SVector::from(element_residual(term, &xa, p))
        },
        &SVector::from(*x),
    );
    let jac = &mut jac[..ELEMENT_NNZ];
    for (i, ri) in res.iter_mut().enumerate() {
        *ri += value[i];
        for (j, out) in jac[i * ELEMENT_INPUTS..(i + 1) * ELEMENT_INPUTS]
            .iter_mut()
            .enumerate()
        {
            *out = jm[(i, j)];
        }
    }
}

/// The kernel-interface `residual` of term `ElementTerm::ALL[T]` (plain `f64`).
fn element_residual_f64<const T: usize>(
    x: &[f64; ELEMENT_INPUTS],
    p: &[f64],
    res: &mut [f64; NODE_UNKNOWNS],
) {
    let r = element_residual(ElementTerm::ALL[T], x, p);
    for (ri, v) in res.iter_mut().zip(r) {
        *ri += v;
    }
}

/// The kernel-interface `eval` of row `EndRow::ALL[R]`.
fn end_eval<const R: usize>(x: &[f64; END_INPUTS], p: &[f64], jac: &mut [f64]) -> f64 {
    let row = EndRow::ALL[R];
    let (value, grad) = gradient(
        |xd: SVector<DualSVec64<END_INPUTS>, END_INPUTS>| {
            let xa: [DualSVec64<END_INPUTS>; END_INPUTS] = std::array::from_fn(|i| xd[i]);
            end_residual(row, &xa, p)
        },
        &SVector::from(*x),
    );
    jac[..END_INPUTS].copy_from_slice(grad.as_slice());
    value
}

/// The kernel-interface `add_block` of term `ElementTerm::ALL[T]`: the dense
/// Jacobian of [`element_eval`] added into the block (the reference's pattern
/// is the whole block, in the block's order). One copy for every CPU: `simd`
/// is not read.
fn element_add_block<const T: usize>(
    _simd: Simd,
    x: &[f64; ELEMENT_INPUTS],
    p: &[f64],
    res: &mut [f64; NODE_UNKNOWNS],
    block: &mut [f64; ELEMENT_NNZ],
) {
    let mut jac = [0.0; ELEMENT_NNZ];
    element_eval::<T>(x, p, res, &mut jac);
    for (b, j) in block.iter_mut().zip(jac) {
        *b += j;
    }
}

/// The kernel-interface `residual` of row `EndRow::ALL[R]` (plain `f64`).
fn end_residual_f64<const R: usize>(x: &[f64; END_INPUTS], p: &[f64]) -> f64 {
    end_residual(EndRow::ALL[R], x, p)
}

/// Stamps the static table of element kernels: index `i` is
/// `ElementTerm::ALL[i]`, its name and parameter names those of the term
/// table (the equations behind them are this module's own).
macro_rules! element_kernels {
    ($($i:literal)*) => {
        static ELEMENT_KERNELS: [ElementKernel; ElementTerm::ALL.len()] = [$(
            ElementKernel {
                name: ElementTerm::ALL[$i].name(),
                params: ElementTerm::ALL[$i].param_names(),
                pattern: &ELEMENT_PATTERN,
                eval: element_eval::<$i>,
                add_block: element_add_block::<$i>,
                // The reference is for checking, not speed: `add_block` serves.
                set_block: None,
                set_block_lanes: None,
                add_block_lanes: None,
                residual_lanes: None,
                residual: element_residual_f64::<$i>,
            }
        ),*];
    };
}

/// Likewise for end rows: index `i` is `EndRow::ALL[i]`.
macro_rules! end_row_kernels {
    ($($i:literal)*) => {
        static END_ROW_KERNELS: [EndRowKernel; EndRow::ALL.len()] = [$(
            EndRowKernel {
                name: EndRow::ALL[$i].name(),
                params: EndRow::ALL[$i].param_names(),
                pattern: &END_PATTERN,
                eval: end_eval::<$i>,
                residual: end_residual_f64::<$i>,
            }
        ),*];
    };
}

crate::kernel::element_term_indices!(element_kernels);

crate::kernel::end_row_indices!(end_row_kernels);

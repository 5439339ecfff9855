//! The generated kernels, linked into `rodcore`'s kernel interface.
//!
//! The code is emitted by `rodgen` at build time (see `build.rs`); a readable,
//! committed copy lives at `rodgen/golden/kernels.rs`.

#[allow(clippy::all, clippy::pedantic)]
mod generated {
    include!(concat!(env!("OUT_DIR"), "/kernels.rs"));
}

pub use generated::{ELEMENT_KERNELS, END_KERNELS, element, end};

use rodcore::kernel::{ElementKernel, ElementTerm, EndRow, EndRowKernel, KernelSet};

/// The kernels emitted by rodgen: exact sparse Jacobians, shared temporaries.
#[derive(Clone, Copy, Debug, Default)]
pub struct Generated;

impl KernelSet for Generated {
    fn name(&self) -> &'static str {
        "generated"
    }

    fn element(&self, term: ElementTerm) -> &ElementKernel {
        // The tables are emitted in the order of `ElementTerm::ALL` and
        // `EndRow::ALL`; `tests/kernels.rs` checks the names line up.
        &ELEMENT_KERNELS[term as usize]
    }

    fn end_row(&self, row: EndRow) -> &EndRowKernel {
        &END_KERNELS[row as usize]
    }
}

//! The global residual and Jacobian, assembled node by node in the almost block
//! diagonal order of `docs/theory.md` section 4, with values written straight into the
//! compressed storage the linear solver factors.
//!
//! Rows of the Jacobian are stored contiguously (CSR of `J`, which is the CSC of
//! `Jᵀ` that faer factors; the solver then solves with the transpose). Every
//! element has the same local pattern (the union of the patterns of the terms the
//! problem names), so element `e`'s entries are one contiguous slice and a kernel
//! entry lands at `offset(e) + map[k]`: no search, no sort, no per-element
//! branching in the loop. Scaling (`docs/theory.md` section 4, load-aware) is applied
//! as the values are written.
//!
//! [`System::evaluate`] and [`System::evaluate_into`] run element by element:
//! every term of one element is accumulated into a dense 14 × 28 block that
//! stays in L1, scaled in one pass into the sink's destination or a second
//! block, and handed to a [`JacobianSink`]: the CSR values gather it; the
//! block-banded solver has it scaled straight into the element's rows of its
//! elimination window ([`JacobianSink::element_destination`]) and eliminates
//! that window at once, while it is still in cache. Every stored value is
//! written exactly once per evaluation; nothing is zeroed first.
//!
//! Four consecutive elements of one kind (the same kernels in the same
//! order) are a lane batch: each of their terms that has lane copies
//! ([`ElementKernel::set_block_lanes`], [`ElementKernel::add_block_lanes`],
//! [`ElementKernel::residual_lanes`]) is evaluated for the four in one call,
//! an element per vector lane, into one accumulator block per element; the
//! blocks are then scaled and handed over one by one, in element order. Each
//! lane has its scalar kernel's bits, so the numbers are those of the
//! element-by-element loop.

use crate::contact::Surface;
use crate::error::StructureChange;
use crate::isa::{Isa, IsaLevel, detect_isa};
use crate::kernel::{
    ElementKernel, EndRow, EndRowKernel, KernelSet, LANES, MAX_ELEMENT_PARAMS, Simd,
};
use crate::layout::{ELEMENT_INPUTS, END_INPUTS, NODE_UNKNOWNS, node, rows};
use crate::model::{EndRowInstance, Model, MovingReference, Quantity};
use crate::quat;
use std::ops::Range;

mod build;
mod lanes;
mod sink;
#[cfg(test)]
mod tests;

use lanes::*;
pub use sink::JacobianSink;
use sink::*;

/// Entries of an element's dense Jacobian block: its 14 rows against the 28
/// unknowns of nodes `e` and `e + 1`, row-major.
pub const ELEMENT_BLOCK: usize = NODE_UNKNOWNS * ELEMENT_INPUTS;

/// How far below the start state the seabed begins a load path, relative
/// to the rod's length (`docs/contact.md`, "Load path"). It shapes the path,
/// not the answer: at full load the plane is where the model puts it.
pub const START_MARGIN: f64 = 0.01;

/// Which rows one call of [`System::evaluate_part`] assembles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    /// Every row, as [`System::evaluate`].
    All,
    /// The P0 rows and elements `0..elements`, in order.
    Top {
        /// Number of elements assembled, from element 0.
        elements: usize,
    },
    /// The PL rows and elements `from..`, the last element first (the
    /// bottom-up half of the two-sided elimination takes them in that order).
    Bottom {
        /// First element assembled; the rest follow up to the last.
        from: usize,
    },
}

/// Per-thread buffers of the kernel calls: end-row parameters, one term's
/// Jacobian and the element blocks. (Element parameters are filled into a
/// buffer on the stack.)
#[derive(Default)]
pub struct Scratch {
    params: Vec<f64>,
    jac: Vec<f64>,
    /// Made at the first evaluation that uses this scratch (`Default` is
    /// the empty scratch [`System::assemble`] leaves behind while it runs).
    blocks: Option<Box<ElementBlocks>>,
}

impl Scratch {
    fn new(params_capacity: usize, jac_len: usize) -> Scratch {
        Scratch {
            params: Vec::with_capacity(params_capacity),
            jac: vec![0.0; jac_len],
            blocks: None,
        }
    }
}

/// The element blocks of [`System::evaluate_part`], kept with the scratch
/// so that an evaluation does not zero them on the stack (some 20 KB, which
/// on a small mesh cost more than the kernels): `raws` are zero between
/// evaluations (`scale_out` leaves each one zero after handing it on, and a
/// residual-only evaluation does not touch them); `block` and
/// `element_scale` are written whole before they are read.
struct ElementBlocks {
    /// One element's summed terms per lane.
    raws: [CacheLines; LANES],
    /// The scaled block handed to a sink that has no destination rows.
    block: CacheLines,
    /// The entry scales of an element whose rows and columns are not
    /// uniformly scaled.
    element_scale: [f64; ELEMENT_BLOCK],
}

/// The end node's unknowns followed by the gauge torque (0 without gauge).
fn end_input(layout: &crate::layout::Layout, row: &EndRowInstance, x: &[f64]) -> [f64; END_INPUTS] {
    let node_index = match row.end {
        crate::ends::End::P0 => 0,
        crate::ends::End::PL => layout.elements,
    };
    let o = layout.node_offset(node_index);
    let mut xl = [0.0; END_INPUTS];
    xl[..NODE_UNKNOWNS].copy_from_slice(&x[o..o + NODE_UNKNOWNS]);
    if let Some(t) = layout.tau_index() {
        xl[NODE_UNKNOWNS] = x[t];
    }
    xl
}

/// The assembled system of one problem with one kernel set.
///
/// Built once per model ([`System::new`]); every cached value (pattern, scales,
/// kernel instances) is derived there from the model, and the parameters'
/// load rates are read from the model ([`Model::ramped_params`]). A new
/// model of the same structure replaces the old one only through
/// [`System::set_model`], which derives them again.
pub struct System<'k> {
    pub(crate) model: Model,
    kernels: Vec<&'k ElementKernel>,
    end_kernels: Vec<Vec<&'k EndRowKernel>>,
    n: usize,
    pub(crate) row_ptr: Vec<usize>,
    /// The columns of every entry (CSR), built from `end_cols` and the
    /// element pattern the first time they are asked for
    /// ([`System::col_idx`]): the banded solver and the assembly never need
    /// them, and at 180 entries an element they cost a third of the band's
    /// factors.
    col_idx: std::sync::OnceLock<Vec<usize>>,
    /// The columns of the end rows' entries: the P0 rows' (entries
    /// `0..elem_base`), then the PL rows' (from `pl_entry`).
    end_cols: Vec<usize>,
    /// Stored entries in all.
    nnz: usize,
    /// The first entry of the PL rows.
    pl_entry: usize,
    /// Local pattern shared by every element, row-major.
    elem_pattern: Vec<(u8, u8)>,
    /// Index of element 0's first entry.
    elem_base: usize,
    /// Per term block: kernel entry → index in the element pattern.
    block_maps: Vec<Vec<usize>>,
    /// Per end row, per term: kernel entry → global value index.
    end_maps: Vec<Vec<Vec<usize>>>,
    /// Global row of each end row, in `model.end_rows()` order.
    end_row_index: Vec<usize>,
    pub(crate) row_scale: Vec<f64>,
    pub(crate) col_scale: Vec<f64>,
    /// The end rows that are force rows (`false`) or moment rows (`true`);
    /// with every element's force and moment rows, the rows the convergence
    /// test also measures against the applied loads ([`System::load_rows`]).
    end_load_rows: Vec<(usize, bool)>,
    /// The scale of each end-row entry (`col_scale / row_scale`), in the
    /// order of `end_cols`.
    end_entry_scale: Vec<f64>,
    /// The calling thread's kernel scratch.
    scratch: Scratch,
    /// The element-by-element loop: each element's `(block, index in block)`
    /// pairs, blocks ascending, and where each element's pairs start.
    element_terms: Vec<(usize, usize)>,
    element_terms_ptr: Vec<usize>,
    /// Each element's kind and, per kind, whether it has block and residual
    /// lane copies ([`lane_batch`]).
    element_kind: Vec<u32>,
    kind_lanes: Vec<[bool; 2]>,
    /// Per element-pattern entry: position in the dense element block.
    elem_gather: Vec<u16>,
    /// Scale of each dense block position (`col_scale / row_scale`) and of each
    /// element row, shared by all elements when `uniform_scales`.
    dense_scale: Box<[f64; ELEMENT_BLOCK]>,
    elem_row_scale: [f64; NODE_UNKNOWNS],
    uniform_scales: bool,
    /// The model scales the scales above were derived from.
    scaled_for: Option<crate::model::Scales>,
    isa: Isa,
    /// The CPU's vector level, for the kernels' vector copies.
    simd: Simd,
    /// Kernel evaluations per term, counted for tests that check an absent effect
    /// is never evaluated.
    evaluations: Vec<usize>,
    /// Hold the distributed loads at full value and let `lambda` ramp only the
    /// end rows (the boundary-condition homotopy of `solution::solve`).
    pub(crate) hold_distributed_loads: bool,
    /// Follow the load path on the rigid contact rows (no smoothing inside
    /// it, `contact::smoothing_at`): the laid start's second try.
    pub(crate) rigid_contact_path: bool,
    /// The smoothing `mu` (N) of the contact rows in place of the load
    /// path's ([`System::contact_mu`]): `None` but while `Newton` follows
    /// the smoothing down to the path's at one load factor
    /// (`newton::Newton::along_smoothing`).
    pub(crate) smoothing_override: Option<f64>,
}

impl<'k> System<'k> {
    /// The largest smoothing of the contact rows along this system's load
    /// path (N): the model's, or 0 on a rigid path.
    fn path_smoothing(&self) -> f64 {
        if self.rigid_contact_path {
            0.0
        } else {
            self.model.contact_smoothing()
        }
    }

    /// The smoothing `mu` (N) of the contact rows at load factor `lambda`
    /// on a path whose largest smoothing is `mu0`: `contact::smoothing_at`
    /// (0 from load factor 1 on), or [`System::smoothing_override`] while
    /// Newton follows the smoothing down at one load factor.
    fn contact_mu(&self, mu0: f64, lambda: f64) -> f64 {
        self.smoothing_override
            .unwrap_or_else(|| crate::contact::smoothing_at(mu0, lambda))
    }

    /// The smoothing `mu` (N) of the contact rows of this system's load
    /// path at load factor `lambda` (without [`System::smoothing_override`]).
    pub(crate) fn path_mu(&self, lambda: f64) -> f64 {
        crate::contact::smoothing_at(self.path_smoothing(), lambda)
    }

    /// Replaces the model by `model`, a model of the same structure with other
    /// values (loads, stiffnesses, end values, effect parameters), and derives
    /// every cached value again, exactly as [`System::new`] does: the system
    /// then assembles what a new one built from `model` assembles. A model of
    /// another structure ([`Model::same_structure`]) is refused and the system
    /// is left as it was.
    pub fn set_model(&mut self, model: Model) -> Result<(), StructureChange> {
        self.model.same_structure(&model)?;
        // The same structure: the same kernels on the same elements and end
        // rows, so the pattern and its maps stand; the values are derived
        // again, by the function `System::new` derives them with.
        self.model = model;
        self.derive_values();
        Ok(())
    }

    /// The model the system assembles.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Row pointers of the Jacobian's pattern (compressed rows).
    pub fn row_ptr(&self) -> &[usize] {
        &self.row_ptr
    }

    /// Column indices of the Jacobian's pattern (compressed rows), built
    /// on the first call (they follow from the structure alone, so they
    /// stand for the system's life, [`System::set_model`] included).
    pub fn col_idx(&self) -> &[usize] {
        self.col_idx
            .get_or_init(|| (0..self.nnz).map(|k| self.column(k)).collect())
    }

    /// The column of entry `k` of the pattern (compressed rows): an end
    /// row's from its stored columns, an element row's from the element
    /// pattern shifted to the element's first node.
    pub fn column(&self, k: usize) -> usize {
        if k < self.elem_base {
            return self.end_cols[k];
        }
        if k >= self.pl_entry {
            return self.end_cols[self.elem_base + k - self.pl_entry];
        }
        let enz = self.elem_pattern.len();
        let (e, j) = ((k - self.elem_base) / enz, (k - self.elem_base) % enz);
        self.model.layout.node_offset(e) + usize::from(self.elem_pattern[j].1)
    }

    /// A banded solver analysed for the system's pattern
    /// ([`BandedSolver::with_element_columns`]: the end rows' columns and
    /// the element pattern, not every entry's column): what `Newton` and
    /// the end stiffness factor with.
    ///
    /// [`BandedSolver::with_element_columns`]: crate::newton::banded::BandedSolver::with_element_columns
    pub fn banded_solver(
        &self,
    ) -> Result<crate::newton::banded::BandedSolver, crate::newton::banded::PatternError> {
        let layout = self.model.layout;
        crate::newton::banded::BandedSolver::with_element_columns(
            layout,
            &self.row_ptr,
            |k| self.column(k),
            |j| usize::from(self.elem_pattern[j].1),
        )
    }

    /// The CSR entry of end-row entry `j` (counted in `end_cols` order).
    fn end_entry(&self, j: usize) -> usize {
        if j < self.elem_base {
            j
        } else {
            self.pl_entry + j - self.elem_base
        }
    }

    /// The row holding entry `k`.
    fn row_of(&self, k: usize) -> usize {
        self.row_ptr.partition_point(|&p| p <= k) - 1
    }

    /// The scale of entry `k` (`col_scale / row_scale`): what
    /// [`System::evaluate`] multiplies the raw value by.
    pub fn entry_scale(&self, k: usize) -> f64 {
        self.col_scale[self.column(k)] / self.row_scale[self.row_of(k)]
    }

    /// The scale of each equation: the assembly divides row `i` by `row_scale[i]`.
    pub fn row_scale(&self) -> &[f64] {
        &self.row_scale
    }

    /// The scale of each unknown: the scaled unknown `i` is `x[i] / col_scale[i]`.
    pub fn col_scale(&self) -> &[f64] {
        &self.col_scale
    }

    /// Kernel evaluations per term block, for tests that check an absent
    /// effect is never evaluated.
    pub fn evaluations(&self) -> &[usize] {
        &self.evaluations
    }

    /// The global row of end row `i`, counted in [`Model::end_rows`] order.
    pub fn end_row(&self, i: usize) -> usize {
        self.end_row_index[i]
    }

    /// The force rows (`false`) and the moment rows (`true`): every
    /// element's, then the end rows' that are loads.
    pub(crate) fn load_rows(&self) -> impl Iterator<Item = (usize, bool)> + '_ {
        let layout = self.model.layout;
        (0..layout.elements)
            .flat_map(move |e| {
                let o = layout.element_row(e);
                rows::FORCE
                    .map(move |r| (o + r, false))
                    .chain(rows::MOMENT.map(move |r| (o + r, true)))
            })
            .chain(self.end_load_rows.iter().copied())
    }

    /// Number of unknowns (and equations).
    pub fn unknowns(&self) -> usize {
        self.n
    }

    /// Number of stored Jacobian entries.
    pub fn nnz(&self) -> usize {
        self.nnz
    }

    /// Entries per element block.
    pub fn element_nnz(&self) -> usize {
        self.elem_pattern.len()
    }

    /// Whether each element's contact row is on its gap branch at state `x`
    /// and load factor `lambda` (`c g < P`, the guarded node held on the
    /// surface: [`crate::contact::active_force`]; on soil, the element
    /// pressing into it), as the assembly evaluates the rows; `false` for an
    /// element without a row, every entry `false` without a surface. For
    /// the watch of an active set that does not settle
    /// (`newton::active_set`), evaluated only when a run failed: it sums
    /// each contact element's terms again, as [`System::evaluate_raw`] does.
    pub(crate) fn contact_branches(&self, x: &[f64], lambda: f64) -> Vec<bool> {
        let layout = self.model.layout;
        let mut out = vec![false; layout.elements];
        let Some(surface) = self.model.seabed.as_ref() else {
            return out;
        };
        let le = if self.hold_distributed_loads {
            1.0
        } else {
            lambda
        };
        let xe = |e: usize| {
            let o = layout.node_offset(e);
            <&[f64; ELEMENT_INPUTS]>::try_from(x.get(o..o + ELEMENT_INPUTS)?).ok()
        };
        let mut rows = vec![[0.0; NODE_UNKNOWNS]; layout.elements];
        for (b, block) in self.model.blocks.iter().enumerate() {
            let k = self.kernels[b];
            for (i, &e) in block.elements.iter().enumerate() {
                let Some(xl) = xe(e).filter(|_| self.model.has_contact(e)) else {
                    continue;
                };
                let mut params = [0.0; MAX_ELEMENT_PARAMS];
                let params = self.model.element_params_at(b, i, le, xl, &mut params);
                (k.residual)(xl, params, &mut rows[e]);
            }
        }
        let mu = self.contact_mu(self.path_smoothing(), lambda);
        let constants = |e: usize| crate::contact::RowConstants::of(&self.model, e, le, mu);
        for (e, rl) in rows.iter_mut().enumerate() {
            let Some(xl) = xe(e).filter(|_| self.model.has_contact(e)) else {
                continue;
            };
            out[e] = crate::contact::transform_rows(surface, &constants(e), xl, rl, None).is_some();
        }
        out
    }

    /// Unscaled residual, and (when `vals` is given) unscaled Jacobian values, at
    /// `x` and load factor `lambda`.
    pub fn evaluate_raw(
        &mut self,
        x: &[f64],
        lambda: f64,
        res: &mut [f64],
        mut vals: Option<&mut [f64]>,
    ) {
        let layout = self.model.layout;
        res.fill(0.0);
        if let Some(v) = vals.as_deref_mut() {
            v.fill(0.0);
        }
        let enz = self.elem_pattern.len();
        for b in 0..self.model.blocks.len() {
            let k = self.kernels[b];
            let count = self.model.blocks[b].elements.len();
            self.evaluations[b] += count;
            for i in 0..count {
                let e = self.model.blocks[b].elements[i];
                let le = if self.hold_distributed_loads {
                    1.0
                } else {
                    lambda
                };
                let o = layout.node_offset(e);
                let Ok(xl) = <&[f64; ELEMENT_INPUTS]>::try_from(&x[o..o + ELEMENT_INPUTS]) else {
                    continue;
                };
                let mut params = [0.0; MAX_ELEMENT_PARAMS];
                let params = self.model.element_params_at(b, i, le, xl, &mut params);
                let r0 = layout.element_row(e);
                let Ok(rl) =
                    <&mut [f64; NODE_UNKNOWNS]>::try_from(&mut res[r0..r0 + NODE_UNKNOWNS])
                else {
                    continue;
                };
                match vals.as_deref_mut() {
                    Some(v) => {
                        let jac = &mut self.scratch.jac[..k.pattern.len()];
                        (k.eval)(xl, params, rl, jac);
                        let base = self.elem_base + e * enz;
                        for (j, &m) in jac.iter().zip(&self.block_maps[b]) {
                            v[base + m] += j;
                        }
                    }
                    None => (k.residual)(xl, params, rl),
                }
            }
        }
        // The contact rows, on each element's summed terms as the assembly
        // applies them: gathered into a dense block, transformed, put back.
        if let Some(seabed) = self.model.seabed.as_ref() {
            let mu = self.contact_mu(self.path_smoothing(), lambda);
            let le = if self.hold_distributed_loads {
                1.0
            } else {
                lambda
            };
            for e in (0..layout.elements).filter(|&e| self.model.has_contact(e)) {
                let o = layout.node_offset(e);
                let Ok(xl) = <&[f64; ELEMENT_INPUTS]>::try_from(&x[o..o + ELEMENT_INPUTS]) else {
                    continue;
                };
                let r0 = layout.element_row(e);
                let Ok(rl) =
                    <&mut [f64; NODE_UNKNOWNS]>::try_from(&mut res[r0..r0 + NODE_UNKNOWNS])
                else {
                    continue;
                };
                match vals.as_deref_mut() {
                    Some(v) => {
                        let base = self.elem_base + e * enz;
                        let mut dense = [0.0; ELEMENT_BLOCK];
                        for (k, &g) in self.elem_gather.iter().enumerate() {
                            dense[usize::from(g)] = v[base + k];
                        }
                        crate::contact::transform_rows(
                            seabed,
                            &crate::contact::RowConstants::of(&self.model, e, le, mu),
                            xl,
                            rl,
                            Some(&mut dense),
                        );
                        for (k, &g) in self.elem_gather.iter().enumerate() {
                            v[base + k] = dense[usize::from(g)];
                        }
                    }
                    None => {
                        crate::contact::transform_rows(
                            seabed,
                            &crate::contact::RowConstants::of(&self.model, e, le, mu),
                            xl,
                            rl,
                            None,
                        );
                    }
                }
            }
        }
        // Split borrows: the model is read while the parameter buffer is written,
        // so no row is cloned inside the Newton loop.
        let System {
            model,
            end_kernels,
            end_maps,
            end_row_index,
            scratch: Scratch { params, jac, .. },
            ..
        } = self;
        let n_p0 = model.p0_rows.len();
        for (i, row) in model.p0_rows.iter().chain(model.pl_rows.iter()).enumerate() {
            debug_assert!(i < n_p0 || row.end == crate::ends::End::PL);
            let xl = end_input(&layout, row, x);
            let gr = end_row_index[i];
            for (t, k) in end_kernels[i].iter().enumerate() {
                Model::end_params(row, t, lambda, params);
                match vals.as_deref_mut() {
                    Some(v) => {
                        let jac = &mut jac[..k.pattern.len()];
                        res[gr] += (k.eval)(&xl, params, jac);
                        for (j, &m) in jac.iter().zip(&end_maps[i][t]) {
                            v[m] += j;
                        }
                    }
                    None => res[gr] += (k.residual)(&xl, params),
                }
            }
        }
    }

    /// Scaled residual (and scaled Jacobian values, CSR in the order of
    /// `row_ptr` / `col_idx`): `R⁻¹ r` and `R⁻¹ J C`. The same numbers as
    /// [`System::evaluate_raw`] followed by the scaling, to the last bit.
    pub fn evaluate(&mut self, x: &[f64], lambda: f64, res: &mut [f64], vals: Option<&mut [f64]>) {
        match vals {
            Some(vals) => {
                let gather = std::mem::take(&mut self.elem_gather);
                let mut sink = CsrSink {
                    vals,
                    elem_base: self.elem_base,
                    gather: &gather,
                };
                self.assemble(x, lambda, res, Some(&mut sink));
                self.elem_gather = gather;
            }
            None => self.assemble::<CsrSink>(x, lambda, res, None),
        }
    }

    /// Scaled residual, and the scaled Jacobian handed to `sink` (end rows,
    /// then element blocks in element order).
    pub fn evaluate_into<S: JacobianSink>(
        &mut self,
        x: &[f64],
        lambda: f64,
        res: &mut [f64],
        sink: &mut S,
    ) {
        self.assemble(x, lambda, res, Some(sink));
    }

    /// The element-by-element loop of [`System::evaluate`] and
    /// [`System::evaluate_into`]; without a sink, the residual alone.
    fn assemble<S: JacobianSink>(
        &mut self,
        x: &[f64],
        lambda: f64,
        res: &mut [f64],
        sink: Option<&mut S>,
    ) {
        self.count_evaluations();
        let mut scratch = std::mem::take(&mut self.scratch);
        self.evaluate_part(&mut scratch, x, lambda, Part::All, res, sink);
        self.scratch = scratch;
    }

    /// Counts one evaluation of every element term.
    fn count_evaluations(&mut self) {
        for (count, block) in self.evaluations.iter_mut().zip(&self.model.blocks) {
            *count += block.elements.len();
        }
    }

    /// Scratch buffers for [`System::evaluate_part`] on another thread.
    pub fn scratch(&self) -> Scratch {
        Scratch::new(self.scratch.params.capacity(), self.scratch.jac.len())
    }

    /// The first global row of [`Part::Bottom`] `{ from }`: element `from`'s
    /// first row (every row before it belongs to [`Part::Top`] `{ elements: from }`).
    pub fn part_row(&self, from: usize) -> usize {
        self.model.layout.element_row(from)
    }

    /// Counts one evaluation of every element term, for a whole evaluation
    /// done by parts with [`System::evaluate_part`].
    pub fn count_part_evaluations(&mut self) {
        self.count_evaluations();
    }

    /// [`System::evaluate`] / [`System::evaluate_into`] for one part of the
    /// rows, with the caller's scratch buffers, so that two parts can be
    /// assembled at once on two threads. `res` holds the part's rows only
    /// (`0..part_row(from)` for the top, `part_row(from)..n` for the bottom).
    /// The same numbers, row by row, as the whole evaluation. Evaluation
    /// counts are left to [`System::count_part_evaluations`].
    pub fn evaluate_part<S: JacobianSink>(
        &self,
        scratch: &mut Scratch,
        x: &[f64],
        lambda: f64,
        part: Part,
        res: &mut [f64],
        mut sink: Option<&mut S>,
    ) {
        let layout = self.model.layout;
        let le = if self.hold_distributed_loads {
            1.0
        } else {
            lambda
        };
        let mu = self.contact_mu(self.path_smoothing(), lambda);
        let System {
            model,
            kernels,
            end_kernels,
            row_ptr,
            end_maps,
            end_row_index,
            row_scale,
            col_scale,
            end_entry_scale,
            elem_base,
            pl_entry,
            element_terms,
            element_terms_ptr,
            element_kind,
            kind_lanes,
            dense_scale,
            elem_row_scale,
            uniform_scales,
            isa,
            simd,
            ..
        } = self;
        let Scratch {
            params,
            jac,
            blocks,
        } = scratch;
        let ElementBlocks {
            raws,
            block,
            element_scale,
        } = &mut **blocks.get_or_insert_with(|| {
            Box::new(ElementBlocks {
                raws: std::array::from_fn(|_| CacheLines([0.0; ELEMENT_BLOCK])),
                block: CacheLines([0.0; ELEMENT_BLOCK]),
                element_scale: [0.0; ELEMENT_BLOCK],
            })
        });
        let ne = layout.elements;
        let n_p0 = model.p0_rows.len();
        // Which end rows and elements, and the first global row `res` holds.
        let (ends, elements, row0, descending) = match part {
            Part::All => (0..n_p0 + model.pl_rows.len(), 0..ne, 0, false),
            Part::Top { elements } => (0..n_p0, 0..elements.min(ne), 0, false),
            Part::Bottom { from } => (
                n_p0..n_p0 + model.pl_rows.len(),
                from.min(ne)..ne,
                layout.element_row(from.min(ne)),
                true,
            ),
        };
        // End rows first: a sink may eliminate the P0 rows with element 0
        // (and the PL rows with the last element, from the bottom).
        for (i, row) in model
            .p0_rows
            .iter()
            .chain(model.pl_rows.iter())
            .enumerate()
            .skip(ends.start)
            .take(ends.len())
        {
            let xl = end_input(&layout, row, x);
            let gr = end_row_index[i];
            let entries = row_ptr[gr]..row_ptr[gr + 1];
            let mut v = [0.0; END_INPUTS];
            let mut r = 0.0;
            for (t, k) in end_kernels[i].iter().enumerate() {
                Model::end_params(row, t, lambda, params);
                if sink.is_some() {
                    let jac = &mut jac[..k.pattern.len()];
                    r += (k.eval)(&xl, params, jac);
                    for (j, &m) in jac.iter().zip(&end_maps[i][t]) {
                        v[m - entries.start] += j;
                    }
                } else {
                    r += (k.residual)(&xl, params);
                }
            }
            res[gr - row0] = r / row_scale[gr];
            if let Some(sink) = sink.as_deref_mut() {
                let v = &mut v[..entries.len()];
                let first = if entries.start < *elem_base {
                    entries.start
                } else {
                    entries.start - pl_entry + elem_base
                };
                let scales = &end_entry_scale[first..first + entries.len()];
                for (v, s) in v.iter_mut().zip(scales) {
                    *v *= s;
                }
                sink.end_row(gr, entries, v, res[gr - row0]);
            }
        }
        // `raw` sums the element's terms; `scale_out` writes it scaled into
        // `block` for the sink and leaves `raw` zero for the next element, so
        // no pass zeroes or scales the block on its own. One `raw` per lane:
        // a lane batch evaluates the terms of `LANES` elements together.
        let block = &mut block.0;
        let mut element_params = [0.0; MAX_ELEMENT_PARAMS];
        let assembling = sink.is_some();
        let element_x = |e: usize| {
            let o = layout.node_offset(e);
            <&[f64; ELEMENT_INPUTS]>::try_from(x.get(o..o + ELEMENT_INPUTS)?).ok()
        };
        // Terms `first..` of element `e` added onto `rl` and `raw` (which
        // hold its terms before `first`), then its rows scaled into `res`
        // and its block handed to the sink.
        let mut finish = |e: usize,
                          xl: &[f64; ELEMENT_INPUTS],
                          first: usize,
                          rl: &mut [f64; NODE_UNKNOWNS],
                          raw: &mut [f64; ELEMENT_BLOCK]| {
            let o = layout.node_offset(e);
            // A sink's own rows are likely out of cache (the solver's store
            // is larger than L2): their lines are asked for now and arrive
            // while the kernels run, instead of stalling the scaling pass.
            // Asked for once: the rows are written after the kernels.
            let in_cache = sink.as_deref().is_some_and(|s| s.destination_in_cache());
            let destination = sink.as_deref_mut().and_then(|s| s.element_destination(e));
            if let Some(rows) = destination.as_deref()
                && !in_cache
            {
                prefetch_block(rows);
            }
            let terms = &element_terms[element_terms_ptr[e]..element_terms_ptr[e + 1]];
            for (t, &(b, i)) in terms.iter().enumerate().skip(first) {
                let k = kernels[b];
                let p = if model.params_static(b) {
                    // No load rate and no current table: `fixed + λ · 0` is
                    // `fixed` (up to the sign of a zero), read in place.
                    model.blocks[b].fixed.get(i).unwrap_or(&[])
                } else {
                    model.element_params_ramped(
                        b,
                        i,
                        le,
                        xl,
                        model.ramped_params(b),
                        &mut element_params,
                    )
                };
                if assembling {
                    // `raw` is zero on entry (`scale_out` leaves it so): the
                    // first term may store its entries instead of adding them.
                    match (t, k.set_block) {
                        (0, Some(set_block)) => set_block(*simd, xl, p, rl, raw),
                        _ => (k.add_block)(*simd, xl, p, rl, raw),
                    }
                } else {
                    (k.residual)(xl, p, rl);
                }
            }
            if let Some(seabed) = model.seabed.as_ref()
                && model.has_contact(e)
            {
                let raw = assembling.then_some(&mut raw[..]);
                crate::contact::transform_rows(
                    seabed,
                    &crate::contact::RowConstants::of(model, e, le, mu),
                    xl,
                    rl,
                    raw,
                );
            }
            let r0 = layout.element_row(e);
            let scales = if *uniform_scales {
                &elem_row_scale[..]
            } else {
                &row_scale[r0..r0 + NODE_UNKNOWNS]
            };
            for (r, s) in rl.iter_mut().zip(scales) {
                *r /= s;
            }
            res[r0 - row0..r0 - row0 + NODE_UNKNOWNS].copy_from_slice(rl);
            if assembling {
                let scale = if *uniform_scales {
                    dense_scale
                } else {
                    for (pos, s) in element_scale.iter_mut().enumerate() {
                        let (r, c) = (pos / ELEMENT_INPUTS, pos % ELEMENT_INPUTS);
                        *s = col_scale[o + c] / row_scale[r0 + r];
                    }
                    &*element_scale
                };
                let written = match destination {
                    Some(rows) => {
                        scale_out(*isa, raw, scale, rows);
                        true
                    }
                    None => false,
                };
                if let Some(sink) = sink.as_deref_mut() {
                    if written {
                        sink.element_written(e, rl);
                    } else {
                        scale_out(*isa, raw, scale, block);
                        sink.element(e, block, rl);
                    }
                }
            }
        };
        // The bottom part hands its elements over last first.
        let element_at = |j: usize| {
            if descending {
                elements.end - 1 - j
            } else {
                elements.start + j
            }
        };
        let mut lane_params = [[0.0; MAX_ELEMENT_PARAMS]; LANES];
        let mut j = 0;
        while j < elements.len() {
            if j + LANES <= elements.len()
                && let Some(batch) = lane_batch(
                    std::array::from_fn(|l| element_at(j + l)),
                    element_kind,
                    kind_lanes,
                    element_terms_ptr,
                    assembling,
                )
                && let Some(xs) = lane_inputs(batch.elements, &element_x)
            {
                // `LANES` elements with the same terms: each term evaluated
                // for all of them at once where it has a lane copy, else
                // element by element; the bits of the element-by-element
                // loop either way.
                let mut rls = [[0.0; NODE_UNKNOWNS]; LANES];
                for t in 0..batch.terms {
                    let slots: [(usize, usize); LANES] =
                        std::array::from_fn(|l| element_terms[batch.starts[l] + t]);
                    let k = kernels[slots[0].0];
                    let mut p: [&[f64]; LANES] = [&[]; LANES];
                    for (((p, buf), &(b, i)), x) in
                        p.iter_mut().zip(&mut lane_params).zip(&slots).zip(xs)
                    {
                        *p = if model.params_static(b) {
                            model.blocks[b].fixed.get(i).unwrap_or(&[])
                        } else {
                            model.element_params_ramped(b, i, le, x, model.ramped_params(b), buf)
                        };
                    }
                    let blocks = raws.each_mut().map(|r| &mut r.0);
                    match (assembling, t == 0 && k.set_block.is_some()) {
                        (true, true) => match k.set_block_lanes {
                            Some(f) => f(*simd, xs, p, &mut rls, blocks),
                            None => {
                                if let Some(set_block) = k.set_block {
                                    for ((x, p), (rl, raw)) in
                                        xs.iter().zip(p).zip(rls.iter_mut().zip(blocks))
                                    {
                                        set_block(*simd, x, p, rl, raw);
                                    }
                                }
                            }
                        },
                        (true, false) => match k.add_block_lanes {
                            Some(f) => f(*simd, xs, p, &mut rls, blocks),
                            None => {
                                for ((x, p), (rl, raw)) in
                                    xs.iter().zip(p).zip(rls.iter_mut().zip(blocks))
                                {
                                    (k.add_block)(*simd, x, p, rl, raw);
                                }
                            }
                        },
                        (false, _) => match k.residual_lanes {
                            Some(f) => f(*simd, xs, p, &mut rls),
                            None => {
                                for ((x, p), rl) in xs.iter().zip(p).zip(rls.iter_mut()) {
                                    (k.residual)(x, p, rl);
                                }
                            }
                        },
                    }
                }
                for (l, (rl, raw)) in rls.iter_mut().zip(raws.iter_mut()).enumerate() {
                    finish(batch.elements[l], xs[l], batch.terms, rl, &mut raw.0);
                }
                j += LANES;
                continue;
            }
            let e = element_at(j);
            j += 1;
            let Some(xl) = element_x(e) else {
                continue;
            };
            let mut rl = [0.0; NODE_UNKNOWNS];
            finish(e, xl, 0, &mut rl, &mut raws[0].0);
        }
    }

    /// Sets each ramped end row's start value to its value in state `x`, so that
    /// `x` solves the end rows at `λ = 0`.
    pub fn anchor_start(&mut self, x: &[f64]) {
        let n_p0 = self.model.p0_rows.len();
        let count = n_p0 + self.model.pl_rows.len();
        for i in 0..count {
            let row = if i < n_p0 {
                self.model.p0_rows[i].clone()
            } else {
                self.model.pl_rows[i - n_p0].clone()
            };
            let Some(ramp) = row.ramp else { continue };
            let xl = end_input(&self.model.layout, &row, x);
            // A prescribed rotation is measured from the start's own end
            // attitude along the path (`MovingReference`), so it starts at 0.
            let reference = match row.terms.as_slice() {
                [(EndRow::Rotation | EndRow::RotationZero, p)] => {
                    let q = quat::normalised([xl[3], xl[4], xl[5], xl[6]]);
                    let to = [p[0], p[1], p[2], p[3]];
                    q.iter()
                        .all(|v| v.is_finite())
                        .then_some(MovingReference { from: q, to })
                }
                _ => None,
            };
            // Row = g(x) - coef * value: evaluate with value 0 to get g(x).
            let mut g = 0.0;
            for (t, k) in self.end_kernels[i].iter().enumerate() {
                self.scratch.params.clear();
                self.scratch.params.extend_from_slice(&row.terms[t].1);
                if t == ramp.term {
                    self.scratch.params[ramp.index] = 0.0;
                    if let Some(m) = reference {
                        self.scratch.params[..4].copy_from_slice(&m.from);
                    }
                }
                g += (k.residual)(&xl, &self.scratch.params);
            }
            let target = if i < n_p0 {
                &mut self.model.p0_rows[i]
            } else {
                &mut self.model.pl_rows[i - n_p0]
            };
            if let Some(r) = target.ramp.as_mut() {
                r.start = g / r.coef;
                r.reference = reference;
            }
        }
        // The seabed starts where it does not cut the start state
        // (`Seabed::offset_at`).
        let layout = self.model.layout;
        let mut lowest = f64::INFINITY;
        let guarded = (0..layout.elements)
            .filter(|&e| self.model.has_contact(e))
            .map(|e| layout.node_offset(self.model.contact_node(e)))
            .map(|o| [x[o], x[o + 1], x[o + 2]]);
        match self.model.seabed.as_ref() {
            Some(Surface::Plane(seabed)) => {
                let n = seabed.normal();
                for r in guarded {
                    lowest = lowest.min(crate::vec3::dot(n, r));
                }
            }
            // On a grid, the lowest vertical gap (`Bathymetry::shift_at`).
            Some(Surface::Grid(grid)) => {
                for r in guarded {
                    lowest = lowest.min(r[2] - grid.height_at(r[0], r[1]));
                }
            }
            // In a hole, the farthest node from the path
            // (`Wellbore::clearance_at`): `lowest` is its distance.
            Some(Surface::Hole(hole)) => {
                lowest = guarded
                    .map(|r| hole.project(r).distance)
                    .fold(0.0, f64::max);
            }
            None => {}
        }
        // And a margin below it: a start resting on the plane at zero load has
        // every node at `g = 0` with `P = 0`, the degenerate point where the
        // min row's branches meet and semi-smooth Newton cycles between them;
        // from below, nodes touch down one by one as the plane rises.
        let margin = START_MARGIN * self.model.scales.length;
        match self.model.seabed.as_mut() {
            Some(Surface::Plane(seabed)) => {
                seabed.start = Some(seabed.offset().min(lowest) - margin);
            }
            Some(Surface::Grid(grid)) => grid.start = Some(lowest.min(0.0) - margin),
            // A start inside the hole keeps its clearance (no node is at the
            // wall with zero force: the start is off the wall or the hole
            // narrows onto it); one that is not widens the hole at load
            // factor 0 to its farthest node and the margin.
            Some(Surface::Hole(hole)) => {
                let c = hole.clearance();
                hole.start = Some(if lowest < c { c } else { lowest + margin });
            }
            None => {}
        }
    }

    /// Element rows of element `e`, global indices.
    pub fn element_rows(&self, e: usize) -> std::ops::Range<usize> {
        let r0 = self.model.layout.element_row(e);
        r0..r0 + NODE_UNKNOWNS
    }
}

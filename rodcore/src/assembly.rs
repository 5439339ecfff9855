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

use crate::error::StructureChange;
use crate::isa::{Isa, detect_isa};
use crate::kernel::{
    ElementKernel, EndRow, EndRowKernel, KernelSet, LANES, MAX_ELEMENT_PARAMS, Simd,
};
use crate::layout::{ELEMENT_INPUTS, END_INPUTS, NODE_UNKNOWNS, node, rows};
use crate::model::{EndRowInstance, Model, MovingReference, Quantity};
use crate::quat;
use std::collections::BTreeSet;
use std::ops::Range;

/// Entries of an element's dense Jacobian block: its 14 rows against the 28
/// unknowns of nodes `e` and `e + 1`, row-major.
pub const ELEMENT_BLOCK: usize = NODE_UNKNOWNS * ELEMENT_INPUTS;

/// Receives the scaled Jacobian from [`System::evaluate_into`]: every end row
/// first (P0 rows, then PL rows), then every element block in element order.
pub trait JacobianSink {
    /// End row `row` (global index): the values of its CSR entries `entries`
    /// (`System::row_ptr[row]..System::row_ptr[row + 1]`), scaled, and the
    /// row's scaled residual `res` (a solver may reduce the Newton step's
    /// right-hand side as it eliminates).
    fn end_row(&mut self, row: usize, entries: Range<usize>, vals: &[f64], res: f64);
    /// Element `e`'s block, scaled (structural zeros are zero), and its 14
    /// rows' scaled residual.
    fn element(&mut self, e: usize, block: &[f64; ELEMENT_BLOCK], res: &[f64; NODE_UNKNOWNS]);
    /// Where the sink keeps element `e`'s block in exactly the form
    /// [`JacobianSink::element`] hands it over (14 × 28 row-major, every
    /// entry), if it does: the assembly then scales the block straight into
    /// it, one pass instead of a scaling pass and a copy, and calls
    /// [`JacobianSink::element_written`] instead of `element`. `None` (the
    /// default): `element` is called.
    fn element_destination(&mut self, e: usize) -> Option<&mut [f64; ELEMENT_BLOCK]> {
        let _ = e;
        None
    }
    /// Element `e`'s scaled block is in its [`JacobianSink::element_destination`];
    /// its 14 rows' scaled residual.
    fn element_written(&mut self, e: usize, res: &[f64; NODE_UNKNOWNS]) {
        let _ = (e, res);
    }
    /// Whether [`JacobianSink::element_destination`] is likely in cache (an
    /// elimination window) rather than in a store larger than the caches,
    /// whose lines the assembly then asks for before the kernels run.
    fn destination_in_cache(&self) -> bool {
        false
    }
}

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

/// Per-thread buffers of the kernel calls: end-row parameters and one term's
/// Jacobian. (Element parameters are filled into a buffer on the stack.)
#[derive(Default)]
pub struct Scratch {
    params: Vec<f64>,
    jac: Vec<f64>,
}

/// The CSR values of [`System::evaluate`] as a sink.
struct CsrSink<'a> {
    vals: &'a mut [f64],
    elem_base: usize,
    /// Per element-pattern entry, its position in the dense block.
    gather: &'a [u16],
}

impl JacobianSink for CsrSink<'_> {
    fn end_row(&mut self, _row: usize, entries: Range<usize>, vals: &[f64], _res: f64) {
        self.vals[entries].copy_from_slice(vals);
    }

    fn element(&mut self, e: usize, block: &[f64; ELEMENT_BLOCK], _res: &[f64; NODE_UNKNOWNS]) {
        let enz = self.gather.len();
        let base = self.elem_base + e * enz;
        for (v, &g) in self.vals[base..base + enz].iter_mut().zip(self.gather) {
            *v = block[usize::from(g)];
        }
    }
}

/// `out = raw * scale` entry by entry, and `raw = 0`: the scaled block for the
/// sink and a clean accumulator for the next element, in one pass over the
/// block (a separate zeroing and scaling pass cost about as much as the bare
/// rod's kernel on the landing string).
#[inline(always)]
fn scale_out_body(
    raw: &mut [f64; ELEMENT_BLOCK],
    scale: &[f64; ELEMENT_BLOCK],
    out: &mut [f64; ELEMENT_BLOCK],
) {
    for ((r, s), o) in raw.iter_mut().zip(scale).zip(out.iter_mut()) {
        *o = *r * s;
        *r = 0.0;
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn scale_out_avx512(
    raw: &mut [f64; ELEMENT_BLOCK],
    scale: &[f64; ELEMENT_BLOCK],
    out: &mut [f64; ELEMENT_BLOCK],
) {
    scale_out_body(raw, scale, out);
}

fn scale_out(
    isa: Isa,
    raw: &mut [f64; ELEMENT_BLOCK],
    scale: &[f64; ELEMENT_BLOCK],
    out: &mut [f64; ELEMENT_BLOCK],
) {
    #[cfg(target_arch = "x86_64")]
    if isa == Isa::Avx512 {
        // SAFETY: `Isa::Avx512` is only ever detected on a CPU that reports
        // AVX-512F (`crate::isa::detect_isa`).
        return unsafe { scale_out_avx512(raw, scale, out) };
    }
    let _ = isa;
    scale_out_body(raw, scale, out);
}

/// An element block on whole cache lines: the scaling pass reads and writes
/// it 64 bytes at a time.
#[repr(align(64))]
struct CacheLines([f64; ELEMENT_BLOCK]);

/// Asks for the cache lines of `rows` ahead of writing them (a hint: no
/// effect on any value).
#[inline(always)]
fn prefetch_block(rows: &[f64; ELEMENT_BLOCK]) {
    #[cfg(target_arch = "x86_64")]
    for line in rows.chunks(8) {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        // SAFETY: a prefetch reads nothing and cannot fault; the address is
        // inside `rows`. (SSE, which it needs, is part of x86_64.)
        unsafe { _mm_prefetch::<_MM_HINT_T0>(line.as_ptr().cast()) };
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = rows;
}

/// `LANES` elements whose terms are evaluated together ([`lane_batch`]).
struct LaneBatch {
    elements: [usize; LANES],
    /// Where each element's terms start in `System::element_terms`.
    starts: [usize; LANES],
    /// Terms per element.
    terms: usize,
}

/// Elements `es` as a lane batch, if they have the same terms (the same
/// kernels in the same order: one [`System`] `element_kind`) and that kind
/// has a lane copy of what is evaluated (`lanes[kind]`: the block copies
/// with a sink, else `residual_lanes`).
fn lane_batch(
    es: [usize; LANES],
    element_kind: &[u32],
    lanes: &[[bool; 2]],
    element_terms_ptr: &[usize],
    assembling: bool,
) -> Option<LaneBatch> {
    let kind = *element_kind.get(es[0])?;
    for &e in &es[1..] {
        if *element_kind.get(e)? != kind {
            return None;
        }
    }
    if !lanes.get(kind as usize)?[usize::from(!assembling)] {
        return None;
    }
    let starts = es.map(|e| element_terms_ptr[e]);
    Some(LaneBatch {
        elements: es,
        starts,
        terms: element_terms_ptr[es[0] + 1] - starts[0],
    })
}

/// Each element's kind (elements of one kind have the same kernels in the
/// same order), and per kind whether one of its kernels has a block lane
/// copy, and a residual one.
fn element_kinds(
    element_terms: &[(usize, usize)],
    element_terms_ptr: &[usize],
    kernels: &[&ElementKernel],
) -> (Vec<u32>, Vec<[bool; 2]>) {
    // Each kind's first element's terms: what later elements are compared with.
    let mut kinds: Vec<&[(usize, usize)]> = Vec::new();
    let mut lanes = Vec::new();
    let same = |a: &[(usize, usize)], b: &[(usize, usize)]| {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(&(x, _), &(y, _))| std::ptr::eq(kernels[x], kernels[y]))
    };
    let element_kind = element_terms_ptr
        .windows(2)
        .map(|w| {
            let terms = &element_terms[w[0]..w[1]];
            let kind = match kinds.iter().position(|k| same(k, terms)) {
                Some(i) => i,
                None => {
                    let any =
                        |f: fn(&ElementKernel) -> bool| terms.iter().any(|&(b, _)| f(kernels[b]));
                    lanes.push([
                        any(|k| k.set_block_lanes.is_some() || k.add_block_lanes.is_some()),
                        any(|k| k.residual_lanes.is_some()),
                    ]);
                    kinds.push(terms);
                    kinds.len() - 1
                }
            };
            kind as u32
        })
        .collect();
    (element_kind, lanes)
}

/// The unknowns of elements `es`, if every one has them.
fn lane_inputs<'x>(
    es: [usize; LANES],
    element_x: &impl Fn(usize) -> Option<&'x [f64; ELEMENT_INPUTS]>,
) -> Option<[&'x [f64; ELEMENT_INPUTS]; LANES]> {
    let [a, b, c, d] = es.map(element_x);
    Some([a?, b?, c?, d?])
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
/// kernel instances, parameter fills) is derived there from the model. A new
/// model of the same structure replaces the old one only through
/// [`System::set_model`], which derives them again.
pub struct System<'k> {
    pub(crate) model: Model,
    set: &'k dyn KernelSet,
    kernels: Vec<&'k ElementKernel>,
    end_kernels: Vec<Vec<&'k EndRowKernel>>,
    n: usize,
    pub(crate) row_ptr: Vec<usize>,
    pub(crate) col_idx: Vec<usize>,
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
    entry_scale: Vec<f64>,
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
    isa: Isa,
    /// The CPU's vector level, for the kernels' vector copies.
    simd: Simd,
    /// Per term block: no parameter moves with the load factor and no current
    /// table rewrites any, so every evaluation reads the slot's parameters in
    /// place instead of filling them.
    static_params: Vec<bool>,
    /// Per term block: the parameters that do move with the load factor
    /// ([`Model::ramped_params`]), the only ones a fill computes.
    ramped_params: Vec<Vec<crate::model::Ramped>>,
    /// Kernel evaluations per term, counted for tests that check an absent effect
    /// is never evaluated.
    evaluations: Vec<usize>,
    /// Hold the distributed loads at full value and let `lambda` ramp only the
    /// end rows (the boundary-condition homotopy of `solution::solve`).
    pub(crate) hold_distributed_loads: bool,
}

impl<'k> System<'k> {
    /// Builds the system of `model` with the kernels of `set`: the Jacobian pattern,
    /// the row and unknown scales and every parameter fill, derived once here.
    pub fn new(model: Model, set: &'k dyn KernelSet) -> System<'k> {
        let layout = model.layout;
        let n = layout.unknowns();
        let kernels: Vec<&ElementKernel> =
            model.blocks.iter().map(|b| set.element(b.term)).collect();
        // Union of the element terms' local patterns, as a mask over the dense
        // block: row-major `(row, column)` order is dense-position order.
        let dense_pos = |&(r, c): &(u8, u8)| usize::from(r) * ELEMENT_INPUTS + usize::from(c);
        let mut in_union = [false; ELEMENT_BLOCK];
        for k in &kernels {
            for e in k.pattern {
                if let Some(m) = in_union.get_mut(dense_pos(e)) {
                    *m = true;
                }
            }
        }
        let mut union_index = [0usize; ELEMENT_BLOCK];
        let mut elem_pattern: Vec<(u8, u8)> = Vec::with_capacity(ELEMENT_BLOCK);
        for (pos, _) in in_union.iter().enumerate().filter(|(_, m)| **m) {
            union_index[pos] = elem_pattern.len();
            elem_pattern.push(((pos / ELEMENT_INPUTS) as u8, (pos % ELEMENT_INPUTS) as u8));
        }
        let block_maps: Vec<Vec<usize>> = kernels
            .iter()
            .map(|k| {
                k.pattern
                    .iter()
                    .map(|e| union_index.get(dense_pos(e)).copied().unwrap_or(0))
                    .collect()
            })
            .collect();
        let end_kernels: Vec<Vec<&EndRowKernel>> = model
            .end_rows()
            .map(|r| r.terms.iter().map(|(kind, _)| set.end_row(*kind)).collect())
            .collect();

        let mut row_ptr = vec![0usize];
        let mut col_idx = Vec::new();
        let mut end_maps = Vec::new();
        let mut end_row_index = Vec::new();
        let global_col = |row: &EndRowInstance, c: u8| -> usize {
            let node_index = match row.end {
                crate::ends::End::P0 => 0,
                crate::ends::End::PL => layout.elements,
            };
            if (c as usize) < NODE_UNKNOWNS {
                layout.node_offset(node_index) + c as usize
            } else {
                layout.tau_index().unwrap_or(0)
            }
        };
        let mut push_end_row = |row: &EndRowInstance,
                                ks: &Vec<&EndRowKernel>,
                                row_ptr: &mut Vec<usize>,
                                col_idx: &mut Vec<usize>| {
            let cols: BTreeSet<usize> = ks
                .iter()
                .flat_map(|k| k.pattern.iter().map(|&c| global_col(row, c)))
                .collect();
            let cols: Vec<usize> = cols.into_iter().collect();
            let start = col_idx.len();
            let maps = ks
                .iter()
                .map(|k| {
                    k.pattern
                        .iter()
                        .map(|&c| start + cols.binary_search(&global_col(row, c)).unwrap_or(0))
                        .collect()
                })
                .collect();
            end_row_index.push(row_ptr.len() - 1);
            col_idx.extend(cols);
            row_ptr.push(col_idx.len());
            end_maps.push(maps);
        };
        let n_p0 = model.p0_rows.len();
        for (i, row) in model.p0_rows.iter().enumerate() {
            push_end_row(row, &end_kernels[i], &mut row_ptr, &mut col_idx);
        }
        let elem_base = col_idx.len();
        // The pattern is sorted row-major: each row's entries are one run.
        // (Filtering the whole pattern for every row of every element was
        // half the cost of `System::new` on a small rod.)
        let row_runs: [Range<usize>; NODE_UNKNOWNS] = std::array::from_fn(|r| {
            let start = elem_pattern.partition_point(|p| usize::from(p.0) < r);
            start..elem_pattern.partition_point(|p| usize::from(p.0) <= r)
        });
        col_idx.reserve(layout.elements * elem_pattern.len());
        for e in 0..layout.elements {
            let off = layout.node_offset(e);
            for run in &row_runs {
                col_idx.extend(elem_pattern[run.clone()].iter().map(|p| off + p.1 as usize));
                row_ptr.push(col_idx.len());
            }
        }
        for (i, row) in model.pl_rows.iter().enumerate() {
            push_end_row(row, &end_kernels[n_p0 + i], &mut row_ptr, &mut col_idx);
        }
        debug_assert_eq!(row_ptr.len(), n + 1);

        // Scales: unknowns by their natural size, rows by the size of their terms.
        let sc = model.scales;
        let mut col_scale = vec![1.0; n];
        for i in 0..layout.nodes() {
            let o = layout.node_offset(i);
            for j in node::R {
                col_scale[o + j] = sc.length;
            }
            for j in node::DQ {
                col_scale[o + j] = 1.0 / sc.length;
            }
            for j in node::N {
                col_scale[o + j] = sc.force;
            }
        }
        if let Some(t) = layout.tau_index() {
            col_scale[t] = sc.moment;
        }
        let mut row_scale = vec![1.0; n];
        for e in 0..layout.elements {
            let o = layout.element_row(e);
            for r in rows::POSITION {
                row_scale[o + r] = sc.length;
            }
            row_scale[o + rows::NORMALISATION] = 1.0 / sc.length;
            for r in rows::FORCE {
                row_scale[o + r] = sc.force;
            }
            for r in rows::MOMENT {
                row_scale[o + r] = sc.moment;
            }
        }
        for (i, row) in model.end_rows().enumerate() {
            row_scale[end_row_index[i]] = match row.quantity {
                Quantity::Position => sc.length,
                Quantity::Force => sc.force,
                Quantity::Moment => sc.moment,
                Quantity::QDotDq => 1.0 / sc.length,
                Quantity::Rotation | Quantity::UnitNorm | Quantity::Roll => 1.0,
            };
        }
        let mut entry_scale = vec![0.0; col_idx.len()];
        for r in 0..n {
            for k in row_ptr[r]..row_ptr[r + 1] {
                entry_scale[k] = col_scale[col_idx[k]] / row_scale[r];
            }
        }
        let max_nnz = kernels
            .iter()
            .map(|k| k.pattern.len())
            .chain(end_kernels.iter().flatten().map(|k| k.pattern.len()))
            .max()
            .unwrap_or(0);
        let evaluations = vec![0; model.blocks.len()];

        // Element-by-element order of the term blocks.
        let ne = layout.elements;
        let mut element_terms_ptr = vec![0usize; ne + 1];
        for block in &model.blocks {
            for &e in block.elements.iter().filter(|&&e| e < ne) {
                element_terms_ptr[e + 1] += 1;
            }
        }
        for e in 0..ne {
            element_terms_ptr[e + 1] += element_terms_ptr[e];
        }
        let mut element_terms = vec![(0, 0); element_terms_ptr[ne]];
        let mut fill = element_terms_ptr.clone();
        for (b, block) in model.blocks.iter().enumerate() {
            for (i, &e) in block.elements.iter().enumerate().filter(|(_, e)| **e < ne) {
                element_terms[fill[e]] = (b, i);
                fill[e] += 1;
            }
        }
        let dense = |&(r, c): &(u8, u8)| u16::from(r) * ELEMENT_INPUTS as u16 + u16::from(c);
        let elem_gather = elem_pattern.iter().map(dense).collect();
        // Scales are per field and per equation, so every element shares one
        // set; checked rather than assumed.
        let (o0, r0) = (layout.node_offset(0), layout.element_row(0));
        let uniform_scales = (0..ne).all(|e| {
            let (o, r) = (layout.node_offset(e), layout.element_row(e));
            col_scale[o..o + ELEMENT_INPUTS] == col_scale[o0..o0 + ELEMENT_INPUTS]
                && row_scale[r..r + NODE_UNKNOWNS] == row_scale[r0..r0 + NODE_UNKNOWNS]
        });
        let mut dense_scale = Box::new([0.0; ELEMENT_BLOCK]);
        let mut elem_row_scale = [1.0; NODE_UNKNOWNS];
        if ne > 0 {
            for (pos, s) in dense_scale.iter_mut().enumerate() {
                let (r, c) = (pos / ELEMENT_INPUTS, pos % ELEMENT_INPUTS);
                *s = col_scale[o0 + c] / row_scale[r0 + r];
            }
            elem_row_scale.copy_from_slice(&row_scale[r0..r0 + NODE_UNKNOWNS]);
        }
        let static_params = model
            .blocks
            .iter()
            .map(|b| {
                b.current.is_none()
                    && b.fixed.width() == b.load.width()
                    && b.fixed.width() <= MAX_ELEMENT_PARAMS
                    && b.load.iter().all(|l| l.iter().all(|&v| v == 0.0))
            })
            .collect();
        let (element_kind, kind_lanes) =
            element_kinds(&element_terms, &element_terms_ptr, &kernels);
        let ramped_params = (0..model.blocks.len())
            .map(|b| model.ramped_params(b))
            .collect();
        System {
            static_params,
            ramped_params,
            model,
            set,
            kernels,
            end_kernels,
            n,
            row_ptr,
            col_idx,
            elem_pattern,
            elem_base,
            block_maps,
            end_maps,
            end_row_index,
            row_scale,
            col_scale,
            entry_scale,
            scratch: Scratch {
                params: Vec::with_capacity(32),
                jac: vec![0.0; max_nnz],
            },
            element_terms,
            element_terms_ptr,
            element_kind,
            kind_lanes,
            elem_gather,
            dense_scale,
            elem_row_scale,
            uniform_scales,
            isa: detect_isa(),
            simd: Simd::detect(),
            evaluations,
            hold_distributed_loads: false,
        }
    }

    /// Replaces the model by `model`, a model of the same structure with other
    /// values (loads, stiffnesses, end values, effect parameters), and derives
    /// every cached value again, exactly as [`System::new`] does: the system
    /// then assembles what a new one built from `model` assembles. A model of
    /// another structure ([`Model::same_structure`]) is refused and the system
    /// is left as it was.
    pub fn set_model(&mut self, model: Model) -> Result<(), StructureChange> {
        self.model.same_structure(&model)?;
        let fresh = System::new(model, self.set);
        if fresh.row_ptr != self.row_ptr || fresh.col_idx != self.col_idx {
            return Err(StructureChange {
                part: "the Jacobian's pattern",
            });
        }
        let evaluations = std::mem::take(&mut self.evaluations);
        let hold = self.hold_distributed_loads;
        *self = fresh;
        self.evaluations = evaluations;
        self.hold_distributed_loads = hold;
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

    /// Column indices of the Jacobian's pattern (compressed rows).
    pub fn col_idx(&self) -> &[usize] {
        &self.col_idx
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

    /// Number of unknowns (and equations).
    pub fn unknowns(&self) -> usize {
        self.n
    }

    /// Number of stored Jacobian entries.
    pub fn nnz(&self) -> usize {
        self.col_idx.len()
    }

    /// Entries per element block.
    pub fn element_nnz(&self) -> usize {
        self.elem_pattern.len()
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
        // Split borrows: the model is read while the parameter buffer is written,
        // so no row is cloned inside the Newton loop.
        let System {
            model,
            end_kernels,
            end_maps,
            end_row_index,
            scratch: Scratch { params, jac },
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
        Scratch {
            params: Vec::with_capacity(self.scratch.params.capacity()),
            jac: vec![0.0; self.scratch.jac.len()],
        }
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
        let System {
            model,
            kernels,
            end_kernels,
            row_ptr,
            end_maps,
            end_row_index,
            row_scale,
            col_scale,
            entry_scale,
            element_terms,
            element_terms_ptr,
            element_kind,
            kind_lanes,
            dense_scale,
            elem_row_scale,
            uniform_scales,
            isa,
            simd,
            static_params,
            ramped_params,
            ..
        } = self;
        let Scratch { params, jac } = scratch;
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
                for (v, s) in v.iter_mut().zip(&entry_scale[entries.clone()]) {
                    *v *= s;
                }
                sink.end_row(gr, entries, v, res[gr - row0]);
            }
        }
        // `raw` sums the element's terms; `scale_out` writes it scaled into
        // `block` for the sink and leaves `raw` zero for the next element, so
        // no pass zeroes or scales the block on its own. One `raw` per lane:
        // a lane batch evaluates the terms of `LANES` elements together.
        let mut raws: [CacheLines; LANES] =
            std::array::from_fn(|_| CacheLines([0.0; ELEMENT_BLOCK]));
        let mut block = CacheLines([0.0; ELEMENT_BLOCK]);
        let block = &mut block.0;
        let mut element_scale = [0.0; ELEMENT_BLOCK];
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
                let p = if static_params[b] {
                    // No load rate and no current table: `fixed + λ · 0` is
                    // `fixed` (up to the sign of a zero), read in place.
                    model.blocks[b].fixed.get(i).unwrap_or(&[])
                } else {
                    model.element_params_ramped(
                        b,
                        i,
                        le,
                        xl,
                        &ramped_params[b],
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
                    &element_scale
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
                        *p = if static_params[b] {
                            model.blocks[b].fixed.get(i).unwrap_or(&[])
                        } else {
                            model.element_params_ramped(b, i, le, x, &ramped_params[b], buf)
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
    }

    /// Element rows of element `e`, global indices.
    pub fn element_rows(&self, e: usize) -> std::ops::Range<usize> {
        let r0 = self.model.layout.element_row(e);
        r0..r0 + NODE_UNKNOWNS
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::effects::Effect;
    use crate::ends::{EndInput, Preset, resolve};
    use crate::reference::Reference;
    use crate::rod::{Rod, Section};
    use crate::start::{self, quat_from_axes};

    /// Pinned at both ends with weight (the gauge unknown) or clamped-free with
    /// weight and intrinsic curvature (three term blocks),
    /// at a state off equilibrium so every entry is exercised.
    fn system(gauge: bool) -> (System<'static>, Vec<f64>) {
        let q0 = quat_from_axes([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]);
        let (a, b) = if gauge {
            (Preset::Pinned, Preset::Pinned)
        } else {
            (Preset::Clamped, Preset::Free)
        };
        let p0 = EndInput::new([0.0; 3], q0, Some(a));
        let pl = EndInput::new([9.0, 0.0, 0.0], q0, Some(b));
        let ends = resolve(&p0, &pl, true, 10.0).expect("ends resolve");
        assert_eq!(ends.gauge, gauge);
        let rod = Rod::uniform(10.0, 9, Section::isotropic(100.0, 80.0)).expect("rod");
        let mut effects = vec![Effect::Weight {
            per_length: [0.0, 0.3, -5.0],
        }];
        if !gauge {
            // (With the gauge, curvature puts tau into the PL rows, outside the band.)
            effects.push(Effect::IntrinsicCurvature {
                curvature: [0.01, -0.02, 0.03],
            });
        }
        let model = Model::new(rod, ends, effects).unwrap();
        let (mut x, _) = start::strategy(&model);
        for (i, v) in x.iter_mut().enumerate() {
            *v += 1e-3 * ((i * 7919) % 13) as f64;
        }
        (System::new(model, &Reference), x)
    }

    #[test]
    fn element_by_element_evaluation_matches_the_raw_one_scaled_bit_for_bit() {
        for gauge in [false, true] {
            let (mut sys, x) = system(gauge);
            let (n, nnz) = (sys.unknowns(), sys.nnz());
            let (mut raw_res, mut raw_vals) = (vec![0.0; n], vec![0.0; nnz]);
            sys.evaluate_raw(&x, 0.7, &mut raw_res, Some(&mut raw_vals));
            for (r, s) in raw_res.iter_mut().zip(&sys.row_scale) {
                *r /= s;
            }
            for (v, s) in raw_vals.iter_mut().zip(&sys.entry_scale) {
                *v *= s;
            }
            // Stale values in the output buffers must not leak through.
            let (mut res, mut vals) = (vec![f64::NAN; n], vec![f64::NAN; nnz]);
            sys.evaluate(&x, 0.7, &mut res, Some(&mut vals));
            assert_eq!(res, raw_res, "gauge {gauge}: residual");
            assert_eq!(vals, raw_vals, "gauge {gauge}: Jacobian");
            let mut alone = vec![f64::NAN; n];
            sys.evaluate(&x, 0.7, &mut alone, None);
            let worst = alone
                .iter()
                .zip(&res)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(
                worst < 1e-12,
                "gauge {gauge}: residual alone off by {worst}"
            );
        }
    }
}

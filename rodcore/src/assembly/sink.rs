//! Where the assembly puts element blocks and end rows: the trait, the
//! compressed-row sink, and the scaling of a block on its way out.

use super::*;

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

/// The CSR values of [`System::evaluate`] as a sink.
pub(super) struct CsrSink<'a> {
    pub(super) vals: &'a mut [f64],
    pub(super) elem_base: usize,
    /// Per element-pattern entry, its position in the dense block.
    pub(super) gather: &'a [u16],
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
pub(super) fn scale_out_body(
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
pub(super) fn scale_out_avx512(
    raw: &mut [f64; ELEMENT_BLOCK],
    scale: &[f64; ELEMENT_BLOCK],
    out: &mut [f64; ELEMENT_BLOCK],
) {
    scale_out_body(raw, scale, out);
}

pub(super) fn scale_out(
    isa: Isa,
    raw: &mut [f64; ELEMENT_BLOCK],
    scale: &[f64; ELEMENT_BLOCK],
    out: &mut [f64; ELEMENT_BLOCK],
) {
    #[cfg(target_arch = "x86_64")]
    if isa.level() == IsaLevel::Avx512 {
        // SAFETY: `IsaLevel::Avx512` is only ever detected on a CPU that reports
        // AVX-512F (`crate::isa::detect_isa`).
        return unsafe { scale_out_avx512(raw, scale, out) };
    }
    let _ = isa;
    scale_out_body(raw, scale, out);
}

/// An element block on whole cache lines: the scaling pass reads and writes
/// it 64 bytes at a time.
#[repr(align(64))]
pub(super) struct CacheLines(pub(super) [f64; ELEMENT_BLOCK]);

/// Asks for the cache lines of `rows` ahead of writing them (a hint: no
/// effect on any value).
#[inline(always)]
pub(super) fn prefetch_block(rows: &[f64; ELEMENT_BLOCK]) {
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

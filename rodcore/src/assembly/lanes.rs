//! Batches of elements evaluated four at a time by the lane copies of the
//! generated kernels.

use super::*;

/// `LANES` elements whose terms are evaluated together ([`lane_batch`]).
pub(super) struct LaneBatch {
    pub(super) elements: [usize; LANES],
    /// Where each element's terms start in `System::element_terms`.
    pub(super) starts: [usize; LANES],
    /// Terms per element.
    pub(super) terms: usize,
}

/// Elements `es` as a lane batch, if they have the same terms (the same
/// kernels in the same order: one [`System`] `element_kind`) and that kind
/// has a lane copy of what is evaluated (`lanes[kind]`: the block copies
/// with a sink, else `residual_lanes`).
pub(super) fn lane_batch(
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

/// The unknowns of elements `es`, if every one has them.
pub(super) fn lane_inputs<'x>(
    es: [usize; LANES],
    element_x: &impl Fn(usize) -> Option<&'x [f64; ELEMENT_INPUTS]>,
) -> Option<[&'x [f64; ELEMENT_INPUTS]; LANES]> {
    let [a, b, c, d] = es.map(element_x);
    Some([a?, b?, c?, d?])
}

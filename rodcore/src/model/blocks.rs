//! The element terms of a model: one [`TermBlock`] per term, its parameters
//! per element slot ([`SlotParams`]), and the blocks every model has (the
//! bare rod, the joints) or a hydrodynamic effect makes.

use crate::effects::{CurrentTable, Hydro, Superposition};
use crate::kernel::ElementTerm;
use crate::rod::Rod;

/// One element term applied on some elements, with `p(λ) = fixed + λ load`.
#[derive(Clone, Debug)]
pub struct TermBlock {
    pub(crate) term: ElementTerm,
    pub(crate) elements: Vec<usize>,
    /// Per element slot of `elements`, the parameters at `λ = 0` and their
    /// rate with `λ`.
    pub(crate) fixed: SlotParams,
    pub(crate) load: SlotParams,
    /// A tabulated current (Morison blocks only): its linear piece at each
    /// element's midpoint depth replaces `vm`, `vd` at every evaluation.
    pub(crate) current: Option<CurrentTable>,
}

impl TermBlock {
    /// The element term of this block.
    pub fn term(&self) -> ElementTerm {
        self.term
    }

    /// The element slots the term acts on.
    pub fn elements(&self) -> &[usize] {
        &self.elements
    }

    /// Per element slot, the parameters at `λ = 0`.
    pub fn fixed(&self) -> &SlotParams {
        &self.fixed
    }

    /// Per element slot, the parameters' rate with `λ`.
    pub fn load(&self) -> &SlotParams {
        &self.load
    }
}

/// A parameter of a [`TermBlock`] that moves with the load factor
/// ([`super::Model::ramped_params`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ramped {
    /// Its position in the kernel's parameters.
    pub index: usize,
    /// Its rate with the load factor, if every slot has this one (bitwise).
    pub rate: Option<f64>,
}

/// One parameter vector per element slot of a [`TermBlock`], all of one
/// width, stored flat: slot `i` is `values[i * width..(i + 1) * width]`.
///
/// Why flat: the assembly reads every slot's parameters at every evaluation,
/// element after element; a vector per slot was a separate allocation and a
/// pointer chase per term per element (about a tenth of the landing string's
/// assembly). Indexing by slot gives the slot's slice, as before.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SlotParams {
    width: usize,
    slots: usize,
    values: Vec<f64>,
}

impl SlotParams {
    /// Parameters per slot.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Number of slots.
    pub fn len(&self) -> usize {
        self.slots
    }

    /// Whether there are no slots.
    pub fn is_empty(&self) -> bool {
        self.slots == 0
    }

    /// Slot `i`'s parameters.
    pub fn get(&self, i: usize) -> Option<&[f64]> {
        (i < self.slots).then(|| &self.values[i * self.width..(i + 1) * self.width])
    }

    /// Slot `i`'s parameters, to change them.
    pub fn get_mut(&mut self, i: usize) -> Option<&mut [f64]> {
        (i < self.slots).then(|| &mut self.values[i * self.width..(i + 1) * self.width])
    }

    /// The slots' parameters in slot order.
    pub fn iter(&self) -> impl Iterator<Item = &[f64]> {
        (0..self.slots).map(|i| &self.values[i * self.width..(i + 1) * self.width])
    }

    /// Appends a slot. Every slot has the width of the widest: a longer row
    /// widens the earlier ones with zeros, a shorter one is padded (the model
    /// only ever builds rows of the term's parameter count).
    pub fn push(&mut self, row: &[f64]) {
        if row.len() > self.width {
            let width = row.len();
            let mut values = Vec::with_capacity((self.slots + 1) * width);
            for old in self.values.chunks_exact(self.width.max(1)).take(self.slots) {
                values.extend_from_slice(old);
                values.resize(values.len() + width - self.width, 0.0);
            }
            if self.width == 0 {
                values.resize(self.slots * width, 0.0);
            }
            self.values = values;
            self.width = width;
        }
        self.values.extend_from_slice(row);
        self.values
            .resize(self.values.len() + self.width - row.len(), 0.0);
        self.slots += 1;
    }
}

impl std::ops::Index<usize> for SlotParams {
    type Output = [f64];
    fn index(&self, i: usize) -> &[f64] {
        assert!(i < self.slots, "slot {i} of {}", self.slots);
        &self.values[i * self.width..(i + 1) * self.width]
    }
}

impl<R: AsRef<[f64]>> Extend<R> for SlotParams {
    fn extend<I: IntoIterator<Item = R>>(&mut self, rows: I) {
        for row in rows {
            self.push(row.as_ref());
        }
    }
}

impl<R: AsRef<[f64]>> FromIterator<R> for SlotParams {
    fn from_iter<I: IntoIterator<Item = R>>(rows: I) -> SlotParams {
        let mut params = SlotParams::default();
        params.extend(rows);
        params
    }
}

/// The bare rod on every element slot: `[h, A, B, C]`, none of them ramped.
pub(super) fn base_block(rod: &Rod) -> TermBlock {
    let all = rod.element_slots();
    let n = all.len();
    TermBlock {
        term: ElementTerm::Base,
        fixed: all
            .iter()
            .map(|&e| {
                let s = rod.section(e);
                vec![rod.element_length(e), s.a, s.b, s.c]
            })
            .collect(),
        load: std::iter::repeat_n([0.0; 4], n).collect(),
        elements: all,
        current: None,
    }
}

/// The Morison blocks of a hydrodynamic effect on the element slots `all`
/// (diameters per given element, or the effect's one).
///
/// With the paper's Eq. 37 superposition and both current and waves, the
/// current-only and the wave-only kernels run side by side on the same
/// parameters: their sum is exactly the separately computed loads added.
pub(super) fn hydro_blocks(
    rod: &Rod,
    all: &[usize],
    h: &Hydro,
    diameters: Option<&[f64]>,
) -> Vec<TermBlock> {
    let terms = match (h.has_current(), h.has_waves(), h.superposition) {
        (true, true, Superposition::SummedVelocity) => vec![ElementTerm::Hydro],
        (true, true, Superposition::SeparateLoads) => {
            vec![ElementTerm::HydroCurrent, ElementTerm::HydroWave]
        }
        (false, true, _) => vec![ElementTerm::HydroWave],
        _ => vec![ElementTerm::HydroCurrent],
    };
    let (fixed, load): (SlotParams, SlotParams) = all
        .iter()
        .map(|&e| hydro_params(rod, e, h, diameters))
        .unzip();
    terms
        .into_iter()
        .map(|term| TermBlock {
            term,
            elements: all.to_vec(),
            fixed: fixed.clone(),
            load: load.clone(),
            current: h.current_table.clone(),
        })
        .collect()
}

/// The Morison parameters of element slot `e` (`Hydro::params`, with the
/// slot's diameter where the effect has one per element), as the fixed part
/// and the rate with the load factor: the load factor scales the water
/// density, `f = λ f(ρ)`. The midpoint's Morison blocks and the Hermite
/// kernels with water read the same 20.
pub(super) fn hydro_params(
    rod: &Rod,
    e: usize,
    h: &Hydro,
    diameters: Option<&[f64]>,
) -> (Vec<f64>, Vec<f64>) {
    let mut fixed = h.params(rod.element_length(e));
    if let Some(d) = diameters {
        // Parameter 4 is the hydrodynamic diameter.
        fixed[4] = d.get(rod.given_element(e)).copied().unwrap_or(h.diameter);
    }
    let mut load = vec![0.0; fixed.len()];
    load[1] = fixed[1];
    fixed[1] = 0.0;
    (fixed, load)
}

/// The largest load per length a hydrodynamic effect can make (N/m, for the
/// scales): drag at the largest current plus the waves' orbital velocity, on
/// the largest diameter.
pub(super) fn hydro_force(h: &Hydro, diameters: Option<&[f64]>) -> f64 {
    let diameter = diameters.map_or(h.diameter, |d| d.iter().copied().fold(0.0, f64::max));
    let v = h.max_current() + std::f64::consts::PI * h.wave_height / h.wave_period;
    0.5 * h.rho * h.drag_coefficient * diameter * v * v
}

/// The joints of a rod as one block (`None` without joints): parameters
/// `[A_a, B_a, C_a, A_b, B_b, C_b, w0a, w0b]`, none of them ramped, with
/// `w0(e)` the intrinsic curvature of slot `e` (a joint's slot holds its P0
/// side's, the slot after it the PL side's).
pub(super) fn joint_block(rod: &Rod, w0: &dyn Fn(usize) -> [f64; 3]) -> Option<TermBlock> {
    let joints = rod.joint_slots();
    if joints.is_empty() {
        return None;
    }
    let fixed = joints
        .iter()
        .filter_map(|&e| rod.joint_sections(e).map(|sides| (e, sides)))
        .map(|(e, (a, b))| {
            let mut p = Vec::with_capacity(12);
            p.extend(a.as_array());
            p.extend(b.as_array());
            p.extend(w0(e));
            p.extend(w0(e + 1));
            p
        })
        .collect();
    Some(TermBlock {
        term: ElementTerm::Joint,
        load: std::iter::repeat_n([0.0; 12], joints.len()).collect(),
        elements: joints,
        fixed,
        current: None,
    })
}

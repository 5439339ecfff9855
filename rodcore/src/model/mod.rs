//! A rod, its end conditions and its effects, turned into kernel instances: the
//! element terms with their parameters per element, the end rows with theirs, the
//! unknown layout and the load-aware scales (`docs/theory.md` section 4).
//!
//! Parameters depend on the load factor `λ`: distributed and point loads scale
//! with `λ`; every end row's prescribed value moves from its value in the start
//! state (`λ = 0`) to its target (`λ = 1`), so the start state solves the `λ = 0`
//! problem and the load path follows from it.

mod blocks;
mod effect;
mod end_rows;
mod multiplier;
#[cfg(test)]
mod tests;

pub use blocks::{Ramped, SlotParams, TermBlock};
pub use end_rows::{EndRowInstance, MovingReference, Quantity, Ramp, RowAxis, roll_is_gauge};

use crate::contact::{Bathymetry, Seabed, Surface, Wellbore};
use crate::effects::{Effect, Hydro, Superposition};
use crate::ends::{Condition, End, EndConditions, EndSpec, LoadFrame};
use crate::error::{ModelError, StructureChange};
use crate::kernel::{ElementTerm, MAX_ELEMENT_PARAMS};
use crate::layout::Layout;
use crate::rod::Rod;
use crate::scheme::{Scheme, SchemeError};
use crate::vec3::norm as norm3;
use blocks::{base_block, hydro_params, joint_block};
use effect::LoadScale;
use end_rows::end_rows;

/// Characteristic scales: length (m), force (N), moment (N m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scales {
    /// Length scale (m): the rod length.
    pub length: f64,
    /// Force scale (N): the largest of `A/L²`, the end forces, the distributed and
    /// Morison loads times `L` and the point forces (`docs/theory.md` section 4).
    pub force: f64,
    /// Moment scale (N m): the largest of `A/L`, `sqrt(A F)` with `F` the force scale,
    /// and the end moments.
    pub moment: f64,
}

/// The size of the loads a model applies, stiffness left out: what a converged
/// state's force and moment balance is measured against
/// ([`crate::newton::Newton`], `docs/solver.md`). Both are zero when nothing
/// is loaded (the equilibrium is then driven by prescribed displacements alone).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AppliedLoads {
    /// Force (N): the largest of the end forces, the distributed and Morison
    /// loads times `L` and the point forces.
    pub force: f64,
    /// Moment (N m): the largest of the end moments, the distributed moments
    /// times `L`, the point moments and the force above times `L`.
    pub moment: f64,
}

/// The assembled description of a problem, independent of the kernel set.
#[derive(Clone, Debug)]
///
/// A model is built whole ([`Model::new`], [`Model::with_scheme`]) and read
/// through its accessors; nothing outside `rodcore` writes its parts, so the
/// kernel instances always follow from its rod, end conditions and effects.
/// A live solver takes a new model of the same structure through
/// [`crate::newton::Newton::set_model`], which re-derives everything cached
/// from it.
pub struct Model {
    pub(crate) rod: Rod,
    pub(crate) ends: EndConditions,
    pub(crate) effects: Vec<Effect>,
    pub(crate) layout: Layout,
    pub(crate) blocks: Vec<TermBlock>,
    pub(crate) p0_rows: Vec<EndRowInstance>,
    pub(crate) pl_rows: Vec<EndRowInstance>,
    pub(crate) scales: Scales,
    pub(crate) applied: AppliedLoads,
    /// The discretisation scheme of every element.
    pub(crate) scheme: Scheme,
    /// The seabed the rod rests on, if any (`crate::contact`): a plane or a
    /// bathymetry grid.
    pub(crate) seabed: Option<Surface>,
    /// Per element slot: the slot carries a contact row (every element with
    /// a length when there is a seabed; joints never).
    pub(crate) contact: Vec<bool>,
    /// Each contact row guards its element's node b (`true`) or node a.
    pub(crate) contact_guards_b: bool,
    /// On a rigid plane or grid, whether P0 and PL have a prescribed
    /// displacement along the normal: the seabed's share of such an end's
    /// support is the seabed's (`crate::contact::anchor_shares`).
    pub(crate) anchor_ends: [bool; 2],
    /// Per element slot, the intrinsic curvature of the effects (1/m, body
    /// axes; a joint holds its P0 side's), `None` without one: derived once
    /// from the rod and the effects ([`intrinsic_per_slot`]) for the element
    /// blocks, the joints, the end rows, the starts and the reported moments.
    pub(crate) intrinsic: Option<Vec<[f64; 3]>>,
    /// Per term block, which of its parameters move with the load factor:
    /// derived from the blocks by [`Model::derive_rates`], the one place,
    /// wherever the blocks are set ([`Model::ramped_params`],
    /// [`Model::params_static`]).
    rates: Vec<BlockRates>,
    /// The ramped parameters of every block, block after block
    /// (`rates[b].ramped` indexes it).
    ramped: Vec<Ramped>,
}

/// What [`Model::derive_rates`] finds of one term block.
#[derive(Clone, Debug, PartialEq)]
struct BlockRates {
    /// Its entries of [`Model`]'s `ramped`.
    ramped: std::ops::Range<usize>,
    /// No parameter moves with the load factor and no current table
    /// rewrites any: the slot's parameters are read in place.
    fixed: bool,
}

/// The intrinsic curvature of every element slot from the model's one
/// intrinsic-curvature effect (uniform or per element as given to
/// `Rod::new`); a joint takes the element on its P0 side. `None` without one.
fn intrinsic_per_slot(rod: &Rod, effects: &[Effect]) -> Option<Vec<[f64; 3]>> {
    effects.iter().find_map(|effect| match effect {
        Effect::IntrinsicCurvature { curvature } => Some(vec![*curvature; rod.elements()]),
        Effect::IntrinsicCurvatureProfile { curvature } => Some(
            (0..rod.elements())
                .map(|e| curvature[rod.given_element(e)])
                .collect(),
        ),
        _ => None,
    })
}
/// The element effects only the loaded Hermite kernels carry, gathered for
/// their parameters (`docs/discretisation.md`, "Kernels and effects").
#[derive(Default)]
struct Extras {
    /// `1 / EA` (1/N), zero for an inextensible rod.
    compliance: f64,
    /// The distributed moments per length, summed (N m/m): dead, follower.
    moment: [f64; 3],
    moment_body: [f64; 3],
    /// The point loads: the element slot whose node b carries each, its
    /// force (N) and its moment (N m).
    at_node: Vec<(usize, [f64; 3], [f64; 3])>,
}

/// The element slot whose node b is `node` for a Hermite point load: the
/// slot before the node, or before a joint there (a joint has no length and
/// carries no load; its two nodes coincide).
fn loaded_slot(rod: &Rod, node: usize) -> usize {
    let mut e = node.saturating_sub(1);
    while e > 0 && rod.is_joint(e) {
        e -= 1;
    }
    e
}

/// Checks that every effect can act on `rod` ([`Effect::validate`]) and that
/// no kind a model takes once is given twice ([`ModelError::Duplicate`]: the
/// element blocks would sum a second one, the end rows and the starts take one).
pub fn check_effects(rod: &Rod, effects: &[Effect]) -> Result<(), ModelError> {
    for (index, effect) in effects.iter().enumerate() {
        if let Some(name) = effect.single_kind()
            && let Some(first) = effects[..index]
                .iter()
                .position(|e| e.single_kind() == Some(name))
        {
            return Err(ModelError::Duplicate { index, first, name });
        }
    }
    for (index, effect) in effects.iter().enumerate() {
        effect.validate(rod, index)?;
    }
    Ok(())
}

impl Model {
    /// Builds the model with the elements of `scheme`. Every scheme takes the
    /// same end conditions; a scheme that does not implement one of the named
    /// effects is an error that names both.
    ///
    /// The Hermite schemes are not additive over effects (loads enter the node
    /// derivatives `y''`, `y'''`), so each element is the scheme's one kernel,
    /// which carries the weight and the intrinsic curvature as parameters,
    /// zero where the scene has none, and with a Morison effect the water too
    /// (the scheme's kernel for a current alone, or for the summed current
    /// and wave velocity; the separate superposition of both is refused).
    /// With extensibility, a point force or moment or a distributed moment
    /// it is the scheme's loaded kernel, which carries those as well (a point
    /// load on the element that ends at its node); the loaded kernels carry
    /// no water, so such a scene with a Morison effect is refused, as are
    /// the declared effects (`docs/discretisation.md`, "Kernels and effects").
    ///
    /// The effects are checked first ([`check_effects`]), so a bad effect is an
    /// error, never a panic.
    pub fn with_scheme(
        rod: Rod,
        ends: EndConditions,
        effects: Vec<Effect>,
        scheme: Scheme,
    ) -> Result<Model, ModelError> {
        check_effects(&rod, &effects)?;
        if scheme == Scheme::Midpoint {
            return Ok(Model::build(rod, ends, effects));
        }
        let mut weight: Option<[f64; 3]> = None;
        // A weight that varies by element (segments of different pipe), per
        // element as given to `Rod::new`; the kernel takes its weight per element.
        let mut profile: Option<Vec<[f64; 3]>> = None;
        // The Morison effect (at most one), with its diameters per element.
        let mut water: Option<(Hydro, Option<Vec<f64>>)> = None;
        // The effects only the loaded kernels carry (`docs/discretisation.md`,
        // "Kernels and effects"), and the first of them, for the error with water.
        let mut extras = Extras::default();
        let mut first_extra: Option<&'static str> = None;
        for effect in &effects {
            if let Effect::Extensible { .. }
            | Effect::DistributedMoment { .. }
            | Effect::PointForce { .. }
            | Effect::PointMoment { .. } = effect
            {
                first_extra.get_or_insert(effect.name());
            }
            match effect {
                Effect::Weight { per_length } => {
                    let w = weight.get_or_insert([0.0; 3]);
                    for i in 0..3 {
                        w[i] += per_length[i];
                    }
                }
                Effect::WeightProfile { per_length } if profile.is_none() => {
                    weight.get_or_insert([0.0; 3]);
                    profile = Some(per_length.clone());
                }
                // Per element slot from the model (`intrinsic_per_slot`).
                Effect::IntrinsicCurvature { .. } | Effect::IntrinsicCurvatureProfile { .. } => {}
                // The separately computed current and wave loads would need
                // kernels of their own; the summed velocity is the load.
                Effect::Hydro(h) | Effect::HydroProfile { hydro: h, .. }
                    if h.has_current()
                        && h.has_waves()
                        && h.superposition == Superposition::SeparateLoads =>
                {
                    return Err(ModelError::Scheme(SchemeError::UnsupportedEffect {
                        scheme,
                        effect: "hydro with superposition \"separate\"",
                    }));
                }
                Effect::Hydro(h) => water = Some((h.clone(), None)),
                Effect::HydroProfile { hydro, diameters } => {
                    water = Some((hydro.clone(), Some(diameters.clone())))
                }
                Effect::Extensible { axial_stiffness } => extras.compliance = 1.0 / axial_stiffness,
                Effect::DistributedMoment { per_length, frame } => {
                    let sum = match frame {
                        LoadFrame::Dead => &mut extras.moment,
                        LoadFrame::Follower => &mut extras.moment_body,
                    };
                    for i in 0..3 {
                        sum[i] += per_length[i];
                    }
                }
                Effect::PointForce { node, force } => {
                    extras
                        .at_node
                        .push((loaded_slot(&rod, *node), *force, [0.0; 3]))
                }
                Effect::PointMoment { node, moment } => {
                    extras
                        .at_node
                        .push((loaded_slot(&rod, *node), [0.0; 3], *moment))
                }
                other => {
                    return Err(ModelError::Scheme(SchemeError::UnsupportedEffect {
                        scheme,
                        effect: other.name(),
                    }));
                }
            }
        }
        // The loaded kernels carry no water.
        if let (Some(effect), Some(_)) = (first_extra, &water) {
            return Err(ModelError::Scheme(SchemeError::UnsupportedEffect {
                scheme,
                effect: match effect {
                    "extensible" => "extensible (with hydro)",
                    "distributed_moment" => "distributed_moment (with hydro)",
                    "distributed_moment_body" => "distributed_moment_body (with hydro)",
                    "point_force" => "point_force (with hydro)",
                    _ => "point_moment (with hydro)",
                },
            }));
        }
        let loaded = first_extra.is_some();
        // The kernel: the scheme's, with the Morison variant of the water
        // (waves without a current run the summed-velocity kernel with a zero
        // current, which is the waves' load exactly), or the loaded one.
        let term = match (scheme, water.as_ref().map(|(h, _)| h.has_waves())) {
            (Scheme::Hermite4, None) if loaded => ElementTerm::Hermite4Loaded,
            (Scheme::Hermite6, None) if loaded => ElementTerm::Hermite6Loaded,
            (Scheme::Hermite4, None) => ElementTerm::Hermite4,
            (Scheme::Hermite6, None) => ElementTerm::Hermite6,
            (Scheme::Hermite4, Some(false)) => ElementTerm::Hermite4Current,
            (Scheme::Hermite4, Some(true)) => ElementTerm::Hermite4Hydro,
            (Scheme::Hermite6, Some(false)) => ElementTerm::Hermite6Current,
            (Scheme::Hermite6, Some(true)) => ElementTerm::Hermite6Hydro,
            (Scheme::Midpoint, _) => unreachable!("returned above"),
        };
        // End rows, layout and load-aware scales are the scheme's too: only the
        // element blocks differ.
        let mut model = Model::build(rod, ends, effects);
        let rod = &model.rod;
        let slots = rod.element_slots();
        // Parameters `[h, A, B, C]`, `[wx, wy, wz]` (ramped by the load factor),
        // `[w01, w02, w03]` (fixed), in the kernel's order; zero where absent.
        // With water, the Morison parameters (as the midpoint's, the density
        // ramped) take the place of `h`.
        let fixed = |e: usize| {
            let s = rod.section(e);
            let mut p = match &water {
                Some((h, diameters)) => hydro_params(rod, e, h, diameters.as_deref()).0,
                None => vec![rod.element_length(e)],
            };
            p.extend([s.a, s.b, s.c]);
            p.extend([0.0; 3]);
            p.extend(model.intrinsic_curvature(e));
            if loaded {
                // `1 / EA` fixed, the loads ramped (zero here).
                p.push(extras.compliance);
                p.extend([0.0; 12]);
            }
            p
        };
        let load = |e: usize| {
            let mut p = match &water {
                Some((h, diameters)) => hydro_params(rod, e, h, diameters.as_deref()).1,
                None => vec![0.0],
            };
            p.extend([0.0; 3]);
            if let Some(mut w) = weight {
                if let Some(v) = profile.as_ref().and_then(|v| v.get(rod.given_element(e))) {
                    for i in 0..3 {
                        w[i] += v[i];
                    }
                }
                p.extend(w);
            } else {
                p.extend([0.0; 3]);
            }
            p.extend([0.0; 3]);
            if loaded {
                p.push(0.0);
                let (mut force, mut moment) = ([0.0; 3], [0.0; 3]);
                for (slot, f, m) in &extras.at_node {
                    if *slot == e {
                        for i in 0..3 {
                            force[i] += f[i];
                            moment[i] += m[i];
                        }
                    }
                }
                p.extend(force);
                p.extend(moment);
                p.extend(extras.moment);
                p.extend(extras.moment_body);
            }
            p
        };
        let block = TermBlock {
            term,
            elements: slots.clone(),
            fixed: slots.iter().map(|&e| fixed(e)).collect(),
            load: slots.iter().map(|&e| load(e)).collect(),
            current: water.as_ref().and_then(|(h, _)| h.current_table.clone()),
        };
        // Joints take no load, so they are the same kernel in every scheme.
        let joints = joint_block(rod, &|e| model.intrinsic_curvature(e));
        model.blocks = std::iter::once(block).chain(joints).collect();
        model.derive_rates();
        model.scheme = scheme;
        Ok(model)
    }

    /// Builds the midpoint-scheme kernel instances for a rod, validated end
    /// conditions and effects. The effects are checked first
    /// ([`check_effects`]): a point load outside the rod, a negative diameter
    /// or a non-finite value is a [`ModelError`] that names the effect, the
    /// field, the value and the rule, never a panic later in the solver.
    pub fn new(rod: Rod, ends: EndConditions, effects: Vec<Effect>) -> Result<Model, ModelError> {
        check_effects(&rod, &effects)?;
        Ok(Model::build(rod, ends, effects))
    }

    /// [`Model::new`] after the effects have been checked.
    fn build(rod: Rod, ends: EndConditions, effects: Vec<Effect>) -> Model {
        // Distributed terms act on the elements; joints have no length and
        // carry none (a point load at a joint's node goes to the element before).
        let all: Vec<usize> = rod.element_slots();
        let mut blocks = vec![base_block(&rod)];
        let mut load = LoadScale::default();
        for effect in &effects {
            blocks.extend(effect.midpoint_blocks(&rod, &all));
            load = load.and(effect.load_scale());
        }
        // A model has at most one intrinsic curvature (`check_effects`): the
        // elements, the joints and the end rows all see it, each slot its own.
        let intrinsic = intrinsic_per_slot(&rod, &effects);
        let w0 = |e: usize| intrinsic.as_ref().map(|w| w[e]);
        // The joints see each side's w0 to keep the moment, not K w, continuous.
        blocks.extend(joint_block(&rod, &|e| w0(e).unwrap_or([0.0; 3])));
        // Both ends pinned: the roll about the tangent is a gauge only when m . d3
        // is a first integral (docs/theory.md section 5); otherwise the rod is determined
        // and the system is square without the extra unknown.
        let gauge = ends.gauge && roll_is_gauge(&rod, &ends, &effects);
        let mut ends = ends;
        ends.gauge = gauge;
        let p0_rows = end_rows(&ends.p0, End::P0, &rod, w0(0), gauge);
        let pl_rows = end_rows(&ends.pl, End::PL, &rod, w0(rod.elements() - 1), gauge);
        // Load-aware scales (docs/theory.md section 4).
        let length = rod.length();
        let a = rod.max_bending();
        let mut end_force = 0.0f64;
        let mut end_moment = 0.0f64;
        for spec in [&ends.p0, &ends.pl] {
            let (mut f, mut m) = ([0.0; 3], [0.0; 3]);
            for (d, c) in spec.conditions.iter().enumerate() {
                if let Condition::Load { value, .. } = c {
                    if d < 3 {
                        f[d] = *value
                    } else {
                        m[d - 3] = *value
                    }
                }
            }
            end_force = end_force.max(norm3(f));
            end_moment = end_moment.max(norm3(m));
        }
        let applied_force = end_force
            .max(norm3(load.distributed) * length)
            .max(load.hydro * length)
            .max(load.point);
        let applied = AppliedLoads {
            force: applied_force,
            moment: end_moment
                .max(load.distributed_moment * length)
                .max(load.point_moment)
                .max(applied_force * length),
        };
        let force = (a / (length * length)).max(applied_force);
        let moment = (a / length).max((a * force).sqrt()).max(end_moment);
        let layout = Layout {
            elements: rod.elements(),
            p0_rows: 8,
            gauge,
        };
        let mut model = Model {
            rod,
            ends,
            effects,
            layout,
            blocks,
            p0_rows,
            pl_rows,
            scales: Scales {
                length,
                force,
                moment,
            },
            applied,
            scheme: Scheme::Midpoint,
            seabed: None,
            contact: Vec::new(),
            contact_guards_b: true,
            anchor_ends: [false; 2],
            intrinsic,
            rates: Vec::new(),
            ramped: Vec::new(),
        };
        model.derive_rates();
        model
    }

    /// Derives, per term block, which parameters move with the load factor
    /// and at what rate, and whether the block's parameters are fixed: the
    /// one derivation of [`Model::ramped_params`] and
    /// [`Model::params_static`], run wherever the blocks are set (a model
    /// is not changed afterwards), so every system built from or given
    /// this model reads the same list.
    fn derive_rates(&mut self) {
        self.ramped.clear();
        self.rates.clear();
        for b in &self.blocks {
            let load = &b.load;
            let first = self.ramped.len();
            self.ramped.extend(
                (0..load.width().min(MAX_ELEMENT_PARAMS))
                    .filter(|&k| load.iter().any(|l| l[k].to_bits() != 0))
                    .map(|k| {
                        let first = load.get(0).map(|l| l[k]);
                        let uniform =
                            first.filter(|r| load.iter().all(|l| l[k].to_bits() == r.to_bits()));
                        Ramped {
                            index: k,
                            rate: uniform,
                        }
                    }),
            );
            let fixed = b.current.is_none()
                && b.fixed.width() == load.width()
                && b.fixed.width() <= MAX_ELEMENT_PARAMS
                && load.iter().all(|l| l.iter().all(|&v| v == 0.0));
            self.rates.push(BlockRates {
                ramped: first..self.ramped.len(),
                fixed,
            });
        }
    }

    /// The intrinsic curvature `w0` of element slot `e` (1/m, body axes; a
    /// joint's is its P0 side's), zero without the effect. Node `i` begins
    /// slot `i` (the last node ends the last slot).
    pub fn intrinsic_curvature(&self, e: usize) -> [f64; 3] {
        self.intrinsic
            .as_ref()
            .and_then(|w| w.get(e).copied())
            .unwrap_or([0.0; 3])
    }

    /// Whether the model has an intrinsic curvature (an effect, even a zero
    /// one).
    pub fn has_intrinsic_curvature(&self) -> bool {
        self.intrinsic.is_some()
    }

    /// The model with a frictionless seabed plane under the rod
    /// (`crate::contact`, `docs/contact.md`): every element (not the joints)
    /// gets a complementarity row against the rigid plane, or the soil's
    /// force on soil ([`Seabed::with_stiffness`]). Midpoint scheme only: a
    /// Hermite scheme is refused with [`SchemeError::UnsupportedEffect`]
    /// naming `seabed`.
    pub fn with_seabed(self, seabed: Seabed) -> Result<Model, ModelError> {
        self.with_surface(Surface::Plane(seabed))
    }

    /// The model with a seabed given as a grid of heights, bilinear between
    /// its nodes ([`Bathymetry`], `docs/contact.md`), under the rod: the
    /// rows of [`Model::with_seabed`] with the grid's local gap and normal.
    /// Midpoint scheme only, as the plane.
    pub fn with_bathymetry(self, grid: Bathymetry) -> Result<Model, ModelError> {
        self.with_surface(Surface::Grid(grid))
    }

    /// The model with the rod inside a hole along a well path ([`Wellbore`],
    /// `docs/contact.md`, "Wellbore"): the rows of [`Model::with_seabed`]
    /// with each guarded node's radial gap and its reaction toward the path.
    /// Midpoint scheme only, as the plane.
    pub fn with_wellbore(self, hole: Wellbore) -> Result<Model, ModelError> {
        self.with_surface(Surface::Hole(hole))
    }

    /// The model with `surface` under the rod ([`Model::with_seabed`],
    /// [`Model::with_bathymetry`]).
    pub fn with_surface(mut self, seabed: Surface) -> Result<Model, ModelError> {
        if self.scheme != Scheme::Midpoint {
            return Err(ModelError::Scheme(SchemeError::UnsupportedEffect {
                scheme: self.scheme,
                effect: "seabed",
            }));
        }
        // Each element's row guards one node (`crate::contact`): node b,
        // unless only PL prescribes a displacement along the normal (then node
        // a, so that the node no row guards is the end whose position is
        // given). Where neither end does, the node no row guards is the end
        // farther above the plane at its reference position (node a's side
        // is guarded when P0 is the nearer, node b's otherwise): an anchor end free along the
        // normal and resting on the plane, which the admissibility check
        // counts as held there (`ends::resolve_resting`), is kept on it. An
        // element whose guarded node is an end with a prescribed
        // displacement along the normal has no contact row: the end row
        // already fixes that node, and the two would make the Jacobian
        // singular.
        // On a grid, the normal is the surface's below the end's reference
        // position.
        let pinned_along = |spec: &crate::ends::EndSpec| {
            let n = seabed.normal_at(spec.position);
            (0..3).any(|d| {
                matches!(spec.conditions[d], Condition::Displacement(_))
                    && crate::vec3::dot(spec.axes[d], n).abs() > 1e-12
            })
        };
        let (p0_fixed, pl_fixed) = (pinned_along(&self.ends.p0), pinned_along(&self.ends.pl));
        let guards_b = match (p0_fixed, pl_fixed) {
            (true, _) => true,
            (false, true) => false,
            (false, false) => {
                // Ties keep node b, as before.
                seabed.gap(self.ends.p0.position) >= seabed.gap(self.ends.pl.position)
            }
        };
        let ne = self.layout.elements;
        let mut contact = vec![false; ne];
        for e in self.rod.element_slots() {
            contact[e] = true;
        }
        let end_element = if guards_b && pl_fixed {
            ne.checked_sub(1)
        } else if !guards_b && p0_fixed {
            Some(0)
        } else {
            None
        };
        // Soil is a force, not a constraint: every element has it, the end
        // elements included.
        if let Some(c) = end_element
            .filter(|_| seabed.stiffness().is_none())
            .and_then(|e| contact.get_mut(e))
        {
            *c = false;
        }
        // Each end prescribed along the normal (the anchor of a line laid
        // from it) on a rigid seabed (plane or grid): the seabed carries its
        // share of that end's support (`crate::contact::anchor_shares`).
        let rigid =
            matches!(&seabed, Surface::Plane(_) | Surface::Grid(_)) && seabed.stiffness().is_none();
        self.anchor_ends = [rigid && p0_fixed, rigid && pl_fixed];
        self.contact_guards_b = guards_b;
        self.contact = contact;
        self.seabed = Some(seabed);
        Ok(self)
    }

    /// The seabed plane, if the model's seabed is one ([`Model::surface`]
    /// for any seabed).
    pub fn seabed(&self) -> Option<&Seabed> {
        match &self.seabed {
            Some(Surface::Plane(s)) => Some(s),
            _ => None,
        }
    }

    /// The seabed bathymetry grid, if the model's seabed is one.
    pub fn bathymetry(&self) -> Option<&Bathymetry> {
        match &self.seabed {
            Some(Surface::Grid(b)) => Some(b),
            _ => None,
        }
    }

    /// The wellbore the rod is inside, if the model's surface is one.
    pub fn wellbore(&self) -> Option<&Wellbore> {
        match &self.seabed {
            Some(Surface::Hole(w)) => Some(w),
            _ => None,
        }
    }

    /// The seabed, plane or grid, if the model has one.
    pub fn surface(&self) -> Option<&Surface> {
        self.seabed.as_ref()
    }

    /// The constant `c` of the complementarity rows (N/m): the seabed's
    /// factor times the force scale over the length scale, so that both
    /// branches of a scaled row are of order one. Derived here, from the
    /// model's own scales, every time it is asked for.
    pub fn contact_constant(&self) -> f64 {
        self.seabed.as_ref().map_or(0.0, |s| {
            s.complementarity_factor() * self.scales.force / self.scales.length
        })
    }

    /// The largest smoothing of the complementarity rows along a load path
    /// (N, `crate::contact::smoothing_at`): the seabed's smoothing factor
    /// times the force scale. Zero at full load whatever it is.
    pub fn contact_smoothing(&self) -> f64 {
        self.seabed
            .as_ref()
            .map_or(0.0, |s| s.smoothing_factor() * self.scales.force)
    }

    /// Whether each contact row guards its element's node b (else node a).
    pub fn contact_guards_b(&self) -> bool {
        self.contact_guards_b
    }

    /// The node element `e`'s contact row guards.
    pub fn contact_node(&self, e: usize) -> usize {
        e + usize::from(self.contact_guards_b)
    }

    /// Whether element slot `e`'s contact row carries the friction of the
    /// plane's share of an end's support
    /// ([`crate::contact::anchor_shares`]): `e` is beside an end prescribed
    /// along the normal and its row guards its other node.
    pub fn contact_anchor(&self, e: usize) -> bool {
        let last = self.layout.elements.checked_sub(1);
        self.has_contact(e)
            && if self.contact_guards_b {
                e == 0 && self.anchor_ends[0]
            } else {
                Some(e) == last && self.anchor_ends[1]
            }
    }

    /// Element slot `e`'s `h / EA` (m/N) on an extensible rod
    /// ([`Effect::Extensible`]), else zero: the stretch of a point force
    /// the contact rows put at a node (`crate::contact::RowConstants`).
    pub fn contact_compliance(&self, e: usize) -> f64 {
        self.effects
            .iter()
            .find_map(|effect| match effect {
                Effect::Extensible { axial_stiffness } => Some(1.0 / axial_stiffness),
                _ => None,
            })
            .map_or(0.0, |c| c * self.rod.element_length(e))
    }

    /// On a soil plane or grid with friction, the tributary lengths (m) of element
    /// slot `e`'s node a and node b whose friction its rows carry, 0 for a
    /// node whose friction another element's rows carry (and on every
    /// element elsewhere). A node's tributary length is half of each
    /// element with contact beside it, as its soil force's
    /// ([`crate::contact::soil_node_forces`]). Each node's friction is
    /// carried by one element, the one on its P0 side (the node is its node
    /// b) where the friction points toward P0 or across the rod, the one on
    /// its PL side (its node a) where it points toward PL; where that
    /// element has no contact (an end, a joint), by the other. The carrying
    /// element's nodal internal force at the node is then the force on the
    /// node's far side (`docs/contact.md`, "Friction on soil").
    pub fn contact_tributary(&self, e: usize) -> [f64; 2] {
        let Some(seabed) = &self.seabed else {
            return [0.0; 2];
        };
        let (Some(_), Some(friction)) = (seabed.stiffness(), seabed.seabed_friction()) else {
            return [0.0; 2];
        };
        if !self.has_contact(e) {
            return [0.0; 2];
        }
        let nodes = self.layout.elements + 1;
        let tributary = |i: usize| {
            [i.wrapping_sub(1), i]
                .into_iter()
                .filter(|&j| j < self.layout.elements && self.has_contact(j))
                .map(|j| 0.5 * self.rod.element_length(j))
                .sum::<f64>()
        };
        // The element that carries node i's friction.
        let toward_pl = friction.per_newton().0 > 0.0;
        let carrier = |i: usize| {
            let (first, second) = if toward_pl {
                (i, i.wrapping_sub(1))
            } else {
                (i.wrapping_sub(1), i)
            };
            [first, second]
                .into_iter()
                .find(|&j| j < self.layout.elements && self.has_contact(j))
        };
        [e, e + 1].map(|i| {
            if i < nodes && carrier(i) == Some(e) {
                tributary(i)
            } else {
                0.0
            }
        })
    }

    /// Whether P0 (`0`) and PL (`1`) are prescribed along the normal of a
    /// rigid seabed ([`crate::contact::anchor_shares`]).
    pub fn anchor_ends(&self) -> [bool; 2] {
        self.anchor_ends
    }

    /// Whether element slot `e` has a contact row.
    pub fn has_contact(&self, e: usize) -> bool {
        self.contact.get(e).copied().unwrap_or(false)
    }

    /// The line a rigid spin of the whole rod could turn about, as a point on
    /// it and its unit direction: the line through both ends when each end is
    /// held on it. An end is held on the line when every translation it is
    /// free in (a load or a spring) is along the line; the held components
    /// place it, the free ones are taken at its reference position. `None`
    /// when an end can move off the line, or the ends coincide.
    pub fn spin_axis(&self) -> Option<([f64; 3], [f64; 3])> {
        let placed = |spec: &EndSpec| -> [f64; 3] {
            let mut p = [0.0; 3];
            for (k, a) in spec.axes.iter().enumerate() {
                let v = match spec.conditions[k] {
                    Condition::Displacement(v) => v,
                    _ => (0..3).map(|i| spec.position[i] * a[i]).sum(),
                };
                (0..3).for_each(|i| p[i] += v * a[i]);
            }
            p
        };
        let (a, b) = (placed(&self.ends.p0), placed(&self.ends.pl));
        let chord = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let c = norm3(chord);
        if c.is_nan() || c <= 0.0 {
            return None;
        }
        let along = chord.map(|v| v / c);
        let held_on_line = |spec: &EndSpec| {
            (0..3).all(|k| {
                matches!(spec.conditions[k], Condition::Displacement(_)) || {
                    let a = spec.axes[k];
                    let d = a[0] * along[0] + a[1] * along[1] + a[2] * along[2];
                    (norm3(a).powi(2) - d * d).max(0.0).sqrt() <= 1e-12 * norm3(a)
                }
            })
        };
        (held_on_line(&self.ends.p0) && held_on_line(&self.ends.pl)).then_some((a, along))
    }

    /// A rigid motion no condition or load restrains, if the end conditions and
    /// effects leave one: with both ends held on the line through them
    /// ([`Model::spin_axis`]: pinned-pinned, or a roller along that line) and
    /// only loads in the rotation directions at both ends, the spin about the
    /// line is free unless a distributed or point load acts across it (a heavy
    /// cable hangs) or an end moment acts (coordination then decides).
    pub fn free_mode(&self) -> Option<&'static str> {
        let chord = match self.spin_axis() {
            Some((_, along)) => Some(along),
            // Both ends held at one point (a closed ring): every axis
            // through it is a spin axis.
            None => match (
                self.ends.p0.prescribed_position(),
                self.ends.pl.prescribed_position(),
            ) {
                (Some(a), Some(b)) if a == b => None,
                _ => return None,
            },
        };
        let loads_only = |spec: &EndSpec| {
            spec.conditions[3..]
                .iter()
                .all(|c| matches!(c, Condition::Load { .. }))
        };
        if !(loads_only(&self.ends.p0) && loads_only(&self.ends.pl)) {
            return None;
        }
        let moments = [&self.ends.p0, &self.ends.pl].iter().any(|spec| {
            spec.conditions[3..]
                .iter()
                .any(|c| matches!(c, Condition::Load { value, .. } if *value != 0.0))
        });
        let across = |v: &[f64; 3]| {
            let Some(chord) = chord else {
                return norm3(*v) > 0.0;
            };
            let d = v[0] * chord[0] + v[1] * chord[1] + v[2] * chord[2];
            let perp = (norm3(*v).powi(2) - d * d).max(0.0).sqrt();
            perp > 1e-12 * norm3(*v)
        };
        let restrained = self.effects.iter().any(|e| e.restrains_spin(&across));
        (!restrained && !moments).then_some("rigid rotation about the chord through P0 and PL")
    }

    /// The first load of the model that is not conservative, in words, or
    /// `None` when every load derives from a potential (dead forces,
    /// translational springs, prescribed displacements). Follower end loads
    /// and Morison loads depend on the state in a way no potential gives; a
    /// moment of fixed axes (at an end, per length or at a node) is not
    /// conservative for finite rotations in 3D, and neither is a rotational
    /// spring acting on a rotation-vector component, except at an end whose
    /// rotation is held about two axes (it turns about one axis, and the
    /// work of a moment there depends on that angle alone). Where one acts, the
    /// count of crossings along the load path does not tell stability
    /// (`docs/solver.md`, "Stability").
    pub fn non_conservative(&self) -> Option<&'static str> {
        for e in &self.effects {
            match e {
                Effect::Hydro(_) | Effect::HydroProfile { .. } => {
                    return Some("the Morison load of current and waves");
                }
                Effect::DistributedMoment { per_length, frame } if norm3(*per_length) > 0.0 => {
                    return Some(match frame {
                        LoadFrame::Follower => "a follower distributed moment",
                        LoadFrame::Dead => "a distributed moment of fixed axes",
                    });
                }
                Effect::PointMoment { moment, .. } if norm3(*moment) > 0.0 => {
                    return Some("a point moment of fixed axes");
                }
                _ => {}
            }
        }
        for spec in [&self.ends.p0, &self.ends.pl] {
            // An end whose rotation is held about two axes turns about one
            // axis only: the end's attitude is a function of one angle θ, so
            // the work of any moment or rotational spring there (dead or
            // follower, since neither depends on the position) is a
            // one-form in θ alone, exact. Greenhill's shaft is such an end.
            let one_angle = spec.conditions[3..]
                .iter()
                .filter(|c| !matches!(c, Condition::Displacement(_)))
                .count()
                <= 1;
            for (d, c) in spec.conditions.iter().enumerate() {
                if d >= 3 && one_angle {
                    continue;
                }
                match c {
                    Condition::Load {
                        value,
                        frame: LoadFrame::Follower,
                    } if *value != 0.0 => return Some("a follower end load"),
                    Condition::Load { value, .. } if *value != 0.0 && d >= 3 => {
                        return Some("an end moment of fixed axes");
                    }
                    Condition::Spring { .. } if d >= 3 => {
                        return Some("a rotational spring on a rotation-vector component");
                    }
                    _ => {}
                }
            }
        }
        None
    }

    /// The rod: geometry, mesh and sections.
    pub fn rod(&self) -> &Rod {
        &self.rod
    }

    /// The validated end conditions.
    pub fn ends(&self) -> &EndConditions {
        &self.ends
    }

    /// The effects, as given.
    pub fn effects(&self) -> &[Effect] {
        &self.effects
    }

    /// The ordering of the unknowns.
    pub fn layout(&self) -> Layout {
        self.layout
    }

    /// The element terms with their parameters, one block per term.
    pub fn blocks(&self) -> &[TermBlock] {
        &self.blocks
    }

    /// The end rows at P0 (closures and gauge last).
    pub fn p0_rows(&self) -> &[EndRowInstance] {
        &self.p0_rows
    }

    /// The end rows at PL.
    pub fn pl_rows(&self) -> &[EndRowInstance] {
        &self.pl_rows
    }

    /// The load-aware characteristic scales.
    pub fn scales(&self) -> Scales {
        self.scales
    }

    /// The size of the applied loads, stiffness left out.
    pub fn applied_loads(&self) -> AppliedLoads {
        self.applied
    }

    /// The discretisation scheme of every element.
    pub fn scheme(&self) -> Scheme {
        self.scheme
    }

    /// Whether `other` has the same kernels on the same elements and the same
    /// end rows, so that one assembled pattern (and its analysis) serves both;
    /// `Err` names the first part that differs.
    pub fn same_structure(&self, other: &Model) -> Result<(), StructureChange> {
        let differs = |part| Err(StructureChange { part });
        if self.layout != other.layout {
            return differs("the unknowns (mesh, gauge or extensibility)");
        }
        if self.scheme != other.scheme {
            return differs("the scheme");
        }
        if self.blocks.len() != other.blocks.len()
            || self
                .blocks
                .iter()
                .zip(&other.blocks)
                .any(|(x, y)| x.term != y.term || x.elements != y.elements)
        {
            return differs("the element terms (the set of effects or where they act)");
        }
        let rows = |a: &[EndRowInstance], b: &[EndRowInstance]| {
            a.len() == b.len()
                && a.iter().zip(b).all(|(x, y)| {
                    x.end == y.end
                        && x.direction == y.direction
                        && x.quantity == y.quantity
                        && x.ramp.is_some() == y.ramp.is_some()
                        && x.terms.len() == y.terms.len()
                        && x.terms.iter().zip(&y.terms).all(|(s, t)| s.0 == t.0)
                })
        };
        if !rows(&self.p0_rows, &other.p0_rows) || !rows(&self.pl_rows, &other.pl_rows) {
            return differs("the end rows (the kinds of end condition)");
        }
        // The contact rows widen the element pattern; the plane's values
        // (height, normal) are read from the model at every evaluation.
        if self.contact != other.contact || self.contact_guards_b != other.contact_guards_b {
            return differs("the seabed (present or not)");
        }
        Ok(())
    }

    /// All end rows in equation order: P0 rows (closures and gauge last), then PL.
    pub fn end_rows(&self) -> impl Iterator<Item = &EndRowInstance> {
        self.p0_rows.iter().chain(self.pl_rows.iter())
    }

    /// Parameters of block `b`, element slot `i`, at load factor `lambda`.
    pub fn element_params(&self, b: usize, i: usize, lambda: f64, out: &mut Vec<f64>) {
        let block = &self.blocks[b];
        out.clear();
        out.extend(
            block.fixed[i]
                .iter()
                .zip(&block.load[i])
                .map(|(f, l)| f + lambda * l),
        );
    }

    /// Parameters of block `b`, element slot `i`, at load factor `lambda` and
    /// element state `x` (node a, node b): the numbers of
    /// [`Model::element_params`], with a tabulated current's piece at the
    /// element's midpoint depth, written into `out` (the assembly's buffer on
    /// its stack) and returned as the slice the kernel takes.
    #[inline]
    pub fn element_params_at<'a>(
        &self,
        b: usize,
        i: usize,
        lambda: f64,
        x: &[f64],
        out: &'a mut [f64; MAX_ELEMENT_PARAMS],
    ) -> &'a [f64] {
        let block = &self.blocks[b];
        let (Some(fixed), Some(load)) = (block.fixed.get(i), block.load.get(i)) else {
            return &[];
        };
        // Every term reads at most `MAX_ELEMENT_PARAMS` (a test checks the
        // blocks the model builds); a kernel handed fewer than it reads stops
        // at its own length check.
        let width = fixed.len().min(load.len()).min(MAX_ELEMENT_PARAMS);
        let p = &mut out[..width];
        for ((p, f), l) in p.iter_mut().zip(fixed).zip(load) {
            *p = f + lambda * l;
        }
        if let Some(table) = &block.current {
            table.linearise(x, p);
        }
        p
    }

    /// Positions of block `b`'s parameters whose load rate is not `+0.0` in
    /// some slot, the only ones [`Model::element_params_ramped`] has to
    /// compute (weight: its three components; Morison: the density alone),
    /// each with its rate where every slot has the same one. Derived once
    /// when the model is built (its private `derive_rates`); empty for a block `b` the
    /// model does not have.
    pub fn ramped_params(&self, b: usize) -> &[Ramped] {
        self.rates
            .get(b)
            .and_then(|r| self.ramped.get(r.ramped.clone()))
            .unwrap_or(&[])
    }

    /// Whether no parameter of block `b` moves with the load factor and no
    /// current table rewrites any, so that every evaluation reads the slot's
    /// parameters in place ([`TermBlock::fixed`]) instead of filling them.
    /// Derived once when the model is built (its private `derive_rates`).
    pub fn params_static(&self, b: usize) -> bool {
        self.rates.get(b).is_some_and(|r| r.fixed)
    }

    /// [`Model::element_params_at`] with the positions that move with the
    /// load factor given (`ramped`, from [`Model::ramped_params`]): the
    /// same bits. Every other position has a rate of exactly `+0.0`, so its
    /// value `f + λ · 0.0` is `f + z` with the one product `z = λ · 0.0`
    /// (which keeps the sign of a zero and a NaN `λ` as before), a pass that
    /// vectorises instead of a product per parameter. A rate shared by every
    /// slot is read from `ramped`, not from the slot's row of rates: inside
    /// the interleaved elimination that row is out of cache, and waiting for
    /// it was most of the fill's time.
    #[inline]
    pub fn element_params_ramped<'a>(
        &self,
        b: usize,
        i: usize,
        lambda: f64,
        x: &[f64],
        ramped: &[Ramped],
        out: &'a mut [f64; MAX_ELEMENT_PARAMS],
    ) -> &'a [f64] {
        let block = &self.blocks[b];
        let (Some(fixed), Some(load)) = (block.fixed.get(i), block.load.get(i)) else {
            return &[];
        };
        let width = fixed.len().min(load.len()).min(MAX_ELEMENT_PARAMS);
        let p = &mut out[..width];
        let z = lambda * 0.0;
        for (p, f) in p.iter_mut().zip(fixed) {
            *p = f + z;
        }
        for r in ramped {
            let rate = match r.rate {
                Some(rate) => Some(rate),
                None => load.get(r.index).copied(),
            };
            if let (Some(p), Some(f), Some(l)) = (p.get_mut(r.index), fixed.get(r.index), rate) {
                *p = f + lambda * l;
            }
        }
        if let Some(table) = &block.current {
            table.linearise(x, p);
        }
        p
    }

    /// Parameters of an end row's term `t` at load factor `lambda`.
    pub fn end_params(row: &EndRowInstance, t: usize, lambda: f64, out: &mut Vec<f64>) {
        out.clear();
        out.extend_from_slice(&row.terms[t].1);
        if let Some(r) = row.ramp
            && r.term == t
        {
            out[r.index] = r.start + lambda * (r.target - r.start);
            if let Some(m) = r.reference {
                out[..4].copy_from_slice(&crate::quat::slerp(m.from, m.to, lambda));
            }
        }
    }
}

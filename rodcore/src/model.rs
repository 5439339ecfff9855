//! A rod, its end conditions and its effects, turned into kernel instances: the
//! element terms with their parameters per element, the end rows with theirs, the
//! unknown layout and the load-aware scales (`docs/theory.md` section 4).
//!
//! Parameters depend on the load factor `λ`: distributed and point loads scale
//! with `λ`; every end row's prescribed value moves from its value in the start
//! state (`λ = 0`) to its target (`λ = 1`), so the start state solves the `λ = 0`
//! problem and the load path follows from it.

use crate::effects::{CurrentTable, Effect, Hydro, Superposition};
use crate::ends::{Condition, End, EndConditions, EndSpec, LoadFrame};
use crate::error::{ModelError, StructureChange};
use crate::kernel::{ElementTerm, EndRow, MAX_ELEMENT_PARAMS};
use crate::layout::Layout;
use crate::rod::Rod;
use crate::scheme::{Scheme, SchemeError};
use crate::vec3::norm as norm3;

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
/// ([`Model::ramped_params`]).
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

/// What an end row prescribes, for scaling and reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// A position component (m).
    Position,
    /// A rotation-vector component (rad).
    Rotation,
    /// A force (N): a force condition or a translational spring.
    Force,
    /// A moment (N m): a moment condition or a rotational spring.
    Moment,
    /// `q · q - 1`
    UnitNorm,
    /// `q · Q`
    QDotDq,
    /// The roll-gauge condition.
    Roll,
}

/// Where the prescribed value of an end row lives, and how it ramps.
#[derive(Clone, Copy, Debug)]
pub struct Ramp {
    /// Term of the row and parameter index holding the value.
    pub term: usize,
    /// Index of the value in that term's parameters.
    pub index: usize,
    /// The row is `g(x) - coef * value` (`coef` is `k` for a spring's rest value).
    pub coef: f64,
    /// The value at full load (`lambda = 1`), in the row's unit (m, rad, N, N m; a
    /// spring's rest value in m or rad).
    pub target: f64,
    /// Value in the start state (set by `System::anchor_start` (in `assembly`)).
    pub start: f64,
    /// For a prescribed rotation along the load path: the reference attitude
    /// the row measures from, moved with the load factor (set by
    /// `System::anchor_start`; `None` at full load and for every other row).
    pub reference: Option<MovingReference>,
}

/// The reference attitude of a prescribed rotation row while the load path is
/// followed: `slerp(from, to, lambda)`, written into the row's first four
/// parameters, with the prescribed component ramped from 0 to its target.
///
/// Why: the rotation vector `Log(q ⊗ conj(q_ref))` is defined for rotations up
/// to a half turn. A start whose end attitude is far from `q_ref` (the far end
/// of a straight rod, 2.75 rad from it in the 729 check) begins the ramp near
/// that limit, where a prescribed nonzero component ends the admissible set of
/// attitudes; strategy solves of the 729 check followed the path into it and
/// stopped there (`docs/solver.md`). Measured from the start's own end attitude
/// instead, the ramp begins at rotation zero, and at `lambda = 1` the row is the
/// user's condition exactly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MovingReference {
    /// Reference attitude at `lambda = 0` (unit quaternion, scalar first): the start's
    /// own end attitude.
    pub from: [f64; 4],
    /// Reference attitude at `lambda = 1`: the user's `q_ref`.
    pub to: [f64; 4],
}

/// One end row: a sum of end-row kernels.
#[derive(Clone, Debug)]
pub struct EndRowInstance {
    /// The end the row belongs to.
    pub end: End,
    /// Direction index 0..6, or `None` for the closures and the gauge row.
    pub direction: Option<usize>,
    /// What the row prescribes.
    pub quantity: Quantity,
    /// The end-row kernels whose values are summed, each with its parameters (order of
    /// `docs/discretisation.md`, "End rows").
    pub terms: Vec<(EndRow, Vec<f64>)>,
    /// Where the prescribed value lives and how it moves with the load factor; `None`
    /// for the closures and the gauge row.
    pub ramp: Option<Ramp>,
}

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
    /// The discretisation scheme of every element.
    pub(crate) scheme: Scheme,
}

/// A row's quantity, its kernel terms, and its ramp (value index, coefficient, target).
type RowParts = (Quantity, Vec<(EndRow, Vec<f64>)>, Option<(usize, f64, f64)>);

fn end_rows(
    spec: &EndSpec,
    end: End,
    rod: &Rod,
    w0: Option<[f64; 3]>,
    gauge: bool,
) -> Vec<EndRowInstance> {
    let s = end.side();
    let e = match end {
        End::P0 => 0,
        End::PL => rod.elements() - 1,
    };
    let k = rod.section(e).as_array();
    let qr = spec.attitude;
    let mut rows = Vec::new();
    for (d, cond) in spec.conditions.iter().enumerate() {
        let axis = spec.axes[d % 3];
        let body_axis = {
            let mut a = [0.0; 3];
            a[d % 3] = 1.0;
            a
        };
        let rotation = d >= 3;
        let gauge_here = gauge && end == End::P0 && rotation;
        let (quantity, terms, ramp): RowParts = match (*cond, rotation) {
            (Condition::Displacement(v), false) => (
                Quantity::Position,
                vec![(EndRow::Position, vec![axis[0], axis[1], axis[2], v])],
                Some((3, 1.0, v)),
            ),
            // A zero component is `vec(q ⊗ conj(q_ref)) · a = 0` (`docs/theory.md`
            // section 5): the same attitudes, with no half-turn limit, where the
            // rotation vector's sign normalisation would flip the row (and the
            // sign of det J, a false critical point) as the end turns past it.
            // Its eighth parameter only keeps the ramp's slot: the value stays 0.
            (Condition::Displacement(v), true) => (
                Quantity::Rotation,
                vec![(
                    if v == 0.0 {
                        EndRow::RotationZero
                    } else {
                        EndRow::Rotation
                    },
                    vec![qr[0], qr[1], qr[2], qr[3], axis[0], axis[1], axis[2], v],
                )],
                Some((7, 1.0, v)),
            ),
            (
                Condition::Load {
                    value,
                    frame: LoadFrame::Dead,
                },
                false,
            ) => (
                Quantity::Force,
                vec![(EndRow::Force, vec![s, axis[0], axis[1], axis[2], value])],
                Some((4, 1.0, value)),
            ),
            (
                Condition::Load {
                    value,
                    frame: LoadFrame::Follower,
                },
                false,
            ) => (
                Quantity::Force,
                vec![(
                    EndRow::ForceBody,
                    vec![s, body_axis[0], body_axis[1], body_axis[2], value],
                )],
                Some((4, 1.0, value)),
            ),
            (Condition::Load { value, frame }, true) => {
                let (row, a, w0row, gauge_row) = match frame {
                    LoadFrame::Dead => {
                        (EndRow::Moment, axis, EndRow::MomentW0, EndRow::GaugeTorque)
                    }
                    LoadFrame::Follower => (
                        EndRow::MomentBody,
                        body_axis,
                        EndRow::MomentBodyW0,
                        EndRow::GaugeTorqueBody,
                    ),
                };
                let mut terms = vec![(row, vec![s, a[0], a[1], a[2], value, k[0], k[1], k[2]])];
                if let Some(w) = w0 {
                    terms.push((
                        w0row,
                        vec![s, a[0], a[1], a[2], k[0], k[1], k[2], w[0], w[1], w[2]],
                    ));
                }
                if gauge_here {
                    terms.push((gauge_row, vec![a[0], a[1], a[2]]));
                }
                (Quantity::Moment, terms, Some((4, 1.0, value)))
            }
            (Condition::Spring { stiffness, rest }, false) => (
                Quantity::Force,
                vec![(
                    EndRow::SpringTranslation,
                    vec![s, axis[0], axis[1], axis[2], stiffness, rest],
                )],
                Some((5, stiffness, rest)),
            ),
            (Condition::Spring { stiffness, rest }, true) => {
                let mut terms = vec![(
                    EndRow::SpringRotation,
                    vec![
                        s, qr[0], qr[1], qr[2], qr[3], axis[0], axis[1], axis[2], stiffness, rest,
                        k[0], k[1], k[2],
                    ],
                )];
                if let Some(w) = w0 {
                    terms.push((
                        EndRow::MomentW0,
                        vec![
                            s, axis[0], axis[1], axis[2], k[0], k[1], k[2], w[0], w[1], w[2],
                        ],
                    ));
                }
                if gauge_here {
                    terms.push((EndRow::GaugeTorque, vec![axis[0], axis[1], axis[2]]));
                }
                (Quantity::Moment, terms, Some((9, stiffness, rest)))
            }
        };
        rows.push(EndRowInstance {
            end,
            direction: Some(d),
            quantity,
            terms,
            ramp: ramp.map(|(index, coef, target)| Ramp {
                term: 0,
                index,
                coef,
                target,
                start: target,
                reference: None,
            }),
        });
    }
    if end == End::P0 {
        rows.push(EndRowInstance {
            end,
            direction: None,
            quantity: Quantity::UnitNorm,
            terms: vec![(EndRow::UnitNorm, vec![])],
            ramp: None,
        });
        rows.push(EndRowInstance {
            end,
            direction: None,
            quantity: Quantity::QDotDq,
            terms: vec![(EndRow::QDotDq, vec![])],
            ramp: None,
        });
        if gauge {
            rows.push(EndRowInstance {
                end,
                direction: None,
                quantity: Quantity::Roll,
                terms: vec![(EndRow::RollGauge, vec![qr[0], qr[1], qr[2], qr[3], 0.0])],
                ramp: None,
            });
        }
    }
    rows
}

/// Whether the roll of the material frame about the tangent is a gauge: A = B
/// in every section, `w0` along `e3` (or absent), no distributed moment, and no
/// follower (body-axis) end load.
pub fn roll_is_gauge(rod: &Rod, ends: &EndConditions, effects: &[Effect]) -> bool {
    let isotropic = (0..rod.elements()).all(|e| rod.section(e).is_isotropic());
    let effects_ok = effects.iter().all(|e| match e {
        Effect::IntrinsicCurvature { curvature } => curvature[0] == 0.0 && curvature[1] == 0.0,
        Effect::DistributedMoment { .. } => false,
        _ => true,
    });
    let dead = |spec: &EndSpec| {
        spec.conditions.iter().all(|c| {
            !matches!(
                c,
                Condition::Load {
                    frame: LoadFrame::Follower,
                    ..
                }
            )
        })
    };
    isotropic && effects_ok && dead(&ends.p0) && dead(&ends.pl)
}

/// The element kernel name of an effect (`docs/discretisation.md`), for errors.
fn effect_name(effect: &Effect) -> &'static str {
    match effect {
        Effect::Weight { .. } => "weight",
        Effect::IntrinsicCurvature { .. } => "intrinsic_curvature",
        Effect::Extensible { .. } => "extensible",
        Effect::DistributedMoment {
            frame: LoadFrame::Dead,
            ..
        } => "distributed_moment",
        Effect::DistributedMoment {
            frame: LoadFrame::Follower,
            ..
        } => "distributed_moment_body",
        Effect::PointForce { .. } => "point_force",
        Effect::PointMoment { .. } => "point_moment",
        Effect::Hydro(_) => "hydro",
        Effect::WeightProfile { .. } => "weight (varying along the rod)",
        Effect::HydroProfile { .. } => "hydro (varying along the rod)",
    }
}

/// The Morison blocks of a hydrodynamic effect on the element slots `all`
/// (diameters per given element, or the effect's one), and the largest load per
/// length it can make (N/m, for scaling).
///
/// With the paper's Eq. 37 superposition and both current and waves, the
/// current-only and the wave-only kernels run side by side on the same
/// parameters: their sum is exactly the separately computed loads added.
fn hydro_blocks(
    rod: &Rod,
    all: &[usize],
    h: &Hydro,
    diameters: Option<&[f64]>,
) -> (Vec<TermBlock>, f64) {
    let terms = match (h.has_current(), h.has_waves(), h.superposition) {
        (true, true, Superposition::SummedVelocity) => vec![ElementTerm::Hydro],
        (true, true, Superposition::SeparateLoads) => {
            vec![ElementTerm::HydroCurrent, ElementTerm::HydroWave]
        }
        (false, true, _) => vec![ElementTerm::HydroWave],
        _ => vec![ElementTerm::HydroCurrent],
    };
    let diameter = diameters.map_or(h.diameter, |d| d.iter().copied().fold(0.0, f64::max));
    let v = h.max_current() + std::f64::consts::PI * h.wave_height / h.wave_period;
    let force = 0.5 * h.rho * h.drag_coefficient * diameter * v * v;
    let (fixed, load): (SlotParams, SlotParams) = all
        .iter()
        .map(|&e| {
            let mut fixed = h.params(rod.element_length(e));
            if let Some(d) = diameters {
                // Parameter 4 is the hydrodynamic diameter.
                fixed[4] = d.get(rod.given_element(e)).copied().unwrap_or(h.diameter);
            }
            let mut load = vec![0.0; fixed.len()];
            // The load factor scales the water density: f = λ f(ρ).
            load[1] = fixed[1];
            fixed[1] = 0.0;
            (fixed, load)
        })
        .unzip();
    let blocks = terms
        .into_iter()
        .map(|term| TermBlock {
            term,
            elements: all.to_vec(),
            fixed: fixed.clone(),
            load: load.clone(),
            current: h.current_table.clone(),
        })
        .collect();
    (blocks, force)
}

/// The joints of a rod as one block (`None` without joints): parameters
/// `[A_a, B_a, C_a, A_b, B_b, C_b, w01, w02, w03]`, none of them ramped.
fn joint_block(rod: &Rod, w0: [f64; 3]) -> Option<TermBlock> {
    let joints = rod.joint_slots();
    if joints.is_empty() {
        return None;
    }
    let fixed = joints
        .iter()
        .filter_map(|&e| rod.joint_sections(e))
        .map(|(a, b)| {
            let mut p = Vec::with_capacity(9);
            p.extend(a.as_array());
            p.extend(b.as_array());
            p.extend(w0);
            p
        })
        .collect();
    Some(TermBlock {
        term: ElementTerm::Joint,
        load: std::iter::repeat_n([0.0; 9], joints.len()).collect(),
        elements: joints,
        fixed,
        current: None,
    })
}

/// Checks that every effect can act on `rod`: finite values, point loads at
/// interior nodes, one value per element in the profiles, a positive axial
/// stiffness, and sea parameters a Morison load can be evaluated with.
pub fn check_effects(rod: &Rod, effects: &[Effect]) -> Result<(), ModelError> {
    // A second effect of these kinds would be summed by the element blocks
    // but taken once by the end rows and the starts: refused, naming both.
    let single = |e: &Effect| match e {
        Effect::IntrinsicCurvature { .. } => Some("intrinsic_curvature"),
        Effect::Extensible { .. } => Some("extensible"),
        Effect::Hydro(_) | Effect::HydroProfile { .. } => Some("hydro"),
        Effect::WeightProfile { .. } => Some("weight (varying along the rod)"),
        _ => None,
    };
    for (index, effect) in effects.iter().enumerate() {
        if let Some(name) = single(effect)
            && let Some(first) = effects[..index]
                .iter()
                .position(|e| single(e) == Some(name))
        {
            return Err(ModelError::Duplicate { index, first, name });
        }
    }
    // Nodes are counted over every slot (joints have two coincident nodes);
    // profiles have one value per element as given, joints excluded.
    let n = rod.elements();
    let given = rod.element_slots().len();
    for (index, effect) in effects.iter().enumerate() {
        let name = effect_name(effect);
        let bad = |field: &'static str, value: f64, rule: String| ModelError::Effect {
            index,
            name,
            field,
            value,
            rule,
        };
        let finite = |field: &'static str, v: &[f64]| match v.iter().find(|x| !x.is_finite()) {
            Some(&x) => Err(bad(field, x, "must be finite".into())),
            None => Ok(()),
        };
        match effect {
            Effect::Weight { per_length } => finite("per_length (N/m)", per_length)?,
            Effect::IntrinsicCurvature { curvature } => finite("curvature (1/m)", curvature)?,
            Effect::Extensible { axial_stiffness } => {
                if !(axial_stiffness.is_finite() && *axial_stiffness > 0.0) {
                    return Err(bad(
                        "axial_stiffness (N)",
                        *axial_stiffness,
                        "must be positive and finite".into(),
                    ));
                }
            }
            Effect::DistributedMoment { per_length, .. } => {
                finite("per_length (N m/m)", per_length)?
            }
            Effect::PointForce { node, force: v } | Effect::PointMoment { node, moment: v } => {
                if *node == 0 || *node >= n {
                    return Err(bad(
                        "node",
                        *node as f64,
                        format!(
                            "must be an interior node, 1 to {} on a rod of {n} elements (end \
                             loads are end conditions)",
                            n.saturating_sub(1)
                        ),
                    ));
                }
                let field = if matches!(effect, Effect::PointForce { .. }) {
                    "force (N)"
                } else {
                    "moment (N m)"
                };
                finite(field, v)?;
            }
            Effect::WeightProfile { per_length } => {
                if per_length.len() != given {
                    return Err(bad(
                        "per_length entries",
                        per_length.len() as f64,
                        format!("must be one per element, {given}"),
                    ));
                }
                for w in per_length {
                    finite("per_length (N/m)", w)?;
                }
            }
            Effect::Hydro(h) | Effect::HydroProfile { hydro: h, .. } => {
                let fields = [
                    ("rho (kg/m^3)", h.rho),
                    ("drag_coefficient", h.drag_coefficient),
                    ("inertia_coefficient", h.inertia_coefficient),
                    ("diameter (m)", h.diameter),
                    ("current_surface (m/s)", h.current_surface),
                    ("current_mudline (m/s)", h.current_mudline),
                    ("current_direction", h.current_direction[0]),
                    ("current_direction", h.current_direction[1]),
                    ("current_direction", h.current_direction[2]),
                    ("depth (m)", h.depth),
                    ("still_water_z (m)", h.still_water_z),
                    ("wave_height (m)", h.wave_height),
                    ("wavenumber (1/m)", h.wavenumber),
                    ("wave_direction", h.wave_direction[0]),
                    ("wave_direction", h.wave_direction[1]),
                    ("phase (rad)", h.phase),
                ];
                if let Some(&(field, x)) = fields.iter().find(|(_, x)| !x.is_finite()) {
                    return Err(bad(field, x, "must be finite".into()));
                }
                if h.has_waves() && (h.wave_period.is_nan() || h.wave_period <= 0.0) {
                    return Err(bad(
                        "wave_period (s)",
                        h.wave_period,
                        "must be positive when there are waves".into(),
                    ));
                }
                if let Effect::HydroProfile { diameters, .. } = effect {
                    if diameters.len() != given {
                        return Err(bad(
                            "diameters",
                            diameters.len() as f64,
                            format!("must be one per element, {given}"),
                        ));
                    }
                    if let Some(&d) = diameters.iter().find(|d| !(d.is_finite() && **d > 0.0)) {
                        return Err(bad("diameter (m)", d, "must be positive and finite".into()));
                    }
                }
            }
        }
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
    /// zero where the scene has none.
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
        let term = match scheme {
            Scheme::Midpoint => return Ok(Model::build(rod, ends, effects)),
            Scheme::Hermite4 => ElementTerm::Hermite4,
            Scheme::Hermite6 => ElementTerm::Hermite6,
        };
        let mut weight: Option<[f64; 3]> = None;
        // A weight that varies by element (segments of different pipe), per
        // element as given to `Rod::new`; the kernel takes its weight per element.
        let mut profile: Option<Vec<[f64; 3]>> = None;
        let mut w0: Option<[f64; 3]> = None;
        for effect in &effects {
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
                // The last one, as for the end rows `Model::new` builds.
                Effect::IntrinsicCurvature { curvature } => w0 = Some(*curvature),
                other => {
                    return Err(ModelError::Scheme(SchemeError::UnsupportedEffect {
                        scheme,
                        effect: effect_name(other),
                    }));
                }
            }
        }
        // End rows, layout and load-aware scales are the scheme's too: only the
        // element blocks differ.
        let mut model = Model::build(rod, ends, effects);
        let rod = &model.rod;
        let slots = rod.element_slots();
        // Parameters `[h, A, B, C]`, `[wx, wy, wz]` (ramped by the load factor),
        // `[w01, w02, w03]` (fixed), in the kernel's order; zero where absent.
        let fixed = |e: usize| {
            let s = rod.section(e);
            let mut p = vec![rod.element_length(e), s.a, s.b, s.c];
            p.extend([0.0; 3]);
            p.extend(w0.unwrap_or([0.0; 3]));
            p
        };
        let load = |e: usize| {
            let mut p = vec![0.0; 4];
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
            p
        };
        let block = TermBlock {
            term,
            elements: slots.clone(),
            fixed: slots.iter().map(|&e| fixed(e)).collect(),
            load: slots.iter().map(|&e| load(e)).collect(),
            current: None,
        };
        // Joints take no load, so they are the same kernel in every scheme.
        let joints = joint_block(rod, w0.unwrap_or([0.0; 3]));
        model.blocks = std::iter::once(block).chain(joints).collect();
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
        let n = all.len();
        let mut blocks = vec![TermBlock {
            term: ElementTerm::Base,
            elements: all.clone(),
            fixed: all
                .iter()
                .map(|&e| {
                    let s = rod.section(e);
                    vec![rod.element_length(e), s.a, s.b, s.c]
                })
                .collect(),
            load: std::iter::repeat_n([0.0; 4], n).collect(),
            current: None,
        }];
        let mut w0 = None;
        let mut w0_sum = [0.0f64; 3];
        let mut distributed = [0.0f64; 3];
        let mut hydro_force = 0.0f64;
        let mut point_force = 0.0f64;
        for effect in &effects {
            let per_element = |f: &dyn Fn(usize) -> (Vec<f64>, Vec<f64>)| {
                let (fixed, load): (SlotParams, SlotParams) = all.iter().map(|&e| f(e)).unzip();
                (fixed, load)
            };
            match effect {
                Effect::Weight { per_length } => {
                    for i in 0..3 {
                        distributed[i] += per_length[i];
                    }
                    let (fixed, load) = per_element(&|e| {
                        (
                            vec![rod.element_length(e), 0.0, 0.0, 0.0],
                            vec![0.0, per_length[0], per_length[1], per_length[2]],
                        )
                    });
                    blocks.push(TermBlock {
                        term: ElementTerm::Weight,
                        elements: all.clone(),
                        fixed,
                        load,
                        current: None,
                    });
                }
                Effect::IntrinsicCurvature { curvature } => {
                    w0 = Some(*curvature);
                    for i in 0..3 {
                        w0_sum[i] += curvature[i];
                    }
                    let (fixed, load) = per_element(&|e| {
                        let s = rod.section(e);
                        (
                            vec![s.a, s.b, s.c, curvature[0], curvature[1], curvature[2]],
                            vec![0.0; 6],
                        )
                    });
                    blocks.push(TermBlock {
                        term: ElementTerm::IntrinsicCurvature,
                        elements: all.clone(),
                        fixed,
                        load,
                        current: None,
                    });
                }
                Effect::Extensible { axial_stiffness } => {
                    let (fixed, load) = per_element(&|e| {
                        (vec![rod.element_length(e), *axial_stiffness], vec![0.0; 2])
                    });
                    blocks.push(TermBlock {
                        term: ElementTerm::Extensible,
                        elements: all.clone(),
                        fixed,
                        load,
                        current: None,
                    });
                }
                Effect::DistributedMoment { per_length, frame } => {
                    let term = match frame {
                        LoadFrame::Dead => ElementTerm::DistributedMoment,
                        LoadFrame::Follower => ElementTerm::DistributedMomentBody,
                    };
                    let (fixed, load) = per_element(&|e| {
                        (
                            vec![rod.element_length(e), 0.0, 0.0, 0.0],
                            vec![0.0, per_length[0], per_length[1], per_length[2]],
                        )
                    });
                    blocks.push(TermBlock {
                        term,
                        elements: all.clone(),
                        fixed,
                        load,
                        current: None,
                    });
                }
                Effect::PointForce { node, force } => {
                    point_force = point_force.max(norm3(*force));
                    blocks.push(TermBlock {
                        term: ElementTerm::PointForce,
                        elements: vec![node.saturating_sub(1)],
                        fixed: [[0.0; 3]].into_iter().collect(),
                        load: [*force].into_iter().collect(),
                        current: None,
                    });
                }
                Effect::PointMoment { node, moment } => {
                    blocks.push(TermBlock {
                        term: ElementTerm::PointMoment,
                        elements: vec![node.saturating_sub(1)],
                        fixed: [[0.0; 3]].into_iter().collect(),
                        load: [*moment].into_iter().collect(),
                        current: None,
                    });
                }
                Effect::Hydro(h) => {
                    let (hb, force) = hydro_blocks(&rod, &all, h, None);
                    hydro_force = hydro_force.max(force);
                    blocks.extend(hb);
                }
                Effect::WeightProfile { per_length } => {
                    let mut largest = [0.0f64; 3];
                    for w in per_length {
                        if norm3(*w) > norm3(largest) {
                            largest = *w;
                        }
                    }
                    for i in 0..3 {
                        distributed[i] += largest[i];
                    }
                    let (fixed, load) = per_element(&|e| {
                        let w = per_length
                            .get(rod.given_element(e))
                            .copied()
                            .unwrap_or([0.0; 3]);
                        (
                            vec![rod.element_length(e), 0.0, 0.0, 0.0],
                            vec![0.0, w[0], w[1], w[2]],
                        )
                    });
                    blocks.push(TermBlock {
                        term: ElementTerm::Weight,
                        elements: all.clone(),
                        fixed,
                        load,
                        current: None,
                    });
                }
                Effect::HydroProfile {
                    hydro: h,
                    diameters,
                } => {
                    let (hb, force) = hydro_blocks(&rod, &all, h, Some(diameters));
                    hydro_force = hydro_force.max(force);
                    blocks.extend(hb);
                }
            }
        }
        // The element blocks add up their intrinsic curvatures; the joints must
        // see the same w0 to keep the moment, not K w, continuous.
        blocks.extend(joint_block(&rod, w0_sum));
        // Both ends pinned: the roll about the tangent is a gauge only when m . d3
        // is a first integral (docs/theory.md section 5); otherwise the rod is determined
        // and the system is square without the extra unknown.
        let gauge = ends.gauge && roll_is_gauge(&rod, &ends, &effects);
        let mut ends = ends;
        ends.gauge = gauge;
        let p0_rows = end_rows(&ends.p0, End::P0, &rod, w0, gauge);
        let pl_rows = end_rows(&ends.pl, End::PL, &rod, w0, gauge);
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
        let force = (a / (length * length))
            .max(end_force)
            .max(norm3(distributed) * length)
            .max(hydro_force * length)
            .max(point_force);
        let moment = (a / length).max((a * force).sqrt()).max(end_moment);
        let layout = Layout {
            elements: rod.elements(),
            p0_rows: 8,
            gauge,
        };
        Model {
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
            scheme: Scheme::Midpoint,
        }
    }

    /// A rigid motion no condition or load restrains, if the end conditions and
    /// effects leave one: with x, y, z displacements and only loads in the
    /// rotation directions at both ends (pinned-pinned), the spin about the chord
    /// is free unless a distributed or point load acts across the chord (a heavy
    /// cable hangs) or an end moment acts (coordination then decides).
    pub fn free_mode(&self) -> Option<&'static str> {
        let (Some(a), Some(b)) = (
            self.ends.p0.prescribed_position(),
            self.ends.pl.prescribed_position(),
        ) else {
            return None;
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
        let chord = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let c = norm3(chord);
        let across = |v: &[f64; 3]| {
            if c == 0.0 {
                return norm3(*v) > 0.0;
            }
            let d = (v[0] * chord[0] + v[1] * chord[1] + v[2] * chord[2]) / c;
            let perp = (norm3(*v).powi(2) - d * d).max(0.0).sqrt();
            perp > 1e-12 * norm3(*v)
        };
        let restrained = self.effects.iter().any(|e| match e {
            Effect::Weight { per_length } => across(per_length),
            Effect::PointForce { force, .. } => across(force),
            Effect::Hydro(_) | Effect::DistributedMoment { .. } | Effect::PointMoment { .. } => {
                true
            }
            Effect::IntrinsicCurvature { .. } | Effect::Extensible { .. } => false,
            Effect::WeightProfile { per_length } => per_length.iter().any(across),
            Effect::HydroProfile { .. } => true,
        });
        (!restrained && !moments).then_some("rigid rotation about the chord through P0 and PL")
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
    /// each with its rate where every slot has the same one.
    pub fn ramped_params(&self, b: usize) -> Vec<Ramped> {
        let load = &self.blocks[b].load;
        (0..load.width().min(MAX_ELEMENT_PARAMS))
            .filter(|&k| load.iter().any(|l| l[k].to_bits() != 0))
            .map(|k| {
                let first = load.get(0).map(|l| l[k]);
                let uniform = first.filter(|r| load.iter().all(|l| l[k].to_bits() == r.to_bits()));
                Ramped {
                    index: k,
                    rate: uniform,
                }
            })
            .collect()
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::effects::Hydro;
    use crate::ends::{EndInput, Preset, resolve};
    use crate::rod::Section;

    /// An effect the element blocks would sum but the end rows and the starts
    /// take once (a second intrinsic curvature, a second hydrodynamic load, a
    /// second extensibility) is refused by the model itself, for every
    /// caller, naming both; effects that add (weights, point loads) may repeat.
    #[test]
    fn a_second_effect_of_a_single_kind_is_refused() {
        let rod = Rod::uniform(10.0, 4, Section::isotropic(100.0, 80.0)).unwrap();
        let q = [1.0, 0.0, 0.0, 0.0];
        let p0 = EndInput::new([0.0; 3], q, Some(Preset::Clamped));
        let pl = EndInput::new([0.0; 3], q, Some(Preset::Free));
        let ends = resolve(&p0, &pl, true, 10.0).unwrap();
        let curvature = |k| Effect::IntrinsicCurvature {
            curvature: [k, 0.0, 0.0],
        };
        let weight = Effect::Weight {
            per_length: [0.0, 0.0, -1.0],
        };
        let twice = vec![curvature(0.1), weight.clone(), curvature(0.2)];
        let e = Model::new(rod.clone(), ends.clone(), twice.clone()).unwrap_err();
        assert_eq!(
            e,
            ModelError::Duplicate {
                index: 2,
                first: 0,
                name: "intrinsic_curvature"
            }
        );
        assert_eq!(
            e.to_string(),
            "effect 2 (intrinsic_curvature): a second intrinsic_curvature effect (the first is \
             effect 0); give it once"
        );
        for scheme in Scheme::ALL {
            assert!(Model::with_scheme(rod.clone(), ends.clone(), twice.clone(), scheme).is_err());
        }
        let stiff = |ea| Effect::Extensible {
            axial_stiffness: ea,
        };
        assert!(Model::new(rod.clone(), ends.clone(), vec![stiff(1e6), stiff(2e6)]).is_err());
        assert!(Model::new(rod, ends, vec![weight.clone(), weight]).is_ok());
    }

    #[test]
    fn slot_params_keep_each_slot_and_widen_short_rows_with_zeros() {
        let mut p: SlotParams = [vec![1.0, 2.0], vec![3.0, 4.0]].into_iter().collect();
        assert_eq!((p.len(), p.width()), (2, 2));
        assert_eq!(&p[1], &[3.0, 4.0]);
        p.push(&[5.0, 6.0, 7.0]);
        assert_eq!(p.width(), 3);
        let rows: Vec<&[f64]> = p.iter().collect();
        assert_eq!(
            rows,
            [&[1.0, 2.0, 0.0][..], &[3.0, 4.0, 0.0], &[5.0, 6.0, 7.0]]
        );
        p.push(&[8.0]);
        assert_eq!(p.get(3), Some(&[8.0, 0.0, 0.0][..]));
        assert_eq!(p.get(4), None);
    }

    /// Every block the model builds has one row per element slot, of its
    /// term's parameter count, which fits the assembly's stack buffer; the
    /// parameters the assembly hands the kernels are `fixed + λ load`.
    #[test]
    fn blocks_fit_the_assembly_parameter_buffer() {
        for term in ElementTerm::ALL {
            assert!(term.param_count() <= MAX_ELEMENT_PARAMS, "{term:?}");
        }
        let q0 = crate::start::quat_from_axes([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]);
        let p0 = EndInput::new([0.0; 3], q0, Some(Preset::Clamped));
        let pl = EndInput::new([9.0, 0.0, 0.0], q0, Some(Preset::Free));
        let ends = resolve(&p0, &pl, true, 10.0).expect("ends resolve");
        let hydro = Hydro {
            rho: 1025.0,
            drag_coefficient: 1.2,
            inertia_coefficient: 2.0,
            diameter: 0.2,
            current_surface: 1.0,
            current_mudline: 0.2,
            // A table, so the fill's current piece is checked too.
            current_table: Some(
                crate::effects::CurrentTable::new(vec![0.0, 40.0, 100.0], vec![1.0, 0.6, 0.1])
                    .expect("table"),
            ),
            superposition: Default::default(),
            current_direction: [0.0, 1.0, 0.0],
            depth: 100.0,
            still_water_z: 0.0,
            wave_height: 2.0,
            wave_period: 8.0,
            wavenumber: 0.06,
            wave_direction: [1.0, 0.0],
            phase: 0.0,
        };
        let effects = vec![
            Effect::Weight {
                per_length: [0.0, 0.3, -5.0],
            },
            Effect::IntrinsicCurvature {
                curvature: [0.01, -0.02, 0.03],
            },
            Effect::Extensible {
                axial_stiffness: 1e6,
            },
            Effect::PointForce {
                node: 3,
                force: [1.0, 2.0, 3.0],
            },
            Effect::Hydro(hydro),
            // Rates that differ by slot (read from the slot's row), one of
            // them -0.0 (not ramped only when exactly +0.0).
            Effect::WeightProfile {
                per_length: (0..9).map(|e| [0.0, -0.0, -1.0 - e as f64]).collect(),
            },
        ];
        let rod = Rod::uniform(10.0, 9, Section::isotropic(100.0, 80.0)).expect("rod");
        let model = Model::new(rod, ends, effects).expect("model");
        let x = [0.5; crate::layout::ELEMENT_INPUTS];
        let profile = model
            .blocks
            .iter()
            .rposition(|b| b.term == ElementTerm::Weight)
            .expect("the profile's block");
        assert_eq!(
            model.ramped_params(profile),
            vec![
                Ramped {
                    index: 2,
                    rate: Some(-0.0)
                },
                Ramped {
                    index: 3,
                    rate: None
                }
            ]
        );
        for (b, block) in model.blocks.iter().enumerate() {
            let width = block.term.param_count();
            assert_eq!(block.fixed.len(), block.elements.len(), "{:?}", block.term);
            assert_eq!(block.load.len(), block.elements.len(), "{:?}", block.term);
            assert_eq!((block.fixed.width(), block.load.width()), (width, width));
            for i in 0..block.elements.len() {
                let mut via_vec = Vec::new();
                model.element_params(b, i, 0.7, &mut via_vec);
                let mut buffer = [f64::NAN; MAX_ELEMENT_PARAMS];
                let p = model.element_params_at(b, i, 0.7, &x, &mut buffer);
                if block.current.is_none() {
                    assert_eq!(p, &via_vec[..], "{:?} slot {i}", block.term);
                } else {
                    // The table's piece replaces vm, vd and nothing else.
                    assert_ne!(p[5..7], via_vec[5..7], "{:?} slot {i}", block.term);
                    assert_eq!((&p[..5], &p[7..]), (&via_vec[..5], &via_vec[7..]));
                }
                // The assembly's fill gives the same bits, also at the
                // signs of zero and outside [0, 1].
                let ramped = model.ramped_params(b);
                for lambda in [0.7, 0.0, 1.0, -0.3, -0.0] {
                    let mut a = [f64::NAN; MAX_ELEMENT_PARAMS];
                    let mut r = [f64::NAN; MAX_ELEMENT_PARAMS];
                    let full = model.element_params_at(b, i, lambda, &x, &mut a);
                    let fill = model.element_params_ramped(b, i, lambda, &x, &ramped, &mut r);
                    let bits = |v: &[f64]| v.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                    assert_eq!(
                        bits(fill),
                        bits(full),
                        "{:?} slot {i} at {lambda}",
                        block.term
                    );
                }
                let expected: Vec<f64> = block.fixed[i]
                    .iter()
                    .zip(&block.load[i])
                    .map(|(f, l)| f + 0.7 * l)
                    .collect();
                assert_eq!(via_vec, expected);
            }
        }
    }
}

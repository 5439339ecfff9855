//! What each effect contributes to a model, in one place per effect: its
//! name, its checks, its midpoint element blocks, its part of the load-aware
//! scales, and what it tells the end rows and the free-mode test. Adding an
//! effect adds a variant to [`Effect`]; every method here then fails to
//! compile until the variant has its arm.

use super::blocks::{SlotParams, TermBlock, hydro_blocks, hydro_force};
use crate::effects::Effect;
use crate::ends::LoadFrame;
use crate::error::ModelError;
use crate::kernel::{ElementTerm, Fill, Ramp};
use crate::rod::Rod;
use crate::vec3::norm as norm3;

/// An effect's part of the load-aware scales (`docs/theory.md` section 4).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct LoadScale {
    /// Distributed dead load per length, summed over the effects (N/m).
    pub distributed: [f64; 3],
    /// The largest hydrodynamic load per length (N/m).
    pub hydro: f64,
    /// The largest point force (N).
    pub point: f64,
    /// The largest distributed moment per length (N m/m).
    pub distributed_moment: f64,
    /// The largest point moment (N m).
    pub point_moment: f64,
}

impl LoadScale {
    /// `self` and `other` together: distributed loads add, the largest
    /// hydrodynamic and point loads are kept.
    pub(crate) fn and(self, other: LoadScale) -> LoadScale {
        let mut distributed = self.distributed;
        for i in 0..3 {
            distributed[i] += other.distributed[i];
        }
        LoadScale {
            distributed,
            hydro: self.hydro.max(other.hydro),
            point: self.point.max(other.point),
            distributed_moment: self.distributed_moment.max(other.distributed_moment),
            point_moment: self.point_moment.max(other.point_moment),
        }
    }
}

/// A point moment `m` at `node`, split between the two slots that meet
/// there. The nodal moment, and with it the nodal curvature each side's
/// midpoint rule averages, is then the mean of the moments just before and
/// just after the load, so the rotation the element before the node misses
/// (`h Δκ / 4`) the element after it makes up: the jump lands at the node
/// and the solution converges at second order. Given all to the element
/// that ends at the node, the curvature after the jump would be averaged
/// into it, a rotation error `h |m| / 2 EI` that only halves with `h`. Where
/// a joint (zero length) meets the node it takes the whole jump, exactly.
fn point_moment_blocks(rod: &Rod, node: usize, m: [f64; 3]) -> Vec<TermBlock> {
    let before = node.saturating_sub(1);
    let block = |e: usize, v: [f64; 3]| TermBlock {
        term: ElementTerm::PointMoment,
        elements: vec![e],
        fixed: [[0.0; 3]].into_iter().collect(),
        load: [v].into_iter().collect(),
        current: None,
    };
    let joint = |e: usize| e < rod.elements() && rod.is_joint(e);
    if node >= rod.elements() || joint(before) {
        return vec![block(before, m)];
    }
    if joint(node) {
        return vec![block(node, m)];
    }
    let half = m.map(|v| 0.5 * v);
    vec![block(before, half), block(node, half)]
}

impl Effect {
    /// The effect's name in errors (the element kernel's name of
    /// `docs/discretisation.md`).
    pub fn name(&self) -> &'static str {
        match self {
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
            Effect::IntrinsicCurvatureProfile { .. } => {
                "intrinsic_curvature (varying along the rod)"
            }
            Effect::Declared(d) => d.spec().kind,
        }
    }

    /// The effect's `kind` in a scene (`docs/scene.md`): a profile is the
    /// kind it varies, both frames of a distributed moment are one kind.
    pub fn kind(&self) -> &'static str {
        match self {
            Effect::Weight { .. } | Effect::WeightProfile { .. } => "weight",
            Effect::IntrinsicCurvature { .. } | Effect::IntrinsicCurvatureProfile { .. } => {
                "intrinsic_curvature"
            }
            Effect::Extensible { .. } => "extensible",
            Effect::DistributedMoment { .. } => "distributed_moment",
            Effect::PointForce { .. } => "point_force",
            Effect::PointMoment { .. } => "point_moment",
            Effect::Hydro(_) | Effect::HydroProfile { .. } => "hydro",
            Effect::Declared(d) => d.spec().kind,
        }
    }

    /// The kind a model takes at most once, for the effects the element blocks
    /// would sum but the end rows and the starts take once; `None` for the
    /// effects that add (weights, point loads, distributed moments).
    pub(crate) fn single_kind(&self) -> Option<&'static str> {
        match self {
            Effect::IntrinsicCurvature { .. } | Effect::IntrinsicCurvatureProfile { .. } => {
                Some("intrinsic_curvature")
            }
            Effect::Extensible { .. } => Some("extensible"),
            Effect::Hydro(_) | Effect::HydroProfile { .. } => Some("hydro"),
            Effect::WeightProfile { .. } => Some("weight (varying along the rod)"),
            Effect::Weight { .. }
            | Effect::DistributedMoment { .. }
            | Effect::PointForce { .. }
            | Effect::PointMoment { .. }
            | Effect::Declared(_) => None,
        }
    }

    /// Checks that the effect, number `index` of the model's, can act on
    /// `rod`: finite values, point loads at interior nodes, one value per
    /// element in the profiles, a positive axial stiffness, and sea
    /// parameters a Morison load can be evaluated with.
    pub fn validate(&self, rod: &Rod, index: usize) -> Result<(), ModelError> {
        // Nodes are counted over every slot (joints have two coincident nodes);
        // profiles have one value per element as given, joints excluded.
        let n = rod.elements();
        let given = rod.element_slots().len();
        let name = self.name();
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
        match self {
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
                let field = if matches!(self, Effect::PointForce { .. }) {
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
            Effect::IntrinsicCurvatureProfile { curvature } => {
                if curvature.len() != given {
                    return Err(bad(
                        "curvature entries",
                        curvature.len() as f64,
                        format!("must be one per element, {given}"),
                    ));
                }
                for (i, w) in curvature.iter().enumerate() {
                    if let Some(&x) = w.iter().find(|x| !x.is_finite()) {
                        return Err(bad(
                            "curvature (1/m)",
                            x,
                            format!("must be finite (element {i})"),
                        ));
                    }
                }
                // A jump without a joint would be a spurious point moment
                // `K (w0_i - w0_{i-1})` at the shared node.
                if let Some(i) = (1..given)
                    .find(|&i| curvature[i] != curvature[i - 1] && !rod.has_joint_before(i))
                {
                    let (a, b) = (curvature[i - 1], curvature[i]);
                    let c = (0..3).find(|&c| a[c] != b[c]).unwrap_or(0);
                    return Err(bad(
                        "curvature (1/m)",
                        b[c],
                        format!(
                            "element {i} differs from element {} ({a:?}) with no joint between \
                             them: a rod whose intrinsic curvature changes needs a joint there \
                             (Rod::with_joints_before)",
                            i - 1
                        ),
                    ));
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
                if let Effect::HydroProfile { diameters, .. } = self {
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
            Effect::Declared(d) => {
                let spec = d.spec();
                for (k, key) in spec.keys.iter().enumerate() {
                    let o = spec.offset(k);
                    if let Some(x) = key.rule.broken_by(&d.values()[o..o + key.len]) {
                        return Err(bad(key.label, x, key.rule.text().into()));
                    }
                }
            }
        }
        Ok(())
    }

    /// The effect's midpoint element blocks on the element slots `all`, with
    /// `p(λ) = fixed + λ load` per slot: loads ramp with the load factor,
    /// stiffnesses and shapes do not.
    pub(crate) fn midpoint_blocks(&self, rod: &Rod, all: &[usize]) -> Vec<TermBlock> {
        let per_element = |f: &dyn Fn(usize) -> (Vec<f64>, Vec<f64>)| {
            let (fixed, load): (SlotParams, SlotParams) = all.iter().map(|&e| f(e)).unzip();
            (fixed, load)
        };
        let on_all = |term, (fixed, load)| TermBlock {
            term,
            elements: all.to_vec(),
            fixed,
            load,
            current: None,
        };
        // `[h, 0, 0, 0]` fixed and `[0, v]` ramped: a load per length `v`.
        let per_length = |v: [f64; 3]| {
            per_element(&|e| {
                (
                    vec![rod.element_length(e), 0.0, 0.0, 0.0],
                    vec![0.0, v[0], v[1], v[2]],
                )
            })
        };
        // A point load at `node` goes to the element that ends there.
        let at_node = |term, node: usize, v: [f64; 3]| TermBlock {
            term,
            elements: vec![node.saturating_sub(1)],
            fixed: [[0.0; 3]].into_iter().collect(),
            load: [v].into_iter().collect(),
            current: None,
        };
        match self {
            Effect::Weight { per_length: w } => vec![on_all(ElementTerm::Weight, per_length(*w))],
            Effect::IntrinsicCurvature { curvature: k } => {
                let params = per_element(&|e| {
                    let s = rod.section(e);
                    (vec![s.a, s.b, s.c, k[0], k[1], k[2]], vec![0.0; 6])
                });
                vec![on_all(ElementTerm::IntrinsicCurvature, params)]
            }
            Effect::IntrinsicCurvatureProfile { curvature } => {
                let params = per_element(&|e| {
                    let s = rod.section(e);
                    let k = curvature[rod.given_element(e)];
                    (vec![s.a, s.b, s.c, k[0], k[1], k[2]], vec![0.0; 6])
                });
                vec![on_all(ElementTerm::IntrinsicCurvature, params)]
            }
            Effect::Extensible { axial_stiffness } => {
                let params =
                    per_element(&|e| (vec![rod.element_length(e), *axial_stiffness], vec![0.0; 2]));
                vec![on_all(ElementTerm::Extensible, params)]
            }
            Effect::DistributedMoment {
                per_length: m,
                frame,
            } => {
                let term = match frame {
                    LoadFrame::Dead => ElementTerm::DistributedMoment,
                    LoadFrame::Follower => ElementTerm::DistributedMomentBody,
                };
                vec![on_all(term, per_length(*m))]
            }
            Effect::PointForce { node, force } => {
                vec![at_node(ElementTerm::PointForce, *node, *force)]
            }
            Effect::PointMoment { node, moment } => point_moment_blocks(rod, *node, *moment),
            Effect::Hydro(h) => hydro_blocks(rod, all, h, None),
            Effect::WeightProfile { per_length: w } => {
                let params = per_element(&|e| {
                    let v = w.get(rod.given_element(e)).copied().unwrap_or([0.0; 3]);
                    (
                        vec![rod.element_length(e), 0.0, 0.0, 0.0],
                        vec![0.0, v[0], v[1], v[2]],
                    )
                });
                vec![on_all(ElementTerm::Weight, params)]
            }
            Effect::HydroProfile { hydro, diameters } => {
                hydro_blocks(rod, all, hydro, Some(diameters))
            }
            Effect::Declared(d) => {
                // Each parameter as the declaration fills it: the element
                // length, or a key's component, fixed or ramped.
                let spec = d.spec();
                let params = per_element(&|e| {
                    spec.fills
                        .iter()
                        .map(|fill| match *fill {
                            Fill::Length => (rod.element_length(e), 0.0),
                            Fill::Key { key, component } => {
                                let v = d.values()[spec.offset(key) + component];
                                match spec.keys[key].ramp {
                                    Ramp::Fixed => (v, 0.0),
                                    Ramp::Load => (0.0, v),
                                }
                            }
                        })
                        .unzip()
                });
                vec![on_all(d.term(), params)]
            }
        }
    }

    /// The effect's part of the load-aware scales.
    pub(crate) fn load_scale(&self) -> LoadScale {
        let none = LoadScale::default();
        match self {
            Effect::Weight { per_length } => LoadScale {
                distributed: *per_length,
                ..none
            },
            // The largest weight per length of the profile stands for it.
            Effect::WeightProfile { per_length } => {
                let mut largest = [0.0f64; 3];
                for w in per_length {
                    if norm3(*w) > norm3(largest) {
                        largest = *w;
                    }
                }
                LoadScale {
                    distributed: largest,
                    ..none
                }
            }
            Effect::PointForce { force, .. } => LoadScale {
                point: norm3(*force),
                ..none
            },
            Effect::Hydro(h) => LoadScale {
                hydro: hydro_force(h, None),
                ..none
            },
            Effect::HydroProfile { hydro, diameters } => LoadScale {
                hydro: hydro_force(hydro, Some(diameters)),
                ..none
            },
            Effect::DistributedMoment { per_length, .. } => LoadScale {
                distributed_moment: norm3(*per_length),
                ..none
            },
            Effect::PointMoment { moment, .. } => LoadScale {
                point_moment: norm3(*moment),
                ..none
            },
            Effect::IntrinsicCurvature { .. }
            | Effect::IntrinsicCurvatureProfile { .. }
            | Effect::Extensible { .. } => none,
            // A declared load key counts by its unit, as the built-in loads do.
            Effect::Declared(d) => {
                let spec = d.spec();
                let mut scale = none;
                for (k, key) in spec.keys.iter().enumerate() {
                    if key.ramp != Ramp::Load {
                        continue;
                    }
                    let o = spec.offset(k);
                    let v = &d.values()[o..o + key.len];
                    let size = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                    match key.unit {
                        "N/m" if key.len == 3 => {
                            for i in 0..3 {
                                scale.distributed[i] += v[i];
                            }
                        }
                        "N/m" => scale.hydro = scale.hydro.max(size),
                        "N" => scale.point = scale.point.max(size),
                        "N m/m" => scale.distributed_moment = scale.distributed_moment.max(size),
                        _ => scale.point_moment = scale.point_moment.max(size),
                    }
                }
                scale
            }
        }
    }

    /// The intrinsic curvature `w0` (1/m, body axes) the effect gives the
    /// rod; for a profile, its largest (for sizes: the model's
    /// [`super::Model::intrinsic_curvature`] has each element's).
    pub(crate) fn intrinsic_curvature(&self) -> Option<[f64; 3]> {
        match self {
            Effect::IntrinsicCurvature { curvature } => Some(*curvature),
            Effect::IntrinsicCurvatureProfile { curvature } => curvature
                .iter()
                .copied()
                .max_by(|a, b| norm3(*a).total_cmp(&norm3(*b))),
            _ => None,
        }
    }

    /// Whether the effect keeps `m · d3` a first integral, so that the roll
    /// of two pinned ends stays a gauge: a `w0` along `e3` (or none) and no
    /// distributed moment (a zero one is none).
    pub(crate) fn keeps_roll_gauge(&self) -> bool {
        match self {
            Effect::IntrinsicCurvature { curvature } => curvature[0] == 0.0 && curvature[1] == 0.0,
            Effect::IntrinsicCurvatureProfile { curvature } => {
                curvature.iter().all(|w| w[0] == 0.0 && w[1] == 0.0)
            }
            // A zero distributed moment is no moment: it keeps the gauge.
            Effect::DistributedMoment { per_length, .. } => *per_length == [0.0; 3],
            Effect::Weight { .. }
            | Effect::Extensible { .. }
            | Effect::PointForce { .. }
            | Effect::PointMoment { .. }
            | Effect::Hydro(_)
            | Effect::WeightProfile { .. }
            | Effect::HydroProfile { .. } => true,
            Effect::Declared(d) => d.spec().keeps_roll_gauge,
        }
    }

    /// Whether the effect restrains the rigid spin about the chord of two
    /// pinned ends: a load with a part across the chord (`across`), or any
    /// moment or current.
    pub(crate) fn restrains_spin(&self, across: &dyn Fn(&[f64; 3]) -> bool) -> bool {
        match self {
            Effect::Weight { per_length } => across(per_length),
            Effect::PointForce { force, .. } => across(force),
            Effect::DistributedMoment { per_length, .. } => *per_length != [0.0; 3],
            Effect::Hydro(_) | Effect::PointMoment { .. } => true,
            Effect::IntrinsicCurvature { .. }
            | Effect::IntrinsicCurvatureProfile { .. }
            | Effect::Extensible { .. } => false,
            Effect::WeightProfile { per_length } => per_length.iter().any(across),
            Effect::HydroProfile { .. } => true,
            Effect::Declared(d) => d.spec().restrains_spin,
        }
    }
}

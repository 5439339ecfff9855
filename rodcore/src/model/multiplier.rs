//! The model with its loads multiplied: the loads a buckling analysis scales
//! (`spanrod buckle`, `docs/solver.md`, "Critical loads").

use super::Model;
use crate::effects::Effect;
use crate::ends::Condition;
use crate::error::ModelError;
use crate::kernel::Ramp;

impl Model {
    /// The same model with every load multiplied by `multiplier`: end loads
    /// (`Condition::Load`), weights, point and distributed moments and
    /// forces, and the keys of declared effects that ramp with the load
    /// factor. Stiffnesses, springs, prescribed displacements and the
    /// intrinsic curvature are kept. Built again from its inputs, so every
    /// value derived from the loads (the load-aware scales, the applied
    /// loads the convergence test compares against) is derived again.
    ///
    /// An error for a multiplier that is not finite and positive, and for
    /// the Morison loads of current and waves, which grow with the square
    /// of the flow, not in proportion to a multiplier of their inputs.
    pub fn with_load_multiplier(&self, multiplier: f64) -> Result<Model, ModelError> {
        if !(multiplier.is_finite() && multiplier > 0.0) {
            return Err(ModelError::Multiplier {
                value: multiplier,
                rule: "a load multiplier must be finite and positive",
            });
        }
        let mut ends = self.ends.clone();
        for spec in [&mut ends.p0, &mut ends.pl] {
            for c in spec.conditions.iter_mut() {
                if let Condition::Load { value, .. } = c {
                    *value *= multiplier;
                }
            }
        }
        let scale = |v: &[f64; 3]| v.map(|x| x * multiplier);
        let mut effects = Vec::with_capacity(self.effects.len());
        for (index, effect) in self.effects.iter().enumerate() {
            effects.push(match effect {
                Effect::Weight { per_length } => Effect::Weight {
                    per_length: scale(per_length),
                },
                Effect::WeightProfile { per_length } => Effect::WeightProfile {
                    per_length: per_length.iter().map(scale).collect(),
                },
                Effect::DistributedMoment { per_length, frame } => Effect::DistributedMoment {
                    per_length: scale(per_length),
                    frame: *frame,
                },
                Effect::PointForce { node, force } => Effect::PointForce {
                    node: *node,
                    force: scale(force),
                },
                Effect::PointMoment { node, moment } => Effect::PointMoment {
                    node: *node,
                    moment: scale(moment),
                },
                Effect::IntrinsicCurvature { .. }
                | Effect::IntrinsicCurvatureProfile { .. }
                | Effect::Extensible { .. } => effect.clone(),
                Effect::Declared(d) => Effect::Declared(d.with_loads_multiplied(multiplier)),
                Effect::Hydro(_) | Effect::HydroProfile { .. } => {
                    return Err(ModelError::Effect {
                        index,
                        name: effect.name(),
                        field: "load multiplier",
                        value: multiplier,
                        rule: "current and wave loads grow with the square of the flow: they are not multiplied"
                            .to_string(),
                    });
                }
            });
        }
        Model::with_scheme(self.rod.clone(), ends, effects, self.scheme)
    }
}

impl crate::effects::Declared {
    /// The same effect with each key that ramps with the load factor
    /// ([`Ramp::Load`]) multiplied by `multiplier`.
    pub(crate) fn with_loads_multiplied(&self, multiplier: f64) -> crate::effects::Declared {
        let mut out = self.clone();
        let mut at = 0;
        for key in self.spec().keys {
            if key.ramp == Ramp::Load {
                for v in &mut out.values_mut()[at..at + key.len] {
                    *v *= multiplier;
                }
            }
            at += key.len;
        }
        out
    }
}

//! The torque and drag of a stiff string solved inside a wellbore
//! (`[wellbore]`, `rodcore::contact::Wellbore`): the hook load and the
//! surface torque from the support's loads at P0, and the side force the
//! wall carries (`docs/wellbore.md`, "Stiff string").

use rodcore::contact::{Motion, Summary};
use rodcore::model::Model;
use rodcore::values::EndValues;

/// The torque and drag of one solved string in a wellbore.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StringLoads {
    /// The motion the friction is mobilised along; `None` frictionless.
    pub motion: Option<Motion>,
    /// The axial friction coefficient (0 frictionless).
    pub axial_friction: f64,
    /// The lateral friction coefficient (0 frictionless).
    pub lateral_friction: f64,
    /// The hook load (N): the force the support at P0 applies to the string
    /// along the hole's axis, up the hole, `-F · t`, `t` the path's tangent
    /// (down the hole) at the foot of P0.
    pub hook_load: f64,
    /// The surface torque (N m): the moment the support at P0 applies about
    /// the hole's axis, `M · t`, positive turning the string clockwise seen
    /// from above (the rotation `Motion::Rotating` states).
    pub surface_torque: f64,
    /// The sum of the wall's contact forces (N).
    pub total_side_force: f64,
}

impl StringLoads {
    /// The loads of a solved `model` inside a wellbore, from its end values
    /// and contact summary; `None` without a wellbore.
    pub fn of(model: &Model, ends: &EndValues, contact: &Summary) -> Option<StringLoads> {
        let hole = model.wellbore()?;
        let t = hole.project(model.ends().p0.position).tangent;
        let dot = rodcore::vec3::dot;
        let friction = hole.friction();
        Some(StringLoads {
            motion: friction.map(|f| f.motion),
            axial_friction: friction.map_or(0.0, |f| f.axial),
            lateral_friction: friction.map_or(0.0, |f| f.lateral),
            hook_load: -dot(ends.force[0], t),
            surface_torque: dot(ends.moment[0], t),
            total_side_force: contact.total(),
        })
    }
}

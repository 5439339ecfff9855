//! Coulomb friction on the seabed plane, fully mobilised along a stated
//! slide of the grounded line along its own axis (`docs/contact.md`,
//! "Friction on the seabed").
//!
//! The friction at a node the plane pushes with a contact force `P` (N) is
//! `-σ mu_a P t` (N): `t` the unit direction of the guarded element's chord
//! `rb - ra` projected on the plane (the rod's direction of increasing `s`
//! along the seabed), `σ` = 1 when the grounded line slides toward PL (the
//! end at `s = L`), -1 toward P0. The seabed model has no radius (the node
//! itself is on the plane), so the friction acts at the node, with no couple.
//! Lateral friction needs a lateral slip, which an axial pull does not
//! define: it is not modelled.

/// Which way the grounded line slides along its own axis, which sets the
/// direction of its fully mobilised axial friction.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Slide {
    /// Toward PL, the end at `s = L` (a line laid from an anchor at P0 and
    /// then pulled in at a fairlead at PL): the friction on the line points
    /// toward P0.
    TowardPl,
    /// Toward P0, the end at `s = 0`: the friction points toward PL.
    TowardP0,
}

impl Slide {
    /// The scene's names: `toward_pl`, `toward_p0`.
    pub fn name(self) -> &'static str {
        match self {
            Slide::TowardPl => "toward_pl",
            Slide::TowardP0 => "toward_p0",
        }
    }

    /// Every slide, in the order the scene's error lists them.
    pub const ALL: [Slide; 2] = [Slide::TowardPl, Slide::TowardP0];

    /// `σ`: 1 toward PL, -1 toward P0.
    pub fn sense(self) -> f64 {
        match self {
            Slide::TowardPl => 1.0,
            Slide::TowardP0 => -1.0,
        }
    }
}

/// Axial Coulomb friction on the seabed plane, fully mobilised along a
/// [`Slide`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeabedFriction {
    /// The axial coefficient `mu_a` (finite, not negative).
    pub axial: f64,
    /// The slide that mobilises it.
    pub slide: Slide,
}

impl SeabedFriction {
    /// The friction per newton of contact force along the in-plane chord
    /// direction `t`: `-σ mu_a`.
    pub(crate) fn coefficient(&self) -> f64 {
        -self.slide.sense() * self.axial
    }
}

/// The unit direction of `chord` projected on the plane of unit normal `n`
/// and the projection's length (m); `None` where the chord is normal to the
/// plane (to 1e-12 of its length), where the rod's direction along the plane
/// is not defined and no friction is applied.
pub(crate) fn in_plane(n: [f64; 3], chord: [f64; 3]) -> Option<([f64; 3], f64)> {
    let along = crate::vec3::dot(n, chord);
    let p: [f64; 3] = std::array::from_fn(|k| chord[k] - along * n[k]);
    let l = crate::vec3::norm(p);
    (l > 1e-12 * crate::vec3::norm(chord)).then(|| (p.map(|v| v / l), l))
}

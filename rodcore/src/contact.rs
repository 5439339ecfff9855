//! Unilateral, frictionless contact with a seabed plane or a bathymetry
//! grid ([`Surface`], [`crate::bathymetry`]), rigid or of linear soil
//! (`docs/contact.md`). What follows is the rigid plane's formulation; the
//! grid's rows are the same complementarity without a rotated frame
//! (`grid_rows`), and the soil's is a force law at each node
//! ([`Seabed::with_stiffness`], `soil_rows`).
//!
//! The plane is `n · r = d`, `n` its unit upward normal. Each element's row
//! guards one of its nodes (node b, or node a when only PL's position is
//! prescribed along `n`): its gap is that node's, `g = n · r - d` (m), and
//! the seabed pushes the rod at that node along `n` with a force `P >= 0`
//! (N), entering the element's rows as a point force at the node does. (A
//! gap at the element midpoint, where the midpoint scheme applies distributed
//! loads, leaves the box scheme's alternating node mode free along a grounded
//! run: it sees only element means.)
//! `P` is not an unknown of the layout: the element's force rows without
//! contact, `R0` (N), must equal `-P n`, so `P = -n · R0` is a function of the
//! state, and the complementarity conditions `g >= 0`, `P >= 0`, `g P = 0`
//! are exactly `min(c g, -n · R0) = 0` for any `c > 0`. The assembly rotates
//! the three force rows into the plane's frame `(t1, t2, n)` and replaces the
//! normal one by `max(-c g, n · R0) = -min(c g, -n · R0)`: the two tangential
//! rows are the frictionless balance along the plane, and the third row is
//! the semi-smooth (min) complementarity row with its exact generalised
//! Jacobian (the gap row on the active branch, the normal balance on the
//! other). Unknowns, rows and the banded structure are those of the rod
//! without contact. `c` only weighs the two branches against each other
//! while Newton iterates; a converged state satisfies the conditions
//! whatever it is, so the answer does not depend on it.

pub use crate::bathymetry::Bathymetry;
use crate::vec3::{cross, dot, norm};

mod friction;
mod touchdown;
mod wellbore;
pub use friction::{SeabedFriction, Slide, Slip};
pub use touchdown::{
    Resolved, TOUCHDOWN_ITERATIONS, TOUCHDOWN_TOLERANCE, Touchdown, TouchdownError,
    TouchdownOptions, resolve_touchdown,
};
pub use wellbore::{Friction, Motion, PathArc, Projection, Wellbore};

/// The default factor of the complementarity constant `c` over the force
/// scale per length scale. With `c` at the bare scale ratio a Newton iterate
/// whose force rows are off by the force scale (early iterates are) puts a
/// node a length scale above the plane on the gap branch, and the line of
/// `tests/seabed.rs` does not converge (at load factor 0.03); with 1e3 and
/// 1e6 it converges to the same state. The answer does not depend on it.
pub const COMPLEMENTARITY_FACTOR: f64 = 1e3;

/// A frictionless plane the rod cannot go through, `n · r >= d` (rigid, the
/// default), or that pushes it back in proportion to its penetration (linear
/// soil, [`Seabed::with_stiffness`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Seabed {
    normal: [f64; 3],
    offset: f64,
    complementarity: f64,
    smoothing: f64,
    /// The soil's normal stiffness `k` (N/m²), `None` for the rigid plane
    /// ([`Seabed::with_stiffness`]).
    stiffness: Option<f64>,
    /// Coulomb friction along a stated slip ([`Seabed::with_friction`],
    /// [`Seabed::with_anisotropic_friction`]), `None` for the frictionless
    /// plane.
    friction: Option<SeabedFriction>,
    /// The plane's offset at load factor 0 on a load path: set from the
    /// start state by `System::anchor_start` to `min(d, n · rbar)` over the
    /// start's element midpoints, so that the start (which knows nothing of
    /// the seabed) is not below it; the plane then rises with the load
    /// factor to `d` (`docs/contact.md`, "Load path"). `None`: `d` at every
    /// load factor.
    pub(crate) start: Option<f64>,
}

/// Why a seabed could not be built: the field, its value and the rule.
#[derive(Clone, Debug, PartialEq)]
pub struct SeabedError {
    /// The offending field.
    pub field: &'static str,
    /// Its value.
    pub value: Vec<f64>,
    /// The rule it breaks.
    pub rule: &'static str,
}

impl std::fmt::Display for SeabedError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "seabed {} = {:?}: {}", self.field, self.value, self.rule)
    }
}

impl std::error::Error for SeabedError {}

/// Why a wellbore could not be built: the field, its value and the rule.
#[derive(Clone, Debug, PartialEq)]
pub struct WellboreError {
    /// The offending field.
    pub field: &'static str,
    /// Its value.
    pub value: Vec<f64>,
    /// The rule it breaks.
    pub rule: &'static str,
}

impl std::fmt::Display for WellboreError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "wellbore {} = {:?}: {}",
            self.field, self.value, self.rule
        )
    }
}

impl std::error::Error for WellboreError {}

impl From<SeabedError> for WellboreError {
    fn from(e: SeabedError) -> WellboreError {
        WellboreError {
            field: e.field,
            value: e.value,
            rule: e.rule,
        }
    }
}

/// The seabed a model rests on: a plane ([`Seabed`]) or a grid of heights,
/// bilinear between its nodes ([`Bathymetry`]), each rigid or of linear
/// soil, with the same contact rows (`docs/contact.md`).
#[derive(Clone, Debug, PartialEq)]
pub enum Surface {
    /// A plane.
    Plane(Seabed),
    /// A bathymetry grid.
    Grid(Bathymetry),
    /// The inside of a hole along a well path, the rod inside it
    /// ([`Wellbore`]).
    Hole(Wellbore),
}

impl Surface {
    /// The gap of `r` (m, positive above the surface): `n · r - d` on the
    /// plane, `(z - h(x, y)) / m` on a grid ([`crate::bathymetry`]).
    pub fn gap(&self, r: [f64; 3]) -> f64 {
        match self {
            Surface::Plane(s) => s.gap(r),
            Surface::Grid(b) => b.gap(r),
            Surface::Hole(w) => w.gap(r),
        }
    }

    /// The unit upward normal of the surface below (or above) `r`: the
    /// plane's, or the grid's at `r`'s `(x, y)`. The contact force at a node
    /// acts along it.
    pub fn normal_at(&self, r: [f64; 3]) -> [f64; 3] {
        match self {
            Surface::Plane(s) => s.normal(),
            Surface::Grid(b) => b.normal_at(r[0], r[1]),
            Surface::Hole(w) => w.normal_at(r),
        }
    }

    /// The load a contact force `p` (N) at a node at `r` puts on the rod,
    /// `chord` (m) the chord `rb - ra` of the element whose row guards the
    /// node: the force (N) and its moment about the node (N m). On a seabed
    /// `p n`, no moment, and with friction the friction `p (k_a t + k_l m)`
    /// too, `t` the chord's direction along the plane (on a grid its tangent
    /// plane at `r`) and `m = n × t` ([`SeabedFriction::per_newton`]); in a
    /// wellbore with friction the friction force and couple ([`Friction`]).
    pub fn reaction(&self, r: [f64; 3], chord: [f64; 3], p: f64) -> ([f64; 3], [f64; 3]) {
        match self {
            Surface::Hole(w) => {
                let l = w.local(r, w.clearance());
                (l.direction.map(|v| p * v), l.couple.map(|v| p * v))
            }
            Surface::Plane(s) => {
                let n = s.normal();
                let mut f = n.map(|v| p * v);
                if let Some(along) = s.friction.and_then(|fr| friction::Along::of(&fr, n, chord)) {
                    let w = along.per_newton();
                    for j in 0..3 {
                        f[j] += p * w[j];
                    }
                }
                (f, [0.0; 3])
            }
            Surface::Grid(b) => {
                let n = b.normal_at(r[0], r[1]);
                let mut f = n.map(|v| p * v);
                let w = self.friction_force(r, chord, p);
                for j in 0..3 {
                    f[j] += w[j];
                }
                (f, [0.0; 3])
            }
        }
    }

    /// The seabed's Coulomb friction, on a plane
    /// ([`Seabed::with_anisotropic_friction`]) or a grid
    /// ([`Bathymetry::with_anisotropic_friction`]); `None` frictionless and
    /// in a hole (whose friction is [`Wellbore::friction`]).
    pub fn seabed_friction(&self) -> Option<SeabedFriction> {
        match self {
            Surface::Plane(s) => s.friction,
            Surface::Grid(b) => b.friction(),
            Surface::Hole(_) => None,
        }
    }

    /// Whether the surface has Coulomb friction (a plane's
    /// [`Seabed::with_friction`], a grid's [`Bathymetry::with_friction`], a
    /// hole's [`Wellbore::with_friction`]).
    pub fn has_friction(&self) -> bool {
        match self {
            Surface::Plane(s) => s.friction.is_some(),
            Surface::Hole(w) => w.friction().is_some(),
            Surface::Grid(b) => b.friction().is_some(),
        }
    }

    /// The friction force (N) a contact force `p` (N) at a node at `r` puts
    /// on the rod, `chord` (m) the chord of the element whose row guards the
    /// node: [`Surface::reaction`]'s force less its part along the normal,
    /// `p (k_a t + k_l m)` on a plane or grid (`t` the chord's direction
    /// along the plane, on a grid its tangent plane at `r`, `m = n × t`,
    /// [`SeabedFriction::per_newton`]) and in a hole tripping in or out (`t`
    /// the path's tangent at the foot); zero frictionless and in a rotating
    /// hole (whose friction is a couple only).
    pub fn friction_force(&self, r: [f64; 3], chord: [f64; 3], p: f64) -> [f64; 3] {
        match self {
            Surface::Hole(w) => {
                let l = w.local(r, w.clearance());
                std::array::from_fn(|j| p * (l.direction[j] - l.normal[j]))
            }
            Surface::Plane(s) => s
                .friction
                .and_then(|fr| friction::Along::of(&fr, s.normal(), chord))
                .map_or([0.0; 3], |along| along.per_newton().map(|v| p * v)),
            Surface::Grid(b) => b
                .friction()
                .and_then(|fr| friction::Along::of(&fr, b.normal_at(r[0], r[1]), chord))
                .map_or([0.0; 3], |along| along.per_newton().map(|v| p * v)),
        }
    }

    /// The soil's normal stiffness (N/m²); `None` on a rigid surface.
    pub fn stiffness(&self) -> Option<f64> {
        match self {
            Surface::Plane(s) => s.stiffness(),
            Surface::Grid(b) => b.stiffness(),
            Surface::Hole(_) => None,
        }
    }

    /// The smoothing factor of the load path's contact rows.
    pub fn smoothing_factor(&self) -> f64 {
        match self {
            Surface::Plane(s) => s.smoothing_factor(),
            Surface::Grid(b) => b.smoothing_factor(),
            Surface::Hole(w) => w.smoothing_factor(),
        }
    }

    /// The complementarity factor of the contact rows.
    pub fn complementarity_factor(&self) -> f64 {
        match self {
            Surface::Plane(s) => s.complementarity_factor(),
            Surface::Grid(b) => b.complementarity_factor(),
            Surface::Hole(w) => w.complementarity_factor(),
        }
    }
}

/// The complementarity factor's rule: positive and finite.
pub(crate) fn check_complementarity(factor: f64) -> Result<f64, SeabedError> {
    if !(factor.is_finite() && factor > 0.0) {
        return Err(SeabedError {
            field: "complementarity factor",
            value: vec![factor],
            rule: "must be positive and finite",
        });
    }
    Ok(factor)
}

/// The smoothing factor's rule: finite and not negative.
pub(crate) fn check_smoothing(factor: f64) -> Result<f64, SeabedError> {
    if !(factor.is_finite() && factor >= 0.0) {
        return Err(SeabedError {
            field: "smoothing factor",
            value: vec![factor],
            rule: "must be finite and not negative",
        });
    }
    Ok(factor)
}

/// The soil stiffness's rule: positive and finite (N/m²).
pub(crate) fn check_stiffness(k: f64) -> Result<f64, SeabedError> {
    if !(k.is_finite() && k > 0.0) {
        return Err(SeabedError {
            field: "stiffness",
            value: vec![k],
            rule: "must be positive and finite (N/m², the normal reaction per length per metre \
                   of penetration)",
        });
    }
    Ok(k)
}

impl Seabed {
    /// The horizontal plane at height `z` (m, inertial Z up).
    pub fn horizontal(z: f64) -> Result<Seabed, SeabedError> {
        Seabed::plane(z, [0.0, 0.0, 1.0])
    }

    /// The plane through `(0, 0, z)` with upward normal `normal` (any length;
    /// normalised here). Its Z component must be positive (the water is above
    /// the plane).
    pub fn plane(z: f64, normal: [f64; 3]) -> Result<Seabed, SeabedError> {
        if !z.is_finite() {
            return Err(SeabedError {
                field: "z",
                value: vec![z],
                rule: "must be finite (m)",
            });
        }
        let l = norm(normal);
        if !normal.iter().all(|v| v.is_finite()) || l == 0.0 || normal[2] <= 0.0 {
            return Err(SeabedError {
                field: "normal",
                value: normal.to_vec(),
                rule: "must be finite with a positive z component (the upward normal of the plane)",
            });
        }
        let n = normal.map(|v| v / l);
        Ok(Seabed {
            normal: n,
            offset: n[2] * z,
            complementarity: COMPLEMENTARITY_FACTOR,
            smoothing: SMOOTHING_FACTOR,
            stiffness: None,
            friction: None,
            start: None,
        })
    }

    /// The plane through `point` with the unit upward normal `n` (as
    /// given, not normalised again), default constants: the tangent plane
    /// of a grid where the laid start rests (`start::laid`).
    pub(crate) fn tangent_plane(point: [f64; 3], n: [f64; 3]) -> Seabed {
        Seabed {
            normal: n,
            offset: dot(n, point),
            complementarity: COMPLEMENTARITY_FACTOR,
            smoothing: SMOOTHING_FACTOR,
            stiffness: None,
            friction: None,
            start: None,
        }
    }

    /// The same plane with the complementarity row's constant `c` scaled by
    /// `factor` (default [`COMPLEMENTARITY_FACTOR`]; `c = factor × force
    /// scale / length scale`, N/m).
    /// It changes the Newton iterates, not the converged answer: exposed to
    /// show that. `factor` must be positive and finite.
    pub fn with_complementarity_factor(mut self, factor: f64) -> Result<Seabed, SeabedError> {
        self.complementarity = check_complementarity(factor)?;
        Ok(self)
    }

    /// The same plane with the load path's smoothing of the complementarity
    /// rows scaled by `factor` (default [`SMOOTHING_FACTOR`]; the largest
    /// smoothing is `factor × force scale`, N, [`smoothing_at`]); 0 follows
    /// the path on the rigid rows throughout. It changes the load path, not
    /// the answer at full load: exposed to show that. `factor` must be
    /// finite and not negative.
    pub fn with_smoothing_factor(mut self, factor: f64) -> Result<Seabed, SeabedError> {
        self.smoothing = check_smoothing(factor)?;
        Ok(self)
    }

    /// The same plane made of linear soil of normal stiffness `k` (N/m², as
    /// OrcaFlex's seabed normal stiffness): a node whose gap `g` is negative
    /// is pushed along `n` by `P = k h max(0, -g)` (N), `h` (m) its
    /// tributary length, half of each element beside it (the length
    /// [`Summary::node_per_length`] divides the node's force by, so that the
    /// force per length of a penetrating node is `k max(0, -g)`). Every
    /// node has the force, ends included (an end whose position is
    /// prescribed takes it into its reaction). Without it the plane is rigid.
    /// `k` must be positive and finite.
    pub fn with_stiffness(mut self, k: f64) -> Result<Seabed, SeabedError> {
        self.stiffness = Some(check_stiffness(k)?);
        Ok(self)
    }

    /// The soil's normal stiffness (N/m², [`Seabed::with_stiffness`]);
    /// `None` for the rigid plane.
    pub fn stiffness(&self) -> Option<f64> {
        self.stiffness
    }

    /// The same plane with axial Coulomb friction of coefficient
    /// `axial`, fully mobilised along `slide` ([`SeabedFriction`],
    /// `docs/contact.md`, "Friction on the seabed"): at a node pressed with
    /// a contact force `P` the friction `-σ mu_a P t`, `t` the rod's
    /// direction of increasing `s` along the plane. `axial` must be finite
    /// and not negative. On soil ([`Seabed::with_stiffness`], before or
    /// after) `P` is the soil's force at the node (`docs/contact.md`,
    /// "Friction on soil").
    pub fn with_friction(self, axial: f64, slide: Slide) -> Result<Seabed, SeabedError> {
        self.with_anisotropic_friction(axial, 0.0, slide.into())
    }

    /// The same plane with Coulomb friction of axial coefficient
    /// `axial` and lateral coefficient `lateral`, fully mobilised along
    /// `slip` ([`SeabedFriction`], `docs/contact.md`, "Friction on the
    /// seabed"): at a node pressed with a contact force `P` the friction
    /// `P (k_a t + k_l m)`, `(k_a, k_l)` the anisotropic Coulomb rule's
    /// ([`SeabedFriction::per_newton`]), `t` the rod's direction of
    /// increasing `s` along the plane and `m = n × t`. Each coefficient must
    /// be finite and not negative, a positive one needs a slip with a
    /// component along its direction (an axial coefficient a slip along the
    /// rod, a lateral one a slip across it: else it would oppose nothing and
    /// be ignored). On soil `P` is the soil's force at the node.
    pub fn with_anisotropic_friction(
        mut self,
        axial: f64,
        lateral: f64,
        slip: Slip,
    ) -> Result<Seabed, SeabedError> {
        self.friction = Some(SeabedFriction::new(axial, lateral, slip)?);
        Ok(self)
    }

    /// The plane's friction, `None` where it is frictionless.
    pub fn friction(&self) -> Option<SeabedFriction> {
        self.friction
    }

    /// The smoothing factor ([`Seabed::with_smoothing_factor`]).
    pub fn smoothing_factor(&self) -> f64 {
        self.smoothing
    }

    /// The unit upward normal `n`.
    pub fn normal(&self) -> [f64; 3] {
        self.normal
    }

    /// `d` in `n · r = d` (m).
    pub fn offset(&self) -> f64 {
        self.offset
    }

    /// The complementarity factor ([`Seabed::with_complementarity_factor`]).
    pub fn complementarity_factor(&self) -> f64 {
        self.complementarity
    }

    /// The signed distance of `r` above the plane (m).
    pub fn gap(&self, r: [f64; 3]) -> f64 {
        dot(self.normal, r) - self.offset
    }

    /// The offset along a load path at load factor `lambda`: from the start's
    /// (`start`) at 0 to `d` at 1, linearly; `d` without a start offset and
    /// at `lambda >= 1` exactly.
    pub fn offset_at(&self, lambda: f64) -> f64 {
        match self.start {
            Some(d0) if lambda < 1.0 => d0 + lambda * (self.offset - d0),
            _ => self.offset,
        }
    }

    /// The height of the plane below the point `(x, y)` (m).
    pub fn height_at(&self, x: f64, y: f64) -> f64 {
        let n = self.normal;
        (self.offset - n[0] * x - n[1] * y) / n[2]
    }

    /// Two unit vectors completing `n` to a right-handed orthonormal frame
    /// `(t1, t2, n)`; for the horizontal plane exactly `e_x`, `e_y`.
    pub fn tangents(&self) -> ([f64; 3], [f64; 3]) {
        let n = self.normal;
        // The horizontal plane keeps the inertial rows bit for bit.
        if n[0] == 0.0 && n[1] == 0.0 {
            return ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
        }
        let e = [0.0, 1.0, 0.0];
        let t1 = cross(e, n);
        let l = norm(t1);
        let t1 = t1.map(|v| v / l);
        (t1, cross(n, t1))
    }
}

/// The branch of an element's complementarity row at a state: the element's
/// contact force `P = -n · R0` (N) when the gap row is the active one
/// (`c g < P`), else `None` (the normal balance row, no contact force).
pub fn active_force(c: f64, gap: f64, normal_row: f64) -> Option<f64> {
    let p = -normal_row;
    (c * gap < p).then_some(p)
}

/// Replaces the force rows 8..11 of one element (residual `rl`, raw dense
/// block `raw` of 14 × 28 when assembling) by the plane-frame rows of
/// [`crate::contact`]: `t1 · R0`, `t2 · R0` and `max(-c g, n · R0)`, with `g`
/// the gap of the guarded node (node b when `guards_b`, else node a) against
/// the plane at load factor `lambda` ([`Seabed::offset_at`]). The contact
/// force `P = -n · R0` acts at that node as a point force does, so the moment
/// rows gain `± (rb - ra) × n P / 2` (`+` at node b), on both branches (on
/// the other one the normal row makes `P` zero at a solution).
/// On soil ([`Seabed::with_stiffness`]) the rows are instead those of
/// [`soil_rows`]. Returns the contact force where there is one: the rigid
/// row's active branch ([`active_force`]), or on soil the force the soil puts
/// on the element where it is positive.
pub(crate) fn transform_rows(
    surface: &Surface,
    rows: &RowConstants,
    xl: &[f64; crate::layout::ELEMENT_INPUTS],
    rl: &mut [f64; crate::layout::NODE_UNKNOWNS],
    raw: Option<&mut [f64]>,
) -> Option<f64> {
    match surface {
        Surface::Plane(seabed) => plane_rows(seabed, rows, xl, rl, raw, None),
        Surface::Grid(grid) => grid_rows(grid, rows, xl, rl, raw, None),
        Surface::Hole(hole) => hole_rows(hole, rows, xl, rl, raw),
    }
}

/// [`transform_rows`] on the plane.
fn plane_rows(
    seabed: &Seabed,
    rows: &RowConstants,
    xl: &[f64; crate::layout::ELEMENT_INPUTS],
    rl: &mut [f64; crate::layout::NODE_UNKNOWNS],
    raw: Option<&mut [f64]>,
    shares: Option<&mut Shares>,
) -> Option<f64> {
    use crate::layout::{ELEMENT_INPUTS as W, NODE_UNKNOWNS as N};
    if let Some(k) = seabed.stiffness {
        let force = soil_rows(seabed, k, rows, xl, rl, raw);
        return (force > 0.0).then_some(force);
    }
    let RowConstants {
        lambda,
        c,
        mu,
        guards_b,
        length,
        anchor,
        compliance,
        tributary: _,
    } = *rows;
    let n = seabed.normal;
    let (t1, t2) = seabed.tangents();
    let o = if guards_b { N } else { 0 };
    let side = if guards_b { 0.5 } else { -0.5 };
    let node = [xl[o], xl[o + 1], xl[o + 2]];
    let gap = dot(n, node) - seabed.offset_at(lambda);
    let f = [rl[8], rl[9], rl[10]];
    let normal_row = dot(n, f);
    let dr = [xl[N] - xl[0], xl[N + 1] - xl[1], xl[N + 2] - xl[2]];
    // With friction the load at the node per newton of `P` is
    // `dir = n + w`, `w = k_a t + k_l m` (`t` the chord's unit direction
    // along the plane, `m = n × t`, `friction::Along`); without, `n` exactly.
    let slip = seabed
        .friction
        .and_then(|fr| friction::Along::of(&fr, n, dr));
    let w = slip.map(|s| s.per_newton());
    let dir = match w {
        Some(w) => std::array::from_fn(|j| n[j] + w[j]),
        None => n,
    };
    let arm = cross(dr, dir);
    // The friction is a point force at the guarded node: an extensible
    // element's axial force is the nodal mean plus `side P w`
    // (`friction::Stretch`).
    let stretch = w.and(friction::Stretch::of(compliance, xl));
    // The contact force `P = -n · R0` the normal balance leaves.
    let p = -normal_row;
    let (phi, da, db) = complementarity(c * gap, p, mu);
    let active = active_force(c, gap, normal_row);
    rl[8] = dot(t1, f);
    rl[9] = dot(t2, f);
    rl[10] = -phi;
    // The friction `P w` is along the plane: it enters the two tangential
    // rows only, and `P` (the normal balance) is unchanged by it. Like the
    // moment below it uses `P` on both branches (zero at a solution where
    // the node is free).
    if let Some(w) = w {
        rl[8] += p * dot(t1, w);
        rl[9] += p * dot(t2, w);
        if let Some(st) = &stretch {
            st.add(w.map(|v| side * p * v), rl);
        }
    }
    // The contact force's moment at its node, on both branches: zero at a
    // solution where the node is free, and the rows stay continuous where
    // the branches meet (with the term on the gap branch alone they would
    // jump by `arm P` wherever `c g = P != 0`).
    for k in 0..3 {
        rl[11 + k] += side * arm[k] * p;
    }
    let mut raw = raw;
    // `dP = -n · dR0` per column, for the slack regime's correction.
    let mut dp = [0.0; W];
    if let Some(raw) = raw.as_deref_mut() {
        for col in 0..W {
            let j = [raw[8 * W + col], raw[9 * W + col], raw[10 * W + col]];
            let dn = dot(n, j);
            dp[col] = -dn;
            raw[8 * W + col] = dot(t1, j);
            raw[9 * W + col] = dot(t2, j);
            if let Some(w) = w {
                // d(P t1 · w) through dP = -dn.
                raw[8 * W + col] -= dn * dot(t1, w);
                raw[9 * W + col] -= dn * dot(t2, w);
                if let Some(st) = &stretch {
                    st.add_force_derivative(w.map(|v| -side * dn * v), col, raw);
                }
            }
            // d(-phi) = -da c n · d r_node - db dP, dP = -n · dR0.
            raw[10 * W + col] = db * dn;
            // d(side arm P) = side (d arm P + arm dP).
            for k in 0..3 {
                raw[(11 + k) * W + col] -= side * arm[k] * dn;
            }
        }
        for k in 0..3 {
            raw[10 * W + o + k] -= da * c * n[k];
        }
        if let (Some(w), Some(st)) = (w, &stretch) {
            st.add_attitude_derivative(w.map(|v| side * p * v), raw);
        }
        // d arm / d rb_j = e_j × dir + dr × d dir / d rb_j, and the negative
        // for ra_j; d dir / d rb_j = d w / d rb_j (`friction::Along::derivative`,
        // through `d t / d rb_j` and `d m / d rb_j = n × d t / d rb_j`).
        for jdir in 0..3 {
            let mut e = [0.0; 3];
            e[jdir] = 1.0;
            let d = cross(e, dir);
            for k in 0..3 {
                raw[(11 + k) * W + N + jdir] += side * d[k] * p;
                raw[(11 + k) * W + jdir] -= side * d[k] * p;
            }
            if let Some(along) = &slip {
                let dw = along.derivative(jdir);
                let du = cross(dr, dw);
                let (r8, r9) = (p * dot(t1, dw), p * dot(t2, dw));
                raw[8 * W + N + jdir] += r8;
                raw[8 * W + jdir] -= r8;
                raw[9 * W + N + jdir] += r9;
                raw[9 * W + jdir] -= r9;
                for k in 0..3 {
                    raw[(11 + k) * W + N + jdir] += side * du[k] * p;
                    raw[(11 + k) * W + jdir] -= side * du[k] * p;
                }
                if let Some(st) = &stretch {
                    let df = dw.map(|v| side * p * v);
                    st.add_force_derivative(df, N + jdir, raw);
                    st.add_force_derivative(df.map(|v| -v), jdir, raw);
                }
            }
        }
    }
    // The slack regime and the plane's share of an end's support.
    let Some(along) = slip else {
        if let Some(shares) = shares {
            *shares = Shares::default();
        }
        return active;
    };
    let end = anchor
        .then(|| {
            let oe = if guards_b { 0 } else { N };
            let gap = dot(n, [xl[oe], xl[oe + 1], xl[oe + 2]]) - seabed.offset_at(lambda);
            (gap <= 1e-9 * length).then_some(AnchorEnd {
                along,
                dnormal: None,
                frame: ForceRows::Tangential(t1, t2),
            })
        })
        .flatten();
    let carried = FrictionRows {
        along: &along,
        frame: ForceRows::Tangential(t1, t2),
        stretch: stretch.as_ref(),
        side,
        guards_b,
    };
    let out = carried.slack_and_anchor(p, &dp, end.as_ref(), xl, rl, raw);
    if let Some(shares) = shares {
        *shares = out;
    }
    active
}

/// The friction a guarded node's rows carry, as the slack regime and an
/// end's share need it: the node's frame (`w` and its derivatives), how its
/// force enters the force rows, the element's stretch, the node's side of
/// the midpoint (`side` = 1/2 at node b) and which node it is.
struct FrictionRows<'a> {
    along: &'a friction::Along,
    frame: ForceRows,
    stretch: Option<&'a friction::Stretch>,
    side: f64,
    guards_b: bool,
}

/// The end beside an element whose rows carry the friction of the
/// surface's share of that end's support (`anchor_friction`): the frame of
/// the chord at the end node, how the normal there turns with the end node's
/// position (`None` on a plane) and how a force enters the force rows.
struct AnchorEnd {
    along: friction::Along,
    dnormal: Option<[[f64; 3]; 3]>,
    frame: ForceRows,
}

impl FrictionRows<'_> {
    /// Given rows that carry the guarded node's friction on its whole
    /// contact force `p` (N, derivative `dp`), adds the slack regime
    /// (`friction::Far`): the friction of the guarded node is `g w` with
    /// `g = min(P, max(0, T / mu))` newtons of contact force, `T` the
    /// tension on its far side, so the rows gain `-(P - g) w` where `g < P`
    /// (and nothing on the fully mobilised branch, whose rows are left bit
    /// for bit); and, with `end`, the friction of the surface's share of
    /// that end's support (`anchor_friction`) with its own slack share.
    /// Returns the shares.
    fn slack_and_anchor(
        &self,
        p: f64,
        dp: &[f64; crate::layout::ELEMENT_INPUTS],
        end: Option<&AnchorEnd>,
        xl: &[f64; crate::layout::ELEMENT_INPUTS],
        rl: &mut [f64; crate::layout::NODE_UNKNOWNS],
        raw: Option<&mut [f64]>,
    ) -> Shares {
        use crate::layout::ELEMENT_INPUTS as W;
        let mut raw = raw;
        let far = friction::Far::of(self.along, self.guards_b, xl);
        let mut guarded = None;
        if let Some(far) = &far {
            let (g, dg) = far.share(p, dp);
            guarded = Some((g, dg));
            if g != p {
                let (delta, ddelta) = (p - g, std::array::from_fn(|c| dg[c] - dp[c]));
                add_friction(
                    -delta,
                    &ddelta,
                    self.side,
                    self.frame,
                    self.along,
                    self.stretch,
                    xl,
                    rl,
                    raw.as_deref_mut(),
                );
            }
        }
        let mut anchor_share = None;
        if let Some(end) = end {
            let (pa, dpa) =
                anchor_friction(end, self.guards_b, self.stretch, xl, rl, raw.as_deref_mut());
            // The anchor's share in the slack regime: `g_a = min(P_a, max(0,
            // T_i / mu))`, `T_i = T - f` the element's tension on the guarded
            // node's near side (`friction::Far`).
            if let (Some(far), Some((g, dg))) = (&far, guarded) {
                let inner = far.value - g;
                let ga = pa.min(inner.max(0.0));
                anchor_share = Some(ga);
                if ga != pa {
                    let ddelta: [f64; W] = std::array::from_fn(|c| {
                        if inner > 0.0 {
                            far.derivative[c] - dg[c] - dpa[c]
                        } else {
                            -dpa[c]
                        }
                    });
                    add_friction(
                        -(pa - ga),
                        &ddelta,
                        -self.side,
                        end.frame,
                        &end.along,
                        self.stretch,
                        xl,
                        rl,
                        raw,
                    );
                }
            }
        }
        Shares {
            guarded: guarded.map(|(g, _)| g),
            anchor: anchor_share,
        }
    }
}

/// The friction shares of one element's plane rows in the slack regime
/// ([`friction_shares`]): the contact force (N) the friction of the guarded
/// node is mobilised on, and that of the plane's share of the end beside it;
/// `None` where the rows carry fully mobilised friction on the node's whole
/// contact force whatever the state (`friction::Far`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Shares {
    /// The guarded node's `g` (N): its friction is `g (k_a t + k_l m)`.
    pub guarded: Option<f64>,
    /// The end's `g_a` (N), where the element carries an end's share.
    pub anchor: Option<f64>,
}

/// How a force at a node enters an element's force rows 8, 9 and 10.
#[derive(Clone, Copy, Debug)]
enum ForceRows {
    /// The rigid plane's rows: 8 and 9 take the force's components along
    /// the plane's tangents `t1`, `t2` ([`Seabed::tangents`]); row 10, the
    /// complementarity row, takes nothing (a force along the plane leaves
    /// the normal balance `P` alone).
    Tangential([f64; 3], [f64; 3]),
    /// Soil's rows, not transformed: 8, 9 and 10 take its inertial
    /// components.
    Inertial,
}

impl ForceRows {
    /// Adds `scale f` to the force rows (8, 9, 10) in column `col` of `out`
    /// (row-major, `width` wide; `width = 1` and `col = 0` for a residual).
    fn add(self, scale: f64, f: [f64; 3], out: &mut [f64], width: usize, col: usize) {
        match self {
            ForceRows::Tangential(t1, t2) => {
                out[8 * width + col] += scale * dot(t1, f);
                out[9 * width + col] += scale * dot(t2, f);
            }
            ForceRows::Inertial => {
                for (k, v) in f.iter().enumerate() {
                    out[(8 + k) * width + col] += scale * v;
                }
            }
        }
    }
}

/// Adds the friction of `coef` newtons of contact force at one node of an
/// element (`side` = 1/2 at node b, -1/2 at node a) to its rows: `coef w`
/// (`w = k_a t + k_l m`, `along`) in the force rows as `frame` takes it
/// ([`ForceRows`]), its moment
/// about the midpoint `side (rb - ra) × coef w` in the moment rows, and on an
/// extensible rod the stretch of that point force (`friction::Stretch`);
/// the Jacobian (`raw`) carries `dcoef` (per column of the element's inputs),
/// `dw` through the chord and the mean attitude's derivative.
#[allow(clippy::too_many_arguments)]
fn add_friction(
    coef: f64,
    dcoef: &[f64; crate::layout::ELEMENT_INPUTS],
    side: f64,
    frame: ForceRows,
    along: &friction::Along,
    stretch: Option<&friction::Stretch>,
    xl: &[f64; crate::layout::ELEMENT_INPUTS],
    rl: &mut [f64; crate::layout::NODE_UNKNOWNS],
    raw: Option<&mut [f64]>,
) {
    use crate::layout::{ELEMENT_INPUTS as W, NODE_UNKNOWNS as N};
    let dr = [xl[N] - xl[0], xl[N + 1] - xl[1], xl[N + 2] - xl[2]];
    let w = along.per_newton();
    let arm = cross(dr, w);
    frame.add(coef, w, rl, 1, 0);
    for k in 0..3 {
        rl[11 + k] += side * coef * arm[k];
    }
    if let Some(st) = stretch {
        st.add(w.map(|v| side * coef * v), rl);
    }
    let Some(raw) = raw else { return };
    for (col, &d) in dcoef.iter().enumerate().filter(|(_, d)| **d != 0.0) {
        frame.add(d, w, raw, W, col);
        for k in 0..3 {
            raw[(11 + k) * W + col] += side * d * arm[k];
        }
        if let Some(st) = stretch {
            st.add_force_derivative(w.map(|v| side * d * v), col, raw);
        }
    }
    if let Some(st) = stretch {
        st.add_attitude_derivative(w.map(|v| side * coef * v), raw);
    }
    // d w / d rb_j = -d w / d ra_j (`friction::Along::derivative`), and
    // d (dr × w) / d rb_j = e_j × w + dr × d w / d rb_j.
    for jdir in 0..3 {
        let mut e = [0.0; 3];
        e[jdir] = 1.0;
        let dw = along.derivative(jdir);
        frame.add(coef, dw, raw, W, N + jdir);
        frame.add(-coef, dw, raw, W, jdir);
        let et = cross(e, w);
        let du = cross(dr, dw);
        for k in 0..3 {
            let d = side * coef * (et[k] + du[k]);
            raw[(11 + k) * W + N + jdir] += d;
            raw[(11 + k) * W + jdir] -= d;
        }
        if let Some(st) = stretch {
            let df = dw.map(|v| side * coef * v);
            st.add_force_derivative(df, N + jdir, raw);
            st.add_force_derivative(df.map(|v| -v), jdir, raw);
        }
    }
    // On a grid `w` also turns with the normal's node
    // (`friction::Along::node_derivative`).
    if let Some(turn) = &along.turn {
        for q in 0..3 {
            let dw = along.node_derivative(q);
            let col = turn.node + q;
            frame.add(coef, dw, raw, W, col);
            let du = cross(dr, dw);
            for k in 0..3 {
                raw[(11 + k) * W + col] += side * coef * du[k];
            }
            if let Some(st) = stretch {
                st.add_force_derivative(dw.map(|v| side * coef * v), col, raw);
            }
        }
    }
}

/// The friction of the surface's share of an end's support
/// ([`anchor_shares`]) added to the rows of the element beside it: at the
/// end node (node a when the rows guard node b, else node b) the force
/// `P w` (`w = k_a t + k_l m` in the chord's frame on the surface at the end
/// node, `end.along`), `P = max(0, Z)` and `Z` the normal component of the
/// force the end's support and the surface put on the rod together, read
/// from the end node's internal force (`Z = -n · n_a` at node a, `n · n_b`
/// at node b). The caller has checked that the end node is on the surface
/// (to 1e-9 of the element's length). The force enters the force rows as
/// `end.frame` takes it (on the plane the tangential rows 8 and 9: it is
/// along the plane, so `P` of the guarded node is unchanged) and, with its
/// moment about the midpoint, the moment rows, and on an extensible rod
/// (`stretch`) the stretch of a point force at the end node
/// (`friction::Stretch`); the Jacobian carries `dP` (through the end's
/// internal force and, on a grid, its normal), `dw` (through the chord and,
/// on a grid, the normal) and the mean attitude's. Returns `P` and `dP`.
fn anchor_friction(
    end: &AnchorEnd,
    guards_b: bool,
    stretch: Option<&friction::Stretch>,
    xl: &[f64; crate::layout::ELEMENT_INPUTS],
    rl: &mut [f64; crate::layout::NODE_UNKNOWNS],
    raw: Option<&mut [f64]>,
) -> (f64, [f64; crate::layout::ELEMENT_INPUTS]) {
    use crate::layout::{ELEMENT_INPUTS as W, NODE_UNKNOWNS as N};
    let n = end.along.n;
    // The end node's offset, the sign of its internal force in `Z`, and the
    // side of the midpoint it is on.
    let (oe, zsign, side) = if guards_b {
        (0, -1.0, -0.5)
    } else {
        (N, 1.0, 0.5)
    };
    let ne = [xl[oe + 11], xl[oe + 12], xl[oe + 13]];
    let z = zsign * dot(n, ne);
    let p = z.max(0.0);
    let mut dpa = [0.0; W];
    if z > 0.0 {
        for j in 0..3 {
            dpa[oe + 11 + j] = zsign * n[j];
        }
        if let Some(dn) = &end.dnormal {
            for q in 0..3 {
                dpa[oe + q] = zsign * dot(dn[q], ne);
            }
        }
    }
    // The end's friction is that of `p` newtons at the end node, its
    // derivative through `P` in `dpa`.
    add_friction(p, &dpa, side, end.frame, &end.along, stretch, xl, rl, raw);
    (p, dpa)
}

/// The rigid seabed's share of the support of each end prescribed along the
/// normal that rests on the plane or grid
/// ([`crate::model::Model::anchor_ends`]; the anchor of a line laid from it):
/// the end's node, `P = max(0, Z)` (N) and the seabed's force on the node,
/// `P n` (`n` the normal at the node) plus, on the plane with friction where
/// the rows carry it (`anchor_friction`,
/// [`crate::model::Model::contact_anchor`]), `P (k_a t + k_l m)` (N). `Z` is the
/// normal component of the force the support and the seabed put on the end
/// node together (the end row cannot tell them apart): where it pushes the
/// rod away from the seabed the seabed carries it, with the friction it
/// mobilises, and the support only what is left (its pull toward the
/// seabed, or none). Without it the support would carry the node's share of
/// a grounded run's weight (half an element, as the nodal contact forces
/// lump it) and the friction of that share would be missing from the line's
/// tension at the end: a first-order error of the anchor's force in the
/// element length (`docs/contact.md`, "Friction on the seabed"). Empty
/// without such an end; an end off the seabed has none.
pub fn anchor_shares(model: &crate::model::Model, x: &[f64]) -> Vec<(usize, f64, [f64; 3])> {
    use crate::layout::NODE_UNKNOWNS as N;
    let mut out = Vec::new();
    let Some(surface) = model.surface() else {
        return out;
    };
    let layout = model.layout;
    let Some(last) = layout.elements.checked_sub(1) else {
        return out;
    };
    for (j, (e, oe, zsign)) in [(0, 0, -1.0), (last, N, 1.0)].into_iter().enumerate() {
        if !model.anchor_ends()[j] {
            continue;
        }
        let o = layout.node_offset(e);
        let Some(xl) = x.get(o..o + 2 * N) else {
            continue;
        };
        let r = [xl[oe], xl[oe + 1], xl[oe + 2]];
        if surface.gap(r) > 1e-9 * model.rod.element_length(e) {
            continue;
        }
        let n = surface.normal_at(r);
        let p = (zsign * dot(n, [xl[oe + 11], xl[oe + 12], xl[oe + 13]])).max(0.0);
        let force = if model.contact_anchor(e) {
            let chord = [xl[N] - xl[0], xl[N + 1] - xl[1], xl[N + 2] - xl[2]];
            surface.reaction(r, chord, p).0
        } else {
            n.map(|v| p * v)
        };
        out.push((e + j, p, force));
    }
    out
}

/// The soil's force on one element added to its rows (residual `rl`, dense
/// block `raw` as in [`transform_rows`]). Soil is a force law, not a
/// constraint, so no row is replaced and no complementarity is left to
/// solve: each node of the element carries half the element's length,
/// `P_a = k (h/2) max(0, -g_a)` and `P_b = k (h/2) max(0, -g_b)` (N, along
/// `n`), so a node's force is `k` times its tributary length (half of each
/// element beside it) times its penetration. Half at each node, rather than
/// all at the guarded node as the rigid rows put it, leaves no couple
/// `P h / 2` per element: a rod lying flat sinks by `w / k` exactly, where
/// the lumped force bends it (by 30 % of `w / k` near a free end on 100
/// elements, `tests/soil.rs`). `max(0, -g)` is written
/// `-phi(k (h/2) g, 0; mu) / (k h/2)` ([`complementarity`]): exactly the
/// semi-smooth `max` at full load, smoothed inside the load path as the rigid
/// rows are. The force rows gain `(P_a + P_b) n`, the moment rows (about the
/// midpoint, as for a point force) `(rb - ra) × n (P_b - P_a) / 2`.
/// Returns `P_a + P_b` (N).
fn soil_rows(
    seabed: &Seabed,
    k: f64,
    rows: &RowConstants,
    xl: &[f64; crate::layout::ELEMENT_INPUTS],
    rl: &mut [f64; crate::layout::NODE_UNKNOWNS],
    raw: Option<&mut [f64]>,
) -> f64 {
    use crate::layout::{ELEMENT_INPUTS as W, NODE_UNKNOWNS as N};
    let n = seabed.normal;
    let kh = 0.5 * k * rows.length;
    let offset = seabed.offset_at(rows.lambda);
    // (force, d force / d gap) at node a (offset 0) and node b (offset N).
    let node = |o: usize| soil_force(kh, dot(n, [xl[o], xl[o + 1], xl[o + 2]]) - offset, rows.mu);
    let ((pa, dpa), (pb, dpb)) = (node(0), node(N));
    let dr = [xl[N] - xl[0], xl[N + 1] - xl[1], xl[N + 2] - xl[2]];
    let arm = cross(dr, n);
    let (sum, half) = (pa + pb, 0.5 * (pb - pa));
    for j in 0..3 {
        rl[8 + j] += n[j] * sum;
        rl[11 + j] += arm[j] * half;
    }
    let mut raw = raw;
    if let Some(fr) = seabed.friction {
        let at = |o: usize| plane_node(seabed, offset, xl, o);
        soil_friction(&fr, &at, k, rows, xl, rl, raw.as_deref_mut());
    }
    if let Some(raw) = raw {
        for (o, dp, sign) in [(0, dpa, -1.0), (N, dpb, 1.0)] {
            for c in 0..3 {
                // d P / d r_c = dp n_c at the node.
                let d = dp * n[c];
                for j in 0..3 {
                    raw[(8 + j) * W + o + c] += n[j] * d;
                    raw[(11 + j) * W + o + c] += arm[j] * 0.5 * sign * d;
                }
            }
        }
        // d arm / d rb_c = e_c × n, d arm / d ra_c = -(e_c × n).
        for c in 0..3 {
            let mut e = [0.0; 3];
            e[c] = 1.0;
            let d = cross(e, n);
            for j in 0..3 {
                raw[(11 + j) * W + N + c] += d[j] * half;
                raw[(11 + j) * W + c] -= d[j] * half;
            }
        }
    }
    sum
}

/// The plane at node offset `o` of `xl` for [`soil_friction`]: the gap
/// `n · r - offset`, its derivative `n`, the normal `n`.
fn plane_node(
    seabed: &Seabed,
    offset: f64,
    xl: &[f64; crate::layout::ELEMENT_INPUTS],
    o: usize,
) -> NodeSurface {
    let n = seabed.normal;
    NodeSurface {
        gap: dot(n, [xl[o], xl[o + 1], xl[o + 2]]) - offset,
        dgap: n,
        normal: n,
        dnormal: None,
    }
}

/// The grid at node offset `o` of `xl` for [`soil_friction`], its heights
/// shifted by `shift` (m, [`Bathymetry::shift_at`]).
fn grid_node(
    grid: &Bathymetry,
    shift: f64,
    xl: &[f64; crate::layout::ELEMENT_INPUTS],
    o: usize,
) -> NodeSurface {
    let local = grid.local([xl[o], xl[o + 1], xl[o + 2]], shift);
    NodeSurface {
        gap: local.gap,
        dgap: local.dgap,
        normal: local.normal,
        dnormal: Some(local.dnormal),
    }
}

/// The soil's force `kh max(0, -gap)` (N) on a node of gap `gap` (m) and
/// stiffness times length `kh` (N/m), written `-phi(kh gap, 0; mu)`
/// ([`complementarity`], smoothed inside the load path), and its derivative
/// in the gap. At full load a node exactly on the surface (`gap = 0`) takes
/// the pressed branch's derivative `-kh`, not the free one's zero (both are
/// the `max`'s generalised derivatives there, and the force is zero on
/// either): a rod laid on the soil unloaded (the laid start's first solve,
/// every node at gap zero) is then held by the soil's stiffness, where the
/// free branch left it a mechanism wherever the soil is its only restraint
/// along the normal, and the Jacobian singular.
fn soil_force(kh: f64, gap: f64, mu: f64) -> (f64, f64) {
    let (phi, da, _) = complementarity(kh * gap, 0.0, mu);
    let da = if mu == 0.0 && gap == 0.0 { 1.0 } else { da };
    (-phi, -da * kh)
}

/// The friction on a soil plane or grid carried by one element's rows
/// (residual `rl`, dense block `raw` as in [`transform_rows`]), added to
/// them: at each node whose friction the element carries (`rows.tributary`,
/// from [`crate::model::Model::contact_tributary`]) the point force `g w`,
/// `w = k_a t + k_l m` in the element's frame on the plane, or on a grid on
/// its tangent plane at the node (`friction::Along`; the surface at node
/// offset `o` is `at(o)`), and `g` the node's soil force
/// `P = k h_i max(0, -g_i)` (N; `h_i` its tributary length, smoothed inside
/// the load path as the normal force is), or in the slack regime
/// `min(P, max(0, T / mu))` with `T` the tension on the node's far side where
/// that is the element's nodal force there (`friction::Far`; the other
/// nodes are fully mobilised). With its moment about the midpoint and, on
/// an extensible rod, its stretch (`add_friction`, in the inertial force
/// rows). Returns the friction force (N) at node a and node b where the
/// rows carry it.
fn soil_friction(
    fr: &SeabedFriction,
    at: &dyn Fn(usize) -> NodeSurface,
    k: f64,
    rows: &RowConstants,
    xl: &[f64; crate::layout::ELEMENT_INPUTS],
    rl: &mut [f64; crate::layout::NODE_UNKNOWNS],
    mut raw: Option<&mut [f64]>,
) -> [Option<[f64; 3]>; 2] {
    use crate::layout::{ELEMENT_INPUTS as W, NODE_UNKNOWNS as N};
    let mut out = [None; 2];
    if rows.tributary == [0.0; 2] {
        return out;
    }
    let dr = [xl[N] - xl[0], xl[N + 1] - xl[1], xl[N + 2] - xl[2]];
    let stretch = friction::Stretch::of(rows.compliance, xl);
    for (i, (o, side)) in [(0, -0.5), (N, 0.5)].into_iter().enumerate() {
        let h = rows.tributary[i];
        if h == 0.0 {
            continue;
        }
        let surface = at(o);
        // The node's frame on the surface: the plane's, or on a grid the
        // tangent plane's at the node, turning with it.
        let along = match surface.dnormal {
            None => friction::Along::of(fr, surface.normal, dr),
            Some(dn) => friction::Along::turning(fr, surface.normal, dn, o, dr),
        };
        let Some(along) = along else {
            continue;
        };
        let kh = k * h;
        let (p, dpdg) = soil_force(kh, surface.gap, rows.mu);
        let mut dp = [0.0; W];
        for c in 0..3 {
            dp[o + c] = dpdg * surface.dgap[c];
        }
        let (g, dg) = match friction::Far::of(&along, o == N, xl) {
            Some(far) => far.share(p, &dp),
            None => (p, dp),
        };
        add_friction(
            g,
            &dg,
            side,
            ForceRows::Inertial,
            &along,
            stretch.as_ref(),
            xl,
            rl,
            raw.as_deref_mut(),
        );
        out[i] = Some(along.per_newton().map(|v| g * v));
    }
    out
}

/// A node's gap against a soil surface (m), its derivative with respect to
/// the node's position, the unit normal there and, on a grid, the normal's
/// derivative (`None` on a plane, whose normal is fixed).
#[derive(Clone, Copy, Debug)]
struct NodeSurface {
    gap: f64,
    dgap: [f64; 3],
    normal: [f64; 3],
    dnormal: Option<[[f64; 3]; 3]>,
}

/// The friction a soil plane or grid puts on one node
/// ([`soil_friction_forces`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CarriedFriction {
    /// The element slot whose rows carry it
    /// ([`crate::model::Model::contact_tributary`]).
    pub element: usize,
    /// The friction force (N).
    pub force: [f64; 3],
}

/// On a soil plane or grid with friction, the friction at each node of
/// state `x` at full load, as the rows carrying it put it (`soil_friction`;
/// `None` at a node without friction); `None` elsewhere.
pub fn soil_friction_forces(
    model: &crate::model::Model,
    x: &[f64],
) -> Option<Vec<Option<CarriedFriction>>> {
    use crate::layout::{ELEMENT_INPUTS, NODE_UNKNOWNS};
    let surface = model.seabed.as_ref()?;
    let (k, fr) = (surface.stiffness()?, surface.seabed_friction()?);
    let layout = model.layout;
    let mut out = vec![None; layout.elements + 1];
    for e in (0..layout.elements).filter(|&e| model.has_contact(e)) {
        let o = layout.node_offset(e);
        let Some(xl) = x
            .get(o..o + ELEMENT_INPUTS)
            .and_then(|v| <&[f64; ELEMENT_INPUTS]>::try_from(v).ok())
        else {
            continue;
        };
        let rows = RowConstants::of(model, e, 1.0, 0.0);
        let mut scratch = [0.0; NODE_UNKNOWNS];
        let at = |o: usize| match surface {
            Surface::Grid(grid) => grid_node(grid, grid.shift_at(1.0), xl, o),
            Surface::Plane(seabed) => plane_node(seabed, seabed.offset_at(1.0), xl, o),
            Surface::Hole(_) => unreachable!("a hole has no soil"),
        };
        let forces = soil_friction(&fr, &at, k, &rows, xl, &mut scratch, None);
        for (i, f) in forces.into_iter().enumerate() {
            if let Some(f) = f {
                out[e + i] = Some(CarriedFriction {
                    element: e,
                    force: f,
                });
            }
        }
    }
    Some(out)
}

/// [`transform_rows`] on a bathymetry grid (`crate::bathymetry`). The gap
/// is the grid's `g = (z - h(x, y)) / m` at the guarded node and the contact
/// force acts along the unit normal `n(x, y)` there. The rows are not
/// rotated into a frame: the force rows become
/// `R0 + n Q`, `Q = P - phi(c g, P; mu)`, `P = -n · R0`,
/// `Q` (N) the contact force. Off the seabed (`phi = P`) they are the rod's
/// own balance `R0`, whatever the normal; on it (`phi = c g`) they are
/// `(I - n nᵀ) R0 - c g n`, the balance along the surface and the gap row,
/// and `Q = P` at a solution; `Q` is continuous where the branches meet.
/// A frame that turns with the node's cell (the plane's rows, rotated by the
/// grid's normal) would make the rows of a node off the seabed jump where
/// it crosses a grid line; these do not at full load. Inside the load path
/// (`mu > 0`) `Q` is small but not zero off the seabed and still turns with
/// `n`, so a node exactly above a line where the slope jumps (a valley's
/// floor) can stall Newton there (`docs/contact.md`, "Bathymetry").
/// The moment rows gain the moment of `Q n` at the node,
/// `± (rb - ra) × n Q / 2`. The Jacobian is exact on the node's cell: it
/// carries the derivatives of `g` and `n` with respect to the node's
/// position (`Local`), which the plane's rows do not have. On soil the rows
/// are [`grid_soil_rows`].
fn grid_rows(
    grid: &Bathymetry,
    rows: &RowConstants,
    xl: &[f64; crate::layout::ELEMENT_INPUTS],
    rl: &mut [f64; crate::layout::NODE_UNKNOWNS],
    raw: Option<&mut [f64]>,
    shares: Option<&mut Shares>,
) -> Option<f64> {
    use crate::layout::NODE_UNKNOWNS as N;
    if let Some(k) = grid.stiffness() {
        let force = grid_soil_rows(grid, k, rows, xl, rl, raw);
        return (force > 0.0).then_some(force);
    }
    let mut raw = raw;
    let o = if rows.guards_b { N } else { 0 };
    let shift = grid.shift_at(rows.lambda);
    let local = grid.local([xl[o], xl[o + 1], xl[o + 2]], shift);
    let point = PointContact::frictionless(local.gap, local.dgap, local.normal, local.dnormal);
    let (active, q, dq) = curved_rows(point, rows, xl, rl, raw.as_deref_mut());
    // With friction, the guarded node's `q w` (`w` in the chord's frame on
    // the grid's tangent plane at the node, turning with it), then the
    // slack regime and the grid's share of an end beside the element, as
    // on the plane but in the inertial rows.
    let dr = [xl[N] - xl[0], xl[N + 1] - xl[1], xl[N + 2] - xl[2]];
    let Some(along) = grid
        .friction()
        .and_then(|fr| friction::Along::turning(&fr, local.normal, local.dnormal, o, dr))
    else {
        if let Some(shares) = shares {
            *shares = Shares::default();
        }
        return active;
    };
    let stretch = friction::Stretch::of(rows.compliance, xl);
    let side = if rows.guards_b { 0.5 } else { -0.5 };
    add_friction(
        q,
        &dq,
        side,
        ForceRows::Inertial,
        &along,
        stretch.as_ref(),
        xl,
        rl,
        raw.as_deref_mut(),
    );
    let end = rows
        .anchor
        .then(|| {
            let oe = if rows.guards_b { 0 } else { N };
            let at = grid.local([xl[oe], xl[oe + 1], xl[oe + 2]], shift);
            let fr = grid.friction()?;
            (at.gap <= 1e-9 * rows.length).then_some(())?;
            Some(AnchorEnd {
                along: friction::Along::turning(&fr, at.normal, at.dnormal, oe, dr)?,
                dnormal: Some(at.dnormal),
                frame: ForceRows::Inertial,
            })
        })
        .flatten();
    let carried = FrictionRows {
        along: &along,
        frame: ForceRows::Inertial,
        stretch: stretch.as_ref(),
        side,
        guards_b: rows.guards_b,
    };
    let out = carried.slack_and_anchor(q, &dq, end.as_ref(), xl, rl, raw);
    if let Some(shares) = shares {
        *shares = out;
    }
    active
}

/// [`transform_rows`] in a wellbore ([`Wellbore`]): the rows of
/// [`grid_rows`] with the hole's smooth gap `g = (c² - d²) / (2 c)` at the
/// guarded node and the reaction along `(p - r) / c`, `p` the node's foot
/// on the path and `c` the radial clearance at the load factor
/// ([`Wellbore::clearance_at`]), and with its [`Friction`], the friction
/// force and couple proportional to the contact force; the Jacobian
/// carries the exact derivatives of the foot ([`Wellbore::local`]).
fn hole_rows(
    hole: &Wellbore,
    rows: &RowConstants,
    xl: &[f64; crate::layout::ELEMENT_INPUTS],
    rl: &mut [f64; crate::layout::NODE_UNKNOWNS],
    raw: Option<&mut [f64]>,
) -> Option<f64> {
    use crate::layout::NODE_UNKNOWNS as N;
    let o = if rows.guards_b { N } else { 0 };
    let local = hole.local(
        [xl[o], xl[o + 1], xl[o + 2]],
        hole.clearance_at(rows.lambda),
    );
    let point = PointContact {
        gap: local.gap,
        dgap: local.dgap,
        normal: local.normal,
        dnormal: local.dnormal,
        direction: local.direction,
        ddirection: local.ddirection,
        couple: local.couple,
        dcouple: local.dcouple,
    };
    curved_rows(point, rows, xl, rl, raw).0
}

/// A guarded node's gap against a surface whose normal turns with the
/// node's position, the direction of its reaction, and the load the contact
/// puts on the node per newton of contact force `Q`: the force `direction`
/// (the normal, plus the friction a wellbore's [`Friction`] adds) and the
/// moment `couple` about the node, with their derivatives with respect to
/// the node's position.
#[derive(Clone, Copy, Debug)]
struct PointContact {
    gap: f64,
    dgap: [f64; 3],
    normal: [f64; 3],
    /// `dnormal[q] = ∂normal/∂r_q`.
    dnormal: [[f64; 3]; 3],
    direction: [f64; 3],
    ddirection: [[f64; 3]; 3],
    couple: [f64; 3],
    dcouple: [[f64; 3]; 3],
}

impl PointContact {
    /// A frictionless contact: the force along the normal, no couple.
    fn frictionless(gap: f64, dgap: [f64; 3], normal: [f64; 3], dnormal: [[f64; 3]; 3]) -> Self {
        PointContact {
            gap,
            dgap,
            normal,
            dnormal,
            direction: normal,
            ddirection: dnormal,
            couple: [0.0; 3],
            dcouple: [[0.0; 3]; 3],
        }
    }
}

/// The rows of [`grid_rows`] for a guarded node's [`PointContact`]: the
/// force rows `R0 + d Q` and the moment rows plus `((rb - ra) × d Q) / 2`
/// (the force at the node, about the midpoint) and the couple `m Q`, `d`
/// and `m` the contact's load per newton of `Q`. `P = -n · R0` is unchanged
/// by friction: the friction force is along the path's tangent, normal to
/// `n`.
fn curved_rows(
    local: PointContact,
    rows: &RowConstants,
    xl: &[f64; crate::layout::ELEMENT_INPUTS],
    rl: &mut [f64; crate::layout::NODE_UNKNOWNS],
    raw: Option<&mut [f64]>,
) -> (Option<f64>, f64, [f64; crate::layout::ELEMENT_INPUTS]) {
    use crate::layout::{ELEMENT_INPUTS as W, NODE_UNKNOWNS as N};
    let RowConstants {
        lambda: _,
        c,
        mu,
        guards_b,
        length: _,
        anchor: _,
        compliance: _,
        tributary: _,
    } = *rows;
    let o = if guards_b { N } else { 0 };
    let side = if guards_b { 0.5 } else { -0.5 };
    let n = local.normal;
    let d = local.direction;
    let m = local.couple;
    let gap = local.gap;
    let f = [rl[8], rl[9], rl[10]];
    let normal_row = dot(n, f);
    let dr = [xl[N] - xl[0], xl[N + 1] - xl[1], xl[N + 2] - xl[2]];
    let arm = cross(dr, d);
    let p = -normal_row;
    let (phi, da, db) = complementarity(c * gap, p, mu);
    let active = active_force(c, gap, normal_row);
    // The contact force along n.
    let q = p - phi;
    for k in 0..3 {
        rl[8 + k] = f[k] + d[k] * q;
        rl[11 + k] += side * arm[k] * q + m[k] * q;
    }
    let mut dqs = [0.0; W];
    if let Some(raw) = raw {
        // dQ = (1 - db) dP - da c dg, dP = -n · dR0 - (dn · R0).
        for col in 0..W {
            let j = [raw[8 * W + col], raw[9 * W + col], raw[10 * W + col]];
            let dq = -(1.0 - db) * dot(n, j);
            dqs[col] = dq;
            for k in 0..3 {
                raw[(8 + k) * W + col] = j[k] + d[k] * dq;
                raw[(11 + k) * W + col] += side * arm[k] * dq + m[k] * dq;
            }
        }
        // The guarded node's own columns also move the gap, the normal and
        // the load's direction.
        for qd in 0..3 {
            let col = o + qd;
            let dn = local.dnormal[qd];
            let dd = local.ddirection[qd];
            let dm = local.dcouple[qd];
            let dq = -(1.0 - db) * dot(dn, f) - da * c * local.dgap[qd];
            dqs[col] += dq;
            let darm = cross(dr, dd);
            for k in 0..3 {
                raw[(8 + k) * W + col] += dd[k] * q + d[k] * dq;
                raw[(11 + k) * W + col] +=
                    side * (darm[k] * q + arm[k] * dq) + dm[k] * q + m[k] * dq;
            }
        }
        // d arm / d rb_j = e_j × d, d arm / d ra_j = -(e_j × d).
        for jdir in 0..3 {
            let mut e = [0.0; 3];
            e[jdir] = 1.0;
            let de = cross(e, d);
            for k in 0..3 {
                raw[(11 + k) * W + N + jdir] += side * de[k] * q;
                raw[(11 + k) * W + jdir] -= side * de[k] * q;
            }
        }
    }
    (active, q, dqs)
}

/// The soil's force on one element on a bathymetry grid, as `soil_rows`
/// on the plane but each node pushed along its own normal: `F_a = P_a n_a`,
/// `F_b = P_b n_b` with `P = k (h/2) max(0, -g)` and the grid's gap and
/// normal at the node. The force rows gain `F_a + F_b`, the moment rows
/// `(rb - ra) × (F_b - F_a) / 2`; the Jacobian carries the derivatives of
/// each node's gap and normal (exact on its cell). Returns `P_a + P_b` (N).
fn grid_soil_rows(
    grid: &Bathymetry,
    k: f64,
    rows: &RowConstants,
    xl: &[f64; crate::layout::ELEMENT_INPUTS],
    rl: &mut [f64; crate::layout::NODE_UNKNOWNS],
    raw: Option<&mut [f64]>,
) -> f64 {
    use crate::layout::{ELEMENT_INPUTS as W, NODE_UNKNOWNS as N};
    let kh = 0.5 * k * rows.length;
    let shift = grid.shift_at(rows.lambda);
    let node = |o: usize| {
        let local = grid.local([xl[o], xl[o + 1], xl[o + 2]], shift);
        let (p, dp) = soil_force(kh, local.gap, rows.mu);
        (p, dp, local)
    };
    let ((pa, dpa, la), (pb, dpb, lb)) = (node(0), node(N));
    let fa = la.normal.map(|v| pa * v);
    let fb = lb.normal.map(|v| pb * v);
    let dr = [xl[N] - xl[0], xl[N + 1] - xl[1], xl[N + 2] - xl[2]];
    let half = [
        0.5 * (fb[0] - fa[0]),
        0.5 * (fb[1] - fa[1]),
        0.5 * (fb[2] - fa[2]),
    ];
    let moment = cross(dr, half);
    for j in 0..3 {
        rl[8 + j] += fa[j] + fb[j];
        rl[11 + j] += moment[j];
    }
    let mut raw = raw;
    if let Some(fr) = grid.friction() {
        let at = |o: usize| grid_node(grid, shift, xl, o);
        soil_friction(&fr, &at, k, rows, xl, rl, raw.as_deref_mut());
    }
    if let Some(raw) = raw {
        for (o, dp, local, p, sign) in [(0, dpa, la, pa, -1.0), (N, dpb, lb, pb, 1.0)] {
            for q in 0..3 {
                // ∂F/∂r_q = (dP/dg) (∂g/∂r_q) n + P ∂n/∂r_q at the node.
                let df: [f64; 3] = std::array::from_fn(|j| {
                    dp * local.dgap[q] * local.normal[j] + p * local.dnormal[q][j]
                });
                let dm = cross(dr, df);
                for j in 0..3 {
                    raw[(8 + j) * W + o + q] += df[j];
                    raw[(11 + j) * W + o + q] += 0.5 * sign * dm[j];
                }
            }
        }
        // d dr / d rb_c = e_c, d dr / d ra_c = -e_c.
        for c in 0..3 {
            let mut e = [0.0; 3];
            e[c] = 1.0;
            let d = cross(e, half);
            for j in 0..3 {
                raw[(11 + j) * W + N + c] += d[j];
                raw[(11 + j) * W + c] -= d[j];
            }
        }
    }
    pa + pb
}

/// What the contact row of one element uses: the load factor that places
/// the plane ([`Seabed::offset_at`]), the complementarity constant `c` (N/m),
/// the smoothing `mu` (N, [`smoothing_at`]), which node each row guards and
/// the element's length `h` (m, half of it is each node's share of the
/// soil's force, [`Seabed::with_stiffness`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct RowConstants {
    pub lambda: f64,
    pub c: f64,
    pub mu: f64,
    pub guards_b: bool,
    pub length: f64,
    /// The element's other node is an end prescribed along the normal on
    /// the rigid plane: its row carries the friction of the plane's share of
    /// that end's support ([`anchor_shares`]).
    pub anchor: bool,
    /// The element's `h / EA` (m/N) on an extensible rod, else zero: the
    /// plane's friction at a node stretches the element as a point force
    /// does (`friction::Stretch`).
    pub compliance: f64,
    /// On a soil plane with friction, the tributary lengths (m) of node a
    /// and node b whose friction the rows carry, 0 for a node whose
    /// friction another element carries
    /// ([`crate::model::Model::contact_tributary`]).
    pub tributary: [f64; 2],
}

impl RowConstants {
    /// Element slot `e`'s constants in `model` at load factor `lambda`
    /// with smoothing `mu` (N): the one place they are read from the model.
    pub(crate) fn of(model: &crate::model::Model, e: usize, lambda: f64, mu: f64) -> RowConstants {
        RowConstants {
            lambda,
            c: model.contact_constant(),
            mu,
            guards_b: model.contact_guards_b(),
            length: model.rod.element_length(e),
            anchor: model.contact_anchor(e),
            compliance: model.contact_compliance(e),
            tributary: model.contact_tributary(e),
        }
    }
}

/// The complementarity function of the contact row and its two partial
/// derivatives, `(phi, dphi/da, dphi/db)`, for `a = c g` and `b = P` (N):
/// with `mu = 0` exactly `min(a, b)` and its generalised derivative (the
/// `a` branch where `a < b`, the `b` branch else, as [`active_force`]); with
/// `mu > 0` the smoothed `(a + b - sqrt((a - b)² + 4 mu²)) / 2` of
/// Chen-Harker-Kanzow-Smale, zero exactly where `a > 0`, `b > 0` and
/// `a b = mu²`. The load path uses `mu > 0` strictly inside it and `mu = 0`
/// at its ends ([`smoothing_at`]).
pub fn complementarity(a: f64, b: f64, mu: f64) -> (f64, f64, f64) {
    if mu > 0.0 {
        let s = ((a - b) * (a - b) + 4.0 * mu * mu).sqrt();
        let t = (a - b) / s;
        (0.5 * (a + b - s), 0.5 * (1.0 - t), 0.5 * (1.0 + t))
    } else if a < b {
        (a, 1.0, 0.0)
    } else {
        (b, 0.0, 1.0)
    }
}

/// The default smoothing of the complementarity rows along a load path, as a
/// fraction of the model's force scale ([`smoothing_at`]).
pub const SMOOTHING_FACTOR: f64 = 1e-2;

/// The smoothing `mu` (N) of the complementarity rows at load factor
/// `lambda` on a load path whose largest smoothing is `mu0` (N):
/// `4 mu0 lambda (1 - lambda)`, zero at the start (whose state is exact)
/// and at full load and beyond, where the rows are the rigid contact's
/// exactly. Inside the path the smoothed rows are smooth, so that the
/// continuation meets touchdown and lift-off as smooth changes, not as
/// switches of branch.
pub fn smoothing_at(mu0: f64, lambda: f64) -> f64 {
    if (0.0..1.0).contains(&lambda) {
        4.0 * mu0 * lambda * (1.0 - lambda)
    } else {
        0.0
    }
}

/// Each element's friction shares on the rigid plane or grid ([`Shares`]):
/// where the slack regime applies (`docs/contact.md`, "The slack regime") the
/// contact force (N) its guarded node's friction is mobilised on and that of
/// the surface's share of an end beside it, at full load; default (both
/// `None`, the friction on the whole contact force) elsewhere, and on every
/// element off a rigid plane or grid with friction.
pub fn friction_shares(
    model: &crate::model::Model,
    x: &[f64],
    set: &dyn crate::kernel::KernelSet,
) -> Vec<Shares> {
    use crate::layout::{ELEMENT_INPUTS, NODE_UNKNOWNS};
    let layout = model.layout;
    let mut out = vec![Shares::default(); layout.elements];
    let Some(surface @ (Surface::Plane(_) | Surface::Grid(_))) = model.seabed.as_ref() else {
        return out;
    };
    if surface.seabed_friction().is_none() || surface.stiffness().is_some() {
        return out;
    }
    let xe = |e: usize| {
        let o = layout.node_offset(e);
        <&[f64; ELEMENT_INPUTS]>::try_from(x.get(o..o + ELEMENT_INPUTS)?).ok()
    };
    // Every term block's rows of an element first (as [`element_forces`]).
    let mut rows = vec![[0.0; NODE_UNKNOWNS]; layout.elements];
    for (b, block) in model.blocks.iter().enumerate() {
        let kernel = set.element(block.term);
        for (i, &e) in block.elements.iter().enumerate() {
            if !model.has_contact(e) {
                continue;
            }
            let Some(xl) = xe(e) else { continue };
            let mut buffer = [0.0; crate::kernel::MAX_ELEMENT_PARAMS];
            let params = model.element_params_at(b, i, 1.0, xl, &mut buffer);
            (kernel.residual)(xl, params, &mut rows[e]);
        }
    }
    for (e, rl) in rows.iter_mut().enumerate() {
        if !model.has_contact(e) {
            continue;
        }
        let Some(xl) = xe(e) else { continue };
        let rows = RowConstants::of(model, e, 1.0, 0.0);
        match surface {
            Surface::Plane(seabed) => plane_rows(seabed, &rows, xl, rl, None, Some(&mut out[e])),
            Surface::Grid(grid) => grid_rows(grid, &rows, xl, rl, None, Some(&mut out[e])),
            Surface::Hole(_) => None,
        };
    }
    out
}

/// The contact force on each element slot at state `x` (N, along the
/// plane's normal; 0 where the element is off the seabed or has no contact
/// row, every entry 0 without a seabed): on the rigid plane `-n · R0` on the
/// active branch of the element's complementarity row, with `R0` the sum of
/// its terms' force rows evaluated by their kernels at full load, as the
/// assembly sums them; on soil the force the soil's law puts on the element,
/// `k (h/2) (max(0, -g_a) + max(0, -g_b))` (`soil_rows`).
pub fn element_forces(
    model: &crate::model::Model,
    x: &[f64],
    set: &dyn crate::kernel::KernelSet,
) -> Vec<f64> {
    use crate::layout::{ELEMENT_INPUTS, NODE_UNKNOWNS};
    let layout = model.layout;
    let mut out = vec![0.0; layout.elements];
    let Some(seabed) = model.seabed.as_ref() else {
        return out;
    };
    let mut rows = vec![[0.0; NODE_UNKNOWNS]; layout.elements];
    let xe = |e: usize| {
        let o = layout.node_offset(e);
        <&[f64; ELEMENT_INPUTS]>::try_from(x.get(o..o + ELEMENT_INPUTS)?).ok()
    };
    for (b, block) in model.blocks.iter().enumerate() {
        let kernel = set.element(block.term);
        for (i, &e) in block.elements.iter().enumerate() {
            if !model.has_contact(e) {
                continue;
            }
            let Some(xl) = xe(e) else { continue };
            let mut buffer = [0.0; crate::kernel::MAX_ELEMENT_PARAMS];
            let params = model.element_params_at(b, i, 1.0, xl, &mut buffer);
            (kernel.residual)(xl, params, &mut rows[e]);
        }
    }
    for (e, rl) in rows.iter_mut().enumerate() {
        if !model.has_contact(e) {
            continue;
        }
        let Some(xl) = xe(e) else { continue };
        let rows = RowConstants::of(model, e, 1.0, 0.0);
        out[e] = transform_rows(seabed, &rows, xl, rl, None).unwrap_or(0.0);
    }
    out
}

/// On a soil seabed ([`Seabed::with_stiffness`],
/// [`Bathymetry::with_stiffness`]), the force at each node (N, along the
/// surface's normal at the node: `k` times its tributary length, half of each element beside
/// it, times its penetration `max(0, -g)`, as `soil_rows` applies it) and
/// per length (N/m, `k max(0, -g)`); `None` without a seabed or on the rigid
/// plane.
pub fn soil_node_forces(model: &crate::model::Model, x: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
    let seabed = model.seabed.as_ref()?;
    let k = seabed.stiffness()?;
    let layout = model.layout;
    let nodes = layout.elements + 1;
    let (mut force, mut per_length) = (vec![0.0; nodes], vec![0.0; nodes]);
    for e in (0..layout.elements).filter(|&e| model.has_contact(e)) {
        for i in [e, e + 1] {
            let o = layout.node_offset(i);
            let Some(r) = x.get(o..o + 3) else { continue };
            let depth = (-seabed.gap([r[0], r[1], r[2]])).max(0.0);
            force[i] += k * 0.5 * model.rod.element_length(e) * depth;
            per_length[i] = k * depth;
        }
    }
    Some((force, per_length))
}

/// Where and how hard a solved state rests on the seabed.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// The contact force of each element slot's row (N, along the normal),
    /// acting at the node the row guards ([`crate::model::Model::contact_node`]);
    /// on soil the soil's force on the element, half its length at each node.
    pub element_force: Vec<f64>,
    /// The contact force at each node (N, along the normal; on soil
    /// [`soil_node_forces`]). At the node no row guards, 0, or on the rigid
    /// plane the plane's share of that end's support where the end is
    /// prescribed along the normal ([`anchor_shares`]).
    pub node_force: Vec<f64>,
    /// The contact force per length at each node (N/m): the force at each
    /// guarded node over the length of the element whose row guards it,
    /// averaged over the node and its guarded neighbours with weights 1/4,
    /// 1/2, 1/4 (renormalised where a neighbour is missing); 0 at a node no
    /// row guards. The average removes the box scheme's alternating mode in a
    /// grounded run (nodal forces `w h (1 ± e)`, `docs/contact.md`) and is
    /// exact for a force per length linear in `s`; [`Summary::node_force`]
    /// is the nodal force itself. On soil, `k max(0, -g)` at every node
    /// ([`soil_node_forces`]).
    pub node_per_length: Vec<f64>,
    /// Each node rests on the seabed: it carries a contact force, or it is
    /// on the plane (gap at most [`ON_PLANE`] times the rod's length) between
    /// two nodes that do (the box scheme may share a grounded run's weight
    /// between every other node, `docs/contact.md`), or it is an end node no
    /// row guards, on the plane.
    pub grounded: Vec<bool>,
    /// The friction the surface puts on each node, where it has friction
    /// ([`Surface::has_friction`]); `None` frictionless.
    pub friction: Option<NodeFriction>,
    /// The length of the elements whose two nodes are grounded (m).
    pub laid_length: f64,
    /// Each node where a grounded run meets a suspended part: its arc
    /// length `s` (m) and position (m), P0 first.
    pub touchdown: Vec<(f64, [f64; 3])>,
}

/// The friction at each node of a solved state ([`Summary::friction`]), as
/// a signed axial value and, on a plane with lateral friction, a signed
/// lateral one. On a plane the axial value is the friction force's
/// ([`Surface::friction_force`]) component along `t`, the guarded element's
/// chord `rb - ra` on the plane (positive toward increasing `s`, negative
/// toward P0), and the lateral value its component along `m = n × t` (the
/// rod's left, [`Slip`]); in a hole, whose friction is along the path's
/// tangent, the axial value is the force's magnitude, signed positive where
/// it points toward increasing `s` (its component along the chord is
/// positive). Without lateral friction the friction is along the rod, so
/// the axial value is the force. 0 at a node no row guards or not pressed.
#[derive(Clone, Debug, PartialEq)]
pub struct NodeFriction {
    /// The axial friction force at each node (N).
    pub force: Vec<f64>,
    /// The axial friction force per length at each node (N/m): averaged as
    /// [`Summary::node_per_length`] is (weights 1/4, 1/2, 1/4 over the
    /// guarded neighbours), so that it is `k_a` times the contact force per
    /// length ([`SeabedFriction::per_newton`]; the axial coefficient with
    /// the friction's sign where the slip is along the rod).
    pub per_length: Vec<f64>,
    /// The lateral friction, on a plane whose friction has a component
    /// across the rod ([`SeabedFriction::is_lateral`]); `None` otherwise.
    pub lateral: Option<LateralFriction>,
}

/// The friction across the rod at each node ([`NodeFriction::lateral`]):
/// the friction force's component along `m = n × t` (positive toward the
/// rod's left, seen from above the plane looking toward increasing `s`).
#[derive(Clone, Debug, PartialEq)]
pub struct LateralFriction {
    /// The lateral friction force at each node (N).
    pub force: Vec<f64>,
    /// The lateral friction force per length at each node (N/m), averaged
    /// as [`NodeFriction::per_length`] is.
    pub per_length: Vec<f64>,
}

/// Each guarded node's value over its guarded neighbours with weights 1/4,
/// 1/2, 1/4 (renormalised where a neighbour is missing); 0 elsewhere.
fn neighbour_average(raw: &[f64], guarded: &[bool]) -> Vec<f64> {
    let nodes = raw.len();
    let mut out = vec![0.0; nodes];
    for i in (0..nodes).filter(|&i| guarded[i]) {
        let (mut sum, mut weight) = (2.0 * raw[i], 2.0);
        for j in [i.wrapping_sub(1), i + 1] {
            if j < nodes && guarded[j] {
                sum += raw[j];
                weight += 1.0;
            }
        }
        out[i] = sum / weight;
    }
    out
}

/// The gap (relative to the rod's length) under which a node counts as on
/// the plane in [`Summary::grounded`].
pub const ON_PLANE: f64 = 1e-9;

impl Summary {
    /// The summary of state `x` of `model` (all zero without a seabed).
    pub fn of(
        model: &crate::model::Model,
        x: &[f64],
        set: &dyn crate::kernel::KernelSet,
    ) -> Summary {
        let layout = model.layout;
        let rod = &model.rod;
        let element_force = element_forces(model, x, set);
        let shares = friction_shares(model, x, set);
        let ne = layout.elements;
        let nodes = ne + 1;
        let mut node_force = vec![0.0; nodes];
        let mut node_per_length = vec![0.0; nodes];
        let mut guarded = vec![false; nodes];
        let mut raw = vec![0.0; nodes];
        let soil = soil_node_forces(model, x);
        if let (Some((forces, per_length)), Some(_)) = (&soil, &model.seabed) {
            node_force.clone_from(forces);
            node_per_length.clone_from(per_length);
        }
        let position = |i: usize| {
            let o = layout.node_offset(i);
            [x[o], x[o + 1], x[o + 2]]
        };
        // The rigid rows' friction (on soil, `soil_friction_forces` below).
        let has_friction = model.surface().is_some_and(|s| s.has_friction());
        let surface = model.surface().filter(|_| soil.is_none() && has_friction);
        let chord = |e: usize| {
            let (ra, rb) = (position(e), position(e + 1));
            [rb[0] - ra[0], rb[1] - ra[1], rb[2] - ra[2]]
        };
        // A friction force's axial and lateral values at a node of element
        // `e` (`NodeFriction`): on a plane its components along the chord's
        // direction `t` on the plane and along `n × t`; in a hole its size,
        // positive along the chord (toward increasing s).
        let on_seabed = model
            .surface()
            .filter(|s| matches!(s, Surface::Plane(_) | Surface::Grid(_)));
        let components = |f: [f64; 3], e: usize, i: usize| match on_seabed {
            Some(seabed) => {
                let n = seabed.normal_at(position(i));
                friction::in_plane(n, chord(e)).map_or((0.0, 0.0), |(t, _)| {
                    (crate::vec3::dot(f, t), crate::vec3::dot(f, cross(n, t)))
                })
            }
            None if crate::vec3::dot(f, chord(e)) < 0.0 => (-norm(f), 0.0),
            None => (norm(f), 0.0),
        };
        let mut friction = vec![0.0; nodes];
        let mut raw_friction = vec![0.0; nodes];
        let mut lateral = vec![0.0; nodes];
        let mut raw_lateral = vec![0.0; nodes];
        for e in (0..ne).filter(|&e| soil.is_none() && model.has_contact(e)) {
            let i = model.contact_node(e);
            node_force[i] = element_force[e];
            raw[i] = element_force[e] / rod.element_length(e);
            guarded[i] = true;
            if let Some(surface) = surface
                && element_force[e] != 0.0
            {
                // The slack regime's share where it applies.
                let g = shares[e].guarded.unwrap_or(element_force[e]);
                let f = surface.friction_force(position(i), chord(e), g);
                (friction[i], lateral[i]) = components(f, e, i);
                raw_friction[i] = friction[i] / rod.element_length(e);
                raw_lateral[i] = lateral[i] / rod.element_length(e);
            }
        }
        if soil.is_none() {
            node_per_length = neighbour_average(&raw, &guarded);
        }
        let mut friction_per_length = neighbour_average(&raw_friction, &guarded);
        let mut lateral_per_length = neighbour_average(&raw_lateral, &guarded);
        // On soil each node's friction over its tributary length, as its
        // force per length is its force over that length.
        for (i, carried) in soil_friction_forces(model, x)
            .into_iter()
            .flatten()
            .enumerate()
        {
            let Some(CarriedFriction {
                element: e,
                force: f,
            }) = carried
            else {
                continue;
            };
            (friction[i], lateral[i]) = components(f, e, i);
            let h = model.contact_tributary(e)[i - e];
            if h > 0.0 {
                friction_per_length[i] = friction[i] / h;
                lateral_per_length[i] = lateral[i] / h;
            }
        }
        // The plane's share of an end's support (`anchor_shares`), over the
        // end node's half element, with the friction it mobilises (the
        // seabed's force on the node less its normal part).
        for (i, p, force) in anchor_shares(model, x) {
            let e = if i == 0 { 0 } else { i - 1 };
            let half = 0.5 * rod.element_length(e);
            node_force[i] = p;
            node_per_length[i] = p / half;
            if let Some(surface) = surface {
                let n = surface.normal_at(position(i));
                let mut f = [0, 1, 2].map(|k| force[k] - p * n[k]);
                if let Some(g) = shares[e].anchor {
                    let slack = surface.friction_force(position(i), chord(e), p - g);
                    f = [0, 1, 2].map(|k| f[k] - slack[k]);
                }
                (friction[i], lateral[i]) = components(f, e, i);
                friction_per_length[i] = friction[i] / half;
                lateral_per_length[i] = lateral[i] / half;
            }
        }
        let is_lateral = model
            .surface()
            .and_then(|s| s.seabed_friction())
            .is_some_and(|f| f.is_lateral());
        let friction = has_friction.then(|| NodeFriction {
            per_length: friction_per_length,
            force: friction,
            lateral: is_lateral.then_some(LateralFriction {
                force: lateral,
                per_length: lateral_per_length,
            }),
        });
        let on_plane = |i: usize| match &model.seabed {
            Some(sb) => {
                let o = layout.node_offset(i);
                sb.gap([x[o], x[o + 1], x[o + 2]]) <= ON_PLANE * rod.length()
            }
            None => false,
        };
        let pressed: Vec<bool> = node_force.iter().map(|&p| p > 0.0).collect();
        let grounded: Vec<bool> = (0..nodes)
            .map(|i| {
                model.seabed.is_some()
                    && (pressed[i]
                        || (on_plane(i)
                            && if guarded[i] {
                                i > 0 && i + 1 < nodes && pressed[i - 1] && pressed[i + 1]
                            } else {
                                i == 0 || i + 1 == nodes
                            }))
            })
            .collect();
        let mut laid_length = 0.0;
        let mut touchdown = Vec::new();
        let s = rod.node_s();
        for e in 0..ne {
            if grounded[e] && grounded[e + 1] {
                laid_length += rod.element_length(e);
            }
        }
        // The grounded node of each pair of neighbours that differ.
        for i in 1..nodes {
            if grounded[i] != grounded[i - 1] {
                let k = if grounded[i] { i } else { i - 1 };
                let o = layout.node_offset(k);
                touchdown.push((s[k], [x[o], x[o + 1], x[o + 2]]));
            }
        }
        Summary {
            element_force,
            node_force,
            node_per_length,
            grounded,
            friction,
            laid_length,
            touchdown,
        }
    }

    /// The total contact force (N): the nodal forces', the plane's share of
    /// an end's support ([`anchor_shares`]) included.
    pub fn total(&self) -> f64 {
        self.node_force.iter().sum()
    }

    /// The sum of the nodal friction forces (N, each signed as
    /// [`NodeFriction`]: positive toward increasing `s`); `None`
    /// frictionless.
    pub fn total_friction(&self) -> Option<f64> {
        self.friction.as_ref().map(|f| f.force.iter().sum())
    }

    /// The sum of the nodal lateral friction forces (N, each positive
    /// toward the rod's left, [`LateralFriction`]); `None` without lateral
    /// friction.
    pub fn total_lateral_friction(&self) -> Option<f64> {
        self.friction
            .as_ref()
            .and_then(|f| f.lateral.as_ref())
            .map(|l| l.force.iter().sum())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Unsmoothed, the function is `min(a, b)` and its branch's derivative;
    /// smoothed, it vanishes exactly where `a, b > 0` and `a b = mu²`, and
    /// its partial derivatives are its central differences.
    #[test]
    fn the_complementarity_function_is_min_and_its_smoothing() {
        for (a, b) in [(1.0, 2.0), (3.0, -1.0), (-2.0, -0.5), (0.5, 0.5)] {
            let (phi, da, db) = complementarity(a, b, 0.0);
            assert_eq!(phi, f64::min(a, b));
            assert_eq!((da, db), if a < b { (1.0, 0.0) } else { (0.0, 1.0) });
        }
        let mu = 0.3;
        for a in [0.05, 0.3, 2.0] {
            let b = mu * mu / a;
            assert!(complementarity(a, b, mu).0.abs() < 1e-15, "{a} {b}");
        }
        for (a, b) in [(1.0, 2.0), (3.0, -1.0), (-2.0, -0.5), (0.5, 0.5)] {
            let (_, da, db) = complementarity(a, b, mu);
            let h = 1e-6;
            let fa =
                (complementarity(a + h, b, mu).0 - complementarity(a - h, b, mu).0) / (2.0 * h);
            let fb =
                (complementarity(a, b + h, mu).0 - complementarity(a, b - h, mu).0) / (2.0 * h);
            assert!((fa - da).abs() < 1e-8 && (fb - db).abs() < 1e-8, "{a} {b}");
        }
        assert_eq!(smoothing_at(2.0, 0.0), 0.0);
        assert_eq!(smoothing_at(2.0, 1.0), 0.0);
        assert_eq!(smoothing_at(2.0, 0.5), 2.0);
    }

    /// With friction the plane's rows' stored Jacobian is the central
    /// difference of their residual, on the horizontal and a sloped plane,
    /// each slide, on the gap branch and the balance branch, unsmoothed and
    /// smoothed. The element's rows without contact are a made-up affine
    /// function of its inputs (its raw Jacobian the matrix), so that the
    /// check is the rows' own; and the friction's derivative through the
    /// chord's direction is not lost in it (without it the difference is
    /// more than the tolerance). The element is extensible (`h / EA = 0.3`),
    /// so the friction's stretch of the position rows (`friction::Stretch`)
    /// is checked too.
    #[test]
    fn the_plane_rows_with_friction_have_their_derivative_as_jacobian() {
        use crate::layout::{ELEMENT_INPUTS as W, NODE_UNKNOWNS as N};
        let a: Vec<f64> = (0..N * W)
            .map(|i| ((i * 7919 % 1013) as f64 / 1013.0 - 0.5) * 3.0)
            .collect();
        let b: Vec<f64> = (0..N).map(|i| (i as f64 * 0.37).sin() * 2.0).collect();
        let rows_of = |xl: &[f64; W]| {
            let mut r = [0.0; N];
            for i in 0..N {
                r[i] = b[i] + (0..W).map(|j| a[i * W + j] * xl[j]).sum::<f64>();
            }
            r
        };
        let mut base = [0.0; W];
        for (j, v) in base.iter_mut().enumerate() {
            *v = (j as f64 * 0.61).cos() * 0.3;
        }
        // Node a at (0, 0, 0.2), node b about 1 m along x.
        base[0..3].copy_from_slice(&[0.0, 0.0, 0.2]);
        let mut worst_without_chord = 0.0f64;
        for normal in [[0.0, 0.0, 1.0], [0.1, -0.05, 1.0]] {
            for slide in Slide::ALL {
                for (zb, mu) in [(-0.01, 0.0), (0.5, 0.0), (-0.01, 0.2), (0.5, 0.2)] {
                    let mut xl = base;
                    xl[N..N + 3].copy_from_slice(&[1.0, 0.2, zb]);
                    let seabed = Seabed::plane(0.0, normal)
                        .unwrap()
                        .with_friction(0.4, slide)
                        .unwrap();
                    let surface = Surface::Plane(seabed);
                    let rows = RowConstants {
                        lambda: 1.0,
                        c: 1.0,
                        mu,
                        guards_b: true,
                        length: 1.0,
                        anchor: false,
                        compliance: 0.3,
                        tributary: [0.0; 2],
                    };
                    // R0 shifted along n by a constant so that P = -n · R0
                    // is 3 N at the base state.
                    let n = seabed.normal();
                    let r0 = rows_of(&xl);
                    let shift = -3.0 - dot(n, [r0[8], r0[9], r0[10]]);
                    let eval = |x: &[f64; W], raw: Option<&mut [f64]>| {
                        let mut r = rows_of(x);
                        for k in 0..3 {
                            r[8 + k] += shift * n[k];
                        }
                        transform_rows(&surface, &rows, x, &mut r, raw);
                        r
                    };
                    let mut raw = a.clone();
                    eval(&xl, Some(&mut raw));
                    let h = 1e-6;
                    let mut worst = 0.0f64;
                    for j in 0..W {
                        let (mut xp, mut xm) = (xl, xl);
                        xp[j] += h;
                        xm[j] -= h;
                        let (rp, rm) = (eval(&xp, None), eval(&xm, None));
                        for i in 0..N {
                            let fd = (rp[i] - rm[i]) / (2.0 * h);
                            worst = worst.max((fd - raw[i * W + j]).abs());
                        }
                    }
                    assert!(
                        worst < 1e-6,
                        "normal {normal:?} {slide:?} zb {zb} mu {mu}: off by {worst}"
                    );
                    // The chord's part of the derivative is there to be checked:
                    // rows 8 and 9 move with node b's x and y through t.
                    let (mut xp, mut xm) = (xl, xl);
                    xp[N + 1] += h;
                    xm[N + 1] -= h;
                    let frictionless = Surface::Plane(Seabed::plane(0.0, normal).unwrap());
                    let plain = |x: &[f64; W]| {
                        let mut r = rows_of(x);
                        for k in 0..3 {
                            r[8 + k] += shift * n[k];
                        }
                        transform_rows(&frictionless, &rows, x, &mut r, None);
                        r
                    };
                    let with = (eval(&xp, None)[8] - eval(&xm, None)[8]) / (2.0 * h);
                    let without = (plain(&xp)[8] - plain(&xm)[8]) / (2.0 * h);
                    worst_without_chord = worst_without_chord.max((with - without).abs());
                }
            }
        }
        assert!(worst_without_chord > 1e-3, "{worst_without_chord}");
    }

    /// The soil plane's rows with friction (`soil_rows`, `soil_friction`)
    /// have their central differences as Jacobian: both nodes in the soil
    /// or one above it, sliding toward PL (the friction of node b carried,
    /// its far side's tension read from its nodal force: the slack regime's
    /// `min(P, max(0, T / mu))` on either branch, `T` below and above `mu P`)
    /// and toward P0 (node a), a lateral and an oblique slip (fully
    /// mobilised), each with
    /// both nodes' friction carried (an element at an end) and with one,
    /// exact and smoothed, on the horizontal and a sloped plane, the element
    /// extensible (`h / EA = 0.3`). The friction is there to be checked: the
    /// force rows differ from the frictionless soil's by more than 0.1 N where
    /// a carried node is in the soil, and not at all (exact rows) where the
    /// only carried node is above it.
    #[test]
    fn the_soil_rows_with_friction_have_their_derivative_as_jacobian() {
        use crate::layout::{ELEMENT_INPUTS as W, NODE_UNKNOWNS as N};
        let mut base = [0.0; W];
        for (j, v) in base.iter_mut().enumerate() {
            *v = (j as f64 * 0.61).cos() * 0.3;
        }
        let mut checked = 0;
        for normal in [[0.0, 0.0, 1.0], [0.1, -0.05, 1.0]] {
            let oblique = Slip::new(-1.0, 1.0).unwrap();
            for (slip, axial, lateral) in [
                (Slip::TOWARD_PL, 0.4, 0.0),
                (Slip::TOWARD_P0, 0.4, 0.0),
                (Slip::LEFT, 0.0, 0.3),
                (oblique, 0.4, 0.3),
            ] {
                for (za, zb) in [(-0.02, -0.01), (-0.02, 0.3)] {
                    // The far side's force along the chord: the tension
                    // `T / mu` below `P` (slack) and above it (mobilised).
                    for tension in [0.5, 40.0] {
                        for (tributary, mu) in
                            [([0.5, 1.0], 0.0), ([0.0, 1.0], 0.0), ([0.5, 1.0], 0.2)]
                        {
                            let tributary = if slip == Slip::TOWARD_P0 {
                                [tributary[1], tributary[0]]
                            } else {
                                tributary
                            };
                            let mut xl = base;
                            xl[0..3].copy_from_slice(&[0.0, 0.0, za]);
                            xl[N..N + 3].copy_from_slice(&[1.0, 0.2, zb]);
                            // The nodal forces along the chord's direction:
                            // the far side's tension `t · n` at node b toward
                            // PL, at node a toward P0.
                            for o in [0, N] {
                                xl[o + 11] = tension;
                                xl[o + 12] = 0.1 * tension;
                            }
                            let plane = Seabed::plane(0.0, normal)
                                .unwrap()
                                .with_stiffness(100.0)
                                .unwrap();
                            let seabed = plane
                                .with_anisotropic_friction(axial, lateral, slip)
                                .unwrap();
                            let rows = RowConstants {
                                lambda: 1.0,
                                c: 1.0,
                                mu,
                                guards_b: true,
                                length: 1.0,
                                anchor: false,
                                compliance: 0.3,
                                tributary,
                            };
                            let eval =
                                |x: &[f64; W], surface: &Surface, raw: Option<&mut [f64]>| {
                                    let mut r = [0.0; N];
                                    transform_rows(surface, &rows, x, &mut r, raw);
                                    r
                                };
                            let surface = Surface::Plane(seabed);
                            let mut raw = vec![0.0; N * W];
                            eval(&xl, &surface, Some(&mut raw));
                            let h = 1e-6;
                            let mut worst = 0.0f64;
                            for j in 0..W {
                                let (mut xp, mut xm) = (xl, xl);
                                xp[j] += h;
                                xm[j] -= h;
                                let (rp, rm) =
                                    (eval(&xp, &surface, None), eval(&xm, &surface, None));
                                for i in 0..N {
                                    let fd = (rp[i] - rm[i]) / (2.0 * h);
                                    worst = worst.max((fd - raw[i * W + j]).abs());
                                }
                            }
                            assert!(
                                worst < 1e-6,
                                "normal {normal:?} {slip:?} z {za} {zb} T {tension} {tributary:?} \
                                 mu {mu}: off by {worst}"
                            );
                            let without = eval(&xl, &Surface::Plane(plane), None);
                            let with = eval(&xl, &surface, None);
                            let moved = (8..11)
                                .map(|i| (with[i] - without[i]).abs())
                                .fold(0.0, f64::max);
                            // A carried node in the soil.
                            let gaps = [0, N].map(|o| plane.gap([xl[o], xl[o + 1], xl[o + 2]]));
                            if (0..2).any(|i| tributary[i] > 0.0 && gaps[i] < 0.0) {
                                assert!(moved > 0.1, "{slip:?} {tributary:?}: friction {moved}");
                            } else if mu == 0.0 {
                                assert_eq!(moved, 0.0, "{slip:?}: friction above the soil");
                            }
                            checked += 1;
                        }
                    }
                }
            }
        }
        assert_eq!(checked, 2 * 4 * 2 * 2 * 3);
    }

    /// The rows of the element beside an anchor on the plane
    /// (`RowConstants::anchor`): the end node's share `P = max(0, Z)` of its
    /// support mobilises the friction `k P t` at the end node, and the stored
    /// Jacobian is the central difference of the residual, with the end
    /// node at node a (rows guarding b) and at node b, pushed (`Z > 0`) and
    /// held down (`Z < 0`, no friction), on the horizontal and a sloped
    /// plane. The rows differ from the same element's without the anchor by
    /// `k P t` in the tangential rows exactly where `Z > 0` and the end
    /// node is on the plane. The element is extensible (`h / EA = 0.3`): the
    /// stretch of the share's friction (`friction::Stretch`) is in the rows
    /// and their Jacobian.
    #[test]
    fn the_anchor_rows_carry_the_friction_of_the_planes_share() {
        use crate::layout::{ELEMENT_INPUTS as W, NODE_UNKNOWNS as N};
        let a: Vec<f64> = (0..N * W)
            .map(|i| ((i * 6151 % 1009) as f64 / 1009.0 - 0.5) * 3.0)
            .collect();
        let rows_of = |xl: &[f64; W]| {
            let mut r = [0.0; N];
            for i in 0..N {
                r[i] = (i as f64 * 0.29).cos() + (0..W).map(|j| a[i * W + j] * xl[j]).sum::<f64>();
            }
            r
        };
        for normal in [[0.0, 0.0, 1.0], [0.1, -0.05, 1.0]] {
            let seabed = Seabed::plane(0.0, normal)
                .unwrap()
                .with_friction(0.4, Slide::TowardPl)
                .unwrap();
            let n = seabed.normal();
            let (t1, _) = seabed.tangents();
            let surface = Surface::Plane(seabed);
            for guards_b in [true, false] {
                for z in [2.5, -1.5] {
                    let mut xl = [0.0; W];
                    for (j, v) in xl.iter_mut().enumerate() {
                        *v = (j as f64 * 0.61).cos() * 0.3;
                    }
                    // The end node just below the plane (so that the central
                    // difference does not take it off), the guarded one 0.1 m
                    // above, about 1 m along x.
                    let (end, other) = if guards_b { (0, N) } else { (N, 0) };
                    let on = [0.3, -0.2, 0.0];
                    let h = seabed.height_at(on[0], on[1]) - 1e-4;
                    xl[end..end + 3].copy_from_slice(&[on[0], on[1], h]);
                    let off = [on[0] + if guards_b { 1.0 } else { -1.0 }, on[1] + 0.2, 0.0];
                    let ho = seabed.height_at(off[0], off[1]) + 0.1;
                    xl[other..other + 3].copy_from_slice(&[off[0], off[1], ho]);
                    // The end node's internal force with `Z = z` along n.
                    let zsign = if guards_b { -1.0 } else { 1.0 };
                    let nf = [0.4, -0.7, 0.9];
                    let along = dot(n, nf);
                    for k in 0..3 {
                        xl[end + 11 + k] = nf[k] + (zsign * z - along) * n[k];
                    }
                    let constants = |anchor| RowConstants {
                        lambda: 1.0,
                        c: 1.0,
                        mu: 0.0,
                        guards_b,
                        length: 1.0,
                        anchor,
                        compliance: 0.3,
                        tributary: [0.0; 2],
                    };
                    let eval = |x: &[f64; W], anchor: bool, raw: Option<&mut [f64]>| {
                        let mut r = rows_of(x);
                        transform_rows(&surface, &constants(anchor), x, &mut r, raw);
                        r
                    };
                    let mut raw = a.clone();
                    eval(&xl, true, Some(&mut raw));
                    let worst = central_difference_gap(&xl, &raw, |x| eval(x, true, None));
                    assert!(
                        worst < 1e-6,
                        "normal {normal:?} guards_b {guards_b} Z {z}: off by {worst}"
                    );
                    let chord = [xl[N] - xl[0], xl[N + 1] - xl[1], xl[N + 2] - xl[2]];
                    let (t, _) = friction::in_plane(n, chord).unwrap();
                    let expected = -0.4 * z.max(0.0) * dot(t1, t);
                    let with = eval(&xl, true, None)[8] - eval(&xl, false, None)[8];
                    assert!(
                        (with - expected).abs() < 1e-12,
                        "normal {normal:?} guards_b {guards_b} Z {z}: {with} against {expected}"
                    );
                    if z > 0.0 {
                        assert!(expected.abs() > 0.1, "{expected}");
                    }
                }
            }
        }
    }

    /// The largest gap between an element's stored Jacobian `raw` (row-major,
    /// `NODE_UNKNOWNS` × `ELEMENT_INPUTS`) at `xl` and the central
    /// differences (step 1e-6) of its rows `eval`.
    fn central_difference_gap(
        xl: &[f64; crate::layout::ELEMENT_INPUTS],
        raw: &[f64],
        eval: impl Fn(&[f64; crate::layout::ELEMENT_INPUTS]) -> [f64; crate::layout::NODE_UNKNOWNS],
    ) -> f64 {
        use crate::layout::{ELEMENT_INPUTS as W, NODE_UNKNOWNS as N};
        let step = 1e-6;
        let mut worst = 0.0f64;
        for j in 0..W {
            let (mut xp, mut xm) = (*xl, *xl);
            xp[j] += step;
            xm[j] -= step;
            let (rp, rm) = (eval(&xp), eval(&xm));
            for i in 0..N {
                let fd = (rp[i] - rm[i]) / (2.0 * step);
                worst = worst.max((fd - raw[i * W + j]).abs());
            }
        }
        worst
    }

    /// On a twisted bathymetry grid with friction (`grid_rows`), the rows'
    /// stored Jacobian is the central difference of their residual: node b
    /// or node a guarded, sliding toward PL, toward P0 and dragged
    /// obliquely (the coefficients apart), the guarded node below the grid
    /// (the gap branch) and above it, exact and smoothed, its internal force
    /// putting the slack regime's share `g = min(P, max(0, T / mu))` on each
    /// of its three branches, with the grid's share of the end beside the
    /// element (its `Z` pressing and lifting), the element extensible. The
    /// grid turns the normal, and with it the friction's frame, with both
    /// nodes' positions (`friction::Along::node_derivative`): the rows are
    /// off their central differences by about 2e-2 without that part. Every
    /// branch of the shares is reached.
    #[test]
    fn the_grid_rows_with_friction_have_their_derivative_as_jacobian() {
        use crate::layout::{ELEMENT_INPUTS as W, NODE_UNKNOWNS as N};
        let a: Vec<f64> = (0..N * W)
            .map(|i| ((i * 7919 % 1013) as f64 / 1013.0 - 0.5) * 3.0)
            .collect();
        let rows_of = |xl: &[f64; W]| {
            let mut r = [0.0; N];
            for i in 0..N {
                r[i] = (i as f64 * 0.37).sin() * 2.0
                    + (0..W).map(|j| a[i * W + j] * xl[j]).sum::<f64>();
            }
            r
        };
        let xs = vec![-2.0, -0.71, 0.93, 1.77, 3.0];
        let ys = vec![-2.0, -0.43, 0.61, 2.0];
        let z = ys
            .iter()
            .map(|&y| {
                xs.iter()
                    .map(|&x: &f64| 0.1 * x - 0.2 * y + 0.15 * (1.3 * x + 0.7 * y).sin())
                    .collect()
            })
            .collect();
        let grid = Bathymetry::new(xs, ys, z).unwrap();
        let slips = [
            (0.4, 0.0, Slip::TOWARD_PL),
            (0.4, 0.0, Slip::TOWARD_P0),
            (0.3, 0.5, Slip::new(1.0, -1.0).unwrap()),
        ];
        let mut reached = [0usize; 4];
        for guards_b in [true, false] {
            for (axial, lateral, slip) in slips {
                let grid = grid
                    .clone()
                    .with_anisotropic_friction(axial, lateral, slip)
                    .unwrap();
                for (lift, mu, tension, z) in [
                    (-0.01, 0.0, 0.2, 2.5),
                    (-0.01, 0.2, 5.0, 2.5),
                    (-0.01, 0.0, -1.0, -1.5),
                    (0.3, 0.0, 5.0, 2.5),
                    (0.3, 0.2, 0.2, -1.5),
                    (-0.01, 0.0, 5.0, -1.5),
                    (-0.01, 0.2, -1.0, 2.5),
                ] {
                    let mut xl = [0.0; W];
                    for (j, v) in xl.iter_mut().enumerate() {
                        *v = (j as f64 * 0.61).cos() * 0.3;
                    }
                    // The end node just below the grid, the guarded node
                    // `lift` above it, about 1 m along x; no node near a
                    // grid line.
                    let (end, guarded) = if guards_b { (0, N) } else { (N, 0) };
                    let on = [0.3, -0.2];
                    let h = grid.height_at(on[0], on[1]) - 1e-4;
                    xl[end..end + 3].copy_from_slice(&[on[0], on[1], h]);
                    let off = [on[0] + if guards_b { 1.0 } else { -0.8 }, on[1] + 0.2];
                    let ho = grid.height_at(off[0], off[1]) + lift;
                    xl[guarded..guarded + 3].copy_from_slice(&[off[0], off[1], ho]);
                    // The end node's internal force with `Z = z` along its
                    // normal, the guarded node's scaled by `tension`.
                    let ne = grid.normal_at(on[0], on[1]);
                    let zsign = if guards_b { -1.0 } else { 1.0 };
                    let nf = [0.4, -0.7, 0.9];
                    let along = dot(ne, nf);
                    for k in 0..3 {
                        xl[end + 11 + k] = nf[k] + (zsign * z - along) * ne[k];
                        xl[guarded + 11 + k] = tension * [1.0, 0.3, -0.2][k];
                    }
                    let rows = RowConstants {
                        lambda: 1.0,
                        c: 1.0,
                        mu,
                        guards_b,
                        length: 1.0,
                        anchor: true,
                        compliance: 0.3,
                        tributary: [0.0; 2],
                    };
                    // R0 shifted along the guarded node's normal so that
                    // P = -n · R0 is 3 N at the base state.
                    let n = grid.normal_at(off[0], off[1]);
                    let r0 = rows_of(&xl);
                    let shift = -3.0 - dot(n, [r0[8], r0[9], r0[10]]);
                    let eval = |x: &[f64; W], raw: Option<&mut [f64]>, shares| {
                        let mut r = rows_of(x);
                        for k in 0..3 {
                            r[8 + k] += shift * n[k];
                        }
                        grid_rows(&grid, &rows, x, &mut r, raw, shares);
                        r
                    };
                    let mut raw = a.clone();
                    let mut shares = Shares::default();
                    eval(&xl, Some(&mut raw), Some(&mut shares));
                    let worst = central_difference_gap(&xl, &raw, |x| eval(x, None, None));
                    assert!(
                        worst < 1e-6,
                        "guards_b {guards_b} {slip:?} lift {lift} mu {mu} tension {tension} \
                         Z {z}: off by {worst}"
                    );
                    // Which share branch the case is on: the far side's
                    // `T / mu` against the share.
                    let fr = grid.friction().unwrap();
                    let chord = [xl[N] - xl[0], xl[N + 1] - xl[1], xl[N + 2] - xl[2]];
                    let local = grid.local([off[0], off[1], ho], 0.0);
                    let along =
                        friction::Along::turning(&fr, local.normal, local.dnormal, guarded, chord)
                            .unwrap();
                    if let (Some(g), Some(far)) =
                        (shares.guarded, friction::Far::of(&along, guards_b, &xl))
                    {
                        let branch = if far.value <= 0.0 {
                            1
                        } else if g == far.value {
                            2
                        } else {
                            0
                        };
                        assert!(branch != 1 || g == 0.0, "{g}");
                        reached[branch] += 1;
                    }
                    if shares.anchor.is_some_and(|g| g > 0.0) {
                        reached[3] += 1;
                    }
                }
            }
        }
        assert!(reached.iter().all(|&k| k > 0), "{reached:?}");
    }
}

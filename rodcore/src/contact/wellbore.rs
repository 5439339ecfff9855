//! The inside of a hole along a well path: the rod inside it, each node's
//! gap the radial clearance minus its distance from the path
//! (`docs/contact.md`, "Wellbore").
//!
//! The path is a chain of circular arcs (minimum curvature: each section of
//! a survey is one arc, a straight line where its dogleg is zero), extended
//! by straight half-lines beyond its two ends so that every point has a foot
//! on it. The foot `p` of a point `r` is its closest point on the path; on an
//! arc of curvature `κ` and principal normal `N` at the foot, `(r - p) · t =
//! 0` differentiated gives `∂p/∂r = t tᵀ / (1 - κ (r - p) · N)` (`t tᵀ` on a
//! straight piece, zero where the foot is a piece's end held), which is what
//! makes the contact rows' Jacobian exact.
//!
//! The contact row uses the gap `g = (c² - d²) / (2 c)` (m), `c` the radial
//! clearance and `d = |r - p|`: zero exactly where `d = c`, of the sign of
//! `c - d`, and smooth on the path's axis, where `c - d` has a cone point.
//! Its gradient is `∂g/∂r = (p - r) / c`, the vector the reaction acts
//! along: of unit length where the node touches the wall, radial toward the
//! path. [`Wellbore::gap`] reports `c - d` itself.

use super::WellboreError;
use crate::vec3::{cross, dot, norm, sub};
use std::sync::Arc;

/// One section of a well path: a circular arc leaving its upper end along
/// `tangent`, turning towards `normal` by `dogleg` over `length` (inertial
/// axes, Z up).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathArc {
    /// Unit tangent at the upper end, pointing down the hole.
    pub tangent: [f64; 3],
    /// Unit vector normal to `tangent` in the plane of the arc, towards the
    /// lower end's tangent; ignored where `dogleg` is zero.
    pub normal: [f64; 3],
    /// The angle the tangent turns through (rad, in `[0, π)`).
    pub dogleg: f64,
    /// The arc's length (m, positive).
    pub length: f64,
}

/// A piece of the path as the projection uses it.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Piece {
    /// The upper end (m).
    start: [f64; 3],
    /// The arc length of the upper end from the path's top (m).
    s0: f64,
    t0: [f64; 3],
    n: [f64; 3],
    /// Curvature (1/m), 0 on a straight piece.
    kappa: f64,
    dogleg: f64,
    length: f64,
}

impl Piece {
    /// The point and unit tangent at distance `u` along the piece.
    fn at(&self, u: f64) -> ([f64; 3], [f64; 3]) {
        if self.kappa == 0.0 {
            let r = std::array::from_fn(|k| self.start[k] + u * self.t0[k]);
            return (r, self.t0);
        }
        let phi = self.kappa * u;
        let (s, c) = phi.sin_cos();
        let radius = 1.0 / self.kappa;
        let r = std::array::from_fn(|k| {
            self.start[k] + radius * (s * self.t0[k] + (1.0 - c) * self.n[k])
        });
        let t = std::array::from_fn(|k| c * self.t0[k] + s * self.n[k]);
        (r, t)
    }

    /// The distance `u` along the piece of the closest point to `r`, and
    /// whether it is inside the piece (not an end held).
    fn foot(&self, r: [f64; 3]) -> (f64, bool) {
        if self.kappa == 0.0 {
            let u = dot(sub(r, self.start), self.t0);
            let c = u.clamp(0.0, self.length);
            return (c, c == u);
        }
        // The circle's centre, and the angle turned from the upper end to
        // the foot of `r` projected onto the arc's plane.
        let radius = 1.0 / self.kappa;
        let centre: [f64; 3] = std::array::from_fn(|k| self.start[k] + radius * self.n[k]);
        let w = sub(r, centre);
        let phi = dot(w, self.t0).atan2(-dot(w, self.n));
        let c = phi.clamp(0.0, self.dogleg);
        (c / self.kappa, c == phi)
    }
}

/// The foot of a point on the path ([`Wellbore::project`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projection {
    /// The arc length of the foot from the path's top (m; negative above
    /// it, past the path's length below it, on the half-lines).
    pub s: f64,
    /// The foot (m).
    pub point: [f64; 3],
    /// The path's unit tangent at the foot, down the hole.
    pub tangent: [f64; 3],
    /// The distance of the point from the foot (m).
    pub distance: f64,
    /// `∂p/∂r` of the foot: `alpha t tᵀ` (`alpha` = 1 on a straight piece,
    /// `1 / (1 - κ (r - p) · N)` on an arc, 0 at a piece's end held).
    alpha: f64,
    /// `κ N` at the foot (1/m): `dt/ds`, zero on a straight piece.
    bend: [f64; 3],
}

/// How the string slides or turns in the hole, which sets the direction of
/// its fully mobilised friction (`docs/contact.md`, "Friction").
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    /// Sliding down the hole (slacking off, running in): the axial friction
    /// on the string points up the hole.
    TrippingIn,
    /// Sliding up the hole (picking up, pulling out): the axial friction
    /// points down the hole.
    TrippingOut,
    /// Turning about the path's tangent, clockwise seen from above (right
    /// handed about the tangent down the hole), without sliding along it:
    /// a friction torque against the rotation, no axial friction.
    Rotating,
}

impl Motion {
    /// The names of the scene and the outputs: `tripping_in`,
    /// `tripping_out`, `rotating`.
    pub fn name(self) -> &'static str {
        match self {
            Motion::TrippingIn => "tripping_in",
            Motion::TrippingOut => "tripping_out",
            Motion::Rotating => "rotating",
        }
    }
}

/// Coulomb friction between the string and the wall, fully mobilised along
/// a stated motion: at a node pressed by a contact force `Q` (N), an axial
/// friction force `mu_a Q` along the path's tangent against the sliding
/// (acting at the contact point, the pipe's radius from the node toward the
/// wall), or, rotating, a torque `mu_l Q r` about the tangent against the
/// rotation, `r` the pipe's radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Friction {
    /// The axial coefficient `mu_a`.
    pub axial: f64,
    /// The lateral (circumferential) coefficient `mu_l`.
    pub lateral: f64,
    /// The motion that mobilises it.
    pub motion: Motion,
}

/// The row quantities of one node ([`Wellbore::local`]): the smooth gap
/// `g = (c² - d²) / (2 c)`, its gradient, the direction of the reaction
/// (equal to the gradient) and its derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Local {
    /// `g` (m).
    pub gap: f64,
    /// `∂g/∂r`.
    pub dgap: [f64; 3],
    /// `(p - r) / c`: the reaction's direction, unit where `d = c`.
    pub normal: [f64; 3],
    /// `dnormal[q] = ∂normal/∂r_q` (1/m).
    pub dnormal: [[f64; 3]; 3],
    /// The path's unit tangent at the foot.
    pub tangent: [f64; 3],
    /// `dtangent[q] = ∂tangent/∂r_q` (1/m): `alpha κ N t_q`.
    pub dtangent: [[f64; 3]; 3],
    /// The force the contact puts on the node per newton of contact force:
    /// `normal` plus the friction's `-σ mu_a tangent` (`σ` = 1 tripping in,
    /// -1 tripping out, 0 rotating).
    pub direction: [f64; 3],
    /// `ddirection[q] = ∂direction/∂r_q` (1/m).
    pub ddirection: [[f64; 3]; 3],
    /// The moment about the node per newton of contact force (m): the axial
    /// friction's at the contact point, `σ mu_a r (normal × tangent)`, and
    /// rotating, `-mu_l r tangent`.
    pub couple: [f64; 3],
    /// `dcouple[q] = ∂couple/∂r_q`.
    pub dcouple: [[f64; 3]; 3],
}

/// A rigid, frictionless hole of constant diameter along a well path, the
/// rod inside it (`docs/contact.md`, "Wellbore").
#[derive(Clone, Debug, PartialEq)]
pub struct Wellbore {
    pieces: Arc<Vec<Piece>>,
    hole_diameter: f64,
    pipe_diameter: f64,
    complementarity: f64,
    smoothing: f64,
    friction: Option<Friction>,
    /// The radial clearance at load factor 0 on a load path (m, not less
    /// than the clearance): set by `System::anchor_start` so that the start
    /// is inside the hole, which then narrows with the load factor to the
    /// clearance. `None`: the clearance at every load factor.
    pub(crate) start: Option<f64>,
}

impl Wellbore {
    /// The hole of diameter `hole_diameter` (m) along the path leaving `top`
    /// (m, inertial axes) through `arcs` in order, for a pipe of outer
    /// diameter `pipe_diameter` (m): the radial clearance is
    /// `(hole_diameter - pipe_diameter) / 2`. Each arc needs unit vectors
    /// (`normal` normal to `tangent` where it turns), a dogleg in `[0, π)`
    /// and a positive length; consecutive arcs must meet with the same
    /// tangent (minimum curvature's rule), within 1e-9. A bad value is a
    /// [`WellboreError`] naming the field, the value and the rule.
    pub fn new(
        top: [f64; 3],
        arcs: &[PathArc],
        hole_diameter: f64,
        pipe_diameter: f64,
    ) -> Result<Wellbore, WellboreError> {
        let fail = |field: &'static str, value: Vec<f64>, rule: &'static str| {
            Err(WellboreError { field, value, rule })
        };
        if !top.iter().all(|v| v.is_finite()) {
            return fail("top", top.to_vec(), "must be finite (m)");
        }
        if arcs.is_empty() {
            return fail("path", vec![], "needs at least one section");
        }
        if !(pipe_diameter.is_finite() && pipe_diameter > 0.0) {
            return fail(
                "pipe diameter",
                vec![pipe_diameter],
                "must be positive and finite (m)",
            );
        }
        if !(hole_diameter.is_finite() && hole_diameter > pipe_diameter) {
            return fail(
                "hole diameter",
                vec![hole_diameter, pipe_diameter],
                "must be finite and larger than the pipe diameter (m; the value is the hole's \
                 then the pipe's)",
            );
        }
        let mut pieces = Vec::with_capacity(arcs.len());
        let (mut at, mut s0) = (top, 0.0);
        let mut previous: Option<[f64; 3]> = None;
        for a in arcs {
            let unit =
                |v: [f64; 3]| v.iter().all(|c| c.is_finite()) && (norm(v) - 1.0).abs() < 1e-9;
            if !unit(a.tangent) {
                return fail("tangent", a.tangent.to_vec(), "must be a unit vector");
            }
            if !(a.length.is_finite() && a.length > 0.0) {
                return fail("length", vec![a.length], "must be positive and finite (m)");
            }
            if !(a.dogleg.is_finite() && (0.0..std::f64::consts::PI).contains(&a.dogleg)) {
                return fail("dogleg", vec![a.dogleg], "must be in [0, π) (rad)");
            }
            let turns = a.dogleg > 0.0;
            if turns && !(unit(a.normal) && dot(a.normal, a.tangent).abs() < 1e-9) {
                return fail(
                    "normal",
                    a.normal.to_vec(),
                    "must be a unit vector normal to the tangent where the arc turns",
                );
            }
            if let Some(t) = previous
                && norm(sub(t, a.tangent)) > 1e-9
            {
                return fail(
                    "tangent",
                    a.tangent.to_vec(),
                    "must be the previous arc's tangent at its lower end (the path is smooth)",
                );
            }
            let piece = Piece {
                start: at,
                s0,
                t0: a.tangent,
                n: if turns { a.normal } else { [0.0; 3] },
                kappa: if turns { a.dogleg / a.length } else { 0.0 },
                dogleg: a.dogleg,
                length: a.length,
            };
            let (end, t) = piece.at(a.length);
            pieces.push(piece);
            at = end;
            s0 += a.length;
            previous = Some(t);
        }
        Ok(Wellbore {
            pieces: Arc::new(pieces),
            hole_diameter,
            pipe_diameter,
            complementarity: super::COMPLEMENTARITY_FACTOR,
            smoothing: super::SMOOTHING_FACTOR,
            friction: None,
            start: None,
        })
    }

    /// The same hole with Coulomb friction of axial coefficient `axial` and
    /// lateral coefficient `lateral`, fully mobilised along `motion`
    /// ([`Friction`]). Each coefficient must be finite and not negative.
    pub fn with_friction(
        mut self,
        axial: f64,
        lateral: f64,
        motion: Motion,
    ) -> Result<Wellbore, WellboreError> {
        for (field, v) in [("axial friction", axial), ("lateral friction", lateral)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(WellboreError {
                    field,
                    value: vec![v],
                    rule: "must be finite and not negative (a Coulomb coefficient)",
                });
            }
        }
        self.friction = Some(Friction {
            axial,
            lateral,
            motion,
        });
        Ok(self)
    }

    /// The hole's friction, `None` where it is frictionless.
    pub fn friction(&self) -> Option<Friction> {
        self.friction
    }

    /// The same hole with the complementarity factor `factor`, as
    /// [`super::Seabed::with_complementarity_factor`].
    pub fn with_complementarity_factor(mut self, factor: f64) -> Result<Wellbore, WellboreError> {
        self.complementarity = super::check_complementarity(factor).map_err(WellboreError::from)?;
        Ok(self)
    }

    /// The same hole with the smoothing factor `factor`, as
    /// [`super::Seabed::with_smoothing_factor`].
    pub fn with_smoothing_factor(mut self, factor: f64) -> Result<Wellbore, WellboreError> {
        self.smoothing = super::check_smoothing(factor).map_err(WellboreError::from)?;
        Ok(self)
    }

    /// The complementarity factor.
    pub fn complementarity_factor(&self) -> f64 {
        self.complementarity
    }

    /// The smoothing factor.
    pub fn smoothing_factor(&self) -> f64 {
        self.smoothing
    }

    /// The hole's diameter (m).
    pub fn hole_diameter(&self) -> f64 {
        self.hole_diameter
    }

    /// The pipe's outer diameter (m).
    pub fn pipe_diameter(&self) -> f64 {
        self.pipe_diameter
    }

    /// The radial clearance `(hole - pipe) / 2` (m).
    pub fn clearance(&self) -> f64 {
        0.5 * (self.hole_diameter - self.pipe_diameter)
    }

    /// The radial clearance along a load path at load factor `lambda`: from
    /// the start's (`start`) at 0 to [`Wellbore::clearance`] at 1, linearly;
    /// the clearance without a start value and at `lambda >= 1` exactly.
    pub fn clearance_at(&self, lambda: f64) -> f64 {
        let c = self.clearance();
        match self.start {
            Some(c0) if lambda < 1.0 => c0 + lambda * (c - c0),
            _ => c,
        }
    }

    /// The path's length from its top to its last station (m).
    pub fn length(&self) -> f64 {
        self.pieces.last().map_or(0.0, |p| p.s0 + p.length)
    }

    /// The path's point and unit tangent at arc length `s` from its top (m),
    /// on the half-lines beyond its ends.
    pub fn at(&self, s: f64) -> ([f64; 3], [f64; 3]) {
        let first = self.pieces[0];
        if s < 0.0 {
            let r = std::array::from_fn(|k| first.start[k] + s * first.t0[k]);
            return (r, first.t0);
        }
        let i = self.pieces.partition_point(|p| p.s0 <= s).saturating_sub(1);
        let p = self.pieces[i];
        let u = s - p.s0;
        if u <= p.length {
            return p.at(u);
        }
        let (end, t) = p.at(p.length);
        let beyond = u - p.length;
        (std::array::from_fn(|k| end[k] + beyond * t[k]), t)
    }

    /// The curvature of the path at arc length `s` (1/m; zero on the
    /// half-lines).
    pub fn curvature_at(&self, s: f64) -> f64 {
        if s < 0.0 || s > self.length() {
            return 0.0;
        }
        let i = self.pieces.partition_point(|p| p.s0 <= s).saturating_sub(1);
        self.pieces[i].kappa
    }

    /// The foot of `r` on the path: the closest of its feet on each piece
    /// and on the two half-lines.
    pub fn project(&self, r: [f64; 3]) -> Projection {
        let mut best: Option<Projection> = None;
        let mut consider = |s: f64, point: [f64; 3], tangent: [f64; 3], alpha: f64, bend| {
            let distance = norm(sub(r, point));
            if best.is_none_or(|b| distance < b.distance) {
                best = Some(Projection {
                    s,
                    point,
                    tangent,
                    distance,
                    alpha,
                    bend,
                });
            }
        };
        for p in self.pieces.iter() {
            let (u, inside) = p.foot(r);
            let (point, tangent) = p.at(u);
            let (alpha, bend) = if !inside {
                (0.0, [0.0; 3])
            } else if p.kappa == 0.0 {
                (1.0, [0.0; 3])
            } else {
                // The principal normal at the foot points to the centre.
                let radius = 1.0 / p.kappa;
                let centre: [f64; 3] = std::array::from_fn(|k| p.start[k] + radius * p.n[k]);
                let normal = sub(centre, point).map(|v| v * p.kappa);
                let alpha = 1.0 / (1.0 - p.kappa * dot(sub(r, point), normal));
                (alpha, normal.map(|v| v * p.kappa))
            };
            consider(p.s0 + u, point, tangent, alpha, bend);
        }
        // The half-lines: above the top along -t0, below the bottom along
        // the last tangent.
        let first = self.pieces[0];
        let above = dot(sub(r, first.start), first.t0);
        if above < 0.0 {
            let point = std::array::from_fn(|k| first.start[k] + above * first.t0[k]);
            consider(above, point, first.t0, 1.0, [0.0; 3]);
        }
        let length = self.length();
        let (end, t) = self.at(length);
        let below = dot(sub(r, end), t);
        if below > 0.0 {
            let point = std::array::from_fn(|k| end[k] + below * t[k]);
            consider(length + below, point, t, 1.0, [0.0; 3]);
        }
        best.expect("a path has at least one piece")
    }

    /// The gap of `r` (m): the radial clearance minus its distance from the
    /// path, positive inside the hole.
    pub fn gap(&self, r: [f64; 3]) -> f64 {
        self.clearance() - self.project(r).distance
    }

    /// The unit vector from `r` towards its foot on the path, the direction
    /// the wall pushes a node touching it; on the path itself a unit vector
    /// normal to the path's tangent.
    pub fn normal_at(&self, r: [f64; 3]) -> [f64; 3] {
        let p = self.project(r);
        let v = sub(p.point, r);
        if p.distance > 1e-12 * self.clearance() {
            v.map(|c| c / p.distance)
        } else {
            let t = p.tangent;
            let e = if t[0].abs() < 0.9 {
                [1.0, 0.0, 0.0]
            } else {
                [0.0, 1.0, 0.0]
            };
            let n = cross(t, e);
            let l = norm(n);
            n.map(|c| c / l)
        }
    }

    /// The row quantities of `r` against the hole of radial clearance
    /// `clearance` (m, [`Wellbore::clearance_at`]): the smooth gap and the
    /// reaction's direction with their exact derivatives.
    pub fn local(&self, r: [f64; 3], clearance: f64) -> Local {
        let p = self.project(r);
        let rel = sub(r, p.point);
        let d2 = dot(rel, rel);
        let gap = (clearance * clearance - d2) / (2.0 * clearance);
        let normal = rel.map(|v| -v / clearance);
        // ∂normal_j/∂r_q = -(δ_jq - alpha t_j t_q) / c.
        let t = p.tangent;
        let dnormal: [[f64; 3]; 3] = std::array::from_fn(|q| {
            std::array::from_fn(|j| {
                let delta = if j == q { 1.0 } else { 0.0 };
                -(delta - p.alpha * t[j] * t[q]) / clearance
            })
        });
        // ∂t_j/∂r_q = (dt/ds)_j ∂s/∂r_q = κ N_j alpha t_q.
        let dtangent: [[f64; 3]; 3] =
            std::array::from_fn(|q| std::array::from_fn(|j| p.bend[j] * p.alpha * t[q]));
        let (sigma, mu_a, torque) = match self.friction {
            None => (0.0, 0.0, 0.0),
            Some(f) => {
                let r = 0.5 * self.pipe_diameter;
                match f.motion {
                    Motion::TrippingIn => (1.0, f.axial, 0.0),
                    Motion::TrippingOut => (-1.0, f.axial, 0.0),
                    Motion::Rotating => (0.0, 0.0, f.lateral * r),
                }
            }
        };
        let axial = sigma * mu_a;
        let lever = axial * 0.5 * self.pipe_diameter;
        let direction = std::array::from_fn(|j| normal[j] - axial * t[j]);
        let ddirection = std::array::from_fn(|q| {
            std::array::from_fn(|j| dnormal[q][j] - axial * dtangent[q][j])
        });
        let nt = cross(normal, t);
        let couple = std::array::from_fn(|j| lever * nt[j] - torque * t[j]);
        let dcouple = std::array::from_fn(|q| {
            let a = cross(dnormal[q], t);
            let b = cross(normal, dtangent[q]);
            std::array::from_fn(|j| lever * (a[j] + b[j]) - torque * dtangent[q][j])
        });
        Local {
            gap,
            dgap: normal,
            normal,
            dnormal,
            tangent: t,
            dtangent,
            direction,
            ddirection,
            couple,
            dcouple,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A vertical section, a build of 60° to the east and a hold.
    fn well() -> Wellbore {
        let down = [0.0, 0.0, -1.0];
        let b = std::f64::consts::FRAC_PI_3;
        let hold = [b.sin(), 0.0, -b.cos()];
        Wellbore::new(
            [0.0, 0.0, 0.0],
            &[
                PathArc {
                    tangent: down,
                    normal: [0.0; 3],
                    dogleg: 0.0,
                    length: 300.0,
                },
                PathArc {
                    tangent: down,
                    normal: [1.0, 0.0, 0.0],
                    dogleg: b,
                    length: 600.0,
                },
                PathArc {
                    tangent: hold,
                    normal: [0.0; 3],
                    dogleg: 0.0,
                    length: 600.0,
                },
            ],
            0.216,
            0.127,
        )
        .expect("a valid well")
    }

    /// Every point of the path projects onto itself, and a point moved off
    /// it normal to the tangent projects back to the same foot at the
    /// distance moved.
    #[test]
    fn a_point_off_the_path_projects_onto_its_foot() {
        let w = well();
        for s in [
            -20.0, 0.0, 150.0, 300.0, 451.0, 899.0, 1200.0, 1500.0, 1530.0,
        ] {
            let (p, t) = w.at(s);
            let off = cross(t, [0.0, 1.0, 0.0]);
            let off = off.map(|v| v / norm(off));
            for h in [0.0, 0.03, -0.04] {
                let r = std::array::from_fn(|k| p[k] + h * off[k]);
                let f = w.project(r);
                assert!((f.s - s).abs() < 1e-9, "s {s} h {h}: {}", f.s);
                assert!((f.distance - h.abs()).abs() < 1e-12, "s {s} h {h}");
            }
        }
        // The build's radius: TVD at its end is 300 + R sin 60°.
        let radius = 600.0 / std::f64::consts::FRAC_PI_3;
        let (end, _) = w.at(900.0);
        assert!((end[2] + 300.0 + radius * 0.75f64.sqrt()).abs() < 1e-9);
    }

    /// The row quantities' derivatives are their central differences, on
    /// the arc (inside and outside of the bend), on a straight piece and on
    /// a half-line.
    #[test]
    fn the_row_derivatives_are_central_differences() {
        for (w, name) in [
            (well(), "frictionless"),
            (
                well().with_friction(0.3, 0.2, Motion::TrippingIn).unwrap(),
                "in",
            ),
            (
                well().with_friction(0.3, 0.2, Motion::TrippingOut).unwrap(),
                "out",
            ),
            (
                well().with_friction(0.3, 0.2, Motion::Rotating).unwrap(),
                "rotating",
            ),
        ] {
            row_derivatives(&w, name);
        }
    }

    fn row_derivatives(w: &Wellbore, name: &str) {
        let c = w.clearance();
        for (s, off) in [
            (600.0, [0.02, 0.01, 0.0]),
            (600.0, [-0.03, 0.02, 0.01]),
            (100.0, [0.01, -0.02, 0.0]),
            (1520.0, [0.0, 0.03, 0.0]),
        ] {
            let (p, _) = w.at(s);
            let r: [f64; 3] = std::array::from_fn(|k| p[k] + off[k]);
            let l = w.local(r, c);
            let h = 1e-6;
            for q in 0..3 {
                let (mut a, mut b) = (r, r);
                a[q] += h;
                b[q] -= h;
                let (la, lb) = (w.local(a, c), w.local(b, c));
                let dg = (la.gap - lb.gap) / (2.0 * h);
                assert!(
                    (dg - l.dgap[q]).abs() < 1e-7,
                    "s {s} q {q}: {dg} {}",
                    l.dgap[q]
                );
                for j in 0..3 {
                    // Rounding of positions ~1e3 m over a step of 1e-6 m
                    // is ~1e-7 / c.
                    for (what, fa, fb, exact) in [
                        ("normal", la.normal[j], lb.normal[j], l.dnormal[q][j]),
                        ("tangent", la.tangent[j], lb.tangent[j], l.dtangent[q][j]),
                        (
                            "direction",
                            la.direction[j],
                            lb.direction[j],
                            l.ddirection[q][j],
                        ),
                        ("couple", la.couple[j], lb.couple[j], l.dcouple[q][j]),
                    ] {
                        let fd = (fa - fb) / (2.0 * h);
                        assert!(
                            (fd - exact).abs() < 1e-6 / c,
                            "{name} {what}: s {s} q {q} j {j}: {fd} {exact}"
                        );
                    }
                }
            }
        }
    }

    /// A point at the wall has zero row gap and a unit reaction direction
    /// towards the path; the reported gap is clearance minus distance.
    #[test]
    fn the_wall_is_where_the_gap_vanishes() {
        let w = well();
        let c = w.clearance();
        let (p, _) = w.at(700.0);
        let r = [p[0], p[1] + c, p[2]];
        let l = w.local(r, c);
        assert!(l.gap.abs() < 1e-15);
        assert!((norm(l.normal) - 1.0).abs() < 1e-12);
        assert!((l.normal[1] + 1.0).abs() < 1e-12);
        assert!((w.gap([p[0], p[1] + 0.01, p[2]]) - (c - 0.01)).abs() < 1e-12);
    }

    /// Bad input names its field.
    #[test]
    fn bad_input_names_the_field() {
        let arc = PathArc {
            tangent: [0.0, 0.0, -1.0],
            normal: [0.0; 3],
            dogleg: 0.0,
            length: 100.0,
        };
        let e = Wellbore::new([0.0; 3], &[arc], 0.1, 0.2).unwrap_err();
        assert_eq!(e.field, "hole diameter");
        let e = Wellbore::new(
            [0.0; 3],
            &[PathArc {
                length: -1.0,
                ..arc
            }],
            0.3,
            0.2,
        )
        .unwrap_err();
        assert_eq!(e.field, "length");
        let bent = PathArc { dogleg: 0.5, ..arc };
        let e = Wellbore::new([0.0; 3], &[bent], 0.3, 0.2).unwrap_err();
        assert_eq!(e.field, "normal");
        let e = Wellbore::new([0.0; 3], &[], 0.3, 0.2).unwrap_err();
        assert_eq!(e.field, "path");
    }
}

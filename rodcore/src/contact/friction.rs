//! Coulomb friction on the seabed plane, fully mobilised along a stated
//! slip of the grounded line: along its own axis, across it, or both
//! (`docs/contact.md`, "Friction on the seabed").
//!
//! At a node the plane pushes with a contact force `P` (N) the friction is
//! `P (k_a t + k_l m)` (N): `t` the unit direction of the guarded element's
//! chord `rb - ra` projected on the plane (the rod's direction of increasing
//! `s` along the seabed), `m = n × t` the in-plane direction to the rod's
//! left (seen from above the plane, looking toward increasing `s`), and
//! `(k_a, k_l)` the friction per newton of contact force that the
//! anisotropic Coulomb rule ([`SeabedFriction::per_newton`]) gives for the
//! stated slip direction `(c_a, c_l)` in that frame ([`Slip`]). The seabed
//! model has no radius (the node itself is on the plane), so the friction
//! acts at the node, with no couple.

use super::SeabedError;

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

/// The direction every grounded node slips in, in the rod's own frame on
/// the plane: `along` toward increasing `s` (the chord's direction `t` on
/// the plane), `left` toward `m = n × t` (the rod's left seen from above,
/// looking toward increasing `s`). A unit vector `(c_a, c_l)`: the same
/// direction relative to the rod at every node, whatever the rod's
/// direction there (a line dragged at a fixed angle to its own axis).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slip {
    along: f64,
    left: f64,
}

impl Slip {
    /// Sliding toward PL along the rod (`toward_pl`).
    pub const TOWARD_PL: Slip = Slip {
        along: 1.0,
        left: 0.0,
    };
    /// Sliding toward P0 along the rod (`toward_p0`).
    pub const TOWARD_P0: Slip = Slip {
        along: -1.0,
        left: 0.0,
    };
    /// Dragged across the rod to its left, toward `n × t` (`left`).
    pub const LEFT: Slip = Slip {
        along: 0.0,
        left: 1.0,
    };
    /// Dragged across the rod to its right, toward `-(n × t)` (`right`).
    pub const RIGHT: Slip = Slip {
        along: 0.0,
        left: -1.0,
    };

    /// The named slips of the scene's `motion`, in the order its error
    /// lists them.
    pub const NAMED: [(&'static str, Slip); 4] = [
        ("toward_pl", Slip::TOWARD_PL),
        ("toward_p0", Slip::TOWARD_P0),
        ("left", Slip::LEFT),
        ("right", Slip::RIGHT),
    ];

    /// The slip of components `along` (toward increasing `s`) and `left`
    /// (toward `n × t`) in the rod's frame, of any length (normalised here):
    /// both finite, not both zero.
    pub fn new(along: f64, left: f64) -> Result<Slip, SeabedError> {
        let l = along.hypot(left);
        if !(along.is_finite() && left.is_finite()) || l == 0.0 {
            return Err(SeabedError {
                field: "slip",
                value: vec![along, left],
                rule: "must be finite and not both zero (the slip direction's components along \
                       the rod, toward increasing s, and to its left, n × t)",
            });
        }
        Ok(Slip {
            along: along / l,
            left: left / l,
        })
    }

    /// The unit slip's component along the rod, toward increasing `s`.
    pub fn along(self) -> f64 {
        self.along
    }

    /// The unit slip's component across the rod, toward its left `n × t`.
    pub fn left(self) -> f64 {
        self.left
    }

    /// The scene's name of the slip where it is one of [`Slip::NAMED`].
    pub fn name(self) -> Option<&'static str> {
        Slip::NAMED
            .iter()
            .find(|(_, s)| *s == self)
            .map(|(name, _)| *name)
    }
}

impl From<Slide> for Slip {
    fn from(slide: Slide) -> Slip {
        match slide {
            Slide::TowardPl => Slip::TOWARD_PL,
            Slide::TowardP0 => Slip::TOWARD_P0,
        }
    }
}

/// Coulomb friction on the seabed plane, the axial and lateral coefficients
/// apart, fully mobilised along a [`Slip`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeabedFriction {
    /// The axial coefficient `mu_a` (finite, not negative).
    pub axial: f64,
    /// The lateral coefficient `mu_l` (finite, not negative).
    pub lateral: f64,
    /// The slip that mobilises it.
    pub slip: Slip,
}

impl SeabedFriction {
    /// The friction of axial coefficient `axial` and lateral coefficient
    /// `lateral`, fully mobilised along `slip`: each coefficient finite and
    /// not negative, a positive one with a slip that has a component along
    /// its direction (else it would oppose nothing). The one rule of
    /// [`crate::contact::Seabed::with_anisotropic_friction`] and
    /// [`crate::bathymetry::Bathymetry::with_anisotropic_friction`].
    pub fn new(axial: f64, lateral: f64, slip: Slip) -> Result<SeabedFriction, SeabedError> {
        for (field, mu) in [("axial friction", axial), ("lateral friction", lateral)] {
            if !(mu.is_finite() && mu >= 0.0) {
                return Err(SeabedError {
                    field,
                    value: vec![mu],
                    rule: "must be finite and not negative (a Coulomb coefficient)",
                });
            }
        }
        if axial > 0.0 && slip.along() == 0.0 {
            return Err(SeabedError {
                field: "axial friction",
                value: vec![axial],
                rule: "needs a slip along the rod (the slip is across it only, so axial friction \
                       would oppose nothing)",
            });
        }
        if lateral > 0.0 && slip.left() == 0.0 {
            return Err(SeabedError {
                field: "lateral friction",
                value: vec![lateral],
                rule: "needs a slip across the rod (the slip is along it only, so lateral \
                       friction would oppose nothing)",
            });
        }
        Ok(SeabedFriction {
            axial,
            lateral,
            slip,
        })
    }

    /// The friction per newton of contact force, `(k_a, k_l)` along `t` and
    /// `m = n × t`, for the unit slip `(c_a, c_l)`: the anisotropic
    /// (elliptic) Coulomb rule of maximum dissipation,
    ///
    /// ```text
    /// (k_a, k_l) = -(mu_a² c_a, mu_l² c_l) / sqrt(mu_a² c_a² + mu_l² c_l²),
    /// ```
    ///
    /// the force on the ellipse `(F_a / mu_a P)² + (F_l / mu_l P)² <= 1`
    /// that does the most negative work on the slip. A slip along the rod
    /// gives `-mu_a` times its sign along `t` and none across, a slip across
    /// it `-mu_l` times its sign along `m` and none along (exactly, as the
    /// axial friction alone); equal coefficients give isotropic Coulomb
    /// friction `-mu P` against the slip. Zero where the slip meets no
    /// friction (both products zero).
    pub fn per_newton(&self) -> (f64, f64) {
        let (ca, cl) = (self.slip.along, self.slip.left);
        if cl == 0.0 {
            return (-self.axial * ca.signum(), 0.0);
        }
        if ca == 0.0 {
            return (0.0, -self.lateral * cl.signum());
        }
        let (a, l) = (self.axial * ca, self.lateral * cl);
        let d = a.hypot(l);
        if d == 0.0 {
            return (0.0, 0.0);
        }
        (-self.axial * a / d, -self.lateral * l / d)
    }

    /// Whether the slip has a component across the rod, so that the
    /// friction may have one (the outputs' lateral columns, zero where the
    /// lateral coefficient is).
    pub fn is_lateral(&self) -> bool {
        self.slip.left != 0.0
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

/// The friction at a node of one element per newton of its contact force,
/// in the element's frame on the plane: `w = k_a t + k_l m`, with `t` and
/// its length `l` from [`in_plane`] and `m = n × t`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Along {
    /// The unit normal of the plane.
    pub n: [f64; 3],
    /// The chord's unit direction on the plane.
    pub t: [f64; 3],
    /// `n × t`.
    pub m: [f64; 3],
    /// The projected chord's length (m).
    pub l: f64,
    /// The friction per newton along `t`.
    pub ka: f64,
    /// The friction per newton along `m`.
    pub kl: f64,
    /// On a bathymetry grid, how the normal turns with the position of the
    /// node it is taken at; `None` on a plane.
    pub turn: Option<Turn>,
}

/// The normal of a frame on a grid as a function of one node's position:
/// the node's offset in the element's inputs (0 for node a, `NODE_UNKNOWNS`
/// for node b), `∂n/∂r_q` there ([`crate::bathymetry::Local::dnormal`]) and
/// the chord's component along the normal, `a = n · (rb - ra)` (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Turn {
    pub node: usize,
    pub dnormal: [[f64; 3]; 3],
    pub a: f64,
}

impl Along {
    /// The frame of `chord` on the plane of unit normal `n` with `fr`'s
    /// friction; `None` where the chord is normal to the plane.
    pub(crate) fn of(fr: &SeabedFriction, n: [f64; 3], chord: [f64; 3]) -> Option<Along> {
        let (t, l) = in_plane(n, chord)?;
        let (ka, kl) = fr.per_newton();
        Some(Along {
            n,
            t,
            m: crate::vec3::cross(n, t),
            l,
            ka,
            kl,
            turn: None,
        })
    }

    /// The frame of `chord` on a grid's tangent plane at one node of the
    /// element (offset `node` in its inputs), whose normal `n` turns with
    /// that node's position by `dnormal` ([`crate::bathymetry::Local`]);
    /// `None` where the chord is normal to it.
    pub(crate) fn turning(
        fr: &SeabedFriction,
        n: [f64; 3],
        dnormal: [[f64; 3]; 3],
        node: usize,
        chord: [f64; 3],
    ) -> Option<Along> {
        let mut along = Along::of(fr, n, chord)?;
        along.turn = Some(Turn {
            node,
            dnormal,
            a: crate::vec3::dot(n, chord),
        });
        Some(along)
    }

    /// `∂w/∂r_q` through the normal alone, `r` the position of the node the
    /// normal is taken at ([`Turn`]); zero on a plane. With `v = ∂n/∂r_q`
    /// (`n · v = 0`, `n` being a unit vector) and the chord `c = l t + a n`:
    /// `∂t = -((c · v) n + a (v - t (t · v))) / l` and
    /// `∂m = v × t + n × ∂t`, and `∂w = k_a ∂t + k_l ∂m`.
    pub(crate) fn node_derivative(&self, q: usize) -> [f64; 3] {
        let Some(turn) = &self.turn else {
            return [0.0; 3];
        };
        let (n, t, v) = (self.n, self.t, turn.dnormal[q]);
        let tv = crate::vec3::dot(t, v);
        let cv = self.l * tv + turn.a * crate::vec3::dot(n, v);
        let dt: [f64; 3] =
            std::array::from_fn(|i| -(cv * n[i] + turn.a * (v[i] - t[i] * tv)) / self.l);
        let vt = crate::vec3::cross(v, t);
        let ndt = crate::vec3::cross(n, dt);
        std::array::from_fn(|i| self.ka * dt[i] + self.kl * (vt[i] + ndt[i]))
    }

    /// `w = k_a t + k_l m`: the friction force per newton of contact force.
    pub(crate) fn per_newton(&self) -> [f64; 3] {
        std::array::from_fn(|i| self.ka * self.t[i] + self.kl * self.m[i])
    }

    /// `∂w/∂rb_j` (1/m, `= -∂w/∂ra_j`): `k_a u_j + k_l (n × u_j)` with
    /// `u_j = ∂t/∂rb_j = ((I - n nᵀ) e_j - t t_j) / l`.
    pub(crate) fn derivative(&self, j: usize) -> [f64; 3] {
        let (n, t) = (self.n, self.t);
        let u: [f64; 3] = std::array::from_fn(|i| {
            (f64::from(u8::from(i == j)) - n[i] * n[j] - t[i] * t[j]) / self.l
        });
        let nu = crate::vec3::cross(n, u);
        std::array::from_fn(|i| self.ka * u[i] + self.kl * nu[i])
    }
}

/// The tension on the far side of an element's guarded node, per unit
/// friction coefficient, for the slack regime of axial friction
/// (`docs/contact.md`, "The slack regime").
///
/// The friction at a grounded node is `f ŵ`, `ŵ = w / mu` its unit
/// direction and `f` in `[0, mu P]`: fully mobilised (`f = mu P`) or short
/// of it where the tension on the node's near side (the side `ŵ` points to,
/// toward the anchor of a line laid and then pulled) is zero. With `T` the
/// tension on the far side (the side the line is pulled from), the node's
/// balance along `ŵ` makes the near side's tension `T - f`, so the
/// complementarity `min(mu P - f, c (T - f)) = 0` (any `c > 0`) with
/// `f >= 0` is `f = min(mu P, max(0, T))` exactly: the friction is the
/// fully mobilised `mu P` where the far side's tension reaches it, the far
/// side's tension where it does not (the near side slack), and none under
/// compression. In newtons of contact force, `g = f / mu =
/// min(P, max(0, T / mu))` ([`Far::share`]); the rows carry the friction
/// `g w` in place of `P w`.
///
/// The far side's tension is a node unknown where the guarded node's own
/// internal force is on the far side: the rows guard node b and the line
/// slides toward PL (`ŵ = -t`, `T = -ŵ · n_b`), or they guard node a and it
/// slides toward P0 (`ŵ = t`, `T = ŵ · n_a`), the internal force being the
/// action of the part beyond the node, outside the jump of the node's point
/// force. Elsewhere (the other two pairings, any slip across the rod) there
/// is no [`Far`] and the friction is fully mobilised.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Far {
    /// `T / mu` (N).
    pub value: f64,
    /// Its derivative per column of the element's inputs.
    pub derivative: [f64; crate::layout::ELEMENT_INPUTS],
}

impl Far {
    /// The far side's tension over `mu` at `xl`, for the element's frame
    /// `along` on the plane and the guarded node (`guards_b`); `None` where
    /// the slack regime does not apply (see [`Far`]).
    pub(crate) fn of(
        along: &Along,
        guards_b: bool,
        xl: &[f64; crate::layout::ELEMENT_INPUTS],
    ) -> Option<Far> {
        use crate::layout::NODE_UNKNOWNS as N;
        if along.kl != 0.0
            || !(if guards_b {
                along.ka < 0.0
            } else {
                along.ka > 0.0
            })
        {
            return None;
        }
        // `T / mu = sign (w · n_g) / mu²`, `n_g` the guarded node's internal
        // force, `sign` -1 at node b (`ŵ = -t`) and 1 at node a.
        let (o, sign) = if guards_b { (N, -1.0) } else { (0, 1.0) };
        let scale = sign / (along.ka * along.ka);
        let ng = [xl[o + 11], xl[o + 12], xl[o + 13]];
        let w = along.per_newton();
        let mut derivative = [0.0; crate::layout::ELEMENT_INPUTS];
        for k in 0..3 {
            derivative[o + 11 + k] = scale * w[k];
            let d = scale * crate::vec3::dot(along.derivative(k), ng);
            derivative[N + k] += d;
            derivative[k] -= d;
        }
        // On a grid `w` turns with the normal's node too.
        if let Some(turn) = &along.turn {
            for q in 0..3 {
                derivative[turn.node + q] += scale * crate::vec3::dot(along.node_derivative(q), ng);
            }
        }
        Some(Far {
            value: scale * crate::vec3::dot(w, ng),
            derivative,
        })
    }

    /// The guarded node's `g = min(P, max(0, T / mu))` (N) and its
    /// derivative, for the contact force `p` of derivative `dp`: `p` itself
    /// (bit for bit) on the fully mobilised branch `p <= max(0, T / mu)`.
    pub(crate) fn share(
        &self,
        p: f64,
        dp: &[f64; crate::layout::ELEMENT_INPUTS],
    ) -> (f64, [f64; crate::layout::ELEMENT_INPUTS]) {
        let t = self.value.max(0.0);
        if p <= t {
            (p, *dp)
        } else if self.value > 0.0 {
            (self.value, self.derivative)
        } else {
            (0.0, [0.0; crate::layout::ELEMENT_INPUTS])
        }
    }
}

/// The stretch of an extensible element under the friction at its nodes.
///
/// A node's friction is a point force there, in the rows of the element
/// whose row guards the node (or, for the plane's share of an anchor's
/// support, of the element beside the anchor), so the internal force jumps
/// by it at the node and the nodal `na`, `nb` of that element are the
/// forces outside the jump: the force along the element is
/// `nbar + (F_b - F_a) / 2`, `F_a`, `F_b` the point forces at its nodes
/// ([`crate::contact`]; `docs/discretisation.md`, "Element effects", the
/// point force). The `extensible` term stretches the element by
/// `h (nbar · d / EA) d` (`d = dbar3`, the unit tangent of the mean
/// attitude); the friction adds `-h ((F_b - F_a) / 2 · d / EA) d` to the
/// position rows 0..3. Without it each element of a laid run carried half a
/// node's friction too much axial force and the laid run stretched by
/// `LB mu w h / (2 EA)` too much, a first-order error of the fairlead's
/// and the anchor's forces in the element length (`docs/contact.md`,
/// "Friction on the seabed").
#[derive(Clone, Copy, Debug)]
pub(crate) struct Stretch {
    /// `h / EA` (m/N).
    compliance: f64,
    /// `d = d3(qbar) / |qbar|²`.
    d: [f64; 3],
    /// `∂d/∂qa_i = ∂d/∂qb_i`, `i` = 0..4.
    dd: [[f64; 3]; 4],
}

impl Stretch {
    /// The element's stretch at `xl` with `compliance = h / EA`; `None` for
    /// an inextensible rod (`compliance = 0`).
    pub(crate) fn of(compliance: f64, xl: &[f64; crate::layout::ELEMENT_INPUTS]) -> Option<Self> {
        use crate::layout::NODE_UNKNOWNS as N;
        if compliance == 0.0 {
            return None;
        }
        let q: [f64; 4] = std::array::from_fn(|i| 0.5 * (xl[3 + i] + xl[N + 3 + i]));
        let [q1, q2, q3, q4] = q;
        let s = q.iter().map(|v| v * v).sum::<f64>();
        let d3 = [
            2.0 * (q2 * q4 + q1 * q3),
            2.0 * (q3 * q4 - q1 * q2),
            q1 * q1 - q2 * q2 - q3 * q3 + q4 * q4,
        ];
        // ∂d3/∂q_i.
        let g = [
            [2.0 * q3, -2.0 * q2, 2.0 * q1],
            [2.0 * q4, -2.0 * q1, -2.0 * q2],
            [2.0 * q1, 2.0 * q4, -2.0 * q3],
            [2.0 * q2, 2.0 * q3, 2.0 * q4],
        ];
        // ∂(d3 / s)/∂q_i, halved for each node's quaternion.
        let dd = std::array::from_fn(|i| {
            std::array::from_fn(|k| 0.5 * (g[i][k] / s - d3[k] * 2.0 * q[i] / (s * s)))
        });
        Some(Stretch {
            compliance,
            d: d3.map(|v| v / s),
            dd,
        })
    }

    /// Adds `-(h / EA) (f · d) d` to the position rows, `f = (F_b - F_a) / 2`.
    pub(crate) fn add(&self, f: [f64; 3], rl: &mut [f64]) {
        let a = self.compliance * crate::vec3::dot(f, self.d);
        for k in 0..3 {
            rl[k] -= a * self.d[k];
        }
    }

    /// Adds the derivative of [`Stretch::add`] through `f`'s, `df` in
    /// column `col` of the dense element block `raw` (row-major, `W` wide).
    pub(crate) fn add_force_derivative(&self, df: [f64; 3], col: usize, raw: &mut [f64]) {
        use crate::layout::ELEMENT_INPUTS as W;
        let a = self.compliance * crate::vec3::dot(df, self.d);
        for k in 0..3 {
            raw[k * W + col] -= a * self.d[k];
        }
    }

    /// Adds the derivative of [`Stretch::add`] through `d`'s, at `f`, in the
    /// quaternion columns of both nodes.
    pub(crate) fn add_attitude_derivative(&self, f: [f64; 3], raw: &mut [f64]) {
        use crate::layout::{ELEMENT_INPUTS as W, NODE_UNKNOWNS as N};
        let fd = crate::vec3::dot(f, self.d);
        for (i, dd) in self.dd.iter().enumerate() {
            let fdd = crate::vec3::dot(f, *dd);
            for k in 0..3 {
                let v = self.compliance * (fdd * self.d[k] + fd * dd[k]);
                raw[k * W + 3 + i] -= v;
                raw[k * W + N + 3 + i] -= v;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{RowConstants, Seabed, Surface, transform_rows};
    use super::*;
    use crate::vec3::dot;

    /// The rule gives each coefficient alone for a slip along or across the
    /// rod (exactly), isotropic Coulomb friction `-mu c` for equal
    /// coefficients, and for an oblique slip the point of the friction
    /// ellipse `(F_a / mu_a)² + (F_l / mu_l)² = 1` (per newton) that does the
    /// most negative work on the slip: no sampled point of the ellipse does
    /// more.
    #[test]
    fn the_anisotropic_rule_is_each_coefficient_alone_and_the_ellipse_of_most_dissipation() {
        let rule = |axial, lateral, slip| {
            SeabedFriction {
                axial,
                lateral,
                slip,
            }
            .per_newton()
        };
        assert_eq!(rule(0.4, 0.7, Slip::TOWARD_PL), (-0.4, 0.0));
        assert_eq!(rule(0.4, 0.7, Slip::TOWARD_P0), (0.4, 0.0));
        assert_eq!(rule(0.4, 0.7, Slip::LEFT), (0.0, -0.7));
        assert_eq!(rule(0.4, 0.7, Slip::RIGHT), (0.0, 0.7));
        assert_eq!(rule(0.0, 0.0, Slip::LEFT), (0.0, 0.0));
        for (a, l) in [(0.6, -0.8), (-0.3, 0.9), (1.0, 1.0)] {
            let slip = Slip::new(a, l).unwrap();
            let (ka, kl) = rule(0.5, 0.5, slip);
            assert!((ka + 0.5 * slip.along()).abs() < 1e-15, "{ka}");
            assert!((kl + 0.5 * slip.left()).abs() < 1e-15, "{kl}");
            let (mu_a, mu_l) = (0.3, 0.8);
            let (ka, kl) = rule(mu_a, mu_l, slip);
            let on = (ka / mu_a).powi(2) + (kl / mu_l).powi(2);
            assert!((on - 1.0).abs() < 1e-14, "{on}");
            let work = ka * slip.along() + kl * slip.left();
            for k in 0..720 {
                let th = k as f64 * std::f64::consts::PI / 360.0;
                let (ga, gl) = (mu_a * th.cos(), mu_l * th.sin());
                let other = ga * slip.along() + gl * slip.left();
                assert!(work <= other + 1e-14, "{a} {l}: {work} against {other}");
            }
        }
        assert!(Slip::new(0.0, 0.0).is_err());
        assert!(Slip::new(f64::NAN, 1.0).is_err());
        assert_eq!(Slip::new(0.0, -2.0).unwrap(), Slip::RIGHT);
        assert_eq!(Slip::new(3.0, 0.0).unwrap().name(), Some("toward_pl"));
        assert_eq!(Slip::new(3.0, 1.0).unwrap().name(), None);
    }

    /// A coefficient is refused where the slip has no component along its
    /// direction (it would oppose nothing), and a negative one always.
    #[test]
    fn a_coefficient_needs_a_slip_along_its_direction() {
        let plane = Seabed::horizontal(0.0).unwrap();
        let e = plane
            .with_anisotropic_friction(0.0, 0.3, Slip::TOWARD_PL)
            .unwrap_err();
        assert_eq!((e.field, e.value.clone()), ("lateral friction", vec![0.3]));
        let e = plane
            .with_anisotropic_friction(0.3, 0.0, Slip::LEFT)
            .unwrap_err();
        assert_eq!((e.field, e.value.clone()), ("axial friction", vec![0.3]));
        let e = plane
            .with_anisotropic_friction(0.3, -0.1, Slip::new(1.0, 1.0).unwrap())
            .unwrap_err();
        assert_eq!(e.field, "lateral friction");
        plane
            .with_anisotropic_friction(0.0, 0.3, Slip::RIGHT)
            .unwrap();
        plane
            .with_anisotropic_friction(0.3, 0.5, Slip::new(1.0, -1.0).unwrap())
            .unwrap();
    }

    /// With lateral friction (a drag to the left, to the right, and two
    /// oblique slips with the coefficients apart) the plane's rows' stored
    /// Jacobian is the central difference of their residual, on the
    /// horizontal and a sloped plane, on the gap branch and the balance
    /// branch, unsmoothed and smoothed, with and without the friction of the
    /// plane's share of an anchor (its end node pushed, `Z > 0`, so that it
    /// carries friction). The element's rows without contact are a made-up
    /// affine function of its inputs, so that the check is the rows' own,
    /// and the element is extensible (`h / EA = 0.3`, [`Stretch`]).
    /// The friction force is `P (k_a t + k_l m)`: for the drag to the left
    /// `-mu_l P` along `m = n × t`, none along `t`.
    #[test]
    fn the_plane_rows_with_lateral_friction_have_their_derivative_as_jacobian() {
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
        let slips = [
            Slip::LEFT,
            Slip::RIGHT,
            Slip::new(0.6, -0.8).unwrap(),
            Slip::new(-0.3, 0.9).unwrap(),
        ];
        let mut checked = 0;
        for normal in [[0.0, 0.0, 1.0], [0.1, -0.05, 1.0]] {
            for slip in slips {
                let axial = if slip.along() == 0.0 { 0.0 } else { 0.4 };
                let seabed = Seabed::plane(0.0, normal)
                    .unwrap()
                    .with_anisotropic_friction(axial, 0.7, slip)
                    .unwrap();
                let n = seabed.normal();
                let surface = Surface::Plane(seabed);
                for (zb, mu, anchor) in [
                    (-0.01, 0.0, false),
                    (0.5, 0.0, false),
                    (-0.01, 0.2, false),
                    (0.5, 0.2, false),
                    (-0.01, 0.0, true),
                    (0.5, 0.2, true),
                ] {
                    // Node a (the anchor's end node when `anchor`) just
                    // below the plane, its internal force pushing it up
                    // (`Z = 2.5` along n), node b about 1 m along x.
                    let mut xl = [0.0; W];
                    for (j, v) in xl.iter_mut().enumerate() {
                        *v = (j as f64 * 0.61).cos() * 0.3;
                    }
                    let on = [0.3, -0.2];
                    xl[0..3].copy_from_slice(&[
                        on[0],
                        on[1],
                        seabed.height_at(on[0], on[1]) - 1e-4,
                    ]);
                    let nf = [0.4, -0.7, 0.9];
                    let along = dot(n, nf);
                    for k in 0..3 {
                        xl[11 + k] = nf[k] + (-2.5 - along) * n[k];
                    }
                    let rb = [on[0] + 1.0, on[1] + 0.2];
                    xl[N..N + 3].copy_from_slice(&[
                        rb[0],
                        rb[1],
                        seabed.height_at(rb[0], rb[1]) + zb,
                    ]);
                    let rows = RowConstants {
                        lambda: 1.0,
                        c: 1.0,
                        mu,
                        guards_b: true,
                        length: 1.0,
                        anchor,
                        compliance: 0.3,
                        tributary: [0.0; 2],
                    };
                    // R0 shifted along n by a constant so that P = -n · R0
                    // is 3 N at the base state.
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
                        "normal {normal:?} {slip:?} zb {zb} mu {mu} anchor {anchor}: off by {worst}"
                    );
                    checked += 1;
                }
                // The friction force on the plane at a pressed node.
                let chord = [1.0, 0.2, 0.05];
                let (t, _) = in_plane(n, chord).unwrap();
                let m = crate::vec3::cross(n, t);
                let f = surface.friction_force([0.0; 3], chord, 2.0);
                let (ka, kl) = SeabedFriction {
                    axial,
                    lateral: 0.7,
                    slip,
                }
                .per_newton();
                assert!((dot(f, t) - 2.0 * ka).abs() < 1e-14, "{f:?}");
                assert!((dot(f, m) - 2.0 * kl).abs() < 1e-14, "{f:?}");
                assert!(dot(f, n).abs() < 1e-14, "{f:?}");
                if slip == Slip::LEFT {
                    assert_eq!((ka, kl), (0.0, -0.7));
                }
            }
        }
        assert_eq!(checked, 2 * 4 * 6);
    }

    /// In the slack regime ([`Far`]) the plane's rows' stored Jacobian is
    /// the central difference of their residual on each branch of the
    /// guarded node's `g = min(P, max(0, T / mu))` (fully mobilised, short
    /// of it, none) and of the anchor's `g_a` (fully mobilised, short of
    /// it, none), guarding node b with a slide toward PL and node a with one
    /// toward P0, on the gap and the balance branch, with the element
    /// extensible; and the rows carry `g w` (not `P w`): the tangential rows
    /// differ from the fully mobilised ones by `(P - g) w` and the
    /// anchor's `(P_a - g_a) w`.
    #[test]
    fn the_slack_rows_have_their_derivative_as_jacobian() {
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
        let mut branches = std::collections::BTreeSet::new();
        for (guards_b, slide) in [(true, Slide::TowardPl), (false, Slide::TowardP0)] {
            let seabed = Seabed::horizontal(0.0)
                .unwrap()
                .with_friction(0.4, slide)
                .unwrap();
            let n = seabed.normal();
            let surface = Surface::Plane(seabed);
            // The far side's tension `T`: fully mobilised with the anchor's
            // too (3.0), with the anchor's short of it (2.0), short of it
            // (0.6), compressive (-0.5); `mu P = 1.2`, `P_a = 2.5`.
            for tension in [3.0, 2.0, 0.6, -0.5] {
                for (zg, anchor) in [(-0.01, false), (0.5, false), (-0.01, true), (0.5, true)] {
                    let mut xl = [0.0; W];
                    for (j, v) in xl.iter_mut().enumerate() {
                        *v = (j as f64 * 0.61).cos() * 0.3;
                    }
                    // The guarded node g and the other (end) node x.
                    let (og, ox) = if guards_b { (N, 0) } else { (0, N) };
                    let (rg, rx) = if guards_b {
                        ([1.3, 0.2], [0.3, -0.2])
                    } else {
                        ([0.3, -0.2], [1.3, 0.2])
                    };
                    xl[og..og + 3].copy_from_slice(&[rg[0], rg[1], zg]);
                    xl[ox..ox + 3].copy_from_slice(&[rx[0], rx[1], -1e-4]);
                    // The end node's internal force: `Z = 2.5` along n.
                    let zsign = if guards_b { -1.0 } else { 1.0 };
                    xl[ox + 11..ox + 14].copy_from_slice(&[0.4, -0.7, zsign * 2.5]);
                    // The guarded node's: `T` along the chord's t.
                    let (t, _) = in_plane(n, [1.0, 0.4, 0.0]).unwrap();
                    for k in 0..3 {
                        xl[og + 11 + k] = tension * t[k] + 0.1 * n[k];
                    }
                    let rows = RowConstants {
                        lambda: 1.0,
                        c: 1.0,
                        mu: 0.0,
                        guards_b,
                        length: 1.0,
                        anchor,
                        compliance: 0.3,
                        tributary: [0.0; 2],
                    };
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
                    let mut shares = super::super::Shares::default();
                    let mut r = rows_of(&xl);
                    for k in 0..3 {
                        r[8 + k] += shift * n[k];
                    }
                    let Surface::Plane(plane) = &surface else {
                        unreachable!()
                    };
                    super::super::plane_rows(plane, &rows, &xl, &mut r, None, Some(&mut shares));
                    let g = shares.guarded.unwrap();
                    let expected = 3.0f64.min((tension / 0.4).max(0.0));
                    assert!(
                        (g - expected).abs() < 1e-12,
                        "{tension}: g {g} against {expected}"
                    );
                    let ga = if anchor {
                        let ga = shares.anchor.unwrap();
                        let inner = (tension / 0.4).max(0.0) - g;
                        let expected = 2.5f64.min(inner.max(0.0));
                        assert!((ga - expected).abs() < 1e-12, "{tension}: g_a {ga}");
                        ga
                    } else {
                        assert_eq!(shares.anchor, None);
                        0.0
                    };
                    let kind = |v: f64, full: f64| match v {
                        v if v == full => 0,
                        0.0 => 2,
                        _ => 1,
                    };
                    branches.insert((guards_b, anchor, kind(g, 3.0), kind(ga, 2.5)));
                    // The tangential rows carry the friction `(g + g_a) w`
                    // (along x on the horizontal plane, `t1 = e_x`), not
                    // `(P + P_a) w`.
                    let chord = std::array::from_fn(|k| xl[N + k] - xl[k]);
                    let w = surface.friction_force([0.0; 3], chord, 1.0);
                    let friction = r[8] - rows_of(&xl)[8];
                    assert!(
                        (friction - (g + ga) * w[0]).abs() < 1e-12,
                        "{tension}: {friction} against {}",
                        (g + ga) * w[0]
                    );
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
                        "guards_b {guards_b} T {tension} zg {zg} anchor {anchor}: off by {worst}"
                    );
                }
            }
        }
        // Each slide: g = P, short of it, zero without an anchor's share;
        // with one, g_a = P_a and short of it (g = P), zero (g short, zero).
        assert_eq!(branches.len(), 2 * (3 + 4), "{branches:?}");
    }
}

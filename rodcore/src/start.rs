//! Starting states for the load path (issue: a strategy per type).
//!
//! - From the stress-free shape: a rod leaving the end that carries the most
//!   displacements, along that end's reference attitude (straight, or the
//!   exact shape of each element's intrinsic curvature, piecewise constant).
//! - When x, y and z are prescribed at both ends a straight rod is exactly
//!   singular (its span is stationary, `docs/theory.md` section 4): a circular arc of
//!   the rod's length between the prescribed end positions, sagged along the net
//!   distributed load (or a fixed perpendicular when there is none).

use crate::contact::Seabed;
use crate::effects::Effect;
use crate::ends::{Condition, End, LoadFrame};
use crate::layout::NODE_UNKNOWNS;
use crate::model::Model;
use crate::quat;
use crate::vec3::{dot, norm, sub};

/// Which starting state was used.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StartKind {
    /// Stress-free shape leaving P0.
    FromP0,
    /// Stress-free shape leaving PL.
    FromPL,
    /// Arc between the prescribed end positions.
    Arc,
    /// Cubic Hermite curve between the prescribed end poses.
    Hermite,
    /// The equilibrium of a cantilever grown from the strategy's end, then the
    /// real end conditions ramped from its values (boundary-condition homotopy).
    Homotopy,
    /// The equilibrium of the isotropic companion ([`isotropic_companion`]),
    /// then the model's own Newton at full load.
    IsotropicCompanion,
    /// On the seabed under the full distributed loads ([`laid`]), then the end
    /// conditions ramped from its values (`docs/contact.md`).
    Laid,
    /// Along the well path of a wellbore under the full distributed loads
    /// ([`along_well`]), then the end conditions ramped from its values.
    AlongWell,
    /// The catenary of its weight between the two prescribed end positions
    /// ([`hanging`]), under the full distributed loads.
    Hanging,
}

impl StartKind {
    /// Lower-case name used in the report's list of starts and the JSON
    /// (`from_p0`, `from_pl`, `arc`, `hermite`, `homotopy`,
    /// `isotropic_companion`, `laid`, `along_well`, `hanging`).
    pub fn name(self) -> &'static str {
        match self {
            StartKind::FromP0 => "from_p0",
            StartKind::FromPL => "from_pl",
            StartKind::Arc => "arc",
            StartKind::Hermite => "hermite",
            StartKind::Homotopy => "homotopy",
            StartKind::IsotropicCompanion => "isotropic_companion",
            StartKind::Laid => "laid",
            StartKind::AlongWell => "along_well",
            StartKind::Hanging => "hanging",
        }
    }
}

/// The tangent `d3(q)`.
pub fn tangent(q: [f64; 4]) -> [f64; 3] {
    let [q1, q2, q3, q4] = q;
    [
        2.0 * (q2 * q4 + q1 * q3),
        2.0 * (q3 * q4 - q1 * q2),
        q1 * q1 - q2 * q2 - q3 * q3 + q4 * q4,
    ]
}

/// `Q = (1/2) q ⊗ (0, w)` for body curvature `w`.
fn dq_of(q: [f64; 4], w: [f64; 3]) -> [f64; 4] {
    quat::mul(q, [0.0, w[0], w[1], w[2]]).map(|v| 0.5 * v)
}

fn write_node(x: &mut [f64], o: usize, r: [f64; 3], q: [f64; 4], w: [f64; 3]) {
    x[o..o + 3].copy_from_slice(&r);
    x[o + 3..o + 7].copy_from_slice(&q);
    x[o + 7..o + 11].copy_from_slice(&dq_of(q, w));
    x[o + 11..o + 14].fill(0.0);
}

/// `∫_0^h exp(σ [w]×) e3 dσ`: the chord, in the body axes of its start, of a
/// rod of constant curvature-twist `w` over arc length `h` (negative `h`
/// runs backward). With `κ = |w|`, `θ = κ h`, `W = [w]×`:
/// `h e3 + (1 - cos θ)/κ² W e3 + (h - sin θ / κ)/κ² W² e3`, the two
/// coefficients by their series where `θ` is small (the closed forms cancel).
fn chord(w: [f64; 3], h: f64) -> [f64; 3] {
    let k2 = dot(w, w);
    let t2 = k2 * h * h;
    let (c1, c2) = if t2 < 1e-6 {
        // Series to θ⁶: relative error below 1e-19 at θ² = 1e-6.
        let h2 = h * h;
        (
            h2 * (0.5 - t2 / 24.0 + t2 * t2 / 720.0),
            h2 * h * (1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0),
        )
    } else {
        let k = k2.sqrt();
        let th = k * h;
        ((1.0 - th.cos()) / k2, (h - th.sin() / k) / k2)
    };
    let we3 = [w[1], -w[0], 0.0];
    let wwe3 = cross(w, we3);
    [
        c1 * we3[0] + c2 * wwe3[0],
        c1 * we3[1] + c2 * wwe3[1],
        h + c1 * we3[2] + c2 * wwe3[2],
    ]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Whether any element slot of the model has a nonzero intrinsic curvature.
fn curved(model: &Model) -> bool {
    (0..model.layout.elements).any(|e| norm(model.intrinsic_curvature(e)) > 0.0)
}

/// The stress-free shape leaving `end` at its reference position and
/// attitude: element by element, the exact shape of constant curvature-twist
/// `w0` (each slot's own, [`Model::intrinsic_curvature`]), so a rod whose
/// intrinsic curvature is piecewise constant (a spool: straight, bend,
/// straight) starts on its stress-free shape with the attitude continuous at
/// every joint. Over a slot of length `h` from node a (P0 side) to node b,
/// `q_b = q_a ⊗ exp(h w0 / 2)` and `r_b = r_a + A(q_a) ∫_0^h exp(σ [w0]×) e3 dσ`
/// (`chord`); from PL the same steps run backward. Each node's `Q` is
/// `q ⊗ (0, w0) / 2` with the `w0` of the slot it begins.
pub fn stress_free(model: &Model, end: End) -> Vec<f64> {
    let layout = model.layout;
    let mut x = vec![0.0; layout.unknowns()];
    let s = model.rod.node_s();
    let spec = match end {
        End::P0 => &model.ends.p0,
        End::PL => &model.ends.pl,
    };
    let nodes = layout.nodes();
    let last = layout.elements - 1;
    let order: Vec<usize> = if end == End::P0 {
        (0..nodes).collect()
    } else {
        (0..nodes).rev().collect()
    };
    let (mut r, mut q) = (spec.position, spec.attitude);
    let mut prev: Option<usize> = None;
    for &i in &order {
        if let Some(p) = prev {
            // The slot between nodes p and i, and its length signed along the
            // walk (`s[i] - s[p]`: a straight rod's steps as before, bit for bit).
            let w = model.intrinsic_curvature(p.min(i));
            let ds = s[i] - s[p];
            let wn = norm(w);
            let axis = if wn > 0.0 {
                w.map(|v| v / wn)
            } else {
                [1.0, 0.0, 0.0]
            };
            // Walking backward, the slot's P0-side attitude comes first.
            let turn = quat::axis_angle(axis, wn * ds);
            let (qa, c) = if ds >= 0.0 {
                (q, chord(w, ds))
            } else {
                let qa = quat::mul(q, turn);
                (qa, chord(w, -ds).map(|v| -v))
            };
            let (d1, d2, d3) = (quat::director(qa, 0), quat::director(qa, 1), tangent(qa));
            for k in 0..3 {
                r[k] += c[2] * d3[k] + c[0] * d1[k] + c[1] * d2[k];
            }
            q = if ds >= 0.0 { quat::mul(q, turn) } else { qa };
        }
        let w0 = model.intrinsic_curvature(i.min(last));
        write_node(&mut x, layout.node_offset(i), r, q, w0);
        prev = Some(i);
    }
    x
}

/// The end's prescribed position when its x, y and z are all displacements.
fn prescribed_position(model: &Model, end: End) -> Option<[f64; 3]> {
    let spec = match end {
        End::P0 => &model.ends.p0,
        End::PL => &model.ends.pl,
    };
    let mut p = [0.0; 3];
    for d in 0..3 {
        let Condition::Displacement(v) = spec.conditions[d] else {
            return None;
        };
        for k in 0..3 {
            p[k] += v * spec.axes[d][k];
        }
    }
    Some(p)
}

/// A circular arc of the rod's length from `a` to `b`, sagging toward `sag`.
pub fn arc(model: &Model, a: [f64; 3], b: [f64; 3], sag: [f64; 3]) -> Vec<f64> {
    let layout = model.layout;
    let length = model.rod.length();
    let mut x = vec![0.0; layout.unknowns()];
    let chord = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let c = norm(chord);
    let u = if c > 0.0 {
        chord.map(|v| v / c)
    } else {
        [0.0, 0.0, 1.0]
    };
    // Bending direction: the sag direction made perpendicular to the chord.
    let mut v = {
        let d = sag[0] * u[0] + sag[1] * u[1] + sag[2] * u[2];
        [sag[0] - d * u[0], sag[1] - d * u[1], sag[2] - d * u[2]]
    };
    if norm(v) < 1e-9 {
        let pick = if u[0].abs() < 0.9 {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        let d = pick[0] * u[0] + pick[1] * u[1] + pick[2] * u[2];
        v = [pick[0] - d * u[0], pick[1] - d * u[1], pick[2] - d * u[2]];
    }
    let vn = norm(v);
    let v = v.map(|t| t / vn);
    let bvec = [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ];
    // Half-angle th of the arc: sin(th) / th = c / L (bisection; c < L).
    let ratio = (c / length).clamp(0.0, 1.0 - 1e-9);
    let (mut lo, mut hi) = (1e-9f64, std::f64::consts::PI);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid.sin() / mid > ratio {
            lo = mid
        } else {
            hi = mid
        }
    }
    let th = 0.5 * (lo + hi);
    let radius = length / (2.0 * th);
    let mid = [
        0.5 * (a[0] + b[0]),
        0.5 * (a[1] + b[1]),
        0.5 * (a[2] + b[2]),
    ];
    // Frame at s = 0: P0's reference attitude turned by the shortest rotation
    // onto the arc's tangent, so that the start's roll about the tangent is the
    // reference's. A frame fixed to the arc's binormal instead can sit half a turn
    // of roll away from the reference, where the roll-gauge row of a both-pinned
    // rod, (conj(q_ref) ⊗ q)₄, has no derivative along the roll: the start's
    // Jacobian is then exactly singular (the heavy cable between two pins).
    let t0 = [
        th.cos() * u[0] + th.sin() * v[0],
        th.cos() * u[1] + th.sin() * v[1],
        th.cos() * u[2] + th.sin() * v[2],
    ];
    let qref = model.ends.p0.attitude;
    let q0 = quat::normalised(quat::mul(shortest(tangent(qref), t0), qref));
    // The tangent turns about the fixed inertial axis -b at the rate 1 / R, a
    // constant body curvature in any frame carried along rigidly.
    let w = quat::rotate_inverse(q0, bvec.map(|t| -t / radius));
    let s = model.rod.node_s();
    for (i, &si) in s.iter().enumerate() {
        let phi = -th + si / radius;
        let r = [
            mid[0] + radius * phi.sin() * u[0] + radius * (phi.cos() - th.cos()) * v[0],
            mid[1] + radius * phi.sin() * u[1] + radius * (phi.cos() - th.cos()) * v[1],
            mid[2] + radius * phi.sin() * u[2] + radius * (phi.cos() - th.cos()) * v[2],
        ];
        let q = quat::mul(quat::axis_angle(bvec, -si / radius), q0);
        write_node(&mut x, layout.node_offset(i), r, q, w);
    }
    x
}

/// The unit quaternion whose rotation matrix has columns `d1, d2, d3`.
pub fn quat_from_axes(d1: [f64; 3], d2: [f64; 3], d3: [f64; 3]) -> [f64; 4] {
    quat::from_axes(d1, d2, d3)
}

/// The rod laid on the model's seabed (`None` without one), from the foot on
/// the plane of the end nearer to it (its reference position moved along the
/// normal onto the plane) toward the other end's reference position, under
/// the full distributed loads (`solution::solve`, `docs/contact.md`, "Load
/// path"). When the other end is above the plane, the weight presses the rod
/// onto it (along `-n`) and the rod is long enough to reach that end with a
/// length left on the plane, the part that reaches it is the inextensible
/// seabed catenary's ([`seabed_catenary`]) with its tension; otherwise the rod
/// lies straight on the plane, with no internal force. Body axis 1 is
/// `n × d3`, no curvature: the first Newton iterations at load factor 0
/// supply it, and the load path ramps the end conditions from this state's
/// values to their targets.
///
/// On a bathymetry grid the rod is laid on the grid's tangent plane at the
/// point below (or above) the end nearer to the grid (the vertical foot
/// `(x, y, h(x, y))`, nearer by the grid's gap), as on that plane: the start
/// may cut the grid elsewhere, and the load path lowers the grid below it at
/// load factor 0 (`Bathymetry::shift_at`). On a grid that samples a plane
/// this is the plane's laid start.
pub fn laid(model: &Model) -> Option<Vec<f64>> {
    let tangent;
    let seabed = match model.surface()? {
        crate::contact::Surface::Plane(s) => s,
        // In a hole the rod starts along the well path ([`along_well`]).
        crate::contact::Surface::Hole(_) => return None,
        crate::contact::Surface::Grid(grid) => {
            let (a, b) = (model.ends.p0.position, model.ends.pl.position);
            let near = if grid.gap(a) <= grid.gap(b) { a } else { b };
            let foot = [near[0], near[1], grid.height_at(near[0], near[1])];
            let n = grid.normal_at(near[0], near[1]);
            tangent = Seabed::tangent_plane(foot, n);
            &tangent
        }
    };
    let n = seabed.normal();
    let (a, b) = (model.ends.p0.position, model.ends.pl.position);
    let (from, to, from_p0) = if seabed.gap(a) <= seabed.gap(b) {
        (a, b, true)
    } else {
        (b, a, false)
    };
    let foot = |r: [f64; 3]| {
        let g = seabed.gap(r);
        [r[0] - g * n[0], r[1] - g * n[1], r[2] - g * n[2]]
    };
    let (p, q) = (foot(from), foot(to));
    let chord = sub(q, p);
    let length = model.rod.length();
    let span = norm(chord);
    let e = if span > 1e-9 * length {
        chord.map(|v| v / span)
    } else {
        seabed.tangents().0
    };
    let weight = total_weight(model);
    let w = -dot(weight, n);
    let along = norm(sub(weight, n.map(|v| -w * v)));
    let height = seabed.gap(to);
    let catenary = (w > 0.0 && along <= 1e-9 * w && height > 1e-9 * length)
        .then(|| seabed_catenary(length, span, height))
        .flatten();
    // Distance u from the foot: position, unit tangent (increasing u) and
    // tension vector, from the catenary parameter a = H / w (m).
    let shape = |u: f64| -> ([f64; 3], [f64; 3], [f64; 3]) {
        let Some(a) = catenary else {
            let r = [p[0] + u * e[0], p[1] + u * e[1], p[2] + u * e[2]];
            return (r, e, [0.0; 3]);
        };
        let grounded = length - (height * height + 2.0 * a * height).sqrt();
        let sigma = (u - grounded).max(0.0);
        let x = u.min(grounded) + a * (sigma / a).asinh();
        let z = (a * a + sigma * sigma).sqrt() - a;
        let l = (a * a + sigma * sigma).sqrt();
        let mut r = [0.0; 3];
        let mut t = [0.0; 3];
        let mut f = [0.0; 3];
        for k in 0..3 {
            r[k] = p[k] + x * e[k] + z * n[k];
            t[k] = (a * e[k] + sigma * n[k]) / l;
            f[k] = w * (a * e[k] + sigma * n[k]);
        }
        (r, t, f)
    };
    let layout = model.layout;
    let mut x = vec![0.0; layout.unknowns()];
    for (i, &si) in model.rod.node_s().iter().enumerate() {
        let u = if from_p0 { si } else { length - si };
        let (r, t, f) = shape(u);
        // The tangent runs from P0 to PL; the internal force is the tension
        // along it.
        let sign = if from_p0 { 1.0 } else { -1.0 };
        let d3 = t.map(|v| sign * v);
        let c = crate::vec3::cross(n, d3);
        let d1 = c.map(|v| v / norm(c));
        let d2 = crate::vec3::cross(d3, d1);
        let o = layout.node_offset(i);
        write_node(&mut x, o, r, quat::from_axes(d1, d2, d3), [0.0; 3]);
        for k in 0..3 {
            x[o + 11 + k] = sign * f[k];
        }
    }
    Some(x)
}

/// The parameter `a = H / w` (m) of the inextensible catenary of length
/// `length` hanging between two points `span` apart horizontally and
/// `height` apart vertically: the root of `2 a sinh(span / (2 a)) =
/// sqrt(length² - height²)`, by bisection on `ln a` (the left side falls
/// from infinity to `span` as `a` rises). `None` unless the rod is longer
/// than the chord and the span is not zero. The solver's own, apart from
/// the closed form it is verified against (`exact::catenary`, built only
/// with the `verification` feature).
fn free_catenary(length: f64, span: f64, height: f64) -> Option<f64> {
    let slack = ((length - height) * (length + height)).sqrt();
    if span.is_nan() || span <= 0.0 || slack.is_nan() || slack <= span * (1.0 + 1e-12) {
        return None;
    }
    // 2 a sinh(span / 2a) - slack, decreasing in a (infinite where sinh
    // overflows).
    let f = |ln_a: f64| {
        let a = ln_a.exp();
        2.0 * a * (span / (2.0 * a)).sinh() - slack
    };
    let (mut lo, mut hi) = ((1e-6 * span).ln(), (1e9 * length).ln());
    if f(lo) <= 0.0 || f(hi) >= 0.0 {
        return None;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some((0.5 * (lo + hi)).exp())
}

/// The sum of the model's weight effects (N/m, inertial axes).
fn total_weight(model: &Model) -> [f64; 3] {
    let mut weight = [0.0; 3];
    for effect in &model.effects {
        if let Effect::Weight { per_length } = effect {
            for k in 0..3 {
                weight[k] += per_length[k];
            }
        }
    }
    weight
}

/// The rod hanging between its two prescribed end positions as the
/// inextensible catenary of its length under its weight (the sum of the
/// model's weight effects), with the catenary's tension as internal force,
/// body axis 1 normal to the catenary's plane and no curvature: a start
/// for a slack cable whose unloaded state (between pins, a buckled
/// elastica) the first thousandth of its weight already turns into a
/// hanging line, where the load path from it may not reach full load
/// (`solution::solve` tries it, with the distributed loads held, after the
/// stress-free starts and the isotropic companion). `None` without a
/// weight, on a model with a seabed or a wellbore (their own starts),
/// unless all three position components are prescribed at both ends, or
/// when no catenary exists (`free_catenary`: the ends on one vertical, or
/// the rod no longer than the chord).
pub fn hanging(model: &Model) -> Option<Vec<f64>> {
    if model.surface().is_some() {
        return None;
    }
    let fixed = |c: &[Condition; 6]| {
        c[..3]
            .iter()
            .all(|c| matches!(c, Condition::Displacement(_)))
    };
    if !fixed(&model.ends.p0.conditions) || !fixed(&model.ends.pl.conditions) {
        return None;
    }
    let weight = total_weight(model);
    let w = norm(weight);
    if w.is_nan() || w <= 0.0 {
        return None;
    }
    let up = weight.map(|v| -v / w);
    let a0 = target_position(model, End::P0, [0.0; 3]);
    let chord = sub(target_position(model, End::PL, [0.0; 3]), a0);
    let length = model.rod.length();
    let height = dot(chord, up);
    let level = sub(chord, up.map(|v| height * v));
    let span = norm(level);
    if span.is_nan() || span <= 1e-9 * length {
        return None;
    }
    let e = level.map(|v| v / span);
    let a = free_catenary(length, span, height)?;
    // The vertex's horizontal distance from P0 (it may lie outside the
    // span) and the slope there, `sinh(x0 / a)`.
    let x0 = 0.5 * span - a * (height / length).atanh();
    let s0 = (x0 / a).sinh();
    let d1 = crate::vec3::cross(up, e);
    let layout = model.layout;
    let mut x = vec![0.0; layout.unknowns()];
    for (i, &si) in model.rod.node_s().iter().enumerate() {
        // From P0, s = a (sinh((x - x0) / a) + sinh(x0 / a)).
        let sh = si / a - s0;
        let ch = (1.0 + sh * sh).sqrt();
        let (xi, zi) = (x0 + a * sh.asinh(), a * (ch - (1.0 + s0 * s0).sqrt()));
        let r: [f64; 3] = std::array::from_fn(|k| a0[k] + xi * e[k] + zi * up[k]);
        let t: [f64; 3] = std::array::from_fn(|k| (e[k] + sh * up[k]) / ch);
        let d2 = crate::vec3::cross(t, d1);
        let o = layout.node_offset(i);
        write_node(&mut x, o, r, quat::from_axes(d1, d2, t), [0.0; 3]);
        // The tension along the tangent, `H cosh = w a ch`.
        for k in 0..3 {
            x[o + 11 + k] = w * a * ch * t[k];
        }
    }
    Some(x)
}

/// The rod along the well path of the model's wellbore (`None` without
/// one): node `i` at arc length `s0 + s_i` along the path, `s0` the foot of
/// P0's reference position on it, its tangent the path's (P0 up the hole),
/// body axis 1 carried along the path without twist from P0's attitude
/// (parallel transport), the body curvature the path's, and the internal
/// force the distributed loads below the node hang from it (the tension of
/// a string hanging free from P0; the first Newton iterations at load
/// factor 0 supply the rest). Every node is on the path's axis, inside the
/// hole, so the load path starts with the hole's own clearance
/// (`Wellbore::clearance_at`).
pub fn along_well(model: &Model) -> Option<Vec<f64>> {
    let hole = model.wellbore()?;
    let s0 = hole.project(model.ends.p0.position).s;
    let layout = model.layout;
    let length = model.rod.length();
    let weight = total_weight(model);
    let mut x = vec![0.0; layout.unknowns()];
    let a = model.ends.p0.attitude;
    let (_, t_top) = hole.at(s0);
    let seed = quat::director(a, 0);
    let along = dot(seed, t_top);
    let mut d1 = sub(seed, t_top.map(|v| along * v));
    if norm(d1) < 1e-6 {
        let e = if t_top[0].abs() < 0.9 {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        d1 = cross(t_top, e);
    }
    let l = norm(d1);
    d1 = d1.map(|v| v / l);
    let mut previous = t_top;
    for (i, &si) in model.rod.node_s().iter().enumerate() {
        let s = s0 + si;
        let (r, t) = hole.at(s);
        // Parallel transport of d1 from the previous tangent to this one.
        let axis = cross(previous, t);
        let sine = norm(axis);
        if sine > 1e-15 {
            let angle = sine.atan2(dot(previous, t));
            d1 = quat::rotate(quat::axis_angle(axis.map(|v| v / sine), angle), d1);
            let off = dot(d1, t);
            d1 = sub(d1, t.map(|v| off * v));
            let l = norm(d1);
            d1 = d1.map(|v| v / l);
        }
        previous = t;
        let d2 = cross(t, d1);
        // The path's rate of turning, `t × dt/ds`, in the body axes.
        let h = 1e-3;
        let (_, ta) = hole.at(s - h);
        let (_, tb) = hole.at(s + h);
        let dt = sub(tb, ta).map(|v| v / (2.0 * h));
        let omega = cross(t, dt);
        let w = [dot(omega, d1), dot(omega, d2), 0.0];
        let o = layout.node_offset(i);
        write_node(&mut x, o, r, quat::from_axes(d1, d2, t), w);
        for k in 0..3 {
            x[o + 11 + k] = (length - si) * weight[k];
        }
    }
    Some(x)
}

/// The parameter `a = H / w` (m) of the inextensible seabed catenary of a
/// line of length `length` from a foot on the plane to a point `height`
/// above it and `span` away along it, with a length left on the plane
/// (m): the root of `L - Ls + a asinh(Ls / a) = span`,
/// `Ls = sqrt(height² + 2 a height)` the suspended length, by bisection
/// (the left side increases with `a`). `None` when no such catenary exists:
/// the line too short to keep a length on the plane, or slack enough to
/// hang straight down with length to spare.
pub fn seabed_catenary(length: f64, span: f64, height: f64) -> Option<f64> {
    let f = |a: f64| {
        let ls = (height * height + 2.0 * a * height).sqrt();
        length - ls + a * (ls / a).asinh() - span
    };
    let (mut lo, mut hi) = (
        1e-12 * length,
        (length * length - height * height) / (2.0 * height),
    );
    if !(hi > lo && f(lo) < 0.0 && f(hi) > 0.0) {
        return None;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// The starting state the strategy picks for this model's end conditions.
pub fn strategy(model: &Model) -> (Vec<f64>, StartKind) {
    if let (Some(a), Some(b)) = (
        prescribed_position(model, End::P0),
        prescribed_position(model, End::PL),
    ) {
        let mut sag = [0.0; 3];
        for e in &model.effects {
            if let Effect::Weight { per_length } = e {
                for k in 0..3 {
                    sag[k] += per_length[k];
                }
            }
        }
        if norm(sag) == 0.0 {
            // No distributed load: sag along P0's reference d1.
            let q = model.ends.p0.attitude;
            sag = [
                q[0] * q[0] + q[1] * q[1] - q[2] * q[2] - q[3] * q[3],
                2.0 * (q[1] * q[2] + q[0] * q[3]),
                2.0 * (q[1] * q[3] - q[0] * q[2]),
            ];
        }
        return (arc(model, a, b, sag), StartKind::Arc);
    }
    let count = |c: &[Condition; 6]| c.iter().filter(|c| c.restrains()).count();
    if count(&model.ends.p0.conditions) >= count(&model.ends.pl.conditions) {
        (tensioned(model, End::P0), StartKind::FromP0)
    } else {
        (tensioned(model, End::PL), StartKind::FromPL)
    }
}

/// The axial tension `N` (N) of a straight rod along the unit `tangent` that
/// best meets the prescribed end forces along it (least squares over the force
/// rows: `n(L) · a` at PL, `-n(0) · a` at P0, dead or follower along the
/// tangent), when that tension is positive.
fn end_tension(model: &Model, tangent_dir: [f64; 3]) -> Option<f64> {
    let (mut num, mut den) = (0.0, 0.0);
    for (spec, side) in [(&model.ends.p0, -1.0), (&model.ends.pl, 1.0)] {
        for d in 0..3 {
            let Condition::Load { value, frame } = spec.conditions[d] else {
                continue;
            };
            let c = side
                * match frame {
                    LoadFrame::Dead => dot(tangent_dir, spec.axes[d]),
                    // Body axes of a straight rod: only d3 is along the tangent.
                    LoadFrame::Follower => f64::from(u8::from(d == 2)),
                };
            num += c * value;
            den += c * c;
        }
    }
    let tension = num / den;
    (den > 0.0 && tension.is_finite() && tension > 0.0).then_some(tension)
}

/// The stress-free shape leaving `end`, carrying the end forces' axial tension
/// when the shape is straight and that tension is positive. A straight rod
/// under a uniform tension along its tangent is an exact equilibrium of the
/// unloaded problem, so the load path may start from it: the tension then
/// stays on (its end rows start at their targets) while the other loads ramp.
/// Ramping the tension from zero instead starts a taut cable (`T L² / A` up to
/// 1e12 in `tests/cable.rs`) as a floppy beam whose scaled Jacobian is
/// numerically singular at zero load.
pub fn tensioned(model: &Model, end: End) -> Vec<f64> {
    let mut x = stress_free(model, end);
    if curved(model) {
        return x;
    }
    let spec = match end {
        End::P0 => &model.ends.p0,
        End::PL => &model.ends.pl,
    };
    let t = tangent(spec.attitude);
    if let Some(tension) = end_tension(model, t) {
        let layout = model.layout;
        for i in 0..layout.nodes() {
            let o = layout.node_offset(i);
            for k in 0..3 {
                x[o + 11 + k] = tension * t[k];
            }
        }
    }
    x
}

/// Number of unknowns per node, re-exported for callers building states by hand.
pub const NODE: usize = NODE_UNKNOWNS;

/// Starting states in the order the strategy tries them: its first choice, then
/// the stress-free shape from the other end, then (when both ends prescribe
/// some position) the Hermite curve between the prescribed poses.
pub fn candidates(model: &Model) -> Vec<(Vec<f64>, StartKind)> {
    let first = strategy(model);
    let mut out = vec![];
    let kind = first.1;
    out.push(first);
    for other in [StartKind::FromP0, StartKind::FromPL] {
        if other != kind {
            let end = if other == StartKind::FromP0 {
                End::P0
            } else {
                End::PL
            };
            out.push((tensioned(model, end), other));
        }
    }
    // Positions prescribed at both ends but not all three at both (the arc's
    // case): a curve between the prescribed poses.
    let prescribes = |c: &[Condition; 6]| {
        c[..3]
            .iter()
            .any(|c| matches!(c, Condition::Displacement(_)))
    };
    if prescribes(&model.ends.p0.conditions)
        && prescribes(&model.ends.pl.conditions)
        && let Some(x) = hermite(model)
    {
        out.push((x, StartKind::Hermite));
    }
    out
}

/// The cantilever a boundary-condition homotopy starts from: `end` clamped at its
/// reference pose, the other end free, the same rod, effects and scheme. Its
/// equilibrium under the full distributed loads is the start from which the real
/// end rows are ramped (`solution::solve`).
pub fn cantilever(model: &Model, end: End) -> Option<Model> {
    use crate::ends::{EndConditions, LoadFrame};
    let mut ends = model.ends.clone();
    let (held, other) = match end {
        End::P0 => (&mut ends.p0, End::PL),
        End::PL => (&mut ends.pl, End::P0),
    };
    for d in 0..6 {
        held.conditions[d] = if d < 3 {
            let a = held.axes[d];
            Condition::Displacement(
                a[0] * held.position[0] + a[1] * held.position[1] + a[2] * held.position[2],
            )
        } else {
            Condition::Displacement(0.0)
        };
    }
    let free = match other {
        End::P0 => &mut ends.p0,
        End::PL => &mut ends.pl,
    };
    free.conditions = [Condition::Load {
        value: 0.0,
        frame: LoadFrame::Dead,
    }; 6];
    let ends = EndConditions {
        p0: ends.p0,
        pl: ends.pl,
        gauge: false,
    };
    Model::with_scheme(model.rod.clone(), ends, model.effects.clone(), model.scheme).ok()
}

/// The isotropic companion of a both-pinned model whose roll about the chord
/// is left free by its ends but is no gauge only because a section has
/// `A != B`: the same mesh, ends and effects with each section's bending
/// stiffnesses replaced by their geometric mean `sqrt(A B)` (torsion kept), so
/// that the roll gauge closes that rotation. `None` for any other model (or
/// when the companion's mesh would not be the model's: two sections that
/// differ only by `A` and `B` swapped would lose their joint).
///
/// The unloaded problem at the start of a load path leaves such a model the
/// rigid rotation about the chord, which nothing closes when `A != B`, so
/// every start meets a singular Jacobian at load fraction 0; the companion's
/// equilibrium under the full loads, which hold that rotation, is a start
/// for the model's own Newton at full load (`solution::solve`).
pub fn isotropic_companion(model: &Model) -> Option<Model> {
    let rod = &model.rod;
    // Both positions prescribed and every rotation direction loaded: the
    // ends leave the rotation about the chord free (`ends::resolve`'s gauge).
    let loads_only = |spec: &crate::ends::EndSpec| {
        spec.conditions[3..]
            .iter()
            .all(|c| matches!(c, Condition::Load { .. }))
    };
    let pinned = [End::P0, End::PL]
        .iter()
        .all(|&end| prescribed_position(model, end).is_some())
        && loads_only(&model.ends.p0)
        && loads_only(&model.ends.pl);
    let anisotropic = (0..rod.elements()).any(|e| !rod.section(e).is_isotropic());
    if !pinned || !anisotropic || model.layout.gauge {
        return None;
    }
    let slots = rod.element_slots();
    let lengths = slots.iter().map(|&e| rod.element_length(e)).collect();
    let sections = slots
        .iter()
        .map(|&e| {
            let k = rod.section(e);
            crate::rod::Section::isotropic((k.a * k.b).sqrt(), k.c)
        })
        .collect();
    // The same joints: where the sections change, and where the intrinsic
    // curvature does (`Rod::joints_before`).
    let iso = crate::rod::Rod::with_joints_before(lengths, sections, rod.joints_before()).ok()?;
    let mut ends = model.ends.clone();
    ends.gauge = true;
    let companion = Model::with_scheme(iso, ends, model.effects.clone(), model.scheme).ok()?;
    let same_mesh = companion.layout.gauge
        && companion.layout.nodes() == model.layout.nodes()
        && companion.layout.unknowns() == model.layout.unknowns() + 1;
    same_mesh.then_some(companion)
}

/// The end the strategy grows the rod from (the one with more displacements).
pub fn anchor_end(model: &Model) -> End {
    let count = |c: &[Condition; 6]| c.iter().filter(|c| c.restrains()).count();
    if count(&model.ends.p0.conditions) >= count(&model.ends.pl.conditions) {
        End::P0
    } else {
        End::PL
    }
}

/// The shortest rotation taking unit `a` to unit `b`.
fn shortest(a: [f64; 3], b: [f64; 3]) -> [f64; 4] {
    let c = dot(a, b);
    let x = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    if c < -1.0 + 1e-12 {
        // Half turn about any axis perpendicular to a.
        let p = if a[0].abs() < 0.9 {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        let d = dot(p, a);
        let axis = sub(p, a.map(|v| v * d));
        let n = norm(axis);
        return quat::axis_angle(axis.map(|v| v / n), std::f64::consts::PI);
    }
    quat::normalised([1.0 + c, x[0], x[1], x[2]])
}

/// The end's reference position with each prescribed translation component
/// replaced by its target (components along the end's axes).
fn target_position(model: &Model, end: End, from: [f64; 3]) -> [f64; 3] {
    let spec = match end {
        End::P0 => &model.ends.p0,
        End::PL => &model.ends.pl,
    };
    let mut p = from;
    for d in 0..3 {
        if let Condition::Displacement(v) = spec.conditions[d] {
            let a = spec.axes[d];
            let cur = dot(a, p);
            for k in 0..3 {
                p[k] += (v - cur) * a[k];
            }
        }
    }
    p
}

/// A cubic Hermite curve between the end poses the conditions prescribe (the
/// stress-free shape supplies what they leave open), with the end tangents of
/// the reference attitudes, sagged along the net distributed load (or a fixed
/// perpendicular) and rescaled so that its length is the rod's. Attitudes follow
/// by parallel transport from P0's reference attitude. `None` when no such curve
/// of length L exists (the ends farther apart than the rod is long).
pub fn hermite(model: &Model) -> Option<Vec<f64>> {
    let layout = model.layout;
    let length = model.rod.length();
    let base = stress_free(model, anchor_end(model));
    let o_l = layout.node_offset(layout.elements);
    let a = target_position(model, End::P0, {
        let o = layout.node_offset(0);
        [base[o], base[o + 1], base[o + 2]]
    });
    let b = target_position(model, End::PL, [base[o_l], base[o_l + 1], base[o_l + 2]]);
    let t0 = tangent(model.ends.p0.attitude);
    let t1 = tangent(model.ends.pl.attitude);
    let sag = total_weight(model);
    let chord = sub(b, a);
    let c = norm(chord);
    if c > length {
        return None;
    }
    let u_chord = if c > 0.0 { chord.map(|v| v / c) } else { t0 };
    let mut v = sub(sag, u_chord.map(|x| x * dot(sag, u_chord)));
    if norm(v) < 1e-9 * (1.0 + norm(sag)) {
        let pick = if u_chord[0].abs() < 0.9 {
            [1.0, 0.0, 0.0]
        } else {
            [0.0, 1.0, 0.0]
        };
        v = sub(pick, u_chord.map(|x| x * dot(pick, u_chord)));
    }
    let vn = norm(v);
    let v = v.map(|x| x / vn);
    let curve = |tl: f64, sigma: f64, u: f64| -> [f64; 3] {
        let (h00, h10, h01, h11) = (
            2.0 * u * u * u - 3.0 * u * u + 1.0,
            u * u * u - 2.0 * u * u + u,
            -2.0 * u * u * u + 3.0 * u * u,
            u * u * u - u * u,
        );
        let bump = 4.0 * u * (1.0 - u) * sigma;
        std::array::from_fn(|k| {
            h00 * a[k] + h10 * tl * t0[k] + h01 * b[k] + h11 * tl * t1[k] + bump * v[k]
        })
    };
    let samples = 2000;
    let arc = |tl: f64, sigma: f64| -> f64 {
        let mut s = 0.0;
        let mut prev = curve(tl, sigma, 0.0);
        for i in 1..=samples {
            let p = curve(tl, sigma, i as f64 / samples as f64);
            s += norm(sub(p, prev));
            prev = p;
        }
        s
    };
    // Tangent scale: the chord (at least a tenth of L); then the sag that makes
    // the length L, or a shorter tangent scale when even no sag is too long.
    let mut tl = c.max(0.1 * length);
    let sigma;
    if arc(tl, 0.0) > length {
        let (mut lo, mut hi) = (0.0, tl);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if arc(mid, 0.0) > length {
                hi = mid
            } else {
                lo = mid
            }
        }
        tl = lo;
        sigma = 0.0;
        if (arc(tl, 0.0) - length).abs() > 1e-6 * length {
            return None;
        }
    } else {
        let (mut lo, mut hi) = (0.0, length);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if arc(tl, mid) < length {
                lo = mid
            } else {
                hi = mid
            }
        }
        sigma = 0.5 * (lo + hi);
    }
    // Arc-length table, then nodes at the rod's s values.
    let mut table = Vec::with_capacity(samples + 1);
    let mut s_acc = 0.0;
    let mut prev = curve(tl, sigma, 0.0);
    table.push((0.0, 0.0));
    for i in 1..=samples {
        let u = i as f64 / samples as f64;
        let p = curve(tl, sigma, u);
        s_acc += norm(sub(p, prev));
        prev = p;
        table.push((s_acc, u));
    }
    let scale = length / s_acc;
    let u_at = |s: f64| -> f64 {
        let target = s / scale;
        let j = table
            .partition_point(|(si, _)| *si < target)
            .clamp(1, samples);
        let (s0, u0) = table[j - 1];
        let (s1, u1) = table[j];
        if s1 > s0 {
            u0 + (target - s0) / (s1 - s0) * (u1 - u0)
        } else {
            u1
        }
    };
    let s = model.rod.node_s();
    let du = 1e-6;
    let mut x = vec![0.0; layout.unknowns()];
    let mut q = model.ends.p0.attitude;
    let mut d_prev = tangent(q);
    let mut qs = Vec::with_capacity(s.len());
    let mut rs = Vec::with_capacity(s.len());
    for &si in &s {
        let u = u_at(si).clamp(0.0, 1.0);
        let (ua, ub) = ((u - du).max(0.0), (u + du).min(1.0));
        let d = sub(curve(tl, sigma, ub), curve(tl, sigma, ua));
        let dn = norm(d);
        let d3 = if dn > 0.0 { d.map(|v| v / dn) } else { d_prev };
        q = quat::normalised(quat::mul(shortest(d_prev, d3), q));
        d_prev = d3;
        qs.push(q);
        rs.push(curve(tl, sigma, u));
    }
    for i in 0..s.len() {
        let (j0, j1) = (i.saturating_sub(1), (i + 1).min(s.len() - 1));
        let ds = s[j1] - s[j0];
        let mut dq: [f64; 4] = std::array::from_fn(|k| (qs[j1][k] - qs[j0][k]) / ds);
        let along: f64 = (0..4).map(|k| dq[k] * qs[i][k]).sum();
        for k in 0..4 {
            dq[k] -= along * qs[i][k];
        }
        let o = layout.node_offset(i);
        x[o..o + 3].copy_from_slice(&rs[i]);
        x[o + 3..o + 7].copy_from_slice(&qs[i]);
        x[o + 7..o + 11].copy_from_slice(&dq);
    }
    Some(x)
}

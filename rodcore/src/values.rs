//! Quantities read off a solved state: end poses and the loads the supports
//! apply, in inertial axes.

use crate::layout::NODE_UNKNOWNS;
use crate::model::Model;
use crate::quat;

/// `Log(q ⊗ conj(qr))` in inertial axes (rad), `q` and `-q` alike.
pub fn rotation_vector(q: [f64; 4], qr: [f64; 4]) -> [f64; 3] {
    let p = quat::mul(q, [qr[0], -qr[1], -qr[2], -qr[3]]);
    let sign = if p[0] >= 0.0 { 1.0 } else { -1.0 };
    let u = [p[1], p[2], p[3]];
    let s = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
    if s == 0.0 {
        return [0.0; 3];
    }
    let k = 2.0 * sign * s.atan2(p[0].abs()) / s;
    u.map(|v| k * v)
}

/// `A(q) v`.
pub fn rotate(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
    quat::rotate(q, v)
}

/// The attitude, curvature-twist and body moment at node `i`: the unit
/// `q / |q|`, `w = 2 vec(conj(q) ⊗ Q) / |q|²` (exact for the unnormalised
/// unknown) and `M = K (w - w0)`, with the section and the intrinsic
/// curvature of the element slot the node begins (the last slot's for the
/// last node). The one derivation behind
/// [`moment`], the reported end moments and [`crate::solution::Solution::nodes`],
/// so that the end moment reported for PL is its node's.
pub fn node_moment(model: &Model, x: &[f64], i: usize) -> NodeMoment {
    let o = model.layout.node_offset(i);
    let qraw = [x[o + 3], x[o + 4], x[o + 5], x[o + 6]];
    let dq = [x[o + 7], x[o + 8], x[o + 9], x[o + 10]];
    let q2: f64 = qraw.iter().map(|v| v * v).sum();
    let p = quat::mul(quat::conj(qraw), dq);
    let w = [2.0 * p[1] / q2, 2.0 * p[2] / q2, 2.0 * p[3] / q2];
    let e = i.min(model.layout.elements - 1);
    let k = model.rod.section(e).as_array();
    let w0 = model.intrinsic_curvature(e);
    let body = [
        k[0] * (w[0] - w0[0]),
        k[1] * (w[1] - w0[1]),
        k[2] * (w[2] - w0[2]),
    ];
    let q = quat::normalised(qraw);
    NodeMoment {
        q,
        curvature: w,
        body,
        inertial: quat::rotate(q, body),
    }
}

/// What [`node_moment`] reads off one node.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NodeMoment {
    /// The unit attitude `q / |q|`.
    pub q: [f64; 4],
    /// Curvature-twist `w`, body axes (1/m).
    pub curvature: [f64; 3],
    /// Internal moment `K (w - w0)`, body axes (N m).
    pub body: [f64; 3],
    /// The same in inertial axes (N m).
    pub inertial: [f64; 3],
}

/// Inertial internal moment at node `i` (N m): [`node_moment`]'s.
pub fn moment(model: &Model, x: &[f64], i: usize) -> [f64; 3] {
    node_moment(model, x, i).inertial
}

/// The 24 end values of a state: for P0 and PL, position (m), rotation vector
/// relative to the end's reference attitude (rad), and the force (N) and moment
/// (N m) the support applies, all in inertial axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EndValues {
    /// Position of P0 and of PL (m).
    pub position: [[f64; 3]; 2],
    /// Rotation vector `Log(q ⊗ conj(q_ref))` of P0 and of PL relative to their
    /// reference attitudes (rad).
    pub rotation: [[f64; 3]; 2],
    /// Force the support applies to the rod at P0 (`-n(0)`) and at PL (`n(L)`) (N),
    /// less the rigid seabed's share of it at an end prescribed along the
    /// seabed's normal and resting on it (`contact::anchor_shares`).
    pub force: [[f64; 3]; 2],
    /// Moment the support applies to the rod at P0 (`-m(0)`) and at PL (`m(L)`) (N m).
    pub moment: [[f64; 3]; 2],
}

impl EndValues {
    /// The end values of state `x` (the unknowns of `model`'s layout).
    pub fn of(model: &Model, x: &[f64]) -> EndValues {
        let layout = model.layout;
        let mut v = EndValues {
            position: [[0.0; 3]; 2],
            rotation: [[0.0; 3]; 2],
            force: [[0.0; 3]; 2],
            moment: [[0.0; 3]; 2],
        };
        for (j, (node, qr, side)) in [
            (0, model.ends.p0.attitude, -1.0),
            (layout.elements, model.ends.pl.attitude, 1.0),
        ]
        .into_iter()
        .enumerate()
        {
            let o = layout.node_offset(node);
            let s = &x[o..o + NODE_UNKNOWNS];
            v.position[j] = [s[0], s[1], s[2]];
            v.rotation[j] = rotation_vector([s[3], s[4], s[5], s[6]], qr);
            v.force[j] = [side * s[11], side * s[12], side * s[13]];
            v.moment[j] = moment(model, x, node).map(|m| side * m);
        }
        // The rigid seabed's share of an end's support is the seabed's, not
        // the support's (`contact::anchor_shares`).
        for (node, p, _) in crate::contact::anchor_shares(model, x) {
            let Some(surface) = model.surface() else {
                break;
            };
            let o = layout.node_offset(node);
            let n = surface.normal_at([x[o], x[o + 1], x[o + 2]]);
            let j = usize::from(node != 0);
            for (f, nk) in v.force[j].iter_mut().zip(n) {
                *f -= p * nk;
            }
        }
        v
    }
}

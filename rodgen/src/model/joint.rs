//! The joint (`docs/discretisation.md`, "Joints"): a zero-length element between
//! two coincident nodes where the section changes.
//!
//! Every element computes its end moments from the nodal curvature unknown `Q`
//! with its own stiffness, so at a node shared by two sections of different `K`
//! the two elements would see different moments there: a spurious point moment
//! `(K_b - K_a) w`. A joint instead gives each side its own node and ties them:
//! position, attitude and internal force are continuous, and so is the internal
//! MOMENT (not the curvature), `A(q_b) K_b (w_b - w0_b) = A(q_a) K_a (w_a - w0_a)`,
//! each side with its own stiffness and intrinsic curvature (a joint also
//! sits where only the intrinsic curvature changes: a spool's bend).
//! The fourth `Q` condition, `q_b · Q_b = q_a · Q_a`, continues the one
//! component of `Q` that is not curvature, so a joint between equal sections is
//! the identity (`Q_b = Q_a`) and changes nothing.
//!
//! Its 14 rows sit in the element slots of the same name (position, attitude,
//! normalisation, force, moment) and have the same units, so the joint is an
//! element to the layout, the row scales and the banded solver.

use super::NodeVars;
use super::algebra::*;
use super::element::moment;
use crate::expr::Ex;
use crate::kernel::{Family, Kernel};

/// Parameters `[A_a, B_a, C_a, A_b, B_b, C_b, w0a1, w0a2, w0a3, w0b1, w0b2,
/// w0b3]`: the stiffness on the P0 side (node a), on the PL side (node b), and
/// the intrinsic curvature on each side (zero without that effect).
fn joint(x: &[Ex], p: &[Ex]) -> Vec<Ex> {
    let (a, b) = (NodeVars::at(x, 0), NodeVars::at(x, 14));
    let ka = v3(&p[0..3]);
    let kb = v3(&p[3..6]);
    let (w0a, w0b) = (v3(&p[6..9]), v3(&p[9..12]));
    // m = A(q) K (w - w0) = A(q) K w - A(q) K w0 on each side.
    let elastic = |node: &NodeVars, k: V3, w0: V3| {
        let kw0 = [k[0] * w0[0], k[1] * w0[1], k[2] * w0[2]];
        sub(moment(node, k), mat_vec(rot(node.q), kw0))
    };
    let mut rows = Vec::with_capacity(14);
    rows.extend(sub(b.r, a.r));
    rows.extend(sub(b.q, a.q));
    rows.push(dot(b.q, b.dq) - dot(a.q, a.dq));
    rows.extend(sub(b.n, a.n));
    rows.extend(sub(elastic(&b, kb, w0b), elastic(&a, ka, w0a)));
    rows
}

pub fn kernels() -> Vec<Kernel> {
    vec![
        Kernel::new(
            "joint",
            Family::Element,
            "Zero-length joint at a change of section or intrinsic curvature: r, q, n and the internal moment continuous.",
            &[
                ("A_a", "N m^2"),
                ("B_a", "N m^2"),
                ("C_a", "N m^2"),
                ("A_b", "N m^2"),
                ("B_b", "N m^2"),
                ("C_b", "N m^2"),
                ("w0a1", "1/m"),
                ("w0a2", "1/m"),
                ("w0a3", "1/m"),
                ("w0b1", "1/m"),
                ("w0b2", "1/m"),
                ("w0b3", "1/m"),
            ],
            joint,
        )
        // A joint is the whole element at a change of section: its block is
        // zero on entry.
        .with_set_block()
        // The schemes share the nodal unknowns, so one joint serves them all.
        .in_schemes(&["midpoint", "hermite4", "hermite6"]),
    ]
}

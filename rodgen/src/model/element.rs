//! The bare rod's element equations (`docs/discretisation.md`, "Element equations").

use super::algebra::*;
use super::{NodeVars, stiff};
use crate::expr::Ex;
use crate::kernel::{Family, Kernel};

/// Inertial internal moment at a node: `m = A(q) K 2G(q)Q`.
pub fn moment(node: &NodeVars, k: V3) -> V3 {
    mat_vec(rot(node.q), stiff(k, curvature(node.q, node.dq)))
}

/// The element-averaged tangent `d3(qbar) / |qbar|²`.
pub fn mean_tangent(a: &NodeVars, b: &NodeVars) -> V3 {
    let qbar = mean(a.q, b.q);
    let d3 = col(rot(qbar), 2);
    let nq = dot(qbar, qbar);
    d3.map(|x| x / nq)
}

fn base(x: &[Ex], p: &[Ex]) -> Vec<Ex> {
    let (a, b) = (NodeVars::at(x, 0), NodeVars::at(x, 14));
    let h = p[0];
    let k = [p[1], p[2], p[3]];
    let t = mean_tangent(&a, &b);
    let qbar = mean(a.q, b.q);
    let dqbar = mean(a.dq, b.dq);
    let nbar = mean(a.n, b.n);
    let position = sub(sub(b.r, a.r), scale(h, t));
    // `q · Q = 0` at every node (row 7 at node b; the P0 closure holds node 0),
    // and the attitude rows step along the part of `Qbar` normal to `qbar`,
    // which keeps `|qb| = |qa|` exactly. The element average `qbar · Qbar = 0`
    // left the nodal `q · Q` an undamped odd-even mode that alternated the
    // nodal moment of a taut cable (docs/discretisation.md). The attitude rows
    // are multiplied through by `|qbar|²`: polynomial rows kept Newton
    // converging from a straight start where the quotient did not.
    let nq = dot(qbar, qbar);
    let attitude = sub(
        scale(nq, sub(b.q, a.q)),
        scale(h, sub(scale(nq, dqbar), scale(dot(qbar, dqbar), qbar))),
    );
    let normalisation = dot(b.q, b.dq);
    let force = sub(b.n, a.n);
    let m = add(
        sub(moment(&b, k), moment(&a, k)),
        cross(sub(b.r, a.r), nbar),
    );
    let mut rows = Vec::with_capacity(14);
    rows.extend(position);
    rows.extend(attitude);
    rows.push(normalisation);
    rows.extend(force);
    rows.extend(m);
    rows
}

/// The bare rod begins every element of the default scheme (a `set_block`
/// copy) and runs in lane copies (the landing string and most scenes).
pub fn kernels() -> Vec<Kernel> {
    vec![
        Kernel::new(
            "base",
            Family::Element,
            "The bare Kirchhoff rod: position, attitude, normalisation, force and moment balance.",
            &[("h", "m"), ("A", "N m^2"), ("B", "N m^2"), ("C", "N m^2")],
            base,
        )
        .with_set_block()
        .with_lanes(),
    ]
}

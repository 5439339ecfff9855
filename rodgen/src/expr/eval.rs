//! A reference interpreter for graphs: numeric values of nodes, used for constant
//! folding at construction and by the engine's own tests (derivatives against
//! finite differences, schedules against direct evaluation).

use super::graph::{Graph, Id, Node};

#[allow(dead_code)]
pub mod support {
    include!("support.rs");
}

/// Applies a one-operand node to a value.
pub fn apply_unary(node: Node, x: f64) -> f64 {
    match node {
        Node::Neg(_) => -x,
        Node::Powi(_, n) => x.powi(n),
        Node::Sqrt(_) => x.sqrt(),
        Node::Sin(_) => x.sin(),
        Node::Cos(_) => x.cos(),
        Node::Exp(_) => x.exp(),
        Node::Cosh(_) => x.cosh(),
        Node::Sinh(_) => x.sinh(),
        Node::Tanh(_) => x.tanh(),
        Node::Abs(_) => x.abs(),
        Node::Sign(_) => support::sgn(x),
        Node::Step(_) => support::step(x),
        other => unreachable!("not a unary node: {other:?}"),
    }
}

/// Applies a two-operand node to two values.
pub fn apply_binary(node: Node, a: f64, b: f64) -> f64 {
    match node {
        Node::Add(..) => a + b,
        Node::Sub(..) => a - b,
        Node::Mul(..) | Node::MagMul(..) => a * b,
        Node::Div(..) => a / b,
        Node::Atan2(..) => a.atan2(b),
        Node::AtanRatio(..) => support::atan_ratio(a, b),
        Node::AtanRatioDs(..) => support::atan_ratio_ds(a, b),
        Node::GuardDiv(..) => support::guard_div(a, b),
        other => unreachable!("not a binary node: {other:?}"),
    }
}

/// Values of every node of `g` at the given variables and parameters.
pub fn evaluate(g: &Graph, vars: &[f64], params: &[f64]) -> Vec<f64> {
    let mut v: Vec<f64> = Vec::with_capacity(g.len());
    for i in 0..g.len() {
        let node = g.node(Id(i as u32));
        let val = match node {
            Node::Const(bits) => f64::from_bits(bits),
            Node::Var(k) => vars[k as usize],
            Node::Param(k) => params[k as usize],
            _ => {
                let ch = node.children();
                if ch.len() == 1 {
                    apply_unary(node, v[ch[0].index()])
                } else {
                    apply_binary(node, v[ch[0].index()], v[ch[1].index()])
                }
            }
        };
        v.push(val);
    }
    v
}

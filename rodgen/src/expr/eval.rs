//! A reference interpreter for graphs: numeric values of nodes (each node's
//! own arithmetic is [`Node::apply_unary`] and [`Node::apply_binary`], which
//! the graph also folds constants with), used by the engine's own tests (derivatives against
//! finite differences, schedules against direct evaluation).

use super::graph::{Graph, Id, Node};

pub use super::support;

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
                    node.apply_unary(v[ch[0].index()])
                } else {
                    node.apply_binary(v[ch[0].index()], v[ch[1].index()])
                }
            }
        };
        v.push(val);
    }
    v
}

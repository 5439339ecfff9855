//! Common subexpressions and the schedule of temporaries.
//!
//! Hash-consing already merged identical subtrees, so what remains is to decide
//! which nodes get a name: every operation node used more than once among the
//! requested roots becomes a `let` temporary, in id (= topological) order; a node
//! used once is written inline in its only consumer. The residual and the
//! Jacobian are scheduled together, so the Jacobian reuses the residual's
//! temporaries (the `cos` of an angle, the rotation matrix entries).

use crate::expr::{Graph, Id, Node};

/// Which nodes are temporaries, and in which order they are computed.
#[derive(Clone, Debug)]
pub struct Schedule {
    /// Temporaries in evaluation order.
    pub temps: Vec<Id>,
    /// For each node of the graph: is it reachable from the roots?
    pub reachable: Vec<bool>,
    /// For each node: is it a temporary?
    pub is_temp: Vec<bool>,
}

/// Schedules the nodes needed by `roots`.
pub fn schedule(g: &Graph, roots: &[Id]) -> Schedule {
    let n = g.len();
    let mut reachable = vec![false; n];
    let mut uses = vec![0u32; n];
    let mut stack: Vec<Id> = roots.to_vec();
    for r in roots {
        uses[r.index()] += 1;
    }
    while let Some(id) = stack.pop() {
        if reachable[id.index()] {
            continue;
        }
        reachable[id.index()] = true;
        for ch in g.node(id).children() {
            uses[ch.index()] += 1;
            stack.push(ch);
        }
    }
    let mut is_temp = vec![false; n];
    let mut temps = Vec::new();
    for i in 0..n {
        let id = Id(i as u32);
        let node = g.node(id);
        if reachable[i] && !node.is_leaf() && uses[i] >= 2 {
            is_temp[i] = true;
            temps.push(id);
        }
    }
    Schedule {
        temps,
        reachable,
        is_temp,
    }
}

/// Evaluates `roots` the way the emitted code does: temporaries first, in
/// schedule order, each computed from inputs, earlier temporaries and inline
/// subexpressions. Used by tests to show that scheduling preserves values.
pub fn evaluate_scheduled(
    g: &Graph,
    s: &Schedule,
    roots: &[Id],
    vars: &[f64],
    params: &[f64],
) -> Vec<f64> {
    let mut temp_val: Vec<Option<f64>> = vec![None; g.len()];
    fn inline(g: &Graph, id: Id, temps: &[Option<f64>], vars: &[f64], params: &[f64]) -> f64 {
        if let Some(v) = temps[id.index()] {
            return v;
        }
        let node = g.node(id);
        match node {
            Node::Const(bits) => f64::from_bits(bits),
            Node::Var(k) => vars[k as usize],
            Node::Param(k) => params[k as usize],
            _ => {
                let ch = node.children();
                let a = inline(g, ch[0], temps, vars, params);
                if ch.len() == 1 {
                    node.apply_unary(a)
                } else {
                    let b = inline(g, ch[1], temps, vars, params);
                    node.apply_binary(a, b)
                }
            }
        }
    }
    for &t in &s.temps {
        // Compute the temporary from its children (not from itself).
        let node = g.node(t);
        let ch = node.children();
        let a = inline(g, ch[0], &temp_val, vars, params);
        let v = if ch.len() == 1 {
            node.apply_unary(a)
        } else {
            let b = inline(g, ch[1], &temp_val, vars, params);
            node.apply_binary(a, b)
        };
        temp_val[t.index()] = Some(v);
    }
    roots
        .iter()
        .map(|&r| inline(g, r, &temp_val, vars, params))
        .collect()
}

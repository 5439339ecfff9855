//! Symbolic differentiation on the DAG.
//!
//! `d(e)/d(x_v)` is built from the primal nodes of `e` (so `d sin(a) = cos(a) da`
//! reuses `a`, and `d sqrt(a) = da / (2 sqrt(a))` reuses the `sqrt` node), and it
//! is memoised per `(node, variable)`, so a subexpression shared by several
//! outputs is differentiated once. A node that does not depend on `x_v` (its
//! dependency mask, kept by the graph, lacks bit `v`) has derivative 0 without
//! being visited: that is the structural sparsity of the Jacobian.

use crate::expr::{Graph, Id, Node};
use std::collections::HashMap;

/// A memoising differentiator for one graph.
#[derive(Default)]
pub struct Differentiator {
    memo: HashMap<(Id, u16), Id>,
}

impl Differentiator {
    pub fn new() -> Self {
        Self::default()
    }

    /// `d(e)/d(x_v)`, as a node of `g`.
    pub fn d(&mut self, g: &mut Graph, e: Id, v: u16) -> Id {
        if g.deps(e) & (1u64 << v) == 0 {
            return g.constant(0.0);
        }
        if let Some(&r) = self.memo.get(&(e, v)) {
            return r;
        }
        let r = self.rule(g, e, v);
        self.memo.insert((e, v), r);
        r
    }

    fn rule(&mut self, g: &mut Graph, e: Id, v: u16) -> Id {
        use Node::*;
        let node = g.node(e);
        match node {
            Const(_) | Param(_) => g.constant(0.0),
            Var(i) => g.constant(if i == v { 1.0 } else { 0.0 }),
            Add(a, b) => {
                let (da, db) = (self.d(g, a, v), self.d(g, b, v));
                g.make(Add(da, db))
            }
            Sub(a, b) => {
                let (da, db) = (self.d(g, a, v), self.d(g, b, v));
                g.make(Sub(da, db))
            }
            Mul(a, b) => {
                let (da, db) = (self.d(g, a, v), self.d(g, b, v));
                let t1 = g.make(Mul(da, b));
                let t2 = g.make(Mul(a, db));
                g.make(Add(t1, t2))
            }
            Div(a, b) => {
                // d(a/b) = (da - (a/b) db) / b, reusing the quotient node e.
                let (da, db) = (self.d(g, a, v), self.d(g, b, v));
                let t = g.make(Mul(e, db));
                let num = g.make(Sub(da, t));
                g.make(Div(num, b))
            }
            Neg(a) => {
                let da = self.d(g, a, v);
                g.make(Neg(da))
            }
            Powi(a, n) => {
                let da = self.d(g, a, v);
                let p = g.make(Powi(a, n - 1));
                let k = g.constant(f64::from(n));
                let kp = g.make(Mul(k, p));
                g.make(Mul(kp, da))
            }
            Sqrt(a) => {
                let da = self.d(g, a, v);
                let two = g.constant(2.0);
                let den = g.make(Mul(two, e));
                g.make(Div(da, den))
            }
            Sin(a) => {
                let da = self.d(g, a, v);
                let ca = g.make(Cos(a));
                g.make(Mul(ca, da))
            }
            Cos(a) => {
                let da = self.d(g, a, v);
                let sa = g.make(Sin(a));
                let m = g.make(Mul(sa, da));
                g.make(Neg(m))
            }
            Exp(a) => {
                let da = self.d(g, a, v);
                g.make(Mul(e, da))
            }
            Cosh(a) => {
                let da = self.d(g, a, v);
                let s = g.make(Sinh(a));
                g.make(Mul(s, da))
            }
            Sinh(a) => {
                let da = self.d(g, a, v);
                let ch = g.make(Cosh(a));
                g.make(Mul(ch, da))
            }
            Tanh(a) => {
                let da = self.d(g, a, v);
                let one = g.constant(1.0);
                let t2 = g.make(Mul(e, e));
                let s = g.make(Sub(one, t2));
                g.make(Mul(s, da))
            }
            Abs(a) => {
                let da = self.d(g, a, v);
                let s = g.make(Sign(a));
                g.make(Mul(s, da))
            }
            Sign(_) | Step(_) => g.constant(0.0),
            Atan2(y, x) => {
                // d atan2(y, x) = (x dy - y dx) / (x² + y²)
                let (dy, dx) = (self.d(g, y, v), self.d(g, x, v));
                let xdy = g.make(Mul(x, dy));
                let ydx = g.make(Mul(y, dx));
                let num = g.make(Sub(xdy, ydx));
                let xx = g.make(Mul(x, x));
                let yy = g.make(Mul(y, y));
                let den = g.make(Add(xx, yy));
                g.make(Div(num, den))
            }
            AtanRatio(s, w) => {
                // ∂/∂s by the guarded companion; ∂/∂w = -1 / (s + w²), regular.
                let (ds, dw) = (self.d(g, s, v), self.d(g, w, v));
                let gs = g.make(AtanRatioDs(s, w));
                let t1 = g.make(Mul(gs, ds));
                let ww = g.make(Mul(w, w));
                let den = g.make(Add(s, ww));
                let q = g.make(Div(dw, den));
                g.make(Sub(t1, q))
            }
            AtanRatioDs(..) => {
                panic!("rodgen: second derivatives of the rotation-vector Log are not supported")
            }
            MagMul(s, x) => {
                // d(s x) = s dx + x ds, with ds = dσ / (2 s) and the guard
                // x / (2 s) -> 0 at s = 0 (|x| <= s there).
                let sigma = match g.node(s) {
                    Sqrt(sigma) => sigma,
                    other => panic!("rodgen: MagMul needs a sqrt operand, got {other:?}"),
                };
                let (dx, dsigma) = (self.d(g, x, v), self.d(g, sigma, v));
                let t1 = g.make(Mul(s, dx));
                let two = g.constant(2.0);
                let den = g.make(Mul(two, s));
                let k = g.make(GuardDiv(x, den));
                let t2 = g.make(Mul(k, dsigma));
                g.make(Add(t1, t2))
            }
            GuardDiv(a, b) => {
                // d(a/b) = da/b - (a/b)(db/b), each quotient guarded.
                let (da, db) = (self.d(g, a, v), self.d(g, b, v));
                let t1 = g.make(GuardDiv(da, b));
                let t2 = g.make(GuardDiv(db, b));
                let t3 = g.make(Mul(e, t2));
                g.make(Sub(t1, t3))
            }
        }
    }
}

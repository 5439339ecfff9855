//! Symbolic differentiation on the DAG.
//!
//! `d(e)/d(x_v)` is built from the primal nodes of `e` (so `d sin(a) = cos(a) da`
//! reuses `a`, and `d sqrt(a) = da / (2 sqrt(a))` reuses the `sqrt` node), and it
//! is memoised per `(node, variable)`, so a subexpression shared by several
//! outputs is differentiated once. A node that does not depend on `x_v` (its
//! dependency mask, kept by the graph, lacks bit `v`) has derivative 0 without
//! being visited: that is the structural sparsity of the Jacobian.

//!
//! [`Tangent`] is the forward-mode companion: the directional derivative
//! `D e = Σ_i (∂e/∂x_i) t_i` along a field of tangent expressions `t_i`, built in
//! one sweep with one tangent node per primal node. Applied to a first-order ODE
//! `y' = f(y)` with `t = f`, it gives `y'' = D f` and `y''' = D(D f)` (what the
//! Hermite elements need) without forming every partial derivative and summing.

use crate::expr::{Graph, Id, Node};
use std::collections::HashMap;

/// The derivative of a node's operands, as the chain rule needs it.
trait Rate {
    /// The rate of `e` (memoised by the implementor).
    fn rate(&mut self, g: &mut Graph, e: Id) -> Id;
    /// The rate of the input `x_i`.
    fn var_rate(&mut self, g: &mut Graph, i: u16) -> Id;
}

/// `d(e)/d(x_v)` through a [`Differentiator`].
struct Wrt<'a> {
    diff: &'a mut Differentiator,
    v: u16,
}

impl Rate for Wrt<'_> {
    fn rate(&mut self, g: &mut Graph, e: Id) -> Id {
        self.diff.d(g, e, self.v)
    }
    fn var_rate(&mut self, g: &mut Graph, i: u16) -> Id {
        g.constant(if i == self.v { 1.0 } else { 0.0 })
    }
}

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
        let r = chain(&mut Wrt { diff: self, v }, g, e);
        self.memo.insert((e, v), r);
        r
    }
}

/// The directional derivative along tangent expressions of the inputs.
pub struct Tangent {
    /// Tangent of each input `x_i` (`None`: the input is held fixed).
    seeds: Vec<Option<Id>>,
    /// Inputs with a seed, as a bit mask.
    mask: u64,
    memo: HashMap<Id, Id>,
}

impl Tangent {
    /// The derivative along `x_i' = t_i` for each `(i, t_i)` in `seeds`.
    pub fn new(seeds: &[(u16, Id)]) -> Tangent {
        let mut v = vec![None; 64];
        let mut mask = 0u64;
        for &(i, t) in seeds {
            v[i as usize] = Some(t);
            mask |= 1u64 << i;
        }
        Tangent {
            seeds: v,
            mask,
            memo: HashMap::new(),
        }
    }

    /// `D e = Σ_i (∂e/∂x_i) t_i`, as a node of `g`.
    pub fn d(&mut self, g: &mut Graph, e: Id) -> Id {
        if g.deps(e) & self.mask == 0 {
            return g.constant(0.0);
        }
        if let Some(&r) = self.memo.get(&e) {
            return r;
        }
        let r = chain(self, g, e);
        self.memo.insert(e, r);
        r
    }
}

impl Rate for Tangent {
    fn rate(&mut self, g: &mut Graph, e: Id) -> Id {
        self.d(g, e)
    }
    fn var_rate(&mut self, g: &mut Graph, i: u16) -> Id {
        match self.seeds[i as usize] {
            Some(t) => t,
            None => g.constant(0.0),
        }
    }
}

/// The chain rule for one node, given the rates of its operands.
fn chain<R: Rate>(rt: &mut R, g: &mut Graph, e: Id) -> Id {
    use Node::*;
    let node = g.node(e);
    match node {
        Const(_) | Param(_) => g.constant(0.0),
        Var(i) => rt.var_rate(g, i),
        Add(a, b) => {
            let (da, db) = (rt.rate(g, a), rt.rate(g, b));
            g.make(Add(da, db))
        }
        Sub(a, b) => {
            let (da, db) = (rt.rate(g, a), rt.rate(g, b));
            g.make(Sub(da, db))
        }
        Mul(a, b) => {
            let (da, db) = (rt.rate(g, a), rt.rate(g, b));
            let t1 = g.make(Mul(da, b));
            let t2 = g.make(Mul(a, db));
            g.make(Add(t1, t2))
        }
        Div(a, b) => {
            // d(a/b) = (da - (a/b) db) / b, reusing the quotient node e.
            let (da, db) = (rt.rate(g, a), rt.rate(g, b));
            let t = g.make(Mul(e, db));
            let num = g.make(Sub(da, t));
            g.make(Div(num, b))
        }
        Neg(a) => {
            let da = rt.rate(g, a);
            g.make(Neg(da))
        }
        Powi(a, n) => {
            let da = rt.rate(g, a);
            let p = g.make(Powi(a, n - 1));
            let k = g.constant(f64::from(n));
            let kp = g.make(Mul(k, p));
            g.make(Mul(kp, da))
        }
        Sqrt(a) => {
            let da = rt.rate(g, a);
            let two = g.constant(2.0);
            let den = g.make(Mul(two, e));
            g.make(Div(da, den))
        }
        Sin(a) => {
            let da = rt.rate(g, a);
            let ca = g.make(Cos(a));
            g.make(Mul(ca, da))
        }
        Cos(a) => {
            let da = rt.rate(g, a);
            let sa = g.make(Sin(a));
            let m = g.make(Mul(sa, da));
            g.make(Neg(m))
        }
        Exp(a) => {
            let da = rt.rate(g, a);
            g.make(Mul(e, da))
        }
        Cosh(a) => {
            let da = rt.rate(g, a);
            let s = g.make(Sinh(a));
            g.make(Mul(s, da))
        }
        Sinh(a) => {
            let da = rt.rate(g, a);
            let ch = g.make(Cosh(a));
            g.make(Mul(ch, da))
        }
        Tanh(a) => {
            let da = rt.rate(g, a);
            let one = g.constant(1.0);
            let t2 = g.make(Mul(e, e));
            let s = g.make(Sub(one, t2));
            g.make(Mul(s, da))
        }
        Abs(a) => {
            let da = rt.rate(g, a);
            let s = g.make(Sign(a));
            g.make(Mul(s, da))
        }
        Sign(_) | Step(_) => g.constant(0.0),
        Atan2(y, x) => {
            // d atan2(y, x) = (x dy - y dx) / (x² + y²)
            let (dy, dx) = (rt.rate(g, y), rt.rate(g, x));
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
            let (ds, dw) = (rt.rate(g, s), rt.rate(g, w));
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
            let (dx, dsigma) = (rt.rate(g, x), rt.rate(g, sigma));
            let t1 = g.make(Mul(s, dx));
            let two = g.constant(2.0);
            let den = g.make(Mul(two, s));
            let k = g.make(GuardDiv(x, den));
            let t2 = g.make(Mul(k, dsigma));
            g.make(Add(t1, t2))
        }
        GuardDiv(a, b) => {
            // d(a/b) = da/b - (a/b)(db/b), each quotient guarded.
            let (da, db) = (rt.rate(g, a), rt.rate(g, b));
            let t1 = g.make(GuardDiv(da, b));
            let t2 = g.make(GuardDiv(db, b));
            let t3 = g.make(Mul(e, t2));
            g.make(Sub(t1, t3))
        }
    }
}

//! The hash-consed expression graph.
//!
//! Every node is interned: building the same operation on the same operands twice
//! returns the same [`Id`], so common subexpressions are shared by construction
//! (structural CSE, CasADi-style). Cheap canonicalisation runs at construction:
//! constant folding, `x + 0`, `x * 1`, `x * 0`, `--x`, `x - x`, and a canonical
//! operand order for the commutative operations. Sums are never reassociated:
//! floating-point addition is not associative, and the emitted code keeps the
//! model's order of operations.

use std::collections::HashMap;

/// Index of a node in its [`Graph`]. Children always have smaller ids than their
/// parents, so id order is a topological order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Id(pub u32);

impl Id {
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// One operation. Constants are stored by their bit pattern so nodes can be hashed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    Const(u64),
    /// A differentiable input `x[i]` (an unknown of the element or end).
    Var(u16),
    /// A parameter `p[i]` (never differentiated).
    Param(u16),
    Add(Id, Id),
    Sub(Id, Id),
    Mul(Id, Id),
    Div(Id, Id),
    Neg(Id),
    Powi(Id, i32),
    Sqrt(Id),
    Sin(Id),
    Cos(Id),
    Exp(Id),
    Cosh(Id),
    Sinh(Id),
    Tanh(Id),
    Abs(Id),
    Atan2(Id, Id),
    /// `+1` for `x >= 0`, `-1` otherwise; derivative zero.
    Sign(Id),
    /// `1` for `x >= 0`, `0` otherwise; derivative zero.
    Step(Id),
    /// Guarded `atan2(sqrt(σ), w) / sqrt(σ)` for `σ >= 0`: the core of the
    /// rotation-vector Log, `0/0` at the identity. Evaluated by its series for
    /// `σ / w² < 1e-2`.
    AtanRatio(Id, Id),
    /// Guarded `∂/∂σ` of [`Node::AtanRatio`], series near `σ = 0`.
    AtanRatioDs(Id, Id),
    /// `s * x` where `s = sqrt(σ)` is the first operand (a [`Node::Sqrt`] node) and
    /// `|x| <= s` by construction (a component of the vector whose squared norm is
    /// `σ`). Its value is an ordinary product; its derivative with respect to `σ`,
    /// `x / (2 s)`, is taken as 0 at `s = 0` (its limit there), which is what makes
    /// `|u| u` differentiable at `u = 0`.
    MagMul(Id, Id),
    /// `a / b`, and 0 where `b == 0`.
    GuardDiv(Id, Id),
}

impl Node {
    /// This one-operand node applied to a value.
    pub fn apply_unary(self, x: f64) -> f64 {
        match self {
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
            Node::Sign(_) => super::support::sgn(x),
            Node::Step(_) => super::support::step(x),
            other => unreachable!("not a unary node: {other:?}"),
        }
    }

    /// This two-operand node applied to two values.
    pub fn apply_binary(self, a: f64, b: f64) -> f64 {
        match self {
            Node::Add(..) => a + b,
            Node::Sub(..) => a - b,
            Node::Mul(..) | Node::MagMul(..) => a * b,
            Node::Div(..) => a / b,
            Node::Atan2(..) => a.atan2(b),
            Node::AtanRatio(..) => super::support::atan_ratio(a, b),
            Node::AtanRatioDs(..) => super::support::atan_ratio_ds(a, b),
            Node::GuardDiv(..) => super::support::guard_div(a, b),
            other => unreachable!("not a binary node: {other:?}"),
        }
    }

    /// Operands, in order.
    pub fn children(&self) -> Vec<Id> {
        use Node::*;
        match *self {
            Const(_) | Var(_) | Param(_) => vec![],
            Neg(a)
            | Powi(a, _)
            | Sqrt(a)
            | Sin(a)
            | Cos(a)
            | Exp(a)
            | Cosh(a)
            | Sinh(a)
            | Tanh(a)
            | Abs(a)
            | Sign(a)
            | Step(a) => vec![a],
            Add(a, b)
            | Sub(a, b)
            | Mul(a, b)
            | Div(a, b)
            | Atan2(a, b)
            | AtanRatio(a, b)
            | AtanRatioDs(a, b)
            | MagMul(a, b)
            | GuardDiv(a, b) => vec![a, b],
        }
    }

    /// The same operation on operands `f(a)`, `f(b)`.
    pub fn map_children(self, f: impl Fn(Id) -> Id) -> Node {
        use Node::*;
        match self {
            Const(_) | Var(_) | Param(_) => self,
            Neg(a) => Neg(f(a)),
            Powi(a, n) => Powi(f(a), n),
            Sqrt(a) => Sqrt(f(a)),
            Sin(a) => Sin(f(a)),
            Cos(a) => Cos(f(a)),
            Exp(a) => Exp(f(a)),
            Cosh(a) => Cosh(f(a)),
            Sinh(a) => Sinh(f(a)),
            Tanh(a) => Tanh(f(a)),
            Abs(a) => Abs(f(a)),
            Sign(a) => Sign(f(a)),
            Step(a) => Step(f(a)),
            Add(a, b) => Add(f(a), f(b)),
            Sub(a, b) => Sub(f(a), f(b)),
            Mul(a, b) => Mul(f(a), f(b)),
            Div(a, b) => Div(f(a), f(b)),
            Atan2(a, b) => Atan2(f(a), f(b)),
            AtanRatio(a, b) => AtanRatio(f(a), f(b)),
            AtanRatioDs(a, b) => AtanRatioDs(f(a), f(b)),
            MagMul(a, b) => MagMul(f(a), f(b)),
            GuardDiv(a, b) => GuardDiv(f(a), f(b)),
        }
    }

    pub fn is_leaf(&self) -> bool {
        matches!(self, Node::Const(_) | Node::Var(_) | Node::Param(_))
    }
}

/// Normalise `-0.0` to `0.0` so that equal constants intern to one node.
fn const_bits(v: f64) -> u64 {
    if v == 0.0 {
        0.0f64.to_bits()
    } else {
        v.to_bits()
    }
}

/// An arena of interned nodes, with, for each node, the set of variables it
/// depends on (a bit mask over `Var` indices, at most 64 variables).
#[derive(Clone, Debug, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    deps: Vec<u64>,
    index: HashMap<Node, Id>,
}

impl Graph {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    pub fn node(&self, id: Id) -> Node {
        self.nodes[id.index()]
    }

    /// The variables `id` depends on, as a bit mask.
    pub fn deps(&self, id: Id) -> u64 {
        self.deps[id.index()]
    }

    /// The value of a constant node.
    pub fn as_const(&self, id: Id) -> Option<f64> {
        match self.node(id) {
            Node::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }

    fn is_const(&self, id: Id, v: f64) -> bool {
        self.as_const(id) == Some(v)
    }

    /// Interns `node` as given, without simplification.
    fn intern(&mut self, node: Node) -> Id {
        if let Some(&id) = self.index.get(&node) {
            return id;
        }
        let mask = match node {
            Node::Var(i) => {
                assert!(i < 64, "rodgen supports at most 64 variables per kernel");
                1u64 << i
            }
            _ => node
                .children()
                .iter()
                .fold(0, |m, c| m | self.deps[c.index()]),
        };
        let id = Id(u32::try_from(self.nodes.len()).expect("graph too large"));
        self.nodes.push(node);
        self.deps.push(mask);
        self.index.insert(node, id);
        id
    }

    pub fn constant(&mut self, v: f64) -> Id {
        assert!(v.is_finite(), "rodgen constants must be finite, got {v}");
        self.intern(Node::Const(const_bits(v)))
    }

    pub fn var(&mut self, i: u16) -> Id {
        self.intern(Node::Var(i))
    }

    pub fn param(&mut self, i: u16) -> Id {
        self.intern(Node::Param(i))
    }

    /// A copy of the graph in which every quotient `a / b` whose denominator
    /// `b` (not a constant) is shared by two or more quotients reachable from
    /// `roots` becomes `a * (1 / b)`, and the old-to-new id of every node.
    ///
    /// Why: a division costs several multiplications (the divider is one
    /// unit, its throughput a few cycles per quotient), and the rotation's
    /// `1 / |q|²` divides every Jacobian entry of the tangent, so one
    /// reciprocal per denominator replaces a dozen divisions per kernel call.
    /// `a * (1 / b)` differs from `a / b` by at most one rounding of the
    /// reciprocal (a relative 2⁻⁵², rounding level, not a model change). Every
    /// other node is copied as it is, without simplification, so the rest of
    /// the computation is unchanged to the bit.
    pub fn with_shared_reciprocals(&self, roots: &[Id]) -> (Graph, Vec<Id>) {
        let n = self.nodes.len();
        let mut reachable = vec![false; n];
        let mut stack: Vec<Id> = roots.to_vec();
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut reachable[id.index()], true) {
                continue;
            }
            stack.extend(self.node(id).children());
        }
        let mut quotients = vec![0u32; n];
        for (i, node) in self.nodes.iter().enumerate() {
            if let Node::Div(_, b) = *node
                && reachable[i]
                && self.as_const(b).is_none()
            {
                quotients[b.index()] += 1;
            }
        }
        let mut out = Graph::new();
        let mut map: Vec<Id> = Vec::with_capacity(n);
        for node in &self.nodes {
            let m = |id: Id| map[id.index()];
            let new = match *node {
                Node::Div(a, b) if quotients[b.index()] >= 2 && !self.is_const(a, 1.0) => {
                    let one = out.constant(1.0);
                    let r = out.intern(Node::Div(one, m(b)));
                    out.intern(Node::Mul(m(a), r))
                }
                other => out.intern(other.map_children(m)),
            };
            map.push(new);
        }
        (out, map)
    }

    /// Builds `node`, applying constant folding and the trivial identities.
    pub fn make(&mut self, node: Node) -> Id {
        use Node::*;
        let c = |g: &Self, id: Id| g.as_const(id);
        match node {
            Add(a, b) => {
                if let (Some(x), Some(y)) = (c(self, a), c(self, b)) {
                    return self.constant(x + y);
                }
                if self.is_const(a, 0.0) {
                    return b;
                }
                if self.is_const(b, 0.0) {
                    return a;
                }
                if let Neg(nb) = self.node(b) {
                    return self.make(Sub(a, nb));
                }
                if let Neg(na) = self.node(a) {
                    return self.make(Sub(b, na));
                }
                let (a, b) = if a <= b { (a, b) } else { (b, a) };
                self.intern(Add(a, b))
            }
            Sub(a, b) => {
                if let (Some(x), Some(y)) = (c(self, a), c(self, b)) {
                    return self.constant(x - y);
                }
                if a == b {
                    return self.constant(0.0);
                }
                if self.is_const(b, 0.0) {
                    return a;
                }
                if self.is_const(a, 0.0) {
                    return self.make(Neg(b));
                }
                if let Neg(nb) = self.node(b) {
                    return self.make(Add(a, nb));
                }
                self.intern(Sub(a, b))
            }
            Mul(a, b) => {
                if let (Some(x), Some(y)) = (c(self, a), c(self, b)) {
                    return self.constant(x * y);
                }
                if self.is_const(a, 0.0) || self.is_const(b, 0.0) {
                    return self.constant(0.0);
                }
                if self.is_const(a, 1.0) {
                    return b;
                }
                if self.is_const(b, 1.0) {
                    return a;
                }
                if self.is_const(a, -1.0) {
                    return self.make(Neg(b));
                }
                if self.is_const(b, -1.0) {
                    return self.make(Neg(a));
                }
                match (self.node(a), self.node(b)) {
                    (Neg(x), Neg(y)) => return self.make(Mul(x, y)),
                    (Neg(x), _) => {
                        let m = self.make(Mul(x, b));
                        return self.make(Neg(m));
                    }
                    (_, Neg(y)) => {
                        let m = self.make(Mul(a, y));
                        return self.make(Neg(m));
                    }
                    _ => {}
                }
                // Constants first, then by id: a canonical order for a commutative op.
                let (a, b) = match (c(self, a), c(self, b)) {
                    (None, Some(_)) => (b, a),
                    (Some(_), None) => (a, b),
                    _ if a <= b => (a, b),
                    _ => (b, a),
                };
                self.intern(Mul(a, b))
            }
            Div(a, b) => {
                if let (Some(x), Some(y)) = (c(self, a), c(self, b))
                    && y != 0.0
                {
                    return self.constant(x / y);
                }
                if self.is_const(a, 0.0) {
                    return self.constant(0.0);
                }
                if self.is_const(b, 1.0) {
                    return a;
                }
                if self.is_const(b, -1.0) {
                    return self.make(Neg(a));
                }
                if a == b {
                    return self.constant(1.0);
                }
                if let Neg(x) = self.node(a) {
                    let d = self.make(Div(x, b));
                    return self.make(Neg(d));
                }
                self.intern(Div(a, b))
            }
            Neg(a) => {
                if let Some(x) = c(self, a) {
                    return self.constant(-x);
                }
                match self.node(a) {
                    Neg(x) => x,
                    Sub(x, y) => self.make(Sub(y, x)),
                    _ => self.intern(Neg(a)),
                }
            }
            Powi(a, n) => {
                if n == 0 {
                    return self.constant(1.0);
                }
                if n == 1 {
                    return a;
                }
                if let Some(x) = c(self, a) {
                    return self.constant(x.powi(n));
                }
                self.intern(Powi(a, n))
            }
            GuardDiv(a, b) => {
                if self.is_const(a, 0.0) || self.is_const(b, 0.0) {
                    return self.constant(0.0);
                }
                if let (Some(x), Some(y)) = (c(self, a), c(self, b)) {
                    return self.constant(x / y);
                }
                self.intern(GuardDiv(a, b))
            }
            MagMul(s, x) => {
                if self.is_const(x, 0.0) || self.is_const(s, 0.0) {
                    return self.constant(0.0);
                }
                self.intern(MagMul(s, x))
            }
            Sqrt(a) | Sin(a) | Cos(a) | Exp(a) | Cosh(a) | Sinh(a) | Tanh(a) | Abs(a) | Sign(a)
            | Step(a) => match c(self, a) {
                Some(x) => {
                    let v = node.apply_unary(x);
                    self.constant(v)
                }
                None => self.intern(node),
            },
            Atan2(a, b) | AtanRatio(a, b) | AtanRatioDs(a, b) => match (c(self, a), c(self, b)) {
                (Some(x), Some(y)) => {
                    let v = node.apply_binary(x, y);
                    self.constant(v)
                }
                _ => self.intern(node),
            },
            Const(_) | Var(_) | Param(_) => self.intern(node),
        }
    }
}

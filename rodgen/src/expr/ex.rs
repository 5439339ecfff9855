//! [`Ex`], a copyable handle to a node of the graph under construction, with the
//! arithmetic operators, so that model code reads like the equations it encodes.
//!
//! The graph being built lives in a thread-local slot; [`build`] installs a fresh
//! one, runs the model code and hands the finished graph back.

use super::graph::{Graph, Id, Node};
use std::cell::RefCell;
use std::ops::{Add, Div, Mul, Neg, Sub};

thread_local! {
    static CURRENT: RefCell<Option<Graph>> = const { RefCell::new(None) };
}

/// A node of the graph under construction.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Ex(pub Id);

/// Runs `f` with a fresh graph installed and returns the graph with `f`'s result.
///
/// Nested calls are not allowed: one graph is built at a time per thread.
pub fn build<R>(f: impl FnOnce() -> R) -> (Graph, R) {
    CURRENT.with(|c| {
        let mut slot = c.borrow_mut();
        assert!(slot.is_none(), "rodgen::expr::build does not nest");
        *slot = Some(Graph::new());
    });
    let r = f();
    let g = CURRENT
        .with(|c| c.borrow_mut().take())
        .expect("graph vanished during build");
    (g, r)
}

/// Runs `f` on the graph under construction.
pub fn with_graph<R>(f: impl FnOnce(&mut Graph) -> R) -> R {
    CURRENT.with(|c| {
        let mut slot = c.borrow_mut();
        let g = slot
            .as_mut()
            .expect("no graph under construction: use rodgen::expr::build");
        f(g)
    })
}

fn make(node: Node) -> Ex {
    Ex(with_graph(|g| g.make(node)))
}

/// A constant.
pub fn c(v: f64) -> Ex {
    Ex(with_graph(|g| g.constant(v)))
}

/// The differentiable input `x[i]`.
pub fn var(i: u16) -> Ex {
    Ex(with_graph(|g| g.var(i)))
}

/// The parameter `p[i]`.
pub fn param(i: u16) -> Ex {
    Ex(with_graph(|g| g.param(i)))
}

impl Ex {
    pub fn id(self) -> Id {
        self.0
    }
    pub fn powi(self, n: i32) -> Ex {
        make(Node::Powi(self.0, n))
    }
    pub fn sqrt(self) -> Ex {
        make(Node::Sqrt(self.0))
    }
    pub fn sin(self) -> Ex {
        make(Node::Sin(self.0))
    }
    pub fn cos(self) -> Ex {
        make(Node::Cos(self.0))
    }
    pub fn exp(self) -> Ex {
        make(Node::Exp(self.0))
    }
    pub fn cosh(self) -> Ex {
        make(Node::Cosh(self.0))
    }
    pub fn sinh(self) -> Ex {
        make(Node::Sinh(self.0))
    }
    pub fn tanh(self) -> Ex {
        make(Node::Tanh(self.0))
    }
    pub fn abs(self) -> Ex {
        make(Node::Abs(self.0))
    }
    /// `atan2(self, x)`.
    pub fn atan2(self, x: Ex) -> Ex {
        make(Node::Atan2(self.0, x.0))
    }
    /// `+1` for `self >= 0`, else `-1`; derivative zero.
    pub fn sign(self) -> Ex {
        make(Node::Sign(self.0))
    }
    /// `1` for `self >= 0`, else `0`; derivative zero.
    pub fn step(self) -> Ex {
        make(Node::Step(self.0))
    }
    pub fn square(self) -> Ex {
        self * self
    }
}

/// Guarded `atan2(sqrt(sigma), w) / sqrt(sigma)` (see [`Node::AtanRatio`]).
pub fn atan_ratio(sigma: Ex, w: Ex) -> Ex {
    make(Node::AtanRatio(sigma.0, w.0))
}

/// `|u| u` for a vector `u`, differentiable at `u = 0` (see [`Node::MagMul`]).
pub fn norm_times<const N: usize>(u: [Ex; N]) -> [Ex; N] {
    let sigma = u.iter().fold(c(0.0), |acc, &x| acc + x * x);
    let s = sigma.sqrt();
    u.map(|x| make(Node::MagMul(s.0, x.0)))
}

/// `a / b`, 0 where `b == 0`.
pub fn guard_div(a: Ex, b: Ex) -> Ex {
    make(Node::GuardDiv(a.0, b.0))
}

macro_rules! binop {
    ($trait:ident, $method:ident, $node:ident) => {
        impl $trait for Ex {
            type Output = Ex;
            fn $method(self, rhs: Ex) -> Ex {
                make(Node::$node(self.0, rhs.0))
            }
        }
        impl $trait<f64> for Ex {
            type Output = Ex;
            fn $method(self, rhs: f64) -> Ex {
                make(Node::$node(self.0, c(rhs).0))
            }
        }
        impl $trait<Ex> for f64 {
            type Output = Ex;
            fn $method(self, rhs: Ex) -> Ex {
                make(Node::$node(c(self).0, rhs.0))
            }
        }
    };
}

binop!(Add, add, Add);
binop!(Sub, sub, Sub);
binop!(Mul, mul, Mul);
binop!(Div, div, Div);

impl Neg for Ex {
    type Output = Ex;
    fn neg(self) -> Ex {
        make(Node::Neg(self.0))
    }
}

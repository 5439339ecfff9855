//! Rust expressions for graph nodes, parenthesised by precedence.
//!
//! Parentheses are emitted exactly where Rust's precedence and left
//! associativity would otherwise change the evaluation order, so the emitted
//! code computes the same floating-point operations as the graph, and no more
//! parentheses than that (the file stays readable).

use crate::expr::{Graph, Id, Node};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

/// Binding strength of an emitted expression.
const ADD: u8 = 1;
const MUL: u8 = 2;
const UNARY: u8 = 3;
const ATOM: u8 = 4;

/// Names for nodes that are bound to a `let` (inputs, parameters, temporaries).
pub struct Names {
    names: Vec<Option<Ident>>,
}

impl Names {
    pub fn new(len: usize) -> Self {
        Names {
            names: vec![None; len],
        }
    }
    pub fn set(&mut self, id: Id, name: &str) {
        self.names[id.index()] = Some(Ident::new(name, Span::call_site()));
    }
    pub fn get(&self, id: Id) -> Option<&Ident> {
        self.names[id.index()].as_ref()
    }
}

fn wrap((t, p): (TokenStream, u8), min: u8) -> TokenStream {
    if p < min { quote!((#t)) } else { t }
}

/// The expression computing `id`: a name if it has one, else the operation written
/// out over its operands.
pub fn tokens(g: &Graph, id: Id, names: &Names) -> (TokenStream, u8) {
    if let Some(n) = names.get(id) {
        return (quote!(#n), ATOM);
    }
    definition(g, id, names)
}

/// The operation of `id` written out, ignoring any name `id` itself has.
pub fn definition(g: &Graph, id: Id, names: &Names) -> (TokenStream, u8) {
    use Node::*;
    let sub = |c: Id| tokens(g, c, names);
    match g.node(id) {
        Const(bits) => {
            let v = f64::from_bits(bits);
            let lit = Literal::f64_unsuffixed(v.abs());
            if v < 0.0 {
                (quote!(-#lit), UNARY)
            } else {
                (quote!(#lit), ATOM)
            }
        }
        Var(_) | Param(_) => panic!("rodgen: input {id:?} has no name"),
        Add(a, b) => {
            let (l, r) = (wrap(sub(a), ADD), wrap(sub(b), MUL));
            (quote!(#l + #r), ADD)
        }
        Sub(a, b) => {
            let (l, r) = (wrap(sub(a), ADD), wrap(sub(b), MUL));
            (quote!(#l - #r), ADD)
        }
        Mul(a, b) | MagMul(a, b) => {
            let (l, r) = (wrap(sub(a), MUL), wrap(sub(b), UNARY));
            (quote!(#l * #r), MUL)
        }
        Div(a, b) => {
            let (l, r) = (wrap(sub(a), MUL), wrap(sub(b), UNARY));
            (quote!(#l / #r), MUL)
        }
        Neg(a) => {
            let x = wrap(sub(a), UNARY);
            (quote!(-#x), UNARY)
        }
        Powi(a, n) => {
            let x = wrap(sub(a), ATOM);
            let n = Literal::i32_unsuffixed(n);
            (quote!(#x.powi(#n)), ATOM)
        }
        Sqrt(a) => method(sub(a), "sqrt"),
        Sin(a) => method(sub(a), "sin"),
        Cos(a) => method(sub(a), "cos"),
        Exp(a) => method(sub(a), "exp"),
        Cosh(a) => method(sub(a), "cosh"),
        Sinh(a) => method(sub(a), "sinh"),
        Tanh(a) => method(sub(a), "tanh"),
        Abs(a) => method(sub(a), "abs"),
        Atan2(y, x) => {
            let y = wrap(sub(y), ATOM);
            let x = sub(x).0;
            (quote!(#y.atan2(#x)), ATOM)
        }
        Sign(a) => call("sgn", &[sub(a).0]),
        Step(a) => call("step", &[sub(a).0]),
        AtanRatio(a, b) => call("atan_ratio", &[sub(a).0, sub(b).0]),
        AtanRatioDs(a, b) => call("atan_ratio_ds", &[sub(a).0, sub(b).0]),
        GuardDiv(a, b) => call("guard_div", &[sub(a).0, sub(b).0]),
    }
}

fn method(recv: (TokenStream, u8), name: &str) -> (TokenStream, u8) {
    let r = wrap(recv, ATOM);
    let m = Ident::new(name, Span::call_site());
    (quote!(#r.#m()), ATOM)
}

fn call(name: &str, args: &[TokenStream]) -> (TokenStream, u8) {
    let f = Ident::new(name, Span::call_site());
    (quote!(#f(#(#args),*)), ATOM)
}

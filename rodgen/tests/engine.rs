//! Property tests of the engine itself: symbolic derivatives against finite
//! differences on random expressions, schedules against direct evaluation, the
//! guarded primitives against their closed forms, and hash-consing.

use proptest::prelude::*;
use rodgen::cse::{evaluate_scheduled, schedule};
use rodgen::diff::Differentiator;
use rodgen::expr::eval::{evaluate, support};
use rodgen::expr::{self, Ex, Graph, Id};

/// A random expression over 3 variables and 2 parameters, smooth everywhere
/// (divisions and square roots are kept away from their singularities).
#[derive(Clone, Debug)]
enum Tree {
    Var(u16),
    Param(u16),
    Const(f64),
    Add(Box<Tree>, Box<Tree>),
    Sub(Box<Tree>, Box<Tree>),
    Mul(Box<Tree>, Box<Tree>),
    DivSafe(Box<Tree>, Box<Tree>),
    Neg(Box<Tree>),
    Sin(Box<Tree>),
    Cos(Box<Tree>),
    Tanh(Box<Tree>),
    SqrtSafe(Box<Tree>),
    ExpBounded(Box<Tree>),
    Powi(Box<Tree>, i32),
    Atan2(Box<Tree>, Box<Tree>),
    Sinh(Box<Tree>),
    Cosh(Box<Tree>),
}

fn tree() -> impl Strategy<Value = Tree> {
    let leaf = prop_oneof![
        (0u16..3).prop_map(Tree::Var),
        (0u16..2).prop_map(Tree::Param),
        (-3.0f64..3.0).prop_map(Tree::Const),
    ];
    leaf.prop_recursive(6, 64, 2, |inner| {
        let b = || inner.clone().prop_map(Box::new);
        prop_oneof![
            (b(), b()).prop_map(|(a, c)| Tree::Add(a, c)),
            (b(), b()).prop_map(|(a, c)| Tree::Sub(a, c)),
            (b(), b()).prop_map(|(a, c)| Tree::Mul(a, c)),
            (b(), b()).prop_map(|(a, c)| Tree::DivSafe(a, c)),
            b().prop_map(Tree::Neg),
            b().prop_map(Tree::Sin),
            b().prop_map(Tree::Cos),
            b().prop_map(Tree::Tanh),
            b().prop_map(Tree::SqrtSafe),
            b().prop_map(Tree::ExpBounded),
            (b(), 2i32..4).prop_map(|(a, n)| Tree::Powi(a, n)),
            (b(), b()).prop_map(|(a, c)| Tree::Atan2(a, c)),
            b().prop_map(Tree::Sinh),
            b().prop_map(Tree::Cosh),
        ]
    })
}

fn build_tree(t: &Tree) -> Ex {
    use Tree::*;
    match t {
        Var(i) => expr::var(*i),
        Param(i) => expr::param(*i),
        Const(v) => expr::c(*v),
        Add(a, b) => build_tree(a) + build_tree(b),
        Sub(a, b) => build_tree(a) - build_tree(b),
        Mul(a, b) => build_tree(a) * build_tree(b),
        DivSafe(a, b) => {
            let d = build_tree(b);
            build_tree(a) / (1.5 + d * d)
        }
        Neg(a) => -build_tree(a),
        Sin(a) => build_tree(a).sin(),
        Cos(a) => build_tree(a).cos(),
        Tanh(a) => build_tree(a).tanh(),
        SqrtSafe(a) => {
            let x = build_tree(a);
            (1.0 + x * x).sqrt()
        }
        ExpBounded(a) => build_tree(a).tanh().exp(),
        Powi(a, n) => build_tree(a).powi(*n),
        Atan2(a, b) => {
            let x = build_tree(b);
            build_tree(a).atan2(1.5 + x * x)
        }
        Sinh(a) => build_tree(a).tanh().sinh(),
        Cosh(a) => build_tree(a).tanh().cosh(),
    }
}

fn value(g: &Graph, id: Id, vars: &[f64], params: &[f64]) -> f64 {
    evaluate(g, vars, params)[id.index()]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn derivatives_match_finite_differences(
        t in tree(),
        vars in proptest::array::uniform3(-1.5f64..1.5),
        params in proptest::array::uniform2(-1.5f64..1.5),
    ) {
        let (mut g, e) = expr::build(|| build_tree(&t));
        let mut diff = Differentiator::new();
        for v in 0..3u16 {
            let d = diff.d(&mut g, e.id(), v);
            let exact = value(&g, d, &vars, &params);
            let h = 1e-6;
            let (mut xp, mut xm) = (vars, vars);
            xp[v as usize] += h;
            xm[v as usize] -= h;
            let fd = (value(&g, e.id(), &xp, &params) - value(&g, e.id(), &xm, &params)) / (2.0 * h);
            let scale = 1.0 + exact.abs().max(fd.abs());
            prop_assert!(exact.is_finite());
            prop_assert!((exact - fd).abs() <= 1e-5 * scale, "d/dx{v}: exact {exact} fd {fd}");
            // Structural zero: no dependence, no derivative node.
            if g.deps(e.id()) & (1 << v) == 0 {
                prop_assert_eq!(g.as_const(d), Some(0.0));
            }
        }
    }

    #[test]
    fn schedule_preserves_values(
        t in tree(),
        u in tree(),
        vars in proptest::array::uniform3(-1.5f64..1.5),
        params in proptest::array::uniform2(-1.5f64..1.5),
    ) {
        let (mut g, (a, b)) = expr::build(|| (build_tree(&t), build_tree(&u)));
        let mut diff = Differentiator::new();
        let mut roots = vec![a.id(), b.id()];
        for v in 0..3u16 {
            roots.push(diff.d(&mut g, a.id(), v));
            roots.push(diff.d(&mut g, b.id(), v));
        }
        let s = schedule(&g, &roots);
        let direct = evaluate(&g, &vars, &params);
        let scheduled = evaluate_scheduled(&g, &s, &roots, &vars, &params);
        for (r, v) in roots.iter().zip(scheduled) {
            // Same operations in the same order: bit-for-bit equal.
            prop_assert_eq!(direct[r.index()].to_bits(), v.to_bits());
        }
    }
}

#[test]
fn hash_consing_shares_identical_subtrees() {
    let (g, (a, b, c, d)) = expr::build(|| {
        let x = expr::var(0);
        let y = expr::var(1);
        (x * y + x.sin(), y * x + x.sin(), x + 0.0, x * 1.0)
    });
    assert_eq!(a, b, "x*y + sin x built twice is one node");
    assert_eq!(c, d);
    assert!(g.len() < 10);
}

#[test]
fn atan_ratio_matches_closed_form_and_is_continuous() {
    for &w in &[1e-3, 0.3, 1.0, 7.0] {
        for &t in &[
            0.0, 1e-12, 1e-6, 1e-3, 0.5e-2, 0.999e-2, 1.001e-2, 0.1, 1.0, 10.0,
        ] {
            let s = t * w * w;
            let g = support::atan_ratio(s, w);
            if s > 0.0 {
                let exact = s.sqrt().atan2(w) / s.sqrt();
                assert!(
                    (g - exact).abs() <= 1e-15 * exact.abs(),
                    "w {w} t {t}: {g} vs {exact}"
                );
            } else {
                assert_eq!(g, 1.0 / w);
            }
            // ds against central differences of the value, where they resolve it.
            if t >= 1e-3 {
                let h = 1e-5 * s;
                let fd =
                    (support::atan_ratio(s + h, w) - support::atan_ratio(s - h, w)) / (2.0 * h);
                let ds = support::atan_ratio_ds(s, w);
                assert!(
                    (ds - fd).abs() <= 1e-6 * ds.abs(),
                    "w {w} t {t}: ds {ds} fd {fd}"
                );
            }
        }
        // Continuity of the derivative across the series threshold.
        // (Points 2e-14 apart in t: the function itself changes by ~1e-14 relative.)
        let below = support::atan_ratio_ds(1e-2 * w * w * (1.0 - 1e-14), w);
        let above = support::atan_ratio_ds(1e-2 * w * w * (1.0 + 1e-14), w);
        assert!(
            (below - above).abs() <= 1e-12 * below.abs(),
            "{below} vs {above}"
        );
    }
    // At the identity: the limit -1/(3 w³).
    assert_eq!(support::atan_ratio_ds(0.0, 2.0), -1.0 / 3.0 / 8.0);
}

#[test]
fn norm_times_is_differentiable_at_zero() {
    let (mut g, u) = expr::build(|| expr::norm_times([expr::var(0), expr::var(1), expr::var(2)]));
    let mut diff = Differentiator::new();
    let zero = [0.0; 3];
    for out in u {
        for v in 0..3u16 {
            let d = diff.d(&mut g, out.id(), v);
            assert_eq!(value(&g, d, &zero, &[]), 0.0);
            // Away from zero: |u| δ_ij + u_i u_j / |u|.
            let x = [0.3, -0.4, 1.2];
            let n = (0.09f64 + 0.16 + 1.44).sqrt();
            let i = u.iter().position(|e| *e == out).unwrap();
            let expect = if i == v as usize { n } else { 0.0 } + x[i] * x[v as usize] / n;
            assert!((value(&g, d, &x, &[]) - expect).abs() < 1e-14);
        }
    }
}

#[test]
fn rotation_log_derivative_is_finite_at_identity() {
    // phi = 2 atan_ratio(|u|², w) u near and at u = 0.
    let (mut g, phi) = expr::build(|| {
        let (w, u) = (expr::var(0), [expr::var(1), expr::var(2), expr::var(3)]);
        let s = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
        let k = 2.0 * expr::atan_ratio(s, w);
        u.map(|x| k * x)
    });
    let mut diff = Differentiator::new();
    let at = [1.0, 0.0, 0.0, 0.0];
    for (i, out) in phi.iter().enumerate() {
        for v in 0..4u16 {
            let d = diff.d(&mut g, out.id(), v);
            let val = value(&g, d, &at, &[]);
            let expect = if v as usize == i + 1 { 2.0 } else { 0.0 };
            assert_eq!(val, expect, "dphi{i}/dx{v} at identity");
        }
    }
}

//! The `elastic_foundation` effect against the beam on an elastic foundation
//! (Hetényi): a cantilever of bending stiffness EI lying on a Winkler bed of
//! modulus k, clamped at x = 0 and loaded at its free end x = L by a small
//! transverse force. In the linear (small deflection) limit the deflection
//! solves `EI w'''' + k w = 0` with `w(0) = w'(0) = 0`, `w''(L) = 0` and
//! `EI w'''(L) = P` (a downward tip force P), whose solution is a sum of
//! `exp(±βx) cos βx`, `exp(±βx) sin βx` with `β = (k / 4EI)^(1/4)`; the four
//! coefficients are solved for here. The tip force is small enough
//! (tip deflection 2e-6 of L) that the rod's geometric nonlinearity is below
//! 1e-9 of the answer, so the comparison measures the discretisation alone.

use spanrod::scene::Scene;

const LENGTH: f64 = 10.0;
const EI: f64 = 2.0e4;
const K: f64 = 5.0e3;
const P: f64 = 0.1;

/// The tip deflection (m, negative: downward) of the linear beam.
fn hetenyi_tip() -> f64 {
    let beta = (K / (4.0 * EI)).powf(0.25);
    // Basis functions and their derivatives up to the third, at x.
    let basis = |x: f64| -> [[f64; 4]; 4] {
        let mut out = [[0.0; 4]; 4];
        for (j, (sign, sine)) in [(1.0, false), (1.0, true), (-1.0, false), (-1.0, true)]
            .into_iter()
            .enumerate()
        {
            // f = exp(a x) g(b x) with a = sign β, b = β; derivatives by the
            // rotation of (cos, sin) in the complex exponent a + i b.
            let (a, b) = (sign * beta, beta);
            let e = (a * x).exp();
            let (c, s) = ((b * x).cos(), (b * x).sin());
            // z^n = (a + i b)^n applied to exp((a + i b) x) = e (c + i s).
            let mut re = 1.0;
            let mut im = 0.0;
            for derivative in out.iter_mut() {
                // Re / Im of (re + i im) (c + i s).
                let value_re = re * c - im * s;
                let value_im = re * s + im * c;
                derivative[j] = e * if sine { value_im } else { value_re };
                let (nre, nim) = (re * a - im * b, re * b + im * a);
                re = nre;
                im = nim;
            }
        }
        out
    };
    let (b0, bl) = (basis(0.0), basis(LENGTH));
    let mut m = [b0[0], b0[1], bl[2], bl[3]];
    let mut rhs = [0.0, 0.0, 0.0, P / EI];
    // Gaussian elimination with partial pivoting on the 4 x 4 system.
    for col in 0..4 {
        let piv = (col..4)
            .max_by(|&i, &j| m[i][col].abs().total_cmp(&m[j][col].abs()))
            .unwrap();
        m.swap(col, piv);
        rhs.swap(col, piv);
        for row in col + 1..4 {
            let f = m[row][col] / m[col][col];
            let pivot_row = m[col];
            for (x, p) in m[row].iter_mut().zip(pivot_row).skip(col) {
                *x -= f * p;
            }
            rhs[row] -= f * rhs[col];
        }
    }
    let mut c = [0.0; 4];
    for row in (0..4).rev() {
        let mut v = rhs[row];
        for k in row + 1..4 {
            v -= m[row][k] * c[k];
        }
        c[row] = v / m[row][row];
    }
    (0..4).map(|j| bl[0][j] * c[j]).sum()
}

/// The tip's z (m) of the scene on `elements` midpoint elements.
fn spanrod_tip(elements: usize) -> f64 {
    let text = format!(
        r#"
        [rod]
        length = {LENGTH}
        elements = {elements}
        [section]
        bending_stiffness = {EI}
        torsional_stiffness = 1.5e4
        [solver]
        tolerance = 1e-13
        [ends.p0]
        preset = "clamped"
        position = [0.0, 0.0, 0.0]
        tangent = [1.0, 0.0, 0.0]
        [ends.pl]
        preset = "free"
        z = {{ force = {f} }}
        [[effects]]
        kind = "elastic_foundation"
        stiffness = {K}
        normal = [0.0, 0.0, 1.0]
        offset = 0.0
        "#,
        f = -P
    );
    let scene = Scene::from_toml_str(&text).unwrap();
    let solution = spanrod::solve(scene.model().unwrap()).unwrap();
    let nodes = solution.nodes();
    nodes.last().unwrap().r[2]
}

/// The solution converges to Hetényi's at second order, and is within 1e-6
/// of it on 160 elements (βL = 5, so the bed, not the clamp, carries most
/// of the load: the foundation is what is being measured).
#[test]
fn a_cantilever_on_a_winkler_bed_matches_hetenyi_at_second_order() {
    let exact = hetenyi_tip();
    // Without the bed the tip would deflect P L^3 / 3 EI = 1.67e-3 m; the bed
    // holds it to 2 P β / k = 2.0e-5 m (the semi-infinite beam's value).
    let beta = (K / (4.0 * EI)).powf(0.25);
    assert!(
        exact < 0.0 && (exact.abs() - 2.0 * P * beta / K).abs() < 1e-3 * exact.abs(),
        "{exact}"
    );
    let errors: Vec<f64> = [40, 80, 160]
        .iter()
        .map(|&n| ((spanrod_tip(n) - exact) / exact).abs())
        .collect();
    eprintln!("relative tip errors on 40, 80, 160 elements: {errors:?}");
    for w in errors.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(
            (1.8..2.2).contains(&order),
            "observed order {order} (relative errors {errors:?})"
        );
    }
    assert!(errors[2] < 1e-6, "relative errors {errors:?}");
}

/// A foundation's force enters the global balance: the clamp carries only
/// what the bed does not, and the solve's equilibrium check (which sums the
/// foundation's force from its kernel) passes. Without the bed the clamp
/// would carry the whole tip force.
#[test]
fn the_clamp_carries_what_the_bed_does_not() {
    let text = format!(
        r#"
        [rod]
        length = {LENGTH}
        elements = 80
        [section]
        bending_stiffness = {EI}
        torsional_stiffness = 1.5e4
        [ends.p0]
        preset = "clamped"
        tangent = [1.0, 0.0, 0.0]
        [ends.pl]
        preset = "free"
        z = {{ force = -1000.0 }}
        [[effects]]
        kind = "elastic_foundation"
        stiffness = {K}
        normal = [0.0, 0.0, 1.0]
        offset = -0.5
        "#
    );
    let scene = Scene::from_toml_str(&text).unwrap();
    let solution = spanrod::solve(scene.model().unwrap()).unwrap();
    let ends = solution.end_values();
    let nodes = solution.nodes();
    // The bed's force, summed by hand from the solved midpoints.
    let h = LENGTH / 80.0;
    let bed: f64 = nodes
        .windows(2)
        .map(|w| -K * h * (0.5 * (w[0].r[2] + w[1].r[2]) + 0.5))
        .sum();
    let clamp = ends.force[0][2];
    // The support's force, the bed's and the tip's sum to zero.
    let sum = clamp + bed - 1000.0;
    assert!(
        sum.abs() < 1e-8 * 1000.0,
        "clamp {clamp} N, bed {bed} N, sum {sum} N"
    );
    // Offset below the rod: the bed pulls the rod down over its whole length.
    assert!(bed < -1000.0, "bed {bed} N");
}

/// Bad values are refused with the key, the value and the rule.
#[test]
fn bad_foundation_values_are_refused_by_key() {
    let scene = |extra: &str| {
        format!(
            r#"
            [rod]
            length = 1.0
            elements = 4
            [section]
            bending_stiffness = 1.0
            torsional_stiffness = 1.0
            [ends.p0]
            preset = "clamped"
            [ends.pl]
            preset = "free"
            [[effects]]
            kind = "elastic_foundation"
            {extra}
            "#
        )
    };
    for (extra, key, says) in [
        (
            "stiffness = -1.0\nnormal = [0.0, 0.0, 1.0]\noffset = 0.0",
            "effects.0.stiffness",
            "must be zero or positive",
        ),
        (
            "stiffness = 1.0\nnormal = [0.0, 0.0, 2.0]\noffset = 0.0",
            "effects.0.normal",
            "must be a unit vector",
        ),
        (
            "stiffness = 1.0\nnormal = [0.0, 0.0, 1.0]",
            "effects.0.offset",
            "missing",
        ),
        (
            "stiffness = 1.0\nnormal = [0.0, 1.0]\noffset = 0.0",
            "effects.0.normal",
            "expected 3 numbers",
        ),
    ] {
        let e = Scene::from_toml_str(&scene(extra)).expect_err(extra);
        assert_eq!(e.key, key, "{e}");
        assert!(e.message.contains(says), "{e}");
    }
    // The hermite schemes do not carry the foundation.
    let text = scene("stiffness = 1.0\nnormal = [0.0, 0.0, 1.0]\noffset = 0.0")
        .replace("elements = 4", "elements = 4\nscheme = \"hermite4\"");
    let scene = Scene::from_toml_str(&text).unwrap();
    let e = scene.model().unwrap_err();
    assert!(e.to_string().contains("elastic_foundation"), "{e}");
}

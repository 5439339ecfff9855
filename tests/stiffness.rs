//! The stiffness of an equilibrium at its ends (`rodcore::stiffness`) against
//! central differences of re-solves: each prescribed end component moved by
//! `±h` (a displacement, or a spin `Exp(±h a) ⊗ q` of the end attitude written
//! back as the three prescribed rotation-vector components) and the model
//! solved again by Newton from the equilibrium. The entries are compared in
//! energy units (`K_ij w_i w_j`, `w = L` for translations and 1 for rotations)
//! relative to the largest. And the symmetric measure (the energy's Hessian in
//! `(r_end, θ)`) is symmetric for dead loads while the plain spin tangent is
//! not when moments act at the ends.

use rodcore::effects::Effect;
use rodcore::ends::{Condition, EndConditions, EndInput, Preset, resolve};
use rodcore::model::Model;
use rodcore::rod::{Rod, Section};
use rodcore::scheme::Scheme;
use rodcore::solution::{Solution, direct, solve, solve_from};
use rodcore::stiffness::{COMPONENTS, Stiffness};
use rodcore::{Options, quat, values};
use spanrod::kernels::Generated;

const LENGTH: f64 = 10.0;
/// The step of the central differences: 1e-5 of the length (m) and 1e-5 rad.
const STEP: f64 = 1e-5;

fn rod(elements: usize) -> Rod {
    // Unequal bending stiffnesses: no repeated eigenvalue at the state.
    Rod::uniform(
        LENGTH,
        elements,
        Section {
            a: 100.0,
            b: 150.0,
            c: 80.0,
        },
    )
    .expect("rod")
}

/// Rod along z from the origin; PL moved to (1.0, 0.5, 9.0) m and turned by
/// the rotation vector (0.2, -0.1, 0.3) rad; weight 2 N/m along -x.
fn clamped_clamped(scheme: Scheme, elements: usize) -> Model {
    let id = [1.0, 0.0, 0.0, 0.0];
    let p0 = EndInput::new([0.0; 3], id, Some(Preset::Clamped));
    let mut pl = EndInput::new([1.0, 0.5, 9.0], id, Some(Preset::Clamped));
    for (d, v) in [
        (rodcore::Direction::Rx, 0.2),
        (rodcore::Direction::Ry, -0.1),
        (rodcore::Direction::Rz, 0.3),
    ] {
        pl = pl.with(d, Condition::Displacement(v));
    }
    model(p0, pl, scheme, elements)
}

/// P0 pinned (positions held, rotations free of moment), PL as in
/// [`clamped_clamped`].
fn pinned_clamped(scheme: Scheme, elements: usize) -> Model {
    let id = [1.0, 0.0, 0.0, 0.0];
    let p0 = EndInput::new([0.0; 3], id, Some(Preset::Pinned));
    let mut pl = EndInput::new([1.0, 0.5, 9.0], id, Some(Preset::Clamped));
    for (d, v) in [
        (rodcore::Direction::Rx, 0.2),
        (rodcore::Direction::Ry, -0.1),
        (rodcore::Direction::Rz, 0.3),
    ] {
        pl = pl.with(d, Condition::Displacement(v));
    }
    model(p0, pl, scheme, elements)
}

fn model(p0: EndInput, pl: EndInput, scheme: Scheme, elements: usize) -> Model {
    let ends = resolve(&p0, &pl, true, LENGTH).expect("ends resolve");
    with_ends(ends, scheme, elements)
}

fn with_ends(ends: EndConditions, scheme: Scheme, elements: usize) -> Model {
    Model::with_scheme(
        rod(elements),
        ends,
        vec![Effect::Weight {
            per_length: [-2.0, 0.0, 0.0],
        }],
        scheme,
    )
    .expect("model")
}

fn tight() -> Options {
    direct().with_tolerance(1e-13).expect("tolerance")
}

/// Component `c`'s load (force, or moment about the end point) at `s`, along its axis.
fn load(s: &Solution, c: usize) -> f64 {
    let v = s.end_values();
    let spec = [&s.model.ends().p0, &s.model.ends().pl][c / 6];
    let a = spec.axes[c % 3];
    let f = if c % 6 < 3 {
        v.force[c / 6]
    } else {
        v.moment[c / 6]
    };
    (0..3).map(|k| f[k] * a[k]).sum()
}

/// The gradient of the energy in the exponential coordinates `θ` of end `e`
/// centred at `q_eq`: `J_l(θ)ᵀ M`, along axis `a`.
fn energy_gradient(s: &Solution, e: usize, theta: [f64; 3], a: [f64; 3]) -> f64 {
    let m = s.end_values().moment[e];
    let t = (0..3).map(|k| theta[k] * theta[k]).sum::<f64>().sqrt();
    // J_l(θ)ᵀ M = M - c1 θ × M + c2 θ × (θ × M).
    let (c1, c2) = if t == 0.0 {
        (0.5, 1.0 / 6.0)
    } else {
        ((1.0 - t.cos()) / (t * t), (t - t.sin()) / (t * t * t))
    };
    let tm = cross(theta, m);
    let ttm = cross(theta, tm);
    (0..3)
        .map(|k| (m[k] - c1 * tm[k] + c2 * ttm[k]) * a[k])
        .sum()
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The equilibrium with component `c` moved by `h` (m, or a spin of `h` rad).
fn moved(base: &Solution, c: usize, h: f64) -> Solution {
    let mut ends = base.model.ends().clone();
    let e = c / 6;
    let spec = if e == 0 { &mut ends.p0 } else { &mut ends.pl };
    let d = c % 6;
    if d < 3 {
        let Condition::Displacement(v) = spec.conditions[d] else {
            panic!("component {c} is not prescribed");
        };
        spec.conditions[d] = Condition::Displacement(v + h);
    } else {
        // A spin about the end's axis: every rotation of the end is prescribed.
        let node = if e == 0 {
            0
        } else {
            base.model.layout().elements
        };
        let q = base.nodes()[node].q;
        let q2 = quat::mul(quat::axis_angle(spec.axes[d - 3], h), q);
        let phi = values::rotation_vector(q2, spec.attitude);
        for k in 0..3 {
            assert!(matches!(spec.conditions[3 + k], Condition::Displacement(_)));
            let a = spec.axes[k];
            spec.conditions[3 + k] = Condition::Displacement((0..3).map(|i| phi[i] * a[i]).sum());
        }
    }
    let model = with_ends(ends, base.model.scheme(), base.model.layout().elements);
    solve_from(model, &Generated, tight(), &base.x).expect("the moved end re-solves")
}

/// Entries in energy units: `K_ij w_i w_j`, `w = L` for translations.
fn weight(c: usize) -> f64 {
    if c % 6 < 3 { LENGTH } else { 1.0 }
}

struct Check {
    /// max |FD - exact| / max |exact| of the tangent, in energy units.
    tangent: f64,
    /// The same for the symmetric measure against differences of the energy's gradient.
    matrix: f64,
}

/// Central differences of every defined column against `k`.
fn differences(base: &Solution, k: &Stiffness) -> Check {
    let (mut dt, mut dm, mut st, mut sm) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for j in (0..COMPONENTS).filter(|&j| k.prescribed(j)) {
        let plus = moved(base, j, STEP);
        let minus = moved(base, j, -STEP);
        for i in (0..COMPONENTS).filter(|&i| k.prescribed(i)) {
            let w = weight(i) * weight(j);
            let fd = (load(&plus, i) - load(&minus, i)) / (2.0 * STEP);
            let exact = k.tangent(i, j).expect("defined");
            dt = dt.max(w * (fd - exact).abs());
            st = st.max(w * exact.abs());
            // The symmetric measure: the gradient in the end's exponential
            // coordinates where row and column are rotations of one end.
            let fdm = if i / 6 == j / 6 && i % 6 >= 3 && j % 6 >= 3 {
                let e = i / 6;
                let spec = [&base.model.ends().p0, &base.model.ends().pl][e];
                let a = spec.axes[j % 3];
                let th = |h: f64| [h * a[0], h * a[1], h * a[2]];
                let ai = spec.axes[i % 3];
                (energy_gradient(&plus, e, th(STEP), ai)
                    - energy_gradient(&minus, e, th(-STEP), ai))
                    / (2.0 * STEP)
            } else {
                fd
            };
            let exact = k.matrix(i, j).expect("defined");
            dm = dm.max(w * (fdm - exact).abs());
            sm = sm.max(w * exact.abs());
        }
    }
    Check {
        tangent: dt / st,
        matrix: dm / sm,
    }
}

/// The tangent's asymmetry, as [`Stiffness::asymmetry`] measures the matrix's.
fn tangent_asymmetry(k: &Stiffness) -> f64 {
    let (mut d, mut s) = (0.0f64, 0.0f64);
    for i in 0..COMPONENTS {
        for j in 0..COMPONENTS {
            if let (Some(a), Some(b)) = (k.tangent(i, j), k.tangent(j, i)) {
                d = d.max((a - b).abs());
                s = s.max(a.abs());
            }
        }
    }
    d / s
}

fn solved(model: Model) -> Solution {
    let s = solve(model, &Generated, Options::default()).expect("the scene solves");
    // Converge further from the answer, for differences at 1e-5.
    solve_from(s.model.clone(), &Generated, tight(), &s.x).expect("tightens")
}

/// The FD and symmetry checks of one scene; the numbers go to stderr for
/// the table of `docs/solver.md` (`cargo test --release --test stiffness -- --nocapture`).
fn check(name: &str, model: Model, symmetric_to: f64) -> Stiffness {
    let (scheme, n) = (model.scheme(), model.layout().elements);
    let base = solved(model);
    let k = base.stiffness(&Generated).expect("stiffness");
    assert_eq!(k.non_conservative(), None);
    let check = differences(&base, &k);
    let asym = k.asymmetry();
    let tangent_asym = tangent_asymmetry(&k);
    eprintln!(
        "{name} {scheme:?} n = {n}: FD vs tangent {:.2e}, FD vs matrix {:.2e}, \
         asymmetry {asym:.2e} (tangent {tangent_asym:.2e})",
        check.tangent, check.matrix
    );
    assert!(
        check.tangent < 1e-6,
        "{name} {scheme:?} {n}: tangent vs FD {:.3e}",
        check.tangent
    );
    assert!(
        check.matrix < 1e-6,
        "{name} {scheme:?} {n}: matrix vs FD {:.3e}",
        check.matrix
    );
    assert!(
        asym < symmetric_to,
        "{name} {scheme:?} {n}: asymmetry {asym:.3e}"
    );
    // The end moments make the plain spin tangent unsymmetric: the
    // correction to the symmetric measure is not vacuous here.
    assert!(
        tangent_asym > 1e-3,
        "{name}: tangent asymmetry {tangent_asym:.3e}"
    );
    k
}

/// Hermite6 on 160 elements: the stiffness meets the re-solves to 1e-6 and is
/// symmetric to 1e-10 (the discretisation's own asymmetry, O(h^6), is 6e-12
/// there: `stiffness_asymmetry_is_the_schemes_order`).
#[test]
fn clamped_clamped_stiffness_matches_resolves_and_is_symmetric() {
    let k = check(
        "clamped-clamped",
        clamped_clamped(Scheme::Hermite6, 160),
        1e-10,
    );
    assert!((0..COMPONENTS).all(|c| k.prescribed(c)));
    // The 6 x 6 of PL is the PL block of the 12 x 12.
    let (both, pl) = (k.both(), k.pl());
    for i in 0..6 {
        for j in 0..6 {
            assert_eq!(pl[i][j], both[6 + i][6 + j]);
        }
    }
}

/// The other schemes meet the re-solves to 1e-6 too (their asymmetry is their
/// discretisation's).
#[test]
fn stiffness_matches_resolves_on_every_scheme() {
    check(
        "clamped-clamped",
        clamped_clamped(Scheme::Midpoint, 40),
        1e-3,
    );
    check(
        "clamped-clamped",
        clamped_clamped(Scheme::Hermite4, 10),
        1e-2,
    );
}

#[test]
fn pinned_end_defines_only_its_translations() {
    let k = check(
        "pinned-clamped",
        pinned_clamped(Scheme::Hermite6, 160),
        1e-10,
    );
    for c in 0..COMPONENTS {
        assert_eq!(k.prescribed(c), !(3..6).contains(&c), "component {c}");
    }
    assert_eq!(k.matrix(3, 3), None);
    assert_eq!(k.matrix(0, 4), None);
    assert_eq!(k.tangent(4, 0), None);
    check("pinned-clamped", pinned_clamped(Scheme::Midpoint, 40), 1e-3);
}

/// The collocation schemes are not the stationarity of a discrete energy, so
/// their exact Jacobian's stiffness is symmetric only to the scheme's order:
/// the asymmetry falls 4 times per halving of the elements for the midpoint
/// rule (h^2), 16 for hermite4, 64 for hermite6.
#[test]
fn stiffness_asymmetry_is_the_schemes_order() {
    for (scheme, n, order) in [
        (Scheme::Midpoint, 20, 2),
        (Scheme::Hermite4, 20, 4),
        (Scheme::Hermite6, 10, 6),
    ] {
        let asym = |n: usize| {
            let s = solved(clamped_clamped(scheme, n));
            s.stiffness(&Generated).expect("stiffness").asymmetry()
        };
        let (coarse, fine) = (asym(n), asym(2 * n));
        let rate = (coarse / fine).log2();
        eprintln!(
            "{scheme:?} n = {n} -> {}: asymmetry {coarse:.2e} -> {fine:.2e}, order {rate:.2}",
            2 * n
        );
        assert!(
            (rate - order as f64).abs() < 0.3,
            "{scheme:?}: order {rate:.2}, expected {order}"
        );
    }
}

/// The stiffness taken by the solver that found the answer
/// (`solve_with_stiffness`: its system and banded solver, refactored at the
/// answer) is the one a new system and solver give (`Solution::stiffness`),
/// bit for bit, and the answer is `solve`'s: on the two-stage Hermite solve
/// (the correction's solver), on the midpoint's own path, with a pinned end,
/// with the two-sided elimination's solver and with faer's (no banded
/// solver to reuse).
#[test]
fn stiffness_from_the_live_solver_is_the_cold_one() {
    use rodcore::newton::{Elimination, LinearChoice};
    use rodcore::solution::solve_with_stiffness;
    let two_sided = Options::default()
        .with_elimination(Elimination::TwoSided)
        .with_threads(2)
        .expect("threads");
    let faer = Options::default().with_linear(LinearChoice::Faer);
    for (name, model, options) in [
        (
            "hermite6",
            clamped_clamped(Scheme::Hermite6, 10),
            Options::default(),
        ),
        (
            "midpoint",
            clamped_clamped(Scheme::Midpoint, 20),
            Options::default(),
        ),
        (
            "pinned hermite4",
            pinned_clamped(Scheme::Hermite4, 8),
            Options::default(),
        ),
        (
            "two-sided",
            clamped_clamped(Scheme::Midpoint, 20),
            two_sided,
        ),
        ("faer", clamped_clamped(Scheme::Midpoint, 20), faer),
    ] {
        let cold = solve(model.clone(), &Generated, options).expect("solves");
        let warm = solve_with_stiffness(model, &Generated, options, None).expect("solves");
        assert_eq!(warm.solution.x, cold.x, "{name}: the answer");
        let k = warm.stiffness.expect("stiffness");
        assert_eq!(k, cold.stiffness(&Generated).expect("stiffness"), "{name}");
        assert!(warm.stiffness_seconds >= 0.0, "{name}");
    }
}

/// `Scene::solve` leaves the end stiffness to its first read
/// (`Solved::stiffness`, not part of `seconds`): the numbers of
/// `Solution::stiffness` of its answer, and those the live solver that found
/// the answer takes (`solve_with_stiffness`), on the riser of the 3D suite
/// (a gauge row, Morison drag, a hinge at P0).
#[test]
fn scene_stiffness_is_the_solutions() {
    let text = include_str!("../benches/baseline/scenes/riser.toml");
    let scene = spanrod::scene::Scene::from_toml_str(text).expect("scene");
    let solved = scene.solve(Options::default()).expect("solves");
    let k = solved.stiffness().clone().expect("stiffness");
    assert_eq!(
        k,
        solved.solution().stiffness(&Generated).expect("stiffness")
    );
    let options = scene.solver.apply(Options::default());
    let live = rodcore::solution::solve_with_stiffness(
        scene.model().expect("model"),
        &Generated,
        options,
        None,
    )
    .expect("solves");
    assert_eq!(live.solution.x, solved.solution().x);
    assert_eq!(k, live.stiffness.expect("stiffness"));
}

//! Natural frequencies about the static state (`rodcore::modes`) against
//! closed forms, each within 0.1 % on the midpoint mesh stated:
//!
//! - the taut string: pinned-pinned under an axial dead force T, `EI` small,
//!   `f_n = n / (2L) sqrt(T / m)`;
//! - the tensioned pinned beam: the same with `EI` that matters,
//!   `f_n = n / (2L) sqrt(T / m) sqrt(1 + EI (n π / L)² / T)`;
//! - the hanging chain: clamped or pinned at the top, free below, under its
//!   own weight `m g`, `EI` small: `ω_n = (j_{0,n} / 2) sqrt(g / L)`,
//!   `j_{0,n}` the zeros of the Bessel function `J0`;
//! - a string of two halves of different mass per length (one inertia per
//!   element): the roots of `tan(k1 L/2) / k1 + tan(k2 L/2) / k2 = 0`,
//!   `k_i = ω sqrt(m_i / T)`.
//!
//! Each lateral frequency comes twice (the two lateral planes of an isotropic
//! section). The numbers are printed for `docs/solver.md`
//! (`cargo test --release --test modes -- --nocapture`).

use rodcore::Options;
use rodcore::effects::Effect;
use rodcore::ends::{Condition, Direction, EndInput, LoadFrame, Preset, resolve};
use rodcore::model::Model;
use rodcore::modes::{Inertia, RodInertia};
use rodcore::rod::{Rod, Section};
use rodcore::solution::solve;
use rodcore::start::quat_from_axes;
use spanrod::kernels::Generated;

const LENGTH: f64 = 10.0;
const MASS: f64 = 2.0; // kg/m
const ELEMENTS: usize = 200;

/// Pinned at the origin and at (L, 0, 0), PL free to slide along x under T.
fn string(bending: f64, tension: f64) -> Model {
    let q = quat_from_axes([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]);
    let p0 = EndInput::new([0.0; 3], q, Some(Preset::Pinned));
    let pl = EndInput::new([LENGTH, 0.0, 0.0], q, Some(Preset::Pinned)).with(
        Direction::X,
        Condition::Load {
            value: tension,
            frame: LoadFrame::Dead,
        },
    );
    let ends = resolve(&p0, &pl, true, LENGTH).expect("ends");
    let rod =
        Rod::uniform(LENGTH, ELEMENTS, Section::isotropic(bending, 0.8 * bending)).expect("rod");
    Model::new(rod, ends, vec![]).expect("model")
}

/// Clamped at the origin hanging along -z, free below, weight `m g`.
fn chain(g: f64) -> Model {
    hanging(g, Preset::Clamped, 1e-4, ELEMENTS)
}

/// Held by `top` at the origin hanging along -z, free below, weight `m g`,
/// bending stiffness `bending`, on `elements` elements.
fn hanging(g: f64, top: Preset, bending: f64, elements: usize) -> Model {
    let q = quat_from_axes([1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]);
    let mut p0 = EndInput::new([0.0; 3], q, Some(top));
    if top == Preset::Pinned {
        // The end conditions' counting rule wants every rotation restrained
        // at one end (it does not see that the weight holds the pendulum):
        // the pin's tilts against a spring of 1e-6 N m/rad, its twist held.
        let spring = Condition::Spring {
            stiffness: 1e-6,
            rest: 0.0,
        };
        p0 = p0
            .with(Direction::Rx, spring)
            .with(Direction::Ry, spring)
            .with(Direction::Rz, Condition::Displacement(0.0));
    }
    let pl = EndInput::new([0.0, 0.0, -LENGTH], q, Some(Preset::Free));
    let ends = resolve(&p0, &pl, true, LENGTH).expect("ends");
    let rod =
        Rod::uniform(LENGTH, elements, Section::isotropic(bending, 0.8 * bending)).expect("rod");
    Model::new(
        rod,
        ends,
        vec![Effect::Weight {
            per_length: [0.0, 0.0, -MASS * g],
        }],
    )
    .expect("model")
}

/// The lowest `count` frequencies (Hz).
fn frequencies(model: Model, count: usize) -> Vec<f64> {
    frequencies_with(model, Inertia::mass(MASS), count)
}

fn frequencies_with(model: Model, inertia: impl Into<RodInertia>, count: usize) -> Vec<f64> {
    modes(model, inertia, count)
        .modes
        .iter()
        .map(|m| m.frequency)
        .collect()
}

fn modes(model: Model, inertia: impl Into<RodInertia>, count: usize) -> rodcore::modes::Modes {
    let s = solve(model, &Generated, Options::default()).expect("the static state");
    let m = s.modes(&Generated, inertia, count).expect("modes");
    assert!(
        m.converged,
        "subspace iteration: {} iterations",
        m.iterations
    );
    assert_eq!(m.complex, 0);
    m
}

/// Each closed-form frequency twice, against the computed ones.
fn compare(name: &str, got: &[f64], exact: &[f64]) {
    assert_eq!(got.len(), 2 * exact.len(), "{name}: {got:?}");
    for (k, f) in exact.iter().enumerate() {
        for g in &got[2 * k..2 * k + 2] {
            let rel = (g - f) / f;
            eprintln!(
                "{name} mode {}: {g:.6} Hz, exact {f:.6} Hz, relative {rel:+.2e}",
                k + 1
            );
            assert!(rel.abs() < 1e-3, "{name} mode {}: {g} against {f}", k + 1);
        }
    }
}

#[test]
fn taut_string_frequencies() {
    let t = 100.0;
    let got = frequencies(string(1e-4, t), 6);
    let exact: Vec<f64> = (1..=3)
        .map(|n| n as f64 / (2.0 * LENGTH) * (t / MASS).sqrt())
        .collect();
    compare("taut string (EI = 1e-4 N m^2, T = 100 N)", &got, &exact);
}

/// The first mode's shape is `sin(π s / L)` across the span, scaled to 1,
/// in one lateral plane.
#[test]
fn taut_string_first_mode_is_a_half_sine() {
    let m = modes(string(1e-4, 100.0), Inertia::mass(MASS), 1);
    let shape = &m.modes[0].displacement;
    let mut worst = 0.0f64;
    for (i, d) in shape.iter().enumerate() {
        let s = i as f64 * LENGTH / ELEMENTS as f64;
        let lateral = d[1].hypot(d[2]);
        worst = worst.max((lateral - (std::f64::consts::PI * s / LENGTH).sin()).abs());
        assert!(d[0].abs() < 1e-9, "axial motion {} at node {i}", d[0]);
    }
    eprintln!("taut string mode 1: largest deviation from sin(pi s / L) {worst:.2e}");
    assert!(worst < 1e-3, "shape off the half sine by {worst}");
}

/// Added mass acts on the lateral motion: the string's frequencies with
/// `m + m_a`.
#[test]
fn added_mass_lowers_the_lateral_frequencies() {
    let (t, added) = (100.0, 1.0);
    let inertia = Inertia {
        added_mass_per_length: added,
        ..Inertia::mass(MASS)
    };
    let got = frequencies_with(string(1e-4, t), inertia, 6);
    let exact: Vec<f64> = (1..=3)
        .map(|n| n as f64 / (2.0 * LENGTH) * (t / (MASS + added)).sqrt())
        .collect();
    compare("taut string, added mass 1 kg/m", &got, &exact);
}

/// Rotary inertia `ρI` about the bending axes (the Rayleigh beam):
/// `ω² = k² (T + EI k²) / (m + ρI k²)`, `k = n π / L`; torsion massless.
#[test]
fn rotary_inertia_is_the_rayleigh_beams() {
    let (t, ei, rho_i) = (100.0, 100.0, 0.5);
    let inertia = Inertia {
        rotary_per_length: [rho_i, rho_i, 0.0],
        ..Inertia::mass(MASS)
    };
    let got = frequencies_with(string(ei, t), inertia, 6);
    let exact: Vec<f64> = (1..=3)
        .map(|n| {
            let k = n as f64 * std::f64::consts::PI / LENGTH;
            (k * k * (t + ei * k * k) / (MASS + rho_i * k * k)).sqrt()
                / (2.0 * std::f64::consts::PI)
        })
        .collect();
    compare(
        "Rayleigh beam (EI = 100 N m^2, T = 100 N, rho I = 0.5 kg m)",
        &got,
        &exact,
    );
}

#[test]
fn tensioned_pinned_beam_frequencies() {
    let (t, ei) = (100.0, 100.0);
    let got = frequencies(string(ei, t), 6);
    let exact: Vec<f64> = (1..=3)
        .map(|n| {
            let k = n as f64 * std::f64::consts::PI / LENGTH;
            n as f64 / (2.0 * LENGTH) * (t / MASS).sqrt() * (1.0 + ei * k * k / t).sqrt()
        })
        .collect();
    compare(
        "tensioned pinned beam (EI = 100 N m^2, T = 100 N)",
        &got,
        &exact,
    );
}

#[test]
fn hanging_chain_frequencies() {
    let g = 9.81;
    let got = frequencies(chain(g), 6);
    let zeros = [
        2.404_825_557_695_773,
        5.520_078_110_286_311,
        8.653_727_912_911_013,
    ];
    let exact: Vec<f64> = zeros
        .iter()
        .map(|j| j / 2.0 * (g / LENGTH).sqrt() / (2.0 * std::f64::consts::PI))
        .collect();
    compare(
        "hanging chain (EI = 1e-4 N m^2, m g = 19.62 N/m)",
        &got,
        &exact,
    );
}

const J0_ZEROS: [f64; 3] = [
    2.404_825_557_695_773,
    5.520_078_110_286_311,
    8.653_727_912_911_013,
];

/// The chain hanging from a pin, free below, on 200 elements, as `EI` goes
/// to 0: `EI = 1e-2, 1e-3, 1e-4, 1e-5 N m²` (`EI / (m g L³)` from 5.1e-7 to
/// 5.1e-10). The pin's tilts carry a spring of 1e-6 N m/rad (the end
/// conditions' counting rule wants one). Bending stiffens each mode through
/// a boundary layer of length `sqrt(EI / (m g L))` at the pin; its share
/// falls with `EI` and leaves the mesh's. Measured, modes 1 and 3:
/// +5.29e-6, +4.89e-6, +4.85e-6, +4.85e-6 and +6.90e-4, +3.92e-4,
/// +3.59e-4, +3.56e-4. Asserted: each mode within 0.1 % at `EI = 1e-5 N
/// m²`, and no error growing as `EI` falls. At `EI = 1e-6 N m²` the
/// subspace iteration does not settle to [`rodcore::modes::TOLERANCE`]
/// within its iterations (the two planes' Ritz values keep moving near
/// 1e-10 relative), which `spanrod modes` reports as an error.
#[test]
fn hanging_chain_from_a_pin_as_the_bending_stiffness_vanishes() {
    let g = 9.81;
    let exact: Vec<f64> = J0_ZEROS
        .iter()
        .map(|j| j / 2.0 * (g / LENGTH).sqrt() / (2.0 * std::f64::consts::PI))
        .collect();
    let mut last: Option<Vec<f64>> = None;
    for bending in [1e-2, 1e-3, 1e-4, 1e-5] {
        let got = frequencies(hanging(g, Preset::Pinned, bending, ELEMENTS), 6);
        let name = format!("hanging chain from a pin (EI = {bending:e} N m^2, m g = 19.62 N/m)");
        let errors: Vec<f64> = (0..3).map(|k| (got[2 * k] - exact[k]) / exact[k]).collect();
        if bending == 1e-5 {
            compare(&name, &got, &exact);
        } else {
            for (k, e) in errors.iter().enumerate() {
                eprintln!("{name} mode {}: relative {e:+.2e}", k + 1);
            }
        }
        if let Some(before) = &last {
            for k in 0..3 {
                assert!(
                    errors[k] <= before[k] + 1e-9,
                    "{name} mode {}: {:+e} after {:+e} at the stiffer rod",
                    k + 1,
                    errors[k],
                    before[k]
                );
            }
        }
        last = Some(errors);
    }
}

/// One inertia per element: the taut string (T = 100 N, EI = 1e-3 N m²,
/// 200 elements) of 2 kg/m on its P0 half and 8 kg/m on the other. Its frequencies are the
/// roots of `tan(k1 a) / k1 + tan(k2 a) / k2 = 0`, `a = L/2`, `k_i = ω
/// sqrt(m_i / T)` (a sine on each half from its pin, the displacement and
/// the slope continuous at the middle), found by bisection here.
#[test]
fn a_string_of_two_masses_takes_one_inertia_per_element() {
    let (t, m1, m2) = (100.0, 2.0, 8.0);
    let a = LENGTH / 2.0;
    let per_element: Vec<Inertia> = (0..ELEMENTS)
        .map(|e| Inertia::mass(if e < ELEMENTS / 2 { m1 } else { m2 }))
        .collect();
    let got = frequencies_with(string(1e-3, t), RodInertia::per_element(per_element), 6);
    // The frequency equation, multiplied through by the cosines so that it
    // has no poles: k2 sin(k1 a) cos(k2 a) + k1 cos(k1 a) sin(k2 a).
    let f = |w: f64| {
        let (k1, k2) = (w * (m1 / t).sqrt(), w * (m2 / t).sqrt());
        k2 * (k1 * a).sin() * (k2 * a).cos() + k1 * (k1 * a).cos() * (k2 * a).sin()
    };
    let mut exact = vec![];
    let (mut w, dw) = (1e-3, 1e-3);
    while exact.len() < 3 {
        if f(w) * f(w + dw) < 0.0 {
            let (mut lo, mut hi) = (w, w + dw);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if f(lo) * f(mid) <= 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            exact.push(0.5 * (lo + hi) / (2.0 * std::f64::consts::PI));
        }
        w += dw;
    }
    compare("string of 2 and 8 kg/m halves (T = 100 N)", &got, &exact);
}

#[test]
fn inertia_is_checked() {
    let s = solve(string(100.0, 100.0), &Generated, Options::default()).expect("solves");
    let e = s.modes(&Generated, Inertia::mass(-1.0), 2).unwrap_err();
    assert_eq!(
        e.to_string(),
        "modes: mass_per_length = -1: must be finite and at least 0"
    );
    let e = s.modes(&Generated, Inertia::mass(1.0), 0).unwrap_err();
    assert_eq!(e.to_string(), "modes: 0 modes asked; from 1 to 50");
}

//! `spanrod verify` as tests: each case's error under its documented bound
//! (docs/verification.md, measured with the midpoint scheme), the observed
//! orders, the cantilever against the elliptic-integral elastica, the JSON
//! contract and the CLI's handling of bad paths. No timings are asserted.

use rodcore::scheme::Scheme;
use spanrod_cli::verify::cases::Case;
use spanrod_cli::verify::study::{Kernels, Run, SAME_EQUILIBRIUM_M, Start, Study, run_one};
use spanrod_cli::verify::{
    STATUS_FAILED, STATUS_OK, STATUS_OTHER, STATUS_UNCONFIRMED, Settings, verify,
};

/// Documented bounds (docs/verification.md): the midpoint scheme's measured
/// maximum position error (m) at each mesh, rounded up by 1%.
const CIRCLE_25: [(usize, f64); 3] = [(20, 4.33e-3), (40, 1.082e-3), (80, 2.71e-4)];
const HELIX_5_60: [(usize, f64); 3] = [(20, 1.764e-1), (40, 4.43e-2), (80, 1.108e-2)];
const CANTILEVER: [(f64, [(usize, f64); 3]); 4] = [
    (1.0, [(10, 2.801e-2), (20, 7.00e-3), (40, 1.750e-3)]),
    (2.0, [(10, 4.08e-2), (20, 1.019e-2), (40, 2.545e-3)]),
    (5.0, [(10, 6.28e-2), (20, 1.562e-2), (40, 3.90e-3)]),
    (10.0, [(10, 9.67e-2), (20, 2.397e-2), (40, 5.99e-3)]),
];
const CATENARY_100_N40: f64 = 4.04e-3;
const CATENARY_1000_N160: f64 = 2.80e-4;

fn warm(case: Case, scheme: Scheme, n: usize) -> Run {
    let (run, _) = run_one(
        Study::Convergence,
        case,
        scheme,
        n,
        Kernels::Generated,
        Start::Warm,
    );
    assert!(run.converged, "{case:?} {scheme} n = {n}: {:?}", run.error);
    run
}

fn strategy(case: Case, scheme: Scheme, n: usize) -> Run {
    let (run, _) = run_one(
        Study::Cantilever,
        case,
        scheme,
        n,
        Kernels::Generated,
        Start::Strategy,
    );
    assert!(run.converged, "{case:?} {scheme} n = {n}: {:?}", run.error);
    run
}

fn order(a: &Run, b: &Run) -> f64 {
    (a.max_error_m.unwrap() / b.max_error_m.unwrap()).ln() / (b.n as f64 / a.n as f64).ln()
}

/// The order between successive meshes must be the scheme's design order within
/// 0.1 for the midpoint scheme, and must not fall more than 0.1 below the design
/// order for any scheme (a higher-order scheme may converge faster at the nodes;
/// errors below 1e-9 m are round-off and carry no order).
fn check_orders(what: &str, scheme: Scheme, runs: &[Run]) {
    for w in runs.windows(2) {
        let (a, b) = (w[0].max_error_m.unwrap(), w[1].max_error_m.unwrap());
        if a < 1e-9 || b < 1e-9 {
            continue;
        }
        let p = order(&w[0], &w[1]);
        let design = f64::from(scheme.order());
        assert!(
            p > design - 0.1,
            "{what} {scheme}: order {p} between n = {} and {}",
            w[0].n,
            w[1].n
        );
        if scheme == Scheme::Midpoint {
            assert!(
                (p - 2.0).abs() < 0.1,
                "{what}: midpoint order {p} between n = {} and {}",
                w[0].n,
                w[1].n
            );
        }
    }
}

#[test]
fn circle_and_helix_meet_their_bounds_and_order() {
    let circle = Case::Circle { moment: 2.5 };
    let helix = Case::Helix {
        radius: 5.0,
        nutation_deg: 60.0,
    };
    for scheme in Scheme::ALL {
        let c: Vec<Run> = CIRCLE_25
            .iter()
            .map(|&(n, _)| warm(circle, scheme, n))
            .collect();
        let h: Vec<Run> = HELIX_5_60
            .iter()
            .map(|&(n, _)| warm(helix, scheme, n))
            .collect();
        // The goals at n = 40, for every scheme: beat the paper.
        assert!(
            c[1].max_error_m.unwrap() < 0.01,
            "{scheme}: circle {:?}",
            c[1].max_error_m
        );
        assert!(
            h[1].max_error_m.unwrap() < 0.05,
            "{scheme}: helix {:?}",
            h[1].max_error_m
        );
        // Every station is a node at n = 40 (h = 1 m).
        assert!(c[1].station_errors.iter().all(|s| s.error_m.is_some()));
        check_orders("circle", scheme, &c);
        check_orders("helix", scheme, &h);
        if scheme == Scheme::Midpoint {
            for (run, (n, bound)) in c.iter().zip(CIRCLE_25).chain(h.iter().zip(HELIX_5_60)) {
                assert_eq!(run.n, n);
                let e = run.max_error_m.unwrap();
                assert!(
                    e <= bound,
                    "{} n = {n}: {e} m above the documented {bound} m",
                    run.case
                );
            }
        }
    }
}

#[test]
fn cantilever_converges_to_the_elliptic_integral_elastica() {
    for scheme in Scheme::ALL {
        for (load, bounds) in CANTILEVER {
            let case = Case::Cantilever { load };
            let runs: Vec<Run> = bounds
                .iter()
                .map(|&(n, _)| strategy(case, scheme, n))
                .collect();
            check_orders(&format!("cantilever P L^2/EI = {load}"), scheme, &runs);
            // The discrete solution and the elastica differ by no more than the
            // scheme's documented discretisation error at that mesh.
            if scheme == Scheme::Midpoint {
                for (run, (n, bound)) in runs.iter().zip(bounds) {
                    let e = run.max_error_m.unwrap();
                    assert!(
                        e <= bound,
                        "load {load} n = {n}: {e} m above the documented {bound} m"
                    );
                }
            } else {
                let e = runs[2].max_error_m.unwrap();
                assert!(
                    e <= bounds[2].1,
                    "{scheme} load {load} n = 40: {e} m, worse than midpoint"
                );
            }
        }
    }
}

#[test]
fn catenary_plateaus_at_the_bending_length_effect() {
    let scheme = Scheme::Midpoint;
    let e100 = warm(Case::Catenary { weight: 100.0 }, scheme, 40)
        .max_error_m
        .unwrap();
    assert!(e100 <= CATENARY_100_N40, "w = 100 n = 40: {e100} m");
    let e1000 = warm(Case::Catenary { weight: 1000.0 }, scheme, 160)
        .max_error_m
        .unwrap();
    assert!(e1000 <= CATENARY_1000_N160, "w = 1000 n = 160: {e1000} m");
    // The heavier, the more cable-like: at n = 160 the w = 1000 rod is closer to
    // the catenary than the w = 100 rod, whose error is its bending plateau.
    let e100_160 = warm(Case::Catenary { weight: 100.0 }, scheme, 160)
        .max_error_m
        .unwrap();
    assert!(e1000 < 0.5 * e100_160, "{e1000} vs {e100_160}");
}

#[test]
fn generated_and_reference_kernels_agree() {
    let case = Case::Helix {
        radius: 5.0,
        nutation_deg: 60.0,
    };
    let g = run_one(
        Study::Price,
        case,
        Scheme::Midpoint,
        20,
        Kernels::Generated,
        Start::Warm,
    )
    .0;
    let r = run_one(
        Study::Price,
        case,
        Scheme::Midpoint,
        20,
        Kernels::Reference,
        Start::Warm,
    )
    .0;
    let (a, b) = (g.max_error_m.unwrap(), r.max_error_m.unwrap());
    assert!((a - b).abs() <= 1e-10 * a, "{a} vs {b}");
}

#[test]
fn json_document_has_the_contract_keys() {
    let doc = verify(&[Study::Circle], Settings { quick: true }, &mut |_, _| {});
    let v = serde_json::to_value(&doc).unwrap();
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 4 * Scheme::ALL.len() * 2);
    for r in runs {
        for key in [
            "case",
            "study",
            "params",
            "scheme",
            "n",
            "max_error_m",
            "station_errors",
            "seconds",
            "iterations",
            "kernels",
            "start",
            "status",
        ] {
            assert!(r.get(key).is_some(), "run without {key}: {r}");
        }
        assert_eq!(r["case"], "circle");
        assert_eq!(r["study"], "circle");
        assert_eq!(r["kernels"], "generated");
        assert_eq!(r["start"], "strategy");
        assert!(r["params"]["M"].is_number());
    }
    let orders = v["orders"].as_array().unwrap();
    assert_eq!(orders.len(), 4 * Scheme::ALL.len());
    for o in orders {
        for key in ["case", "params", "scheme", "observed_order"] {
            assert!(o.get(key).is_some(), "order without {key}: {o}");
        }
        assert_eq!(o["observed_order"].as_array().unwrap().len(), 1);
    }
}

#[test]
fn strategy_runs_say_which_equilibrium_they_found() {
    let studies = [Study::Helix, Study::Cantilever, Study::Catenary];
    let doc = verify(&studies, Settings { quick: true }, &mut |_, _| {});
    for study in studies {
        let strategy: Vec<&Run> = doc
            .runs
            .iter()
            .filter(|r| r.study == study.name() && r.start == "strategy")
            .collect();
        assert!(!strategy.is_empty(), "{study}: no strategy runs");
        for r in strategy {
            let said = r.equilibrium.as_deref().unwrap_or_default();
            if r.converged {
                let d = r.distance_to_warm_m;
                assert!(
                    r.max_error_m.is_some() && (d.is_some() || said.starts_with("unknown")),
                    "{r:?}"
                );
                // "ok" only for the warm-started run's equilibrium: a run that
                // converged elsewhere must not read as a success.
                match d {
                    Some(d) if d > SAME_EQUILIBRIUM_M => {
                        assert_eq!(r.status, STATUS_OTHER, "{r:?}");
                        assert!(said.starts_with("another"), "{said}");
                    }
                    Some(_) => {
                        assert_eq!(r.status, STATUS_OK, "{r:?}");
                        assert!(said.starts_with("the discrete"), "{said}");
                    }
                    None => {
                        assert_eq!(r.status, STATUS_UNCONFIRMED, "{r:?}");
                        assert!(said.starts_with("unknown"), "{said}");
                    }
                }
            } else {
                assert_eq!(r.status, STATUS_FAILED, "{r:?}");
                assert!(r.error.is_some() && said.starts_with("none"), "{r:?}");
            }
        }
    }
}

#[test]
fn cli_rejects_bad_input_and_leaves_no_partial_file() {
    let exe = env!("CARGO_BIN_EXE_spanrod");
    let dir = std::env::temp_dir().join(format!("spanrod-verify-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // A directory that does not exist.
    let bad = dir.join("missing").join("out.json");
    let out = std::process::Command::new(exe)
        .args(["verify", "circle", "--quick", "--json"])
        .arg(&bad)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--json") && err.contains("does not exist"),
        "{err}"
    );
    assert!(!bad.exists());
    // An unknown case names the field and the choices.
    let out = std::process::Command::new(exe)
        .args(["verify", "spiral"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("CASE: unknown case \"spiral\""), "{err}");
    // A good path: the file appears whole, no temporary file remains.
    let good = dir.join("out.json");
    let out = std::process::Command::new(exe)
        .args(["verify", "circle", "--quick", "--json"])
        .arg(&good)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&good).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert!(v["runs"].is_array() && v["orders"].is_array());
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left, vec![std::ffi::OsString::from("out.json")], "{left:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The `seabed` study (run only when named): on 140 elements at EI = 1e4 and
/// 1e3 N m² every solve converges, the fairlead forces are within 2e-4 of the
/// elastic seabed catenary's, the anchor's horizontal force is the
/// fairlead's, and the laid length is within one element; the lifted beam's
/// lift force is within 2e-4 of the small-deflection closed form (80
/// elements, h/a = 1e-3) and within `(element / a)²` of the elastica's (100
/// elements, h/a = 0.26), each touchdown within one element; on the sloped
/// seabed the pin's along-slope force and the normal forces are the weight's
/// components to 1e-9; `all` leaves it out, so the full run is the one
/// without a seabed.
#[test]
fn the_seabed_study_meets_the_elastic_seabed_catenary() {
    assert!(!Study::ALL.contains(&Study::Seabed));
    assert_eq!("seabed".parse::<Study>(), Ok(Study::Seabed));
    let doc = verify(&[Study::Seabed], Settings { quick: true }, &mut |_, _| {});
    assert!(doc.runs.is_empty());
    let of = |case: &str| -> Vec<_> { doc.seabed.iter().filter(|r| r.case == case).collect() };
    assert_eq!(of("seabed_catenary").len(), 2 * 4);
    assert_eq!(of("grid_slope").len(), 5);
    assert_eq!(of("valley_cable").len(), 6);
    let find = |case: &str, q: &str| {
        let rows = of(case);
        assert_eq!(rows.len(), 2, "{case}");
        rows.into_iter().find(|r| r.quantity == q).unwrap().clone()
    };
    let lift = find("lifted_beam", "lift_force");
    assert!(lift.relative_error.unwrap() < 2e-4, "{lift:?}");
    let td = find("lifted_beam", "touchdown_s");
    assert!((td.computed.unwrap() - td.reference).abs() <= 2.0 / 80.0 + 1e-12);
    let (lift, td) = (
        find("lifted_elastica", "lift_force"),
        find("lifted_elastica", "touchdown_s"),
    );
    let a = 4.0 - td.reference;
    assert!(
        lift.relative_error.unwrap() <= (0.04 / a).powi(2),
        "{lift:?}"
    );
    assert!((td.computed.unwrap() - td.reference).abs() <= 0.04 + 1e-12);
    for q in ["pin_along_slope", "normal_total"] {
        let r = find("sloped_seabed", q);
        assert!(r.relative_error.unwrap() <= 1e-9, "{r:?}");
    }
    for solve in of("seabed_catenary").chunks(4) {
        let value = |q: &str| solve.iter().find(|r| r.quantity == q).unwrap();
        for q in ["fairlead_hf", "fairlead_vf"] {
            let e = value(q).relative_error.unwrap();
            assert!(e < 2e-4, "EI {}: {q} {e}", solve[0].ei_n_m2);
        }
        let (hf, anchor) = (value("fairlead_hf"), value("anchor_h"));
        let (hf, anchor) = (hf.computed.unwrap(), anchor.computed.unwrap());
        assert!((hf - anchor).abs() <= 1e-9 * hf, "{hf} {anchor}");
        let laid = value("laid_length");
        assert!((laid.computed.unwrap() - laid.reference).abs() <= 700.0 / 140.0);
    }
}

/// The `seabed` study's bathymetry cases (quick: `grid_slope` on 20
/// elements, `valley_cable` on 81 at EI = 1 N m²): the grid that samples the
/// 10° slope gives the plane's positions, nodal contact forces and forces
/// per length, laid length and total contact force to 1e-10 relative (the
/// bound of `tests/bathymetry.rs`; the nodal forces of the fully grounded
/// rod differ by 2.8e-11 of the largest); across the V-shaped valley the
/// vertical balance and the flanks' opposite horizontal pushes hold to
/// 1e-9; against the cable limit the touchdown is within one element and
/// the laid length within two, the span's horizontal tension and the
/// flanks' normal force within 2e-4 (measured 1.0e-4 and 1.7e-4).
#[test]
fn the_seabed_studys_bathymetry_cases_meet_the_plane_and_the_valley_cable() {
    use spanrod_cli::verify::bathymetry;
    let rows = bathymetry::run(true);
    eprintln!("{}", bathymetry::table(&rows));
    let find = |case: &str, q: &str| {
        rows.iter()
            .find(|r| r.case == case && r.quantity == q)
            .unwrap_or_else(|| panic!("{case} {q}"))
            .clone()
    };
    for q in [
        "positions",
        "node_forces",
        "laid_length",
        "total_contact_force",
    ] {
        let r = find("grid_slope", q);
        assert!(r.relative_error.unwrap() <= 1e-10, "{r:?}");
    }
    for q in ["vertical_balance", "flank_horizontal"] {
        let r = find("valley_cable", q);
        assert!(r.relative_error.unwrap() <= 1e-9, "{r:?}");
    }
    let h = bathymetry::LENGTH / 81.0;
    let td = find("valley_cable", "touchdown_s");
    assert!((td.computed.unwrap() - td.reference).abs() <= h, "{td:?}");
    let laid = find("valley_cable", "laid_length");
    assert!(
        (laid.computed.unwrap() - laid.reference).abs() <= 2.0 * h,
        "{laid:?}"
    );
    for q in ["span_tension_h", "normal_total"] {
        let r = find("valley_cable", q);
        assert!(r.relative_error.unwrap() <= 2e-4, "{r:?}");
    }
}

/// The `wellbore` study (run only when named): on 110 elements at EI = 1e4
/// and 1.23e6 N m² every solve converges, and the stiff string's hook load
/// tripping in, tripping out and rotating, and its surface torque rotating,
/// are within 1 % of the Johancsik soft string's; tripping in weighs less
/// at the hook than rotating, and rotating less than tripping out.
#[test]
fn the_wellbore_study_meets_the_soft_string() {
    assert!(!Study::ALL.contains(&Study::Wellbore));
    assert_eq!("wellbore".parse::<Study>(), Ok(Study::Wellbore));
    let doc = verify(&[Study::Wellbore], Settings { quick: true }, &mut |_, _| {});
    assert!(doc.runs.is_empty() && doc.seabed.is_empty());
    eprintln!("{}", spanrod_cli::verify::wellbore::table(&doc.wellbore));
    assert_eq!(doc.wellbore.len(), 3 * 2 + 2);
    for r in &doc.wellbore {
        let e = r.relative_error.unwrap_or_else(|| panic!("{r:?}"));
        assert!(e < 1e-2, "{r:?}");
    }
    let hook = |motion: &str| {
        doc.wellbore
            .iter()
            .find(|r| r.motion == motion && r.quantity == "hook_load")
            .and_then(|r| r.computed)
            .unwrap()
    };
    assert!(hook("tripping_in") < hook("rotating") && hook("rotating") < hook("tripping_out"));
}

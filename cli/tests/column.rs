//! The clamped-free column near and past buckling (the hard-cases issue).
//!
//! The column stands along +Z, clamped at the origin, L = 10 m, EI = 100 N m²,
//! under a dead axial tip load `P` (compression) and a lateral dead tip force
//! `H` along +X (the imperfection). Three references:
//! - the small-deflection beam-column, `(H / (P k)) (tan kL - kL)`
//!   (`rodcore::exact::column::amplified_tip_deflection`);
//! - the elastica of the perfect column past buckling
//!   (`rodcore::exact::column::BuckledColumn`);
//! - the exact planar elastica of the imperfect column, `EI θ'' = -(H cos θ + P sin θ)`,
//!   `θ(0) = 0`, `θ'(L) = 0`, solved below by shooting on the tip angle with RK4
//!   (4096 steps: its own error is below 1e-12 m), because at `H = 1e-3 P` and
//!   0.99 `P_cr` the tip moves 7% of L and the small-deflection formula is itself
//!   16% off the exact answer.

mod support;

use rodcore::ends::{Condition, Direction, EndInput, LoadFrame, Preset, resolve};
use rodcore::exact::column::{BuckledColumn, amplified_tip_deflection, critical_load};
use rodcore::model::Model;
use rodcore::newton::Crossing;
use rodcore::quat;
use rodcore::rod::{Rod, Section};
use rodcore::solution::Solution;

const L: f64 = 10.0;
const EI: f64 = 100.0;

fn dead(value: f64) -> Condition {
    Condition::Load {
        value,
        frame: LoadFrame::Dead,
    }
}

/// The column under `p` (compression) and `h` (along +X), solved by the
/// default strategy of the public API: the load path from the straight rod.
fn column(p: f64, h: f64, n: usize) -> Result<Solution, spanrod::Error> {
    let rod = Rod::uniform(L, n, Section::isotropic(EI, 80.0)).unwrap();
    let q0 = quat::from_tangent_roll([0.0, 0.0, 1.0], 0.0).unwrap();
    let p0 = EndInput::new([0.0; 3], q0, Some(Preset::Clamped));
    let pl = EndInput::new([0.0; 3], q0, Some(Preset::Free))
        .with(Direction::Z, dead(-p))
        .with(Direction::X, dead(h));
    let ends = resolve(&p0, &pl, true, rod.length()).unwrap();
    spanrod::solve(Model::new(rod, ends, vec![]).unwrap())
}

fn solved(p: f64, h: f64, n: usize) -> Solution {
    column(p, h, n).unwrap_or_else(|e| {
        panic!(
            "P = {p} N, H = {h} N: {e}\n{}",
            e.report().map(|r| r.history()).unwrap_or_default()
        )
    })
}

/// Integrates `θ'' = -(H cos θ + P sin θ) / EI` from the free tip (`θ = θ_L`,
/// `θ' = 0`) back to the clamp; returns `θ(0)` and the tip position `(x, z)`
/// relative to the clamp.
fn shoot(p: f64, h: f64, theta_tip: f64) -> (f64, [f64; 2]) {
    let steps = 4096;
    let ds = L / steps as f64;
    // State (θ, θ', x, z) integrated in σ = L - s, so d/dσ = -d/ds.
    let f = |y: [f64; 4]| -> [f64; 4] {
        let (th, dth) = (y[0], y[1]);
        [
            -dth,
            (h * th.cos() + p * th.sin()) / EI,
            -th.sin(),
            -th.cos(),
        ]
    };
    let mut y = [theta_tip, 0.0, 0.0, 0.0];
    for _ in 0..steps {
        let k1 = f(y);
        let k2 = f(std::array::from_fn(|i| y[i] + 0.5 * ds * k1[i]));
        let k3 = f(std::array::from_fn(|i| y[i] + 0.5 * ds * k2[i]));
        let k4 = f(std::array::from_fn(|i| y[i] + ds * k3[i]));
        for i in 0..4 {
            y[i] += ds / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    // y[2], y[3] hold x(0) - x(L) and z(0) - z(L).
    (y[0], [-y[2], -y[3]])
}

/// The exact imperfect column's tip (x, z) on the branch whose tip angle lies in
/// `(lo, hi)`, by bisection on `θ(0) = 0`.
fn exact_tip(p: f64, h: f64, mut lo: f64, mut hi: f64) -> [f64; 2] {
    let g = |t: f64| shoot(p, h, t).0;
    let (mut glo, ghi) = (g(lo), g(hi));
    assert!(glo * ghi < 0.0, "no root bracketed in ({lo}, {hi})");
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        let gm = g(mid);
        if (gm < 0.0) == (glo < 0.0) {
            lo = mid;
            glo = gm;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-15 {
            break;
        }
    }
    shoot(p, h, 0.5 * (lo + hi)).1
}

#[test]
fn shooting_reference_reproduces_the_small_deflection_and_buckled_limits() {
    // The reference judges the solver, so it is checked first: with a tiny
    // imperfection it must give the linear amplification, and past buckling
    // the perfect elastica.
    let pcr = critical_load(L, EI);
    let p = 0.9 * pcr;
    let h = 1e-7 * p;
    let tip = exact_tip(p, h, 0.0, 0.1);
    let linear = amplified_tip_deflection(L, EI, p, h).unwrap();
    assert!(
        (tip[0] - linear).abs() < 1e-6 * linear,
        "{} against {linear}",
        tip[0]
    );
    let p = 1.5 * pcr;
    let q0 = quat::from_tangent_roll([0.0, 0.0, 1.0], 0.0).unwrap();
    let buckled = BuckledColumn::new(L, EI, p, q0, [1.0, 0.0, 0.0]).unwrap();
    let tip = exact_tip(p, 1e-9 * p, 0.3, 3.0);
    assert!(
        (tip[0] - buckled.tip_deflection()).abs() < 1e-6,
        "{} against {}",
        tip[0],
        buckled.tip_deflection()
    );
}

#[test]
fn column_at_099_of_buckling_amplifies_its_imperfection() {
    let pcr = critical_load(L, EI);
    let p = 0.99 * pcr;
    // Where the small-deflection theory holds (tip deflection 0.08% of L), the
    // solver meets the amplification formula within 5% as the issue asks; the
    // gap that remains is the formula's own nonlinearity and the mesh.
    let h = 1e-5 * p;
    let sol = solved(p, h, 80);
    let tip = sol.nodes().last().unwrap().r;
    let linear = amplified_tip_deflection(L, EI, p, h).unwrap();
    assert!(
        (tip[0] - linear).abs() < 0.05 * linear,
        "H = 1e-5 P: tip {} m against the amplification {linear} m",
        tip[0]
    );
    // At the imperfection, 1e-3 P, the tip moves 7% of L and the exact
    // elastica lies 16% below the small-deflection formula; the solver must
    // match the exact answer, to the midpoint scheme's O(h²) error amplified by
    // 1 / (1 - P / P_cr) = 100 (measured: 1.7% at n = 40, 0.44% at n = 80).
    let h = 1e-3 * p;
    let sol = solved(p, h, 160);
    assert!(sol.x.iter().all(|v| v.is_finite()));
    let tip = sol.nodes().last().unwrap().r;
    let exact = exact_tip(p, h, 0.0, 0.5);
    let linear = amplified_tip_deflection(L, EI, p, h).unwrap();
    eprintln!(
        "H = 1e-3 P: solver tip {:.6} m, exact elastica {:.6} m, small-deflection formula {:.6} m",
        tip[0], exact[0], linear
    );
    assert!(
        (tip[0] - exact[0]).abs() < 2e-3 * exact[0],
        "tip {} m against the exact elastica {} m",
        tip[0],
        exact[0]
    );
    assert!(
        (linear - exact[0]) / exact[0] > 0.1,
        "the small-deflection formula is far from exact here (as the comment says)"
    );
    assert!(sol.report.sign_changes.is_empty(), "no crossing below P_cr");
}

#[test]
fn column_past_buckling_reaches_the_buckled_branch_by_the_load_path() {
    // 1.5 and 3 times the critical load with the 1e-3 imperfection: the load
    // path must follow the imperfect branch to the buckled shape (the stable
    // one, deflected toward +X), not land on the near-straight unstable
    // equilibrium that also exists there.
    let pcr = critical_load(L, EI);
    for factor in [1.5, 3.0] {
        let p = factor * pcr;
        let h = 1e-3 * p;
        let sol = solved(p, h, 160);
        assert!(sol.x.iter().all(|v| v.is_finite()));
        let tip = sol.nodes().last().unwrap().r;
        let exact = exact_tip(p, h, 0.3, 3.1);
        let drop = L - tip[2];
        let exact_drop = L - exact[1];
        eprintln!(
            "P = {factor} Pcr: tip ({:.5}, drop {:.5}) m, exact ({:.5}, drop {:.5}) m, report {:?}",
            tip[0], drop, exact[0], exact_drop, sol.report.sign_changes
        );
        assert!(
            (tip[0] - exact[0]).abs() < 2e-3 * exact[0]
                && (drop - exact_drop).abs() < 5e-3 * exact_drop,
            "P = {factor} Pcr: tip ({}, drop {drop}) against the exact imperfect elastica ({}, drop {exact_drop})",
            tip[0],
            exact[0]
        );
        assert!(
            sol.report.sign_changes.is_empty(),
            "the imperfect path has no critical point: {:?}",
            sol.report.sign_changes
        );
    }
}

#[test]
fn perfect_column_past_buckling_flags_the_bifurcation() {
    // No imperfection: the straight column stays an equilibrium past P_cr,
    // and the path kept to the branch it follows from the start
    // (`Branch::Followed`) ends on it. With A = B two buckling modes cross
    // zero together and det J keeps its sign; the crossing is seen by the
    // eigenvalues of J nearest zero, and the report names the load
    // fractions it lies between.
    let pcr = critical_load(L, EI);
    let rod = Rod::uniform(L, 40, Section::isotropic(EI, 80.0)).unwrap();
    let q0 = quat::from_tangent_roll([0.0, 0.0, 1.0], 0.0).unwrap();
    let p0 = EndInput::new([0.0; 3], q0, Some(Preset::Clamped));
    let pl = EndInput::new([0.0; 3], q0, Some(Preset::Free)).with(Direction::Z, dead(-1.5 * pcr));
    let ends = resolve(&p0, &pl, true, rod.length()).unwrap();
    let followed = spanrod::Options::default().with_branch(spanrod::Branch::Followed);
    let model = Model::new(rod, ends, vec![]).unwrap();
    let sol = rodcore::solution::solve(model, &spanrod::kernels::Generated, followed).unwrap();
    assert!(sol.x.iter().all(|v| v.is_finite()));
    let tip = sol.nodes().last().unwrap().r;
    assert!(tip[0].abs() < 1e-9 && tip[1].abs() < 1e-9, "stays straight");
    assert!(
        !sol.report.sign_changes.is_empty(),
        "the bifurcation at {:.4} of the path is flagged",
        1.0 / 1.5
    );
    let c = sol.report.sign_changes[0];
    // The discrete column buckles a little above the continuous P_cr.
    let at = 1.0 / 1.5;
    assert!(
        c.from_lambda <= at + 1e-3
            && c.to_lambda >= at
            && c.to_lambda - c.from_lambda <= 1.0 / 32.0,
        "flagged between {} and {}",
        c.from_lambda,
        c.to_lambda
    );
    assert_eq!(c.crossing, Crossing::PairedEigenvalues, "{c:?}");
}

#[test]
fn spanrod_solve_reports_the_crossing_in_its_json() {
    // The same perfect column as a scene: 1.5 P_cr = 3.7011 N. By default
    // the path switches at the crossing onto the buckled branch, and the
    // JSON lists the switch beside the crossing.
    let dir = std::env::temp_dir().join(format!("spanrod-column-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("column.toml");
    let p = 1.5 * critical_load(L, EI);
    std::fs::write(
        &scene,
        format!(
            "[rod]\nlength = {L}\nelements = 40\n[section]\nbending_stiffness = {EI}\n\
             torsional_stiffness = 80.0\n[ends.p0]\npreset = \"clamped\"\nposition = [0.0, 0.0, 0.0]\n\
             tangent = [0.0, 0.0, 1.0]\nroll = 0.0\n[ends.pl]\npreset = \"free\"\n\
             position = [0.0, 0.0, {L}]\ntangent = [0.0, 0.0, 1.0]\nroll = 0.0\nz = {{ force = {} }}\n",
            -p
        ),
    )
    .unwrap();
    let json = dir.join("column.json");
    let stdout = support::spanrod_ok(&[&"solve", &scene, &"--json", &json]);
    assert!(
        stdout.contains("a pair of eigenvalues of J passed through zero"),
        "{stdout}"
    );
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let points = doc["critical_points"].as_array().unwrap();
    assert_eq!(points.len(), 1, "{doc:#}");
    assert_eq!(points[0]["test"], "paired_eigenvalues");
    let (from, to) = (
        points[0]["from_lambda"].as_f64().unwrap(),
        points[0]["to_lambda"].as_f64().unwrap(),
    );
    assert!(from <= 1.0 / 1.5 + 1e-3 && to >= 1.0 / 1.5, "{from} {to}");
    assert_eq!(doc["crossings_relaxed"], false);
    let switches = doc["branch_switches"].as_array().unwrap();
    assert_eq!(switches.len(), 1, "{doc:#}");
    assert_eq!(switches[0]["kind"], "repeated_eigenvalue");
    assert_eq!(switches[0]["critical_lambda"], points[0]["to_lambda"]);
    assert_eq!(switches[0]["change"], -2);
    assert_eq!(doc["stability"], "stable", "{stdout}");
    assert!(
        stdout.contains("branch     switched at load fraction"),
        "{stdout}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// The post-buckled perfect column (issue #21, item 4's elastica): found by
/// `solve` with the default options from the straight, stress-free rod and
/// no imperfection: the path locates the bifurcation and switches onto the
/// buckled branch. Against the elliptic-integral elastica
/// (`rodcore::exact::column::BuckledColumn`), in the plane the column
/// buckled in, the lateral tip deflection and the tip height agree within
/// 1e-4 L at P / P_cr = 1.05, 1.5, 2 and 4, with A = B (a repeated
/// eigenvalue: any plane) and with A < B (a simple bifurcation: the weaker
/// plane), on 160 midpoint elements.
#[test]
fn the_perfect_column_buckles_onto_the_elastica_from_the_stress_free_state() {
    let pcr = critical_load(L, EI);
    let q0 = quat::from_tangent_roll([0.0, 0.0, 1.0], 0.0).unwrap();
    for (section, name) in [
        (Section::isotropic(EI, 80.0), "A = B"),
        (
            Section {
                a: EI,
                b: 2.0 * EI,
                c: 80.0,
            },
            "A < B",
        ),
    ] {
        for factor in [1.05, 1.5, 2.0, 4.0] {
            let p = factor * pcr;
            let rod = Rod::uniform(L, 160, section).unwrap();
            let p0 = EndInput::new([0.0; 3], q0, Some(Preset::Clamped));
            let pl = EndInput::new([0.0; 3], q0, Some(Preset::Free)).with(Direction::Z, dead(-p));
            let ends = resolve(&p0, &pl, true, rod.length()).unwrap();
            let sol = spanrod::solve(Model::new(rod, ends, vec![]).unwrap())
                .unwrap_or_else(|e| panic!("{name}, P = {factor} P_cr: {e}"));
            let r = &sol.report;
            assert_eq!(
                r.stability,
                spanrod::Stability::Stable,
                "{name}, P = {factor} P_cr: {:?} {:?}",
                r.sign_changes,
                r.branch_switches
            );
            assert_eq!(
                r.branch_switches.len(),
                1,
                "{name}, P = {factor} P_cr: {:?} {:?}",
                r.sign_changes,
                r.branch_switches
            );
            let tip = sol.nodes().last().unwrap().r;
            let lateral = tip[0].hypot(tip[1]);
            let dir = [tip[0] / lateral, tip[1] / lateral, 0.0];
            let exact = BuckledColumn::new(L, EI, p, q0, dir).unwrap();
            let (e_lat, e_height) = (
                (lateral - exact.tip_deflection()).abs() / L,
                (tip[2] - (L - exact.tip_drop())).abs() / L,
            );
            eprintln!(
                "{name}, P = {factor} P_cr: lateral {lateral:.6} m (exact {:.6}), height {:.6} m (exact {:.6}); errors {e_lat:.2e} {e_height:.2e} of L; {} iterations",
                exact.tip_deflection(),
                tip[2],
                L - exact.tip_drop(),
                r.iterations.len()
            );
            assert!(
                e_lat < 1e-4 && e_height < 1e-4,
                "{name}, P = {factor} P_cr: errors {e_lat:e}, {e_height:e} of L"
            );
        }
    }
}

//! Segments with their own intrinsic curvature (`segments.intrinsic_curvature`):
//! a spool (straight, bend, straight) and a precurved robot segment. A joint
//! sits at every change of curvature, keeping the internal moment (not the
//! curvature) continuous, and the stress-free start follows each segment's
//! curvature exactly.

use rodcore::End;
use rodcore::quat::director;
use rodcore::solution::Solution;
use spanrod::scene::Scene;

const SCHEMES: [&str; 3] = ["midpoint", "hermite4", "hermite6"];
/// Bending and torsional stiffness of every segment (N m²).
const B: f64 = 1.0;
/// The spool: straight, a quarter turn of radius R, straight, each 1 m long
/// (R = 2 / pi), bending toward +X about body y.
const KAPPA: f64 = std::f64::consts::FRAC_PI_2;
const LENGTH: f64 = 3.0;

fn solve(text: &str) -> (Scene, Solution) {
    let scene = Scene::from_toml_str(text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    let model = scene.model().unwrap_or_else(|e| panic!("{e}\n{text}"));
    let solution = spanrod::solve(model).unwrap_or_else(|e| panic!("{e}\n{text}"));
    (scene, solution)
}

/// A rod along +Z clamped at the origin, of 1 m segments with the given
/// intrinsic curvatures (`None`: the key left out) and `elements` elements,
/// free at PL except for `pl`; `extra` is appended (effects).
fn scene(scheme: &str, elements: usize, curvatures: &[Option<[f64; 3]>], pl: &str) -> String {
    let mut text = format!("[rod]\nelements = {elements}\nscheme = \"{scheme}\"\n");
    for w in curvatures {
        text += &format!(
            "[[segments]]\nlength = 1.0\nsection = {{ bending_stiffness = {B}, torsional_stiffness = {B} }}\n"
        );
        if let Some(w) = w {
            text += &format!(
                "intrinsic_curvature = [{:e}, {:e}, {:e}]\n",
                w[0], w[1], w[2]
            );
        }
    }
    text += "[ends.p0]\npreset = \"clamped\"\n[ends.pl]\npreset = \"free\"\n";
    text += pl;
    text
}

fn spool(scheme: &str, elements: usize, pl: &str) -> String {
    scene(
        scheme,
        elements,
        &[None, Some([0.0, KAPPA, 0.0]), Some([0.0; 3])],
        pl,
    )
}

/// In-plane pose `(x, z, theta)` of a planar shape, `theta` the tangent's
/// angle from +Z toward +X.
type Pose = (f64, f64, f64);

/// The spool's closed-form PL pose: up 1, a quarter turn of radius R to
/// (R, 1 + R) heading +X, then 1 along +X.
fn spool_exact() -> Pose {
    let r = 1.0 / KAPPA;
    (r + 1.0, 1.0 + r, std::f64::consts::FRAC_PI_2)
}

/// The midpoint scheme's own stress-free spool on `per` equal elements per
/// segment: an element of constant curvature `k` and length `h` turns by the
/// Cayley angle `4 atan(h k / 4)` and steps `h` along its midpoint tangent
/// (`cli/tests/segments.rs`, the torque test, for the twist).
fn spool_midpoint(per: usize) -> Pose {
    let h = 1.0 / per as f64;
    let (mut x, mut z, mut th) = (0.0, 0.0, 0.0);
    for k in [0.0, KAPPA, 0.0] {
        let phi = 4.0 * (h * k / 4.0).atan();
        for _ in 0..per {
            let mid = th + 0.5 * phi;
            x += h * mid.sin();
            z += h * mid.cos();
            th += phi;
        }
    }
    (x, z, th)
}

/// The PL pose of a planar solution (`y` and the out-of-plane parts must
/// vanish) and its largest out-of-plane excursion.
fn pl_pose(sol: &Solution) -> (Pose, f64) {
    let nodes = sol.nodes();
    let tip = nodes[nodes.len() - 1];
    let d3 = director(tip.q, 2);
    let d2 = director(tip.q, 1);
    let off = nodes
        .iter()
        .map(|n| n.r[1].abs().max((director(n.q, 1)[1] - 1.0).abs()))
        .fold(0.0, f64::max)
        .max((d2[1] - 1.0).abs());
    ((tip.r[0], tip.r[2], d3[0].atan2(d3[2])), off)
}

fn distance(a: Pose, b: Pose) -> f64 {
    (a.0 - b.0).hypot(a.1 - b.1).max(LENGTH * (a.2 - b.2).abs())
}

#[test]
fn an_unloaded_spool_starts_and_stays_on_its_stress_free_shape() {
    let exact = spool_exact();
    // Not a straight rod: the tip is 1.6 m off the Z axis.
    assert!(exact.0 > 1.6);
    for scheme in SCHEMES {
        let per = 16;
        let text = spool(scheme, 3 * per, "");
        let (scene, sol) = solve(&text);
        // One joint at each change of curvature, though the sections agree.
        assert_eq!(scene.rod.joint_slots().len(), 2, "{scheme}");
        // The start is the stress-free shape, integrated segment by segment.
        let model = scene.model().unwrap();
        let x = rodcore::start::stress_free(&model, End::P0);
        let o = model.layout().node_offset(model.layout().nodes() - 1);
        let q = [x[o + 3], x[o + 4], x[o + 5], x[o + 6]];
        let d3 = director(q, 2);
        let start = (x[o], x[o + 2], d3[0].atan2(d3[2]));
        assert!(
            distance(start, exact) <= 1e-12 * LENGTH && x[o + 1].abs() <= 1e-15,
            "{scheme}: start's PL {start:?}, exact {exact:?}"
        );
        // Unloaded, every node carries no moment and w = w0 of its side.
        for n in sol.nodes() {
            assert!(
                n.moment.iter().all(|m| m.abs() <= 1e-10 * B),
                "{scheme}: {n:?}"
            );
        }
        let (pose, off) = pl_pose(&sol);
        assert!(off <= 1e-12, "{scheme}: out of plane by {off}");
        if scheme == "midpoint" {
            // The box scheme's discrete shape is its own closed form.
            let discrete = spool_midpoint(per);
            assert!(
                distance(pose, discrete) <= 1e-10 * LENGTH,
                "{scheme}: PL {pose:?}, discrete closed form {discrete:?}"
            );
            // Second order to the continuous shape.
            let e = distance(pose, exact);
            let e2 = distance(spool_midpoint(2 * per), exact);
            assert!((1.95..2.05).contains(&(e / e2).log2()), "{e} {e2}");
        } else {
            // Orders 4 and 6: halving h divides the error by 16 and 64
            // (measured below); hermite6 is within 1e-10 L at 16 elements
            // per segment, hermite4 at 128 (4.2e-10 m at 64).
            let (e, e2) = (distance(pose, exact), {
                let (_, fine) = solve(&spool(scheme, 6 * per, ""));
                distance(pl_pose(&fine).0, exact)
            });
            let order = (e / e2).log2();
            eprintln!(
                "{scheme}: PL {e:.2e} m ({per} per segment), {e2:.2e} m ({}), order {order:.2}",
                2 * per
            );
            let (expected, fine_per) = if scheme == "hermite4" {
                (4.0, 128)
            } else {
                (6.0, per)
            };
            assert!((order - expected).abs() <= 0.3, "{scheme}: order {order}");
            let (_, sol) = solve(&spool(scheme, 3 * fine_per, ""));
            let e = distance(pl_pose(&sol).0, exact);
            assert!(
                e <= 1e-10 * LENGTH,
                "{scheme}, {fine_per} per segment: PL {e:.2e} m off the closed form"
            );
        }
    }
}

/// The planar spool under a dead tip force `(fx, 0, fz)` by shooting on the
/// clamp moment: `theta' = k0(s) + m / B`, `m' = fz sin(theta) - fx cos(theta)`,
/// `x' = sin(theta)`, `z' = cos(theta)`, `theta(0) = 0`, `m(L) = 0`, each
/// segment integrated on its own by RK4 with `steps` steps (k0 is constant
/// within it), the clamp moment by Newton's method on a central-difference
/// slope.
fn shooting(f: [f64; 2], steps: usize) -> Pose {
    let shoot = |m0: f64| {
        let mut y = [0.0, m0, 0.0, 0.0];
        for k0 in [0.0, KAPPA, 0.0] {
            let h = 1.0 / steps as f64;
            let rate = |y: [f64; 4]| {
                [
                    k0 + y[1] / B,
                    f[1] * y[0].sin() - f[0] * y[0].cos(),
                    y[0].sin(),
                    y[0].cos(),
                ]
            };
            for _ in 0..steps {
                let k1 = rate(y);
                let k2 = rate(std::array::from_fn(|i| y[i] + 0.5 * h * k1[i]));
                let k3 = rate(std::array::from_fn(|i| y[i] + 0.5 * h * k2[i]));
                let k4 = rate(std::array::from_fn(|i| y[i] + h * k3[i]));
                for i in 0..4 {
                    y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
            }
        }
        y
    };
    let mut m0 = 0.0;
    for _ in 0..50 {
        let r = shoot(m0)[1];
        if r.abs() <= 1e-15 {
            break;
        }
        let d = 1e-6;
        let slope = (shoot(m0 + d)[1] - shoot(m0 - d)[1]) / (2.0 * d);
        m0 -= r / slope;
    }
    let y = shoot(m0);
    assert!(
        y[1].abs() <= 1e-13,
        "shooting did not settle: m(L) = {}",
        y[1]
    );
    (y[2], y[3], y[0])
}

#[test]
fn a_loaded_spool_converges_at_second_order_through_its_joints() {
    // A force down the spool's first leg, across its last: it bends the
    // bend and the last leg well past small deflection.
    let f = [0.0, -0.5];
    let reference = shooting(f, 4000);
    // The reference is converged far below the tolerance below.
    let check = shooting(f, 2000);
    assert!(
        distance(reference, check) <= 1e-11,
        "RK4 reference moved by {}",
        distance(reference, check)
    );
    let unloaded = spool_exact();
    assert!(
        distance(reference, unloaded) > 0.1 * LENGTH,
        "the load moves the tip {} m",
        distance(reference, unloaded)
    );
    let pl = format!("z = {{ force = {} }}\n", f[1]);
    let error = |scheme: &str, per: usize| {
        let (_, sol) = solve(&spool(scheme, 3 * per, &pl));
        let (pose, off) = pl_pose(&sol);
        assert!(off <= 1e-10, "{scheme}: out of plane by {off}");
        let e = distance(pose, reference);
        eprintln!("{scheme}, {per} per segment: PL {e:.3e} m off the shooting");
        e
    };
    // Midpoint: second order, the curvature's jumps at the joints included;
    // within 1e-6 L at 400 elements per segment.
    let (coarse, fine) = (error("midpoint", 200), error("midpoint", 400));
    let order = (coarse / fine).log2();
    assert!(
        (1.9..2.1).contains(&order),
        "midpoint order {order:.3} ({coarse:.3e} -> {fine:.3e} m)"
    );
    assert!(
        fine <= 1e-6 * LENGTH,
        "midpoint, 400 per segment: {fine:.3e} m"
    );
    for (scheme, per, tol) in [("hermite4", 20, 1e-6), ("hermite6", 10, 1e-6)] {
        let e = error(scheme, per);
        assert!(e <= tol * LENGTH, "{scheme}, {per} per segment: {e:.3e} m");
    }
}

#[test]
fn a_tip_moment_straightens_a_precurved_segment_exactly() {
    // A robot segment: an arc of curvature k over 1 m, then a straight 1 m.
    // A uniform moment -B k about y makes the arc's curvature zero and the
    // straight segment's -k.
    let k = 0.8;
    for scheme in SCHEMES {
        let text = scene(
            scheme,
            20,
            &[Some([0.0, k, 0.0]), None],
            &format!("ry = {{ moment = {:e} }}\n", -B * k),
        );
        let (scene, sol) = solve(&text);
        assert_eq!(scene.rod.joint_slots().len(), 1, "{scheme}");
        let nodes = sol.nodes();
        // 10 elements on the arc: nodes 0 to 10 (10 the joint's P0 node).
        assert_eq!(nodes[10].s, nodes[11].s, "{scheme}");
        for (i, n) in nodes.iter().enumerate() {
            let d3 = director(n.q, 2);
            if i <= 10 {
                // On the arc: straight along +Z.
                assert!(
                    n.r[0].abs() <= 1e-10 && n.r[1].abs() <= 1e-10 && (n.r[2] - n.s).abs() <= 1e-10,
                    "{scheme}: arc node at s = {} is at {:?}",
                    n.s,
                    n.r
                );
                assert!(
                    d3[0].abs() <= 1e-10 && d3[1].abs() <= 1e-10,
                    "{scheme}: tangent {d3:?} at s = {}",
                    n.s
                );
                assert!(
                    n.curvature.iter().all(|w| w.abs() <= 1e-10),
                    "{scheme}: {n:?}"
                );
            } else {
                assert!((n.curvature[1] + k).abs() <= 1e-10, "{scheme}: {n:?}");
            }
        }
        // Unloaded, the arc's tip would be far off the axis.
        assert!((1.0 - (k * 1.0_f64).cos()) / k > 0.2);
    }
}

#[test]
fn a_non_finite_segment_curvature_is_refused_by_segment_and_field() {
    let text = scene("midpoint", 4, &[None, Some([0.0, f64::NAN, 0.0])], "");
    let e = Scene::from_toml_str(&text.replace("NaN", "nan")).unwrap_err();
    assert_eq!(
        e.to_string(),
        "segments.1.intrinsic_curvature.1: NaN is not finite; every number must be finite"
    );
    let text = scene("midpoint", 4, &[Some([f64::INFINITY, 0.0, 0.0]), None], "");
    let e = Scene::from_toml_str(&text).unwrap_err();
    assert_eq!(
        e.to_string(),
        "segments.0.intrinsic_curvature.0: inf is not finite; every number must be finite"
    );
    let text = scene("midpoint", 4, &[None, None], "").replace(
        "length = 1.0\n",
        "length = 1.0\nintrinsic_curvature = [0, 1]\n",
    );
    let e = Scene::from_toml_str(&text).unwrap_err();
    assert_eq!(
        e.to_string(),
        "segments.0.intrinsic_curvature: expected 3 numbers, found 2"
    );
}

#[test]
fn a_segment_without_its_own_curvature_takes_the_rods() {
    // The rod's intrinsic_curvature effect is the default: the first segment
    // keeps it, the second is straight by its own key.
    let k = 0.5;
    let text = scene("midpoint", 8, &[None, Some([0.0; 3])], "")
        + &format!("[[effects]]\nkind = \"intrinsic_curvature\"\ncurvature = [0, {k}, 0]\n");
    let (scene, sol) = solve(&text);
    assert_eq!(scene.rod.joint_slots().len(), 1);
    for n in sol.nodes() {
        assert!(n.moment.iter().all(|m| m.abs() <= 1e-10), "{n:?}");
    }
    let nodes = sol.nodes();
    let j = (0..nodes.len() - 1)
        .find(|&i| nodes[i].s == nodes[i + 1].s)
        .unwrap();
    assert!((nodes[j].curvature[1] - k).abs() <= 1e-12 && nodes[j + 1].curvature[1].abs() <= 1e-12);
    // Past the joint the rod is straight: the last leg keeps the tangent
    // the bend left it with (4 atan(h k / 4) per element on the first 1 m).
    let theta: f64 = 4.0 * 4.0 * (0.25 * k / 4.0).atan();
    let d3 = director(nodes[nodes.len() - 1].q, 2);
    assert!((d3[0].atan2(d3[2]) - theta).abs() <= 1e-12, "{d3:?}");
}

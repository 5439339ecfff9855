//! The stability of the returned equilibrium as data (`docs/solver.md`,
//! "Stability"): the JSON's `stability` and `unstable_directions`, the
//! summary's lines, the sweep CSV's `stability` column.
//!
//! The column is the clamped-free one of `column.rs`: along +Z, L = 10 m,
//! EI = 100 N m², a dead axial tip load `P` (compression) and a lateral dead
//! tip force `H` along +X; `P_cr = pi² EI / (4 L²)`.

mod support;

use serde_json::Value;
use std::path::{Path, PathBuf};

const L: f64 = 10.0;
const EI: f64 = 100.0;

fn critical() -> f64 {
    std::f64::consts::PI.powi(2) * EI / (4.0 * L * L)
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("spanrod-stability-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The column scene: `section` is the `[section]` table's stiffness lines.
fn column_scene(p: f64, h: f64, n: usize, section: &str) -> String {
    format!(
        "[rod]\nlength = {L}\nelements = {n}\n[section]\n{section}\ntorsional_stiffness = 80.0\n\
         [ends.p0]\npreset = \"clamped\"\nposition = [0.0, 0.0, 0.0]\ntangent = [0.0, 0.0, 1.0]\n\
         roll = 0.0\n[ends.pl]\npreset = \"free\"\nposition = [0.0, 0.0, {L}]\n\
         tangent = [0.0, 0.0, 1.0]\nroll = 0.0\nz = {{ force = {} }}\nx = {{ force = {h} }}\n",
        -p
    )
}

const ISOTROPIC: &str = "bending_stiffness = 100.0";
/// `A` = 100, `B` = 200 N m²: the stiffer plane buckles at 2 `P_cr`.
const ANISOTROPIC: &str = "bending_stiffness_1 = 100.0\nbending_stiffness_2 = 200.0";

/// Solves `scene` (text) with `spanrod solve --json`; stdout and the JSON.
fn solve(d: &Path, scene: &str) -> (String, Value) {
    let file = d.join("scene.toml");
    std::fs::write(&file, scene).unwrap();
    solve_file(d, &file)
}

fn solve_file(d: &Path, file: &Path) -> (String, Value) {
    let json = d.join("out.json");
    let stdout = support::spanrod_ok(&[&"solve", &file, &"--json", &json]);
    let doc = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    (stdout, doc)
}

fn tip_x(doc: &Value) -> f64 {
    let nodes = doc["nodes"].as_array().unwrap();
    nodes.last().unwrap()["r"][0].as_f64().unwrap()
}

/// Above the critical load with a small imperfection (H = 1e-5 P along +X,
/// 40 elements) the load path of the isotropic column ended nearly straight
/// (measured: tip at x = -2.4e-4 m, on the side opposite to H, an arclength
/// step having jumped across the imperfect path's knee) and reported two
/// unstable directions. Arclength steps that jump are now rejected, and the
/// path turns the knee: buckled toward +X, stable, no critical point. The
/// anisotropic column (H in its stiffer plane) passes the weaker plane's
/// bifurcation, which the imperfection does not break, and switches onto
/// its buckled branch: stable. Kept to the branch followed from the start
/// (`[solver] branch = "followed"`), the anisotropic column stays nearly
/// straight, with one unstable direction, and the summary warns.
#[test]
fn imperfect_column_above_its_critical_load_reaches_a_stable_buckled_shape() {
    let d = dir("imperfect");
    let p = 1.5 * critical();
    for section in [ISOTROPIC, ANISOTROPIC] {
        let (stdout, doc) = solve(&d, &column_scene(p, 1e-5 * p, 40, section));
        let tip = doc["nodes"].as_array().unwrap().last().unwrap()["r"].clone();
        let (x, y) = (tip[0].as_f64().unwrap(), tip[1].as_f64().unwrap());
        assert_eq!(
            doc["stability"], "stable",
            "{section}: tip ({x}, {y}) m\n{stdout}"
        );
        assert!(
            x.hypot(y) > 0.5 * L,
            "{section}: tip ({x}, {y}) m\n{stdout}"
        );
        if section == ISOTROPIC {
            assert!(x > 0.5 * L, "toward H: tip ({x}, {y}) m\n{stdout}");
            assert!(
                doc["critical_points"].as_array().unwrap().is_empty(),
                "{doc:#}"
            );
        } else {
            assert_eq!(
                doc["branch_switches"].as_array().unwrap().len(),
                1,
                "{doc:#}"
            );
            assert!(
                stdout.contains("branch     switched at load fraction"),
                "{stdout}"
            );
        }
    }
    let followed = column_scene(p, 1e-5 * p, 40, ANISOTROPIC) + "[solver]\nbranch = \"followed\"\n";
    let (stdout, doc) = solve(&d, &followed);
    assert!(tip_x(&doc).abs() < 0.1 * L, "{stdout}");
    assert_eq!(doc["stability"], "unstable", "{stdout}");
    assert_eq!(doc["unstable_directions"], 1, "{stdout}");
    assert!(doc["branch_switches"].as_array().unwrap().is_empty());
    assert!(stdout.contains("the equilibrium is unstable"), "{stdout}");
    std::fs::remove_dir_all(&d).ok();
}

/// At 3 `P_cr` with the imperfection H = 1e-3 P on 40 elements, long
/// natural steps cut across the imperfect path's knee and landed on the
/// nearly straight complementary branch (measured before branch jumps were
/// rejected: tip at x = -0.0116 m, opposite to H, with a paired-eigenvalue
/// warning). Rejected, the path follows the knee by arclength to the stable
/// buckled shape, bent toward +X (the exact imperfect elastica's tip lies at
/// x = 7.07 m: `column.rs`), with no critical point on the way.
#[test]
fn imperfect_column_at_three_times_its_critical_load_reaches_the_buckled_branch() {
    let d = dir("knee");
    let p = 3.0 * critical();
    let (stdout, doc) = solve(&d, &column_scene(p, 1e-3 * p, 40, ISOTROPIC));
    let x = tip_x(&doc);
    assert!(x > 0.5 * L, "tip x {x} m\n{stdout}");
    assert_eq!(doc["stability"], "stable", "{stdout}");
    assert!(
        doc["critical_points"].as_array().unwrap().is_empty(),
        "{doc:#}"
    );
    std::fs::remove_dir_all(&d).ok();
}

/// At half its critical load the column is stable, whatever its section,
/// and nothing warns.
#[test]
fn column_at_half_its_critical_load_is_stable() {
    let d = dir("half");
    for section in [ISOTROPIC, ANISOTROPIC] {
        let p = 0.5 * critical();
        let (stdout, doc) = solve(&d, &column_scene(p, 1e-3 * p, 40, section));
        assert_eq!(doc["stability"], "stable", "{section}\n{stdout}");
        assert_eq!(doc["unstable_directions"], 0, "{section}");
        assert!(!stdout.contains("warning"), "{section}\n{stdout}");
    }
    std::fs::remove_dir_all(&d).ok();
}

/// The perfect column past its critical load, kept to the branch followed
/// from the start (`[solver] branch = "followed"`), stays straight: with A != B one
/// real eigenvalue crosses zero (det J changes sign), located to 1e-8 in load
/// factor at the discrete critical load and classified a simple
/// bifurcation; with A = B the two bending modes cross together, a repeated
/// eigenvalue. The straight column at 1.5 P_cr (below the second mode,
/// 9 P_cr) has one unstable direction per buckling mode crossed.
#[test]
fn perfect_column_past_buckling_is_unstable_with_its_crossings_located() {
    let d = dir("perfect");
    let p = 1.5 * critical();
    for (section, kind, directions) in [
        (ANISOTROPIC, "simple_bifurcation", 1),
        (ISOTROPIC, "repeated_eigenvalue", 2),
    ] {
        let scene = column_scene(p, 0.0, 40, section) + "[solver]\nbranch = \"followed\"\n";
        let (stdout, doc) = solve(&d, &scene);
        assert_eq!(doc["stability"], "unstable", "{section}\n{stdout}");
        assert_eq!(
            doc["unstable_directions"], directions,
            "{section}\n{stdout}"
        );
        let points = doc["critical_points"].as_array().unwrap();
        assert_eq!(points.len(), 1, "{section}: {doc:#}");
        let c = &points[0];
        assert_eq!(c["kind"], kind, "{c}");
        assert_eq!(c["located"], true, "{c}");
        let (from, to) = (
            c["from_lambda"].as_f64().unwrap(),
            c["to_lambda"].as_f64().unwrap(),
        );
        assert!(
            to - from <= 1e-8 && to > from,
            "{section}: bracket [{from}, {to}]"
        );
        // The weaker plane (EI = 100) buckles first; the midpoint column of
        // 40 elements lies within 1e-3 of the continuous P_cr.
        let at = 1.0 / 1.5;
        assert!(
            (from - at).abs() < 1e-3 * at,
            "{section}: located at {from}, P_cr at {at}"
        );
    }
    std::fs::remove_dir_all(&d).ok();
}

/// The shipped catenary and the same cable without `tangent` on its pins are
/// stable, and nothing warns (they warned "may be unstable" from a flag of
/// the eigenvalue follower between load fractions 0 and 0.0156, or 0.25 and
/// 0.2656 without the tangents).
#[test]
fn hanging_cables_are_stable_with_or_without_tangents() {
    let d = dir("cable");
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(manifest.join("../examples/catenary.toml")).unwrap();
    let untangented: String = text
        .lines()
        .filter(|l| !l.starts_with("tangent"))
        .map(|l| format!("{l}\n"))
        .collect();
    assert_ne!(text, untangented);
    for scene in [text.as_str(), untangented.as_str()] {
        let (stdout, doc) = solve(&d, scene);
        assert_eq!(doc["stability"], "stable", "{stdout}");
        assert_eq!(doc["unstable_directions"], 0);
        assert!(!stdout.contains("warning"), "{stdout}");
    }
    std::fs::remove_dir_all(&d).ok();
}

/// A follower end load is not conservative: the answer's stability is
/// undetermined, with the reason, and `unstable_directions` is null.
#[test]
fn a_follower_end_load_leaves_stability_undetermined() {
    let d = dir("follower");
    // Every force at the tip a body (follower) force: the axial one and a
    // small lateral one (one end's forces share one frame).
    let scene = column_scene(0.5 * critical(), 0.0, 20, ISOTROPIC)
        .replace("x = { force = 0 }", "x = { force = 0.1, frame = \"body\" }");
    let axial = format!("z = {{ force = {} }}", -0.5 * critical());
    assert!(scene.contains(&axial), "{scene}");
    let scene = scene.replace(
        &axial,
        &format!("z = {{ force = {}, frame = \"body\" }}", -0.5 * critical()),
    );
    assert!(scene.contains("frame = \"body\""), "{scene}");
    let (stdout, doc) = solve(&d, &scene);
    assert_eq!(doc["stability"], "undetermined", "{stdout}");
    assert!(doc["unstable_directions"].is_null());
    let why = doc["stability_reason"].as_str().unwrap();
    assert!(why.contains("follower end load"), "{why}");
    assert!(stdout.contains("stability  undetermined"), "{stdout}");
    std::fs::remove_dir_all(&d).ok();
}

/// A sweep of the tip load across the critical load writes `stability` and
/// `unstable_directions` beside the existing columns: stable below, unstable
/// above for the perfect column with A != B.
#[test]
fn a_sweep_writes_the_stability_of_each_point() {
    let d = dir("sweep");
    let file = d.join("scene.toml");
    std::fs::write(&file, column_scene(0.0, 0.0, 20, ANISOTROPIC)).unwrap();
    let csv = d.join("sweep.csv");
    let pcr = critical();
    let values = format!(
        "ends.pl.z.force=-{},-{},-{}",
        0.5 * pcr,
        0.9 * pcr,
        1.5 * pcr
    );
    support::spanrod_ok(&[&"sweep", &file, &"--vary", &values, &"--csv", &csv]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| {
        head.iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no {name} in {head:?}"))
    };
    let (s, u, w) = (col("stability"), col("unstable_directions"), col("warm"));
    assert!(w < s, "added beside the existing columns: {head:?}");
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 3);
    assert_eq!((rows[0][s], rows[0][u]), ("stable", "0"), "{text}");
    assert_eq!((rows[1][s], rows[1][u]), ("stable", "0"), "{text}");
    // The last point is past a crossing: warm-started, its det J sign
    // differs from its neighbour's, so the chain cannot carry the verdict;
    // solved cold, the path switches onto the buckled branch at the
    // bifurcation, and the answer is the buckled column, stable.
    let y = col("y_pl");
    assert_eq!(rows[2][w], "false", "{text}");
    assert_eq!((rows[2][s], rows[2][u]), ("stable", "0"), "{text}");
    let lateral: f64 = rows[2][y].parse().unwrap();
    assert!(lateral.abs() > 0.5 * L, "buckled: y_pl {lateral} m\n{text}");
    std::fs::remove_dir_all(&d).ok();
}

/// The shipped helix's load path passes two folds (arclength continuation):
/// the load rises to the first and falls to the second, and each is
/// classified so and located to 1e-8 in load fraction. Its end moment has fixed axes, which is not conservative:
/// the answer's stability is undetermined.
#[test]
fn the_helix_path_classifies_its_folds_and_leaves_stability_undetermined() {
    let d = dir("helix");
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (stdout, doc) = solve_file(&d, &manifest.join("../examples/helix.toml"));
    let points = doc["critical_points"].as_array().unwrap();
    assert_eq!(points.len(), 2, "{stdout}");
    for p in points {
        assert_eq!(p["kind"], "fold", "{p}");
        assert_eq!(p["located"], true, "{p}");
        let (from, to) = (
            p["from_lambda"].as_f64().unwrap(),
            p["to_lambda"].as_f64().unwrap(),
        );
        assert!((to - from).abs() <= 1e-8, "bracket [{from}, {to}]");
    }
    let lambda = |p: &Value, k: &str| p[k].as_f64().unwrap();
    // The first fold is the higher (the load rose to it, then fell to the
    // second).
    assert!(lambda(&points[0], "from_lambda") > lambda(&points[1], "from_lambda"));
    assert!(
        stdout.contains("a fold (limit point) on the load path"),
        "{stdout}"
    );
    assert!(stdout.contains("the load falling before it"), "{stdout}");
    assert_eq!(doc["stability"], "undetermined");
    assert!(doc["unstable_directions"].is_null());
    let why = doc["stability_reason"].as_str().unwrap();
    assert!(why.contains("end moment of fixed axes"), "{why}");
    std::fs::remove_dir_all(&d).ok();
}

/// The helix of the 3D baseline suite (`benches/baseline/scenes/helix.toml`,
/// hermite6 on 10 elements, its path on midpoint elements) passes the same
/// two folds, both located, in at most 150 Newton iterations in all: each
/// point of a fold's location starts from the chord between the bracket's
/// ends, and a natural step's corrector that needs a line-search cut to
/// 1/8 gives up at once (`docs/solver.md`, "The direct step and the
/// survey": 144 measured).
#[test]
fn the_baseline_helix_locates_both_folds_in_at_most_150_iterations() {
    let d = dir("helix_baseline");
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (stdout, doc) = solve_file(&d, &manifest.join("../benches/baseline/scenes/helix.toml"));
    let points = doc["critical_points"].as_array().unwrap();
    assert_eq!(points.len(), 2, "{stdout}");
    for p in points {
        assert_eq!(p["kind"], "fold", "{p}");
        assert_eq!(p["located"], true, "{p}");
    }
    let iterations = doc["iterations_all_starts"].as_u64().unwrap();
    assert!(iterations <= 150, "{iterations} iterations\n{stdout}");
    std::fs::remove_dir_all(&d).ok();
}

/// A 200 m drill collar (OD 0.2032 m, ID 0.0714 m, steel, in air) hung from
/// a clamp, the bit pinned at the bottom and pushed up by a weight on bit of
/// 168 kN, stays straight on its load path (nothing bends it sideways), far
/// above its critical weight on bit. Its steps were 0.25, 0.5 and 1, across
/// which the eigenvalue follower flagged nothing, and it was reported
/// stable; steps onto its compressed states are now at most 1/16, and the
/// pair crossing is located (load fraction 0.16837: the compressed length,
/// 168 kN over the 2.19 kN/m weight, does not change with the load factor).
#[test]
fn a_straight_drill_collar_far_above_its_critical_weight_on_bit_is_unstable() {
    // Kept to the branch followed from the start: by default the path
    // switches at the bifurcation (`docs/solver.md`, "Branch switching").
    let d = dir("collar");
    let scene = "[rod]\nlength = 200.0\nelements = 200\n[section]\nouter_diameter = 0.2032\n\
                 inner_diameter = 0.0714\nyoungs_modulus = 2.07e11\npoisson_ratio = 0.3\n\
                 density = 7850\n[ends.p0]\npreset = \"clamped\"\nposition = [0.0, 0.0, 0.0]\n\
                 tangent = [0.0, 0.0, -1.0]\nroll = 0.0\n[ends.pl]\npreset = \"pinned\"\n\
                 position = [0.0, 0.0, -200.0]\ntangent = [0.0, 0.0, -1.0]\n\
                 z = { force = 168e3 }\n[[effects]]\nkind = \"weight\"\n\
                 [solver]\nbranch = \"followed\"\n";
    let (stdout, doc) = solve(&d, scene);
    let lateral = doc["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| {
            n["r"][0]
                .as_f64()
                .unwrap()
                .hypot(n["r"][1].as_f64().unwrap())
        })
        .fold(0.0f64, f64::max);
    assert!(lateral < 1e-9, "straight: {lateral} m");
    assert_eq!(doc["stability"], "unstable", "{stdout}");
    assert!(
        doc["unstable_directions"].as_u64().unwrap() >= 2,
        "{stdout}"
    );
    let first = &doc["critical_points"][0];
    assert_eq!(first["kind"], "repeated_eigenvalue", "{doc:#}");
    assert_eq!(first["located"], true);
    std::fs::remove_dir_all(&d).ok();
}

/// The same drill collar by default: the bifurcation is subcritical (on the
/// buckled branch the load falls, `-1.5e-4` in load fraction at an arclength
/// of 0.05), and the path follows the branch down to its fold (a minimum near
/// load fraction 0.0753) and up again to full load, where the collar is bent
/// far over (no wellbore holds it). On the way up `det J` changes sign again
/// and again: on this branch the neutral rotation of the buckled shape about
/// the axis leaves its sign to rounding (the neutral eigenvalue measured up
/// to 1.7e-10), and these crossings cannot be told from that noise. Counted,
/// they made the answer "unstable, 6 directions"; it is undetermined, and
/// says why.
#[test]
fn the_drill_collar_by_default_takes_its_subcritical_branch_and_cannot_vouch_for_it() {
    let d = dir("collar-default");
    let scene = "[rod]\nlength = 200.0\nelements = 200\n[section]\nouter_diameter = 0.2032\n\
                 inner_diameter = 0.0714\nyoungs_modulus = 2.07e11\npoisson_ratio = 0.3\n\
                 density = 7850\n[ends.p0]\npreset = \"clamped\"\nposition = [0.0, 0.0, 0.0]\n\
                 tangent = [0.0, 0.0, -1.0]\nroll = 0.0\n[ends.pl]\npreset = \"pinned\"\n\
                 position = [0.0, 0.0, -200.0]\ntangent = [0.0, 0.0, -1.0]\n\
                 z = { force = 168e3 }\n[[effects]]\nkind = \"weight\"\n";
    let (stdout, doc) = solve(&d, scene);
    assert_eq!(doc["stability"], "undetermined", "{stdout}");
    assert!(
        doc["stability_reason"]
            .as_str()
            .unwrap()
            .contains("neutral rotation"),
        "{doc:#}"
    );
    let switches = doc["branch_switches"].as_array().unwrap();
    assert_eq!(switches.len(), 1, "{doc:#}");
    assert_eq!(switches[0]["change"], -1, "subcritical: {doc:#}");
    assert!(
        switches[0]["to_lambda"].as_f64().unwrap()
            < switches[0]["critical_lambda"].as_f64().unwrap()
    );
    let points = doc["critical_points"].as_array().unwrap();
    assert_eq!(points[1]["kind"], "fold", "{doc:#}");
    let lateral = doc["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| {
            n["r"][0]
                .as_f64()
                .unwrap()
                .hypot(n["r"][1].as_f64().unwrap())
        })
        .fold(0.0f64, f64::max);
    assert!(lateral > 1.0, "buckled: {lateral} m\n{stdout}");
    std::fs::remove_dir_all(&d).ok();
}

/// Greenhill's shaft (clamped at P0; at PL held against lateral motion and
/// tilt, free along the axis, under a dead torque T about it; A = B =
/// 100 N m², L = 10 m, 256 midpoint elements) at 1.1 times its critical
/// torque `T_cr L / A = 8.98681892`, kept to the straight branch
/// (`branch = "followed"`): the helical mode (a repeated eigenvalue: it
/// may turn about the axis) has passed zero, so the straight shaft is
/// unstable in two directions, whatever C. With C = 20 N m² the twist is
/// 49 rad (almost eight turns), with C = 300 N m² 3.3 rad. At 0.9 times the
/// critical torque it is stable.
#[test]
fn greenhills_shaft_past_its_critical_torque_is_unstable_whatever_c() {
    let d = dir("greenhill");
    let critical = 2.0 * 4.493_409_457_909_064 * 100.0 / L;
    for c in [20.0, 80.0, 300.0] {
        for (factor, verdict, directions) in [(0.9, "stable", 0), (1.1, "unstable", 2)] {
            let scene = format!(
                "[rod]\nlength = {L}\nelements = 256\n[section]\nbending_stiffness = 100.0\n\
                 torsional_stiffness = {c}\n[ends.p0]\npreset = \"clamped\"\n\
                 position = [0.0, 0.0, 0.0]\ntangent = [0.0, 0.0, 1.0]\nroll = 0.0\n\
                 [ends.pl]\npreset = \"clamped\"\nposition = [0.0, 0.0, {L}]\n\
                 tangent = [0.0, 0.0, 1.0]\nroll = 0.0\nz = {{ force = 0.0 }}\n\
                 rz = {{ moment = {} }}\n[solver]\nbranch = \"followed\"\n",
                factor * critical
            );
            let file = d.join("shaft.toml");
            std::fs::write(&file, scene).unwrap();
            let (stdout, doc) = solve_file(&d, &file);
            assert_eq!(
                (
                    doc["stability"].as_str(),
                    doc["unstable_directions"].as_i64()
                ),
                (Some(verdict), Some(directions)),
                "C = {c}, {factor} T_cr\n{stdout}"
            );
        }
    }
    std::fs::remove_dir_all(&d).ok();
}

/// A compressed cantilever far below any critical load: the 3D cantilever
/// of the baseline suite (`benches/baseline/scenes/cantilever3d.toml`:
/// L = 1 m, A = 1, B = 2, C = 0.8 N m², a dead tip force (3, 2, -1) N, so
/// 1 N of compression along the unloaded axis, below the clamped-free
/// critical load pi² A / 4 L² = 2.47 N), on 20 midpoint elements. Its load
/// path is the direct step alone (`docs/solver.md`, "The load path"): plain
/// Newton at full load, whose survey at the cap's spacing (1/16) finds the
/// sign of `det J` unchanged; the steps capped at 1/16 onto the compressed
/// state took 16 steps. The answer is stable and no critical point is seen.
#[test]
fn a_compressed_cantilever_below_its_critical_load_takes_the_whole_load_in_one_step() {
    let d = dir("direct");
    let scene = "[rod]\nlength = 1.0\nelements = 20\n[section]\nbending_stiffness_1 = 1.0\n\
                 bending_stiffness_2 = 2.0\ntorsional_stiffness = 0.8\n[ends.p0]\n\
                 preset = \"clamped\"\nposition = [0.0, 0.0, 0.0]\n[ends.pl]\npreset = \"free\"\n\
                 x = { force = 3.0 }\ny = { force = 2.0 }\nz = { force = -1.0 }\n";
    let (stdout, doc) = solve(&d, scene);
    assert_eq!(doc["stability"], "stable", "{stdout}");
    assert_eq!(doc["unstable_directions"], 0, "{stdout}");
    assert!(
        doc["critical_points"].as_array().unwrap().is_empty(),
        "{doc:#}"
    );
    // The path's converged load fractions: the start and full load.
    assert_eq!(doc["load_steps"], 2, "{stdout}");
    std::fs::remove_dir_all(&d).ok();
}

/// The anisotropic column (B = 2 A) at 4 P_cr kept to the followed branch:
/// the straight column passes both planes' critical loads, at load fractions
/// 1/4 and 1/2, and plain Newton at full load converges to the straight
/// state at once, with the sign of `det J` it started with (two eigenvalues
/// crossed). The direct step's survey sees the sign change at 1/4 and the
/// path follows with steps no longer than 1/16 across the compressed
/// state: both crossings are located, and the answer has two unstable
/// directions. Accepting the direct step would report it stable.
#[test]
fn the_direct_step_is_refused_across_two_critical_loads() {
    let d = dir("two-crossings");
    let scene =
        column_scene(4.0 * critical(), 0.0, 40, ANISOTROPIC) + "[solver]\nbranch = \"followed\"\n";
    let (stdout, doc) = solve(&d, &scene);
    assert_eq!(doc["stability"], "unstable", "{stdout}");
    assert_eq!(doc["unstable_directions"], 2, "{stdout}");
    let points = doc["critical_points"].as_array().unwrap();
    assert_eq!(points.len(), 2, "{doc:#}");
    for (c, at) in points.iter().zip([0.25, 0.5]) {
        let from = c["from_lambda"].as_f64().unwrap();
        assert_eq!(c["located"], true, "{c}");
        assert!(
            (from - at).abs() < 2e-3 * at,
            "located at {from}, expected {at}"
        );
    }
    std::fs::remove_dir_all(&d).ok();
}

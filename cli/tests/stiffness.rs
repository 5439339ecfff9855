//! The `stiffness` key of `spanrod solve --json` and the `stiffness:ROW:COLUMN`
//! column of `spanrod sweep`, against closed forms whose discrete answer is
//! exact: a straight beam clamped at both ends, PL free to slide axially, on
//! Hermite elements (the linear beam's cubic deflection is in their space):
//! the textbook 12 × 12 of an Euler-Bernoulli beam with torsion; and a
//! pinned-pinned rod under an axial dead force T, whose lateral end stiffness
//! is T / L (the rod turns rigidly).

// The matrices are indexed by component in lockstep with the expected ones.
#![allow(clippy::needless_range_loop)]

use serde_json::Value;

mod support;

const BEAM: &str = r#"
[rod]
length = 10.0
elements = 8
scheme = "hermite4"
[section]
bending_stiffness = 100.0
torsional_stiffness = 80.0
[ends.p0]
preset = "clamped"
tangent = [1.0, 0.0, 0.0]
[ends.pl]
preset = "clamped"
position = [10.0, 0.0, 0.0]
tangent = [1.0, 0.0, 0.0]
x = { force = 0.0 }
"#;

const STRING: &str = r#"
[rod]
length = 10.0
elements = 20
[section]
bending_stiffness = 100.0
torsional_stiffness = 80.0
[ends.p0]
preset = "pinned"
tangent = [1.0, 0.0, 0.0]
[ends.pl]
preset = "pinned"
position = [10.0, 0.0, 0.0]
tangent = [1.0, 0.0, 0.0]
x = { force = 100.0 }
"#;

fn solve_json(name: &str, scene: &str) -> Value {
    let dir = std::env::temp_dir().join(format!("spanrod-stiffness-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("scene.toml");
    std::fs::write(&path, scene).unwrap();
    let json = dir.join("out.json");
    support::spanrod_ok(&[&"solve", &path, &"--json", &json]);
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    v["stiffness"].clone()
}

fn entry(k: &Value, key: &str, i: usize, j: usize) -> Option<f64> {
    k[key][i][j].as_f64()
}

/// The clamped-clamped beam (A = B = EI = 100 N m², C = GJ = 80 N m², L = 10 m,
/// along x): per bending plane `[v1, θ1, v2, θ2]` the matrix
/// `EI/L³ [[12, 6L, -12, 6L], [6L, 4L², -6L, 2L²], ...]` (signs by the plane's
/// rotation axis), torsion `GJ/L [[1, -1], [-1, 1]]`; PL's axial direction
/// carries a prescribed force, so its row and column are null.
#[test]
fn solve_json_gives_the_beam_stiffness() {
    let k = solve_json("beam", BEAM);
    assert_eq!(k["error"], Value::Null);
    assert_eq!(k["components"][7], "pl.y");
    assert_eq!(k["units"][7][11], "N/rad");
    let (ei, gj, l): (f64, f64, f64) = (100.0, 80.0, 10.0);
    let (a, b, c, d) = (
        12.0 * ei / l.powi(3),
        6.0 * ei / l.powi(2),
        4.0 * ei / l,
        2.0 * ei / l,
    );
    // (row, column, value): the y-rz plane, the z-ry plane (the rotation's
    // sign flips the coupling), torsion.
    let mut expected = vec![[0.0; 12]; 12];
    let plane = |m: &mut Vec<[f64; 12]>, v: [usize; 2], t: [usize; 2], s: f64| {
        let dofs = [v[0], t[0], v[1], t[1]];
        let k4 = [
            [a, s * b, -a, s * b],
            [s * b, c, -s * b, d],
            [-a, -s * b, a, -s * b],
            [s * b, d, -s * b, c],
        ];
        for i in 0..4 {
            for j in 0..4 {
                m[dofs[i]][dofs[j]] = k4[i][j];
            }
        }
    };
    plane(&mut expected, [1, 7], [5, 11], 1.0);
    plane(&mut expected, [2, 8], [4, 10], -1.0);
    expected[3][3] = gj / l;
    expected[9][9] = gj / l;
    expected[3][9] = -gj / l;
    expected[9][3] = -gj / l;
    for i in 0..12 {
        for j in 0..12 {
            let got = entry(&k, "matrix", i, j);
            if i == 6 || j == 6 {
                assert_eq!(got, None, "({i}, {j}): PL's x carries a force");
                continue;
            }
            let got = got.unwrap_or_else(|| panic!("({i}, {j}) undefined"));
            assert!(
                (got - expected[i][j]).abs() < 1e-9 * c,
                "({i}, {j}): {got} against {}",
                expected[i][j]
            );
        }
    }
    for i in 0..6 {
        for j in 0..6 {
            assert_eq!(k["pl"][i][j], k["matrix"][6 + i][6 + j]);
        }
    }
    assert!(k["asymmetry"].as_f64().unwrap() < 1e-12);
    assert_eq!(k["conservative"], true);
}

/// Pinned-pinned under T = 100 N along x, L = 10 m: lateral entries ±T/L;
/// every rotation is free, so no rotation row is defined.
#[test]
fn solve_json_gives_the_taut_string_stiffness() {
    let k = solve_json("string", STRING);
    for (i, j, v) in [
        (7, 7, 10.0),
        (8, 8, 10.0),
        (1, 7, -10.0),
        (2, 2, 10.0),
        (1, 1, 10.0),
    ] {
        let got = entry(&k, "matrix", i, j).unwrap();
        assert!((got - v).abs() < 1e-9 * v.abs(), "({i}, {j}): {got}");
    }
    for c in [3, 4, 5, 9, 10, 11] {
        assert_eq!(k["prescribed"][c], false);
        assert_eq!(entry(&k, "matrix", c, c), None);
    }
}

/// `--output stiffness:pl.y:pl.y` is a column of the sweep CSV: T/L at each
/// tension; a component that is not prescribed is refused by name.
#[test]
fn a_sweep_outputs_a_stiffness_entry() {
    let dir = std::env::temp_dir().join(format!("spanrod-stiffness-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("string.toml");
    std::fs::write(&scene, STRING).unwrap();
    let csv = dir.join("k.csv");
    let vary = "ends.pl.x.force=50,100,200";
    support::spanrod_ok(&[
        &"sweep",
        &scene,
        &"--vary",
        &vary,
        &"--output",
        &"stiffness:pl.y:pl.y",
        &"--csv",
        &csv,
    ]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let at = header
        .iter()
        .position(|h| *h == "stiffness:pl.y:pl.y")
        .expect("the column");
    // The existing columns stay, the entry after the outputs.
    assert!(header.contains(&"force_pl_y") && header.contains(&"iterations"));
    let values: Vec<f64> = lines
        .map(|l| l.split(',').nth(at).unwrap().parse().unwrap())
        .collect();
    for (v, t) in values.iter().zip([50.0, 100.0, 200.0]) {
        assert!((v - t / 10.0).abs() < 1e-9 * t, "{v} at T = {t}");
    }
    let out = support::spanrod(&[
        &"sweep",
        &scene,
        &"--vary",
        &vary,
        &"--output",
        &"stiffness:pl.rx:pl.y",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("pl.rx is not prescribed in this scene"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

//! `spanrod solve` on a mooring line resting on a rigid seabed
//! (`examples/mooring_seabed.toml`): the contact outputs of the JSON, the CSV
//! and the printed report, their agreement with each other and with the
//! global balance, and the laid length against the inextensible seabed
//! catenary; the seabed point data of the VTK file; the seabed columns of
//! `spanrod sweep` over the fairlead offset, node-resolved and with
//! `touchdown = "resolved"` (each point the single solve's answer); a seabed on a Hermite scheme is
//! refused naming `seabed`; the example's seabed as a bathymetry grid solves
//! and writes the seabed outputs, and a bad grid, or a line resting beyond
//! its grid, is refused with the key, the value and the rule, writing
//! nothing.

mod support;

use spanrod_cli::verify::seabed;
use std::path::{Path, PathBuf};
use support::{spanrod, spanrod_ok};

fn example(name: &str) -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .join("examples")
        .join(name)
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("spanrod-seabed-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn csv_column(csv: &Path, name: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let i = header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("no {name}: {header:?}"));
    lines
        .map(|l| l.split(',').nth(i).unwrap().parse().unwrap())
        .collect()
}

/// The laid length of the inextensible seabed catenary of the example (700 m
/// of 1100 N/m from an anchor on the seabed to a fairlead 600 m away and 200 m
/// up): `L - sqrt(ZF² + 2 a ZF)` with `a = HF / w` the root of
/// `L - Ls + a asinh(Ls / a) = XF` (bisection).
fn catenary_laid_length() -> f64 {
    catenary_laid_length_at(600.0)
}

/// The same with the fairlead `xf` (m) from the anchor.
fn catenary_laid_length_at(xf: f64) -> f64 {
    let (l, zf) = (700.0f64, 200.0f64);
    let ls = |a: f64| (zf * zf + 2.0 * a * zf).sqrt();
    let f = |a: f64| l - ls(a) + a * (ls(a) / a).asinh() - xf;
    l - ls(seabed::bisect(&f, 1e-6, (l * l - zf * zf) / (2.0 * zf)))
}

#[test]
fn a_mooring_scene_reports_its_contact_force_touchdown_and_laid_length() {
    let dir = scratch("mooring");
    let (json, csv) = (dir.join("out.json"), dir.join("out.csv"));
    let scene = example("mooring_seabed.toml");
    let stdout = spanrod_ok(&[&"solve", &scene, &"--json", &json, &"--csv", &csv]);
    assert!(stdout.contains("seabed     laid length"), "{stdout}");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let seabed = &doc["seabed"];
    let laid = seabed["laid_length"].as_f64().unwrap();
    let reference = catenary_laid_length();
    // Resolved to the 10 m elements.
    assert!(
        (laid - reference).abs() <= 10.0,
        "{laid} against {reference}"
    );
    let touchdown = seabed["touchdown"].as_array().unwrap();
    assert_eq!(touchdown.len(), 1, "{touchdown:?}");
    let s_td = touchdown[0]["s"].as_f64().unwrap();
    assert!((s_td - reference).abs() <= 10.0, "{s_td}");
    // The seabed, the anchor and the fairlead carry the weight together.
    let total = seabed["total_contact_force"].as_f64().unwrap();
    let fz = |end: &str| doc["reactions"][end]["force"][2].as_f64().unwrap();
    let weight = 1100.0 * 700.0;
    let balance = total + fz("p0") + fz("pl") - weight;
    assert!(balance.abs() <= 1e-8 * weight, "{balance}");
    // Per node, JSON and CSV agree; the grounded run away from the anchor and
    // the touchdown carries w per length (the averaged value: the nodal
    // forces alternate about w h, `docs/contact.md`), the suspended part
    // nothing, and no node is below the seabed.
    let nodes = doc["nodes"].as_array().unwrap();
    let per_length = csv_column(&csv, "contact_force_per_length");
    let force = csv_column(&csv, "contact_force");
    let z = csv_column(&csv, "z");
    assert_eq!(per_length.len(), nodes.len());
    for (i, n) in nodes.iter().enumerate() {
        // The two writers' text forms of one number.
        let same = |a: f64, b: f64| (a - b).abs() <= 1e-14 * a.abs().max(1.0);
        assert!(same(n["contact_force"].as_f64().unwrap(), force[i]));
        assert!(same(
            n["contact_force_per_length"].as_f64().unwrap(),
            per_length[i]
        ));
        assert!(z[i] >= -200.0 - 1e-9, "node {i} at z = {}", z[i]);
        let s = n["s"].as_f64().unwrap();
        if s > 50.0 && s < s_td - 50.0 {
            assert!(
                (per_length[i] - 1100.0).abs() <= 1e-6 * 1100.0,
                "{s}: {}",
                per_length[i]
            );
        }
        if s > s_td + 10.0 {
            assert_eq!(per_length[i], 0.0, "{s}");
        }
    }
    let sum: f64 = force.iter().sum();
    assert!((sum - total).abs() <= 1e-9 * total);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The point data of a legacy VTK file as `spanrod solve --vtk` writes it:
/// each array's name and its values per point (one for a scalar, three for a
/// vector), in the file's order.
fn vtk_point_data(vtk: &Path) -> Vec<(String, Vec<Vec<f64>>)> {
    let text = std::fs::read_to_string(vtk).unwrap();
    let mut lines = text.lines();
    let n: usize = lines
        .by_ref()
        .find_map(|l| l.strip_prefix("POINT_DATA "))
        .expect("POINT_DATA")
        .parse()
        .unwrap();
    let mut arrays = vec![];
    while let Some(head) = lines.next() {
        let words: Vec<&str> = head.split_whitespace().collect();
        let (name, width) = match words[..] {
            ["SCALARS", name, "double", "1"] => {
                assert_eq!(lines.next(), Some("LOOKUP_TABLE default"));
                (name, 1)
            }
            ["VECTORS", name, "double"] => (name, 3),
            _ => panic!("not an array header: {head}"),
        };
        let values: Vec<Vec<f64>> = (0..n)
            .map(|_| {
                let row: Vec<f64> = lines
                    .next()
                    .unwrap()
                    .split_whitespace()
                    .map(|v| v.parse().unwrap())
                    .collect();
                assert_eq!(row.len(), width, "{name}");
                row
            })
            .collect();
        arrays.push((name.to_string(), values));
    }
    arrays
}

/// The point data every VTK file has, in order, before any of a pipe's or a
/// seabed's.
const VTK_ARRAYS: [&str; 7] = [
    "s",
    "force",
    "moment",
    "force_body",
    "moment_body",
    "curvature",
    "tangent",
];

/// The VTK file of the seabed example carries `contact_force` (N) and
/// `contact_force_per_length` (N/m) after the common arrays, with the JSON's
/// values at every node (to the text forms' rounding); a scene without a
/// seabed (the suspended mooring line, and a pipe with its stresses and
/// pressures) has no
/// contact arrays and its arrays are the ones it had before.
#[test]
fn the_vtk_file_carries_the_seabed_point_data_of_the_json() {
    let dir = scratch("vtk");
    let (json, vtk) = (dir.join("out.json"), dir.join("out.vtk"));
    spanrod_ok(&[
        &"solve",
        &example("mooring_seabed.toml"),
        &"--json",
        &json,
        &"--vtk",
        &vtk,
    ]);
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let nodes = doc["nodes"].as_array().unwrap();
    let arrays = vtk_point_data(&vtk);
    let names: Vec<&str> = arrays.iter().map(|(n, _)| n.as_str()).collect();
    let mut expected = VTK_ARRAYS.to_vec();
    expected.extend(["contact_force", "contact_force_per_length"]);
    assert_eq!(names, expected);
    let mut pressed = 0;
    for (name, values) in &arrays[VTK_ARRAYS.len()..] {
        assert_eq!(values.len(), nodes.len(), "{name}");
        for (i, (v, n)) in values.iter().zip(nodes).enumerate() {
            let want = n[name.as_str()].as_f64().unwrap();
            assert!(
                (v[0] - want).abs() <= 1e-14 * want.abs().max(1.0),
                "{name} at node {i}: {} in the VTK, {want} in the JSON",
                v[0]
            );
            pressed += usize::from(want > 0.0);
        }
    }
    // The laid part presses: the comparison is not of zeros alone.
    assert!(pressed > 40, "{pressed}");
    for (scene, pipe) in [("mooring_line.toml", false), ("riser_current.toml", true)] {
        let vtk = dir.join(scene.replace(".toml", ".vtk"));
        spanrod_ok(&[&"solve", &example(scene), &"--vtk", &vtk]);
        let arrays = vtk_point_data(&vtk);
        let names: Vec<&str> = arrays.iter().map(|(n, _)| n.as_str()).collect();
        let mut expected = VTK_ARRAYS.to_vec();
        if pipe {
            // The riser has pressures, hence `mises_triaxial`.
            expected.extend(["true_tension", "mises", "mises_triaxial"]);
        }
        assert_eq!(names, expected, "{scene}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `spanrod sweep` over the fairlead's offset of the example (540 to 640 m):
/// the seabed columns `laid_length`, `touchdown_s` (m) and
/// `total_contact_force` (N) follow `effective_tension_min`; the laid length
/// falls as the fairlead moves away, within one element (10 m) of the
/// inextensible seabed catenary's at every point; the line is grounded from
/// the anchor, so the touchdown is at `s` = laid length; and the seabed and
/// the two ends carry the weight (1e-8 of it) at every point.
#[test]
fn a_sweep_over_the_fairlead_offset_reports_the_laid_length_falling() {
    let dir = scratch("sweep");
    let csv = dir.join("sweep.csv");
    let scene = example("mooring_seabed.toml");
    spanrod_ok(&[
        &"sweep",
        &scene,
        &"--vary",
        &"ends.pl.position.0=540:640:20",
        &"--csv",
        &csv,
        &"--output",
        &"laid_length",
    ]);
    let header = std::fs::read_to_string(&csv).unwrap();
    let header: Vec<&str> = header.lines().next().unwrap().split(',').collect();
    let after = header
        .iter()
        .position(|h| *h == "effective_tension_min")
        .unwrap();
    assert_eq!(
        header[after + 1..after + 4],
        ["laid_length", "touchdown_s", "total_contact_force"]
    );
    let xf = csv_column(&csv, "ends.pl.position.0");
    let laid = csv_column(&csv, "laid_length");
    let touchdown = csv_column(&csv, "touchdown_s");
    let total = csv_column(&csv, "total_contact_force");
    let (fz0, fzl) = (
        csv_column(&csv, "force_p0_z"),
        csv_column(&csv, "force_pl_z"),
    );
    assert_eq!(xf.len(), 6);
    let weight = 1100.0 * 700.0;
    for i in 0..xf.len() {
        let reference = catenary_laid_length_at(xf[i]);
        eprintln!(
            "XF {} m: laid {} m (catenary {reference:.2}), touchdown s = {} m, contact {} N",
            xf[i], laid[i], touchdown[i], total[i]
        );
        assert!(
            (laid[i] - reference).abs() <= 10.0,
            "{}: {}",
            xf[i],
            laid[i]
        );
        assert_eq!(touchdown[i], laid[i], "{}", xf[i]);
        let balance = total[i] + fz0[i] + fzl[i] - weight;
        assert!(balance.abs() <= 1e-8 * weight, "{}: {balance}", xf[i]);
        if i > 0 {
            assert!(
                laid[i] < laid[i - 1],
                "{}: {} after {}",
                xf[i],
                laid[i],
                laid[i - 1]
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_seabed_on_a_hermite_scheme_is_refused() {
    let dir = scratch("hermite");
    let text = std::fs::read_to_string(example("mooring_seabed.toml"))
        .unwrap()
        .replace(
            "element_length = 10.0 ",
            "element_length = 10.0\nscheme = \"hermite4\" ",
        );
    let path = dir.join("hermite.toml");
    std::fs::write(&path, text).unwrap();
    let out = spanrod(&[&"solve", &path]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("seabed") && err.contains("midpoint"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The example's `[seabed]` replaced by `table`.
fn with_seabed(table: &str) -> String {
    let text = std::fs::read_to_string(example("mooring_seabed.toml")).unwrap();
    let at = text.find("[seabed]").unwrap();
    format!("{}{table}", &text[..at])
}

/// The example on a horizontal grid at z = -200 m: `spanrod solve` writes
/// the JSON's `seabed` with the plane's laid length (400 m on this mesh).
/// Bad grids through `spanrod solve`: a non-zero exit, the key, the value
/// and the rule on stderr, and neither the JSON nor the CSV written; and a
/// grid that stops short of the laid line (x up to 200 m of the 400 m laid)
/// is refused naming the first node that rests beyond it.
#[test]
fn bathymetry_grids_solve_and_bad_ones_are_refused_writing_nothing() {
    let dir = scratch("bathymetry");
    let flat = "[seabed]\nbathymetry = { x = [-50.0, 300.0, 700.0], y = [-10.0, 10.0], z = \
                [[-200.0, -200.0, -200.0], [-200.0, -200.0, -200.0]] }\n";
    let path = dir.join("flat.toml");
    std::fs::write(&path, with_seabed(flat)).unwrap();
    let json = dir.join("flat.json");
    spanrod_ok(&[&"solve", &path, &"--json", &json]);
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(
        doc["seabed"]["laid_length"].as_f64(),
        Some(400.0),
        "{}",
        doc["seabed"]
    );
    let grid = |x: &str, y: &str, z: &str| {
        format!("[seabed]\nbathymetry = {{ x = {x}, y = {y}, z = {z} }}\n")
    };
    let cases = [
        (
            grid(
                "[0.0, 500.0, 400.0]",
                "[-1.0, 1.0]",
                "[[-200.0, -200.0, -200.0], [-200.0, -200.0, -200.0]]",
            ),
            "seabed.bathymetry.x: [0.0, 500.0, 400.0]: coordinates must be strictly increasing (m)",
        ),
        (
            grid("[0.0, 700.0]", "[0.0]", "[[-200.0, -200.0]]"),
            "seabed.bathymetry.y: [0.0]: needs at least 2 coordinates (m)",
        ),
        (
            grid(
                "[0.0, 700.0]",
                "[-1.0, 1.0]",
                "[[-200.0, -200.0], [-200.0]]",
            ),
            "seabed.bathymetry.z.1: 1 heights for 2 x coordinates: every row of z needs one height per x coordinate",
        ),
        (
            format!(
                "z = -200.0\n{}",
                grid(
                    "[0.0, 700.0]",
                    "[-1.0, 1.0]",
                    "[[-200.0, -200.0], [-200.0, -200.0]]"
                )
            )
            .replacen("z = -200.0\n[seabed]\n", "[seabed]\nz = -200.0\n", 1),
            "seabed.z: a seabed is a plane (z, normal) or a bathymetry grid, not both",
        ),
        (
            grid(
                "[-50.0, 200.0]",
                "[-10.0, 10.0]",
                "[[-200.0, -200.0], [-200.0, -200.0]]",
            ),
            "seabed.bathymetry: node 21 (s = 210 m) rests on the seabed at (x, y) = (210",
        ),
    ];
    for (k, (table, expected)) in cases.iter().enumerate() {
        let path = dir.join(format!("bad{k}.toml"));
        std::fs::write(&path, with_seabed(table)).unwrap();
        let (json, csv) = (
            dir.join(format!("bad{k}.json")),
            dir.join(format!("bad{k}.csv")),
        );
        let out = spanrod(&[&"solve", &path, &"--json", &json, &"--csv", &csv]);
        assert!(!out.status.success(), "case {k} exited 0");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(expected), "case {k}: {err}");
        assert!(!json.exists() && !csv.exists(), "case {k} wrote output");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `spanrod sweep` with `touchdown = "resolved"`: every point of a sweep over
/// the fairlead's offset is the answer `spanrod solve` gives for that point's
/// scene alone (a node moved onto the touchdown and the line solved again),
/// though the sweep's points start warm from their neighbours on the
/// scene's own mesh: the fairlead's and the anchor's forces within 1e-9 of
/// the fairlead's force, the touchdown's arc length and the laid length
/// within 1e-6 m, and the touchdown's `s` the laid length (grounded from the
/// anchor), within a bending length `sqrt(EI / HF)` plus 1 m of the
/// inextensible seabed catenary's laid length where the node-resolved sweep
/// is within one element (10 m).
#[test]
fn a_sweep_with_the_touchdown_resolved_gives_each_points_own_answer() {
    let dir = scratch("sweep_resolved");
    let text = std::fs::read_to_string(example("mooring_seabed.toml"))
        .unwrap()
        .replace("z = -200.0 ", "touchdown = \"resolved\"\nz = -200.0 ");
    let scene = dir.join("resolved.toml");
    std::fs::write(&scene, &text).unwrap();
    let csv = dir.join("sweep.csv");
    spanrod_ok(&[
        &"sweep",
        &scene,
        &"--vary",
        &"ends.pl.position.0=580:600:10",
        &"--threads",
        &"1",
        &"--csv",
        &csv,
    ]);
    let xf = csv_column(&csv, "ends.pl.position.0");
    assert_eq!(xf.len(), 3);
    let text_csv = std::fs::read_to_string(&csv).unwrap();
    let header: Vec<&str> = text_csv.lines().next().unwrap().split(',').collect();
    let w = header.iter().position(|h| *h == "warm").unwrap();
    let warm: Vec<&str> = text_csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(w).unwrap())
        .collect();
    assert_eq!(warm, ["false", "true", "true"], "{text_csv}");
    let columns = [
        "force_pl_x",
        "force_pl_z",
        "force_p0_x",
        "force_p0_z",
        "laid_length",
        "touchdown_s",
    ];
    let swept: Vec<Vec<f64>> = columns.iter().map(|c| csv_column(&csv, c)).collect();
    for (i, x) in xf.iter().enumerate() {
        let alone = dir.join(format!("alone{i}.toml"));
        std::fs::write(
            &alone,
            text.replace(
                "position = [600.0, 0.0, 0.0]",
                &format!("position = [{x:?}, 0.0, 0.0]"),
            ),
        )
        .unwrap();
        let json = dir.join(format!("alone{i}.json"));
        spanrod_ok(&[&"solve", &alone, &"--json", &json]);
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        let end = |e: &str, k: usize| v["reactions"][e]["force"][k].as_f64().unwrap();
        let seabed = &v["seabed"];
        let laid = seabed["laid_length"].as_f64().unwrap();
        let s_td = seabed["touchdown"][0]["s"].as_f64().unwrap();
        let expected = [
            end("pl", 0),
            end("pl", 2),
            end("p0", 0),
            end("p0", 2),
            laid,
            s_td,
        ];
        let hf = expected[0].abs();
        for (c, column) in columns.iter().enumerate() {
            let tolerance = if c < 4 { 1e-9 * hf } else { 1e-6 };
            assert!(
                (swept[c][i] - expected[c]).abs() <= tolerance,
                "XF {x} m, {column}: the sweep's {} against the solve's {}",
                swept[c][i],
                expected[c]
            );
        }
        let bending = (1.0e4 / hf).sqrt();
        let reference = catenary_laid_length_at(*x);
        assert!(
            (swept[4][i] - reference).abs() <= bending + 1.0,
            "XF {x} m: laid {} m against the catenary's {reference} m",
            swept[4][i]
        );
        assert_eq!(swept[5][i], swept[4][i], "XF {x} m");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

//! Friction as an output: the per-node `friction_force` (N) and
//! `friction_force_per_length` (N/m) of the JSON, the CSV and the VTK file
//! on a seabed and in a wellbore with friction, their agreement with each
//! other and with Coulomb's law along the stated slide (the friction at a
//! pressed node is the axial coefficient times its contact force, signed by
//! the slide), the contact plot; and the sweep columns of a wellbore
//! (`hook_load`, `surface_torque`, `total_side_force`) and of friction
//! (`total_friction_force`).

mod support;

use std::path::{Path, PathBuf};
use support::spanrod_ok;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("spanrod-friction-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn csv_table(csv: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|v| match v {
                    "true" => 1.0,
                    "false" => 0.0,
                    _ => v.parse().unwrap_or(f64::NAN),
                })
                .collect()
        })
        .collect();
    (header, rows)
}

fn column(table: &(Vec<String>, Vec<Vec<f64>>), name: &str) -> Vec<f64> {
    let i = table
        .0
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no {name}: {:?}", table.0));
    table.1.iter().map(|r| r[i]).collect()
}

/// The scalar arrays of a legacy VTK file's point data, by name.
fn vtk_scalars(vtk: &Path) -> Vec<(String, Vec<f64>)> {
    let text = std::fs::read_to_string(vtk).unwrap();
    let mut lines = text.lines().skip_while(|l| !l.starts_with("POINT_DATA"));
    let n: usize = lines.next().unwrap()["POINT_DATA ".len()..]
        .parse()
        .unwrap();
    let mut out = vec![];
    while let Some(head) = lines.next() {
        let words: Vec<&str> = head.split_whitespace().collect();
        match words[..] {
            ["SCALARS", name, ..] => {
                lines.next();
                let v = (0..n)
                    .map(|_| lines.next().unwrap().parse().unwrap())
                    .collect();
                out.push((name.to_string(), v));
            }
            _ => {
                for _ in 0..n {
                    lines.next();
                }
            }
        }
    }
    out
}

/// The mooring line of `examples/mooring_seabed.toml` on a rigid seabed with
/// axial friction 0.1, the line pulled toward PL (the fairlead): low
/// enough that the friction capacity of the laid run, 0.1 w LB, is below
/// the fairlead's horizontal tension, so the whole run is in tension and
/// the friction is fully mobilised at every grounded node (with 0.3 the
/// line is in the slack regime, `docs/contact.md`).
const MOORING: &str = r#"
[rod]
length = 700.0
element_length = 10.0
[section]
bending_stiffness = 1.0e4
torsional_stiffness = 1.0e4
[ends.p0]
preset = "pinned"
position = [0.0, 0.0, -200.0]
tangent = [1.0, 0.0, 0.0]
[ends.pl]
preset = "pinned"
position = [600.0, 0.0, 0.0]
tangent = [1.0, 0.0, 0.0]
[[effects]]
kind = "weight"
per_length = [0.0, 0.0, -1100.0]
[seabed]
z = -200.0
axial_friction = 0.1
motion = "toward_pl"
"#;

/// Solves `scene` writing all three files; checks that the friction
/// columns are in the CSV, the JSON and the VTK file with the same values,
/// that at every node the friction is `sense × mu × contact force` (force
/// and per length) to rounding, and that some node is pressed; returns
/// the JSON document.
fn check_friction_outputs(name: &str, scene: &str, mu: f64, sense: f64) -> serde_json::Value {
    let dir = scratch(name);
    let path = dir.join("scene.toml");
    std::fs::write(&path, scene).unwrap();
    let (json, csv, vtk) = (
        dir.join("out.json"),
        dir.join("out.csv"),
        dir.join("out.vtk"),
    );
    spanrod_ok(&[
        &"solve", &path, &"--json", &json, &"--csv", &csv, &"--vtk", &vtk,
    ]);
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let nodes = doc["nodes"].as_array().unwrap();
    let table = csv_table(&csv);
    let n = table.0.len();
    assert_eq!(
        table.0[n - 4..],
        [
            "contact_force",
            "contact_force_per_length",
            "friction_force",
            "friction_force_per_length"
        ]
    );
    let vtk = vtk_scalars(&vtk);
    let names: Vec<&str> = vtk.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names[names.len() - 4..],
        [
            "contact_force",
            "contact_force_per_length",
            "friction_force",
            "friction_force_per_length"
        ]
    );
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
    let mut pressed = 0;
    for (quantity, of) in [
        ("friction_force", "contact_force"),
        ("friction_force_per_length", "contact_force_per_length"),
    ] {
        let from_csv = column(&table, quantity);
        let contact = column(&table, of);
        let from_vtk = &vtk.iter().find(|(n, _)| n == quantity).unwrap().1;
        assert_eq!(from_csv.len(), nodes.len());
        for (i, node) in nodes.iter().enumerate() {
            let from_json = node[quantity].as_f64().unwrap();
            assert!(close(from_csv[i], from_json), "{quantity} at {i}");
            assert!(close(from_vtk[i], from_json), "{quantity} at {i}");
            let coulomb = sense * mu * contact[i];
            assert!(
                (from_json - coulomb).abs() <= 1e-9 * contact[i].abs().max(1.0),
                "{name}: {quantity} at node {i} is {from_json}, mu x {of} is {coulomb}"
            );
            pressed += usize::from(contact[i] > 0.0);
        }
    }
    assert!(pressed > 20, "{name}: {pressed}");
    let _ = std::fs::remove_dir_all(&dir);
    doc
}

/// On the seabed pulled toward PL the friction on the line points toward
/// P0: `-0.1 P` at every pressed node, and the JSON's total is `-0.1` times
/// the total contact force.
#[test]
fn the_seabed_friction_is_written_per_node_against_the_slide() {
    let doc = check_friction_outputs("seabed", MOORING, 0.1, -1.0);
    let total = doc["seabed"]["total_friction_force"].as_f64().unwrap();
    let contact = doc["seabed"]["total_contact_force"].as_f64().unwrap();
    assert!(
        (total + 0.1 * contact).abs() <= 1e-9 * contact,
        "{total} {contact}"
    );
}

/// Pulled out of the hole the string's friction points down the hole, the
/// direction of increasing `s`: `+0.25 Q` at every node the wall pushes.
#[test]
fn the_wellbore_friction_is_written_per_node_down_the_hole_tripping_out() {
    check_friction_outputs("wellbore", support::DRILL_STRING, 0.25, 1.0);
}

/// A scene without friction has no friction columns.
#[test]
fn a_frictionless_seabed_has_no_friction_columns() {
    let dir = scratch("frictionless");
    let path = dir.join("scene.toml");
    std::fs::write(
        &path,
        MOORING.replace("axial_friction = 0.1\nmotion = \"toward_pl\"\n", ""),
    )
    .unwrap();
    let (json, csv) = (dir.join("out.json"), dir.join("out.csv"));
    spanrod_ok(&[&"solve", &path, &"--json", &json, &"--csv", &csv]);
    let header = std::fs::read_to_string(&csv).unwrap();
    assert!(
        header
            .lines()
            .next()
            .unwrap()
            .ends_with("contact_force_per_length")
    );
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert!(doc["nodes"][0].get("friction_force").is_none());
    assert!(doc["seabed"].get("total_friction_force").is_none());
    let _ = std::fs::remove_dir_all(&dir);
}

/// A sweep of the seabed with friction over the fairlead offset has
/// `total_friction_force` after the seabed columns, `-0.1` times the total
/// contact force at every point.
#[test]
fn a_seabed_sweep_with_friction_reports_the_total_friction() {
    let dir = scratch("seabed-sweep");
    let (path, csv) = (dir.join("scene.toml"), dir.join("sweep.csv"));
    std::fs::write(&path, MOORING).unwrap();
    spanrod_ok(&[
        &"sweep",
        &path,
        &"--vary",
        &"ends.pl.position.0=580:620:20",
        &"--csv",
        &csv,
    ]);
    let table = csv_table(&csv);
    let at = table.0.iter().position(|h| h == "laid_length").unwrap();
    assert_eq!(
        table.0[at..at + 4],
        [
            "laid_length",
            "touchdown_s",
            "total_contact_force",
            "total_friction_force"
        ]
    );
    let total = column(&table, "total_contact_force");
    let friction = column(&table, "total_friction_force");
    assert_eq!(total.len(), 3);
    for (f, p) in friction.iter().zip(&total) {
        assert!(*p > 0.0 && (f + 0.1 * p).abs() <= 1e-9 * p, "{f} {p}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A sweep of the string over the axial friction: the wellbore columns
/// after `effective_tension_min`, then `total_friction_force`; the hook
/// load of each point is the one `spanrod solve` writes for it, it rises
/// with the friction pulling out, and the total friction is the
/// coefficient times the total side force.
#[test]
fn a_wellbore_sweep_reports_the_hook_load_torque_and_side_force() {
    let dir = scratch("wellbore-sweep");
    let (path, csv, json) = (
        dir.join("scene.toml"),
        dir.join("sweep.csv"),
        dir.join("out.json"),
    );
    std::fs::write(&path, support::DRILL_STRING).unwrap();
    spanrod_ok(&[
        &"sweep",
        &path,
        &"--vary",
        &"wellbore.axial_friction=0.15:0.35:0.1",
        &"--csv",
        &csv,
    ]);
    let table = csv_table(&csv);
    let at = table
        .0
        .iter()
        .position(|h| h == "effective_tension_min")
        .unwrap();
    assert_eq!(
        table.0[at + 1..at + 5],
        [
            "hook_load",
            "surface_torque",
            "total_side_force",
            "total_friction_force"
        ]
    );
    let mu = column(&table, "wellbore.axial_friction");
    let hook = column(&table, "hook_load");
    let side = column(&table, "total_side_force");
    let friction = column(&table, "total_friction_force");
    assert_eq!(mu.len(), 3);
    for i in 0..3 {
        assert!(
            (friction[i] - mu[i] * side[i]).abs() <= 1e-9 * side[i],
            "{i}: {} {}",
            friction[i],
            side[i]
        );
        if i > 0 {
            assert!(hook[i] > hook[i - 1], "{hook:?}");
        }
    }
    // The last point against its own solve.
    spanrod_ok(&[
        &"solve",
        &path,
        &"--set",
        &"wellbore.axial_friction=0.35",
        &"--json",
        &json,
    ]);
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    for (key, value) in [("hook_load", hook[2]), ("total_side_force", side[2])] {
        let solved = doc["wellbore"][key].as_f64().unwrap();
        assert!(
            (solved - value).abs() <= 1e-8 * solved.abs(),
            "{key}: {solved} solved, {value} swept"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--plots` draws `contact` (SVG and PNG) on a seabed, with the friction
/// per length beside the contact force per length where there is friction,
/// and not without a seabed.
#[test]
fn the_contact_plot_draws_the_force_and_friction_per_length() {
    let dir = scratch("plot");
    for (name, scene, plotted, friction) in [
        ("friction", MOORING.to_string(), true, true),
        (
            "frictionless",
            MOORING.replace("axial_friction = 0.1\nmotion = \"toward_pl\"\n", ""),
            true,
            false,
        ),
        (
            "suspended",
            MOORING.replace(
                "[seabed]\nz = -200.0\naxial_friction = 0.1\nmotion = \"toward_pl\"\n",
                "",
            ),
            false,
            false,
        ),
    ] {
        let path = dir.join(format!("{name}.toml"));
        std::fs::write(&path, scene).unwrap();
        let plots = dir.join(name);
        let out = support::spanrod(&[&"solve", &path, &"--plots", &plots]);
        if !plotted {
            // The line without its seabed: no contact plot (whether or not
            // it solves is not this test's matter).
            assert!(!plots.join("contact.svg").exists(), "{name}");
            continue;
        }
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(plots.join("contact.png").exists(), "{name}");
        let svg = std::fs::read_to_string(plots.join("contact.svg")).unwrap();
        assert!(svg.contains("contact force per length"), "{name}");
        assert_eq!(
            svg.contains("friction force per length"),
            friction,
            "{name}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

//! `spanrod buckle`: the critical multipliers of a scene's loads against the
//! Euler columns' closed forms, the mode's shape, and the refusals.
//!
//! The column: L = 10 m, A = 100 N m² (the weaker plane), B = 200 N m²,
//! C = 80 N m², along +Z from P0 at the origin, a dead compressive tip load of
//! 1 N, 1024 midpoint elements, the loads searched up to 40 times.

mod support;

use serde_json::Value;
use std::f64::consts::PI;
use std::path::PathBuf;

const L: f64 = 10.0;
const A: f64 = 100.0;

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("spanrod-buckle-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn column(p0: &str, pl: &str) -> String {
    format!(
        "[rod]\nlength = {L}\nelements = 1024\n[section]\nbending_stiffness_1 = {A}\n\
         bending_stiffness_2 = 200.0\ntorsional_stiffness = 80.0\n[ends.p0]\npreset = \"{p0}\"\n\
         position = [0.0, 0.0, 0.0]\ntangent = [0.0, 0.0, 1.0]\nroll = 0.0\n[ends.pl]\n\
         preset = \"{pl}\"\nposition = [0.0, 0.0, {L}]\ntangent = [0.0, 0.0, 1.0]\nroll = 0.0\n\
         z = {{ force = -1.0 }}\n"
    )
}

fn buckle(d: &std::path::Path, scene: &str) -> (String, Value) {
    let file = d.join("scene.toml");
    std::fs::write(&file, scene).unwrap();
    let json = d.join("buckle.json");
    let stdout = support::spanrod_ok(&[
        &"buckle", &file, &"--json", &json, &"--up-to", &"40", &"--modes", &"1",
    ]);
    let doc = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    (stdout, doc)
}

/// The lowest multiplier of each column against its closed form (N, the
/// tip load being 1 N): clamped-free `pi² A / (4 L²)`, clamped-clamped
/// `4 pi² A / L²`, clamped-pinned `x² A / L²` with `x = 4.4934094579` the
/// root of `tan x = x`. The midpoint scheme's error falls as the square of
/// the element length; on 1024 elements it is 3.9e-7 (clamped-free),
/// 6.3e-6 (clamped-clamped) and 3.4e-6 (clamped-pinned) relative. The
/// clamped-free column's first critical load lies inside the path's first
/// step (load fraction 0.0617 of 40 N): its sign of `det J` was taken from
/// the unloaded state, and the first crossing reported was the third (9
/// P_cr).
#[test]
fn euler_columns_against_their_closed_forms() {
    let d = dir("euler");
    let root = 4.493_409_457_909_064f64;
    for (p0, pl, exact, tolerance) in [
        ("clamped", "free", PI * PI * A / (4.0 * L * L), 1e-6),
        ("clamped", "clamped", 4.0 * PI * PI * A / (L * L), 1e-5),
        ("clamped", "pinned", root * root * A / (L * L), 1e-5),
    ] {
        let (stdout, doc) = buckle(&d, &column(p0, pl));
        let loads = doc["critical_loads"].as_array().unwrap();
        let first = &loads[0];
        let m = first["multiplier"].as_f64().unwrap();
        eprintln!(
            "{p0}-{pl}: {m} against {exact}: {:e}",
            (m - exact).abs() / exact
        );
        assert_eq!(first["located"], true, "{stdout}");
        assert_eq!(first["kind"], "simple_bifurcation", "{stdout}");
        assert!(
            (m - exact).abs() < tolerance * exact,
            "{p0}-{pl}: {m} against {exact}\n{stdout}"
        );
        // Ascending, and the stiffer plane (B = 2 A) buckles at twice the
        // load where that is within the 40 searched.
        if 2.0 * m < 40.0 {
            let second = loads[1]["multiplier"].as_f64().unwrap();
            assert!((second / m - 2.0).abs() < 1e-6, "{p0}-{pl}: {second} / {m}");
        } else {
            assert_eq!(loads.len(), 1, "{p0}-{pl}: {stdout}");
        }
    }
    std::fs::remove_dir_all(&d).ok();
}

/// The clamped-free column's mode is its first Euler mode: a lateral
/// displacement along the weaker plane's direction, proportional to
/// `1 - cos(pi s / 2 L)`, largest (1) at the tip.
#[test]
fn the_clamped_free_mode_is_the_first_euler_mode() {
    let d = dir("mode");
    let (stdout, doc) = buckle(&d, &column("clamped", "free"));
    let nodes = doc["critical_loads"][0]["mode"]["nodes"]
        .as_array()
        .unwrap();
    let lateral: Vec<(f64, f64)> = nodes
        .iter()
        .map(|n| {
            let dr = &n["dr"];
            (n["s"].as_f64().unwrap(), dr[1].as_f64().unwrap())
        })
        .collect();
    let (mut dot, mut aa, mut bb) = (0.0, 0.0, 0.0);
    for &(s, y) in &lateral {
        let shape = 1.0 - (PI * s / (2.0 * L)).cos();
        dot += y * shape;
        aa += y * y;
        bb += shape * shape;
    }
    let correlation = dot.abs() / (aa * bb).sqrt();
    assert!(
        correlation > 1.0 - 1e-6,
        "correlation {correlation}\n{stdout}"
    );
    let tip = lateral.last().unwrap().1.abs();
    assert!((tip - 1.0).abs() < 1e-9, "tip {tip}");
    let x_largest = nodes
        .iter()
        .map(|n| n["dr"][0].as_f64().unwrap().abs())
        .fold(0.0f64, f64::max);
    assert!(x_largest < 1e-6, "in the weaker plane: x {x_largest}");
    std::fs::remove_dir_all(&d).ok();
}

/// A follower tip load is not conservative: refused with the load named,
/// exit non-zero, no JSON written.
#[test]
fn a_load_that_is_not_conservative_is_refused() {
    let d = dir("follower");
    let scene = column("clamped", "free").replace(
        "z = { force = -1.0 }",
        "z = { force = -1.0, frame = \"body\" }",
    );
    let file = d.join("scene.toml");
    std::fs::write(&file, scene).unwrap();
    let json = d.join("buckle.json");
    let out = support::spanrod(&[&"buckle", &file, &"--json", &json]);
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("is not conservative"), "{stderr}");
    assert!(!json.exists());
    std::fs::remove_dir_all(&d).ok();
}

/// A standing column buckling under its own weight, clamped at the foot and
/// free at the top: `w L³ / A = (9/4) j²`, `j = 1.866350858873895` the
/// first zero of the Bessel function `J_(-1/3)` (7.837347439; computed to 30
/// digits with mpmath's `findroot(besselj(-1/3, x))`). 1024 elements:
/// within 1e-6.
#[test]
fn a_column_standing_under_its_own_weight() {
    let d = dir("standing");
    let scene = column("clamped", "free").replace(
        "z = { force = -1.0 }\n",
        "[[effects]]\nkind = \"weight\"\nper_length = [0.0, 0.0, -0.1]\n",
    );
    let (stdout, doc) = buckle(&d, &scene);
    let j = 1.866_350_858_873_895f64;
    let exact = 2.25 * j * j * A / (0.1 * L.powi(3));
    let m = doc["critical_loads"][0]["multiplier"].as_f64().unwrap();
    eprintln!(
        "standing: {m} against {exact}: {:e}",
        (m - exact).abs() / exact
    );
    assert!(
        (m - exact).abs() < 1e-6 * exact,
        "{m} against {exact}\n{stdout}"
    );
    std::fs::remove_dir_all(&d).ok();
}

/// Lateral-torsional buckling of a narrow cantilever strip under a dead tip
/// force in its stiff plane, at the centroid: `P L² / sqrt(B C) = 2 j`,
/// `j = 2.00629967178945` the first zero of `J_(-1/4)` (4.012599344), in the
/// limit `A -> infinity`. L = 1 m, A = 1e6, B = C = 1 N m², 1024 elements:
/// within 2e-6, the mesh's share falling fourfold per halving of the
/// element (256: 1.4e-5; 512: 4.4e-6).
#[test]
fn lateral_torsional_buckling_of_a_narrow_strip() {
    let d = dir("strip");
    let scene = "[rod]\nlength = 1.0\nelements = 1024\n[section]\nbending_stiffness_1 = 1.0e6\n\
                 bending_stiffness_2 = 1.0\ntorsional_stiffness = 1.0\n[ends.p0]\n\
                 preset = \"clamped\"\nposition = [0.0, 0.0, 0.0]\ntangent = [0.0, 0.0, 1.0]\n\
                 roll = 0.0\n[ends.pl]\npreset = \"free\"\nposition = [0.0, 0.0, 1.0]\n\
                 tangent = [0.0, 0.0, 1.0]\nroll = 0.0\ny = { force = 1.0 }\n";
    let file = d.join("scene.toml");
    std::fs::write(&file, scene).unwrap();
    let json = d.join("buckle.json");
    let stdout = support::spanrod_ok(&[&"buckle", &file, &"--json", &json, &"--modes", &"0"]);
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let exact = 2.0 * 2.006_299_671_789_45_f64;
    let m = doc["critical_loads"][0]["multiplier"].as_f64().unwrap();
    eprintln!(
        "strip: {m} against {exact}: {:e}",
        (m - exact).abs() / exact
    );
    assert!(
        (m - exact).abs() < 2e-6 * exact,
        "{m} against {exact}\n{stdout}"
    );
    std::fs::remove_dir_all(&d).ok();
}

/// The pinned-pinned column with an isotropic section (A = B = 100 N m²),
/// whose roll gauge leaves no free spin. Both bending modes buckle together, a repeated eigenvalue, at
/// `pi² A / L²`: 1.6e-6 relative on 1024 elements.
#[test]
fn the_isotropic_pinned_pinned_column() {
    let d = dir("pinned");
    let scene = column("pinned", "pinned")
        .replace("bending_stiffness_1 = 100\n", "bending_stiffness = 100\n")
        .replace("bending_stiffness_2 = 200.0\n", "");
    assert!(scene.contains("bending_stiffness = 100\n"), "{scene}");
    let (stdout, doc) = buckle(&d, &scene);
    let first = &doc["critical_loads"][0];
    let exact = PI * PI * A / (L * L);
    let m = first["multiplier"].as_f64().unwrap();
    eprintln!(
        "pinned-pinned: {m} against {exact}: {:e}",
        (m - exact).abs() / exact
    );
    assert_eq!(first["kind"], "repeated_eigenvalue", "{stdout}");
    assert!(
        (m - exact).abs() < 2e-6 * exact,
        "{m} against {exact}\n{stdout}"
    );
    std::fs::remove_dir_all(&d).ok();
}

/// The files in `d`, sorted by name.
fn listing(d: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// `--plots DIR` on the clamped-free column of 40 elements, searched up to 10
/// times its 1 N load (its two planes buckle at 2.47 and 4.94): one SVG and
/// one PNG per mode, `mode_1` and `mode_2`, non-empty, each a `wrote` line of
/// the summary and nothing else in the created directory. A `--plots` path
/// that is a regular file fails before the analysis, naming the flag and the
/// rule, and writes nothing (not the JSON either).
#[test]
fn plots_of_the_modes_and_a_plots_path_that_is_a_file() {
    let d = dir("plots");
    let file = d.join("scene.toml");
    std::fs::write(
        &file,
        column("clamped", "free").replace("elements = 1024", "elements = 40"),
    )
    .unwrap();
    let plots = d.join("plots");
    let stdout = support::spanrod_ok(&[
        &"buckle", &file, &"--up-to", &"10", &"--modes", &"2", &"--plots", &plots,
    ]);
    let expected = ["mode_1.png", "mode_1.svg", "mode_2.png", "mode_2.svg"];
    assert_eq!(listing(&plots), expected, "{stdout}");
    for name in expected {
        let path = plots.join(name);
        let bytes = std::fs::read(&path).unwrap();
        assert!(!bytes.is_empty(), "{name} is empty");
        if name.ends_with(".png") {
            assert_eq!(bytes[..4], [0x89, b'P', b'N', b'G'], "{name}");
        } else {
            assert!(String::from_utf8_lossy(&bytes).contains("<svg"), "{name}");
        }
        assert!(
            stdout.contains(&format!("wrote      {}", path.display())),
            "{name} not in the summary:\n{stdout}"
        );
    }

    let not_a_dir = d.join("not-a-dir");
    std::fs::write(&not_a_dir, "a regular file").unwrap();
    let json = d.join("bad.json");
    let before = listing(&d);
    let out = support::spanrod(&[
        &"buckle", &file, &"--up-to", &"10", &"--modes", &"2", &"--json", &json, &"--plots",
        &not_a_dir,
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{stderr}");
    assert!(
        stderr.contains(&format!(
            "--plots {}: exists and is not a directory",
            not_a_dir.display()
        )),
        "{stderr}"
    );
    assert_eq!(listing(&d), before, "{stderr}");
    assert_eq!(
        std::fs::read_to_string(&not_a_dir).unwrap(),
        "a regular file"
    );
    std::fs::remove_dir_all(&d).ok();
}

/// The pinned-pinned column with A != B: the unloaded problem leaves the
/// spin of the whole rod about the line through its pins free (PL is free
/// only along that line), and the solve says so by name. With the rotation
/// about the axis locked at P0 (`rz = { rotation = 0 }`, the column test's
/// anti-rotation), the weaker plane buckles at `pi² A / L²` and the stiffer
/// (B = 2 A) at twice that: 1.6e-6 relative on 1024 elements.
#[test]
fn the_pinned_pinned_column_with_a_locked_twist() {
    let d = dir("pinned-anisotropic");
    let free = column("pinned", "pinned");
    let file = d.join("free.toml");
    std::fs::write(&file, &free).unwrap();
    let out = support::spanrod(&[&"buckle", &file]);
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("free mode, rigid rotation about the chord"),
        "{stderr}"
    );
    let locked = free.replacen("roll = 0.0\n", "roll = 0.0\nrz = { rotation = 0.0 }\n", 1);
    let (stdout, doc) = buckle(&d, &locked);
    let loads = doc["critical_loads"].as_array().unwrap();
    let exact = PI * PI * A / (L * L);
    for (c, exact) in loads.iter().zip([exact, 2.0 * exact]) {
        let m = c["multiplier"].as_f64().unwrap();
        eprintln!(
            "pinned-pinned, A != B: {m} against {exact}: {:e}",
            (m - exact).abs() / exact
        );
        assert_eq!(c["kind"], "simple_bifurcation", "{stdout}");
        assert!(
            (m - exact).abs() < 2e-6 * exact,
            "{m} against {exact}\n{stdout}"
        );
    }
    assert!(loads.len() >= 2, "{stdout}");
    std::fs::remove_dir_all(&d).ok();
}

/// Greenhill's shaft: clamped at P0; at PL held against lateral motion and
/// tilt, free to slide along the axis and loaded by a torque T about it
/// (its rotation held about two axes, so the torque does work through one
/// angle and has a potential). With A = B the straight shaft buckles at
/// `T L / A = 2 x`, `x = 4.4934094579` the root of `tan x = x`
/// (8.98681892, "2.8606 pi"), whatever C; here C = 80 N m², so the twist at
/// buckling is 11.2 rad, almost two turns. A repeated eigenvalue (the
/// helical mode may turn about the axis): 2.9e-7 relative on 2048 midpoint
/// elements.
#[test]
fn greenhills_twisted_shaft() {
    let d = dir("greenhill");
    let scene = column("clamped", "clamped")
        .replace("elements = 1024", "elements = 2048")
        .replace("bending_stiffness_2 = 200.0", "bending_stiffness_2 = 100.0")
        .replace(
            "z = { force = -1.0 }",
            "z = { force = 0.0 }\nrz = { moment = 1.0 }",
        );
    let file = d.join("scene.toml");
    std::fs::write(&file, scene).unwrap();
    let json = d.join("buckle.json");
    let stdout = support::spanrod_ok(&[
        &"buckle", &file, &"--json", &json, &"--up-to", &"150", &"--modes", &"0",
    ]);
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let first = &doc["critical_loads"][0];
    let exact = 2.0 * 4.493_409_457_909_064 * A / L;
    let m = first["multiplier"].as_f64().unwrap();
    eprintln!(
        "Greenhill: {m} against {exact}: {:e}",
        (m - exact).abs() / exact
    );
    assert_eq!(first["kind"], "repeated_eigenvalue", "{stdout}");
    assert!(
        (m - exact).abs() < 1e-6 * exact,
        "{m} against {exact}\n{stdout}"
    );
    std::fs::remove_dir_all(&d).ok();
}

/// `spanrod buckle --method both` on `scene` searched up to `up_to`, with
/// `extra` arguments: (stdout, JSON).
fn buckle_both(d: &std::path::Path, scene: &str, up_to: &str, extra: &[&str]) -> (String, Value) {
    let file = d.join("scene.toml");
    std::fs::write(&file, scene).unwrap();
    let json = d.join("buckle.json");
    let mut args: Vec<&dyn AsRef<std::ffi::OsStr>> = vec![
        &"buckle",
        &file,
        &"--json",
        &json,
        &"--up-to",
        &up_to,
        &"--method",
        &"both",
    ];
    for a in extra {
        args.push(a);
    }
    let stdout = support::spanrod_ok(&args);
    let doc = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    (stdout, doc)
}

/// The linearised eigenproblem about the unloaded straight state (`--method
/// linear`, reference multiplier 0) against the same closed forms as the
/// nonlinear path, on the same meshes (1024 midpoint elements, the column of
/// the module comment): clamped-free, clamped-clamped, clamped-pinned, the
/// isotropic pinned-pinned column and the column standing under its own
/// weight, each within the tolerance the nonlinear path meets (the midpoint
/// scheme's error: 3.9e-7, 6.3e-6, 3.4e-6, 1.6e-6, 3.9e-7). The rod is
/// inextensible and straight until it buckles, the internal force grows in
/// proportion to the load and the Jacobian is linear in it, so the
/// linearisation is exact: each linearised multiplier lies inside the
/// nonlinear path's located bracket (1.2e-7 relative wide at 1 in 40;
/// measured differences from its midpoint 8e-10 to 1.3e-8 relative). The standing
/// column too: its internal force varies along s but stays proportional to
/// the load. The pinned-pinned column's repeated eigenvalue comes out as two
/// equal multipliers; the clamped-free mode is the first Euler mode.
#[test]
fn linearised_critical_loads_of_the_euler_columns() {
    let d = dir("linear");
    let root = 4.493_409_457_909_064f64;
    let j = 1.866_350_858_873_895f64;
    let isotropic = column("pinned", "pinned")
        .replace("bending_stiffness_1 = 100\n", "bending_stiffness = 100\n")
        .replace("bending_stiffness_2 = 200.0\n", "");
    let standing = column("clamped", "free").replace(
        "z = { force = -1.0 }\n",
        "[[effects]]\nkind = \"weight\"\nper_length = [0.0, 0.0, -0.1]\n",
    );
    for (name, scene, exact, tolerance) in [
        (
            "clamped-free",
            column("clamped", "free"),
            PI * PI * A / (4.0 * L * L),
            1e-6,
        ),
        (
            "clamped-clamped",
            column("clamped", "clamped"),
            4.0 * PI * PI * A / (L * L),
            1e-5,
        ),
        (
            "clamped-pinned",
            column("clamped", "pinned"),
            root * root * A / (L * L),
            1e-5,
        ),
        ("pinned-pinned", isotropic, PI * PI * A / (L * L), 2e-6),
        (
            "standing",
            standing,
            2.25 * j * j * A / (0.1 * L.powi(3)),
            1e-6,
        ),
    ] {
        let (stdout, doc) = buckle_both(&d, &scene, "40", &["--modes", "2"]);
        assert_eq!(doc["method"], "both", "{stdout}");
        assert_eq!(doc["linearised"]["reference_multiplier"], 0.0);
        let linear = doc["linearised_critical_loads"].as_array().unwrap();
        assert_eq!(linear.len(), 2, "{name}: {stdout}");
        assert_eq!(linear[0]["kind"], "linearised");
        let m = linear[0]["multiplier"].as_f64().unwrap();
        let nonlinear = &doc["critical_loads"][0];
        let bracket = [
            nonlinear["bracket"][0].as_f64().unwrap(),
            nonlinear["bracket"][1].as_f64().unwrap(),
        ];
        let located = nonlinear["multiplier"].as_f64().unwrap();
        eprintln!(
            "{name}: linearised {m} against {exact}: {:e}; against the nonlinear {located}: {:e}",
            (m - exact).abs() / exact,
            (m - located).abs() / located
        );
        assert!(
            (m - exact).abs() < tolerance * exact,
            "{name}: {m} against {exact}\n{stdout}"
        );
        assert!(
            bracket[0] <= m && m <= bracket[1],
            "{name}: {m} outside the nonlinear bracket {bracket:?}\n{stdout}"
        );
        assert!(stdout.contains("about the unloaded start"), "{stdout}");
        let second = linear[1]["multiplier"].as_f64().unwrap();
        if name == "pinned-pinned" {
            assert!((second / m - 1.0).abs() < 1e-9, "{name}: {second} / {m}");
        } else {
            assert!(second > m, "{name}: ascending: {second} after {m}");
        }
        if name == "clamped-free" {
            // The stiffer plane (B = 2 A) at twice the load.
            assert!((second / m - 2.0).abs() < 1e-7, "{name}: {second} / {m}");
            let nodes = linear[0]["mode"]["nodes"].as_array().unwrap();
            let (mut dot, mut aa, mut bb) = (0.0, 0.0, 0.0);
            for n in nodes {
                let (s, y) = (n["s"].as_f64().unwrap(), n["dr"][1].as_f64().unwrap());
                let shape = 1.0 - (PI * s / (2.0 * L)).cos();
                dot += y * shape;
                aa += y * y;
                bb += shape * shape;
            }
            let correlation = dot.abs() / (aa * bb).sqrt();
            assert!(correlation > 1.0 - 1e-6, "correlation {correlation}");
            let tip = nodes.last().unwrap()["dr"][1].as_f64().unwrap().abs();
            assert!((tip - 1.0).abs() < 1e-9, "tip {tip}");
        }
    }
    std::fs::remove_dir_all(&d).ok();
}

/// Where the prebuckling state is not linear in the load, the linearised
/// estimate departs from the nonlinear critical point, and approaches it as
/// the reference nears it. The narrow strip of
/// `lateral_torsional_buckling_of_a_narrow_strip` with a finite stiff-plane
/// stiffness, A = 10 N m² (B = C = 1 N m², L = 1 m, 256 midpoint
/// elements): the tip force bends it in the stiff plane before it buckles,
/// which raises the critical load. Nonlinear: 4.6247030; linearised about
/// the unloaded state: 4.3706621 (5.5 % low, near the limit A -> infinity,
/// 4.0126, raised only by the coupling of the straight state); about the
/// equilibrium at 2: 4.5292689 (2.1 % low); at 4: 4.6187096 (0.13 % low).
/// At A = 1e6 (1024 elements) the same departure is 4.0e-7 relative and the
/// linearised multiplier meets the closed form of the A -> infinity limit
/// within 2e-6, as the nonlinear one does.
#[test]
fn the_linearised_estimate_departs_where_the_strip_bends_before_it_buckles() {
    let d = dir("strip-linear");
    let strip = |a: &str, elements: usize| {
        format!(
            "[rod]\nlength = 1.0\nelements = {elements}\n[section]\nbending_stiffness_1 = {a}\n\
             bending_stiffness_2 = 1.0\ntorsional_stiffness = 1.0\n[ends.p0]\n\
             preset = \"clamped\"\nposition = [0.0, 0.0, 0.0]\ntangent = [0.0, 0.0, 1.0]\n\
             roll = 0.0\n[ends.pl]\npreset = \"free\"\nposition = [0.0, 0.0, 1.0]\n\
             tangent = [0.0, 0.0, 1.0]\nroll = 0.0\ny = {{ force = 1.0 }}\n"
        )
    };
    let scene = strip("10.0", 256);
    let (stdout, doc) = buckle_both(&d, &scene, "10", &["--modes", "1"]);
    let nonlinear = doc["critical_loads"][0]["multiplier"].as_f64().unwrap();
    let mut linear = vec![
        doc["linearised_critical_loads"][0]["multiplier"]
            .as_f64()
            .unwrap(),
    ];
    for reference in ["2", "4"] {
        let (stdout, doc) = buckle_both(
            &d,
            &scene,
            "10",
            &["--modes", "1", "--reference-multiplier", reference],
        );
        assert!(
            stdout.contains(&format!("about the equilibrium at {reference} times")),
            "{stdout}"
        );
        linear.push(
            doc["linearised_critical_loads"][0]["multiplier"]
                .as_f64()
                .unwrap(),
        );
    }
    let gaps: Vec<f64> = linear.iter().map(|m| (nonlinear - m) / nonlinear).collect();
    eprintln!("strip A = 10: nonlinear {nonlinear}, linearised {linear:?}, gaps {gaps:?}");
    assert!(gaps[0] > 0.03, "{gaps:?}\n{stdout}");
    assert!(
        gaps[0] > gaps[1] && gaps[1] > gaps[2] && gaps[2] > 0.0,
        "{gaps:?}"
    );
    assert!(gaps[2] < 2e-3, "{gaps:?}");

    let (stdout, doc) = buckle_both(&d, &strip("1.0e6", 1024), "10", &["--modes", "1"]);
    let exact = 2.0 * 2.006_299_671_789_45_f64;
    let m = doc["linearised_critical_loads"][0]["multiplier"]
        .as_f64()
        .unwrap();
    let located = doc["critical_loads"][0]["multiplier"].as_f64().unwrap();
    eprintln!(
        "strip A = 1e6: linearised {m} against {exact}: {:e}; against the nonlinear {located}: {:e}",
        (m - exact).abs() / exact,
        (m - located).abs() / located
    );
    assert!((m - exact).abs() < 2e-6 * exact, "{m}\n{stdout}");
    std::fs::remove_dir_all(&d).ok();
}

/// The linearised method refuses what the nonlinear path refuses (a follower
/// load), a reference multiplier outside [0, --up-to) and no critical load
/// asked for; each exits non-zero naming the flag or the load, and writes no
/// JSON and no plots. With `--plots`, `--method both` draws the nonlinear
/// path's modes as `mode_K` and the linearised ones as `linearised_mode_K`,
/// each named in the summary.
#[test]
fn the_linearised_method_refuses_bad_input() {
    let d = dir("linear-refusals");
    let file = d.join("scene.toml");
    let json = d.join("buckle.json");
    let plain = column("clamped", "free").replace("elements = 1024", "elements = 40");
    let follower = plain.replace(
        "z = { force = -1.0 }",
        "z = { force = -1.0, frame = \"body\" }",
    );
    let plots = d.join("plots");
    for (scene, extra, message) in [
        (&follower, vec![], "is not conservative"),
        (
            &plain,
            vec!["--reference-multiplier=-1"],
            "--reference-multiplier -1: must be finite, at least 0 and below --up-to 10",
        ),
        (
            &plain,
            vec!["--reference-multiplier", "10"],
            "--reference-multiplier 10: must be finite",
        ),
        (
            &plain,
            vec!["--modes", "0"],
            "--modes 0: the linearised method",
        ),
    ] {
        std::fs::write(&file, scene).unwrap();
        let mut args: Vec<&dyn AsRef<std::ffi::OsStr>> = vec![
            &"buckle",
            &file,
            &"--json",
            &json,
            &"--method",
            &"linear",
            &"--plots",
            &plots,
        ];
        for a in &extra {
            args.push(a);
        }
        let out = support::spanrod(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{extra:?}: {stderr}");
        assert!(stderr.contains(message), "{extra:?}: {stderr}");
        assert!(!json.exists(), "{extra:?}");
        assert!(!plots.exists(), "{extra:?}");
    }
    std::fs::write(&file, &plain).unwrap();
    let stdout = support::spanrod_ok(&[
        &"buckle",
        &file,
        &"--up-to",
        &"10",
        &"--modes",
        &"2",
        &"--method",
        &"both",
        &"--plots",
        &plots,
    ]);
    let expected = [
        "linearised_mode_1.png",
        "linearised_mode_1.svg",
        "linearised_mode_2.png",
        "linearised_mode_2.svg",
        "mode_1.png",
        "mode_1.svg",
        "mode_2.png",
        "mode_2.svg",
    ];
    assert_eq!(listing(&plots), expected, "{stdout}");
    for stem in ["mode_1", "mode_2", "linearised_mode_1", "linearised_mode_2"] {
        assert!(
            stdout.contains(&format!("plotted as {stem}")),
            "{stem}: {stdout}"
        );
    }
    std::fs::remove_dir_all(&d).ok();
}

/// On a Hermite mesh the load path is the midpoint predictor's, so its
/// crossings are the predictor's critical points (6.5e-3 off on 32
/// elements); each located one is placed on the scene's scheme by
/// linearisations about the scheme's own equilibria below it. hermite6 on
/// 32 elements: clamped-free 2.8e-13, clamped-clamped 1.1e-9,
/// clamped-pinned 1.6e-10 relative; the scheme's sixth order shows (24
/// elements: 6.4e-9, 64: 1.8e-11 on the clamped-clamped column).
#[test]
fn critical_loads_on_a_hermite_mesh_are_the_schemes() {
    let d = dir("hermite");
    let root = 4.493_409_457_909_064f64;
    for (p0, pl, exact) in [
        ("clamped", "free", PI * PI * A / (4.0 * L * L)),
        ("clamped", "clamped", 4.0 * PI * PI * A / (L * L)),
        ("clamped", "pinned", root * root * A / (L * L)),
    ] {
        let scene =
            column(p0, pl).replace("elements = 1024", "elements = 32\nscheme = \"hermite6\"");
        let (stdout, doc) = buckle(&d, &scene);
        let first = &doc["critical_loads"][0];
        let m = first["multiplier"].as_f64().unwrap();
        eprintln!(
            "hermite6 {p0}-{pl}: {m} against {exact}: {:e}",
            (m - exact).abs() / exact
        );
        assert_eq!(first["kind"], "simple_bifurcation", "{stdout}");
        assert!(
            (m - exact).abs() < 1e-8 * exact,
            "{p0}-{pl}: {m} against {exact}\n{stdout}"
        );
        assert!(first["mode"]["nodes"].as_array().is_some(), "{stdout}");
    }
    // The pinned-pinned columns (A != B with the twist locked; A = B, a
    // repeated eigenvalue), the column standing under its own weight, and
    // the strip at A = 1e8 (its finite-A share, about 1.2 B / A, is then
    // 1e-8): 1.8e-11, 1.8e-11, 4.6e-12 and 1.1e-8 relative.
    let hermite =
        |text: String| text.replace("elements = 1024", "elements = 32\nscheme = \"hermite6\"");
    let pinned = column("pinned", "pinned");
    let j = 1.866_350_858_873_895f64;
    let strip = "[rod]\nlength = 1.0\nelements = 32\nscheme = \"hermite6\"\n[section]\n\
                 bending_stiffness_1 = 1.0e8\nbending_stiffness_2 = 1.0\ntorsional_stiffness = 1.0\n\
                 [ends.p0]\npreset = \"clamped\"\nposition = [0.0, 0.0, 0.0]\n\
                 tangent = [0.0, 0.0, 1.0]\nroll = 0.0\n[ends.pl]\npreset = \"free\"\n\
                 position = [0.0, 0.0, 1.0]\ntangent = [0.0, 0.0, 1.0]\nroll = 0.0\n\
                 y = { force = 1.0 }\n";
    for (name, scene, exact, kind) in [
        (
            "pinned-pinned, A != B",
            hermite(pinned.replacen("roll = 0.0\n", "roll = 0.0\nrz = { rotation = 0.0 }\n", 1)),
            PI * PI * A / (L * L),
            "simple_bifurcation",
        ),
        (
            "pinned-pinned, A = B",
            hermite(pinned.replace("bending_stiffness_2 = 200.0", "bending_stiffness_2 = 100.0")),
            PI * PI * A / (L * L),
            "repeated_eigenvalue",
        ),
        (
            "standing",
            hermite(column("clamped", "free").replace(
                "z = { force = -1.0 }\n",
                "[[effects]]\nkind = \"weight\"\nper_length = [0.0, 0.0, -0.1]\n",
            )),
            2.25 * j * j * A / (0.1 * L.powi(3)),
            "simple_bifurcation",
        ),
        (
            "strip",
            strip.to_string(),
            2.0 * 2.006_299_671_789_45,
            "simple_bifurcation",
        ),
    ] {
        let (stdout, doc) = buckle(&d, &scene);
        let first = &doc["critical_loads"][0];
        let m = first["multiplier"].as_f64().unwrap();
        eprintln!(
            "hermite6 {name}: {m} against {exact}: {:e}",
            (m - exact).abs() / exact
        );
        assert_eq!(first["kind"], kind, "{name}: {stdout}");
        assert!(
            (m - exact).abs() < 1e-7 * exact,
            "{name}: {m} against {exact}\n{stdout}"
        );
    }
    std::fs::remove_dir_all(&d).ok();
}

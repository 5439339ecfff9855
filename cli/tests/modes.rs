//! `spanrod modes`: the natural frequencies about a scene's equilibrium
//! against closed forms, the inertia a scene gives, and the refusals. Each
//! lateral frequency comes twice (two lateral planes of an isotropic
//! section).
//!
//! The string: L = 10 m between two pins along +X, tension T = 100 N at PL,
//! EI = 1e-4 N m² (a string), m = 2 kg/m, 200 midpoint elements. Its
//! frequencies are `n / (2 L) sqrt(T / m)`.

mod support;

use serde_json::Value;
use std::path::PathBuf;

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("spanrod-modes-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

const STRING: &str = "[rod]\nlength = 10.0\nelements = 200\n[section]\nbending_stiffness = 1.0e-4\n\
    torsional_stiffness = 8.0e-5\n[ends.p0]\npreset = \"pinned\"\nposition = [0.0, 0.0, 0.0]\n\
    tangent = [1.0, 0.0, 0.0]\n[ends.pl]\npreset = \"pinned\"\nposition = [10.0, 0.0, 0.0]\n\
    tangent = [1.0, 0.0, 0.0]\nx = { force = 100.0 }\n";

/// Modes 1 to 6 (three frequencies, each twice) within 0.1 % of the taut
/// string's (measured 2.1e-5, 8.2e-5, 1.9e-4), and the JSON carries them
/// with one shape node per rod node.
#[test]
fn the_taut_string() {
    let d = dir("string");
    let file = d.join("string.toml");
    std::fs::write(&file, STRING).unwrap();
    let json = d.join("modes.json");
    let stdout = support::spanrod_ok(&[
        &"modes",
        &file,
        &"--mass-per-length",
        &"2",
        &"--count",
        &"6",
        &"--json",
        &json,
    ]);
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let modes = doc["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 6, "{stdout}");
    for (i, m) in modes.iter().enumerate() {
        let n = (i / 2 + 1) as f64;
        let exact = n / 20.0 * 50f64.sqrt();
        let f = m["frequency"].as_f64().unwrap();
        assert!(
            (f - exact).abs() < 1e-3 * exact,
            "mode {}: {f} Hz against {exact}\n{stdout}",
            i + 1
        );
        assert_eq!(m["nodes"].as_array().unwrap().len(), 201);
    }
    assert_eq!(doc["stability"], "stable");
    std::fs::remove_dir_all(&d).ok();
}

/// The tensioned pinned-pinned beam, the string's scene with EI = 500 N m²,
/// T = 200 N, m = 3 kg/m on 200 elements, no rotary inertia: `ω_n = (n π /
/// L)² sqrt(EI / m) sqrt(1 + T L² / (n² π² EI))`. Modes 1 to 6 within 0.1 %
/// (measured in the test's message).
#[test]
fn the_tensioned_pinned_beam() {
    let d = dir("beam");
    let file = d.join("beam.toml");
    let scene = STRING
        .replace("bending_stiffness = 1.0e-4", "bending_stiffness = 500.0")
        .replace(
            "torsional_stiffness = 8.0e-5",
            "torsional_stiffness = 400.0",
        )
        .replace("force = 100.0", "force = 200.0");
    std::fs::write(&file, scene).unwrap();
    let json = d.join("modes.json");
    let stdout = support::spanrod_ok(&[
        &"modes",
        &file,
        &"--mass-per-length",
        &"3",
        &"--count",
        &"6",
        &"--json",
        &json,
    ]);
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let (ei, t, m, l) = (500.0f64, 200.0, 3.0, 10.0);
    let pi = std::f64::consts::PI;
    let modes = doc["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 6, "{stdout}");
    for (i, mode) in modes.iter().enumerate() {
        let n = (i / 2 + 1) as f64;
        let omega = (n * pi / l).powi(2)
            * (ei / m).sqrt()
            * (1.0 + t * l * l / (n * n * pi * pi * ei)).sqrt();
        let exact = omega / (2.0 * pi);
        let f = mode["frequency"].as_f64().unwrap();
        eprintln!(
            "tensioned pinned beam mode {}: {f:.6} Hz, exact {exact:.6} Hz, relative {:+.2e}",
            i + 1,
            (f - exact) / exact
        );
        assert!(
            (f - exact).abs() < 1e-3 * exact,
            "mode {}: {f} Hz against {exact}\n{stdout}",
            i + 1
        );
    }
    assert_eq!(doc["inertia"]["source"]["mass_per_length"], "given");
    assert_eq!(doc["inertia"]["source"]["rotary_per_length"], "none");
    std::fs::remove_dir_all(&d).ok();
}

/// The hanging chain through the command, with the mass from the scene: a
/// solid pipe (D = 0.02 m, ρ = 7850 kg/m³, E = 1273 Pa so that EI = 1.0e-5
/// N m²) of L = 10 m on 200 elements under its dry weight (no [fluids]),
/// hanging from a pin (tilts against 1e-6 N m/rad, twist held) with its
/// lower end free. Its mass per length is the scene's, `ρ π D² / 4`, the
/// mass whose weight hangs it: the frequencies `(j_{0,n} / 2) sqrt(g / L) /
/// 2π` hold only if the two agree. The wall's rotary inertia is replaced by
/// none (`--rotary-per-length 0,0,0`): with it, the soft pipe's torsion
/// would come first. Modes 1 to 6 within 0.1 %.
#[test]
fn the_hanging_chain_with_the_scenes_mass() {
    let d = dir("chain");
    let file = d.join("chain.toml");
    std::fs::write(
        &file,
        "[rod]\nlength = 10.0\nelements = 200\n[section]\nouter_diameter = 0.02\n\
         youngs_modulus = 1273.0\npoisson_ratio = 0.3\ndensity = 7850.0\n\
         [ends.p0]\npreset = \"pinned\"\nposition = [0.0, 0.0, 0.0]\ntangent = [0.0, 0.0, -1.0]\n\
         rx = { stiffness = 1.0e-6 }\nry = { stiffness = 1.0e-6 }\nrz = { rotation = 0.0 }\n\
         [ends.pl]\npreset = \"free\"\n[[effects]]\nkind = \"weight\"\n",
    )
    .unwrap();
    let json = d.join("modes.json");
    let stdout = support::spanrod_ok(&[
        &"modes",
        &file,
        &"--rotary-per-length",
        &"0,0,0",
        &"--count",
        &"6",
        &"--json",
        &json,
    ]);
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let mass = 7850.0 * std::f64::consts::PI * 0.02f64.powi(2) / 4.0;
    let first = &doc["inertia"]["elements"][0];
    assert!(
        (first["mass_per_length"].as_f64().unwrap() - mass).abs() < 1e-12 * mass,
        "{first}"
    );
    assert_eq!(doc["inertia"]["source"]["mass_per_length"], "scene");
    assert_eq!(doc["inertia"]["source"]["rotary_per_length"], "given");
    let zeros = [
        2.404_825_557_695_773,
        5.520_078_110_286_311,
        8.653_727_912_911_013,
    ];
    let modes = doc["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 6, "{stdout}");
    for (i, mode) in modes.iter().enumerate() {
        let exact = zeros[i / 2] / 2.0 * (9.81f64 / 10.0).sqrt() / (2.0 * std::f64::consts::PI);
        let f = mode["frequency"].as_f64().unwrap();
        eprintln!(
            "hanging chain mode {}: {f:.6} Hz, exact {exact:.6} Hz, relative {:+.2e}",
            i + 1,
            (f - exact) / exact
        );
        assert!(
            (f - exact).abs() < 1e-3 * exact,
            "mode {}: {f} Hz against {exact}\n{stdout}",
            i + 1
        );
    }
    std::fs::remove_dir_all(&d).ok();
}

/// A vertical riser through the still water line, its inertia from the
/// scene, element by element, against hand values. A pipe (OD 0.3 m, ID
/// 0.25 m, 7850 kg/m³) of 100 m on 100 elements from z = 10 m down to a
/// pin at z = -90 m, 2e5 N top tension; sea water 1025 kg/m³ with its line
/// at z = 0; contents of 1200 kg/m³ up to z = -20 m; a hydro effect with no
/// current and C_M = 1.8. Above the water (s < 10 m): the wall alone, no
/// added mass; from the line to the contents' level (10 to 30 m): the wall
/// and the added mass 0.8 ρ_w π D_o² / 4; below: the contents too. Rotary:
/// ρ π (D_o⁴ - D_i⁴) / 64 about d1 and d2, twice that about d3. Given
/// values replace the scene's along the rod.
#[test]
fn a_riser_takes_its_inertia_from_the_scene() {
    let d = dir("riser");
    let file = d.join("riser.toml");
    std::fs::write(
        &file,
        "[rod]\nlength = 100.0\nelements = 100\n[section]\nouter_diameter = 0.3\n\
         inner_diameter = 0.25\nyoungs_modulus = 2.07e11\npoisson_ratio = 0.3\n\
         density = 7850.0\n[fluids]\ninternal_density = 1200.0\ninternal_level_z = -20.0\n\
         [ends.p0]\ntangent = [0.0, 0.0, -1.0]\nposition = [0.0, 0.0, 10.0]\n\
         x = { position = 0.0 }\ny = { position = 0.0 }\nz = { force = 2.0e5 }\n\
         rx = { moment = 0.0 }\nry = { moment = 0.0 }\nrz = { rotation = 0.0 }\n\
         [ends.pl]\npreset = \"pinned\"\nposition = [0.0, 0.0, -90.0]\n\
         [[effects]]\nkind = \"weight\"\n[[effects]]\nkind = \"hydro\"\n\
         water_depth = 90.0\ninertia_coefficient = 1.8\n",
    )
    .unwrap();
    let json = d.join("modes.json");
    let stdout = support::spanrod_ok(&[&"modes", &file, &"--count", &"4", &"--json", &json]);
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let pi = std::f64::consts::PI;
    let (d_o, d_i) = (0.3f64, 0.25f64);
    let wall = 7850.0 * pi / 4.0 * (d_o * d_o - d_i * d_i);
    let contents = 1200.0 * pi / 4.0 * d_i * d_i;
    let added = (1.8 - 1.0) * 1025.0 * pi / 4.0 * d_o * d_o;
    let rotary = 7850.0 * pi / 64.0 * (d_o.powi(4) - d_i.powi(4));
    let elements = doc["inertia"]["elements"].as_array().unwrap();
    assert_eq!(elements.len(), 100, "{stdout}");
    let close = |got: &Value, want: f64, what: &str, s: f64| {
        let got = got.as_f64().unwrap();
        assert!(
            (got - want).abs() <= 1e-9 * want.abs().max(1.0),
            "{what} at s = {s} m: {got} against {want}"
        );
    };
    for e in elements {
        let s = 0.5 * (e["s"][0].as_f64().unwrap() + e["s"][1].as_f64().unwrap());
        let (m, a) = match s {
            s if s < 10.0 => (wall, 0.0),
            s if s < 30.0 => (wall, added),
            _ => (wall + contents, added),
        };
        close(&e["mass_per_length"], m, "mass per length", s);
        close(&e["added_mass_per_length"], a, "added mass per length", s);
        close(&e["rotary_per_length"][0], rotary, "rotary about d1", s);
        close(&e["rotary_per_length"][1], rotary, "rotary about d2", s);
        close(
            &e["rotary_per_length"][2],
            2.0 * rotary,
            "rotary about d3",
            s,
        );
    }
    for part in [
        "mass_per_length",
        "added_mass_per_length",
        "rotary_per_length",
    ] {
        assert_eq!(doc["inertia"]["source"][part], "scene");
    }
    let modes = doc["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 4, "{stdout}");
    assert!(stdout.contains("mass: the scene; added mass: the scene; rotary: the scene"));

    // Given values replace the scene's on every element.
    support::spanrod_ok(&[
        &"modes",
        &file,
        &"--mass-per-length",
        &"400",
        &"--added-mass-per-length",
        &"0",
        &"--count",
        &"2",
        &"--json",
        &json,
    ]);
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    for e in doc["inertia"]["elements"].as_array().unwrap() {
        assert_eq!(e["mass_per_length"], 400.0);
        assert_eq!(e["added_mass_per_length"], 0.0);
    }
    assert_eq!(doc["inertia"]["source"]["mass_per_length"], "given");
    assert_eq!(doc["inertia"]["source"]["rotary_per_length"], "scene");
    std::fs::remove_dir_all(&d).ok();
}

/// The shipped riser in a sheared current (drag: loads that are not
/// conservative) has real modes: the four lowest are reported, ascending.
/// A first subspace whose Ritz values were all complex once counted as
/// settled with none.
#[test]
fn the_riser_in_current_has_its_modes() {
    let file = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .join("examples/riser_current.toml");
    let d = dir("current");
    let json = d.join("modes.json");
    let stdout = support::spanrod_ok(&[&"modes", &file, &"--count", &"4", &"--json", &json]);
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let f: Vec<f64> = doc["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["frequency"].as_f64().unwrap())
        .collect();
    assert_eq!(f.len(), 4, "{stdout}");
    assert!(f[0] > 0.0 && f.windows(2).all(|w| w[0] <= w[1]), "{f:?}");
    std::fs::remove_dir_all(&d).ok();
}

/// A section of stiffnesses carries no mass: without --mass-per-length the
/// command says what is missing and how to give it, before any solve.
#[test]
fn a_section_of_stiffnesses_needs_a_mass() {
    let d = dir("nomass");
    let file = d.join("string.toml");
    std::fs::write(&file, STRING).unwrap();
    let out = support::spanrod(&[&"modes", &file]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{stderr}");
    for words in [
        "no mass per length for element 0",
        "given by stiffnesses",
        "--mass-per-length M",
        "outer_diameter, inner_diameter, density",
    ] {
        assert!(stderr.contains(words), "{words}: {stderr}");
    }
    std::fs::remove_dir_all(&d).ok();
}

/// A negative mass and a Hermite scene are refused with the field and the
/// rule, exit non-zero and no JSON.
#[test]
fn bad_inertia_and_a_hermite_scene_are_refused() {
    let d = dir("refused");
    let file = d.join("string.toml");
    let json = d.join("modes.json");
    for (scene, mass, message) in [
        (
            STRING.to_string(),
            "-1",
            "mass_per_length = -1: must be finite and at least 0",
        ),
        (
            STRING.replace("elements = 200\n", "elements = 20\nscheme = \"hermite4\"\n"),
            "2",
            "natural frequencies need midpoint elements",
        ),
    ] {
        std::fs::write(&file, scene).unwrap();
        let out = support::spanrod(&[
            &"modes",
            &file,
            &"--mass-per-length",
            &mass,
            &"--json",
            &json,
        ]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{stderr}");
        assert!(stderr.contains(message), "{stderr}");
        assert!(!json.exists());
    }
    std::fs::remove_dir_all(&d).ok();
}

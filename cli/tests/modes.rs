//! `spanrod modes`: the natural frequencies about a scene's equilibrium
//! against the taut string, and the refusals.
//!
//! The string: L = 10 m between two pins along +X, tension T = 100 N at PL,
//! EI = 1e-4 N m² (a string), m = 2 kg/m, 200 midpoint elements. Its
//! frequencies are `n / (2 L) sqrt(T / m)`, each twice (two lateral planes).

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

//! `spanrod solve` on a drill string in a wellbore prints the string's torque
//! and drag (hook load, surface torque, side force) as the JSON's `wellbore`
//! gives them, not the seabed's laid length and touchdowns.

mod support;

use support::spanrod_ok;

#[test]
fn a_wellbore_solve_prints_the_hook_load_not_a_laid_length() {
    let dir = std::env::temp_dir().join(format!("spanrod-wellbore-solve-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (scene, json) = (dir.join("string.toml"), dir.join("out.json"));
    std::fs::write(&scene, support::DRILL_STRING).unwrap();
    let stdout = spanrod_ok(&[&"solve", &scene, &"--json", &json]);
    assert!(!stdout.contains("laid length"), "{stdout}");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let hook = doc["wellbore"]["hook_load"].as_f64().unwrap();
    let line = stdout
        .lines()
        .find(|l| l.starts_with("wellbore   hook load"))
        .unwrap_or_else(|| panic!("no wellbore line:\n{stdout}"));
    assert!(
        line.contains(&format!("{hook:.5e} N")),
        "{line} against {hook}"
    );
    assert!(line.contains("(tripping_out)"), "{line}");
    std::fs::remove_dir_all(&dir).ok();
}

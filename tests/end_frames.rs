//! Load frames at one end (issue #26, item 4): a direction written in the
//! body frame makes the preset's loads of the same kind (forces, moments) at
//! that end body loads too, and directions written in both frames at one end
//! are refused with a message that says how to write them.

use spanrod::scene::Scene;

const BASE: &str = r#"
[rod]
length = 2.0
elements = 16
[section]
bending_stiffness = 10.0
torsional_stiffness = 8.0
[ends.p0]
preset = "clamped"
[ends.pl]
preset = "free"
"#;

fn tip(ends: &str) -> [f64; 3] {
    let scene = Scene::from_toml_str(&format!("{BASE}{ends}")).unwrap();
    let solution = spanrod::solve(scene.model().unwrap()).unwrap();
    solution.nodes().last().unwrap().r
}

/// Only `rz` written, in the body frame, beside a dead tip force that bends
/// the rod: the preset's `rx` and `ry` zeros are body moments too, so the
/// end carries the follower torque `d3 · m = 6` and no moment about `d1`,
/// `d2` — the same problem as all three written in the body frame.
#[test]
fn a_body_torque_makes_the_presets_moments_body_moments() {
    let force = "x = { force = 2.0 }\n";
    let implicit = tip(&format!(
        "{force}rz = {{ moment = 6.0, frame = \"body\" }}\n"
    ));
    let explicit = tip(&format!(
        "{force}rx = {{ moment = 0.0, frame = \"body\" }}\n\
         ry = {{ moment = 0.0, frame = \"body\" }}\n\
         rz = {{ moment = 6.0, frame = \"body\" }}\n"
    ));
    let off = (0..3)
        .map(|k| (implicit[k] - explicit[k]).abs())
        .fold(0.0, f64::max);
    assert!(
        off < 1e-10,
        "tip {implicit:?} with rz alone, {explicit:?} with all three body moments"
    );
}

/// Written in both frames at one end: refused, naming both directions.
#[test]
fn moments_in_two_frames_at_one_end_are_refused() {
    let text =
        format!("{BASE}rz = {{ moment = 6.0, frame = \"body\" }}\nrx = {{ moment = 1.0 }}\n");
    let e = Scene::from_toml_str(&text)
        .map(|s| s.model().map(|_| ()))
        .map_or_else(
            |e| e.to_string(),
            |r| r.map_or_else(|e| e.to_string(), |_| String::new()),
        );
    assert!(
        e.contains("rx") && e.contains("rz") && e.contains("one frame"),
        "{e:?}"
    );
}

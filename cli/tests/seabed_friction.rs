//! Axial Coulomb friction on the seabed plane: the `seabed` study's
//! `seabed_friction` rows against the elastic seabed catenary with friction
//! (`spanrod_cli::verify::seabed`), and the `[seabed]` friction keys' errors.

use spanrod::scene::Scene;
use spanrod_cli::verify::seabed;

/// Quick (140 elements, EI = 1e4 and 1e3 N m²): every solve converges, the
/// fairlead forces are within 3.5e-4 of the catenary with friction's (measured
/// 1.8e-4 and 7.5e-5), the anchor force within 1.5e-3 (measured 7.1e-4 and
/// 6.1e-4; 1.3e-2 without the plane's share of the anchor's support, whose
/// friction was missing), far below the frictionless anchor force `HF`, and
/// the laid length within one element. The closed
/// form is the frictionless one at `CB = 0`, and refuses the slack regime
/// (`CB = 0.5`, where `HF - CB w LB < 0`).
#[test]
fn the_friction_rows_meet_the_seabed_catenary_with_friction() {
    let (hf0, vf0) = seabed::catenary();
    let (h, v, a) = seabed::catenary_with_friction(0.0).unwrap();
    assert_eq!((h, v, a), (hf0, vf0, hf0));
    assert!(seabed::catenary_with_friction(0.5).is_none());
    let (_, _, ha) = seabed::catenary_with_friction(seabed::FRICTION).unwrap();
    assert!(ha < 0.4 * hf0, "{ha} {hf0}");
    let rows = seabed::run(true);
    let friction: Vec<_> = rows
        .iter()
        .filter(|r| r.case == "seabed_friction")
        .collect();
    assert_eq!(friction.len(), 2 * 4);
    for solve in friction.chunks(4) {
        let value = |q: &str| *solve.iter().find(|r| r.quantity == q).unwrap();
        for q in ["fairlead_hf", "fairlead_vf"] {
            let e = value(q).relative_error.expect(q);
            assert!(e < 3.5e-4, "EI {}: {q} {e}", solve[0].ei_n_m2);
        }
        let anchor = value("anchor_h");
        assert!(anchor.relative_error.unwrap() < 1.5e-3, "{anchor:?}");
        assert!(anchor.computed.unwrap() < 0.4 * hf0, "{anchor:?}");
        let laid = value("laid_length");
        assert!((laid.computed.unwrap() - laid.reference).abs() <= 700.0 / 140.0);
    }
    assert!(seabed::table(&rows).contains("seabed friction"));
}

/// The anchor's force converges as the fairlead's does: on 280 and 560
/// elements (EI = 1e3 N m²) within 5e-4 of the catenary with friction's `HA`
/// (measured 5.0e-5 and 6.3e-5; without the plane's share of the anchor's
/// support, 6.8e-3 and 3.5e-3, `CB w h / 2` too high), and the anchor carries
/// no vertical force (the plane carries the anchor node's share of the laid
/// run's weight; without it, `w h / 2`).
#[test]
fn the_anchor_force_converges_with_the_planes_share_of_the_anchor() {
    let (hf, _, ha) = seabed::catenary_with_friction(seabed::FRICTION).unwrap();
    for n in [280, 560] {
        let solved = seabed::scene(1e3, n, Some(seabed::FRICTION), false)
            .unwrap()
            .solve(rodcore::newton::Options::default())
            .unwrap();
        let anchor = solved.solution.end_values().force[0];
        let e = ((-anchor[0] - ha) / ha).abs();
        assert!(
            e < 5e-4,
            "n = {n}: anchor force {} against {ha}: {e}",
            -anchor[0]
        );
        assert!(
            anchor[2].abs() <= 1e-9 * hf,
            "n = {n}: vertical {}",
            anchor[2]
        );
    }
}

fn scene(seabed_keys: &str) -> Result<Scene, String> {
    let text = format!(
        r#"
        [rod]
        length = 10.0
        elements = 10
        [section]
        bending_stiffness = 100.0
        torsional_stiffness = 100.0
        [ends.p0]
        preset = "pinned"
        position = [0.0, 0.0, 0.0]
        tangent = [1.0, 0.0, 0.0]
        [ends.pl]
        preset = "pinned"
        position = [9.0, 0.0, 2.0]
        tangent = [1.0, 0.0, 0.0]
        [[effects]]
        kind = "weight"
        per_length = [0.0, 0.0, -10.0]
        [seabed]
        z = 0.0
        {seabed_keys}
        "#
    );
    Scene::from_toml_str(&text).map_err(|e| e.to_string())
}

/// Each friction key's rule is an error naming the key and the value: a
/// positive coefficient needs a motion or a slip, lateral friction a slip
/// across the rod and axial friction one along it, a motion is one of four
/// names, a slip is not zero and not given with a motion, a coefficient is
/// not negative, and friction needs the rigid plane (not soil, not a grid).
/// Valid tables read.
#[test]
fn the_seabed_friction_keys_are_checked() {
    for (keys, key, says) in [
        (
            "lateral_friction = 0.3",
            "seabed.lateral_friction",
            "0.3 needs motion",
        ),
        (
            "lateral_friction = 0.3\nmotion = \"toward_pl\"",
            "seabed.lateral_friction",
            "needs a slip across the rod",
        ),
        (
            "lateral_friction = 0.3\nslip = [1.0, 0.0]",
            "seabed.lateral_friction",
            "needs a slip across the rod",
        ),
        (
            "axial_friction = 0.3\nmotion = \"left\"",
            "seabed.axial_friction",
            "needs a slip along the rod",
        ),
        (
            "lateral_friction = 0.3\nslip = [0.0, 0.0]",
            "seabed.slip",
            "not both zero",
        ),
        (
            "lateral_friction = 0.3\nslip = [0.0, 1.0]\nmotion = \"left\"",
            "seabed.slip",
            "not both",
        ),
        (
            "lateral_friction = -0.3\nmotion = \"left\"",
            "seabed.lateral_friction",
            "-0.3",
        ),
        (
            "lateral_friction = 0.3\nmotion = \"left\"\nstiffness = 1e5",
            "seabed.lateral_friction",
            "soil",
        ),
        (
            "axial_friction = 0.3",
            "seabed.axial_friction",
            "needs motion",
        ),
        (
            "axial_friction = 0.3\nmotion = \"pulled\"",
            "seabed.motion",
            "\"pulled\" is not a seabed motion",
        ),
        (
            "axial_friction = -0.3\nmotion = \"toward_pl\"",
            "seabed.axial_friction",
            "-0.3",
        ),
        (
            "axial_friction = 0.3\nmotion = \"toward_pl\"\nstiffness = 1e5",
            "seabed.axial_friction",
            "soil",
        ),
    ] {
        let e = scene(keys)
            .err()
            .unwrap_or_else(|| panic!("{keys}: accepted"));
        assert!(e.contains(key) && e.contains(says), "{keys}: {e}");
    }
    scene("axial_friction = 0.3\nmotion = \"toward_p0\"").unwrap();
    scene("lateral_friction = 0.3\nmotion = \"right\"").unwrap();
    scene("axial_friction = 0.2\nlateral_friction = 0.3\nslip = [-1.0, 2.0]").unwrap();
}

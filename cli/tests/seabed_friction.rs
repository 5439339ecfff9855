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
        let anchor = solved.solution().end_values().force[0];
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
/// not negative. Valid tables read, on the rigid plane and on soil.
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
    ] {
        let e = scene(keys)
            .err()
            .unwrap_or_else(|| panic!("{keys}: accepted"));
        assert!(e.contains(key) && e.contains(says), "{keys}: {e}");
    }
    scene("axial_friction = 0.3\nmotion = \"toward_p0\"").unwrap();
    // On soil too, whichever key comes first.
    scene("axial_friction = 0.3\nmotion = \"toward_pl\"\nstiffness = 1e5").unwrap();
    scene("stiffness = 1e5\nlateral_friction = 0.3\nmotion = \"left\"").unwrap();
    scene("lateral_friction = 0.3\nmotion = \"right\"").unwrap();
    scene("axial_friction = 0.2\nlateral_friction = 0.3\nslip = [-1.0, 2.0]").unwrap();
}

/// The slack regime: with `CB = 0.5` the friction capacity `CB w LB` is
/// about 1.7 `HF`, and MoorPy's `Catenary` has the laid line slack from the
/// anchor to `xB = LB - HF / (CB w)` (169.6 m) and the anchor force zero.
/// The rod (140 elements, EI = 1 N m², a node at the touchdown) meets it:
/// `HF` and `VF` within 4e-4 and 1.6e-4 (measured 1.90e-4 and 8.19e-5, the
/// second-order error of the `seabed_friction_slack` rows on this mesh), the
/// anchor force zero within 1e-9 `HF` (measured 5.6e-18 `HF`), the point
/// where the tension vanishes within 0.2 m (measured 0.069 m), no element in
/// compression, and the laid nodes more than an element before that point
/// carry no friction.
/// Fully mobilised friction (the rows before the slack regime) would put
/// the anchor at `HF - CB w LB`, about -0.7 `HF`; with it this solve's `HF`
/// is off by 2.0e-3.
#[test]
fn the_slack_line_meets_moorpys_slack_regime() {
    let slack = seabed::catenary_slack(seabed::SLACK_FRICTION).unwrap();
    assert!(seabed::catenary_slack(seabed::FRICTION).is_none());
    assert!(seabed::catenary_with_friction(seabed::SLACK_FRICTION).is_none());
    let w = seabed::WEIGHT;
    assert!(seabed::SLACK_FRICTION * w * slack.laid > 1.5 * slack.hf);
    let expected = slack.laid - slack.hf / (seabed::SLACK_FRICTION * w);
    assert!((slack.zero - expected).abs() < 1e-9 * slack.laid);
    let solved = seabed::scene(1.0, 140, Some(seabed::SLACK_FRICTION), true)
        .unwrap()
        .solve(rodcore::newton::Options::default())
        .unwrap();
    let ends = solved.solution().end_values();
    let hf = ends.force[1][0];
    let vf = ends.force[1][2];
    let ha = -ends.force[0][0];
    let e_hf = ((hf - slack.hf) / slack.hf).abs();
    let e_vf = ((vf - slack.vf) / slack.vf).abs();
    assert!(e_hf < 4e-4, "HF {hf} against {}: {e_hf}", slack.hf);
    assert!(e_vf < 1.6e-4, "VF {vf} against {}: {e_vf}", slack.vf);
    assert!(ha.abs() < 1e-9 * slack.hf, "HA {ha} against 0 (HF {hf})");
    let nodes = solved.solution().nodes();
    let zero = seabed::zero_tension_point(&nodes, slack.hf).unwrap();
    assert!(
        (zero - slack.zero).abs() < 0.2,
        "zero tension at {zero} against {}",
        slack.zero
    );
    for node in &nodes {
        assert!(node.force[0] > -1e-9 * slack.hf, "compression {node:?}");
    }
    let friction = solved.contact.as_ref().unwrap().friction.as_ref().unwrap();
    for (node, f) in nodes.iter().zip(&friction.force) {
        if node.s < zero - 700.0 / 140.0 {
            assert!(f.abs() < 1e-9 * slack.hf, "friction {f} at s = {}", node.s);
        }
    }
}

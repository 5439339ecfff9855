//! Coulomb friction on a seabed of linear soil (`[seabed] stiffness` with
//! `axial_friction` or `lateral_friction`, `docs/contact.md`, "Friction on
//! soil"): the mooring line of `spanrod verify seabed` on soil, against the
//! same line on the rigid plane as the soil stiffens and against the
//! elastic seabed catenary with friction (the formulas MoorPy's `Catenary`
//! implements), in both of its regimes; and the friction keys beside a
//! bathymetry grid, rigid and on soil.

use rodcore::contact::Summary;
use rodcore::newton::Options;
use spanrod::kernels::Generated;
use spanrod_cli::verify::seabed;

/// One solve of the line: `(HF, VF, HA)` (N, the fairlead's forces and the
/// anchor's horizontal force), the nodes and the contact summary.
fn solve(ei: f64, keys: &str) -> ([f64; 3], Vec<rodcore::solution::NodeResult>, Summary) {
    let solved = seabed::scene_with(ei, 140, keys)
        .unwrap()
        .solve(Options::default())
        .unwrap_or_else(|e| panic!("{keys}: {e}"));
    let ends = solved.solution().end_values();
    let forces = [ends.force[1][0], ends.force[1][2], -ends.force[0][0]];
    let contact = Summary::of(&solved.solution().model, &solved.solution().x, &Generated);
    (forces, solved.solution().nodes(), contact)
}

fn relative(a: [f64; 3], b: [f64; 3], scale: f64) -> [f64; 3] {
    std::array::from_fn(|i| (a[i] - b[i]) / scale)
}

/// `CB = 0.2` (the friction fully mobilised over the whole laid run),
/// EI = 1e3 N m², 140 elements, soil of k = 1e5, 1e6 and 1e7 N/m² (the laid
/// run sinks by `w / k` = 11, 1.1 and 0.11 mm): the fairlead's forces tend
/// to the rigid plane's on the same mesh as `1 / k` (measured 1.4e-4,
/// 1.4e-5 and 1.3e-6 of `HF`), and so does the anchor's, less the friction
/// `CB w h / 2` of the anchor node's half element (measured 3.0e-4, 3.0e-5,
/// 2.2e-6 of `HF` off it): the anchor is pinned at the soil's surface, so
/// its node does not sink and its support, not the soil, carries that half
/// element, where the rigid plane's share of the anchor's support carries
/// it with its friction. Against the catenary with friction the fairlead's
/// forces are within 3.5e-4, as the rigid plane's are on this mesh. The
/// friction is `CB` times the soil's force at every node (its total
/// exactly), and per length `CB w` along the laid run (averaged over each
/// node and its neighbours, as the box scheme's alternating mode asks;
/// within 1.1e-6, 1.8e-7 and 1.9e-8 of `CB w`).
#[test]
fn friction_on_soil_tends_to_the_rigid_planes_as_the_soil_stiffens() {
    let cb = seabed::FRICTION;
    let w = seabed::WEIGHT;
    let friction = format!("axial_friction = {cb}\nmotion = \"toward_pl\"");
    let (rigid, _, _) = solve(1e3, &friction);
    let (hf, vf, ha) = seabed::catenary_with_friction(cb).unwrap();
    let anchor_half = cb * w * 0.5 * seabed::LENGTH / 140.0;
    let mut last: Option<[f64; 3]> = None;
    for k in [1e5, 1e6, 1e7] {
        let (soil, nodes, contact) = solve(1e3, &format!("{friction}\nstiffness = {k:e}"));
        let mut d = relative(soil, rigid, hf);
        d[2] -= anchor_half / hf;
        println!("k = {k:e} N/m^2: HF, VF, HA {soil:?}, off the rigid plane's by {d:?} of HF");
        if let Some(before) = last {
            for i in 0..3 {
                assert!(
                    d[i].abs() < before[i].abs() / 5.0,
                    "k = {k:e}: {d:?} against {before:?}"
                );
            }
        }
        last = Some(d);
        let exact = relative(soil, [hf, vf, ha], hf);
        assert!(
            exact[0].abs() < 3.5e-4 && exact[1].abs() < 3.5e-4,
            "{exact:?}"
        );
        let total = contact.total();
        let total_friction = contact.total_friction().unwrap();
        assert!(
            (total_friction + cb * total).abs() < 1e-12 * total,
            "friction {total_friction} on {total} N"
        );
        // The box scheme's alternating mode (nodal forces `w h (1 ± e)`,
        // `docs/contact.md`) is in the nodal values; their average over a
        // node and its neighbours (weights 1/4, 1/2, 1/4) is `CB w`.
        let per_length = &contact.friction.as_ref().unwrap().per_length;
        let touchdown = contact.touchdown.last().unwrap().0;
        let mut worst: f64 = 0.0;
        for i in 1..nodes.len() - 1 {
            if nodes[i].s > 20.0 && nodes[i].s < touchdown - 20.0 {
                let mean = 0.25 * (per_length[i - 1] + 2.0 * per_length[i] + per_length[i + 1]);
                worst = worst.max((mean + cb * w).abs() / (cb * w));
            }
        }
        println!("  friction per length, averaged, off CB w by {worst:.2e}");
        assert!(worst < 1e-5, "friction per length off CB w by {worst}");
    }
    let d = last.unwrap();
    assert!(d.iter().all(|v| v.abs() < 5e-6), "{d:?}");
}

/// `CB = 0.5`, MoorPy's slack regime (the friction capacity `CB w LB` above
/// `HF`): on soil of k = 1e6 N/m² (EI = 1e3 N m², 140 elements) the laid
/// line is slack from the anchor to where its tension reaches zero, as on
/// the rigid plane: the anchor force zero within 1e-9 `HF`, no node in
/// compression, that point within 0.2 m of the catenary's `xB` (measured
/// 169.70 m against 169.63 m), no friction at the nodes more than an
/// element before it, and the fairlead's forces within 3e-5 of the rigid
/// plane's on the same mesh (measured 1.2e-5 and 1.4e-5) and within 4e-4 of
/// the catenary's (measured 1.7e-4 and 1.9e-4). Fully mobilised friction
/// would put the anchor at `HF - CB w LB`, about -0.7 `HF`.
#[test]
fn the_slack_line_on_soil_meets_moorpys_slack_regime() {
    let cb = seabed::SLACK_FRICTION;
    let slack = seabed::catenary_slack(cb).unwrap();
    let friction = format!("axial_friction = {cb}\nmotion = \"toward_pl\"");
    let (rigid, _, _) = solve(1e3, &friction);
    let (soil, nodes, contact) = solve(1e3, &format!("{friction}\nstiffness = 1e6"));
    let d = relative(soil, rigid, slack.hf);
    let e = relative(soil, [slack.hf, slack.vf, 0.0], slack.hf);
    println!("HF, VF, HA {soil:?}: off the rigid plane's by {d:?}, the catenary's by {e:?}");
    assert!(d[0].abs() < 3e-5 && d[1].abs() < 3e-5, "{d:?}");
    assert!(e[0].abs() < 4e-4 && e[1].abs() < 4e-4, "{e:?}");
    assert!(soil[2].abs() < 1e-9 * slack.hf, "HA {}", soil[2]);
    let zero = seabed::zero_tension_point(&nodes, slack.hf).unwrap();
    assert!(
        (zero - slack.zero).abs() < 0.2,
        "zero tension at {zero} against {}",
        slack.zero
    );
    for node in &nodes {
        assert!(node.force[0] > -1e-9 * slack.hf, "compression {node:?}");
    }
    let friction = contact.friction.as_ref().unwrap();
    for (node, f) in nodes.iter().zip(&friction.force) {
        if node.s < zero - seabed::LENGTH / 140.0 {
            assert!(f.abs() < 1e-9 * slack.hf, "friction {f} at s = {}", node.s);
        }
    }
}

/// The friction keys beside a bathymetry grid are read, on the rigid grid
/// and on soil (`tests/bathymetry.rs` solves both against the plane).
#[test]
fn friction_on_a_bathymetry_grid_is_read_rigid_and_on_soil() {
    let grid = "bathymetry = { x = [-10.0, 700.0], y = [-10.0, 10.0], z = [[-200.0, -200.0], \
                [-200.0, -200.0]] }";
    let friction = "axial_friction = 0.2\nmotion = \"toward_pl\"";
    let read = |keys: &str| {
        spanrod::scene::Scene::from_toml_str(&format!(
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
            [ends.pl]
            preset = "pinned"
            position = [9.0, 0.0, 2.0]
            [[effects]]
            kind = "weight"
            per_length = [0.0, 0.0, -10.0]
            [seabed]
            {keys}
            "#
        ))
        .expect("friction on a grid")
        .bathymetry
        .expect("a grid")
    };
    for (keys, stiffness) in [
        (format!("{grid}\n{friction}"), None),
        (format!("stiffness = 1e5\n{grid}\n{friction}"), Some(1e5)),
    ] {
        let g = read(&keys);
        let f = g.friction().expect("friction");
        assert_eq!((f.axial, f.lateral, g.stiffness()), (0.2, 0.0, stiffness));
    }
}

/// The lateral cases of `spanrod verify seabed` (a straight pipe, EI =
/// 1e8 N m², dragged sideways, `lateral_drag`, or at 45 degrees with the
/// coefficients apart, `oblique_drag`; 40 elements) on soil of k = 1e6 N/m²
/// with both ends held at the depth `w / k` it sinks to: every node sinks by
/// `w / k` (to 1e-9 of it), so the soil carries the whole weight `w L` and
/// the friction is the rigid plane's, `w (k_a, k_l)` per length. The
/// midspan deflection across the pipe, the ends' forces across it and
/// along it, and the total lateral and axial friction equal the rigid
/// plane's on the same mesh to 1e-9 relative (measured below 1e-12), and
/// the total friction is `(k_a, k_l)` times the soil's total force.
#[test]
fn a_pipe_dragged_sideways_on_soil_has_the_rigid_planes_friction() {
    use spanrod_cli::verify::lateral;
    let k = 1e6;
    let depth = lateral::WEIGHT / k;
    for case in lateral::CASES {
        let rigid = spanrod::scene::Scene::from_toml_str(&lateral::scene_text(
            40,
            lateral::case_keys(case),
        ))
        .unwrap()
        .solve(Options::default())
        .unwrap();
        let keys = format!("{}\nstiffness = {k:e}", lateral::case_keys(case));
        let text = lateral::scene_text(40, &keys)
            .replace(
                "position = [0.0, 0.0, 0.0]",
                &format!("position = [0.0, 0.0, {:e}]", -depth),
            )
            .replace(
                "y = { position = 0.0 }",
                &format!(
                    "y = {{ position = 0.0 }}\nz = {{ position = {:e} }}",
                    -depth
                ),
            );
        let soil = spanrod::scene::Scene::from_toml_str(&text)
            .unwrap()
            .solve(Options::default())
            .unwrap_or_else(|e| panic!("{case}: {e}"));
        let values = |solved: &spanrod::output::table::Solved| {
            let s = &solved.solution();
            let c = Summary::of(&s.model, &s.x, &Generated);
            let mid = s.model.layout().node_offset(20);
            let ends = s.end_values().force;
            let nodes = s.nodes();
            let deepest = nodes.iter().map(|n| n.r[2]).fold(f64::INFINITY, f64::min);
            let shallowest = nodes
                .iter()
                .map(|n| n.r[2])
                .fold(f64::NEG_INFINITY, f64::max);
            (
                [
                    s.x[mid + 1],
                    ends[0][1],
                    ends[1][1],
                    ends[0][0],
                    c.total_lateral_friction().unwrap(),
                    c.total_friction().unwrap(),
                ],
                c.total(),
                [deepest, shallowest],
            )
        };
        let (a, _, _) = values(&rigid);
        let (b, total, depths) = values(&soil);
        println!("{case}: rigid {a:?}\n  soil {b:?}, depths {depths:?}");
        for d in depths {
            assert!((d + depth).abs() < 1e-9 * depth, "{case}: a node at {d} m");
        }
        assert!((total - lateral::WEIGHT * lateral::LENGTH).abs() < 1e-9 * total);
        let scale = lateral::WEIGHT * lateral::LENGTH;
        for i in 0..6 {
            let tolerance = if i == 0 {
                1e-9 * a[0].abs()
            } else {
                1e-9 * scale
            };
            assert!(
                (a[i] - b[i]).abs() < tolerance,
                "{case}: value {i}: {} against {}",
                b[i],
                a[i]
            );
        }
        let (ka, kl) = lateral::per_newton(case);
        assert!(
            (b[4] - kl * total).abs() < 1e-12 * scale,
            "{case}: lateral {}",
            b[4]
        );
        assert!(
            (b[5] - ka * total).abs() < 1e-12 * scale,
            "{case}: axial {}",
            b[5]
        );
    }
}

/// A sweep of the fairlead's offset (580, 600, 620 m) over the line on soil
/// with friction (k = 1e6 N/m², `CB = 0.2`): every point after the first is
/// warm-started from its neighbour, and each equals the same scene solved
/// cold to 1e-9 of its largest value, in every node's position and friction
/// force.
#[test]
fn a_sweep_on_soil_with_friction_keeps_its_warm_start_and_each_points_answer() {
    use spanrod::scene::sweep::{self, Vary};
    use std::sync::Mutex;
    let keys = format!(
        "axial_friction = {}\nmotion = \"toward_pl\"\nstiffness = 1e6",
        seabed::FRICTION
    );
    let base: toml::Value = toml::from_str(&seabed::scene_text(1e3, 140, &keys)).unwrap();
    type State = (Vec<f64>, Vec<f64>);
    let run = |values: &[f64]| {
        let vary = [Vary {
            key: "ends.pl.position.0".to_string(),
            values: values.to_vec(),
        }];
        let scenes = sweep::scenes(&base, &vary).unwrap();
        let states: Mutex<Vec<Option<State>>> = Mutex::new(vec![None; values.len()]);
        let points = sweep::run_observed(&scenes, &vary, 1, &|| {}, &|p, solution| {
            let contact = Summary::of(&solution.model, &solution.x, &Generated);
            let positions = solution.nodes().iter().flat_map(|n| n.r).collect();
            let friction = contact.friction.unwrap().force;
            states.lock().unwrap()[p] = Some((positions, friction));
        });
        (points, states.into_inner().unwrap())
    };
    let difference = |a: &[f64], b: &[f64]| {
        let scale = b.iter().fold(f64::MIN_POSITIVE, |m, v| m.max(v.abs()));
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
            / scale
    };
    let values = [580.0, 600.0, 620.0];
    let (points, states) = run(&values);
    for (k, &value) in values.iter().enumerate() {
        assert!(points[k].converged, "{value}: {:?}", points[k].error);
        assert_eq!(points[k].warm, k > 0, "{value}");
        let (cold_points, cold) = run(&[value]);
        assert!(!cold_points[0].warm);
        let (warm, cold) = (states[k].as_ref().unwrap(), cold[0].as_ref().unwrap());
        let (dr, df) = (difference(&warm.0, &cold.0), difference(&warm.1, &cold.1));
        println!(
            "XF {value} m: {} iterations ({}), cold {}: positions {dr:.1e}, friction {df:.1e}",
            points[k].iterations,
            if points[k].warm { "warm" } else { "cold" },
            cold_points[0].iterations
        );
        assert!(dr < 1e-9 && df < 1e-9, "{value}: {dr:e} {df:e}");
    }
}

/// On a seabed the laid start is followed first along the rows without
/// smoothing (`laid_rigid`, `docs/contact.md`, "Load path"): the line on the
/// rigid plane and on soil of k = 1e6 N/m² (EI = 1e3 N m², 140 elements),
/// frictionless, with friction and in the slack regime, solves from it at
/// its first try in at most 30 Newton iterations (measured 11 to 15; with
/// the smoothed `laid` start first, 148 to 299 where measured).
#[test]
fn the_line_on_soil_solves_first_from_the_laid_start_without_smoothing() {
    for keys in [
        String::new(),
        format!(
            "axial_friction = {}\nmotion = \"toward_pl\"",
            seabed::FRICTION
        ),
        format!(
            "axial_friction = {}\nmotion = \"toward_pl\"",
            seabed::SLACK_FRICTION
        ),
    ]
    .iter()
    .flat_map(|keys| [keys.clone(), format!("{keys}\nstiffness = 1e6")])
    {
        let solved = seabed::scene_with(1e3, 140, &keys)
            .unwrap()
            .solve(Options::default())
            .unwrap();
        let report = &solved.solution().report;
        let starts = report.starts();
        println!(
            "{keys:?}: {} from {}",
            report.iterations_all_starts(),
            starts[0].start()
        );
        assert_eq!(starts.len(), 1, "{keys:?}");
        assert_eq!(starts[0].start(), "laid_rigid", "{keys:?}");
        assert!(report.iterations_all_starts() <= 30, "{keys:?}");
    }
}

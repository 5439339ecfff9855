//! A seabed given as a bathymetry grid (`[seabed] bathymetry = {...}`,
//! `docs/contact.md`, "Bathymetry"): a grid that samples a plane (which the
//! bilinear interpolant reproduces exactly) gives the plane's answer,
//! horizontal and sloped, rigid and on soil; a heavy cable across a V-shaped
//! valley rests on both flanks, symmetric, pushed along each flank's normal,
//! with the global balance to 1e-9; a grid's bad values are named.

use rodcore::contact::Summary;
use spanrod::kernels::Generated;
use spanrod::scene::Scene;

/// A `[seabed]` table with the grid `z = height(x, y)` sampled at `xs`, `ys`
/// (one row of `z` per `y`), and `extra` lines (e.g. a stiffness).
fn grid_table(xs: &[f64], ys: &[f64], height: impl Fn(f64, f64) -> f64, extra: &str) -> String {
    let rows: Vec<Vec<f64>> = ys
        .iter()
        .map(|&y| xs.iter().map(|&x| height(x, y)).collect())
        .collect();
    format!("[seabed]\n{extra}bathymetry = {{ x = {xs:?}, y = {ys:?}, z = {rows:?} }}\n")
}

/// `text` with its `[seabed]` table (its last) replaced by `seabed`.
fn reseated(text: &str, seabed: &str) -> String {
    let at = text.find("[seabed]").expect("a [seabed] table");
    format!("{}{seabed}", &text[..at])
}

struct Answer {
    layout: rodcore::layout::Layout,
    x: Vec<f64>,
    contact: Summary,
    end_forces: [[f64; 3]; 2],
}

fn solve(text: &str) -> Answer {
    let solved = Scene::from_toml_str(text)
        .unwrap()
        .solve(rodcore::newton::Options::default())
        .unwrap();
    let contact = Summary::of(&solved.solution().model, &solved.solution().x, &Generated);
    Answer {
        layout: solved.solution().model.layout(),
        end_forces: solved.solution().end_values().force,
        x: solved.solution().x.clone(),
        contact,
    }
}

/// Largest difference over the largest magnitude of `a`.
fn relative(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

/// `grid`'s answer against `plane`'s: the node positions, the laid length
/// and the grounded nodes, and with `unique` the whole state and the nodal
/// contact forces. A lifted beam's rigid grounded run leaves its nodal
/// reactions not unique (`docs/contact.md`, "The alternating mode"): there
/// only what is unique is compared.
fn agree(name: &str, plane: &Answer, grid: &Answer, unique: bool) {
    let positions = |a: &Answer| -> Vec<f64> {
        (0..a.layout.nodes())
            .flat_map(|i| {
                let o = a.layout.node_offset(i);
                a.x[o..o + 3].to_vec()
            })
            .collect()
    };
    let at = relative(&positions(plane), &positions(grid));
    let state = relative(&plane.x, &grid.x);
    let forces = relative(&plane.contact.node_force, &grid.contact.node_force);
    let laid = (plane.contact.laid_length - grid.contact.laid_length).abs()
        / plane.contact.laid_length.max(f64::MIN_POSITIVE);
    eprintln!(
        "{name}: positions {at:.1e}, state {state:.1e}, contact forces {forces:.1e}, laid length {} \
         m ({laid:.1e})",
        plane.contact.laid_length
    );
    assert!(plane.contact.total() > 0.0, "{name}: no contact to compare");
    assert!(at <= 1e-10, "{name}: positions differ by {at:e}");
    assert!(laid <= 1e-10, "{name}: laid lengths differ by {laid:e}");
    assert_eq!(plane.contact.grounded, grid.contact.grounded, "{name}");
    if unique {
        assert!(state <= 1e-10, "{name}: states differ by {state:e}");
        assert!(
            forces <= 1e-10,
            "{name}: contact forces differ by {forces:e}"
        );
    }
}

/// The mooring line of `tests/seabed.rs` (700 m, 1100 N/m, 70 elements,
/// `EI = 1e4 N m²`) from an anchor on the seabed at z = -200 m.
fn mooring() -> String {
    r#"
    [rod]
    length = 700.0
    elements = 70
    [section]
    bending_stiffness = 1e4
    torsional_stiffness = 1e4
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
    "#
    .to_string()
}

/// The heavy beam of `tests/seabed.rs` lifted off a floor sloped by 0.3 rad
/// about Y (60 elements), clamped on it along the slope, its far end lifted
/// by 1 mm along the normal, the load pressing along `-n`; `stiffness`
/// lines go into its `[seabed]`.
fn sloped_beam(stiffness: &str) -> String {
    let (s, c) = 0.3f64.sin_cos();
    let (t, n) = ([c, 0.0, s], [-s, 0.0, c]);
    format!(
        r#"
        [rod]
        length = 3.0
        elements = 60
        [section]
        bending_stiffness = 1e3
        torsional_stiffness = 1e3
        [ends.p0]
        preset = "clamped"
        position = [0.0, 0.0, 0.0]
        tangent = {t:?}
        [ends.pl]
        preset = "free"
        axes = [{t:?}, [0.0, 1.0, 0.0], {n:?}]
        z = {{ position = 1e-3 }}
        [[effects]]
        kind = "weight"
        per_length = {load:?}
        [seabed]
        {stiffness}z = 0.0
        normal = {n:?}
        "#,
        load = n.map(|v| -100.0 * v)
    )
}

/// A grid that samples a plane is the plane, bilinearly exact: the states,
/// the contact forces and the laid lengths agree to 1e-10 relative on the
/// horizontal seabed under the mooring line, on the 10° slope of the
/// verification's rod (`verify::floor::sloped_text`) and under the lifted
/// beam on a floor sloped by 0.3 rad on soil (`k = 1e6 N/m²`); on the
/// rigid sloped floor the lifted beam's positions and laid length do (to
/// 1e-15): its nodal reactions are not unique (`docs/contact.md`), the
/// plane's own for complementarity factors 1e3 and 1e6 differing by 1.3e-8
/// of the largest, the grid's from the plane's by 1.2e-7. The grids' lines
/// fall between the nodes and beyond the rods' ends.
#[test]
fn a_grid_that_samples_a_plane_gives_the_planes_answer() {
    let text = mooring();
    let flat = grid_table(
        &[-50.0, 123.4, 377.7, 900.0],
        &[-20.0, 3.3, 20.0],
        |_, _| -200.0,
        "",
    );
    agree(
        "mooring line, horizontal",
        &solve(&text),
        &solve(&reseated(&text, &flat)),
        true,
    );

    let slope = |x: f64, _: f64| 0.3f64.tan() * x;
    let (xs, ys) = ([-1.0, 0.777, 1.91, 4.0], [-1.0, 0.0123, 1.0]);
    for (name, stiffness, unique) in [
        ("lifted beam, sloped", "", false),
        ("lifted beam, sloped soil", "stiffness = 1e6\n", true),
    ] {
        let text = sloped_beam(stiffness);
        let grid = grid_table(&xs, &ys, slope, stiffness);
        agree(name, &solve(&text), &solve(&reseated(&text, &grid)), unique);
    }

    let angle = 10.0f64.to_radians();
    let text = spanrod_cli::verify::floor::sloped_text(10.0, 1e3, 50.0, angle, 20);
    let grid = grid_table(
        &[-2.0, 3.21, 7.7, 12.0],
        &[-1.0, 0.5, 1.0],
        |x, _| angle.tan() * x,
        "",
    );
    agree(
        "rod on a 10 deg slope",
        &solve(&text),
        &solve(&reseated(&text, &grid)),
        true,
    );
}

/// A grid that samples a plane with friction is that plane with friction:
/// the states, the contact forces, the nodal friction (axial and lateral)
/// and the end forces agree to 1e-9 relative, and a sweep has the plane's
/// friction columns, on
/// - the extensible mooring line of `spanrod verify seabed` (70 elements,
///   `EI = 1e3 N m²`) sliding toward its fairlead with `CB` 0.2 (fully
///   mobilised, the seabed's share of the anchor carrying friction) and 0.5
///   (the slack regime from the anchor), on a horizontal grid, rigid and of
///   soil (`k = 1e6 N/m²`);
/// - the rod on a 10° slope (`verify::floor::sloped_text`) sliding down it
///   with axial friction 0.1 (below `tan 10°`: in tension throughout), and
///   dragged to its left across the slope with lateral friction 0.3, rigid
///   and (dragged) of soil.
///
/// The grids' lines fall between the nodes.
#[test]
fn a_grid_that_samples_a_plane_with_friction_gives_the_planes_answer() {
    let compare = |name: &str, plane: &str, grid: &str| {
        let (p, g) = (solve(plane), solve(grid));
        agree(name, &p, &g, true);
        let (pf, gf) = (
            p.contact.friction.as_ref().expect("friction on the plane"),
            g.contact.friction.as_ref().expect("friction on the grid"),
        );
        // Against the larger of the axial and the lateral friction (one of
        // them is rounding where the slip is along or across the rod).
        let largest = |v: &[f64]| v.iter().fold(0.0f64, |m, f| m.max(f.abs()));
        let scale = largest(&pf.force).max(pf.lateral.as_ref().map_or(0.0, |l| largest(&l.force)));
        let off = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max)
                / scale
        };
        let axial = off(&pf.force, &gf.force);
        let ends: Vec<f64> = p.end_forces.iter().flatten().copied().collect();
        let ends_grid: Vec<f64> = g.end_forces.iter().flatten().copied().collect();
        let at_ends = relative(&ends, &ends_grid);
        eprintln!(
            "{name}: friction {axial:.1e} (largest {scale} N on the plane), end forces \
             {at_ends:.1e}"
        );
        assert!(scale > 0.0, "{name}: no friction");
        assert!(axial <= 1e-9, "{name}: friction differs by {axial:e}");
        assert!(at_ends <= 1e-9, "{name}: end forces differ by {at_ends:e}");
        // A sweep of the grid's scene reports the plane's friction columns.
        let columns =
            |text: &str| spanrod::scene::sweep::output_names(&Scene::from_toml_str(text).unwrap());
        assert_eq!(columns(plane), columns(grid), "{name}");
        assert!(columns(grid).contains(&"total_friction_force"), "{name}");
        match (&pf.lateral, &gf.lateral) {
            (Some(a), Some(b)) => {
                let lateral = off(&a.force, &b.force);
                assert!(
                    lateral <= 1e-9,
                    "{name}: lateral friction differs by {lateral:e}"
                );
            }
            (None, None) => {}
            _ => panic!("{name}: lateral friction on one only"),
        }
    };
    let flat = |keys: &str| {
        grid_table(
            &[-50.0, 123.4, 377.7, 900.0],
            &[-20.0, 3.3, 20.0],
            |_, _| -200.0,
            keys,
        )
    };
    for (cb, soil) in [
        (0.2, ""),
        (0.5, ""),
        (0.2, "stiffness = 1e6\n"),
        (0.5, "stiffness = 1e6\n"),
    ] {
        let keys = format!("{soil}axial_friction = {cb}\nmotion = \"toward_pl\"\n");
        let plane = spanrod_cli::verify::seabed::scene_text(1e3, 70, &keys);
        let grid = reseated(&plane, &flat(&keys));
        compare(
            &format!("mooring line, CB = {cb} {}", soil.trim()),
            &plane,
            &grid,
        );
    }
    let angle = 10.0f64.to_radians();
    for keys in [
        "axial_friction = 0.1\nmotion = \"toward_p0\"\n",
        "lateral_friction = 0.3\nmotion = \"left\"\n",
        "stiffness = 1e6\nlateral_friction = 0.3\nmotion = \"left\"\n",
    ] {
        let text = spanrod_cli::verify::floor::sloped_text(10.0, 1e3, 50.0, angle, 20);
        let plane = text.replace("[seabed]\n", &format!("[seabed]\n{keys}"));
        let grid = reseated(
            &text,
            &grid_table(
                &[-2.0, 3.21, 7.7, 12.0],
                &[-5.0, 0.5, 5.0],
                |x, _| angle.tan() * x,
                keys,
            ),
        );
        compare(
            &format!("rod on a 10 deg slope, {}", keys.trim()),
            &plane,
            &grid,
        );
    }
}

/// The valley cable's weight (N/m), length (m) and elements.
const VALLEY: (f64, f64, usize) = (100.0, 30.3, 101);

/// The valley cable's scene, `seabed` lines in its `[seabed]` beside the
/// grid of `z = 0.2 |x|`. An odd number of elements: no node at the
/// valley's floor, where the slope jumps (`docs/contact.md`, "Bathymetry").
fn valley_text(seabed: &str) -> String {
    let (w, length, elements) = VALLEY;
    let valley = grid_table(
        &[-20.0, 0.0, 20.0],
        &[-5.0, 5.0],
        |x, _| 0.2 * x.abs(),
        seabed,
    );
    format!(
        r#"
        [rod]
        length = {length}
        elements = {elements}
        [section]
        bending_stiffness = 10.0
        torsional_stiffness = 10.0
        [ends.p0]
        preset = "pinned"
        position = [-15.0, 0.0, 3.0]
        tangent = [1.0, 0.0, 0.0]
        [ends.pl]
        preset = "pinned"
        position = [15.0, 0.0, 3.0]
        tangent = [1.0, 0.0, 0.0]
        [[effects]]
        kind = "weight"
        per_length = [0.0, 0.0, -{w}]
        {valley}
        "#
    )
}

/// A heavy cable (`EI = 10 N m²`, 100 N/m, 30.3 m) pinned at both ends on
/// the flanks of a V-shaped valley (`z = 0.2 |x|`, the ends at `x = ±15 m`,
/// 3 m above the valley floor) is shorter than the path down one flank and
/// up the other (30.59 m) and longer than the chord: it rests on each flank
/// from its end, spans the bottom clear of it, and is symmetric about
/// `x = 0`. Each flank pushes along its own normal `(∓0.2, 0, 1) / |·|`, so
/// the contact forces have horizontal components that cancel; the contact
/// forces, the weight and the two pins balance to 1e-9, component by
/// component.
#[test]
fn a_cable_across_a_v_shaped_valley_rests_on_both_flanks() {
    let (w, length, elements) = VALLEY;
    let text = valley_text("");
    let scene = Scene::from_toml_str(&text).unwrap();
    let grid = scene.bathymetry.clone().expect("a grid");
    let answer = solve(&text);
    let c = &answer.contact;
    let nodes = elements + 1;
    let layout = answer.layout;
    let r = |i: usize| {
        let o = layout.node_offset(i);
        [answer.x[o], answer.x[o + 1], answer.x[o + 2]]
    };
    let grounded: String = c
        .grounded
        .iter()
        .map(|&g| if g { '#' } else { '.' })
        .collect();
    eprintln!(
        "valley: {grounded}\nlaid {} m, total contact {} N, touchdowns {:?}",
        c.laid_length,
        c.total(),
        c.touchdown
    );
    // The pattern: a grounded run from each end, a suspended span between.
    let runs: Vec<&str> = grounded.split('.').filter(|s| !s.is_empty()).collect();
    assert_eq!(runs.len(), 2, "{grounded}");
    assert!(
        grounded.starts_with('#') && grounded.ends_with('#'),
        "{grounded}"
    );
    assert_eq!(c.touchdown.len(), 2, "{:?}", c.touchdown);
    assert!(
        c.laid_length > 0.5 && c.laid_length < length - 1.0,
        "{}",
        c.laid_length
    );
    // Clear of the valley's floor, and nowhere below the surface.
    let mid = r(nodes / 2);
    assert!(mid[0].abs() > 0.1 * length / elements as f64, "{mid:?}");
    assert!(grid.gap(mid) > 0.1, "{mid:?}: gap {}", grid.gap(mid));
    for i in 0..nodes {
        assert!(
            grid.gap(r(i)) >= -1e-9,
            "node {i} below the valley: {}",
            grid.gap(r(i))
        );
    }
    // Symmetric about x = 0: node i mirrors node n - i.
    for i in 0..nodes {
        let (a, b) = (r(i), r(elements - i));
        let off = ((a[0] + b[0]).abs()).max((a[2] - b[2]).abs());
        assert!(off <= 1e-8 * length, "node {i}: {a:?} against {b:?}");
        assert_eq!(c.grounded[i], c.grounded[elements - i], "node {i}");
    }
    // Each node's contact force along the flank's normal under it; the
    // balance of the contact forces, the weight and the pins.
    let mut sum = [0.0, 0.0, -w * length];
    for end in answer.end_forces {
        for k in 0..3 {
            sum[k] += end[k];
        }
    }
    let mut horizontal = [0.0f64; 2];
    for (i, &p) in c.node_force.iter().enumerate() {
        assert!(p >= 0.0, "node {i} pulled: {p}");
        let n = grid.normal_at(r(i)[0], r(i)[1]);
        if p > 0.0 {
            let flank = if r(i)[0] < 0.0 { -0.2 } else { 0.2 };
            let m = (1.0f64 + 0.04).sqrt();
            assert!((n[0] + flank / m).abs() < 1e-15 && (n[2] - 1.0 / m).abs() < 1e-15);
            horizontal[usize::from(r(i)[0] > 0.0)] += p * n[0];
        }
        for k in 0..3 {
            sum[k] += p * n[k];
        }
    }
    eprintln!("valley: imbalance {sum:?} N, flanks' horizontal pushes {horizontal:?} N");
    for (k, v) in sum.iter().enumerate() {
        assert!(v.abs() <= 1e-9 * w * length, "component {k}: {v}");
    }
    assert!(horizontal[0] > 0.0 && horizontal[1] < 0.0, "{horizontal:?}");
    assert!(
        (horizontal[0] + horizontal[1]).abs() <= 1e-8 * horizontal[0],
        "{horizontal:?}"
    );
}

/// The valley cable of the test above with friction on the flanks, rigid
/// and of soil (`k = 1e6 N/m²`), sliding toward PL and dragged obliquely:
/// each solve passes the global balance (the friction read back through
/// `Surface::reaction` on each flank's own normal), the friction at every
/// node is within the Coulomb bound `mu P` (to 1e-9 of it: the rows carry
/// the friction of the contact force `Q`, which meets the reported `P` to
/// the residual's tolerance; `mu` the larger coefficient where they are
/// apart), and it is mobilised.
#[test]
fn a_cable_in_a_valley_with_friction_balances_within_the_coulomb_bound() {
    let elements = VALLEY.2;
    for soil in ["", "stiffness = 1e6\n"] {
        for (friction, mu) in [
            ("axial_friction = 0.3\nmotion = \"toward_pl\"\n", 0.3),
            (
                "axial_friction = 0.3\nlateral_friction = 0.5\nslip = [1.0, 1.0]\n",
                0.5,
            ),
        ] {
            let text = valley_text(&format!("{soil}{friction}"));
            let name = format!("{} {}", soil.trim(), friction.replace('\n', " "));
            let a = solve(&text);
            let c = &a.contact;
            let f = c.friction.as_ref().expect("friction");
            let lateral = f.lateral.as_ref().map(|l| l.force.clone());
            let mut mobilised = 0.0f64;
            for i in 0..=elements {
                let along = f.force[i];
                let across = lateral.as_ref().map_or(0.0, |l| l[i]);
                let size = along.hypot(across);
                let p = c.node_force[i];
                assert!(
                    size <= mu * p * (1.0 + 1e-9) + 1e-12,
                    "{name}: node {i} {size} > {mu} {p}"
                );
                mobilised = mobilised.max(size);
            }
            eprintln!(
                "valley, {name}: total contact {} N, friction {:?} N, largest nodal {mobilised} N",
                c.total(),
                c.total_friction()
            );
            assert!(mobilised > 0.1, "{name}: {mobilised}");
        }
    }
}

/// A scene's grid and its errors: each names the key, the value and the
/// rule.
#[test]
fn the_bathymetry_table_reads_a_grid_and_names_bad_values() {
    let base = "[rod]\nlength = 10.0\nelements = 10\n[section]\nbending_stiffness = 1.0\n\
                torsional_stiffness = 1.0\n[ends.p0]\npreset = \"clamped\"\n[ends.pl]\n\
                preset = \"free\"\n[seabed]\n";
    let ok = "bathymetry = { x = [0, 1, 2], y = [-1, 1], z = [[0, 1, 2], [0.5, 1, 3]] }\n";
    let scene = Scene::from_toml_str(&format!("{base}{ok}")).unwrap();
    let grid = scene.bathymetry.as_ref().expect("a grid");
    assert!(scene.seabed.is_none());
    assert_eq!(grid.x(), [0.0, 1.0, 2.0]);
    assert_eq!(grid.node_height(2, 1), Some(3.0));
    assert_eq!(grid.height_at(0.5, 0.0), 0.625);
    let soil = Scene::from_toml_str(&format!("{base}stiffness = 1e5\n{ok}")).unwrap();
    assert_eq!(soil.bathymetry.unwrap().stiffness(), Some(1e5));
    for (table, key, says) in [
        (
            "z = -1.0\nbathymetry = { x = [0, 1], y = [0, 1], z = [[0, 0], [0, 0]] }\n",
            "seabed.z",
            "not both",
        ),
        (
            "normal = [0, 0, 1]\nbathymetry = { x = [0, 1], y = [0, 1], z = [[0, 0], [0, 0]] }\n",
            "seabed.normal",
            "not both",
        ),
        (
            "bathymetry = { x = [0, 2, 1], y = [0, 1], z = [[0, 0, 0], [0, 0, 0]] }\n",
            "seabed.bathymetry.x",
            "[0.0, 2.0, 1.0]: coordinates must be strictly increasing",
        ),
        (
            "bathymetry = { x = [0, 1], y = [3], z = [[0, 0]] }\n",
            "seabed.bathymetry.y",
            "[3.0]: needs at least 2 coordinates",
        ),
        (
            "bathymetry = { x = [0, 1], y = [0, inf], z = [[0, 0], [0, 0]] }\n",
            "seabed.bathymetry.y.1",
            "not finite",
        ),
        (
            "bathymetry = { x = [0, 1], y = [0, 1], z = [[0, 0], [0, 0], [0, 0]] }\n",
            "seabed.bathymetry.z",
            "3 rows for 2 y coordinates",
        ),
        (
            "bathymetry = { x = [0, 1], y = [0, 1], z = [[0, 0], [0, 0, 1]] }\n",
            "seabed.bathymetry.z.1",
            "3 heights for 2 x coordinates",
        ),
        (
            "bathymetry = { x = [0, 1], y = [0, 1], z = [[0, 0], [0, nan]] }\n",
            "seabed.bathymetry.z.1.1",
            "not finite",
        ),
        (
            "bathymetry = { x = [0, 1], y = [0, 1] }\n",
            "seabed.bathymetry.z",
            "required",
        ),
        (
            "bathymetry = { x = [0, 1], y = [0, 1], z = [[0, 0], [0, 0]], dz = 1 }\n",
            "seabed.bathymetry.dz",
            "unknown key (expected one of x, y, z)",
        ),
        (
            "stiffness = -3.0\nbathymetry = { x = [0, 1], y = [0, 1], z = [[0, 0], [0, 0]] }\n",
            "seabed.stiffness",
            "[-3.0] must be positive",
        ),
    ] {
        let e = Scene::from_toml_str(&format!("{base}{table}")).unwrap_err();
        assert_eq!(e.key, key, "{table}: {e}");
        assert!(e.message.contains(says), "{table}: {e}");
    }
}

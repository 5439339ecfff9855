//! Malformed scenes: each case and its exact message (the key path, the value
//! and the rule). A few go through the binary, which must exit non-zero and
//! write nothing.

use spanrod::scene::Scene;
use std::process::Command;

const BASE: &str = r#"
[rod]
length = 10.0
elements = 10
[section]
bending_stiffness = 100.0
torsional_stiffness = 80.0
[ends.p0]
preset = "clamped"
[ends.pl]
preset = "free"
x = { force = 0.5 }
"#;

/// The base scene with `from` replaced by `to` (which must occur).
fn with(from: &str, to: &str) -> String {
    assert!(
        BASE.contains(from),
        "test case: {from:?} is not in the base scene"
    );
    BASE.replacen(from, to, 1)
}

fn message(text: &str) -> String {
    match Scene::from_toml_str(text) {
        Ok(_) => format!("(accepted)\n{text}"),
        Err(e) => e.to_string(),
    }
}

fn cases() -> Vec<(String, &'static str)> {
    vec![
        (
            with("length = 10.0", "lenght = 10.0"),
            "rod.lenght: unknown key (expected one of length, elements, element_length, end_element_length, growth, graded_toward, scheme)",
        ),
        (
            with("length = 10.0", "length = -10.0"),
            "rod.length: -10 must be positive (m)",
        ),
        (
            with("length = 10.0", "length = \"ten\""),
            "rod.length: expected a number, found a string",
        ),
        (
            with("elements = 10", "elements = 0"),
            "rod.elements: 0 must be an integer from 1 to 1000000",
        ),
        (
            with("elements = 10", "elements = 10.5"),
            "rod.elements: expected an integer, found a float",
        ),
        (
            with("elements = 10", "elements = 10\nelement_length = 1.0"),
            "rod.element_length: give elements or element_length, not both",
        ),
        (
            with("elements = 10", "elements = 10\nscheme = \"rk4\""),
            "rod.scheme: unknown scheme \"rk4\": expected one of midpoint, hermite4, hermite6",
        ),
        (
            with("torsional_stiffness = 80.0", "torsional_stiffness = 0"),
            "section.torsional_stiffness: 0 must be positive (N m^2)",
        ),
        (
            with(
                "torsional_stiffness = 80.0",
                "torsional_stiffness = 80.0\nouter_diameter = 0.1",
            ),
            "section.outer_diameter: a section is either stiffnesses or a pipe; `bending_stiffness` and `outer_diameter` were both given",
        ),
        (
            with(
                "bending_stiffness = 100.0\ntorsional_stiffness = 80.0",
                "outer_diameter = 0.1\ninner_diameter = 0.12\nyoungs_modulus = 2e11\npoisson_ratio = 0.3\ndensity = 7850",
            ),
            "section.inner_diameter: 0.12 must be smaller than outer_diameter 0.1 (m)",
        ),
        (
            with(
                "bending_stiffness = 100.0\ntorsional_stiffness = 80.0",
                "outer_diameter = 0.1\ninner_diameter = 0.08\nyoungs_modulus = 2e11\ndensity = 7850",
            ),
            "section.shear_modulus: missing: a pipe needs shear_modulus (Pa) or poisson_ratio",
        ),
        (
            with("preset = \"clamped\"", "preset = \"welded\""),
            "ends.p0.preset: unknown preset \"welded\" (expected clamped, free, pinned, hinge, sliding_sleeve or swivel)",
        ),
        (
            with(
                "preset = \"clamped\"",
                "preset = \"clamped\"\nattitude = [1.0, 0.1, 0.0, 0.0]",
            ),
            "ends.p0.attitude: norm 1.004987562112089 is not 1: a unit quaternion (w, x, y, z) within 1e-6 is required",
        ),
        (
            with(
                "preset = \"clamped\"",
                "preset = \"clamped\"\nattitude = [0, 0, 0, 0]",
            ),
            "ends.p0.attitude: norm 0 is not 1: a unit quaternion (w, x, y, z) within 1e-6 is required",
        ),
        (
            with(
                "preset = \"clamped\"",
                "preset = \"clamped\"\ntangent = [0, 0, 0]",
            ),
            "ends.p0.tangent: must be a nonzero vector",
        ),
        (
            with(
                "preset = \"clamped\"",
                "preset = \"clamped\"\nposition = [0, 0]",
            ),
            "ends.p0.position: expected 3 numbers, found 2",
        ),
        (
            with("x = { force = 0.5 }", "rx = { position = 0.5 }"),
            "ends.pl.rx.position: a position does not belong to direction rx (rx, ry, rz take rotation, moment or stiffness)",
        ),
        (
            with("x = { force = 0.5 }", "x = { force = 0.5, position = 1.0 }"),
            "ends.pl.x: exactly one quantity per direction is allowed (x, y, z take position, force or stiffness); position and force given",
        ),
        (
            with("x = { force = 0.5 }", "x = { force = \"big\" }"),
            "ends.pl.x.force: expected a number, found a string",
        ),
        (
            with(
                "x = { force = 0.5 }",
                "x = { position = 1.0, frame = \"body\" }",
            ),
            "ends.pl.x.frame: only meaningful with a force",
        ),
        (
            with(
                "x = { force = 0.5 }",
                "rx = { moment = 1.0, frame = \"local\" }",
            ),
            "ends.pl.rx.frame: \"local\" is not a load frame: expected inertial (dead, the default) or body",
        ),
        (
            with(
                "preset = \"free\"",
                "preset = \"free\"\nrz = { stiffness = -5 }",
            ),
            "ends.pl.rz.stiffness: -5 must be positive (N/m or N m/rad)",
        ),
        (
            with("preset = \"clamped\"", "preset = \"free\""),
            "ends: direction x: necessity: no displacement or spring at either end, and the restraints in the other directions leave a rigid motion free",
        ),
        (
            with(
                "preset = \"free\"\nx = { force = 0.5 }",
                "preset = \"clamped\"\nposition = [20, 0, 0]",
            ),
            "ends: unreachable: the prescribed end positions are 20 m apart, farther than the inextensible rod's length 10 m",
        ),
        (
            with(
                "preset = \"free\"\nx = { force = 0.5 }",
                "x = { force = 0.5 }",
            ),
            "ends.pl.y: pl, direction y: incomplete end: no quantity given and no preset to supply one",
        ),
        (
            format!("{BASE}[[effects]]\nkind = \"magnetism\"\n"),
            // The built-in kinds, then every effect declared with its kernel.
            Box::leak(
                format!(
                    "effects.0.kind: unknown effect \"magnetism\" (expected weight, intrinsic_curvature, hydro, extensible, distributed_moment, point_force{})",
                    declared_kinds()
                )
                .into_boxed_str(),
            ),
        ),
        (
            format!("{BASE}[[effects]]\nkind = \"weight\"\n"),
            "effects.0.per_length: missing: required unless every section is a pipe (then the buoyed weight is used)",
        ),
        (
            format!(
                "{BASE}[[effects]]\nkind = \"weight\"\nper_length = [0, 0, -1]\ncolour = \"red\"\n"
            ),
            "effects.0.colour: unknown key (expected one of kind, per_length)",
        ),
        (
            format!(
                "{BASE}[[effects]]\nkind = \"intrinsic_curvature\"\ncurvature = [0, 0.1, 0]\n[[effects]]\nkind = \"intrinsic_curvature\"\ncurvature = [0, 0.2, 0]\n"
            ),
            "effects.1: a second intrinsic_curvature effect (the first is effects.0); give it once",
        ),
        (
            format!(
                "{BASE}[[effects]]\nkind = \"hydro\"\nwater_depth = 100\ndiameter = 0.1\nwave_height = 2\n"
            ),
            "effects.0.wave_period: missing: waves (wave_height > 0) need a wave_period (s)",
        ),
        (
            format!(
                "{BASE}[[effects]]\nkind = \"hydro\"\nwater_depth = 100\ndiameter = 0.1\nphase = \"min\"\n"
            ),
            "effects.0.phase: \"min\" is not a phase: give a number (deg) or \"max\"",
        ),
        (
            format!(
                "{BASE}[[effects]]\nkind = \"hydro\"\nwater_depth = 100\ndiameter = 0.1\ncurrent_table = {{ depth = [0, 50, 40, 100], speed = [1, 0.8, 0.6, 0.2] }}\n"
            ),
            "effects.0.current_table.depth: depth 40 m at point 2 does not exceed 50 m before it: depths must increase strictly (the depth values must be strictly monotone, downward or upward)",
        ),
        (
            format!(
                "{BASE}[[effects]]\nkind = \"hydro\"\nwater_depth = 100\ndiameter = 0.1\ncurrent_table = {{ depth = [0, 100], speed = [1, 0.8, 0.6] }}\n"
            ),
            "effects.0.current_table.depth: 2 depths and 3 speeds: a table needs at least 2 points, as many depths as speeds",
        ),
        (
            format!(
                "{BASE}[[effects]]\nkind = \"hydro\"\nwater_depth = 100\ndiameter = 0.1\ncurrent_table = {{ depth = [0, 60], speed = [1, 0.5] }}\n"
            ),
            "effects.0.current_table.depth: the table spans depths 0 to 60 m; it must cover the water column from the still water line (depth 0) to the mudline (depth 100 m)",
        ),
        (
            format!(
                "{BASE}[[effects]]\nkind = \"hydro\"\nwater_depth = 100\ndiameter = 0.1\ncurrent_table = {{ z = [-100, -10], speed = [0.2, 1] }}\n"
            ),
            "effects.0.current_table.z: the table spans depths 10 to 100 m; it must cover the water column from the still water line (depth 0) to the mudline (depth 100 m)",
        ),
        (
            format!(
                "{BASE}[[effects]]\nkind = \"hydro\"\nwater_depth = 100\ndiameter = 0.1\ncurrent_surface = 1\ncurrent_table = {{ depth = [0, 100], speed = [1, 0.5] }}\n"
            ),
            "effects.0.current_table: give a linear profile (current_surface, current_mudline) or current_table, not both (current_surface is given)",
        ),
        (
            format!(
                "{BASE}[[effects]]\nkind = \"hydro\"\nwater_depth = 100\ndiameter = 0.1\ncurrent_table = {{ depth = [0, 100], z = [0, -100], speed = [1, 0.5] }}\n"
            ),
            "effects.0.current_table.z: give depth (m below the still water line) or z (m), not both",
        ),
        (
            format!(
                "{BASE}[[effects]]\nkind = \"hydro\"\nwater_depth = 100\ndiameter = 0.1\ncurrent_table = {{ depth = [0, 100] }}\n"
            ),
            "effects.0.current_table.speed: missing (m/s, one per depth)",
        ),
        (
            format!(
                "{BASE}[[effects]]\nkind = \"hydro\"\nwater_depth = 100\ndiameter = 0.1\ncurrent_table = {{ depth = [0, \"deep\"], speed = [1, 0.5] }}\n"
            ),
            "effects.0.current_table.depth.1: expected a number, found a string",
        ),
        (
            format!(
                "{BASE}[[effects]]\nkind = \"hydro\"\nwater_depth = 100\ndiameter = 0.1\ncurrent_table = {{ depth = 100, speed = [1, 0.5] }}\n"
            ),
            "effects.0.current_table.depth: expected an array of numbers, found an integer",
        ),
        (
            format!(
                "{BASE}[[effects]]\nkind = \"hydro\"\nwater_depth = 100\ndiameter = 0.1\ncurrent_table = {{ depth = [0, 100], speed = [1, 0.5], unit = \"knots\" }}\n"
            ),
            "effects.0.current_table.unit: unknown key (expected one of depth, z, speed)",
        ),
        (
            format!(
                "{BASE}[[effects]]\nkind = \"hydro\"\nwater_depth = 100\ndiameter = 0.1\nsuperposition = \"eq37\"\n"
            ),
            "effects.0.superposition: \"eq37\" is not a superposition: expected summed_velocity (the default: one drag term on current plus wave velocity) or separate_loads (the paper's Eq. 37)",
        ),
        (
            format!("{BASE}[[effects]]\nkind = \"point_force\"\ns = 12\nforce = [0, 0, 1]\n"),
            "effects.0.s: 12 must lie strictly inside the rod, in (0, 10) m (end loads belong in [ends])",
        ),
        (
            format!("{BASE}[fluids]\nsea_density = -1025\n"),
            "fluids.sea_density: -1025 must not be negative (kg/m^3)",
        ),
        (
            format!("{BASE}[[segments]]\nlength = 5\n"),
            "segments: give either [section] (one section) or [[segments]], not both",
        ),
        (
            format!("{BASE}[extras]\n"),
            "extras: unknown key (expected one of rod, section, segments, ends, effects, fluids, solver, seabed, wellbore)",
        ),
        (
            "[rod\nlength = 1".to_string(),
            "not valid TOML at line 1, column 5: unclosed table, expected `]`\n  1 | [rod\n    |     ^",
        ),
        (
            format!("{BASE}[solver]\ntolerance = 1e-17\n"),
            "solver.tolerance: 1e-17 must be from 1e-15 to 1e-2 (a scaled residual, dimensionless)",
        ),
        (
            format!("{BASE}[solver]\npath_tolerance = 0.5\n"),
            "solver.path_tolerance: 5e-1 must be from 1e-15 to 1e-2 (a scaled residual, dimensionless)",
        ),
        (
            format!("{BASE}[solver]\ntolerance = -1e-10\n"),
            "solver.tolerance: -1e-10 must be from 1e-15 to 1e-2 (a scaled residual, dimensionless)",
        ),
        (
            format!("{BASE}[solver]\nmax_iterations = 0\n"),
            "solver.max_iterations: 0 must be an integer from 1 to 1000",
        ),
        (
            format!("{BASE}[solver]\nbranch = \"unstable\"\n"),
            "solver.branch: \"unstable\" must be \"stable\" or \"followed\"",
        ),
        (
            format!("{BASE}[solver]\nmax_iterations = 2.5\n"),
            "solver.max_iterations: expected an integer, found a float",
        ),
        (
            format!("{BASE}[solver]\ntolerence = 1e-10\n"),
            "solver.tolerence: unknown key (expected one of tolerance, path_tolerance, max_iterations, branch)",
        ),
        (
            format!("{BASE}[solver]\ntolerance = nan\n"),
            "solver.tolerance: NaN is not finite; every number must be finite",
        ),
        (
            "[rod]\nlength = 10\nelements = 10 elements\n".to_string(),
            "not valid TOML at line 3, column 12: string values must be quoted, expected literal string\n  3 | elements = 10 elements\n    |            ^",
        ),
        (
            format!(
                "{BASE}[[effects]]\nkind = \"hydro\"\nwater_depth = 100\ndiameter = 0.1\nwave_height = 30\nwave_period = 10\n"
            ),
            "effects.0.wave_height: 30 m is steeper than a wave can be: wave_height / wavelength = 0.192 for the wavelength 156.03 m of wave_period 10 s in water_depth 100 m (full dispersion); waves break above 1/7, here above wave_height 22.29 m",
        ),
        (
            format!(
                "{}[[effects]]\nkind = \"hydro\"\nwater_depth = 100\ndiameter = 0.1\n",
                with(
                    "preset = \"clamped\"",
                    "preset = \"clamped\"\nposition = [0, 0, -120]"
                )
            ),
            "ends.p0.position: the end is at z = -120 m, below the mudline at z = -100 m (still_water_z 0 m - water_depth 100 m of the hydro effect); a rod end must lie at or above the mudline",
        ),
        (
            format!(
                "{BASE}[fluids]\nstill_water_z = 150\n[[effects]]\nkind = \"hydro\"\nwater_depth = 100\ndiameter = 0.1\n"
            ),
            "ends.p0.position: the end is at z = 0 m, below the mudline at z = 50 m (still_water_z 150 m - water_depth 100 m of the hydro effect); a rod end must lie at or above the mudline",
        ),
    ]
}

/// Waves just below the breaking limit, and an end on the mudline, are accepted.
#[test]
fn the_limits_themselves_are_accepted() {
    let steep = format!(
        "{BASE}[[effects]]\nkind = \"hydro\"\nwater_depth = 100\ndiameter = 0.1\nwave_height = 22.2\nwave_period = 10\n"
    );
    Scene::from_toml_str(&steep).expect("a wave below the breaking limit");
    let on_mudline = format!(
        "{}[[effects]]\nkind = \"hydro\"\nwater_depth = 100\ndiameter = 0.1\n",
        with(
            "preset = \"clamped\"",
            "preset = \"clamped\"\nposition = [0, 0, -100]"
        )
    );
    Scene::from_toml_str(&on_mudline).expect("an end on the mudline");
}

/// `", point_moment or elastic_foundation"`: the last built-in kind and the
/// declared ones, as the reader lists them.
fn declared_kinds() -> String {
    let mut kinds = vec!["point_moment"];
    kinds.extend(rodcore::kernel::EffectSpec::all().map(|(_, spec)| spec.kind));
    let (last, init) = kinds.split_last().unwrap();
    let init: String = init.iter().map(|k| format!(", {k}")).collect();
    format!("{init} or {last}")
}

#[test]
fn every_malformed_scene_has_its_exact_message() {
    let cases = cases();
    assert!(cases.len() >= 20);
    let mut wrong = vec![];
    for (text, expected) in &cases {
        let got = message(text);
        if got != *expected {
            wrong.push(format!("expected: {expected}\n     got: {got}"));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n\n"));
}

#[test]
fn the_base_scene_is_valid() {
    Scene::from_toml_str(BASE).expect("base scene");
}

#[test]
fn integers_are_accepted_wherever_reals_are() {
    let text = with("length = 10.0", "length = 10").replace("force = 0.5", "force = -5");
    Scene::from_toml_str(&text).expect("integers as reals");
}

/// Through the binary: non-zero exit, the message on stderr, and no output file.
#[test]
fn the_binary_refuses_and_writes_nothing() {
    let dir = std::env::temp_dir().join(format!("spanrod-scene-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let picks = [0usize, 16, 22];
    let cases = cases();
    for &k in &picks {
        let (text, expected) = &cases[k];
        let scene = dir.join(format!("bad{k}.toml"));
        std::fs::write(&scene, text).unwrap();
        let json = dir.join(format!("bad{k}.json"));
        let csv = dir.join(format!("bad{k}.csv"));
        let out = Command::new(env!("CARGO_BIN_EXE_spanrod"))
            .arg("solve")
            .arg(&scene)
            .arg("--json")
            .arg(&json)
            .arg("--csv")
            .arg(&csv)
            .output()
            .unwrap();
        assert!(!out.status.success(), "case {k} exited 0");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            stderr.contains(expected),
            "case {k}: stderr {stderr:?} lacks {expected:?}"
        );
        assert!(!json.exists() && !csv.exists(), "case {k} wrote output");
    }
    // A sweep over a key that does not exist fails before solving or writing.
    let scene = dir.join("good.toml");
    std::fs::write(&scene, BASE).unwrap();
    let csv = dir.join("sweep.csv");
    let out = Command::new(env!("CARGO_BIN_EXE_spanrod"))
        .args(["sweep"])
        .arg(&scene)
        .args(["--vary", "ends.pl.z.force=0:1:0.5", "--csv"])
        .arg(&csv)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("ends.pl.z: no such key in the scene"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!csv.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

//! The `seabed` study's rigid-floor cases (`docs/contact.md`,
//! "Verification"), beside the seabed catenary of [`super::seabed`]:
//!
//! - `lifted_beam`: a straight beam (`EI`, weight `w` per length) clamped
//!   on the horizontal floor `z = 0` at P0, its end PL lifted to `z = h` with
//!   no moment and no horizontal force, against the small-deflection closed
//!   form (`EI v'''' = -w` on the lifted part, `v = v' = v'' = 0` at the
//!   touchdown, `v(a) = h`, `v''(a) = 0` at the lifted end):
//!   `a = (24 EI h / w)^(1/4)`, lift force `F = w a / 2`. With `EI = 1 N m²`,
//!   `w = 24 h`, `a = 1 m` and `L = 2 m`, `h / a = 1e-3`.
//! - `lifted_elastica`: the same beam at `h / a` = 0.26 (`EI = 1 N m²`, `w =
//!   1 N/m`, `h = 0.5 m`, `L = 4 m`) against the planar elastica of the
//!   lifted part, `EI θ'' + cos θ (F - w (a - σ)) = 0` from the touchdown
//!   (`θ = θ' = 0`) to the lifted end (`θ' = 0`, `z = h`), solved by shooting
//!   on `(a, F)` with the classical fourth-order Runge-Kutta method on 20000
//!   steps.
//! - `sloped_seabed`: a 10 m rod (`w` = 50 N/m, vertical) lying on a plane
//!   sloped by 10°, its upslope end pinned, its downslope end held along the
//!   normal only: the pin holds `w L sin a` (the frictionless plane cannot),
//!   and the plane with the two ends `w L cos a` along the normal.
//!
//! The touchdown is resolved to a node: its `s` is compared with `L - a`.

use super::seabed::SeabedRow;
use rodcore::contact::Summary;
use spanrod::kernels::Generated;
use spanrod::scene::Scene;
use std::time::Instant;

/// The meshes of `lifted_beam`.
pub fn lifted_meshes(quick: bool) -> &'static [usize] {
    if quick { &[80] } else { &[40, 80, 160, 320] }
}

/// The meshes of `lifted_elastica`.
pub fn elastica_meshes(quick: bool) -> &'static [usize] {
    if quick { &[100] } else { &[50, 100, 200, 300] }
}

/// The meshes of `sloped_seabed`.
pub fn slope_meshes(quick: bool) -> &'static [usize] {
    if quick { &[20] } else { &[20, 80] }
}

/// The lifted beam's scene: a rod of `length` (m) on `elements` elements,
/// `EI = ei` (N m²), weight `w` (N/m) down, clamped on the horizontal seabed
/// `z = 0` at P0 along +X, PL free but lifted to `z = h` (m). Shared with
/// `tests/seabed.rs` and `tests/seabed_beam.rs`.
pub fn lifted_scene(
    length: f64,
    elements: usize,
    ei: f64,
    w: f64,
    h: f64,
) -> Result<Scene, String> {
    let text = format!(
        r#"
        [rod]
        length = {length}
        elements = {elements}
        [section]
        bending_stiffness = {ei}
        torsional_stiffness = {ei}
        [ends.p0]
        preset = "clamped"
        position = [0.0, 0.0, 0.0]
        tangent = [1.0, 0.0, 0.0]
        [ends.pl]
        preset = "free"
        z = {{ position = {h} }}
        [[effects]]
        kind = "weight"
        per_length = [0.0, 0.0, -{w}]
        [seabed]
        z = 0.0
        "#
    );
    Scene::from_toml_str(&text).map_err(|e| e.to_string())
}

/// The planar elastica of the lifted part from the touchdown: `(x, z, θ, κ)`
/// at `σ = a` for lifted length `a` (m) and lift force `f` (N), by `steps`
/// RK4 steps.
fn elastica_end(ei: f64, w: f64, a: f64, f: f64, steps: usize) -> [f64; 4] {
    let rhs = |s: f64, y: [f64; 4]| {
        [
            y[2].cos(),
            y[2].sin(),
            y[3],
            -y[2].cos() * (f - w * (a - s)) / ei,
        ]
    };
    let add =
        |y: [f64; 4], d: [f64; 4], c: f64| -> [f64; 4] { std::array::from_fn(|i| y[i] + c * d[i]) };
    let step = a / steps as f64;
    let mut y = [0.0; 4];
    for k in 0..steps {
        let s = k as f64 * step;
        let k1 = rhs(s, y);
        let k2 = rhs(s + step / 2.0, add(y, k1, step / 2.0));
        let k3 = rhs(s + step / 2.0, add(y, k2, step / 2.0));
        let k4 = rhs(s + step, add(y, k3, step));
        y = std::array::from_fn(|i| {
            y[i] + step / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        });
    }
    y
}

/// `(a, F)` of the lifted elastica with the end at height `h`: Newton on
/// `κ(a) = 0`, `z(a) = h` with a central-difference Jacobian, from the
/// small-deflection closed form.
pub fn shoot(ei: f64, w: f64, h: f64, steps: usize) -> (f64, f64) {
    let end = |a: f64, f: f64| {
        let y = elastica_end(ei, w, a, f, steps);
        [y[3], y[1] - h]
    };
    let mut a = (24.0 * ei * h / w).powf(0.25);
    let mut f = w * a / 2.0;
    for _ in 0..50 {
        let r = end(a, f);
        let (da, df) = (1e-6 * a, 1e-6 * f);
        let (ap, am) = (end(a + da, f), end(a - da, f));
        let (fp, fm) = (end(a, f + df), end(a, f - df));
        let j = [
            [(ap[0] - am[0]) / (2.0 * da), (fp[0] - fm[0]) / (2.0 * df)],
            [(ap[1] - am[1]) / (2.0 * da), (fp[1] - fm[1]) / (2.0 * df)],
        ];
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        let step_a = (r[0] * j[1][1] - r[1] * j[0][1]) / det;
        let step_f = (j[0][0] * r[1] - j[1][0] * r[0]) / det;
        a -= step_a;
        f -= step_f;
        if step_a.abs() < 1e-15 * a && step_f.abs() < 1e-15 * f {
            break;
        }
    }
    (a, f)
}

/// What the rows of one solve share.
struct Solve {
    case: &'static str,
    n: usize,
    ei: f64,
    seconds: f64,
    error: Option<String>,
}

impl Solve {
    fn row(&self, quantity: &'static str, computed: Option<f64>, reference: f64) -> SeabedRow {
        SeabedRow::against(
            self.case,
            (self.n, self.ei),
            quantity,
            computed,
            reference,
            (self.seconds, &self.error),
        )
    }
}

/// One lifted beam per mesh: rows `lift_force` (N) and `touchdown_s` (m).
fn lifted(
    case: &'static str,
    meshes: &[usize],
    (length, ei, w, h): (f64, f64, f64, f64),
    (a, force): (f64, f64),
    rows: &mut Vec<SeabedRow>,
) {
    for &n in meshes {
        let t0 = Instant::now();
        let solved = lifted_scene(length, n, ei, w, h).and_then(|s| {
            s.solve(rodcore::newton::Options::default())
                .map_err(|e| e.to_string())
        });
        let seconds = t0.elapsed().as_secs_f64();
        let (values, error) = match solved {
            Ok(s) => {
                let contact = Summary::of(&s.solution().model, &s.solution().x, &Generated);
                let touchdown = contact.touchdown.last().map_or(f64::NAN, |t| t.0);
                (
                    Some([s.solution().end_values().force[1][2], touchdown]),
                    None,
                )
            }
            Err(e) => (None, Some(e)),
        };
        let solve = Solve {
            case,
            n,
            ei,
            seconds,
            error,
        };
        rows.push(solve.row("lift_force", values.map(|v| v[0]), force));
        rows.push(solve.row("touchdown_s", values.map(|v| v[1]), length - a));
    }
}

/// The sloped seabed's scene: a rod of `length` (m), `EI = ei`, weight `w`
/// (N/m) down, lying on the plane through the origin tilted by `angle` (rad)
/// about Y, its normal `(-sin, 0, cos)`; PL pinned up the slope (its twist
/// held), P0 held along the normal and across only. Shared with
/// `tests/seabed_beam.rs`.
pub fn sloped_text(length: f64, ei: f64, w: f64, angle: f64, elements: usize) -> String {
    let (s, c) = angle.sin_cos();
    let (t, nrm) = ([c, 0.0, s], [-s, 0.0, c]);
    format!(
        r#"
        [rod]
        length = {length}
        elements = {elements}
        [section]
        bending_stiffness = {ei}
        torsional_stiffness = {ei}
        [ends.p0]
        preset = "free"
        position = [0.0, 0.0, 0.0]
        tangent = {t:?}
        axes = [{t:?}, [0.0, 1.0, 0.0], {nrm:?}]
        y = {{ position = 0.0 }}
        z = {{ position = 0.0 }}
        [ends.pl]
        preset = "pinned"
        position = {top:?}
        axes = [{t:?}, [0.0, 1.0, 0.0], {nrm:?}]
        rx = {{ rotation = 0.0 }}
        [[effects]]
        kind = "weight"
        per_length = [0.0, 0.0, -{w}]
        [seabed]
        z = 0.0
        normal = {nrm:?}
        "#,
        top = t.map(|v| v * length)
    )
}

/// The sloped seabed per mesh: rows `pin_along_slope` and `normal_total` (N).
fn sloped(meshes: &[usize], rows: &mut Vec<SeabedRow>) {
    let (length, ei, w) = (10.0f64, 1.0e3, 50.0);
    let (s, c) = 10.0f64.to_radians().sin_cos();
    let (t, nrm) = ([c, 0.0, s], [-s, 0.0, c]);
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    for &n in meshes {
        let text = sloped_text(length, ei, w, 10.0f64.to_radians(), n);
        let t0 = Instant::now();
        let solved = Scene::from_toml_str(&text)
            .map_err(|e| e.to_string())
            .and_then(|s| {
                s.solve(rodcore::newton::Options::default())
                    .map_err(|e| e.to_string())
            });
        let seconds = t0.elapsed().as_secs_f64();
        let (values, error) = match solved {
            Ok(s) => {
                let contact = Summary::of(&s.solution().model, &s.solution().x, &Generated);
                let ends = s.solution().end_values().force;
                let normal = contact.total() + dot(ends[0], nrm) + dot(ends[1], nrm);
                (Some([dot(ends[1], t), normal]), None)
            }
            Err(e) => (None, Some(e)),
        };
        let solve = Solve {
            case: "sloped_seabed",
            n,
            ei,
            seconds,
            error,
        };
        rows.push(solve.row("pin_along_slope", values.map(|v| v[0]), w * length * s));
        rows.push(solve.row("normal_total", values.map(|v| v[1]), w * length * c));
    }
}

/// Every solve of the three cases, two rows each.
pub fn run(quick: bool) -> Vec<SeabedRow> {
    let mut rows = vec![];
    let h = 1e-3;
    lifted(
        "lifted_beam",
        lifted_meshes(quick),
        (2.0, 1.0, 24.0 * h, h),
        (1.0, 12.0 * h),
        &mut rows,
    );
    let (a, f) = shoot(1.0, 1.0, 0.5, 20000);
    lifted(
        "lifted_elastica",
        elastica_meshes(quick),
        (4.0, 1.0, 1.0, 0.5),
        (a, f),
        &mut rows,
    );
    sloped(slope_meshes(quick), &mut rows);
    rows
}

/// The cases' table: one line per solve.
pub fn table(rows: &[SeabedRow]) -> String {
    let mut out = String::from(
        "seabed: rigid floor cases (lifted_beam: h/a = 1e-3 against the small-deflection closed \
         form; lifted_elastica: h/a = 0.26 against a shooting solution of the elastica; \
         sloped_seabed: a 10 deg slope, the pin's along-slope force and the normal forces)\n",
    );
    out.push_str(&format!(
        "{:>16} {:>5} {:>16} {:>14} {:>14} {:>10} {:>9}\n",
        "case", "n", "quantity", "computed", "reference", "rel err", "s"
    ));
    for r in rows {
        let show = r
            .computed
            .map_or("failed".to_string(), |v| format!("{v:.8e}"));
        let err = r
            .relative_error
            .map_or("-".to_string(), |v| format!("{v:.2e}"));
        out.push_str(&format!(
            "{:>16} {:>5} {:>16} {:>14} {:>14.8e} {:>10} {:>9.3}\n",
            r.case, r.n, r.quantity, show, r.reference, err, r.seconds
        ));
    }
    out
}

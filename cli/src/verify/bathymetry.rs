//! The `seabed` study's bathymetry cases (`docs/contact.md`, "Bathymetry"),
//! beside the plane's of [`super::seabed`] and [`super::floor`]:
//!
//! - `grid_slope`: the rod of `sloped_seabed` ([`super::floor::sloped_text`],
//!   10 m, 50 N/m, a 10° slope) on a bathymetry grid that samples the sloped
//!   plane (its lines between the nodes, its extent beyond the rod), against
//!   the plane's own answer, which the bilinear grid reproduces exactly: the
//!   node positions and the nodal contact forces (the largest difference
//!   over the plane's largest magnitude), the laid length and the total
//!   contact force. They agree to rounding.
//! - `valley_cable`: a heavy cable (`w` = 100 N/m, `L` = 32 m, inextensible)
//!   pinned at `x = ±X`, `X` = 15 m, on the flanks of the V-shaped valley
//!   `z = t |x|`, `t = tan a = 0.5`, as a grid `x = (-20, 0, 20)`, against
//!   two independent answers. The balance: the contact forces' vertical
//!   components, the pins' and the weight sum to zero (`vertical_balance`:
//!   the contact and pin forces against `w L`), and the symmetric solution's
//!   flanks push horizontally by equal and opposite amounts
//!   (`flank_horizontal`: the P0 flank's push against minus the PL
//!   flank's). They agree to rounding. The cable limit (`EI -> 0`): on each
//!   frictionless flank the cable lies straight from its pin down to a
//!   touchdown at `x = ±x_t`, where it leaves the flank tangentially (no
//!   bending stiffness, no point force), and between the touchdowns it
//!   hangs as the catenary `z = z0 + A (cosh(x / A) - 1)`, `A = H / w`.
//!   Tangency gives `sinh(x_t / A) = t`, and the length
//!   `L / 2 = A t + (X - x_t) sec a` is then linear in `A`:
//!
//!   ```text
//!   A = (L/2 - X sec a) / (t - sec a asinh t),   x_t = A asinh t,
//!   l_f = (X - x_t) sec a  (each flank's laid length),
//!   ```
//!
//!   so the horizontal tension across the span is `H = w A`, the touchdown
//!   nearest P0 is at `s = l_f`, the laid length is `2 l_f`, and the flanks
//!   carry `2 w l_f cos a` along their normals (`normal_total`: the nodal
//!   contact forces and the pins' components along the flank normals, as
//!   the pins carry their end nodes' share). The rod's answers approach
//!   these as `EI` and the element fall; the touchdown is resolved to a
//!   node.

use super::seabed::SeabedRow;
use rodcore::contact::Summary;
use spanrod::kernels::Generated;
use spanrod::scene::Scene;
use std::time::Instant;

/// The cases of this module, as their rows name them.
pub const CASES: [&str; 2] = ["grid_slope", "valley_cable"];

/// The valley cable's weight per length (N/m).
pub const WEIGHT: f64 = 100.0;
/// The valley cable's length (m).
pub const LENGTH: f64 = 32.0;
/// The pins' `|x|` (m).
pub const HALF_SPAN: f64 = 15.0;
/// The flanks' slope `t = tan a` (`z = t |x|`).
pub const SLOPE: f64 = 0.5;

/// The meshes of `grid_slope`.
pub fn slope_meshes(quick: bool) -> &'static [usize] {
    if quick { &[20] } else { &[20, 80] }
}

/// The valley cable's meshes: odd, so that no node lies on the valley's
/// floor, where the slope jumps.
pub fn valley_meshes(quick: bool) -> &'static [usize] {
    if quick { &[81] } else { &[81, 161, 321] }
}

/// The valley cable's bending stiffnesses (N m²), toward the cable limit.
pub fn valley_stiffnesses(quick: bool) -> &'static [f64] {
    if quick { &[1.0] } else { &[10.0, 1.0] }
}

/// The cable limit on the V: `(A, x_t, l_f)` (m), the catenary's parameter,
/// the touchdowns' `|x|` and each flank's laid length.
pub fn valley_cable_limit() -> (f64, f64, f64) {
    let t = SLOPE;
    let sec = (1.0 + t * t).sqrt();
    let a = (LENGTH / 2.0 - HALF_SPAN * sec) / (t - sec * t.asinh());
    let xt = a * t.asinh();
    (a, xt, (HALF_SPAN - xt) * sec)
}

/// A `[seabed]` table with the grid `z = height(x)` sampled at `xs` and at
/// `ys` (every row the same).
fn grid_table(xs: &[f64], ys: &[f64], height: impl Fn(f64) -> f64) -> String {
    let row: Vec<f64> = xs.iter().map(|&x| height(x)).collect();
    let rows: Vec<Vec<f64>> = ys.iter().map(|_| row.clone()).collect();
    format!("[seabed]\nbathymetry = {{ x = {xs:?}, y = {ys:?}, z = {rows:?} }}\n")
}

/// What one solve gives the rows.
struct Answer {
    positions: Vec<[f64; 3]>,
    nodes: Vec<rodcore::NodeResult>,
    contact: Summary,
    end_forces: [[f64; 3]; 2],
    seconds: f64,
}

fn solve(text: &str) -> Result<Answer, String> {
    let t0 = Instant::now();
    let solved = Scene::from_toml_str(text)
        .map_err(|e| e.to_string())?
        .solve(rodcore::newton::Options::default())
        .map_err(|e| e.to_string())?;
    let seconds = t0.elapsed().as_secs_f64();
    let contact = Summary::of(&solved.solution().model, &solved.solution().x, &Generated);
    Ok(Answer {
        positions: solved.nodes.iter().map(|n| n.r).collect(),
        end_forces: solved.solution().end_values().force,
        nodes: solved.nodes,
        contact,
        seconds,
    })
}

/// The largest difference of `a` from `b` and the largest magnitude of `b`.
fn difference(a: &[f64], b: &[f64]) -> (f64, f64) {
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let diff = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    (diff, scale)
}

/// `grid_slope` per mesh: rows `positions` and `node_forces` (computed: the
/// largest difference from the plane's; reference: the plane's largest
/// magnitude; the error their ratio), `laid_length` (m) and
/// `total_contact_force` (N), the grid's against the plane's.
fn grid_slope(meshes: &[usize], rows: &mut Vec<SeabedRow>) {
    let (length, ei, w, angle) = (10.0, 1.0e3, 50.0, 10.0f64.to_radians());
    for &n in meshes {
        let text = super::floor::sloped_text(length, ei, w, angle, n);
        let at = text.find("[seabed]").expect("a [seabed] table");
        let grid = grid_table(&[-2.0, 3.21, 7.7, 12.0], &[-1.0, 0.5, 1.0], |x| {
            angle.tan() * x
        });
        let plane = solve(&text);
        let grid = solve(&format!("{}{grid}", &text[..at]));
        let (seconds, error) = match (&plane, &grid) {
            (Ok(_), Ok(g)) => (g.seconds, None),
            (Err(e), _) => (0.0, Some(format!("plane: {e}"))),
            (_, Err(e)) => (0.0, Some(format!("grid: {e}"))),
        };
        let both = plane.as_ref().ok().zip(grid.as_ref().ok());
        let flat = |a: &Answer| -> Vec<f64> { a.positions.iter().flatten().copied().collect() };
        let vector =
            |of: &dyn Fn(&Answer) -> Vec<f64>| both.map(|(p, g)| difference(&of(g), &of(p)));
        for (quantity, d) in [
            ("positions", vector(&flat)),
            ("node_forces", vector(&|a| a.contact.node_force.clone())),
            ("per_length", vector(&|a| a.contact.node_per_length.clone())),
        ] {
            rows.push(SeabedRow {
                case: "grid_slope",
                n,
                ei_n_m2: ei,
                quantity,
                computed: d.map(|d| d.0),
                reference: d.map_or(f64::NAN, |d| d.1),
                relative_error: d.map(|d| d.0 / d.1),
                seconds,
                error: error.clone(),
                order: None,
            });
        }
        for (quantity, of) in [
            (
                "laid_length",
                &(|a: &Answer| a.contact.laid_length) as &dyn Fn(&Answer) -> f64,
            ),
            ("total_contact_force", &|a: &Answer| a.contact.total()),
        ] {
            rows.push(SeabedRow::against(
                "grid_slope",
                (n, ei),
                quantity,
                both.map(|(_, g)| of(g)),
                plane.as_ref().map_or(f64::NAN, of),
                (seconds, &error),
            ));
        }
    }
}

/// The valley cable's scene on `n` elements with `EI = ei` (N m²).
pub fn valley_text(n: usize, ei: f64) -> String {
    let valley = grid_table(&[-20.0, 0.0, 20.0], &[-5.0, 5.0], |x| SLOPE * x.abs());
    let z = SLOPE * HALF_SPAN;
    format!(
        r#"
        [rod]
        length = {LENGTH}
        elements = {n}
        [section]
        bending_stiffness = {ei}
        torsional_stiffness = {ei}
        [ends.p0]
        preset = "pinned"
        position = [-{HALF_SPAN}, 0.0, {z}]
        tangent = [1.0, 0.0, 0.0]
        [ends.pl]
        preset = "pinned"
        position = [{HALF_SPAN}, 0.0, {z}]
        tangent = [1.0, 0.0, 0.0]
        [[effects]]
        kind = "weight"
        per_length = [0.0, 0.0, -{WEIGHT}]
        {valley}
        "#
    )
}

/// The valley cable's quantities from a solve, in the order of
/// [`VALLEY_QUANTITIES`], and the PL flank's horizontal push (N), the
/// reference of `flank_horizontal`.
fn valley_values(a: &Answer) -> ([f64; 6], f64) {
    let m = (1.0 + SLOPE * SLOPE).sqrt();
    // Each flank's unit normal, P0's (x < 0) first.
    let flank = [[SLOPE / m, 0.0, 1.0 / m], [-SLOPE / m, 0.0, 1.0 / m]];
    let side = |r: [f64; 3]| usize::from(r[0] > 0.0);
    let (mut vertical, mut horizontal, mut normal) = (0.0, [0.0; 2], 0.0);
    for (p, r) in a.contact.node_force.iter().zip(&a.positions) {
        let n = flank[side(*r)];
        vertical += p * n[2];
        horizontal[side(*r)] += p * n[0];
        normal += p;
    }
    for (f, n) in a.end_forces.iter().zip(flank) {
        vertical += f[2];
        normal += f[0] * n[0] + f[1] * n[1] + f[2] * n[2];
    }
    // The horizontal internal force is constant across the suspended span;
    // read at the node nearest x = 0.
    let mid = a
        .nodes
        .iter()
        .min_by(|p, q| p.r[0].abs().total_cmp(&q.r[0].abs()))
        .expect("nodes");
    (
        [
            vertical,
            horizontal[0],
            mid.force[0].abs(),
            a.contact.touchdown.first().map_or(f64::NAN, |t| t.0),
            a.contact.laid_length,
            normal,
        ],
        horizontal[1],
    )
}

/// The valley cable's rows per solve: its balance, then the cable limit's
/// quantities.
pub const VALLEY_QUANTITIES: [&str; 6] = [
    "vertical_balance",
    "flank_horizontal",
    "span_tension_h",
    "touchdown_s",
    "laid_length",
    "normal_total",
];

/// `valley_cable` per mesh and stiffness: the balance rows against `w L` and
/// minus the PL flank's push, the cable limit's rows against it.
fn valley(meshes: &[usize], stiffnesses: &[f64], rows: &mut Vec<SeabedRow>) {
    let (a, _, lf) = valley_cable_limit();
    let cos = 1.0 / (1.0 + SLOPE * SLOPE).sqrt();
    for &n in meshes {
        for &ei in stiffnesses {
            let solved = solve(&valley_text(n, ei));
            let (values, right, seconds, error) = match &solved {
                Ok(s) => {
                    let (values, right) = valley_values(s);
                    (Some(values), right, s.seconds, None)
                }
                Err(e) => (None, f64::NAN, 0.0, Some(e.clone())),
            };
            let references = [
                WEIGHT * LENGTH,
                -right,
                WEIGHT * a,
                lf,
                2.0 * lf,
                2.0 * WEIGHT * lf * cos,
            ];
            for (k, quantity) in VALLEY_QUANTITIES.into_iter().enumerate() {
                rows.push(SeabedRow::against(
                    "valley_cable",
                    (n, ei),
                    quantity,
                    values.map(|v| v[k]),
                    references[k],
                    (seconds, &error),
                ));
            }
        }
    }
}

/// Every solve of the two cases.
pub fn run(quick: bool) -> Vec<SeabedRow> {
    let mut rows = vec![];
    grid_slope(slope_meshes(quick), &mut rows);
    valley(valley_meshes(quick), valley_stiffnesses(quick), &mut rows);
    rows
}

/// The cases' table: one line per row.
pub fn table(rows: &[SeabedRow]) -> String {
    let (a, xt, lf) = valley_cable_limit();
    let mut out = format!(
        "seabed: bathymetry grid cases (grid_slope: a grid sampling a 10 deg slope against the \
         plane's answer, positions and node_forces the largest difference over the plane's \
         largest magnitude; valley_cable: w = 100 N/m, L = 32 m across z = 0.5 |x|, pins at x = \
         ±15 m, against the balance and the cable limit A = {a:.6} m, x_t = {xt:.6} m, l_f = \
         {lf:.6} m)\n"
    );
    out.push_str(&format!(
        "{:>13} {:>5} {:>9} {:>20} {:>16} {:>16} {:>10} {:>9}\n",
        "case", "n", "EI N m^2", "quantity", "computed", "reference", "rel err", "s"
    ));
    for r in rows {
        let show = r
            .computed
            .map_or("failed".to_string(), |v| format!("{v:.8e}"));
        let err = r
            .relative_error
            .map_or("-".to_string(), |v| format!("{v:.2e}"));
        out.push_str(&format!(
            "{:>13} {:>5} {:>9.0e} {:>20} {:>16} {:>16.8e} {:>10} {:>9.3}\n",
            r.case, r.n, r.ei_n_m2, r.quantity, show, r.reference, err, r.seconds
        ));
    }
    out
}

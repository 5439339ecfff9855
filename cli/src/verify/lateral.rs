//! The `seabed` study's lateral friction cases (`docs/contact.md`,
//! "Friction on the seabed"): a straight pipe lying on the rigid horizontal
//! seabed `z = 0` along +X, its ends held across it (`y = 0`: P0 pinned
//! with its roll held, PL free along X and along the normal), dragged
//! sideways by its two ends, every grounded node slipping, the friction
//! fully mobilised along its whole length. Under its weight `w` (N/m) the
//! seabed pushes `w` per length, the friction is `w (k_a t + k_l m)` per
//! length ([`rodcore::contact::SeabedFriction::per_newton`]), and across
//! the pipe it is a beam pinned at both ends under the uniform load
//! `q = |k_l| w` (N/m): in the small-deflection closed form its midspan
//! deflection is `5 q L⁴ / (384 EI)` against the drag and each end holds
//! `q L / 2` across it.
//!
//! - `lateral_drag`: dragged to the rod's left (`motion = "left"`), lateral
//!   coefficient `mu_l` only, `q = mu_l w`.
//! - `oblique_drag`: dragged at 45 degrees, toward PL and to the left
//!   (`slip = [1, 1]`), the coefficients apart: `(k_a, k_l)` of the
//!   elliptic rule; the axial friction `k_a w L` is held by P0 along X.
//!
//! `L = 10 m`, `EI = 1e8 N m²`, `w = 100 N/m`: `q L³ / EI` is below 1e-4,
//! so the geometric nonlinearity (of order `(δ/L)²`) and, oblique, the
//! axial force's effect on the bending (of order `k_a w L³ / EI`) are below
//! the mesh's error.

use super::seabed::SeabedRow;
use rodcore::contact::{SeabedFriction, Slip, Summary};
use spanrod::kernels::Generated;
use spanrod::scene::Scene;
use std::time::Instant;

/// The pipe's length (m).
pub const LENGTH: f64 = 10.0;
/// Its bending stiffness (N m²).
pub const BENDING: f64 = 1.0e8;
/// Its submerged weight per length (N/m).
pub const WEIGHT: f64 = 100.0;
/// The axial coefficient of `oblique_drag`.
pub const AXIAL: f64 = 0.3;
/// The lateral coefficient of both cases.
pub const LATERAL: f64 = 0.6;

/// The cases' names.
pub const CASES: [&str; 2] = ["lateral_drag", "oblique_drag"];

/// The meshes of the study (even, so that a node is at midspan).
pub fn meshes(quick: bool) -> &'static [usize] {
    if quick { &[40] } else { &[10, 20, 40, 80, 160] }
}

/// The pipe's scene on `elements` elements with the `[seabed]` friction
/// keys `friction` (the two cases': [`case_keys`]).
pub fn scene(elements: usize, friction: &str) -> Result<Scene, String> {
    Scene::from_toml_str(&scene_text(elements, friction)).map_err(|e| e.to_string())
}

/// The text of [`scene`].
pub fn scene_text(elements: usize, friction: &str) -> String {
    format!(
        r#"
        [rod]
        length = {LENGTH}
        elements = {elements}
        [section]
        bending_stiffness = {BENDING:e}
        torsional_stiffness = {BENDING:e}
        [ends.p0]
        preset = "pinned"
        position = [0.0, 0.0, 0.0]
        tangent = [1.0, 0.0, 0.0]
        rx = {{ rotation = 0.0 }}
        [ends.pl]
        preset = "free"
        position = [{LENGTH}, 0.0, 0.0]
        tangent = [1.0, 0.0, 0.0]
        y = {{ position = 0.0 }}
        [[effects]]
        kind = "weight"
        per_length = [0.0, 0.0, -{WEIGHT}]
        [seabed]
        z = 0.0
        {friction}
        "#
    )
}

/// The `[seabed]` friction keys of a case.
pub fn case_keys(case: &str) -> &'static str {
    match case {
        "lateral_drag" => "lateral_friction = 0.6\n        motion = \"left\"",
        _ => "axial_friction = 0.3\n        lateral_friction = 0.6\n        slip = [1.0, 1.0]",
    }
}

/// `(k_a, k_l)` of a case: the friction per newton of contact force along
/// the rod and to its left.
pub fn per_newton(case: &str) -> (f64, f64) {
    let friction = match case {
        "lateral_drag" => SeabedFriction {
            axial: 0.0,
            lateral: LATERAL,
            slip: Slip::LEFT,
        },
        _ => SeabedFriction {
            axial: AXIAL,
            lateral: LATERAL,
            slip: Slip::new(1.0, 1.0).expect("a slip"),
        },
    };
    friction.per_newton()
}

/// The values one solve gives, against the closed form: the midspan
/// deflection across the pipe (m, `y` at `s = L/2`), the force each end
/// holds across it (N, `y`), the total lateral friction (N), the lateral
/// friction per length at midspan (N/m) and the axial force at P0 (N, `x`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drag {
    pub midspan: f64,
    pub end_p0: f64,
    pub end_pl: f64,
    pub total_lateral: f64,
    pub lateral_per_length: f64,
    pub total_axial: f64,
    pub axial_p0: f64,
}

/// Solves one case on `n` elements.
pub fn solve(case: &str, n: usize) -> Result<Drag, String> {
    let solved = scene(n, case_keys(case))?
        .solve(rodcore::newton::Options::default())
        .map_err(|e| e.to_string())?;
    let solution = &solved.solution();
    let contact = Summary::of(&solution.model, &solution.x, &Generated);
    let friction = contact.friction.as_ref().ok_or("no friction")?;
    let lateral = friction.lateral.as_ref().ok_or("no lateral friction")?;
    let ends = solution.end_values().force;
    let mid = solution.model.layout().node_offset(n / 2);
    Ok(Drag {
        midspan: solution.x[mid + 1],
        end_p0: ends[0][1],
        end_pl: ends[1][1],
        total_lateral: contact.total_lateral_friction().unwrap_or(f64::NAN),
        lateral_per_length: lateral.per_length[n / 2],
        total_axial: contact.total_friction().unwrap_or(f64::NAN),
        axial_p0: ends[0][0],
    })
}

/// Every solve of both cases: rows `midspan_deflection` (m, signed: the
/// pipe bows against the drag, toward `-y`), `end_force_p0`, `end_force_pl`
/// (N, `q L / 2` each), `total_lateral_friction` (N, `k_l w L`),
/// `lateral_friction_per_length` (N/m, `k_l w` at midspan) and, oblique,
/// `p0_axial_force` (N, `-k_a w L`: P0 holds the axial friction).
pub fn run(quick: bool) -> Vec<SeabedRow> {
    let mut rows = vec![];
    for case in CASES {
        let (ka, kl) = per_newton(case);
        let q = kl * WEIGHT;
        let (l, ei) = (LENGTH, BENDING);
        for &n in meshes(quick) {
            let t0 = Instant::now();
            let solved = solve(case, n);
            let seconds = t0.elapsed().as_secs_f64();
            let (drag, error) = match solved {
                Ok(d) => (Some(d), None),
                Err(e) => (None, Some(e)),
            };
            let mut row = |quantity, computed: Option<f64>, reference: f64| {
                rows.push(SeabedRow::against(
                    case,
                    (n, ei),
                    quantity,
                    computed,
                    reference,
                    (seconds, &error),
                ));
            };
            row(
                "midspan_deflection",
                drag.map(|d| d.midspan),
                5.0 * q * l.powi(4) / (384.0 * ei),
            );
            row("end_force_p0", drag.map(|d| d.end_p0), -q * l / 2.0);
            row("end_force_pl", drag.map(|d| d.end_pl), -q * l / 2.0);
            row(
                "total_lateral_friction",
                drag.map(|d| d.total_lateral),
                q * l,
            );
            row(
                "lateral_friction_per_length",
                drag.map(|d| d.lateral_per_length),
                q,
            );
            if ka != 0.0 {
                row("p0_axial_force", drag.map(|d| d.axial_p0), -ka * WEIGHT * l);
            }
        }
    }
    rows
}

/// The cases' table: one line per solve and quantity.
pub fn table(rows: &[SeabedRow]) -> String {
    let (ka, kl) = per_newton("oblique_drag");
    let mut out = format!(
        "seabed lateral friction: a straight pipe on the rigid seabed dragged sideways by its ends, \
         friction fully mobilised along its length, against the pinned beam under q = |k_l| w \
         (L = {LENGTH} m, EI = {BENDING:e} N m^2, w = {WEIGHT} N/m; lateral_drag: mu_l = \
         {LATERAL}, motion = \"left\"; oblique_drag: mu_a = {AXIAL}, mu_l = {LATERAL}, slip = \
         [1, 1], (k_a, k_l) = ({ka:.6}, {kl:.6}))\n"
    );
    out.push_str(&format!(
        "{:>14} {:>5} {:>28} {:>16} {:>16} {:>10} {:>9}\n",
        "case", "n", "quantity", "computed", "reference", "rel err", "s"
    ));
    for r in rows.iter().filter(|r| CASES.contains(&r.case)) {
        let show = r
            .computed
            .map_or("failed".to_string(), |v| format!("{v:.8e}"));
        let err = r
            .relative_error
            .map_or("-".to_string(), |v| format!("{v:.2e}"));
        out.push_str(&format!(
            "{:>14} {:>5} {:>28} {:>16} {:>16.8e} {:>10} {:>9.3}\n",
            r.case, r.n, r.quantity, show, r.reference, err, r.seconds
        ));
    }
    out
}

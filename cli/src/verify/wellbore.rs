//! The `wellbore` study of `spanrod verify`: a drill string hanging from the
//! surface through a vertical section into a constant build of 3°/30 m,
//! inside a rigid hole with Coulomb friction fully mobilised tripping in,
//! tripping out and rotating off bottom, against the soft-string
//! torque-and-drag equations of Johancsik, Friesen and Dawson
//! (`spanrod::wellbore::SoftString` on the survey resampled every metre).
//! In the soft-string limit (small EI) the stiff string's hook load and
//! surface torque approach the soft string's; as EI grows the stiff string
//! departs from it (`docs/wellbore.md`, "Stiff string").

use serde::Serialize;
use spanrod::scene::Scene;
use spanrod::wellbore::{BitLoads, Operation, SoftString, Survey};
use std::time::Instant;

/// The survey: vertical to 300 m, then built at 3°/30 m to 90° at 1200 m
/// (measured depth m, inclination and azimuth degrees).
pub const STATIONS: [[f64; 3]; 3] = [[0.0, 0.0, 90.0], [300.0, 0.0, 90.0], [1200.0, 90.0, 90.0]];
/// The string's length (m): the bit at 1100 m measured depth, 80° in the
/// build.
pub const LENGTH: f64 = 1100.0;
/// Buoyed weight per length (N/m).
pub const WEIGHT: f64 = 250.0;
/// Hole and pipe diameters (m).
pub const HOLE: f64 = 0.216;
pub const PIPE: f64 = 0.127;
/// The friction coefficient, axial and lateral.
pub const FRICTION: f64 = 0.25;
/// Torsional stiffness (N m², 5" drill pipe's).
pub const TORSION: f64 = 0.95e6;

/// One quantity of one solve against the soft string.
#[derive(Clone, Debug, Serialize)]
pub struct WellboreRow {
    /// `drill_string_build`.
    pub case: &'static str,
    /// `tripping_in`, `tripping_out` or `rotating`.
    pub motion: &'static str,
    /// Elements.
    pub n: usize,
    /// Bending stiffness (N m²).
    pub ei_n_m2: f64,
    /// `hook_load` (N) or `surface_torque` (N m, rotating only).
    pub quantity: &'static str,
    /// The stiff string's value (`None` when the solve failed).
    pub computed: Option<f64>,
    /// The soft string's.
    pub reference: f64,
    /// `|computed - reference| / reference`.
    pub relative_error: Option<f64>,
    /// Wall time of the solve (s).
    pub seconds: f64,
    /// The solver's error, if it failed.
    pub error: Option<String>,
}

/// The bending stiffnesses (N m²): from the soft-string limit to stiffer
/// than 5" drill pipe (1.23e6).
pub fn stiffnesses(quick: bool) -> &'static [f64] {
    if quick {
        &[1e4, 1.23e6]
    } else {
        &[1e3, 1e4, 1e5, 1.23e6, 1e7]
    }
}

/// The meshes.
pub fn meshes(quick: bool) -> &'static [usize] {
    if quick { &[110] } else { &[55, 110, 220] }
}

/// The motions and the soft string's operation for each.
pub const MOTIONS: [(&str, Operation); 3] = [
    ("tripping_in", Operation::SlackOff),
    ("tripping_out", Operation::PickUp),
    ("rotating", Operation::Rotating),
];

/// The soft string's hook load (N) and surface torque (N m) in `operation`.
pub fn soft_string(operation: Operation) -> Result<(f64, f64), String> {
    // The soft string hangs from the first station to the last: the survey
    // to the bit's depth, on the same build (3°/30 m from 300 m).
    let bit = Survey::from_degrees(&[
        STATIONS[0],
        STATIONS[1],
        [LENGTH, inclination(LENGTH), 90.0],
    ])
    .and_then(|s| s.resampled(1.0))
    .map_err(|e| e.to_string())?;
    let string = SoftString::new(WEIGHT, FRICTION, 0.5 * PIPE).map_err(|e| e.to_string())?;
    let out = string
        .torque_and_drag(&bit, operation, BitLoads::OFF_BOTTOM)
        .map_err(|e| e.to_string())?;
    Ok((out.hook_load(), out.surface_torque()))
}

/// The inclination of the survey at measured depth `md` (degrees): 0 to
/// 300 m, then 3° per 30 m.
fn inclination(md: f64) -> f64 {
    ((md - 300.0) * 0.1).max(0.0)
}

fn scene(ei: f64, n: usize, motion: &str) -> Result<Scene, String> {
    let stations: Vec<String> = STATIONS
        .iter()
        .map(|s| format!("[{}, {}, {}]", s[0], s[1], s[2]))
        .collect();
    let text = format!(
        r#"
        [rod]
        length = {LENGTH}
        elements = {n}
        [section]
        bending_stiffness = {ei}
        torsional_stiffness = {TORSION}
        [ends.p0]
        preset = "clamped"
        position = [0.0, 0.0, 0.0]
        tangent = [0.0, 0.0, -1.0]
        [ends.pl]
        preset = "free"
        [[effects]]
        kind = "weight"
        per_length = [0.0, 0.0, -{WEIGHT}]
        [wellbore]
        stations = [{}]
        hole_diameter = {HOLE}
        pipe_diameter = {PIPE}
        axial_friction = {FRICTION}
        lateral_friction = {FRICTION}
        motion = "{motion}"
        "#,
        stations.join(", ")
    );
    Scene::from_toml_str(&text).map_err(|e| e.to_string())
}

/// Every solve of the study: one row for the hook load, and rotating one
/// more for the surface torque.
pub fn run(quick: bool) -> Vec<WellboreRow> {
    let mut rows = vec![];
    for (motion, operation) in MOTIONS {
        let (hook, torque) = match soft_string(operation) {
            Ok(v) => v,
            Err(e) => {
                rows.push(WellboreRow {
                    case: "drill_string_build",
                    motion,
                    n: 0,
                    ei_n_m2: 0.0,
                    quantity: "hook_load",
                    computed: None,
                    reference: f64::NAN,
                    relative_error: None,
                    seconds: 0.0,
                    error: Some(format!("the soft string: {e}")),
                });
                continue;
            }
        };
        for &n in meshes(quick) {
            for &ei in stiffnesses(quick) {
                let t0 = Instant::now();
                let solved = scene(ei, n, motion).and_then(|s| {
                    s.solve(rodcore::newton::Options::default())
                        .map_err(|e| e.to_string())
                });
                let seconds = t0.elapsed().as_secs_f64();
                let (values, error) = match solved {
                    Ok(s) => match s.wellbore {
                        Some(w) => (Some([w.hook_load, w.surface_torque]), None),
                        None => (None, Some("no wellbore in the solution".to_string())),
                    },
                    Err(e) => (None, Some(e)),
                };
                let mut quantities = vec![("hook_load", hook)];
                if motion == "rotating" {
                    quantities.push(("surface_torque", torque));
                }
                for (k, (quantity, reference)) in quantities.into_iter().enumerate() {
                    let computed = values.map(|v| v[k]);
                    rows.push(WellboreRow {
                        case: "drill_string_build",
                        motion,
                        n,
                        ei_n_m2: ei,
                        quantity,
                        computed,
                        reference,
                        relative_error: computed.map(|c| ((c - reference) / reference).abs()),
                        seconds,
                        error: error.clone(),
                    });
                }
            }
        }
    }
    rows
}

/// The study's table: one line per quantity of each solve.
pub fn table(rows: &[WellboreRow]) -> String {
    let mut out = String::from(
        "wellbore: drill string in a 3 deg/30 m build (vertical to 300 m, L = 1100 m, w = 250 N/m, \
         hole 0.216 m, pipe 0.127 m, mu = 0.25) against the Johancsik soft string\n",
    );
    out.push_str(&format!(
        "{:>13} {:>5} {:>9} {:>15} {:>14} {:>14} {:>10} {:>9}\n",
        "motion", "n", "EI N m^2", "quantity", "computed", "soft string", "rel err", "s"
    ));
    for r in rows {
        let show = r
            .computed
            .map_or("failed".to_string(), |v| format!("{v:.6e}"));
        let err = r
            .relative_error
            .map_or("-".to_string(), |v| format!("{v:.2e}"));
        out.push_str(&format!(
            "{:>13} {:>5} {:>9.2e} {:>15} {:>14} {:>14.6e} {:>10} {:>9.3}\n",
            r.motion, r.n, r.ei_n_m2, r.quantity, show, r.reference, err, r.seconds
        ));
        if let Some(e) = &r.error {
            out.push_str(&format!("{:>13} {}\n", "", e.replace('\n', " ")));
        }
    }
    out
}

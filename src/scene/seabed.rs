//! The `[seabed]` table: a plane or bathymetry grid under the
//! rod, rigid or of linear soil (`docs/scene.md`, `docs/contact.md`).

use super::SceneError;
use super::read::{Table, kind, number};
use rodcore::contact::{Bathymetry, Seabed, Slip, Surface};
use rodcore::scheme::Scheme;

/// An end lies on the seabed, for the admissibility of the end conditions,
/// when its reference position is within this fraction of the rod's length
/// of the plane (the tolerance of `rodcore::contact::Summary`'s nodes on the
/// plane): typed on it, not placed near it.
pub const RESTING: f64 = 1e-9;

/// Keys of `[seabed]`.
pub const KEYS: [&str; 10] = [
    "z",
    "normal",
    "stiffness",
    "bathymetry",
    "axial_friction",
    "lateral_friction",
    "motion",
    "slip",
    "touchdown",
    "touchdown_tolerance",
];

/// Keys of `[seabed.bathymetry]`.
pub const GRID_KEYS: [&str; 3] = ["x", "y", "z"];

/// The plane of a `[seabed]` table: `z` (m, inertial Z up, required) the
/// height where it meets the Z axis, `normal` (optional, default
/// `[0, 0, 1]`) its upward normal, `stiffness` (optional, N/m²) the linear
/// soil's normal stiffness, absent for the rigid plane. A seabed is the
/// midpoint scheme's only. A table with a `bathymetry` grid is not a plane:
/// it is refused here, and [`read_surface`] reads it.
pub fn read(t: &Table, scheme: Scheme) -> Result<Seabed, SceneError> {
    match read_surface(t, scheme)? {
        Surface::Plane(plane) => Ok(plane),
        _ => Err(SceneError::new(
            t.path("bathymetry"),
            "a bathymetry grid is not a plane (read the table with seabed::read_surface)",
        )),
    }
}

/// The seabed of a `[seabed]` table, a plane ([`read`]'s keys) or, with
/// `bathymetry = { x = [...], y = [...], z = [[...], ...] }`, a grid of
/// heights bilinear between its nodes: `x`, `y` (m) at least 2 finite,
/// strictly increasing coordinates each, `z` (m) one row per `y`, each
/// with one height per `x` (`z[j][i]` at `(x[i], y[j])`). The grid is given
/// instead of `z` and `normal`, never with them; `stiffness` applies to
/// either. `axial_friction` and `lateral_friction` (1, not negative,
/// default 0) with `motion` (`"toward_pl"`, `"toward_p0"`, `"left"` or
/// `"right"`) or `slip` (`[along, left]`, the slip direction in the rod's
/// frame), one of them required with a positive coefficient, are Coulomb
/// friction fully mobilised along that slip of the grounded line
/// ([`Seabed::with_anisotropic_friction`]), on the plane, rigid or of soil,
/// and on the rigid grid ([`Bathymetry::with_anisotropic_friction`]; a soil
/// grid with friction is refused on `stiffness`); a positive coefficient
/// needs a slip with a component along its direction.
pub fn read_surface(t: &Table, scheme: Scheme) -> Result<Surface, SceneError> {
    t.allow(&KEYS)?;
    let friction = read_friction(t)?;
    let grid = t.table("bathymetry")?;
    if grid.is_some() {
        for key in ["z", "normal"] {
            if t.has(key) {
                return Err(SceneError::new(
                    t.path(key),
                    "a seabed is a plane (z, normal) or a bathymetry grid, not both: give \
                     bathymetry = { x, y, z } alone, its heights in its own z",
                ));
            }
        }
    }
    // The plane's keys are read before the scheme is checked, its values
    // checked after (the order of the errors a plane's table gives).
    let given = match &grid {
        Some(g) => Given::Grid(g),
        None => Given::Plane(
            t.required("z", "m")?,
            t.array::<3>("normal")?.unwrap_or([0.0, 0.0, 1.0]),
        ),
    };
    let stiffness = t.real("stiffness")?;
    if scheme != Scheme::Midpoint {
        return Err(SceneError::new(
            "seabed",
            format!(
                "a seabed needs rod.scheme = \"midpoint\" (the contact rows are the midpoint \
                 element's); rod.scheme is \"{}\"",
                scheme.name()
            ),
        ));
    }
    let mut surface = match given {
        Given::Grid(g) => Surface::Grid(read_grid(g)?),
        Given::Plane(z, normal) => Surface::Plane(Seabed::plane(z, normal).map_err(|e| {
            let key = match e.field {
                "z" => "z",
                _ => "normal",
            };
            SceneError::new(t.path(key), format!("{:?} {}", e.value, e.rule))
        })?),
    };
    if let Some(Friction {
        axial,
        lateral,
        slip,
    }) = friction
    {
        let named = |e: rodcore::contact::SeabedError| {
            let key = match e.field {
                "lateral friction" => t.path("lateral_friction"),
                "slip" => t.path("slip"),
                _ => t.path("axial_friction"),
            };
            SceneError::new(key, format!("{:?} {}", e.value, e.rule))
        };
        surface = match surface {
            Surface::Plane(p) => p
                .with_anisotropic_friction(axial, lateral, slip)
                .map(Surface::Plane)
                .map_err(named)?,
            Surface::Grid(g) => g
                .with_anisotropic_friction(axial, lateral, slip)
                .map(Surface::Grid)
                .map_err(named)?,
            // `read_surface` reads no hole (`[wellbore]` does).
            hole @ Surface::Hole(_) => hole,
        };
    }
    let Some(k) = stiffness else {
        return Ok(surface);
    };
    let soil = match surface {
        Surface::Plane(p) => p.with_stiffness(k).map(Surface::Plane),
        Surface::Grid(g) => g.with_stiffness(k).map(Surface::Grid),
        // `read_surface` reads no hole (`[wellbore]` does).
        hole @ Surface::Hole(_) => Ok(hole),
    };
    soil.map_err(|e| SceneError::new(t.path("stiffness"), format!("{:?} {}", e.value, e.rule)))
}

/// The friction keys of a `[seabed]` table, read.
struct Friction {
    axial: f64,
    lateral: f64,
    slip: Slip,
}

/// The friction keys of a `[seabed]` table: `None` where the plane is
/// frictionless (no coefficient, or zero ones without a slip). The slip is
/// `motion` (a name of [`Slip::NAMED`]) or `slip` (`[along, left]`, any
/// length, not both zero), never both; a positive coefficient needs one.
fn read_friction(t: &Table) -> Result<Option<Friction>, SceneError> {
    let axial = t.non_negative("axial_friction", "1")?.unwrap_or(0.0);
    let lateral = t.non_negative("lateral_friction", "1")?.unwrap_or(0.0);
    let names = || {
        Slip::NAMED
            .iter()
            .map(|(n, _)| format!("\"{n}\""))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let named = match t.string("motion")? {
        None => None,
        Some(name) => Some(
            Slip::NAMED
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, s)| *s)
                .ok_or_else(|| {
                    SceneError::new(
                        t.path("motion"),
                        format!(
                            "\"{name}\" is not a seabed motion (expected one of {}: \
                             \"toward_pl\", the grounded line slides along the rod toward PL, \
                             the end at s = L; \"toward_p0\" the opposite; \"left\", it is \
                             dragged across the rod toward n × t, its left seen from above \
                             looking toward increasing s; \"right\" the opposite)",
                            names()
                        ),
                    )
                })?,
        ),
    };
    let given =
        match t.array::<2>("slip")? {
            None => None,
            Some(_) if named.is_some() => {
                return Err(SceneError::new(
                    t.path("slip"),
                    "a seabed slip is motion (a name) or slip (its direction [along, left]), not \
                 both: remove one",
                ));
            }
            Some([a, l]) => Some(Slip::new(a, l).map_err(|e| {
                SceneError::new(t.path("slip"), format!("{:?} {}", e.value, e.rule))
            })?),
        };
    match named.or(given) {
        Some(slip) => Ok(Some(Friction {
            axial,
            lateral,
            slip,
        })),
        None if axial > 0.0 || lateral > 0.0 => {
            let (key, mu) = if axial > 0.0 {
                ("axial_friction", axial)
            } else {
                ("lateral_friction", lateral)
            };
            Err(SceneError::new(
                t.path(key),
                format!(
                    "{mu} needs motion ({}) or slip ([along, left]): fully mobilised friction \
                     acts against a stated slip",
                    names()
                ),
            ))
        }
        None => Ok(None),
    }
}

/// The touchdown keys of a `[seabed]` table: `touchdown` (`"node"`, the
/// default: the touchdown resolved to a node of the mesh, or `"resolved"`:
/// a node moved onto it after the solve, `rodcore::contact::resolve_touchdown`)
/// and `touchdown_tolerance` (1, a fraction of the element length in
/// `(0, 0.5)`, default `rodcore::contact::TOUCHDOWN_TOLERANCE`; with
/// `"resolved"` only). `"resolved"` needs the rigid seabed (no
/// `stiffness`: soil has no touchdown point to put a node at).
pub fn read_touchdown(t: &Table) -> Result<Option<rodcore::contact::TouchdownOptions>, SceneError> {
    let resolved = match t.string("touchdown")? {
        None | Some("node") => false,
        Some("resolved") => true,
        Some(other) => {
            return Err(SceneError::new(
                t.path("touchdown"),
                format!(
                    "\"{other}\" is not a touchdown (expected \"node\": resolved to a node of \
                     the mesh, or \"resolved\": a node moved onto it after the solve)"
                ),
            ));
        }
    };
    let tolerance = t.real("touchdown_tolerance")?;
    if !resolved {
        return match tolerance {
            Some(v) => Err(SceneError::new(
                t.path("touchdown_tolerance"),
                format!("{v} needs touchdown = \"resolved\" (a node resolves nothing to settle)"),
            )),
            None => Ok(None),
        };
    }
    if t.has("stiffness") {
        return Err(SceneError::new(
            t.path("touchdown"),
            "\"resolved\" with stiffness: a soil seabed has no touchdown point to put a node at \
             (remove stiffness or touchdown)",
        ));
    }
    let options = rodcore::contact::TouchdownOptions::default();
    match tolerance {
        None => Ok(Some(options)),
        Some(v) => options.with_tolerance(v).map(Some).map_err(|_| {
            SceneError::new(
                t.path("touchdown_tolerance"),
                format!("{v}: a fraction of the element length in (0, 0.5)"),
            )
        }),
    }
}

/// What a `[seabed]` table gives: a plane's height and normal, or a grid.
enum Given<'g, 'a> {
    Plane(f64, [f64; 3]),
    Grid(&'g Table<'a>),
}

/// `[seabed.bathymetry]`: the grid, every rule broken named by its key.
fn read_grid(g: &Table) -> Result<Bathymetry, SceneError> {
    g.allow(&GRID_KEYS)?;
    let axis = |key: &str| -> Result<Vec<f64>, SceneError> {
        let v = g.value(key).ok_or_else(|| {
            SceneError::new(
                g.path(key),
                "required: the grid's coordinates (m), at least 2, strictly increasing",
            )
        })?;
        numbers(&g.path(key), v)
    };
    let (x, y) = (axis("x")?, axis("y")?);
    let key = g.path("z");
    let rows = match g.value("z") {
        None => {
            return Err(SceneError::new(
                key,
                "required: the heights (m), one row per y coordinate, each with one height per x \
                 coordinate",
            ));
        }
        Some(toml::Value::Array(rows)) => rows,
        Some(other) => {
            return Err(SceneError::new(
                key,
                format!(
                    "expected an array of rows of heights, found {}",
                    kind(other)
                ),
            ));
        }
    };
    let z = rows
        .iter()
        .enumerate()
        .map(|(j, row)| numbers(&format!("{key}.{j}"), row))
        .collect::<Result<Vec<_>, _>>()?;
    Bathymetry::new(x.clone(), y.clone(), z.clone()).map_err(|e| match e.field {
        "x" | "y" => SceneError::new(g.path(e.field), format!("{:?}: {}", e.value, e.rule)),
        "z" => SceneError::new(
            key.clone(),
            format!(
                "{} rows for {} y coordinates: needs one row per y coordinate",
                z.len(),
                y.len()
            ),
        ),
        _ => {
            // The first row that breaks the rule, by its index.
            let j = z.iter().position(|r| r.len() != x.len()).unwrap_or(0);
            SceneError::new(
                format!("{key}.{j}"),
                format!(
                    "{} heights for {} x coordinates: every row of z needs one height per x \
                     coordinate",
                    z[j].len(),
                    x.len()
                ),
            )
        }
    })
}

/// An array of numbers (integers accepted, each finite), items named
/// `key.i`.
fn numbers(key: &str, v: &toml::Value) -> Result<Vec<f64>, SceneError> {
    let toml::Value::Array(items) = v else {
        return Err(SceneError::new(
            key,
            format!("expected an array of numbers, found {}", kind(v)),
        ));
    };
    items
        .iter()
        .enumerate()
        .map(|(i, item)| number(&format!("{key}.{i}"), item))
        .collect()
}

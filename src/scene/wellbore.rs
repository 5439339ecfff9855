//! The `[wellbore]` table: the rod inside a rigid, frictionless hole along a
//! directional survey (`docs/scene.md`, `docs/contact.md`, "Wellbore").

use super::SceneError;
use super::read::{Table, kind, number};
use crate::wellbore::{Nev, StationField, Survey, SurveyError};
use rodcore::contact::{Motion, Wellbore};
use rodcore::scheme::Scheme;

/// Keys of `[wellbore]`.
pub const KEYS: [&str; 7] = [
    "stations",
    "hole_diameter",
    "pipe_diameter",
    "top",
    "axial_friction",
    "lateral_friction",
    "motion",
];

/// The motions `motion` names.
const MOTIONS: [Motion; 3] = [Motion::TrippingIn, Motion::TrippingOut, Motion::Rotating];

/// The hole of a `[wellbore]` table: `stations` (required) the survey,
/// each `[measured depth (m), inclination (degrees), azimuth (degrees)]` as
/// drilling engineers write them (inclination from the downward vertical in
/// `[0, 180]`, azimuth clockwise from north seen from above; north is `+y`,
/// east `+x`, down `-z`), at least 2, measured depth strictly increasing;
/// `hole_diameter` and `pipe_diameter` (m, required, the hole wider than
/// the pipe); `top` (m, optional, default `[0, 0, 0]`) the first station's
/// position on the inertial axes; `axial_friction` and `lateral_friction`
/// (optional, default 0, finite and not negative) the Coulomb coefficients,
/// fully mobilised along `motion` (`"tripping_in"`, `"tripping_out"` or
/// `"rotating"`, required where a coefficient is positive). The path between
/// stations is minimum curvature's arc. A wellbore is the midpoint scheme's
/// only.
pub fn read(t: &Table, scheme: Scheme) -> Result<Wellbore, SceneError> {
    t.allow(&KEYS)?;
    let key = t.path("stations");
    let rows = match t.value("stations") {
        None => {
            return Err(SceneError::new(
                key,
                "required: the survey, [[measured depth (m), inclination (deg), azimuth (deg)], \
                 ...], at least 2 stations",
            ));
        }
        Some(toml::Value::Array(rows)) => rows,
        Some(other) => {
            return Err(SceneError::new(
                key,
                format!("expected an array of stations, found {}", kind(other)),
            ));
        }
    };
    let mut stations = Vec::with_capacity(rows.len());
    for (i, row) in rows.iter().enumerate() {
        let name = format!("{key}.{i}");
        let toml::Value::Array(items) = row else {
            return Err(SceneError::new(
                name,
                format!(
                    "expected [measured depth (m), inclination (deg), azimuth (deg)], found {}",
                    kind(row)
                ),
            ));
        };
        if items.len() != 3 {
            return Err(SceneError::new(
                name,
                format!(
                    "{} numbers given: a station is [measured depth (m), inclination (deg), \
                     azimuth (deg)]",
                    items.len()
                ),
            ));
        }
        let mut station = [0.0; 3];
        for (k, item) in items.iter().enumerate() {
            station[k] = number(&format!("{name}.{k}"), item)?;
        }
        stations.push(station);
    }
    let hole = t.required_positive("hole_diameter", "m")?;
    let pipe = t.required_positive("pipe_diameter", "m")?;
    let top = t.array::<3>("top")?.unwrap_or([0.0; 3]);
    let axial = t.non_negative("axial_friction", "1")?.unwrap_or(0.0);
    let lateral = t.non_negative("lateral_friction", "1")?.unwrap_or(0.0);
    let motion =
        match t.string("motion")? {
            None => None,
            Some(name) => Some(MOTIONS.into_iter().find(|m| m.name() == name).ok_or_else(
                || {
                    SceneError::new(
                        t.path("motion"),
                        format!(
                            "\"{name}\" is not a motion (expected \"tripping_in\", \
                             \"tripping_out\" or \"rotating\")"
                        ),
                    )
                },
            )?),
        };
    if motion.is_none() && (axial > 0.0 || lateral > 0.0) {
        let key = if axial > 0.0 {
            "axial_friction"
        } else {
            "lateral_friction"
        };
        let value = if axial > 0.0 { axial } else { lateral };
        return Err(SceneError::new(
            t.path(key),
            format!(
                "{value} needs motion (\"tripping_in\", \"tripping_out\" or \"rotating\"): \
                 fully mobilised friction acts against a stated slip"
            ),
        ));
    }
    if scheme != Scheme::Midpoint {
        return Err(SceneError::new(
            "wellbore",
            format!(
                "a wellbore needs rod.scheme = \"midpoint\" (the contact rows are the midpoint \
                 element's); rod.scheme is \"{}\"",
                scheme.name()
            ),
        ));
    }
    let tie_in = Nev::new(top[1], top[0], -top[2]);
    let survey = Survey::from_degrees_with_tie_in(&stations, tie_in).map_err(|e| match e {
        SurveyError::Station { index, field, .. } => {
            let k = match field {
                StationField::MeasuredDepth => 0,
                StationField::Inclination => 1,
                StationField::Azimuth => 2,
            };
            SceneError::new(format!("{key}.{index}.{k}"), e.to_string())
        }
        SurveyError::TieIn { .. } => SceneError::new(t.path("top"), e.to_string()),
        other => SceneError::new(key.clone(), other.to_string()),
    })?;
    let hole = survey.hole(hole, pipe).map_err(|e| {
        let field = match e.field {
            "pipe diameter" => "pipe_diameter",
            "hole diameter" => "hole_diameter",
            _ => "stations",
        };
        SceneError::new(t.path(field), format!("{:?} {}", e.value, e.rule))
    })?;
    match motion {
        None => Ok(hole),
        Some(m) => hole.with_friction(axial, lateral, m).map_err(|e| {
            SceneError::new(
                t.path("axial_friction"),
                format!("{:?} {}", e.value, e.rule),
            )
        }),
    }
}

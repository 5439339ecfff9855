//! The `[wellbore]` table: the rod inside a rigid, frictionless hole along a
//! directional survey (`docs/scene.md`, `docs/contact.md`, "Wellbore").

use super::SceneError;
use super::read::{Table, kind, number};
use crate::wellbore::{Nev, StationField, Survey, SurveyError};
use rodcore::contact::Wellbore;
use rodcore::scheme::Scheme;

/// Keys of `[wellbore]`.
pub const KEYS: [&str; 4] = ["stations", "hole_diameter", "pipe_diameter", "top"];

/// The hole of a `[wellbore]` table: `stations` (required) the survey,
/// each `[measured depth (m), inclination (degrees), azimuth (degrees)]` as
/// drilling engineers write them (inclination from the downward vertical in
/// `[0, 180]`, azimuth clockwise from north seen from above; north is `+y`,
/// east `+x`, down `-z`), at least 2, measured depth strictly increasing;
/// `hole_diameter` and `pipe_diameter` (m, required, the hole wider than
/// the pipe); `top` (m, optional, default `[0, 0, 0]`) the first station's
/// position on the inertial axes. The path between stations is minimum
/// curvature's arc. A wellbore is the midpoint scheme's only.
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
    survey.hole(hole, pipe).map_err(|e| {
        let field = match e.field {
            "pipe diameter" => "pipe_diameter",
            "hole diameter" => "hole_diameter",
            _ => "stations",
        };
        SceneError::new(t.path(field), format!("{:?} {}", e.value, e.rule))
    })
}

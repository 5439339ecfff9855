//! The `[seabed]` table: a rigid, frictionless plane under the rod
//! (`docs/scene.md`, `docs/contact.md`).

use super::SceneError;
use super::read::Table;
use rodcore::contact::Seabed;
use rodcore::scheme::Scheme;

/// Keys of `[seabed]`.
pub const KEYS: [&str; 2] = ["z", "normal"];

/// The plane of a `[seabed]` table: `z` (m, inertial Z up, required) the
/// height where it meets the Z axis, `normal` (optional, default
/// `[0, 0, 1]`) its upward normal. A seabed is the midpoint scheme's only.
pub fn read(t: &Table, scheme: Scheme) -> Result<Seabed, SceneError> {
    t.allow(&KEYS)?;
    let z = t.required("z", "m")?;
    let normal = t.array::<3>("normal")?.unwrap_or([0.0, 0.0, 1.0]);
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
    Seabed::plane(z, normal).map_err(|e| {
        let key = if e.field == "z" { "z" } else { "normal" };
        SceneError::new(t.path(key), format!("{:?} {}", e.value, e.rule))
    })
}

//! Dotted key paths into a scene (`ends.p0.position.0`, `effects.1.direction`):
//! how `spanrod sweep` overrides one number of a scene.

use super::error::{SceneError, show};
use super::read::kind;
use toml::Value;

/// Sets the number at `path` in `scene` to `v`. Tables and arrays on the way
/// must exist; the last key may be new in an existing table (a default being
/// overridden). An integer entry stays an integer when `v` is integral, and a
/// new key gets an integer when `v` is integral: the scene's readers accept
/// integers wherever they want reals, so only integer keys
/// (`solver.max_iterations`, `rod.elements`) can tell the difference.
pub fn set(scene: &mut Value, path: &str, v: f64) -> Result<(), SceneError> {
    let parts: Vec<&str> = path.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(SceneError::new(
            path,
            "not a key path (expected dotted names and indices, e.g. ends.p0.position.0)",
        ));
    }
    let mut here = scene;
    let mut walked = String::new();
    for (i, part) in parts.iter().enumerate() {
        let last = i + 1 == parts.len();
        if !walked.is_empty() {
            walked.push('.');
        }
        walked.push_str(part);
        here = match here {
            Value::Table(t) => {
                if last && !t.contains_key(*part) {
                    t.insert((*part).to_string(), number(v));
                    return Ok(());
                }
                t.get_mut(*part)
                    .ok_or_else(|| SceneError::new(walked.clone(), "no such key in the scene"))?
            }
            Value::Array(items) => {
                let len = items.len();
                let index: usize = part.parse().map_err(|_| {
                    SceneError::new(
                        walked.clone(),
                        format!("\"{part}\" is not an index into an array of {len}"),
                    )
                })?;
                items.get_mut(index).ok_or_else(|| {
                    SceneError::new(
                        walked.clone(),
                        format!("index {index} is out of range (the array has {len} entries)"),
                    )
                })?
            }
            other => {
                return Err(SceneError::new(
                    walked.clone(),
                    format!("cannot index into {}", kind(other)),
                ));
            }
        };
    }
    match here {
        Value::Integer(_) => *here = number(v),
        Value::Float(_) => *here = Value::Float(v),
        other => {
            return Err(SceneError::new(
                path,
                format!(
                    "holds {}, not a number; cannot set it to {}",
                    kind(other),
                    show(v)
                ),
            ));
        }
    }
    Ok(())
}

/// The key path of every number in `scene`, in document order: the keys
/// [`set`] can change without adding one, so every key a sweep can vary in
/// this scene short of a default it omits.
pub fn numbers(scene: &Value) -> Vec<String> {
    fn walk(v: &Value, path: &str, out: &mut Vec<String>) {
        let join = |k: &str| {
            if path.is_empty() {
                k.to_string()
            } else {
                format!("{path}.{k}")
            }
        };
        match v {
            Value::Integer(_) | Value::Float(_) => out.push(path.to_string()),
            Value::Table(t) => t.iter().for_each(|(k, v)| walk(v, &join(k), out)),
            Value::Array(items) => items
                .iter()
                .enumerate()
                .for_each(|(i, v)| walk(v, &join(&i.to_string()), out)),
            Value::String(_) | Value::Boolean(_) | Value::Datetime(_) => {}
        }
    }
    let mut out = vec![];
    walk(scene, "", &mut out);
    out
}

/// `v` as an integer when it is one (and exactly representable as `i64`),
/// else as a float.
fn number(v: f64) -> Value {
    if v == v.trunc() && v.abs() < 9e15 {
        Value::Integer(v as i64)
    } else {
        Value::Float(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sets_nested_numbers() {
        let mut v: Value = toml::from_str(
            "[ends.p0]\nposition = [0, 0, 1.5]\n[[effects]]\nkind = \"weight\"\n[[effects]]\nkind = \"hydro\"\n",
        )
        .unwrap();
        set(&mut v, "ends.p0.position.0", 2.5).unwrap();
        set(&mut v, "effects.1.direction", 30.0).unwrap();
        assert_eq!(v["ends"]["p0"]["position"][0].as_float(), Some(2.5));
        // A new key with an integral value is an integer (read as a number).
        assert_eq!(v["effects"][1]["direction"].as_integer(), Some(30));
        let e = set(&mut v, "effects.5.direction", 1.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "effects.5: index 5 is out of range (the array has 2 entries)"
        );
        // A key the scene omits: an integral value becomes an integer (so
        // an integer key such as `solver.max_iterations` can be swept), any
        // other a float.
        set(&mut v, "ends.p0.iterations", 7.0).unwrap();
        set(&mut v, "ends.p0.ratio", 0.5).unwrap();
        assert_eq!(v["ends"]["p0"]["iterations"].as_integer(), Some(7));
        assert_eq!(v["ends"]["p0"]["ratio"].as_float(), Some(0.5));
        assert_eq!(
            numbers(&v),
            [
                "effects.1.direction",
                "ends.p0.iterations",
                "ends.p0.position.0",
                "ends.p0.position.1",
                "ends.p0.position.2",
                "ends.p0.ratio",
            ]
        );
        let e = set(&mut v, "effects.0.kind", 1.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "effects.0.kind: holds a string, not a number; cannot set it to 1"
        );
    }
}

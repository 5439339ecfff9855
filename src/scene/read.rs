//! A checked walk over a `toml::Value`: every read knows its dotted key path, so
//! a wrong type, a bad value or an unknown key is reported where it is.

use super::error::{SceneError, show};
use toml::Value;

/// A table of the scene and its key path.
pub struct Table<'a> {
    /// Dotted key path of the table (`""` for the file itself).
    pub key: String,
    /// The table's entries.
    pub table: &'a toml::Table,
}

/// "a string", "an integer", ...: what the user wrote, for messages.
pub fn kind(v: &Value) -> &'static str {
    match v {
        Value::String(_) => "a string",
        Value::Integer(_) => "an integer",
        Value::Float(_) => "a float",
        Value::Boolean(_) => "a boolean",
        Value::Datetime(_) => "a date-time",
        Value::Array(_) => "an array",
        Value::Table(_) => "a table",
    }
}

/// A number: integers are accepted wherever reals are.
pub fn number(key: &str, v: &Value) -> Result<f64, SceneError> {
    let x = match v {
        Value::Float(x) => *x,
        Value::Integer(i) => *i as f64,
        other => {
            return Err(SceneError::new(
                key,
                format!("expected a number, found {}", kind(other)),
            ));
        }
    };
    if !x.is_finite() {
        return Err(SceneError::new(
            key,
            format!("{x} is not finite; every number must be finite"),
        ));
    }
    Ok(x)
}

impl<'a> Table<'a> {
    /// The file's top-level table, with the empty key path.
    pub fn root(table: &'a toml::Table) -> Table<'a> {
        Table {
            key: String::new(),
            table,
        }
    }

    /// The dotted path of `k` in this table.
    pub fn path(&self, k: &str) -> String {
        if self.key.is_empty() {
            k.to_string()
        } else {
            format!("{}.{k}", self.key)
        }
    }

    /// Refuses keys outside `allowed`, naming the first unknown one.
    pub fn allow(&self, allowed: &[&str]) -> Result<(), SceneError> {
        for k in self.table.keys() {
            if !allowed.contains(&k.as_str()) {
                return Err(SceneError::new(
                    self.path(k),
                    format!("unknown key (expected one of {})", allowed.join(", ")),
                ));
            }
        }
        Ok(())
    }

    /// Whether the table has key `k`.
    pub fn has(&self, k: &str) -> bool {
        self.table.contains_key(k)
    }

    /// The raw value of `k`, unchecked.
    pub fn value(&self, k: &str) -> Option<&'a Value> {
        self.table.get(k)
    }

    /// The number at `k` (an integer is accepted), finite; `None` when absent.
    pub fn real(&self, k: &str) -> Result<Option<f64>, SceneError> {
        self.table
            .get(k)
            .map(|v| number(&self.path(k), v))
            .transpose()
    }

    /// The number at `k`, an error naming `unit` when absent.
    pub fn required(&self, k: &str, unit: &str) -> Result<f64, SceneError> {
        self.real(k)?.ok_or_else(|| {
            SceneError::new(
                self.path(k),
                format!("missing (a number, {unit}, is required)"),
            )
        })
    }

    /// A number that must be positive, in `unit`.
    pub fn positive(&self, k: &str, unit: &str) -> Result<Option<f64>, SceneError> {
        match self.real(k)? {
            Some(x) if x <= 0.0 => Err(SceneError::new(
                self.path(k),
                format!("{} must be positive ({unit})", show(x)),
            )),
            other => Ok(other),
        }
    }

    /// A positive number at `k`, an error naming `unit` when absent.
    pub fn required_positive(&self, k: &str, unit: &str) -> Result<f64, SceneError> {
        self.positive(k, unit)?.ok_or_else(|| {
            SceneError::new(
                self.path(k),
                format!("missing (a positive number, {unit}, is required)"),
            )
        })
    }

    /// A number that must not be negative.
    pub fn non_negative(&self, k: &str, unit: &str) -> Result<Option<f64>, SceneError> {
        match self.real(k)? {
            Some(x) if x < 0.0 => Err(SceneError::new(
                self.path(k),
                format!("{} must not be negative ({unit})", show(x)),
            )),
            other => Ok(other),
        }
    }

    /// The integer at `k` (a float is refused); `None` when absent.
    pub fn integer(&self, k: &str) -> Result<Option<i64>, SceneError> {
        match self.table.get(k) {
            None => Ok(None),
            Some(Value::Integer(i)) => Ok(Some(*i)),
            Some(other) => Err(SceneError::new(
                self.path(k),
                format!("expected an integer, found {}", kind(other)),
            )),
        }
    }

    /// The string at `k`; `None` when absent.
    pub fn string(&self, k: &str) -> Result<Option<&'a str>, SceneError> {
        match self.table.get(k) {
            None => Ok(None),
            Some(Value::String(s)) => Ok(Some(s.as_str())),
            Some(other) => Err(SceneError::new(
                self.path(k),
                format!("expected a string, found {}", kind(other)),
            )),
        }
    }

    /// A fixed-length array of numbers.
    pub fn array<const N: usize>(&self, k: &str) -> Result<Option<[f64; N]>, SceneError> {
        let Some(v) = self.table.get(k) else {
            return Ok(None);
        };
        let key = self.path(k);
        let Value::Array(items) = v else {
            return Err(SceneError::new(
                key,
                format!("expected an array of {N} numbers, found {}", kind(v)),
            ));
        };
        if items.len() != N {
            return Err(SceneError::new(
                key,
                format!("expected {N} numbers, found {}", items.len()),
            ));
        }
        let mut out = [0.0; N];
        for (i, item) in items.iter().enumerate() {
            out[i] = number(&format!("{key}.{i}"), item)?;
        }
        Ok(Some(out))
    }

    /// The sub-table at `k`, with its key path; `None` when absent.
    pub fn table(&self, k: &str) -> Result<Option<Table<'a>>, SceneError> {
        match self.table.get(k) {
            None => Ok(None),
            Some(Value::Table(t)) => Ok(Some(Table {
                key: self.path(k),
                table: t,
            })),
            Some(other) => Err(SceneError::new(
                self.path(k),
                format!("expected a table, found {}", kind(other)),
            )),
        }
    }

    /// An array of tables (`[[effects]]`), each named `key.i`.
    pub fn tables(&self, k: &str) -> Result<Vec<Table<'a>>, SceneError> {
        match self.table.get(k) {
            None => Ok(vec![]),
            Some(Value::Array(items)) => items
                .iter()
                .enumerate()
                .map(|(i, v)| match v {
                    Value::Table(t) => Ok(Table {
                        key: format!("{}.{i}", self.path(k)),
                        table: t,
                    }),
                    other => Err(SceneError::new(
                        format!("{}.{i}", self.path(k)),
                        format!("expected a table, found {}", kind(other)),
                    )),
                })
                .collect(),
            Some(other) => Err(SceneError::new(
                self.path(k),
                format!("expected an array of tables, found {}", kind(other)),
            )),
        }
    }
}

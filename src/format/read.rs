//! Reading typed fields out of a [`Json`] tree, with messages that name the
//! field (`goal.position[1]: expected a number, got a string`). The one set
//! of rules every entry point applies.

use super::json::Json;
use super::FormatError;
use crate::numeric::Short;

/// Largest integer an `f64` (and so a JavaScript number) holds exactly.
pub const MAX_SAFE_INTEGER: f64 = 9_007_199_254_740_991.0;

/// `path.key`, or `key` at the top.
pub(super) fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

pub(super) fn field_error(path: &str, message: impl Into<String>) -> FormatError {
    FormatError::Field {
        field: if path.is_empty() {
            "request".into()
        } else {
            path.into()
        },
        message: message.into(),
    }
}

/// An object being read: its members and where it is.
pub(super) struct Object<'a> {
    pub path: String,
    members: &'a [(String, Json)],
}

impl<'a> Object<'a> {
    /// `value` as an object.
    pub fn of(value: &'a Json, path: &str) -> Result<Self, FormatError> {
        match value {
            Json::Object(members) => Ok(Self {
                path: path.to_string(),
                members,
            }),
            other => Err(field_error(
                path,
                format!("expected an object, got {}", other.kind()),
            )),
        }
    }

    /// Refuses a member this object does not have, naming it and listing
    /// the ones it has.
    pub fn only(&self, allowed: &[&str]) -> Result<(), FormatError> {
        for (key, _) in self.members {
            if !allowed.contains(&key.as_str()) {
                return Err(field_error(
                    &self.path,
                    format!(
                        "unknown field {key:?}, expected one of {}",
                        allowed.join(", ")
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The members, in order.
    pub fn members(&self) -> &'a [(String, Json)] {
        self.members
    }

    /// The member `key`; `null` counts as absent.
    pub fn get(&self, key: &str) -> Option<&'a Json> {
        self.members
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v)
            .filter(|v| !matches!(v, Json::Null))
    }

    /// The member `key`, which must be there.
    pub fn required(&self, key: &str) -> Result<&'a Json, FormatError> {
        self.get(key)
            .ok_or_else(|| field_error(&self.path(key), "missing field"))
    }

    /// The path of member `key`.
    pub fn path(&self, key: &str) -> String {
        join(&self.path, key)
    }
}

/// A number (any finite `f64`; JSON has no others).
pub(super) fn number(value: &Json, path: &str) -> Result<f64, FormatError> {
    value
        .as_f64()
        .ok_or_else(|| field_error(path, format!("expected a number, got {}", value.kind())))
}

/// An array of exactly `N` numbers.
pub(super) fn numbers<const N: usize>(value: &Json, path: &str) -> Result<[f64; N], FormatError> {
    let items = match value {
        Json::Array(items) => items,
        other => {
            return Err(field_error(
                path,
                format!("expected an array of {N} numbers, got {}", other.kind()),
            ))
        }
    };
    if items.len() != N {
        return Err(field_error(
            path,
            format!(
                "expected an array of {N} numbers, got {} element{}",
                items.len(),
                if items.len() == 1 { "" } else { "s" }
            ),
        ));
    }
    let mut out = [0.0; N];
    for (i, (x, item)) in out.iter_mut().zip(items).enumerate() {
        *x = number(item, &format!("{path}[{i}]"))?;
    }
    Ok(out)
}

/// An array of at most `max` numbers.
pub(super) fn number_list(value: &Json, path: &str, max: usize) -> Result<Vec<f64>, FormatError> {
    let items = match value {
        Json::Array(items) => items,
        other => {
            return Err(field_error(
                path,
                format!("expected an array of numbers, got {}", other.kind()),
            ))
        }
    };
    if items.len() > max {
        return Err(field_error(
            path,
            format!("at most {max} numbers, got {}", items.len()),
        ));
    }
    items
        .iter()
        .enumerate()
        .map(|(i, item)| number(item, &format!("{path}[{i}]")))
        .collect()
}

/// A whole number in `[0, MAX_SAFE_INTEGER]` (`7.0` is 7): JSON does not
/// distinguish `7` from `7.0`, and JavaScript cannot.
pub(super) fn whole(value: &Json, path: &str) -> Result<u64, FormatError> {
    let x = number(value, path).map_err(|_| {
        field_error(
            path,
            format!("expected a whole number, got {}", describe(value)),
        )
    })?;
    if x.fract() != 0.0 || !(0.0..=MAX_SAFE_INTEGER).contains(&x) {
        return Err(field_error(
            path,
            format!("expected a whole number in [0, 2^53 - 1], got {}", Short(x)),
        ));
    }
    Ok(x as u64)
}

/// A string.
pub(super) fn string<'a>(value: &'a Json, path: &str) -> Result<&'a str, FormatError> {
    match value {
        Json::String(s) => Ok(s),
        other => Err(field_error(
            path,
            format!("expected a string, got {}", other.kind()),
        )),
    }
}

/// One of a closed set of names.
pub(super) fn choice<T: Copy>(
    value: &Json,
    path: &str,
    names: &[(&str, T)],
) -> Result<T, FormatError> {
    let list = || {
        let quoted: Vec<String> = names.iter().map(|(n, _)| format!("{n:?}")).collect();
        quoted.join(", ")
    };
    let s = string(value, path).map_err(|_| {
        field_error(
            path,
            format!("must be one of {}, got {}", list(), describe(value)),
        )
    })?;
    names
        .iter()
        .find(|(n, _)| *n == s)
        .map(|&(_, t)| t)
        .ok_or_else(|| field_error(path, format!("must be one of {}, got {s:?}", list())))
}

/// A value for a message: numbers and short strings as they are, the rest
/// by kind.
pub(super) fn describe(value: &Json) -> String {
    match value {
        Json::Number(n) => n
            .as_f64()
            .map_or_else(|| n.to_string(), |x| Short(x).to_string()),
        Json::String(s) if s.chars().count() <= 40 => format!("{s:?}"),
        Json::Bool(b) => b.to_string(),
        other => other.kind().to_string(),
    }
}

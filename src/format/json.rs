//! JSON as plateball reads it: a small tree with stated limits, built from
//! text by serde_json or, at the wasm boundary, from a JavaScript value, so
//! that every entry point applies the same rules with the same messages.
//!
//! The limits bound every walk over untrusted input (nothing recurses
//! deeper than [`MAX_NESTING`], nothing holds more than [`MAX_VALUES`]
//! values): a hostile line gets an error line, not an exhausted stack.

use super::FormatError;
use std::collections::HashSet;

/// Longest accepted record (a line, or a whole pretty-printed document),
/// in bytes of UTF-8.
pub const MAX_RECORD_BYTES: usize = 1 << 20;
/// Deepest accepted nesting of arrays and objects.
pub const MAX_NESTING: usize = 64;
/// Most values (numbers, strings, … and containers) in one record: about
/// twenty times what the largest valid request holds.
pub const MAX_VALUES: usize = 1 << 16;
/// Most elements of one array or members of one object.
pub const MAX_ENTRIES: usize = 4096;

/// A JSON value. Objects keep their members in order; a key appears once.
#[derive(Debug, Clone, PartialEq)]
pub enum Json {
    /// `null`.
    Null,
    /// `true` or `false`.
    Bool(bool),
    /// A number, as serde_json holds it (integers stay exact).
    Number(serde_json::Number),
    /// A string.
    String(String),
    /// An array.
    Array(Vec<Json>),
    /// An object.
    Object(Vec<(String, Json)>),
}

impl Json {
    /// What kind of value this is, for messages: `a number`, `an object`, ….
    pub fn kind(&self) -> &'static str {
        match self {
            Json::Null => "null",
            Json::Bool(_) => "a boolean",
            Json::Number(_) => "a number",
            Json::String(_) => "a string",
            Json::Array(_) => "an array",
            Json::Object(_) => "an object",
        }
    }

    /// The number as `f64`, if this is a number.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Json::Number(n) => n.as_f64(),
            _ => None,
        }
    }

    /// The member `key` of an object.
    pub fn get(&self, key: &str) -> Option<&Json> {
        match self {
            Json::Object(members) => members.iter().find(|(k, _)| k == key).map(|(_, v)| v),
            _ => None,
        }
    }

    /// Nesting depth: 0 for a scalar, 1 for `[]` or `[1]`, ….
    pub fn depth(&self) -> usize {
        // Explicit stack: the depth of untrusted trees is what is measured.
        let mut deepest = 0;
        let mut stack = vec![(self, 0usize)];
        while let Some((v, d)) = stack.pop() {
            match v {
                Json::Array(items) => {
                    deepest = deepest.max(d + 1);
                    stack.extend(items.iter().map(|x| (x, d + 1)));
                }
                Json::Object(members) => {
                    deepest = deepest.max(d + 1);
                    stack.extend(members.iter().map(|(_, x)| (x, d + 1)));
                }
                _ => {}
            }
        }
        deepest
    }

    /// The length in bytes of this value as serde_json writes it (compact,
    /// floats in its shortest round-trip form), computed without writing
    /// it. Recurses once per level: call it on trees of bounded depth.
    pub fn written_len(&self) -> usize {
        match self {
            Json::Null => 4,
            Json::Bool(b) => {
                if *b {
                    4
                } else {
                    5
                }
            }
            Json::Number(n) => number_len(n),
            Json::String(s) => string_len(s),
            Json::Array(items) => {
                2 + items.len().saturating_sub(1)
                    + items.iter().map(Json::written_len).sum::<usize>()
            }
            Json::Object(members) => {
                2 + members.len().saturating_sub(1)
                    + members
                        .iter()
                        .map(|(k, v)| string_len(k) + 1 + v.written_len())
                        .sum::<usize>()
            }
        }
    }
}

/// Bytes of a JSON string literal as serde_json escapes it.
fn string_len(s: &str) -> usize {
    2 + s
        .bytes()
        .map(|b| match b {
            b'"' | b'\\' | b'\n' | b'\r' | b'\t' | 0x08 | 0x0c => 2,
            0..=0x1f => 6,
            _ => 1,
        })
        .sum::<usize>()
}

/// Bytes of a number as serde_json writes it: integers in full; floats with
/// their shortest round-trip digits `d` (count `n`) and decimal exponent
/// `e`, positional for `e` in `[-5, 15]` (`7.0`, `0.00012`), else
/// `d.ddde±x` (zmij's layout).
fn number_len(n: &serde_json::Number) -> usize {
    let digits = |mut k: u64| {
        let mut d = 1;
        while k >= 10 {
            k /= 10;
            d += 1;
        }
        d
    };
    if let Some(k) = n.as_u64() {
        return digits(k);
    }
    if let Some(k) = n.as_i64() {
        return 1 + digits(k.unsigned_abs());
    }
    let x = n.as_f64().unwrap_or(0.0);
    let text = format!("{:e}", x.abs());
    let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
    let digits = mantissa.bytes().filter(u8::is_ascii_digit).count();
    let e: i32 = exponent.parse().unwrap_or(0);
    let sign = usize::from(x.is_sign_negative());
    let body = if (-5..=15).contains(&e) {
        if digits as i32 - 1 <= e {
            e as usize + 3
        } else if e >= 0 {
            digits + 1
        } else {
            (1 - e) as usize + digits
        }
    } else {
        let exp_digits = e.unsigned_abs().to_string().len();
        digits + usize::from(digits > 1) + 2 + exp_digits
    };
    sign + body
}

impl serde::Serialize for Json {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::{SerializeMap, SerializeSeq};
        match self {
            Json::Null => s.serialize_unit(),
            Json::Bool(b) => s.serialize_bool(*b),
            Json::Number(n) => n.serialize(s),
            Json::String(x) => s.serialize_str(x),
            Json::Array(items) => {
                let mut seq = s.serialize_seq(Some(items.len()))?;
                for item in items {
                    seq.serialize_element(item)?;
                }
                seq.end()
            }
            Json::Object(members) => {
                // In the order read: an id comes back as it was given.
                let mut map = s.serialize_map(Some(members.len()))?;
                for (k, v) in members {
                    map.serialize_entry(k, v)?;
                }
                map.end()
            }
        }
    }
}

impl From<serde_json::Value> for Json {
    fn from(v: serde_json::Value) -> Self {
        use serde_json::Value;
        match v {
            Value::Null => Json::Null,
            Value::Bool(b) => Json::Bool(b),
            Value::Number(n) => Json::Number(n),
            Value::String(s) => Json::String(s),
            Value::Array(items) => Json::Array(items.into_iter().map(Json::from).collect()),
            Value::Object(map) => {
                Json::Object(map.into_iter().map(|(k, v)| (k, v.into())).collect())
            }
        }
    }
}

/// Parses one record. Errors: not UTF-8 JSON, trailing text, a key twice in
/// an object, nesting deeper than [`MAX_NESTING`], more than [`MAX_VALUES`]
/// values or [`MAX_ENTRIES`] entries, a record longer than
/// [`MAX_RECORD_BYTES`], a number out of the `f64` range.
pub fn parse(text: &str) -> Result<Json, FormatError> {
    if text.len() > MAX_RECORD_BYTES {
        return Err(too_long());
    }
    let mut de = serde_json::Deserializer::from_str(text);
    let mut budget = Budget::default();
    let value = serde::de::DeserializeSeed::deserialize(Seed(&mut budget), &mut de)
        .and_then(|v| de.end().map(|_| v));
    match value {
        Ok(v) => {
            if v.depth() > MAX_NESTING {
                return Err(too_deep());
            }
            Ok(v)
        }
        Err(e) => Err(match budget.broken.take() {
            Some(limit) => limit,
            // serde_json's own recursion limit (128) is past ours.
            None if e.to_string().starts_with("recursion limit exceeded") => too_deep(),
            None => FormatError::Syntax(e.to_string()),
        }),
    }
}

/// Whether `text` ends inside a JSON value (so that a first line that
/// ends this way starts a multi-line document).
pub fn is_incomplete(text: &str) -> bool {
    serde_json::from_str::<serde::de::IgnoredAny>(text).is_err_and(|e| e.is_eof())
}

pub(super) fn too_long() -> FormatError {
    FormatError::Limit(format!(
        "record: longer than 1 MiB ({MAX_RECORD_BYTES} bytes)"
    ))
}

pub(super) fn too_deep() -> FormatError {
    FormatError::Limit(format!("record: nested deeper than {MAX_NESTING} levels"))
}

pub(super) fn too_many_values() -> FormatError {
    FormatError::Limit(format!("record: more than {MAX_VALUES} values"))
}

pub(super) fn too_many_entries() -> FormatError {
    FormatError::Limit(format!(
        "record: an array or object with more than {MAX_ENTRIES} entries"
    ))
}

/// Counts values while a tree is built; the first limit broken is kept so
/// that the error names it rather than serde's wrapping message.
#[derive(Default)]
struct Budget {
    values: usize,
    broken: Option<FormatError>,
}

impl Budget {
    fn take<E: serde::de::Error>(&mut self) -> Result<(), E> {
        self.values += 1;
        if self.values > MAX_VALUES {
            self.broken.get_or_insert_with(too_many_values);
            return Err(E::custom("limit"));
        }
        Ok(())
    }

    fn entries<E: serde::de::Error>(&mut self, n: usize) -> Result<(), E> {
        if n > MAX_ENTRIES {
            self.broken.get_or_insert_with(too_many_entries);
            return Err(E::custom("limit"));
        }
        Ok(())
    }
}

struct Seed<'b>(&'b mut Budget);

impl<'de> serde::de::DeserializeSeed<'de> for Seed<'_> {
    type Value = Json;
    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<Json, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> serde::de::Visitor<'de> for Seed<'_> {
    type Value = Json;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a JSON value")
    }

    fn visit_unit<E: serde::de::Error>(self) -> Result<Json, E> {
        self.0.take()?;
        Ok(Json::Null)
    }
    fn visit_bool<E: serde::de::Error>(self, b: bool) -> Result<Json, E> {
        self.0.take()?;
        Ok(Json::Bool(b))
    }
    fn visit_u64<E: serde::de::Error>(self, n: u64) -> Result<Json, E> {
        self.0.take()?;
        Ok(Json::Number(n.into()))
    }
    fn visit_i64<E: serde::de::Error>(self, n: i64) -> Result<Json, E> {
        self.0.take()?;
        Ok(Json::Number(n.into()))
    }
    fn visit_f64<E: serde::de::Error>(self, x: f64) -> Result<Json, E> {
        self.0.take()?;
        // serde_json reports numbers beyond the f64 range itself.
        serde_json::Number::from_f64(x)
            .map(Json::Number)
            .ok_or_else(|| E::custom("number out of range"))
    }
    fn visit_str<E: serde::de::Error>(self, s: &str) -> Result<Json, E> {
        self.0.take()?;
        Ok(Json::String(s.to_owned()))
    }
    fn visit_string<E: serde::de::Error>(self, s: String) -> Result<Json, E> {
        self.0.take()?;
        Ok(Json::String(s))
    }
    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Json, A::Error> {
        self.0.take()?;
        let mut items = Vec::new();
        while let Some(v) = seq.next_element_seed(Seed(self.0))? {
            items.push(v);
            self.0.entries(items.len())?;
        }
        Ok(Json::Array(items))
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Json, A::Error> {
        self.0.take()?;
        let mut members: Vec<(String, Json)> = Vec::new();
        let mut seen = HashSet::new();
        while let Some(key) = map.next_key::<String>()? {
            if !seen.insert(key.clone()) {
                return Err(serde::de::Error::custom(format!("duplicate key {key:?}")));
            }
            let value = map.next_value_seed(Seed(self.0))?;
            members.push((key, value));
            self.0.entries(members.len())?;
        }
        Ok(Json::Object(members))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duplicate_keys_are_an_error() {
        let e = parse(r#"{"a":1,"b":2,"a":3}"#).unwrap_err().to_string();
        assert!(e.contains("duplicate key \"a\""), "{e}");
    }

    #[test]
    fn nesting_and_size_limits() {
        let deep = |n: usize| format!("{}{}", "[".repeat(n), "]".repeat(n));
        assert!(parse(&deep(MAX_NESTING)).is_ok());
        for n in [MAX_NESTING + 1, 200, 20_000] {
            let e = parse(&deep(n)).unwrap_err().to_string();
            assert!(e.contains("nested deeper than 64"), "{n}: {e}");
        }
        let long = format!("[{}0]", "0,".repeat(MAX_ENTRIES));
        assert!(parse(&long)
            .unwrap_err()
            .to_string()
            .contains("more than 4096 entries"));
        let big = format!("\"{}\"", "x".repeat(MAX_RECORD_BYTES));
        assert!(parse(&big)
            .unwrap_err()
            .to_string()
            .contains("longer than 1 MiB"));
    }

    #[test]
    fn numbers_strings_and_surrogates() {
        assert!(parse("1e400")
            .unwrap_err()
            .to_string()
            .contains("out of range"));
        assert!(parse(r#""\ud800""#).is_err(), "a lone surrogate");
        assert_eq!(
            parse(r#""\ud83d\ude00""#).unwrap(),
            Json::String("😀".into())
        );
        let big = parse("18446744073709551615").unwrap();
        assert_eq!(serde_json::to_string(&big).unwrap(), "18446744073709551615");
        assert!(parse("[1] 2").is_err(), "trailing text");
    }

    #[test]
    fn written_lengths_match_serde_json() {
        let texts = [
            r#"{"a":[1,-2,3.5,1e21,1e-7,0.000123,123456789012345678,-0.0,7.0,1e16,1.5e300,5e-324]}"#,
            r#"["tab\there","q\"uote","back\\slash","ctl\u0001","😀","é",null,true,false,{}]"#,
            r#"[0.1,0.25,100.0,1e15,123.456,1.7976931348623157e308,2.2250738585072014e-308,9007199254740993]"#,
        ];
        for text in texts {
            let v = parse(text).unwrap();
            assert_eq!(
                v.written_len(),
                serde_json::to_string(&v).unwrap().len(),
                "{text}"
            );
        }
        // Members keep their order.
        let v = parse(r#"{"b":1,"a":2}"#).unwrap();
        assert_eq!(serde_json::to_string(&v).unwrap(), r#"{"b":1,"a":2}"#);
    }

    #[test]
    fn incomplete_first_lines_are_recognised() {
        assert!(is_incomplete("{"));
        assert!(is_incomplete("  {\"start\": {"));
        assert!(!is_incomplete("{}"));
        assert!(!is_incomplete("{]"));
    }
}

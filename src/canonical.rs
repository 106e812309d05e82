//! Canonical JSON and content keys.
//!
//! Every artifact is addressed by a [`Key`]: the blake3 hash of the canonical encoding of the
//! work that produced it (stage, algorithm version, fully resolved parameters, input keys).
//! The encoding is written here rather than taken from `serde_json::to_string` because
//! serde_json's map order depends on a cargo feature (`preserve_order`) that any dependency
//! could switch on through feature unification; keys must never change for such a reason.

use std::fmt;
use std::str::FromStr;

use serde_json::Value;

/// Errors from canonical encoding and key parsing.
#[derive(Debug, thiserror::Error)]
pub enum CanonicalError {
    #[error("value at `{path}` is not finite ({value}); keys need finite numbers")]
    NonFinite { path: String, value: f64 },
    #[error("`{text}` is not an artifact key: expected 64 lowercase hexadecimal characters")]
    BadKey { text: String },
}

/// A 256-bit content key, shown as 64 lowercase hex characters.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Key([u8; 32]);

impl Key {
    /// The key of a canonical preimage.
    pub fn of_value(preimage: &Value) -> Result<Key, CanonicalError> {
        Ok(Key::of_bytes(canonical_json(preimage)?.as_bytes()))
    }

    /// blake3 of raw bytes (artifact contents, external input files).
    pub fn of_bytes(bytes: &[u8]) -> Key {
        Key(*blake3::hash(bytes).as_bytes())
    }

    pub fn from_hash(hash: blake3::Hash) -> Key {
        Key(*hash.as_bytes())
    }

    pub fn hex(&self) -> String {
        blake3::Hash::from_bytes(self.0).to_hex().to_string()
    }

    /// The first `n` hex characters: short, stable ids for humans (simulation ids, shard dirs).
    pub fn short(&self, n: usize) -> String {
        let mut hex = self.hex();
        hex.truncate(n);
        hex
    }

    /// The first eight bytes as an integer: used to derive per-task RNG seeds.
    pub fn prefix_u64(&self) -> u64 {
        let mut head = [0u8; 8];
        head.copy_from_slice(&self.0[..8]);
        u64::from_le_bytes(head)
    }
}

impl fmt::Display for Key {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.hex())
    }
}

impl fmt::Debug for Key {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Key({})", self.short(16))
    }
}

impl FromStr for Key {
    type Err = CanonicalError;

    /// Strict: exactly 64 lowercase hex digits, so that a key read from a user, a record or an
    /// archive can never carry a path separator or `..` into a file name.
    fn from_str(text: &str) -> Result<Key, CanonicalError> {
        let bad = || CanonicalError::BadKey { text: text.chars().take(80).collect() };
        if text.len() != 64 || !text.bytes().all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b)) {
            return Err(bad());
        }
        blake3::Hash::from_hex(text).map(Key::from_hash).map_err(|_| bad())
    }
}

impl serde::Serialize for Key {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(&self.hex())
    }
}

impl<'de> serde::Deserialize<'de> for Key {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Key, D::Error> {
        let text = String::deserialize(deserializer)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}

/// Canonical JSON: object keys sorted by their UTF-8 bytes, no whitespace, integers as integers,
/// floats in Rust's shortest round-trip form (`ryu`, via serde_json) with `-0.0` folded to `0.0`.
/// The same value always gives the same bytes, on any host.
pub fn canonical_json(value: &Value) -> Result<String, CanonicalError> {
    let mut out = String::with_capacity(256);
    write_value(value, &mut String::new(), &mut out)?;
    Ok(out)
}

fn write_value(value: &Value, path: &mut String, out: &mut String) -> Result<(), CanonicalError> {
    match value {
        Value::Null | Value::Bool(_) | Value::String(_) => {
            out.push_str(&serde_json::to_string(value).expect("scalars always serialise"));
        }
        Value::Number(number) => {
            if let Some(float) = number.as_f64().filter(|_| number.is_f64()) {
                if !float.is_finite() {
                    return Err(CanonicalError::NonFinite { path: path.clone(), value: float });
                }
                let folded = if float == 0.0 { 0.0 } else { float };
                out.push_str(&serde_json::to_string(&folded).expect("finite floats serialise"));
            } else {
                out.push_str(&number.to_string());
            }
        }
        Value::Array(items) => {
            out.push('[');
            for (index, item) in items.iter().enumerate() {
                if index > 0 {
                    out.push(',');
                }
                let restore = path.len();
                path.push_str(&format!("[{index}]"));
                write_value(item, path, out)?;
                path.truncate(restore);
            }
            out.push(']');
        }
        Value::Object(map) => {
            let mut entries: Vec<(&String, &Value)> = map.iter().collect();
            entries.sort_by(|a, b| a.0.as_bytes().cmp(b.0.as_bytes()));
            out.push('{');
            for (index, (name, item)) in entries.into_iter().enumerate() {
                if index > 0 {
                    out.push(',');
                }
                out.push_str(&serde_json::to_string(name).expect("strings always serialise"));
                out.push(':');
                let restore = path.len();
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(name);
                write_value(item, path, out)?;
                path.truncate(restore);
            }
            out.push('}');
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn keys_are_sorted_and_whitespace_free() {
        let value = json!({"b": 1, "a": {"z": [1.5, 2], "c": "x"}});
        assert_eq!(canonical_json(&value).unwrap(), r#"{"a":{"c":"x","z":[1.5,2]},"b":1}"#);
    }

    #[test]
    fn floats_have_one_spelling() {
        assert_eq!(canonical_json(&json!(0.1)).unwrap(), "0.1");
        assert_eq!(canonical_json(&json!(200.0)).unwrap(), "200.0");
        assert_eq!(canonical_json(&json!(-0.0)).unwrap(), "0.0");
        assert_eq!(canonical_json(&json!(1e-7)).unwrap(), "1e-7");
        assert_ne!(canonical_json(&json!(200)).unwrap(), canonical_json(&json!(200.0)).unwrap());
    }

    #[test]
    fn key_is_blake3_of_the_canonical_bytes() {
        let value = json!({"stage": "simulate", "version": 1});
        let expected = blake3::hash(br#"{"stage":"simulate","version":1}"#);
        assert_eq!(Key::of_value(&value).unwrap().hex(), expected.to_hex().to_string());
    }

    #[test]
    fn key_parsing_refuses_anything_but_hex() {
        let good = Key::of_bytes(b"x").hex();
        assert_eq!(good.parse::<Key>().unwrap().hex(), good);
        for bad in ["../etc/passwd", "", &good.to_uppercase(), &format!("{good}0"), &good[..63], &format!("/{}", &good[1..])] {
            assert!(bad.parse::<Key>().is_err(), "accepted {bad:?}");
        }
    }
}

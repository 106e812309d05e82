//! Where each key of a YAML document sits (`file:line:column`), so that a validation error can
//! point at the value it is about.

use std::collections::HashMap;
use std::fmt;

use serde::Deserialize;
use serde_saphyr::Spanned;

use super::ConfigError;

/// Where a key sits in the file; "(default)" for keys the file does not set.
pub(super) struct SourceMap {
    pub(super) file: String,
    pub(super) positions: HashMap<String, (u64, u64)>,
}

impl SourceMap {
    pub(super) fn locate(&self, key: &str) -> String {
        // A derived key (`adhesion[0][1]` from `sweep.j_bo`) may not appear itself: fall back
        // to the nearest enclosing key that does.
        let mut probe = key;
        loop {
            if let Some((line, column)) = self.positions.get(probe) {
                return format!("{line}:{column}");
            }
            match probe.rfind(['.', '[']) {
                Some(cut) => probe = &probe[..cut],
                None => return "(default)".into(),
            }
        }
    }

    pub(super) fn invalid(&self, key: impl Into<String>, value: impl fmt::Display, allowed: impl Into<String>) -> ConfigError {
        let key = key.into();
        ConfigError::Invalid { file: self.file.clone(), location: self.locate(&key), key, value: value.to_string(), allowed: allowed.into() }
    }
}

/// A YAML document as a tree of positions only: used to point validation errors at the value.
pub(super) enum Node {
    Scalar,
    Seq(Vec<Spanned<Node>>),
    Map(Vec<(Spanned<String>, Spanned<Node>)>),
}

impl<'de> Deserialize<'de> for Node {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Node, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = Node;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("any YAML value")
            }
            fn visit_bool<E>(self, _: bool) -> Result<Node, E> {
                Ok(Node::Scalar)
            }
            fn visit_i64<E>(self, _: i64) -> Result<Node, E> {
                Ok(Node::Scalar)
            }
            fn visit_u64<E>(self, _: u64) -> Result<Node, E> {
                Ok(Node::Scalar)
            }
            fn visit_f64<E>(self, _: f64) -> Result<Node, E> {
                Ok(Node::Scalar)
            }
            fn visit_str<E>(self, _: &str) -> Result<Node, E> {
                Ok(Node::Scalar)
            }
            fn visit_unit<E>(self) -> Result<Node, E> {
                Ok(Node::Scalar)
            }
            fn visit_none<E>(self) -> Result<Node, E> {
                Ok(Node::Scalar)
            }
            fn visit_some<D: serde::Deserializer<'de>>(self, d: D) -> Result<Node, D::Error> {
                Node::deserialize(d)
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Node, A::Error> {
                let mut items = Vec::new();
                while let Some(item) = seq.next_element()? {
                    items.push(item);
                }
                Ok(Node::Seq(items))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Node, A::Error> {
                let mut entries = Vec::new();
                while let Some(entry) = map.next_entry()? {
                    entries.push(entry);
                }
                Ok(Node::Map(entries))
            }
        }
        deserializer.deserialize_any(Visitor)
    }
}

pub(super) fn collect_positions(node: &Spanned<Node>, path: &str, out: &mut HashMap<String, (u64, u64)>) {
    out.insert(path.to_string(), (node.referenced.line(), node.referenced.column()));
    match &node.value {
        Node::Scalar => {}
        Node::Seq(items) => {
            for (index, item) in items.iter().enumerate() {
                collect_positions(item, &format!("{path}[{index}]"), out);
            }
        }
        Node::Map(entries) => {
            for (name, value) in entries {
                let child = if path.is_empty() { name.value.clone() } else { format!("{path}.{}", name.value) };
                collect_positions(value, &child, out);
                // Point at the value where there is one on the key's line, else at the key.
                if value.referenced.line() != name.referenced.line() {
                    out.insert(child, (name.referenced.line(), name.referenced.column()));
                }
            }
        }
    }
}

//! How the YAML parser's own errors read to a user: in the terms of `pipeline.yaml`, with no
//! parser advice ("set DuplicateKeyPolicy in Options") and no debug output ("Nodes { … }").

use std::borrow::Cow;

use serde_saphyr::{Error, MessageFormatter, UserMessageFormatter};

/// serde-saphyr's user-facing messages, with the ones that name its own API or types replaced.
pub(super) struct PipelineMessages;

impl MessageFormatter for PipelineMessages {
    fn format_message<'a>(&self, error: &'a Error) -> Cow<'a, str> {
        match error {
            Error::InvalidScalar { ty, .. } => Cow::Owned(format!("not {}", scalar_kind(ty))),
            Error::NonFiniteFloat { value, .. } => Cow::Owned(format!("`{value}` is not a finite number; allowed a finite number")),
            Error::DuplicateMappingKey { key: Some(key), .. } => Cow::Owned(format!("`{key}` is set twice in the same section; keep one")),
            Error::DuplicateMappingKey { key: None, .. } => Cow::Borrowed("a key is set twice in the same section; keep one"),
            Error::Budget { .. } => Cow::Borrowed(
                "the file is larger or more deeply nested than any pipeline needs (the parser stops at 250,000 YAML values, a guard against YAML bombs); \
                 a sweep axis needs only its values, and at most 100,000 simulations are allowed",
            ),
            Error::SerdeUnknownField { field, expected, .. } if expected.is_empty() => Cow::Owned(format!("unknown field `{field}`: this takes no options")),
            _ => UserMessageFormatter.format_message(error),
        }
    }
}

/// What a value of the Rust type `ty` is, in words, with its range.
pub(super) fn scalar_kind(ty: &str) -> String {
    let whole = |low: i128, high: u128| format!("a whole number from {low} to {high}");
    match ty {
        "u8" => whole(0, u8::MAX.into()),
        "u16" => whole(0, u16::MAX.into()),
        "u32" => whole(0, u32::MAX.into()),
        "u64" | "usize" => whole(0, u64::MAX.into()),
        "i8" => whole(i8::MIN.into(), i8::MAX as u128),
        "i16" => whole(i16::MIN.into(), i16::MAX as u128),
        "i32" => whole(i32::MIN.into(), i32::MAX as u128),
        "i64" | "isize" => whole(i64::MIN.into(), i64::MAX as u128),
        "floating point" | "f32" | "f64" => "a number".into(),
        "boolean" | "bool" => "true or false".into(),
        other => format!("a valid {other}"),
    }
}

/// The scalar written at `line`:`column` (1-based) of `text`: up to the next `,`, `]`, `}`,
/// ` #` or the end of the line.
pub(super) fn scalar_at(text: &str, line: u64, column: u64) -> Option<String> {
    let row = text.lines().nth(usize::try_from(line).ok()?.checked_sub(1)?)?;
    let start = row.char_indices().nth(usize::try_from(column).ok()?.checked_sub(1)?)?.0;
    let rest = &row[start..];
    let end = rest.find([',', ']', '}']).unwrap_or(rest.len()).min(rest.find(" #").unwrap_or(rest.len()));
    let value = rest[..end].trim();
    (!value.is_empty()).then(|| value.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalars_are_read_up_to_their_delimiter() {
        let text = "seed: 1\nsweep:\n  j_bb: [0.1, abc, 3]\n  n: -5 # note\n";
        assert_eq!(scalar_at(text, 3, 15).as_deref(), Some("abc"));
        assert_eq!(scalar_at(text, 4, 6).as_deref(), Some("-5"));
        assert_eq!(scalar_at(text, 9, 1), None);
    }

    #[test]
    fn rust_types_are_described_with_their_range() {
        assert_eq!(scalar_kind("u64"), "a whole number from 0 to 18446744073709551615");
        assert_eq!(scalar_kind("floating point"), "a number");
    }
}

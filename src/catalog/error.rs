//! Errors of catalog loading and look-up.

use thiserror::Error;

/// A catalog problem, phrased for the user.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum CatalogError {
    /// A catalog file could not be read.
    #[error("catalog: cannot read '{}': {reason}", one_line(path))]
    Read {
        /// The file.
        path: String,
        /// The operating system's message.
        reason: String,
    },
    /// A catalog file is not valid TOML or does not match the schema.
    #[error("catalog: '{}' is malformed: {}", one_line(path), one_line(reason))]
    Malformed {
        /// The file (or `built-in`).
        path: String,
        /// The parser's message, one line.
        reason: String,
    },
    /// An entry has a bad value.
    #[error(
        "catalog: {kind} '{}': field '{}' = {}: {allowed}",
        one_line(name),
        one_line(field),
        one_line(value)
    )]
    BadValue {
        /// servo, battery, …
        kind: &'static str,
        /// Entry name.
        name: String,
        /// Field name.
        field: String,
        /// The value as written.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// No entry of that name.
    #[error(
        "{field}: unknown {kind} '{}'; known: {}",
        one_line(name),
        one_line(known)
    )]
    Unknown {
        /// The design field that named it (e.g. `servo`).
        field: &'static str,
        /// servo, battery, …
        kind: &'static str,
        /// The name asked for.
        name: String,
        /// Comma-separated known names.
        known: String,
    },
}

/// `text` as one line: control characters (a newline or tab inside a quoted
/// TOML name, say) are written as escapes, so an error that quotes what the
/// user gave still prints as the CLI's one-line message.
pub fn one_line(text: &str) -> std::borrow::Cow<'_, str> {
    let unsafe_char = |c: char| c.is_control() || c == '\u{2028}' || c == '\u{2029}';
    if !text.chars().any(unsafe_char) {
        return std::borrow::Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        if unsafe_char(c) {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    std::borrow::Cow::Owned(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_name_with_a_newline_prints_on_one_line() {
        let e = CatalogError::Unknown {
            field: "servo",
            kind: "servo",
            name: "\"\nrvo = \"".into(),
            known: "hs55".into(),
        };
        assert_eq!(
            e.to_string(),
            "servo: unknown servo '\"\\nrvo = \"'; known: hs55"
        );
        assert_eq!(one_line("hs55"), "hs55");
    }
}

//! The error of the model layer, and the help lines added to the errors of `toml`.

use crate::parse::{render_diagnostic, Span};

/// An error in a derivation file: what is wrong, where (a byte span into the whole file, when
/// there is a place to point at, with a label on the underlined text) and how to fix it.
#[derive(Clone, PartialEq, Eq, Debug, thiserror::Error)]
#[error("{message}")]
pub struct ModelError {
    /// What is wrong, in one line.
    pub message: String,
    /// Where, as byte offsets into the whole file; `None` for something missing.
    pub span: Option<Span>,
    /// A few words shown after the carets, saying what the underlined text is (`None` only
    /// without a span).
    pub label: Option<String>,
    /// How to fix it, if there is an obvious fix.
    pub help: Option<String>,
}

impl ModelError {
    /// An error at `span`, whose text `label` describes in a few words.
    pub(super) fn at(
        span: Span,
        message: impl Into<String>,
        label: impl Into<String>,
    ) -> ModelError {
        ModelError {
            message: message.into(),
            span: Some(span),
            label: Some(label.into()),
            help: None,
        }
    }

    /// An error with no place to point at (a missing key or table).
    pub(super) fn nowhere(message: impl Into<String>) -> ModelError {
        ModelError {
            message: message.into(),
            span: None,
            label: None,
            help: None,
        }
    }

    /// The same error with a help line.
    pub(super) fn with_help(mut self, help: impl Into<String>) -> ModelError {
        self.help = Some(help.into());
        self
    }

    /// Renders the error with [`render_diagnostic`]: with the line, carets under the offending
    /// text and the label when there is a span, else `error: …` and ` --> file`. `source` is
    /// the whole file, `file` the path shown.
    pub fn render(&self, file: &str, source: &str) -> String {
        render_diagnostic(
            file,
            source,
            self.span,
            &self.message,
            self.label.as_deref(),
            self.help.as_deref(),
        )
    }
}

/// Turns an error of `toml` (syntax, or a value of the wrong shape) into a [`ModelError`] with
/// a help line.
pub(super) fn from_toml(e: &toml::de::Error) -> ModelError {
    let raw = e.message().trim();
    let data = [
        "unknown field",
        "invalid type",
        "invalid value",
        "missing field",
        "unknown variant",
        "invalid length",
        "duplicate",
    ]
    .iter()
    .any(|p| raw.starts_with(p));
    let message = if data {
        raw.to_string()
    } else {
        format!("invalid TOML: {raw}")
    };
    let help = toml_help(raw, data);
    let error = match e.span() {
        Some(r) => ModelError::at(Span::new(r.start, r.end), message, toml_label(raw)),
        None => ModelError::nowhere(message),
    };
    error.with_help(help)
}

/// The label of an error of `toml`, from its message.
fn toml_label(message: &str) -> String {
    if message.starts_with("unknown field") {
        return "unknown key".to_string();
    }
    if message.starts_with("duplicate") {
        return "given a second time here".to_string();
    }
    if message.starts_with("unknown variant") {
        return "not one of the accepted values".to_string();
    }
    if let Some(rest) = message.strip_prefix("invalid type: ") {
        // `string "ten seconds", expected f64`
        if let Some((found, expected)) = rest.split_once(", expected ") {
            let found = found.split([' ', ':']).next().unwrap_or(found);
            return format!(
                "{} here, {} expected",
                toml_kind(found),
                toml_kind(expected.trim())
            );
        }
        return "a value of the wrong type".to_string();
    }
    if message.starts_with("missing field") {
        return "a key is missing in this table".to_string();
    }
    if message.starts_with("invalid") {
        return "not accepted here".to_string();
    }
    if message.contains("overflow") {
        return "too large for a floating-point number".to_string();
    }
    // A syntax error, e.g. `key with no value, expected `=``.
    match message.rsplit_once("expected ") {
        Some((_, expected)) if !expected.is_empty() && !expected.contains('\n') => {
            format!("expected {expected}")
        }
        _ => "not valid TOML".to_string(),
    }
}

/// A kind of value in a message of `toml`, in words: `f64` is a number, `a string` a string.
fn toml_kind(kind: &str) -> String {
    match kind {
        "f64" | "f32" | "float" | "floating point" | "integer" | "i64" | "u64" | "u32" => {
            "a number".to_string()
        }
        "string" | "a string" => "a string".to_string(),
        "map" | "a map" | "table" => "a table".to_string(),
        "sequence" | "a sequence" | "array" => "a list".to_string(),
        "boolean" | "a boolean" => "true or false".to_string(),
        other if other.starts_with("a ") || other.starts_with("an ") => other
            .split_once(" such as ")
            .map_or(other, |(kind, _)| kind)
            .to_string(),
        other if other.starts_with("struct ") => "a table".to_string(),
        other => format!("`{other}`"),
    }
}

const PARAMETER_HELP: &str = "write a parameter as \
    k = { value = \"1000\", unit = \"N/m\", about = \"spring stiffness\" }";
const LAYOUT_HELP: &str = "see the layout of a derivation file: name, title, [coordinate], \
    [parameters], [initial], then [balance] or [energy]";
const TOML_HELP: &str = "a derivation file is TOML: `key = value` lines and `[table]` headers, \
    with expressions in quotes, e.g. expr = \"-k*x\"";

fn toml_help(message: &str, data: bool) -> String {
    if let Some(rest) = message.strip_prefix("unknown field ") {
        let mut names = backticked(rest);
        if names.is_empty() {
            return "remove the key or correct its spelling".to_string();
        }
        let found = names.remove(0);
        return match closest(&found, names.iter().map(String::as_str)) {
            Some(best) => format!("did you mean `{best}`?"),
            None => "remove the key or correct its spelling".to_string(),
        };
    }
    if message.starts_with("duplicate") {
        return "each key and each [table] may appear only once".to_string();
    }
    if message.starts_with("invalid type") {
        if message.contains("expected a string") {
            return "write names, units and expressions in quotes, e.g. expr = \"-k*x\""
                .to_string();
        }
        if message.contains("expected a parameter") {
            return PARAMETER_HELP.to_string();
        }
        return LAYOUT_HELP.to_string();
    }
    if data {
        return LAYOUT_HELP.to_string();
    }
    TOML_HELP.to_string()
}

/// The words between backticks in `s`, in order.
fn backticked(s: &str) -> Vec<String> {
    s.split('`')
        .enumerate()
        .filter(|(i, _)| i % 2 == 1)
        .map(|(_, w)| w.to_string())
        .collect()
}

/// The candidate closest to `word` by edit distance, if it is close enough to be a typo.
pub(super) fn closest<'a>(
    word: &str,
    candidates: impl Iterator<Item = &'a str>,
) -> Option<&'a str> {
    let len = word.chars().count();
    if len < 3 {
        return None;
    }
    let limit = (len / 3).max(1);
    let lower = word.to_lowercase();
    candidates
        .filter(|c| *c != word)
        .map(|c| {
            // A truncated word (`coord` for `coordinate`) counts as close.
            let d = if c.to_lowercase().starts_with(&lower) {
                1
            } else {
                edit_distance(word, c)
            };
            (d, c)
        })
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// The Levenshtein distance between two strings, counted in chars.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row.first().copied().unwrap_or(0);
        if let Some(first) = row.first_mut() {
            *first = i + 1;
        }
        for (j, cb) in b.iter().enumerate() {
            let above = row.get(j + 1).copied().unwrap_or(0);
            let left = row.get(j).copied().unwrap_or(0);
            let value = (diagonal + usize::from(ca != *cb))
                .min(above + 1)
                .min(left + 1);
            diagonal = above;
            if let Some(slot) = row.get_mut(j + 1) {
                *slot = value;
            }
        }
    }
    row.last().copied().unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances() {
        assert_eq!(edit_distance("intertia", "inertia"), 1);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(
            closest("intertia", ["inertia", "terms"].into_iter()),
            Some("inertia")
        );
        assert_eq!(closest("q", ["k"].into_iter()), None);
        assert_eq!(
            closest("coord", ["name", "coordinate"].into_iter()),
            Some("coordinate")
        );
        assert_eq!(closest("omga", ["m", "omega"].into_iter()), Some("omega"));
    }
}

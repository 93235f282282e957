//! Spans, positions, the parse error and the caret renderer shared with the model layer.

/// A range of byte offsets `start..end` into the source text.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, Default)]
pub struct Span {
    /// The first byte.
    pub start: usize,
    /// One past the last byte.
    pub end: usize,
}

impl Span {
    /// The span `start..end`.
    pub fn new(start: usize, end: usize) -> Span {
        Span { start, end }
    }

    /// The same span moved `by` bytes to the right, e.g. from a TOML string into the whole file.
    pub fn shifted(self, by: usize) -> Span {
        Span::new(self.start.saturating_add(by), self.end.saturating_add(by))
    }
}

/// A 1-based line and column; the column counts chars, not bytes.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub struct Position {
    /// The line, from 1.
    pub line: usize,
    /// The column in chars, from 1.
    pub column: usize,
}

/// The largest char boundary of `s` at or before `offset` (clamped to the length).
fn floor_boundary(s: &str, offset: usize) -> usize {
    let mut i = offset.min(s.len());
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// The line and column of a byte offset. Offsets past the end or inside a char are clamped.
pub fn position(source: &str, offset: usize) -> Position {
    let before = &source[..floor_boundary(source, offset)];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    Position {
        line: before.matches('\n').count() + 1,
        column: before[line_start..].chars().count() + 1,
    }
}

/// A syntax or translation error in an expression, with the span of the offending text.
#[derive(Clone, PartialEq, Eq, Debug, thiserror::Error)]
#[error("{message}")]
pub struct ParseError {
    /// What is wrong, in one line.
    pub message: String,
    /// Where, as byte offsets into the parsed text.
    pub span: Span,
    /// How to fix it, if there is an obvious fix.
    pub help: Option<String>,
}

impl ParseError {
    /// An error without help.
    pub fn new(message: impl Into<String>, span: Span) -> ParseError {
        ParseError {
            message: message.into(),
            span,
            help: None,
        }
    }

    /// The same error with a help line.
    pub fn with_help(mut self, help: impl Into<String>) -> ParseError {
        self.help = Some(help.into());
        self
    }

    /// Renders the error with [`render_diagnostic`]; `source` is the text that was parsed.
    pub fn render(&self, file: &str, source: &str) -> String {
        render_diagnostic(file, source, self.span, &self.message, self.help.as_deref())
    }
}

/// Renders a diagnostic in the style of rustc, without a trailing newline:
///
/// ```text
/// error: implicit multiplication is not supported
///  --> spring.toml:3:5
///   |
/// 3 | k = 2x
///   |     ^^
///   = help: write `2*x`
/// ```
///
/// `span` holds byte offsets into `source`; the carets cover its part on its first line, and
/// there is at least one caret, even for an empty span at the end of the input. Columns count
/// chars, and tabs before the span are copied into the caret line so the carets stay aligned.
pub fn render_diagnostic(
    file: &str,
    source: &str,
    span: Span,
    message: &str,
    help: Option<&str>,
) -> String {
    let start = floor_boundary(source, span.start);
    let end = floor_boundary(source, span.end).max(start);
    let pos = position(source, start);
    let line_start = source[..start].rfind('\n').map_or(0, |i| i + 1);
    let line_end = source[start..]
        .find('\n')
        .map_or(source.len(), |i| start + i);
    let line = source[line_start..line_end].trim_end();
    let indent: String = source[line_start..start]
        .chars()
        .map(|c| if c == '\t' { '\t' } else { ' ' })
        .collect();
    let carets = "^".repeat(source[start..end.min(line_end)].chars().count().max(1));
    let number = pos.line.to_string();
    let pad = " ".repeat(number.len());
    let mut lines = vec![
        format!("error: {message}"),
        format!("{pad}--> {file}:{}:{}", pos.line, pos.column),
        format!("{pad} |"),
        format!("{number} | {line}").trim_end().to_string(),
        format!("{pad} | {indent}{carets}"),
    ];
    if let Some(help) = help {
        lines.push(format!("{pad} = help: {help}"));
    }
    lines.join("\n")
}

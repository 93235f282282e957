//! Spans, positions, the parse error, and [`render_diagnostic`]: the one renderer of error
//! reports (through `codespan-reporting`), shared by every layer that reports positions.

use codespan_reporting::diagnostic::{Diagnostic, Label};
use codespan_reporting::files::SimpleFile;
use codespan_reporting::term::{self, Chars, Config};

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
    /// A few words shown after the carets, saying what the underlined text is.
    pub label: String,
    /// How to fix it, if there is an obvious fix.
    pub help: Option<String>,
}

impl ParseError {
    /// An error without help: `message` says what is wrong, `label` (shown after the carets
    /// under `span`) what the underlined text is.
    pub fn new(message: impl Into<String>, span: Span, label: impl Into<String>) -> ParseError {
        ParseError {
            message: message.into(),
            span,
            label: label.into(),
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
        render_diagnostic(
            file,
            source,
            Some(self.span),
            &self.message,
            Some(&self.label),
            self.help.as_deref(),
        )
    }
}

/// Renders an error report in the style of rustc (with `codespan-reporting`, ASCII only and
/// without colour), ending in one newline:
///
/// ```text
/// error: implicit multiplication is not supported
///   --> spring.toml:3:5
///   |
/// 3 | k = 2x
///   |     ^^ a number followed by a symbol
///   |
///   = help: write `2*x`
/// ```
///
/// `span` holds byte offsets into `source`; the carets cover its part on its first line, and
/// there is at least one caret, even for an empty span at the end of the input. Columns count
/// chars, and tabs are expanded in the source line and under it alike, so the carets stay
/// aligned. `label` follows the carets. Without a span (something missing) the report is the
/// message, ` --> file` and the help line. Every line is stripped of trailing blanks.
pub fn render_diagnostic(
    file: &str,
    source: &str,
    span: Option<Span>,
    message: &str,
    label: Option<&str>,
    help: Option<&str>,
) -> String {
    let mut diagnostic = Diagnostic::error().with_message(message);
    if let Some(span) = span {
        let mut primary = Label::primary((), first_line(source, span));
        if let Some(label) = label {
            primary = primary.with_message(label);
        }
        diagnostic = diagnostic.with_label(primary);
    }
    if let Some(help) = help {
        diagnostic = diagnostic.with_note(format!("help: {help}"));
    }
    let config = Config {
        chars: Chars::ascii(),
        ..Config::default()
    };
    let files = SimpleFile::new(file, source);
    let rendered = term::emit_into_string(&config, &files, &diagnostic);
    let mut lines: Vec<String> = match &rendered {
        Ok(text) => text.lines().map(|l| l.trim_end().to_string()).collect(),
        // Not expected (the range is clamped to the source); keep the essentials anyway.
        Err(_) => vec![format!("error: {message}")],
    };
    while lines.last().is_some_and(String::is_empty) {
        lines.pop();
    }
    if span.is_none() || rendered.is_err() {
        let location = match span {
            Some(span) => {
                let pos = position(source, span.start);
                format!(" --> {file}:{}:{}", pos.line, pos.column)
            }
            None => format!(" --> {file}"),
        };
        let header = message.lines().count().max(1).min(lines.len());
        lines.insert(header, location);
    }
    let mut out = lines.join("\n");
    out.push('\n');
    out
}

/// The part of `span` on its first line, as a byte range of `source` on char boundaries (a
/// start between the `\r` and `\n` of a line end moves onto the `\r`).
fn first_line(source: &str, span: Span) -> std::ops::Range<usize> {
    let mut start = floor_boundary(source, span.start);
    if source[..start].ends_with('\r') && source[start..].starts_with('\n') {
        start -= 1;
    }
    let end = floor_boundary(source, span.end).max(start);
    let line_end = source[start..]
        .find(['\r', '\n'])
        .map_or(source.len(), |i| start + i);
    start..end.min(line_end)
}

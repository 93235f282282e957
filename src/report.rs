//! The edge between the pipeline and the user: run the stages on a file's text and turn every
//! failure into a rendered message naming the file, line and column.

use crate::derive::{derive_model, Derivation};
use crate::model::{load, Model};
use crate::parse::render_diagnostic;
use std::path::Path;

/// A rendered failure: one or more messages, each naming the file (and line and column where
/// there is a position) and ending in a newline; they are shown one blank line apart.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Failure {
    /// The rendered messages.
    pub messages: Vec<String>,
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.messages.join("\n"))
    }
}

impl std::error::Error for Failure {}

impl Failure {
    /// A failure with a single message that has no position.
    pub fn plain(file: &str, message: impl std::fmt::Display) -> Failure {
        let message = message.to_string();
        Failure {
            messages: vec![render_diagnostic(file, "", None, &message, None, None)],
        }
    }
}

/// Reads a derivation file: its name as shown in reports and its text. A file that cannot be
/// read, is larger than [`crate::parse::MAX_INPUT_BYTES`] or is not UTF-8 is a failure.
pub fn read_file(path: &Path) -> Result<(String, String), Failure> {
    let name = path.display().to_string();
    match std::fs::read(path) {
        Ok(bytes) if bytes.len() > crate::parse::MAX_INPUT_BYTES => Err(Failure::plain(
            &name,
            format!(
                "the file is {} bytes; the limit is {} bytes",
                bytes.len(),
                crate::parse::MAX_INPUT_BYTES
            ),
        )),
        Ok(bytes) => match String::from_utf8(bytes) {
            Ok(s) => Ok((name, s)),
            Err(_) => Err(Failure::plain(&name, "the file is not valid UTF-8")),
        },
        Err(e) => Err(Failure::plain(&name, format!("cannot read the file: {e}"))),
    }
}

/// Reads, checks and derives the derivation file at `path` ([`read_file`], then
/// [`derive_source`]).
pub fn derive_file(path: impl AsRef<Path>) -> Result<Derivation, Failure> {
    let (name, source) = read_file(path.as_ref())?;
    derive_source(&name, &source)
}

/// Parses and checks a derivation file.
pub fn check_source(file: &str, source: &str) -> Result<Model, Failure> {
    load(file, source).map_err(|errors| Failure {
        messages: errors.iter().map(|e| e.render(file, source)).collect(),
    })
}

/// Parses, checks and derives a derivation file.
pub fn derive_source(file: &str, source: &str) -> Result<Derivation, Failure> {
    let model = check_source(file, source)?;
    derive_model(model).map_err(|e| {
        let rendered = render_diagnostic(
            file,
            source,
            e.span(),
            &e.to_string(),
            e.label().as_deref(),
            e.help().as_deref(),
        );
        Failure {
            messages: vec![rendered],
        }
    })
}

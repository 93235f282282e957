//! From a [`Derivation`] to the artifacts users take away: `solution.rs`, `worked_example.tex`,
//! `steps.md`, `derivation.json` and `response.svg` (and `frequency_response.svg` for a damped
//! system), rendered from tera templates with small serialisable context structs, and written
//! atomically.
//!
//! **Invariant:** emit does no algebra. Equations reach the templates already printed by the
//! printers; numbers reach them already formatted; free text is already escaped for LaTeX.

mod files;
mod html;
mod latex;
mod markdown;
mod plot;
pub mod record;
mod rust_code;
mod sentence;
mod step_log;
mod steps_text;

pub use crate::format::escape::{escape_latex, escape_markdown, prose_latex};
pub use files::{collect_inputs, write_atomic};
pub use html::index_html;
pub use latex::{steps_fragment, worked_example, worked_example_checked, PLOT_SAMPLES};
pub use markdown::steps_document;
pub use plot::{frequency_response_svg, response_svg, FREQUENCY_RESPONSE_ZETAS};
pub use rust_code::solution_rs;
pub use sentence::Latex as LatexMarkup;
pub use steps_text::steps_text;

use crate::derive::Derivation;
use std::path::{Path, PathBuf};

/// Why an artifact could not be produced.
#[derive(Debug, thiserror::Error)]
pub enum EmitError {
    /// A template failed to compile or render.
    #[error("template `{name}`: {message}")]
    Template {
        /// The template's name.
        name: String,
        /// What tera said, with its causes.
        message: String,
    },
    /// Writing a file failed.
    #[error("cannot write {path}: {message}")]
    Io {
        /// The path.
        path: String,
        /// The OS error.
        message: String,
    },
    /// The plot could not be drawn.
    #[error("plot: {0}")]
    Plot(String),
    /// The numerical verification failed to run.
    #[error("verification: {0}")]
    Verify(String),
}

/// The templates, compiled once (they are embedded in the binary, so it runs from anywhere),
/// and how they write the general solution's cases.
pub struct Templates {
    tera: tera::Tera,
    /// Which cases the worked example works out in full.
    pub cases: Cases,
}

/// Which cases of the general solution the worked example works out in full.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Cases {
    /// The case that the file's numbers select (its regime and, for each frequency,
    /// resonant or not); the others are summarised, condition and result, in "Other cases"
    /// at the end. Without numbers every case is worked out.
    #[default]
    Applying,
    /// Every case, in order (`harmonic derive --cases all`).
    All,
}

/// The embedded template files: (name, text).
const TEMPLATE_FILES: &[(&str, &str)] = &[
    (
        latex::WORKED_TEMPLATE,
        include_str!("../../templates/latex/worked_example.tex.tera"),
    ),
    (
        latex::STEPS_TEMPLATE,
        include_str!("../../templates/latex/steps.tex.tera"),
    ),
    (
        markdown::STEPS_TEMPLATE,
        include_str!("../../templates/markdown/steps.md.tera"),
    ),
    (
        rust_code::TEMPLATE,
        include_str!("../../templates/rust/solution.rs.tera"),
    ),
    (
        html::TEMPLATE,
        include_str!("../../templates/html/index.html.tera"),
    ),
];

impl Templates {
    /// Compiles the embedded templates.
    pub fn new() -> Result<Templates, EmitError> {
        let mut tera = tera::Tera::default();
        tera.autoescape_on(vec![]);
        tera.add_raw_templates(TEMPLATE_FILES.iter().copied())
            .map_err(|e| template_error("(all)", &e))?;
        Ok(Templates {
            tera,
            cases: Cases::default(),
        })
    }

    /// The same templates, writing the general solution's cases as `cases` says.
    pub fn with_cases(mut self, cases: Cases) -> Templates {
        self.cases = cases;
        self
    }

    /// Renders one template with a serialisable context.
    pub fn render(&self, name: &str, context: &impl serde::Serialize) -> Result<String, EmitError> {
        let ctx = tera::Context::from_serialize(context).map_err(|e| template_error(name, &e))?;
        self.tera
            .render(name, &ctx)
            .map_err(|e| template_error(name, &e))
    }
}

/// A tera error with its chain of causes, for the template `name`.
pub(crate) fn template_error(name: &str, e: &tera::Error) -> EmitError {
    let mut message = e.to_string();
    let mut source = std::error::Error::source(e);
    while let Some(s) = source {
        message.push_str(": ");
        message.push_str(&s.to_string());
        source = s.source();
    }
    EmitError::Template {
        name: name.to_string(),
        message,
    }
}

/// Runs `f` with the reading order of `d`'s names installed for the display printers, so
/// that every artifact prints a product as the file writes it (`m g l sin θ`).
pub(crate) fn in_reading_order<R>(d: &Derivation, f: impl FnOnce() -> R) -> R {
    crate::print::with_reading_order(&d.model.reading_order(), f)
}

/// The derivation as pretty JSON: its [`record::Record`] (deterministic: the structs
/// serialise in field order), the format of `derivation.json`.
pub fn json(d: &Derivation) -> String {
    in_reading_order(d, || {
        let mut s = serde_json::to_string_pretty(&record::Record::from(d))
            .unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
        s.push('\n');
        s
    })
}

/// The steps as Markdown (the same text as `steps.md`).
pub fn steps_markdown(d: &Derivation) -> String {
    in_reading_order(d, || markdown::steps_markdown(d))
}

/// The steps as a LaTeX fragment.
pub fn steps_latex(d: &Derivation) -> String {
    in_reading_order(d, || latex::steps_latex(d))
}

/// The numerical check of a derivation with numbers (`None` without them); its failure is
/// kept as a message, since the artifacts are still written and `harmonic verify` reports it.
fn numerical_check(d: &Derivation) -> Option<Result<crate::verify::Report, String>> {
    d.numeric
        .is_some()
        .then(|| crate::verify::verify(d).map_err(|e| e.to_string()))
}

/// The text artifacts of one derivation, rendered together so that what they share (the
/// printed rows of the step log) is computed once.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TextArtifacts {
    /// `derivation.json`.
    pub json: String,
    /// `solution.rs`.
    pub solution_rs: String,
    /// `worked_example.tex`.
    pub worked_example: String,
    /// `steps.md`.
    pub steps_md: String,
}

/// Renders [`TextArtifacts`]; `check` is the outcome of the numerical check that the worked
/// example reports (`None` without numbers), as [`render_all`] runs it.
pub fn text_artifacts(
    d: &Derivation,
    templates: &Templates,
    check: Option<&Result<crate::verify::Report, String>>,
) -> Result<TextArtifacts, EmitError> {
    in_reading_order(d, || {
        Ok(TextArtifacts {
            json: json(d),
            solution_rs: solution_rs(d, templates)?,
            worked_example: latex::worked_example_with_check(d, templates, check)?,
            steps_md: markdown::steps_document(d, templates)?,
        })
    })
}

/// All artifacts of one derivation: (file name, contents), in a fixed order.
pub fn render_all(
    d: &Derivation,
    templates: &Templates,
) -> Result<Vec<(String, Vec<u8>)>, EmitError> {
    in_reading_order(d, || {
        // One numerical check serves the worked example's table and the plot's markers.
        let check = numerical_check(d);
        let text = text_artifacts(d, templates, check.as_ref())?;
        let mut artifacts = vec![
            ("derivation.json".to_string(), text.json.into_bytes()),
            ("solution.rs".to_string(), text.solution_rs.into_bytes()),
            (
                "worked_example.tex".to_string(),
                text.worked_example.into_bytes(),
            ),
            ("steps.md".to_string(), text.steps_md.into_bytes()),
            (
                "response.svg".to_string(),
                plot::response_artifact(d, check.as_ref())?,
            ),
            (
                "index.html".to_string(),
                html::index_html(d, templates)?.into_bytes(),
            ),
        ];
        if d.damping.is_some() {
            artifacts.push((
                "frequency_response.svg".to_string(),
                frequency_response_svg(d)?.into_bytes(),
            ));
        }
        Ok(artifacts)
    })
}

/// Renders every artifact with `templates` (compile them once for many derivations) and
/// writes them to `out/NAME/`, each atomically. Returns the folder.
pub fn write_all(d: &Derivation, templates: &Templates, out: &Path) -> Result<PathBuf, EmitError> {
    let artifacts = render_all(d, templates)?;
    files::write_folder(out, &d.model.name, &artifacts)
}

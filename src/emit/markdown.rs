//! The step log as Markdown (`steps.md`, `harmonic steps --format markdown`): numbered steps
//! grouped by stage, each with its rule id in code font, its sentence, its condition and its
//! equations as `$$…$$` display math (which GitHub renders).

use super::step_log::{StepLogCtx, StepRows, Target};
use super::{EmitError, Templates};
use crate::derive::Derivation;

/// The name of the Markdown template.
pub(super) const STEPS_TEMPLATE: &str = "markdown/steps.md.tera";

/// Renders `steps.md`.
pub fn steps_document(d: &Derivation, templates: &Templates) -> Result<String, EmitError> {
    super::in_reading_order(d, || steps_document_with(d, templates, &StepRows::new(d)))
}

/// [`steps_document`] with rows that other artifacts of `d` may already have printed.
pub(super) fn steps_document_with(
    d: &Derivation,
    templates: &Templates,
    memo: &StepRows,
) -> Result<String, EmitError> {
    templates.render(STEPS_TEMPLATE, &StepLogCtx::new(d, Target::Markdown, memo))
}

/// [`steps_document`] with the embedded templates; should they fail (a bug), the plain-text
/// log in a code block after the error.
pub fn steps_markdown(d: &Derivation) -> String {
    match Templates::new().and_then(|t| steps_document(d, &t)) {
        Ok(s) => s,
        Err(e) => format!(
            "<!-- error: {e} -->\n\n```text\n{}```\n",
            super::steps_text(d)
        ),
    }
}

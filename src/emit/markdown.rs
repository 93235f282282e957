//! The step log as Markdown (`steps.md`, `harmonic steps --format markdown`): numbered steps
//! grouped by stage, each with its rule id in code font, its sentence, its condition and its
//! equations as `$$…$$` display math (which GitHub renders).

use super::step_log::{StepLogCtx, Target};
use super::{EmitError, Templates};
use crate::derive::Derivation;

/// The name of the Markdown template.
pub(super) const STEPS_TEMPLATE: &str = "markdown/steps.md.tera";

/// Renders `steps.md`.
pub fn steps_document(d: &Derivation, templates: &Templates) -> Result<String, EmitError> {
    super::in_reading_order(d, || {
        templates.render(STEPS_TEMPLATE, &StepLogCtx::new(d, Target::Markdown))
    })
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

//! The LaTeX worked example (`worked_example.tex`) and the step log as a LaTeX fragment
//! (`harmonic steps --format latex`).
//!
//! This module turns a [`Derivation`] (and, when there is one, the numerical check's
//! [`Report`]) into small serialisable context structs: equations printed by
//! [`print::latex`](crate::print::latex), numbers formatted, free text escaped. The templates
//! `latex/worked_example.tex.tera` and `latex/steps.tex.tera` hold the prose and the layout.
//!
//! One file per part: `rows` (equations as aligned rows, their width and line breaking),
//! `decimal_response` (the response with its constants evaluated), `worked` (the worked
//! example's context), `cases` (the case that applies and the "Other cases" section),
//! `figures` (the pgfplots tables). The step log's context, shared with the Markdown log, is
//! `emit::step_log`.
//!
//! **Invariant:** no algebra here. Expressions are only printed and evaluated in `f64`; the
//! decimal form of the response is the exact response term by term with each constant factor
//! evaluated.

use super::sentence::Latex;
use super::{Cases, EmitError, Templates};
use crate::derive::Derivation;
use crate::expr::{Expr, Func, Node, Rational, Symbol};
use crate::format::escape::{escape_latex, prose_latex};
use crate::format::number::{self, latex as decimal};
use crate::format::unit;
use crate::model::{Approximation, Given, Motion, System, Term};
use crate::print::sentence::{formula_body, sentence};
use crate::print::{latex, latex_equation};
use crate::solve::{Case, Regime};
use crate::steps::{Condition, Equation, Rule, Stage, Step};
use crate::verify::Report;
use serde::Serialize;
use std::collections::BTreeMap;

mod cases;
mod decimal_response;
mod figures;
mod rows;
mod worked;

use super::step_log::*;
use cases::*;
use decimal_response::*;
use figures::*;
pub(in crate::emit) use rows::*;
use worked::*;

/// Exact decimals with at most this many significant digits replace their fractions.
const SHORT_DECIMAL_DIGITS: usize = 4;

/// Rows of the plotted table (intervals + 1).
pub const PLOT_SAMPLES: usize = 601;

/// The worked example, with the numerical check run here.
pub fn worked_example_checked(d: &Derivation, templates: &Templates) -> Result<String, EmitError> {
    super::in_reading_order(d, || {
        worked_example_with_check(d, templates, super::numerical_check(d).as_ref())
    })
}

/// The worked example with the outcome of the numerical check (absent without numbers): a
/// failed check is explained in the document instead of the verification table.
pub(crate) fn worked_example_with_check(
    d: &Derivation,
    templates: &Templates,
    check: Option<&Result<Report, String>>,
) -> Result<String, EmitError> {
    super::in_reading_order(d, || {
        let (report, verify_error) = match check {
            Some(Ok(r)) => (Some(r), None),
            Some(Err(e)) => (None, Some(e.clone())),
            None => (None, None),
        };
        let ctx = WorkedExample::new(d, report, verify_error, templates.cases);
        templates.render(WORKED_TEMPLATE, &ctx)
    })
}

/// The worked example as a complete LaTeX document; the verification section appears when a
/// report is given.
pub fn worked_example(
    d: &Derivation,
    templates: &Templates,
    report: Option<&Report>,
) -> Result<String, EmitError> {
    super::in_reading_order(d, || {
        let ctx = WorkedExample::new(d, report, None, templates.cases);
        templates.render(WORKED_TEMPLATE, &ctx)
    })
}

/// The step log as a LaTeX fragment (needs `amsmath`).
pub fn steps_fragment(d: &Derivation, templates: &Templates) -> Result<String, EmitError> {
    super::in_reading_order(d, || {
        templates.render(STEPS_TEMPLATE, &StepLogCtx::new(d, Target::Latex))
    })
}

/// [`steps_fragment`] with the embedded templates; should they fail (a bug), the plain-text
/// log as LaTeX comments after the error.
pub fn steps_latex(d: &Derivation) -> String {
    super::in_reading_order(d, || {
        match Templates::new().and_then(|t| steps_fragment(d, &t)) {
            Ok(s) => s,
            Err(e) => {
                let mut out = format!("% error: {e}\n");
                for line in super::steps_text(d).lines() {
                    out.push_str("% ");
                    out.push_str(line);
                    out.push('\n');
                }
                out
            }
        }
    })
}

/// The name of the worked-example template.
pub(super) const WORKED_TEMPLATE: &str = "latex/worked_example.tex.tera";
/// The name of the LaTeX steps template.
pub(super) const STEPS_TEMPLATE: &str = "latex/steps.tex.tera";

/// The decimal for reading of an exact rational, when [`decimal`] shows it exactly (`0.01`,
/// `8.16`, `10^{-8}`); unlike [`number::exact_decimal`] it rounds to six significant digits
/// and may use an exponent.
fn exact_reading(q: &Rational) -> Option<String> {
    number::exact(q).map(decimal)
}

/// An exact constant for reading: a short exact decimal as such (`0.01`), otherwise the
/// exact form followed by its decimal (`\frac{3125}{10442} \approx 0.299272`).
fn constant_latex(e: &Expr) -> String {
    if let Some(dec) = e.as_num().and_then(exact_reading) {
        // A short decimal reads better than its fraction (0.01, 8.16); a long one goes
        // beside it (5/32 = 0.15625).
        let digits = dec
            .trim_start_matches(['-', '0', '.'])
            .chars()
            .filter(char::is_ascii_digit)
            .count();
        return if digits <= SHORT_DECIMAL_DIGITS || e.as_num().is_some_and(|q| q.is_integer()) {
            dec
        } else {
            format!("{} = {dec}", latex(e))
        };
    }
    match e.to_f64() {
        Some(v) => format!("{} \\approx {}", latex(e), decimal(v)),
        None => latex(e),
    }
}

/// True when `e` is a number, π or a radical: something with a value and no symbols.
fn is_constant(e: &Expr) -> bool {
    !e.has_symbols()
}

#[cfg(test)]
mod tests;

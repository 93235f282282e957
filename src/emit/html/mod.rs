//! `index.html`: the interactive worked example, one self-contained page (inline CSS and
//! JavaScript, no network access), rendered from `templates/html/index.html.tera`.
//!
//! The page shows the problem, the final response, a live plot and an animation of the
//! system, and every derivation step. Equations are MathML from [`print::mathml`]; the
//! JavaScript that evaluates the response is printed from the derivation's `Expr`s by
//! [`print::js`].
//!
//! **The response in the page.** The page evaluates the response plan
//! ([`crate::response::Plan`]) as `solution.rs` does: the generated `$plan` computes the
//! standard form's coefficients and the drives `Re[c t^k e^(s t)]` from the parameters, and
//! the template's `$response` is the JavaScript port of the kernel
//! ([`crate::response::kernel`]), accurate at, near and far from resonance and critical
//! damping, so nothing is chosen at run time. `omega_n = sqrt(a0)` and `zeta = a1 / (2
//! omega_n)` come from the plan; so do the forcing groups of the readouts (the drives with
//! `k = 0` and a real part of `s` of 0 are `a cos(w t) + b sin(w t)` with `a - i b = c`).
//!
//! **The driving frequencies.** Each nonzero forcing frequency that contains exactly one
//! parameter with a value (`omega`, or `2*omega`, where the slider still sets `omega`) makes
//! that parameter a driving parameter, and each driving parameter has a slider of its own,
//! labelled with its symbol, in the file's order of the parameters. Without one (no forcing
//! frequency, a number, or a frequency of several parameters) there is no slider, and the
//! page shows the file's response. The query `?NAME=VALUE`, with a driving parameter's name
//! (`?omega=`, `?omega_b=`; several combine, `?omega=9&omega_b=3`), sets its slider at load
//! (clamped to its range).
//!
//! **The animation** draws the system's [`crate::derive::Sketch`]: the kind of system and a
//! damper where there is one. A base-excited system's base moves with the prescribed motion,
//! printed as the script's `$base`.
//!
//! **The readouts.** `#peak` is the largest `|q|` over the uniform grid of [`PAGE_SAMPLES`]
//! points `t_i = duration * i / (PAGE_SAMPLES - 1)`. `#regime` compares the nonzero forcing
//! frequency closest to `omega_n` with it: `resonance` when `|w - omega_n| <=
//! RESONANCE_TOLERANCE * omega_n` (or exactly equal), `beats` when the relative detuning is at
//! most [`BEATS_RELATIVE_DETUNING`] (the rule of `derive`, which for its beats form also
//! requires the system to start at rest; the page uses the frequency alone), otherwise
//! `off-resonance`. The dashed envelope (beats and resonance only) is that of the forced
//! response of that frequency group, `sqrt(a^2 + b^2) t |sinc((omega_n - w) t / 2)| /
//! (omega_n + w)`: at the file's numbers it is the derivation's beats envelope
//! `2 f0/(omega_n^2 - w^2) sin((omega_n - w) t/2)` in magnitude, and at resonance its growth
//! `f0 t / (2 omega_n)`. Lightly damped (`0 < zeta < 1`) it is the steady amplitude `X` times
//! `|1 - e^((-zeta omega_n + i (omega_d - w)) t)|`, exact at `zeta = 0` and tending to `X`; it
//! is not drawn for heavier damping. It is drawn about the static deflection of a constant
//! forcing, if any.
//!
//! **Files:** `mod` the entry point and the small printing helpers, `page` the problem, the
//! solution and the steps, `explore` the sliders, the readouts and the script context.
//!
//! **Invariant:** no algebra. Expressions reach the template printed; the only new
//! expressions are sums and products rebuilt from the derivation's terms with local names.
//! Free text is escaped for HTML here (tera's autoescape is off in this crate).

use super::rust_code::Names;
use super::{EmitError, Templates};
use crate::derive::{Derivation, BEATS_RELATIVE_DETUNING};
use crate::expr::{Expr, Symbol};
use crate::format::escape::escape_html;
use crate::format::{number, unit};
use crate::model::{Approximation, Motion, Parameter, System, Term};
use crate::print::{self, js_ident};
use crate::response::Plan;
use crate::steps::lagrange::Partial;
use crate::steps::{Condition, Equation, Rule, Stage, Step};
use serde::Serialize;
use std::collections::{BTreeMap, BTreeSet};

mod explore;
mod page;

use explore::*;
use page::*;

/// The name of the page's template.
pub(super) const TEMPLATE: &str = "html/index.html.tera";

/// The number of points of the page's uniform time grid (plot and `#peak`).
pub const PAGE_SAMPLES: usize = 2001;

/// The relative detuning below which the page's readout calls a forcing frequency resonant.
pub const RESONANCE_TOLERANCE: f64 = 1e-9;

/// Renders `index.html` for a derivation.
pub fn index_html(d: &Derivation, templates: &Templates) -> Result<String, EmitError> {
    super::in_reading_order(d, || templates.render(TEMPLATE, &page(d)))
}

/// A string literal for a script: JSON, with `<`, `>` and `&` written as escapes, so that no
/// text can close the `<script>` element.
fn js_string(text: &str) -> String {
    let json = serde_json::to_string(text).unwrap_or_else(|_| "\"\"".to_string());
    json.replace('<', "\\u003c")
        .replace('>', "\\u003e")
        .replace('&', "\\u0026")
}

/// Inline MathML.
fn inline(markup: &str) -> String {
    format!("<math>{markup}</math>")
}

/// Display MathML, in a box that scrolls sideways when the equation is wider than the page.
fn block(markup: &str) -> String {
    format!("<div class=\"eq\"><math display=\"block\">{markup}</math></div>")
}

/// An equation `lhs = rhs` as display MathML.
fn equation_block(e: &Equation) -> String {
    block(&print::mathml_equation(&e.lhs, &e.rhs))
}

/// A number for a script or an HTML attribute: the shortest text that reads back as `x`.
fn number(x: f64) -> String {
    if !x.is_finite() {
        "NaN".to_string()
    } else if x != 0.0 && !(1e-4..1e16).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// A case condition as inline MathML, its relations joined by "and".
fn condition_mathml(c: &Condition) -> String {
    print::sentence::condition(&super::sentence::Html, c)
}

#[cfg(test)]
mod tests;

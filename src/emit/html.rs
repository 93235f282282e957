//! `index.html`: the interactive worked example, one self-contained page (inline CSS and
//! JavaScript, no network access), rendered from `templates/html/index.html.tera`.
//!
//! The page shows the problem, the final response, a live plot and an animation of the
//! system, and every derivation step. Equations are MathML from [`print::mathml`]; the
//! JavaScript that evaluates the response is printed from the derivation's `Expr`s by
//! [`print::js`].
//!
//! **The response in the page.** `omega_n`, `zeta` and the forcing amplitudes are computed
//! from the parameters at run time, as in `solution.rs`; the forcing is that of the general
//! case with no resonant frequency, grouped by frequency (`a cos(w t) + b sin(w t)`, a
//! constant being frequency 0). Undamped, the response is the free vibration plus `a c(t) +
//! b s(t)` per group, where `c` and `s` are the responses from rest of the template's helper
//! `$forced(wn, w, t)`, written with the half sum and half difference of the phases and smooth
//! through `w = omega_n` (no case is chosen, no digits are lost). Damped, it is the steady
//! state of each group (`$steadyState`) plus the free response (`$transient`, which chooses
//! the regime from `zeta` at run time) that makes up the initial conditions, and the undamped
//! form when `zeta` is 0. Any other forcing falls back to the derivation's general cases,
//! chosen at run time by the relative tolerance [`RESONANCE_TOLERANCE`] and by the damping
//! regime; and if the general solution cannot be evaluated in the parameters at all, the page
//! plots the response with the file's numbers, without a slider.
//!
//! **The driving frequency.** The slider sets the parameter that makes up the first nonzero
//! forcing frequency: that frequency must contain exactly one parameter with a value (`omega`,
//! or `2*omega`, where the slider still sets `omega`). Without such a parameter (no forcing
//! frequency, a number, or a frequency of several parameters) there is no slider, and the
//! page shows the file's response. The query `?omega=VALUE` sets the slider at load (clamped to
//! its range), whatever the parameter's name.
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
//! **Invariant:** no algebra. Expressions reach the template printed; the only new
//! expressions are sums and products rebuilt from the derivation's terms with local names.
//! Free text is escaped for HTML here (tera's autoescape is off in this crate).

use super::rust_code::{harmonic_groups, Names};
use super::{EmitError, Templates};
use crate::derive::{Derivation, BEATS_RELATIVE_DETUNING};
use crate::expr::{Expr, Symbol};
use crate::model::{Approximation, Motion, Parameter, System, Term};
use crate::print::{self, js_ident};
use crate::solve::{time, Case, Regime};
use crate::steps::{Condition, Equation, Rule, Stage, Step};
use serde::Serialize;
use std::collections::{BTreeMap, BTreeSet};

/// The name of the page's template.
pub(super) const TEMPLATE: &str = "html/index.html.tera";

/// The number of points of the page's uniform time grid (plot and `#peak`).
pub const PAGE_SAMPLES: usize = 2001;

/// The relative detuning below which the page (and its fallback path) treats a forcing
/// frequency as resonant.
pub const RESONANCE_TOLERANCE: f64 = 1e-9;

/// `|zeta - 1|` at or below which the damping counts as critical (as in `solution.rs`).
pub const CRITICAL_TOLERANCE: f64 = 1e-9;

/// Renders `index.html` for a derivation.
pub fn index_html(d: &Derivation, templates: &Templates) -> Result<String, EmitError> {
    templates.render(TEMPLATE, &page(d))
}

// ---------------------------------------------------------------------------------------
// Text

/// Escapes text for HTML (element content and quoted attribute values).
pub(super) fn escape_html(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c if c.is_control() && c != '\n' => out.push(' '),
            c => out.push(c),
        }
    }
    out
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

/// A unit as text: `m/s^2` reads `m/s²`, `N*m` reads `N·m`.
fn unit_text(unit: &str) -> String {
    let mut out = escape_html(unit.trim());
    for (from, to) in [
        ("^-1", "⁻¹"),
        ("^-2", "⁻²"),
        ("^-3", "⁻³"),
        ("^2", "²"),
        ("^3", "³"),
        ("*", "·"),
    ] {
        out = out.replace(from, to);
    }
    if out == "1" {
        String::new()
    } else {
        out
    }
}

/// The unit of the rate of change of a quantity in `unit`.
fn rate_unit(unit: &str) -> String {
    match unit.trim() {
        "1" | "" => "1/s".to_string(),
        u if u.contains(['/', '*', ' ']) => format!("({u})/s"),
        u => format!("{u}/s"),
    }
}

/// A decimal with 6 significant digits and no trailing zeros, `×10` notation for very large
/// or small magnitudes.
fn decimal(x: f64) -> String {
    if !x.is_finite() {
        return "NaN".to_string();
    }
    if x == 0.0 {
        return "0".to_string();
    }
    let sci = format!("{x:.5e}");
    let (mantissa, exp) = sci.split_once('e').unwrap_or((&sci, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    if (-4..6).contains(&exp) {
        let decimals = usize::try_from(5 - exp).unwrap_or(0);
        trim_zeros(&format!("{x:.decimals$}"))
    } else {
        let sign = if exp < 0 { "−" } else { "" };
        format!(
            "{} × 10<sup>{sign}{}</sup>",
            trim_zeros(mantissa).replace('-', "−"),
            exp.abs()
        )
    }
    .replace('-', "−")
}

fn trim_zeros(s: &str) -> String {
    let t = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    };
    if t == "-0" {
        "0".to_string()
    } else {
        t.to_string()
    }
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

fn value(e: &Expr) -> Option<f64> {
    e.eval_f64(&BTreeMap::new()).ok().filter(|v| v.is_finite())
}

/// A case condition as inline MathML, its relations joined by "and".
fn condition_mathml(c: &Condition) -> String {
    print::sentence::condition(&super::sentence::Html, c)
}

// ---------------------------------------------------------------------------------------
// The page

/// Everything the template needs, already printed and escaped.
#[derive(Debug, Serialize)]
struct PageContext {
    /// The title, escaped.
    title: String,
    /// The derivation file, escaped.
    file: String,
    /// The duration in s, as a number.
    duration: String,
    /// The problem statement.
    problem: ProblemContext,
    /// The solution in brief.
    solution: SolutionContext,
    /// The steps, grouped by stage.
    stages: Vec<StageContext>,
    /// The interactive part, when the response can be evaluated in the page.
    explore: Option<ExploreContext>,
    /// Why there is no interactive part, as HTML (empty when there is one).
    no_explore: String,
}

/// The problem statement.
#[derive(Debug, Serialize)]
struct ProblemContext {
    /// What moves and how it is described, HTML.
    system: String,
    /// The heading of the list of terms.
    terms_heading: String,
    /// The labelled terms (forces, moments, energies).
    terms: Vec<LabelledContext>,
    /// The approximation, HTML (empty without one).
    approximation: String,
    /// The parameters and the initial conditions.
    data: Vec<DataRow>,
    /// What is asked, HTML.
    task: String,
}

/// One labelled term: a force, a moment or an energy.
#[derive(Debug, Serialize)]
struct LabelledContext {
    /// The label, escaped.
    label: String,
    /// The term, inline MathML.
    math: String,
}

/// One row of the data table.
#[derive(Debug, Serialize)]
struct DataRow {
    /// The symbol, inline MathML.
    symbol: String,
    /// The value, inline MathML (empty without one).
    value: String,
    /// A decimal reading of the value, when it is not already one.
    decimal: String,
    /// The unit, escaped.
    unit: String,
    /// The description, escaped.
    about: String,
}

/// The solution in brief.
#[derive(Debug, Serialize)]
struct SolutionContext {
    /// The collected equation of motion and the standard form, display MathML.
    equations: Vec<String>,
    /// The natural frequency (symbolic, then with the numbers), display MathML.
    natural_frequency: Vec<String>,
    /// The natural frequency as a decimal, with its unit (empty without numbers).
    natural_frequency_decimal: String,
    /// The forcing amplitudes, display MathML.
    amplitudes: Vec<String>,
    /// The general response, case by case.
    general: Vec<CaseContext>,
    /// The response with the numbers, display MathML (empty without numbers).
    response: String,
    /// The peak of the response at the file's numbers, text (empty without numbers).
    peak: String,
}

/// One case of the general response.
#[derive(Debug, Serialize)]
struct CaseContext {
    /// The condition, inline MathML (empty for the only case).
    condition: String,
    /// `q(t) = …`, display MathML.
    response: String,
}

/// The steps of one stage.
#[derive(Debug, Serialize)]
struct StageContext {
    /// The heading.
    title: &'static str,
    /// The `id` of its section.
    id: &'static str,
    /// The number of the first step (for `<ol start>`).
    start: usize,
    /// The steps.
    steps: Vec<StepContext>,
}

/// One step.
#[derive(Debug, Serialize)]
struct StepContext {
    /// The rule id.
    rule: &'static str,
    /// The sentence, HTML.
    text: String,
    /// The condition, inline MathML (empty when the step always holds).
    condition: String,
    /// The module's equation numbers, escaped (empty without).
    cites: String,
    /// The equations, display MathML.
    equations: Vec<String>,
}

fn page(d: &Derivation) -> PageContext {
    let (explore, no_explore) = match explore(d) {
        Ok(e) => (Some(e), String::new()),
        Err(why) => (None, why),
    };
    PageContext {
        title: escape_html(&d.model.title),
        file: escape_html(&d.model.file),
        duration: number(d.model.duration),
        problem: problem(d),
        solution: solution(d),
        stages: stages(d),
        explore,
        no_explore,
    }
}

/// `f(args)` in MathML, with brackets that do not stretch (as the printer sets them around
/// short content).
fn applied(f: &str, args: &str) -> String {
    format!("<mrow>{f}<mrow><mo stretchy=\"false\">(</mo>{args}<mo stretchy=\"false\">)</mo></mrow></mrow>")
}

/// The coordinate's name as plain text for labels: `theta` reads `θ`; a name with
/// subscripts stays as written.
fn plain_name(q: &str) -> String {
    let markup = print::mathml(&Expr::var(q));
    match markup
        .strip_prefix("<mi>")
        .and_then(|rest| rest.strip_suffix("</mi>"))
    {
        Some(name) if !name.contains('<') => name.replace("&amp;", "&").replace("&lt;", "<"),
        _ => q.to_string(),
    }
}

fn q_mathml(q: &str, primes: u8) -> String {
    print::mathml(&Expr::sym(Symbol::with_primes(q, primes)))
}

fn labelled(t: &Term) -> LabelledContext {
    LabelledContext {
        label: escape_html(&t.label),
        math: inline(&print::mathml(&t.expr)),
    }
}

fn problem(d: &Derivation) -> ProblemContext {
    let m = &d.model;
    let q = &m.coordinate.symbol;
    let qm = inline(&q_mathml(q, 0));
    let unit = unit_text(&m.coordinate.unit);
    let in_unit = if unit.is_empty() {
        String::new()
    } else {
        format!(", in {unit}")
    };
    let (system, terms_heading, terms) = match (&m.system, m.coordinate.motion) {
        (System::Balance { inertia, terms }, Motion::Translation) => (
            format!(
                "A mass {} moves along {qm} (its displacement{in_unit}); {} is time in s. The forces on it in the direction of {qm}:",
                inline(&print::mathml(&inertia.expr)),
                inline("<mi>t</mi>")
            ),
            "Forces",
            terms.iter().map(labelled).collect(),
        ),
        (System::Balance { inertia, terms }, Motion::Rotation) => (
            format!(
                "A body with moment of inertia {} about its pivot turns about it; {qm} is its angle{in_unit}, and {} is time in s. The moments about the pivot:",
                inline(&print::mathml(&inertia.expr)),
                inline("<mi>t</mi>")
            ),
            "Moments",
            terms.iter().map(labelled).collect(),
        ),
        (
            System::Energy {
                kinetic,
                potential,
                dissipation,
                forces,
            },
            motion,
        ) => {
            let what = match motion {
                Motion::Translation => "displacement",
                Motion::Rotation => "angle",
            };
            let mut rows = vec![
                LabelledContext {
                    label: "kinetic energy T".to_string(),
                    math: inline(&print::mathml(&kinetic.expr)),
                },
                LabelledContext {
                    label: "potential energy V".to_string(),
                    math: inline(&print::mathml(&potential.expr)),
                },
            ];
            if let Some(dis) = dissipation {
                rows.push(LabelledContext {
                    label: "dissipation function D".to_string(),
                    math: inline(&print::mathml(&dis.expr)),
                });
            }
            rows.extend(forces.iter().map(|f| LabelledContext {
                label: format!("generalised force: {}", escape_html(&f.label)),
                math: inline(&print::mathml(&f.expr)),
            }));
            (
                format!(
                    "The system is described by its energies, in the generalised coordinate {qm} (its {what}{in_unit}); {} is time in s:",
                    inline("<mi>t</mi>")
                ),
                "Energies and generalised forces",
                rows,
            )
        }
    };
    let approximation = match m.approximation {
        Approximation::SmallAngle => {
            let qe = Expr::var(q);
            let approx = |lhs: Expr, rhs: Expr| {
                inline(&format!(
                    "<mrow>{}<mo>≈</mo>{}</mrow>",
                    print::mathml(&lhs),
                    print::mathml(&rhs)
                ))
            };
            format!(
                "The angles are small: the equation of motion is linearised about {} (the small-angle approximation {} and {}).",
                inline(&format!("<mrow>{}<mo>=</mo><mn>0</mn></mrow>", q_mathml(q, 0))),
                approx(Expr::sin(qe.clone()), qe.clone()),
                approx(Expr::cos(qe), Expr::one()),
            )
        }
        Approximation::None => String::new(),
    };
    let mut data: Vec<DataRow> = m
        .parameters
        .iter()
        .map(|p| DataRow {
            symbol: inline(&print::mathml(&Expr::var(&p.name))),
            value: p
                .value
                .as_ref()
                .map(|v| value_mathml(p.written.as_ref(), v))
                .unwrap_or_default(),
            decimal: p.value.as_ref().map(decimal_reading).unwrap_or_default(),
            unit: unit_text(&p.unit),
            about: escape_html(&p.about),
        })
        .collect();
    let (x0, v0) = match &d.initial {
        Some((a, b)) => (Some(a), Some(b)),
        None => (None, None),
    };
    let (position, velocity) = match m.coordinate.motion {
        Motion::Translation => ("initial position", "initial velocity"),
        Motion::Rotation => ("initial angle", "initial angular velocity"),
    };
    for (primes, sym, exact, written, about, unit) in [
        (
            0,
            format!("{q}0"),
            x0,
            &m.initial_position.expr,
            position,
            unit_text(&m.coordinate.unit),
        ),
        (
            1,
            "v0".to_string(),
            v0,
            &m.initial_velocity.expr,
            velocity,
            unit_text(&rate_unit(&m.coordinate.unit)),
        ),
    ] {
        let shown = exact.unwrap_or(written);
        data.push(DataRow {
            symbol: inline(&format!(
                "<mrow>{}<mo>=</mo>{}</mrow>",
                print::mathml(&Expr::var(&sym)),
                applied(&q_mathml(q, primes), "<mn>0</mn>")
            )),
            value: value_mathml(None, shown),
            decimal: decimal_reading(shown),
            unit,
            about: about.to_string(),
        });
    }
    let task = format!(
        "Find the equation of motion and the response {} for {}.",
        inline(&applied(&q_mathml(q, 0), "<mi>t</mi>")),
        inline(&format!(
            "<mrow><mn>0</mn><mo>≤</mo><mi>t</mi><mo>≤</mo><mn>{}</mn><mtext>&#xA0;s</mtext></mrow>",
            number(m.duration)
        ))
    );
    ProblemContext {
        system,
        terms_heading: terms_heading.to_string(),
        terms,
        approximation,
        data,
        task,
    }
}

/// The decimal that reads back as exactly `e`, if there is one (`8.16` for `204/25`).
fn exact_decimal(e: &Expr) -> Option<String> {
    let q = e.as_num()?;
    let text = format!("{}", value(e)?);
    crate::expr::parse_decimal(&text)
        .is_ok_and(|back| &back == q)
        .then_some(text)
}

/// A value as inline MathML: as written when that is an expression (`l/2`, `4*pi`), then
/// the exact value as a decimal where one shows it exactly (`10^-8` and `2 × 10^11` with an
/// exponent), else as printed.
fn value_mathml(written: Option<&Expr>, exact: &Expr) -> String {
    let scientific = exact.as_num().and_then(|q| {
        let v = value(exact)?;
        let text = print::sentence::plain_decimal(v);
        let back = crate::expr::parse_decimal(text.trim_start_matches('-')).ok()?;
        let back = if v < 0.0 { -back } else { back };
        (text.contains('e') && &back == q).then(|| {
            use print::sentence::Markup;
            super::sentence::Html.decimal(v)
        })
    });
    let exact_ml = match (scientific, exact_decimal(exact)) {
        (Some(ml), _) => ml,
        (None, Some(dec)) => format!("<mn>{}</mn>", dec.replace('-', "−")),
        (None, None) => print::mathml(exact),
    };
    let written_ml = written
        .filter(|w| w.as_num().is_none())
        .map(print::mathml)
        .filter(|w| *w != exact_ml);
    match written_ml {
        Some(w) => inline(&format!("<mrow>{w}<mo>=</mo>{exact_ml}</mrow>")),
        None => inline(&exact_ml),
    }
}

/// `≈ 0.785398` for a value that its decimal does not show exactly; empty otherwise.
fn decimal_reading(e: &Expr) -> String {
    match (value(e), exact_decimal(e)) {
        (Some(v), None) => format!("≈ {}", decimal(v)),
        _ => String::new(),
    }
}

fn solution(d: &Derivation) -> SolutionContext {
    let q = &d.model.coordinate.symbol;
    let step = |stage: Stage, rule: Rule| {
        d.steps
            .steps()
            .iter()
            .find(|s| s.stage == stage && s.rule == rule)
    };
    let mut equations = vec![equation_block(&d.eom.linear)];
    if let Some(s) = step(Stage::Model, Rule::StandardForm) {
        equations.extend(s.equations.iter().map(equation_block));
    }
    let natural_frequency = step(Stage::Model, Rule::NaturalFrequency)
        .map(|s| s.equations.iter().map(equation_block).collect())
        .unwrap_or_default();
    let wn = d.standard.omega_n_value.as_ref().and_then(value);
    let natural_frequency_decimal = wn
        .map(|w| {
            format!(
                "{} rad/s, a natural period of {} s",
                decimal(w),
                decimal(2.0 * std::f64::consts::PI / w)
            )
        })
        .unwrap_or_default();
    let amplitudes = d.standard.amplitudes.iter().map(equation_block).collect();
    let single = d.general.len() == 1;
    let general = d
        .general
        .iter()
        .map(|c| CaseContext {
            condition: match (&c.condition, single) {
                (Some(cond), false) => condition_mathml(cond),
                _ => String::new(),
            },
            response: response_block(q, &c.response),
        })
        .collect();
    let response = d
        .numeric
        .as_ref()
        .map(|c| response_block(q, &c.response))
        .unwrap_or_default();
    let peak = d
        .numeric
        .as_ref()
        .and_then(|_| {
            let n = PAGE_SAMPLES - 1;
            let times: Vec<f64> = (0..=n)
                .map(|i| d.model.duration * i as f64 / n as f64)
                .collect();
            let rows = crate::evaluate(d, &times).ok()?;
            let peak = rows.iter().map(|r| r.1.abs()).fold(0.0, f64::max);
            peak.is_finite().then(|| {
                let unit = unit_text(&d.model.coordinate.unit);
                format!("{} {unit}", decimal(peak)).trim().to_string()
            })
        })
        .unwrap_or_default();
    SolutionContext {
        equations,
        natural_frequency,
        natural_frequency_decimal,
        amplitudes,
        general,
        response,
        peak,
    }
}

/// `q(t) = response` as display MathML.
fn response_block(q: &str, response: &Expr) -> String {
    let lhs = applied(&q_mathml(q, 0), "<mi>t</mi>");
    block(&format!(
        "<mrow>{lhs}<mo>=</mo>{}</mrow>",
        print::mathml(response)
    ))
}

fn stage_title(stage: Stage) -> (&'static str, &'static str) {
    match stage {
        Stage::Model => ("Equation of motion", "steps-model"),
        Stage::General => ("General solution", "steps-general"),
        Stage::Numeric => ("With the numbers", "steps-numeric"),
    }
}

fn stages(d: &Derivation) -> Vec<StageContext> {
    let q = &d.model.coordinate.symbol;
    let mut out: Vec<StageContext> = Vec::new();
    let mut current = None;
    for (i, s) in d.steps.steps().iter().enumerate() {
        if current != Some(s.stage) {
            current = Some(s.stage);
            let (title, id) = stage_title(s.stage);
            // A stage that comes back (the log ends in the model stage) keeps a unique id.
            let id = if out.iter().any(|st| st.id == id) {
                ""
            } else {
                id
            };
            out.push(StageContext {
                title,
                id,
                start: i + 1,
                steps: Vec::new(),
            });
        }
        if let Some(last) = out.last_mut() {
            last.steps.push(step_context(s, q));
        }
    }
    out
}

fn step_context(s: &Step, q: &str) -> StepContext {
    StepContext {
        rule: s.rule.id(),
        text: print::sentence::sentence(&super::sentence::Html, &s.text),
        condition: s
            .condition
            .as_ref()
            .map(condition_mathml)
            .unwrap_or_default(),
        cites: s.cites.map(escape_html).unwrap_or_default(),
        equations: s
            .equations
            .iter()
            .map(
                |e| match e.lhs.as_sym().and_then(|n| lagrange_label(n.name(), q)) {
                    Some(label) => block(&format!(
                        "<mrow>{label}<mo>=</mo>{}</mrow>",
                        print::mathml(&e.rhs)
                    )),
                    None => equation_block(e),
                },
            )
            .collect(),
    }
}

/// MathML for the left sides of the Lagrange step (named `dT/dq'`, …).
fn lagrange_label(name: &str, q: &str) -> Option<String> {
    let qt = q_mathml(q, 0);
    let qd = q_mathml(q, 1);
    let partial = |f: &str, x: &str| {
        format!("<mfrac><mrow><mo>∂</mo><mi>{f}</mi></mrow><mrow><mo>∂</mo>{x}</mrow></mfrac>")
    };
    let table = [
        (format!("dT/d{q}'"), partial("T", &qd)),
        (
            format!("d/dt(dT/d{q}')"),
            format!(
                "<mrow><mfrac><mi>d</mi><mrow><mi>d</mi><mi>t</mi></mrow></mfrac>{}</mrow>",
                partial("T", &qd)
            ),
        ),
        (format!("dT/d{q}"), partial("T", &qt)),
        (format!("dV/d{q}"), partial("V", &qt)),
        (format!("dD/d{q}'"), partial("D", &qd)),
    ];
    table.into_iter().find(|(n, _)| n == name).map(|(_, l)| l)
}

// ---------------------------------------------------------------------------------------
// The interactive part

/// The slider, the readouts, the plot and the animation.
#[derive(Debug, Serialize)]
struct ExploreContext {
    /// `translation` or `rotation`.
    motion: &'static str,
    /// The coordinate, inline MathML.
    q: String,
    /// The coordinate's unit, escaped (may be empty).
    unit: String,
    /// The driving-frequency slider, if there is a driving parameter.
    slider: Option<SliderContext>,
    /// The generated script: the model's data and functions.
    script: ScriptContext,
    /// The number of grid points.
    samples: usize,
    /// The duration, as a number.
    duration: String,
}

/// The driving-frequency slider.
#[derive(Debug, Serialize)]
struct SliderContext {
    /// The parameter, inline MathML.
    symbol: String,
    /// Its unit, escaped.
    unit: String,
    /// The range and step, as numbers.
    min: String,
    /// The upper end.
    max: String,
    /// The step of the slider (the number field takes any value).
    step: String,
    /// The file's value, as a number.
    value: String,
    /// True when the forcing frequency is the parameter itself (then "set to omega_n" is
    /// offered).
    is_frequency: bool,
}

/// The generated part of the script.
#[derive(Debug, Serialize)]
struct ScriptContext {
    /// `"name": value` entries of the parameters' values.
    defaults: Vec<String>,
    /// The initial position, a JavaScript expression.
    q0: String,
    /// The initial velocity, a JavaScript expression.
    v0: String,
    /// The key of the driving parameter, a string literal, or `null`.
    drive: String,
    /// The coordinate's name, a string literal.
    q: String,
    /// The coordinate's unit, a string literal.
    unit: String,
    /// The motion, a string literal.
    motion: String,
    /// The duration, a number.
    duration: String,
    /// The number of grid points.
    samples: usize,
    /// The beats threshold, a number.
    beats: String,
    /// The resonance tolerance, a number.
    tolerance: String,
    /// The tolerance of critical damping, a number.
    critical: String,
    /// How the response is computed (comment lines).
    method: Vec<String>,
    /// `$omegaN`.
    omega_n: JsFunction,
    /// `$zeta` (0 without damping).
    zeta: JsFunction,
    /// `$response`.
    response: JsFunction,
    /// `$forcing`.
    forcing: JsFunction,
    /// `$groups`.
    groups: JsFunction,
}

/// The body of a generated function of `($P, $q0, $v0, t)`.
#[derive(Debug, Serialize, Default)]
struct JsFunction {
    /// Statements.
    lines: Vec<String>,
    /// The returned expression.
    value: String,
}

/// The bindings a generated function can draw on, and a builder of function bodies.
struct Scope {
    /// Parameter locals: (local symbol, key of `$P`).
    params: Vec<(Symbol, String)>,
    /// The general solution's symbols for `q(0)` and `q'(0)`.
    q0: Symbol,
    v0: Symbol,
    /// Definitions in order: `omega_n`, then the amplitudes (values in parameter locals).
    defs: Vec<(Symbol, Expr)>,
}

/// A statement of a function body with the symbols it reads and the names it declares.
struct Line {
    text: String,
    reads: BTreeSet<Symbol>,
    binds: Vec<Symbol>,
}

impl Scope {
    /// A function body returning `value` (which reads `reads`) after `helpers`, with exactly
    /// the bindings that are needed. Errors name a symbol that nothing binds.
    fn function(
        &self,
        helpers: &[Line],
        value: String,
        reads: BTreeSet<Symbol>,
    ) -> Result<JsFunction, String> {
        let t = time();
        let mut needed: BTreeSet<Symbol> = reads;
        for h in helpers {
            needed.extend(h.reads.iter().cloned());
        }
        // Definitions read parameters (and earlier definitions): close over them.
        let mut defs_used: Vec<bool> = Vec::with_capacity(self.defs.len());
        for (sym, def) in self.defs.iter().rev() {
            let used = needed.contains(sym);
            if used {
                needed.extend(def.symbols());
            }
            defs_used.push(used);
        }
        defs_used.reverse();
        let mut lines = Vec::new();
        let mut bound: BTreeSet<Symbol> = [t].into_iter().collect();
        for (local, key) in &self.params {
            if needed.contains(local) {
                lines.push(format!(
                    "const {} = $P[{}];",
                    js_ident(local),
                    js_string(key)
                ));
                bound.insert(local.clone());
            }
        }
        for (sym, arg) in [(&self.q0, "$q0"), (&self.v0, "$v0")] {
            if needed.contains(sym) && !bound.contains(sym) {
                lines.push(format!("const {} = {arg};", js_ident(sym)));
                bound.insert(sym.clone());
            }
        }
        for ((sym, def), used) in self.defs.iter().zip(defs_used) {
            if used {
                lines.push(format!("const {} = {};", js_ident(sym), print::js(def)));
                bound.insert(sym.clone());
            }
        }
        for h in helpers {
            lines.push(h.text.clone());
            bound.extend(h.binds.iter().cloned());
        }
        if let Some(s) = needed.iter().find(|s| !bound.contains(s)) {
            return Err(format!(
                "The response uses <code>{}</code>, which is neither a parameter nor defined.",
                escape_html(&s.to_string())
            ));
        }
        Ok(JsFunction { lines, value })
    }
}

/// The general case with the forcing frequencies as written: the one with the fewest
/// resonant frequencies (the first such).
fn base_case(general: &[Case]) -> Option<&Case> {
    general
        .iter()
        .min_by_key(|c| c.frequencies.iter().filter(|f| f.multiplicity > 0).count())
}

/// The nice number at or above `x > 0`: 1, 2, 2.5 or 5 times a power of ten.
fn nice_ceil(x: f64) -> f64 {
    let exp = x.log10().floor() as i32;
    let scaled = |m: f64| {
        if exp >= 0 {
            m * 10f64.powi(exp)
        } else {
            m / 10f64.powi(-exp)
        }
    };
    [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .map(scaled)
        .find(|v| *v >= x)
        .unwrap_or_else(|| scaled(10.0))
}

fn explore(d: &Derivation) -> Result<ExploreContext, String> {
    let m = &d.model;
    let missing = m.missing_values();
    if !missing.is_empty() {
        return Err(format!(
            "Some parameters have no value in the file ({}), so there is nothing to plot or animate.",
            missing
                .iter()
                .map(|n| inline(&print::mathml(&Expr::var(n))))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    let (Some((x0, v0)), Some(wn_value)) = (&d.initial, d.standard.omega_n_value.as_ref()) else {
        return Err("The response has no numbers, so there is nothing to plot.".to_string());
    };
    let duration = m.duration;
    if !(duration.is_finite() && duration > 0.0) {
        return Err("The duration is not a positive number of seconds.".to_string());
    }
    let parametric = base_case(&d.general)
        .ok_or_else(|| "The derivation has no general solution.".to_string())
        .and_then(|base| Ok((base, parametric(d, base)?)));
    let (script, slider) = match parametric {
        Ok((base, functions)) => {
            let drive = drive_param(d, base).map(|(p, _)| p);
            (
                script(d, x0, v0, drive, functions),
                slider(d, base, wn_value),
            )
        }
        Err(why) => match numeric(d) {
            Some(functions) => (script(d, x0, v0, None, functions), None),
            None => return Err(why),
        },
    };
    let unit = unit_text(&m.coordinate.unit);
    Ok(ExploreContext {
        motion: motion_word(m.coordinate.motion),
        q: inline(&q_mathml(&m.coordinate.symbol, 0)),
        unit,
        slider,
        script,
        samples: PAGE_SAMPLES,
        duration: number(duration),
    })
}

fn motion_word(motion: Motion) -> &'static str {
    match motion {
        Motion::Translation => "translation",
        Motion::Rotation => "rotation",
    }
}

/// The nonzero forcing frequencies of the base case, in order.
fn frequencies(base: &Case) -> Vec<Expr> {
    match harmonic_groups(&base.forcing) {
        Some(groups) => groups.into_iter().map(|(w, _, _)| w).collect::<Vec<_>>(),
        None => base
            .frequencies
            .iter()
            .map(|f| f.frequency.clone())
            .collect(),
    }
    .into_iter()
    .filter(|w| !w.is_zero())
    .collect()
}

/// The driving parameter: the only parameter with a value in the first nonzero forcing
/// frequency, with that frequency.
fn drive_param<'a>(d: &'a Derivation, base: &Case) -> Option<(&'a Parameter, Expr)> {
    let first = frequencies(base).into_iter().next()?;
    let in_freq = first.symbols();
    let mut candidates = d
        .model
        .parameters
        .iter()
        .filter(|p| p.value.is_some() && in_freq.contains(&Symbol::new(&p.name)));
    match (candidates.next(), candidates.next()) {
        (Some(p), None) => Some((p, first)),
        _ => None,
    }
}

fn slider(d: &Derivation, base: &Case, wn: &Expr) -> Option<SliderContext> {
    let (p, first) = drive_param(d, base)?;
    let w0 = p.value.as_ref().and_then(value)?;
    let wn = value(wn)?;
    let top = (2.0 * wn).max(1.25 * w0.abs());
    if !(top.is_finite() && top > 0.0) {
        return None;
    }
    let max = nice_ceil(top);
    let step = max / 1000.0;
    Some(SliderContext {
        symbol: inline(&print::mathml(&Expr::var(&p.name))),
        unit: unit_text(&p.unit),
        min: "0".to_string(),
        max: number(max),
        step: number(step),
        value: number(w0),
        is_frequency: first.as_sym() == Some(&Symbol::new(&p.name)),
    })
}

/// The generated functions of the script, with the description of the method.
struct Functions {
    method: Vec<String>,
    omega_n: JsFunction,
    zeta: JsFunction,
    response: JsFunction,
    forcing: JsFunction,
    groups: JsFunction,
}

/// The functions in the parameters, from the general solution (see the module docs).
fn parametric(d: &Derivation, base: &Case) -> Result<Functions, String> {
    let m = &d.model;
    let t = time();
    let q0_sym = Symbol::new(&format!("{}0", m.coordinate.symbol));
    let v0_sym = Symbol::new("v0");
    let omega_n_sym = Symbol::new("omega_n");
    let mut generic: Vec<Symbol> = vec![omega_n_sym.clone()];
    generic.extend(
        d.standard
            .amplitudes
            .iter()
            .filter_map(|a| a.lhs.as_sym().cloned()),
    );
    generic.push(q0_sym.clone());
    generic.push(v0_sym.clone());
    let zeta_sym = Symbol::new("zeta");
    if d.damping.is_some() {
        generic.extend([zeta_sym.clone(), Symbol::new("omega_d")]);
    }

    // Parameter locals: their own identifiers unless a symbol of the general solution has
    // taken it; such a parameter may only feed the definitions.
    let mut names = Names::default();
    names.take(&js_ident(&t));
    for g in &generic {
        names.take(&js_ident(g));
    }
    let forcing_symbols: BTreeSet<Symbol> =
        d.general.iter().flat_map(|c| c.forcing.symbols()).collect();
    let mut rename_defs: BTreeMap<Symbol, Expr> = BTreeMap::new();
    let mut rename_body: BTreeMap<Symbol, Expr> = BTreeMap::new();
    let mut params = Vec::new();
    for p in &m.parameters {
        let sym = Symbol::new(&p.name);
        if generic.contains(&sym) && forcing_symbols.contains(&sym) {
            return Err(format!(
                "The parameter <code>{}</code> has the name of a symbol of the general solution and appears in its forcing, so the page cannot evaluate the response.",
                escape_html(&p.name)
            ));
        }
        let local_sym = Symbol::new(&names.fresh(&js_ident(&sym)));
        if local_sym != sym {
            rename_defs.insert(sym.clone(), Expr::sym(local_sym.clone()));
            if !generic.contains(&sym) {
                rename_body.insert(sym.clone(), Expr::sym(local_sym.clone()));
            }
        }
        params.push((local_sym, p.name.clone()));
    }
    let renamed = |e: &Expr, map: &BTreeMap<Symbol, Expr>| {
        if map.is_empty() {
            e.clone()
        } else {
            e.subs(map)
        }
    };
    let mut defs = vec![(
        omega_n_sym.clone(),
        renamed(&d.standard.omega_n, &rename_defs),
    )];
    if let Some(damping) = &d.damping {
        defs.push((zeta_sym.clone(), renamed(&damping.zeta, &rename_defs)));
    }
    for a in &d.standard.amplitudes {
        if let Some(sym) = a.lhs.as_sym() {
            defs.push((sym.clone(), renamed(&a.rhs, &rename_defs)));
        }
    }
    let scope = Scope {
        params,
        q0: q0_sym.clone(),
        v0: v0_sym.clone(),
        defs,
    };
    let body = |e: &Expr| renamed(e, &rename_body);
    let expr_fn = |helpers: &[Line], e: &Expr| scope.function(helpers, print::js(e), e.symbols());

    let wn = Expr::sym(omega_n_sym.clone());
    let omega_n = expr_fn(&[], &wn)?;
    let forcing = expr_fn(&[], &body(&base.forcing))?;

    let zeta = match d.damping {
        Some(_) => expr_fn(&[], &Expr::sym(zeta_sym.clone()))?,
        None => JsFunction {
            lines: Vec::new(),
            value: "0".to_string(),
        },
    };
    let damped = d.damping.is_some() && !d.eom.damping.is_zero();
    let g = GenericSymbols {
        omega_n: &omega_n_sym,
        zeta: &zeta_sym,
        q0: &q0_sym,
        v0: &v0_sym,
    };
    let q = &m.coordinate.symbol;
    let mut method = Vec::new();
    let harmonic = harmonic_groups(&body(&base.forcing)).filter(|g| !g.is_empty());
    let (response, groups_fn) = match harmonic {
        Some(groups) => {
            let mut entries = Vec::new();
            let mut entry_reads = BTreeSet::new();
            for (w, a, b) in &groups {
                entries.push(format!(
                    "{{ w: {}, a: {}, b: {} }}",
                    print::js(w),
                    print::js(a),
                    print::js(b)
                ));
                for e in [w, a, b] {
                    entry_reads.extend(e.symbols());
                }
            }
            let groups_fn =
                scope.function(&[], format!("[{}]", entries.join(", ")), entry_reads)?;
            let undamped = undamped_body(&groups, &g);
            let response = if damped {
                let body = damped_body(&groups, &g);
                method.extend(damped_method(q));
                if groups.iter().any(|(w, _, _)| !w.is_zero()) {
                    // With the damper removed at run time the steady state is singular at
                    // resonance: the undamped response, smooth through it, takes over.
                    let mut helpers = undamped.helpers;
                    helpers.extend(body.helpers);
                    let mut reads = undamped.value.symbols();
                    reads.extend(body.value.symbols());
                    reads.insert(zeta_sym.clone());
                    method.push("With zeta = 0 the undamped response is used instead.".to_string());
                    let value = format!(
                        "{} === 0 ? {} : {}",
                        js_ident(&zeta_sym),
                        print::js(&undamped.value),
                        print::js(&body.value)
                    );
                    scope.function(&helpers, value, reads)?
                } else {
                    scope.function(&body.helpers, print::js(&body.value), body.value.symbols())?
                }
            } else {
                method.extend(undamped_method(q));
                scope.function(
                    &undamped.helpers,
                    print::js(&undamped.value),
                    undamped.value.symbols(),
                )?
            };
            (response, groups_fn)
        }
        None => fallback(d, base, &scope, &body, &mut method)?,
    };
    Ok(Functions {
        method,
        omega_n,
        zeta,
        response,
        forcing,
        groups: groups_fn,
    })
}

/// The functions of time alone, from the numeric case: the page can still plot and animate
/// the file's response when the general solution cannot be evaluated in the parameters.
fn numeric(d: &Derivation) -> Option<Functions> {
    let case = d.numeric.as_ref()?;
    let t = time();
    let only_t = |e: &Expr| e.symbols().iter().all(|s| *s == t);
    let (wn, forcing) = (
        d.standard.omega_n_value.as_ref()?,
        d.standard.forcing_value.as_ref()?,
    );
    if ![&case.response, wn, forcing].into_iter().all(only_t) {
        return None;
    }
    let frequencies: Vec<&Expr> = case.frequencies.iter().map(|f| &f.frequency).collect();
    if frequencies.iter().any(|w| w.has_symbols()) {
        return None;
    }
    let function = |value: String| JsFunction {
        lines: Vec::new(),
        value,
    };
    let entries: Vec<String> = frequencies
        .iter()
        .map(|w| format!("{{ w: {}, a: null, b: null }}", print::js(w)))
        .collect();
    let zeta = match d.damping.as_ref().map(|dm| dm.zeta_value.as_ref()) {
        None => Expr::zero(),
        Some(Some(z)) if only_t(z) => z.clone(),
        Some(_) => return None,
    };
    Some(Functions {
        method: vec!["The response with the file's numbers (there is no slider).".to_string()],
        omega_n: function(print::js(wn)),
        zeta: function(print::js(&zeta)),
        response: function(print::js(&case.response)),
        forcing: function(print::js(forcing)),
        groups: function(format!("[{}]", entries.join(", "))),
    })
}

/// The script's context: the data of the model and its functions.
fn script(
    d: &Derivation,
    x0: &Expr,
    v0: &Expr,
    drive: Option<&Parameter>,
    f: Functions,
) -> ScriptContext {
    let m = &d.model;
    let defaults = m
        .parameters
        .iter()
        .map(|p| {
            let v = p.value.as_ref().map_or("NaN".to_string(), print::js);
            format!("{}: {v}", js_string(&p.name))
        })
        .collect();
    ScriptContext {
        defaults,
        q0: print::js(x0),
        v0: print::js(v0),
        drive: drive.map_or("null".to_string(), |p| js_string(&p.name)),
        q: js_string(&plain_name(&m.coordinate.symbol)),
        unit: js_string(&m.coordinate.unit),
        motion: js_string(motion_word(m.coordinate.motion)),
        duration: number(m.duration),
        samples: PAGE_SAMPLES,
        beats: number(BEATS_RELATIVE_DETUNING),
        tolerance: number(RESONANCE_TOLERANCE),
        critical: number(CRITICAL_TOLERANCE),
        method: f.method,
        omega_n: f.omega_n,
        zeta: f.zeta,
        response: f.response,
        forcing: f.forcing,
        groups: f.groups,
    }
}

/// The symbols of the general solution that the helper paths use.
struct GenericSymbols<'a> {
    omega_n: &'a Symbol,
    zeta: &'a Symbol,
    q0: &'a Symbol,
    v0: &'a Symbol,
}

/// The helper statements of a response and the response in their names.
struct HelperBody {
    helpers: Vec<Line>,
    value: Expr,
}

/// The undamped response from the free vibration and `$forced`, smooth through resonance:
/// `q0 cos(omega_n t) + (v0/omega_n) sin(omega_n t) + sum of a c(t) + b s(t)`.
fn undamped_body(groups: &[(Expr, Expr, Expr)], g: &GenericSymbols) -> HelperBody {
    let t = time();
    let wn = Expr::sym(g.omega_n.clone());
    let (sn, cn) = (Symbol::new("$sn"), Symbol::new("$cn"));
    let wnt = Expr::mul([wn.clone(), Expr::time()]);
    let mut helpers = vec![Line {
        text: format!(
            "const $sn = {}, $cn = {};",
            print::js(&Expr::sin(wnt.clone())),
            print::js(&Expr::cos(wnt))
        ),
        reads: [g.omega_n.clone(), t.clone()].into_iter().collect(),
        binds: vec![sn.clone(), cn.clone()],
    }];
    let mut position = vec![
        Expr::mul([Expr::sym(g.q0.clone()), Expr::sym(cn)]),
        Expr::mul([Expr::sym(g.v0.clone()), Expr::sym(sn), Expr::powi(&wn, -1)]),
    ];
    for (j, (w, a, b)) in groups.iter().enumerate() {
        let (c, s) = (format!("$c{}", j + 1), format!("$s{}", j + 1));
        let mut reads: BTreeSet<Symbol> = w.symbols();
        reads.extend([g.omega_n.clone(), t.clone()]);
        helpers.push(Line {
            text: format!(
                "const [{c}, {s}] = $forced({}, {}, {});",
                js_ident(g.omega_n),
                print::js(w),
                js_ident(&t)
            ),
            reads,
            binds: vec![Symbol::new(&c), Symbol::new(&s)],
        });
        if !a.is_zero() {
            position.push(Expr::mul([a.clone(), Expr::var(&c)]));
        }
        if !b.is_zero() {
            position.push(Expr::mul([b.clone(), Expr::var(&s)]));
        }
    }
    HelperBody {
        helpers,
        value: Expr::add(position),
    }
}

/// The damped response from the template's helpers: the steady state of each forcing group
/// (`$steadyState`) plus the free response (`$transient`) that makes up the initial
/// conditions, as in `solution.rs`.
fn damped_body(groups: &[(Expr, Expr, Expr)], g: &GenericSymbols) -> HelperBody {
    let t = time();
    let (wn, zeta) = (js_ident(g.omega_n), js_ident(g.zeta));
    let mut helpers = Vec::new();
    let mut position = Vec::new();
    let mut start_x = vec![Expr::sym(g.q0.clone())];
    let mut start_v = vec![Expr::sym(g.v0.clone())];
    for (j, (w, a, b)) in groups.iter().enumerate() {
        let [xp, xp0, vp0] = ["$p", "$p0_", "$pv0_"].map(|base| format!("{base}{}", j + 1));
        let mut reads: BTreeSet<Symbol> = [g.omega_n.clone(), g.zeta.clone(), t.clone()]
            .into_iter()
            .collect();
        for e in [w, a, b] {
            reads.extend(e.symbols());
        }
        helpers.push(Line {
            text: format!(
                "const [{xp}, {xp0}, {vp0}] = $steadyState({wn}, {zeta}, {}, {}, {}, {});",
                print::js(w),
                print::js(a),
                print::js(b),
                js_ident(&t)
            ),
            reads,
            binds: [&xp, &xp0, &vp0].map(|n| Symbol::new(n)).to_vec(),
        });
        position.push(Expr::var(&xp));
        start_x.push(Expr::neg(&Expr::var(&xp0)));
        start_v.push(Expr::neg(&Expr::var(&vp0)));
    }
    let (start_x, start_v) = (Expr::add(start_x), Expr::add(start_v));
    let mut reads: BTreeSet<Symbol> = [g.omega_n.clone(), g.zeta.clone(), t.clone()]
        .into_iter()
        .collect();
    reads.extend(start_x.symbols());
    reads.extend(start_v.symbols());
    helpers.push(Line {
        text: format!(
            "const $h = $transient({wn}, {zeta}, {}, {}, {});",
            print::js(&start_x),
            print::js(&start_v),
            js_ident(&t)
        ),
        reads,
        binds: vec![Symbol::new("$h")],
    });
    position.insert(0, Expr::var("$h"));
    HelperBody {
        helpers,
        value: Expr::add(position),
    }
}

fn undamped_method(q: &str) -> Vec<String> {
    vec![
        format!("{q}(t) = {q}0 cos(omega_n t) + (v0/omega_n) sin(omega_n t)"),
        "       + the sum over the forcing groups a cos(w t) + b sin(w t) of a c(t) + b s(t),"
            .to_string(),
        "with c and s the responses from rest of $forced, smooth through w = omega_n.".to_string(),
    ]
}

fn damped_method(q: &str) -> Vec<String> {
    vec![
        format!("{q}(t) = x_h(t) + the sum over the forcing groups a cos(w t) + b sin(w t) of x_p(t),"),
        "with x_p the steady state of the group ($steadyState, finite at w = omega_n since zeta > 0)"
            .to_string(),
        format!("and x_h the free response ($transient) from {q}0 - sum of x_p(0), v0 - sum of x_p'(0)."),
    ]
}

/// The response from the general cases, chosen at run time: a frequency within a relative
/// [`RESONANCE_TOLERANCE`] of `omega_n` selects the case where it is resonant.
fn fallback(
    d: &Derivation,
    base: &Case,
    scope: &Scope,
    body: &dyn Fn(&Expr) -> Expr,
    method: &mut Vec<String>,
) -> Result<(JsFunction, JsFunction), String> {
    let wn = Expr::var("omega_n");
    let mut value = String::new();
    let mut reads = BTreeSet::new();
    let mut arms = 0;
    for case in d.general.iter().filter(|c| !std::ptr::eq(*c, base)) {
        if case.frequencies.len() != base.frequencies.len() {
            return Err("The general cases have different forcing groups.".to_string());
        }
        let mut tests = Vec::new();
        if case.regime != base.regime {
            reads.insert(Symbol::new("zeta"));
            tests.push(match case.regime {
                Regime::CriticallyDamped => {
                    format!("Math.abs(zeta - 1) <= {}", number(CRITICAL_TOLERANCE))
                }
                Regime::Overdamped => "zeta > 1".to_string(),
                Regime::Underdamped => "zeta < 1".to_string(),
                Regime::Undamped => {
                    return Err("An undamped case is among the damped ones.".to_string())
                }
            });
        }
        for (f, fb) in case.frequencies.iter().zip(&base.frequencies) {
            if f.multiplicity != fb.multiplicity {
                let w = body(&fb.frequency);
                reads.extend(w.symbols());
                reads.insert(Symbol::new("omega_n"));
                tests.push(format!(
                    "Math.abs({}) <= {} * omega_n",
                    print::js(&Expr::sub(&w, &wn)),
                    number(RESONANCE_TOLERANCE)
                ));
            }
        }
        if tests.is_empty() {
            return Err("A general case differs from the others in no frequency.".to_string());
        }
        let x = body(&case.response);
        reads.extend(x.symbols());
        value.push_str(&format!("{} ? ({}) : ", tests.join(" && "), print::js(&x)));
        arms += 1;
    }
    let x = body(&base.response);
    reads.extend(x.symbols());
    value.push_str(&format!("({})", print::js(&x)));
    method.push(if arms > 0 {
        format!("The general cases, chosen at run time: a frequency within a relative {} of omega_n counts as resonance.", number(RESONANCE_TOLERANCE))
    } else {
        "The general response, with the parameters' values.".to_string()
    });
    let response = scope.function(&[], value, reads)?;
    let mut entry_reads = BTreeSet::new();
    let entries: Vec<String> = base
        .frequencies
        .iter()
        .map(|f| {
            let w = body(&f.frequency);
            entry_reads.extend(w.symbols());
            format!("{{ w: {}, a: null, b: null }}", print::js(&w))
        })
        .collect();
    let groups = scope.function(&[], format!("[{}]", entries.join(", ")), entry_reads)?;
    Ok((response, groups))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_with_exponents_are_shown_with_a_power_of_ten() {
        let tiny = Expr::num(crate::expr::Rational::new(1.into(), 100_000_000.into()));
        let ml = value_mathml(None, &tiny);
        assert!(ml.contains("<msup><mn>10</mn><mn>−8</mn></msup>"), "{ml}");
        let big = Expr::int(200_000_000_000);
        assert!(value_mathml(None, &big).contains("<mn>2</mn><mo>×</mo>"));
        // A short decimal stays as it is.
        assert_eq!(
            value_mathml(None, &Expr::ratio(1, 100)),
            "<math><mn>0.01</mn></math>"
        );
    }

    #[test]
    fn escapes() {
        assert_eq!(
            escape_html("a < b & \"c\" 'd' >"),
            "a &lt; b &amp; &quot;c&quot; &#39;d&#39; &gt;"
        );
        assert_eq!(js_string("</script>"), "\"\\u003c/script\\u003e\"");
        assert_eq!(unit_text("m/s^2"), "m/s²");
        assert_eq!(unit_text("N*m"), "N·m");
    }

    #[test]
    fn numbers() {
        assert_eq!(decimal(0.299271873), "0.299272");
        assert_eq!(decimal(-1.5e-9), "−1.5 × 10<sup>−9</sup>");
        assert_eq!(decimal(10.0), "10");
        assert_eq!(nice_ceil(15.7), 20.0);
        assert_eq!(nice_ceil(2.5), 2.5);
        assert_eq!(nice_ceil(2.0), 2.0);
        assert_eq!(nice_ceil(0.21), 0.25);
        assert_eq!(number(0.02), "0.02");
        assert_eq!(number(1e-9), "1e-9");
        assert_eq!(number(20.0), "20");
    }

    const SPRING_MASS: &str = r#"
name = "spring_mass"
title = "Spring & mass <test>"
[coordinate]
symbol = "x"
unit = "m"
motion = "translation"
[parameters]
k     = { value = "1000", unit = "N/m",   about = "spring stiffness" }
m     = { value = "10",   unit = "kg",    about = "mass" }
F0    = { value = "100",  unit = "N",     about = "force amplitude" }
omega = { value = "8.16", unit = "rad/s", about = "driving frequency" }
[initial]
position = "0.01"
velocity = "0.01"
[balance]
inertia = "m"
terms = [
  { label = "spring", expr = "-k*x" },
  { label = "applied force", expr = "F0*cos(omega*t)" },
]
"#;

    fn page_of(src: &str) -> String {
        let d = crate::report::derive_source("test.toml", src).unwrap_or_else(|e| panic!("{e}"));
        let templates = Templates::new().expect("templates");
        index_html(&d, &templates).expect("the page")
    }

    #[test]
    fn escapes_the_title_and_has_a_slider() {
        let html = page_of(SPRING_MASS);
        assert!(html.contains("<h1>Spring &amp; mass &lt;test&gt;</h1>"));
        assert!(
            html.contains("id=\"omega-slider\" min=\"0\" max=\"20\" step=\"0.02\" value=\"8.16\"")
        );
        assert!(html.contains("drive: \"omega\","));
        assert!(html.contains("const [$c1, $s1] = $forced(omega_n, omega, t);"));
    }

    #[test]
    fn without_values_there_is_nothing_to_explore() {
        let src = SPRING_MASS.replace("omega = { value = \"8.16\", ", "omega = { ");
        let html = page_of(&src);
        assert!(html.contains("Some parameters have no value in the file"));
        assert!(!html.contains("<script>\n(function () {\n  \"use strict\";\n\n"));
        assert!(!html.contains("id=\"omega-slider\""));
    }

    #[test]
    fn a_parameter_named_like_a_symbol_of_the_solution_is_renamed() {
        // `v0` is the general solution's initial velocity; the parameter keeps its own local.
        let src = SPRING_MASS
            .replace("m     = { value = \"10\",", "v0    = { value = \"10\",")
            .replace("inertia = \"m\"", "inertia = \"v0\"");
        let html = page_of(&src);
        assert!(html.contains("const v0_ = $P[\"v0\"];"), "{html}");
        assert!(html.contains("const omega_n = Math.sqrt(k / v0_);"));
        assert!(html.contains("const v0 = $v0;"));
    }

    #[test]
    fn a_frequency_of_a_multiple_of_a_parameter_still_gets_a_slider() {
        let src = SPRING_MASS.replace("F0*cos(omega*t)", "F0*sin(2*omega*t)");
        let html = page_of(&src);
        assert!(html.contains("drive: \"omega\","));
        assert!(html.contains("$forced(omega_n, 2 * omega, t)"));
        assert!(!html.contains("id=\"to-resonance\""));
    }

    #[test]
    fn a_frequency_of_two_parameters_has_no_slider() {
        let src = SPRING_MASS
            .replace("F0*cos(omega*t)", "F0*cos((omega + w2)*t)")
            .replace(
                "[initial]",
                "w2 = { value = \"1\", unit = \"rad/s\" }\n[initial]",
            );
        let html = page_of(&src);
        assert!(html.contains("drive: null,"), "{html}");
        assert!(!html.contains("id=\"omega-slider\""));
        assert!(html.contains("[{ w: omega + w2, a: f0, b: 0 }]"));
    }

    #[test]
    fn a_damped_system_gets_the_damped_helpers() {
        let src = SPRING_MASS
            .replace(
                "  { label = \"spring\", expr = \"-k*x\" },",
                "  { label = \"spring\", expr = \"-k*x\" },\n  { label = \"damper\", expr = \"-c*x'\" },",
            )
            .replace(
                "[initial]",
                "c = { value = \"20\", unit = \"N*s/m\" }\n[initial]",
            );
        let html = page_of(&src);
        assert!(html.contains("id=\"omega-slider\""), "{html}");
        assert!(html.contains("const zeta = (1 / 2) * c / Math.sqrt(k * m);"));
        assert!(html.contains(
            "const [$p1, $p0_1, $pv0_1] = $steadyState(omega_n, zeta, omega, f0, 0, t);"
        ));
        assert!(
            html.contains("const $h = $transient(omega_n, zeta, -$p0_1 + x0, -$pv0_1 + v0, t);")
        );
        assert!(html.contains("return zeta === 0 ? "));
    }

    #[test]
    fn without_a_parametric_form_the_file_numbers_are_plotted() {
        // A parameter named like the natural frequency in the forcing: the general solution
        // cannot be evaluated in the parameters, the numeric response still can.
        let src = SPRING_MASS
            .replace("omega = {", "omega_n = {")
            .replace("F0*cos(omega*t)", "F0*cos(omega_n*t)");
        let html = page_of(&src);
        assert!(html.contains("id=\"plot\""), "{html}");
        assert!(!html.contains("id=\"omega-slider\""));
        assert!(html.contains("The response with the file's numbers (there is no slider)."));
    }
}

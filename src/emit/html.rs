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

// ---------------------------------------------------------------------------------------
// Text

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
    /// A `[drive]` waveform: the response harmonic by harmonic.
    fourier: Option<FourierPage>,
}

/// The response to a `[drive]` waveform, harmonic by harmonic.
#[derive(Debug, Serialize)]
struct FourierPage {
    /// The sentence of the step `harmonic-response`, HTML.
    note: String,
    /// The bar chart of the amplitudes, inline SVG.
    chart: String,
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
    /// True for the case that the file's numbers select.
    applies: bool,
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
    let mut problem = problem(d);
    if let Some(f) = &d.fourier {
        let count = f.terms.len();
        problem.terms.push(LabelledContext {
            label: escape_html(&f.label),
            math: format!(
                "a {} wave of peak value {} and period {}, replaced by the first {count} nonzero term{} of its Fourier series",
                f.waveform.name(),
                inline(&print::mathml(&f.amplitude)),
                inline(&print::mathml(&f.period)),
                if count == 1 { "" } else { "s" }
            ),
        });
    }
    PageContext {
        fourier: fourier_page(d),
        title: escape_html(&d.model.title),
        file: escape_html(&d.model.file),
        duration: number(d.model.duration),
        problem,
        solution: solution(d),
        stages: stages(d),
        explore,
        no_explore,
    }
}

/// The bar chart of the response's amplitude per harmonic (the harmonic nearest resonance in
/// red), from `Derivation::fourier`.
fn fourier_page(d: &Derivation) -> Option<FourierPage> {
    let f = d.fourier.as_ref()?;
    let step = d
        .steps
        .steps()
        .iter()
        .find(|s| s.rule == crate::steps::Rule::HarmonicResponse)?;
    let note = print::sentence::sentence(&super::sentence::Html, &step.text);
    let bars: Vec<(u32, f64)> = f
        .terms
        .iter()
        .filter_map(|t| t.amplitude_value.map(|x| (t.n, x)))
        .collect();
    let top = bars.iter().map(|b| b.1).fold(0.0, f64::max);
    if !(top.is_finite() && top > 0.0) {
        return Some(FourierPage {
            note,
            chart: String::new(),
        });
    }
    let y_max = nice_ceil(top);
    let n_max = f.terms.last().map_or(1, |t| t.n) + 1;
    let (left, right, top_px, bottom) = (70.0, 940.0, 20.0, 250.0);
    let x_of = |n: f64| left + (right - left) * n / f64::from(n_max);
    let y_of = |v: f64| bottom - (bottom - top_px) * v / y_max;
    let unit = unit::html(&d.model.coordinate.unit);
    let mut svg = format!(
        "<svg class=\"bars\" viewBox=\"0 0 960 290\" role=\"img\" aria-labelledby=\"bars-title bars-desc\">\n\
         <title id=\"bars-title\">Amplitude of the response per harmonic</title>\n\
         <desc id=\"bars-desc\">One bar per kept harmonic n of the drive: the amplitude of the particular solution at n times the fundamental frequency{}; the harmonic nearest the natural frequency is red.</desc>\n",
        if unit.is_empty() { String::new() } else { format!(", in {unit}") }
    );
    for k in 0..=4 {
        let v = y_max * f64::from(k) / 4.0;
        let y = y_of(v);
        svg.push_str(&format!(
            "<line x1=\"{left}\" x2=\"{right}\" y1=\"{y:.1}\" y2=\"{y:.1}\" stroke=\"#ddd\"/><text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\" font-size=\"13\">{}</text>\n",
            left - 6.0,
            y + 4.0,
            number(v)
        ));
    }
    let width = ((right - left) / f64::from(n_max) * 0.6).clamp(3.0, 40.0);
    for (n, x) in &bars {
        let cx = x_of(f64::from(*n));
        let y = y_of(*x);
        let fill = if f.closest == Some(*n) {
            "#b22"
        } else {
            "#236"
        };
        svg.push_str(&format!(
            "<rect x=\"{:.1}\" y=\"{y:.1}\" width=\"{width:.1}\" height=\"{:.1}\" fill=\"{fill}\"><title>n = {n}: {}</title></rect>\n",
            cx - width / 2.0,
            bottom - y,
            number(*x)
        ));
        svg.push_str(&format!(
            "<text x=\"{cx:.1}\" y=\"{:.1}\" text-anchor=\"middle\" font-size=\"13\">{n}</text>\n",
            bottom + 18.0
        ));
    }
    svg.push_str(&format!(
        "<line x1=\"{left}\" x2=\"{right}\" y1=\"{bottom}\" y2=\"{bottom}\" stroke=\"#333\"/>\n\
         <text x=\"{:.1}\" y=\"284\" text-anchor=\"middle\" font-size=\"14\">harmonic n</text>\n\
         <text x=\"16\" y=\"{:.1}\" text-anchor=\"middle\" font-size=\"14\" transform=\"rotate(-90 16 {:.1})\">amplitude{}</text>\n</svg>",
        (left + right) / 2.0,
        (top_px + bottom) / 2.0,
        (top_px + bottom) / 2.0,
        if unit.is_empty() { String::new() } else { format!(" ({unit})") }
    ));
    Some(FourierPage { note, chart: svg })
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
    let unit = unit::html(&m.coordinate.unit);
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
                .map(|v| value_mathml_given(p.written.as_ref(), p.given.as_ref(), v))
                .unwrap_or_default(),
            decimal: p.value.as_ref().map(decimal_reading).unwrap_or_default(),
            unit: unit::html(p.si_unit()),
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
    for (primes, sym, exact, written, given, about, unit) in [
        (
            0,
            format!("{q}0"),
            x0,
            &m.initial_position.expr,
            &m.initial_position_given,
            position,
            unit::html(&m.coordinate.unit),
        ),
        (
            1,
            "v0".to_string(),
            v0,
            &m.initial_velocity.expr,
            &m.initial_velocity_given,
            velocity,
            unit::html(&unit::rate(&m.coordinate.unit)),
        ),
    ] {
        let shown = exact.unwrap_or(written);
        data.push(DataRow {
            symbol: inline(&format!(
                "<mrow>{}<mo>=</mo>{}</mrow>",
                print::mathml(&Expr::var(&sym)),
                applied(&q_mathml(q, primes), "<mn>0</mn>")
            )),
            value: value_mathml_given(None, given.as_ref(), shown),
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
/// [`value_mathml`], with the value as given in a unit other than SI first when there is one:
/// `b h³/12 = 625/3 mm⁴ = 2.08333×10⁻¹⁰`.
fn value_mathml_given(
    written: Option<&Expr>,
    given: Option<&crate::model::Given>,
    exact: &Expr,
) -> String {
    let Some(g) = given else {
        return value_mathml(written, exact);
    };
    let number = |e: &Expr| match exact_decimal(e) {
        Some(dec) => format!("<mn>{}</mn>", dec.replace('-', "−")),
        None => print::mathml(e),
    };
    let si = value_mathml(None, exact);
    let si = si
        .strip_prefix("<math>")
        .and_then(|s| s.strip_suffix("</math>"))
        .unwrap_or(&si);
    let mut parts = Vec::new();
    if let Some(w) = written.filter(|w| w.has_symbols()) {
        parts.push(print::mathml(w));
    }
    parts.push(format!(
        "{}<mtext>&#xA0;{}</mtext>",
        number(&g.value),
        unit::html(&g.unit)
    ));
    // A rational SI value that no decimal shows exactly is read by its decimal beside the
    // value (`decimal_reading`), as in the worked example.
    if !exact
        .as_num()
        .is_some_and(|q| exact_decimal(exact).is_none() && !q.is_integer())
    {
        parts.push(si.to_string());
    }
    inline(&format!("<mrow>{}</mrow>", parts.join("<mo>=</mo>")))
}

fn value_mathml(written: Option<&Expr>, exact: &Expr) -> String {
    let scientific = exact.as_num().and_then(|q| {
        let v = value(exact)?;
        let text = number::plain(v);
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
        (Some(v), None) => format!("≈ {}", number::html(v)),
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
                number::html(w),
                number::html(2.0 * std::f64::consts::PI / w)
            )
        })
        .unwrap_or_default();
    let amplitudes = d.standard.amplitudes.iter().map(equation_block).collect();
    let single = d.general.len() == 1;
    // The case that the file's numbers select comes first.
    let applying = d.applying_case();
    let mut general: Vec<CaseContext> = d
        .general
        .iter()
        .enumerate()
        .map(|(i, c)| CaseContext {
            condition: match (&c.condition, single) {
                (Some(cond), false) => condition_mathml(cond),
                _ => String::new(),
            },
            response: response_block(q, &c.response),
            applies: !single && applying == Some(i),
        })
        .collect();
    general.sort_by_key(|c| !c.applies);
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
                let unit = unit::html(&d.model.coordinate.unit);
                format!("{} {unit}", number::html(peak)).trim().to_string()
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

/// The id of a stage's section on the page.
fn stage_id(stage: Stage) -> &'static str {
    match stage {
        Stage::Model => "steps-model",
        Stage::General => "steps-general",
        Stage::Numeric => "steps-numeric",
    }
}

fn stages(d: &Derivation) -> Vec<StageContext> {
    let q = &d.model.coordinate.symbol;
    let mut out: Vec<StageContext> = Vec::new();
    let mut current = None;
    for (i, s) in d.steps.steps().iter().enumerate() {
        if current != Some(s.stage) {
            current = Some(s.stage);
            let (title, id) = (s.stage.title(), stage_id(s.stage));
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

/// The MathML of a row of the Lagrange step named for a partial derivative (`dT/dq'`).
fn lagrange_label(name: &str, q: &str) -> Option<String> {
    let p = Partial::named(name, q)?;
    let x = q_mathml(q, u8::from(p.velocity));
    let partial = format!(
        "<mfrac><mrow><mo>∂</mo><mi>{}</mi></mrow><mrow><mo>∂</mo>{x}</mrow></mfrac>",
        p.energy
    );
    Some(if p.time_derivative {
        format!("<mrow><mfrac><mi>d</mi><mrow><mi>d</mi><mi>t</mi></mrow></mfrac>{partial}</mrow>")
    } else {
        partial
    })
}

// ---------------------------------------------------------------------------------------
// The interactive part

/// The slider, the readouts, the plot and the animation.
#[derive(Debug, Serialize)]
struct ExploreContext {
    /// The coordinate, inline MathML.
    q: String,
    /// The coordinate as plain text, escaped (for SVG text, which shows no MathML).
    q_text: String,
    /// The coordinate's unit, escaped (may be empty).
    unit: String,
    /// One slider per driving parameter (none without one).
    sliders: Vec<SliderContext>,
    /// The kind of system the animation draws (`SystemKind::name`: `horizontal`, ...).
    sketch: &'static str,
    /// The base's motion as plain text, escaped (`y(t)`; empty without one).
    base_text: String,
    /// The generated script: the model's data and functions.
    script: ScriptContext,
    /// The number of grid points.
    samples: usize,
    /// The duration, as a number.
    duration: String,
    /// True when the equation has a damping term: the animation draws a damper.
    damped: bool,
    /// True when a pendulum's stiffness has a part gravity does not give: its spring is drawn.
    spring: bool,
}

/// The driving-frequency slider.
#[derive(Debug, Serialize)]
struct SliderContext {
    /// The parameter, inline MathML.
    symbol: String,
    /// The parameter's name, escaped: the key of the page's link (`?omega_b=VALUE`).
    key: String,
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
    /// The keys of the driving parameters, string literals.
    drives: Vec<String>,
    /// The kind of system the animation draws, a string literal.
    sketch: String,
    /// `$base($P, t)`: the prescribed motion that moves a base-excited system's base (the
    /// first one; `0` without one).
    base: JsFunction,
    /// The coordinate's name, a string literal.
    q: String,
    /// The coordinate's unit, a string literal.
    unit: String,
    /// The duration, a number.
    duration: String,
    /// The number of grid points.
    samples: usize,
    /// The beats threshold, a number.
    beats: String,
    /// The resonance tolerance, a number.
    tolerance: String,
    /// `$plan`.
    plan: JsFunction,
}

/// The body of a generated function of `($P, $q0, $v0, t)`.
#[derive(Debug, Serialize, Default)]
struct JsFunction {
    /// Statements.
    lines: Vec<String>,
    /// The returned expression.
    value: String,
}

/// The parameter locals of a generated function: (local symbol, key of `$P`).
struct Scope {
    params: Vec<(Symbol, String)>,
}

impl Scope {
    /// A function body returning `value` (which reads `reads`), with the parameter locals
    /// that it needs. Errors name a symbol that nothing binds.
    fn function(&self, value: String, reads: BTreeSet<Symbol>) -> Result<JsFunction, String> {
        let mut lines = Vec::new();
        let mut bound = BTreeSet::new();
        for (local, key) in &self.params {
            if reads.contains(local) {
                lines.push(format!(
                    "const {} = $P[{}];",
                    js_ident(local),
                    js_string(key)
                ));
                bound.insert(local.clone());
            }
        }
        if let Some(s) = reads.iter().find(|s| !bound.contains(s)) {
            return Err(format!(
                "The response uses <code>{}</code>, which is not a parameter.",
                escape_html(&s.to_string())
            ));
        }
        Ok(JsFunction { lines, value })
    }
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
    let plan = Plan::of(d).ok_or_else(|| {
        "The forcing is not a sum of polynomials times sines and cosines of t, so the page cannot evaluate the response.".to_string()
    })?;
    let drives = drive_params(d, &plan);
    let picture = crate::derive::sketch(d);
    let sketch = picture.kind.name();
    let base = base_function(d)?;
    let keys: Vec<&Parameter> = drives.iter().map(|(p, _)| *p).collect();
    let script = script(d, x0, v0, &keys, sketch, base, plan_function(d, &plan)?);
    let sliders = drives
        .iter()
        .filter_map(|(p, w)| slider(p, w, wn_value))
        .collect();
    let unit = unit::html(&m.coordinate.unit);
    Ok(ExploreContext {
        sketch,
        base_text: m.prescribed.first().map_or(String::new(), |p| {
            escape_html(&format!("{}(t)", plain_name(&p.name)))
        }),
        q: inline(&q_mathml(&m.coordinate.symbol, 0)),
        q_text: escape_html(&plain_name(&m.coordinate.symbol)),
        unit,
        sliders,
        script,
        samples: PAGE_SAMPLES,
        duration: number(duration),
        damped: !d.eom.damping.is_zero(),
        spring: picture.spring,
    })
}

/// The nonzero forcing frequencies of the plan, in order.
fn frequencies(plan: &Plan) -> Vec<Expr> {
    plan.drives
        .iter()
        .map(|dr| dr.s.1.clone())
        .filter(|w| !w.is_zero())
        .collect()
}

/// The driving parameters, in file order: for each nonzero forcing frequency, the only
/// parameter with a value in it, with the first frequency it sets; each parameter once.
fn drive_params<'a>(d: &'a Derivation, plan: &Plan) -> Vec<(&'a Parameter, Expr)> {
    let mut out: Vec<(&Parameter, Expr)> = Vec::new();
    // A waveform's frequencies are all set by its period: no driving-frequency parameter.
    if d.model.drive.is_some() {
        return out;
    }
    for w in frequencies(plan) {
        let in_freq = w.symbols();
        let mut candidates = d
            .model
            .parameters
            .iter()
            .filter(|p| p.value.is_some() && in_freq.contains(&Symbol::new(&p.name)));
        if let (Some(p), None) = (candidates.next(), candidates.next()) {
            if !out.iter().any(|(q, _)| q.name == p.name) {
                out.push((p, w));
            }
        }
    }
    // In the file's order of the parameters.
    out.sort_by_key(|(p, _)| d.model.parameters.iter().position(|q| q.name == p.name));
    out
}

fn slider(p: &Parameter, first: &Expr, wn: &Expr) -> Option<SliderContext> {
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
        key: escape_html(&p.name),
        unit: unit::html(p.si_unit()),
        min: "0".to_string(),
        max: number(max),
        step: number(step),
        value: number(w0),
        is_frequency: first.as_sym() == Some(&Symbol::new(&p.name)),
    })
}

/// `$plan($P, $q0, $v0)`: the response plan with the parameters' values.
fn plan_function(d: &Derivation, plan: &Plan) -> Result<JsFunction, String> {
    let (scope, rename) = param_scope(d);
    let mut reads = BTreeSet::new();
    let mut js = |e: &Expr| {
        let e = if rename.is_empty() {
            e.clone()
        } else {
            e.subs(&rename)
        };
        reads.extend(e.symbols());
        print::js(&e)
    };
    let drives: Vec<String> = plan
        .drives
        .iter()
        .map(|dr| {
            format!(
                "{{ c: [{}, {}], s: [{}, {}], k: {} }}",
                js(&dr.c.0),
                js(&dr.c.1),
                js(&dr.s.0),
                js(&dr.s.1),
                dr.k
            )
        })
        .collect();
    let value = format!(
        "{{ a1: {}, a0: {}, x0: $q0, v0: $v0, drives: [{}] }}",
        js(&plan.a1),
        js(&plan.a0),
        drives.join(", ")
    );
    scope.function(value, reads)
}

/// `$base($P, t)`: the first prescribed motion, in the parameters' values (`0` without one).
fn base_function(d: &Derivation) -> Result<JsFunction, String> {
    let Some(motion) = d.model.prescribed.first() else {
        return Ok(JsFunction {
            lines: Vec::new(),
            value: "0".to_string(),
        });
    };
    let (scope, rename) = param_scope(d);
    let e = motion.expr.subs(&rename);
    let reads = e.symbols().into_iter().filter(|s| !s.is_time()).collect();
    scope.function(print::js(&e), reads)
}

/// The parameter locals of a generated function, and the renaming of the parameters whose
/// names are not JavaScript identifiers.
fn param_scope(d: &Derivation) -> (Scope, BTreeMap<Symbol, Expr>) {
    let mut names = Names::default();
    let mut params = Vec::new();
    let mut rename: BTreeMap<Symbol, Expr> = BTreeMap::new();
    for p in &d.model.parameters {
        let sym = Symbol::new(&p.name);
        let local = Symbol::new(&names.fresh(&js_ident(&sym)));
        if local != sym {
            rename.insert(sym, Expr::sym(local.clone()));
        }
        params.push((local, p.name.clone()));
    }
    (Scope { params }, rename)
}

/// The script's context: the data of the model and its plan.
fn script(
    d: &Derivation,
    x0: &Expr,
    v0: &Expr,
    drives: &[&Parameter],
    sketch: &str,
    base: JsFunction,
    plan: JsFunction,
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
        drives: drives.iter().map(|p| js_string(&p.name)).collect(),
        sketch: js_string(sketch),
        base,
        q: js_string(&plain_name(&m.coordinate.symbol)),
        unit: js_string(&m.coordinate.unit),
        duration: number(m.duration),
        samples: PAGE_SAMPLES,
        beats: number(BEATS_RELATIVE_DETUNING),
        tolerance: number(RESONANCE_TOLERANCE),
        plan,
    }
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
        assert_eq!(unit::html("m/s^2"), "m/s²");
        assert_eq!(unit::html("N*m"), "N·m");
    }

    #[test]
    fn numbers() {
        assert_eq!(number::html(0.299271873), "0.299272");
        assert_eq!(number::html(-1.5e-9), "−1.5 × 10<sup>−9</sup>");
        assert_eq!(number::html(10.0), "10");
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
            html.contains("id=\"omega-slider\" class=\"drive-slider\" data-key=\"omega\" min=\"0\" max=\"20\" step=\"0.02\" value=\"8.16\"")
        );
        assert!(html.contains("drives: [\"omega\"],"));
        assert!(html.contains(
            "return { a1: 0, a0: k / m, x0: $q0, v0: $v0, drives: [{ c: [F0 / m, 0], s: [0, omega], k: 0 }] };"
        ));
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
    fn parameters_named_like_the_solution_symbols_need_no_renaming() {
        // `v0` and `wn` name no local of `$plan`: the parameters keep their names.
        let src = SPRING_MASS
            .replace("m     = { value = \"10\",", "v0    = { value = \"10\",")
            .replace("inertia = \"m\"", "inertia = \"v0\"")
            .replace("omega = {", "wn = {")
            .replace("F0*cos(omega*t)", "F0*cos(wn*t)");
        let html = page_of(&src);
        assert!(html.contains("const v0 = $P[\"v0\"];"), "{html}");
        assert!(html.contains("a0: k / v0, x0: $q0, v0: $v0"), "{html}");
        assert!(html.contains("s: [0, wn]"), "{html}");
        assert!(html.contains("id=\"wn-slider\""));
    }

    #[test]
    fn a_frequency_of_a_multiple_of_a_parameter_still_gets_a_slider() {
        let src = SPRING_MASS.replace("F0*cos(omega*t)", "F0*sin(2*omega*t)");
        let html = page_of(&src);
        assert!(html.contains("drives: [\"omega\"],"));
        assert!(html.contains("s: [0, 2 * omega]"), "{html}");
        assert!(!html.contains("id=\"omega-to-resonance\""));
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
        assert!(html.contains("drives: [],"), "{html}");
        assert!(!html.contains("id=\"omega-slider\""));
        assert!(html.contains("s: [0, omega + w2]"), "{html}");
    }

    #[test]
    fn a_damped_system_has_its_damping_in_the_plan() {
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
        assert!(html.contains("return { a1: c / m, a0: k / m, x0: $q0, v0: $v0,"));
        // The animation draws the damper, and an undamped page has none.
        assert!(html.contains("id=\"damper\""));
        assert!(!page_of(SPRING_MASS).contains("id=\"damper\""));
        // The coordinate in the scene's SVG text is plain text, not MathML.
        assert!(
            html.contains("text-anchor=\"middle\">x = 0</text>"),
            "{html}"
        );
    }

    /// The scene of the page draws the system's kind: the elements that only that kind has.
    #[test]
    fn the_scene_draws_each_kind() {
        let kinds = [
            (
                "horizontal",
                ["id=\"mass\"", "id=\"spring\"", "id=\"force-line\""],
            ),
            (
                "vertical",
                ["id=\"ceiling\"", "id=\"static-line\"", "id=\"mass\""],
            ),
            (
                "pendulum",
                ["id=\"pendulum\"", "id=\"motor\"", "id=\"anim-scale\""],
            ),
            (
                "torsional",
                ["id=\"disk\"", "id=\"disk-mark\"", "id=\"shaft\""],
            ),
            ("base", ["id=\"base\"", "id=\"ground\"", "id=\"spring\""]),
            (
                "unbalance",
                ["id=\"eccentric\"", "id=\"rotor\"", "id=\"ground\""],
            ),
        ];
        let only = [
            "ceiling",
            "pendulum",
            "disk",
            "base",
            "eccentric",
            "force-line",
        ];
        for (kind, ids) in kinds {
            let src = SPRING_MASS.replace("title = ", &format!("sketch = \"{kind}\"\ntitle = "));
            let html = page_of(&src);
            assert!(html.contains(&format!("data-sketch=\"{kind}\"")), "{kind}");
            assert!(html.contains(&format!("sketch: \"{kind}\",")), "{kind}");
            for id in ids {
                assert!(html.contains(id), "{kind}: {id}");
            }
            // The elements of the other kinds are absent (the force arrow belongs to the
            // translations that are not base-excited).
            for id in only {
                let own = ids.iter().any(|i| *i == format!("id=\"{id}\""))
                    || (id == "force-line" && matches!(kind, "vertical" | "unbalance"));
                assert_eq!(html.contains(&format!("id=\"{id}\"")), own, "{kind}: {id}");
            }
        }
    }

    /// Each driving-frequency parameter has its own labelled slider and link key.
    #[test]
    fn several_drives_have_one_slider_each() {
        let src = SPRING_MASS
            .replace(
                "  { label = \"applied force\", expr = \"F0*cos(omega*t)\" },",
                "  { label = \"applied force\", expr = \"F0*cos(omega*t)\" },\n  { label = \"second force\", expr = \"F0*sin(omega_b*t)\" },",
            )
            .replace(
                "[initial]",
                "omega_b = { value = \"3\", unit = \"rad/s\" }\n[initial]",
            );
        let html = page_of(&src);
        assert!(html.contains("drives: [\"omega\", \"omega_b\"],"), "{html}");
        for key in ["omega", "omega_b"] {
            assert!(html.contains(&format!("id=\"{key}-slider\"")), "{key}");
            assert!(
                html.contains(&format!(
                    "<label for=\"{key}-slider\">Driving frequency <math"
                )),
                "{key}"
            );
            assert!(
                html.contains(&format!("<code>?{key}=VALUE</code>")),
                "{key}"
            );
            assert!(html.contains(&format!("id=\"{key}-value\"")), "{key}");
        }
        assert!(html.contains("File's values"));
    }
}

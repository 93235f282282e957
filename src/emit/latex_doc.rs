//! The LaTeX worked example (`worked_example.tex`) and the step log as a LaTeX fragment
//! (`harmonic steps --format latex`).
//!
//! This module turns a [`Derivation`] (and, when there is one, the numerical check's
//! [`Report`]) into small serialisable context structs: equations printed by
//! [`print::latex`](crate::print::latex), numbers formatted, free text escaped. The templates
//! `latex/worked_example.tex.tera` and `latex/steps.tex.tera` hold the prose and the layout.
//!
//! **Invariant:** no algebra here. Expressions are only printed and evaluated in `f64`; the
//! decimal form of the response is the exact response term by term with each constant factor
//! evaluated.

use super::sentence::{Latex, Markdown};
use super::{Cases, EmitError, Templates};
use crate::derive::Derivation;
use crate::expr::{Expr, Func, Node, Rational, Symbol};
use crate::format::escape::{escape_latex, prose_latex};
use crate::format::number::{self, latex as decimal};
use crate::format::unit;
use crate::model::{Approximation, Given, Motion, System, Term};
use crate::print::sentence::{formula_body, sentence};
use crate::print::{latex, latex_equation};
use crate::solve::{Case, FrequencyCase, Regime};
use crate::steps::{Condition, Equation, Rule, Stage, Step};
use crate::verify::Report;
use serde::Serialize;
use std::cell::OnceCell;
use std::collections::BTreeMap;

/// Exact decimals with at most this many significant digits replace their fractions.
const SHORT_DECIMAL_DIGITS: usize = 4;

/// Rows of the plotted table (intervals + 1).
pub const PLOT_SAMPLES: usize = 601;

/// The worked example, with the numerical check run here.
pub fn worked_example_checked(d: &Derivation, templates: &Templates) -> Result<String, EmitError> {
    super::in_reading_order(d, || {
        let memo = StepRows::new(d);
        worked_example_with_check(d, templates, super::numerical_check(d).as_ref(), &memo)
    })
}

/// The worked example with the outcome of the numerical check (absent without numbers): a
/// failed check is explained in the document instead of the verification table.
pub(crate) fn worked_example_with_check(
    d: &Derivation,
    templates: &Templates,
    check: Option<&Result<Report, String>>,
    memo: &StepRows,
) -> Result<String, EmitError> {
    super::in_reading_order(d, || {
        let (report, verify_error) = match check {
            Some(Ok(r)) => (Some(r), None),
            Some(Err(e)) => (None, Some(e.clone())),
            None => (None, None),
        };
        let ctx = WorkedExample::new(d, report, verify_error, memo, templates.cases);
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
        let ctx = WorkedExample::new(d, report, None, &StepRows::new(d), templates.cases);
        templates.render(WORKED_TEMPLATE, &ctx)
    })
}

/// The step log as a LaTeX fragment (needs `amsmath`).
pub fn steps_fragment(d: &Derivation, templates: &Templates) -> Result<String, EmitError> {
    super::in_reading_order(d, || {
        let memo = StepRows::new(d);
        templates.render(STEPS_TEMPLATE, &StepLogCtx::new(d, Target::Latex, &memo))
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

// ----- numbers -------------------------------------------------------------------------------

/// The decimal of an exact rational, when [`decimal`] shows it exactly (`0.01`, `8.16`,
/// `10^{-8}`).
fn exact_decimal(q: &Rational) -> Option<String> {
    number::exact(q).map(decimal)
}

/// The value of an expression without symbols.
fn value(e: &Expr) -> Option<f64> {
    e.eval_f64(&BTreeMap::new()).ok().filter(|v| v.is_finite())
}

/// An exact constant for reading: a short exact decimal as such (`0.01`), otherwise the
/// exact form followed by its decimal (`\frac{3125}{10442} \approx 0.299272`).
fn constant_latex(e: &Expr) -> String {
    if let Some(dec) = e.as_num().and_then(exact_decimal) {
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
    match value(e) {
        Some(v) => format!("{} \\approx {}", latex(e), decimal(v)),
        None => latex(e),
    }
}

/// True when `e` is a number, π or a radical: something with a value and no symbols.
fn is_constant(e: &Expr) -> bool {
    !e.has_symbols()
}

// ----- equations -----------------------------------------------------------------------------

/// One line of an aligned display: `lhs &= rhs` with an optional module tag.
#[derive(Clone, Debug, Serialize)]
pub(super) struct Row {
    /// The left side.
    pub lhs: String,
    /// The relation: `=`, or `\approx` for a decimal form.
    pub rel: &'static str,
    /// The right side.
    pub rhs: String,
    /// `rhs` with constants shown as decimals where exact, or with `\approx` decimals.
    pub rhs_read: String,
    /// The module's equation number(s) for this line, escaped, e.g. `(10)`.
    pub tag: Option<String>,
    /// `rhs_read` broken into lines when it is too wide for one (empty when it fits); lines
    /// after the first start with their sign.
    pub lines: Vec<String>,
    /// True when `lines` hold the whole equation, `lhs`, the relation and `rhs`, because the
    /// left side is too wide to stand before the alignment point.
    pub whole: bool,
}

impl Row {
    /// A row from printed sides; `rhs_read` is `rhs`.
    fn new(lhs: String, rel: &'static str, rhs: String, tag: Option<String>) -> Row {
        let (lines, whole) = equation_lines(&lhs, rel, &rhs);
        Row {
            lines,
            whole,
            rhs_read: rhs.clone(),
            lhs,
            rel,
            rhs,
            tag,
        }
    }
}

/// The width of a display line, in the units of [`visual_width`] (about one letter of 11 pt
/// math each), that fits the text width of the worked example with room for a tag.
const LINE_WIDTH: f64 = 60.0;

/// Short rows of an aligned display, two to a line (`a &= b & c &= d`), where both fit the
/// line with room between them; a row with a tag or broken into lines stands alone.
fn pair_short_rows(rows: Vec<Row>) -> Vec<Row> {
    let width = |r: &Row| visual_width(&r.lhs) + visual_width(&r.rhs_read) + 2.0;
    let alone = |r: &Row| r.tag.is_some() || !r.lines.is_empty();
    let mut out: Vec<Row> = Vec::with_capacity(rows.len());
    let mut rows = rows.into_iter().peekable();
    while let Some(first) = rows.next() {
        let second = rows.next_if(|second| {
            !alone(&first) && !alone(second) && width(&first) + width(second) + 8.0 <= LINE_WIDTH
        });
        out.push(match second {
            Some(second) => Row {
                rhs_read: format!(
                    "{} & {} &{} {}",
                    first.rhs_read, second.lhs, second.rel, second.rhs_read
                ),
                ..first
            },
            None => first,
        });
    }
    out
}

/// A rough width of LaTeX math: a letter or digit counts 1, a binary operator with its
/// spacing 1.6, a function name its letters, a fraction its wider part, a sub- or superscript
/// 0.6 of its content. Good enough to decide where to break a long sum.
pub(super) fn visual_width(s: &str) -> f64 {
    let chars: Vec<char> = s.chars().collect();
    width_of(&chars)
}

fn width_of(cs: &[char]) -> f64 {
    let mut w = 0.0;
    let mut i = 0;
    while i < cs.len() {
        match cs[i] {
            '\\' => {
                let start = i + 1;
                let mut j = start;
                while j < cs.len() && cs[j].is_ascii_alphabetic() {
                    j += 1;
                }
                let name: String = cs[start..j].iter().collect();
                i = j;
                match name.as_str() {
                    "" => {
                        i += 1;
                        w += 0.3;
                    }
                    "frac" | "tfrac" | "dfrac" => {
                        let (a, next) = group(cs, i);
                        let (b, next) = group(cs, next);
                        i = next;
                        w += width_of(a).max(width_of(b)) + 0.6;
                    }
                    "left" | "right" => {
                        if i < cs.len() && cs[i] != '\\' {
                            i += 1;
                        }
                        w += 0.5;
                    }
                    "sqrt" => {
                        let (a, next) = group(cs, i);
                        i = next;
                        w += width_of(a) + 1.5;
                    }
                    "text" | "mathrm" | "dot" | "ddot" | "hat" | "bar" => {
                        let (a, next) = group(cs, i);
                        i = next;
                        w += width_of(a);
                    }
                    "sin" | "cos" | "tan" => w += 2.5,
                    "quad" => w += 1.5,
                    "qquad" => w += 3.0,
                    "cdot" | "times" | "approx" | "neq" | "pm" => w += 1.6,
                    _ => w += 1.0,
                }
            }
            '{' | '}' | ' ' => i += 1,
            '_' | '^' => {
                let (a, next) = group(cs, i + 1);
                i = next;
                w += 0.6 * width_of(a);
            }
            '+' | '-' | '=' => {
                i += 1;
                w += 1.6;
            }
            _ => {
                i += 1;
                w += 1.0;
            }
        }
    }
    w
}

/// The brace group (or single character) at `i`, and the index after it.
fn group(cs: &[char], i: usize) -> (&[char], usize) {
    if i >= cs.len() {
        return (&[], i);
    }
    if cs[i] != '{' {
        return (&cs[i..i + 1], i + 1);
    }
    let mut depth = 0usize;
    for (j, &c) in cs.iter().enumerate().skip(i) {
        match c {
            '{' => depth += 1,
            '}' => {
                depth = depth.saturating_sub(1);
                if depth == 0 {
                    return (&cs[i + 1..j], j + 1);
                }
            }
            _ => {}
        }
    }
    (&cs[i + 1..], cs.len())
}

/// The top-level terms of a printed sum, each but the first starting with `+ ` or `- `:
/// splits at ` + ` and ` - ` outside braces and `\left…\right`.
pub(super) fn split_sum(s: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut depth = 0i32;
    let mut start = 0;
    let bytes = s.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        let rest = &s[i..];
        if rest.starts_with("\\left") {
            depth += 1;
            i += 5;
            continue;
        }
        if rest.starts_with("\\right") {
            depth -= 1;
            i += 6;
            continue;
        }
        match bytes[i] {
            b'{' => depth += 1,
            b'}' => depth -= 1,
            b' ' if depth == 0
                && (rest.starts_with(" + ") || rest.starts_with(" - "))
                && i > start =>
            {
                out.push(s[start..i].to_string());
                start = i + 1;
                i += 3;
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    out.push(s[start..].to_string());
    out
}

/// `rhs` broken into lines of whole terms when `lhs = rhs` is wider than [`LINE_WIDTH`];
/// empty when it fits on one line.
fn break_lines(lhs: &str, rhs: &str) -> Vec<String> {
    let first_budget = LINE_WIDTH - visual_width(lhs) - 2.0;
    if visual_width(rhs) <= first_budget {
        return Vec::new();
    }
    fill_lines(split_sum(rhs), first_budget)
}

/// The lines of `lhs rel rhs` when it is too wide for one, and whether they hold the whole
/// equation ([`break_whole`]) or only its right side ([`break_lines`]).
fn equation_lines(lhs: &str, rel: &str, rhs: &str) -> (Vec<String>, bool) {
    match break_whole(lhs, rel, rhs) {
        Some(lines) => (lines, true),
        None => (break_lines(lhs, rhs), false),
    }
}

/// The whole of `lhs rel rhs` broken into lines of whole terms, for an equation whose left
/// side is too wide to stand before the alignment point (the substituted guess, a sum of many
/// terms): the lines of the left side's terms, then the relation and the right side's terms.
/// `None` when the left side is narrow enough for [`break_lines`].
fn break_whole(lhs: &str, rel: &str, rhs: &str) -> Option<Vec<String>> {
    if visual_width(lhs) <= LINE_WIDTH / 2.0 || visual_width(lhs) + visual_width(rhs) <= LINE_WIDTH
    {
        return None;
    }
    let mut terms = split_sum(lhs);
    let mut right = split_sum(rhs).into_iter();
    if let Some(first) = right.next() {
        terms.push(format!("{rel} {first}"));
    }
    terms.extend(right);
    let lines = fill_lines(terms, LINE_WIDTH - 2.0);
    (!lines.is_empty()).then_some(lines)
}

/// Terms filled into lines, about equally (continuation lines are indented, so they get a
/// budget of `LINE_WIDTH - 6`; the first gets `first_budget`); empty when one line holds all.
fn fill_lines(terms: Vec<String>, first_budget: f64) -> Vec<String> {
    let total: f64 = terms.iter().map(|t| visual_width(t)).sum();
    let count = (total / (LINE_WIDTH - 6.0)).ceil().max(2.0);
    let target = total / count;
    let mut lines: Vec<String> = Vec::new();
    let mut current = String::new();
    for term in terms {
        let budget = if lines.is_empty() {
            first_budget
        } else {
            LINE_WIDTH - 6.0
        };
        let candidate = if current.is_empty() {
            term.clone()
        } else {
            format!("{current} {term}")
        };
        let width = visual_width(&candidate);
        let full = width > budget || (width > target + 4.0 && (lines.len() as f64) < count - 1.0);
        if !current.is_empty() && full {
            lines.push(std::mem::replace(&mut current, term));
        } else {
            current = candidate;
        }
    }
    if !current.is_empty() {
        lines.push(current);
    }
    if lines.len() < 2 {
        return Vec::new();
    }
    lines
}

fn row(e: &Equation) -> Row {
    let (lhs, rhs) = latex_equation(&e.lhs, &e.rhs);
    let rhs_read = if is_constant(&e.rhs) {
        constant_latex(&e.rhs)
    } else {
        rhs.clone()
    };
    let (lines, whole) = equation_lines(&lhs, "=", &rhs_read);
    Row {
        lines,
        whole,
        lhs,
        rel: "=",
        rhs,
        rhs_read,
        tag: None,
    }
}

/// The rows of a step, with its citation spread over them: one number per row when there are
/// enough rows (`(10), (11)` tags the first two), otherwise all on the first row.
pub(super) fn rows(equations: &[Equation], cites: Option<&str>) -> Vec<Row> {
    let mut out: Vec<Row> = equations.iter().map(row).collect();
    if let Some(c) = cites {
        let parts: Vec<&str> = c.split(", ").collect();
        if parts.len() > 1 && parts.len() <= out.len() {
            for (r, p) in out.iter_mut().zip(parts) {
                r.tag = Some(escape_latex(p));
            }
        } else if let Some(first) = out.first_mut() {
            first.tag = Some(escape_latex(c));
        }
    }
    out
}

/// A case condition as LaTeX math: its relations joined by `\text{ and }`.
pub(super) fn condition_latex(c: &Condition) -> String {
    c.0.iter()
        .map(|f| formula_body(&Latex, f))
        .collect::<Vec<_>>()
        .join(" \\text{ and } ")
}

fn sym_latex(name: &str, primes: u8) -> String {
    latex(&Expr::sym(Symbol::with_primes(name, primes)))
}

// ----- the decimal response ------------------------------------------------------------------

/// The response with every constant factor as a decimal:
/// `0.001 \sin\left(10 t\right) - 0.289272 \cos\left(10 t\right) + …`. Frequencies inside
/// `sin`/`cos` of `c t` are decimals too. `None` if a constant does not evaluate.
pub(super) fn decimal_response(e: &Expr) -> Option<String> {
    let t = crate::solve::time();
    // (time-dependent part as printed, summed coefficient), in order of first appearance:
    // terms that differ only in their constant (7/40 cos(w t) and X cos(w t)) are one term.
    let mut terms: Vec<(String, f64)> = Vec::new();
    for term in e.terms() {
        let mut coeff = 1.0;
        let mut powers = Vec::new();
        let mut others = Vec::new();
        for f in term.factors() {
            if !f.contains(&t) {
                coeff *= value(f)?;
            } else if f.as_sym() == Some(&t)
                || matches!(f.node(), Node::Pow(b, _) if b.as_sym() == Some(&t))
            {
                powers.push(latex(f));
            } else {
                others.push(time_factor(f, &t)?);
            }
        }
        powers.extend(others);
        let body = powers.join(" ");
        match terms.iter_mut().find(|(b, _)| *b == body) {
            Some((_, c)) => *c += coeff,
            None => terms.push((body, coeff)),
        }
    }
    let mut out = String::new();
    for (body, coeff) in terms.iter().filter(|(_, c)| *c != 0.0) {
        let magnitude = decimal(coeff.abs());
        let shown = match (body.is_empty(), magnitude == "1") {
            (true, _) => magnitude,
            (false, true) => body.clone(),
            (false, false) => format!("{magnitude} {body}"),
        };
        let sign = match (out.is_empty(), *coeff < 0.0) {
            (true, false) => "",
            (true, true) => "-",
            (false, false) => " + ",
            (false, true) => " - ",
        };
        out.push_str(sign);
        out.push_str(&shown);
    }
    if out.is_empty() {
        out.push('0');
    }
    Some(out)
}

/// A time-dependent factor: `sin(c t)` with `c` as a decimal, otherwise as printed.
fn time_factor(f: &Expr, t: &Symbol) -> Option<String> {
    let Node::Func(func, arg) = f.node() else {
        // A sum is one factor of the product: bracketed, or the terms after the first would
        // lose the other factors (`(A_1 sin + A_2 cos) e^{-t/2}`).
        return Some(match f.node() {
            Node::Add(_) => format!("\\left({}\\right)", latex(f)),
            _ => latex(f),
        });
    };
    let mut c = 1.0;
    let mut has_t = false;
    for g in arg.factors() {
        if g.as_sym() == Some(t) && !has_t {
            has_t = true;
        } else if !g.contains(t) {
            c *= value(g)?;
        } else {
            return Some(latex(f));
        }
    }
    if !has_t {
        return Some(latex(f));
    }
    let inner = if c == 1.0 {
        "t".to_string()
    } else if c == -1.0 {
        "-t".to_string()
    } else {
        format!("{} t", decimal(c))
    };
    Some(match func {
        Func::Sin => format!("\\sin\\left({inner}\\right)"),
        Func::Cos => format!("\\cos\\left({inner}\\right)"),
        Func::Tan => format!("\\tan\\left({inner}\\right)"),
        Func::Exp => format!("e^{{{inner}}}"),
    })
}

// ----- the step log --------------------------------------------------------------------------

/// Which markup the free text of a step is escaped for.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum Target {
    /// LaTeX text.
    Latex,
    /// Markdown text.
    Markdown,
}

/// A forcing frequency and the resonance decision for it.
#[derive(Clone, Debug, Serialize)]
pub(super) struct FreqCtx {
    /// The frequency, LaTeX math.
    pub frequency: String,
    /// True when it equals the natural frequency.
    pub resonant: bool,
    /// True for a constant (or polynomial) forcing.
    pub zero: bool,
    /// How that was decided, escaped.
    pub reason: String,
    /// True for forcing terms with an exponential factor `e^(a t)`, whose exponent
    /// `a + i w` the step compares with the characteristic roots.
    pub exponential: bool,
}

fn freq_ctx(f: &FrequencyCase) -> FreqCtx {
    FreqCtx {
        frequency: latex(&f.frequency),
        resonant: f.multiplicity > 0,
        zero: f.frequency.is_zero(),
        reason: sentence(&Latex, &f.reason.sentence()),
        exponential: !f.rate.is_zero(),
    }
}

/// One step, ready for a template.
#[derive(Clone, Debug, Serialize)]
pub(super) struct StepCtx {
    /// 1-based position in the log.
    pub number: usize,
    /// The rule id, e.g. `guess-particular`.
    pub rule: &'static str,
    /// The sentence, escaped for the target.
    pub text: String,
    /// The condition as LaTeX math, if the step holds only in one case.
    pub condition: Option<String>,
    /// The module's equation numbers, escaped for the target.
    pub cites: Option<String>,
    /// The equations.
    pub rows: Vec<Row>,
    /// The equations for the LaTeX step log of a damped system, in runs that fit the line
    /// (empty otherwise).
    pub blocks: Vec<Block>,
}

/// A run of the equations of a step for the LaTeX step log: aligned math whose lines are
/// broken at their terms, or one equation in text form when its math is too wide for a line
/// even so (a single term wider than the page).
#[derive(Clone, Debug, Serialize)]
pub(super) struct Block {
    /// Aligned rows, each with `lines` when it is broken.
    pub math: Vec<Row>,
    /// The equation in the text form of `harmonic steps`, escaped, with break points.
    pub text: Option<String>,
}

/// The equations of a step in runs that fit a line of the LaTeX step log.
fn blocks(equations: &[Equation]) -> Vec<Block> {
    let mut out: Vec<Block> = Vec::new();
    for e in equations {
        let r = row(e);
        let (lines, whole) = equation_lines(&r.lhs, "=", &r.rhs);
        let widest = if lines.is_empty() {
            visual_width(&r.lhs) + visual_width(&r.rhs)
        } else {
            lines
                .iter()
                .enumerate()
                .map(|(i, l)| {
                    visual_width(l)
                        + match (i, whole) {
                            (0, false) => visual_width(&r.lhs),
                            (0, true) => 0.0,
                            _ => 6.0,
                        }
                })
                .fold(0.0, f64::max)
        };
        if widest > LINE_WIDTH {
            out.push(Block {
                math: Vec::new(),
                text: Some(breakable_text(&format!(
                    "{} = {}",
                    crate::print::text(&e.lhs),
                    crate::print::text(&e.rhs)
                ))),
            });
            continue;
        }
        let math = Row {
            lines,
            whole,
            rhs_read: r.rhs.clone(),
            ..r
        };
        match out.last_mut() {
            Some(b) if b.text.is_none() => b.math.push(math),
            _ => out.push(Block {
                math: vec![math],
                text: None,
            }),
        }
    }
    out
}

/// Text escaped for LaTeX with a break point after each operator and bracket.
fn breakable_text(text: &str) -> String {
    let mut out = String::with_capacity(text.len() * 2);
    for c in text.chars() {
        out.push_str(&escape_latex(&c.to_string()));
        if matches!(c, '*' | '/' | '(' | ',' | '^') {
            out.push_str("\\allowbreak{}");
        }
    }
    out
}

/// One step for a template; `cite` false drops the module's equation numbers (a damped
/// system: the module is about undamped ones).
/// The rows of every step of one derivation, each printed once however many artifacts and
/// sections show it (the worked example, the step log in LaTeX and in Markdown).
pub(super) struct StepRows<'a> {
    steps: &'a [Step],
    /// Per step, the rows without and with the module's equation numbers.
    rows: Vec<[OnceCell<Vec<Row>>; 2]>,
}

impl<'a> StepRows<'a> {
    /// Nothing is printed until asked for.
    pub(super) fn new(d: &'a Derivation) -> StepRows<'a> {
        let steps = d.steps.steps();
        StepRows {
            steps,
            rows: steps.iter().map(|_| Default::default()).collect(),
        }
    }

    /// The rows of step `number` (from 1), which is `s`.
    fn get(&self, number: usize, s: &Step, cite: bool) -> Vec<Row> {
        let cited = s.cites.filter(|_| cite);
        match (
            self.rows.get(number.wrapping_sub(1)),
            self.steps.get(number.wrapping_sub(1)),
        ) {
            (Some(slots), Some(t)) if std::ptr::eq(t, s) => slots[usize::from(cite)]
                .get_or_init(|| rows(&s.equations, cited))
                .clone(),
            _ => rows(&s.equations, cited),
        }
    }
}

fn step_ctx(number: usize, s: &Step, target: Target, cite: bool, memo: &StepRows) -> StepCtx {
    let cited = s.cites.filter(|_| cite);
    let (text, cites) = match target {
        Target::Latex => (sentence(&Latex, &s.text), cited.map(escape_latex)),
        Target::Markdown => (
            sentence(&Markdown, &s.text),
            cited.map(crate::format::escape::escape_markdown),
        ),
    };
    StepCtx {
        number,
        rule: s.rule.id(),
        text,
        condition: s.condition.as_ref().map(condition_latex),
        cites,
        rows: memo.get(number, s, cite),
        blocks: Vec::new(),
    }
}

/// Whether the module's equation numbers apply: only to undamped systems.
fn cites_module(d: &Derivation) -> bool {
    d.damping.is_none()
}

/// The stable id of a damping regime, as the templates test it.
fn regime_id(r: Regime) -> &'static str {
    match r {
        Regime::Undamped => "undamped",
        Regime::Underdamped => "underdamped",
        Regime::CriticallyDamped => "critically-damped",
        Regime::Overdamped => "overdamped",
    }
}

/// The steps of one stage.
#[derive(Debug, Serialize)]
pub(super) struct StageCtx {
    /// The heading.
    pub title: &'static str,
    /// The number of steps before this stage (LaTeX's `enumi` counter at its start).
    pub offset: usize,
    /// The steps, in order.
    pub steps: Vec<StepCtx>,
}

/// The whole log, grouped by consecutive stages.
#[derive(Debug, Serialize)]
pub(super) struct StepLogCtx {
    /// The title, escaped for the target.
    pub title: String,
    /// The file the derivation came from, escaped for the target.
    pub file: String,
    /// The stages.
    pub stages: Vec<StageCtx>,
    /// True for a damped system: the module's equation numbers are not cited.
    pub damped: bool,
    /// The condition of the general case that the file's numbers select, LaTeX math (when
    /// there are several cases).
    pub applying: Option<String>,
}

impl StepLogCtx {
    pub(super) fn new(d: &Derivation, target: Target, memo: &StepRows) -> StepLogCtx {
        let cite = cites_module(d);
        let mut stages: Vec<StageCtx> = Vec::new();
        let mut current = None;
        for (i, s) in d.steps.steps().iter().enumerate() {
            if current != Some(s.stage) {
                current = Some(s.stage);
                stages.push(StageCtx {
                    title: stage_title(s.stage),
                    offset: i,
                    steps: Vec::new(),
                });
            }
            if let Some(last) = stages.last_mut() {
                let mut step = step_ctx(i + 1, s, target, cite, memo);
                if target == Target::Latex {
                    step.blocks = blocks(&s.equations);
                }
                last.steps.push(step);
            }
        }
        let esc = |s: &str| match target {
            Target::Latex => escape_latex(s),
            Target::Markdown => crate::format::escape::escape_markdown(s),
        };
        StepLogCtx {
            title: esc(&d.model.title),
            file: esc(&d.model.file),
            stages,
            damped: !cite,
            applying: d
                .applying_case()
                .filter(|_| d.general.len() > 1)
                .and_then(|i| d.general[i].condition.as_ref())
                .map(condition_latex),
        }
    }
}

fn stage_title(stage: Stage) -> &'static str {
    match stage {
        Stage::Model => "Equation of motion",
        Stage::General => "General solution",
        Stage::Numeric => "With the numbers",
    }
}

// ----- the worked example --------------------------------------------------------------------

/// A labelled force, moment or generalised force.
#[derive(Debug, Serialize)]
struct LabelledTerm {
    /// The label, escaped.
    label: String,
    /// The term, LaTeX math.
    latex: String,
    /// True when the term reads as negative (and is not a sum).
    negative: bool,
    /// The term without its leading minus when `negative`.
    magnitude: String,
}

fn labelled(t: &Term) -> LabelledTerm {
    let printed = latex(&t.expr);
    let is_sum = matches!(t.expr.node(), Node::Add(_));
    let magnitude = printed.strip_prefix('-').filter(|_| !is_sum);
    LabelledTerm {
        label: escape_latex(&t.label),
        negative: magnitude.is_some(),
        magnitude: magnitude.unwrap_or(&printed).to_string(),
        latex: printed.clone(),
    }
}

/// One row of the data table.
#[derive(Debug, Serialize)]
struct DataRow {
    /// The symbol, LaTeX math.
    symbol: String,
    /// The value, LaTeX math (empty when the file gives none).
    value: String,
    /// The unit, LaTeX text.
    unit: String,
    /// The description, escaped.
    about: String,
}

/// How a value reads: as written, then exact, then decimal, as far as they differ.
fn value_latex(written: &str, exact: Option<&Expr>) -> String {
    let mut parts = vec![written.to_string()];
    if let Some(e) = exact {
        match e.as_num().and_then(exact_decimal) {
            Some(dec) => {
                if dec != written {
                    parts.push(format!("= {dec}"));
                }
            }
            None => {
                let exact_tex = latex(e);
                if exact_tex != written {
                    parts.push(format!("= {exact_tex}"));
                }
                if let Some(v) = value(e) {
                    parts.push(format!("\\approx {}", decimal(v)));
                }
            }
        }
    }
    parts.join(" ")
}

/// A value as given in a unit other than SI, LaTeX math: `200\,\mathrm{GPa}`.
fn given_latex(g: &Given) -> String {
    let number = g
        .value
        .as_num()
        .and_then(exact_decimal)
        .unwrap_or_else(|| latex(&g.value));
    format!("{number}\\,{}", unit::latex_math(&g.unit))
}

/// A value given in a unit other than SI, then in SI: exactly where a decimal shows it or the
/// value has pi in it (`20 \pi`), otherwise by its decimal (the table stays narrow; the step
/// `unit-conversion` has every exact value).
fn converted_latex(given: &str, exact: Option<&Expr>) -> String {
    match exact {
        Some(e) if e.as_num().is_some_and(|q| exact_decimal(q).is_none()) => match value(e) {
            Some(v) => format!("{given} \\approx {}", decimal(v)),
            None => given.to_string(),
        },
        _ => value_latex(given, exact),
    }
}

/// The written form of a parameter's value: a number as a decimal where one shows it
/// exactly, an expression printed.
fn written_latex(written: &Expr) -> String {
    written
        .as_num()
        .and_then(exact_decimal)
        .unwrap_or_else(|| latex(written))
}

/// The equation of motion section.
#[derive(Debug, Serialize)]
struct EomCtx {
    /// `\ddot{x}`.
    acceleration: String,
    /// The inertia (balance form), LaTeX math.
    inertia: String,
    /// The balance terms.
    terms: Vec<LabelledTerm>,
    /// Lagrange: the derivatives of T and V (lhs is a LaTeX label).
    lagrange: Vec<Row>,
    /// Rayleigh's dissipation function `D`, when the file gives one.
    dissipation: Option<String>,
    /// `T`, LaTeX math.
    kinetic: String,
    /// `V`, LaTeX math.
    potential: String,
    /// `Q`, LaTeX math.
    generalised: String,
    /// Lagrange's equation as it comes out, before any approximation.
    original: Row,
    /// The generalised forces.
    forces: Vec<LabelledTerm>,
    /// The terms changed by the small-angle approximation.
    approximated: Vec<ApproxCtx>,
    /// The collected linear equation.
    linear: Row,
    /// The prescribed motions and the derivatives of them that the system uses.
    prescribed: Vec<Row>,
    /// The plain multiples of `t` read as rates (`3 t`), LaTeX math.
    rates: Vec<String>,
    /// Forcing terms that multiply sinusoids, each rewritten as a sum (product-to-sum).
    product_to_sum: Vec<Row>,
    /// The sentence of that step (with the identities it used), LaTeX.
    product_to_sum_text: String,
    /// The prescribed motions as the problem states them.
    motions: Vec<MotionCtx>,
}

/// A prescribed motion for the problem statement.
#[derive(Debug, Serialize)]
struct MotionCtx {
    /// Its name, LaTeX math.
    name: String,
    /// Its expression in `t`, LaTeX math.
    expr: String,
    /// Its description, escaped ("prescribed motion" when the file gives none).
    about: String,
}

#[derive(Debug, Serialize)]
struct ApproxCtx {
    label: String,
    before: String,
    after: String,
}

/// The standard-form section.
#[derive(Debug, Serialize)]
struct StandardCtx {
    /// The inertia coefficient divided by.
    divisor: String,
    /// The standard form (one row).
    equation: Vec<Row>,
    /// `\omega_{n}^{2}` symbolic.
    omega_n_squared: String,
    /// `\omega_{n}` symbolic.
    omega_n: String,
    /// `\omega_{n}` with numbers: exact, then decimal, as far as they differ.
    omega_n_value: Option<String>,
    /// The natural frequency in Hz and the period, when there are numbers.
    frequency_hz: Option<String>,
    /// The natural period in s.
    period: Option<String>,
    /// The amplitude abbreviations, with decimals where there are numbers.
    amplitudes: Vec<Row>,
    /// The standard form with the numbers.
    numeric: Option<Row>,
}

/// One case of the solution (a resonance outcome or a damping regime), with its steps.
#[derive(Debug, Serialize)]
struct CaseCtx {
    /// The condition, LaTeX math.
    condition: Option<String>,
    /// The damping regime (`undamped`, `underdamped`, `critically-damped`, `overdamped`).
    regime: &'static str,
    /// True at exact resonance.
    resonant: bool,
    /// The number of forcing frequencies (each gets its own guess).
    groups: usize,
    /// The steps of the case (each with the frequency decision where the rule is
    /// `resonance-test`).
    steps: Vec<CaseStep>,
}

#[derive(Debug, Serialize)]
struct CaseStep {
    #[serde(flatten)]
    step: StepCtx,
    /// The frequency decision of a `resonance-test` step.
    frequency: Option<FreqCtx>,
    /// True for the `particular-solution` step that sums those of several forcing
    /// frequencies.
    combined: bool,
    /// True when the step's equations would fill more than [`MAX_DISPLAY_LINES`] lines: the
    /// worked example then points to the step log instead of printing them.
    long: bool,
}

/// The most display lines the worked example gives one step's equations.
const MAX_DISPLAY_LINES: usize = 12;

/// The display lines `rows` take in the worked example; a row that cannot be broken and is
/// far wider than a line (a single long fraction) counts as more than a step may take.
fn display_lines(rows: &[Row]) -> usize {
    rows.iter()
        .map(|r| {
            let width = visual_width(&r.lhs) + visual_width(&r.rhs_read);
            if r.lines.is_empty() && width > 1.25 * LINE_WIDTH {
                MAX_DISPLAY_LINES + 1
            } else {
                r.lines.len().max(1)
            }
        })
        .sum()
}

/// A constant too wide for its line (the exact form the core leaves unsimplified, often with
/// `pi`) is shown by its decimal alone. In an aligned block the widest left side counts for every row.
fn fit_constants(rows: &mut [Row], equations: &[Equation]) {
    let lhs = rows
        .iter()
        .map(|r| visual_width(&r.lhs))
        .fold(0.0, f64::max);
    for (r, e) in rows.iter_mut().zip(equations) {
        if !is_constant(&e.rhs) || lhs + visual_width(&r.rhs_read) <= CONSTANT_WIDTH {
            continue;
        }
        if let Some(v) = value(&e.rhs) {
            r.rel = "\\approx";
            r.rhs_read = decimal(v);
            r.lines = Vec::new();
            r.whole = false;
        }
    }
}

/// The most lines an exact expression of time gets in the worked example's numbers.
const MAX_EXACT_LINES: usize = 2;

/// With the numbers, an expression of time whose exact coefficients would take more than
/// [`MAX_EXACT_LINES`] lines (a particular solution over `400 π^2 - 553`) is shown with its
/// coefficients as decimals; the exact form is in the step log.
fn fit_responses(rows: &mut [Row], equations: &[Equation]) {
    for (r, e) in rows.iter_mut().zip(equations) {
        if r.lines.len() <= MAX_EXACT_LINES {
            continue;
        }
        if let Some(dec) = decimal_response(&e.rhs) {
            let (lines, whole) = equation_lines(&r.lhs, "\\approx", &dec);
            r.rel = "\\approx";
            r.rhs_read = dec;
            r.lines = lines;
            r.whole = whole;
        }
    }
}

/// The widest `lhs = constant` line shown exactly (in the units of [`visual_width`]).
const CONSTANT_WIDTH: f64 = LINE_WIDTH - 10.0;

/// `= exact \approx decimal` for a constant that fits [`CONSTANT_WIDTH`], else
/// `\approx decimal`: the relation and the value of an aligned row.
fn constant_relation(lhs: &str, e: &Expr) -> String {
    let exact = constant_latex(e);
    match value(e) {
        Some(v) if visual_width(lhs) + visual_width(&exact) > CONSTANT_WIDTH => {
            format!("\\approx {}", decimal(v))
        }
        _ => format!("= {exact}"),
    }
}

/// A constant whose exact form is shown elsewhere, by its decimal: `= 0.01` where that is
/// exact, `\approx 0.282429` otherwise.
fn decimal_relation(e: &Expr) -> String {
    if let Some(dec) = e.as_num().and_then(exact_decimal) {
        return format!("= {dec}");
    }
    match value(e) {
        Some(v) => format!("\\approx {}", decimal(v)),
        None => format!("= {}", latex(e)),
    }
}

/// How much of a case the worked example shows.
#[derive(Clone, Copy, PartialEq, Eq)]
enum CaseView {
    /// Every step (undamped).
    Full,
    /// Damped, with the numbers: the substitution is folded into the matching of
    /// coefficients (its left side is one long line).
    DampedNumeric,
    /// Damped, in symbols: also without the solved constants and the response, which the
    /// core leaves unsimplified and far too long for a page (they are in the step log).
    DampedGeneral,
}

fn case_ctx(
    steps: &[(usize, &Step)],
    case: Option<&Case>,
    view: CaseView,
    numeric: bool,
    memo: &StepRows,
) -> CaseCtx {
    let cite = view == CaseView::Full;
    let mut freqs = case.map(|c| c.frequencies.iter()).into_iter().flatten();
    let groups = case.map_or(0, |c| c.frequencies.len());
    let mut seen_particular = 0;
    let shown = |s: &Step| match view {
        CaseView::Full => true,
        // The general case above already says why no forcing term resonates and what the
        // guess is; with the numbers the coefficients follow at once.
        CaseView::DampedNumeric => !matches!(
            s.rule,
            Rule::Substitute | Rule::ResonanceTest | Rule::GuessParticular
        ),
        CaseView::DampedGeneral => !matches!(s.rule, Rule::Substitute | Rule::Response),
    };
    let steps = steps
        .iter()
        .filter(|(_, s)| shown(s))
        .map(|(i, s)| {
            if s.rule == Rule::ParticularSolution {
                seen_particular += 1;
            }
            let mut step = step_ctx(*i, s, Target::Latex, cite, memo);
            if view != CaseView::Full {
                fit_constants(&mut step.rows, &s.equations);
            }
            if numeric {
                fit_responses(&mut step.rows, &s.equations);
            }
            let long = display_lines(&step.rows) > MAX_DISPLAY_LINES;
            if s.rule == Rule::InitialConditions && (long || view == CaseView::DampedGeneral) {
                // The two equations for A_1 and A_2, not their long solution.
                step.rows.truncate(2);
            }
            CaseStep {
                long,
                step,
                frequency: if s.rule == Rule::ResonanceTest {
                    freqs.next().map(freq_ctx)
                } else {
                    None
                },
                // solve records one particular solution per frequency, then their sum.
                combined: groups > 1
                    && s.rule == Rule::ParticularSolution
                    && seen_particular > groups,
            }
        })
        .collect::<Vec<CaseStep>>();
    // Constants too long to show: the sentence that says so covers the response too.
    let constants_long = steps
        .iter()
        .any(|c| c.long && c.step.rule == Rule::InitialConditions.id());
    let steps = steps
        .into_iter()
        .filter(|c| !(constants_long && c.step.rule == Rule::Response.id()))
        .collect();
    CaseCtx {
        condition: case.and_then(|c| c.condition.as_ref()).map(condition_latex),
        regime: regime_id(case.map_or(Regime::Undamped, |c| c.regime)),
        resonant: case.is_some_and(|c| c.resonant),
        groups,
        steps,
    }
}

/// The numeric solution section.
#[derive(Debug, Serialize)]
struct NumericCtx {
    /// The steps with the numbers (before the beats or resonance step).
    case: CaseCtx,
    /// The exact response, `q(t) = …`, tagged with the module's number.
    response: Row,
    /// The response with decimal coefficients, `q(t) \approx …`.
    response_decimal: Option<Row>,
    /// True when `response` names the sum of the transient and the steady state, whose
    /// decimals follow, because its exact form is too long.
    split_below: bool,
    /// The largest |q| over the plotted time and when.
    peak: Option<String>,
    /// When the peak occurs.
    peak_time: Option<String>,
    /// `x(0)`, `\dot{x}(0)` with the numbers.
    x0: String,
    /// `\dot{x}(0)`.
    v0: String,
}

#[derive(Debug, Serialize)]
struct BeatsCtx {
    rows: Vec<Row>,
    envelope: String,
    carrier: String,
    amplitude: String,
    carrier_period: String,
    envelope_period: String,
    beat_period: String,
    tag: Option<String>,
}

#[derive(Debug, Serialize)]
struct GrowthCtx {
    rate: String,
    envelope: String,
    tag: Option<String>,
}

#[derive(Debug, Serialize)]
struct PlotCtx {
    /// Seconds plotted.
    duration: String,
    /// Column names and rows (`t x [upper lower]`), each row ending in `\\`.
    table: String,
    /// True when the table has the envelope columns `upper` and `lower` (drawn dashed).
    envelope: bool,
    /// True when the table has the column `steady`, the steady state of a damped system
    /// (drawn dashed).
    steady: bool,
    /// The integrated original equation, for approximated models: `t x` rows.
    original: Option<String>,
    /// `k` when the tick labels of the response axis are multiplied by `10^k` (and the axis
    /// shows `10^{-k}`), so that small or large amplitudes get distinct labels.
    y_scale: Option<i32>,
}

#[derive(Debug, Serialize)]
struct VerifyCtx {
    passed: bool,
    relative_tolerance: String,
    points: usize,
    tolerance: String,
    integrator_tolerance: String,
    linear_max_error: String,
    linear_max_error_time: String,
    peak_closed_form: String,
    peak_closed_form_time: String,
    peak_linear: String,
    peak_linear_time: String,
    approximated: bool,
    peak_original: String,
    peak_original_time: String,
    model_max_error: String,
    model_max_error_time: String,
    /// `|peak_original - peak_linear| / peak_original` in percent.
    peak_difference_percent: String,
    /// True when the linear model's peak is below the original's.
    underestimates: bool,
}

/// Everything the worked-example template reads.
#[derive(Debug, Serialize)]
struct WorkedExample {
    /// The picture of the system beside the problem statement.
    sketch: SketchCtx,
    /// A `[drive]` waveform: its series, the plot of the truncated drive and the response's
    /// harmonics.
    fourier: Option<FourierCtx>,
    title: String,
    file: String,
    name: String,
    /// `x`.
    q: String,
    /// `\dot{x}`.
    qdot: String,
    /// `\ddot{x}`.
    qddot: String,
    /// The natural frequency with the numbers, exact (empty without numbers).
    wn: String,
    /// `x_{0}`, `v_{0}`: the general solution's names for the initial values.
    x0_sym: String,
    v0_sym: String,
    unit: String,
    rate_unit: String,
    rotation: bool,
    energy: bool,
    small_angle: bool,
    has_numbers: bool,
    missing: Vec<String>,
    duration: String,
    data: Vec<DataRow>,
    initial: Vec<DataRow>,
    /// Some value is given in a unit other than SI (the table then says it is converted).
    converted: bool,
    eom: EomCtx,
    standard: StandardCtx,
    homogeneous: Option<StepCtx>,
    general: Vec<CaseCtx>,
    /// Why the numbers select the case worked out in `general`, LaTeX (with `--cases
    /// applying`, when there are other cases).
    selection: Option<String>,
    /// The cases the numbers do not select, in short (the "Other cases" section).
    other_cases: Vec<OtherCaseCtx>,
    numeric_values: Option<StepCtx>,
    numeric: Option<NumericCtx>,
    beats: Option<BeatsCtx>,
    growth: Option<GrowthCtx>,
    /// The damping ratio, regime and damped frequency (damped systems).
    damping: Option<DampingCtx>,
    /// The regime of the numeric solution (`undamped` without damping or numbers).
    numeric_regime: &'static str,
    /// The damping ratio with the numbers, LaTeX math (empty without).
    damping_zeta: String,
    /// True when a forcing term has an exponential factor (its exponent, not its frequency,
    /// is compared with the characteristic roots).
    exponential_drive: bool,
    /// Transient, steady state, amplitude and phase (damped systems with numbers).
    steady: Option<SteadyCtx>,
    /// The transmissibilities or the normalised amplitude (base excitation, unbalance).
    ratios: Option<RatiosCtx>,
    plot: Option<PlotCtx>,
    verification: Option<VerifyCtx>,
    verify_error: Option<String>,
}

/// A case of the general solution that the file's numbers do not select: its condition and
/// its result (the homogeneous solution of its regime, when damped, and the particular
/// solution).
#[derive(Debug, Serialize)]
struct OtherCaseCtx {
    /// The condition, LaTeX math.
    condition: String,
    /// The damping regime id.
    regime: &'static str,
    /// True at exact resonance.
    resonant: bool,
    /// The result.
    rows: Vec<Row>,
    /// True when the particular solution is that of the case worked out (`rows` then hold
    /// the homogeneous solution alone).
    same_particular: bool,
}

impl OtherCaseCtx {
    /// The short form of a fully built case, beside the case `chosen` that is worked out.
    fn of(case: &CaseCtx, chosen: &CaseCtx) -> OtherCaseCtx {
        let rows_of = |case: &CaseCtx, rule: &str| {
            case.steps
                .iter()
                .rev()
                .find(|s| s.step.rule == rule)
                .map(|s| s.step.rows.clone())
                .unwrap_or_default()
        };
        let particular = rows_of(case, "particular-solution");
        let same_particular = !particular.is_empty()
            && case.regime != "undamped"
            && particular
                .iter()
                .map(|r| &r.rhs)
                .eq(rows_of(chosen, "particular-solution")
                    .iter()
                    .map(|r| &r.rhs));
        let mut rows = rows_of(case, "homogeneous");
        if !same_particular {
            rows.extend(particular);
        }
        OtherCaseCtx {
            condition: case.condition.clone().unwrap_or_default(),
            regime: case.regime,
            resonant: case.resonant,
            rows,
            same_particular,
        }
    }
}

/// Why the file's numbers select the case `case`: the damping ratio against 1 and each
/// forcing frequency against the natural frequency, with the numbers, as LaTeX prose.
fn selection_latex(d: &Derivation, case: &Case) -> Option<String> {
    let numeric = d.numeric.as_ref()?;
    let mut facts = Vec::new();
    if let Some(zeta) = d.damping.as_ref().and_then(|z| z.zeta_value.as_ref()) {
        let rel = match numeric.regime {
            Regime::Underdamped => "<",
            Regime::CriticallyDamped => "=",
            Regime::Overdamped => ">",
            Regime::Undamped => return None,
        };
        let zeta = constant_latex(zeta);
        facts.push(if rel == "=" && zeta == "1" {
            "$\\zeta = 1$".to_string()
        } else {
            format!("$\\zeta = {zeta} {rel} 1$")
        });
    } else {
        let wn = d.standard.omega_n_value.as_ref()?;
        let values = d.model.values();
        // The frequencies as the file writes them: those of the case without resonance (a
        // resonant case writes its frequency as omega_n).
        let written = d
            .general
            .iter()
            .min_by_key(|c| c.frequencies.iter().filter(|f| f.multiplicity > 0).count())
            .unwrap_or(case);
        for (general, number) in written.frequencies.iter().zip(&numeric.frequencies) {
            if number.frequency.is_zero() {
                continue;
            }
            let symbol = &general.frequency;
            let written = if symbol.subs(&values) == *symbol {
                String::new()
            } else {
                format!("{} = ", latex(symbol))
            };
            facts.push(if number.multiplicity > 0 {
                format!("${written}\\omega_{{n}} = {}$", constant_latex(wn))
            } else {
                format!(
                    "${written}{} \\ne \\omega_{{n}} = {}$",
                    constant_latex(&number.frequency),
                    constant_latex(wn)
                )
            });
        }
    }
    if facts.is_empty() {
        return None;
    }
    Some(facts.join(" and "))
}

/// The damping ratio, the regime and the damped frequency of a damped system.
#[derive(Debug, Serialize)]
struct DampingCtx {
    /// `\zeta` in the parameters, LaTeX math.
    zeta: String,
    /// `\zeta` with the numbers: exact, then decimal, as far as they differ.
    zeta_value: Option<String>,
    /// The regime with the numbers (`underdamped`, `critically-damped`, `overdamped`).
    regime: Option<&'static str>,
    /// `\omega_d` with the numbers, when underdamped.
    omega_d_value: Option<String>,
    /// The damped period `2 pi / omega_d`, in s.
    damped_period: Option<String>,
}

fn damping_ctx(d: &Derivation) -> Option<DampingCtx> {
    let damping = d.damping.as_ref()?;
    let wd = damping.omega_d_value.as_ref();
    Some(DampingCtx {
        zeta: latex(&damping.zeta),
        zeta_value: damping.zeta_value.as_ref().map(constant_latex),
        regime: damping.regime.map(regime_id),
        omega_d_value: wd.map(constant_latex),
        damped_period: wd
            .and_then(value)
            .map(|w| decimal(2.0 * std::f64::consts::PI / w)),
    })
}

/// The steady state of a damped system with numbers.
#[derive(Debug, Serialize)]
struct SteadyCtx {
    /// The split of the response: `q_transient = …`, `q_steady = …`.
    split: Vec<Row>,
    /// One entry per forcing frequency.
    frequencies: Vec<SteadyFreqCtx>,
    /// The magnification and the phase (in degrees) against r for the file's damping ratio,
    /// as pgfplots table rows `r m phase` (with the header).
    curve: Option<String>,
    /// The largest r plotted.
    r_max: String,
    /// The operating points (r, magnification, lag in degrees), as plot numbers.
    points: Vec<[String; 3]>,
    /// The drive's amplitude changes with its frequency (the curve is then the amplitude
    /// over the static deflection of the drive at the file's frequency).
    varies: bool,
}

/// The amplitude and phase at one forcing frequency.
#[derive(Debug, Serialize)]
struct SteadyFreqCtx {
    /// The frequency, LaTeX math (exact, then decimal).
    frequency: String,
    /// True for a constant force (frequency 0).
    zero: bool,
    /// The coefficient of the cosine in the steady state, by its decimal (`\approx 0.282429`):
    /// the particular solution above shows it exactly.
    cos_coefficient: String,
    /// The coefficient of the sine, likewise.
    sin_coefficient: String,
    /// `X = sqrt(As^2 + Bs^2)`, likewise.
    amplitude: String,
    /// `phi` in `[0, 2 pi)` rad, decimal.
    phase: String,
    /// `phi` in degrees, decimal.
    phase_degrees: String,
    /// `r = omega / omega_n`, decimal.
    ratio: String,
    /// The forcing amplitude per unit inertia at this frequency: relation and value.
    forcing_amplitude: Option<String>,
    /// The forcing's phase `psi` in degrees, decimal.
    forcing_phase_degrees: String,
    /// `X omega_n^2 / f`, decimal.
    magnification: String,
    /// The lag `phi - psi` behind the drive, in degrees, decimal.
    lag_degrees: String,
    /// True when the frequency is exactly the natural frequency.
    resonance: bool,
    /// The row of the table that lists several frequencies: `omega`, `r`, `X`, `phi` (deg),
    /// `f`, `psi` (deg), the magnification and the lag (deg), decimals (`f` and after are
    /// empty without a forcing amplitude).
    row: Vec<String>,
}

/// Points of the magnification curve in the worked example.
const CURVE_POINTS: usize = 301;

fn steady_ctx(d: &Derivation) -> Option<SteadyCtx> {
    if d.steady.is_empty() {
        return None;
    }
    let wn_expr = d.standard.omega_n_value.as_ref()?;
    let wn = value(wn_expr)?;
    let zeta = d
        .damping
        .as_ref()
        .and_then(|z| z.zeta_value.as_ref())
        .and_then(value)?;
    // Each part with decimal coefficients: its exact terms are those of the total response
    // just above.
    let split = first_step(d, Stage::Numeric, Rule::SteadyState)
        .map(|(_, s)| {
            s.equations
                .iter()
                .filter(|e| e.lhs != Expr::var("X"))
                .map(|e| {
                    let exact = row(e);
                    match decimal_response(&e.rhs) {
                        Some(dec) => Row::new(exact.lhs, "\\approx", dec, None),
                        None => exact,
                    }
                })
                .collect()
        })
        .unwrap_or_default();
    let frequencies: Vec<SteadyFreqCtx> = d
        .steady
        .iter()
        .map(|st| {
            let w = value(&st.frequency).unwrap_or(f64::NAN);
            let r = w / wn;
            let (_, m, lag) = st.magnification(wn).unwrap_or((r, f64::NAN, f64::NAN));
            let zero = st.frequency.is_zero();
            SteadyFreqCtx {
                frequency: constant_latex(&st.frequency),
                zero,
                // The particular solution just above shows them exactly.
                cos_coefficient: decimal_relation(&st.cos_coefficient),
                sin_coefficient: decimal_relation(&st.sin_coefficient),
                amplitude: constant_relation("X", &st.amplitude),
                phase: decimal(st.phase),
                phase_degrees: decimal(st.phase.to_degrees()),
                ratio: decimal(r),
                magnification: decimal(m),
                lag_degrees: decimal(lag),
                forcing_amplitude: st
                    .forcing_amplitude
                    .as_ref()
                    .map(|f| constant_relation("f", f)),
                forcing_phase_degrees: decimal(st.forcing_phase.to_degrees()),
                resonance: &st.frequency == wn_expr,
                row: {
                    let mut row = vec![
                        decimal(w),
                        decimal(r),
                        value(&st.amplitude).map(decimal).unwrap_or_default(),
                        decimal(st.phase.to_degrees()),
                    ];
                    if let Some(f) = st.forcing_amplitude.as_ref().and_then(value) {
                        row.extend([
                            decimal(f),
                            decimal(st.forcing_phase.to_degrees()),
                            decimal(m),
                            decimal(lag),
                        ]);
                    } else {
                        row.extend(std::iter::repeat_n(String::new(), 4));
                    }
                    row
                },
            }
        })
        .collect();
    let points = d
        .steady
        .iter()
        .filter(|st| !st.frequency.is_zero())
        .filter_map(|st| {
            let (r, m, lag) = st.magnification(wn)?;
            Some([plot_number(r), plot_number(m), plot_number(lag)])
        })
        .collect();
    let r_top = d
        .steady
        .iter()
        .filter_map(|st| value(&st.frequency))
        .map(|w| w / wn)
        .fold(0.0, f64::max);
    let r_max = if r_top > 2.4 {
        (1.25 * r_top).ceil()
    } else {
        3.0
    };
    // The curve is the derivation's own sweep of the driving frequency.
    let sweep = crate::derive::sweep(d);
    let curve = (zeta.is_finite() && zeta > 0.0 && r_max.is_finite())
        .then(|| {
            let sweep = sweep.as_ref()?;
            let mut table = String::with_capacity(CURVE_POINTS * 36);
            table.push_str("r m phase \\\\\n");
            for i in 0..CURVE_POINTS {
                let r = r_max * i as f64 / (CURVE_POINTS - 1) as f64;
                let Some((m, lag)) = sweep.magnification(r, zeta) else {
                    continue;
                };
                table.push_str(&plot_number(r));
                table.push(' ');
                table.push_str(&plot_number(m));
                table.push(' ');
                table.push_str(&plot_number(lag));
                table.push_str(" \\\\\n");
            }
            Some(table)
        })
        .flatten();
    Some(SteadyCtx {
        split,
        frequencies,
        curve,
        r_max: plot_number(r_max),
        points,
        varies: sweep.is_some_and(|s| s.amplitude_varies(zeta)),
    })
}

/// The `frequency-ratio` step for the worked example: its sentence, its formulas and, per
/// quantity, a pgfplots table of the formula against `r` for the damping ratios of the
/// frequency-response figure and the system's own.
#[derive(Debug, Serialize)]
struct RatiosCtx {
    /// The step's sentence, LaTeX.
    text: String,
    /// The formulas.
    rows: Vec<Row>,
    /// One plot per quantity.
    plots: Vec<RatioPlotCtx>,
    /// The upper end of the `r` axis.
    r_max: String,
}

/// One quantity against `r`.
#[derive(Debug, Serialize)]
struct RatioPlotCtx {
    /// The quantity's name, LaTeX math.
    name: String,
    /// `r` then one column per damping ratio, rows separated by `\\`.
    table: String,
    /// The columns after `r`: `(column name, legend entry, true for the system's own)`.
    columns: Vec<(String, String, bool)>,
    /// The problem's point `(r, value)`, when it has numbers.
    point: Option<[String; 2]>,
    /// The upper end of the value axis.
    y_max: String,
}

fn ratios_ctx(d: &Derivation) -> Option<RatiosCtx> {
    let ratios = d.ratios.as_ref()?;
    let (_, step) = d
        .steps
        .steps()
        .iter()
        .enumerate()
        .find(|(_, s)| s.rule == Rule::FrequencyRatio)?;
    let zeta_system = d
        .damping
        .as_ref()
        .and_then(|z| z.zeta_value.as_ref())
        .and_then(value)
        .unwrap_or(0.0);
    let r_max = match ratios.ratio {
        Some(r) if r > 2.4 => (1.25 * r).ceil(),
        _ => 3.0,
    };
    let mut zetas: Vec<(f64, bool)> = if d.damping.is_some() {
        super::plot::FREQUENCY_RESPONSE_ZETAS
            .iter()
            .filter(|z| (**z - zeta_system).abs() > 1e-12)
            .map(|&z| (z, false))
            .collect()
    } else {
        Vec::new()
    };
    zetas.push((zeta_system, true));
    let mut env: BTreeMap<Symbol, f64> = d
        .model
        .values()
        .iter()
        .filter_map(|(s, v)| Some((s.clone(), value(v)?)))
        .collect();
    let mut plots = Vec::new();
    for q in &ratios.quantities {
        let mut table = String::from("r");
        let columns: Vec<(String, String, bool)> = zetas
            .iter()
            .enumerate()
            .map(|(i, &(z, own))| {
                let legend = if own && d.damping.is_some() {
                    format!("$\\zeta = {}$ (this system)", decimal(z))
                } else if own {
                    "undamped".to_string()
                } else {
                    format!("$\\zeta = {}$", decimal(z))
                };
                (format!("q{i}"), legend, own)
            })
            .collect();
        for (c, _, _) in &columns {
            table.push(' ');
            table.push_str(c);
        }
        table.push_str(" \\\\\n");
        let mut top: f64 = 1.0;
        for i in 0..CURVE_POINTS {
            let r = r_max * i as f64 / (CURVE_POINTS - 1) as f64;
            table.push_str(&plot_number(r));
            env.insert(Symbol::new("r"), r);
            for &(z, _) in &zetas {
                env.insert(Symbol::new("zeta"), z);
                let v = q.formula.eval_f64(&env).ok().filter(|v| v.is_finite());
                table.push(' ');
                match v {
                    Some(v) => {
                        top = top.max(v.min(RATIO_CAP));
                        table.push_str(&plot_number(v));
                    }
                    None => table.push_str("nan"),
                }
            }
            table.push_str(" \\\\\n");
        }
        plots.push(RatioPlotCtx {
            name: latex(&q.name),
            table,
            columns,
            point: ratios
                .ratio
                .zip(q.value)
                .map(|(r, v)| [plot_number(r), plot_number(v)]),
            y_max: plot_number((1.06 * top).min(RATIO_CAP)),
        });
    }
    Some(RatiosCtx {
        text: sentence(&Latex, &step.text),
        rows: rows(&step.equations, None),
        plots,
        r_max: plot_number(r_max),
    })
}

/// The largest value a ratio plot shows (lightly damped curves peak far higher).
const RATIO_CAP: f64 = 6.0;

/// The power of ten that brings tick labels of an axis whose values reach `largest` in
/// magnitude to between 1 and 10 (`4e-4` gives 4), when plain decimals would not read well
/// (below 0.05 or from 10^4); `None` otherwise.
fn tick_scale(largest: f64) -> Option<i32> {
    (largest.is_finite() && largest > 0.0 && !(0.05..1e4).contains(&largest))
        .then(|| -(largest.log10().floor() as i32))
}

fn first_step(d: &Derivation, stage: Stage, rule: Rule) -> Option<(usize, &Step)> {
    d.steps
        .steps()
        .iter()
        .enumerate()
        .find(|(_, s)| s.stage == stage && s.rule == rule)
        .map(|(i, s)| (i + 1, s))
}

/// The TikZ sketch of the system (`derive::sketch`): the template draws one per kind.
#[derive(Debug, Serialize)]
struct SketchCtx {
    /// The kind's name in the file (`vertical`, ...).
    kind: &'static str,
    /// A damper is drawn.
    damper: bool,
    /// The static equilibrium of a hanging mass is marked.
    gravity: bool,
    /// The coordinate, LaTeX.
    q: String,
    /// The base's motion, LaTeX (`y(t)`; empty without one).
    base: String,
}

impl SketchCtx {
    fn new(d: &Derivation) -> SketchCtx {
        let s = crate::derive::sketch(d);
        SketchCtx {
            kind: s.kind.name(),
            damper: s.damper,
            gravity: s.gravity,
            q: sym_latex(&d.model.coordinate.symbol, 0),
            base: d.model.prescribed.first().map_or(String::new(), |p| {
                format!("{}(t)", latex(&Expr::var(&p.name)))
            }),
        }
    }
}

impl WorkedExample {
    fn new(
        d: &Derivation,
        report: Option<&Report>,
        verify_error: Option<String>,
        memo: &StepRows,
        cases: Cases,
    ) -> WorkedExample {
        let m = &d.model;
        let q = &m.coordinate.symbol;
        let values = m.values();
        let values_f64: BTreeMap<Symbol, f64> = values
            .iter()
            .filter_map(|(s, v)| value(v).map(|x| (s.clone(), x)))
            .collect();
        let data = m
            .parameters
            .iter()
            .map(|p| DataRow {
                symbol: latex(&Expr::var(&p.name)),
                value: match (&p.written, &p.given) {
                    (Some(written), Some(g)) => {
                        let mut given = given_latex(g);
                        if written.has_symbols() {
                            given = format!("{} = {given}", latex(written));
                        }
                        converted_latex(&given, p.value.as_ref())
                    }
                    (Some(written), None) => value_latex(&written_latex(written), p.value.as_ref()),
                    (None, _) => String::new(),
                },
                unit: unit::latex_text(p.si_unit()),
                about: escape_latex(&p.about),
            })
            .collect();
        let (x0, v0) = match &d.initial {
            Some((a, b)) => (Some(a), Some(b)),
            None => (None, None),
        };
        let init_value = |t: &Term, given: &Option<Given>, exact: Option<&Expr>| {
            let written = match given {
                Some(g) => return converted_latex(&given_latex(g), exact),
                None => t
                    .expr
                    .as_num()
                    .and_then(exact_decimal)
                    .unwrap_or_else(|| latex(&t.expr)),
            };
            value_latex(&written, exact)
        };
        let converted = m.parameters.iter().any(|p| p.given.is_some())
            || m.initial_position_given.is_some()
            || m.initial_velocity_given.is_some();
        let x0_sym = latex(&Expr::var(&format!("{q}0")));
        let v0_sym = latex(&Expr::var("v0"));
        let initial = vec![
            DataRow {
                symbol: format!("{x0_sym} = {}(0)", sym_latex(q, 0)),
                value: init_value(&m.initial_position, &m.initial_position_given, x0),
                unit: unit::latex_text(&m.coordinate.unit),
                about: "initial ".to_string()
                    + match m.coordinate.motion {
                        Motion::Translation => "position",
                        Motion::Rotation => "angle",
                    },
            },
            DataRow {
                symbol: format!("{v0_sym} = {}(0)", sym_latex(q, 1)),
                value: init_value(&m.initial_velocity, &m.initial_velocity_given, v0),
                unit: unit::latex_text(&unit::rate(&m.coordinate.unit)),
                about: "initial ".to_string()
                    + match m.coordinate.motion {
                        Motion::Translation => "velocity",
                        Motion::Rotation => "angular velocity",
                    },
            },
        ];

        let eom = eom_ctx(d);
        let standard = standard_ctx(d, &values_f64);

        // The general solution: the shared homogeneous step, then one block per case.
        let general_steps: Vec<(usize, &Step)> = d
            .steps
            .steps()
            .iter()
            .enumerate()
            .filter(|(_, s)| s.stage == Stage::General)
            .map(|(i, s)| (i + 1, s))
            .collect();
        let cite = cites_module(d);
        // A damped system shows each regime's homogeneous solution in its case.
        let homogeneous = general_steps
            .iter()
            .find(|(_, s)| s.rule == Rule::Homogeneous)
            .filter(|_| cite)
            .map(|(i, s)| step_ctx(*i, s, Target::Latex, cite, memo));
        let (general_view, numeric_view) = if cite {
            (CaseView::Full, CaseView::Full)
        } else {
            (CaseView::DampedGeneral, CaseView::DampedNumeric)
        };
        let general = d
            .general
            .iter()
            .map(|c| {
                let steps: Vec<(usize, &Step)> = general_steps
                    .iter()
                    .filter(|(_, s)| s.condition.is_some() && s.condition == c.condition)
                    .copied()
                    .collect();
                case_ctx(&steps, Some(c), general_view, false, memo)
            })
            .collect::<Vec<_>>();
        // With a single unconditional case, its steps carry no condition.
        let general = if d.general.len() == 1 && d.general[0].condition.is_none() {
            let steps: Vec<(usize, &Step)> = general_steps
                .iter()
                .filter(|(_, s)| !matches!(s.rule, Rule::Homogeneous | Rule::Check))
                .copied()
                .collect();
            vec![case_ctx(
                &steps,
                d.general.first(),
                general_view,
                false,
                memo,
            )]
        } else {
            general
        };
        // The case that the numbers select is worked out; the others are summarised.
        let applying = (cases == Cases::Applying && general.len() > 1)
            .then(|| d.applying_case())
            .flatten();
        let (general, selection, other_cases) = match applying {
            Some(i) => {
                let selection = selection_latex(d, &d.general[i]);
                let mut general = general;
                let chosen = general.remove(i);
                let others = general
                    .iter()
                    .map(|c| OtherCaseCtx::of(c, &chosen))
                    .collect();
                (vec![chosen], selection, others)
            }
            None => (general, None, Vec::new()),
        };

        let numeric_values = first_step(d, Stage::Numeric, Rule::Numeric)
            .map(|(i, s)| step_ctx(i, s, Target::Latex, cite, memo));
        let numeric = d.numeric.as_ref().map(|case| {
            let steps: Vec<(usize, &Step)> = d
                .steps
                .steps()
                .iter()
                .enumerate()
                .filter(|(_, s)| {
                    s.stage == Stage::Numeric
                        && !matches!(
                            s.rule,
                            Rule::Numeric
                                | Rule::Check
                                | Rule::Beats
                                | Rule::Resonance
                                | Rule::Response
                                | Rule::SteadyState
                                | Rule::FrequencyRatio
                        )
                })
                .map(|(i, s)| (i + 1, s))
                .collect();
            let response_step = first_step(d, Stage::Numeric, Rule::Response);
            let (peak, peak_time) = match report {
                Some(r) => (
                    Some(decimal(r.peak_closed_form)),
                    Some(decimal(r.peak_closed_form_time)),
                ),
                None => (None, None),
            };
            let response = Row::new(
                format!("{}(t)", sym_latex(q, 0)),
                "=",
                latex(&case.response),
                response_step
                    .and_then(|(_, s)| s.cites)
                    .filter(|_| cite)
                    .map(escape_latex),
            );
            let response_decimal = decimal_response(&case.response)
                .map(|dec| Row::new(format!("{}(t)", sym_latex(q, 0)), "\\approx", dec, None));
            // An exact response longer than a few lines is shown by its decimals alone.
            let (response, response_decimal) = match response_decimal {
                Some(dec) if response.lines.len() > MAX_EXACT_LINES + 1 => (
                    Row {
                        tag: response.tag,
                        ..dec
                    },
                    None,
                ),
                other => (response, other),
            };
            NumericCtx {
                case: case_ctx(&steps, Some(case), numeric_view, true, memo),
                response,
                response_decimal,
                split_below: false,
                peak,
                peak_time,
                x0: x0.map(constant_latex).unwrap_or_default(),
                v0: v0.map(constant_latex).unwrap_or_default(),
            }
        });

        // The transient and steady state below show the response's decimals, split; the
        // total response then shows its exact form alone.
        let steady = steady_ctx(d);
        let mut numeric = numeric;
        // A response too long for its exact form is already shown by its decimals; it is then
        // named as the sum of the parts below instead of being written out twice.
        if let (Some(n), Some(st)) = (numeric.as_mut(), steady.as_ref()) {
            if !st.split.is_empty() {
                n.response_decimal = None;
                if n.response.rel == "\\approx" {
                    let parts: Vec<&str> = st.split.iter().map(|r| r.lhs.as_str()).collect();
                    n.response = Row {
                        tag: n.response.tag.take(),
                        ..Row::new(n.response.lhs.clone(), "=", parts.join(" + "), None)
                    };
                    n.split_below = true;
                }
            }
        }

        let beats = d.beats.as_ref().map(|b| {
            let step = first_step(d, Stage::Numeric, Rule::Beats);
            let period = |e: &Expr| constant_latex(e);
            BeatsCtx {
                // The first equation is (13), the first number of the step's range.
                rows: step
                    .map(|(_, s)| {
                        let first = s.cites.and_then(|c| c.split(['–', '-', ',']).next());
                        rows(&s.equations[..s.equations.len().min(1)], first)
                    })
                    .unwrap_or_default(),
                envelope: latex(&b.envelope),
                carrier: latex(&b.carrier),
                amplitude: constant_latex(&b.amplitude),
                carrier_period: period(&b.carrier_period),
                envelope_period: period(&b.envelope_period),
                beat_period: period(&b.beat_period),
                tag: step.and_then(|(_, s)| s.cites).map(escape_latex),
            }
        });
        let growth = d.growth.as_ref().map(|g| GrowthCtx {
            rate: constant_latex(&g.rate),
            envelope: latex(&g.envelope),
            tag: first_step(d, Stage::Numeric, Rule::Resonance)
                .and_then(|(_, s)| s.cites)
                .map(escape_latex),
        });

        let plot = plot_ctx(d, report);
        let verification = report.map(verify_ctx);
        let missing = m
            .missing_values()
            .iter()
            .map(|s| latex(&Expr::var(s)))
            .collect();
        WorkedExample {
            sketch: SketchCtx::new(d),
            fourier: fourier_ctx(d),
            title: escape_latex(&m.title),
            file: escape_latex(&m.file),
            name: escape_latex(&m.name),
            q: sym_latex(q, 0),
            qdot: sym_latex(q, 1),
            qddot: sym_latex(q, 2),
            wn: d
                .standard
                .omega_n_value
                .as_ref()
                .map(latex)
                .unwrap_or_default(),
            x0_sym,
            v0_sym,
            unit: unit::latex_text(&m.coordinate.unit),
            rate_unit: unit::latex_text(&unit::rate(&m.coordinate.unit)),
            rotation: m.coordinate.motion == Motion::Rotation,
            energy: matches!(m.system, System::Energy { .. }),
            small_angle: m.approximation == Approximation::SmallAngle,
            has_numbers: d.numeric.is_some(),
            missing,
            duration: decimal(m.duration),
            data,
            initial,
            converted,
            eom,
            standard,
            homogeneous,
            general,
            selection,
            other_cases,
            numeric_values,
            numeric,
            beats,
            growth,
            damping: damping_ctx(d),
            damping_zeta: d
                .damping
                .as_ref()
                .and_then(|z| z.zeta_value.as_ref())
                .map(constant_latex)
                .unwrap_or_default(),
            numeric_regime: regime_id(d.numeric.as_ref().map_or(Regime::Undamped, |c| c.regime)),
            exponential_drive: d
                .general
                .iter()
                .chain(&d.numeric)
                .any(|c| c.frequencies.iter().any(|f| !f.rate.is_zero())),
            steady,
            ratios: ratios_ctx(d),
            plot,
            verification,
            verify_error: verify_error.map(|e| prose_latex(&e)),
        }
    }
}

/// LaTeX labels for the left sides of the Lagrange step (named `T`, `dT/dq'`, …).
fn lagrange_label(name: &str, q: &str) -> Option<String> {
    let qt = sym_latex(q, 0);
    let qd = sym_latex(q, 1);
    let table = [
        ("T".to_string(), "T".to_string()),
        ("V".to_string(), "V".to_string()),
        ("Q".to_string(), "Q".to_string()),
        (
            format!("dT/d{q}'"),
            format!("\\frac{{\\partial T}}{{\\partial {qd}}}"),
        ),
        (
            format!("d/dt(dT/d{q}')"),
            format!("\\frac{{d}}{{dt}} \\frac{{\\partial T}}{{\\partial {qd}}}"),
        ),
        (
            format!("dT/d{q}"),
            format!("\\frac{{\\partial T}}{{\\partial {qt}}}"),
        ),
        (
            format!("dV/d{q}"),
            format!("\\frac{{\\partial V}}{{\\partial {qt}}}"),
        ),
        (
            format!("dD/d{q}'"),
            format!("\\frac{{\\partial D}}{{\\partial {qd}}}"),
        ),
    ];
    table.into_iter().find(|(n, _)| n == name).map(|(_, l)| l)
}

fn eom_ctx(d: &Derivation) -> EomCtx {
    let m = &d.model;
    let q = &m.coordinate.symbol;
    let (inertia, terms, forces) = match &m.system {
        System::Balance { inertia, terms } => (
            latex(&inertia.expr),
            terms.iter().map(labelled).collect(),
            Vec::new(),
        ),
        System::Energy { forces, .. } => (
            String::new(),
            Vec::new(),
            forces.iter().map(labelled).collect(),
        ),
    };
    let (mut kinetic, mut potential, mut generalised) =
        (String::new(), String::new(), String::new());
    let dissipation = match &m.system {
        System::Energy {
            dissipation: Some(d),
            ..
        } => Some(latex(&d.expr)),
        _ => None,
    };
    let mut lagrange = Vec::new();
    if let Some((_, s)) = first_step(d, Stage::Model, Rule::Lagrange) {
        for e in &s.equations {
            let mut r = row(e);
            match e.lhs.as_sym().map(|n| n.name()) {
                Some("T") => kinetic = r.rhs,
                Some("V") => potential = r.rhs,
                Some("Q") => generalised = r.rhs,
                Some(name) => {
                    if let Some(label) = lagrange_label(name, q) {
                        r.lhs = label;
                    }
                    lagrange.push(r);
                }
                None => lagrange.push(r),
            }
        }
    }
    let product_to_sum = first_step(d, Stage::Model, Rule::ProductToSum).map(|(_, s)| s);
    let linear_cite = first_step(d, Stage::Model, Rule::EquationOfMotion)
        .and_then(|(_, s)| s.cites)
        .filter(|_| cites_module(d));
    let lagrange = pair_short_rows(lagrange);
    EomCtx {
        acceleration: sym_latex(q, 2),
        inertia,
        terms,
        lagrange,
        dissipation,
        kinetic,
        potential,
        generalised,
        original: row(&d.eom.original),
        forces,
        approximated: d
            .eom
            .approximated
            .iter()
            .map(|a| ApproxCtx {
                label: escape_latex(&a.label),
                before: latex(&a.before),
                after: latex(&a.after),
            })
            .collect(),
        linear: rows(std::slice::from_ref(&d.eom.linear), linear_cite).remove(0),
        rates: m.rates.iter().map(latex).collect(),
        motions: m
            .prescribed
            .iter()
            .map(|p| MotionCtx {
                name: latex(&Expr::var(&p.name)),
                expr: latex(&p.expr),
                about: if p.about.is_empty() {
                    "motion".to_string()
                } else {
                    escape_latex(&p.about)
                },
            })
            .collect(),
        product_to_sum: product_to_sum
            .map(|s| s.equations.iter().map(row).collect())
            .unwrap_or_default(),
        product_to_sum_text: product_to_sum
            .map(|s| sentence(&Latex, &s.text))
            .unwrap_or_default(),
        prescribed: first_step(d, Stage::Model, Rule::PrescribedMotion)
            .map(|(_, s)| {
                s.equations
                    .iter()
                    .filter(|e| {
                        e.lhs
                            .as_sym()
                            .is_some_and(|y| m.prescribed.iter().any(|p| p.name == y.name()))
                    })
                    .map(row)
                    .collect()
            })
            .unwrap_or_default(),
    }
}

fn standard_ctx(d: &Derivation, values: &BTreeMap<Symbol, f64>) -> StandardCtx {
    let s = &d.standard;
    let equation = first_step(d, Stage::Model, Rule::StandardForm)
        .map(|(_, st)| rows(&st.equations, st.cites.filter(|_| cites_module(d))))
        .unwrap_or_default();
    let numeric = first_step(d, Stage::Numeric, Rule::Check)
        .map(|(_, st)| rows(&st.equations, None))
        .and_then(|mut r| (!r.is_empty()).then(|| r.remove(0)));
    let wn = s.omega_n_value.as_ref();
    let wn_f = wn.and_then(value);
    let amplitudes = s
        .amplitudes
        .iter()
        .map(|a| {
            let mut r = row(a);
            if let Ok(v) = a.rhs.eval_f64(values) {
                if d.numeric.is_some() && v.is_finite() {
                    r.rhs_read = format!("{} = {}", r.rhs, decimal(v));
                }
            }
            r
        })
        .collect();
    let amplitudes = pair_short_rows(amplitudes);
    StandardCtx {
        divisor: latex(&d.eom.inertia),
        equation,
        omega_n_squared: latex(&s.omega_n_squared),
        omega_n: latex(&s.omega_n),
        omega_n_value: wn.map(constant_latex),
        frequency_hz: wn_f.map(|w| decimal(w / (2.0 * std::f64::consts::PI))),
        period: wn_f.map(|w| decimal(2.0 * std::f64::consts::PI / w)),
        amplitudes,
        numeric,
    }
}

fn plot_ctx(d: &Derivation, report: Option<&Report>) -> Option<PlotCtx> {
    let duration = d.model.duration;
    if !(duration.is_finite() && duration > 0.0) {
        return None;
    }
    let n = PLOT_SAMPLES - 1;
    let times: Vec<f64> = (0..=n).map(|i| duration * i as f64 / n as f64).collect();
    let samples = crate::response::evaluate_positions(d, &times).ok()?;
    let envelope = d
        .beats
        .as_ref()
        .map(|b| &b.envelope)
        .or(d.growth.as_ref().map(|g| &g.envelope));
    let t = [crate::solve::time()];
    let envelope = envelope.map(|e| e.compile(&t)).transpose().ok()?;
    // The steady state of a damped system, drawn under the response.
    let steady = d
        .numeric
        .as_ref()
        .filter(|_| !d.steady.is_empty())
        .map(|c| c.particular.compile(&t))
        .transpose()
        .ok()?;
    let columns = 2 + 2 * usize::from(envelope.is_some()) + usize::from(steady.is_some());
    let mut table = String::with_capacity(16 + samples.len() * (4 + 12 * columns));
    table.push_str(match (envelope.is_some(), steady.is_some()) {
        (true, _) => "t x upper lower \\\\\n",
        (false, true) => "t x steady \\\\\n",
        (false, false) => "t x \\\\\n",
    });
    for (tv, x) in times.iter().zip(&samples) {
        if !x.is_finite() {
            return None;
        }
        table.push_str(&plot_number(*tv));
        table.push(' ');
        table.push_str(&plot_number(*x));
        if let Some(env) = &envelope {
            let e = env.eval(&[*tv]).ok()?;
            table.push(' ');
            table.push_str(&plot_number(e));
            table.push(' ');
            table.push_str(&plot_number(-e));
        } else if let Some(p) = &steady {
            let v = p.eval(&[*tv]).ok()?;
            table.push(' ');
            table.push_str(&plot_number(v));
        }
        table.push_str(" \\\\\n");
    }
    let table = table;
    let original = report
        .filter(|r| r.approximated && !r.samples.is_empty())
        .map(|r| {
            let stride = r.samples.len().div_ceil(PLOT_SAMPLES).max(1);
            let mut s = String::with_capacity(16 + PLOT_SAMPLES * 28);
            s.push_str("t x \\\\\n");
            let last = r.samples.len() - 1;
            for (i, p) in r.samples.iter().enumerate() {
                if (i % stride == 0 || i == last) && p.original.is_finite() {
                    s.push_str(&plot_number(p.t));
                    s.push(' ');
                    s.push_str(&plot_number(p.original));
                    s.push_str(" \\\\\n");
                }
            }
            s
        });
    Some(PlotCtx {
        duration: plot_number(duration),
        y_scale: tick_scale(samples.iter().fold(0.0, |m: f64, x| m.max(x.abs()))),
        table,
        envelope: envelope.is_some(),
        steady: envelope.is_none() && steady.is_some(),
        original,
    })
}

/// A number for a pgfplots table or option: plain ASCII, 7 significant digits.
fn plot_number(x: f64) -> String {
    number::plain_sig(x, PLOT_DIGITS)
}

/// A `[drive]` waveform in the worked example.
#[derive(Debug, Serialize)]
struct FourierCtx {
    /// The drive's label, escaped.
    label: String,
    /// `square`, `triangle` or `sawtooth`.
    waveform: &'static str,
    /// The peak value and the period, LaTeX math.
    amplitude: String,
    period: String,
    /// The number of kept terms.
    count: usize,
    /// The drive's symbol in the balance (`F` or `M`), LaTeX math.
    symbol: String,
    /// The step `fourier-series`: its sentence and equations.
    series_text: String,
    series: Vec<Row>,
    /// Over two periods: `t series exact` rows for pgfplots (empty without numbers).
    table: String,
    /// `2 T`, seconds.
    t_max: String,
    /// The step `harmonic-response`, if solved with numbers.
    response_text: String,
    response: Vec<Row>,
    /// Per harmonic: `n`, `n omega_0`, `b_n`, `C_n` (or empty at resonance), `r_n`.
    harmonics: Vec<[String; 5]>,
    /// `(n,C_n)` coordinates of the bar chart.
    bars: String,
    /// The largest harmonic index kept.
    n_max: u32,
    /// The unit of the drive (`N` or `N m`), LaTeX text.
    drive_unit: &'static str,
}

fn fourier_ctx(d: &Derivation) -> Option<FourierCtx> {
    let f = d.fourier.as_ref()?;
    let series = first_step(d, Stage::Model, Rule::FourierSeries).map(|(_, s)| s)?;
    let response = first_step(d, Stage::Numeric, Rule::HarmonicResponse).map(|(_, s)| s);
    let mut table = String::new();
    let mut t_max = String::new();
    if let Some(period) = f.period_value() {
        let samples = 480;
        t_max = plot_number(2.0 * period);
        table.push_str("t series exact \\\\ ");
        for i in 0..=samples {
            let t = 2.0 * period * f64::from(i) / f64::from(samples);
            if let Some((sum, exact)) = f.values_at(t) {
                table.push_str(&format!(
                    "{} {} {} \\\\ ",
                    plot_number(t),
                    plot_number(sum),
                    plot_number(exact)
                ));
            }
        }
    }
    let mut bars = String::new();
    let harmonics = f
        .terms
        .iter()
        .map(|t| {
            let show = |v: Option<f64>| v.map(decimal).unwrap_or_default();
            if let Some(x) = t.amplitude_value {
                bars.push_str(&format!("({},{})", t.n, plot_number(x)));
            }
            [
                t.n.to_string(),
                show(t.frequency_value.as_ref().and_then(value)),
                show(t.coefficient_value.as_ref().and_then(value)),
                show(t.amplitude_value),
                show(t.ratio),
            ]
        })
        .collect();
    let symbol = match d.model.coordinate.motion {
        Motion::Translation => "F",
        Motion::Rotation => "M",
    };
    Some(FourierCtx {
        label: escape_latex(&f.label),
        waveform: f.waveform.name(),
        amplitude: latex(&f.amplitude),
        period: latex(&f.period),
        count: f.terms.len(),
        symbol: latex(&Expr::var(symbol)),
        series_text: sentence(&Latex, &series.text),
        series: series.equations.iter().map(row).collect(),
        table,
        t_max,
        response_text: response
            .map(|s| sentence(&Latex, &s.text))
            .unwrap_or_default(),
        response: response
            .map(|s| s.equations.iter().map(row).collect())
            .unwrap_or_default(),
        harmonics,
        bars,
        n_max: f.terms.last().map_or(1, |t| t.n),
        drive_unit: match d.model.coordinate.motion {
            Motion::Translation => "N",
            Motion::Rotation => "N\\,m",
        },
    })
}

/// Significant digits of a [`plot_number`].
const PLOT_DIGITS: usize = 7;

fn verify_ctx(r: &Report) -> VerifyCtx {
    let diff = if r.peak_original > 0.0 {
        100.0 * (r.peak_original - r.peak_linear).abs() / r.peak_original
    } else {
        0.0
    };
    VerifyCtx {
        passed: r.passed(),
        relative_tolerance: decimal(crate::verify::RELATIVE_TOLERANCE),
        points: r.samples.len(),
        tolerance: decimal(r.tolerance()),
        integrator_tolerance: decimal(r.integrator_tolerance),
        linear_max_error: decimal(r.linear_max_error),
        linear_max_error_time: decimal(r.linear_max_error_time),
        peak_closed_form: decimal(r.peak_closed_form),
        peak_closed_form_time: decimal(r.peak_closed_form_time),
        peak_linear: decimal(r.peak_linear),
        peak_linear_time: decimal(r.peak_linear_time),
        approximated: r.approximated,
        peak_original: decimal(r.peak_original),
        peak_original_time: decimal(r.peak_original_time),
        model_max_error: decimal(r.model_max_error),
        model_max_error_time: decimal(r.model_max_error_time),
        peak_difference_percent: number::parts(diff, 2).0,
        underestimates: r.peak_linear < r.peak_original,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A substituted guess: a left side of eight terms, far wider than a line, equal to one
    /// forcing term. The whole equation is broken at its terms, the relation leads the right
    /// side's line, every line fits, and nothing is lost or reordered.
    #[test]
    fn a_wide_left_side_breaks_with_the_equation() {
        let term = |s: &str, f: &str| {
            format!("{s} \\frac{{2 \\omega X_{{1}}}}{{\\tau}} e^{{-\\frac{{t}}{{\\tau}}}} \\{f}\\left(\\omega t\\right)")
        };
        let terms: Vec<String> = (0..8)
            .map(|i| {
                term(
                    if i % 3 == 2 { "-" } else { "+" },
                    if i % 2 == 0 { "sin" } else { "cos" },
                )
            })
            .collect();
        let lhs = terms.join(" ").trim_start_matches("+ ").to_string();
        let rhs = "f_{0} e^{-\\frac{t}{\\tau}} \\cos\\left(\\omega t\\right)";
        let (lines, whole) = equation_lines(&lhs, "=", rhs);
        assert!(whole, "{lines:?}");
        assert!(lines.len() >= 3, "{lines:?}");
        for (i, l) in lines.iter().enumerate() {
            let indent = if i == 0 { 0.0 } else { 6.0 };
            assert!(
                visual_width(l) + indent <= LINE_WIDTH,
                "line {i} too wide: {l}"
            );
        }
        assert_eq!(lines.join(" "), format!("{lhs} = {rhs}"));
        assert!(lines
            .last()
            .is_some_and(|l| l.starts_with("= ") || l.contains(" = ")));
        // A narrow left side stays before the alignment point; a short equation is not broken.
        let (lines, whole) = equation_lines("x_{p}", "=", &lhs);
        assert!(!whole && lines.len() >= 2);
        assert_eq!(lines.join(" "), lhs);
        assert_eq!(equation_lines("x", "=", rhs), (Vec::new(), false));
    }

    #[test]
    fn small_and_large_axes_are_scaled() {
        assert_eq!(tick_scale(4e-4), Some(4));
        assert_eq!(tick_scale(0.0123), Some(2));
        assert_eq!(tick_scale(2.5e5), Some(-5));
        assert_eq!(tick_scale(0.3), None);
        assert_eq!(tick_scale(0.0), None);
    }

    #[test]
    fn conditions() {
        use crate::steps::{Condition, Op};
        let (w1, w2, wn) = (Expr::var("w1"), Expr::var("w2"), Expr::var("omega_n"));
        let c = Condition::rel(w1, Op::Ne, wn.clone()).and(&Condition::rel(w2, Op::Eq, wn));
        assert_eq!(
            condition_latex(&c),
            "w_{1} \\neq \\omega_{n} \\text{ and } w_{2} = \\omega_{n}"
        );
    }
}

//! The step log's context for the LaTeX and Markdown templates: steps grouped by stage, each
//! with its rule, sentence, condition and equations (printed once for every artifact that
//! shows them).

use super::latex::{condition_latex, equation_lines, row, rows, visual_width, Row, LINE_WIDTH};
use super::sentence::{Latex, Markdown};
use crate::derive::Derivation;
use crate::format::escape::escape_latex;
use crate::print::latex;
use crate::print::sentence::sentence;
use crate::solve::{FrequencyCase, Regime};
use crate::steps::{Equation, Step};
use serde::Serialize;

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

pub(super) fn freq_ctx(f: &FrequencyCase) -> FreqCtx {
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
pub(super) fn blocks(equations: &[Equation]) -> Vec<Block> {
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
pub(super) fn breakable_text(text: &str) -> String {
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
pub(super) fn step_ctx(number: usize, s: &Step, target: Target, cite: bool) -> StepCtx {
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
        rows: rows(&s.equations, cited),
        blocks: Vec::new(),
    }
}

/// Whether the module's equation numbers apply: only to undamped systems.
pub(super) fn cites_module(d: &Derivation) -> bool {
    d.damping.is_none()
}

/// The stable id of a damping regime, as the templates test it.
pub(super) fn regime_id(r: Regime) -> &'static str {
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
    pub(super) fn new(d: &Derivation, target: Target) -> StepLogCtx {
        let cite = cites_module(d);
        let mut stages: Vec<StageCtx> = Vec::new();
        let mut current = None;
        for (i, s) in d.steps.steps().iter().enumerate() {
            if current != Some(s.stage) {
                current = Some(s.stage);
                stages.push(StageCtx {
                    title: s.stage.title(),
                    offset: i,
                    steps: Vec::new(),
                });
            }
            if let Some(last) = stages.last_mut() {
                let mut step = step_ctx(i + 1, s, target, cite);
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

//! `harmonic variants`: one problem in many versions for a class. The parameters with a
//! `vary` take values drawn in a seeded order; every parameter set is derived in full from its
//! exact numbers (the symbolic self-check of the derivation included) and checked against
//! numerical integration, and the asked quantities are read off that variant's derivation.
//!
//! The flow: [`generate`] loads the file, checks what is asked against the system, draws
//! parameter sets (`sample`), derives and verifies them on every core (each thread loads the
//! model itself: expressions are not shared between threads), keeps the first `count`
//! sensible ones in the seeded order (so the result does not depend on the number of
//! threads), and returns a [`VariantSet`] of plain numbers and printed formulas, from which
//! [`output`] renders `variants.json`, `problems.tex`, `answers.tex` and `quiz.xml`.
//!
//! A parameter set is sensible when the derivation accepts it (positive inertia and
//! stiffness, damping that takes energy out), every drive is at least the exercise's distance
//! from resonance, and every asked quantity has a value. A set that the verification rejects
//! is not skipped: it is an error, since it would mean a wrong closed form.

mod answers;
pub mod output;
mod sample;

pub use answers::{answer, peak};
pub use output::{write, Files};

use crate::derive::{derive_model, DeriveError};
use crate::expr::{Expr, Rational, Symbol};
use crate::model::{self, Model, Quantity, VaryValues};
use crate::parse::render_diagnostic;
use crate::report::Failure;
use std::collections::{BTreeMap, BTreeSet};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// The largest `--count`.
pub const MAX_COUNT: usize = 10_000;

/// What to generate.
#[derive(Clone, Debug)]
pub struct Options {
    /// How many variants (1 to [`MAX_COUNT`]).
    pub count: usize,
    /// The seed of the order in which parameter sets are tried.
    pub seed: u64,
    /// Worker threads (at least 1).
    pub threads: usize,
}

/// One quantity asked of every variant.
#[derive(Clone, Debug, PartialEq)]
pub struct Asked {
    /// The name as `ask` writes it, the key of the answer: `position_at(0.5)`.
    pub name: String,
    /// The quantity.
    pub quantity: Quantity,
    /// Its SI unit (empty for a pure number).
    pub unit: String,
}

/// An exact value and its decimal.
#[derive(Clone, Debug, PartialEq)]
pub struct Value {
    /// Exact, in the input language (`1200`, `1/4`, `4*pi`).
    pub exact: String,
    /// The nearest `f64`.
    pub value: f64,
    /// For a table: the exact decimal when there is one (`12.5`), otherwise the LaTeX of the
    /// exact value.
    pub latex: String,
}

/// One parameter of a variant.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterValue {
    /// Its name.
    pub name: String,
    /// True when it has a `vary` (the others keep the file's value, or follow the varied
    /// parameters they are written in).
    pub varied: bool,
    /// Its value in this variant.
    pub value: Value,
}

/// The verification of one variant (closed form against the integrated equations).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Verification {
    /// `max |closed - linear|`.
    pub linear_max_error: f64,
    /// `max |closed - original|` (the cost of an approximation, if any).
    pub model_max_error: f64,
    /// The pass limit.
    pub tolerance: f64,
}

/// One variant: its numbers, answers and check, and the printed formulas of its answer key.
#[derive(Clone, Debug, PartialEq)]
pub struct Variant {
    /// From 1.
    pub id: usize,
    /// Every parameter with a value, in file order.
    pub parameters: Vec<ParameterValue>,
    /// `q(0)` and `q'(0)`.
    pub initial: [Value; 2],
    /// The answers, in the order of [`VariantSet::asked`].
    pub answers: Vec<f64>,
    /// Its verification.
    pub verification: Verification,
    /// `omega_n` exact, in LaTeX.
    pub omega_n_latex: String,
    /// `omega_n`, rad/s.
    pub omega_n: f64,
    /// The linear equation of motion with the numbers, LaTeX `(lhs, rhs)`.
    pub equation_latex: (String, String),
    /// The response's terms in LaTeX, each with its sign (`+ ...`, `- ...`), for lines.
    pub response_latex: Vec<String>,
}

/// The symbolic solution, printed once at the start of the answer key.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Symbolic {
    /// The equation of motion in the file's symbols, LaTeX `(lhs, rhs)`.
    pub equation: (String, String),
    /// `omega_n` in the file's symbols.
    pub omega_n: String,
    /// The abbreviations of the forcing amplitudes (`f_0 = F_0/m`), LaTeX `(lhs, rhs)`.
    pub amplitudes: Vec<(String, String)>,
    /// The general solution's cases: (condition in LaTeX text, response terms).
    pub cases: Vec<(String, Vec<String>)>,
}

/// The problem statement shared by every variant, printed from the file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Statement {
    /// `translation` or `rotation`.
    pub motion: String,
    /// True for a file with `[energy]`.
    pub energy: bool,
    /// The coordinate in LaTeX, its velocity, and its unit.
    pub q: String,
    /// `\dot{x}`.
    pub q_dot: String,
    /// The coordinate's unit.
    pub unit: String,
    /// The inertia (balance) or kinetic energy (energy) in LaTeX.
    pub inertia: String,
    /// The potential energy (energy form).
    pub potential: String,
    /// The terms (balance) or generalised forces (energy): (label, LaTeX).
    pub terms: Vec<(String, String)>,
    /// The prescribed motions: (about, name, LaTeX of the motion).
    pub prescribed: Vec<(String, String, String)>,
    /// True with the small-angle approximation.
    pub small_angle: bool,
    /// Per parameter in file order: (name, LaTeX symbol, unit, about).
    pub parameters: Vec<(String, String, String, String)>,
}

/// Everything `harmonic variants` writes, as plain data.
#[derive(Clone, Debug, PartialEq)]
pub struct VariantSet {
    /// The file's name (the output folder).
    pub name: String,
    /// The title.
    pub title: String,
    /// The file as given on the command line.
    pub file: String,
    /// The seed.
    pub seed: u64,
    /// The duration, s.
    pub duration: f64,
    /// The quiz's relative tolerance, exact (`1/100`).
    pub tolerance: Rational,
    /// The smallest `|omega/omega_n - 1|`.
    pub min_distance_from_resonance: Rational,
    /// The quantities asked, in order.
    pub asked: Vec<Asked>,
    /// The variants, ids from 1.
    pub variants: Vec<Variant>,
    /// The statement shared by the variants.
    pub statement: Statement,
    /// The symbolic solution.
    pub symbolic: Symbolic,
    /// Parameter sets tried (derived), accepted or not.
    pub tried: usize,
}

/// What became of one parameter set.
enum Outcome {
    /// Sensible, derived and verified.
    Accepted(Box<Variant>, Vec<String>),
    /// Not sensible, with the reason (a short phrase, counted in the report).
    Rejected(String),
    /// A failure of the engine on this set (never expected).
    Failed(String),
}

/// The varied parameters of a model: (index in `parameters`, number of values).
fn varied(model: &Model) -> Vec<(usize, u64)> {
    model
        .parameters
        .iter()
        .enumerate()
        .filter_map(|(i, p)| p.vary.as_ref().map(|v| (i, v.count())))
        .collect()
}

impl Value {
    /// The value of an exact constant expression.
    pub fn of(e: &Expr) -> Option<Value> {
        let value = e.to_f64()?;
        let latex = e
            .as_num()
            .and_then(crate::format::number::exact_decimal)
            .unwrap_or_else(|| crate::print::latex(e));
        Some(Value {
            exact: crate::print::text(e),
            value,
            latex,
        })
    }
}

/// The LaTeX of each term of a sum, each with its sign (`+ ...` or `- ...`; the first one
/// without `+`).
fn signed_terms(e: &Expr) -> Vec<String> {
    let terms: Vec<Expr> = if e.terms().is_empty() {
        vec![e.clone()]
    } else {
        e.terms().to_vec()
    };
    terms
        .iter()
        .enumerate()
        .map(|(i, t)| {
            if t.is_negative_form() {
                format!("- {}", crate::print::latex(&Expr::neg(t)))
            } else if i == 0 {
                crate::print::latex(t)
            } else {
                format!("+ {}", crate::print::latex(t))
            }
        })
        .collect()
}

/// The model of one parameter set: the varied parameters take `choice`, and every parameter
/// is resolved again in file order (so `a = "l/2"` follows the variant's `l`). `None` when a
/// value is not a finite number.
fn variant_model(base: &Model, choice: &[u64]) -> Option<Model> {
    let mut m = base.clone();
    let mut values: BTreeMap<Symbol, Expr> = BTreeMap::new();
    let mut next = choice.iter();
    for p in &mut m.parameters {
        if let Some(vary) = &p.vary {
            let i = *next.next()?;
            let written = match &vary.values {
                VaryValues::List(list) => list.get(usize::try_from(i).ok()?)?.0.clone(),
                VaryValues::Range { .. } => Expr::num(vary.range_value(i)?),
            };
            p.written = Some(written);
        }
        if let Some(w) = &p.written {
            // A number is in the parameter's unit, a value with parameters a quantity already
            // (as the loader reads them).
            let v = match &p.given {
                Some(g) if !w.has_symbols() => Expr::mul([w.clone(), g.scale.clone()]),
                _ => w.subs(&values),
            };
            if v.is_undefined() || v.to_f64().is_none() {
                return None;
            }
            values.insert(Symbol::new(&p.name), v.clone());
            if let Some(g) = &mut p.given {
                g.value = Expr::div(&v, &g.scale);
            }
            p.value = Some(v);
        }
    }
    Some(m)
}

/// Derives, checks and answers one parameter set.
fn evaluate_choice(base: &Model, choice: &[u64], asked: &[Asked], min_distance: f64) -> Outcome {
    let Some(model) = variant_model(base, choice) else {
        return Outcome::Rejected("a value is not a finite number".into());
    };
    let described = describe(&model);
    let d = match derive_model(model) {
        Ok(d) => d,
        Err(e) => {
            return match e {
                DeriveError::ZeroInertia(_)
                | DeriveError::NegativeInertia { .. }
                | DeriveError::NoRestoringForce(_)
                | DeriveError::NegativeDamping { .. } => {
                    Outcome::Rejected("refused by the derivation (no restoring stiffness, a nonpositive inertia or damping that adds energy)".into())
                }
                other => Outcome::Failed(format!("the variant with {described}: {other}")),
            };
        }
    };
    let (Some(case), Some(wn_e), Some((x0, v0))) =
        (&d.numeric, &d.standard.omega_n_value, &d.initial)
    else {
        return Outcome::Failed(format!(
            "the variant with {described} has no numeric solution"
        ));
    };
    let Some(wn) = wn_e.to_f64() else {
        return Outcome::Failed(format!(
            "the variant with {described} has no numeric omega_n"
        ));
    };
    for w in answers::drive_frequencies(&case.forcing) {
        let Some(w) = w.to_f64() else { continue };
        if (w.abs() / wn - 1.0).abs() < min_distance {
            return Outcome::Rejected(format!(
                "within {}% of resonance",
                crate::format::number::plain(100.0 * min_distance)
            ));
        }
    }
    let mut values = Vec::with_capacity(asked.len());
    for a in asked {
        match answers::answer(&a.quantity, &d) {
            Ok(v) => values.push(v),
            Err(why) => return Outcome::Rejected(why),
        }
    }
    let report = match crate::verify::verify(&d) {
        Ok(r) => r,
        Err(e) => return Outcome::Failed(format!("the variant with {described}: {e}")),
    };
    if !report.passed() {
        return Outcome::Failed(format!(
            "the variant with {described}: the closed form disagrees with the integration of the linear equation by {:e} (limit {:e})",
            report.linear_max_error,
            report.tolerance()
        ));
    }
    let parameters: Vec<ParameterValue> = d
        .model
        .parameters
        .iter()
        .filter_map(|p| {
            Some(ParameterValue {
                name: p.name.clone(),
                varied: p.vary.is_some(),
                value: Value::of(p.value.as_ref()?)?,
            })
        })
        .collect();
    let key: Vec<String> = parameters
        .iter()
        .filter(|p| p.varied)
        .map(|p| p.value.exact.clone())
        .collect();
    let (Some(x0), Some(v0)) = (Value::of(x0), Value::of(v0)) else {
        return Outcome::Failed(format!(
            "the variant with {described} has no numeric initial conditions"
        ));
    };
    let values_map = d.model.values();
    let lhs = d.eom.linear.lhs.subs(&values_map);
    let rhs = d.eom.linear.rhs.subs(&values_map);
    let variant = Variant {
        id: 0,
        parameters,
        initial: [x0, v0],
        answers: values,
        verification: Verification {
            linear_max_error: report.linear_max_error,
            model_max_error: report.model_max_error,
            tolerance: report.tolerance(),
        },
        omega_n_latex: crate::print::latex(wn_e),
        omega_n: wn,
        equation_latex: crate::print::latex_equation(&lhs, &rhs),
        response_latex: signed_terms(&case.response),
    };
    Outcome::Accepted(Box::new(variant), key)
}

/// `k = 1200, m = 8` for messages: the varied parameters of a model.
fn describe(m: &Model) -> String {
    m.parameters
        .iter()
        .filter(|p| p.vary.is_some())
        .map(|p| {
            let v = p.value.as_ref().map_or("?".to_string(), crate::print::text);
            format!("{} = {v}", p.name)
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The statement shared by every variant.
fn statement(d: &crate::derive::Derivation) -> Statement {
    let m = &d.model;
    let q = Expr::var(&m.coordinate.symbol);
    let q_dot = Expr::sym(m.coordinate.symbol_with(1));
    let latex_terms = |terms: &[crate::model::Term]| {
        terms
            .iter()
            .map(|t| (t.label.clone(), crate::print::latex(&t.expr)))
            .collect()
    };
    let (energy, inertia, potential, terms) = match &m.system {
        crate::model::System::Balance { inertia, terms } => (
            false,
            crate::print::latex(&inertia.expr),
            String::new(),
            latex_terms(terms),
        ),
        crate::model::System::Energy {
            kinetic,
            potential,
            forces,
            ..
        } => (
            true,
            crate::print::latex(&kinetic.expr),
            crate::print::latex(&potential.expr),
            latex_terms(forces),
        ),
    };
    Statement {
        motion: match m.coordinate.motion {
            model::Motion::Translation => "translation".into(),
            model::Motion::Rotation => "rotation".into(),
        },
        energy,
        q: crate::print::latex(&q),
        q_dot: crate::print::latex(&q_dot),
        unit: m.coordinate.unit.clone(),
        inertia,
        potential,
        terms,
        prescribed: m
            .prescribed
            .iter()
            .map(|p| {
                (
                    p.about.clone(),
                    crate::print::latex(&Expr::var(&p.name)),
                    crate::print::latex(&p.expr),
                )
            })
            .collect(),
        small_angle: m.approximation == model::Approximation::SmallAngle,
        parameters: m
            .parameters
            .iter()
            .map(|p| {
                (
                    p.name.clone(),
                    crate::print::latex(&Expr::var(&p.name)),
                    p.si_unit().to_string(),
                    p.about.clone(),
                )
            })
            .collect(),
    }
}

/// The symbolic solution of the file (in its own symbols).
fn symbolic(d: &crate::derive::Derivation) -> Symbolic {
    let markup = crate::emit::LatexMarkup;
    Symbolic {
        equation: crate::print::latex_equation(&d.eom.linear.lhs, &d.eom.linear.rhs),
        omega_n: crate::print::latex(&d.standard.omega_n),
        amplitudes: d
            .standard
            .amplitudes
            .iter()
            .map(|e| crate::print::latex_equation(&e.lhs, &e.rhs))
            .collect(),
        cases: d
            .general
            .iter()
            .map(|c| {
                let condition = c
                    .condition
                    .as_ref()
                    .map(|c| crate::print::sentence::condition(&markup, c))
                    .unwrap_or_default();
                (condition, signed_terms(&c.response))
            })
            .collect(),
    }
}

/// A failure at `span` of the file.
fn located(
    file: &str,
    source: &str,
    span: crate::parse::Span,
    message: &str,
    label: &str,
    help: &str,
) -> Failure {
    Failure {
        messages: vec![render_diagnostic(
            file,
            source,
            Some(span),
            message,
            Some(label),
            Some(help),
        )],
    }
}

/// Generates the variants of the derivation file `file` (text `source`). `progress` is
/// called with the number of parameter sets derived so far and the count asked, from any
/// thread.
pub fn generate(
    file: &str,
    source: &str,
    options: &Options,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<VariantSet, Failure> {
    let count = options.count;
    if count == 0 || count > MAX_COUNT {
        return Err(Failure::plain(
            file,
            format!("the count must be from 1 to {MAX_COUNT}, found {count}"),
        ));
    }
    let base = crate::report::derive_source(file, source)?;
    let model = &base.model;
    let _order = model.reading_order().install();
    let vary = varied(model);
    if vary.is_empty() {
        return Err(Failure {
            messages: vec![render_diagnostic(
                file,
                source,
                None,
                "no parameter of the file has a `vary`, so every variant would be the same",
                None,
                Some("add vary = [\"800\", \"1000\"] or vary = { min = \"500\", max = \"2000\", step = \"100\" } to a parameter"),
            )],
        });
    }
    if let Some(p) = model
        .parameters
        .iter()
        .find(|p| p.value.is_none() && p.vary.is_none())
    {
        return Err(Failure {
            messages: vec![render_diagnostic(
                file,
                source,
                None,
                &format!(
                    "parameter `{}` has no value, so the variants have no numbers",
                    p.name
                ),
                None,
                Some(&format!("give `{}` a value or a `vary`", p.name)),
            )],
        });
    }
    let exercise = model.exercise.clone();
    let tolerance = exercise.as_ref().map_or(
        Rational::new(model::DEFAULT_TOLERANCE_PERCENT.into(), 100.into()),
        |e| e.tolerance.clone(),
    );
    let min_distance = exercise.as_ref().map_or(
        Rational::new(model::DEFAULT_MIN_DISTANCE_PERCENT.into(), 100.into()),
        |e| e.min_distance_from_resonance.clone(),
    );
    let unit = &model.coordinate.unit;
    let asked: Vec<Asked> = match exercise.as_ref().and_then(|e| e.ask.as_ref()) {
        Some(list) => {
            for a in list {
                if let Some((message, help)) =
                    answers::structurally_inapplicable(&a.quantity, &base)
                {
                    return Err(located(
                        file,
                        source,
                        a.span,
                        &message,
                        "not for this system",
                        &help,
                    ));
                }
            }
            list.iter()
                .map(|a| Asked {
                    name: a.quantity.name(),
                    unit: answers::unit_of(&a.quantity, unit),
                    quantity: a.quantity.clone(),
                })
                .collect()
        }
        None => {
            let end = Rational::from_float(model.duration).unwrap_or_default();
            let mut qs = vec![Quantity::NaturalFrequency];
            if answers::structurally_inapplicable(&Quantity::Amplitude, &base).is_none() {
                qs.push(Quantity::Amplitude);
            }
            qs.push(Quantity::PositionAt {
                text: crate::format::number::plain(model.duration),
                t: end,
            });
            qs.into_iter()
                .map(|q| Asked {
                    name: q.name(),
                    unit: answers::unit_of(&q, unit),
                    quantity: q,
                })
                .collect()
        }
    };
    let min_distance_f = Expr::num(min_distance.clone()).to_f64().unwrap_or(0.0);

    let total_needed = count;
    let counts: Vec<u64> = vary.iter().map(|&(_, c)| c).collect();
    let mut sampler = sample::Sampler::new(counts, options.seed, count);
    let combinations = sampler.total();
    let first_vary = model.parameters[vary[0].0]
        .vary
        .as_ref()
        .map(|v| v.span)
        .unwrap_or_default();
    let too_few = |can: usize, detail: String| {
        let label = format!(
            "{} combination{} of the varied values",
            if combinations == u128::MAX {
                "more than 10^38".to_string()
            } else {
                combinations.to_string()
            },
            if combinations == 1 { "" } else { "s" }
        );
        located(
            file,
            source,
            first_vary,
            &format!(
                "the values of `vary` give {can} distinct sensible variant{}, but {total_needed} were asked{detail}",
                if can == 1 { "" } else { "s" }
            ),
            &label,
            &format!("ask for --count {can} or fewer, or widen the ranges, add values or lower min_distance_from_resonance"),
        )
    };
    if combinations < count as u128 {
        return Err(too_few(combinations as usize, String::new()));
    }

    let threads = options.threads.max(1);
    let mut accepted: Vec<Variant> = Vec::with_capacity(count);
    let mut keys: BTreeSet<Vec<String>> = BTreeSet::new();
    let mut rejected: BTreeMap<String, usize> = BTreeMap::new();
    let mut tried = 0usize;
    let done = AtomicUsize::new(0);
    loop {
        let needed = count - accepted.len();
        if needed == 0 {
            break;
        }
        // Independent of the number of threads, like everything else that is reported.
        let batch_size = needed + needed / 4 + 2;
        let batch: Vec<Vec<u64>> = std::iter::from_fn(|| sampler.next_choice())
            .take(batch_size)
            .collect();
        if batch.is_empty() {
            break;
        }
        tried += batch.len();
        let results: Vec<Mutex<Option<Outcome>>> = batch.iter().map(|_| Mutex::new(None)).collect();
        let next = AtomicUsize::new(0);
        let work = || {
            // Each thread has its own model: expressions are not shared between threads.
            let Ok(model) = model::load(file, source) else {
                return;
            };
            loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(choice) = batch.get(i) else {
                    return;
                };
                let outcome = evaluate_choice(&model, choice, &asked, min_distance_f);
                if let Ok(mut slot) = results[i].lock() {
                    *slot = Some(outcome);
                }
                let n = done.fetch_add(1, Ordering::Relaxed) + 1;
                progress(n.min(tried), total_needed);
            }
        };
        std::thread::scope(|s| {
            for _ in 1..threads.min(batch.len()) {
                s.spawn(work);
            }
            work();
        });
        for slot in results {
            let outcome = slot
                .into_inner()
                .ok()
                .flatten()
                .unwrap_or_else(|| Outcome::Failed("a worker thread stopped".into()));
            match outcome {
                Outcome::Accepted(v, key) => {
                    if accepted.len() < count && keys.insert(key) {
                        accepted.push(*v);
                    } else if accepted.len() < count {
                        *rejected
                            .entry("the same values as another variant".into())
                            .or_default() += 1;
                    }
                }
                Outcome::Rejected(why) => {
                    if accepted.len() < count {
                        *rejected.entry(why).or_default() += 1;
                    }
                }
                Outcome::Failed(why) => return Err(Failure::plain(file, why)),
            }
        }
    }
    if accepted.len() < count {
        let reasons: Vec<String> = rejected
            .iter()
            .map(|(why, n)| format!("{n} {why}"))
            .collect();
        let detail = if sampler.exhaustive() {
            format!(
                " (of the {tried} combinations, {})",
                if reasons.is_empty() {
                    "none was refused".to_string()
                } else {
                    format!("refused: {}", reasons.join("; "))
                }
            )
        } else {
            format!(" in {tried} tries (refused: {})", reasons.join("; "))
        };
        return Err(too_few(accepted.len(), detail));
    }
    for (i, v) in accepted.iter_mut().enumerate() {
        v.id = i + 1;
    }
    Ok(VariantSet {
        name: model.name.clone(),
        title: model.title.clone(),
        file: file.to_string(),
        seed: options.seed,
        duration: model.duration,
        tolerance,
        min_distance_from_resonance: min_distance,
        asked,
        variants: accepted,
        statement: statement(&base),
        symbolic: symbolic(&base),
        tried,
    })
}

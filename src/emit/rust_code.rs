//! `solution.rs`: the response as self-contained Rust source, rendered from
//! `templates/rust/solution.rs.tera`.
//!
//! The file has two halves.
//!
//! - With the file's numbers (only when every parameter has a value): `NATURAL_FREQUENCY`,
//!   `position(t)` and `velocity(t)`, printed from the exact numeric response. Each distinct
//!   trigonometric argument is evaluated once (`sin_cos` when both are needed), and the
//!   exact rational coefficients print as `(a.0 / b.0)`, which is correctly rounded.
//!   `sample(t0, dt, out)` gives `position` on a uniform grid, advancing each `sin(w t)` and
//!   `cos(w t)` by the rotation `(cos(w dt), sin(w dt))` and re-anchoring every
//!   `SAMPLE_BLOCK` samples.
//! - Parametric: `Parameters` (one field per model parameter plus the initial position and
//!   velocity) and `position_with` / `velocity_with`, which compute `omega_n` and the forcing
//!   amplitudes from the parameters at run time, so that they stay right when the parameters
//!   are moved to resonance. For undamped forcing by constants, cosines and sines the response
//!   is assembled from the free vibration and a fixed helper `forced(omega_n, w, t)` of the
//!   template that is smooth through `w = omega_n`; any other forcing falls back to the
//!   derivation's general cases, chosen at run time by a relative tolerance.
//! - Damped, the damping ratio `zeta` is computed from the parameters too. For the same
//!   forcing family the response is the sum of the steady states of the forcing terms (the
//!   helper `steady_state`, finite at resonance) and the free response that makes up the
//!   initial conditions (the helper `transient`, which chooses the regime from `zeta` at run
//!   time and is smooth through `zeta = 1`); with `zeta = 0` (the damper removed) the undamped
//!   path takes over. Any other forcing falls back to the three general cases, chosen by
//!   `zeta` with `CRITICAL_TOLERANCE` around 1 (`omega_d` is computed in its arm).
//!
//! **Invariant:** no algebra. Expressions reach the template printed by [`print::rust`] and
//! [`print::text`]; the only new expressions are products and sums rebuilt from existing terms
//! with a trigonometric factor replaced by the name of a local variable.

use super::{EmitError, Templates};
use crate::derive::Derivation;
use crate::expr::{Expr, Func, Node, Rational, Symbol};
use crate::print::{self, rust_ident};
use crate::solve::{time, Case, Regime};
use num_traits::One;
use serde::Serialize;
use std::collections::{BTreeMap, BTreeSet};

/// The name of the template of `solution.rs`.
pub(super) const TEMPLATE: &str = "rust/solution.rs.tera";

/// Relative detuning `|w - omega_n| / omega_n` below which the fallback path uses the
/// resonance case (as printed into the generated file).
const RESONANCE_TOLERANCE: &str = "1e-9";

/// `|zeta - 1|` at or below which the damping counts as critical (as printed into the
/// generated file). The helper `transient` of the template stays accurate inside the band: it
/// keeps the first two terms of the Taylor series in `omega_d^2 t^2` there.
const CRITICAL_TOLERANCE: &str = "1e-9";

/// The items of the generated file, which no local variable may shadow.
const ITEM_NAMES: &[&str] = &[
    "CRITICAL_TOLERANCE",
    "NATURAL_FREQUENCY",
    "Parameters",
    "RESONANCE_TOLERANCE",
    "SAMPLE_BLOCK",
    "forced",
    "position",
    "position_with",
    "response_with",
    "sample",
    "sinc",
    "steady_state",
    "transient",
    "velocity",
    "velocity_with",
];

/// Renders `solution.rs` for a derivation.
pub fn solution_rs(d: &Derivation, templates: &Templates) -> Result<String, EmitError> {
    let context = context(d)?;
    templates.render(TEMPLATE, &context)
}

/// Everything the template needs, already printed.
#[derive(Debug, Serialize)]
struct SolutionContext {
    /// The title of the derivation, on one line.
    title: String,
    /// The derivation file.
    file: String,
    /// The coordinate as text, e.g. `x`.
    q: String,
    /// The coordinate's unit.
    unit: String,
    /// The unit of its rate of change.
    velocity_unit: String,
    /// Lines of the doc comment: equation of motion, standard form, definitions.
    model_lines: Vec<String>,
    /// Lines of the doc comment: the general response, case by case.
    general_lines: Vec<String>,
    /// The parameters without a value, joined (empty when all have one).
    missing: String,
    /// The half with the file's numbers.
    numeric: Option<NumericContext>,
    /// The fields of `Parameters`.
    fields: Vec<FieldContext>,
    /// True when every field has a default value (so `impl Default` is emitted).
    has_default: bool,
    /// True when some field name is not snake case.
    fields_allow_non_snake_case: bool,
    /// The parametric half.
    parametric: ParametricContext,
}

/// `NATURAL_FREQUENCY`, `position` and `velocity`.
#[derive(Debug, Serialize)]
struct NumericContext {
    /// The exact natural frequency as text.
    omega_n_text: String,
    /// Its `f64` literal or constant expression.
    omega_n_literal: String,
    /// True when the literal is close to a constant of `std::f64::consts`.
    omega_n_allow_approx_constant: bool,
    /// `position(t)`.
    position: FnContext,
    /// `velocity(t)`.
    velocity: FnContext,
    /// `sample(t0, dt, out)`.
    sample: SampleContext,
    /// True when a forcing frequency is so close to omega_n that `position` and `velocity`
    /// evaluate the smooth form of `position_with` and `velocity_with`.
    near_resonance: bool,
}

/// The body of `sample`: the position on a uniform grid by angle-addition recurrences.
#[derive(Debug, Serialize)]
struct SampleContext {
    /// False when some trigonometric argument is not a constant frequency times `t`: then
    /// `sample` calls `position` for every time.
    recurrence: bool,
    /// `let (rs_1, rc_1) = (10.0 * dt).sin_cos();`: the rotation of each frequency.
    rotations: Vec<String>,
    /// `let (mut sin_1, mut cos_1) = (10.0 * t).sin_cos();`: the anchors of a block.
    anchors: Vec<String>,
    /// `(sin_1, cos_1) = (..);`: one rotation step per frequency.
    updates: Vec<String>,
    /// The position in terms of the sines and cosines.
    value: String,
    /// True when the position also depends on `t` outside the sines and cosines.
    uses_time: bool,
}

/// The body of a function of `t`.
#[derive(Debug, Serialize)]
struct FnContext {
    /// The closed form as text.
    closed_form: String,
    /// The name of the time argument (`t`, or `_t` when unused).
    time: String,
    /// `let` statements.
    lets: Vec<String>,
    /// The returned expression.
    value: String,
}

/// One field of `Parameters`.
#[derive(Debug, Serialize)]
struct FieldContext {
    /// The identifier.
    name: String,
    /// Its doc comment (one line).
    doc: String,
    /// The `f64` expression of its value in the file.
    default: Option<String>,
}

/// `position_with`, `velocity_with` and the private `response_with`.
#[derive(Debug, Serialize)]
struct ParametricContext {
    /// The name of the `&Parameters` argument.
    arg: String,
    /// The name of the time argument.
    time: String,
    /// True when some local is not snake case.
    allow_non_snake_case: bool,
    /// `let Parameters { .. } = *p;`, if any field is used.
    destructure: Option<String>,
    /// `let` statements: natural frequency, amplitudes, trigonometric values.
    lets: Vec<String>,
    /// The result, case by case; one branch without a condition when there is no choice.
    branches: Vec<BranchContext>,
    /// True when the smooth helper `forced` is used.
    smooth: bool,
    /// True when the damped helper `transient` is used.
    damped: bool,
    /// True when the damped helper `steady_state` is used.
    steady: bool,
    /// True when `CRITICAL_TOLERANCE` is used.
    uses_critical: bool,
    /// The critical tolerance, as printed.
    critical_tolerance: String,
    /// True when a branch compares with `RESONANCE_TOLERANCE`.
    uses_tolerance: bool,
    /// The tolerance, as printed.
    tolerance: String,
    /// How the response is computed, for the doc comments (lines).
    method_lines: Vec<String>,
}

/// One arm of the run-time choice of a case.
#[derive(Debug, Serialize)]
struct BranchContext {
    /// The Rust condition (`None` for the last, unconditional, arm).
    condition: Option<String>,
    /// The case's condition as text.
    comment: String,
    /// `let` statements of this arm (its sines and cosines).
    lets: Vec<String>,
    /// The position.
    position: String,
    /// The velocity.
    velocity: String,
}

fn unsupported(message: impl Into<String>) -> EmitError {
    EmitError::Template {
        name: TEMPLATE.to_string(),
        message: message.into(),
    }
}

/// Doc text on one line, without backticks (which would end the inline code they sit in).
fn one_line(s: &str) -> String {
    s.split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
        .replace('`', "'")
}

fn context(d: &Derivation) -> Result<SolutionContext, EmitError> {
    let model = &d.model;
    let q = model.coordinate.symbol.clone();
    let base = base_case(&d.general)?;
    let fields = Fields::new(d);

    let numeric = match (&d.numeric, &d.standard.omega_n_value) {
        (Some(case), Some(wn)) => Some(numeric_context(case, wn)?),
        _ => None,
    };
    let parametric = parametric_context(d, base, &fields)?;

    let mut field_contexts = Vec::new();
    for (p, name) in model.parameters.iter().zip(&fields.params) {
        let about = one_line(&p.about).trim_end_matches('.').to_string();
        let what = if about.is_empty() {
            format!("The parameter {}", p.name)
        } else {
            capitalise(&about)
        };
        field_contexts.push(FieldContext {
            name: name.clone(),
            doc: format!("{what}, {}.", unit_phrase(&p.unit)),
            default: p.value.as_ref().map(print::rust),
        });
    }
    let unit = one_line(&model.coordinate.unit);
    let velocity_unit = format!("{unit}/s");
    let (x0_default, v0_default) = match &d.initial {
        Some((x0, v0)) => (Some(print::rust(x0)), Some(print::rust(v0))),
        None => (None, None),
    };
    field_contexts.push(FieldContext {
        name: fields.x0.clone(),
        doc: format!("The initial position {q}(0), in {unit}."),
        default: x0_default,
    });
    field_contexts.push(FieldContext {
        name: fields.v0.clone(),
        doc: format!("The initial velocity {q}'(0), in {velocity_unit}."),
        default: v0_default,
    });
    let has_default = field_contexts.iter().all(|f| f.default.is_some());
    // Near resonance the closed form with the file's numbers cancels (PHYSICS.md §3):
    // evaluate the file's response through the smooth form of `response_with` instead.
    let mut numeric = numeric;
    if let Some(n) = numeric
        .as_mut()
        .filter(|_| has_default && crate::response::uses_kernel(d))
    {
        let delegate = |which: &str, f: &FnContext| FnContext {
            closed_form: f.closed_form.clone(),
            time: time_name(true),
            lets: Vec::new(),
            value: format!("{which}_with(&Parameters::default(), t)"),
        };
        n.position = delegate("position", &n.position);
        n.velocity = delegate("velocity", &n.velocity);
        n.sample.recurrence = false;
        n.near_resonance = true;
    }
    let fields_allow_non_snake_case = field_contexts.iter().any(|f| !is_snake_case(&f.name));

    Ok(SolutionContext {
        title: one_line(&model.title),
        file: one_line(&model.file),
        q: q.clone(),
        unit,
        velocity_unit,
        model_lines: model_lines(d, base),
        general_lines: general_lines(d, &q),
        missing: model.missing_values().join(", "),
        numeric,
        fields: field_contexts,
        has_default,
        fields_allow_non_snake_case,
        parametric,
    })
}

/// `in N/m`, or `dimensionless` for the unit `1`.
fn unit_phrase(unit: &str) -> String {
    let unit = one_line(unit);
    if unit == "1" || unit.is_empty() {
        "dimensionless".to_string()
    } else {
        format!("in {unit}")
    }
}

fn capitalise(s: &str) -> String {
    let mut chars = s.chars();
    match chars.next() {
        Some(c) => c.to_uppercase().chain(chars).collect(),
        None => String::new(),
    }
}

/// rustc's `non_snake_case` accepts lowercase letters, digits and underscores.
fn is_snake_case(ident: &str) -> bool {
    !ident.chars().any(|c| c.is_uppercase())
}

/// The general case with the forcing frequencies as written: the one with the fewest
/// resonant frequencies (the first such).
fn base_case(general: &[Case]) -> Result<&Case, EmitError> {
    general
        .iter()
        .min_by_key(|c| c.frequencies.iter().filter(|f| f.multiplicity > 0).count())
        .ok_or_else(|| unsupported("the derivation has no general solution"))
}

/// The equation of motion, the standard form and the definitions, as text.
fn model_lines(d: &Derivation, base: &Case) -> Vec<String> {
    let q = &d.model.coordinate;
    let mut lines = vec![format!(
        "{} = {}",
        print::text(&d.eom.linear.lhs),
        print::text(&d.eom.linear.rhs)
    )];
    let omega_n = Expr::var("omega_n");
    let zeta = Expr::var("zeta");
    let damping = match d.damping {
        Some(_) => Expr::mul([
            Expr::int(2),
            zeta.clone(),
            omega_n.clone(),
            Expr::sym(q.symbol_with(1)),
        ]),
        None => Expr::zero(),
    };
    let standard = Expr::add([
        Expr::sym(q.symbol_with(2)),
        damping,
        Expr::mul([Expr::powi(&omega_n, 2), Expr::sym(q.symbol_with(0))]),
    ]);
    lines.push(format!(
        "{} = {}",
        print::text(&standard),
        print::text(&base.forcing)
    ));
    lines.push(format!("omega_n = {}", print::text(&d.standard.omega_n)));
    if let Some(damping) = &d.damping {
        lines.push(format!("zeta = {}", print::text(&damping.zeta)));
        let omega_d = Expr::mul([
            omega_n.clone(),
            Expr::sqrt(Expr::sub(&Expr::one(), &Expr::powi(&zeta, 2))),
        ]);
        lines.push(format!(
            "omega_d = {} (when zeta < 1)",
            print::text(&omega_d)
        ));
    }
    for a in &d.standard.amplitudes {
        lines.push(format!("{} = {}", print::text(&a.lhs), print::text(&a.rhs)));
    }
    lines
}

/// The general response, one case after the other, as text.
fn general_lines(d: &Derivation, q: &str) -> Vec<String> {
    let mut lines = Vec::new();
    for case in &d.general {
        let response = print::text(&case.response);
        match &case.condition {
            Some(c) => {
                lines.push(format!("if {}:", one_line(&c.to_string())));
                lines.push(format!("    {q}(t) = {response}"));
            }
            None => lines.push(format!("{q}(t) = {response}")),
        }
    }
    lines
}

// ---------------------------------------------------------------------------------------
// Names

/// Identifiers handed out so far in one scope; a name already taken gets trailing `_`.
#[derive(Clone, Default)]
pub(super) struct Names {
    taken: BTreeSet<String>,
}

impl Names {
    /// Marks `name` as taken.
    pub(super) fn take(&mut self, name: &str) {
        self.taken.insert(name.to_string());
    }

    /// `base`, or `base` with trailing `_` until it is free; marks it taken.
    pub(super) fn fresh(&mut self, base: &str) -> String {
        let mut name = base.to_string();
        while self.taken.contains(&name) {
            name.push('_');
        }
        self.taken.insert(name.clone());
        name
    }
}

/// The field names of `Parameters`.
struct Fields {
    /// One per model parameter, in file order.
    params: Vec<String>,
    /// The initial position.
    x0: String,
    /// The initial velocity.
    v0: String,
}

impl Fields {
    fn new(d: &Derivation) -> Fields {
        let mut names = Names::default();
        let params = d
            .model
            .parameters
            .iter()
            .map(|p| names.fresh(&rust_ident(&Symbol::new(&p.name))))
            .collect();
        let q = rust_ident(&Symbol::new(&d.model.coordinate.symbol));
        let x0 = names.fresh(&format!("{q}0"));
        let v0 = names.fresh("v0");
        Fields { params, x0, v0 }
    }
}

/// The symbols of the general solution for `q(0)` and `q'(0)` (the derivation's convention).
fn initial_symbols(d: &Derivation) -> (Symbol, Symbol) {
    (
        Symbol::new(&format!("{}0", d.model.coordinate.symbol)),
        Symbol::new("v0"),
    )
}

// ---------------------------------------------------------------------------------------
// With the file's numbers

fn numeric_context(case: &Case, omega_n: &Expr) -> Result<NumericContext, EmitError> {
    let (omega_n_literal, omega_n_allow_approx_constant) = const_literal(omega_n)?;
    Ok(NumericContext {
        omega_n_text: print::text(omega_n),
        omega_n_literal,
        omega_n_allow_approx_constant,
        position: time_function(&case.response)?,
        velocity: time_function(&case.velocity)?,
        sample: sample_function(&case.response)?,
        near_resonance: false,
    })
}

/// The body of `sample`: each distinct `sin(w t)` / `cos(w t)` of the position becomes a pair
/// of locals advanced by the rotation `(cos(w dt), sin(w dt))` from one sample to the next.
fn sample_function(e: &Expr) -> Result<SampleContext, EmitError> {
    let t = time();
    let mut names = Names::default();
    for n in ["t", "t0", "dt", "out", "block", "chunk", "start", "k", "x"] {
        names.take(n);
    }
    let hoisted = hoist_trig(&[e], &mut names)?;
    let fallback = SampleContext {
        recurrence: false,
        rotations: Vec::new(),
        anchors: Vec::new(),
        updates: Vec::new(),
        value: String::new(),
        uses_time: false,
    };
    if hoisted.args.is_empty() {
        return Ok(fallback);
    }
    let dt = Expr::var("dt");
    let (mut rotations, mut anchors, mut updates) = (Vec::new(), Vec::new(), Vec::new());
    for (n, a) in hoisted.args.iter().enumerate() {
        let n = n + 1;
        let frequency = match a.arg.polynomial_in(&t) {
            Ok(p) if p.degree() == 1 && p.coeff(0).is_zero() && !p.coeff(1).contains(&t) => {
                p.coeff(1)
            }
            _ => return Ok(fallback),
        };
        let s = a
            .sin
            .clone()
            .unwrap_or_else(|| names.fresh(&format!("sin_{n}")));
        let c = a
            .cos
            .clone()
            .unwrap_or_else(|| names.fresh(&format!("cos_{n}")));
        let (rs, rc) = (
            names.fresh(&format!("rs_{n}")),
            names.fresh(&format!("rc_{n}")),
        );
        let step = receiver(&Expr::sin(Expr::mul([frequency, dt.clone()])))?;
        rotations.push(format!("let ({rs}, {rc}) = {step}.sin_cos();"));
        anchors.push(format!(
            "let (mut {s}, mut {c}) = {}.sin_cos();",
            a.receiver
        ));
        updates.push(format!(
            "({s}, {c}) = ({s} * {rc} + {c} * {rs}, {c} * {rc} - {s} * {rs});"
        ));
    }
    let value = hoisted.values.first().cloned().unwrap_or_else(Expr::zero);
    Ok(SampleContext {
        recurrence: true,
        rotations,
        anchors,
        updates,
        uses_time: value.contains(&t),
        value: print::rust(&value),
    })
}

/// The body of a function of `t` alone.
fn time_function(e: &Expr) -> Result<FnContext, EmitError> {
    let t = time();
    let mut names = Names::default();
    names.take(&rust_ident(&t));
    let mut hoisted = hoist_trig(&[e], &mut names)?;
    let mut value = hoisted.values.first().cloned().unwrap_or_else(Expr::zero);
    if value.as_sym().is_some_and(|s| hoisted.locals.contains(s)) {
        // `let cos_1 = (..).cos(); cos_1` would be clippy's `let_and_return`.
        hoisted.lets.clear();
        hoisted.locals.clear();
        value = e.clone();
    }
    let mut used = value.symbols();
    used.extend(hoisted.arg_symbols.iter().cloned());
    let allowed: BTreeSet<Symbol> = hoisted.locals.iter().cloned().chain([t.clone()]).collect();
    if let Some(s) = used.difference(&allowed).next() {
        return Err(unsupported(format!(
            "the numeric response contains the symbol `{s}`, which has no value"
        )));
    }
    Ok(FnContext {
        closed_form: one_line(&print::text(e)),
        time: time_name(used.contains(&t)),
        lets: hoisted.lets,
        value: print::rust(&value),
    })
}

fn time_name(used: bool) -> String {
    if used { "t" } else { "_t" }.to_string()
}

/// A constant for `const`: the printed exact value when that is a constant expression (numbers
/// and π with `+ - * /`), else the nearest `f64` in its shortest round-trip form. The flag
/// says whether the literal is close to a constant of `std::f64::consts` (clippy's
/// `approx_constant` would fire).
fn const_literal(e: &Expr) -> Result<(String, bool), EmitError> {
    if is_const_expr(e) {
        return Ok((print::rust(e), false));
    }
    let v = e
        .eval_f64(&BTreeMap::new())
        .map_err(|err| unsupported(format!("cannot evaluate {}: {err}", print::text(e))))?;
    if !v.is_finite() {
        return Err(unsupported(format!("{} is not finite", print::text(e))));
    }
    Ok((format!("{v:?}"), near_std_constant(v)))
}

/// True if the Rust printer prints `e` as an expression that is valid in a `const`.
fn is_const_expr(e: &Expr) -> bool {
    match e.node() {
        Node::Num(_) | Node::Pi => true,
        Node::Sym(_) | Node::Func(..) => false,
        Node::Add(cs) | Node::Mul(cs) => cs.iter().all(is_const_expr),
        Node::Pow(b, x) => x.as_num().is_some_and(|q| *q == -Rational::one()) && is_const_expr(b),
    }
}

fn near_std_constant(v: f64) -> bool {
    use std::f64::consts as c;
    [
        c::E,
        c::FRAC_1_PI,
        c::FRAC_1_SQRT_2,
        c::FRAC_2_PI,
        c::FRAC_2_SQRT_PI,
        c::FRAC_PI_2,
        c::FRAC_PI_3,
        c::FRAC_PI_4,
        c::FRAC_PI_6,
        c::FRAC_PI_8,
        c::LN_10,
        c::LN_2,
        c::LOG10_E,
        c::LOG2_E,
        c::LOG10_2,
        c::LOG2_10,
        c::PI,
        c::SQRT_2,
        c::TAU,
    ]
    .iter()
    .any(|k| (v - k).abs() <= 1e-6 * k)
}

/// Expressions with their sines and cosines of `t` bound to shared locals.
struct Hoisted {
    /// `let (sin_1, cos_1) = (10.0 * t).sin_cos();` and the like.
    lets: Vec<String>,
    /// The locals bound by `lets`.
    locals: Vec<Symbol>,
    /// The symbols of the trigonometric arguments.
    arg_symbols: BTreeSet<Symbol>,
    /// The expressions in terms of the locals, in the order given.
    values: Vec<Expr>,
    /// The distinct trigonometric arguments, in the order of the lets.
    args: Vec<HoistedArg>,
}

/// One distinct argument `u` of the hoisted `sin(u)` and `cos(u)`.
struct HoistedArg {
    /// `u`.
    arg: Expr,
    /// The printed receiver of `u.sin()`, e.g. `(10.0 * t)`.
    receiver: String,
    /// The local bound to `sin(u)`, if the expressions use it.
    sin: Option<String>,
    /// The local bound to `cos(u)`, if the expressions use it.
    cos: Option<String>,
}

/// The rest of each term, keyed by (index of the trigonometric argument, is sine).
type RestsByLocal = BTreeMap<(usize, bool), Vec<Expr>>;

/// Binds each distinct `sin(u)` / `cos(u)` factor (with `u` depending on `t`) of the terms of
/// the expressions to a local, once per argument (`sin_cos` when both occur), and rewrites
/// each term with the local in place of the factor; within one expression the terms of one
/// local are collected into one coefficient (`(a + b) * cos_1`). A term with no such factor,
/// or with more than one, is kept as it is.
fn hoist_trig(exprs: &[&Expr], names: &mut Names) -> Result<Hoisted, EmitError> {
    let t = time();
    // The distinct arguments in order of first appearance, with the receiver text of the
    // printed call and the kinds used.
    struct Arg {
        arg: Expr,
        receiver: String,
        sin: bool,
        cos: bool,
    }
    let mut args: Vec<Arg> = Vec::new();
    // Per expression: (argument index, is sine) -> the rest of each term; and the terms kept.
    let mut split: Vec<(RestsByLocal, Vec<Expr>)> = Vec::new();
    for e in exprs {
        let mut groups = RestsByLocal::new();
        let mut kept = Vec::new();
        for term in e.terms() {
            let mut trig = term
                .factors()
                .iter()
                .enumerate()
                .filter_map(|(i, f)| trig_of_t(f, &t).map(|(is_sin, u)| (i, is_sin, u)));
            let (Some((i, is_sin, u)), None) = (trig.next(), trig.next()) else {
                kept.push(term.clone());
                continue;
            };
            let index = match args.iter().position(|a| a.arg == *u) {
                Some(k) => k,
                None => {
                    args.push(Arg {
                        arg: u.clone(),
                        receiver: receiver(&term.factors()[i])?,
                        sin: false,
                        cos: false,
                    });
                    args.len() - 1
                }
            };
            if is_sin {
                args[index].sin = true;
            } else {
                args[index].cos = true;
            }
            let rest = term
                .factors()
                .iter()
                .enumerate()
                .filter(|(k, _)| *k != i)
                .map(|(_, f)| f.clone());
            groups
                .entry((index, is_sin))
                .or_default()
                .push(Expr::mul(rest));
        }
        split.push((groups, kept));
    }
    let mut lets = Vec::new();
    let mut locals = Vec::new();
    let mut arg_symbols = BTreeSet::new();
    let mut local_of: BTreeMap<(usize, bool), Symbol> = BTreeMap::new();
    let mut hoisted_args = Vec::new();
    for (index, a) in args.iter().enumerate() {
        arg_symbols.extend(a.arg.symbols());
        let n = index + 1;
        let s_name = a.sin.then(|| names.fresh(&format!("sin_{n}")));
        let c_name = a.cos.then(|| names.fresh(&format!("cos_{n}")));
        let r = &a.receiver;
        match (&s_name, &c_name) {
            (Some(s), Some(c)) => lets.push(format!("let ({s}, {c}) = {r}.sin_cos();")),
            (Some(s), None) => lets.push(format!("let {s} = {r}.sin();")),
            (None, Some(c)) => lets.push(format!("let {c} = {r}.cos();")),
            (None, None) => {}
        }
        hoisted_args.push(HoistedArg {
            arg: a.arg.clone(),
            receiver: a.receiver.clone(),
            sin: s_name.clone(),
            cos: c_name.clone(),
        });
        for (is_sin, name) in [(true, s_name), (false, c_name)] {
            if let Some(name) = name {
                let sym = Symbol::new(&name);
                local_of.insert((index, is_sin), sym.clone());
                locals.push(sym);
            }
        }
    }
    let mut values = Vec::new();
    for (groups, kept) in split {
        let mut terms = Vec::new();
        for (key, rests) in groups {
            let Some(sym) = local_of.get(&key) else {
                return Err(unsupported("internal: a trigonometric factor has no local"));
            };
            terms.push(Expr::mul([Expr::add(rests), Expr::sym(sym.clone())]));
        }
        terms.extend(kept);
        values.push(Expr::add(terms));
    }
    Ok(Hoisted {
        lets,
        locals,
        arg_symbols,
        values,
        args: hoisted_args,
    })
}

/// `(true, u)` for `sin(u)`, `(false, u)` for `cos(u)`, when `u` depends on `t`.
fn trig_of_t<'a>(f: &'a Expr, t: &Symbol) -> Option<(bool, &'a Expr)> {
    match f.node() {
        Node::Func(Func::Sin, u) if u.contains(t) => Some((true, u)),
        Node::Func(Func::Cos, u) if u.contains(t) => Some((false, u)),
        _ => None,
    }
}

/// The method receiver of a printed `sin(u)` or `cos(u)`: `(10.0 * t)` of `(10.0 * t).cos()`.
fn receiver(factor: &Expr) -> Result<String, EmitError> {
    let printed = print::rust(factor);
    printed
        .strip_suffix(".sin()")
        .or_else(|| printed.strip_suffix(".cos()"))
        .map(str::to_string)
        .ok_or_else(|| {
            unsupported(format!(
                "internal: unexpected Rust for a trigonometric factor: {printed}"
            ))
        })
}

// ---------------------------------------------------------------------------------------
// Parametric

/// The forcing of the base case as `(frequency, cosine coefficient, sine coefficient)` per
/// frequency, in order of first appearance, when every term is a constant or a constant times
/// `cos(w t)` or `sin(w t)` (a constant is a cosine of frequency 0). `None` otherwise.
pub(super) fn harmonic_groups(forcing: &Expr) -> Option<Vec<(Expr, Expr, Expr)>> {
    let t = time();
    let mut groups: Vec<(Expr, Vec<Expr>, Vec<Expr>)> = Vec::new();
    for term in forcing.terms() {
        if term.is_zero() {
            continue;
        }
        let mut trig = None;
        let mut coeff = Vec::new();
        for f in term.factors() {
            if !f.contains(&t) {
                coeff.push(f.clone());
                continue;
            }
            match trig_of_t(f, &t) {
                Some((is_sin, u)) if trig.is_none() => {
                    let poly = u.polynomial_in(&t).ok()?;
                    if poly.degree() != 1 || !poly.coeff(0).is_zero() {
                        return None;
                    }
                    trig = Some((is_sin, poly.coeff(1)));
                }
                _ => return None,
            }
        }
        let (is_sin, freq) = trig.unwrap_or((false, Expr::zero()));
        let index = match groups.iter().position(|(w, _, _)| *w == freq) {
            Some(i) => i,
            None => {
                groups.push((freq, Vec::new(), Vec::new()));
                groups.len() - 1
            }
        };
        let group = &mut groups[index];
        if is_sin {
            group.2.push(Expr::mul(coeff));
        } else {
            group.1.push(Expr::mul(coeff));
        }
    }
    Some(
        groups
            .into_iter()
            .map(|(w, c, s)| (w, Expr::add(c), Expr::add(s)))
            .collect(),
    )
}

/// A definition `let name = value;` of the parametric body.
struct Def {
    sym: Symbol,
    value: Expr,
}

/// One arm of the parametric body before its sines and cosines are hoisted.
struct Arm {
    /// The Rust condition (`None` for the last arm).
    condition: Option<String>,
    /// The case's condition as text.
    comment: String,
    /// `let` statements that come first in the arm.
    lets: Vec<String>,
    position: Expr,
    velocity: Expr,
}

/// The symbols of the general solution that the helper paths use.
struct GenericSymbols<'a> {
    omega_n: &'a Symbol,
    zeta: &'a Symbol,
    x0: &'a Symbol,
    v0: &'a Symbol,
    t: &'a Symbol,
}

/// The `let` statements and the position and velocity of a helper path.
struct HelperBody {
    lets: Vec<String>,
    position: Expr,
    velocity: Expr,
}

/// The undamped response from the free vibration and the helper `forced`, smooth through
/// resonance: `x0 cos(omega_n t) + (v0/omega_n) sin(omega_n t) + sum of a c(t) + b s(t)`.
fn undamped_smooth(
    groups: &[(Expr, Expr, Expr)],
    g: &GenericSymbols,
    names: &mut Names,
    helper_locals: &mut Vec<Symbol>,
    extra_symbols: &mut BTreeSet<Symbol>,
) -> Result<HelperBody, EmitError> {
    let wn = Expr::sym(g.omega_n.clone());
    let x0 = Expr::sym(g.x0.clone());
    let v0 = Expr::sym(g.v0.clone());
    let mut lets = Vec::new();
    let (sin_n, cos_n) = (names.fresh("sin_n"), names.fresh("cos_n"));
    let wnt = Expr::sin(Expr::mul([wn.clone(), Expr::time()]));
    lets.push(format!(
        "let ({sin_n}, {cos_n}) = {}.sin_cos();",
        receiver(&wnt)?
    ));
    extra_symbols.insert(g.omega_n.clone());
    extra_symbols.insert(g.t.clone());
    let (sn, cn) = (Expr::var(&sin_n), Expr::var(&cos_n));
    helper_locals.extend([Symbol::new(&sin_n), Symbol::new(&cos_n)]);
    let mut position = vec![
        Expr::mul([x0.clone(), cn.clone()]),
        Expr::mul([v0.clone(), sn.clone(), Expr::powi(&wn, -1)]),
    ];
    let mut velocity = vec![
        Expr::mul([v0.clone(), cn.clone()]),
        Expr::neg(&Expr::mul([wn.clone(), x0.clone(), sn.clone()])),
    ];
    for (j, (w, a, b)) in groups.iter().enumerate() {
        let n = j + 1;
        let mut bind = |base: &str, used: bool| {
            if used {
                let name = names.fresh(&format!("{base}_{n}"));
                helper_locals.push(Symbol::new(&name));
                name
            } else {
                "_".to_string()
            }
        };
        let has_cos = !a.is_zero();
        let has_sin = !b.is_zero();
        let (xc, vc, xs, vs) = (
            bind("xc", has_cos),
            bind("vc", has_cos),
            bind("xs", has_sin),
            bind("vs", has_sin),
        );
        extra_symbols.extend(w.symbols());
        lets.push(format!(
            "let ({xc}, {vc}, {xs}, {vs}) = forced({}, {}, {});",
            rust_ident(g.omega_n),
            print::rust(w),
            rust_ident(g.t)
        ));
        if has_cos {
            position.push(Expr::mul([a.clone(), Expr::var(&xc)]));
            velocity.push(Expr::mul([a.clone(), Expr::var(&vc)]));
        }
        if has_sin {
            position.push(Expr::mul([b.clone(), Expr::var(&xs)]));
            velocity.push(Expr::mul([b.clone(), Expr::var(&vs)]));
        }
    }
    Ok(HelperBody {
        lets,
        position: Expr::add(position),
        velocity: Expr::add(velocity),
    })
}

fn undamped_method_lines(q: &str) -> Vec<String> {
    vec![
        format!("{q}(t) = {q}0 cos(omega_n t) + (v0/omega_n) sin(omega_n t)"),
        "       + sum over the forcing terms a cos(w t) + b sin(w t) of a c(t) + b s(t)"
            .to_string(),
        "c, s: the responses from rest to cos(w t) and sin(w t), see `forced`;".to_string(),
        "they are smooth through w = omega_n, so no case is chosen and no digits are lost."
            .to_string(),
    ]
}

/// The damped response from the helpers of the template: the steady state of each forcing
/// frequency (`steady_state`) plus the free response (`transient`) that makes up the initial
/// conditions.
fn damped_smooth(
    groups: &[(Expr, Expr, Expr)],
    g: &GenericSymbols,
    names: &mut Names,
    helper_locals: &mut Vec<Symbol>,
    extra_symbols: &mut BTreeSet<Symbol>,
) -> Arm {
    let (wn, zeta, t) = (rust_ident(g.omega_n), rust_ident(g.zeta), rust_ident(g.t));
    extra_symbols.extend([g.omega_n.clone(), g.zeta.clone(), g.t.clone()]);
    extra_symbols.extend([g.x0.clone(), g.v0.clone()]);
    let mut lets = Vec::new();
    let mut position = Vec::new();
    let mut velocity = Vec::new();
    let mut start_x = vec![Expr::sym(g.x0.clone())];
    let mut start_v = vec![Expr::sym(g.v0.clone())];
    for (j, (w, a, b)) in groups.iter().enumerate() {
        let n = j + 1;
        let [xp, vp, xp0, vp0] = ["xp", "vp", "xp0", "vp0"].map(|base| {
            let name = names.fresh(&format!("{base}_{n}"));
            helper_locals.push(Symbol::new(&name));
            name
        });
        for e in [w, a, b] {
            extra_symbols.extend(e.symbols());
        }
        lets.push(format!(
            "let ({xp}, {vp}, {xp0}, {vp0}) = steady_state({wn}, {zeta}, {}, {}, {}, {t});",
            print::rust(w),
            print::rust(a),
            print::rust(b),
        ));
        position.push(Expr::var(&xp));
        velocity.push(Expr::var(&vp));
        start_x.push(Expr::neg(&Expr::var(&xp0)));
        start_v.push(Expr::neg(&Expr::var(&vp0)));
    }
    let (xh, vh) = (names.fresh("x_h"), names.fresh("v_h"));
    helper_locals.extend([Symbol::new(&xh), Symbol::new(&vh)]);
    lets.push(format!(
        "let ({xh}, {vh}) = transient({wn}, {zeta}, {}, {}, {t});",
        print::rust(&Expr::add(start_x)),
        print::rust(&Expr::add(start_v)),
    ));
    position.insert(0, Expr::var(&xh));
    velocity.insert(0, Expr::var(&vh));
    Arm {
        condition: None,
        comment: "Damped: the free response plus the steady state.".to_string(),
        lets,
        position: Expr::add(position),
        velocity: Expr::add(velocity),
    }
}

fn damped_method_lines(q: &str, undamped_arm: bool) -> Vec<String> {
    let mut lines = vec![
        format!("{q}(t) = x_h(t) + sum over the forcing terms a cos(w t) + b sin(w t) of x_p(t)"),
        "x_p: the steady state of the term, see `steady_state`; finite also at w = omega_n,"
            .to_string(),
        "since zeta > 0. x_h: the free response, see `transient`, from".to_string(),
        format!("x_h(0) = {q}0 - sum of x_p(0) and x_h'(0) = v0 - sum of x_p'(0); it chooses"),
        "the regime at run time: underdamped, critically damped (|zeta - 1| <= CRITICAL_TOLERANCE)"
            .to_string(),
        "or overdamped, and is accurate through zeta = 1.".to_string(),
    ];
    if undamped_arm {
        lines.extend(
            [
                "With zeta = 0 (the damper removed) the undamped response is used instead, which is",
                "smooth through w = omega_n (see `forced`). For 0 < zeta << 1 near resonance x_h",
                "and x_p nearly cancel at first: about a relative 1e-16 / (zeta omega_n t) is lost.",
            ]
            .map(String::from),
        );
    }
    lines
}

fn parametric_context(
    d: &Derivation,
    base: &Case,
    fields: &Fields,
) -> Result<ParametricContext, EmitError> {
    let t = time();
    let (x0_sym, v0_sym) = initial_symbols(d);
    let omega_n_sym = Symbol::new("omega_n");
    let amplitude_syms: Vec<Symbol> = d
        .standard
        .amplitudes
        .iter()
        .filter_map(|a| a.lhs.as_sym().cloned())
        .collect();
    let zeta_sym = Symbol::new("zeta");
    let mut generic: Vec<Symbol> = vec![omega_n_sym.clone()];
    generic.extend(amplitude_syms.iter().cloned());
    generic.push(x0_sym.clone());
    generic.push(v0_sym.clone());
    if d.damping.is_some() {
        generic.extend([zeta_sym.clone(), Symbol::new("omega_d")]);
    }

    // The locals of the model parameters: their own identifiers unless that is taken by a
    // symbol of the general solution or an item of the generated file. A parameter named like
    // a symbol of the general solution may only feed the definitions.
    let generic_idents: BTreeSet<String> = generic.iter().map(rust_ident).collect();
    let mut names = Names::default();
    names.take(&rust_ident(&t));
    for n in generic_idents
        .iter()
        .map(String::as_str)
        .chain(ITEM_NAMES.iter().copied())
    {
        names.take(n);
    }
    let forcing_symbols: BTreeSet<Symbol> =
        d.general.iter().flat_map(|c| c.forcing.symbols()).collect();
    let mut param_locals: Vec<String> = Vec::new();
    let mut rename_defs: BTreeMap<Symbol, Expr> = BTreeMap::new();
    let mut rename_body: BTreeMap<Symbol, Expr> = BTreeMap::new();
    for p in &d.model.parameters {
        let sym = Symbol::new(&p.name);
        if generic.contains(&sym) && forcing_symbols.contains(&sym) {
            return Err(unsupported(format!(
                "the parameter `{}` has the name of a symbol of the general solution and appears in its forcing; rename it",
                p.name
            )));
        }
        let ident = rust_ident(&sym);
        let local = names.fresh(&ident);
        if local != ident {
            rename_defs.insert(sym.clone(), Expr::var(&local));
            if !generic.contains(&sym) {
                rename_body.insert(sym.clone(), Expr::var(&local));
            }
        }
        param_locals.push(local);
    }
    let renamed = |e: &Expr, map: &BTreeMap<Symbol, Expr>| {
        if map.is_empty() {
            e.clone()
        } else {
            e.subs(map)
        }
    };
    let mut defs = vec![Def {
        sym: omega_n_sym.clone(),
        value: renamed(&d.standard.omega_n, &rename_defs),
    }];
    if let Some(damping) = &d.damping {
        defs.push(Def {
            sym: zeta_sym.clone(),
            value: renamed(&damping.zeta, &rename_defs),
        });
    }
    for a in &d.standard.amplitudes {
        if let Some(sym) = a.lhs.as_sym() {
            defs.push(Def {
                sym: sym.clone(),
                value: renamed(&a.rhs, &rename_defs),
            });
        }
    }
    let body = |e: &Expr| renamed(e, &rename_body);

    // The body.
    let mut lets_after_defs = Vec::new();
    let mut helper_locals: Vec<Symbol> = Vec::new();
    let mut extra_symbols: BTreeSet<Symbol> = BTreeSet::new();
    let groups = harmonic_groups(&body(&base.forcing));
    let has_forcing = groups.as_ref().is_some_and(|g| !g.is_empty());
    let damped = !d.eom.damping.is_zero();
    let mut smooth = false;
    let mut uses_tolerance = false;
    let mut uses_critical = false;
    let mut damped_helpers = false;
    let mut method_lines = Vec::new();
    let q = &d.model.coordinate.symbol;
    let symbols = GenericSymbols {
        omega_n: &omega_n_sym,
        zeta: &zeta_sym,
        x0: &x0_sym,
        v0: &v0_sym,
        t: &t,
    };
    let branches: Vec<Arm> = match (groups, damped) {
        (Some(groups), false) => {
            let free = undamped_smooth(
                &groups,
                &symbols,
                &mut names,
                &mut helper_locals,
                &mut extra_symbols,
            )?;
            smooth = !groups.is_empty();
            lets_after_defs.extend(free.lets);
            method_lines.extend(undamped_method_lines(q));
            vec![Arm {
                condition: None,
                comment: String::new(),
                lets: Vec::new(),
                position: free.position,
                velocity: free.velocity,
            }]
        }
        (Some(groups), true) => {
            uses_critical = true;
            damped_helpers = true;
            let mut arms = Vec::new();
            if groups.iter().any(|(w, _, _)| !w.is_zero()) {
                // With the damper removed at run time the steady state is singular at
                // resonance: the undamped response, smooth through it, takes over.
                let free = undamped_smooth(
                    &groups,
                    &symbols,
                    &mut names,
                    &mut helper_locals,
                    &mut extra_symbols,
                )?;
                smooth = true;
                arms.push(Arm {
                    condition: Some(format!("{} == 0.0", rust_ident(&zeta_sym))),
                    comment: "No damping: the undamped response, smooth through resonance."
                        .to_string(),
                    lets: free.lets,
                    position: free.position,
                    velocity: free.velocity,
                });
            }
            arms.push(damped_smooth(
                &groups,
                &symbols,
                &mut names,
                &mut helper_locals,
                &mut extra_symbols,
            ));
            method_lines.extend(damped_method_lines(q, arms.len() > 1));
            arms
        }
        (_, damped) => {
            let mut arms = Vec::new();
            for case in d.general.iter().filter(|c| !std::ptr::eq(*c, base)) {
                if case.frequencies.len() != base.frequencies.len() {
                    return Err(unsupported(
                        "internal: the general cases have different forcing groups",
                    ));
                }
                let mut tests = Vec::new();
                if case.regime != base.regime {
                    let zeta = rust_ident(&zeta_sym);
                    extra_symbols.insert(zeta_sym.clone());
                    tests.push(match case.regime {
                        Regime::CriticallyDamped => {
                            uses_critical = true;
                            format!("f64::abs({zeta} - 1.0) <= CRITICAL_TOLERANCE")
                        }
                        Regime::Overdamped => format!("{zeta} > 1.0"),
                        Regime::Underdamped => format!("{zeta} < 1.0"),
                        Regime::Undamped => {
                            return Err(unsupported(
                                "internal: an undamped case among the damped ones",
                            ))
                        }
                    });
                }
                for (f, fb) in case.frequencies.iter().zip(&base.frequencies) {
                    if f.multiplicity != fb.multiplicity {
                        let w = body(&fb.frequency);
                        extra_symbols.extend(w.symbols());
                        let detuning = Expr::sub(&w, &Expr::sym(omega_n_sym.clone()));
                        tests.push(format!(
                            "f64::abs({}) <= RESONANCE_TOLERANCE * {}",
                            print::rust(&detuning),
                            rust_ident(&omega_n_sym)
                        ));
                        extra_symbols.insert(omega_n_sym.clone());
                        uses_tolerance = true;
                    }
                }
                if tests.is_empty() {
                    return Err(unsupported(
                        "internal: a general case differs from the others in no frequency and no damping regime",
                    ));
                }
                arms.push(Arm {
                    condition: Some(tests.join(" && ")),
                    comment: case
                        .condition
                        .as_ref()
                        .map(ToString::to_string)
                        .unwrap_or_default(),
                    lets: Vec::new(),
                    position: body(&case.response),
                    velocity: body(&case.velocity),
                });
            }
            arms.push(Arm {
                condition: None,
                comment: base
                    .condition
                    .as_ref()
                    .map(ToString::to_string)
                    .unwrap_or_default(),
                lets: Vec::new(),
                position: body(&base.response),
                velocity: body(&base.velocity),
            });
            // The underdamped case is written with omega_d, computed in its arm.
            let omega_d_sym = Symbol::new("omega_d");
            for arm in &mut arms {
                if arm.position.contains(&omega_d_sym) || arm.velocity.contains(&omega_d_sym) {
                    let omega_d = Expr::mul([
                        Expr::sym(omega_n_sym.clone()),
                        Expr::sqrt(Expr::sub(
                            &Expr::one(),
                            &Expr::powi(&Expr::sym(zeta_sym.clone()), 2),
                        )),
                    ]);
                    extra_symbols.extend(omega_d.symbols());
                    helper_locals.push(omega_d_sym.clone());
                    arm.lets.push(format!(
                        "let {} = {};",
                        rust_ident(&omega_d_sym),
                        print::rust(&omega_d)
                    ));
                }
            }
            if damped && arms.len() > 1 {
                method_lines.push(
                    "The damping regime is chosen at run time from zeta: |zeta - 1| <= CRITICAL_TOLERANCE counts as critically damped.".to_string(),
                );
                method_lines.push(
                    "The general formulas divide by omega_n^2 - omega^2 as the derivation leaves them: they are not finite at omega = omega_n.".to_string(),
                );
            } else if arms.len() > 1 {
                method_lines.push(format!(
                    "The case is chosen at run time: a frequency within a relative {RESONANCE_TOLERANCE} of omega_n counts as resonance."
                ));
                method_lines.push(
                    "Close to (but outside) that band the general formula loses digits to cancellation, roughly a relative 1e-16 / detuning.".to_string(),
                );
            } else {
                method_lines.push("The general response, with the parameters' values.".to_string());
            }
            arms
        }
    };

    // Each arm evaluates its sines and cosines once.
    let mut arms = Vec::new();
    for arm in branches {
        let mut arm_names = names.clone();
        let hoisted = hoist_trig(&[&arm.position, &arm.velocity], &mut arm_names)?;
        helper_locals.extend(hoisted.locals.iter().cloned());
        extra_symbols.extend(hoisted.arg_symbols.iter().cloned());
        let [x, v] = <[Expr; 2]>::try_from(hoisted.values)
            .map_err(|_| unsupported("internal: hoisting lost an expression"))?;
        let mut lets = arm.lets;
        lets.extend(hoisted.lets);
        arms.push((arm.condition, arm.comment, lets, x, v));
    }
    // Which definitions and fields the body uses, and a check that every name is bound.
    let mut used: BTreeSet<Symbol> = extra_symbols;
    for (_, _, _, x, v) in &arms {
        used.extend(x.symbols());
        used.extend(v.symbols());
    }
    let needed_defs: Vec<&Def> = defs.iter().filter(|def| used.contains(&def.sym)).collect();
    let mut used_locals: BTreeSet<String> = used.iter().map(rust_ident).collect();
    for def in &needed_defs {
        used_locals.extend(def.value.symbols().iter().map(rust_ident));
    }
    let mut bound: BTreeSet<String> = [rust_ident(&t)].into_iter().collect();
    bound.extend(helper_locals.iter().map(rust_ident));
    bound.extend(needed_defs.iter().map(|def| rust_ident(&def.sym)));
    let mut pattern = Vec::new();
    let mut all_fields_used = true;
    let field_locals = param_locals
        .iter()
        .cloned()
        .zip(fields.params.iter().cloned())
        .chain([
            (rust_ident(&x0_sym), fields.x0.clone()),
            (rust_ident(&v0_sym), fields.v0.clone()),
        ]);
    for (local, field) in field_locals {
        if used_locals.contains(&local) {
            bound.insert(local.clone());
            pattern.push(if local == field {
                local
            } else {
                format!("{field}: {local}")
            });
        } else {
            all_fields_used = false;
        }
    }
    if let Some(unbound) = used_locals.difference(&bound).next() {
        return Err(unsupported(format!(
            "the general solution uses `{unbound}`, which is neither a parameter nor defined"
        )));
    }
    let mut arg_names = Names {
        taken: bound.clone(),
    };
    let arg = if pattern.is_empty() {
        arg_names.fresh("_p")
    } else {
        arg_names.fresh("p")
    };
    if !all_fields_used {
        pattern.push("..".to_string());
    }
    let destructure = (!pattern.is_empty() && pattern != [".."])
        .then(|| format!("let Parameters {{ {} }} = *{arg};", pattern.join(", ")));
    let mut lets: Vec<String> = needed_defs
        .iter()
        .map(|def| {
            format!(
                "let {} = {};",
                rust_ident(&def.sym),
                print::rust(&def.value)
            )
        })
        .collect();
    lets.extend(lets_after_defs);
    let allow_non_snake_case = bound.iter().any(|b| !is_snake_case(b));
    let branches = arms
        .into_iter()
        .map(|(condition, comment, lets, x, v)| BranchContext {
            condition,
            comment: one_line(&comment),
            lets,
            position: print::rust(&x),
            velocity: print::rust(&v),
        })
        .collect();
    Ok(ParametricContext {
        arg,
        time: time_name(used_locals.contains(&rust_ident(&t))),
        allow_non_snake_case,
        destructure,
        lets,
        branches,
        smooth,
        damped: damped_helpers,
        steady: damped_helpers && has_forcing,
        uses_tolerance,
        tolerance: RESONANCE_TOLERANCE.to_string(),
        uses_critical,
        critical_tolerance: CRITICAL_TOLERANCE.to_string(),
        method_lines,
    })
}

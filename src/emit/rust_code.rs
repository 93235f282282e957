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
//!   velocity) and `position_with` / `velocity_with`. Their `response_with` prints the
//!   response plan ([`crate::response::Plan`]): the standard form's coefficients and the
//!   drives `Re[c t^k e^(s t)]` in the parameters, handed to the kernel
//!   ([`crate::response::kernel`], copied verbatim into the file as `mod kernel`), which is
//!   accurate at, near and far from resonance and critical damping, so nothing is chosen at
//!   run time. Where the kernel is what `harmonic eval` uses for the file's numbers, the
//!   numeric `position` and `velocity` evaluate `response_with` with the defaults too.
//!
//! **Invariant:** no algebra. Expressions reach the template printed by [`print::rust`] and
//! [`print::text`]; the only new expressions are products and sums rebuilt from existing terms
//! with a trigonometric factor replaced by the name of a local variable.

use super::{EmitError, Templates};
use crate::derive::Derivation;
use crate::expr::{Expr, Func, Node, Rational, Symbol};
use crate::print::{self, rust_ident};
use crate::response::Plan;
use crate::solve::{time, Case};
use num_traits::One;
use serde::Serialize;
use std::collections::{BTreeMap, BTreeSet};

/// The name of the template of `solution.rs`.
pub(super) const TEMPLATE: &str = "rust/solution.rs.tera";

/// The source of the response kernel, which `solution.rs` carries as `mod kernel`.
const KERNEL: &str = include_str!("../response/kernel.rs");

/// The items of the generated file, which no local variable may shadow.
const ITEM_NAMES: &[&str] = &[
    "NATURAL_FREQUENCY",
    "Parameters",
    "SAMPLE_BLOCK",
    "kernel",
    "position",
    "position_with",
    "response_with",
    "sample",
    "velocity",
    "velocity_with",
];

/// Renders `solution.rs` for a derivation.
pub fn solution_rs(d: &Derivation, templates: &Templates) -> Result<String, EmitError> {
    super::in_reading_order(d, || {
        let context = context(d)?;
        templates.render(TEMPLATE, &context)
    })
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
    /// The response kernel's source, indented for `mod kernel`.
    kernel: String,
    /// [`crate::response::NEAR`], as printed.
    near: String,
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
    /// True when some local is not snake case.
    allow_non_snake_case: bool,
    /// `let Parameters { .. } = *p;`.
    destructure: String,
    /// The coefficient of `q'` in the standard form, in the locals.
    a1: String,
    /// The coefficient of `q`.
    a0: String,
    /// The local of the initial position.
    x0: String,
    /// The local of the initial velocity.
    v0: String,
    /// The forcing per unit inertia, drive by drive.
    drives: Vec<DriveContext>,
    /// The standard form with its coefficients, as text for the doc comment.
    standard_form: String,
    /// The forcing per unit inertia, as text.
    forcing: String,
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
    let parametric = parametric_context(d, &fields)?;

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
            doc: format!("{what}, {}.", unit_phrase(p.si_unit())),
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
        kernel: KERNEL
            .lines()
            .map(|l| {
                if l.is_empty() {
                    String::new()
                } else {
                    format!("    {l}")
                }
            })
            .collect::<Vec<_>>()
            .join("\n"),
        near: format!("{:e}", crate::response::NEAR),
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

/// One drive `Re[c t^k e^(s t)]` of the plan, printed.
#[derive(Debug, Serialize)]
struct DriveContext {
    /// The real part of `c`.
    c_re: String,
    /// The imaginary part of `c`.
    c_im: String,
    /// The real part of `s`.
    s_re: String,
    /// The imaginary part of `s`.
    s_im: String,
    /// The power of `t`.
    k: u32,
}

/// `response_with`: the response plan in Rust.
fn parametric_context(d: &Derivation, fields: &Fields) -> Result<ParametricContext, EmitError> {
    let plan = Plan::of(d).ok_or_else(|| {
        unsupported(format!(
            "the forcing {} is not a sum of polynomials times sines and cosines of t",
            print::text(&d.standard.forcing)
        ))
    })?;
    let t = time();
    // The parameter locals: their own identifiers unless an item or a name of the body has
    // taken it.
    let mut names = Names::default();
    for n in ITEM_NAMES
        .iter()
        .copied()
        .chain([rust_ident(&t).as_str(), "p", "drives"])
    {
        names.take(n);
    }
    let mut rename: BTreeMap<Symbol, Expr> = BTreeMap::new();
    let mut locals = Vec::new();
    for p in &d.model.parameters {
        let sym = Symbol::new(&p.name);
        let local = names.fresh(&rust_ident(&sym));
        if local != rust_ident(&sym) {
            rename.insert(sym, Expr::var(&local));
        }
        locals.push(local);
    }
    let body = |e: &Expr| {
        print::rust(&if rename.is_empty() {
            e.clone()
        } else {
            e.subs(&rename)
        })
    };
    let (x0, v0) = (names.fresh(&fields.x0), names.fresh(&fields.v0));
    let drives: Vec<DriveContext> = plan
        .drives
        .iter()
        .map(|dr| DriveContext {
            c_re: body(&dr.c.0),
            c_im: body(&dr.c.1),
            s_re: body(&dr.s.0),
            s_im: body(&dr.s.1),
            k: dr.k,
        })
        .collect();
    let (a1, a0) = (body(&plan.a1), body(&plan.a0));
    // Destructure exactly the fields that the body reads.
    let mut read: BTreeSet<Symbol> = [&plan.a1, &plan.a0]
        .into_iter()
        .chain(
            plan.drives
                .iter()
                .flat_map(|dr| [&dr.c.0, &dr.c.1, &dr.s.0, &dr.s.1]),
        )
        .flat_map(|e| e.symbols())
        .collect();
    read.insert(Symbol::new(&x0));
    read.insert(Symbol::new(&v0));
    let mut pattern = Vec::new();
    let mut all = true;
    let field_locals = d
        .model
        .parameters
        .iter()
        .map(|p| Symbol::new(&p.name))
        .zip(locals.iter().cloned())
        .zip(fields.params.iter().cloned())
        .chain([
            ((Symbol::new(&x0), x0.clone()), fields.x0.clone()),
            ((Symbol::new(&v0), v0.clone()), fields.v0.clone()),
        ]);
    let mut bound = Vec::new();
    for ((sym, local), field) in field_locals {
        if read.contains(&sym) {
            pattern.push(if local == field {
                local.clone()
            } else {
                format!("{field}: {local}")
            });
            bound.push(local);
        } else {
            all = false;
        }
    }
    if !all {
        pattern.push("..".to_string());
    }
    let allow_non_snake_case = bound.iter().any(|b| !is_snake_case(b));
    Ok(ParametricContext {
        destructure: format!("let Parameters {{ {} }} = *p;", pattern.join(", ")),
        allow_non_snake_case,
        a1,
        a0,
        x0,
        v0,
        drives,
        standard_form: format!(
            "{q}'' + a1 {q}' + a0 {q} = f(t), a1 = {}, a0 = {}",
            one_line(&print::text(&plan.a1)),
            one_line(&print::text(&plan.a0)),
            q = d.model.coordinate.symbol
        ),
        forcing: one_line(&print::text(&d.standard.forcing)),
    })
}

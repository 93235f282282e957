//! Reading and validating a derivation file: `toml` + serde into the spanned raw structs of
//! [`raw`](super::raw), then one independent check per key, each adding its errors to one list,
//! so that a file with several mistakes gets all of them reported at once.
//!
//! Expressions inside TOML strings are parsed with [`crate::parse`]; the spans the parser reports
//! (offsets inside the string) are moved into the file when the string's raw text is exactly its
//! value (no escapes, single-line quotes), and otherwise point at the whole value.

use super::error::{closest, from_toml, ModelError};
use super::raw::RawInitialValue;
use super::raw::{RawBalance, RawEnergy, RawFile, RawParameter, RawPrescribed, RawTerm, Text};
use super::raw::{RawDrive, RawExercise, RawVary};
use super::{Approximation, Coordinate, Given, Model, Motion, Parameter, Prescribed, System, Term};
use super::{Ask, Exercise, PeriodicDrive, Quantity, SystemKind, Vary, VaryValues};
use crate::expr::{EvalError, Expr, Rational, Symbol};
use crate::fourier::Waveform;
use crate::parse::MAX_HARMONICS;
use crate::parse::{
    self, AstKind, AstNode, ParseError, Span, FUNCTIONS, MAX_EXPANDED_TERMS, MAX_EXPRESSION_TERMS,
    MAX_SYSTEM_TERMS,
};
use crate::units::{self, DimError, Dimension, Unit};
use indexmap::IndexMap;
use std::collections::{BTreeMap, BTreeSet};
use toml::Spanned;

/// The duration used when the file gives none, in seconds.
pub const DEFAULT_DURATION: f64 = 10.0;

/// Loads and validates a derivation file. `file` is the path shown in messages, `source` the
/// whole text of the file.
///
/// On failure, every independent error found is returned (sorted by position in the file; the
/// ones without a position, such as a missing table, last). A file that is not TOML, or whose
/// values have the wrong TOML types, gives one error: the one `toml` reports.
pub fn load(file: &str, source: &str) -> Result<Model, Vec<ModelError>> {
    let raw: RawFile = toml::from_str(source).map_err(|e| vec![from_toml(&e)])?;
    let mut checker = Checker {
        source,
        errors: Vec::new(),
    };
    let model = checker.file(file, raw);
    let mut errors = checker.errors;
    match model {
        Some(model) if errors.is_empty() => Ok(model),
        _ => {
            if errors.is_empty() {
                errors.push(ModelError::nowhere("the derivation file is incomplete"));
            }
            errors.sort_by_key(|e| e.span.map_or((1, 0), |s| (0, s.start)));
            Err(errors)
        }
    }
}

// ----- small helpers ----------------------------------------------------------------------------

/// The number of terms written in `ast` (one, plus one per binary `+` or `-` at any depth), and
/// the span of term [`MAX_EXPRESSION_TERMS`] + 1 in source order, if there is one.
fn written_terms(ast: &AstNode) -> (usize, Option<Span>) {
    let mut count = 1usize;
    let mut beyond = None;
    // Pre-order, left to right; `true` marks an operand after a binary `+` or `-`.
    let mut todo = vec![(ast, false)];
    while let Some((node, starts_term)) = todo.pop() {
        if starts_term {
            count += 1;
            if count == MAX_EXPRESSION_TERMS + 1 {
                beyond = Some(node.span);
            }
        }
        match &node.kind {
            AstKind::Chain { first, rest } => {
                for (op, operand) in rest.iter().rev() {
                    todo.push((operand, op.is_additive()));
                }
                todo.push((first, false));
            }
            _ => todo.extend(node.children().into_iter().rev().map(|c| (c, false))),
        }
    }
    (count, beyond)
}

/// The smallest part of `ast` whose expression is still too large to multiply out, found by
/// descending into the first child that is, and its bound. The descent translates subtrees
/// again, so it stops once it has translated about four times the text (it only runs on an
/// expression about to be refused, but that may be long).
fn too_large_part(ast: &AstNode, bound: u64) -> (&AstNode, u64) {
    let (mut node, mut bound) = (ast, bound);
    let mut budget = 4 * (ast.span.end - ast.span.start) + 1024;
    'descend: loop {
        for child in node.children() {
            let size = child.span.end.saturating_sub(child.span.start) + 1;
            if size > budget {
                break 'descend;
            }
            budget -= size;
            if let Ok(e) = parse::translate(child) {
                let b = e.combined_terms_bound();
                if b > MAX_EXPANDED_TERMS {
                    (node, bound) = (child, b);
                    continue 'descend;
                }
            }
        }
        break;
    }
    (node, bound)
}

/// A term count for messages; a saturated bound is "more than 10^19".
fn count_text(n: u64) -> String {
    if n == u64::MAX {
        "more than 10^19".to_string()
    } else {
        n.to_string()
    }
}

fn span_of<T>(s: &Spanned<T>) -> Span {
    let r = s.span();
    Span::new(r.start, r.end)
}

/// An exact number for messages: `500`, `1/4`.
fn show_rational(q: &Rational) -> String {
    q.to_string()
}

/// Seconds, the dimension of `t`.
fn seconds() -> Dimension {
    Dimension::new(0, 0, 1)
}

/// Energy, kg·m²/s².
fn energy() -> Dimension {
    Dimension::new(1, 2, -2)
}

/// A dimension for messages: `dimensionless` rather than `1`.
fn show(d: &Dimension) -> String {
    if d.is_dimensionless() {
        "dimensionless".to_string()
    } else {
        d.to_string()
    }
}

/// [`kind_of`] without the unit: `a length`, `an angle`, `N/m`.
fn short_kind(d: &Dimension) -> String {
    let kind = kind_of(d);
    match kind.split_once(" (") {
        Some((k, _)) if !k.starts_with("a quantity") => k.to_string(),
        _ => show(d),
    }
}

/// What a quantity of dimension `d` is, for messages: `a length (m)`, `an angle`.
fn kind_of(d: &Dimension) -> String {
    let kind = if *d == Dimension::new(0, 1, 0) {
        "a length"
    } else if d.is_dimensionless() {
        return "an angle (or a pure number)".to_string();
    } else if *d == Dimension::new(0, 1, -1) {
        "a velocity"
    } else if *d == Dimension::new(0, 0, -1) {
        "an angular velocity (or a frequency)"
    } else if *d == Dimension::new(1, 0, 0) {
        "a mass"
    } else if *d == Dimension::new(0, 0, 1) {
        "a time"
    } else {
        return format!("a quantity in {d}");
    };
    format!("{kind} ({d})")
}

/// The label of a dimension error, under the expression it was found in.
fn dim_label(e: &DimError) -> String {
    match e {
        DimError::UnknownSymbol(s) => format!("`{s}` has no known dimension"),
        DimError::Sum {
            first_dim,
            term_dim,
            ..
        } => format!("adds {} to {}", show(term_dim), show(first_dim)),
        DimError::Power { .. } => "a symbolic power of a quantity with a unit".to_string(),
        DimError::FuncArg { func, found, .. } => {
            format!("{}(...) of a quantity in {}", func.name(), show(found))
        }
    }
}

/// The plain multiples of `t` read as rates in the prescribed motions and the system's
/// expressions, each once, expression by expression in file order.
fn plain_rates(system: &System, prescribed: &[Prescribed]) -> Vec<Expr> {
    let terms = system.terms().into_iter().map(|t| &t.expr);
    let mut out: Vec<Expr> = Vec::new();
    for e in prescribed.iter().map(|p| &p.expr).chain(terms) {
        for r in units::plain_rates(e) {
            if !out.contains(&r) {
                out.push(r);
            }
        }
    }
    out
}

/// `[A-Za-z_][A-Za-z0-9_]*`, the identifiers of the expression language.
/// The parameters in the order the file first writes them in the system's expressions (a
/// balance's terms before its inertia), then the others in declaration order.
fn written_order(source: &str, system: &System, parameters: &[Parameter]) -> Vec<String> {
    let terms = match system {
        System::Balance { inertia, terms } => {
            terms.iter().chain(std::iter::once(inertia)).collect()
        }
        System::Energy { .. } => system.terms(),
    };
    let mut out: Vec<String> = Vec::new();
    let is_parameter = |w: &str| parameters.iter().any(|p| p.name == w);
    for t in terms {
        let text = source.get(t.span.start..t.span.end).unwrap_or("");
        let words = text.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'));
        for w in words {
            if is_parameter(w) && !out.iter().any(|o| o == w) {
                out.push(w.to_string());
            }
        }
    }
    for p in parameters {
        if !out.contains(&p.name) {
            out.push(p.name.clone());
        }
    }
    out
}

fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// `[a-z][a-z0-9_]*`, the names of derivations (they become folder names).
fn is_valid_name(s: &str) -> bool {
    let mut chars = s.chars();
    chars.next().is_some_and(|c| c.is_ascii_lowercase())
        && chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
}

/// A valid name close to an invalid one (`../Evil` gives `evil`), if one can be made.
fn suggest_name(s: &str) -> Option<String> {
    let mut out = String::new();
    for c in s.chars().flat_map(char::to_lowercase) {
        if c.is_ascii_lowercase() || c.is_ascii_digit() {
            out.push(c);
        } else if !out.is_empty() && !out.ends_with('_') {
            out.push('_');
        }
    }
    let out = out
        .trim_start_matches(|c: char| c.is_ascii_digit() || c == '_')
        .trim_end_matches('_')
        .to_string();
    is_valid_name(&out).then_some(out)
}

/// Why `name` cannot name a parameter or the coordinate, if it cannot.
fn reserved(name: &str) -> Option<String> {
    if !is_identifier(name) {
        Some(format!(
            "`{name}` is not a valid symbol: use letters, digits and `_`, starting with a letter"
        ))
    } else if name == "t" {
        Some("`t` is time and cannot be redefined".to_string())
    } else if name == "pi" {
        Some("`pi` is the constant π and cannot be redefined".to_string())
    } else if FUNCTIONS.contains(&name) {
        Some(format!("`{name}` is a function and cannot be a symbol"))
    } else {
        DERIVED.iter().find(|(n, _)| *n == name).map(|(_, meaning)| {
            format!(
                "`{name}` is {meaning}, which the derivation defines itself; give the parameter another name"
            )
        })
    }
}

/// Names the derivation gives a meaning of its own, in every case of the general solution.
const DERIVED: &[(&str, &str)] = &[
    ("omega_n", "the natural frequency"),
    ("omega_d", "the damped frequency"),
    ("zeta", "the damping ratio"),
];

/// True for the names translation refuses itself (`pi'`, a function name used as a value), so
/// that they are not reported a second time as unknown symbols.
fn translation_reports(s: &Symbol) -> bool {
    s.name() == "pi" || (s.primes() == 0 && FUNCTIONS.contains(&s.name()))
}

/// `x (x', x'')` for a coordinate allowing up to `primes` primes.
fn with_primes(coord: &str, primes: u8) -> String {
    let derived: Vec<String> = (1..=primes)
        .map(|p| format!("{coord}{}", "'".repeat(usize::from(p))))
        .collect();
    if derived.is_empty() {
        coord.to_string()
    } else {
        format!("{coord} ({})", derived.join(", "))
    }
}

/// Where an expression's text is: the whole TOML value, and the text between its quotes when
/// that raw text is exactly the string's value (so offsets inside the string map one to one).
#[derive(Clone, Copy, Debug)]
struct Loc {
    value: Span,
    inner: Option<Span>,
}

impl Loc {
    /// A TOML string value with span `value` and contents `text`.
    fn string(source: &str, value: Span, text: &str) -> Loc {
        let bytes = source.as_bytes();
        let inner = match (bytes.get(value.start), value.end.checked_sub(1)) {
            (Some(&open), Some(last))
                if (open == b'"' || open == b'\'')
                    && last > value.start
                    && bytes.get(last) == Some(&open) =>
            {
                source
                    .get(value.start + 1..last)
                    .filter(|raw| *raw == text)
                    .map(|_| Span::new(value.start + 1, last))
            }
            _ => None,
        };
        Loc { value, inner }
    }

    /// A value that is not a string (a TOML number): errors point at all of it.
    fn number(value: Span) -> Loc {
        Loc { value, inner: None }
    }

    /// A span inside the string, moved into the file.
    fn map(&self, s: Span) -> Span {
        match self.inner {
            Some(inner) if s.start <= s.end && s.end <= inner.end - inner.start => {
                s.shifted(inner.start)
            }
            _ => self.value,
        }
    }

    /// The expression's text in the file (without the quotes when possible).
    fn whole(&self) -> Span {
        self.inner.unwrap_or(self.value)
    }
}

/// A parsed expression: its syntax tree, its canonical form (if translation succeeded), and its
/// symbols with their spans in the file.
struct Parsed {
    ast: AstNode,
    text: String,
    expr: Option<Expr>,
    symbols: Vec<(Symbol, Span)>,
    loc: Loc,
}

impl Parsed {
    /// The symbols, each once, at its first occurrence.
    fn distinct_symbols(&self) -> Vec<(Symbol, Span)> {
        let mut seen = BTreeSet::new();
        self.symbols
            .iter()
            .filter(|(s, _)| seen.insert(s.clone()))
            .cloned()
            .collect()
    }

    /// The text, parenthesised if it is a sum, for suggestions like `(a + b)*x`.
    fn factor_text(&self) -> String {
        let text = self.text.trim();
        match &self.ast.kind {
            AstKind::Chain { rest, .. } if rest.first().is_some_and(|(op, _)| op.is_additive()) => {
                format!("({text})")
            }
            _ => text.to_string(),
        }
    }
}

/// A parameter as far as it has been checked.
struct ParamInfo {
    name: String,
    dim: Option<Dimension>,
    /// The unit with its factor to SI.
    parsed_unit: Option<Unit>,
    /// The value as given, when the unit is not SI.
    given: Option<Given>,
    unit: String,
    about: String,
    written: Option<Expr>,
    value: Option<Expr>,
    /// The value is given but wrong (already reported).
    value_failed: bool,
    /// `vary`, checked.
    vary: Option<Vary>,
    /// The name or unit is wrong (already reported).
    failed: bool,
}

/// What an expression may use, besides numbers, `pi` and parameters.
#[derive(Clone, Copy)]
struct Allow {
    /// Time, `t`.
    time: bool,
    /// The coordinate, with at most this many primes.
    coord: Option<u8>,
}

impl Allow {
    const CONSTANT: Allow = Allow {
        time: false,
        coord: None,
    };
    const SYSTEM: Allow = Allow {
        time: true,
        coord: Some(2),
    };
    const ENERGY: Allow = Allow {
        time: true,
        coord: Some(1),
    };
}

/// The names an expression of the system can use, and their dimensions.
struct Scope<'a> {
    params: &'a [ParamInfo],
    coord: Option<&'a str>,
    coord_dim: Option<Dimension>,
    /// The prescribed motions that checked, with their dimensions.
    prescribed: &'a [(String, Dimension)],
}

impl Scope<'_> {
    fn param(&self, name: &str) -> Option<&ParamInfo> {
        self.params.iter().find(|p| p.name == name)
    }

    fn prescribed(&self, name: &str) -> Option<&Dimension> {
        self.prescribed
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, d)| d)
    }

    /// The dimension of a symbol: parameters their unit's, `t` seconds, the coordinate with `p`
    /// primes its unit's over seconds^p. `None` when unknown (reported elsewhere).
    fn dim(&self, s: &Symbol) -> Option<Dimension> {
        if s.is_time() {
            return Some(seconds());
        }
        if Some(s.name()) == self.coord {
            let p = i64::from(s.primes());
            return self.coord_dim.as_ref().map(|d| d / &seconds().powi(p));
        }
        if let Some(d) = self.prescribed(s.name()) {
            return Some(d / &seconds().powi(i64::from(s.primes())));
        }
        if s.primes() == 0 {
            return self.param(s.name()).and_then(|p| p.dim.clone());
        }
        None
    }

    /// For a dimension error: the parameters of `parsed` declared in a unit other than SI, with
    /// what that unit measures (`` `m` is in `mm`, a length (m) ``), since a unit such as `mm`
    /// or `deg` on the wrong quantity shows up only where the parameter is used.
    fn scaled_units(&self, parsed: &Parsed) -> Option<String> {
        let notes: Vec<String> = parsed
            .distinct_symbols()
            .iter()
            .filter_map(|(s, _)| {
                let p = self.param(s.name()).filter(|_| s.primes() == 0)?;
                let u = p.parsed_unit.as_ref().filter(|u| !u.is_si())?;
                Some(format!(
                    "`{}` is in `{}`, {}",
                    p.name,
                    p.unit.trim(),
                    kind_of(&u.dimension)
                ))
            })
            .collect();
        let check = if notes.len() == 1 {
            "check its unit"
        } else {
            "check their units"
        };
        (!notes.is_empty()).then(|| format!("{}: {check}", notes.join("; ")))
    }

    /// The help for an unknown symbol: what the expression may use.
    fn known(&self, allow: Allow) -> String {
        let names: Vec<&str> = self.params.iter().map(|p| p.name.as_str()).collect();
        let mut help = if names.is_empty() {
            "there are no parameters".to_string()
        } else {
            format!("parameters are {}", names.join(", "))
        };
        if allow.time && !self.prescribed.is_empty() {
            let names: Vec<&str> = self.prescribed.iter().map(|(n, _)| n.as_str()).collect();
            help.push_str(&format!("; prescribed motions are {}", names.join(", ")));
        }
        if let (Some(coord), Some(primes)) = (self.coord, allow.coord) {
            help.push_str(&format!(
                "; the coordinate is {}",
                with_primes(coord, primes)
            ));
        }
        help
    }
}

// ----- the checker ------------------------------------------------------------------------------

struct Checker<'a> {
    source: &'a str,
    errors: Vec<ModelError>,
}

impl Checker<'_> {
    fn push(&mut self, e: ModelError) {
        self.errors.push(e);
    }

    fn parse_error(&mut self, e: ParseError, loc: Loc) {
        self.push(ModelError {
            message: e.message,
            span: Some(loc.map(e.span)),
            label: Some(e.label),
            help: e.help,
        });
    }

    /// Parses an expression at `loc`, reporting syntax and translation errors and the limits
    /// [`MAX_EXPRESSION_TERMS`] and [`MAX_EXPANDED_TERMS`]. `None` for a syntax error or too
    /// many terms; a translation error or too large an expansion leaves `expr` empty but keeps
    /// the symbols.
    fn parse(&mut self, text: &str, loc: Loc) -> Option<Parsed> {
        let ast = match parse::parse_ast(text) {
            Ok(ast) => ast,
            Err(e) => {
                self.parse_error(e, loc);
                return None;
            }
        };
        let (count, beyond) = written_terms(&ast);
        if let Some(span) = beyond {
            let message = format!(
                "the expression has {count} terms; an expression may have at most \
                 {MAX_EXPRESSION_TERMS}"
            );
            let label = format!("term {} starts here", MAX_EXPRESSION_TERMS + 1);
            let help = "split it into several terms of the system, or collect like terms by hand";
            self.parse_error(ParseError::new(message, span, label).with_help(help), loc);
            return None;
        }
        let expr = match parse::translate(&ast) {
            Ok(e) => Some(e),
            Err(e) => {
                self.parse_error(e, loc);
                None
            }
        };
        let expr = match expr {
            Some(e) if e.combined_terms_bound() > MAX_EXPANDED_TERMS => {
                let (part, bound) = too_large_part(&ast, e.combined_terms_bound());
                let message = format!(
                    "the expression is too large to multiply out or bring over one denominator: up to {} terms (at most \
                     {MAX_EXPANDED_TERMS})",
                    count_text(e.combined_terms_bound())
                );
                let label = format!("gives up to {} terms", count_text(bound));
                let help = "lower the power, take fewer terms into the sum it raises, or use fewer distinct denominators";
                let error = ParseError::new(message, part.span, label).with_help(help);
                self.parse_error(error, loc);
                None
            }
            other => other,
        };
        let symbols = parse::symbols(&ast)
            .into_iter()
            .map(|(s, span)| (s, loc.map(span)))
            .collect();
        Some(Parsed {
            ast,
            text: text.to_string(),
            expr,
            symbols,
            loc,
        })
    }

    /// Checks a list of terms or generalised forces against [`MAX_SYSTEM_TERMS`]; false (after
    /// reporting it at the first one too many) if it is longer.
    fn system_terms(&mut self, list: &[Spanned<RawTerm>], table: &str, what: &str) -> bool {
        let Some(first_extra) = list.get(MAX_SYSTEM_TERMS) else {
            return true;
        };
        self.push(
            ModelError::at(
                span_of(first_extra),
                format!(
                    "{table} lists {} {what}; at most {MAX_SYSTEM_TERMS} are allowed",
                    list.len()
                ),
                format!("entry {} of the list", MAX_SYSTEM_TERMS + 1),
            )
            .with_help("collect the terms into fewer entries, e.g. one per physical effect"),
        );
        false
    }

    /// Parses a string value as an expression.
    fn parse_string(&mut self, value: &Spanned<String>) -> Option<Parsed> {
        let loc = Loc::string(self.source, span_of(value), value.get_ref());
        self.parse(value.get_ref(), loc)
    }

    /// Parses a value written as a string expression or a TOML number.
    fn parse_text(&mut self, value: &Spanned<Text>, what: &str) -> Option<Parsed> {
        let span = span_of(value);
        match value.get_ref() {
            Text::Expr(s) => {
                let loc = Loc::string(self.source, span, s);
                self.parse(s, loc)
            }
            Text::Number(s) => self.parse(s, Loc::number(span)),
            Text::NotFinite(v) => {
                self.push(ModelError::at(
                    span,
                    format!("{what} must be a finite number, found {v}"),
                    "not a finite number",
                ));
                None
            }
        }
    }

    /// Checks every symbol of `parsed` against `allow`; true if all are allowed.
    fn symbols(&mut self, parsed: &Parsed, scope: &Scope, allow: Allow, what: &str) -> bool {
        let mut ok = true;
        for (sym, span) in parsed.distinct_symbols() {
            let name = sym.name();
            if translation_reports(&sym) {
                ok = false;
                continue;
            }
            let is_coord = Some(name) == scope.coord;
            let is_param = !is_coord && scope.param(name).is_some();
            let is_prescribed = !is_coord && !is_param && scope.prescribed(name).is_some();
            let problem: Option<(String, String, String)> = if is_coord
                && allow.time
                && allow.coord.is_none()
            {
                Some((
                    format!("{what} may not depend on the coordinate `{sym}`"),
                    "the coordinate".to_string(),
                    "a prescribed motion is a known function of t: use t, numbers, pi and parameters"
                        .to_string(),
                ))
            } else if is_prescribed {
                if !allow.time {
                    Some((
                        format!("{what} may not use the prescribed motion `{sym}`"),
                        "a motion of time, in a constant".to_string(),
                        "it is a constant: use numbers, pi and parameters".to_string(),
                    ))
                } else if sym.primes() > 2 {
                    Some((
                        format!("`{sym}`: derivatives of `{name}` beyond the second cannot appear"),
                        format!("a derivative of order {}", sym.primes()),
                        format!("the prescribed motion is {}", with_primes(name, 2)),
                    ))
                } else {
                    None
                }
            } else if is_coord {
                match allow.coord {
                    None => Some((
                        format!("{what} may not depend on the coordinate `{sym}`"),
                        "the coordinate, in a constant".to_string(),
                        "it is a constant: use numbers, pi and parameters".to_string(),
                    )),
                    Some(max) if sym.primes() > max && max < 2 => Some((
                        format!("{what} may not use `{sym}`"),
                        format!("`{sym}` in an energy"),
                        format!("energies depend on {} only", with_primes(name, max)),
                    )),
                    Some(max) if sym.primes() > max => Some((
                        format!("`{sym}`: derivatives of `{name}` beyond the second cannot appear"),
                        format!("a derivative of order {}", sym.primes()),
                        format!("the coordinate is {}", with_primes(name, max)),
                    )),
                    Some(_) => None,
                }
            } else if is_param || name == "t" {
                if sym.primes() > 0 {
                    let help = match scope.coord {
                        Some(c) => {
                            format!("only the coordinate has derivatives: {}", with_primes(c, 2))
                        }
                        None => "only the coordinate has derivatives".to_string(),
                    };
                    let label = if sym.is_time() || name == "t" {
                        "time with primes"
                    } else {
                        "a parameter with primes"
                    };
                    Some((
                        format!("`{sym}`: `{name}` has no derivatives"),
                        label.to_string(),
                        help,
                    ))
                } else if sym.is_time() && !allow.time {
                    Some((
                        format!("{what} may not depend on time `t`"),
                        "time, in a constant".to_string(),
                        "it is a constant: use numbers, pi and parameters".to_string(),
                    ))
                } else {
                    None
                }
            } else if scope.coord.is_none() {
                // Without a coordinate (already reported) any unknown name might be it.
                ok = false;
                None
            } else {
                let mut help = scope.known(allow);
                let candidates = scope.params.iter().map(|p| p.name.as_str());
                if let Some(best) = closest(name, candidates.chain(scope.coord)) {
                    help = format!("did you mean `{best}`? {help}");
                }
                Some((
                    format!("unknown symbol `{sym}`"),
                    "unknown symbol".to_string(),
                    help,
                ))
            };
            if let Some((message, label, help)) = problem {
                self.push(ModelError::at(span, message, label).with_help(help));
                ok = false;
            }
        }
        ok
    }

    /// The dimension of `expr`, or `None` after reporting a dimension error at `span` (or when a
    /// symbol's dimension is unknown because of an error reported elsewhere).
    fn infer(&mut self, expr: &Expr, scope: &Scope, span: Span, what: &str) -> Option<Dimension> {
        match units::infer(expr, &|s: &Symbol| scope.dim(s)) {
            Ok(d) => Some(d),
            Err(DimError::UnknownSymbol(_)) => None,
            Err(e) => {
                let mut error = ModelError::at(span, format!("in {what}: {e}"), dim_label(&e));
                if matches!(e, DimError::FuncArg { .. }) {
                    error = error.with_help(
                        "the argument must be dimensionless: a frequency parameter in rad/s times t (`omega*t`), \
                         or a plain number times t, read as rad/s (`cos(3*t)` is 3 rad/s)",
                    );
                }
                self.push(error);
                None
            }
        }
    }

    /// Parses and checks a system expression: its symbols, then its dimension against
    /// `expected` (a zero expression fits every dimension). Returns the expression if it parsed
    /// and names only allowed symbols, with the dimension check reported separately.
    fn system_expr(
        &mut self,
        value: &Spanned<String>,
        scope: &Scope,
        allow: Allow,
        what: &str,
        expected: Option<&Dimension>,
    ) -> Option<(Expr, Span)> {
        let parsed = self.parse_string(value)?;
        let symbols_ok = self.symbols(&parsed, scope, allow, what);
        let expr = parsed.expr.clone()?;
        if !symbols_ok {
            return None;
        }
        let span = parsed.loc.whole();
        if let Some(expected) = expected {
            if let Some(found) = self.infer(&expr, scope, span, what) {
                if found != *expected && !expr.is_zero() {
                    let mut error = ModelError::at(
                        span,
                        format!("{what} is {}, expected {}", show(&found), show(expected)),
                        format!("{} here, {} expected", show(&found), show(expected)),
                    );
                    if let Some(note) = scope.scaled_units(&parsed) {
                        error = error.with_help(note);
                    } else if let (Some(coord), Some(cd)) = (scope.coord, &scope.coord_dim) {
                        if !cd.is_dimensionless() && &found * cd == *expected {
                            // `k` is N/m, so the term `-k` is N/m where N is needed: …
                            let why = match parsed.distinct_symbols().as_slice() {
                                [(s, _)] if scope.dim(s).as_ref() == Some(&found) => {
                                    format!("`{s}` is {}, so ", show(&found))
                                }
                                _ => String::new(),
                            };
                            let noun = if what.starts_with("the term") {
                                "the term "
                            } else {
                                ""
                            };
                            error = error.with_help(format!(
                                "{why}{noun}`{}` is {} where {} is needed: did you mean `{}*{coord}`?",
                                parsed.text.trim(),
                                show(&found),
                                show(expected),
                                parsed.factor_text()
                            ));
                        }
                    }
                    self.push(error);
                }
            }
        }
        Some((expr, span))
    }

    // ----- the file ---------------------------------------------------------------------------

    fn file(&mut self, file: &str, raw: RawFile) -> Option<Model> {
        let name = self.name(raw.name.as_ref());
        let title = self.title(raw.title.as_ref());
        let duration = self.duration(raw.duration.as_ref());
        let approximation = self.approximation(raw.approximation.as_ref());
        let sketch = self.sketch(raw.sketch.as_ref());

        let mut entries: Vec<(Spanned<String>, Spanned<RawParameter>)> =
            raw.parameters.unwrap_or_default().into_iter().collect();
        entries.sort_by_key(|(k, _)| k.span().start);
        let mut params: Vec<ParamInfo> = entries
            .iter()
            .map(|(key, value)| self.parameter_head(key, value))
            .collect();

        // The coordinate, checked against the parameter names.
        let (coord_symbol, coord_unit, coord_dim, motion) = match &raw.coordinate {
            Some(c) => self.coordinate(c, &params),
            None => {
                self.push(ModelError::nowhere("missing table [coordinate]").with_help(
                    "add [coordinate] with symbol = \"x\", unit = \"m\" \
                         and motion = \"translation\"",
                ));
                (None, None, None, None)
            }
        };

        for (i, (_, value)) in entries.iter().enumerate() {
            self.parameter_value(i, value, &mut params, coord_symbol.as_deref());
        }
        for (i, (_, value)) in entries.iter().enumerate() {
            if let Some(vary) = &value.get_ref().vary {
                params[i].vary = self.vary(i, vary, &params);
            }
        }
        let exercise = match (&raw.exercise, duration) {
            (Some(e), Some(duration)) => self.exercise(e, duration),
            _ => None,
        };

        let base = Scope {
            params: &params,
            coord: coord_symbol.as_deref(),
            coord_dim: coord_dim.clone(),
            prescribed: &[],
        };
        let (prescribed, prescribed_dims) = self.prescribed(raw.prescribed, &base);
        let scope = Scope {
            prescribed: &prescribed_dims,
            ..base
        };

        let (position, velocity) = match &raw.initial {
            Some(initial) => {
                let v = initial.get_ref();
                let position_dim = scope.coord_dim.clone();
                let velocity_dim = position_dim.as_ref().map(|d| d / &seconds());
                let table = span_of(initial);
                (
                    self.initial(v.position.as_ref(), "position", table, &scope, position_dim),
                    self.initial(v.velocity.as_ref(), "velocity", table, &scope, velocity_dim),
                )
            }
            None => {
                self.push(
                    ModelError::nowhere("missing table [initial]")
                        .with_help("add [initial] with position = \"0.01\" and velocity = \"0\""),
                );
                (None, None)
            }
        };

        let system = match (&raw.balance, &raw.energy) {
            (Some(b), None) => self.balance(b, &scope, motion),
            (None, Some(e)) => self.energy(e, &scope),
            (None, None) => {
                self.push(
                    ModelError::nowhere("missing table [balance] or [energy]").with_help(
                        "give the sum of forces or moments in [balance], \
                         or the energies in [energy]",
                    ),
                );
                None
            }
            (Some(b), Some(e)) => {
                let later = span_of(b).start.max(span_of(e).start);
                let at = if later == span_of(b).start {
                    span_of(b)
                } else {
                    span_of(e)
                };
                self.push(
                    ModelError::at(
                        at,
                        "both [balance] and [energy] are given",
                        "a second way to state the system",
                    )
                    .with_help("keep one: [balance] (Newton or Euler) or [energy] (Lagrange)"),
                );
                // Check both anyway, so that their own errors are reported too.
                let _ = self.balance(b, &scope, motion);
                let _ = self.energy(e, &scope);
                None
            }
        };

        let drive = self.drive_of(raw.drive.as_ref(), &scope, motion, system.as_ref());

        let parameters = params
            .into_iter()
            .map(|p| {
                let dimension = p.dim?;
                (!p.failed && !p.value_failed).then_some(Parameter {
                    name: p.name,
                    written: p.written,
                    value: p.value,
                    unit: p.unit,
                    dimension,
                    about: p.about,
                    given: p.given,
                    vary: p.vary,
                })
            })
            .collect::<Option<Vec<_>>>()?;
        let written_order = written_order(self.source, system.as_ref()?, &parameters);
        let coordinate = Coordinate {
            symbol: coord_symbol?,
            unit: coord_unit?,
            dimension: coord_dim?,
            motion: motion?,
        };
        Some(Model {
            file: file.to_string(),
            name: name?,
            title: title?,
            duration: duration?,
            approximation: approximation?,
            sketch: sketch?,
            coordinate,
            parameters,
            initial_position_given: position.as_ref()?.1.clone(),
            initial_velocity_given: velocity.as_ref()?.1.clone(),
            initial_position: position?.0,
            initial_velocity: velocity?.0,
            rates: plain_rates(system.as_ref()?, &prescribed),
            written_order,
            prescribed,
            drive: drive?,
            system: system?,
            exercise,
        })
    }

    /// `[prescribed]`: each motion's name (an identifier not used by a parameter, the
    /// coordinate or `t`), its unit, and its expression in `t`, numbers, `pi` and parameters,
    /// whose dimension must be the unit's. The motions that check, in file order, and the
    /// name and dimension of every motion with a valid name and unit (so that the terms that
    /// use a motion whose expression is wrong are not reported too).
    fn prescribed(
        &mut self,
        raw: Option<IndexMap<Spanned<String>, Spanned<RawPrescribed>>>,
        scope: &Scope,
    ) -> (Vec<Prescribed>, Vec<(String, Dimension)>) {
        let mut known = Vec::new();
        let mut entries: Vec<(Spanned<String>, Spanned<RawPrescribed>)> =
            raw.unwrap_or_default().into_iter().collect();
        entries.sort_by_key(|(k, _)| k.span().start);
        let mut out = Vec::new();
        for (key, value) in &entries {
            let name = key.get_ref().clone();
            let clash = if let Some(why) = reserved(&name) {
                Some(why)
            } else if scope.param(&name).is_some() {
                Some(format!("`{name}` is already a parameter"))
            } else if Some(name.as_str()) == scope.coord {
                Some(format!("`{name}` is the coordinate"))
            } else {
                None
            };
            if let Some(why) = clash {
                self.push(
                    ModelError::at(
                        span_of(key),
                        format!("invalid name of a prescribed motion: {why}"),
                        "not a name for a prescribed motion",
                    )
                    .with_help("name the motion with a new identifier, such as y or y_base"),
                );
                continue;
            }
            let p = value.get_ref();
            let what = format!("the prescribed motion `{name}`");
            let (Some(expr_text), Some(unit)) = (&p.expr, &p.unit) else {
                self.push(
                    ModelError::at(
                        span_of(value),
                        format!("{what} needs `expr` and `unit`"),
                        "`expr` or `unit` missing in this table",
                    )
                    .with_help("write it as { expr = \"Y*sin(omega*t)\", unit = \"m\" }"),
                );
                continue;
            };
            let Some(dimension) = self.si_unit(
                unit,
                &what,
                "write the parameters its expression uses in any unit",
            ) else {
                continue;
            };
            known.push((name.clone(), dimension.clone()));
            let allow = Allow {
                time: true,
                coord: None,
            };
            let Some((expr, _)) =
                self.system_expr(expr_text, scope, allow, &what, Some(&dimension))
            else {
                continue;
            };
            out.push(Prescribed {
                name,
                expr,
                unit: unit.get_ref().clone(),
                dimension,
                about: p.about.clone().unwrap_or_default(),
            });
        }
        (out, known)
    }

    fn name(&mut self, name: Option<&Spanned<String>>) -> Option<String> {
        let Some(name) = name else {
            self.push(
                ModelError::nowhere("missing key `name`")
                    .with_help("add name = \"spring_mass\" at the top, before the first [table]"),
            );
            return None;
        };
        let text = name.get_ref();
        if is_valid_name(text) {
            return Some(text.clone());
        }
        let help = match suggest_name(text) {
            Some(s) => format!("use lower-case letters, digits and `_`, e.g. name = \"{s}\""),
            None => {
                "use lower-case letters, digits and `_`, e.g. name = \"spring_mass\"".to_string()
            }
        };
        self.push(
            ModelError::at(
                span_of(name),
                format!(
                    "invalid name `{text}`: it names the output folder, \
                     so it must match [a-z][a-z0-9_]*"
                ),
                "not a folder name",
            )
            .with_help(help),
        );
        None
    }

    fn title(&mut self, title: Option<&Spanned<String>>) -> Option<String> {
        let Some(title) = title else {
            self.push(ModelError::nowhere("missing key `title`").with_help(
                "add title = \"Spring-mass oscillator\" at the top, before the first [table]",
            ));
            return None;
        };
        if title.get_ref().trim().is_empty() {
            self.push(ModelError::at(
                span_of(title),
                "the title is empty",
                "an empty title",
            ));
            return None;
        }
        Some(title.get_ref().clone())
    }

    fn duration(&mut self, duration: Option<&Spanned<f64>>) -> Option<f64> {
        let Some(d) = duration else {
            return Some(DEFAULT_DURATION);
        };
        let v = *d.get_ref();
        if v.is_finite() && v > 0.0 {
            return Some(v);
        }
        self.push(
            ModelError::at(
                span_of(d),
                format!("the duration must be a positive number of seconds, found {v}"),
                "not a positive number",
            )
            .with_help("e.g. duration = 10.0"),
        );
        None
    }

    fn approximation(&mut self, a: Option<&Spanned<String>>) -> Option<Approximation> {
        let Some(a) = a else {
            return Some(Approximation::None);
        };
        match a.get_ref().as_str() {
            "none" => Some(Approximation::None),
            "small-angle" => Some(Approximation::SmallAngle),
            other => {
                self.push(
                    ModelError::at(
                        span_of(a),
                        format!("unknown approximation `{other}`"),
                        "unknown approximation",
                    )
                    .with_help("approximation is \"none\" or \"small-angle\""),
                );
                None
            }
        }
    }

    /// The `sketch` key: `None` when it is wrong, `Some(None)` when absent.
    fn sketch(&mut self, s: Option<&Spanned<String>>) -> Option<Option<SystemKind>> {
        let Some(s) = s else {
            return Some(None);
        };
        if let Some(kind) = SystemKind::from_name(s.get_ref()) {
            return Some(Some(kind));
        }
        let names: Vec<String> = SystemKind::NAMES
            .iter()
            .map(|(n, _)| format!("\"{n}\""))
            .collect();
        self.push(
            ModelError::at(
                span_of(s),
                format!("unknown sketch `{}`", s.get_ref()),
                "unknown sketch",
            )
            .with_help(
                match closest(s.get_ref(), SystemKind::NAMES.iter().map(|(n, _)| *n)) {
                    Some(best) => format!(
                        "did you mean \"{best}\"? sketch is one of {}",
                        names.join(", ")
                    ),
                    None => format!("sketch is one of {}", names.join(", ")),
                },
            ),
        );
        None
    }

    /// A parameter's name and unit (its value comes later, once all names are known).
    fn parameter_head(&mut self, key: &Spanned<String>, raw: &Spanned<RawParameter>) -> ParamInfo {
        let name = key.get_ref().clone();
        let mut failed = false;
        if let Some(why) = reserved(&name) {
            self.push(
                ModelError::at(
                    span_of(key),
                    format!("invalid parameter name: {why}"),
                    "not a parameter name",
                )
                .with_help("parameter names are identifiers such as k, m, F0, omega_1"),
            );
            failed = true;
        }
        let p = raw.get_ref();
        let (unit, parsed_unit) = match &p.unit {
            Some(unit) => (unit.get_ref().clone(), self.unit(unit)),
            None => {
                self.push(
                    ModelError::at(
                        span_of(raw),
                        format!("parameter `{name}` has no unit"),
                        "no `unit` in this table",
                    )
                    .with_help(
                        "add unit = \"...\", e.g. unit = \"N/m\"; \
                             write unit = \"1\" for a pure number",
                    ),
                );
                (String::new(), None)
            }
        };
        ParamInfo {
            name,
            dim: parsed_unit.as_ref().map(|u| u.dimension.clone()),
            parsed_unit,
            given: None,
            unit,
            about: p.about.clone().unwrap_or_default(),
            written: None,
            value: None,
            value_failed: false,
            vary: None,
            failed,
        }
    }

    /// Parses a unit string, reporting an error inside it.
    fn unit(&mut self, unit: &Spanned<String>) -> Option<Unit> {
        let loc = Loc::string(self.source, span_of(unit), unit.get_ref());
        match Unit::parse(unit.get_ref()) {
            Ok(u) => Some(u),
            Err(e) => {
                let span = loc.map(Span::new(e.span.0, e.span.1));
                let help = e.help.unwrap_or_else(|| {
                    "write units such as N/m, kg*m^2 or m/s^2, and 1 for a pure number".to_string()
                });
                self.push(
                    ModelError::at(span, format!("invalid unit: {}", e.message), e.label)
                        .with_help(help),
                );
                None
            }
        }
    }

    /// Parses a unit string that must be SI (the coordinate's, a prescribed motion's): a scaled
    /// or non-SI unit is refused, since those quantities are computed in SI. `what` names the
    /// quantity, `help` says what to write instead.
    fn si_unit(&mut self, unit: &Spanned<String>, what: &str, help: &str) -> Option<Dimension> {
        let u = self.unit(unit)?;
        if u.is_si() {
            return Some(u.dimension);
        }
        let written = unit.get_ref().trim();
        self.push(
            ModelError::at(
                span_of(unit),
                format!(
                    "{what} is computed in SI units, so its unit cannot be `{written}` \
                     (1 {written} = {} {})",
                    crate::print::text(&u.scale),
                    u.si
                ),
                format!("not an SI unit: use `{}`", u.si),
            )
            .with_help(format!("write unit = \"{}\"; {help}", u.si)),
        );
        None
    }

    /// The value of parameter `i`: numbers, pi and earlier parameters that have values.
    fn parameter_value(
        &mut self,
        i: usize,
        raw: &Spanned<RawParameter>,
        params: &mut [ParamInfo],
        coord: Option<&str>,
    ) {
        let Some(value) = &raw.get_ref().value else {
            return;
        };
        let (earlier, rest) = params.split_at_mut(i);
        let Some((me, later)) = rest.split_first_mut() else {
            return;
        };
        let name = me.name.clone();
        let Some(parsed) = self.parse_text(value, &format!("the value of `{name}`")) else {
            me.value_failed = true;
            return;
        };
        me.written = parsed.expr.clone();
        let constant = "a value may use numbers, pi and the parameters above it".to_string();
        let mut ok = parsed.expr.is_some();
        for (sym, span) in parsed.distinct_symbols() {
            let other = sym.name();
            if translation_reports(&sym) {
                ok = false;
                continue;
            }
            let problem = if let Some(p) = earlier.iter().find(|p| p.name == other) {
                if sym.primes() > 0 {
                    Some((
                        format!("`{sym}`: parameters have no derivatives"),
                        "a parameter with primes".to_string(),
                        constant.clone(),
                    ))
                } else if p.value_failed || p.failed {
                    ok = false;
                    None
                } else if p.value.is_none() {
                    Some((
                        format!("parameter `{name}` uses `{other}`, which has no value"),
                        format!("`{other}` has no value"),
                        format!("give `{other}` a value, or leave `{name}` without one"),
                    ))
                } else {
                    None
                }
            } else if other == name && sym.primes() == 0 {
                Some((
                    format!("parameter `{name}` uses itself"),
                    format!("`{name}` in its own value"),
                    constant.clone(),
                ))
            } else if later.iter().any(|p| p.name == other) && sym.primes() == 0 {
                Some((
                    format!("parameter `{name}` uses `{other}`, which is defined after it"),
                    format!("`{other}` is defined further down"),
                    format!("{constant}; move `{other}` above `{name}`"),
                ))
            } else if sym.is_time() {
                Some((
                    format!("parameter `{name}` uses time `t`"),
                    "time, in a constant".to_string(),
                    constant.clone(),
                ))
            } else if Some(other) == coord {
                Some((
                    format!("parameter `{name}` uses the coordinate `{sym}`"),
                    "the coordinate, in a constant".to_string(),
                    constant.clone(),
                ))
            } else {
                let names: Vec<&str> = earlier.iter().map(|p| p.name.as_str()).collect();
                let mut help = if names.is_empty() {
                    format!("{constant}, and there are none above `{name}`")
                } else {
                    format!("{constant}: {}", names.join(", "))
                };
                if let Some(best) = closest(other, names.iter().copied()) {
                    help = format!("did you mean `{best}`? {help}");
                }
                Some((
                    format!("unknown symbol `{sym}` in the value of `{name}`"),
                    "unknown symbol".to_string(),
                    help,
                ))
            };
            if let Some((message, label, help)) = problem {
                self.push(ModelError::at(span, message, label).with_help(help));
                ok = false;
            }
        }
        let Some(expr) = parsed.expr.as_ref().filter(|_| ok) else {
            me.value_failed = true;
            return;
        };
        let whole = parsed.loc.whole();
        let values: BTreeMap<Symbol, Expr> = earlier
            .iter()
            .filter_map(|p| p.value.clone().map(|v| (Symbol::new(&p.name), v)))
            .collect();
        let exact = expr.subs(&values);
        let numeric = if exact.is_undefined() {
            Err(EvalError::DivisionByZero)
        } else {
            exact.eval_f64(&BTreeMap::new()).map(|_| ())
        };
        match numeric {
            Ok(()) => {}
            Err(EvalError::DivisionByZero) => {
                let mut error = ModelError::at(
                    whole,
                    format!("division by zero in the value of `{name}`"),
                    "a divisor here is zero",
                );
                if expr.has_symbols() {
                    error =
                        error.with_help("the values of the parameters it uses make a divisor zero");
                }
                self.push(error);
                me.value_failed = true;
                return;
            }
            Err(_) => {
                self.push(ModelError::at(
                    whole,
                    format!("the value of `{name}` is not a finite real number"),
                    "not a finite real number",
                ));
                me.value_failed = true;
                return;
            }
        }
        // A value of pure numbers fits any unit; one using parameters must match the unit.
        if expr.has_symbols() {
            if let Some(declared) = me.dim.clone() {
                let scope = Scope {
                    params: earlier,
                    coord: None,
                    coord_dim: None,
                    prescribed: &[],
                };
                let what = format!("the value of `{name}`");
                match units::infer(expr, &|s: &Symbol| scope.dim(s)) {
                    Ok(found) if found != declared => {
                        let unit = if me.unit == declared.to_string() {
                            format!("`{}`", me.unit)
                        } else {
                            format!("`{}` ({})", me.unit, show(&declared))
                        };
                        self.push(
                            ModelError::at(
                                whole,
                                format!("{what} is {}, but its unit is {unit}", show(&found)),
                                format!("{} here, {} declared", show(&found), show(&declared)),
                            )
                            .with_help(
                                match scope.scaled_units(&parsed) {
                                    Some(note) => format!("{note}, or the unit of `{name}`"),
                                    None => "check the unit, or the parameters the value uses"
                                        .to_string(),
                                },
                            ),
                        );
                        me.value_failed = true;
                        return;
                    }
                    Ok(_) | Err(DimError::UnknownSymbol(_)) => {}
                    Err(e) => {
                        self.push(ModelError::at(
                            whole,
                            format!("in {what}: {e}"),
                            dim_label(&e),
                        ));
                        me.value_failed = true;
                        return;
                    }
                }
            }
        }
        // A number is in the parameter's unit; a value using parameters is a quantity
        // already (the parameters are SI values), so only its dimension met the unit's.
        let exact = match &me.parsed_unit {
            Some(u) if !u.is_si() && !expr.has_symbols() => Expr::mul([exact, u.scale.clone()]),
            _ => exact,
        };
        me.given = me
            .parsed_unit
            .as_ref()
            .and_then(|u| Given::of(&exact, &me.unit, u));
        me.value = Some(exact);
    }

    // ----- `vary` and `[exercise]` (for `harmonic variants`) ------------------------------------

    /// The `vary` of parameter `i`: a list of distinct values (numbers, pi and the parameters
    /// above it, of the parameter's dimension) or a range of exact numbers with
    /// `min <= max` and `step > 0`.
    fn vary(&mut self, i: usize, vary: &Spanned<RawVary>, params: &[ParamInfo]) -> Option<Vary> {
        let me = &params[i];
        let name = me.name.clone();
        let span = span_of(vary);
        match vary.get_ref() {
            RawVary::List(values) => {
                if values.is_empty() {
                    self.push(
                        ModelError::at(
                            span,
                            format!("`vary` of `{name}` lists no values"),
                            "an empty list",
                        )
                        .with_help("list two or more values, e.g. vary = [\"800\", \"1000\"]"),
                    );
                    return None;
                }
                let mut out: Vec<(Expr, Span)> = Vec::new();
                let mut ok = true;
                for value in values {
                    match self.vary_value(value, &params[..i], me) {
                        Some(e) => {
                            if out.iter().any(|(o, _)| *o == e) {
                                self.push(
                                    ModelError::at(
                                        span_of(value),
                                        format!("`vary` of `{name}` lists the same value twice"),
                                        "listed before",
                                    )
                                    .with_help("list each value once"),
                                );
                                ok = false;
                            } else {
                                out.push((e, span_of(value)));
                            }
                        }
                        None => ok = false,
                    }
                }
                ok.then_some(Vary {
                    span,
                    values: VaryValues::List(out),
                })
            }
            RawVary::Range(range) => {
                let (Some(min), Some(max), Some(step)) = (&range.min, &range.max, &range.step)
                else {
                    self.push(
                        ModelError::at(
                            span,
                            format!("the range of `{name}` needs `min`, `max` and `step`"),
                            "`min`, `max` or `step` missing",
                        )
                        .with_help(
                            "write it as { min = \"500\", max = \"2000\", step = \"100\" }, \
                             or list the values: [\"500\", \"1000\"]",
                        ),
                    );
                    return None;
                };
                let lo = self.range_bound(min, &name, "min");
                let hi = self.range_bound(max, &name, "max");
                let dx = self.range_bound(step, &name, "step");
                let (lo, hi, dx) = (lo?, hi?, dx?);
                let mut ok = true;
                if lo > hi {
                    self.push(
                        ModelError::at(
                            span_of(max),
                            format!("the range of `{name}` has its `min` above its `max`"),
                            format!("below min = {}", show_rational(&lo)),
                        )
                        .with_help("swap `min` and `max`"),
                    );
                    ok = false;
                }
                if dx <= Rational::from_integer(0.into()) {
                    self.push(
                        ModelError::at(
                            span_of(step),
                            format!("the step of the range of `{name}` is not positive"),
                            "zero or negative",
                        )
                        .with_help("give a positive step, e.g. step = \"100\""),
                    );
                    ok = false;
                }
                ok.then_some(Vary {
                    span,
                    values: VaryValues::Range {
                        min: lo,
                        max: hi,
                        step: dx,
                    },
                })
            }
        }
    }

    /// One listed value of a `vary`: numbers, pi and the parameters above; with parameters, of
    /// the parameter's dimension; without them, a finite real number.
    fn vary_value(
        &mut self,
        value: &Spanned<Text>,
        earlier: &[ParamInfo],
        me: &ParamInfo,
    ) -> Option<Expr> {
        let name = &me.name;
        let what = format!("a value in `vary` of `{name}`");
        let parsed = self.parse_text(value, &what)?;
        let mut ok = parsed.expr.is_some();
        for (sym, span) in parsed.distinct_symbols() {
            if translation_reports(&sym) {
                ok = false;
                continue;
            }
            let known = earlier
                .iter()
                .find(|p| p.name == sym.name() && sym.primes() == 0);
            match known {
                Some(p) if p.failed || p.value_failed || p.dim.is_none() => ok = false,
                Some(p) if p.value.is_some() || p.vary.is_some() => {}
                Some(p) => {
                    self.push(
                        ModelError::at(
                            span,
                            format!("{what} uses `{}`, which has no value", p.name),
                            format!("`{}` has no value", p.name),
                        )
                        .with_help(format!("give `{}` a value", p.name)),
                    );
                    ok = false;
                }
                None => {
                    let names: Vec<&str> = earlier.iter().map(|p| p.name.as_str()).collect();
                    let mut help =
                        "a value in `vary` may use numbers, pi and the parameters above it"
                            .to_string();
                    if let Some(best) = closest(sym.name(), names.iter().copied()) {
                        help = format!("did you mean `{best}`? {help}");
                    }
                    self.push(
                        ModelError::at(
                            span,
                            format!("unknown symbol `{sym}` in {what}"),
                            "not a parameter above this one",
                        )
                        .with_help(help),
                    );
                    ok = false;
                }
            }
        }
        let expr = parsed.expr.clone().filter(|_| ok)?;
        let whole = parsed.loc.whole();
        if !expr.has_symbols() {
            let finite = !expr.is_undefined()
                && expr
                    .eval_f64(&BTreeMap::new())
                    .is_ok_and(|v: f64| v.is_finite());
            if !finite {
                self.push(ModelError::at(
                    whole,
                    format!("{what} is not a finite real number"),
                    "not a finite real number",
                ));
                return None;
            }
            return Some(expr);
        }
        let declared = me.dim.clone()?;
        let scope = Scope {
            params: earlier,
            coord: None,
            coord_dim: None,
            prescribed: &[],
        };
        match units::infer(&expr, &|s: &Symbol| scope.dim(s)) {
            Ok(found) if found != declared => {
                let unit = if me.unit == declared.to_string() {
                    format!("`{}`", me.unit)
                } else {
                    format!("`{}` ({})", me.unit, show(&declared))
                };
                self.push(
                    ModelError::at(
                        whole,
                        format!(
                            "{what} is {}, but the unit of `{name}` is {unit}",
                            show(&found)
                        ),
                        format!("{} here, {} declared", show(&found), show(&declared)),
                    )
                    .with_help(format!(
                        "every value of `{name}` is in {unit}: check the parameters this value uses"
                    )),
                );
                None
            }
            Ok(_) => Some(expr),
            Err(e) => {
                self.push(ModelError::at(
                    whole,
                    format!("in {what}: {e}"),
                    dim_label(&e),
                ));
                None
            }
        }
    }

    /// `min`, `max` or `step` of a range: an exact number.
    fn range_bound(&mut self, value: &Spanned<Text>, name: &str, key: &str) -> Option<Rational> {
        let what = format!("`{key}` of the range of `{name}`");
        let parsed = self.parse_text(value, &what)?;
        let expr = parsed.expr.as_ref()?;
        match expr.as_num() {
            Some(q) => Some(q.clone()),
            None => {
                self.push(
                    ModelError::at(
                        parsed.loc.whole(),
                        format!("{what} is not a number"),
                        "not a plain number",
                    )
                    .with_help(
                        "a range is of plain numbers such as \"500\" or \"0.25\" in the \
                         parameter's unit; list values with pi or parameters instead: \
                         vary = [\"2*pi\", \"3*pi\"]",
                    ),
                );
                None
            }
        }
    }

    /// `[exercise]`: the asked quantities, the tolerance and the distance from resonance.
    fn exercise(&mut self, e: &Spanned<RawExercise>, duration: f64) -> Option<Exercise> {
        let raw = e.get_ref();
        let mut ok = true;
        let ask = match &raw.ask {
            None => None,
            Some(list) if list.get_ref().is_empty() => {
                self.push(
                    ModelError::at(span_of(list), "`ask` lists nothing", "an empty list")
                        .with_help(format!(
                            "ask for one or more of {}, or leave `ask` out for the defaults",
                            Quantity::NAMES.join(", ")
                        )),
                );
                ok = false;
                None
            }
            Some(list) => {
                let mut out: Vec<Ask> = Vec::new();
                for item in list.get_ref() {
                    let span = span_of(item);
                    match self.quantity(item, duration) {
                        Some(q) if out.iter().any(|a| a.quantity == q) => {
                            self.push(
                                ModelError::at(
                                    span,
                                    format!("`{}` is asked twice", q.name()),
                                    "asked before",
                                )
                                .with_help("ask for each quantity once"),
                            );
                            ok = false;
                        }
                        Some(quantity) => out.push(Ask { quantity, span }),
                        None => ok = false,
                    }
                }
                Some(out)
            }
        };
        let tolerance = match &raw.tolerance {
            None => Some(Rational::new(
                super::DEFAULT_TOLERANCE_PERCENT.into(),
                100.into(),
            )),
            Some(t) => self.percentage(t, "the tolerance", false),
        };
        let distance = match &raw.min_distance_from_resonance {
            None => Some(Rational::new(
                super::DEFAULT_MIN_DISTANCE_PERCENT.into(),
                100.into(),
            )),
            Some(t) => self.percentage(t, "the distance from resonance", true),
        };
        let (tolerance, distance) = (tolerance?, distance?);
        ok.then_some(Exercise {
            ask,
            tolerance,
            min_distance_from_resonance: distance,
            span: span_of(e),
        })
    }

    /// One name of `ask`.
    fn quantity(&mut self, item: &Spanned<String>, duration: f64) -> Option<Quantity> {
        let written: String = item
            .get_ref()
            .chars()
            .filter(|c| !c.is_whitespace())
            .collect();
        let span = span_of(item);
        let simple = match written.as_str() {
            "natural_frequency" => Some(Quantity::NaturalFrequency),
            "damping_ratio" => Some(Quantity::DampingRatio),
            "damped_frequency" => Some(Quantity::DampedFrequency),
            "amplitude" => Some(Quantity::Amplitude),
            "phase" => Some(Quantity::Phase),
            "peak" => Some(Quantity::Peak),
            _ => None,
        };
        if simple.is_some() {
            return simple;
        }
        let timed = ["position_at", "velocity_at"].into_iter().find_map(|f| {
            written
                .strip_prefix(f)
                .and_then(|r| r.strip_prefix('('))
                .and_then(|r| r.strip_suffix(')'))
                .map(|arg| (f, arg.to_string()))
        });
        let Some((function, arg)) = timed else {
            let head = written.split('(').next().unwrap_or("");
            let names = Quantity::NAMES.map(|n| n.trim_end_matches("(T)"));
            let mut help = format!("the names are {}", Quantity::NAMES.join(", "));
            if let Some(best) = closest(head, names.iter().copied()) {
                let best = Quantity::NAMES
                    .iter()
                    .find(|n| n.trim_end_matches("(T)") == best)
                    .copied()
                    .unwrap_or(best);
                help = format!("did you mean `{best}`? {help}");
            }
            self.push(
                ModelError::at(
                    span,
                    format!("unknown quantity `{}` in `ask`", item.get_ref()),
                    "not a quantity harmonic can ask",
                )
                .with_help(help),
            );
            return None;
        };
        let t = crate::parse::parse_expr(&arg)
            .ok()
            .and_then(|e| e.as_num().cloned())
            .filter(|t| *t >= Rational::from_integer(0.into()));
        let Some(t) = t else {
            self.push(
                ModelError::at(
                    span,
                    format!("`{function}` needs a time in seconds, found `{arg}`"),
                    "not a time",
                )
                .with_help(format!(
                    "write a number of seconds from 0 to the duration, e.g. {function}(0.5)"
                )),
            );
            return None;
        };
        let seconds = crate::expr::Expr::num(t.clone())
            .eval_f64(&BTreeMap::new())
            .unwrap_or(f64::INFINITY);
        if seconds > duration {
            self.push(
                ModelError::at(
                    span,
                    format!(
                        "`{written}` is after the end of the duration ({duration} s), which the verification covers"
                    ),
                    "after the duration",
                )
                .with_help("ask for a time within the duration, or raise `duration`"),
            );
            return None;
        }
        Some(if function == "position_at" {
            Quantity::PositionAt { t, text: arg }
        } else {
            Quantity::VelocityAt { t, text: arg }
        })
    }

    /// A percentage (`"1%"`, `"0.5 %"`), or `"0"` where `zero` allows it, as a fraction.
    fn percentage(&mut self, value: &Spanned<Text>, what: &str, zero: bool) -> Option<Rational> {
        let parsed = match value.get_ref() {
            Text::Expr(s) if zero && s.trim() == "0" => Some(Rational::from_integer(0.into())),
            Text::Expr(s) => s
                .trim()
                .strip_suffix('%')
                .and_then(|n| crate::parse::parse_expr(n.trim()).ok())
                .and_then(|e| e.as_num().cloned())
                .map(|q| q / Rational::from_integer(100.into())),
            _ => None,
        };
        let zero_q = Rational::from_integer(0.into());
        match parsed {
            Some(q) if q > zero_q || (zero && q == zero_q) => Some(q),
            _ => {
                let example = if zero {
                    "\"10%\", or \"0\" to allow resonance"
                } else {
                    "\"1%\""
                };
                let found = match value.get_ref() {
                    Text::Expr(s) => format!("\"{s}\""),
                    Text::Number(s) => s.clone(),
                    Text::NotFinite(v) => v.to_string(),
                };
                self.push(
                    ModelError::at(
                        span_of(value),
                        format!(
                            "{what} is not a {}percentage: {found}",
                            if zero { "" } else { "positive " }
                        ),
                        "not a percentage",
                    )
                    .with_help(format!(
                        "write it as a percentage in quotes, e.g. {example}"
                    )),
                );
                None
            }
        }
    }

    /// `[coordinate]`: symbol, unit (and its dimension) and motion.
    fn coordinate(
        &mut self,
        c: &Spanned<super::raw::RawCoordinate>,
        params: &[ParamInfo],
    ) -> (
        Option<String>,
        Option<String>,
        Option<Dimension>,
        Option<Motion>,
    ) {
        let table = span_of(c);
        let raw = c.get_ref();
        let missing = |key: &str, example: &str| {
            ModelError::at(
                table,
                format!("[coordinate] has no `{key}`"),
                format!("no `{key}` in this table"),
            )
            .with_help(format!("add {key} = {example}"))
        };

        let symbol = match &raw.symbol {
            None => {
                self.push(missing("symbol", "\"x\""));
                None
            }
            Some(s) => {
                let text = s.get_ref();
                if let Some(why) = reserved(text) {
                    self.push(
                        ModelError::at(
                            span_of(s),
                            format!("invalid coordinate: {why}"),
                            "not a coordinate name",
                        )
                        .with_help("the coordinate is a symbol such as x or theta"),
                    );
                } else if params.iter().any(|p| &p.name == text) {
                    self.push(
                        ModelError::at(
                            span_of(s),
                            format!("the coordinate `{text}` has the name of a parameter"),
                            "already a parameter",
                        )
                        .with_help("rename the coordinate or the parameter"),
                    );
                }
                // Kept even when invalid, so that its uses are not reported as unknown.
                Some(text.clone())
            }
        };

        let motion = match &raw.motion {
            None => {
                self.push(missing("motion", "\"translation\" or \"rotation\""));
                None
            }
            Some(m) => match m.get_ref().as_str() {
                "translation" => Some(Motion::Translation),
                "rotation" => Some(Motion::Rotation),
                other => {
                    self.push(
                        ModelError::at(
                            span_of(m),
                            format!("unknown motion `{other}`"),
                            "unknown motion",
                        )
                        .with_help(
                            "motion is \"translation\" (a displacement) or \"rotation\" (an angle)",
                        ),
                    );
                    None
                }
            },
        };

        let (unit, dim) = match &raw.unit {
            None => {
                self.push(missing("unit", "\"m\" (or \"rad\" for an angle)"));
                (None, None)
            }
            Some(u) => (
                Some(u.get_ref().clone()),
                self.si_unit(
                    u,
                    "the coordinate",
                    "the parameters and the initial conditions may be given in other units, \
                     e.g. position = { value = \"5\", unit = \"mm\" }",
                ),
            ),
        };
        // A displacement is a length and an angle is dimensionless, so that the balance is a
        // force balance or a moment balance.
        let dim = match (&raw.unit, dim, motion) {
            (Some(u), Some(d), Some(Motion::Translation)) if d != Dimension::new(0, 1, 0) => {
                self.push(
                    ModelError::at(
                        span_of(u),
                        format!(
                            "a translation coordinate is a length, but its unit is {}",
                            show(&d)
                        ),
                        format!("{} here, m expected", show(&d)),
                    )
                    .with_help("use unit = \"m\", or motion = \"rotation\" for an angle"),
                );
                None
            }
            (Some(u), Some(d), Some(Motion::Rotation)) if !d.is_dimensionless() => {
                self.push(
                    ModelError::at(
                        span_of(u),
                        format!(
                            "a rotation coordinate is an angle, but its unit is {}",
                            show(&d)
                        ),
                        format!("{} here, rad expected", show(&d)),
                    )
                    .with_help("use unit = \"rad\", or motion = \"translation\" for a length"),
                );
                None
            }
            (_, d, _) => d,
        };
        (symbol, unit, dim, motion)
    }

    /// `initial.position` or `initial.velocity`: an expression in the coordinate's unit, or a
    /// table `{ value, unit }` of a number in a unit of the coordinate's dimension (per second
    /// for the velocity), converted to SI. The term, and the value as given when its unit is
    /// not SI.
    fn initial(
        &mut self,
        value: Option<&Spanned<RawInitialValue>>,
        key: &str,
        table: Span,
        scope: &Scope,
        expected: Option<Dimension>,
    ) -> Option<(Term, Option<Given>)> {
        let what = format!("the initial {key}");
        let Some(raw) = value else {
            self.push(
                ModelError::at(
                    table,
                    format!("[initial] has no `{key}`"),
                    format!("no `{key}` in this table"),
                )
                .with_help(format!("add {key} = \"0\" (a number or an expression)")),
            );
            return None;
        };
        let (text, unit) = match raw.get_ref() {
            RawInitialValue::Plain(text) => {
                let text = Spanned::new(span_of(raw).start..span_of(raw).end, text.clone());
                return self
                    .initial_plain(&text, key, scope, expected)
                    .map(|t| (t, None));
            }
            RawInitialValue::Table { value, unit } => (value, unit),
        };
        let example = if key == "velocity" {
            "{ value = \"10\", unit = \"mm/s\" }"
        } else {
            "{ value = \"5\", unit = \"mm\" }"
        };
        let (Some(text), Some(unit)) = (text, unit) else {
            self.push(
                ModelError::at(
                    span_of(raw),
                    format!("{what} as a table needs `value` and `unit`"),
                    "`value` or `unit` missing in this table",
                )
                .with_help(format!(
                    "write it as {example}, or as a plain expression in the coordinate's unit"
                )),
            );
            return None;
        };
        let parsed_unit = self.unit(unit);
        let parsed = self.parse_text(text, &what)?;
        let expr = parsed.expr.clone()?;
        let span = parsed.loc.whole();
        if let Some((sym, at)) = parsed.distinct_symbols().into_iter().next() {
            self.push(
                ModelError::at(
                    at,
                    format!("{what} in a table with a unit is a number, but it uses `{sym}`"),
                    "not a number",
                )
                .with_help(format!(
                    "write a number (and pi) with its unit, as {example}; an expression of \
                     parameters is written plain, {key} = \"{}\", in the coordinate's unit",
                    parsed.text.trim()
                )),
            );
            return None;
        }
        let u = parsed_unit?;
        let expected = expected?;
        if u.dimension != expected {
            let coord = scope.coord.unwrap_or("the coordinate");
            let written = unit.get_ref().trim();
            self.push(
                ModelError::at(
                    span_of(unit),
                    format!(
                        "{what} of `{coord}` must be {}, but `{written}` is {}",
                        kind_of(&expected),
                        kind_of(&u.dimension),
                    ),
                    format!(
                        "`{written}` is {}, {} expected",
                        short_kind(&u.dimension),
                        short_kind(&expected)
                    ),
                )
                .with_help(format!(
                    "give the {key} in a unit of {}, as {example}",
                    kind_of(&expected)
                )),
            );
            return None;
        }
        let exact = Expr::mul([expr, u.scale.clone()]);
        let given = Given::of(&exact, unit.get_ref(), &u);
        Some((
            Term {
                label: format!("initial {key}"),
                expr: exact,
                span,
            },
            given,
        ))
    }

    /// `initial.position` or `initial.velocity` written plain, in the coordinate's unit.
    fn initial_plain(
        &mut self,
        value: &Spanned<Text>,
        key: &str,
        scope: &Scope,
        expected: Option<Dimension>,
    ) -> Option<Term> {
        let what = format!("the initial {key}");
        let parsed = self.parse_text(value, &what)?;
        let ok = self.symbols(&parsed, scope, Allow::CONSTANT, &what);
        let expr = parsed.expr.clone()?;
        if !ok {
            return None;
        }
        let span = parsed.loc.whole();
        // Pure numbers are in the coordinate's unit; with parameters the dimension must fit.
        if let (true, Some(expected)) = (expr.has_symbols(), expected) {
            if let Some(found) = self.infer(&expr, scope, span, &what) {
                if found != expected {
                    let coord = scope.coord.unwrap_or("the coordinate");
                    self.push(ModelError::at(
                        span,
                        format!(
                            "{what} is {}, expected {} (the unit of `{coord}`{})",
                            show(&found),
                            show(&expected),
                            if key == "velocity" { " per second" } else { "" }
                        ),
                        format!("{} here, {} expected", show(&found), show(&expected)),
                    ));
                    return None;
                }
            }
        }
        Some(Term {
            label: format!("initial {key}"),
            expr,
            span,
        })
    }

    /// A labelled term or generalised force.
    fn term(
        &mut self,
        raw: &Spanned<RawTerm>,
        kind: &str,
        scope: &Scope,
        expected: Option<&Dimension>,
        labels: &mut BTreeSet<String>,
    ) -> Option<Term> {
        let t = raw.get_ref();
        let label = match &t.label {
            None => {
                self.push(
                    ModelError::at(
                        span_of(raw),
                        format!("a {kind} has no `label`"),
                        "no `label` in this table",
                    )
                    .with_help("add label = \"...\", e.g. label = \"spring\""),
                );
                None
            }
            Some(l) if l.get_ref().trim().is_empty() => {
                self.push(ModelError::at(
                    span_of(l),
                    format!("the label of a {kind} is empty"),
                    "an empty label",
                ));
                None
            }
            Some(l) if !labels.insert(l.get_ref().clone()) => {
                self.push(
                    ModelError::at(
                        span_of(l),
                        format!("two {kind}s are labelled `{}`", l.get_ref()),
                        "a label used before",
                    )
                    .with_help("give each one its own label"),
                );
                None
            }
            Some(l) => Some(l.get_ref().clone()),
        };
        let shown = label.clone().unwrap_or_default();
        let Some(value) = &t.expr else {
            self.push(
                ModelError::at(
                    span_of(raw),
                    format!("the {kind} `{shown}` has no `expr`"),
                    "no `expr` in this table",
                )
                .with_help("add expr = \"...\", e.g. expr = \"-k*x\""),
            );
            return None;
        };
        let what = format!("the {kind} `{shown}`");
        let (expr, span) = self.system_expr(value, scope, Allow::SYSTEM, &what, expected)?;
        Some(Term {
            label: label?,
            expr,
            span,
        })
    }

    /// `[balance]`: inertia × q'' = sum of terms.
    fn balance(
        &mut self,
        b: &Spanned<RawBalance>,
        scope: &Scope,
        motion: Option<Motion>,
    ) -> Option<System> {
        let raw = b.get_ref();
        let table = span_of(b);
        let (inertia_dim, inertia_name) = match motion {
            Some(Motion::Translation) => (Some(Dimension::new(1, 0, 0)), "a mass"),
            Some(Motion::Rotation) => (Some(Dimension::new(1, 2, 0)), "a moment of inertia"),
            None => (None, "an inertia"),
        };
        let inertia = match &raw.inertia {
            None => {
                self.push(
                    ModelError::at(
                        table,
                        "[balance] has no `inertia`",
                        "no `inertia` in this table",
                    )
                    .with_help(
                        "add inertia = \"m\" (the mass, or the moment of inertia about the pivot)",
                    ),
                );
                None
            }
            Some(value) => self.inertia(value, scope, inertia_dim.as_ref(), inertia_name),
        };
        let expected = match (&inertia_dim, &scope.coord_dim) {
            (Some(i), Some(c)) => Some(&(i * c) / &seconds().powi(2)),
            _ => None,
        };
        let terms = match &raw.terms {
            None => {
                self.push(
                    ModelError::at(
                        table,
                        "[balance] has no `terms`",
                        "no `terms` in this table",
                    )
                    .with_help("add terms = [ { label = \"spring\", expr = \"-k*x\" }, ... ]"),
                );
                None
            }
            Some(list) if !self.system_terms(list, "[balance]", "terms") => None,
            Some(list) => {
                let mut labels = BTreeSet::new();
                list.iter()
                    .map(|t| self.term(t, "term", scope, expected.as_ref(), &mut labels))
                    .collect::<Vec<_>>()
                    .into_iter()
                    .collect::<Option<Vec<_>>>()
            }
        };
        Some(System::Balance {
            inertia: inertia?,
            terms: terms?,
        })
    }

    fn inertia(
        &mut self,
        value: &Spanned<String>,
        scope: &Scope,
        expected: Option<&Dimension>,
        expected_name: &str,
    ) -> Option<Term> {
        let what = "the inertia";
        let parsed = self.parse_string(value)?;
        let ok = self.symbols(&parsed, scope, Allow::CONSTANT, what);
        let expr = parsed.expr.clone()?;
        if !ok {
            return None;
        }
        let span = parsed.loc.whole();
        if let Some(expected) = expected {
            if let Some(found) = self.infer(&expr, scope, span, what) {
                if found != *expected {
                    self.push(
                        ModelError::at(
                            span,
                            format!(
                                "the inertia is {}, expected {expected_name}, {}",
                                show(&found),
                                show(expected)
                            ),
                            format!("{} here, {} expected", show(&found), show(expected)),
                        )
                        .with_help(match scope.scaled_units(&parsed) {
                            Some(note) => note,
                            None => format!(
                                "use a parameter with unit {}, e.g. inertia = \"m\"",
                                show(expected)
                            ),
                        }),
                    );
                    return None;
                }
            }
        }
        let values: BTreeMap<Symbol, Expr> = scope
            .params
            .iter()
            .filter_map(|p| p.value.clone().map(|v| (Symbol::new(&p.name), v)))
            .collect();
        if expr.subs(&values).is_zero() {
            self.push(
                ModelError::at(
                    span,
                    "the inertia is zero",
                    "zero with the parameters' values",
                )
                .with_help("give the mass (or the moment of inertia) a nonzero value"),
            );
            return None;
        }
        Some(Term {
            label: "inertia".to_string(),
            expr,
            span,
        })
    }

    /// `[energy]`: Lagrange's equation from T, V, an optional D and generalised forces.
    fn energy(&mut self, e: &Spanned<RawEnergy>, scope: &Scope) -> Option<System> {
        let raw = e.get_ref();
        let table = span_of(e);
        let per_coord = scope.coord_dim.as_ref().map(|c| &energy() / c);
        let energy_term = |c: &mut Self,
                           value: Option<&Spanned<String>>,
                           key: &str,
                           what: &str,
                           dim: Dimension| {
            let Some(value) = value else {
                c.push(
                    ModelError::at(
                        table,
                        format!("[energy] has no `{key}`"),
                        format!("no `{key}` in this table"),
                    )
                    .with_help(format!("add {key} = \"...\"")),
                );
                return None;
            };
            let (expr, span) = c.system_expr(value, scope, Allow::ENERGY, what, Some(&dim))?;
            Some(Term {
                label: key.to_string(),
                expr,
                span,
            })
        };
        let kinetic = energy_term(
            self,
            raw.kinetic.as_ref(),
            "kinetic",
            "the kinetic energy",
            energy(),
        );
        let potential = energy_term(
            self,
            raw.potential.as_ref(),
            "potential",
            "the potential energy",
            energy(),
        );
        let dissipation = match &raw.dissipation {
            None => Some(None),
            Some(d) => energy_term(
                self,
                Some(d),
                "dissipation",
                "the dissipation function",
                &energy() / &seconds(),
            )
            .map(Some),
        };
        let mut labels = BTreeSet::new();
        let listed = raw.forces.as_deref().unwrap_or_default();
        let forces = if self.system_terms(listed, "[energy]", "generalised forces") {
            listed
                .iter()
                .map(|t| {
                    self.term(
                        t,
                        "generalised force",
                        scope,
                        per_coord.as_ref(),
                        &mut labels,
                    )
                })
                .collect::<Vec<_>>()
                .into_iter()
                .collect::<Option<Vec<_>>>()
        } else {
            None
        };
        Some(System::Energy {
            kinetic: kinetic?,
            potential: potential?,
            dissipation: dissipation?,
            forces: forces?,
        })
    }
}

// ----- [drive] ----------------------------------------------------------------------------------

impl Checker<'_> {
    /// `[drive]`, if the file has one: `Some(None)` without the table, `None` after an error.
    fn drive_of(
        &mut self,
        raw: Option<&Spanned<RawDrive>>,
        scope: &Scope,
        motion: Option<Motion>,
        system: Option<&System>,
    ) -> Option<Option<PeriodicDrive>> {
        let Some(raw) = raw else {
            return Some(None);
        };
        let is_energy = matches!(system, Some(System::Energy { .. }));
        // The unit of a balance term (inertia times the coordinate over s^2), or of a
        // generalised force (energy over the coordinate).
        let expected = match (motion, &scope.coord_dim) {
            (_, Some(c)) if is_energy => Some(&energy() / c),
            (Some(Motion::Translation), Some(c)) => {
                Some(&(&Dimension::new(1, 0, 0) * c) / &seconds().powi(2))
            }
            (Some(Motion::Rotation), Some(c)) => {
                Some(&(&Dimension::new(1, 2, 0) * c) / &seconds().powi(2))
            }
            _ => None,
        };
        let noun = if is_energy {
            "generalised force"
        } else if motion == Some(Motion::Rotation) {
            "moment"
        } else {
            "force"
        };
        self.drive(raw, scope, expected.as_ref(), noun, system)
            .map(Some)
    }

    /// Checks `[drive]`: a known waveform, an amplitude with the unit of the balance's terms
    /// (`expected`), a positive period in s, `1..=MAX_HARMONICS` harmonics, and a label that no
    /// term of the system uses.
    fn drive(
        &mut self,
        raw: &Spanned<RawDrive>,
        scope: &Scope,
        expected: Option<&Dimension>,
        noun: &str,
        system: Option<&System>,
    ) -> Option<PeriodicDrive> {
        let table = span_of(raw);
        let d = raw.get_ref();
        let missing = |c: &mut Self, key: &str, example: &str| {
            c.push(
                ModelError::at(
                    table,
                    format!("[drive] has no `{key}`"),
                    format!("no `{key}` in this table"),
                )
                .with_help(format!("add {key} = {example}")),
            );
        };
        let names = Waveform::NAMES.map(|n| format!("\"{n}\"")).join(", ");
        let waveform = match &d.waveform {
            None => {
                missing(
                    self,
                    "waveform",
                    "\"square\" (or \"triangle\" or \"sawtooth\")",
                );
                None
            }
            Some(w) => match Waveform::from_name(w.get_ref()) {
                Some(w) => Some(w),
                None => {
                    let text = w.get_ref();
                    let help = match closest(text, Waveform::NAMES.into_iter()) {
                        Some(best) => {
                            format!("did you mean \"{best}\"? waveform is one of {names}")
                        }
                        None => format!("waveform is one of {names}"),
                    };
                    self.push(
                        ModelError::at(
                            span_of(w),
                            format!("unknown waveform `{text}`"),
                            "unknown waveform",
                        )
                        .with_help(help),
                    );
                    None
                }
            },
        };
        let amplitude = match &d.amplitude {
            None => {
                missing(self, "amplitude", "\"F0\" (the peak value, a parameter)");
                None
            }
            Some(v) => self.drive_value(v, scope, "the amplitude of the drive", expected, noun),
        };
        let period = match &d.period {
            None => {
                missing(self, "period", "\"T\" (a parameter in s)");
                None
            }
            Some(v) => self
                .drive_value(
                    v,
                    scope,
                    "the period of the drive",
                    Some(&seconds()),
                    "time",
                )
                .and_then(|(e, span)| self.positive_period(e, span, scope)),
        };
        let harmonics = match &d.harmonics {
            None => {
                missing(
                    self,
                    "harmonics",
                    "5 (the number of nonzero terms of the series kept)",
                );
                None
            }
            Some(h) => {
                let n = *h.get_ref();
                let max = i64::from(MAX_HARMONICS);
                if (1..=max).contains(&n) {
                    u32::try_from(n).ok()
                } else {
                    let (message, label) = if n < 1 {
                        (
                            format!("the drive keeps {n} harmonics; a Fourier series needs at least one term"),
                            "not a positive number of terms",
                        )
                    } else {
                        (
                            format!("the drive keeps {n} harmonics; at most {MAX_HARMONICS} are allowed"),
                            "too many terms",
                        )
                    };
                    self.push(
                        ModelError::at(span_of(h), message, label).with_help(format!(
                            "harmonics is the number of nonzero terms of the series kept, from 1 to {MAX_HARMONICS}"
                        )),
                    );
                    None
                }
            }
        };
        let label = match &d.label {
            Some(l) if l.get_ref().trim().is_empty() => {
                self.push(ModelError::at(
                    span_of(l),
                    "the label of the drive is empty",
                    "an empty label",
                ));
                None
            }
            Some(l) => Some((l.get_ref().clone(), span_of(l))),
            None => Some((format!("periodic {noun}"), table)),
        };
        let label = label.and_then(|(label, span)| {
            let taken = system.is_some_and(|s| s.terms().iter().any(|t| t.label == label));
            if taken {
                self.push(
                    ModelError::at(
                        span,
                        format!("the drive's label `{label}` is the label of a term too"),
                        "a label used before",
                    )
                    .with_help(
                        "give the drive a label of its own, e.g. label = \"periodic drive\"",
                    ),
                );
                return None;
            }
            Some(label)
        });
        Some(PeriodicDrive {
            waveform: waveform?,
            amplitude: amplitude?.0,
            period: period?,
            harmonics: harmonics?,
            label: label?,
            span: table,
        })
    }

    /// The amplitude or the period of `[drive]`: an expression of numbers, `pi` and parameters
    /// whose unit is `expected` (a plain number is taken in that unit).
    fn drive_value(
        &mut self,
        value: &Spanned<Text>,
        scope: &Scope,
        what: &str,
        expected: Option<&Dimension>,
        noun: &str,
    ) -> Option<(Expr, Span)> {
        let parsed = self.parse_text(value, what)?;
        let ok = self.symbols(&parsed, scope, Allow::CONSTANT, what);
        let expr = parsed.expr.clone()?;
        if !ok {
            return None;
        }
        let span = parsed.loc.whole();
        if let (true, Some(expected)) = (expr.has_symbols(), expected) {
            let found = self.infer(&expr, scope, span, what)?;
            if found != *expected {
                self.push(
                    ModelError::at(
                        span,
                        format!("{what} is {}, expected {}", show(&found), show(expected)),
                        format!("{} here, {} expected", show(&found), show(expected)),
                    )
                    .with_help(format!(
                        "the {} is a {noun}: use a parameter with unit {}",
                        if noun == "time" {
                            "period"
                        } else {
                            "amplitude (the peak value)"
                        },
                        show(expected)
                    )),
                );
                return None;
            }
        }
        Some((expr, span))
    }

    /// The period, if it is positive with the parameters' values (or has no value to test).
    fn positive_period(&mut self, period: Expr, span: Span, scope: &Scope) -> Option<Expr> {
        let values: BTreeMap<Symbol, Expr> = scope
            .params
            .iter()
            .filter_map(|p| p.value.clone().map(|v| (Symbol::new(&p.name), v)))
            .collect();
        let value = period.subs(&values);
        if value.has_symbols() {
            return Some(period);
        }
        match value.eval_f64(&BTreeMap::new()) {
            Ok(v) if v > 0.0 && v.is_finite() => Some(period),
            Ok(v) => {
                self.push(
                    ModelError::at(
                        span,
                        format!("the period of the drive is {} s, which is not positive", show_value(v)),
                        format!("{} s with the parameters' values", show_value(v)),
                    )
                    .with_help("a period is a positive time in s, e.g. period = \"T\" with T = { value = \"0.5\", unit = \"s\" }"),
                );
                None
            }
            Err(_) => Some(period),
        }
    }
}

/// A float for a message: up to six significant digits.
fn show_value(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names() {
        for (name, ok) in [
            ("spring_mass", true),
            ("a1", true),
            ("../evil", false),
            ("Spring", false),
            ("1a", false),
            ("", false),
            ("a-b", false),
        ] {
            assert_eq!(is_valid_name(name), ok, "{name}");
        }
        assert_eq!(suggest_name("../Evil").as_deref(), Some("evil"));
        assert_eq!(
            suggest_name("Spring-Mass 2").as_deref(),
            Some("spring_mass_2")
        );
        assert_eq!(suggest_name("../"), None);
    }

    #[test]
    fn string_locations() {
        let src = r#"a = "k*x"
b = 'k*x'
c = "k\"x"
d = """k"""
"#;
        let at = |needle: &str| src.find(needle).unwrap_or(0);
        let a = Loc::string(src, Span::new(at("\"k*x\""), at("\"k*x\"") + 5), "k*x");
        assert_eq!(a.whole(), Span::new(5, 8));
        let b = Loc::string(src, Span::new(at("'k*x'"), at("'k*x'") + 5), "k*x");
        assert_eq!(
            b.map(Span::new(2, 3)),
            Span::new(at("'k*x'") + 3, at("'k*x'") + 4)
        );
        let c = Loc::string(src, Span::new(at("\"k\\"), at("\"k\\") + 6), "k\"x");
        assert!(c.inner.is_none());
        let d = Loc::string(src, Span::new(at("\"\"\"k"), at("\"\"\"k") + 7), "k");
        assert!(d.inner.is_none());
        let e = Loc::string(src, Span::new(src.len(), src.len() + 3), "k");
        assert!(e.inner.is_none());
    }
}

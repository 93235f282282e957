//! The properties the fuzz targets in `fuzz/` check, here so that every input they ever
//! failed on can be replayed by `tests/fuzz_regressions.rs` (from `tests/fuzz/TARGET/`).
//! Each function panics when its property fails and returns quietly otherwise.

use crate::expr::{Expr, Func, Node, Symbol};
use crate::parse::parse_expr as parse;
use std::collections::BTreeMap;

/// The limits whose errors printed text may meet although the input was within them: a
/// power folded to one rational prints as a long literal, which costs more of
/// `MAX_NUMBER_BITS` when combined than the power did; equal bases merge their exponents
/// (`a^9919/a^-991` prints as `a^10910`, over `MAX_POWER_EXPONENT`); and printing adds
/// parentheses, so a text at `MAX_DEPTH` can print deeper.
const PRINT_LIMITS: [&str; 3] = [
    "exact numbers of this expression are too large",
    "exponent too large",
    "nested too deeply",
];

/// The expression parser on arbitrary bytes: no panic, and whatever parses prints back to
/// text that parses to the same expression, unless that text meets one of `PRINT_LIMITS`.
/// The LaTeX and Rust printers do not panic either.
pub fn parse_expr(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(e) = parse(text) {
        let printed = crate::print::text(&e);
        match parse(&printed) {
            Ok(back) => assert_eq!(back, e, "{text:?} printed as {printed:?}"),
            Err(err) => assert!(
                PRINT_LIMITS.iter().any(|l| err.message.contains(l)),
                "{text:?} printed as {printed:?}: {err:?}"
            ),
        }
        let _ = crate::print::latex(&e);
        let _ = crate::print::rust(&e);
    }
}

/// The whole `check` path (TOML, expressions, units, model) on arbitrary bytes: no panic, and
/// a refusal has at least one rendered message.
pub fn check(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Err(f) = crate::report::check_source("fuzz.toml", text) {
        assert!(!f.messages.is_empty());
    }
}

/// Decodes bytes into (expression, its tree evaluated directly in f64) at x = 0.7, y = -1.3.
/// `None` when the bytes run out, or when a sine or cosine gets an argument beyond 1e3 in
/// magnitude: there the f64 argument's rounding error (1e-13 and up) is no longer small
/// against the period, and a direct evaluation is not a reference.
fn build(bytes: &mut std::slice::Iter<'_, u8>, depth: u32) -> Option<(Expr, f64)> {
    let op = *bytes.next()?;
    if depth > 6 {
        return Some((Expr::var("x"), 0.7));
    }
    Some(match op % 12 {
        0 => {
            let n = i64::from(*bytes.next()? % 19) - 9;
            let d = i64::from(*bytes.next()? % 7) + 1;
            (Expr::ratio(n, d), n as f64 / d as f64)
        }
        1 => (Expr::var("x"), 0.7),
        2 => (Expr::var("y"), -1.3),
        3 => (Expr::pi(), std::f64::consts::PI),
        4..=7 => {
            let (a, va) = build(bytes, depth + 1)?;
            let (b, vb) = build(bytes, depth + 1)?;
            match op % 12 {
                4 => (a + b, va + vb),
                5 => (a - b, va - vb),
                6 => (a * b, va * vb),
                _ => (a / b, va / vb),
            }
        }
        8 => {
            let (a, va) = build(bytes, depth + 1)?;
            let k = i32::from(*bytes.next()? % 7) - 3;
            (Expr::powi(&a, i64::from(k)), va.powi(k))
        }
        9 | 10 => {
            let (a, va) = build(bytes, depth + 1)?;
            if va.is_nan() || va.abs() > 1e3 {
                return None;
            }
            if op % 12 == 9 {
                (Expr::sin(a), va.sin())
            } else {
                (Expr::cos(a), va.cos())
            }
        }
        _ => {
            let (a, va) = build(bytes, depth + 1)?;
            (Expr::func(Func::Exp, a), va.exp())
        }
    })
}

/// True if `e` is a rational function of its symbols (no `pi`, no function): then its value
/// at a rational point is an exact rational.
fn is_rational_function(e: &Expr) -> bool {
    match e.node() {
        Node::Num(_) | Node::Sym(_) => true,
        Node::Pi | Node::Func(..) => false,
        Node::Add(cs) | Node::Mul(cs) => cs.iter().all(is_rational_function),
        Node::Pow(b, x) => x.as_num().is_some_and(|q| q.is_integer()) && is_rational_function(b),
    }
}

/// The simplifier: an expression built from bytes through the smart constructors has the
/// value of the same tree evaluated directly, wherever both are finite (to 1e-6 relative);
/// so do its expansion and its form over a common denominator. A rational function is
/// compared exactly at the rational point instead: multiplied out, its f64 evaluation can
/// cancel away every digit (a degree-27 numerator with coefficients near 10^20), and the
/// direct evaluation is then no reference.
pub fn simplify(data: &[u8]) {
    let Some((e, direct)) = build(&mut data.iter(), 0) else {
        return;
    };
    if !direct.is_finite() || direct.abs() > 1e6 {
        return;
    }
    if is_rational_function(&e) && !e.is_undefined() {
        let point: BTreeMap<Symbol, Expr> = [
            (Symbol::new("x"), Expr::ratio(7, 10)),
            (Symbol::new("y"), Expr::ratio(-13, 10)),
        ]
        .into_iter()
        .collect();
        let exact = e.subs(&point);
        if let Some(q) = exact.as_num() {
            let v = num_traits::ToPrimitive::to_f64(q).unwrap_or(f64::NAN);
            assert!(
                (v - direct).abs() <= 1e-6 * (1.0 + direct.abs()),
                "{e}: {v} vs {direct}"
            );
            for form in [e.expand(), e.together()] {
                let value = form.subs(&point);
                assert!(
                    value == exact || value.is_undefined(),
                    "{e} -> {form}: {value} vs {exact}"
                );
            }
            return;
        }
    }
    let env: BTreeMap<Symbol, f64> = [(Symbol::new("x"), 0.7), (Symbol::new("y"), -1.3)]
        .into_iter()
        .collect();
    for form in [e.clone(), e.expand(), e.together()] {
        if let Ok(v) = form.eval_f64(&env) {
            assert!(
                (v - direct).abs() <= 1e-6 * (1.0 + direct.abs()),
                "{e} -> {form}: {v} vs {direct}"
            );
        }
    }
}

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

/// A value computed in f64 with a first-order bound on its rounding error.
#[derive(Clone, Copy)]
struct Approx {
    v: f64,
    err: f64,
}

const EPS: f64 = f64::EPSILON;

impl Approx {
    fn exact(v: f64) -> Approx {
        Approx { v, err: 0.0 }
    }
    fn rounded(v: f64) -> Approx {
        Approx {
            v,
            err: v.abs() * EPS,
        }
    }
    fn add(self, o: Approx) -> Approx {
        let v = self.v + o.v;
        Approx {
            v,
            err: self.err + o.err + EPS * (self.v.abs() + o.v.abs()),
        }
    }
    fn mul(self, o: Approx) -> Approx {
        let v = self.v * o.v;
        Approx {
            v,
            err: self.err * o.v.abs() + o.err * self.v.abs() + self.err * o.err + EPS * v.abs(),
        }
    }
    /// `self^k`: the relative error grows |k| times (first order), when the base is far
    /// enough from zero that it is known.
    fn powi(self, k: i32) -> Approx {
        let v = self.v.powi(k);
        let rel = if self.v == 0.0 {
            f64::INFINITY
        } else {
            self.err / self.v.abs()
        };
        Approx {
            v,
            err: v.abs() * (f64::from(k.unsigned_abs()) * (rel + EPS) + EPS),
        }
    }
    fn powf(self, k: f64) -> Approx {
        let v = self.v.powf(k);
        let rel = if self.v == 0.0 {
            f64::INFINITY
        } else {
            self.err / self.v.abs()
        };
        Approx {
            v,
            err: v.abs() * (k.abs() * rel + 4.0 * EPS),
        }
    }
    /// sin and cos: their slope is at most 1.
    fn trig(self, v: f64) -> Approx {
        Approx {
            v,
            err: self.err + EPS,
        }
    }
    fn exp(self) -> Approx {
        let v = self.v.exp();
        Approx {
            v,
            err: v.abs() * (self.err + EPS),
        }
    }
}

/// The value of `e` at x = 0.7, y = -1.3 by the tree walk of [`Expr::eval`], with its error
/// bound; `None` where `eval` fails or a function is outside what this bounds.
fn approx(e: &Expr) -> Option<Approx> {
    Some(match e.node() {
        Node::Num(q) => Approx::rounded(num_traits::ToPrimitive::to_f64(q)?),
        Node::Pi => Approx::rounded(std::f64::consts::PI),
        Node::Sym(s) if s.name() == "x" => Approx::exact(0.7),
        Node::Sym(s) if s.name() == "y" => Approx::exact(-1.3),
        Node::Sym(_) => return None,
        Node::Add(cs) => {
            let mut acc = approx(&cs[0])?;
            for c in &cs[1..] {
                acc = acc.add(approx(c)?);
            }
            acc
        }
        Node::Mul(cs) => {
            let mut acc = approx(&cs[0])?;
            for c in &cs[1..] {
                acc = acc.mul(approx(c)?);
            }
            acc
        }
        Node::Pow(b, x) => {
            let b = approx(b)?;
            let q = x.as_num()?;
            match num_traits::ToPrimitive::to_i32(&q.to_integer()).filter(|_| q.is_integer()) {
                Some(k) => b.powi(k),
                None => b.powf(num_traits::ToPrimitive::to_f64(q)?),
            }
        }
        Node::Func(f, u) => {
            let u = approx(u)?;
            match f {
                Func::Sin => u.trig(u.v.sin()),
                Func::Cos => u.trig(u.v.cos()),
                Func::Exp => u.exp(),
                Func::Tan => return None,
            }
        }
    })
}

/// Decodes bytes into (expression, its tree evaluated directly in f64 with an error bound)
/// at x = 0.7, y = -1.3. `None` when the bytes run out, or when a sine or cosine gets an
/// argument beyond 1e3 in magnitude: there the f64 argument's rounding error (1e-13 and up) is
/// no longer small against the period, and a direct evaluation is not a reference.
fn build(bytes: &mut std::slice::Iter<'_, u8>, depth: u32) -> Option<(Expr, Approx)> {
    let op = *bytes.next()?;
    if depth > 6 {
        return Some((Expr::var("x"), Approx::exact(0.7)));
    }
    Some(match op % 12 {
        0 => {
            let n = i64::from(*bytes.next()? % 19) - 9;
            let d = i64::from(*bytes.next()? % 7) + 1;
            (Expr::ratio(n, d), Approx::rounded(n as f64 / d as f64))
        }
        1 => (Expr::var("x"), Approx::exact(0.7)),
        2 => (Expr::var("y"), Approx::exact(-1.3)),
        3 => (Expr::pi(), Approx::rounded(std::f64::consts::PI)),
        4..=7 => {
            let (a, va) = build(bytes, depth + 1)?;
            let (b, vb) = build(bytes, depth + 1)?;
            let neg = |x: Approx| Approx {
                v: -x.v,
                err: x.err,
            };
            match op % 12 {
                4 => (a + b, va.add(vb)),
                5 => (a - b, va.add(neg(vb))),
                6 => (a * b, va.mul(vb)),
                _ => (a / b, va.mul(vb.powi(-1))),
            }
        }
        8 => {
            let (a, va) = build(bytes, depth + 1)?;
            let k = i32::from(*bytes.next()? % 7) - 3;
            (Expr::powi(&a, i64::from(k)), va.powi(k))
        }
        9 | 10 => {
            let (a, va) = build(bytes, depth + 1)?;
            if va.v.is_nan() || va.v.abs() > 1e3 {
                return None;
            }
            if op % 12 == 9 {
                (Expr::sin(a), va.trig(va.v.sin()))
            } else {
                (Expr::cos(a), va.trig(va.v.cos()))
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
    let Some((e, reference)) = build(&mut data.iter(), 0) else {
        return;
    };
    // Within the limit the model layer enforces on source expressions: beyond it,
    // `together` may build numerators of millions of terms (a cube of a sum with a ninth
    // negative power took over 10 s).
    if e.combined_terms_bound() > crate::parse::MAX_EXPANDED_TERMS {
        return;
    }
    let direct = reference.v;
    if !direct.is_finite() || direct.abs() > 1e6 || !reference.err.is_finite() {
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
            let allowed = 1e-6 * (1.0 + direct.abs()) + 64.0 * reference.err;
            assert!((v - direct).abs() <= allowed, "{e}: {v} vs {direct}");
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
            // Both evaluations are only as good as their rounding errors allow: a form that
            // cancels (a long numerator with large coefficients) gets a correspondingly wide
            // margin, an ordinary one 1e-6.
            let margin = approx(&form).map_or(0.0, |a| a.err);
            let allowed = 1e-6 * (1.0 + direct.abs()) + 64.0 * (margin + reference.err);
            assert!(
                (v - direct).abs() <= allowed,
                "{e} -> {form}: {v} vs {direct} (allowed {allowed:e})"
            );
        }
    }
}

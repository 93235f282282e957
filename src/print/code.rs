//! The operator rules the two code printers (Rust and JavaScript) share: a target says how it
//! writes a literal, π, a name, a function call and a power, and [`CodeTarget`] provides the
//! rest (signs, sums, products, quotients and their brackets), so both targets read a tree the
//! same way.

use super::prec::{bracketed, parenthesize, Doc, Prec, ROUND};
use super::shape::{constant_last, signed_terms, Factor, Product, Shape};
use crate::expr::{Expr, Func, Rational, Symbol};
use crate::format::names::greek_ascii;
use num_bigint::BigInt;
use num_traits::{One, Signed};

/// A code target: what it writes for itself. The provided methods print a whole expression.
pub(crate) trait CodeTarget {
    /// A literal for a non-negative integer.
    fn literal(&self, n: &BigInt) -> String;
    /// The empty product.
    fn one(&self) -> &'static str;
    /// The constant π.
    fn pi(&self) -> &'static str;
    /// The identifier of a symbol.
    fn ident(&self, s: &Symbol) -> String;
    /// `f(u)`.
    fn func(&self, f: Func, u: &Expr) -> Doc;
    /// `base ^ exp` for an exponent that is neither 1 nor reads as negative.
    fn raise(&self, base: &Expr, exp: &Expr) -> Doc;

    /// A product with its leading minus sign.
    fn negated_product(&self, doc: Doc) -> Doc {
        doc.negated()
    }

    /// The text of `e` with its precedence.
    fn print(&self, e: &Expr) -> Doc {
        match Shape::of(e) {
            Shape::Num(q) => self.num(q),
            Shape::Pi => Doc::atom(self.pi()),
            Shape::Sym(s) => Doc::atom(self.ident(s)),
            Shape::Sum(ts) => self.add(ts),
            Shape::Product(p) => self.product(&p),
            Shape::Power(b, x) => self.power(b, x),
            Shape::Func(f, u) => self.func(f, u),
        }
    }

    /// A rational number: `204 / 25`, `-3`.
    fn num(&self, q: &Rational) -> Doc {
        let magnitude = if q.is_integer() {
            Doc::atom(self.literal(&q.numer().abs()))
        } else {
            Doc::new(
                format!(
                    "{} / {}",
                    self.literal(&q.numer().abs()),
                    self.literal(q.denom())
                ),
                Prec::Mul,
            )
        };
        if q.is_negative() {
            magnitude.negated()
        } else {
            magnitude
        }
    }

    /// A sum in canonical order with the constant last.
    fn add(&self, terms: &[Expr]) -> Doc {
        let mut out = String::new();
        for (sign, p) in signed_terms(constant_last(terms)) {
            out.push_str(sign);
            out.push_str(&parenthesize(self.product(&p), Prec::Mul, ROUND));
        }
        Doc::new(out, Prec::Add)
    }

    /// `base ^ exp` for an exponent that does not read as negative.
    fn power(&self, base: &Expr, exp: &Expr) -> Doc {
        if exp.is_one() {
            self.print(base)
        } else {
            self.raise(base, exp)
        }
    }

    /// One factor, bracketed where it binds more loosely than a power.
    fn factor(&self, f: &Factor) -> Doc {
        bracketed(self.power(&f.base, &f.exp), Prec::Pow, ROUND)
    }

    /// `[-] [coefficient *] numerator [/ denominator]`, with a rational coefficient in
    /// brackets: `(204 / 25) * t`, but `3 / (4 * x)` when nothing else is on top.
    fn product(&self, p: &Product) -> Doc {
        let mut num: Vec<Doc> = Vec::new();
        let mut den: Vec<Doc> = Vec::new();
        if p.integer_coeff() {
            if !p.numer.is_one() || p.num.is_empty() {
                num.push(Doc::atom(self.literal(&p.numer)));
            }
        } else if p.num.is_empty() {
            num.push(Doc::atom(self.literal(&p.numer)));
            den.push(Doc::atom(self.literal(&p.denom)));
        } else {
            num.push(Doc::atom(format!(
                "({} / {})",
                self.literal(&p.numer),
                self.literal(&p.denom)
            )));
        }
        num.extend(p.num.iter().map(|f| self.factor(f)));
        den.extend(p.den.iter().map(|f| self.factor(f)));
        let top = self.join(num);
        let doc = match den.len() {
            0 => top,
            1 => {
                let bottom = den.into_iter().next().map(|d| d.text).unwrap_or_default();
                let top = parenthesize(top, Prec::Mul, ROUND);
                Doc::new(format!("{top} / {bottom}"), Prec::Mul)
            }
            _ => {
                let top = parenthesize(top, Prec::Mul, ROUND);
                Doc::new(format!("{top} / ({})", self.join(den).text), Prec::Mul)
            }
        };
        self.signed(p.negative, doc)
    }

    /// `doc`, negated if `negative`.
    fn signed(&self, negative: bool, doc: Doc) -> Doc {
        if negative {
            self.negated_product(doc)
        } else {
            doc
        }
    }

    /// Factors joined by `*`.
    fn join(&self, parts: Vec<Doc>) -> Doc {
        if parts.len() < 2 {
            return parts
                .into_iter()
                .next()
                .unwrap_or_else(|| Doc::atom(self.one()));
        }
        let texts: Vec<String> = parts.into_iter().map(|d| d.text).collect();
        Doc::new(texts.join(" * "), Prec::Mul)
    }
}

/// How a code target names a symbol.
pub(crate) struct IdentRules {
    /// Characters other than ASCII letters, digits and `_` that a name may keep.
    pub(crate) also_keep: &'static [char],
    /// Identifier suffixes for 1 and 2 time derivatives; more are `_d3`, `_d4`, ...
    pub(crate) prime_suffixes: [&'static str; 2],
    /// Words that cannot be identifiers; a symbol named so gets a trailing underscore.
    pub(crate) reserved: &'static [&'static str],
}

/// The identifier of `sym` under `rules`: letters, digits, `_` and the kept characters stay; a
/// Greek letter is spelled out (`ω` gives `omega`) and any other character becomes `_`; a name
/// with no letter or starting with a digit gets the prefix `v_`; primes become suffixes; a
/// reserved word gets a trailing underscore.
pub(crate) fn identifier(rules: &IdentRules, sym: &Symbol) -> String {
    let mut out = String::new();
    for c in sym.name().chars() {
        if c.is_ascii_alphanumeric() || c == '_' || rules.also_keep.contains(&c) {
            out.push(c);
        } else if let Some(name) = greek_ascii(c) {
            out.push_str(name);
        } else {
            out.push('_');
        }
    }
    let no_letter = !out
        .chars()
        .any(|c| c.is_ascii_alphabetic() || rules.also_keep.contains(&c));
    if no_letter || out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert_str(0, "v_");
    }
    match sym.primes() {
        0 => {}
        1 => out.push_str(rules.prime_suffixes[0]),
        2 => out.push_str(rules.prime_suffixes[1]),
        n => out.push_str(&format!("_d{n}")),
    }
    if rules.reserved.contains(&out.as_str()) {
        out.push('_');
    }
    out
}

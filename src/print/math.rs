//! The layout the two display printers (LaTeX and MathML) share: a target says how it writes
//! a number, a fraction, a root, a power, a name, a function and a sign, and [`MathTarget`]
//! provides the reading order of sums and products, the placement of coefficients and the
//! fractions, so that the worked example and the web page read the same.
//!
//! - **Sums** read as [`ReadingOrder::sorted_terms`] orders them.
//! - **Products** show the number first, then π and numeric radicals, then the other factors
//!   in [`ReadingOrder::sorted`] order.
//! - **Quotients** are fractions. Without a symbolic denominator the coefficient is its own
//!   fraction (`\frac{204}{25} t`); with one, functions stand after the fraction
//!   (`\frac{F_{0}}{k} \cos\left(\omega t\right)`).
//! - **Powers** of a trigonometric function put the exponent on the name (`\sin^{2}`), a
//!   rational exponent is written with a slash (`3/2`) and `u^(1/n)` is a root.

use super::prec::{bracketed, parenthesize, Brackets, Doc, Prec};
use super::shape::{is_half, signed_terms, unit_root, Factor, Product, ReadingOrder, Shape};
use crate::expr::{Expr, Func, Node, Rational, Symbol};
use num_bigint::BigInt;
use num_traits::{One, Signed};
use std::collections::BTreeSet;

/// A display target: what it writes for itself. The provided methods lay out a whole
/// expression.
pub(crate) trait MathTarget {
    /// The reading order of the names, from the derivation being printed.
    fn order(&self) -> &ReadingOrder;
    /// Names that appear with primes somewhere in what is printed.
    fn coordinates(&self) -> &BTreeSet<String>;
    /// A non-negative integer.
    fn integer(&self, n: &BigInt) -> String;
    /// The fraction `top / bottom`.
    fn frac(&self, top: &str, bottom: &str) -> String;
    /// The constant π.
    fn pi(&self) -> &'static str;
    /// A name with its primes.
    fn sym(&self, s: &Symbol) -> Doc;
    /// `f(u)`.
    fn func(&self, f: Func, u: &Expr) -> Doc;
    /// `radicand^(1/n)` (the square root when `square`).
    fn root(&self, radicand: &str, n: &BigInt, square: bool) -> Doc;
    /// `f(u)^n` with the exponent on the name; `None` where `f` has no such form.
    fn trig_power(&self, f: Func, n: &BigInt, u: &Expr) -> Option<Doc>;
    /// `base^exp`.
    fn superscript(&self, base: &str, exp: &str) -> Doc;
    /// A non-integer rational exponent: `3/2`.
    fn slash(&self, q: &Rational) -> String;
    /// The markup of `" + "` or `" - "` between terms (or `""` before the first).
    fn sign(&self, sign: &'static str) -> &'static str;
    /// The brackets around `inner`.
    fn brackets_for(&self, inner: &str) -> Brackets;
    /// What stands between two juxtaposed factors, before `next`.
    fn times(&self, next: &str) -> &'static str;
    /// A sequence of fragments as one fragment.
    fn group(&self, seq: String) -> String;

    /// The fragment with a leading minus sign. A product stays a product; anything tighter
    /// becomes a negation.
    fn negated(&self, doc: Doc) -> Doc {
        doc.negated()
    }

    /// The markup of `e` with its precedence.
    fn print(&self, e: &Expr) -> Doc {
        match Shape::of(e) {
            Shape::Num(q) => self.num(q),
            Shape::Pi => Doc::atom(self.pi()),
            Shape::Sym(s) => self.sym(s),
            Shape::Sum(ts) => self.add(ts),
            Shape::Product(p) => self.product(&p),
            Shape::Power(b, x) => self.power(b, x),
            Shape::Func(f, u) => self.func(f, u),
        }
    }

    /// A rational number: `\frac{204}{25}`, `-3`.
    fn num(&self, q: &Rational) -> Doc {
        let magnitude = if q.is_integer() {
            Doc::atom(self.integer(&q.numer().abs()))
        } else {
            let top = self.integer(&q.numer().abs());
            Doc::new(self.frac(&top, &self.integer(q.denom())), Prec::Mul)
        };
        if q.is_negative() {
            self.negated(magnitude)
        } else {
            magnitude
        }
    }

    /// A sum in reading order.
    fn add(&self, terms: &[Expr]) -> Doc {
        let ordered = self.order().sorted_terms(terms, self.coordinates());
        let mut out = String::new();
        for (sign, p) in signed_terms(ordered) {
            out.push_str(self.sign(sign));
            let doc = self.product(&p);
            let brackets = self.brackets_for(&doc.text);
            out.push_str(&parenthesize(doc, Prec::Mul, brackets));
        }
        Doc::new(self.group(out), Prec::Add)
    }

    /// `base ^ exp` for an exponent that does not read as negative.
    fn power(&self, base: &Expr, exp: &Expr) -> Doc {
        if exp.is_one() {
            return self.print(base);
        }
        if let Some(n) = unit_root(exp) {
            return self.root(&self.print(base).text, n, is_half(exp));
        }
        if let (Node::Func(f, u), Some(q)) = (base.node(), exp.as_num()) {
            if q.is_integer() {
                if let Some(doc) = self.trig_power(*f, q.numer(), u) {
                    return doc;
                }
            }
        }
        let doc = self.print(base);
        let brackets = self.brackets_for(&doc.text);
        let b = parenthesize(doc, Prec::Atom, brackets);
        let x = match exp.as_num() {
            Some(q) if !q.is_integer() => self.slash(q),
            _ => self.print(exp).text,
        };
        self.superscript(&b, &x)
    }

    /// One factor, bracketed where it binds more loosely than a power.
    fn factor(&self, f: &Factor) -> Doc {
        let doc = self.power(&f.base, &f.exp);
        let brackets = self.brackets_for(&doc.text);
        bracketed(doc, Prec::Pow, brackets)
    }

    /// A product, with or without a symbolic denominator.
    fn product(&self, p: &Product) -> Doc {
        let num = self.order().sorted(&p.num, self.coordinates());
        let den = self.order().sorted(&p.den, self.coordinates());
        let doc = if den.is_empty() {
            self.scaled(p, &num)
        } else {
            self.fraction(p, &num, &den)
        };
        if p.negative {
            self.negated(doc)
        } else {
            doc
        }
    }

    /// A product without a symbolic denominator: `\frac{3 \sqrt{2}}{4} x \cos\left(t\right)`.
    fn scaled(&self, p: &Product, num: &[&Factor]) -> Doc {
        let (numeric, rest): (Vec<&Factor>, Vec<&Factor>) = num.iter().partition(|f| {
            self.order().factor_rank(f, self.coordinates()).0 <= 1 && !f.exp.has_symbols()
        });
        let mut parts: Vec<Doc> = Vec::new();
        let alone = numeric.is_empty() && (rest.is_empty() || !p.integer_coeff());
        let mut top = self.coefficient(&p.numer, alone);
        top.extend(numeric.iter().map(|f| self.factor(f)));
        if p.integer_coeff() {
            parts.extend(top);
        } else {
            let top = self.join(top).text;
            parts.push(Doc::new(
                self.frac(&top, &self.integer(&p.denom)),
                Prec::Mul,
            ));
        }
        parts.extend(rest.iter().map(|f| self.factor(f)));
        self.join(parts)
    }

    /// A product with a symbolic denominator: `\frac{F_{0}}{k} \cos\left(\omega t\right)`.
    fn fraction(&self, p: &Product, num: &[&Factor], den: &[&Factor]) -> Doc {
        let (funcs, inner): (Vec<&Factor>, Vec<&Factor>) = num
            .iter()
            .partition(|f| matches!(f.base.node(), Node::Func(..)));
        let (funcs, inner) = if inner.is_empty() && p.numer.is_one() {
            (Vec::new(), num.to_vec())
        } else {
            (funcs, inner)
        };
        let top = self.fraction_part(&p.numer, &inner);
        let bottom = self.fraction_part(&p.denom, den);
        let mut parts = vec![Doc::new(self.frac(&top, &bottom), Prec::Mul)];
        parts.extend(funcs.iter().map(|f| self.factor(f)));
        self.join(parts)
    }

    /// The numerator or denominator of a fraction: a lone factor needs no brackets there.
    fn fraction_part(&self, coeff: &BigInt, factors: &[&Factor]) -> String {
        if let ([f], true) = (factors, coeff.is_one()) {
            return self.power(&f.base, &f.exp).text;
        }
        let mut parts = self.coefficient(coeff, factors.is_empty());
        parts.extend(factors.iter().map(|f| self.factor(f)));
        self.join(parts).text
    }

    /// The coefficient as a factor list: empty for 1 unless it is all there is.
    fn coefficient(&self, n: &BigInt, alone: bool) -> Vec<Doc> {
        if n.is_one() && !alone {
            Vec::new()
        } else {
            vec![Doc::atom(self.integer(n))]
        }
    }

    /// Juxtaposes factors.
    fn join(&self, parts: Vec<Doc>) -> Doc {
        let n = parts.len();
        if n == 0 {
            return Doc::atom(self.integer(&BigInt::one()));
        }
        let mut out = String::new();
        let mut prec = Prec::Atom;
        for (i, d) in parts.into_iter().enumerate() {
            if i > 0 {
                out.push_str(self.times(&d.text));
            }
            out.push_str(&d.text);
            prec = d.prec;
        }
        if n == 1 {
            Doc::new(out, prec)
        } else {
            Doc::new(self.group(out), Prec::Mul)
        }
    }
}

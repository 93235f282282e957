//! The LaTeX printer: math-mode text that reads like a textbook.
//!
//! Display choices, all made here and none in storage:
//! - **Sums** read highest derivative first: terms containing a derivative of a coordinate (a
//!   name that appears with primes anywhere in what is printed) come first, by descending
//!   primes, then terms containing the coordinate itself, then the rest; within each group
//!   positive terms come before negative ones, and a constant comes last. So `m x'' + k x`
//!   prints as `m \ddot{x} + k x` and `553 - 400 pi^2` keeps its reading order.
//! - **Products** show the number first, then π and numeric radicals, then parameters (plain
//!   names before subscripted ones, so `2 \zeta \omega_{n}`), then time, then the coordinate,
//!   then bracketed sums, then exponentials and trigonometric functions.
//! - **Quotients** use `\frac`. Without a symbolic denominator the coefficient is its own
//!   fraction (`\frac{204}{25} t`, `\frac{\sqrt{553}}{5}`); with one, functions stand after
//!   the fraction (`\frac{F_{0}}{k} \cos\left(\omega t\right)`).

use super::names::{greek_latex, split_name};
use super::prec::{bracketed, parenthesize, Brackets, Doc, Prec};
use super::shape::{
    is_half, reading_order, signed_terms, unit_root, Factor, Product, ReadingOrder,
};
use crate::expr::{Expr, Func, Node, Rational, Symbol};
use num_bigint::BigInt;
use num_traits::{One, Signed};
use std::collections::BTreeSet;
use std::rc::Rc;

/// The settings table of the LaTeX printer.
struct LatexSettings {
    /// Brackets that grow with their content.
    brackets: Brackets,
    /// Between two factors.
    juxtapose: &'static str,
    /// Between two factors when the second starts with a digit.
    numeric_times: &'static str,
    /// The constant π.
    pi: &'static str,
    /// Put functions after the fraction when there is a symbolic denominator.
    funcs_after_fraction: bool,
    /// Print `sin(u)^2` as `\sin^{2}\left(u\right)`.
    trig_power_on_name: bool,
    /// Print a rational exponent as `3/2` rather than `\frac{3}{2}`.
    slash_exponents: bool,
}

const SETTINGS: LatexSettings = LatexSettings {
    brackets: Brackets {
        open: "\\left(",
        close: "\\right)",
    },
    juxtapose: " ",
    numeric_times: " \\cdot ",
    pi: "\\pi",
    funcs_after_fraction: true,
    trig_power_on_name: true,
    slash_exponents: true,
};

/// Prints expressions as LaTeX math.
pub(crate) struct LatexPrinter {
    s: &'static LatexSettings,
    /// Names that appear with primes somewhere in what is printed.
    coordinates: BTreeSet<String>,
    /// The reading order of the names, from the derivation being printed.
    order: Rc<ReadingOrder>,
}

impl LatexPrinter {
    /// A printer for one equation or expression: the coordinates are the names that appear
    /// with primes in any of `exprs`.
    pub(crate) fn for_exprs(exprs: &[&Expr]) -> LatexPrinter {
        let mut coordinates = BTreeSet::new();
        for e in exprs {
            primed_names(e, &mut coordinates);
        }
        LatexPrinter {
            s: &SETTINGS,
            coordinates,
            order: reading_order(),
        }
    }

    /// The LaTeX of `e` with its precedence.
    pub(crate) fn print(&self, e: &Expr) -> Doc {
        match e.node() {
            Node::Num(q) => self.num(q),
            Node::Pi => self.pi(),
            Node::Sym(s) => self.sym(s),
            Node::Add(ts) => self.add(ts),
            Node::Mul(_) => self.mul(e),
            Node::Pow(b, x) => self.pow(e, b, x),
            Node::Func(f, u) => self.func(*f, u),
        }
    }

    fn num(&self, q: &Rational) -> Doc {
        let magnitude = if q.is_integer() {
            Doc::atom(q.numer().abs().to_string())
        } else {
            Doc::new(
                format!("\\frac{{{}}}{{{}}}", q.numer().abs(), q.denom()),
                Prec::Mul,
            )
        };
        if q.is_negative() {
            magnitude.negated()
        } else {
            magnitude
        }
    }

    fn pi(&self) -> Doc {
        Doc::atom(self.s.pi)
    }

    fn sym(&self, s: &Symbol) -> Doc {
        let parts = split_name(s.name());
        let base = piece(parts.base);
        let mut out = match s.primes() {
            1 => format!("\\dot{{{base}}}"),
            2 => format!("\\ddot{{{base}}}"),
            _ => base,
        };
        if !parts.subs.is_empty() {
            let subs: Vec<String> = parts.subs.iter().map(|p| piece(p)).collect();
            out.push_str(&format!("_{{{}}}", subs.join(",")));
        }
        if s.primes() >= 3 {
            out.push_str(&format!("^{{({})}}", s.primes()));
            return Doc::new(out, Prec::Pow);
        }
        Doc::atom(out)
    }

    fn add(&self, terms: &[Expr]) -> Doc {
        let ordered = self.order.sorted_terms(terms, &self.coordinates);
        let mut out = String::new();
        for (sign, p) in signed_terms(ordered) {
            out.push_str(sign);
            out.push_str(&parenthesize(self.product(&p), Prec::Mul, self.s.brackets));
        }
        Doc::new(out, Prec::Add)
    }

    fn mul(&self, e: &Expr) -> Doc {
        self.product(&Product::of(e))
    }

    fn pow(&self, e: &Expr, b: &Expr, x: &Expr) -> Doc {
        let p = Product::of(e);
        if p.den.is_empty() {
            self.power(b, x)
        } else {
            self.product(&p)
        }
    }

    fn func(&self, f: Func, u: &Expr) -> Doc {
        let arg = self.print(u).text;
        match trig_command(f) {
            Some(name) => Doc::atom(format!(
                "{name}{}{arg}{}",
                self.s.brackets.open, self.s.brackets.close
            )),
            None => Doc::new(format!("e^{{{arg}}}"), Prec::Pow),
        }
    }

    /// `base ^ exp` for an exponent that does not read as negative.
    fn power(&self, base: &Expr, exp: &Expr) -> Doc {
        if exp.is_one() {
            return self.print(base);
        }
        if let Some(n) = unit_root(exp) {
            let radicand = self.print(base).text;
            return if is_half(exp) {
                Doc::atom(format!("\\sqrt{{{radicand}}}"))
            } else {
                Doc::atom(format!("\\sqrt[{n}]{{{radicand}}}"))
            };
        }
        if let (Node::Func(f, u), Some(q)) = (base.node(), exp.as_num()) {
            if let (Some(name), true) = (trig_command(*f), self.s.trig_power_on_name) {
                if q.is_integer() {
                    let arg = self.print(u).text;
                    return Doc::atom(format!(
                        "{name}^{{{}}}{}{arg}{}",
                        q.numer(),
                        self.s.brackets.open,
                        self.s.brackets.close
                    ));
                }
            }
        }
        let b = parenthesize(self.print(base), Prec::Atom, self.s.brackets);
        let x = match exp.as_num() {
            Some(q) if self.s.slash_exponents && !q.is_integer() => {
                format!("{}/{}", q.numer(), q.denom())
            }
            _ => self.print(exp).text,
        };
        Doc::new(format!("{b}^{{{x}}}"), Prec::Pow)
    }

    fn sorted<'a>(&self, fs: &'a [Factor]) -> Vec<&'a Factor> {
        self.order.sorted(fs, &self.coordinates)
    }

    fn factor(&self, f: &Factor) -> Doc {
        bracketed(self.power(&f.base, &f.exp), Prec::Pow, self.s.brackets)
    }

    fn product(&self, p: &Product) -> Doc {
        let num = self.sorted(&p.num);
        let den = self.sorted(&p.den);
        let doc = if den.is_empty() {
            self.scaled(p, &num)
        } else {
            self.fraction(p, &num, &den)
        };
        if p.negative {
            doc.negated()
        } else {
            doc
        }
    }

    /// A product without a symbolic denominator: `\frac{3 \sqrt{2}}{4} x \cos\left(t\right)`.
    fn scaled(&self, p: &Product, num: &[&Factor]) -> Doc {
        let (numeric, rest): (Vec<&Factor>, Vec<&Factor>) = num.iter().partition(|f| {
            self.order.factor_rank(f, &self.coordinates).0 <= 1 && !f.exp.contains_where(&|_| true)
        });
        let mut parts: Vec<Doc> = Vec::new();
        let alone = numeric.is_empty() && (rest.is_empty() || !p.integer_coeff());
        let mut top = coefficient(&p.numer, alone);
        top.extend(numeric.iter().map(|f| self.factor(f)));
        if p.integer_coeff() {
            parts.extend(top);
        } else {
            let top = self.join(top).text;
            parts.push(Doc::new(
                format!("\\frac{{{top}}}{{{}}}", p.denom),
                Prec::Mul,
            ));
        }
        parts.extend(rest.iter().map(|f| self.factor(f)));
        self.join(parts)
    }

    /// A product with a symbolic denominator: `\frac{F_{0}}{k} \cos\left(\omega t\right)`.
    fn fraction(&self, p: &Product, num: &[&Factor], den: &[&Factor]) -> Doc {
        let (funcs, inner): (Vec<&Factor>, Vec<&Factor>) = if self.s.funcs_after_fraction {
            num.iter()
                .partition(|f| matches!(f.base.node(), Node::Func(..)))
        } else {
            (Vec::new(), num.to_vec())
        };
        let (funcs, inner) = if inner.is_empty() && p.numer.is_one() {
            (Vec::new(), num.to_vec())
        } else {
            (funcs, inner)
        };
        let top = self.fraction_part(&p.numer, &inner);
        let bottom = self.fraction_part(&p.denom, den);
        let frac = format!("\\frac{{{top}}}{{{bottom}}}");
        let mut parts = vec![Doc::new(frac, Prec::Mul)];
        parts.extend(funcs.iter().map(|f| self.factor(f)));
        self.join(parts)
    }

    /// The numerator or denominator of a `\\frac`: a lone factor needs no brackets there.
    fn fraction_part(&self, coeff: &BigInt, factors: &[&Factor]) -> String {
        if let ([f], true) = (factors, coeff.is_one()) {
            return self.power(&f.base, &f.exp).text;
        }
        let mut parts = coefficient(coeff, factors.is_empty());
        parts.extend(factors.iter().map(|f| self.factor(f)));
        self.join(parts).text
    }

    /// Juxtaposes factors, with `\cdot` before one that starts with a digit.
    fn join(&self, parts: Vec<Doc>) -> Doc {
        let n = parts.len();
        let mut out = String::new();
        let mut prec = Prec::Atom;
        for (i, d) in parts.into_iter().enumerate() {
            if i > 0 {
                let numeric = d.text.starts_with(|c: char| c.is_ascii_digit());
                out.push_str(if numeric {
                    self.s.numeric_times
                } else {
                    self.s.juxtapose
                });
            }
            out.push_str(&d.text);
            prec = d.prec;
        }
        match n {
            0 => Doc::atom("1"),
            1 => Doc::new(out, prec),
            _ => Doc::new(out, Prec::Mul),
        }
    }
}

/// Adds the names that appear with primes in `e` to `out`.
fn primed_names(e: &Expr, out: &mut BTreeSet<String>) {
    match e.node() {
        Node::Num(_) | Node::Pi => {}
        Node::Sym(s) => {
            if s.primes() > 0 && !out.contains(s.name()) {
                out.insert(s.name().to_string());
            }
        }
        Node::Add(cs) | Node::Mul(cs) => cs.iter().for_each(|c| primed_names(c, out)),
        Node::Pow(b, x) => {
            primed_names(b, out);
            primed_names(x, out);
        }
        Node::Func(_, u) => primed_names(u, out),
    }
}

/// The coefficient as a factor list: empty for 1 unless it is all there is.
fn coefficient(n: &BigInt, alone: bool) -> Vec<Doc> {
    if n.is_one() && !alone {
        Vec::new()
    } else {
        vec![Doc::atom(n.to_string())]
    }
}

/// The command of a trigonometric function; `None` for the exponential.
fn trig_command(f: Func) -> Option<&'static str> {
    match f {
        Func::Sin => Some("\\sin"),
        Func::Cos => Some("\\cos"),
        Func::Tan => Some("\\tan"),
        Func::Exp => None,
    }
}

/// One piece of a name: a Greek letter, digits, one letter, or upright text.
fn piece(p: &str) -> String {
    if let Some(tex) = greek_latex(p) {
        return tex.to_string();
    }
    let mut chars = p.chars();
    let single_letter =
        matches!((chars.next(), chars.next()), (Some(c), None) if c.is_ascii_alphabetic());
    if single_letter || (!p.is_empty() && p.bytes().all(|b| b.is_ascii_digit())) {
        return p.to_string();
    }
    format!("\\mathrm{{{}}}", escape(p))
}

/// Escapes the characters that are special to LaTeX.
pub(crate) fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '\\' => out.push_str("\\backslash{}"),
            '{' | '}' | '#' | '$' | '%' | '&' | '_' => {
                out.push('\\');
                out.push(c);
            }
            '^' => out.push_str("\\hat{}"),
            '~' => out.push_str("\\sim{}"),
            _ => out.push(c),
        }
    }
    out
}

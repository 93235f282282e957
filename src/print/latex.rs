//! The LaTeX printer: math-mode text that reads like a textbook.
//!
//! The layout (reading order, coefficients, fractions) is [`MathTarget`]'s, shared with the
//! MathML printer; this file says how LaTeX writes each piece: `\frac`, `\sqrt`, `\dot{x}`,
//! `\left( \right)`, and `\cdot` between two factors when the second starts with a digit.

use super::math::MathTarget;
use super::prec::{Brackets, Doc, Prec};
use super::shape::{reading_order, ReadingOrder};
use crate::expr::{Expr, Func, Node, Rational, Symbol};
use crate::format::escape::escape_latex_math;
use crate::format::names::{greek_latex, split_name};
use num_bigint::BigInt;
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
}

const SETTINGS: LatexSettings = LatexSettings {
    brackets: Brackets {
        open: "\\left(",
        close: "\\right)",
    },
    juxtapose: " ",
    numeric_times: " \\cdot ",
    pi: "\\pi",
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
}

impl MathTarget for LatexPrinter {
    fn order(&self) -> &ReadingOrder {
        &self.order
    }

    fn coordinates(&self) -> &BTreeSet<String> {
        &self.coordinates
    }

    fn integer(&self, n: &BigInt) -> String {
        n.to_string()
    }

    fn frac(&self, top: &str, bottom: &str) -> String {
        format!("\\frac{{{top}}}{{{bottom}}}")
    }

    fn pi(&self) -> &'static str {
        self.s.pi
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

    fn root(&self, radicand: &str, n: &BigInt, square: bool) -> Doc {
        if square {
            Doc::atom(format!("\\sqrt{{{radicand}}}"))
        } else {
            Doc::atom(format!("\\sqrt[{n}]{{{radicand}}}"))
        }
    }

    fn trig_power(&self, f: Func, n: &BigInt, u: &Expr) -> Option<Doc> {
        let name = trig_command(f)?;
        let arg = self.print(u).text;
        Some(Doc::atom(format!(
            "{name}^{{{n}}}{}{arg}{}",
            self.s.brackets.open, self.s.brackets.close
        )))
    }

    fn superscript(&self, base: &str, exp: &str) -> Doc {
        Doc::new(format!("{base}^{{{exp}}}"), Prec::Pow)
    }

    fn slash(&self, q: &Rational) -> String {
        format!("{}/{}", q.numer(), q.denom())
    }

    fn sign(&self, sign: &'static str) -> &'static str {
        sign
    }

    fn brackets_for(&self, _inner: &str) -> Brackets {
        self.s.brackets
    }

    fn times(&self, next: &str) -> &'static str {
        if next.starts_with(|c: char| c.is_ascii_digit()) {
            self.s.numeric_times
        } else {
            self.s.juxtapose
        }
    }

    fn group(&self, seq: String) -> String {
        seq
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
    format!("\\mathrm{{{}}}", escape_latex_math(p))
}

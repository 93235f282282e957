//! The JavaScript printer: a `Number` expression for code in strict mode, with symbols named
//! by [`js_ident`].
//!
//! Target quirks live in data: the `Math` function of each node kind, the name of π, the
//! suffixes for time derivatives and the reserved words. Brackets come from the tree through
//! the shared precedence table. Powers are printed as calls (`Math.pow(x, 2)`,
//! `Math.sqrt(u)`), never with `**`, whose precedence against unary minus is a syntax error
//! in JavaScript (`-x ** 2`). Every call is an atom, so `-Math.pow(x, 2)` is `-(x^2)`.
//!
//! Literals are decimal integers (exact below 2^53; larger ones are the nearest double in
//! exponent form), and a rational coefficient is a bracketed quotient `(204 / 25)`, which is
//! correctly rounded, as in the Rust printer.

use super::names::greek_ascii;
use super::prec::{bracketed, parenthesize, Doc, Prec, ROUND};
use super::shape::{constant_last, is_half, signed_terms, Factor, Product};
use crate::expr::{Expr, Func, Node, Rational, Symbol};
use num_bigint::BigInt;
use num_traits::{One, Signed, ToPrimitive};

/// The settings table of the JavaScript printer.
struct JsSettings {
    /// The name of π.
    pi: &'static str,
    /// The `Math` function of each function.
    functions: &'static [(Func, &'static str)],
    /// The square root.
    sqrt: &'static str,
    /// A power.
    pow: &'static str,
    /// Identifier suffixes for 1 and 2 time derivatives; more are `_d3`, `_d4`, ...
    prime_suffixes: [&'static str; 2],
    /// Names that cannot be bindings in strict-mode code, or that the printed code itself
    /// needs (`Math`); a symbol named so gets a trailing underscore.
    reserved: &'static [&'static str],
}

const SETTINGS: JsSettings = JsSettings {
    pi: "Math.PI",
    functions: &[
        (Func::Sin, "Math.sin"),
        (Func::Cos, "Math.cos"),
        (Func::Tan, "Math.tan"),
        (Func::Exp, "Math.exp"),
    ],
    sqrt: "Math.sqrt",
    pow: "Math.pow",
    prime_suffixes: ["_dot", "_ddot"],
    reserved: &[
        // Keywords and reserved words (strict mode included).
        "await",
        "break",
        "case",
        "catch",
        "class",
        "const",
        "continue",
        "debugger",
        "default",
        "delete",
        "do",
        "else",
        "enum",
        "export",
        "extends",
        "false",
        "finally",
        "for",
        "function",
        "if",
        "implements",
        "import",
        "in",
        "instanceof",
        "interface",
        "let",
        "new",
        "null",
        "package",
        "private",
        "protected",
        "public",
        "return",
        "static",
        "super",
        "switch",
        "this",
        "throw",
        "true",
        "try",
        "typeof",
        "var",
        "void",
        "while",
        "with",
        "yield",
        // Not bindable in strict mode.
        "arguments",
        "eval",
        // Globals the printed code reads or that would change meaning if shadowed.
        "Infinity",
        "Math",
        "NaN",
        "undefined",
    ],
};

/// The largest magnitude whose integer literal is exact in a double (2^53).
const EXACT_BITS: u64 = 53;

/// Prints expressions as JavaScript.
pub(crate) struct JsPrinter {
    s: &'static JsSettings,
}

impl JsPrinter {
    /// The printer with the default settings.
    pub(crate) fn new() -> JsPrinter {
        JsPrinter { s: &SETTINGS }
    }

    /// The JavaScript text of `e` with its precedence.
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
            Doc::atom(literal(&q.numer().abs()))
        } else {
            Doc::new(
                format!("{} / {}", literal(&q.numer().abs()), literal(q.denom())),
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
        Doc::atom(ident(self.s, s))
    }

    fn add(&self, terms: &[Expr]) -> Doc {
        let ordered = constant_last(terms);
        let mut out = String::new();
        for (sign, p) in signed_terms(ordered) {
            out.push_str(sign);
            out.push_str(&parenthesize(self.product(&p), Prec::Mul, ROUND));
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
        let name = self
            .s
            .functions
            .iter()
            .find(|(g, _)| *g == f)
            .map_or(f.name(), |(_, m)| *m);
        Doc::atom(format!("{name}({})", self.print(u).text))
    }

    /// `base ^ exp` for an exponent that does not read as negative.
    fn power(&self, base: &Expr, exp: &Expr) -> Doc {
        if exp.is_one() {
            return self.print(base);
        }
        let b = self.print(base).text;
        if is_half(exp) {
            return Doc::atom(format!("{}({b})", self.s.sqrt));
        }
        let x = self.print(exp).text;
        Doc::atom(format!("{}({b}, {x})", self.s.pow))
    }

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
                num.push(Doc::atom(literal(&p.numer)));
            }
        } else if p.num.is_empty() {
            num.push(Doc::atom(literal(&p.numer)));
            den.push(Doc::atom(literal(&p.denom)));
        } else {
            num.push(Doc::atom(format!(
                "({} / {})",
                literal(&p.numer),
                literal(&p.denom)
            )));
        }
        num.extend(p.num.iter().map(|f| self.factor(f)));
        den.extend(p.den.iter().map(|f| self.factor(f)));
        let top = join(num);
        let doc = match den.len() {
            0 => top,
            1 => {
                let bottom = den.into_iter().next().map(|d| d.text).unwrap_or_default();
                let top = parenthesize(top, Prec::Mul, ROUND);
                Doc::new(format!("{top} / {bottom}"), Prec::Mul)
            }
            _ => {
                let top = parenthesize(top, Prec::Mul, ROUND);
                Doc::new(format!("{top} / ({})", join(den).text), Prec::Mul)
            }
        };
        if p.negative {
            doc.negated()
        } else {
            doc
        }
    }
}

fn join(parts: Vec<Doc>) -> Doc {
    match parts.len() {
        0 => Doc::atom("1"),
        1 => parts.into_iter().next().unwrap_or_else(|| Doc::atom("1")),
        _ => {
            let texts: Vec<String> = parts.into_iter().map(|d| d.text).collect();
            Doc::new(texts.join(" * "), Prec::Mul)
        }
    }
}

/// A literal for a non-negative integer: exact below 2^53, else the nearest double in its
/// shortest exponent form (`Infinity` beyond the largest double).
fn literal(n: &BigInt) -> String {
    if n.bits() <= EXACT_BITS {
        return n.to_string();
    }
    match n.to_f64() {
        Some(v) if v.is_finite() => format!("{v:e}"),
        _ => "Infinity".to_string(),
    }
}

/// The JavaScript identifier of a symbol.
///
/// Letters, digits, `_` and `$` are kept as they are (the input language never writes `$`, so
/// emitters can name their own bindings with it without a clash). A Greek letter is spelled out
/// (`ω` gives `omega`) and any other character becomes `_`. A name with no letter or starting
/// with a digit gets the prefix `v_`. Primes become suffixes (`x'` is `x_dot`, `x''` is
/// `x_ddot`, three primes `x_d3`). A reserved word gets a trailing underscore (`class` gives
/// `class_`, `Math` gives `Math_`).
pub fn js_ident(sym: &Symbol) -> String {
    ident(&SETTINGS, sym)
}

fn ident(s: &JsSettings, sym: &Symbol) -> String {
    let mut out = String::new();
    for c in sym.name().chars() {
        if c.is_ascii_alphanumeric() || c == '_' || c == '$' {
            out.push(c);
        } else if let Some(name) = greek_ascii(c) {
            out.push_str(name);
        } else {
            out.push('_');
        }
    }
    let no_letter = !out.bytes().any(|b| b.is_ascii_alphabetic() || b == b'$');
    if no_letter || out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert_str(0, "v_");
    }
    match sym.primes() {
        0 => {}
        1 => out.push_str(s.prime_suffixes[0]),
        2 => out.push_str(s.prime_suffixes[1]),
        n => out.push_str(&format!("_d{n}")),
    }
    if s.reserved.contains(&out.as_str()) {
        out.push('_');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse::parse_expr;

    fn js(src: &str) -> String {
        let e = parse_expr(src).unwrap_or_else(|err| panic!("{src}: {err:?}"));
        JsPrinter::new().print(&e).text
    }

    #[test]
    fn golden() {
        let cases: &[(&str, &str)] = &[
            ("x", "x"),
            ("omega_n", "omega_n"),
            ("x'", "x_dot"),
            ("x''", "x_ddot"),
            ("x'''", "x_d3"),
            ("8.16*t", "(204 / 25) * t"),
            ("-2/3", "-2 / 3"),
            ("2*pi", "2 * Math.PI"),
            ("sqrt(k/m)", "Math.sqrt(k / m)"),
            ("sqrt(553)/5", "(1 / 5) * Math.sqrt(553)"),
            ("x^2", "Math.pow(x, 2)"),
            ("-x^2", "-Math.pow(x, 2)"),
            ("(-x)^3", "-Math.pow(x, 3)"),
            ("(x - 1)^3", "Math.pow(x - 1, 3)"),
            ("x^(-2)", "1 / Math.pow(x, 2)"),
            ("x^(1/3)", "Math.pow(x, 1 / 3)"),
            ("F0*cos(omega*t)", "F0 * Math.cos(omega * t)"),
            (
                "f0/(omega_n^2 - omega^2)",
                "f0 / (-Math.pow(omega, 2) + Math.pow(omega_n, 2))",
            ),
            ("-x*(r - 1)", "-x * (r - 1)"),
            ("x - (y - z)", "x - y + z"),
            ("exp(-t/tau)", "Math.exp(-t / tau)"),
            ("tan(x)/(x*y)", "Math.tan(x) / (x * y)"),
            ("2^50", "1125899906842624"),
            ("2^60", "1.152921504606847e18"),
            ("2^70", "1.1805916207174113e21"),
        ];
        let failures: Vec<String> = cases
            .iter()
            .filter_map(|(src, want)| {
                let got = js(src);
                (got != *want).then(|| format!("{src:?}\n   want {want}\n    got {got}"))
            })
            .collect();
        assert!(failures.is_empty(), "\n{}", failures.join("\n"));
    }

    #[test]
    fn identifiers() {
        let cases: &[(&str, u8, &str)] = &[
            ("class", 0, "class_"),
            ("Math", 0, "Math_"),
            ("eval", 0, "eval_"),
            ("ω", 0, "omega"),
            ("θ", 2, "theta_ddot"),
            ("$h", 0, "$h"),
            ("self", 0, "self"),
        ];
        for (name, primes, want) in cases {
            assert_eq!(js_ident(&Symbol::with_primes(name, *primes)), *want);
        }
    }
}

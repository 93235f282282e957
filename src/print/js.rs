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

use super::code::{identifier, CodeTarget, IdentRules};
use super::prec::Doc;
use super::shape::is_half;
use crate::expr::{Expr, Func, Symbol};
use num_bigint::BigInt;
use num_traits::ToPrimitive;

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
    /// How a symbol is named: `$` is kept, and the reserved words are those that cannot be
    /// bindings in strict-mode code, or that the printed code itself needs (`Math`).
    idents: IdentRules,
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
    idents: IdentRules {
        also_keep: &['$'],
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
    },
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
}

impl CodeTarget for JsPrinter {
    fn literal(&self, n: &BigInt) -> String {
        literal(n)
    }

    fn one(&self) -> &'static str {
        "1"
    }

    fn pi(&self) -> &'static str {
        self.s.pi
    }

    fn ident(&self, s: &Symbol) -> String {
        identifier(&self.s.idents, s)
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

    fn raise(&self, base: &Expr, exp: &Expr) -> Doc {
        let b = self.print(base).text;
        if is_half(exp) {
            return Doc::atom(format!("{}({b})", self.s.sqrt));
        }
        let x = self.print(exp).text;
        Doc::atom(format!("{}({b}, {x})", self.s.pow))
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
    identifier(&SETTINGS.idents, sym)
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

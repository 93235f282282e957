//! The Rust printer: an `f64` expression that compiles cleanly inside a function whose
//! parameters are the symbols, named by [`rust_ident`].
//!
//! Target quirks live in data: the method name of each function, the path of π, the suffixes
//! for time derivatives and the reserved words. Brackets come from the tree through the shared
//! precedence table, which knows that a method call binds tighter than unary minus: `-x.powi(2)`
//! is `-(x^2)`, and the power of `-x` is printed `(-x).powi(2)`. Only needed brackets are
//! printed, so neither rustc's `unused_parens` nor clippy's `double_parens` fires.
//!
//! Every literal is an `f64` literal (`2.0`). A method receiver built only from literals would
//! have an ambiguous float type, so its literals carry a suffix: `2.0_f64.sqrt()`.

use super::code::{identifier, CodeTarget, IdentRules};
use super::prec::{parenthesize, Doc, Prec, ROUND};
use super::shape::is_half;
use crate::expr::{Expr, Func, Node, Symbol};
use num_bigint::BigInt;
use num_traits::ToPrimitive;

/// The settings table of the Rust printer.
struct RustSettings {
    /// The path of π.
    pi: &'static str,
    /// The `f64` method of each function.
    methods: &'static [(Func, &'static str)],
    /// The suffix of a literal in an untyped receiver.
    literal_suffix: &'static str,
    /// How a symbol is named; the reserved words are those that cannot be identifiers.
    idents: IdentRules,
}

const SETTINGS: RustSettings = RustSettings {
    pi: "std::f64::consts::PI",
    methods: &[
        (Func::Sin, "sin"),
        (Func::Cos, "cos"),
        (Func::Tan, "tan"),
        (Func::Exp, "exp"),
    ],
    literal_suffix: "_f64",
    idents: IdentRules {
        also_keep: &[],
        prime_suffixes: ["_dot", "_ddot"],
        reserved: &[
            // Strict keywords.
            "as",
            "async",
            "await",
            "break",
            "const",
            "continue",
            "crate",
            "dyn",
            "else",
            "enum",
            "extern",
            "false",
            "fn",
            "for",
            "if",
            "impl",
            "in",
            "let",
            "loop",
            "match",
            "mod",
            "move",
            "mut",
            "pub",
            "ref",
            "return",
            "self",
            "Self",
            "static",
            "struct",
            "super",
            "trait",
            "true",
            "type",
            "unsafe",
            "use",
            "where",
            "while",
            // Reserved for future use.
            "abstract",
            "become",
            "box",
            "do",
            "final",
            "gen",
            "macro",
            "override",
            "priv",
            "try",
            "typeof",
            "unsized",
            "virtual",
            "yield",
            // Weak keywords, kept out to stay unambiguous.
            "macro_rules",
            "raw",
            "safe",
            "union",
        ],
    },
};

/// The largest magnitude whose integer literal is exact in `f64` (2^53).
const EXACT_BITS: u64 = 53;

/// Prints expressions as Rust `f64` expressions.
pub(crate) struct RustPrinter {
    s: &'static RustSettings,
    /// Give every literal an explicit `f64` suffix.
    typed: bool,
}

impl RustPrinter {
    /// The printer with the default settings.
    pub(crate) fn new() -> RustPrinter {
        RustPrinter {
            s: &SETTINGS,
            typed: false,
        }
    }
}

impl CodeTarget for RustPrinter {
    /// An `f64` literal for a non-negative integer: exact below 2^53, else the nearest `f64`
    /// in its shortest form (so clippy's `excessive_precision` stays quiet).
    fn literal(&self, n: &BigInt) -> String {
        let suffix = if self.typed {
            self.s.literal_suffix
        } else {
            ""
        };
        if n.bits() <= EXACT_BITS {
            return format!("{n}.0{suffix}");
        }
        match n.to_f64() {
            Some(v) if v.is_finite() => format!("{v:e}{suffix}"),
            _ => "f64::INFINITY".to_string(),
        }
    }

    fn one(&self) -> &'static str {
        "1.0"
    }

    fn pi(&self) -> &'static str {
        self.s.pi
    }

    fn ident(&self, s: &Symbol) -> String {
        identifier(&self.s.idents, s)
    }

    fn func(&self, f: Func, u: &Expr) -> Doc {
        let method = self
            .s
            .methods
            .iter()
            .find(|(g, _)| *g == f)
            .map_or(f.name(), |(_, m)| *m);
        self.call(u, method, "")
    }

    fn raise(&self, base: &Expr, exp: &Expr) -> Doc {
        if is_half(exp) {
            return self.call(base, "sqrt", "");
        }
        let untyped = RustPrinter {
            s: self.s,
            typed: false,
        };
        match exp.as_num() {
            Some(q) if q.is_integer() => match q.numer().to_i32() {
                Some(n) => self.call(base, "powi", &n.to_string()),
                None => self.call(base, "powf", &untyped.print(exp).text),
            },
            _ => self.call(base, "powf", &untyped.print(exp).text),
        }
    }

    /// `-2.0_f64.sqrt()` is `-(2.0_f64.sqrt())`, but reads as `(-2.0).sqrt()`, and clippy's
    /// `precedence` lint says so: a leading literal method call is bracketed.
    fn negated_product(&self, doc: Doc) -> Doc {
        if starts_with_literal_call(&doc.text) {
            return Doc::new(format!("-({})", doc.text), Prec::Neg);
        }
        doc.negated()
    }
}

impl RustPrinter {
    /// `receiver.method(args)`.
    fn call(&self, receiver: &Expr, method: &str, args: &str) -> Doc {
        let typed = self.typed || !has_typed_leaf(receiver);
        let inner = RustPrinter { s: self.s, typed };
        let r = parenthesize(inner.print(receiver), Prec::Pow, ROUND);
        Doc::new(format!("{r}.{method}({args})"), Prec::Pow)
    }
}

/// True if the text starts with a numeric literal followed by a method call.
fn starts_with_literal_call(text: &str) -> bool {
    let lit = text
        .bytes()
        .take_while(|b| b.is_ascii_alphanumeric() || *b == b'.' || *b == b'_')
        .count();
    text.starts_with(|c: char| c.is_ascii_digit()) && text[..lit].matches('.').count() >= 2
}

/// True if a symbol or π occurs, so that the type of the whole is known to be `f64`.
fn has_typed_leaf(e: &Expr) -> bool {
    match e.node() {
        Node::Num(_) => false,
        Node::Pi | Node::Sym(_) => true,
        Node::Add(cs) | Node::Mul(cs) => cs.iter().any(has_typed_leaf),
        Node::Pow(b, x) => has_typed_leaf(b) || has_typed_leaf(x),
        Node::Func(_, u) => has_typed_leaf(u),
    }
}

/// The Rust identifier of a symbol.
///
/// Letters, digits and `_` are kept as they are (nothing is lowercased, so `M` and `m` stay
/// apart; callers that emit code with capitalised names allow `non_snake_case`). A Greek
/// letter is spelled out (`ω` gives `omega`) and any other character becomes `_`. A name with
/// no letter or starting with a digit gets the prefix `v_`. Primes become suffixes (`x'` is
/// `x_dot`, `x''` is `x_ddot`, three primes `x_d3`). A reserved word gets a trailing
/// underscore (`type` gives `type_`; `r#` would not do, because `r#self` is invalid).
///
/// Distinct symbols can share an identifier (`x'` and a symbol named `x_dot`); callers that
/// bind every symbol of an expression should check for that.
pub fn rust_ident(sym: &Symbol) -> String {
    identifier(&SETTINGS.idents, sym)
}

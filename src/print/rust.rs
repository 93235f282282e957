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

use super::names::greek_ascii;
use super::prec::{bracketed, parenthesize, Doc, Prec, ROUND};
use super::shape::{constant_last, is_half, signed_terms, Factor, Product};
use crate::expr::{Expr, Func, Node, Rational, Symbol};
use num_bigint::BigInt;
use num_traits::{One, Signed, ToPrimitive};

/// The settings table of the Rust printer.
struct RustSettings {
    /// The path of π.
    pi: &'static str,
    /// The `f64` method of each function.
    methods: &'static [(Func, &'static str)],
    /// The suffix of a literal in an untyped receiver.
    literal_suffix: &'static str,
    /// Identifier suffixes for 1 and 2 time derivatives; more are `_d3`, `_d4`, ...
    prime_suffixes: [&'static str; 2],
    /// Words that cannot be identifiers; a symbol named so gets a trailing underscore.
    reserved: &'static [&'static str],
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

    /// The Rust text of `e` with its precedence.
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
        let method = self
            .s
            .methods
            .iter()
            .find(|(g, _)| *g == f)
            .map_or(f.name(), |(_, m)| *m);
        self.call(u, method, "")
    }

    /// `receiver.method(args)`.
    fn call(&self, receiver: &Expr, method: &str, args: &str) -> Doc {
        let typed = self.typed || !has_typed_leaf(receiver);
        let inner = RustPrinter { s: self.s, typed };
        let r = parenthesize(inner.print(receiver), Prec::Pow, ROUND);
        Doc::new(format!("{r}.{method}({args})"), Prec::Pow)
    }

    /// `base ^ exp` for an exponent that does not read as negative.
    fn power(&self, base: &Expr, exp: &Expr) -> Doc {
        if exp.is_one() {
            return self.print(base);
        }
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

    fn factor(&self, f: &Factor) -> Doc {
        bracketed(self.power(&f.base, &f.exp), Prec::Pow, ROUND)
    }

    /// `[-] [coefficient *] numerator [/ denominator]`, with a rational coefficient in
    /// brackets: `(204.0 / 25.0) * t`, but `3.0 / (4.0 * x)` when nothing else is on top.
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
        if !p.negative {
            return doc;
        }
        // `-2.0_f64.sqrt()` is `-(2.0_f64.sqrt())`, but reads as `(-2.0).sqrt()`, and
        // clippy's `precedence` lint says so: bracket a leading literal method call.
        if starts_with_literal_call(&doc.text) {
            return Doc::new(format!("-({})", doc.text), Prec::Neg);
        }
        doc.negated()
    }
}

fn join(parts: Vec<Doc>) -> Doc {
    match parts.len() {
        0 => Doc::atom("1.0"),
        1 => parts.into_iter().next().unwrap_or_else(|| Doc::atom("1.0")),
        _ => {
            let texts: Vec<String> = parts.into_iter().map(|d| d.text).collect();
            Doc::new(texts.join(" * "), Prec::Mul)
        }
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
    ident(&SETTINGS, sym)
}

fn ident(s: &RustSettings, sym: &Symbol) -> String {
    let mut out = String::new();
    for c in sym.name().chars() {
        if c.is_ascii_alphanumeric() || c == '_' {
            out.push(c);
        } else if let Some(name) = greek_ascii(c) {
            out.push_str(name);
        } else {
            out.push('_');
        }
    }
    let no_letter = !out.bytes().any(|b| b.is_ascii_alphabetic());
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

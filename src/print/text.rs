//! The plain-text printer: the input language, so that parsing the output gives back the same
//! canonical expression.
//!
//! Display choices: sums and products read in the display printers' order (`shape::ReadingOrder`:
//! the coordinate's derivatives first, positive terms before negative ones, the constant last;
//! in a product the number, the parameters in the file's order, time, the coordinate, the
//! functions), with `a - b` for negative terms; a product collects negative powers into one denominator
//! (`3*x/(4*y^2)`); the power 1/2 is `sqrt(u)`. Unary minus is only ever printed at the start
//! of a product, never after an operator, so the output needs nothing unusual from the grammar.
//!
//! Everything is written into one buffer: each part is written where it goes and returns its
//! precedence, and brackets (or a leading minus) are inserted before it afterwards when its
//! precedence asks for them. The output is that of building one [`Doc`] per part and
//! bracketing it; `tests/print/golden.txt` pins it (with the LaTeX printer's) on a corpus of
//! generated expressions, fuzz inputs and every derivation's equations.

use super::prec::{Doc, Prec};
use super::shape::{
    constant_last, is_half, reading_order, signed_terms, Factor, Product, ReadingOrder,
};
use crate::expr::{Expr, Node, Rational};
use num_bigint::BigInt;
use num_traits::{One, Signed};
use std::collections::BTreeSet;
use std::fmt::Write;
use std::rc::Rc;

/// The spellings of the input language.
struct TextSettings {
    /// Between factors.
    times: &'static str,
    /// Before a denominator.
    over: &'static str,
    /// Between base and exponent.
    power: &'static str,
    /// The constant π.
    pi: &'static str,
    /// The name of the power 1/2.
    sqrt: &'static str,
    /// The mark of one time derivative.
    prime: char,
}

const SETTINGS: TextSettings = TextSettings {
    times: "*",
    over: "/",
    power: "^",
    pi: "pi",
    sqrt: "sqrt",
    prime: '\'',
};

/// Prints expressions in the input language.
pub(crate) struct TextPrinter {
    s: &'static TextSettings,
    /// The reading order of the names, from the derivation being printed.
    order: Rc<ReadingOrder>,
    /// Names that appear with primes somewhere in what is printed (coordinates).
    primed: BTreeSet<String>,
    /// Storage order instead of reading order (with the constant of a sum last): the
    /// printed length that the derivation compares candidate forms by, which must not
    /// depend on how a derivation's artifacts are displayed.
    storage: bool,
}

/// Brackets what was written to `out` from `start` if it binds more loosely than `min`;
/// returns the precedence of the result.
fn bracket_from(out: &mut String, start: usize, prec: Prec, min: Prec) -> Prec {
    if prec < min {
        out.insert(start, '(');
        out.push(')');
        Prec::Atom
    } else {
        prec
    }
}

/// Writes an integer (through `u64` when it fits: the same digits, without `BigInt`'s
/// conversion to a digit vector or the formatting machinery).
fn int(out: &mut String, n: &BigInt) {
    match num_traits::ToPrimitive::to_u64(n) {
        Some(v) => out.push_str(itoa::Buffer::new().format(v)),
        None => {
            let _ = write!(out, "{n}");
        }
    }
}

impl TextPrinter {
    /// The printer with the input-language settings.
    pub(crate) fn new() -> TextPrinter {
        TextPrinter {
            s: &SETTINGS,
            order: reading_order(),
            primed: BTreeSet::new(),
            storage: false,
        }
    }

    /// The printer in storage order (see [`TextPrinter::storage`]).
    pub(crate) fn in_storage_order() -> TextPrinter {
        TextPrinter {
            storage: true,
            ..TextPrinter::new()
        }
    }

    /// A printer for `e`: the names that appear with primes in it read as coordinates.
    pub(crate) fn for_expr(e: &Expr) -> TextPrinter {
        let primed = e
            .symbols()
            .into_iter()
            .filter(|s| s.primes() > 0)
            .map(|s| s.name().to_string())
            .collect();
        TextPrinter {
            primed,
            ..TextPrinter::new()
        }
    }

    /// The text of `e` with its precedence.
    pub(crate) fn print(&self, e: &Expr) -> Doc {
        let mut out = String::new();
        let prec = self.write(e, &mut out);
        Doc::new(out, prec)
    }

    /// Appends the text of `e` to `out`.
    pub(crate) fn write_into(&self, e: &Expr, out: &mut String) {
        self.write(e, out);
    }

    /// Writes the text of `e` to `out` and returns its precedence.
    fn write(&self, e: &Expr, out: &mut String) -> Prec {
        match e.node() {
            Node::Num(q) => self.num(q, out),
            Node::Pi => {
                out.push_str(self.s.pi);
                Prec::Atom
            }
            Node::Sym(s) => {
                out.push_str(s.name());
                out.extend(std::iter::repeat_n(self.s.prime, usize::from(s.primes())));
                Prec::Atom
            }
            Node::Add(ts) => self.add(ts, out),
            Node::Mul(_) => self.product(&Product::of(e), out),
            Node::Pow(b, x) => {
                let p = Product::of(e);
                if p.den.is_empty() {
                    self.power(b, x, out)
                } else {
                    self.product(&p, out)
                }
            }
            Node::Func(f, u) => {
                out.push_str(f.name());
                out.push('(');
                self.write(u, out);
                out.push(')');
                Prec::Atom
            }
        }
    }

    /// A number, laid out as the product of its coefficient alone.
    fn num(&self, q: &Rational, out: &mut String) -> Prec {
        let p = Product {
            negative: q.is_negative(),
            numer: q.numer().abs(),
            denom: q.denom().clone(),
            num: Vec::new(),
            den: Vec::new(),
        };
        self.product(&p, out)
    }

    fn add(&self, terms: &[Expr], out: &mut String) -> Prec {
        let ordered = if self.storage {
            constant_last(terms)
        } else {
            self.order.sorted_terms(terms, &self.primed)
        };
        for (sign, p) in signed_terms(ordered) {
            out.push_str(sign);
            let start = out.len();
            let prec = self.product(&p, out);
            bracket_from(out, start, prec, Prec::Mul);
        }
        Prec::Add
    }

    /// `base ^ exp` for an exponent that does not read as negative.
    fn power(&self, base: &Expr, exp: &Expr, out: &mut String) -> Prec {
        if exp.is_one() {
            return self.write(base, out);
        }
        if is_half(exp) {
            out.push_str(self.s.sqrt);
            out.push('(');
            self.write(base, out);
            out.push(')');
            return Prec::Atom;
        }
        let start = out.len();
        let prec = self.write(base, out);
        bracket_from(out, start, prec, Prec::Atom);
        out.push_str(self.s.power);
        let start = out.len();
        let prec = self.write(exp, out);
        bracket_from(out, start, prec, Prec::Atom);
        Prec::Pow
    }

    fn factor(&self, f: &Factor, out: &mut String) -> Prec {
        let start = out.len();
        let prec = self.power(&f.base, &f.exp, out);
        bracket_from(out, start, prec, Prec::Pow)
    }

    /// `[-] numerator [/ denominator]`.
    ///
    /// The coefficient's denominator joins the symbolic denominator (`3*x/(4*y)`), except
    /// when that is a single sum: `x/(2*(a + b))` would re-parse as `x/(2*a + 2*b)`, because a
    /// number times a sum is distributed, so it is written `(1/2)*x/(a + b)` instead.
    fn product(&self, p: &Product, out: &mut String) -> Prec {
        let (num, den) = if self.storage {
            (p.num.iter().collect(), p.den.iter().collect())
        } else {
            (
                self.order.sorted(&p.num, &self.primed),
                self.order.sorted(&p.den, &self.primed),
            )
        };
        let lone_sum = p.den.len() == 1
            && p.den[0].exp.is_one()
            && matches!(p.den[0].base.node(), Node::Add(_));
        let coeff_apart = lone_sum && !p.integer_coeff();
        let numer_part = coeff_apart || !p.numer.is_one() || p.num.is_empty();
        let denom_part = !coeff_apart && !p.denom.is_one();
        let start = out.len();

        // The numerator: its parts joined by `*`.
        let num_parts = usize::from(numer_part) + p.num.len();
        let mut top = Prec::Atom;
        if numer_part {
            if coeff_apart {
                out.push('(');
                int(out, &p.numer);
                out.push_str(self.s.over);
                int(out, &p.denom);
                out.push(')');
            } else {
                int(out, &p.numer);
            }
        }
        for (i, f) in num.iter().enumerate() {
            if i > 0 || numer_part {
                out.push_str(self.s.times);
            }
            top = self.factor(f, out);
        }
        match num_parts {
            0 => out.push('1'),
            1 => {}
            _ => top = Prec::Mul,
        }

        // The denominator: one part as it is, several joined and bracketed.
        let den_parts = usize::from(denom_part) + p.den.len();
        let prec = if den_parts == 0 {
            top
        } else {
            bracket_from(out, start, top, Prec::Mul);
            out.push_str(self.s.over);
            if den_parts > 1 {
                out.push('(');
            }
            if denom_part {
                int(out, &p.denom);
            }
            for (i, f) in den.iter().enumerate() {
                if i > 0 || denom_part {
                    out.push_str(self.s.times);
                }
                self.factor(f, out);
            }
            if den_parts > 1 {
                out.push(')');
            }
            Prec::Mul
        };

        let leading_sum = !numer_part
            && num
                .first()
                .is_some_and(|f| f.exp.is_one() && matches!(f.base.node(), Node::Add(_)));
        match (p.negative, leading_sum) {
            (false, _) => prec,
            // `-(a + b)*c` would negate the sum alone, and a number times a sum is
            // distributed: write `-((a + b)*c)` so the minus applies to the whole product.
            (true, true) if prec == Prec::Mul => {
                out.insert_str(start, "-(");
                out.push(')');
                Prec::Neg
            }
            (true, _) => {
                out.insert(start, '-');
                prec.min(Prec::Neg)
            }
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::print::math::MathTarget;

    /// A small deterministic generator of expression texts (xorshift), for comparing
    /// printers on many shapes: sums, products, quotients, powers, roots, functions, primes.
    pub(crate) struct Texts(u64);

    impl Texts {
        pub(crate) fn new(seed: u64) -> Texts {
            Texts(seed | 1)
        }

        fn next(&mut self, n: u64) -> u64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            self.0 % n
        }

        /// An expression text of nesting at most `depth`.
        pub(crate) fn expr(&mut self, depth: u32) -> String {
            const ATOMS: &[&str] = &[
                "x", "x'", "x''", "t", "omega", "omega_n", "F0", "zeta", "k", "m", "A_1", "theta'",
                "pi", "1", "2", "3", "1/2", "3/7", "0.01", "8.16", "100", "-1", "q_a_b", "c",
                "x'''",
            ];
            if depth == 0 || self.next(4) == 0 {
                return ATOMS[self.next(ATOMS.len() as u64) as usize].to_string();
            }
            let a = self.expr(depth - 1);
            let b = self.expr(depth - 1);
            match self.next(12) {
                0 | 1 => format!("({a}) + ({b})"),
                2 => format!("({a}) - ({b})"),
                3 | 4 => format!("({a})*({b})"),
                5 => format!("({a})/({b})"),
                6 => format!(
                    "({a})^{}",
                    ["2", "3", "-1", "-2", "1/2", "-1/2", "3/2", "1/3"][self.next(8) as usize]
                ),
                7 => format!("sqrt({a})"),
                8 => format!(
                    "{}({a})",
                    ["sin", "cos", "tan", "exp"][self.next(4) as usize]
                ),
                9 => format!("-({a})*({b})"),
                10 => format!("({a})^({b})"),
                _ => format!("({a})/(({b})*({a}) + 2)"),
            }
        }
    }

    /// Expressions to print: generated ones, every fuzz input that parses, and the
    /// equations of every derivation file.
    pub(crate) fn corpus() -> Vec<Expr> {
        let mut out = Vec::new();
        let mut g = Texts::new(0x9e37_79b9_7f4a_7c15);
        for depth in 0..6 {
            for _ in 0..400 {
                if let Ok(e) = crate::parse::parse_expr(&g.expr(depth)) {
                    out.push(e);
                }
            }
        }
        for dir in [
            "tests/fuzz/parse_expr",
            "tests/fuzz/simplify",
            "tests/fuzz/check",
        ] {
            let Ok(entries) = std::fs::read_dir(dir) else {
                continue;
            };
            for entry in entries.flatten() {
                let Ok(bytes) = std::fs::read(entry.path()) else {
                    continue;
                };
                if let Ok(text) = std::str::from_utf8(&bytes) {
                    if let Ok(e) = crate::parse::parse_expr(text) {
                        out.push(e);
                    }
                }
            }
        }
        let mut files: Vec<_> = std::fs::read_dir("derivations")
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        files.push("tests/fixtures/model/contract.toml".into());
        for f in files {
            let name = f.display().to_string();
            let text = std::fs::read_to_string(&f).unwrap();
            let d = crate::report::derive_source(&name, &text).unwrap();
            for s in d.steps.steps() {
                for eq in &s.equations {
                    out.push(eq.lhs.clone());
                    out.push(eq.rhs.clone());
                }
            }
            for c in d.general.iter().chain(&d.numeric) {
                out.extend([
                    c.response.clone(),
                    c.velocity.clone(),
                    c.particular.clone(),
                    c.homogeneous.clone(),
                    c.forcing.clone(),
                ]);
            }
        }
        out
    }

    /// The golden corpus: the text and LaTeX printing of every expression of [`corpus`]
    /// (and of the subexpressions of those up to 200 characters long), one line each: `text <TAB> latex`, sorted and without
    /// repeats. It was written when both printers still agreed with their earlier,
    /// string-per-node forms on every line; `UPDATE_EXPECT=1` rewrites it after a deliberate
    /// change to the printed output, to be read line by line in the diff.
    #[test]
    fn prints_the_golden_corpus() {
        let text = TextPrinter::new();
        let mut lines = std::collections::BTreeSet::new();
        for e in &corpus() {
            let mut stack = vec![e];
            while let Some(s) = stack.pop() {
                let latex = crate::print::latex::LatexPrinter::for_exprs(&[s])
                    .print(s)
                    .text;
                let printed = text.print(s).text;
                // The parts of a long expression are each printed in shorter ones.
                let long = printed.len() > 200;
                lines.insert(format!("{printed}\t{latex}"));
                if long {
                    continue;
                }
                match s.node() {
                    Node::Add(cs) | Node::Mul(cs) => stack.extend(cs.iter()),
                    Node::Pow(b, x) => stack.extend([b, x]),
                    Node::Func(_, u) => stack.push(u),
                    _ => {}
                }
            }
        }
        let got: String = lines.into_iter().map(|l| l + "\n").collect();
        let path = "tests/print/golden.txt";
        if std::env::var_os("UPDATE_EXPECT").is_some() {
            std::fs::write(path, &got).expect("write the golden corpus");
        }
        let expected = std::fs::read_to_string(path).expect("tests/print/golden.txt");
        if got != expected {
            let first = got
                .lines()
                .zip(expected.lines())
                .find(|(a, b)| a != b)
                .map(|(a, b)| format!("printed  {a}\nexpected {b}"))
                .unwrap_or_else(|| "the line counts differ".to_string());
            panic!("the printers' output changed (UPDATE_EXPECT=1 rewrites {path}):\n{first}");
        }
    }
}

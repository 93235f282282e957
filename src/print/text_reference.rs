//! The plain-text printer as it was before it wrote into one buffer: the reference that
//! `text`'s tests compare the printer with, output for output.

use crate::expr::{Expr, Func, Node, Rational, Symbol};
use crate::print::prec::{bracketed, parenthesize, Doc, Prec, ROUND};
use crate::print::shape::{constant_last, is_half, signed_terms, Factor, Product};
use num_bigint::BigInt;
use num_traits::One;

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
}

impl TextPrinter {
    /// The printer with the input-language settings.
    pub(crate) fn new() -> TextPrinter {
        TextPrinter { s: &SETTINGS }
    }

    /// The text of `e` with its precedence.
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
        self.product(&Product::of(&Expr::num(q.clone())))
    }

    fn pi(&self) -> Doc {
        Doc::atom(self.s.pi)
    }

    fn sym(&self, s: &Symbol) -> Doc {
        let mut out = s.name().to_string();
        out.extend(std::iter::repeat_n(self.s.prime, usize::from(s.primes())));
        Doc::atom(out)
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
        Doc::atom(format!("{}({})", f.name(), self.print(u).text))
    }

    /// `base ^ exp` for an exponent that does not read as negative.
    fn power(&self, base: &Expr, exp: &Expr) -> Doc {
        if exp.is_one() {
            return self.print(base);
        }
        if is_half(exp) {
            return Doc::atom(format!("{}({})", self.s.sqrt, self.print(base).text));
        }
        let b = parenthesize(self.print(base), Prec::Atom, ROUND);
        let x = parenthesize(self.print(exp), Prec::Atom, ROUND);
        Doc::new(format!("{b}{}{x}", self.s.power), Prec::Pow)
    }

    fn factor(&self, f: &Factor) -> Doc {
        bracketed(self.power(&f.base, &f.exp), Prec::Pow, ROUND)
    }

    /// `[-] numerator [/ denominator]`.
    ///
    /// The coefficient's denominator joins the symbolic denominator (`3*x/(4*y)`), except
    /// when that is a single sum: `x/(2*(a + b))` would re-parse as `x/(2*a + 2*b)`, because a
    /// number times a sum is distributed, so it is written `(1/2)*x/(a + b)` instead.
    fn product(&self, p: &Product) -> Doc {
        let lone_sum = p.den.len() == 1
            && p.den[0].exp.is_one()
            && matches!(p.den[0].base.node(), Node::Add(_));
        let coeff_apart = lone_sum && !p.integer_coeff();
        let mut num: Vec<Doc> = Vec::new();
        let mut den: Vec<Doc> = Vec::new();
        if coeff_apart {
            num.push(Doc::atom(format!(
                "({}{}{})",
                p.numer, self.s.over, p.denom
            )));
        } else {
            if !p.numer.is_one() || p.num.is_empty() {
                num.push(int(&p.numer));
            }
            if !p.denom.is_one() {
                den.push(int(&p.denom));
            }
        }
        num.extend(p.num.iter().map(|f| self.factor(f)));
        den.extend(p.den.iter().map(|f| self.factor(f)));
        let leading_sum = num.len() == p.num.len()
            && p.num
                .first()
                .is_some_and(|f| f.exp.is_one() && matches!(f.base.node(), Node::Add(_)));
        let doc = self.quotient(num, den);
        match (p.negative, leading_sum) {
            (false, _) => doc,
            // `-(a + b)*c` would negate the sum alone, and a number times a sum is
            // distributed: write `-((a + b)*c)` so the minus applies to the whole product.
            (true, true) if doc.prec == Prec::Mul => {
                Doc::new(format!("-({})", doc.text), Prec::Neg)
            }
            (true, _) => doc.negated(),
        }
    }

    fn quotient(&self, num: Vec<Doc>, den: Vec<Doc>) -> Doc {
        let top = self.join(num);
        match den.len() {
            0 => top,
            1 => {
                let bottom = den.into_iter().next().map(|d| d.text).unwrap_or_default();
                let top = parenthesize(top, Prec::Mul, ROUND);
                Doc::new(format!("{top}{}{bottom}", self.s.over), Prec::Mul)
            }
            _ => {
                let top = parenthesize(top, Prec::Mul, ROUND);
                let bottom = self.join(den).text;
                Doc::new(format!("{top}{}({bottom})", self.s.over), Prec::Mul)
            }
        }
    }

    fn join(&self, parts: Vec<Doc>) -> Doc {
        if parts.len() == 1 {
            return parts.into_iter().next().unwrap_or_else(|| Doc::atom("1"));
        }
        if parts.is_empty() {
            return Doc::atom("1");
        }
        let texts: Vec<String> = parts.into_iter().map(|d| d.text).collect();
        Doc::new(texts.join(self.s.times), Prec::Mul)
    }
}

fn int(n: &BigInt) -> Doc {
    Doc::atom(n.to_string())
}

//! Display shapes shared by the printers: the node as a printer sees it ([`Shape`]), a
//! product split into sign, exact coefficient, numerator and denominator, and a sum with its
//! constant moved out of the way.
//!
//! Canonical storage keeps a quotient as a product with negative powers (`a/b` is
//! `a * b^-1`) and a negative term as a product with a negative coefficient. Every printer
//! reads those forms back through [`Product`], so `a/b` and `a - b` come out the same way
//! everywhere. Nothing here builds or simplifies an expression: the only new values are the
//! flipped exponents of denominator factors.

use crate::expr::{Expr, Func, Node, Rational, Symbol};
use num_bigint::BigInt;
use num_traits::{One, Signed};
use std::collections::BTreeSet;

/// What a printer sees of an expression's top node: the stored node, except that a product
/// and a power with a negative exponent (a quotient such as `1/x`) both read as a
/// [`Product`], so every printer lays out `a * b^-1` as `a / b`.
pub(crate) enum Shape<'a> {
    /// An exact rational number.
    Num(&'a Rational),
    /// The constant π.
    Pi,
    /// A symbol.
    Sym(&'a Symbol),
    /// A sum.
    Sum(&'a [Expr]),
    /// A product, or a quotient.
    Product(Product),
    /// A power with an exponent that does not read as negative.
    Power(&'a Expr, &'a Expr),
    /// A function application.
    Func(Func, &'a Expr),
}

impl<'a> Shape<'a> {
    /// The shape of `e`'s top node.
    pub(crate) fn of(e: &'a Expr) -> Shape<'a> {
        match e.node() {
            Node::Num(q) => Shape::Num(q),
            Node::Pi => Shape::Pi,
            Node::Sym(s) => Shape::Sym(s),
            Node::Add(ts) => Shape::Sum(ts),
            Node::Mul(_) => Shape::Product(Product::of(e)),
            Node::Pow(b, x) => {
                let p = Product::of(e);
                if p.den.is_empty() {
                    Shape::Power(b, x)
                } else {
                    Shape::Product(p)
                }
            }
            Node::Func(f, u) => Shape::Func(*f, u),
        }
    }
}

/// One factor of a product as `base ^ exp`, with `exp` never reading as negative.
/// A factor that is not a power has `exp == 1`.
#[derive(Clone, Debug)]
pub(crate) struct Factor {
    /// The base.
    pub(crate) base: Expr,
    /// The exponent (`1` for a plain factor).
    pub(crate) exp: Expr,
}

/// A product laid out for display: `sign * (numer / denom) * num... / den...`.
#[derive(Clone, Debug)]
pub(crate) struct Product {
    /// True if the coefficient is negative.
    pub(crate) negative: bool,
    /// The numerator of the coefficient's magnitude.
    pub(crate) numer: BigInt,
    /// The denominator of the coefficient's magnitude (1 for an integer coefficient).
    pub(crate) denom: BigInt,
    /// Factors with a non-negative exponent, in storage order.
    pub(crate) num: Vec<Factor>,
    /// Factors that had a negative exponent, with the exponent flipped, in storage order.
    pub(crate) den: Vec<Factor>,
}

impl Product {
    /// Lays out any expression as a product; a sum or an atom is a one-factor product.
    pub(crate) fn of(e: &Expr) -> Product {
        let mut p = Product {
            negative: false,
            numer: BigInt::one(),
            denom: BigInt::one(),
            num: Vec::new(),
            den: Vec::new(),
        };
        for f in e.factors() {
            match f.node() {
                Node::Num(q) => p.set_coeff(q),
                Node::Pow(b, x) if reads_negative(x) => p.den.push(Factor {
                    base: b.clone(),
                    exp: flip(x),
                }),
                Node::Pow(b, x) => p.num.push(Factor {
                    base: b.clone(),
                    exp: x.clone(),
                }),
                _ => p.num.push(Factor {
                    base: f.clone(),
                    exp: Expr::one(),
                }),
            }
        }
        p
    }

    fn set_coeff(&mut self, q: &Rational) {
        self.negative = q.is_negative();
        self.numer = q.numer().abs();
        self.denom = q.denom().clone();
    }

    /// True if the coefficient's magnitude is an integer.
    pub(crate) fn integer_coeff(&self) -> bool {
        self.denom.is_one()
    }
}

/// True if an exponent reads as negative and so belongs in a denominator: a negative number or
/// a product with a negative coefficient (`x^-2`, `x^(-y)`).
pub(crate) fn reads_negative(exp: &Expr) -> bool {
    match exp.node() {
        Node::Num(q) => q.is_negative(),
        Node::Mul(fs) => fs[0].as_num().is_some_and(Signed::is_negative),
        _ => false,
    }
}

/// The exponent with its sign flipped, for a denominator factor.
fn flip(exp: &Expr) -> Expr {
    match exp.node() {
        Node::Num(q) => Expr::num(-q.clone()),
        _ => Expr::neg(exp),
    }
}

/// The terms of a sum in the order text and Rust show them: storage order with the constant
/// moved to the end.
pub(crate) fn constant_last(terms: &[Expr]) -> Vec<&Expr> {
    let (constants, rest): (Vec<&Expr>, Vec<&Expr>) =
        terms.iter().partition(|t| t.as_num().is_some());
    rest.into_iter().chain(constants).collect()
}

/// The terms of a sum, in the given order, each with the sign to print before it: the first
/// term keeps its own sign inside its product (so a printer can guard a leading minus), a later
/// negative term gets `" - "` and its product loses the sign.
pub(crate) fn signed_terms<'a>(
    terms: impl IntoIterator<Item = &'a Expr>,
) -> Vec<(&'static str, Product)> {
    terms
        .into_iter()
        .enumerate()
        .map(|(i, t)| {
            let mut p = Product::of(t);
            let sign = match (i, p.negative) {
                (0, _) => "",
                (_, false) => " + ",
                (_, true) => " - ",
            };
            if i > 0 {
                p.negative = false;
            }
            (sign, p)
        })
        .collect()
}

/// If `exp` is the exact number `1/n` for an integer `n >= 2`, returns `n`.
pub(crate) fn unit_root(exp: &Expr) -> Option<&BigInt> {
    let q = exp.as_num()?;
    (q.numer().is_one() && q.denom() > &BigInt::one()).then(|| q.denom())
}

/// True if `exp` is exactly `1/2`.
pub(crate) fn is_half(exp: &Expr) -> bool {
    unit_root(exp).is_some_and(|n| *n == BigInt::from(2))
}

/// The reading order of one derivation's names, which the display printers (text, LaTeX,
/// MathML) follow within a product: the file's parameters in the order the file first writes
/// them in its system's expressions (`-m*g*l*sin(theta)` reads `m g l sin θ`), and the
/// coordinate after them even where it has no primes (`k a^2 θ`). Installed for the
/// printing of one derivation by [`with_reading_order`]; outside it every name but a primed
/// one reads as a parameter, in storage order.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ReadingOrder {
    /// The coordinate's name.
    pub coordinate: Option<String>,
    /// The file's parameters, in reading order.
    pub names: Vec<String>,
}

thread_local! {
    static ORDER: std::cell::RefCell<std::rc::Rc<ReadingOrder>> =
        std::cell::RefCell::new(std::rc::Rc::default());
}

/// Runs `f` with `order` as the reading order of this thread's display printers, and
/// restores the previous one afterwards (also when `f` unwinds).
pub fn with_reading_order<R>(order: &ReadingOrder, f: impl FnOnce() -> R) -> R {
    let _installed = order.install();
    f()
}

/// Restores the reading order that [`ReadingOrder::install`] replaced, when dropped.
#[must_use = "the order is in force only while the guard lives"]
pub struct OrderGuard(std::rc::Rc<ReadingOrder>);

impl Drop for OrderGuard {
    fn drop(&mut self) {
        let previous = std::mem::take(&mut self.0);
        ORDER.with(|o| *o.borrow_mut() = previous);
    }
}

impl ReadingOrder {
    /// Makes this the reading order of this thread's display printers until the guard is
    /// dropped.
    pub fn install(&self) -> OrderGuard {
        OrderGuard(ORDER.with(|o| o.replace(std::rc::Rc::new(self.clone()))))
    }
}

/// The reading order in force on this thread.
pub(crate) fn reading_order() -> std::rc::Rc<ReadingOrder> {
    ORDER.with(|o| o.borrow().clone())
}

/// The names the derivation itself introduces for the standard form, in the order
/// `2 ζ ω_n` reads; they come before the file's parameters.
const RATES: [&str; 3] = ["zeta", "omega_n", "omega_d"];

impl ReadingOrder {
    /// True if `s` is the coordinate or one of its derivatives (any primed name is).
    pub(crate) fn is_coordinate(&self, s: &Symbol, primed: &BTreeSet<String>) -> bool {
        s.primes() > 0 || primed.contains(s.name()) || self.coordinate.as_deref() == Some(s.name())
    }

    /// The rank of a name among the factors that are names: in a derivation its rates, then
    /// the file's parameters in reading order; then other names (plain before subscripted, in
    /// storage order).
    fn name_rank(&self, name: &str) -> (u8, usize) {
        let derivation = self.coordinate.is_some();
        if let Some(i) = RATES.iter().position(|r| *r == name).filter(|_| derivation) {
            return (0, i);
        }
        if let Some(i) = self.names.iter().position(|n| n == name) {
            return (1, i);
        }
        (
            2 + u8::from(!crate::format::names::split_name(name).subs.is_empty()),
            0,
        )
    }

    /// Display rank of a factor: numbers (and their radicals), π, names (by
    /// [`ReadingOrder::name_rank`]), sums and other powers, time, the coordinate (by
    /// primes), exponentials, trigonometry: so a coefficient reads before what it
    /// multiplies, `(m g l + k a^2) θ`, `10 √6 t`.
    pub(crate) fn factor_rank(&self, f: &Factor, primed: &BTreeSet<String>) -> (u8, u8, usize) {
        match f.base.node() {
            Node::Num(_) => (0, 0, 0),
            Node::Pi => (1, 0, 0),
            // The imaginary unit of a characteristic root, `±i ω_d`.
            Node::Sym(s) if s.name() == "i" && s.primes() == 0 => (1, 1, 0),
            Node::Sym(s) if s.is_time() => (4, 0, 0),
            Node::Sym(s) if self.is_coordinate(s, primed) => (5, s.primes(), 0),
            Node::Sym(s) => {
                let (class, i) = self.name_rank(s.name());
                (2, class, i)
            }
            Node::Add(_) | Node::Mul(_) | Node::Pow(..) => (3, 0, 0),
            Node::Func(Func::Exp, _) => (6, 0, 0),
            Node::Func(..) => (7, 0, 0),
        }
    }

    /// The factors of a product in reading order (a stable sort: equal ranks keep storage
    /// order).
    pub(crate) fn sorted<'a>(
        &self,
        fs: &'a [Factor],
        primed: &BTreeSet<String>,
    ) -> Vec<&'a Factor> {
        let mut out: Vec<&Factor> = fs.iter().collect();
        out.sort_by_cached_key(|f| self.factor_rank(f, primed));
        out
    }

    /// The terms of a sum in reading order ([`ReadingOrder::term_key`]), except that a
    /// positive constant leads when every other term is negative and has no factor that is
    /// the coordinate (it may hold it inside a function or a bracket): `1 - cos θ`, not
    /// `-cos θ + 1`; but `-100 x + 5` keeps the coordinate first.
    pub(crate) fn sorted_terms<'a>(
        &self,
        terms: &'a [Expr],
        primed: &BTreeSet<String>,
    ) -> Vec<&'a Expr> {
        let mut ordered: Vec<&Expr> = terms.iter().collect();
        ordered.sort_by_cached_key(|t| self.term_key(t, primed));
        if let Some((constant, rest)) = ordered.split_last() {
            let leads = constant.as_num().is_some_and(|q| q.is_positive())
                && !rest.is_empty()
                && rest.iter().all(|t| {
                    let p = Product::of(t);
                    p.negative
                        && !p.num.iter().chain(&p.den).any(|f| {
                            f.base
                                .as_sym()
                                .is_some_and(|s| self.is_coordinate(s, primed))
                        })
                });
            if leads {
                ordered.rotate_right(1);
            }
        }
        ordered
    }

    /// Reading order of a term of a sum: derivatives of the coordinate by descending primes,
    /// then the coordinate, then the rest; positive before negative (`ω_n^2 - ω^2`); the
    /// constant last.
    pub(crate) fn term_key(
        &self,
        t: &Expr,
        primed: &BTreeSet<String>,
    ) -> (u8, std::cmp::Reverse<u8>, bool, bool) {
        let primes = t
            .symbols()
            .into_iter()
            .filter(|s| self.is_coordinate(s, primed))
            .map(|s| s.primes())
            .max();
        let (group, order) = match primes {
            Some(p) => (0, std::cmp::Reverse(p)),
            None => (1, std::cmp::Reverse(0)),
        };
        (group, order, Product::of(t).negative, t.as_num().is_some())
    }
}

//! Display shapes shared by the printers: a product split into sign, exact coefficient,
//! numerator and denominator, and a sum with its constant moved out of the way.
//!
//! Canonical storage keeps a quotient as a product with negative powers (`a/b` is
//! `a * b^-1`) and a negative term as a product with a negative coefficient. Every printer
//! reads those forms back through [`Product`], so `a/b` and `a - b` come out the same way
//! everywhere. Nothing here builds or simplifies an expression: the only new values are the
//! flipped exponents of denominator factors.

use crate::expr::{Expr, Node, Rational};
use num_bigint::BigInt;
use num_traits::{One, Signed};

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

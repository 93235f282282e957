//! Rational functions: an expanded numerator over a factored denominator.
//!
//! A denominator is kept as a positive integer times powers of bases, never as a built `Expr`
//! product: `Expr::mul` distributes a number over a sum, which would hide a common factor.
//! Sums among the bases are primitive (coprime integer coefficients, first non-constant term
//! positive), so `40*(553 - 400 pi^2)` and `553 - 400 pi^2` share one base.

use super::small::{content_of_terms, lcm_int, rat_div, rat_mul, ratio};
use super::{Expr, Node, Rational};
use num_bigint::BigInt;
use num_traits::{One, Signed, ToPrimitive, Zero};
use smallvec::SmallVec;
use std::collections::BTreeMap;

/// `coeff * prod(base ^ exponent)` with `coeff > 0` and positive integer exponents, the
/// bases distinct and in ascending order (the order a `BTreeMap` would keep).
#[derive(Clone, Debug)]
pub(super) struct Denom {
    /// The integer, `None` for 1 (the usual case, which then allocates nothing).
    coeff: Option<BigInt>,
    bases: Bases,
}

/// An integer coefficient as a [`Denom`] keeps it: `None` for 1.
fn coefficient(c: BigInt) -> Option<BigInt> {
    (!c.is_one()).then_some(c)
}

/// The bases of a [`Denom`] with their exponents, sorted by base. A handful at most in
/// practice, so a sorted inline vector beats a map.
type Bases = SmallVec<[(Expr, u64); 4]>;

/// Where the base `b` is among `bases` (sorted), or where it would go.
fn search(bases: &[(Expr, u64)], b: &Expr) -> Result<usize, usize> {
    bases.binary_search_by(|(c, _)| c.cmp(b))
}

/// The largest exponent a [`Denom`] keeps. Beyond it (only a power of a power of a power …
/// written by hand gets there) `numer_denom` leaves the expression as it is, which is exact;
/// below it the sums and products of exponents fit `u64` with room to spare.
const MAX_EXPONENT: u64 = u32::MAX as u64;

/// An exponent as a [`Denom`] keeps it, if it is within [`MAX_EXPONENT`].
fn exponent(k: &BigInt) -> Option<u64> {
    k.to_u64().filter(|&k| k <= MAX_EXPONENT)
}

impl Denom {
    fn one() -> Denom {
        Denom {
            coeff: None,
            bases: Bases::new(),
        }
    }

    /// The integer coefficient.
    fn coeff(&self) -> BigInt {
        self.coeff.clone().unwrap_or_else(BigInt::one)
    }

    /// The exponent of `b` (0 if it is not a base).
    fn get(&self, b: &Expr) -> u64 {
        match search(&self.bases, b) {
            Ok(i) => self.bases[i].1,
            Err(_) => 0,
        }
    }

    /// Multiplies by `b ^ k`; `None` if the exponent would pass [`MAX_EXPONENT`].
    fn add(&mut self, b: Expr, k: u64) -> Option<()> {
        match search(&self.bases, &b) {
            Ok(i) => {
                let e = self.bases[i].1 + k;
                (e <= MAX_EXPONENT).then(|| self.bases[i].1 = e)
            }
            Err(i) => (k <= MAX_EXPONENT).then(|| self.bases.insert(i, (b, k))),
        }
    }

    /// Sets the exponent of the base `b`, which is present, removing it at 0.
    fn set(&mut self, b: &Expr, k: u64) {
        if let Ok(i) = search(&self.bases, b) {
            if k == 0 {
                self.bases.remove(i);
            } else {
                self.bases[i].1 = k;
            }
        }
    }

    fn mul(mut self, other: &Denom) -> Option<Denom> {
        self.coeff = match (self.coeff.take(), &other.coeff) {
            (c, None) => c,
            (None, Some(o)) => Some(o.clone()),
            (Some(c), Some(o)) => coefficient(c * o),
        };
        for (b, e) in &other.bases {
            self.add(b.clone(), *e)?;
        }
        Some(self)
    }

    fn lcm(mut self, other: &Denom) -> Denom {
        self.coeff = match (self.coeff.take(), &other.coeff) {
            (c, None) => c,
            (None, Some(o)) => Some(o.clone()),
            (Some(c), Some(o)) => coefficient(lcm_int(&c, o)),
        };
        for (b, e) in &other.bases {
            match search(&self.bases, b) {
                Ok(i) => self.bases[i].1 = self.bases[i].1.max(*e),
                Err(i) => self.bases.insert(i, (b.clone(), *e)),
            }
        }
        self
    }

    /// `self / other`, where `other` divides `self` (it is a factor of an lcm).
    fn quotient(&self, other: &Denom) -> Expr {
        let mut factors = Vec::with_capacity(self.bases.len() + 1);
        if self.coeff.is_some() || other.coeff.is_some() {
            factors.push(Expr::num(ratio(self.coeff(), other.coeff())));
        }
        for (b, e) in &self.bases {
            let left = e - other.get(b);
            if left != 0 {
                factors.push(Expr::pow(b.clone(), Expr::int(left as i64)));
            }
        }
        Expr::mul(factors)
    }

    /// `self ^ k`; `None` if an exponent would pass [`MAX_EXPONENT`].
    fn pow(&self, k: &BigInt) -> Option<Denom> {
        let k = exponent(k)?;
        let bases = self
            .bases
            .iter()
            .map(|(b, e)| Some((b.clone(), e.checked_mul(k).filter(|&x| x <= MAX_EXPONENT)?)))
            .collect::<Option<Bases>>()?;
        Some(Denom {
            coeff: self
                .coeff
                .as_ref()
                .and_then(|c| coefficient(num_traits::Pow::pow(c, k as u32))),
            bases,
        })
    }

    /// The denominator as an expression (for output only: a number times a single sum is
    /// distributed by `Expr::mul`).
    pub(super) fn to_expr(&self) -> Expr {
        let mut factors = Vec::with_capacity(self.bases.len() + 1);
        if let Some(c) = &self.coeff {
            factors.push(Expr::num(Rational::from_integer(c.clone())));
        }
        factors.extend(
            self.bases
                .iter()
                .map(|(b, e)| Expr::pow(b.clone(), Expr::int(*e as i64))),
        );
        Expr::mul(factors)
    }
}

/// The content of a sum (the rational `c` with `e = c * p`, `p` having coprime integer
/// coefficients and its first non-constant term positive) and `p`.
fn primitive(e: &Expr) -> (Rational, Expr) {
    let (g, l) = content_of_terms(e.terms());
    if g.is_zero() {
        return (Rational::one(), e.clone());
    }
    let mut content = ratio(g, l);
    if e.is_negative_form() {
        content = -content;
    }
    let inv = Expr::num(content.recip());
    (content, Expr::mul([inv, e.clone()]))
}

/// The powers of atoms common to every term of a sum (ascending by base), and the sum
/// divided by them.
fn monomial_content(e: &Expr) -> (Bases, Expr) {
    // A term's powers of atoms with positive integer exponents, ascending by base (the
    // factors of a product are sorted, and a base occurs in one factor only).
    let powers = |t: &Expr| -> Bases {
        let mut p: Bases = t
            .factors()
            .iter()
            .filter_map(|f| {
                let (b, x) = f.split_pow();
                let k = x
                    .as_num()
                    .filter(|q| q.is_integer() && q.is_positive())
                    .and_then(|q| exponent(q.numer()))?;
                (b.as_num().is_none() && !matches!(b.node(), Node::Add(_))).then_some((b, k))
            })
            .collect();
        p.sort_by(|x, y| x.0.cmp(&y.0));
        p
    };
    let mut terms = e.terms().iter();
    let Some(first) = terms.next() else {
        return (Bases::new(), e.clone());
    };
    let mut common = powers(first);
    for t in terms {
        if common.is_empty() {
            break;
        }
        let p = powers(t);
        common.retain(|(b, k)| match search(&p, b) {
            Ok(i) => {
                *k = (*k).min(p[i].1);
                true
            }
            Err(_) => false,
        });
    }
    if common.is_empty() {
        return (common, e.clone());
    }
    let mut factors = vec![e.clone()];
    factors.extend(
        common
            .iter()
            .map(|(b, k)| Expr::pow(b.clone(), Expr::int(-(*k as i64)))),
    );
    (common, Expr::mul(factors).expand())
}

/// Writes `e` (a numerator about to become a denominator) as `r * D`; `None` if an exponent
/// would pass [`MAX_EXPONENT`].
fn as_denom(e: &Expr) -> Option<(Rational, Denom)> {
    let (mut c, rest) = e.split_coeff();
    let mut d = Denom::one();
    if rest.is_one() {
        return Some((c, d));
    }
    for f in rest.factors() {
        let (b, x) = f.split_pow();
        let k = x
            .as_num()
            .filter(|q| q.is_integer() && q.is_positive())
            .map(|q| exponent(q.numer()));
        match (b.node(), k) {
            (Node::Add(_), Some(Some(k))) => {
                // A monomial common to every term is a factor of its own, so that
                // `omega_n^2 P` and `P` share the base `P`.
                let (monomial, b) = monomial_content(&b);
                let (pc, p) = primitive(&b);
                c = rat_mul(&c, &num_traits::Pow::pow(&pc, k as u32));
                d.add(p, k)?;
                for (base, e) in monomial {
                    d.add(base, e.checked_mul(k)?)?;
                }
            }
            (_, Some(Some(k))) => d.add(b, k)?,
            // A power of a sum beyond the limit stays a base of its own.
            (Node::Add(_), Some(None)) => d.add(f.clone(), 1)?,
            (_, Some(None)) => return None,
            _ => d.add(f.clone(), 1)?,
        }
    }
    Some((c, d))
}

/// The numerator (expanded) and the factored denominator of `e`, cancelled. An expression
/// whose denominator would need an exponent beyond [`MAX_EXPONENT`] is its own numerator.
pub(super) fn numer_denom(e: &Expr) -> (Expr, Denom) {
    numer_denom_in(e).unwrap_or_else(|| (e.clone(), Denom::one()))
}

/// [`numer_denom`] by the recursion over the structure; `None` if an exponent would pass
/// [`MAX_EXPONENT`].
fn numer_denom_in(e: &Expr) -> Option<(Expr, Denom)> {
    if e.is_undefined() {
        // A division by zero stays visible rather than being cancelled away.
        return Some((e.clone(), Denom::one()));
    }
    Some(match e.node() {
        Node::Num(q) if q.is_integer() => (e.clone(), Denom::one()),
        Node::Num(q) => (
            Expr::num(Rational::from_integer(q.numer().clone())),
            Denom {
                coeff: coefficient(q.denom().clone()),
                bases: Bases::new(),
            },
        ),
        Node::Pi | Node::Sym(_) => (e.clone(), Denom::one()),
        Node::Func(f, u) => (Expr::func(*f, u.together()), Denom::one()),
        Node::Pow(b, x) => match x.as_num() {
            Some(q) if q.is_integer() && q.is_positive() => {
                let (n, d) = numer_denom_in(b)?;
                (Expr::pow(n, x.clone()).expand(), d.pow(q.numer())?)
            }
            Some(q) if q.is_integer() => {
                let k = -q.numer();
                let (n, d) = numer_denom_in(b)?;
                if n.is_zero() {
                    return Some((e.clone(), Denom::one()));
                }
                let (r, nd) = as_denom(&n)?;
                let kq = Expr::num(Rational::from_integer(k.clone()));
                let numer = Expr::mul([
                    Expr::pow(d.to_expr(), kq.clone()),
                    Expr::pow(Expr::num(r), -kq),
                ]);
                cancel(numer.expand(), nd.pow(&k)?)
            }
            Some(q) if q.is_negative() => {
                let (r, d) = as_denom(&Expr::pow(b.clone(), -x))?;
                (Expr::num(r.recip()), d)
            }
            _ => (e.clone(), Denom::one()),
        },
        Node::Mul(fs) => {
            let mut numer = Vec::with_capacity(fs.len());
            let mut denom = Denom::one();
            for f in fs {
                let (n, d) = numer_denom_in(f)?;
                numer.push(n);
                denom = denom.mul(&d)?;
            }
            cancel(Expr::mul(numer).expand(), denom)
        }
        Node::Add(ts) => {
            let parts = ts
                .iter()
                .map(numer_denom_in)
                .collect::<Option<Vec<(Expr, Denom)>>>()?;
            let common = parts.iter().fold(Denom::one(), |acc, (_, d)| acc.lcm(d));
            let numer = Expr::add(
                parts
                    .iter()
                    .map(|(n, d)| Expr::mul([n.clone(), common.quotient(d)]))
                    .collect::<Vec<_>>(),
            )
            .expand();
            cancel(numer, common)
        }
    })
}

/// If `n == r * b` for a rational `r`, returns `r`.
fn rational_multiple(n: &Expr, b: &Expr) -> Option<Rational> {
    let (nt, bt) = (n.terms(), b.terms());
    if nt.len() != bt.len() || n.is_zero() {
        return None;
    }
    let (cn, mn) = nt[0].split_coeff();
    let (cb, mb) = bt[0].split_coeff();
    if mn != mb || cb.is_zero() {
        return None;
    }
    let r = rat_div(&cn, &cb);
    let scaled = Expr::mul([Expr::num(r.clone()), b.clone()]);
    (scaled == *n).then_some(r)
}

/// Cancels common identical, monomial and numeric factors of `numer / denom`.
fn cancel(mut numer: Expr, mut denom: Denom) -> (Expr, Denom) {
    if numer.is_zero() {
        return (Expr::zero(), Denom::one());
    }
    // Identical factors: the numerator is a rational multiple of a sum in the denominator.
    let sums: SmallVec<[Expr; 4]> = denom
        .bases
        .iter()
        .filter(|(b, _)| matches!(b.node(), Node::Add(_)))
        .map(|(b, _)| b.clone())
        .collect();
    for b in sums {
        let bx = b.expand();
        while let Some(r) = rational_multiple(&numer, &bx) {
            let k = denom.get(&b);
            if k == 0 {
                break;
            }
            numer = Expr::num(r);
            denom.set(&b, k - 1);
            if k == 1 {
                break;
            }
        }
    }
    // Monomial factors: the smallest power of each denominator base across numerator terms.
    let atoms: SmallVec<[Expr; 4]> = denom
        .bases
        .iter()
        .filter(|(b, _)| !matches!(b.node(), Node::Add(_)))
        .map(|(b, _)| b.clone())
        .collect();
    for b in atoms {
        let k = denom.get(&b);
        if k == 0 {
            continue;
        }
        let mut least = k;
        for t in numer.terms() {
            let found = t
                .factors()
                .iter()
                .map(Expr::split_pow)
                .find(|(fb, _)| *fb == b)
                .and_then(|(_, x)| {
                    x.as_num()
                        .filter(|q| q.is_integer())
                        .map(|q| q.numer().clone())
                });
            match found {
                Some(j) if j.is_positive() => least = j.to_u64().map_or(least, |j| least.min(j)),
                _ => least = 0,
            }
        }
        if least > 0 {
            let shift = Expr::int(-(least as i64));
            numer = Expr::mul([numer, Expr::pow(b.clone(), shift)]).expand();
            denom.set(&b, k - least);
        }
    }
    // Numeric content: the numerator gets coprime integer coefficients.
    let (g, l) = content_of_terms(numer.terms());
    // Already coprime integers over an integer denominator that shares nothing with them:
    // nothing to move (the general step below would multiply by 1 twice).
    if g.is_one() && l.is_one() {
        return (numer, denom);
    }
    if !g.is_zero() {
        let content = ratio(g, l);
        let r = rat_div(&content, &Rational::from_integer(denom.coeff()));
        numer = Expr::mul([
            numer,
            Expr::num(content.recip()),
            Expr::num(Rational::from_integer(r.numer().clone())),
        ]);
        denom.coeff = coefficient(r.denom().clone());
    }
    (numer, denom)
}

/// True if `e` contains a function application anywhere.
fn contains_func(e: &Expr) -> bool {
    e.has_func()
}

/// True if `e` is zero as a rational function of its atoms: the numerator of
/// [`numer_denom`] of the expanded value vanishes.
///
/// Fast path, with the same answer: when every term of the expanded value is a product of
/// function-free factors and of function applications (or positive integer powers of them),
/// the terms are grouped by their function part, normalised as `numer_denom` normalises it
/// (the argument over a common denominator). Multiplying by function-free factors never merges
/// two distinct canonical products of function applications, so the numerator of the whole
/// sum is the sum over the groups of distinct function products times function-free
/// polynomials, and it vanishes exactly when each group's numerator does. Each group has
/// only the denominators of its own terms, which keeps the common denominators small (and
/// the cost linear in the number of groups rather than exponential).
pub(super) fn is_identically_zero(e: &Expr) -> bool {
    let x = e.expand();
    match x.node() {
        Node::Num(q) => return q.is_zero(),
        Node::Pi | Node::Sym(_) => return false,
        _ => {}
    }
    if x.is_undefined() || !contains_func(&x) {
        return numer_denom(&x).0.is_zero();
    }
    let mut groups: BTreeMap<Expr, Vec<Expr>> = BTreeMap::new();
    for term in x.terms() {
        let mut shape = Vec::new();
        for f in term.factors() {
            if !contains_func(f) {
                continue;
            }
            let simple = match f.node() {
                Node::Func(..) => true,
                Node::Pow(b, k) => {
                    matches!(b.node(), Node::Func(..))
                        && k.as_num()
                            .is_some_and(|q| q.is_integer() && q.is_positive())
                }
                _ => false,
            };
            if !simple {
                return numer_denom(&x).0.is_zero();
            }
            shape.push(f.clone());
        }
        let key = if shape.is_empty() {
            Expr::one()
        } else {
            function_part(shape)
        };
        groups.entry(key).or_default().push(term.clone());
    }
    if groups.len() == 1 {
        return numer_denom(&x).0.is_zero();
    }
    groups
        .into_values()
        .all(|terms| numer_denom(&Expr::add(terms)).0.is_zero())
}

/// The function part of a term (function applications and positive integer powers of them)
/// normalised as `numer_denom` normalises it.
fn function_part(shape: Vec<Expr>) -> Expr {
    numer_denom(&Expr::mul(shape)).0.split_coeff().1
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse::parse_expr;

    fn expanded(s: &str) -> Expr {
        parse_expr(s).expect("parses").expand()
    }

    #[test]
    fn sums_over_common_denominators_are_zero() {
        for s in [
            "8000*pi^2/(400*pi^2 - 553) - 11060/(400*pi^2 - 553) - 20",
            "f0*omega^2/(omega_n^2 - omega^2) - f0*omega_n^2/(omega_n^2 - omega^2) + f0",
            "a/(x + 1) + b/(x + 1)^2 - (a*x + a + b)/(x + 1)^2",
            "1/(a - b) + 1/(b - a)",
            "cos(w*t)/(w^2 - 1) - cos(w*t)*w^2/(w^2 - 1) + cos(w*t)",
        ] {
            let x = expanded(s);
            assert!(numer_denom(&x).0.is_zero(), "{s}");
            assert!(x.is_identically_zero(), "{s}");
        }
    }

    #[test]
    fn exponents_beyond_the_limit_leave_the_value_as_it_is() {
        // (1/y + 1)^K with K = 2^33: the denominator y^K has an exponent beyond
        // MAX_EXPONENT, so the value is its own numerator (exact), not (1 + y)^K / y.
        let y = Expr::var("y");
        let sum = Expr::add([Expr::pow(y.clone(), Expr::int(-1)), Expr::one()]);
        let big = Expr::pow(
            sum.clone(),
            Expr::num(Rational::from_integer(BigInt::from(1u64 << 33))),
        );
        assert_eq!(big.together(), big);
        // Within the limit the denominator is written out.
        let small = Expr::pow(sum, Expr::int(3));
        assert_eq!(small.together().to_string(), "(3*y + 3*y^2 + y^3 + 1)/y^3");
        // The exponents of a denominator add up to at most MAX_EXPONENT.
        let at = |k: u64| {
            Expr::pow(
                y.clone(),
                Expr::num(Rational::from_integer(BigInt::from(k))),
            )
        };
        let edge = Expr::mul([at(MAX_EXPONENT - 1), at(1)]);
        assert_eq!(
            Expr::pow(edge.clone(), Expr::int(-1))
                .together()
                .to_string(),
            format!("1/y^{MAX_EXPONENT}")
        );
        let beyond = Expr::add([Expr::pow(at(MAX_EXPONENT + 1), Expr::int(-1)), Expr::one()]);
        assert_eq!(beyond.together(), beyond);
    }

    #[test]
    fn sums_over_common_denominators_that_are_not_zero() {
        for s in [
            "8000*pi^2/(400*pi^2 - 553) - 11060/(400*pi^2 - 553) - 21",
            "1/(a - b) - 1/(b - a)",
            "a/(x + 1)^2 - a/(x + 1)",
            "x/y - x/y^2",
        ] {
            let x = expanded(s);
            assert!(!numer_denom(&x).0.is_zero(), "{s}");
            assert!(!x.is_identically_zero(), "{s}");
        }
    }
}

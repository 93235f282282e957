//! Exact coefficient arithmetic with a machine-word fast path.
//!
//! [`Q`] is an exact rational that is either a reduced fraction of `i64`s or a
//! [`BigRational`]. Every operation is exact: a result that does not fit a machine word moves
//! to the big representation, never rounds. Stored numbers stay `BigRational` (in
//! `Node::Num`); `Q` only accumulates sums and products inside the smart constructors, where
//! `num-rational`'s normalisation through `BigInt` gcds and allocations dominated the cost.

use super::Rational;
use num_bigint::BigInt;
use num_traits::{One, ToPrimitive, Zero};

/// An exact rational: `Small(n, d)` has `d > 0` and `gcd(n, d) = 1`.
#[derive(Clone, Debug)]
pub(super) enum Q {
    /// `n / d` in machine words.
    Small(i64, i64),
    /// Anything larger (boxed, so that the common case moves two words and a tag).
    Big(Box<Rational>),
}

pub(super) fn gcd_u64(mut a: u64, mut b: u64) -> u64 {
    while b != 0 {
        let r = a % b;
        a = b;
        b = r;
    }
    a
}

fn gcd_u128(mut a: u128, mut b: u128) -> u128 {
    if a <= u128::from(u64::MAX) && b <= u128::from(u64::MAX) {
        return u128::from(gcd_u64(a as u64, b as u64));
    }
    while b != 0 {
        let r = a % b;
        a = b;
        b = r;
    }
    a
}

/// `n / d` (with `d > 0`) reduced, small if it fits.
pub(super) fn from_i128(n: i128, d: i128) -> Q {
    debug_assert!(d > 0);
    if let (Ok(n), Ok(d)) = (i64::try_from(n), i64::try_from(d)) {
        // In machine words: the gcd divides `d <= i64::MAX`, so it fits an `i64` too.
        let g = gcd_u64(n.unsigned_abs(), d.unsigned_abs()) as i64;
        return if g > 1 {
            Q::Small(n / g, d / g)
        } else {
            Q::Small(n, d)
        };
    }
    let g = gcd_u128(n.unsigned_abs(), d.unsigned_abs()) as i128;
    let (n, d) = if g > 1 { (n / g, d / g) } else { (n, d) };
    match (i64::try_from(n), i64::try_from(d)) {
        (Ok(n), Ok(d)) => Q::Small(n, d),
        _ => Q::Big(Box::new(Rational::new_raw(
            BigInt::from(n),
            BigInt::from(d),
        ))),
    }
}

impl Q {
    /// Zero.
    pub(super) fn zero() -> Q {
        Q::Small(0, 1)
    }

    /// One.
    pub(super) fn one() -> Q {
        Q::Small(1, 1)
    }

    /// The value of a stored number.
    pub(super) fn of(q: &Rational) -> Q {
        match (q.numer().to_i64(), q.denom().to_i64()) {
            (Some(n), Some(d)) => Q::Small(n, d),
            _ => Q::Big(Box::new(q.clone())),
        }
    }

    /// True if zero.
    pub(super) fn is_zero(&self) -> bool {
        match self {
            Q::Small(n, _) => *n == 0,
            Q::Big(q) => q.is_zero(),
        }
    }

    /// True if one.
    pub(super) fn is_one(&self) -> bool {
        match self {
            Q::Small(n, d) => *n == 1 && *d == 1,
            Q::Big(q) => q.is_one(),
        }
    }

    /// The stored form.
    pub(super) fn to_rational(&self) -> Rational {
        match self {
            Q::Small(n, d) => Rational::new_raw(BigInt::from(*n), BigInt::from(*d)),
            Q::Big(q) => (**q).clone(),
        }
    }

    fn big(&self) -> Rational {
        self.to_rational()
    }

    /// `self + other`.
    pub(super) fn add(&self, other: &Q) -> Q {
        match (self, other) {
            (Q::Small(a, b), Q::Small(c, d)) => {
                if *b == 1 && *d == 1 {
                    return match a.checked_add(*c) {
                        Some(s) => Q::Small(s, 1),
                        None => from_i128(i128::from(*a) + i128::from(*c), 1),
                    };
                }
                // The denominators are positive `i64`s, so their gcd and quotients are too.
                let g = gcd_u64(b.unsigned_abs(), d.unsigned_abs()) as i64;
                let (bg, dg) = (i128::from(*b / g), i128::from(*d / g));
                // |a*dg| and |c*bg| are below 2^126, so the sum cannot overflow.
                from_i128(
                    i128::from(*a) * dg + i128::from(*c) * bg,
                    i128::from(*b) * dg,
                )
            }
            _ => Q::Big(Box::new(self.big() + other.big())),
        }
    }

    /// `self * other`.
    pub(super) fn mul(&self, other: &Q) -> Q {
        match (self, other) {
            (Q::Small(1, 1), q) | (q, Q::Small(1, 1)) => q.clone(),
            (Q::Small(a, b), Q::Small(c, d)) => {
                if *b == 1 && *d == 1 {
                    return match a.checked_mul(*c) {
                        Some(p) => Q::Small(p, 1),
                        None => from_i128(i128::from(*a) * i128::from(*c), 1),
                    };
                }
                // The gcds divide in machine words (a gcd of 2^63 only with i64::MIN, whose
                // quotient is taken in i128).
                let g1 = gcd_u64(a.unsigned_abs(), d.unsigned_abs());
                let g2 = gcd_u64(c.unsigned_abs(), b.unsigned_abs());
                let div = |x: i64, g: u64| match i64::try_from(g) {
                    Ok(g) => i128::from(x / g),
                    Err(_) => i128::from(x) / g as i128,
                };
                let n = div(*a, g1) * div(*c, g2);
                let m = div(*b, g2) * div(*d, g1);
                match (i64::try_from(n), i64::try_from(m)) {
                    (Ok(n), Ok(m)) => Q::Small(n, m),
                    _ => Q::Big(Box::new(Rational::new_raw(
                        BigInt::from(n),
                        BigInt::from(m),
                    ))),
                }
            }
            _ => Q::Big(Box::new(self.big() * other.big())),
        }
    }

    /// True if `self` equals the stored number `q`.
    pub(super) fn equals(&self, q: &Rational) -> bool {
        match self {
            Q::Small(n, d) => q.numer().to_i64() == Some(*n) && q.denom().to_i64() == Some(*d),
            Q::Big(b) => **b == *q,
        }
    }
}

/// `gcd(a, b) >= 0`, in machine words when both fit.
pub(super) fn gcd_int(a: &BigInt, b: &BigInt) -> BigInt {
    use num_integer::Integer;
    match (a.to_i64(), b.to_i64()) {
        (Some(x), Some(y)) => BigInt::from(gcd_u64(x.unsigned_abs(), y.unsigned_abs())),
        _ => a.gcd(b),
    }
}

/// `lcm(a, b) >= 0`, in machine words when the result fits.
pub(super) fn lcm_int(a: &BigInt, b: &BigInt) -> BigInt {
    use num_integer::Integer;
    if let (Some(x), Some(y)) = (a.to_i64(), b.to_i64()) {
        let (x, y) = (x.unsigned_abs(), y.unsigned_abs());
        if x == 0 || y == 0 {
            return BigInt::zero();
        }
        if let Some(l) = (x / gcd_u64(x, y)).checked_mul(y) {
            return BigInt::from(l);
        }
    }
    a.lcm(b)
}

/// The gcd of the numerators and the lcm of the denominators of the numeric coefficients of
/// `terms` (1 for a term without one), in machine words while they fit: `(0, 1)` for no
/// terms.
pub(super) fn content_of_terms(terms: &[super::Expr]) -> (BigInt, BigInt) {
    let slow = || {
        let mut g = BigInt::zero();
        let mut l = BigInt::one();
        for t in terms {
            let c = t.split_coeff().0;
            g = gcd_int(&g, c.numer());
            l = lcm_int(&l, c.denom());
        }
        (g, l)
    };
    let (mut g, mut l) = (0u64, 1u64);
    for t in terms {
        let Q::Small(n, d) = t.coeff_q() else {
            return slow();
        };
        let d = d.unsigned_abs();
        g = gcd_u64(g, n.unsigned_abs());
        match (l / gcd_u64(l, d)).checked_mul(d) {
            Some(m) => l = m,
            None => return slow(),
        }
    }
    let fast = (BigInt::from(g), BigInt::from(l));
    debug_assert_eq!(fast, slow(), "content of {terms:?}");
    fast
}

/// The reduced rational `n / d` (`d != 0`), reduced in machine words when both fit.
pub(super) fn ratio(n: BigInt, d: BigInt) -> Rational {
    match (n.to_i64(), d.to_i64()) {
        (Some(x), Some(y)) if y != 0 => {
            from_i128(i128::from(x) * y.signum() as i128, i128::from(y).abs()).to_rational()
        }
        _ => Rational::new(n, d),
    }
}

/// `a * b`, exactly.
pub(crate) fn rat_mul(a: &Rational, b: &Rational) -> Rational {
    Q::of(a).mul(&Q::of(b)).to_rational()
}

/// `a + b`, exactly.
pub(crate) fn rat_add(a: &Rational, b: &Rational) -> Rational {
    Q::of(a).add(&Q::of(b)).to_rational()
}

/// `a - b`, exactly.
pub(crate) fn rat_sub(a: &Rational, b: &Rational) -> Rational {
    match Q::of(b) {
        Q::Small(n, d) if n != i64::MIN => Q::of(a).add(&Q::Small(-n, d)).to_rational(),
        _ => a - b,
    }
}

/// `a / b` (`b != 0`), exactly.
pub(super) fn rat_div(a: &Rational, b: &Rational) -> Rational {
    match Q::of(b) {
        Q::Small(n, d) if n != 0 && n != i64::MIN => {
            let inv = if n < 0 {
                Q::Small(-d, -n)
            } else {
                Q::Small(d, n)
            };
            Q::of(a).mul(&inv).to_rational()
        }
        _ => a / b,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn r(n: i64, d: i64) -> Rational {
        Rational::new(BigInt::from(n), BigInt::from(d))
    }

    #[test]
    fn small_arithmetic_agrees_with_big() {
        let values = [
            r(0, 1),
            r(1, 1),
            r(-1, 1),
            r(3, 7),
            r(-22, 15),
            r(i64::MAX, 1),
            r(i64::MIN + 1, 3),
            r(1, i64::MAX),
            r(i64::MAX - 1, i64::MAX),
        ];
        for a in &values {
            for b in &values {
                let (qa, qb) = (Q::of(a), Q::of(b));
                assert_eq!(qa.add(&qb).to_rational(), a + b, "{a} + {b}");
                assert_eq!(qa.mul(&qb).to_rational(), a * b, "{a} * {b}");
                let sum = qa.add(&qb).to_rational();
                assert_eq!(sum.numer(), (a + b).numer());
                assert_eq!(sum.denom(), (a + b).denom());
            }
        }
    }
}

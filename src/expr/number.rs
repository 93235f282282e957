//! Exact numbers: decimal literals, folded powers and radicals with square factors removed.

use super::{Expr, Node, Rational, MAX_FOLDED_BITS, MAX_FOLDED_EXPONENT};
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Pow, Signed, ToPrimitive, Zero};

/// Why a numeric literal was refused.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum NumberError {
    /// The text is not a number.
    #[error("malformed number")]
    Malformed,
    /// The decimal exponent is too large to hold exactly.
    #[error("exponent too large (at most {max} in absolute value)")]
    ExponentTooLarge {
        /// The largest accepted exponent.
        max: u32,
    },
}

/// The largest decimal exponent accepted in a literal such as `1e300`.
pub const MAX_DECIMAL_EXPONENT: u32 = 1000;

/// Parses a decimal literal exactly: `8.16` is 204/25 and `2.5e-3` is 1/400.
///
/// Accepts `digits[.digits][(e|E)[+-]digits]` and `.digits`; no sign (unary minus is an
/// operator of the expression language).
pub fn parse_decimal(text: &str) -> Result<Rational, NumberError> {
    let (mantissa, exponent) = match text.find(['e', 'E']) {
        Some(i) => (&text[..i], Some(&text[i + 1..])),
        None => (text, None),
    };
    let (int_part, frac_part) = match mantissa.find('.') {
        Some(i) => (&mantissa[..i], &mantissa[i + 1..]),
        None => (mantissa, ""),
    };
    let digits_ok = |s: &str| s.bytes().all(|b| b.is_ascii_digit());
    if (int_part.is_empty() && frac_part.is_empty())
        || !digits_ok(int_part)
        || !digits_ok(frac_part)
    {
        return Err(NumberError::Malformed);
    }
    let mut exp10: i64 = 0;
    if let Some(e) = exponent {
        let (neg, digits) = match e.as_bytes().first() {
            Some(b'-') => (true, &e[1..]),
            Some(b'+') => (false, &e[1..]),
            _ => (false, e),
        };
        if digits.is_empty() || !digits_ok(digits) {
            return Err(NumberError::Malformed);
        }
        let too_large = NumberError::ExponentTooLarge {
            max: MAX_DECIMAL_EXPONENT,
        };
        let v: i64 = digits.parse().map_err(|_| too_large.clone())?;
        if v > i64::from(MAX_DECIMAL_EXPONENT) {
            return Err(too_large);
        }
        exp10 = if neg { -v } else { v };
    }
    // Up to 18 digits and a small power of ten: machine words, the same reduced value.
    if int_part.len() + frac_part.len() <= 18
        && (-18..=0).contains(&(exp10 - frac_part.len() as i64))
    {
        let mantissa = int_part
            .bytes()
            .chain(frac_part.bytes())
            .fold(0i64, |m, b| m * 10 + i64::from(b - b'0'));
        let shift = u32::try_from(frac_part.len() as i64 - exp10).unwrap_or(0);
        return Ok(super::small::ratio(
            BigInt::from(mantissa),
            BigInt::from(10i64.pow(shift)),
        ));
    }
    let all_digits = format!("{int_part}{frac_part}");
    let mantissa: BigInt = if all_digits.is_empty() {
        BigInt::zero()
    } else {
        all_digits.parse().map_err(|_| NumberError::Malformed)?
    };
    exp10 -= frac_part.len() as i64;
    let ten = BigInt::from(10);
    let q = if exp10 >= 0 {
        Rational::from_integer(mantissa * Pow::pow(&ten, exp10.unsigned_abs()))
    } else {
        Rational::new(mantissa, Pow::pow(&ten, exp10.unsigned_abs()))
    };
    Ok(q)
}

fn symbolic_pow(b: &Rational, e: &Rational) -> Expr {
    Expr::from_node(Node::Pow(Expr::num(b.clone()), Expr::num(e.clone())))
}

/// `b ^ n` for an integer `n`, if the result is small enough to fold.
fn int_pow(b: &Rational, n: &BigInt) -> Option<Rational> {
    let k = n.magnitude().to_u32()?;
    if k > MAX_FOLDED_EXPONENT {
        return None;
    }
    let bits = b.numer().bits().max(b.denom().bits());
    if bits.saturating_mul(u64::from(k)) > MAX_FOLDED_BITS {
        return None;
    }
    if b.is_zero() && n.is_negative() {
        return None;
    }
    let p = Pow::pow(b, k);
    Some(if n.is_negative() { p.recip() } else { p })
}

/// Splits `n > 0` as `outside^q * inside` with `inside` free of small `q`-th power factors.
fn extract_root(n: &BigInt, q: u32) -> (BigInt, BigInt) {
    let mut inside = n.clone();
    let mut outside = BigInt::one();
    let r = inside.nth_root(q);
    if Pow::pow(&r, q) == inside {
        return (r, BigInt::one());
    }
    let mut p: u32 = 2;
    while p <= 1000 {
        let pq = Pow::pow(BigInt::from(p), q);
        if pq > inside {
            break;
        }
        while (&inside % &pq).is_zero() {
            inside /= &pq;
            outside *= p;
        }
        p += if p == 2 { 1 } else { 2 };
    }
    let r = inside.nth_root(q);
    if Pow::pow(&r, q) == inside {
        outside *= r;
        inside = BigInt::one();
    }
    (outside, inside)
}

/// `base ^ exp` for exact numbers, folded where the result is rational and small, with
/// perfect powers taken out of radicals and denominators rationalised:
/// `sqrt(100) = 10`, `sqrt(553/25) = sqrt(553)/5`, `2^(-1/2) = sqrt(2)/2`.
pub(super) fn numeric_pow(base: &Rational, exp: &Rational) -> Expr {
    use std::collections::HashMap;
    type Key = (i64, i64, i64, i64);
    thread_local! {
        /// Powers of numbers that fit machine words, computed once per thread (taking out the
        /// perfect powers of a radical factors integers).
        static POWERS: std::cell::RefCell<HashMap<Key, Expr>> = std::cell::RefCell::new(HashMap::new());
    }
    /// The most powers the table keeps before it starts over.
    const LIMIT: usize = 1024;
    let key = match (
        base.numer().to_i64(),
        base.denom().to_i64(),
        exp.numer().to_i64(),
        exp.denom().to_i64(),
    ) {
        (Some(a), Some(b), Some(c), Some(d)) => (a, b, c, d),
        _ => return numeric_pow_uncached(base, exp),
    };
    if let Some(e) = POWERS.with(|t| t.borrow().get(&key).cloned()) {
        return e;
    }
    let e = numeric_pow_uncached(base, exp);
    POWERS.with(|t| {
        let mut t = t.borrow_mut();
        if t.len() >= LIMIT {
            t.clear();
        }
        t.insert(key, e.clone());
    });
    e
}

/// [`numeric_pow`] without the table.
fn numeric_pow_uncached(base: &Rational, exp: &Rational) -> Expr {
    if exp.is_zero() {
        return Expr::one();
    }
    if base.is_one() || exp.is_one() {
        return Expr::num(base.clone());
    }
    if base.is_zero() {
        return if exp.is_positive() {
            Expr::zero()
        } else {
            symbolic_pow(base, exp)
        };
    }
    if exp.is_integer() {
        return match int_pow(base, exp.numer()) {
            Some(q) => Expr::num(q),
            None => symbolic_pow(base, exp),
        };
    }
    if base.is_negative() {
        if base == &-Rational::one() {
            return symbolic_pow(base, exp);
        }
        // (-b)^e stays a power of -1 times b^e only for real-valued odd roots; keep it whole.
        return symbolic_pow(base, exp);
    }
    let q = match exp.denom().to_u32() {
        Some(q) if q <= 64 => q,
        _ => return symbolic_pow(base, exp),
    };
    // exp = n + r/q with 0 < r < q.
    let n = exp.numer().div_floor(exp.denom());
    let r_big = exp.numer() - &n * exp.denom();
    let r = match r_big.to_u32() {
        Some(r) => r,
        None => return symbolic_pow(base, exp),
    };
    let Some(whole) = int_pow(base, &n) else {
        return symbolic_pow(base, exp);
    };
    // base^(r/q) = numer^(r/q) * denom^((q-r)/q) / denom.
    let numer = base.numer();
    let denom = base.denom();
    let mut coeff = whole;
    let mut factors: Vec<Expr> = Vec::new();
    let mut radical = |n: &BigInt, r: u32, coeff: &mut Rational| {
        if n.is_one() || r == 0 {
            return;
        }
        // n^(r/q) = (n^r)^(1/q) only for small n^r; otherwise keep n^(r/q) as it is.
        if n.bits().saturating_mul(u64::from(r)) > 4096 {
            factors.push(symbolic_pow(
                &Rational::from_integer(n.clone()),
                &Rational::new(BigInt::from(r), BigInt::from(q)),
            ));
            return;
        }
        let (out, inside) = extract_root(&Pow::pow(n, r), q);
        *coeff *= Rational::from_integer(out);
        if !inside.is_one() {
            // inside^(1/q), reduced: a perfect power of the radicand lowers the index.
            factors.push(reduced_root(inside, q));
        }
    };
    radical(numer, r, &mut coeff);
    if !denom.is_one() {
        radical(denom, q - r, &mut coeff);
        coeff /= Rational::from_integer(denom.clone());
    }
    // Build directly: the pieces are canonical powers of distinct positive integers.
    let mut all: super::Children = smallvec::smallvec![Expr::num(coeff)];
    all.retain(|f| !f.is_one());
    let mut radicals = merge_same_exponent(factors);
    radicals.sort();
    all.extend(radicals);
    match all.len() {
        0 => Expr::one(),
        1 => all.pop().expect("one"),
        _ => Expr::from_node(Node::Mul(all)),
    }
}

/// `inside^(1/q)`: if `inside` is a perfect `d`-th power for `d | q`, the index drops.
fn reduced_root(inside: BigInt, q: u32) -> Expr {
    let mut base = inside;
    let mut index = q;
    for d in (2..=q).rev() {
        if !index.is_multiple_of(d) {
            continue;
        }
        let r = base.nth_root(d);
        if Pow::pow(&r, d) == base {
            base = r;
            index /= d;
        }
    }
    if index == 1 {
        return Expr::num(Rational::from_integer(base));
    }
    symbolic_pow(
        &Rational::from_integer(base),
        &Rational::new(BigInt::one(), BigInt::from(index)),
    )
}

fn merge_same_exponent(radicals: Vec<Expr>) -> Vec<Expr> {
    let mut by_exp: std::collections::BTreeMap<Expr, BigInt> = std::collections::BTreeMap::new();
    let mut other = Vec::new();
    for f in radicals {
        match f.node() {
            Node::Pow(b, e) if b.as_num().is_some_and(|q| q.is_integer()) => {
                *by_exp.entry(e.clone()).or_insert_with(BigInt::one) *=
                    b.as_num().expect("num").numer();
            }
            _ => other.push(f),
        }
    }
    for (e, b) in by_exp {
        other.push(Expr::from_node(Node::Pow(
            Expr::num(Rational::from_integer(b)),
            e,
        )));
    }
    other
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The value of a decimal by the definition: its digits over a power of ten.
    fn by_definition(digits: &str, frac_len: usize, exp10: i64) -> Rational {
        let m: BigInt = digits.parse().unwrap();
        let e = exp10 - frac_len as i64;
        let ten = BigInt::from(10);
        if e >= 0 {
            Rational::from_integer(m * Pow::pow(&ten, e.unsigned_abs()))
        } else {
            Rational::new(m, Pow::pow(&ten, e.unsigned_abs()))
        }
    }

    #[test]
    fn decimals_are_exact_on_both_sides_of_the_machine_word_route() {
        for (text, digits, frac, exp) in [
            ("0.01", "001", 2, 0),
            ("9.81", "981", 2, 0),
            ("1000", "1000", 0, 0),
            ("0.175", "0175", 3, 0),
            ("2.5e-3", "25", 1, -3),
            ("1e3", "1", 0, 3),
            ("123456789012345678", "123456789012345678", 0, 0),
            ("1234567890123456789", "1234567890123456789", 0, 0),
            ("0.123456789012345678", "0123456789012345678", 18, 0),
            ("5e-18", "5", 0, -18),
            ("5e-19", "5", 0, -19),
            ("10.000", "10000", 3, 0),
        ] {
            assert_eq!(
                parse_decimal(text).unwrap(),
                by_definition(digits, frac, exp),
                "{text}"
            );
        }
    }
}

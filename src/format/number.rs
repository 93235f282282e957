//! Decimals for reading: one rounding ([`parts`]), printed per target.
//!
//! A number is rounded once to its significant digits by `std`'s exact formatting and split
//! into a mantissa without trailing zeros and, outside `[1e-4, 1e6)`, a decimal exponent.
//! [`plain`], [`latex`] and [`html`] print those parts; [`exact`] says when the rounded
//! decimal is the exact value of a rational, so that an artifact may write `=` instead of `≈`.

use crate::expr::{parse_decimal, Rational};

/// The significant digits of a decimal for reading.
pub const SIGNIFICANT_DIGITS: usize = 6;

/// `x` with `sig` significant digits, as `(mantissa, exponent)`: the mantissa has no trailing
/// zeros, and the exponent is `Some` when scientific notation reads better (outside
/// `[1e-4, 1e6)`). Zero is `0`; a value that is not finite is `NaN`, `inf` or `-inf`.
pub fn parts(x: f64, sig: usize) -> (String, Option<i32>) {
    let sig = sig.max(1);
    if !x.is_finite() {
        return (format!("{x}"), None);
    }
    if x == 0.0 {
        return ("0".into(), None);
    }
    let sci = format!("{:.*e}", sig - 1, x);
    let (mantissa, exp) = sci.split_once('e').unwrap_or((&sci, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    if !(-4..6).contains(&exp) {
        return (trim_zeros(mantissa), Some(exp));
    }
    // Rounded at the same decimal place as the mantissa (or one place coarser after a carry
    // to a power of ten, which rounds the same), so the fixed-point digits are the mantissa's.
    let (sign, digits) = match mantissa.strip_prefix('-') {
        Some(m) => ("-", m.replace('.', "")),
        None => ("", mantissa.replace('.', "")),
    };
    let fixed = match usize::try_from(exp) {
        Ok(e) if e < digits.len() => format!("{sign}{}.{}", &digits[..=e], &digits[e + 1..]),
        Ok(_) => {
            let decimals = usize::try_from(sig as i32 - 1 - exp).unwrap_or(0);
            format!("{x:.decimals$}")
        }
        Err(_) => format!("{sign}0.{}{digits}", "0".repeat((-exp - 1) as usize)),
    };
    (trim_zeros(&fixed), None)
}

/// `1.500` → `1.5`, `2.000` → `2`, `-0` → `0`.
fn trim_zeros(s: &str) -> String {
    let t = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    };
    if t == "-0" {
        "0".into()
    } else {
        t.to_string()
    }
}

/// Plain ASCII with `sig` significant digits, an exponent as `e`: `0.0707107`, `-2.5e-7`.
pub fn plain_sig(x: f64, sig: usize) -> String {
    match parts(x, sig) {
        (m, None) => m,
        (m, Some(e)) => format!("{m}e{e}"),
    }
}

/// [`plain_sig`] with [`SIGNIFICANT_DIGITS`]: `0.0707107`, `1.23457e8`.
pub fn plain(x: f64) -> String {
    plain_sig(x, SIGNIFICANT_DIGITS)
}

/// LaTeX math: `0.299272`, `-1.5 \times 10^{-9}`, `10^{-8}`.
pub fn latex(x: f64) -> String {
    match parts(x, SIGNIFICANT_DIGITS) {
        (m, None) => m,
        (m, Some(e)) if m == "1" => format!("10^{{{e}}}"),
        (m, Some(e)) if m == "-1" => format!("-10^{{{e}}}"),
        (m, Some(e)) => format!("{m} \\times 10^{{{e}}}"),
    }
}

/// HTML text with the minus sign U+2212: `0.299272`, `−1.5 × 10<sup>−9</sup>`.
pub fn html(x: f64) -> String {
    match parts(x, SIGNIFICANT_DIGITS) {
        (m, None) => m,
        (m, Some(e)) => format!("{m} × 10<sup>{e}</sup>"),
    }
    .replace('-', "−")
}

/// The value of `q` when [`plain`] (and so [`latex`] and [`html`]) shows it exactly: `0.002`,
/// `2e11`, but not `1/3`.
pub fn exact(q: &Rational) -> Option<f64> {
    let v = num_traits::ToPrimitive::to_f64(q)?;
    let (mantissa, exp) = parts(v, SIGNIFICANT_DIGITS);
    let mut back = parse_decimal(mantissa.trim_start_matches('-')).ok()?;
    if let Some(e) = exp {
        back *= Rational::from_integer(10.into()).pow(e);
    }
    if v < 0.0 {
        back = -back;
    }
    (&back == q).then_some(v)
}

/// The most significant digits [`exact_decimal`] writes out.
pub const EXACT_DIGITS: usize = 17;

/// `q` written exactly as a decimal, without an exponent, when it terminates (its denominator
/// has no prime factor but 2 and 5) within [`EXACT_DIGITS`] significant digits: `12.5`,
/// `0.025`, `-1200`, `0.00000001`; `None` for `1/3`.
pub fn exact_decimal(q: &Rational) -> Option<String> {
    use num_bigint::BigInt;
    use num_traits::{Signed, Zero};
    let mut d = q.denom().clone();
    let mut places = [0u32; 2];
    for (count, p) in places.iter_mut().zip([2u32, 5]) {
        let p = BigInt::from(p);
        while (&d % &p).is_zero() {
            d /= &p;
            *count += 1;
        }
    }
    let places = places[0].max(places[1]);
    if d != BigInt::from(1) {
        return None;
    }
    let scaled = (q * Rational::from_integer(BigInt::from(10).pow(places))).to_integer();
    let digits = scaled.abs().to_string();
    if digits.trim_end_matches('0').len() > EXACT_DIGITS {
        return None;
    }
    let sign = if q.is_negative() { "-" } else { "" };
    if places == 0 {
        return Some(format!("{sign}{digits}"));
    }
    let places = places as usize;
    let padded = format!("{digits:0>width$}", width = places + 1);
    let (int, frac) = padded.split_at(padded.len() - places);
    Some(format!("{sign}{int}.{frac}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64, d: i64) -> Rational {
        Rational::new(n.into(), d.into())
    }

    #[test]
    fn plain_decimals() {
        assert_eq!(plain(0.0707106781), "0.0707107");
        assert_eq!(plain(1.0), "1");
        assert_eq!(plain(-2.5e-7), "-2.5e-7");
        assert_eq!(plain(123456789.0), "1.23457e8");
        assert_eq!(plain(999999.6), "1e6");
        assert_eq!(plain(-0.0), "0");
        assert_eq!(plain_sig(1.0 / 3.0, 7), "0.3333333");
    }

    #[test]
    fn every_target_rounds_alike() {
        for x in [0.299272, -1.5e-9, 1e-8, 2e11, 123.4565, 9.9999996, 5e-5] {
            let p = plain(x);
            let tex = latex(x);
            let web = html(x);
            match p.split_once('e') {
                None => {
                    assert_eq!(tex, p);
                    assert_eq!(web, p.replace('-', "−"));
                }
                Some((m, e)) => {
                    assert!(tex.ends_with(&format!("10^{{{e}}}")), "{tex}");
                    assert!(m == "1" || tex.starts_with(m), "{tex}");
                    assert_eq!(web, format!("{m} × 10<sup>{e}</sup>").replace('-', "−"));
                }
            }
        }
        assert_eq!(latex(-1.5e-9), "-1.5 \\times 10^{-9}");
        assert_eq!(latex(1e-8), "10^{-8}");
        assert_eq!(html(2e11), "2 × 10<sup>11</sup>");
    }

    #[test]
    fn exact_decimals_written_out() {
        let cases: &[((i64, i64), Option<&str>)] = &[
            ((25, 2), Some("12.5")),
            ((1, 40), Some("0.025")),
            ((-1200, 1), Some("-1200")),
            ((-3, 4), Some("-0.75")),
            ((1, 100_000_000), Some("0.00000001")),
            ((1, 3), None),
            ((3125, 10442), None),
            // 17 significant digits are written; 18 are not.
            (
                (12_345_678_901_234_567, 10_000_000_000),
                Some("1234567.8901234567"),
            ),
            ((123_456_789_012_345_678, 1000), None),
            // Trailing zeros of an integer are not significant digits.
            ((2_000_000_000_000_000_000, 1), Some("2000000000000000000")),
        ];
        for &((n, d), want) in cases {
            assert_eq!(exact_decimal(&q(n, d)).as_deref(), want, "{n}/{d}");
            // What is written reads back as the number itself.
            if let Some(text) = exact_decimal(&q(n, d)) {
                let back = parse_decimal(text.trim_start_matches('-')).expect("a decimal");
                let back = if n < 0 { -back } else { back };
                assert_eq!(back, q(n, d));
            }
        }
    }

    #[test]
    fn exact_decimals() {
        assert_eq!(exact(&q(1, 100)), Some(0.01));
        assert_eq!(exact(&q(204, 25)), Some(8.16));
        assert_eq!(exact(&q(-7, 40)), Some(-0.175));
        assert_eq!(exact(&q(1, 3)), None);
        assert_eq!(exact(&q(3125, 10442)), None);
        assert_eq!(exact(&q(1, 100_000_000)), Some(1e-8));
        assert_eq!(exact(&q(200_000_000_000, 1)), Some(2e11));
        assert_eq!(exact(&q(1, 300_000_000)), None);
        assert_eq!(exact(&q(1_234_567, 1000)), None);
    }

    #[test]
    fn decimals() {
        let cases: &[(f64, &str)] = &[
            (0.0, "0"),
            (-0.0, "0"),
            (10.0, "10"),
            (0.01, "0.01"),
            (3125.0 / 10442.0, "0.299272"),
            (-151029.0 / 522100.0, "-0.289272"),
            (4.703190404, "4.70319"),
            (123456.7, "123457"),
            (1234567.0, "1.23457 \\times 10^{6}"),
            (1.5e-9, "1.5 \\times 10^{-9}"),
            (1e-12, "10^{-12}"),
            (0.00012345678, "0.000123457"),
            (9.9999999, "10"),
        ];
        for (x, want) in cases {
            assert_eq!(latex(*x), *want, "{x}");
        }
    }

    /// The fixed-point digits taken from the mantissa are those of a second formatting.
    #[test]
    fn decimal_parts_sig_matches_fixed_formatting() {
        fn reference(x: f64, sig: usize) -> (String, Option<i32>) {
            let sci = format!("{:.*e}", sig - 1, x);
            let (mantissa, exp) = sci.split_once('e').unwrap();
            let exp: i32 = exp.parse().unwrap();
            if (-4..6).contains(&exp) {
                let decimals = usize::try_from(sig as i32 - 1 - exp).unwrap_or(0);
                (trim_zeros(&format!("{x:.decimals$}")), None)
            } else {
                (trim_zeros(mantissa), Some(exp))
            }
        }
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        let mut xs = vec![
            9.9999996,
            0.99999996,
            99999.996,
            0.000099999996,
            1.0,
            -1.0,
            0.5,
        ];
        for _ in 0..20_000 {
            let m = (next() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
            let e = (next() % 14) as i32 - 7;
            xs.push(m * 10f64.powi(e));
        }
        for x in xs {
            for sig in [1, 2, 4, 6, 7, 12] {
                assert_eq!(parts(x, sig), reference(x, sig), "{x} at {sig}");
            }
        }
    }

    #[test]
    fn plot_numbers() {
        let plot = |x: f64| plain_sig(x, 7);
        assert_eq!(plot(0.0), "0");
        assert_eq!(plot(1.0), "1");
        assert_eq!(plot(0.0166666666), "0.01666667");
        assert_eq!(plot(10.0), "10");
        assert_eq!(plot(1.5e-9), "1.5e-9");
        assert_eq!(plot(-2.5), "-2.5");
    }
}

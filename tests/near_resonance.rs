//! Near resonance without lost digits (issue #5, PHYSICS.md §3): `harmonic::evaluate` agrees
//! with the exact response (12) to 1e-12 of the amplitude at relative detunings
//! `1 - omega/omega_n` of 1e-6, 1e-9 and 1e-12, and runs continuously into the resonance
//! solution (21).
//!
//! The reference is computed in exact rationals, with the cosine and sine of exact rational
//! arguments summed from their Taylor series to an error below 1e-40, so the cancellation in
//! `(cos(omega t) - cos(omega_n t)) / (omega_n^2 - omega^2)` costs it nothing.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

/// Times (exact in binary) at which the response is compared, over the example's 10 s.
const TIMES: &[f64] = &[0.25, 0.5, 1.0, 2.5, 4.0, 7.25, 9.5, 10.0];

fn q(s: &str) -> BigRational {
    harmonic::expr::parse_decimal(s).expect("a decimal")
}

fn from_f64(x: f64) -> BigRational {
    BigRational::from_float(x).expect("finite")
}

/// `(sin(a), cos(a))` for an exact rational `a`, to an absolute error below 1e-40.
fn sin_cos(a: &BigRational) -> (BigRational, BigRational) {
    let tiny = BigRational::new(BigInt::one(), BigInt::from(10).pow(40));
    let a2 = a * a;
    let (mut sin, mut cos) = (BigRational::zero(), BigRational::zero());
    // term_k = a^k / k!, alternating in pairs.
    let mut term = BigRational::one();
    let mut k: u64 = 0;
    loop {
        let sign = if (k / 2).is_multiple_of(2) { 1 } else { -1 };
        let signed = &term * BigRational::from_integer(BigInt::from(sign));
        if k.is_multiple_of(2) {
            cos += signed;
        } else {
            sin += signed;
        }
        k += 1;
        term = term * a / BigRational::from_integer(BigInt::from(k));
        if k > 2 && term.abs() < tiny && (&term * &a2).abs() < tiny {
            break;
        }
    }
    (sin, cos)
}

/// The exact (12): `x(t) = (v0/wn) sin(wn t) + x0 cos(wn t) + X (cos(w t) - cos(wn t))` with
/// `X = f0 / (wn^2 - w^2)`.
fn reference(wn: &BigRational, w: &BigRational, f0: &BigRational, t: f64) -> f64 {
    let (x0, v0) = (q("0.01"), q("0.01"));
    let t = from_f64(t);
    let (sin_n, cos_n) = sin_cos(&(wn * &t));
    let (_, cos_w) = sin_cos(&(w * &t));
    let big_x = f0 / (wn * wn - w * w);
    let x = &v0 / wn * sin_n + &x0 * &cos_n + big_x * (cos_w - cos_n);
    x.to_f64().expect("finite")
}

fn spring_mass(omega: &str) -> String {
    format!(
        r#"
name = "near_resonance"
title = "Spring-mass oscillator near resonance"
duration = 10.0
approximation = "none"

[coordinate]
symbol = "x"
unit = "m"
motion = "translation"

[parameters]
k     = {{ value = "1000", unit = "N/m" }}
m     = {{ value = "10",   unit = "kg" }}
F0    = {{ value = "100",  unit = "N" }}
omega = {{ value = "{omega}", unit = "rad/s" }}

[initial]
position = "0.01"
velocity = "0.01"

[balance]
inertia = "m"
terms = [
  {{ label = "spring", expr = "-k*x" }},
  {{ label = "applied force", expr = "F0*cos(omega*t)" }},
]
"#
    )
}

fn evaluate(omega: &str) -> Vec<(f64, f64, f64)> {
    let d = harmonic::report::derive_source("near_resonance.toml", &spring_mass(omega))
        .unwrap_or_else(|e| panic!("{e}"));
    harmonic::evaluate(&d, TIMES).expect("evaluates")
}

#[test]
fn evaluate_keeps_every_digit_near_resonance() {
    let (wn, f0) = (q("10"), q("10"));
    // omega = 10 (1 - detuning), written out exactly.
    for (detuning, omega) in [
        (1e-6, "9.99999"),
        (1e-9, "9.99999999"),
        (1e-12, "9.99999999999"),
    ] {
        let w = q(omega);
        let exact: Vec<f64> = TIMES.iter().map(|&t| reference(&wn, &w, &f0, t)).collect();
        let amplitude = exact.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for ((t, x, _), r) in evaluate(omega).into_iter().zip(&exact) {
            let error = (x - r).abs();
            assert!(
                error <= 1e-12 * amplitude,
                "detuning {detuning:e}, t = {t}: {x:e} vs exact {r:e} (error {:e} of the amplitude)",
                error / amplitude
            );
        }
    }
}

#[test]
fn near_resonance_runs_into_the_resonance_solution() {
    let at = evaluate("10");
    let near = evaluate("9.99999999999");
    let amplitude = at.iter().fold(0.0f64, |m, (_, x, _)| m.max(x.abs()));
    for ((t, x, v), (_, xn, vn)) in at.iter().zip(&near) {
        // The exact responses differ by about d(x)/d(omega) * 1e-11, below 1e-9 of the
        // amplitude over these 10 s; the velocities likewise, with a factor omega_n.
        assert!((x - xn).abs() <= 1e-9 * amplitude, "t = {t}: {x} vs {xn}");
        assert!(
            (v - vn).abs() <= 1e-8 * amplitude * 10.0,
            "t = {t}: {v} vs {vn}"
        );
    }
}

/// `verify` judges the closed form as `eval` evaluates it: 1e-9 from resonance (k = 100,
/// m = 1, omega = 10.000000001) the naive evaluation of (12) is off by about 7e-5 m, which once
/// made `verify` fail a correct answer; the accurate one agrees with the integration.
#[test]
fn verify_passes_a_correct_answer_near_resonance() {
    let text = spring_mass("10.000000001")
        .replace(
            "value = \"1000\", unit = \"N/m\"",
            "value = \"100\", unit = \"N/m\"",
        )
        .replace(
            "value = \"10\",   unit = \"kg\"",
            "value = \"1\",   unit = \"kg\"",
        );
    assert!(text.contains("\"100\", unit = \"N/m\"") && text.contains("\"1\",   unit = \"kg\""));
    let d = harmonic::report::derive_source("near_resonance.toml", &text)
        .unwrap_or_else(|e| panic!("{e}"));
    let report = harmonic::verify::verify(&d).expect("verifies");
    assert!(
        report.passed(),
        "max error {:e}, peak {:e}",
        report.linear_max_error,
        report.peak_closed_form
    );
    // The verified values are eval's.
    let times: Vec<f64> = report.samples.iter().map(|s| s.t).collect();
    let rows = harmonic::evaluate(&d, &times).expect("evaluates");
    for (s, (_, x, _)) in report.samples.iter().zip(rows) {
        assert_eq!(s.closed.to_bits(), x.to_bits(), "t = {}", s.t);
    }
}

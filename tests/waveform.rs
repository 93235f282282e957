//! Periodic drives given as a `[drive]` waveform (issue #24): the Fourier coefficients the
//! derivation uses against a numerical quadrature of the waveform written here (with the
//! conventions of `docs/FORMAT.md`), the response against a fourth-order Runge–Kutta integration of
//! the equation driven by the truncated series built here from the textbook coefficients
//! (square wave: `(4 A/pi) sum_{n odd} sin(n omega_0 t)/n`), the same system derived a second
//! way (Lagrange's equation, the drive as a generalised force), the amplitude of each harmonic
//! of the response against the transfer function `|b_n| / |k - m w^2 + i c w|`, and the
//! harmonic named nearest resonance against the one computed here.

use harmonic::derive::Derivation;
use std::collections::BTreeMap;
use std::f64::consts::PI;

fn derive(name: &str, text: &str) -> Derivation {
    harmonic::report::derive_source(name, text).unwrap_or_else(|f| panic!("{f}"))
}

const K: f64 = 1000.0;
const M: f64 = 10.0;
const F0: f64 = 100.0;
/// The period: omega_0 = pi rad/s, so the third harmonic (9.42 rad/s) is nearest
/// omega_n = 10 rad/s.
const T: f64 = 2.0;

/// A spring-mass (with a damper when `c > 0`) driven by a waveform, from rest at `x0`.
fn source(waveform: &str, harmonics: u32, c: &str, energy: bool) -> String {
    let damper = if c == "0" {
        String::new()
    } else {
        format!("c = {{ value = \"{c}\", unit = \"N*s/m\" }}\n")
    };
    let system = if energy {
        let dissipation = if c == "0" {
            String::new()
        } else {
            "dissipation = \"1/2*c*x'^2\"\n".to_string()
        };
        format!(
            "[energy]\nkinetic = \"1/2*m*x'^2\"\npotential = \"1/2*k*x^2\"\n{dissipation}forces = []\n"
        )
    } else {
        let damper_term = if c == "0" {
            ""
        } else {
            "  { label = \"damper\", expr = \"-c*x'\" },\n"
        };
        format!(
            "[balance]\ninertia = \"m\"\nterms = [\n  {{ label = \"spring\", expr = \"-k*x\" }},\n{damper_term}]\n"
        )
    };
    format!(
        r#"name = "wave"
title = "Waveform drive"
duration = 6.0

[coordinate]
symbol = "x"
unit = "m"
motion = "translation"

[parameters]
k  = {{ value = "{K}", unit = "N/m" }}
m  = {{ value = "{M}", unit = "kg" }}
{damper}F0 = {{ value = "{F0}", unit = "N" }}
T  = {{ value = "{T}", unit = "s" }}

[initial]
position = "0.002"
velocity = "-0.01"

[drive]
waveform = "{waveform}"
amplitude = "F0"
period = "T"
harmonics = {harmonics}

{system}"#
    )
}

/// The waveforms as `docs/FORMAT.md` defines them, for a peak value `a` and period `T`.
fn square(a: f64, t: f64) -> f64 {
    let s = (t / T).rem_euclid(1.0);
    if s < 0.5 {
        a
    } else {
        -a
    }
}

fn triangle(a: f64, t: f64) -> f64 {
    // 0 at t = 0, rising to a at T/4, down to -a at 3T/4.
    let s = (t / T).rem_euclid(1.0);
    if s <= 0.25 {
        4.0 * a * s
    } else if s <= 0.75 {
        2.0 * a - 4.0 * a * s
    } else {
        4.0 * a * (s - 1.0)
    }
}

fn sawtooth(a: f64, t: f64) -> f64 {
    // 2 a t / T on (-T/2, T/2), repeated.
    let s = (t / T + 0.5).rem_euclid(1.0) - 0.5;
    2.0 * a * s
}

/// `(a_n, b_n) = (2/T) ∫_0^T f(t) (cos, sin)(2 pi n t / T) dt` by the composite Simpson rule
/// on each smooth piece (the pieces' ends at multiples of T/4).
fn fourier_coefficients(f: &dyn Fn(f64) -> f64, n: u32) -> (f64, f64) {
    let w = 2.0 * PI * f64::from(n) / T;
    let (mut a, mut b) = (0.0, 0.0);
    let pieces = 4;
    let steps = 2000; // per piece, even
    for p in 0..pieces {
        let (lo, hi) = (T * p as f64 / 4.0, T * (p + 1) as f64 / 4.0);
        let h = (hi - lo) / steps as f64;
        for i in 0..=steps {
            let weight = if i == 0 || i == steps {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            // Inside the piece (an end is approached from inside, where f jumps).
            let t = lo + h * i as f64;
            let t_in = t.clamp(lo + 1e-12, hi - 1e-12);
            let v = f(t_in);
            a += weight * v * (w * t).cos() * h / 3.0;
            b += weight * v * (w * t).sin() * h / 3.0;
        }
    }
    (2.0 * a / T, 2.0 * b / T)
}

fn value(e: &harmonic::Expr) -> f64 {
    e.eval_f64(&BTreeMap::new()).expect("a number")
}

/// The `(n, b_n)` the derivation keeps.
fn kept(d: &Derivation) -> Vec<(u32, f64)> {
    d.fourier
        .as_ref()
        .expect("a Fourier series")
        .terms
        .iter()
        .map(|t| (t.n, value(t.coefficient_value.as_ref().expect("numbers"))))
        .collect()
}

#[track_caller]
fn check_coefficients(waveform: &str, f: &dyn Fn(f64) -> f64, expected_n: &[u32]) {
    let d = derive(
        "wave.toml",
        &source(waveform, expected_n.len() as u32, "0", false),
    );
    let kept = kept(&d);
    let ns: Vec<u32> = kept.iter().map(|k| k.0).collect();
    assert_eq!(ns, expected_n, "{waveform}: the kept harmonics");
    for (n, b) in &kept {
        let (a_q, b_q) = fourier_coefficients(f, *n);
        assert!(a_q.abs() < 1e-9, "{waveform}: a_{n} = {a_q} (odd waveform)");
        assert!(
            (b - b_q).abs() < 1e-9 * F0,
            "{waveform}: b_{n} = {b}, quadrature {b_q}"
        );
    }
    // The harmonics left out are zero (square, triangle) or later ones (sawtooth).
    for n in 1..*expected_n.last().unwrap() {
        if !expected_n.contains(&n) {
            let (_, b_q) = fourier_coefficients(f, n);
            assert!(b_q.abs() < 1e-9, "{waveform}: b_{n} = {b_q} should vanish");
        }
    }
}

#[test]
fn coefficients_equal_the_quadrature_of_each_waveform() {
    check_coefficients("square", &|t| square(F0, t), &[1, 3, 5, 7, 9]);
    check_coefficients("triangle", &|t| triangle(F0, t), &[1, 3, 5, 7]);
    check_coefficients("sawtooth", &|t| sawtooth(F0, t), &[1, 2, 3, 4, 5, 6]);
}

/// The textbook square-wave coefficients: `b_n = 4 F0/(n pi)`, n odd.
fn square_series(harmonics: u32) -> Vec<(f64, f64)> {
    (0..harmonics)
        .map(|k| {
            let n = f64::from(2 * k + 1);
            (n * 2.0 * PI / T, 4.0 * F0 / (n * PI))
        })
        .collect()
}

/// RK4 of `m x'' + c x' + k x = sum b sin(w t)` from (x0, v0), sampled at `times` (multiples
/// of the step).
fn rk4(series: &[(f64, f64)], c: f64, times: &[f64]) -> Vec<(f64, f64)> {
    let force = |t: f64| series.iter().map(|(w, b)| b * (w * t).sin()).sum::<f64>();
    let rhs = |t: f64, x: f64, v: f64| (v, (force(t) - c * v - K * x) / M);
    let h = 1e-4;
    let (mut t, mut x, mut v) = (0.0, 0.002, -0.01);
    let mut out = Vec::new();
    for &target in times {
        let steps = ((target - t) / h).round() as usize;
        for _ in 0..steps {
            let (k1x, k1v) = rhs(t, x, v);
            let (k2x, k2v) = rhs(t + h / 2.0, x + h / 2.0 * k1x, v + h / 2.0 * k1v);
            let (k3x, k3v) = rhs(t + h / 2.0, x + h / 2.0 * k2x, v + h / 2.0 * k2v);
            let (k4x, k4v) = rhs(t + h, x + h * k3x, v + h * k3v);
            x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            t += h;
        }
        out.push((x, v));
    }
    out
}

fn check_against_rk4(harmonics: u32, c: &str) {
    let times = [0.5, 1.0, 2.5, 4.0, 6.0];
    let series = square_series(harmonics);
    let reference = rk4(&series, c.parse().unwrap(), &times);
    let peak = reference.iter().map(|r| r.0.abs()).fold(0.0, f64::max);
    let cf: f64 = c.parse().unwrap();
    for energy in [false, true] {
        let d = derive("wave.toml", &source("square", harmonics, c, energy));
        // The series the derivation drives the system with is the textbook one.
        let kept = kept(&d);
        assert_eq!(kept.len(), series.len());
        for ((n, b), (_, b_ref)) in kept.iter().zip(&series) {
            assert!((b - b_ref).abs() < 1e-12 * F0, "b_{n}: {b} vs {b_ref}");
        }
        let rows = harmonic::evaluate(&d, &times).expect("evaluates");
        for ((t, x, v), (xr, vr)) in rows.iter().zip(&reference) {
            assert!(
                (x - xr).abs() < 1e-9 * peak,
                "N = {harmonics}, c = {c}, energy = {energy}: x({t}) = {x}, RK4 {xr}"
            );
            assert!(
                (v - vr).abs() < 1e-8 * peak * 10.0,
                "N = {harmonics}, c = {c}, energy = {energy}: x'({t}) = {v}, RK4 {vr}"
            );
        }
        // The amplitude of each harmonic of the response: |b_n| / |k - m w^2 + i c w|.
        let fourier = d.fourier.as_ref().unwrap();
        for (term, (w, b)) in fourier.terms.iter().zip(&series) {
            let expected = b.abs() / (K - M * w * w).hypot(cf * w);
            let x = term.amplitude_value.expect("an amplitude");
            assert!(
                (x - expected).abs() < 1e-12 * expected,
                "X_{} = {x}, transfer function {expected}",
                term.n
            );
        }
        // The harmonic nearest resonance: n omega_0 closest to omega_n = 10 rad/s.
        let wn = (K / M).sqrt();
        let nearest = series
            .iter()
            .enumerate()
            .min_by(|a, b| (a.1 .0 - wn).abs().total_cmp(&(b.1 .0 - wn).abs()))
            .map(|(k, _)| 2 * k as u32 + 1)
            .unwrap();
        assert_eq!(fourier.closest, Some(nearest));
        let step = d
            .steps
            .steps()
            .iter()
            .find(|s| s.rule.id() == "harmonic-response")
            .expect("the step harmonic-response");
        let text = step.text.to_string();
        assert!(
            text.contains(&format!("closest to resonance is n = {nearest},")),
            "{text}"
        );
    }
}

#[test]
fn square_wave_one_harmonic_matches_runge_kutta() {
    check_against_rk4(1, "0");
    check_against_rk4(1, "20");
}

#[test]
fn square_wave_five_harmonics_matches_runge_kutta() {
    check_against_rk4(5, "0");
    check_against_rk4(5, "20");
}

#[test]
fn square_wave_twenty_five_harmonics_matches_runge_kutta() {
    check_against_rk4(25, "0");
    check_against_rk4(25, "20");
}

#[test]
fn the_truncated_drive_approaches_the_waveform() {
    let d = derive("wave.toml", &source("square", 25, "0", false));
    let f = d.fourier.as_ref().unwrap();
    // Away from the jumps, 25 terms are within a few percent of the square wave.
    for t in [0.25, 0.5, 0.75, 1.3, 1.6] {
        let (sum, exact) = f.values_at(t).unwrap();
        assert_eq!(exact, square(F0, t));
        assert!((sum - exact).abs() < 0.05 * F0, "t = {t}: {sum} vs {exact}");
    }
}

//! The whole class of undetermined coefficients: forcing terms `t^k e^(a t) cos/sin(w t)`.
//! Each case is checked twice, independently of the solver: against the closed form that the
//! complex exponential gives here (`Re[c t^k e^(s t)]` through `P(s) = s^2 + b s + omega_n^2`
//! and, at a root of multiplicity `m`, through `P^(m)(s)`), and against a fourth-order
//! Runge–Kutta integration of the file's equation; and the modification rule's multiplicity
//! is the multiplicity of `s` among the characteristic roots.

use harmonic::derive::Derivation;
use num_complex::Complex64;
use std::process::Command;

fn derive(text: &str) -> Derivation {
    harmonic::report::derive_source("exponential.toml", text).unwrap_or_else(|f| panic!("{f}"))
}

/// A file with `m`, `k`, `c` (when given) and further parameters, and one drive term.
fn file(params: &str, damped: bool, drive: &str, x0: &str, v0: &str) -> String {
    let damper = if damped {
        "  { label = \"damper\", expr = \"-c*x'\" },\n"
    } else {
        ""
    };
    format!(
        r#"
name = "exponential"
title = "Exponential drive"
duration = 6
approximation = "none"

[coordinate]
symbol = "x"
unit = "m"
motion = "translation"

[parameters]
{params}

[initial]
position = "{x0}"
velocity = "{v0}"

[balance]
inertia = "m"
terms = [
  {{ label = "spring", expr = "-k*x" }},
{damper}  {{ label = "drive", expr = "{drive}" }},
]
"#
    )
}

/// `harmonic eval` of a file's text at `times`: `(x, x')` per time.
fn eval(text: &str, times: &[f64]) -> Vec<(f64, f64)> {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("exponential.toml");
    std::fs::write(&path, text).expect("write");
    let at = times
        .iter()
        .map(|t| t.to_string())
        .collect::<Vec<_>>()
        .join(",");
    let out = Command::new(env!("CARGO_BIN_EXE_harmonic"))
        .arg("eval")
        .arg(&path)
        .args(["--at", &at])
        .output()
        .expect("run harmonic");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| {
            let v: Vec<f64> = l.split(' ').map(|x| x.parse().expect("number")).collect();
            (v[1], v[2])
        })
        .collect()
}

/// RK4 of `x'' = f(t, x, x')`.
fn rk4(f: &dyn Fn(f64, f64, f64) -> f64, x0: f64, v0: f64, times: &[f64]) -> Vec<f64> {
    let h: f64 = 1e-4;
    let (mut t, mut x, mut v) = (0.0, x0, v0);
    let mut out = Vec::new();
    for &target in times {
        while t < target - 1e-12 {
            let s = h.min(target - t);
            let a1 = f(t, x, v);
            let (x2, v2) = (x + 0.5 * s * v, v + 0.5 * s * a1);
            let a2 = f(t + 0.5 * s, x2, v2);
            let (x3, v3) = (x + 0.5 * s * v2, v + 0.5 * s * a2);
            let a3 = f(t + 0.5 * s, x3, v3);
            let (x4, v4) = (x + s * v3, v + s * a3);
            let a4 = f(t + s, x4, v4);
            x += s / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4);
            v += s / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
            t += s;
        }
        out.push(x);
    }
    out
}

/// The particular solution of `x'' + b x' + wn2 x = Re[c t^k e^(s t)]` for `k <= 1` at a
/// root of multiplicity `mult` (0, 1 or 2), by the exponential shift: with `P(z) = z^2 + b z
/// + wn2`, `x_p = Re[c e^(s t) q(t)]` where `q` solves `P(s) q + P'(s) q' + q'' = t^k`.
fn particular(b: f64, wn2: f64, c: Complex64, k: u32, s: Complex64, mult: u32, t: f64) -> f64 {
    let p = s * s + b * s + wn2;
    let dp = 2.0 * s + b;
    let q = match (mult, k) {
        (0, 0) => Complex64::new(1.0, 0.0) / p,
        (0, 1) => t / p - dp / (p * p),
        (1, 0) => t / dp,
        // P(s) = 0: dp q' + q'' = t with q = alpha t^2 + beta t: 2 alpha dp = 1, dp beta + 2 alpha = 0.
        (1, 1) => {
            let alpha = 0.5 / dp;
            let beta = -2.0 * alpha / dp;
            alpha * t * t + beta * t
        }
        (2, 0) => Complex64::new(t * t / 2.0, 0.0),
        _ => unreachable!("not used"),
    };
    (c * (s * t).exp() * q).re
}

/// The homogeneous part that brings `x_p` to the initial conditions, for the roots of
/// `z^2 + b z + wn2` (distinct), evaluated at `t`: `x = x_p + A e^(r1 t) + B e^(r2 t)`.
fn with_initial(b: f64, wn2: f64, xp: &dyn Fn(f64) -> f64, x0: f64, v0: f64, t: f64) -> f64 {
    let disc = Complex64::new(b * b - 4.0 * wn2, 0.0).sqrt();
    let (r1, r2) = ((-b + disc) / 2.0, (-b - disc) / 2.0);
    let h = 1e-5;
    let (p0, dp0) = (xp(0.0), (xp(h) - xp(-h)) / (2.0 * h));
    // A + B = x0 - p0, r1 A + r2 B = v0 - dp0.
    let (u, w) = (Complex64::new(x0 - p0, 0.0), Complex64::new(v0 - dp0, 0.0));
    let big_b = (w - r1 * u) / (r2 - r1);
    let big_a = u - big_b;
    xp(t) + (big_a * (r1 * t).exp() + big_b * (r2 * t).exp()).re
}

#[track_caller]
fn agree(got: &[(f64, f64)], want: &[f64], tolerance: f64, what: &str) {
    let peak = want.iter().fold(0.0f64, |p, x| p.max(x.abs()));
    for (i, ((x, _), w)) in got.iter().zip(want).enumerate() {
        assert!(
            (x - w).abs() <= tolerance * peak,
            "{what}: sample {i}: {x} vs {w} (peak {peak})"
        );
    }
}

fn multiplicities(d: &Derivation) -> Vec<u32> {
    d.numeric
        .as_ref()
        .expect("numbers")
        .frequencies
        .iter()
        .map(|f| f.multiplicity)
        .collect()
}

const TIMES: [f64; 13] = [
    0.0, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0, 6.0,
];

#[test]
fn an_exponential_push_on_an_undamped_spring() {
    // x'' + 100 x = 10 e^(-2 t), from x = 0.01, x' = 0.
    let text = file(
        r#"m = { value = "1", unit = "kg" }
k = { value = "100", unit = "N/m" }
F0 = { value = "10", unit = "N" }
tau = { value = "0.5", unit = "s" }"#,
        false,
        "F0*exp(-t/tau)",
        "0.01",
        "0",
    );
    assert_eq!(multiplicities(&derive(&text)), vec![0]);
    let xp = |t: f64| particular(0.0, 100.0, 10.0.into(), 0, (-2.0).into(), 0, t);
    let closed: Vec<f64> = TIMES
        .iter()
        .map(|&t| with_initial(0.0, 100.0, &xp, 0.01, 0.0, t))
        .collect();
    let got = eval(&text, &TIMES);
    agree(&got, &closed, 1e-9, "closed form");
    let f = |t: f64, x: f64, _v: f64| -100.0 * x + 10.0 * (-2.0 * t).exp();
    agree(&got, &rk4(&f, 0.01, 0.0, &TIMES), 1e-9, "integration");
}

#[test]
fn a_polynomial_times_an_exponential_on_a_damped_spring() {
    // 2 x'' + 4 x' + 200 x = 6 t e^(-3 t): b = 2, omega_n^2 = 100.
    let text = file(
        r#"m = { value = "2", unit = "kg" }
k = { value = "200", unit = "N/m" }
c = { value = "4", unit = "N*s/m" }
F0 = { value = "6", unit = "N/s" }"#,
        true,
        "F0*t*exp(-3*t)",
        "0",
        "0.1",
    );
    assert_eq!(multiplicities(&derive(&text)), vec![0]);
    let xp = |t: f64| particular(2.0, 100.0, 3.0.into(), 1, (-3.0).into(), 0, t);
    let closed: Vec<f64> = TIMES
        .iter()
        .map(|&t| with_initial(2.0, 100.0, &xp, 0.0, 0.1, t))
        .collect();
    let got = eval(&text, &TIMES);
    agree(&got, &closed, 1e-9, "closed form");
    let f = |t: f64, x: f64, v: f64| (-200.0 * x - 4.0 * v + 6.0 * t * (-3.0 * t).exp()) / 2.0;
    agree(&got, &rk4(&f, 0.0, 0.1, &TIMES), 1e-9, "integration");
}

#[test]
fn a_drive_at_the_damped_systems_own_mode_grows_as_t_e_minus_a_t() {
    // x'' + 2 x' + 100 x = 10 e^(-t) cos(sqrt(99) t): the roots are -1 ± i sqrt(99).
    let text = file(
        r#"m = { value = "1", unit = "kg" }
k = { value = "100", unit = "N/m" }
c = { value = "2", unit = "N*s/m" }
F0 = { value = "10", unit = "N" }
a = { value = "c/(2*m)", unit = "1/s" }
wd = { value = "sqrt(k/m - a^2)", unit = "rad/s" }"#,
        true,
        "F0*exp(-a*t)*cos(wd*t)",
        "0",
        "0",
    );
    let d = derive(&text);
    assert_eq!(multiplicities(&d), vec![1], "the modification rule applies");
    // The response has a t e^(-t) sin(sqrt(99) t) term.
    let response = d.response().expect("response");
    assert!(
        response.terms().iter().any(|term| {
            term.factors().contains(&harmonic::Expr::time())
                && harmonic::print::text(term).contains("exp(-t)*sin(3*sqrt(11)*t)")
        }),
        "{response}"
    );
    let s = Complex64::new(-1.0, 99f64.sqrt());
    let xp = |t: f64| particular(2.0, 100.0, 10.0.into(), 0, s, 1, t);
    let closed: Vec<f64> = TIMES
        .iter()
        .map(|&t| with_initial(2.0, 100.0, &xp, 0.0, 0.0, t))
        .collect();
    let got = eval(&text, &TIMES);
    agree(&got, &closed, 1e-9, "closed form");
    let w = 99f64.sqrt();
    let f = |t: f64, x: f64, v: f64| -100.0 * x - 2.0 * v + 10.0 * (-t).exp() * (w * t).cos();
    agree(&got, &rk4(&f, 0.0, 0.0, &TIMES), 1e-9, "integration");
}

#[test]
fn a_drive_at_the_double_root_of_critical_damping_gives_t_squared() {
    // x'' + 20 x' + 100 x = 5 e^(-10 t): the double root -10.
    let text = file(
        r#"m = { value = "1", unit = "kg" }
k = { value = "100", unit = "N/m" }
c = { value = "20", unit = "N*s/m" }
F0 = { value = "5", unit = "N" }"#,
        true,
        "F0*exp(-10*t)",
        "0.01",
        "0",
    );
    assert_eq!(multiplicities(&derive(&text)), vec![2]);
    let f = |t: f64, x: f64, v: f64| -100.0 * x - 20.0 * v + 5.0 * (-10.0 * t).exp();
    let times: Vec<f64> = TIMES.iter().map(|t| t / 4.0).collect();
    let want = rk4(&f, 0.01, 0.0, &times);
    agree(&eval(&text, &times), &want, 1e-9, "integration");
    // x = (x0 + (v0 + 10 x0) t) e^(-10 t) + 5 t^2 e^(-10 t)/2.
    let closed: Vec<f64> = times
        .iter()
        .map(|&t| (0.01 + 0.1 * t + 2.5 * t * t) * (-10.0 * t).exp())
        .collect();
    agree(&eval(&text, &times), &closed, 1e-12, "closed form");
}

#[test]
fn a_drive_at_a_root_of_an_overdamped_system() {
    // x'' + 5 x' + 4 x = e^(-t): the roots -1 and -4; x_p = t e^(-t)/3.
    let text = file(
        r#"m = { value = "1", unit = "kg" }
k = { value = "4", unit = "N/m" }
c = { value = "5", unit = "N*s/m" }
F0 = { value = "1", unit = "N" }"#,
        true,
        "F0*exp(-t)",
        "0",
        "0",
    );
    assert_eq!(multiplicities(&derive(&text)), vec![1]);
    let xp = |t: f64| particular(5.0, 4.0, 1.0.into(), 0, (-1.0).into(), 1, t);
    let closed: Vec<f64> = TIMES
        .iter()
        .map(|&t| with_initial(5.0, 4.0, &xp, 0.0, 0.0, t))
        .collect();
    agree(&eval(&text, &TIMES), &closed, 1e-9, "closed form");
}

#[test]
fn an_undamped_drive_at_omega_n_written_as_a_plain_number() {
    // x'' + 100 x = 10 cos(10 t): resonance, x_p = t sin(10 t)/2.
    let text = file(
        r#"m = { value = "1", unit = "kg" }
k = { value = "100", unit = "N/m" }
F0 = { value = "10", unit = "N" }"#,
        false,
        "F0*cos(10*t)",
        "0",
        "0",
    );
    let d = derive(&text);
    assert_eq!(multiplicities(&d), vec![1]);
    assert!(
        d.steps
            .steps()
            .iter()
            .any(|s| s.rule == harmonic::steps::Rule::PlainRate),
        "the plain rate is stated"
    );
    let closed: Vec<f64> = TIMES.iter().map(|&t| t * (10.0 * t).sin() / 2.0).collect();
    agree(&eval(&text, &TIMES), &closed, 1e-12, "closed form");
    let f = |t: f64, x: f64, _v: f64| -100.0 * x + 10.0 * (10.0 * t).cos();
    agree(
        &eval(&text, &TIMES),
        &rk4(&f, 0.0, 0.0, &TIMES),
        1e-9,
        "integration",
    );
}

#[test]
fn the_symbolic_case_split_names_the_root_condition() {
    // Symbolic: no values for a and wd.
    let text = file(
        r#"m = { value = "1", unit = "kg" }
k = { value = "100", unit = "N/m" }
c = { value = "2", unit = "N*s/m" }
F0 = { value = "10", unit = "N" }
a = { unit = "1/s" }
wd = { unit = "rad/s" }"#,
        true,
        "F0*exp(-a*t)*cos(wd*t)",
        "0",
        "0",
    );
    let d = derive(&text);
    let under: Vec<_> = d
        .general
        .iter()
        .filter(|c| c.regime == harmonic::solve::Regime::Underdamped)
        .collect();
    assert_eq!(under.len(), 2, "the general case and the drive at the root");
    let resonant = under.iter().find(|c| c.resonant).expect("resonant case");
    let condition = format!("{:?}", resonant.condition);
    assert!(condition.contains("omega_d"), "{condition}");
    assert_eq!(resonant.frequencies[0].multiplicity, 1);
}

#[test]
fn the_bundled_fading_drive_on_an_undamped_spring() {
    // derivations/decaying_drive.toml: x'' + 400 x = 20 e^(-2 t) cos(15 t), from rest; the
    // exponent -2 + 15 i is not a root of z^2 + 400.
    let text = std::fs::read_to_string("derivations/decaying_drive.toml").expect("bundled file");
    assert_eq!(multiplicities(&derive(&text)), vec![0]);
    let s = Complex64::new(-2.0, 15.0);
    let xp = |t: f64| particular(0.0, 400.0, 20.0.into(), 0, s, 0, t);
    let closed: Vec<f64> = TIMES
        .iter()
        .filter(|&&t| t <= 5.0)
        .map(|&t| with_initial(0.0, 400.0, &xp, 0.0, 0.0, t))
        .collect();
    let times: Vec<f64> = TIMES.iter().copied().filter(|&t| t <= 5.0).collect();
    let got = eval(&text, &times);
    // The reference takes x_p'(0) by a central difference (step 1e-5), whose error, about
    // h^2 |x_p'''(0)| / 6, is some 1e-9 of the peak at these frequencies.
    agree(&got, &closed, 1e-8, "closed form");
    let f = |t: f64, x: f64, _v: f64| -400.0 * x + 20.0 * (-2.0 * t).exp() * (15.0 * t).cos();
    agree(&got, &rk4(&f, 0.0, 0.0, &times), 1e-8, "integration");
}

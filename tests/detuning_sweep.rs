//! Every digit near every resonance (issue #23): for each forcing shape that the solver
//! accepts, with and without (tiny) damping, `harmonic::evaluate` gives `x` and `x'` within
//! 1e-12 of the peak of a high-precision reference at relative detunings `|omega/omega_n - 1|`
//! from 1e-15 to 1 on both sides, and at exactly 0.
//!
//! The reference is the engine's exact closed form (the numeric case, which the derivation
//! has substituted back into its equation symbolically) evaluated in fixed-point arithmetic
//! with 320 fractional bits: its cancellations cost it about 50 of them at a detuning of
//! 1e-15, far from the 53 that an f64 carries. It shares nothing with the evaluation under
//! test (neither `compile`, nor `eval_f64`, nor the response kernel).

use harmonic::{Expr, Func, Node};
use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

/// Fractional bits of the fixed-point reference.
const BITS: usize = 320;

/// A fixed-point number `n / 2^BITS`.
#[derive(Clone, Debug)]
struct Fx(BigInt);

impl Fx {
    fn one() -> Fx {
        Fx(BigInt::one() << BITS)
    }
    fn from_ratio(r: &BigRational) -> Fx {
        Fx((r.numer() << BITS) / r.denom())
    }
    fn from_f64(x: f64) -> Fx {
        Fx::from_ratio(&BigRational::from_float(x).expect("finite"))
    }
    fn from_int(n: i64) -> Fx {
        Fx(BigInt::from(n) << BITS)
    }
    fn add(&self, b: &Fx) -> Fx {
        Fx(&self.0 + &b.0)
    }
    fn sub(&self, b: &Fx) -> Fx {
        Fx(&self.0 - &b.0)
    }
    fn mul(&self, b: &Fx) -> Fx {
        Fx((&self.0 * &b.0) >> BITS)
    }
    fn div(&self, b: &Fx) -> Fx {
        assert!(!b.0.is_zero(), "division by zero in the reference");
        Fx((&self.0 << BITS) / &b.0)
    }
    fn div_int(&self, n: i64) -> Fx {
        Fx(&self.0 / BigInt::from(n))
    }
    fn is_negligible(&self) -> bool {
        self.0.abs() < BigInt::from(16)
    }
    fn to_f64(&self) -> f64 {
        BigRational::new(self.0.clone(), BigInt::one() << BITS)
            .to_f64()
            .expect("finite")
    }
    fn sqrt(&self) -> Fx {
        assert!(!self.0.is_negative(), "square root of a negative number");
        Fx((&self.0 << BITS).sqrt())
    }
    fn powi(&self, n: i64) -> Fx {
        let mut out = Fx::one();
        for _ in 0..n.unsigned_abs() {
            out = out.mul(self);
        }
        if n < 0 {
            Fx::one().div(&out)
        } else {
            out
        }
    }
    /// `atan(1/x)` for an integer `x > 1`.
    fn atan_inverse(x: i64) -> Fx {
        let x2 = x * x;
        let mut power = Fx::one().div_int(x);
        let mut sum = power.clone();
        let mut k = 1;
        while !power.is_negligible() {
            power = power.div_int(x2);
            let term = power.div_int(2 * k + 1);
            sum = if k % 2 == 1 {
                sum.sub(&term)
            } else {
                sum.add(&term)
            };
            k += 1;
        }
        sum
    }
    fn pi() -> Fx {
        // Machin: pi = 16 atan(1/5) - 4 atan(1/239).
        Fx(Fx::atan_inverse(5).0 * 16 - Fx::atan_inverse(239).0 * 4)
    }
    /// `(sin x, cos x)`, reduced to `|x| <= pi` first.
    fn sin_cos(&self) -> (Fx, Fx) {
        let pi = Fx::pi();
        let two_pi = Fx(&pi.0 * 2);
        let turns = (&self.0 + &pi.0).div_floor(&two_pi.0);
        let r = Fx(&self.0 - turns * &two_pi.0);
        let r = r.sub(&pi);
        // x = r + pi (mod 2 pi): sin x = -sin r, cos x = -cos r.
        let (mut sin, mut cos) = (Fx(BigInt::zero()), Fx(BigInt::zero()));
        let mut term = Fx::one();
        let mut k: i64 = 0;
        while !term.is_negligible() || k < 4 {
            match k % 4 {
                0 => cos = cos.add(&term),
                1 => sin = sin.add(&term),
                2 => cos = cos.sub(&term),
                _ => sin = sin.sub(&term),
            }
            k += 1;
            term = term.mul(&r).div_int(k);
        }
        (Fx(-sin.0), Fx(-cos.0))
    }
    fn exp(&self) -> Fx {
        // exp(x) = exp(x / 2^m)^(2^m) with |x / 2^m| < 1/16.
        let mut m = 0;
        let mut y = self.clone();
        while y.0.abs() > (BigInt::one() << (BITS - 4)) {
            y = Fx(y.0 >> 1);
            m += 1;
        }
        let mut sum = Fx::one();
        let mut term = Fx::one();
        let mut k = 0;
        while !term.is_negligible() {
            k += 1;
            term = term.mul(&y).div_int(k);
            sum = sum.add(&term);
        }
        for _ in 0..m {
            sum = sum.mul(&sum);
        }
        sum
    }
}

/// `e` at time `t`, in fixed point.
fn reference(e: &Expr, t: &Fx) -> Fx {
    match e.node() {
        Node::Num(r) => Fx::from_ratio(r),
        Node::Pi => Fx::pi(),
        Node::Sym(s) => {
            assert_eq!(s.to_string(), "t", "the numeric response has only t");
            t.clone()
        }
        Node::Add(terms) => terms
            .iter()
            .fold(Fx(BigInt::zero()), |acc, x| acc.add(&reference(x, t))),
        Node::Mul(factors) => factors
            .iter()
            .fold(Fx::one(), |acc, x| acc.mul(&reference(x, t))),
        Node::Pow(base, exponent) => {
            let q = exponent.as_num().expect("a number exponent");
            let b = reference(base, t);
            let b = match q.denom().to_i64() {
                Some(1) => b,
                Some(2) => b.sqrt(),
                _ => panic!("an exponent {q} in the reference"),
            };
            b.powi(q.numer().to_i64().expect("a small exponent"))
        }
        Node::Func(f, u) => {
            let u = reference(u, t);
            match f {
                Func::Sin => u.sin_cos().0,
                Func::Cos => u.sin_cos().1,
                Func::Tan => {
                    let (s, c) = u.sin_cos();
                    s.div(&c)
                }
                Func::Exp => u.exp(),
            }
        }
    }
}

/// The times of the comparison, over the files' 10 s.
const TIMES: &[f64] = &[0.0, 0.37, 1.0, 2.5, 4.1, 6.1, 7.75, 9.3, 10.0];

/// A spring-mass file with `k = 36`, `m = 1` (omega_n = 6), damping `c` (or none), and the
/// forcing `forcing` in the parameters `F0` (unit `f_unit`), `G` (unit `g_unit`) and `omega`.
fn file(forcing: &str, f_unit: &str, g_unit: &str, c: Option<&str>, omega: &str) -> String {
    let (damper, c_param) = match c {
        Some(c) => (
            "  { label = \"damper\", expr = \"-c*x'\" },\n".to_string(),
            format!("c     = {{ value = \"{c}\", unit = \"N*s/m\" }}\n"),
        ),
        None => (String::new(), String::new()),
    };
    format!(
        r#"name = "sweep"
title = "Detuning sweep"
duration = 10.0
approximation = "none"

[coordinate]
symbol = "x"
unit = "m"
motion = "translation"

[parameters]
k     = {{ value = "36", unit = "N/m" }}
m     = {{ value = "1", unit = "kg" }}
{c_param}F0    = {{ value = "1", unit = "{f_unit}" }}
G     = {{ value = "0.5", unit = "{g_unit}" }}
omega = {{ value = "{omega}", unit = "rad/s" }}

[initial]
position = "0.01"
velocity = "0.01"

[balance]
inertia = "m"
terms = [
  {{ label = "spring", expr = "-k*x" }},
{damper}  {{ label = "drive", expr = "{forcing}" }},
]
"#
    )
}

/// `6 (1 + sign 10^-j)` as an exact decimal.
fn detuned(j: usize, below: bool) -> String {
    if below {
        format!("5.{}4", "9".repeat(j - 1))
    } else {
        format!("6.{}6", "0".repeat(j - 1))
    }
}

/// The detuned driving frequencies: 6 (1 -+ 10^-j) for j = 15, 12, 9, 6, 3, 2, 1, and 6 (1 -+ 1/2),
/// 12, and exactly 6.
fn frequencies() -> Vec<(String, String)> {
    let mut out = vec![("0".to_string(), "6".to_string())];
    for j in [15, 12, 9, 6, 3, 2, 1] {
        for below in [true, false] {
            let sign = if below { "-" } else { "+" };
            out.push((format!("{sign}1e-{j}"), detuned(j, below)));
        }
    }
    out.push(("-0.5".to_string(), "3".to_string()));
    out.push(("+0.5".to_string(), "9".to_string()));
    out.push(("+1".to_string(), "12".to_string()));
    out
}

/// One forcing shape: the expression and the units of `F0` and `G`.
struct Shape {
    forcing: &'static str,
    f_unit: &'static str,
    g_unit: &'static str,
}

const SHAPES: &[Shape] = &[
    Shape {
        forcing: "F0*cos(omega*t)",
        f_unit: "N",
        g_unit: "N",
    },
    Shape {
        forcing: "F0*sin(omega*t)",
        f_unit: "N",
        g_unit: "N",
    },
    Shape {
        forcing: "F0*t*cos(omega*t)",
        f_unit: "N/s",
        g_unit: "N",
    },
    Shape {
        forcing: "F0*t^2*sin(omega*t)",
        f_unit: "N/s^2",
        g_unit: "N",
    },
    Shape {
        forcing: "F0*cos(omega*t + pi/6)",
        f_unit: "N",
        g_unit: "N",
    },
    Shape {
        forcing: "F0*cos(omega*t) + G*t",
        f_unit: "N",
        g_unit: "N/s",
    },
    Shape {
        forcing: "F0*sin(omega*t) + G",
        f_unit: "N",
        g_unit: "N",
    },
    Shape {
        forcing: "F0*cos(omega*t) + G*sin(2*omega*t)",
        f_unit: "N",
        g_unit: "N",
    },
];

/// Runs every detuning for one shape and damping; returns the worst error in units of the
/// peak, for the message.
fn sweep(shape: &Shape, c: Option<&str>) {
    for (detuning, omega) in frequencies() {
        let src = file(shape.forcing, shape.f_unit, shape.g_unit, c, &omega);
        let d = harmonic::report::derive_source("sweep.toml", &src)
            .unwrap_or_else(|e| panic!("{}, omega = {omega}: {e}", shape.forcing));
        let case = d.numeric.as_ref().expect("numbers");
        let rows = harmonic::evaluate(&d, TIMES).expect("evaluates");
        let exact: Vec<(f64, f64)> = TIMES
            .iter()
            .map(|&t| {
                let t = Fx::from_f64(t);
                (
                    reference(&case.response, &t).to_f64(),
                    reference(&case.velocity, &t).to_f64(),
                )
            })
            .collect();
        let peak_x = exact.iter().fold(0.0f64, |m, r| m.max(r.0.abs()));
        let peak_v = exact.iter().fold(0.0f64, |m, r| m.max(r.1.abs()));
        for ((t, x, v), (xr, vr)) in rows.iter().zip(&exact) {
            let (ex, ev) = ((x - xr).abs() / peak_x, (v - vr).abs() / peak_v);
            assert!(
                ex <= 1e-12 && ev <= 1e-12,
                "{} with c = {c:?}, detuning {detuning} (omega = {omega}), t = {t}: x = {x:e} (exact {xr:e}, error {ex:e} of the peak), x' = {v:e} (exact {vr:e}, error {ev:e})",
                shape.forcing
            );
        }
    }
}

#[test]
fn undamped_every_shape_at_every_detuning() {
    for shape in SHAPES {
        sweep(shape, None);
    }
}

#[test]
fn a_tiny_damper_at_every_detuning() {
    // c = 6e-7: zeta = c / (2 sqrt(k m)) = 5e-8.
    for shape in [&SHAPES[0], &SHAPES[2], &SHAPES[5]] {
        sweep(shape, Some("0.0000006"));
    }
}

#[test]
fn light_damping_at_every_detuning() {
    // c = 0.12: zeta = 0.01.
    for shape in [&SHAPES[0], &SHAPES[4]] {
        sweep(shape, Some("0.12"));
    }
}

#[test]
fn the_reference_is_right() {
    // The fixed-point functions against f64 where f64 is exact enough.
    for x in [-40.0, -3.0, -0.5, 0.0, 0.25, 1.0, 7.5, 60.0] {
        let fx = Fx::from_f64(x);
        let (s, c) = fx.sin_cos();
        assert!((s.to_f64() - f64::sin(x)).abs() < 1e-15, "sin {x}");
        assert!((c.to_f64() - f64::cos(x)).abs() < 1e-15, "cos {x}");
        let e = fx.exp().to_f64();
        assert!((e - x.exp()).abs() <= 1e-15 * x.exp(), "exp {x}");
    }
    assert!((Fx::pi().to_f64() - std::f64::consts::PI).abs() < 1e-16);
    assert!((Fx::from_int(2).sqrt().to_f64() - std::f64::consts::SQRT_2).abs() < 1e-16);
}

/// The issue's cases built by hand: `t cos(w t)` 7e-8 rad/s from omega_n = 6 reproduces its
/// initial velocity 0.164 and the exact response at t = 6.1, and `verify` passes on it, as on
/// a phase, an unrelated extra term and a tiny damper.
#[test]
fn the_cases_of_the_issue() {
    let src = file("F0*t*cos(omega*t)", "N/s", "N", None, "5.99999993")
        .replace("velocity = \"0.01\"", "velocity = \"0.164\"");
    let d = harmonic::report::derive_source("sweep.toml", &src).unwrap_or_else(|e| panic!("{e}"));
    let rows = harmonic::evaluate(&d, &[0.0, 6.1]).expect("evaluates");
    assert_eq!(rows[0].1, 0.01);
    assert!((rows[0].2 - 0.164).abs() < 1e-15, "{}", rows[0].2);
    let case = d.numeric.as_ref().unwrap();
    let exact = reference(&case.response, &Fx::from_f64(6.1)).to_f64();
    assert!(
        (rows[1].1 - exact).abs() <= 1e-13 * exact.abs(),
        "{} vs {exact}",
        rows[1].1
    );
    let cases = [
        file("F0*t*cos(omega*t)", "N/s", "N", None, "5.99999993"),
        file("F0*cos(omega*t + pi/6)", "N", "N", None, "5.99999999"),
        file("F0*cos(omega*t) + G*t", "N", "N/s", None, "5.99999999"),
        file("F0*cos(omega*t)", "N", "N", Some("0.0000006"), "5.99999999"),
        file("F0*cos(omega*t)", "N", "N", None, "6.000000001"),
    ];
    for src in cases {
        let d =
            harmonic::report::derive_source("sweep.toml", &src).unwrap_or_else(|e| panic!("{e}"));
        let report = harmonic::verify::verify(&d).expect("verifies");
        assert!(report.passed(), "{src}\n{}", report.table());
    }
}

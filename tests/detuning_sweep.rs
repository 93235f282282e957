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

#[path = "support/fixed.rs"]
mod fixed;

use fixed::{reference, Fx};

#[path = "support/sweep.rs"]
mod cases;

use cases::{file, frequencies, Shape, SHAPES};

/// The times of the comparison, over the files' 10 s.
const TIMES: &[f64] = &[0.0, 0.37, 1.0, 2.5, 4.1, 6.1, 7.75, 9.3, 10.0];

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

#[test]
fn near_critical_damping_at_every_detuning() {
    // c = 12 zeta: zeta = 1 - 1e-9, 1, 1 + 1e-9 and 1 + 1e-4, where the two real roots meet
    // or nearly meet.
    for c in ["11.999999988", "12", "12.000000012", "12.0012"] {
        sweep(&SHAPES[0], Some(c));
    }
}

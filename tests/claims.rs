//! The steady-state claims of every damped bundled derivation, each against an independent
//! route:
//! - the amplitude `X` and phase `phi` of each frequency (read off the particular solution)
//!   against a fit of the numerically integrated linear equation of motion, long after the
//!   transient has decayed (plain RK4 on `a q'' + b q' + c q = F(t)` with the file's numbers,
//!   nothing shared with the engine's integrator);
//! - the magnification `X omega_n^2 / f` and the lag `phi - psi` that the worked example
//!   states (with the forcing's own amplitude `f` and phase `psi` at that frequency) against
//!   the textbook's `1/sqrt((1 - r^2)^2 + (2 zeta r)^2)` and `atan2(2 zeta r, 1 - r^2)`.

use harmonic::derive::Derivation;
use harmonic::expr::{Expr, Symbol};
use std::collections::BTreeMap;
use std::f64::consts::TAU;
use std::path::Path;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The damped systems: every bundled derivation with a steady state (among them base
/// excitation and a rotating unbalance, whose forcing is not one `F0 cos(omega t)`), and any
/// problem of `tests/fixtures/claims/` with one.
fn damped_derivations() -> Vec<(String, Derivation)> {
    let mut out = Vec::new();
    let mut paths = Vec::new();
    for dir in ["derivations", "tests/fixtures/claims"] {
        paths.extend(
            std::fs::read_dir(Path::new(ROOT).join(dir))
                .expect("a folder of derivation files")
                .flatten()
                .map(|e| e.path())
                .filter(|p| p.extension().is_some_and(|x| x == "toml")),
        );
    }
    paths.sort();
    for path in paths {
        let text = std::fs::read_to_string(&path).expect("readable");
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let shown = path
            .strip_prefix(ROOT)
            .unwrap_or(&path)
            .display()
            .to_string();
        let d = harmonic::report::derive_source(&shown, &text).unwrap_or_else(|f| panic!("{f}"));
        if !d.steady.is_empty() {
            out.push((name, d));
        }
    }
    assert!(out.len() >= 4, "too few damped derivations: {}", out.len());
    out
}

fn num(e: &Expr) -> f64 {
    e.eval_f64(&BTreeMap::new()).expect("a number")
}

/// `(a, b, c, F(t))` of the linear equation of motion with the file's numbers.
fn equation(d: &Derivation) -> (f64, f64, f64, Expr) {
    let values = d.model.values();
    let v = |e: &Expr| num(&e.subs(&values));
    (
        v(&d.eom.inertia),
        v(&d.eom.damping),
        v(&d.eom.stiffness),
        d.eom.forcing.subs(&values),
    )
}

/// Samples `(t, q)` over the last `window` seconds before `t_end` (both ends included), by
/// RK4 with the step `dt`.
fn integrate(d: &Derivation, t_end: f64, dt: f64, window: f64) -> Vec<(f64, f64)> {
    let (a, b, c, forcing) = equation(d);
    let t_sym = Symbol::new("t");
    let f = forcing.compile(&[t_sym]).expect("the forcing compiles");
    let force = |t: f64| f.eval(&[t]).expect("the forcing has a value");
    let (x0, v0) = d.initial.as_ref().expect("initial conditions");
    let (mut q, mut v) = (num(x0), num(v0));
    let accel = |t: f64, q: f64, v: f64| (force(t) - b * v - c * q) / a;
    let steps = (t_end / dt).round() as usize;
    let first = steps - (window / dt).round() as usize;
    let mut samples = Vec::new();
    for i in 0..steps {
        let t = i as f64 * dt;
        if i >= first {
            samples.push((t, q));
        }
        let (k1q, k1v) = (v, accel(t, q, v));
        let (k2q, k2v) = (
            v + 0.5 * dt * k1v,
            accel(t + 0.5 * dt, q + 0.5 * dt * k1q, v + 0.5 * dt * k1v),
        );
        let (k3q, k3v) = (
            v + 0.5 * dt * k2v,
            accel(t + 0.5 * dt, q + 0.5 * dt * k2q, v + 0.5 * dt * k2v),
        );
        let (k4q, k4v) = (v + dt * k3v, accel(t + dt, q + dt * k3q, v + dt * k3v));
        q += dt / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
        v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    }
    samples.push((steps as f64 * dt, q));
    samples
}

#[test]
fn steady_state_amplitude_and_phase_match_the_integrated_response() {
    for (name, d) in damped_derivations() {
        let (a, b, c, _) = equation(&d);
        // The slowest decay rate of the free vibration: zeta omega_n for under- and critical
        // damping, the smaller real root's magnitude when overdamped.
        let decay = b / (2.0 * a);
        let wn = (c / a).sqrt();
        let zeta = b / (2.0 * (a * c).sqrt());
        let slowest = if zeta > 1.0 {
            wn * (zeta - (zeta * zeta - 1.0).sqrt())
        } else {
            decay
        };
        // Long enough that the transient is below 1e-12 of its start.
        let t_end = 28.0 / slowest;
        // A `[drive]` has one steady state per harmonic; tests/waveform.rs checks each
        // against the transfer function.
        if d.fourier.is_some() {
            continue;
        }
        let freqs: Vec<f64> = d.steady.iter().map(|s| num(&s.frequency)).collect();
        assert_eq!(freqs.len(), 1, "{name}: one driving frequency expected");
        let w = freqs[0];
        let period = TAU / w;
        let window = period * (4.0f64).max((20.0 / period).floor());
        let dt = period / 4000.0;
        let samples = integrate(&d, t_end + window, dt, window);
        // Project onto cos and sin over whole periods (trapezoidal rule, exact for the
        // harmonic at this frequency up to the step's rounding).
        let (mut ca, mut sa) = (0.0, 0.0);
        let n = samples.len();
        for (i, (t, q)) in samples.iter().enumerate() {
            let weight = if i == 0 || i + 1 == n { 0.5 } else { 1.0 };
            ca += weight * q * (w * t).cos();
            sa += weight * q * (w * t).sin();
        }
        let span = (n - 1) as f64 * dt;
        let (fit_a, fit_b) = (2.0 * ca * dt / span, 2.0 * sa * dt / span);
        let st = &d.steady[0];
        let (claim_a, claim_b) = (num(&st.cos_coefficient), num(&st.sin_coefficient));
        assert!(
            (fit_a - claim_a).abs() <= 1e-8 * claim_a.hypot(claim_b)
                && (fit_b - claim_b).abs() <= 1e-8 * claim_a.hypot(claim_b),
            "{name}: (A, B) = ({claim_a}, {claim_b}), the integrated response gives ({fit_a}, {fit_b})"
        );
        // The exact amplitude, evaluated in floating point, agrees to far more digits than
        // are shown; its value is the norm of the coefficients.
        let x = claim_a.hypot(claim_b);
        assert!(
            (num(&st.amplitude) - x).abs() <= 1e-9 * x,
            "{name}: the exact X is not the norm of (A, B)"
        );
        let fit_x = fit_a.hypot(fit_b);
        assert!(
            (fit_x - x).abs() <= 1e-8 * x,
            "{name}: X = {x}, the integrated response gives {fit_x}"
        );
        let fit_phi = fit_b.atan2(fit_a);
        let dphi = (fit_phi - st.phase).rem_euclid(TAU);
        assert!(
            dphi.min(TAU - dphi) <= 1e-8,
            "{name}: phi = {}, the integrated response gives {fit_phi}",
            st.phase
        );
    }
}

#[test]
fn magnification_and_lag_are_the_textbook_curve_at_the_operating_point() {
    for (name, d) in damped_derivations() {
        let (a, b, c, _) = equation(&d);
        let wn = (c / a).sqrt();
        let zeta = b / (2.0 * (a * c).sqrt());
        for st in &d.steady {
            let w = num(&st.frequency);
            let r = w / wn;
            let f = num(st.forcing_amplitude.as_ref().expect("a forcing amplitude"));
            let x = num(&st.cos_coefficient).hypot(num(&st.sin_coefficient));
            let magnification = x * wn * wn / f;
            let textbook = 1.0 / ((1.0 - r * r).powi(2) + (2.0 * zeta * r).powi(2)).sqrt();
            assert!(
                (magnification - textbook).abs() <= 1e-12 * textbook,
                "{name}: X omega_n^2 / f = {magnification}, the textbook gives {textbook}"
            );
            // One convention everywhere: phases in [0, 2 pi).
            assert!((0.0..TAU).contains(&st.phase), "{name}: phi = {}", st.phase);
            assert!(
                (0.0..TAU).contains(&st.forcing_phase),
                "{name}: psi = {}",
                st.forcing_phase
            );
            let lag = (st.phase - st.forcing_phase).rem_euclid(TAU);
            let textbook_lag = (2.0 * zeta * r).atan2(1.0 - r * r);
            let d_lag = (lag - textbook_lag).rem_euclid(TAU);
            assert!(
                d_lag.min(TAU - d_lag) <= 1e-12,
                "{name}: phi - psi = {lag}, the textbook gives {textbook_lag}"
            );
        }
    }
}

/// Base excitation (Inman's car on a bumpy road): the worked example states the true
/// steady-state amplitude, `X = Y T_d(r, zeta)` with Inman's displacement transmissibility,
/// and no formula for a single `f0 cos(omega t)` drive.
#[test]
fn base_excitation_worked_example_states_the_true_amplitude() {
    let path = Path::new(ROOT).join("derivations/base_excitation.toml");
    let text = std::fs::read_to_string(&path).expect("the fixture");
    let d = harmonic::report::derive_source("base_excitation.toml", &text)
        .unwrap_or_else(|f| panic!("{f}"));
    let templates = harmonic::emit::Templates::new().expect("templates");
    let doc = harmonic::emit::worked_example_checked(&d, &templates).expect("renders");
    let (m, k, c, y, w) = (1007.0f64, 40000.0, 2000.0, 0.01, 5.818);
    let (wn, zeta) = ((k / m).sqrt(), c / (2.0 * (k * m).sqrt()));
    let r = w / wn;
    let td = ((1.0 + (2.0 * zeta * r).powi(2))
        / ((1.0 - r * r).powi(2) + (2.0 * zeta * r).powi(2)))
    .sqrt();
    let line = doc
        .lines()
        .find(|l| l.trim_start().starts_with("X &") && l.contains("\\approx"))
        .expect("the amplitude line");
    let shown: f64 = line
        .split("\\approx")
        .nth(1)
        .and_then(|t| t.split('\\').next())
        .and_then(|t| t.trim().parse().ok())
        .unwrap_or_else(|| panic!("no number in {line:?}"));
    assert!(
        (shown - y * td).abs() <= 1e-5 * y * td,
        "X = {shown} in the worked example, Y T_d = {}",
        y * td
    );
    assert!(
        !doc.contains("f_{0}"),
        "a single-drive f0 in the worked example"
    );
}

//! The transmissibilities and the normalised unbalance amplitude that the derivation reports
//! (`Derivation::ratios`, the step `frequency-ratio`), against Inman's formulas (§2.4–2.5)
//! written here, against the steady state that `eval --steady-state` prints, and against a
//! fourth-order Runge–Kutta integration of the equation as the file writes it; the textbook
//! shapes of the curves (`X/Y = 1` at `r = 0` and at `r = √2` for every damping ratio,
//! `m X/(m0 e) → 1` for large `r`); and the recognition from the equation's structure alone.

use harmonic::derive::{Derivation, RatioKind};
use harmonic::expr::Symbol;
use std::collections::BTreeMap;
use std::process::Command;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn derive(name: &str, text: &str) -> Derivation {
    harmonic::report::derive_source(name, text).unwrap_or_else(|f| panic!("{f}"))
}

fn bundled(name: &str) -> String {
    std::fs::read_to_string(format!("{ROOT}/derivations/{name}.toml")).expect("bundled file")
}

/// The quantity of `kind` at `r` and `zeta`, from the derivation's exact formula.
fn formula_at(d: &Derivation, kind: RatioKind, r: f64, zeta: f64) -> f64 {
    let q = d
        .ratios
        .as_ref()
        .expect("ratios")
        .quantities
        .iter()
        .find(|q| q.kind == kind)
        .unwrap_or_else(|| panic!("no {kind:?}"));
    let env = BTreeMap::from([(Symbol::new("r"), r), (Symbol::new("zeta"), zeta)]);
    q.formula.eval_f64(&env).expect("a number")
}

fn value_of(d: &Derivation, kind: RatioKind) -> f64 {
    d.ratios
        .as_ref()
        .expect("ratios")
        .quantities
        .iter()
        .find(|q| q.kind == kind)
        .and_then(|q| q.value)
        .expect("a value")
}

#[track_caller]
fn close(actual: f64, expected: f64, tolerance: f64, what: &str) {
    assert!(
        (actual - expected).abs() <= tolerance * expected.abs().max(1e-300),
        "{what}: {actual} != {expected}"
    );
}

/// Inman (2.70): `X/Y = sqrt((1 + (2 zeta r)^2) / ((1 - r^2)^2 + (2 zeta r)^2))`.
fn inman_displacement(r: f64, zeta: f64) -> f64 {
    let d = (1.0 - r * r).powi(2) + (2.0 * zeta * r).powi(2);
    ((1.0 + (2.0 * zeta * r).powi(2)) / d).sqrt()
}

/// Inman (2.77): `F_T/(k Y) = r^2 X/Y`.
fn inman_force(r: f64, zeta: f64) -> f64 {
    r * r * inman_displacement(r, zeta)
}

/// Inman (2.84): `m X/(m0 e) = r^2 / sqrt((1 - r^2)^2 + (2 zeta r)^2)`.
fn inman_unbalance(r: f64, zeta: f64) -> f64 {
    r * r / ((1.0 - r * r).powi(2) + (2.0 * zeta * r).powi(2)).sqrt()
}

/// `harmonic eval FILE ARGS...` on a bundled file: the numbers of each line.
fn eval(name: &str, args: &[&str]) -> Vec<Vec<f64>> {
    let out = Command::new(env!("CARGO_BIN_EXE_harmonic"))
        .arg("eval")
        .arg(format!("{ROOT}/derivations/{name}.toml"))
        .args(args)
        .output()
        .expect("run harmonic");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| l.split(' ').map(|v| v.parse().expect("a number")).collect())
        .collect()
}

/// RK4 of `x'' = f(t, x, x')` from `(x0, v0)` with `n` steps per unit time, sampled at `at`
/// (ascending).
fn rk4(f: &dyn Fn(f64, f64, f64) -> f64, x0: f64, v0: f64, at: &[f64], n: usize) -> Vec<f64> {
    let h = 1.0 / n as f64;
    let (mut t, mut x, mut v) = (0.0, x0, v0);
    let mut out = Vec::new();
    for &target in at {
        while t < target - 1e-12 {
            let step = h.min(target - t);
            let k1 = (v, f(t, x, v));
            let k2 = (
                v + 0.5 * step * k1.1,
                f(t + 0.5 * step, x + 0.5 * step * k1.0, v + 0.5 * step * k1.1),
            );
            let k3 = (
                v + 0.5 * step * k2.1,
                f(t + 0.5 * step, x + 0.5 * step * k2.0, v + 0.5 * step * k2.1),
            );
            let k4 = (
                v + step * k3.1,
                f(t + step, x + step * k3.0, v + step * k3.1),
            );
            x += step / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            v += step / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
            t += step;
        }
        out.push(x);
    }
    out
}

// The car on the bumpy road (derivations/base_excitation.toml).
const CAR: (f64, f64, f64, f64, f64) = (1007.0, 40000.0, 2000.0, 0.01, 5.818);
// The machine with a rotating unbalance (derivations/unbalance.toml).
const MACHINE: (f64, f64, f64, f64, f64, f64) = (10.0, 4000.0, 40.0, 0.1, 0.05, 15.0);

#[test]
fn base_excitation_reports_inmans_transmissibilities() {
    let d = derive("base_excitation.toml", &bundled("base_excitation"));
    let (m, k, c, _, w) = CAR;
    let (wn, zeta) = ((k / m).sqrt(), c / (2.0 * (k * m).sqrt()));
    let r = w / wn;
    let ratios = d.ratios.as_ref().expect("ratios");
    close(ratios.ratio.expect("r"), r, 1e-12, "r");
    close(
        value_of(&d, RatioKind::DisplacementTransmissibility),
        inman_displacement(r, zeta),
        1e-12,
        "X/Y at the file's numbers",
    );
    close(
        value_of(&d, RatioKind::ForceTransmissibility),
        inman_force(r, zeta),
        1e-12,
        "F_T/(kY) at the file's numbers",
    );
    // Inman (2.71): the lag behind the base motion, tan theta = 2 zeta r^3/(1 + (4 zeta^2 - 1) r^2).
    let theta = (2.0 * zeta * r.powi(3)).atan2(1.0 + (4.0 * zeta * zeta - 1.0) * r * r);
    close(
        ratios.lag.expect("lag"),
        theta,
        1e-12,
        "lag behind the base",
    );
    assert_eq!(ratios.behind, "base motion");
    // The formulas at other points than the file's.
    for &z in &[0.01, 0.1, 0.5, 1.0, 2.0] {
        for &r in &[0.0, 0.3, 0.99, 1.0, 1.7, 5.0] {
            close(
                formula_at(&d, RatioKind::DisplacementTransmissibility, r, z),
                inman_displacement(r, z),
                1e-12,
                &format!("X/Y at r = {r}, zeta = {z}"),
            );
            let ft = formula_at(&d, RatioKind::ForceTransmissibility, r, z);
            if r == 0.0 {
                assert_eq!(ft, 0.0);
            } else {
                close(
                    ft,
                    inman_force(r, z),
                    1e-12,
                    &format!("F_T/(kY) at r = {r}"),
                );
            }
        }
    }
}

#[test]
fn the_transmissibility_has_the_textbook_shape() {
    let d = derive("base_excitation.toml", &bundled("base_excitation"));
    for &z in &[0.05, 0.1, 0.25, 0.5, 1.0] {
        let at = |r: f64| formula_at(&d, RatioKind::DisplacementTransmissibility, r, z);
        close(at(0.0), 1.0, 1e-14, "X/Y at r = 0");
        close(at(2f64.sqrt()), 1.0, 1e-12, "X/Y at r = sqrt(2)");
        assert!(
            at(1.2) > 1.0 && at(1.6) < 1.0,
            "amplification below sqrt 2 only"
        );
    }
}

#[test]
fn the_unbalance_reports_inmans_normalised_amplitude() {
    let d = derive("unbalance.toml", &bundled("unbalance"));
    let (m, k, c, _, _, w) = MACHINE;
    let (wn, zeta) = ((k / m).sqrt(), c / (2.0 * (k * m).sqrt()));
    let r = w / wn;
    close(
        value_of(&d, RatioKind::NormalisedAmplitude),
        inman_unbalance(r, zeta),
        1e-12,
        "m X/(m0 e)",
    );
    // Inman (2.85): tan theta = 2 zeta r/(1 - r^2), the lag behind the unbalance force.
    let ratios = d.ratios.as_ref().expect("ratios");
    close(
        ratios.lag.expect("lag"),
        (2.0 * zeta * r).atan2(1.0 - r * r),
        1e-12,
        "lag behind the unbalance force",
    );
    assert_eq!(ratios.behind, "unbalance force");
    for &z in &[0.05, 0.1, 0.25, 0.5, 1.0] {
        let at = |r: f64| formula_at(&d, RatioKind::NormalisedAmplitude, r, z);
        close(at(1e3), 1.0, 1e-5, "m X/(m0 e) for large r");
        close(at(0.5), inman_unbalance(0.5, z), 1e-12, "m X/(m0 e) at 0.5");
        assert_eq!(at(0.0), 0.0);
    }
}

#[test]
fn eval_agrees_with_the_reported_quantities_and_with_integration() {
    // Base excitation: m x'' = -k (x - y) - c (x' - y'), y = Y sin(w t).
    let (m, k, c, y, w) = CAR;
    let steady = eval("base_excitation", &["--steady-state"]);
    let d = derive("base_excitation.toml", &bundled("base_excitation"));
    close(
        steady[0][1] / y,
        value_of(&d, RatioKind::DisplacementTransmissibility),
        1e-12,
        "eval --steady-state X over Y",
    );
    let (x_amp, phi) = (steady[0][1], steady[0][2]);
    let f = move |t: f64, x: f64, v: f64| {
        let (ys, yd) = (y * (w * t).sin(), y * w * (w * t).cos());
        (-k * (x - ys) - c * (v - yd)) / m
    };
    let times: Vec<f64> = (0..=40).map(|i| 0.25 * i as f64).collect();
    let rk = rk4(&f, 0.0, 0.0, &times, 20_000);
    let at = times
        .iter()
        .map(|t| format!("{t}"))
        .collect::<Vec<_>>()
        .join(",");
    let lines = eval("base_excitation", &["--at", &at]);
    for ((t, want), line) in times.iter().zip(&rk).zip(&lines) {
        close(line[0], *t, 1e-15, "time");
        assert!(
            (line[1] - want).abs() <= 1e-9 * x_amp,
            "x({t}) = {} but integration gives {want}",
            line[1]
        );
    }
    // Late enough that the transient (e^{-zeta omega_n t}, zeta omega_n ≈ 1) is gone, the
    // integration is the steady state X cos(w t - phi).
    let late: Vec<f64> = (0..20).map(|i| 40.0 + 0.1 * i as f64).collect();
    for (t, x) in late.iter().zip(rk4(&f, 0.0, 0.0, &late, 20_000)) {
        let ss = x_amp * (w * t - phi).cos();
        assert!((x - ss).abs() <= 1e-9 * x_amp, "x_ss({t}) = {ss}, x = {x}");
    }

    // The unbalance: m x'' = -k x - c x' + m0 e w^2 sin(w t).
    let (m, k, c, m0, e, w) = MACHINE;
    let steady = eval("unbalance", &["--steady-state"]);
    let d = derive("unbalance.toml", &bundled("unbalance"));
    close(
        m * steady[0][1] / (m0 * e),
        value_of(&d, RatioKind::NormalisedAmplitude),
        1e-12,
        "eval --steady-state m X/(m0 e)",
    );
    let (x_amp, phi) = (steady[0][1], steady[0][2]);
    let f = move |t: f64, x: f64, v: f64| (-k * x - c * v + m0 * e * w * w * (w * t).sin()) / m;
    let late: Vec<f64> = (0..20).map(|i| 16.0 + 0.05 * i as f64).collect();
    for (t, x) in late.iter().zip(rk4(&f, 0.0, 0.0, &late, 20_000)) {
        let ss = x_amp * (w * t - phi).cos();
        assert!((x - ss).abs() <= 1e-9 * x_amp, "x_ss({t}) = {ss}, x = {x}");
    }
}

#[test]
fn a_squared_cosine_drive_evaluates_as_integrated() {
    // m x'' = -k x + F0 cos^2(w t), from x(0) = 0.01, x'(0) = 0.01.
    let (k, m, f0, w) = (1000.0, 10.0, 100.0, 8.16);
    let f = move |t: f64, x: f64, _v: f64| (-k * x + f0 * (w * t).cos().powi(2)) / m;
    let times: Vec<f64> = (0..=20).map(|i| 0.5 * i as f64).collect();
    let rk = rk4(&f, 0.01, 0.01, &times, 20_000);
    let at = times
        .iter()
        .map(|t| format!("{t}"))
        .collect::<Vec<_>>()
        .join(",");
    let peak = rk.iter().fold(0.0f64, |p, x| p.max(x.abs()));
    for (line, want) in eval("cos_squared", &["--at", &at]).iter().zip(&rk) {
        assert!(
            (line[1] - want).abs() <= 1e-9 * peak,
            "x({}) = {} but integration gives {want}",
            line[0],
            line[1]
        );
    }
}

/// A base-excited file with neutral labels and the given terms and parameters.
fn file(params: &str, prescribed: &str, terms: &str) -> String {
    format!(
        r#"
name = "structure"
title = "Structure"
approximation = "none"

[coordinate]
symbol = "x"
unit = "m"
motion = "translation"

[parameters]
m = {{ value = "2", unit = "kg" }}
k = {{ value = "800", unit = "N/m" }}
c = {{ value = "8", unit = "N*s/m" }}
W = {{ value = "0.02", unit = "m" }}
w = {{ value = "25", unit = "rad/s" }}
{params}

[initial]
position = "0"
velocity = "0"
{prescribed}

[balance]
inertia = "m"
terms = [
{terms}
]
"#
    )
}

#[test]
fn recognition_follows_the_structure_not_the_labels() {
    // Labels that say nothing, a base motion written as a cosine, the damper first.
    let text = file(
        "",
        "[prescribed]\nz = { expr = \"W*cos(w*t)\", unit = \"m\" }",
        "{ label = \"a\", expr = \"c*(z' - x')\" },\n{ label = \"b\", expr = \"k*(z - x)\" },",
    );
    let d = derive("structure.toml", &text);
    let (wn, zeta) = (20.0, 8.0 / (2.0 * (800.0f64 * 2.0).sqrt()));
    let r = 25.0 / wn;
    close(
        value_of(&d, RatioKind::DisplacementTransmissibility),
        inman_displacement(r, zeta),
        1e-12,
        "X/W",
    );
    close(
        value_of(&d, RatioKind::ForceTransmissibility),
        inman_force(r, zeta),
        1e-12,
        "F_T/(kW)",
    );
    // The same forcing written out by hand, with a label that says "base": a direct drive,
    // which is neither base excitation nor unbalance.
    let text = file(
        "",
        "",
        "{ label = \"base spring\", expr = \"-k*x + k*W*cos(w*t)\" },\n{ label = \"base damper\", expr = \"-c*x' - c*W*w*sin(w*t)\" },",
    );
    assert!(derive("structure.toml", &text).ratios.is_none());
    // A base motion plus a direct drive: the forcing is not the base's alone.
    let text = file(
        "F = { value = \"1\", unit = \"N\" }",
        "[prescribed]\nz = { expr = \"W*cos(w*t)\", unit = \"m\" }",
        "{ label = \"a\", expr = \"-c*(x' - z')\" },\n{ label = \"b\", expr = \"-k*(x - z)\" },\n{ label = \"c\", expr = \"F*cos(w*t)\" },",
    );
    assert!(derive("structure.toml", &text).ratios.is_none());
    // An unbalance written with the frequency squared inside a product, labelled "motor".
    let text = file(
        "mu = { value = \"0.004\", unit = \"kg*m\" }",
        "",
        "{ label = \"motor\", expr = \"mu*w*w*cos(w*t)\" },\n{ label = \"b\", expr = \"-k*x - c*x'\" },",
    );
    let d = derive("structure.toml", &text);
    close(
        value_of(&d, RatioKind::NormalisedAmplitude),
        inman_unbalance(r, zeta),
        1e-12,
        "m X/mu",
    );
    // A drive whose amplitude does not grow as the square of the frequency.
    let text = file(
        "F = { value = \"1\", unit = \"N*s\" }",
        "",
        "{ label = \"unbalance\", expr = \"F*w*cos(w*t)\" },\n{ label = \"b\", expr = \"-k*x - c*x'\" },",
    );
    assert!(derive("structure.toml", &text).ratios.is_none());
}

#[test]
fn the_step_and_the_json_state_the_quantities() {
    let d = derive("base_excitation.toml", &bundled("base_excitation"));
    let step = d
        .steps
        .steps()
        .iter()
        .find(|s| s.rule == harmonic::steps::Rule::FrequencyRatio)
        .expect("the frequency-ratio step");
    assert_eq!(step.equations.len(), 2);
    let json = serde_json::from_str::<serde_json::Value>(&harmonic::emit::json(&d)).expect("json");
    let quantities = &json["ratios"]["quantities"];
    assert_eq!(quantities[0]["kind"], "displacement-transmissibility");
    assert_eq!(quantities[1]["kind"], "force-transmissibility");
    let v = quantities[0]["value"].as_f64().expect("value");
    let (m, k, c, _, w) = CAR;
    let r = w / (k / m).sqrt();
    close(
        v,
        inman_displacement(r, c / (2.0 * (k * m).sqrt())),
        1e-12,
        "json X/Y",
    );
}

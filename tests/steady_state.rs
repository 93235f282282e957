//! `harmonic eval FILE --steady-state` against the steady state computed independently: the
//! complex transfer function of `m x'' + c x' + k x = F(t)` applied to each drive's phasor
//! (cos -> 1, sin -> -i), so that `x_ss = Re(Z e^{i w t})`, `X = |Z|`, `phi = -arg Z` in
//! `[0, 2 pi)`; and, for base excitation, Inman's displacement transmissibility (§2.4).

use num_complex::Complex64;
use std::f64::consts::TAU;
use std::process::Command;

/// One drive of the test systems: `cos_amp cos(w t) + sin_amp sin(w t)`.
struct Drive {
    w: f64,
    cos_amp: f64,
    sin_amp: f64,
}

/// `(omega, X, phi)` from the transfer function, one per drive (distinct frequencies).
fn expected(m: f64, c: f64, k: f64, drives: &[Drive]) -> Vec<(f64, f64, f64)> {
    drives
        .iter()
        .map(|d| {
            let force = Complex64::new(d.cos_amp, -d.sin_amp);
            let z = force / Complex64::new(k - m * d.w * d.w, c * d.w);
            let phi = (-z.arg()).rem_euclid(TAU);
            (d.w, z.norm(), if phi >= TAU { 0.0 } else { phi })
        })
        .collect()
}

/// Runs the command on a derivation file's text; returns the notes and the data lines.
fn steady_state(name: &str, toml: &str) -> (Vec<String>, Vec<(f64, f64, f64)>) {
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join(format!("{name}.toml"));
    std::fs::write(&file, toml).expect("write");
    let out = Command::new(env!("CARGO_BIN_EXE_harmonic"))
        .args(["eval", "--steady-state"])
        .arg(&file)
        .output()
        .expect("run harmonic");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "{name}: exit {:?}\n{}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    let mut notes = Vec::new();
    let mut lines = Vec::new();
    for line in stdout.lines() {
        if let Some(note) = line.strip_prefix("# ") {
            notes.push(note.to_string());
            continue;
        }
        let v: Vec<f64> = line
            .split(' ')
            .map(|s| s.parse().unwrap_or_else(|_| panic!("{name}: {line:?}")))
            .collect();
        assert_eq!(v.len(), 3, "{name}: {line:?}");
        lines.push((v[0], v[1], v[2]));
    }
    (notes, lines)
}

fn assert_close(name: &str, got: &[(f64, f64, f64)], want: &[(f64, f64, f64)]) {
    assert_eq!(got.len(), want.len(), "{name}: {got:?} vs {want:?}");
    for (g, w) in got.iter().zip(want) {
        assert!(
            (g.0 - w.0).abs() <= 1e-12 * w.0.abs(),
            "{name}: omega {g:?} vs {w:?}"
        );
        assert!((g.1 - w.1).abs() <= 1e-12 * w.1, "{name}: X {g:?} vs {w:?}");
        // Phases compare on the circle.
        let d = (g.2 - w.2).rem_euclid(TAU);
        assert!(d.min(TAU - d) <= 1e-12 * TAU, "{name}: phi {g:?} vs {w:?}");
        assert!(
            (0.0..TAU).contains(&g.2),
            "{name}: phi {} outside [0, 2 pi)",
            g.2
        );
    }
}

/// A spring-mass file with the given parameter lines and balance terms.
fn system(params: &str, terms: &str) -> String {
    format!(
        r#"
name = "steady"
title = "Steady state"
duration = 10.0
approximation = "none"

[coordinate]
symbol = "x"
unit = "m"
motion = "translation"

[parameters]
{params}

[initial]
position = "0.01"
velocity = "0"

[balance]
inertia = "m"
terms = [
{terms}
]
"#
    )
}

#[test]
fn undamped_single_cosine_is_the_particular_solution() {
    let toml = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/derivations/spring_mass.toml"
    ))
    .expect("the module's Example 1");
    let (notes, lines) = steady_state("spring_mass", &toml);
    // PHYSICS.md §5: X = 3125/10442 m, in phase with the force.
    assert_close("spring_mass", &lines, &[(8.16, 3125.0 / 10442.0, 0.0)]);
    assert!(
        notes.iter().any(|n| n.starts_with("no damping")),
        "{notes:?}"
    );
}

#[test]
fn undamped_above_resonance_is_in_antiphase() {
    let toml = system(
        r#"k = { value = "100", unit = "N/m" }
m = { value = "1", unit = "kg" }
F0 = { value = "3", unit = "N" }
omega = { value = "12", unit = "rad/s" }"#,
        r#"{ label = "spring", expr = "-k*x" },
{ label = "drive", expr = "F0*sin(omega*t)" },"#,
    );
    let (_, lines) = steady_state("above", &toml);
    assert_close(
        "above",
        &lines,
        &expected(
            1.0,
            0.0,
            100.0,
            &[Drive {
                w: 12.0,
                cos_amp: 0.0,
                sin_amp: 3.0,
            }],
        ),
    );
}

#[test]
fn damped_single_cosine() {
    let toml = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/derivations/damped_light.toml"
    ))
    .expect("damped_light");
    let (notes, lines) = steady_state("damped_light", &toml);
    assert!(notes.is_empty(), "{notes:?}");
    let want = expected(
        10.0,
        10.0,
        1000.0,
        &[Drive {
            w: 8.16,
            cos_amp: 100.0,
            sin_amp: 0.0,
        }],
    );
    assert_close("damped_light", &lines, &want);
    // PHYSICS.md §7: X = f0/sqrt(D), phi = atan2(2 zeta wn w, wn^2 - w^2).
    let (wn, zeta, w, f0) = (10.0f64, 0.05, 8.16, 10.0);
    let d = (wn * wn - w * w).powi(2) + (2.0 * zeta * wn * w).powi(2);
    assert!((lines[0].1 - f0 / d.sqrt()).abs() <= 1e-12 * lines[0].1);
    let phi = (2.0 * zeta * wn * w).atan2(wn * wn - w * w);
    assert!((lines[0].2 - phi).abs() <= 1e-12);
}

#[test]
fn damped_mixed_sine_and_cosine_at_several_frequencies() {
    let toml = system(
        r#"k = { value = "400", unit = "N/m" }
m = { value = "2", unit = "kg" }
c = { value = "6", unit = "N*s/m" }
F1 = { value = "5", unit = "N" }
F2 = { value = "-3", unit = "N" }
F3 = { value = "7", unit = "N" }
w1 = { value = "9", unit = "rad/s" }
w2 = { value = "31", unit = "rad/s" }"#,
        r#"{ label = "spring", expr = "-k*x" },
{ label = "damper", expr = "-c*x'" },
{ label = "drive 1", expr = "F1*cos(w1*t) + F2*sin(w1*t)" },
{ label = "drive 2", expr = "F3*sin(w2*t)" },"#,
    );
    let (notes, lines) = steady_state("mixed", &toml);
    assert!(notes.is_empty(), "{notes:?}");
    let want = expected(
        2.0,
        6.0,
        400.0,
        &[
            Drive {
                w: 9.0,
                cos_amp: 5.0,
                sin_amp: -3.0,
            },
            Drive {
                w: 31.0,
                cos_amp: 0.0,
                sin_amp: 7.0,
            },
        ],
    );
    assert_close("mixed", &lines, &want);
}

/// Base excitation written out by hand (the balance `-k (x - Y sin(wb t)) - c (x' - Y wb
/// cos(wb t))`): X/Y is Inman's displacement transmissibility.
#[test]
fn base_excitation_amplitude_is_the_transmissibility() {
    let (m, c, k, y, wb) = (1.0f64, 4.0, 400.0, 0.01, 15.0);
    let toml = system(
        r#"k = { value = "400", unit = "N/m" }
m = { value = "1", unit = "kg" }
c = { value = "4", unit = "N*s/m" }
Y = { value = "0.01", unit = "m" }
omega_b = { value = "15", unit = "rad/s" }"#,
        r#"{ label = "spring", expr = "-k*(x - Y*sin(omega_b*t))" },
{ label = "damper", expr = "-c*(x' - Y*omega_b*cos(omega_b*t))" },"#,
    );
    let (_, lines) = steady_state("base", &toml);
    let wn = (k / m).sqrt();
    let zeta = c / (2.0 * (k * m).sqrt());
    let r = wb / wn;
    let td = ((1.0 + (2.0 * zeta * r).powi(2))
        / ((1.0 - r * r).powi(2) + (2.0 * zeta * r).powi(2)))
    .sqrt();
    assert_eq!(lines.len(), 1, "{lines:?}");
    assert!(
        (lines[0].1 / y - td).abs() <= 1e-12 * td,
        "X/Y = {} but the transmissibility is {td}",
        lines[0].1 / y
    );
}

#[test]
fn resonance_and_constant_forcing_are_noted() {
    let toml = system(
        r#"k = { value = "100", unit = "N/m" }
m = { value = "1", unit = "kg" }
F0 = { value = "2", unit = "N" }
G = { value = "5", unit = "N" }
omega = { value = "10", unit = "rad/s" }"#,
        r#"{ label = "spring", expr = "-k*x" },
{ label = "drive", expr = "F0*cos(omega*t)" },
{ label = "push", expr = "G" },"#,
    );
    let (notes, lines) = steady_state("resonant", &toml);
    assert!(
        notes.iter().any(|n| n.starts_with("no damping")),
        "{notes:?}"
    );
    assert!(
        notes.iter().any(|n| n.starts_with("resonance")),
        "{notes:?}"
    );
    // The constant push gives the static deflection G/k = 0.05 at omega = 0, phi = 0.
    assert_close("resonant", &lines, &[(0.0, 0.05, 0.0)]);
    assert!(
        !notes.iter().any(|n| n.starts_with("no periodic forcing")),
        "{notes:?}"
    );
}

/// The phase of `a cos + b sin` in `[0, 2 pi)` on every side of the circle.
#[test]
fn phase_is_in_zero_to_two_pi() {
    use harmonic::solve::steady::phase;
    use std::f64::consts::PI;
    for (a, b, want) in [
        (1.0, 0.0, 0.0),
        (0.0, 1.0, PI / 2.0),
        (-1.0, 0.0, PI),
        (0.0, -1.0, 1.5 * PI),
        (1.0, -1.0, 1.75 * PI),
        (1.0, -1e-300, 0.0),
        (0.0, 0.0, 0.0),
    ] {
        let got = phase(a, b);
        assert!((0.0..TAU).contains(&got), "phase({a}, {b}) = {got}");
        let d = (got - want).rem_euclid(TAU);
        assert!(
            d.min(TAU - d) <= 1e-15,
            "phase({a}, {b}) = {got}, want {want}"
        );
    }
}

/// A ramp force has a particular solution that is a polynomial in t: it is noted, not listed
/// (its constant part, -c G/k^2 for m x'' + c x' + k x = G t, is the omega = 0 line).
#[test]
fn polynomial_forcing_is_noted() {
    let toml = system(
        r#"k = { value = "100", unit = "N/m" }
m = { value = "1", unit = "kg" }
c = { value = "2", unit = "N*s/m" }
G = { value = "5", unit = "N/s" }"#,
        r#"{ label = "spring", expr = "-k*x" },
{ label = "damper", expr = "-c*x'" },
{ label = "ramp", expr = "G*t" },"#,
    );
    let (notes, lines) = steady_state("ramp", &toml);
    assert!(
        notes.iter().any(|n| n.ends_with("is not periodic")),
        "{notes:?}"
    );
    assert!(
        notes.iter().any(|n| n.starts_with("no periodic forcing")),
        "{notes:?}"
    );
    // x_p = G t / k - c G / k^2: the constant is -0.001, so X = 0.001 at phi = pi.
    assert_close("ramp", &lines, &[(0.0, 0.001, std::f64::consts::PI)]);
}

/// Products of drives (`cos^2`, `sin sin`, `sin cos`), rewritten by the engine's
/// product-to-sum step, against the transfer function applied to the sums written out here
/// by hand: `cos^2 a = 1/2 + cos(2a)/2`, `sin a sin b = cos(a - b)/2 - cos(a + b)/2`,
/// `sin a cos a = sin(2a)/2`.
#[test]
fn products_of_drives_are_their_sums() {
    let bundled = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/derivations/cos_squared.toml"
    ))
    .expect("the bundled cos^2 drive");
    let (_, lines) = steady_state("cos_squared", &bundled);
    let half = |w: f64, c: f64, s: f64| Drive {
        w,
        cos_amp: c,
        sin_amp: s,
    };
    // k = 1000, m = 10, F0 = 100, omega = 8.16.
    assert_close(
        "cos_squared",
        &lines,
        &expected(
            10.0,
            0.0,
            1000.0,
            &[half(0.0, 50.0, 0.0), half(16.32, 50.0, 0.0)],
        ),
    );
    let params = r#"k = { value = "400", unit = "N/m" }
m = { value = "2", unit = "kg" }
c = { value = "3", unit = "N*s/m" }
F = { value = "6", unit = "N" }
w1 = { value = "3", unit = "rad/s" }
w2 = { value = "5", unit = "rad/s" }"#;
    for (name, drive, drives) in [
        (
            "sin_sin",
            "F*sin(w1*t)*sin(w2*t)",
            vec![half(2.0, 3.0, 0.0), half(8.0, -3.0, 0.0)],
        ),
        (
            "sin_cos",
            "F*sin(w1*t)*cos(w1*t)",
            vec![half(6.0, 0.0, 3.0)],
        ),
    ] {
        let toml = system(
            params,
            &format!(
                r#"{{ label = "spring", expr = "-k*x" }},
{{ label = "damper", expr = "-c*x'" }},
{{ label = "drive", expr = "{drive}" }},"#
            ),
        );
        let (_, lines) = steady_state(name, &toml);
        assert_close(name, &lines, &expected(2.0, 3.0, 400.0, &drives));
    }
}

/// A frequency that the product-to-sum step brings can be a resonance: `cos^2(5 t)` has the
/// harmonic `cos(10 t)/2` at `omega_n = 10`, and the modification rule gives its growing term.
#[test]
fn a_product_drive_can_resonate_at_a_sum_frequency() {
    let bundled = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/derivations/cos_squared.toml"
    ))
    .expect("the bundled cos^2 drive");
    let toml = bundled.replace(r#"value = "8.16""#, r#"value = "5""#);
    assert_ne!(toml, bundled);
    let (notes, lines) = steady_state("cos_squared_resonance", &toml);
    // The constant part F0/(2 k) stays; the harmonic at 10 rad/s grows, (F0/(2 m)) t sin(10 t)/20.
    assert_close("cos_squared_resonance", &lines, &[(0.0, 0.05, 0.0)]);
    assert!(
        notes
            .iter()
            .any(|n| n.starts_with("resonance") && n.contains("t*sin(10*t)/4")),
        "{notes:?}"
    );
}

/// A frequency written as a plain number (`cos(3*t)`, as textbooks write `cos 3t`) is read as
/// 3 rad/s: the derivation states the assumption first, and the steady state is the transfer
/// function's at 3 rad/s.
#[test]
fn a_plain_number_times_t_is_a_frequency_in_rad_per_s() {
    let toml = system(
        r#"k = { value = "100", unit = "N/m" }
m = { value = "1", unit = "kg" }
c = { value = "2", unit = "N*s/m" }
F0 = { value = "3", unit = "N" }"#,
        r#"{ label = "spring", expr = "-k*x" },
{ label = "damper", expr = "-c*x'" },
{ label = "drive", expr = "F0*cos(3*t) + F0*sin(2*pi*t)" },"#,
    );
    let (_, lines) = steady_state("plain_rate", &toml);
    let drives = [
        Drive {
            w: 3.0,
            cos_amp: 3.0,
            sin_amp: 0.0,
        },
        Drive {
            w: TAU,
            cos_amp: 0.0,
            sin_amp: 3.0,
        },
    ];
    assert_close("plain_rate", &lines, &expected(1.0, 2.0, 100.0, &drives));
    let d = harmonic::report::derive_source("plain_rate.toml", &toml).expect("derives");
    let first = &d.steps.steps()[0];
    assert_eq!(first.rule, harmonic::steps::Rule::PlainRate);
    let mut rates: Vec<String> = d.model.rates.iter().map(|r| r.to_string()).collect();
    rates.sort();
    assert_eq!(rates, ["2*pi*t", "3*t"]);
    assert!(first.text.to_string().contains("rad/s"), "{}", first.text);
}

//! The emitted `solution.rs`: it compiles without warnings (rustc `-D warnings`, clippy
//! `-D warnings`), and what it computes agrees with the derivation (`harmonic::evaluate`), with
//! PHYSICS.md (§5, §6, the resonance formula (21), the beat identity (14)), and with a
//! central finite difference of itself.
//!
//! Every check compiles the emitted file in a temporary directory with a small `main.rs`
//! that prints its values at fixed times, for the file's parameters and for parameters moved
//! to resonance and to a relative detuning of 1e-7.

use harmonic::derive::Derivation;
use harmonic::emit::{solution_rs, Templates};
use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

/// The step of the central finite difference printed by the probe.
const H: f64 = 1e-5;

const TIMES: &[f64] = &[0.0, 0.1, 0.25, 0.5, 1.0, 2.0, 3.7, 5.0, 7.5, 10.0];

fn derive_file(path: &str) -> Derivation {
    let source = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    derive_text(path, &source)
}

fn derive_text(name: &str, source: &str) -> Derivation {
    harmonic::report::derive_source(name, source).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn render(d: &Derivation) -> String {
    let templates = Templates::new().expect("templates compile");
    let first = solution_rs(d, &templates).expect("solution.rs renders");
    let second = solution_rs(d, &templates).expect("solution.rs renders");
    assert_eq!(first, second, "the output is deterministic");
    first
}

/// The values printed by the probe: `label -> t bits -> (x, v, x(t - H), x(t + H))`.
type Probe = BTreeMap<String, BTreeMap<u64, [f64; 4]>>;

/// A scenario of the probe: a label and a Rust expression of type `Parameters` (in terms of
/// `base`, the defaults).
struct Scenario<'a> {
    label: &'a str,
    parameters: &'a str,
}

fn run(cmd: &mut Command, what: &str) -> String {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("cannot run {what}: {e}"));
    assert!(
        out.status.success(),
        "{what} failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The probe's `main.rs`: the numeric functions (when `numeric`) and the parametric ones for
/// each scenario, at every time of `TIMES`, and `NATURAL_FREQUENCY`.
fn probe_main(numeric: bool, scenarios: &[Scenario]) -> String {
    let mut s = String::from("mod solution;\nuse solution::*;\n\n");
    s.push_str("fn row(label: &str, t: f64, x: f64, v: f64, xm: f64, xp: f64) {\n");
    s.push_str("    println!(\"{label} {t:?} {x:?} {v:?} {xm:?} {xp:?}\");\n}\n\n");
    s.push_str("fn main() {\n");
    s.push_str(&format!("    const H: f64 = {H:?};\n"));
    s.push_str(&format!(
        "    let times: [f64; {}] = {TIMES:?};\n",
        TIMES.len()
    ));
    if numeric {
        s.push_str("    println!(\"natural_frequency 0.0 {NATURAL_FREQUENCY:?} 0.0 0.0 0.0\");\n");
        s.push_str("    let base = Parameters::default();\n");
        // Every item is used (-D warnings); `sample` itself is checked in tests/sample.rs.
        s.push_str("    let mut grid = [0.0; 3];\n    sample(0.0, 0.5, &mut grid);\n");
        s.push_str("    println!(\"sample {grid:?}\");\n");
    }
    s.push_str("    let scenarios: Vec<(&str, Parameters)> = vec![\n");
    for sc in scenarios {
        s.push_str(&format!("        ({:?}, {}),\n", sc.label, sc.parameters));
    }
    s.push_str("    ];\n    for &t in &times {\n");
    if numeric {
        s.push_str("        row(\"numeric\", t, position(t), velocity(t), position(t - H), position(t + H));\n");
    }
    s.push_str("        for (label, p) in &scenarios {\n");
    s.push_str("            row(label, t, position_with(p, t), velocity_with(p, t), position_with(p, t - H), position_with(p, t + H));\n");
    s.push_str("        }\n    }\n}\n");
    s
}

/// Compiles `solution` with rustc `-D warnings` as a library and inside the probe, runs the
/// probe, runs clippy on the library, and returns the probe's values.
fn compile_and_probe(solution: &str, numeric: bool, scenarios: &[Scenario]) -> Probe {
    let dir = tempfile::tempdir().expect("temporary directory");
    let path = dir.path();
    std::fs::write(path.join("solution.rs"), solution).expect("write solution.rs");
    run(
        Command::new("rustc")
            .args(["--edition", "2021", "-D", "warnings", "--crate-type", "lib"])
            .arg("--out-dir")
            .arg(path)
            .arg(path.join("solution.rs")),
        "rustc --crate-type lib solution.rs",
    );
    clippy(path, solution);
    std::fs::write(path.join("main.rs"), probe_main(numeric, scenarios)).expect("write main.rs");
    run(
        Command::new("rustc")
            .args([
                "--edition",
                "2021",
                "-D",
                "warnings",
                "-C",
                "opt-level=1",
                "-o",
            ])
            .arg(path.join("probe"))
            .arg(path.join("main.rs")),
        "rustc main.rs",
    );
    let out = run(&mut Command::new(path.join("probe")), "the probe");
    let mut probe = Probe::new();
    for line in out.lines() {
        let fields: Vec<&str> = line.split(' ').collect();
        if fields.len() != 6 {
            continue;
        }
        let nums: Vec<f64> = fields[1..]
            .iter()
            .map(|f| {
                f.parse()
                    .unwrap_or_else(|_| panic!("bad number in `{line}`"))
            })
            .collect();
        probe
            .entry(fields[0].to_string())
            .or_default()
            .insert(nums[0].to_bits(), [nums[1], nums[2], nums[3], nums[4]]);
    }
    probe
}

/// `cargo clippy -- -D warnings` on a throwaway crate whose `src/lib.rs` is the file.
fn clippy(dir: &Path, solution: &str) {
    let available = Command::new("cargo")
        .args(["clippy", "--version"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !available {
        eprintln!("cargo clippy is not available: skipping the clippy check");
        return;
    }
    let krate = dir.join("clippy_crate");
    std::fs::create_dir_all(krate.join("src")).expect("create the crate");
    std::fs::write(
        krate.join("Cargo.toml"),
        "[package]\nname = \"solution_check\"\nversion = \"0.0.0\"\nedition = \"2021\"\n\n[lib]\npath = \"src/lib.rs\"\n\n[workspace]\n",
    )
    .expect("write Cargo.toml");
    std::fs::write(krate.join("src/lib.rs"), solution).expect("write lib.rs");
    run(
        Command::new("cargo")
            .args(["clippy", "--offline", "-q", "--", "-D", "warnings"])
            .current_dir(&krate)
            .env("CARGO_TARGET_DIR", dir.join("clippy_target")),
        "cargo clippy on solution.rs",
    );
}

fn get<'a>(probe: &'a Probe, label: &str) -> &'a BTreeMap<u64, [f64; 4]> {
    probe
        .get(label)
        .unwrap_or_else(|| panic!("the probe printed no `{label}` rows"))
}

/// Compares the probe's position and velocity of `label` with `reference(t) -> (x, v)`, each
/// to `rel` times the largest magnitude of the reference over `TIMES`.
fn compare(probe: &Probe, label: &str, rel: f64, reference: &dyn Fn(f64) -> (f64, f64)) {
    let rows = get(probe, label);
    let refs: Vec<(f64, f64, f64)> = TIMES
        .iter()
        .map(|&t| {
            let (x, v) = reference(t);
            (t, x, v)
        })
        .collect();
    let ax = refs.iter().map(|r| r.1.abs()).fold(0.0, f64::max);
    let av = refs.iter().map(|r| r.2.abs()).fold(0.0, f64::max);
    for (t, x, v) in refs {
        let got = rows
            .get(&t.to_bits())
            .unwrap_or_else(|| panic!("no `{label}` row at t = {t}"));
        assert!(
            (got[0] - x).abs() <= rel * ax,
            "{label}: position at t = {t}: {} vs {x} (difference {:e}, amplitude {ax})",
            got[0],
            got[0] - x
        );
        assert!(
            (got[1] - v).abs() <= rel * av,
            "{label}: velocity at t = {t}: {} vs {v} (difference {:e}, amplitude {av})",
            got[1],
            got[1] - v
        );
    }
}

/// The velocity agrees with a central difference of the position, to `rel` of the largest
/// velocity.
fn check_finite_difference(probe: &Probe, label: &str, rel: f64) {
    let rows = get(probe, label);
    let av = rows.values().map(|r| r[1].abs()).fold(0.0, f64::max);
    for (bits, r) in rows {
        let t = f64::from_bits(*bits);
        let fd = (r[3] - r[2]) / (2.0 * H);
        assert!(
            (fd - r[1]).abs() <= rel * av,
            "{label}: velocity at t = {t}: {} vs finite difference {fd}",
            r[1]
        );
    }
}

/// Compares the probe with `harmonic::evaluate` of the derivation.
fn compare_with_evaluate(probe: &Probe, d: &Derivation, label: &str, rel: f64) {
    let rows = harmonic::evaluate(d, TIMES).expect("the derivation evaluates");
    let map: BTreeMap<u64, (f64, f64)> = rows
        .iter()
        .map(|&(t, x, v)| (t.to_bits(), (x, v)))
        .collect();
    compare(probe, label, rel, &|t| map[&t.to_bits()]);
}

/// Eq. (21) of PHYSICS.md and its derivative: the response at exact resonance.
fn resonance_21(wn: f64, f0: f64, x0: f64, v0: f64, t: f64) -> (f64, f64) {
    let (s, c) = (wn * t).sin_cos();
    let x = v0 / wn * s + x0 * c + f0 / (2.0 * wn) * t * s;
    let v = v0 * c - x0 * wn * s + f0 / (2.0 * wn) * (s + wn * t * c);
    (x, v)
}

/// Eq. (12) of PHYSICS.md with `cos(w t) - cos(wn t)` written as in Eq. (14), so that it can
/// be evaluated near resonance (position only).
fn beats_14(wn: f64, w: f64, f0: f64, x0: f64, v0: f64, t: f64) -> f64 {
    let (s, c) = (wn * t).sin_cos();
    let difference = -2.0 * ((w + wn) * t / 2.0).sin() * ((w - wn) * t / 2.0).sin();
    v0 / wn * s + x0 * c + f0 / ((wn - w) * (wn + w)) * difference
}

#[test]
fn spring_mass_solution_compiles_and_agrees() {
    let d = derive_file("derivations/spring_mass.toml");
    let solution = render(&d);
    for needle in [
        "Generated by harmonic from `derivations/spring_mass.toml`; do not edit.",
        "Spring-mass oscillator (Example 1)",
        "x(t) = sin(10*t)/1000 + 3125*cos(204*t/25)/10442 - 151029*cos(10*t)/522100",
        "pub const NATURAL_FREQUENCY: f64 = 10.0;",
        "pub fn position(t: f64) -> f64",
        "pub fn velocity(t: f64) -> f64",
        "pub fn position_with(p: &Parameters, t: f64) -> f64",
        "pub fn velocity_with(p: &Parameters, t: f64) -> f64",
        "impl Default for Parameters",
        "pub x0: f64,",
        "pub v0: f64,",
        "(3125.0 / 10442.0)",
    ] {
        assert!(
            solution.contains(needle),
            "missing `{needle}` in\n{solution}"
        );
    }
    // One trigonometric call per distinct argument in `position`.
    let position_body = solution
        .split("pub fn position(t: f64) -> f64 {")
        .nth(1)
        .and_then(|s| s.split("\n}\n").next())
        .unwrap_or_default();
    let calls = position_body.matches(".sin_cos()").count()
        + position_body.matches(".sin()").count()
        + position_body.matches(".cos()").count();
    assert_eq!(calls, 2, "position:\n{position_body}");

    let scenarios = [
        Scenario {
            label: "default",
            parameters: "base",
        },
        Scenario {
            label: "resonance",
            parameters: "Parameters { omega: 10.0, ..base }",
        },
        Scenario {
            label: "detuned",
            parameters: "Parameters { omega: 10.0 * (1.0 + 1e-7), ..base }",
        },
    ];
    let probe = compile_and_probe(&solution, true, &scenarios);
    assert_eq!(get(&probe, "natural_frequency")[&0.0f64.to_bits()][0], 10.0);

    // The derivation's own evaluation.
    compare_with_evaluate(&probe, &d, "numeric", 1e-12);
    compare_with_evaluate(&probe, &d, "default", 1e-12);

    // PHYSICS.md §5, written out here.
    let exact = |t: f64| {
        let w = 204.0 / 25.0;
        let x = (10.0 * t).sin() / 1000.0 - 151029.0 / 522100.0 * (10.0 * t).cos()
            + 3125.0 / 10442.0 * (w * t).cos();
        let v = (10.0 * t).cos() / 100.0 + 10.0 * 151029.0 / 522100.0 * (10.0 * t).sin()
            - w * 3125.0 / 10442.0 * (w * t).sin();
        (x, v)
    };
    compare(&probe, "numeric", 1e-12, &exact);
    compare(&probe, "default", 1e-12, &exact);

    // Exactly at resonance: Eq. (21) with omega_n = 10, f0 = 10, x0 = v0 = 0.01.
    compare(&probe, "resonance", 1e-12, &|t| {
        resonance_21(10.0, 10.0, 0.01, 0.01, t)
    });
    // 1e-7 from resonance: Eq. (14), evaluated without cancellation.
    let w = 10.0 * (1.0 + 1e-7);
    compare(&probe, "detuned", 1e-12, &|t| {
        let x = beats_14(10.0, w, 10.0, 0.01, 0.01, t);
        // The velocity is checked by the finite difference below; use the probe's own.
        let v = get(&probe, "detuned")[&t.to_bits()][1];
        (x, v)
    });
    // And it is within 1e-6 of resonance in relative terms there (t up to 10 s).
    compare(&probe, "detuned", 1e-5, &|t| {
        resonance_21(10.0, 10.0, 0.01, 0.01, t)
    });

    for label in ["numeric", "default", "resonance", "detuned"] {
        check_finite_difference(&probe, label, 1e-6);
    }
}

#[test]
fn spring_pendulum_solution_compiles_and_agrees() {
    let d = derive_file("derivations/spring_pendulum.toml");
    let solution = render(&d);
    for needle in [
        "Generated by harmonic from `derivations/spring_pendulum.toml`; do not edit.",
        "pub theta0: f64,",
        "pub M0: f64,",
        "pub const NATURAL_FREQUENCY: f64 = 4.703190406521939;",
    ] {
        assert!(
            solution.contains(needle),
            "missing `{needle}` in\n{solution}"
        );
    }
    let scenarios = [
        Scenario {
            label: "default",
            parameters: "base",
        },
        Scenario {
            label: "resonance",
            parameters: "Parameters { omega: NATURAL_FREQUENCY, ..base }",
        },
        Scenario {
            label: "detuned",
            parameters: "Parameters { omega: NATURAL_FREQUENCY * (1.0 - 1e-7), ..base }",
        },
    ];
    let probe = compile_and_probe(&solution, true, &scenarios);
    let wn = 553.0f64.sqrt() / 5.0;
    assert!((get(&probe, "natural_frequency")[&0.0f64.to_bits()][0] - wn).abs() <= 1e-15 * wn);

    compare_with_evaluate(&probe, &d, "numeric", 1e-12);
    compare_with_evaluate(&probe, &d, "default", 1e-12);

    // PHYSICS.md §6: theta(t) = (7/40 - X) cos(sqrt(553) t/5) + X cos(4 pi t).
    let pi = std::f64::consts::PI;
    let xx = 500.0 / (553.0 - 400.0 * pi * pi);
    let exact = |t: f64| {
        let x = (7.0 / 40.0 - xx) * (wn * t).cos() + xx * (4.0 * pi * t).cos();
        let v = -(7.0 / 40.0 - xx) * wn * (wn * t).sin() - 4.0 * pi * xx * (4.0 * pi * t).sin();
        (x, v)
    };
    compare(&probe, "numeric", 1e-12, &exact);
    compare(&probe, "default", 1e-12, &exact);
    for (t, expected) in [(0.5, -0.3741197), (1.0, -0.1502468), (2.0, -0.4695100)] {
        for label in ["numeric", "default"] {
            let got = get(&probe, label)[&f64::to_bits(t)][0];
            assert!(
                (got - expected).abs() <= 1e-6,
                "{label}: theta({t}) = {got}, PHYSICS.md says {expected}"
            );
        }
    }

    // At resonance: Eq. (21) with f0 = M0/(m l^2) = 20, theta0 = 0.175, v0 = 0.
    compare(&probe, "resonance", 1e-12, &|t| {
        resonance_21(wn, 20.0, 0.175, 0.0, t)
    });
    let w = wn * (1.0 - 1e-7);
    compare(&probe, "detuned", 1e-12, &|t| {
        let x = beats_14(wn, w, 20.0, 0.175, 0.0, t);
        (x, get(&probe, "detuned")[&t.to_bits()][1])
    });
    for label in ["numeric", "default", "resonance", "detuned"] {
        check_finite_difference(&probe, label, 1e-6);
    }
}

/// Two forcing frequencies and a constant force, the cosine one exactly at resonance in the
/// file: the smooth helper for cosines, sines and constants against the derivation.
const TWO_TONES: &str = r#"
name = "two_tones"
title = "Two tones and a constant force"

[coordinate]
symbol = "x"
unit = "m"
motion = "translation"

[parameters]
k      = { value = "1000", unit = "N/m",   about = "spring stiffness" }
m      = { value = "10",   unit = "kg",    about = "mass" }
F1     = { value = "100",  unit = "N",     about = "cosine force amplitude" }
F2     = { value = "30",   unit = "N",     about = "sine force amplitude" }
F3     = { value = "5",    unit = "N",     about = "constant force" }
omega1 = { value = "OMEGA1", unit = "rad/s", about = "cosine frequency" }
omega2 = { value = "OMEGA2", unit = "rad/s", about = "sine frequency" }

[initial]
position = "0.01"
velocity = "-0.02"

[balance]
inertia = "m"
terms = [
  { label = "spring", expr = "-k*x" },
  { label = "cosine", expr = "F1*cos(omega1*t)" },
  { label = "sine", expr = "F2*sin(omega2*t)" },
  { label = "constant", expr = "F3" },
]
"#;

#[test]
fn several_frequencies_each_at_resonance() {
    for (omega1, omega2) in [("10", "7"), ("7", "10"), ("8.16", "3")] {
        let text = TWO_TONES
            .replace("OMEGA1", omega1)
            .replace("OMEGA2", omega2);
        let d = derive_text("two_tones.toml", &text);
        let solution = render(&d);
        assert!(solution.contains("kernel::response("), "{solution}");
        let scenarios = [
            Scenario {
                label: "default",
                parameters: "base",
            },
            Scenario {
                label: "detuned",
                parameters: "Parameters { omega1: 10.0 * (1.0 + 1e-7), omega2: 10.0 * (1.0 - 1e-7), ..base }",
            },
        ];
        let probe = compile_and_probe(&solution, true, &scenarios);
        compare_with_evaluate(&probe, &d, "numeric", 1e-12);
        compare_with_evaluate(&probe, &d, "default", 1e-12);
        for label in ["numeric", "default", "detuned"] {
            check_finite_difference(&probe, label, 1e-6);
        }
        // Near both resonances at once the response is, to first order in the detuning, the
        // sum of the resonance responses (§3, §4 of PHYSICS.md) and the constant force's.
        compare(&probe, "detuned", 1e-5, &|t| {
            let wn: f64 = 10.0;
            let (s, c) = (wn * t).sin_cos();
            let (f1, f2, f3) = (10.0, 3.0, 0.5);
            let x = 0.01 * c - 0.02 / wn * s + f1 / (2.0 * wn) * t * s + f2 / (2.0 * wn * wn) * s
                - f2 / (2.0 * wn) * t * c
                + f3 / (wn * wn) * (1.0 - c);
            let v = -0.01 * wn * s - 0.02 * c
                + f1 / (2.0 * wn) * (s + wn * t * c)
                + f2 / (2.0 * wn) * c
                - f2 / (2.0 * wn) * (c - wn * t * s)
                + f3 / wn * s;
            (x, v)
        });
    }
}

/// A ramp force is outside the family of the smooth helper: the general cases are chosen at
/// run time.
const RAMP: &str = r#"
name = "ramp"
title = "Cosine force and a ramp"

[coordinate]
symbol = "x"
unit = "m"
motion = "translation"

[parameters]
k     = { value = "1000", unit = "N/m",   about = "spring stiffness" }
m     = { value = "10",   unit = "kg",    about = "mass" }
F0    = { value = "100",  unit = "N",     about = "force amplitude" }
G     = { value = "20",   unit = "N/s",   about = "ramp rate" }
omega = { value = "8.16", unit = "rad/s", about = "driving frequency" }

[initial]
position = "0.01"
velocity = "0.01"

[balance]
inertia = "m"
terms = [
  { label = "spring", expr = "-k*x" },
  { label = "applied force", expr = "F0*cos(omega*t)" },
  { label = "ramp", expr = "G*t" },
]
"#;

#[test]
fn a_ramp_is_a_drive_of_the_kernel() {
    let d = derive_text("ramp.toml", RAMP);
    let solution = render(&d);
    // One response plan for every forcing: the cosine and the ramp are both drives of the
    // kernel, and nothing is chosen at run time.
    assert!(solution.contains("kernel::response("), "{solution}");
    assert!(!solution.contains("TOLERANCE"), "{solution}");
    let scenarios = [
        Scenario {
            label: "default",
            parameters: "base",
        },
        Scenario {
            label: "resonance",
            parameters: "Parameters { omega: 10.0, ..base }",
        },
        Scenario {
            label: "detuned",
            parameters: "Parameters { omega: 10.0 * (1.0 + 1e-7), ..base }",
        },
    ];
    let probe = compile_and_probe(&solution, true, &scenarios);
    compare_with_evaluate(&probe, &d, "numeric", 1e-12);
    compare_with_evaluate(&probe, &d, "default", 1e-12);
    // Resonance (21) plus the ramp's response from rest, g (t/wn^2 - sin(wn t)/wn^3).
    let ramp = |t: f64| {
        let (wn, g) = (10.0f64, 2.0);
        let (s, c) = (wn * t).sin_cos();
        (
            g * (t / (wn * wn) - s / wn.powi(3)),
            g * (1.0 - c) / (wn * wn),
        )
    };
    compare(&probe, "resonance", 1e-12, &|t| {
        let (x, v) = resonance_21(10.0, 10.0, 0.01, 0.01, t);
        let (xr, vr) = ramp(t);
        (x + xr, v + vr)
    });
    // The documented limitation: outside the tolerance the general formula loses digits
    // (about 1e-16 / 1e-7 relative), so only 1e-7 is asked for.
    let w = 10.0 * (1.0 + 1e-7);
    compare(&probe, "detuned", 1e-7, &|t| {
        let x = beats_14(10.0, w, 10.0, 0.01, 0.01, t) + ramp(t).0;
        (x, get(&probe, "detuned")[&t.to_bits()][1])
    });
    for label in ["numeric", "default", "resonance"] {
        check_finite_difference(&probe, label, 1e-6);
    }
}

#[test]
fn without_values_only_the_parametric_functions_are_emitted() {
    let text = TWO_TONES
        .replace("value = \"OMEGA1\", ", "")
        .replace("OMEGA2", "7");
    let d = derive_text("no_values.toml", &text);
    assert!(d.numeric.is_none());
    let solution = render(&d);
    for absent in [
        "NATURAL_FREQUENCY",
        "pub fn position(",
        "pub fn velocity(",
        "impl Default",
    ] {
        assert!(!solution.contains(absent), "`{absent}` in\n{solution}");
    }
    assert!(solution.contains("Some parameters have no value in the file (omega1)"));
    let parameters = "Parameters { k: 1000.0, m: 10.0, F1: 100.0, F2: 30.0, F3: 5.0, omega1: OMEGA, omega2: 7.0, x0: 0.01, v0: -0.02 }";
    let scenarios = [
        Scenario {
            label: "resonance",
            parameters: &parameters.replace("OMEGA", "10.0"),
        },
        Scenario {
            label: "off",
            parameters: &parameters.replace("OMEGA", "8.16"),
        },
    ];
    let probe = compile_and_probe(&solution, false, &scenarios);
    // The same system with omega1 given: the numeric solution of the derivation.
    for (label, omega1) in [("resonance", "10"), ("off", "8.16")] {
        let full = derive_text(
            "two_tones.toml",
            &TWO_TONES.replace("OMEGA1", omega1).replace("OMEGA2", "7"),
        );
        compare_with_evaluate(&probe, &full, label, 1e-12);
        check_finite_difference(&probe, label, 1e-6);
    }
}

/// Parameters named like the symbols of the general solution (`x0`, `v0`), like items of the
/// generated file (`forced`), like the argument `p`, or like a Rust keyword (`type`); a
/// forcing with a phase; and a constant force.
const EDGE_NAMES: &str = r#"
name = "edge_names"
title = "Awkward `names`"

[coordinate]
symbol = "x"
unit = "m"
motion = "translation"

[parameters]
type   = { value = "1000", unit = "N/m",   about = "stiffness" }
m      = { value = "10",   unit = "kg",    about = "mass" }
v0     = { value = "2",    unit = "m/s",   about = "belt speed" }
p      = { value = "3",    unit = "N",     about = "a constant force" }
forced = { value = "4",    unit = "N",     about = "another constant force" }
x0     = { value = "1",    unit = "1",     about = "a factor that is not used" }
omega  = { value = "8",    unit = "rad/s", about = "frequency" }
phi    = { value = "pi/3", unit = "rad",   about = "phase" }

[initial]
position = "0.01"
velocity = "0"

[balance]
inertia = "m"
terms = [
  { label = "spring", expr = "-type*x" },
  { label = "belt", expr = "m*v0*omega*cos(omega*t + phi)" },
  { label = "constant", expr = "p + forced" },
]
"#;

#[test]
fn awkward_names_are_kept_apart() {
    let d = derive_text("edge_names.toml", EDGE_NAMES);
    let solution = render(&d);
    for needle in [
        "pub type_: f64,",
        "pub x0_: f64,",
        "pub v0_: f64,",
        "pub forced: f64,",
    ] {
        assert!(
            solution.contains(needle),
            "missing `{needle}` in\n{solution}"
        );
    }
    let scenarios = [
        Scenario {
            label: "default",
            parameters: "base",
        },
        Scenario {
            label: "resonance",
            parameters: "Parameters { omega: 10.0, ..base }",
        },
    ];
    let probe = compile_and_probe(&solution, true, &scenarios);
    compare_with_evaluate(&probe, &d, "numeric", 1e-12);
    compare_with_evaluate(&probe, &d, "default", 1e-12);
    let at_resonance = derive_text(
        "edge_names.toml",
        &EDGE_NAMES.replace("value = \"8\"", "value = \"10\""),
    );
    assert!(at_resonance.numeric.as_ref().is_some_and(|c| c.resonant));
    compare_with_evaluate(&probe, &at_resonance, "resonance", 1e-12);
    for label in ["numeric", "default", "resonance"] {
        check_finite_difference(&probe, label, 1e-6);
    }
}

#[test]
fn free_vibration() {
    let text = r#"
name = "free"
title = "Free vibration"

[coordinate]
symbol = "y"
unit = "m"
motion = "translation"

[parameters]
k = { value = "2", unit = "N/m", about = "stiffness" }
m = { value = "1", unit = "kg",  about = "mass" }

[initial]
position = "1"
velocity = "0.5"

[balance]
inertia = "m"
terms = [ { label = "spring", expr = "-k*y" } ]
"#;
    let d = derive_text("free.toml", text);
    let solution = render(&d);
    assert!(solution.contains("pub y0: f64,"), "{solution}");
    assert!(
        solution.contains("kernel::response(0.0, k / m, y0, v0, &[], t)"),
        "{solution}"
    );
    let scenarios = [Scenario {
        label: "default",
        parameters: "base",
    }];
    let probe = compile_and_probe(&solution, true, &scenarios);
    let wn = 2.0f64.sqrt();
    let exact = |t: f64| {
        let (s, c) = (wn * t).sin_cos();
        (c + 0.5 / wn * s, -wn * s + 0.5 * c)
    };
    compare(&probe, "numeric", 1e-12, &exact);
    compare(&probe, "default", 1e-12, &exact);
}

// ---------------------------------------------------------------------------------------
// Viscous damping

/// Every damped derivation of `derivations/`: the numeric functions and the parametric ones
/// with the file's parameters against the derivation, and the velocity against a finite
/// difference.
#[test]
fn damped_solutions_compile_and_agree() {
    for name in [
        "damped_light",
        "damped_critical",
        "damped_over",
        "damped_resonance",
        "damped_pendulum",
        "damped_pendulum_energy",
    ] {
        let d = derive_file(&format!("derivations/{name}.toml"));
        assert!(d.damping.is_some(), "{name}");
        let solution = render(&d);
        for needle in ["mod kernel {", "kernel::response(c / ", "zeta = c/(2*sqrt("] {
            assert!(
                solution.contains(needle),
                "{name}: missing `{needle}` in\n{solution}"
            );
        }
        let scenarios = [Scenario {
            label: "default",
            parameters: "base",
        }];
        let probe = compile_and_probe(&solution, true, &scenarios);
        compare_with_evaluate(&probe, &d, "numeric", 1e-12);
        compare_with_evaluate(&probe, &d, "default", 1e-12);
        for label in ["numeric", "default"] {
            check_finite_difference(&probe, label, 1e-6);
        }
    }
}

/// `derivations/damped_light.toml` with another damping coefficient and driving frequency.
fn light_variant(c: &str, omega: &str) -> Derivation {
    let text = std::fs::read_to_string("derivations/damped_light.toml").expect("damped_light");
    let text = text
        .replace(
            "c     = { value = \"10\",",
            &format!("c     = {{ value = \"{c}\","),
        )
        .replace(
            "omega = { value = \"8.16\",",
            &format!("omega = {{ value = \"{omega}\","),
        );
    derive_text("damped_light.toml", &text)
}

/// The parametric code of one damped file moved across the regimes at run time: zeta = 0.5,
/// 1 and 2 (c = 100, 200, 400), just inside and just outside the critical band, damped
/// resonance, and the damper removed (zeta = 0), each against the derivation of the edited
/// file.
#[test]
fn damped_parameters_move_across_regimes() {
    let d = derive_file("derivations/damped_light.toml");
    let solution = render(&d);
    let scenario = |label: &'static str, c: &str, omega: &str| {
        (
            label,
            format!("Parameters {{ c: {c}, omega: {omega}, ..base }}"),
        )
    };
    let cases = [
        ("default", "base".to_string()),
        scenario("under", "100.0", "8.16"),
        scenario("critical", "200.0", "8.16"),
        scenario("over", "400.0", "8.16"),
        scenario("heavy", "20000.0", "8.16"),
        scenario("inside_band", "200.0 * (1.0 + 1e-10)", "8.16"),
        scenario("below_band", "200.0 * (1.0 - 1e-7)", "8.16"),
        scenario("above_band", "200.0 * (1.0 + 1e-7)", "8.16"),
        scenario("damped_resonance", "20.0", "10.0"),
        scenario("undamped", "0.0", "8.16"),
        scenario("undamped_resonance", "0.0", "10.0"),
    ];
    let scenarios: Vec<Scenario> = cases
        .iter()
        .map(|(label, parameters)| Scenario {
            label,
            parameters: parameters.as_str(),
        })
        .collect();
    let probe = compile_and_probe(&solution, true, &scenarios);
    compare_with_evaluate(&probe, &d, "default", 1e-12);

    for (label, c, omega) in [
        ("under", "100", "8.16"),
        ("critical", "200", "8.16"),
        ("over", "400", "8.16"),
        ("heavy", "20000", "8.16"),
        ("damped_resonance", "20", "10"),
    ] {
        let edited = light_variant(c, omega);
        let regime = edited.damping.as_ref().and_then(|dd| dd.regime);
        assert!(regime.is_some(), "{label}");
        compare_with_evaluate(&probe, &edited, label, 1e-12);
        if label != "heavy" {
            // (zeta = 100 has a root near -2000: too stiff for a step of 1e-5.)
            check_finite_difference(&probe, label, 1e-6);
        }
    }
    // Near zeta = 1 the exact numeric response itself loses digits in f64 (it divides by
    // omega_d or by the difference of the real roots), so it is a looser reference there.
    for (label, c) in [
        ("inside_band", "200.00000002"),
        ("below_band", "199.99998"),
        ("above_band", "200.00002"),
    ] {
        compare_with_evaluate(&probe, &light_variant(c, "8.16"), label, 1e-8);
        check_finite_difference(&probe, label, 1e-6);
        // And it is within about |zeta - 1| of the critical response.
        compare(&probe, label, 1e-6, &|t| {
            let r = get(&probe, "critical")[&t.to_bits()];
            (r[0], r[1])
        });
    }
    // The damper removed: the undamped spring-mass of PHYSICS.md §5, and Eq. (21) at
    // resonance.
    let spring_mass = derive_file("derivations/spring_mass.toml");
    compare_with_evaluate(&probe, &spring_mass, "undamped", 1e-12);
    compare(&probe, "undamped_resonance", 1e-12, &|t| {
        resonance_21(10.0, 10.0, 0.01, 0.01, t)
    });
    // Damped resonance from rest would settle at the amplitude f0 / (2 zeta omega_n^2) = 0.5;
    // from these initial conditions, too, after the transient (e^(-zeta omega_n t) = e^(-t)).
    let last = get(&probe, "damped_resonance")[&10.0f64.to_bits()][0];
    assert!(last.abs() <= 0.5 + 1e-3, "{last}");
}

/// Two forcing frequencies (a cosine and a sine) and a constant force with a damper: the
/// steady states of each, also with a frequency moved to resonance.
#[test]
fn damped_several_frequencies() {
    let damped = TWO_TONES
        .replace(
            "F1     =",
            "c      = { value = \"C_VALUE\", unit = \"N*s/m\", about = \"damping\" }\nF1     =",
        )
        .replace(
            "  { label = \"constant\", expr = \"F3\" },",
            "  { label = \"constant\", expr = \"F3\" },\n  { label = \"damper\", expr = \"-c*x'\" },",
        );
    let damped = damped.replace("C_VALUE", "30");
    let text = damped.replace("OMEGA1", "8.16").replace("OMEGA2", "3");
    let d = derive_text("two_tones_damped.toml", &text);
    assert!(d.damping.is_some());
    let solution = render(&d);
    let scenarios = [
        Scenario {
            label: "default",
            parameters: "base",
        },
        Scenario {
            label: "resonance",
            parameters: "Parameters { omega1: 10.0, omega2: 10.0, ..base }",
        },
        Scenario {
            label: "over",
            parameters: "Parameters { c: 500.0, ..base }",
        },
    ];
    let probe = compile_and_probe(&solution, true, &scenarios);
    compare_with_evaluate(&probe, &d, "numeric", 1e-12);
    compare_with_evaluate(&probe, &d, "default", 1e-12);
    let resonance = derive_text(
        "two_tones_damped.toml",
        &damped.replace("OMEGA1", "10").replace("OMEGA2", "10"),
    );
    compare_with_evaluate(&probe, &resonance, "resonance", 1e-12);
    let over = derive_text(
        "two_tones_damped.toml",
        &text.replace(
            "value = \"30\", unit = \"N*s/m\"",
            "value = \"500\", unit = \"N*s/m\"",
        ),
    );
    compare_with_evaluate(&probe, &over, "over", 1e-12);
    for label in ["numeric", "default", "resonance", "over"] {
        check_finite_difference(&probe, label, 1e-6);
    }
}

/// A ramp force with a damper, in the three damping regimes: the kernel needs no choice of
/// regime either.
#[test]
fn a_damped_ramp_is_a_drive_of_the_kernel_in_every_regime() {
    let damped = RAMP
        .replace(
            "G     =",
            "c     = { value = \"CVALUE\", unit = \"N*s/m\", about = \"damping\" }\nG     =",
        )
        .replace(
            "  { label = \"ramp\", expr = \"G*t\" },",
            "  { label = \"ramp\", expr = \"G*t\" },\n  { label = \"damper\", expr = \"-c*x'\" },",
        );
    let d = derive_text("ramp_damped.toml", &damped.replace("CVALUE", "20"));
    let solution = render(&d);
    assert!(solution.contains("kernel::response("), "{solution}");
    assert!(!solution.contains("TOLERANCE"), "{solution}");
    let scenarios = [
        Scenario {
            label: "default",
            parameters: "base",
        },
        Scenario {
            label: "critical",
            parameters: "Parameters { c: 200.0, ..base }",
        },
        Scenario {
            label: "over",
            parameters: "Parameters { c: 400.0, ..base }",
        },
    ];
    let probe = compile_and_probe(&solution, true, &scenarios);
    compare_with_evaluate(&probe, &d, "numeric", 1e-12);
    compare_with_evaluate(&probe, &d, "default", 1e-12);
    for (label, c) in [("critical", "200"), ("over", "400")] {
        let edited = derive_text("ramp_damped.toml", &damped.replace("CVALUE", c));
        compare_with_evaluate(&probe, &edited, label, 1e-12);
    }
    for label in ["numeric", "default", "critical", "over"] {
        check_finite_difference(&probe, label, 1e-6);
    }
}

/// Free vibration with a damper: the transient alone, in each regime.
#[test]
fn damped_free_vibration() {
    let text = r#"
name = "free_damped"
title = "Damped free vibration"

[coordinate]
symbol = "y"
unit = "m"
motion = "translation"

[parameters]
k = { value = "4", unit = "N/m", about = "stiffness" }
m = { value = "1", unit = "kg",  about = "mass" }
c = { value = "CVALUE", unit = "N*s/m",  about = "damping" }

[initial]
position = "1"
velocity = "0.5"

[balance]
inertia = "m"
terms = [ { label = "spring", expr = "-k*y" }, { label = "damper", expr = "-c*y'" } ]
"#;
    let d = derive_text("free_damped.toml", &text.replace("CVALUE", "1"));
    let solution = render(&d);
    assert!(
        solution.contains("kernel::response(c / m, k / m, y0, v0, &[], t)"),
        "{solution}"
    );
    let scenarios = [
        Scenario {
            label: "default",
            parameters: "base",
        },
        Scenario {
            label: "critical",
            parameters: "Parameters { c: 4.0, ..base }",
        },
        Scenario {
            label: "over",
            parameters: "Parameters { c: 5.0, ..base }",
        },
    ];
    let probe = compile_and_probe(&solution, true, &scenarios);
    compare_with_evaluate(&probe, &d, "numeric", 1e-12);
    // zeta = 1: y = e^(-2 t) (1 + (0.5 + 2) t).
    compare(&probe, "critical", 1e-12, &|t| {
        let e = (-2.0 * t).exp();
        (e * (1.0 + 2.5 * t), e * (2.5 - 2.0 * (1.0 + 2.5 * t)))
    });
    // zeta = 5/4: the roots -5/2 ± 2 sqrt(25/16 - 1) are -1 and -4; y = A e^(-t) + B e^(-4 t)
    // with y(0) = 1, y'(0) = 0.5: A + B = 1, -A - 4 B = 0.5, so A = 3/2, B = -1/2.
    compare(&probe, "over", 1e-12, &|t| {
        let (e1, e4) = ((-t).exp(), (-4.0 * t).exp());
        (1.5 * e1 - 0.5 * e4, -1.5 * e1 + 2.0 * e4)
    });
    for label in ["numeric", "default", "critical", "over"] {
        check_finite_difference(&probe, label, 1e-6);
    }
}

/// Near resonance the emitted `position` and `velocity` (the file's own numbers) go through
/// the smooth form instead of the closed form (12), which would lose about as many digits as
/// the detuning has (PHYSICS.md §3): they agree with `harmonic::evaluate`, itself checked
/// against an exact reference in tests/near_resonance.rs, to 1e-12 of the amplitude.
#[test]
fn near_resonance_file_keeps_its_digits_in_position() {
    let base = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/derivations/spring_mass.toml"
    ))
    .expect("spring_mass.toml");
    let line = base
        .lines()
        .find(|l| l.starts_with("omega"))
        .expect("an omega line");
    for omega in ["9.99999", "9.99999999", "10.0000000001"] {
        let value = line.split('"').nth(1).expect("a quoted value");
        let text = base.replace(line, &line.replace(value, omega));
        let d = derive_text("near.toml", &text);
        assert!(harmonic::response::uses_kernel(&d), "{omega}");
        let solution = render(&d);
        assert!(
            solution.contains("position_with(&Parameters::default(), t)"),
            "{solution}"
        );
        let probe = compile_and_probe(
            &solution,
            true,
            &[Scenario {
                label: "default",
                parameters: "base",
            }],
        );
        compare_with_evaluate(&probe, &d, "numeric", 1e-12);
        check_finite_difference(&probe, "numeric", 1e-6);
    }
}

#[path = "support/fixed.rs"]
mod fixed;
#[path = "support/sweep.rs"]
mod sweep;

/// Every digit near every resonance in the emitted code (issue #23): `position_with` and
/// `velocity_with`, with the driving frequency moved from a relative 1e-15 to 1 off
/// `omega_n` on both sides and onto it, agree to 1e-12 of the peak with the exact closed form
/// of each detuned file evaluated in 320-bit fixed point (tests/support/fixed.rs), for a
/// polynomial factor, a phase with light damping, and an extra term with a tiny damper.
#[test]
fn emitted_code_keeps_every_digit_at_every_detuning() {
    use sweep::{file, frequencies, SHAPES};
    for (shape, c) in [
        (&SHAPES[2], None),
        (&SHAPES[4], Some("0.12")),
        (&SHAPES[5], Some("0.0000006")),
    ] {
        let source = |omega: &str| file(shape.forcing, shape.f_unit, shape.g_unit, c, omega);
        let solution = render(&derive_text("sweep.toml", &source("6")));
        let detunings = frequencies();
        let labels: Vec<String> = (0..detunings.len()).map(|i| format!("d{i}")).collect();
        let parameters: Vec<String> = detunings
            .iter()
            .map(|(_, omega)| {
                let literal = if omega.contains('.') {
                    omega.clone()
                } else {
                    format!("{omega}.0")
                };
                format!("Parameters {{ omega: {literal}, ..base }}")
            })
            .collect();
        let scenarios: Vec<Scenario> = labels
            .iter()
            .zip(&parameters)
            .map(|(label, parameters)| Scenario { label, parameters })
            .collect();
        let probe = compile_and_probe(&solution, true, &scenarios);
        for (label, (detuning, omega)) in labels.iter().zip(&detunings) {
            let d = derive_text("sweep.toml", &source(omega));
            let case = d.numeric.as_ref().expect("numbers");
            let exact: Vec<(f64, f64)> = TIMES
                .iter()
                .map(|&t| {
                    let t = fixed::Fx::from_f64(t);
                    (
                        fixed::reference(&case.response, &t).to_f64(),
                        fixed::reference(&case.velocity, &t).to_f64(),
                    )
                })
                .collect();
            let peak_x = exact.iter().fold(0.0f64, |m, r| m.max(r.0.abs()));
            let peak_v = exact.iter().fold(0.0f64, |m, r| m.max(r.1.abs()));
            let rows = get(&probe, label);
            for (&t, (xr, vr)) in TIMES.iter().zip(&exact) {
                let [x, v, _, _] = rows[&t.to_bits()];
                let (ex, ev) = ((x - xr).abs() / peak_x, (v - vr).abs() / peak_v);
                assert!(
                    ex <= 1e-12 && ev <= 1e-12,
                    "{} with c = {c:?}, detuning {detuning} (omega = {omega}), t = {t}: x = {x:e} (exact {xr:e}, {ex:e} of the peak), x' = {v:e} (exact {vr:e}, {ev:e})",
                    shape.forcing
                );
            }
        }
    }
}

//! The emitted `sample(t0, dt, out)`: on 10^6 grid points it agrees with the emitted
//! `position(t)` to 1e-12 of the amplitude, for every bundled derivation.
//!
//! Each derivation's `solution.rs` is rendered, compiled with rustc (`-D warnings`) together
//! with a probe that fills a grid with `sample` and compares it with `position` at the same
//! times; the probe prints the largest error and the amplitude.

use harmonic::emit::{solution_rs, Templates};
use std::process::Command;

/// The number of samples compared.
const SAMPLES: usize = 1_000_000;

const PROBE: &str = r#"
#[allow(dead_code)]
mod solution;

fn main() {
    let n: usize = std::env::args().nth(1).unwrap().parse().unwrap();
    let duration: f64 = std::env::args().nth(2).unwrap().parse().unwrap();
    let (t0, dt) = (0.0, duration / n as f64);
    let mut out = vec![0.0; n];
    solution::sample(t0, dt, &mut out);
    let mut error: f64 = 0.0;
    let mut amplitude: f64 = 0.0;
    for (i, x) in out.iter().enumerate() {
        let exact = solution::position(t0 + i as f64 * dt);
        error = error.max((x - exact).abs());
        amplitude = amplitude.max(exact.abs());
    }
    println!("{error:e} {amplitude:e}");
}
"#;

fn check(path: &str) {
    let source = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let d = harmonic::report::derive_source(path, &source).unwrap_or_else(|e| panic!("{e}"));
    if d.numeric.is_none() {
        return;
    }
    let templates = Templates::new().expect("templates compile");
    let solution = solution_rs(&d, &templates).expect("solution.rs renders");
    assert!(solution.contains("pub fn sample("), "{path}: no sample");
    let dir = tempfile::tempdir().expect("temporary directory");
    std::fs::write(dir.path().join("solution.rs"), solution).expect("write solution.rs");
    std::fs::write(dir.path().join("main.rs"), PROBE).expect("write main.rs");
    let exe = dir.path().join("probe");
    let out = Command::new("rustc")
        .args([
            "--edition",
            "2021",
            "-D",
            "warnings",
            "-C",
            "opt-level=2",
            "-o",
        ])
        .arg(&exe)
        .arg(dir.path().join("main.rs"))
        .output()
        .expect("run rustc");
    assert!(
        out.status.success(),
        "{path}: rustc failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let duration = d.model.duration;
    let out = Command::new(&exe)
        .arg(SAMPLES.to_string())
        .arg(format!("{duration:?}"))
        .output()
        .expect("run the probe");
    assert!(out.status.success(), "{path}: the probe failed");
    let text = String::from_utf8_lossy(&out.stdout);
    let fields: Vec<f64> = text
        .split_whitespace()
        .map(|f| f.parse().expect("a number"))
        .collect();
    let (error, amplitude) = (fields[0], fields[1]);
    assert!(
        error <= 1e-12 * amplitude,
        "{path}: sample differs from position by {error:e} (amplitude {amplitude:e})"
    );
}

#[test]
fn sample_agrees_with_position_on_a_million_points() {
    let mut files: Vec<String> = std::fs::read_dir("derivations")
        .expect("derivations/")
        .filter_map(Result::ok)
        .map(|e| e.path().display().to_string())
        .filter(|p| p.ends_with(".toml"))
        .collect();
    files.sort();
    assert!(!files.is_empty());
    for f in &files {
        check(f);
    }
}

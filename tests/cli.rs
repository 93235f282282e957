//! The command line (Contract 2): outputs, exit codes, and error positions for bad input.

use std::path::PathBuf;
use std::process::{Command, Output};

fn harmonic(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_harmonic"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run harmonic")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Writes `text` to a temporary derivation file and runs `harmonic check`, `derive --json`,
/// `steps` and `eval` on it; each must exit 1 with a message containing every needle (`check`
/// refuses whatever `derive` refuses, including the faults that only the derivation finds).
#[track_caller]
fn bad(text: &str, needles: &[&str]) {
    let dir = tempfile::tempdir().expect("tempdir");
    let path: PathBuf = dir.path().join("bad.toml");
    std::fs::write(&path, text).expect("write");
    let p = path.to_str().expect("utf-8 path");
    let runs = [
        vec!["derive", p, "--json"],
        vec!["steps", p],
        vec!["eval", p, "--at", "1"],
        vec!["check", p],
    ];
    for args in runs {
        let o = harmonic(&args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        for n in needles {
            assert!(err.contains(n), "{args:?}: {err}\n--- lacks {n:?}");
        }
        assert!(!err.contains("panicked"), "{err}");
    }
}

const GOOD: &str = include_str!("../derivations/spring_mass.toml");

/// `bad.toml:line:col` of the first occurrence of `needle` in `text`.
fn position(text: &str, needle: &str) -> String {
    let offset = text.find(needle).expect("needle");
    let line = text[..offset].matches('\n').count() + 1;
    let col = offset - text[..offset].rfind('\n').map_or(0, |i| i + 1) + 1;
    format!("bad.toml:{line}:{col}")
}

#[test]
fn eval_prints_round_trip_floats() {
    let o = harmonic(&[
        "eval",
        "derivations/spring_pendulum.toml",
        "--at",
        "0.5,1,2",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    let rows: Vec<Vec<f64>> = out
        .lines()
        .map(|l| l.split(' ').map(|v| v.parse().expect("f64")).collect())
        .collect();
    assert_eq!(rows.len(), 3);
    for (row, (t, theta)) in
        rows.iter()
            .zip([(0.5, -0.3741197), (1.0, -0.1502468), (2.0, -0.4695100)])
    {
        assert_eq!(row.len(), 3);
        assert_eq!(row[0], t);
        assert!((row[1] - theta).abs() < 1e-7, "{row:?}");
    }
    // Each number reads back as the same f64 (Rust's `{:?}` is the shortest round trip).
    for l in out.lines() {
        for v in l.split(' ') {
            let x: f64 = v.parse().expect("f64");
            assert_eq!(format!("{x:?}"), v);
        }
    }
}

#[test]
fn derive_json_is_the_derivation() {
    let o = harmonic(&["derive", "derivations/spring_mass.toml", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("json");
    assert_eq!(v["model"]["name"], "spring_mass");
    assert_eq!(
        v["numeric"]["response"],
        "sin(10*t)/1000 + 3125*cos(204*t/25)/10442 - 151029*cos(10*t)/522100"
    );
    let rules: Vec<&str> = v["steps"]
        .as_array()
        .expect("steps")
        .iter()
        .map(|s| s["rule"].as_str().expect("rule"))
        .collect();
    for r in [
        "newton-second-law",
        "standard-form",
        "natural-frequency",
        "guess-particular",
        "match-coefficients",
        "initial-conditions",
        "check",
    ] {
        assert!(rules.contains(&r), "{r} missing from {rules:?}");
    }
    assert_eq!(rules.last(), Some(&"check"));
}

#[test]
fn steps_and_check_succeed() {
    let o = harmonic(&["steps", "derivations/spring_pendulum.toml"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("[small-angle]"));
    let o = harmonic(&["check", "derivations/spring_pendulum_energy.toml"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn usage_errors_exit_2() {
    assert_eq!(harmonic(&["frobnicate"]).status.code(), Some(2));
    assert_eq!(
        harmonic(&["eval", "derivations/spring_mass.toml"])
            .status
            .code(),
        Some(2)
    );
    assert_eq!(harmonic(&[]).status.code(), Some(2));
}

#[test]
fn missing_file_exits_1() {
    let o = harmonic(&["check", "no/such/file.toml"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("no/such/file.toml"));
}

#[test]
fn unbalanced_parentheses() {
    let t = GOOD.replace("F0*cos(omega*t)", "F0*cos(omega*t");
    bad(&t, &["bad.toml:", "parenthes"]);
}

#[test]
fn unknown_symbol_is_named_at_its_position() {
    let t = GOOD.replace("-k*x", "-q*x");
    bad(&t, &["`q`", &position(&t, "q*x")]);
}

#[test]
fn malformed_number() {
    let t = GOOD.replace("\"1000\"", "\"10.0.0\"");
    bad(&t, &["bad.toml:"]);
}

#[test]
fn nonlinear_term_suggests_small_angle() {
    let t = include_str!("../derivations/spring_pendulum.toml").replace(
        "approximation = \"small-angle\"",
        "approximation = \"none\"",
    );
    bad(
        &t,
        &[
            "nonlinear",
            "gravity",
            "small-angle",
            &position(&t, "-m*g*l*sin(theta)"),
        ],
    );
}

#[test]
fn zero_mass() {
    let t = GOOD.replace("value = \"10\"", "value = \"0\"");
    bad(&t, &["inertia", &position(&t, "m\"\nterms")]);
}

#[test]
fn unit_mismatch_names_both_dimensions() {
    let t = GOOD.replace("-k*x", "-k");
    bad(&t, &["spring", "N/m", "expected N", &position(&t, "-k\"")]);
}

#[test]
fn unsupported_forcing() {
    bad(
        &GOOD.replace("F0*cos(omega*t)", "F0*exp(omega^2*t^2)"),
        &["undetermined coefficients"],
    );
}

#[test]
fn invalid_name() {
    let t = GOOD.replace("name = \"spring_mass\"", "name = \"../evil\"");
    bad(&t, &["name", &position(&t, "\"../evil\"")]);
}

#[test]
fn division_by_zero_in_a_parameter() {
    bad(
        &GOOD.replace("\"1000\"", "\"1000/(2-2)\""),
        &["division by zero", "bad.toml:"],
    );
}

#[test]
fn missing_section() {
    let start = GOOD.find("[initial]").expect("section");
    let end = GOOD.find("[balance]").expect("section");
    let t = format!("{}{}", &GOOD[..start], &GOOD[end..]);
    bad(&t, &["initial"]);
}

#[test]
fn not_toml() {
    bad("this is not = = toml [[[", &["bad.toml:"]);
}

#[test]
fn derive_over_a_directory_keeps_going_past_a_bad_file() {
    let inputs = tempfile::tempdir().expect("tempdir");
    let out = tempfile::tempdir().expect("tempdir");
    std::fs::write(inputs.path().join("a_good.toml"), GOOD).expect("write");
    std::fs::write(
        inputs.path().join("b_bad.toml"),
        GOOD.replace("-k*x", "-q*x"),
    )
    .expect("write");
    let o = harmonic(&[
        "derive",
        inputs.path().to_str().expect("utf-8"),
        "--out",
        out.path().to_str().expect("utf-8"),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(err.contains("unknown symbol `q`"), "{err}");
    assert!(err.contains("1 of 2 files failed"), "{err}");
    assert!(err.contains("[1/2]"), "progress line: {err}");
    for f in [
        "solution.rs",
        "worked_example.tex",
        "steps.md",
        "derivation.json",
        "response.svg",
    ] {
        assert!(
            out.path().join("spring_mass").join(f).is_file(),
            "{f} written for the good file"
        );
    }
    // Nothing half-written is left behind: no temporary files.
    let leftovers: Vec<_> = std::fs::read_dir(out.path().join("spring_mass"))
        .expect("dir")
        .filter_map(Result::ok)
        .filter(|e| e.file_name().to_string_lossy().starts_with('.'))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[cfg(unix)]
#[test]
fn a_symlinked_output_folder_is_refused() {
    let out = tempfile::tempdir().expect("tempdir");
    let elsewhere = tempfile::tempdir().expect("tempdir");
    std::os::unix::fs::symlink(elsewhere.path(), out.path().join("spring_mass")).expect("symlink");
    let o = harmonic(&[
        "derive",
        "derivations/spring_mass.toml",
        "--out",
        out.path().to_str().expect("utf-8"),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("symbolic link"), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_dir(elsewhere.path()).expect("dir").count(),
        0,
        "nothing written through the link"
    );
}

//! Golden error reports: every file in `tests/errors/*.toml` is wrong in one way (or, for
//! `several_errors`, in two), and `harmonic derive FILE --json` must exit 1 with exactly the
//! report in the `.stderr` file beside it: the file, line and column, the source line with the
//! fault underlined, a label, and a help line where a fix is known. `harmonic check FILE`
//! must refuse each of them with the same report, so that `check` passes only what `derive`
//! accepts.
//!
//! After a deliberate change to the messages, rerun with `UPDATE_EXPECT=1` and read every
//! changed `.stderr` file before committing it.

use std::path::Path;
use std::process::Command;

#[test]
fn error_reports_are_pinned() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = root.join("tests/errors");
    let mut inputs: Vec<_> = std::fs::read_dir(&dir)
        .expect("tests/errors")
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    inputs.sort();
    assert!(inputs.len() >= 25, "at least 25 distinct bad inputs");
    let update = std::env::var_os("UPDATE_EXPECT").is_some();
    let mut failures = Vec::new();
    for input in &inputs {
        let rel = input.strip_prefix(root).expect("inside the crate");
        let out = Command::new(env!("CARGO_BIN_EXE_harmonic"))
            .args(["derive", "--json"])
            .arg(rel)
            .current_dir(root)
            .output()
            .expect("run harmonic");
        let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
        let name = rel.display();
        if out.status.code() != Some(1) {
            failures.push(format!(
                "{name}: exit {:?}, expected 1\n{stderr}",
                out.status.code()
            ));
            continue;
        }
        if !out.stdout.is_empty() {
            failures.push(format!("{name}: wrote to stdout"));
        }
        if stderr.contains("panicked") {
            failures.push(format!("{name}: panicked\n{stderr}"));
        }
        // Every underline carries a label, and the report is plain ASCII around the source.
        for line in stderr.lines() {
            let Some(marks) = line.split_once(" | ").map(|(_, m)| m.trim_start()) else {
                continue;
            };
            if marks.starts_with('^') && marks.trim_start_matches('^').trim().is_empty() {
                failures.push(format!("{name}: carets without a label\n{stderr}"));
            }
        }
        if stderr.contains(['│', '┌', '─', '\u{1b}']) {
            failures.push(format!(
                "{name}: box-drawing characters or colour\n{stderr}"
            ));
        }
        // `check` refuses exactly what `derive` refuses, with the same report.
        let checked = Command::new(env!("CARGO_BIN_EXE_harmonic"))
            .arg("check")
            .arg(rel)
            .current_dir(root)
            .output()
            .expect("run harmonic check");
        if checked.status.code() != Some(1) || checked.stderr != out.stderr {
            failures.push(format!(
                "{name}: `check` exits {:?} with a different report from `derive`\n{}",
                checked.status.code(),
                String::from_utf8_lossy(&checked.stderr)
            ));
        }
        let expected_path = input.with_extension("stderr");
        if update {
            std::fs::write(&expected_path, &stderr).expect("write the expected report");
            continue;
        }
        let expected = std::fs::read_to_string(&expected_path).unwrap_or_default();
        if stderr != expected {
            failures.push(format!(
                "{name}: the report differs from {}\n--- expected\n{expected}\n--- actual\n{stderr}",
                expected_path.display()
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// The refusals of `harmonic variants` (issue 21): `tests/errors/variants/*.toml`, each run as
/// `harmonic variants FILE --count N` with `N` from its first line (`# count: N`), must exit 1
/// with exactly the report in the `.stderr` file beside it. A fault the loader finds (`vary`,
/// `[exercise]`) is refused by `check` with the same report.
#[test]
fn variants_error_reports_are_pinned() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = root.join("tests/errors/variants");
    let mut inputs: Vec<_> = std::fs::read_dir(&dir)
        .expect("tests/errors/variants")
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    inputs.sort();
    assert!(inputs.len() >= 10, "the bad inputs of issue 21");
    let update = std::env::var_os("UPDATE_EXPECT").is_some();
    let mut failures = Vec::new();
    for input in &inputs {
        let rel = input.strip_prefix(root).expect("inside the crate");
        let name = rel.display();
        let text = std::fs::read_to_string(input).expect("readable");
        let count = text
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("# count: "))
            .expect("a first line `# count: N`")
            .trim()
            .to_string();
        let out = Command::new(env!("CARGO_BIN_EXE_harmonic"))
            .args(["variants"])
            .arg(rel)
            .args(["--count", &count])
            .current_dir(root)
            .output()
            .expect("run harmonic");
        let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
        if out.status.code() != Some(1) {
            failures.push(format!(
                "{name}: exit {:?}, expected 1\n{stderr}",
                out.status.code()
            ));
            continue;
        }
        if !out.stdout.is_empty() || stderr.contains("panicked") {
            failures.push(format!("{name}: wrote to stdout or panicked\n{stderr}"));
        }
        if !stderr.contains(" ^") || !stderr.contains("= help: ") {
            failures.push(format!("{name}: no caret or no help line\n{stderr}"));
        }
        let loader = ["vary_", "ask_unknown", "tolerance_"].iter().any(|p| {
            rel.file_name()
                .is_some_and(|f| f.to_string_lossy().starts_with(p))
        });
        if loader {
            let checked = Command::new(env!("CARGO_BIN_EXE_harmonic"))
                .arg("check")
                .arg(rel)
                .current_dir(root)
                .output()
                .expect("run harmonic check");
            if checked.status.code() != Some(1) || checked.stderr != out.stderr {
                failures.push(format!(
                    "{name}: `check` exits {:?} with a different report\n{}",
                    checked.status.code(),
                    String::from_utf8_lossy(&checked.stderr)
                ));
            }
        }
        let expected_path = input.with_extension("stderr");
        if update {
            std::fs::write(&expected_path, &stderr).expect("write the expected report");
            continue;
        }
        let expected = std::fs::read_to_string(&expected_path).unwrap_or_default();
        if stderr != expected {
            failures.push(format!(
                "{name}: the report differs from {}\n--- expected\n{expected}\n--- actual\n{stderr}",
                expected_path.display()
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

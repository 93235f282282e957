//! Every input a fuzz target ever failed on (`tests/fuzz/TARGET/`) replayed through the same
//! property (`harmonic::fuzzing`): what was a crash must now pass.

use std::path::Path;

fn replay(target: &str, property: fn(&[u8])) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fuzz")
        .join(target);
    let mut inputs: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| entry.expect("a directory entry").path())
        .filter(|p| p.is_file())
        .collect();
    inputs.sort();
    for path in inputs {
        let data = std::fs::read(&path).expect("a fuzz input");
        if std::panic::catch_unwind(|| property(&data)).is_err() {
            panic!("{} fails again", path.display());
        }
    }
}

#[test]
fn parse_expr_inputs() {
    replay("parse_expr", harmonic::fuzzing::parse_expr);
}

#[test]
fn check_inputs() {
    replay("check", harmonic::fuzzing::check);
}

#[test]
fn simplify_inputs() {
    replay("simplify", harmonic::fuzzing::simplify);
}

//! Closing the loop on `generated/`: it is up to date with `derivations/`, every generated
//! `solution.rs` is compiled into this test and checked against numerical integration and
//! against `harmonic eval`. (`tests/latex.rs` compiles every worked example with pdflatex,
//! after checking that it is the committed file.)

use harmonic::derive::Derivation;
use std::path::{Path, PathBuf};

include!(concat!(env!("OUT_DIR"), "/generated_solutions.rs"));

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn derivation(name: &str) -> Derivation {
    let path = format!("derivations/{name}.toml");
    let src = std::fs::read_to_string(Path::new(ROOT).join(&path)).expect("derivation file");
    harmonic::report::derive_source(&path, &src).unwrap_or_else(|f| panic!("{f}"))
}

fn derivation_names() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(Path::new(ROOT).join("derivations"))
        .expect("derivations/")
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .filter_map(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
        .collect();
    names.sort();
    names
}

fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let p = entry.path();
        if p.is_dir() {
            out.extend(files_under(&p));
        } else {
            out.push(p);
        }
    }
    out.sort();
    out
}

#[test]
fn generated_is_up_to_date() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_harmonic"))
        .args(["derive", "derivations", "--quiet", "--out"])
        .arg(tmp.path())
        .current_dir(ROOT)
        .status()
        .expect("run harmonic derive");
    assert!(status.success());
    let fresh: Vec<PathBuf> = files_under(tmp.path())
        .into_iter()
        .map(|p| p.strip_prefix(tmp.path()).expect("prefix").to_path_buf())
        .collect();
    let committed_root = Path::new(ROOT).join("generated");
    // `harmonic variants` writes `generated/NAME/variants/` beside the derived files; those
    // folders are not what `derive` writes, so they are left out of the comparison.
    let committed: Vec<PathBuf> = files_under(&committed_root)
        .into_iter()
        .map(|p| {
            p.strip_prefix(&committed_root)
                .expect("prefix")
                .to_path_buf()
        })
        .filter(|p| {
            p.components()
                .nth(1)
                .is_none_or(|c| c.as_os_str() != "variants")
        })
        .collect();
    let hint = "generated/ is stale: run `cargo run --release -- derive derivations` and commit the result";
    assert_eq!(fresh, committed, "{hint} (the file lists differ)");
    for rel in &fresh {
        let a = std::fs::read(tmp.path().join(rel)).expect("fresh file");
        let b = std::fs::read(committed_root.join(rel)).expect("committed file");
        assert!(a == b, "{hint} ({} differs)", rel.display());
    }
}

#[test]
fn every_derivation_has_a_compiled_solution() {
    let compiled: Vec<&str> = SOLUTIONS.iter().map(|(n, _, _)| *n).collect();
    assert_eq!(
        compiled,
        derivation_names(),
        "regenerate generated/ (and rebuild)"
    );
}

#[test]
fn solutions_match_integration_and_eval() {
    for (name, position, velocity) in SOLUTIONS {
        let d = derivation(name);
        let linear = harmonic::verify::integrate(&d, harmonic::verify::Eom::Linear, 801)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let peak = linear
            .iter()
            .map(|p| p.q.abs())
            .fold(0.0, f64::max)
            .max(1e-300);
        let vpeak = linear
            .iter()
            .map(|p| p.v.abs())
            .fold(0.0, f64::max)
            .max(1e-300);
        let times: Vec<f64> = linear.iter().map(|p| p.t).collect();
        let eval = harmonic::evaluate(&d, &times).expect("numeric");
        for (p, (t, x, v)) in linear.iter().zip(eval) {
            let (xs, vs) = (position(p.t), velocity(p.t));
            assert!(
                (xs - p.q).abs() <= 1e-9 * peak,
                "{name}: position({}) = {xs} vs integration {}",
                p.t,
                p.q
            );
            assert!(
                (vs - p.v).abs() <= 1e-9 * vpeak,
                "{name}: velocity({}) = {vs} vs integration {}",
                p.t,
                p.v
            );
            assert!(
                (xs - x).abs() <= 1e-12 * peak,
                "{name}: position({t}) = {xs} vs eval {x}"
            );
            assert!(
                (vs - v).abs() <= 1e-12 * vpeak,
                "{name}: velocity({t}) = {vs} vs eval {v}"
            );
        }
    }
}

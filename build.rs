//! Lists `generated/*/solution.rs` for the integration test that compiles every generated
//! solution into its own binary (`tests/generated.rs`). The library does not use this file.

use std::fmt::Write as _;
use std::path::Path;

fn main() {
    let root = std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
    let generated = Path::new(&root).join("generated");
    println!("cargo:rerun-if-changed=generated");
    let mut names: Vec<String> = std::fs::read_dir(&generated)
        .map(|entries| {
            entries
                .filter_map(Result::ok)
                .filter(|e| e.path().join("solution.rs").is_file())
                .filter_map(|e| e.file_name().into_string().ok())
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    let mut out = String::new();
    for name in &names {
        let path = generated.join(name).join("solution.rs");
        println!("cargo:rerun-if-changed={}", path.display());
        let _ = writeln!(
            out,
            "#[path = {:?}]\n#[allow(dead_code)]\nmod {name};",
            path.display().to_string()
        );
    }
    out.push_str("\n/// A generated solution: (name, position, velocity).\n");
    out.push_str("pub type Solution = (&'static str, fn(f64) -> f64, fn(f64) -> f64);\n");
    out.push_str("/// Every generated solution.\n");
    out.push_str("pub const SOLUTIONS: &[Solution] = &[\n");
    for name in &names {
        let _ = writeln!(out, "    ({name:?}, {name}::position, {name}::velocity),");
    }
    out.push_str("];\n");
    let dest = Path::new(&std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"))
        .join("generated_solutions.rs");
    std::fs::write(dest, out).expect("write the list of generated solutions");
}

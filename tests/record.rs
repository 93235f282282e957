//! `derivation.json` is the documented [`Record`]: every bundled file reads back into it and
//! writes out again byte for byte, the derivations give exactly the bundled files, and a
//! document with an unknown or a missing field is refused.

use harmonic::emit::record::{json_schema, Record, SCHEMA_VERSION};
use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The bundled `generated/*/derivation.json`, by name.
fn bundled() -> Vec<(String, PathBuf)> {
    let mut out: Vec<(String, PathBuf)> = std::fs::read_dir(root().join("generated"))
        .expect("generated/")
        .filter_map(|e| {
            let e = e.ok()?;
            let path = e.path().join("derivation.json");
            path.is_file()
                .then(|| (e.file_name().to_string_lossy().into_owned(), path))
        })
        .collect();
    out.sort();
    assert!(out.len() >= 20, "the bundled outputs: {}", out.len());
    out
}

/// The derivation files of `derivations/`, by name (without `.toml`).
fn sources() -> Vec<(String, PathBuf)> {
    let mut out: Vec<(String, PathBuf)> = std::fs::read_dir(root().join("derivations"))
        .expect("derivations/")
        .filter_map(|e| {
            let path = e.ok()?.path();
            let name = path.file_stem()?.to_string_lossy().into_owned();
            (path.extension()? == "toml").then_some((name, path))
        })
        .collect();
    out.sort();
    out
}

/// The pretty JSON of a record, with its trailing newline, as `derivation.json` writes it.
fn pretty(r: &Record) -> String {
    let mut s = serde_json::to_string_pretty(r).expect("serialise");
    s.push('\n');
    s
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn every_bundled_json_reads_back_and_writes_the_same_text() {
    for (name, path) in bundled() {
        let text = read(&path);
        let record: Record = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(record.schema_version, SCHEMA_VERSION, "{name}");
        assert!(
            text.starts_with(&format!("{{\n  \"schema_version\": {SCHEMA_VERSION},\n")),
            "{name}: schema_version is the first key"
        );
        assert_eq!(pretty(&record), text, "{name}: written back differently");
    }
}

#[test]
fn every_derivation_gives_its_bundled_json() {
    let sources = sources();
    assert_eq!(
        sources.iter().map(|(n, _)| n).collect::<Vec<_>>(),
        bundled().iter().map(|(n, _)| n).collect::<Vec<_>>(),
        "one bundled output per derivation file"
    );
    for (name, path) in sources {
        // The bundled files were written from the relative path `derivations/NAME.toml`.
        let relative = format!("derivations/{name}.toml");
        let d = harmonic::report::derive_source(&relative, &read(&path))
            .unwrap_or_else(|e| panic!("{name}: {e:?}"));
        let json = harmonic::emit::json(&d);
        // The Derivation itself serialises as its record.
        let direct = serde_json::to_string_pretty(&d).expect("serialise") + "\n";
        assert!(
            direct == json,
            "{name}: the Derivation serialises as its record"
        );
        let want = read(&root().join("generated").join(&name).join("derivation.json"));
        assert!(
            json == want,
            "{name}: derivation.json differs from the bundled file"
        );
        let record: Record = serde_json::from_str(&json).expect("reads back");
        assert_eq!(pretty(&record), json, "{name}");
    }
}

/// Variations of the bundled files that reach the optional parts the bundled files do not:
/// the `sketch` key, initial conditions in a unit that is not SI, an energy form without
/// dissipation, the other waveforms, and a parameter without a value (no numbers at all).
fn variations() -> Vec<(&'static str, String)> {
    let file = |name: &str| read(&root().join("derivations").join(format!("{name}.toml")));
    let replace = |text: String, from: &str, to: &str| {
        assert!(text.contains(from), "{from:?} is in the file");
        text.replacen(from, to, 1)
    };
    vec![
        (
            "sketch and initial conditions in degrees",
            replace(
                replace(
                    replace(
                        file("spring_pendulum"),
                        "approximation = \"small-angle\"",
                        "approximation = \"small-angle\"\nsketch = \"pendulum\"",
                    ),
                    "position = \"0.175\"",
                    "position = { value = \"10\", unit = \"deg\" }",
                ),
                "velocity = \"0\"",
                "velocity = { value = \"5\", unit = \"deg/s\" }",
            ),
        ),
        (
            "energy without dissipation",
            replace(
                file("damped_pendulum_energy"),
                "dissipation = \"1/2*c*theta'^2\"",
                "",
            ),
        ),
        (
            "triangle wave",
            replace(file("square_wave"), "\"square\"", "\"triangle\""),
        ),
        (
            "sawtooth wave",
            replace(file("square_wave"), "\"square\"", "\"sawtooth\""),
        ),
        (
            "no numbers",
            replace(
                file("damped_light"),
                "k     = { value = \"1000\",",
                "k     = {",
            ),
        ),
    ]
}

#[test]
fn the_optional_parts_read_back_and_write_the_same_text() {
    for (what, source) in variations() {
        let d = harmonic::report::derive_source("variation.toml", &source)
            .unwrap_or_else(|e| panic!("{what}: {e:?}"));
        let json = harmonic::emit::json(&d);
        let record: Record =
            serde_json::from_str(&json).unwrap_or_else(|e| panic!("{what}: {e}\n{json}"));
        assert_eq!(pretty(&record), json, "{what}");
        let m = &record.model;
        match what {
            "sketch and initial conditions in degrees" => {
                assert!(m.sketch.is_some(), "{what}");
                assert!(m.initial_position_given.is_some(), "{what}");
                assert!(m.initial_velocity_given.is_some(), "{what}");
            }
            "energy without dissipation" => {
                assert!(json.contains("\"dissipation\": null"), "{what}");
            }
            "triangle wave" | "sawtooth wave" => {
                assert!(m.drive.is_some() && record.fourier.is_some(), "{what}");
            }
            "no numbers" => {
                assert!(
                    record.numeric.is_none() && record.initial.is_none(),
                    "{what}"
                );
                assert!(json.contains("\"numeric\": null"), "{what}");
            }
            _ => unreachable!(),
        }
    }
}

/// The bundled files' JSON as a value, to change.
fn some_bundled_value() -> serde_json::Value {
    let (_, path) = bundled()
        .into_iter()
        .find(|(n, _)| n == "square_wave")
        .expect("square_wave");
    serde_json::from_str(&read(&path)).expect("json")
}

fn refused(v: &serde_json::Value, what: &str) {
    let text = serde_json::to_string_pretty(v).expect("serialise");
    assert!(
        serde_json::from_str::<Record>(&text).is_err(),
        "{what}: read without an error"
    );
    assert!(!schema().is_valid(v), "{what}: valid by the schema");
}

/// The schema file, `docs/derivation.schema.json`, as a validator.
fn schema() -> jsonschema::Validator {
    let text = read(&root().join("docs/derivation.schema.json"));
    let value: serde_json::Value = serde_json::from_str(&text).expect("the schema is JSON");
    jsonschema::validator_for(&value).expect("the schema is a JSON Schema")
}

/// The schema file is the one the record types generate (`UPDATE_EXPECT=1 cargo test --test
/// record` writes it after a change of the format).
#[test]
fn the_schema_file_is_generated_from_the_types() {
    let path = root().join("docs/derivation.schema.json");
    let want = json_schema();
    if std::env::var_os("UPDATE_EXPECT").is_some() {
        std::fs::write(&path, &want).expect("write the schema");
    }
    assert!(
        read(&path) == want,
        "docs/derivation.schema.json is not what the types generate: run UPDATE_EXPECT=1 cargo test --test record"
    );
    // It describes the format, field by field.
    assert!(want.contains("\"schema_version\""));
    assert!(want.contains("The version of this format"));
    assert!(want.contains("\"additionalProperties\": false"));
}

#[test]
fn every_bundled_json_and_variation_is_valid_by_the_schema() {
    let schema = schema();
    let mut documents: Vec<(String, String)> = bundled()
        .into_iter()
        .map(|(name, path)| (name, read(&path)))
        .collect();
    for (what, source) in variations() {
        let d = harmonic::report::derive_source("variation.toml", &source)
            .unwrap_or_else(|e| panic!("{what}: {e:?}"));
        documents.push((what.to_string(), harmonic::emit::json(&d)));
    }
    for (name, text) in documents {
        let value: serde_json::Value = serde_json::from_str(&text).expect("json");
        let errors: Vec<String> = schema.iter_errors(&value).map(|e| e.to_string()).collect();
        assert!(errors.is_empty(), "{name}: {errors:?}");
    }
}

#[test]
fn an_unknown_or_a_missing_field_is_refused() {
    let original = some_bundled_value();
    assert!(serde_json::from_value::<Record>(original.clone()).is_ok());

    let mut v = original.clone();
    v["surprise"] = serde_json::json!(1);
    refused(&v, "an unknown top-level key");

    let mut v = original.clone();
    v["model"]["coordinate"]["colour"] = serde_json::json!("red");
    refused(&v, "an unknown key in the coordinate");

    let mut v = original.clone();
    v["steps"][0]["note"] = serde_json::json!("hi");
    refused(&v, "an unknown key in a step");

    let mut v = original.clone();
    v["fourier"]["terms"][0]["phase"] = serde_json::json!(0.0);
    refused(&v, "an unknown key in a Fourier term");

    let mut v = original.clone();
    v["general"][0]["frequencies"][0]["reason"]["why"] = serde_json::json!("because");
    refused(&v, "an unknown key in a reason");

    let mut v = original.clone();
    v.as_object_mut().unwrap().remove("schema_version");
    refused(&v, "no schema_version");

    let mut v = original.clone();
    v["model"].as_object_mut().unwrap().remove("coordinate");
    refused(&v, "no coordinate");

    let mut v = original.clone();
    v["eom"].as_object_mut().unwrap().remove("forcing");
    refused(&v, "no forcing in the equation of motion");

    let mut v = original.clone();
    v["model"]["system"]["form"] = serde_json::json!("guess");
    refused(&v, "an unknown system form");

    let mut v = original;
    v["steps"][0]["stage"] = serde_json::json!(3);
    refused(&v, "a stage of the wrong type");
}

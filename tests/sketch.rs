//! The kind of system each derivation's pictures draw (`derive::sketch`): every bundled
//! derivation against what its file physically describes, and the file's `sketch` key.

use harmonic::derive::sketch;
use harmonic::model::SystemKind;
use std::path::Path;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn derive(path: &str, text: &str) -> harmonic::derive::Derivation {
    harmonic::report::derive_source(path, text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn bundled(name: &str) -> (String, String) {
    let path = Path::new(ROOT)
        .join("derivations")
        .join(format!("{name}.toml"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
    (path.display().to_string(), text)
}

/// What each bundled file describes (read from its comments and terms), and whether it has a
/// damper.
const EXPECTED: &[(&str, SystemKind, bool)] = {
    use SystemKind::*;
    &[
        ("base_excitation", BaseExcited, true), // a car on a bumpy road
        ("beats", HorizontalSpringMass, false),
        ("cantilever", HorizontalSpringMass, false), // a beam's tip mass: no gravity term
        ("cos_squared", HorizontalSpringMass, false),
        ("damped_critical", HorizontalSpringMass, true),
        ("damped_light", HorizontalSpringMass, true),
        ("damped_over", HorizontalSpringMass, true),
        ("damped_pendulum", Pendulum, true),
        ("damped_pendulum_energy", Pendulum, true), // gravity in the potential energy
        ("damped_resonance", HorizontalSpringMass, true),
        ("decaying_drive", HorizontalSpringMass, false), // a spring-mass shaken by a fading force
        ("exponential_push", HorizontalSpringMass, true),
        ("pulse", HorizontalSpringMass, true),
        ("ramp", HorizontalSpringMass, false),
        ("resonance", HorizontalSpringMass, false),
        ("sine_forcing", HorizontalSpringMass, false),
        ("spring_mass", HorizontalSpringMass, false),
        ("spring_pendulum", Pendulum, false),
        ("spring_pendulum_energy", Pendulum, false),
        ("square_wave", HorizontalSpringMass, true),
        ("torsional_resonance", TorsionalDisk, false), // a disk on a shaft: no gravity moment
        ("unbalance", RotatingUnbalance, true),
        ("vertical_spring", VerticalSpringMass, false), // the weight m g
        ("waveform_omega_0_5", HorizontalSpringMass, false),
        ("waveform_omega_2", HorizontalSpringMass, false),
    ]
};

#[test]
fn every_bundled_derivation_is_drawn_as_what_it_is() {
    let mut names: Vec<String> = std::fs::read_dir(Path::new(ROOT).join("derivations"))
        .expect("derivations")
        .filter_map(|e| {
            let p = e.ok()?.path();
            (p.extension()? == "toml").then(|| p.file_stem()?.to_str().map(String::from))?
        })
        .collect();
    names.sort();
    let listed: Vec<&str> = EXPECTED.iter().map(|(n, _, _)| *n).collect();
    assert_eq!(names, listed, "every bundled derivation is listed here");
    for (name, kind, damper) in EXPECTED {
        let (path, text) = bundled(name);
        let s = sketch(&derive(&path, &text));
        assert_eq!(
            (s.kind, s.damper, s.given),
            (*kind, *damper, false),
            "{name}"
        );
    }
}

/// A weight written through a parameter (`W = m*g`) is still gravity.
#[test]
fn gravity_through_a_parameter_is_gravity() {
    let (path, text) = bundled("vertical_spring");
    let text = text
        .replace(
            "F0    = {",
            "W     = { value = \"m*g\", unit = \"N\", about = \"weight\" }\nF0    = {",
        )
        .replace("expr = \"m*g\"", "expr = \"W\"");
    assert_eq!(
        sketch(&derive(&path, &text)).kind,
        SystemKind::VerticalSpringMass
    );
    // Without the weight the same spring and mass slide horizontally.
    let (path, text) = bundled("vertical_spring");
    let text = text.replace("  { label = \"weight\", expr = \"m*g\" },\n", "");
    assert_eq!(
        sketch(&derive(&path, &text)).kind,
        SystemKind::HorizontalSpringMass
    );
}

/// A pendulum's spring is drawn when its stiffness has a part gravity does not give: the
/// spring-pendulums (from forces and from energies) have one, the same pendulum without its
/// spring term has none, and the page and the worked example draw it only then.
#[test]
fn a_pendulum_has_a_spring_only_when_its_stiffness_says_so() {
    for name in [
        "spring_pendulum",
        "spring_pendulum_energy",
        "damped_pendulum",
    ] {
        let (path, text) = bundled(name);
        let d = derive(&path, &text);
        assert!(sketch(&d).spring, "{name}");
        let page = harmonic::emit::index_html(&d, &harmonic::emit::Templates::new().unwrap())
            .expect("page");
        assert!(page.contains("<path id=\"spring\""), "{name}");
    }
    let (path, text) = bundled("spring_pendulum");
    let line = "  { label = \"spring\", expr = \"-k*a^2*sin(theta)*cos(theta)\" },\n";
    assert!(text.contains(line));
    let plain = derive(&path, &text.replace(line, ""));
    assert_eq!(sketch(&plain).kind, SystemKind::Pendulum);
    assert!(!sketch(&plain).spring);
    let templates = harmonic::emit::Templates::new().unwrap();
    let page = harmonic::emit::index_html(&plain, &templates).expect("page");
    assert!(!page.contains("<path id=\"spring\""));
    let tex = harmonic::emit::worked_example(&plain, &templates, None).expect("tex");
    assert!(
        tex.contains("% The system: pendulum\n"),
        "plain pendulum drawn without a spring"
    );
    let tex = harmonic::emit::worked_example(&derive(&path, &text), &templates, None).expect("tex");
    assert!(tex.contains("% The system: pendulum, with a spring\n"));
}

/// The `sketch` key overrides the inference, for every kind.
#[test]
fn the_sketch_key_decides() {
    let (path, text) = bundled("spring_mass");
    for (name, kind) in SystemKind::NAMES {
        let with = text.replace(
            "approximation = \"none\"",
            &format!("approximation = \"none\"\nsketch = \"{name}\""),
        );
        assert_ne!(with, text);
        let d = derive(&path, &with);
        let s = sketch(&d);
        assert_eq!((s.kind, s.given), (kind, true), "{name}");
        assert_eq!(kind.name(), name);
        // The JSON records the key; a file without it has none.
        let json: serde_json::Value =
            serde_json::from_str(&harmonic::emit::json(&d)).expect("json");
        assert_eq!(json["model"]["sketch"], serde_json::json!(name), "{name}");
    }
    let d = derive(&path, &text);
    assert!(
        serde_json::from_str::<serde_json::Value>(&harmonic::emit::json(&d)).expect("json")
            ["model"]
            .get("sketch")
            .is_none()
    );
}

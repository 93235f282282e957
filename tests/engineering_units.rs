//! Values in engineering units (`GPa`, `mm`, `g`, `rpm`, `deg`, ...): a file written in them
//! gives the same numbers as the same file written in SI by hand, and every artifact shows
//! each such value as given and as converted.

use std::path::Path;
use std::process::Command;

fn harmonic(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_harmonic"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run harmonic")
}

/// `harmonic eval FILE --at TIMES` of `text`, written to a temporary file.
fn eval(text: &str, at: &str) -> String {
    let dir = tempfile::tempdir().expect("tempdir");
    let file = dir.path().join("system.toml");
    std::fs::write(&file, text).expect("write");
    let out = harmonic(&["eval", file.to_str().expect("utf-8"), "--at", at]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8")
}

fn cantilever() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("derivations/cantilever.toml"),
    )
    .expect("derivations/cantilever.toml")
}

/// The cantilever with every value converted to SI by hand: 200 GPa = 2*10^11 Pa, 300 mm =
/// 0.3 m, 20 mm = 0.02 m, 5 mm = 0.005 m, 500 g = 0.5 kg, 600 rpm = 600 * 2 pi / 60 =
/// 20 pi rad/s, 2 mm = 0.002 m.
const CANTILEVER_SI: &str = r#"
name = "cantilever_si"
title = "Cantilever in SI"
duration = 1.0

[coordinate]
symbol = "x"
unit = "m"
motion = "translation"

[parameters]
E     = { value = "2e11",      unit = "N/m^2" }
l     = { value = "0.3",       unit = "m" }
b     = { value = "0.02",      unit = "m" }
h     = { value = "0.005",     unit = "m" }
I     = { value = "b*h^3/12",  unit = "m^4" }
k     = { value = "3*E*I/l^3", unit = "N/m" }
m     = { value = "0.5",       unit = "kg" }
F0    = { value = "2",         unit = "N" }
omega = { value = "20*pi",     unit = "rad/s" }

[initial]
position = "0.002"
velocity = "0"

[balance]
inertia = "m"
terms = [
  { label = "beam", expr = "-k*x" },
  { label = "motor", expr = "F0*cos(omega*t)" },
]
"#;

const TIMES: &str = "0,0.01,0.1,0.25,0.5,1";

#[test]
fn engineering_units_give_the_numbers_of_si() {
    let engineering = eval(&cantilever(), TIMES);
    assert_eq!(engineering, eval(CANTILEVER_SI, TIMES));
    // x(0) = 2 mm, exactly 0.002 m.
    assert!(engineering.starts_with("0.0 0.002 0.0\n"), "{engineering}");
}

#[test]
fn the_natural_frequency_is_the_beams() {
    let out = harmonic(&["derive", "derivations/cantilever.toml", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let d: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    // k = 3 E I / l^3 with I = b h^3 / 12: 3 * 2e11 * (0.02 * 0.005^3 / 12) / 0.3^3
    // = 125000/27 N/m, and omega_n = sqrt(k/m) = sqrt(250000/27) = 500 sqrt(3)/9 rad/s.
    let k = 3.0 * 2e11 * (0.02 * 0.005_f64.powi(3) / 12.0) / 0.3_f64.powi(3);
    assert!((k - 125000.0 / 27.0).abs() < 1e-9);
    assert_eq!(d["standard"]["omega_n_value"], "500*sqrt(3)/9");
    let params = d["model"]["parameters"].as_array().expect("parameters");
    let p = |name: &str| {
        params
            .iter()
            .find(|p| p["name"] == name)
            .unwrap_or_else(|| panic!("{name}"))
    };
    assert_eq!(p("k")["value"], "125000/27");
    assert_eq!(p("omega")["value"], "20*pi");
}

/// The spring-pendulum of the module with its initial angle and angular velocity written in
/// `position` and `velocity` as given.
fn pendulum(position: &str, velocity: &str) -> String {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("derivations/spring_pendulum.toml"),
    )
    .expect("spring_pendulum.toml");
    let mut out = String::new();
    for line in text.lines() {
        if line.starts_with("position =") {
            out.push_str(&format!("position = {position}\n"));
        } else if line.starts_with("velocity =") {
            out.push_str(&format!("velocity = {velocity}\n"));
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    assert!(out.contains(position), "the file has a position line");
    out
}

#[test]
fn an_initial_angle_in_degrees_is_the_angle_in_radians() {
    // 5 deg = 5 pi/180 = pi/36 rad; 10 deg/s = pi/18 rad/s.
    let times = "0,0.5,1,2";
    let degrees = eval(
        &pendulum(
            r#"{ value = "5", unit = "deg" }"#,
            r#"{ value = "10", unit = "deg/s" }"#,
        ),
        times,
    );
    let radians = eval(&pendulum(r#""pi/36""#, r#""pi/18""#), times);
    assert_eq!(degrees, radians);
    let first: Vec<f64> = degrees
        .lines()
        .next()
        .expect("a line")
        .split(' ')
        .map(|x| x.parse().expect("a number"))
        .collect();
    let want = [
        0.0,
        std::f64::consts::PI / 36.0,
        std::f64::consts::PI / 18.0,
    ];
    for (got, want) in first.iter().zip(want) {
        assert!((got - want).abs() <= 1e-15 * want.abs(), "{got} vs {want}");
    }
}

#[test]
fn a_frequency_in_hz_is_one_per_second() {
    // omega = 2 pi f with f = 1.5 Hz is 3 pi rad/s, exactly what the file would give in SI.
    let si = pendulum(r#""0""#, r#""0""#);
    let start = si.find("\nomega").expect("omega") + 1;
    let end = start + si[start..].find('\n').expect("end of line");
    let hz = format!(
        "{}f = {{ value = \"1.5\", unit = \"Hz\" }}\nomega = {{ value = \"2*pi*f\", unit = \"rad/s\" }}{}",
        &si[..start],
        &si[end..]
    );
    let si = format!(
        "{}omega = {{ value = \"3*pi\", unit = \"rad/s\" }}{}",
        &si[..start],
        &si[end..]
    );
    assert_eq!(eval(&hz, "0.3,1.7"), eval(&si, "0.3,1.7"));
}

#[test]
fn every_artifact_shows_the_given_and_the_converted_value() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = harmonic(&[
        "derive",
        "derivations/cantilever.toml",
        "--out",
        dir.path().to_str().expect("utf-8"),
        "--quiet",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let read = |f: &str| {
        std::fs::read_to_string(dir.path().join("cantilever").join(f))
            .unwrap_or_else(|e| panic!("{f}: {e}"))
    };

    let json: serde_json::Value = serde_json::from_str(&read("derivation.json")).expect("json");
    let e = &json["model"]["parameters"][0];
    assert_eq!(e["name"], "E");
    assert_eq!(e["value"], "200000000000", "the SI value, 200 * 10^9 Pa");
    assert_eq!(e["unit"], "GPa");
    assert_eq!(e["given"]["value"], "200");
    assert_eq!(e["given"]["unit"], "GPa");
    assert_eq!(e["given"]["scale"], "1000000000");
    assert_eq!(e["given"]["si_unit"], "Pa");
    let x0 = &json["model"]["initial_position_given"];
    assert_eq!(x0["value"], "2");
    assert_eq!(x0["unit"], "mm");
    assert_eq!(json["model"]["initial_position"]["expr"], "1/500");
    assert_eq!(json["steps"][0]["rule"], "unit-conversion");
    let conversion = json["steps"][0]["text"].to_string();
    assert!(conversion.contains("E = 200 GPa = 2e11 Pa"), "{conversion}");
    assert!(
        conversion.contains("omega = 600 rpm = 20*pi rad/s"),
        "{conversion}"
    );

    let steps = read("steps.md");
    for needle in [
        r"E = 200\,\mathrm{GPa} = 2 \times 10^{11}\,\mathrm{Pa}",
        r"m = 500\,\mathrm{g} = 0.5\,\mathrm{kg}",
        r"x_{0} = 2\,\mathrm{mm} = 0.002\,\mathrm{m}",
    ] {
        assert!(steps.contains(needle), "steps.md lacks {needle}");
    }

    let tex = read("worked_example.tex");
    for needle in [
        r"$E$ & $200\,\mathrm{GPa} = 2 \times 10^{11}$ & Pa &",
        r"$\omega$ & $600\,\mathrm{rpm} = 20 \pi \approx 62.8319$ & rad/s &",
        r"$2\,\mathrm{mm} = 0.002$ & m &",
    ] {
        assert!(tex.contains(needle), "worked_example.tex lacks {needle}");
    }

    let html = read("index.html");
    for needle in [
        "<mn>200</mn><mtext>&#xA0;GPa</mtext><mo>=</mo><mrow><mn>2</mn><mo>×</mo><msup><mn>10</mn><mn>11</mn></msup></mrow>",
        "<mn>500</mn><mtext>&#xA0;g</mtext><mo>=</mo><mn>0.5</mn>",
    ] {
        assert!(html.contains(needle), "index.html lacks {needle}");
    }
}

#[test]
fn si_files_have_no_given_values() {
    let out = harmonic(&["derive", "derivations/spring_mass.toml", "--json"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).expect("utf-8");
    assert!(!text.contains("\"given\""), "an SI file gains no field");
    assert!(!text.contains("unit-conversion"));
}

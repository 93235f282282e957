//! Unit tests of the page.

use super::*;

#[test]
fn values_with_exponents_are_shown_with_a_power_of_ten() {
    let tiny = Expr::num(crate::expr::Rational::new(1.into(), 100_000_000.into()));
    let ml = value_mathml(None, &tiny);
    assert!(ml.contains("<msup><mn>10</mn><mn>−8</mn></msup>"), "{ml}");
    let big = Expr::int(200_000_000_000);
    assert!(value_mathml(None, &big).contains("<mn>2</mn><mo>×</mo>"));
    // A short decimal stays as it is.
    assert_eq!(
        value_mathml(None, &Expr::ratio(1, 100)),
        "<math><mn>0.01</mn></math>"
    );
}

#[test]
fn escapes() {
    assert_eq!(
        escape_html("a < b & \"c\" 'd' >"),
        "a &lt; b &amp; &quot;c&quot; &#39;d&#39; &gt;"
    );
    assert_eq!(js_string("</script>"), "\"\\u003c/script\\u003e\"");
    assert_eq!(unit::html("m/s^2"), "m/s²");
    assert_eq!(unit::html("N*m"), "N·m");
}

#[test]
fn numbers() {
    assert_eq!(number::html(0.299271873), "0.299272");
    assert_eq!(number::html(-1.5e-9), "−1.5 × 10<sup>−9</sup>");
    assert_eq!(number::html(10.0), "10");
    assert_eq!(nice_ceil(15.7), 20.0);
    assert_eq!(nice_ceil(2.5), 2.5);
    assert_eq!(nice_ceil(2.0), 2.0);
    assert_eq!(nice_ceil(0.21), 0.25);
    assert_eq!(number(0.02), "0.02");
    assert_eq!(number(1e-9), "1e-9");
    assert_eq!(number(20.0), "20");
}

const SPRING_MASS: &str = r#"
name = "spring_mass"
title = "Spring & mass <test>"
[coordinate]
symbol = "x"
unit = "m"
motion = "translation"
[parameters]
k     = { value = "1000", unit = "N/m",   about = "spring stiffness" }
m     = { value = "10",   unit = "kg",    about = "mass" }
F0    = { value = "100",  unit = "N",     about = "force amplitude" }
omega = { value = "8.16", unit = "rad/s", about = "driving frequency" }
[initial]
position = "0.01"
velocity = "0.01"
[balance]
inertia = "m"
terms = [
  { label = "spring", expr = "-k*x" },
  { label = "applied force", expr = "F0*cos(omega*t)" },
]
"#;

fn page_of(src: &str) -> String {
    let d = crate::report::derive_source("test.toml", src).unwrap_or_else(|e| panic!("{e}"));
    let templates = Templates::new().expect("templates");
    index_html(&d, &templates).expect("the page")
}

#[test]
fn escapes_the_title_and_has_a_slider() {
    let html = page_of(SPRING_MASS);
    assert!(html.contains("<h1>Spring &amp; mass &lt;test&gt;</h1>"));
    assert!(
        html.contains("id=\"omega-slider\" class=\"drive-slider\" data-key=\"omega\" min=\"0\" max=\"20\" step=\"0.02\" value=\"8.16\"")
    );
    assert!(html.contains("drives: [\"omega\"],"));
    assert!(html.contains(
        "return { a1: 0, a0: k / m, x0: $q0, v0: $v0, drives: [{ c: [F0 / m, 0], s: [0, omega], k: 0 }] };"
    ));
}

#[test]
fn without_values_there_is_nothing_to_explore() {
    let src = SPRING_MASS.replace("omega = { value = \"8.16\", ", "omega = { ");
    let html = page_of(&src);
    assert!(html.contains("Some parameters have no value in the file"));
    assert!(!html.contains("<script>\n(function () {\n  \"use strict\";\n\n"));
    assert!(!html.contains("id=\"omega-slider\""));
}

#[test]
fn parameters_named_like_the_solution_symbols_need_no_renaming() {
    // `v0` and `wn` name no local of `$plan`: the parameters keep their names.
    let src = SPRING_MASS
        .replace("m     = { value = \"10\",", "v0    = { value = \"10\",")
        .replace("inertia = \"m\"", "inertia = \"v0\"")
        .replace("omega = {", "wn = {")
        .replace("F0*cos(omega*t)", "F0*cos(wn*t)");
    let html = page_of(&src);
    assert!(html.contains("const v0 = $P[\"v0\"];"), "{html}");
    assert!(html.contains("a0: k / v0, x0: $q0, v0: $v0"), "{html}");
    assert!(html.contains("s: [0, wn]"), "{html}");
    assert!(html.contains("id=\"wn-slider\""));
}

#[test]
fn a_frequency_of_a_multiple_of_a_parameter_still_gets_a_slider() {
    let src = SPRING_MASS.replace("F0*cos(omega*t)", "F0*sin(2*omega*t)");
    let html = page_of(&src);
    assert!(html.contains("drives: [\"omega\"],"));
    assert!(html.contains("s: [0, 2 * omega]"), "{html}");
    assert!(!html.contains("id=\"omega-to-resonance\""));
}

#[test]
fn a_frequency_of_two_parameters_has_no_slider() {
    let src = SPRING_MASS
        .replace("F0*cos(omega*t)", "F0*cos((omega + w2)*t)")
        .replace(
            "[initial]",
            "w2 = { value = \"1\", unit = \"rad/s\" }\n[initial]",
        );
    let html = page_of(&src);
    assert!(html.contains("drives: [],"), "{html}");
    assert!(!html.contains("id=\"omega-slider\""));
    assert!(html.contains("s: [0, omega + w2]"), "{html}");
}

#[test]
fn a_damped_system_has_its_damping_in_the_plan() {
    let src = SPRING_MASS
        .replace(
            "  { label = \"spring\", expr = \"-k*x\" },",
            "  { label = \"spring\", expr = \"-k*x\" },\n  { label = \"damper\", expr = \"-c*x'\" },",
        )
        .replace(
            "[initial]",
            "c = { value = \"20\", unit = \"N*s/m\" }\n[initial]",
        );
    let html = page_of(&src);
    assert!(html.contains("id=\"omega-slider\""), "{html}");
    assert!(html.contains("return { a1: c / m, a0: k / m, x0: $q0, v0: $v0,"));
    // The animation draws the damper, and an undamped page has none.
    assert!(html.contains("id=\"damper\""));
    assert!(!page_of(SPRING_MASS).contains("id=\"damper\""));
    // The coordinate in the scene's SVG text is plain text, not MathML.
    assert!(
        html.contains("text-anchor=\"middle\">x = 0</text>"),
        "{html}"
    );
}

/// The scene of the page draws the system's kind: the elements that only that kind has.
#[test]
fn the_scene_draws_each_kind() {
    let kinds = [
        (
            "horizontal",
            ["id=\"mass\"", "id=\"spring\"", "id=\"force-line\""],
        ),
        (
            "vertical",
            ["id=\"ceiling\"", "id=\"static-line\"", "id=\"mass\""],
        ),
        (
            "pendulum",
            ["id=\"pendulum\"", "id=\"motor\"", "id=\"anim-scale\""],
        ),
        (
            "torsional",
            ["id=\"disk\"", "id=\"disk-mark\"", "id=\"shaft\""],
        ),
        ("base", ["id=\"base\"", "id=\"ground\"", "id=\"spring\""]),
        (
            "unbalance",
            ["id=\"eccentric\"", "id=\"rotor\"", "id=\"ground\""],
        ),
    ];
    let only = [
        "ceiling",
        "pendulum",
        "disk",
        "base",
        "eccentric",
        "force-line",
    ];
    for (kind, ids) in kinds {
        let src = SPRING_MASS.replace("title = ", &format!("sketch = \"{kind}\"\ntitle = "));
        let html = page_of(&src);
        assert!(html.contains(&format!("data-sketch=\"{kind}\"")), "{kind}");
        assert!(html.contains(&format!("sketch: \"{kind}\",")), "{kind}");
        for id in ids {
            assert!(html.contains(id), "{kind}: {id}");
        }
        // The elements of the other kinds are absent (the force arrow belongs to the
        // translations that are not base-excited).
        for id in only {
            let own = ids.iter().any(|i| *i == format!("id=\"{id}\""))
                || (id == "force-line" && matches!(kind, "vertical" | "unbalance"));
            assert_eq!(html.contains(&format!("id=\"{id}\"")), own, "{kind}: {id}");
        }
    }
}

/// Each driving-frequency parameter has its own labelled slider and link key.
#[test]
fn several_drives_have_one_slider_each() {
    let src = SPRING_MASS
        .replace(
            "  { label = \"applied force\", expr = \"F0*cos(omega*t)\" },",
            "  { label = \"applied force\", expr = \"F0*cos(omega*t)\" },\n  { label = \"second force\", expr = \"F0*sin(omega_b*t)\" },",
        )
        .replace(
            "[initial]",
            "omega_b = { value = \"3\", unit = \"rad/s\" }\n[initial]",
        );
    let html = page_of(&src);
    assert!(html.contains("drives: [\"omega\", \"omega_b\"],"), "{html}");
    for key in ["omega", "omega_b"] {
        assert!(html.contains(&format!("id=\"{key}-slider\"")), "{key}");
        assert!(
            html.contains(&format!(
                "<label for=\"{key}-slider\">Driving frequency <math"
            )),
            "{key}"
        );
        assert!(
            html.contains(&format!("<code>?{key}=VALUE</code>")),
            "{key}"
        );
        assert!(html.contains(&format!("id=\"{key}-value\"")), "{key}");
    }
    assert!(html.contains("File's values"));
}

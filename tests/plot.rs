//! `response.svg`: structure, labels, the dashed envelope, the drawn curve read back through
//! the axis mapping, and determinism.

use harmonic::derive::Derivation;
use harmonic::emit::{
    frequency_response_svg, render_all, response_svg, EmitError, Templates,
    FREQUENCY_RESPONSE_ZETAS,
};
use harmonic::report::derive_source;

// ---------------------------------------------------------------- derivations

fn from_file(name: &str) -> Derivation {
    let path = format!("{}/derivations/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let source = std::fs::read_to_string(&path).expect("read derivation");
    derive_source(&path, &source).unwrap_or_else(|e| panic!("{e}"))
}

/// The spring-mass system of Example 1 with another drive and initial state.
fn spring_mass(title: &str, omega: &str, x0: &str, duration: f64, k: Option<&str>) -> Derivation {
    let k = match k {
        Some(v) => format!("value = \"{v}\", "),
        None => String::new(),
    };
    let source = format!(
        r#"
name = "variant"
title = "{title}"
duration = {duration}

[coordinate]
symbol = "x"
unit = "m"
motion = "translation"

[parameters]
k     = {{ {k}unit = "N/m", about = "spring stiffness" }}
m     = {{ value = "10",  unit = "kg",    about = "mass" }}
F0    = {{ value = "100", unit = "N",     about = "force amplitude" }}
omega = {{ value = "{omega}", unit = "rad/s", about = "driving frequency" }}

[initial]
position = "{x0}"
velocity = "0"

[balance]
inertia = "m"
terms = [
  {{ label = "spring", expr = "-k*x" }},
  {{ label = "applied force", expr = "F0*cos(omega*t)" }},
]
"#
    );
    derive_source("variant.toml", &source).unwrap_or_else(|e| panic!("{e}"))
}

/// omega = 9.3 near omega_n = 10, from rest: beats.
fn beats() -> Derivation {
    let d = spring_mass("Beats near resonance", "9.3", "0", 20.0, Some("1000"));
    assert!(d.beats.is_some() && d.growth.is_none());
    d
}

/// omega = omega_n = 10: resonance.
fn resonance() -> Derivation {
    let d = spring_mass("Resonance", "10", "0.1", 20.0, Some("1000"));
    assert!(d.growth.is_some() && d.beats.is_none());
    d
}

/// `(t, x)` on `n` equally spaced times, standing in for the integrator's samples.
fn samples(d: &Derivation, n: usize) -> Vec<(f64, f64)> {
    let times: Vec<f64> = (0..n)
        .map(|i| d.model.duration * i as f64 / (n - 1) as f64)
        .collect();
    harmonic::evaluate(d, &times)
        .expect("evaluate")
        .into_iter()
        .map(|(t, x, _)| (t, x))
        .collect()
}

fn render(d: &Derivation, s: Option<&[(f64, f64)]>) -> String {
    response_svg(d, s).unwrap_or_else(|e| panic!("{e}"))
}

// ---------------------------------------------------------------- reading the SVG back

/// One element: its tag, attributes, and (for `<text>`) its content.
struct Element {
    tag: String,
    attrs: Vec<(String, String)>,
    text: String,
}

impl Element {
    fn attr(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }
    fn num(&self, name: &str) -> f64 {
        self.attr(name)
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("<{}> has no numeric {name}", self.tag))
    }
    fn points(&self) -> Vec<(f64, f64)> {
        self.attr("points")
            .unwrap_or("")
            .split_whitespace()
            .map(|p| {
                let (x, y) = p.split_once(',').expect("x,y");
                (x.parse().expect("x"), y.parse().expect("y"))
            })
            .collect()
    }
}

/// The elements of the SVG in order (plotters writes one tag per line, text on its own line).
fn elements(svg: &str) -> Vec<Element> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(start) = rest.find('<') {
        rest = &rest[start + 1..];
        let end = rest.find('>').expect("unclosed tag");
        let inside = &rest[..end];
        rest = &rest[end + 1..];
        if inside.starts_with('/') {
            continue;
        }
        let (tag, mut a) = inside.split_once(' ').unwrap_or((inside, ""));
        let mut attrs = Vec::new();
        while let Some(eq) = a.find("=\"") {
            let key = a[..eq].trim().to_string();
            let after = &a[eq + 2..];
            let close = after.find('"').expect("unclosed attribute");
            attrs.push((key, after[..close].to_string()));
            a = &after[close + 1..];
        }
        let text = if tag == "text" {
            rest[..rest.find('<').unwrap_or(rest.len())]
                .trim()
                .to_string()
        } else {
            String::new()
        };
        out.push(Element {
            tag: tag.to_string(),
            attrs,
            text,
        });
    }
    out
}

fn of_tag<'a>(els: &'a [Element], tag: &str) -> Vec<&'a Element> {
    els.iter().filter(|e| e.tag == tag).collect()
}

/// A linear map fitted through (value, pixel) pairs: pixel = a + b value.
#[derive(Debug)]
struct Axis {
    a: f64,
    b: f64,
}

impl Axis {
    fn fit(ticks: &[(f64, f64)]) -> Axis {
        assert!(ticks.len() >= 3, "too few tick labels: {ticks:?}");
        let n = ticks.len() as f64;
        let mv = ticks.iter().map(|t| t.0).sum::<f64>() / n;
        let mp = ticks.iter().map(|t| t.1).sum::<f64>() / n;
        let sxy: f64 = ticks.iter().map(|t| (t.0 - mv) * (t.1 - mp)).sum();
        let sxx: f64 = ticks.iter().map(|t| (t.0 - mv).powi(2)).sum();
        let b = sxy / sxx;
        let axis = Axis { a: mp - b * mv, b };
        for &(v, p) in ticks {
            assert!(
                (axis.pixel(v) - p).abs() <= 1.0,
                "tick {v} at {p}: {axis:?}"
            );
        }
        axis
    }
    fn pixel(&self, v: f64) -> f64 {
        self.a + self.b * v
    }
    fn value(&self, p: f64) -> f64 {
        (p - self.a) / self.b
    }
}

/// The axes from the numeric tick labels: y labels are right-aligned (`end`), x labels
/// centred below the plot.
fn axes(els: &[Element]) -> (Axis, Axis) {
    let numeric = |anchor: &str| -> Vec<(f64, &Element)> {
        of_tag(els, "text")
            .into_iter()
            .filter(|e| e.attr("text-anchor") == Some(anchor) && e.attr("transform").is_none())
            .filter_map(|e| e.text.parse::<f64>().ok().map(|v| (v, e)))
            .collect()
    };
    let y: Vec<(f64, f64)> = numeric("end")
        .iter()
        .map(|(v, e)| (*v, e.num("y")))
        .collect();
    let x: Vec<(f64, f64)> = numeric("middle")
        .iter()
        .map(|(v, e)| (*v, e.num("x")))
        .collect();
    (Axis::fit(&x), Axis::fit(&y))
}

/// The closed-form curve: the polyline with the most vertices.
fn curve(els: &[Element]) -> Vec<(f64, f64)> {
    of_tag(els, "polyline")
        .iter()
        .map(|e| e.points())
        .max_by_key(|p| p.len())
        .expect("a polyline")
}

/// The dashed curves: runs of short polylines (at most 12 vertices) of one stroke colour, in
/// document order, each starting a dash gap (2 to 10 px) after the previous one ends. A solid
/// curve is one polyline; axes and tick marks are short but far apart.
fn dashed_runs(els: &[Element]) -> Vec<Vec<(f64, f64)>> {
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    let mut last: Option<(&str, (f64, f64))> = None;
    for e in of_tag(els, "polyline") {
        let pts = e.points();
        let stroke = e.attr("stroke").unwrap_or("");
        let (Some(&first), Some(&end)) = (pts.first(), pts.last()) else {
            continue;
        };
        let continues = pts.len() <= 12
            && last.is_some_and(|(c, p)| {
                let gap = (first.0 - p.0).hypot(first.1 - p.1);
                c == stroke && (2.0..=10.0).contains(&gap)
            });
        if !continues && !current.is_empty() {
            runs.push(std::mem::take(&mut current));
        }
        if pts.len() <= 12 {
            current.extend(&pts);
            last = Some((stroke, end));
        } else {
            last = None;
        }
    }
    if !current.is_empty() {
        runs.push(current);
    }
    // A run of one polyline is not dashed; long runs are the envelope (a legend glyph holds 3).
    runs.into_iter().filter(|r| r.len() >= 2 * 20).collect()
}

fn texts(els: &[Element]) -> Vec<&str> {
    of_tag(els, "text")
        .iter()
        .map(|e| e.text.as_str())
        .collect()
}

// ---------------------------------------------------------------- tests

#[test]
fn well_formed_with_title_axis_labels_and_legend() {
    for (d, y_label, legend, markers) in [
        (
            from_file("spring_mass"),
            "x (m)",
            "x(t), closed form",
            "numerical integration",
        ),
        (
            from_file("spring_pendulum"),
            "θ (rad)",
            "θ(t), closed form",
            "numerical integration (nonlinear equation)",
        ),
    ] {
        let svg = render(&d, Some(&samples(&d, 2001)));
        assert!(svg.starts_with("<svg"), "{}", &svg[..40]);
        assert!(svg.trim_end().ends_with("</svg>"));
        assert_eq!(svg.matches("<svg").count(), 1);
        assert!(svg.contains("xmlns=\"http://www.w3.org/2000/svg\""));
        let els = elements(&svg);
        let texts = texts(&els);
        for want in [d.model.title.as_str(), "t (s)", y_label, legend, markers] {
            assert!(texts.contains(&want), "no text {want:?} in {texts:?}");
        }
        // The y label is the rotated one.
        let rotated: Vec<&Element> = of_tag(&els, "text")
            .into_iter()
            .filter(|e| e.attr("transform").is_some())
            .collect();
        assert_eq!(rotated.len(), 1);
        assert_eq!(rotated[0].text, y_label);
        // No tick label reads "-0".
        assert!(!texts
            .iter()
            .any(|t| t.starts_with('-') && t.parse::<f64>() == Ok(0.0)));
    }
}

#[test]
fn title_is_escaped() {
    let d = spring_mass("Mass & spring <test>", "8.16", "0.01", 10.0, Some("1000"));
    let svg = render(&d, None);
    assert!(svg.contains("Mass &amp; spring &lt;test&gt;"));
    assert!(!svg.contains("<test>"));
}

#[test]
fn dashed_envelope_exactly_for_beats_and_resonance() {
    for (d, label) in [
        (beats(), "± beat envelope"),
        (resonance(), "± resonance envelope"),
    ] {
        let els = elements(&render(&d, None));
        // One run for + envelope, one for − envelope.
        assert_eq!(dashed_runs(&els).len(), 2, "{}", d.model.title);
        assert!(texts(&els).contains(&label), "{:?}", texts(&els));
    }
    for d in [from_file("spring_mass"), from_file("spring_pendulum")] {
        assert!(d.beats.is_none() && d.growth.is_none());
        let els = elements(&render(&d, Some(&samples(&d, 2001))));
        assert!(dashed_runs(&els).is_empty(), "{}", d.model.title);
        assert!(!texts(&els).iter().any(|t| t.contains("envelope")));
    }
}

/// Reads the curve's vertices back through the axis mapping of the tick labels and compares
/// them with values computed independently (PHYSICS.md §5, §6).
#[test]
fn the_curve_reproduces_the_response() {
    let exact_spring_mass = |t: f64| {
        (10.0 * t).sin() / 1000.0 - 151029.0 / 522100.0 * (10.0 * t).cos()
            + 3125.0 / 10442.0 * (204.0 * t / 25.0).cos()
    };
    let checks: [(Derivation, Vec<(f64, f64)>); 2] = [
        (
            from_file("spring_pendulum"),
            vec![
                (0.0, 0.175),
                (0.5, -0.3741197),
                (1.0, -0.1502468),
                (2.0, -0.4695100),
            ],
        ),
        (
            from_file("spring_mass"),
            [0.0, 1.25, 2.5, 5.0, 7.5, 10.0]
                .iter()
                .map(|&t| (t, exact_spring_mass(t)))
                .collect(),
        ),
    ];
    for (d, expected) in checks {
        let els = elements(&render(&d, None));
        let (tx, ty) = axes(&els);
        let pts = curve(&els);
        assert_eq!(pts.len(), 2000, "the dense grid");
        let duration = d.model.duration;
        assert!(tx.b > 0.0 && ty.b < 0.0, "t grows rightwards, x upwards");
        assert!((tx.value(pts[0].0) - 0.0).abs() <= 1.0 / tx.b);
        assert!((tx.value(pts[pts.len() - 1].0) - duration).abs() <= 1.0 / tx.b);
        let tol = 1.5 / ty.b.abs();
        for (t, x) in expected {
            let i = (t / duration * (pts.len() - 1) as f64).round() as usize;
            let (px, py) = pts[i];
            assert!(
                (tx.value(px) - t).abs() <= 1.0 / tx.b,
                "t = {t}: pixel {px}"
            );
            let got = ty.value(py);
            assert!(
                (got - x).abs() <= tol,
                "{}: x({t}) drawn as {got}, expected {x} (± {tol})",
                d.model.title
            );
        }
        // The whole curve lies inside the axis range shown by the tick labels' mapping, and
        // the plot shows its peak.
        let values: Vec<f64> = pts.iter().map(|p| ty.value(p.1)).collect();
        let peak = samples(&d, 2000)
            .iter()
            .map(|s| s.1.abs())
            .fold(0.0, f64::max);
        let drawn_peak = values.iter().map(|v| v.abs()).fold(0.0, f64::max);
        assert!(
            (drawn_peak - peak).abs() <= tol,
            "peak {peak} drawn as {drawn_peak}"
        );
    }
}

#[test]
fn the_envelope_reaches_its_amplitude() {
    // Beats: ± 2 f0 / (omega_n^2 - omega^2) = ± 20 / 13.51.
    // Resonance: ± f0 / (2 omega_n) t = ± t/2, so ± 10 at t = 20.
    for (d, amplitude) in [(beats(), 20.0 / (100.0 - 86.49)), (resonance(), 10.0)] {
        let els = elements(&render(&d, None));
        let (_, ty) = axes(&els);
        let dashed: Vec<(f64, f64)> = dashed_runs(&els).into_iter().flatten().collect();
        let top = dashed
            .iter()
            .map(|p| ty.value(p.1))
            .fold(f64::MIN, f64::max);
        let bottom = dashed
            .iter()
            .map(|p| ty.value(p.1))
            .fold(f64::MAX, f64::min);
        let tol = 2.0 / ty.b.abs();
        assert!(
            (top - amplitude).abs() <= tol,
            "{}: top {top} vs {amplitude}",
            d.model.title
        );
        assert!(
            (bottom + amplitude).abs() <= tol,
            "{}: bottom {bottom}",
            d.model.title
        );
    }
}

#[test]
fn samples_become_about_a_hundred_markers() {
    let d = from_file("spring_mass");
    let none = elements(&render(&d, None));
    assert_eq!(of_tag(&none, "circle").len(), 0);
    assert!(!texts(&none).iter().any(|t| t.contains("numerical")));

    let many = elements(&render(&d, Some(&samples(&d, 2001))));
    // 100 markers and the legend's.
    assert_eq!(of_tag(&many, "circle").len(), 101);

    let few = elements(&render(&d, Some(&samples(&d, 11))));
    assert_eq!(of_tag(&few, "circle").len(), 12);

    // The markers sit on the curve (they are the closed form here).
    let (tx, ty) = axes(&many);
    let exact = samples(&d, 2001);
    for c in of_tag(&many, "circle").iter().skip(1) {
        let (t, x) = (tx.value(c.num("cx")), ty.value(c.num("cy")));
        let nearest = exact
            .iter()
            .min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs()))
            .expect("samples");
        assert!(
            (nearest.1 - x).abs() <= 0.05,
            "marker ({t}, {x}) vs {nearest:?}"
        );
    }
}

#[test]
fn byte_identical_on_two_renders() {
    for d in [
        from_file("spring_mass"),
        from_file("spring_pendulum"),
        beats(),
        resonance(),
    ] {
        let s = samples(&d, 2001);
        let a = render(&d, Some(&s));
        let b = render(&d, Some(&s));
        assert_eq!(a, b, "{}", d.model.title);
        let d2 = d.clone();
        assert_eq!(render(&d2, None), render(&d, None));
    }
}

#[test]
fn symbolic_parameters_give_a_picture_that_says_so() {
    let d = spring_mass("Symbolic stiffness", "8.16", "0.01", 10.0, None);
    assert!(d.numeric.is_none());
    let svg = render(&d, None);
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    let els = elements(&svg);
    let texts = texts(&els);
    assert!(texts.contains(&"Symbolic stiffness"));
    assert!(
        texts
            .iter()
            .any(|t| t.starts_with("Nothing to plot") && t.contains('k')),
        "{texts:?}"
    );
    assert!(of_tag(&els, "polyline").is_empty());
    assert_eq!(svg, render(&d, None));
}

#[test]
fn a_bad_duration_is_an_error_not_a_panic() {
    for duration in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let mut d = from_file("spring_mass");
        d.model.duration = duration;
        match response_svg(&d, None) {
            Err(EmitError::Plot(m)) => assert!(m.contains("duration"), "{m}"),
            other => panic!("duration {duration}: {:?}", other.map(|s| s.len())),
        }
    }
}

#[test]
fn non_finite_samples_are_skipped() {
    let d = from_file("spring_mass");
    let mut s = samples(&d, 50);
    s[3].1 = f64::NAN;
    s[4].0 = f64::INFINITY;
    let els = elements(&render(&d, Some(&s)));
    assert_eq!(of_tag(&els, "circle").len(), 48 + 1);
}

// ---------------------------------------------------------------- damping

const DAMPED: [&str; 6] = [
    "damped_light",
    "damped_critical",
    "damped_over",
    "damped_resonance",
    "damped_pendulum",
    "damped_pendulum_energy",
];

fn value(e: &harmonic::Expr) -> f64 {
    e.eval_f64(&Default::default()).expect("a number")
}

/// The damping ratio, the natural frequency and the forcing amplitude per unit inertia of a
/// damped derivation with one forcing term.
fn damped_numbers(d: &Derivation) -> (f64, f64, f64) {
    let zeta = value(
        d.damping
            .as_ref()
            .and_then(|z| z.zeta_value.as_ref())
            .expect("zeta"),
    );
    let wn = value(d.standard.omega_n_value.as_ref().expect("omega_n"));
    let values = d.model.values();
    let f0 = value(&d.standard.amplitudes[0].rhs.subs(&values));
    (zeta, wn, f0)
}

#[test]
fn damped_response_shows_the_steady_state_dashed() {
    let d = from_file("damped_light");
    let els = elements(&render(&d, Some(&samples(&d, 2001))));
    assert!(texts(&els).contains(&"steady state"), "{:?}", texts(&els));
    let runs = dashed_runs(&els);
    assert_eq!(runs.len(), 1, "one dashed curve: the steady state");
    // It is the particular solution, read back through the axes.
    let (tx, ty) = axes(&els);
    let particular = &d.numeric.as_ref().expect("numeric").particular;
    let t = harmonic::Symbol::new("t");
    let tol = 1.5 / ty.b.abs();
    for &(px, py) in runs[0].iter().step_by(7) {
        let tv = tx.value(px);
        let x = particular
            .eval(&|s: &harmonic::Symbol| (s == &t).then_some(tv))
            .expect("value");
        // The dash ends are interpolated: compare within the slope over a pixel.
        let slope = 0.3 * 8.16 / tx.b;
        assert!(
            (ty.value(py) - x).abs() <= tol + slope,
            "steady state at t = {tv}: drawn {} vs {x}",
            ty.value(py)
        );
    }
    // No envelope and no steady state for an undamped system.
    let undamped = elements(&render(&from_file("spring_mass"), None));
    assert!(!texts(&undamped).contains(&"steady state"));
}

/// The elements of one panel of `frequency_response.svg`: the magnification above y = 500 px,
/// the phase below.
fn panel(els: &[Element], upper: bool) -> Vec<&Element> {
    let y_of = |e: &Element| match e.tag.as_str() {
        "text" => e.attr("y").and_then(|v| v.parse::<f64>().ok()),
        "circle" => e.attr("cy").and_then(|v| v.parse::<f64>().ok()),
        "polyline" => e.points().first().map(|p| p.1),
        _ => None,
    };
    els.iter()
        .filter(|e| y_of(e).is_some_and(|y| (y < 500.0) == upper))
        .collect()
}

/// The axes of one panel from its tick labels.
fn panel_axes(els: &[&Element]) -> (Axis, Axis) {
    let numeric = |anchor: &str| -> Vec<(f64, &Element)> {
        els.iter()
            .filter(|e| e.tag == "text")
            .filter(|e| e.attr("text-anchor") == Some(anchor) && e.attr("transform").is_none())
            .filter_map(|e| e.text.parse::<f64>().ok().map(|v| (v, *e)))
            .collect()
    };
    let y: Vec<(f64, f64)> = numeric("end")
        .iter()
        .map(|(v, e)| (*v, e.num("y")))
        .collect();
    let x: Vec<(f64, f64)> = numeric("middle")
        .iter()
        .map(|(v, e)| (*v, e.num("x")))
        .collect();
    (Axis::fit(&x), Axis::fit(&y))
}

/// The polylines of one stroke colour and width.
fn strokes<'a>(els: &[&'a Element], color: &str, width: &str) -> Vec<&'a Element> {
    els.iter()
        .copied()
        .filter(|e| {
            e.tag == "polyline"
                && e.attr("stroke") == Some(color)
                && e.attr("stroke-width") == Some(width)
                && e.points().len() > 20
        })
        .collect()
}

/// The system's own curve is red and 3 px wide.
const SYSTEM: (&str, &str) = ("#D62728", "3");

#[test]
fn frequency_response_is_well_formed_with_labels_and_legend() {
    for name in DAMPED {
        let d = from_file(name);
        let svg = frequency_response_svg(&d).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert_eq!(
            svg,
            frequency_response_svg(&d).expect("again"),
            "{name}: deterministic"
        );
        let els = elements(&svg);
        let texts = texts(&els);
        let title = format!("{}: frequency response", d.model.title);
        for want in [
            title.as_str(),
            "magnification X ωₙ²/f",
            "lag φ − ψ (°)",
            "driving frequency",
        ] {
            assert!(texts.contains(&want), "{name}: no {want:?} in {texts:?}");
        }
        assert_eq!(
            texts.iter().filter(|t| **t == "r = ω/ωₙ").count(),
            2,
            "{name}: the r axis of both panels"
        );
        // The system's damping ratio, and the standard ones that differ from it.
        let (zeta, _, _) = damped_numbers(&d);
        let own = texts
            .iter()
            .find(|t| t.ends_with("(this system)"))
            .unwrap_or_else(|| panic!("{name}: no curve of the system in {texts:?}"));
        let shown: f64 = own
            .trim_start_matches("ζ = ")
            .trim_end_matches(" (this system)")
            .parse()
            .expect("a number");
        assert!((shown - zeta).abs() <= 5e-4 * zeta, "{name}: {own}");
        let mut curves = 1;
        for z in FREQUENCY_RESPONSE_ZETAS {
            let label = format!("ζ = {z}");
            let same = (z - zeta).abs() <= 1e-12;
            assert_eq!(texts.contains(&label.as_str()), !same, "{name}: {label}");
            curves += usize::from(!same);
        }
        for upper in [true, false] {
            let p = panel(&els, upper);
            let lines: Vec<&Element> = p
                .iter()
                .copied()
                .filter(|e| e.tag == "polyline" && e.points().len() > 100)
                .collect();
            assert!(
                lines.len() >= curves,
                "{name}: {} curves in a panel, expected {curves}",
                lines.len()
            );
        }
    }
}

/// The curves read back through the axes of their panel agree with
/// 1/sqrt((1 - r^2)^2 + (2 zeta r)^2) and atan2(2 zeta r, 1 - r^2), and the marked driving
/// frequency sits at r = omega/omega_n and at the derivation's steady amplitude, X omega_n^2
/// / f0.
#[test]
fn frequency_response_curves_and_operating_point() {
    for name in DAMPED {
        let d = from_file(name);
        let (zeta, wn, f0) = damped_numbers(&d);
        let els = elements(&frequency_response_svg(&d).expect("renders"));
        for upper in [true, false] {
            let p = panel(&els, upper);
            let (tx, ty) = panel_axes(&p);
            let f = |r: f64| {
                let (m, phase) = frequency_response(r, zeta);
                if upper {
                    m
                } else {
                    phase
                }
            };
            let own = strokes(&p, SYSTEM.0, SYSTEM.1);
            assert!(!own.is_empty(), "{name}: the system's curve");
            let mut checked = 0;
            for &(px, py) in own
                .iter()
                .flat_map(|e| e.points())
                .collect::<Vec<_>>()
                .iter()
            {
                let r = tx.value(px);
                let half = 0.5 / tx.b;
                let slope = (ty.pixel(f(r + half)) - ty.pixel(f(r - half))).abs();
                assert!(
                    (ty.pixel(f(r)) - py).abs() <= 1.5 + slope,
                    "{name}: at r = {r} drawn {} vs {}",
                    ty.value(py),
                    f(r)
                );
                checked += 1;
            }
            assert!(checked > 1000, "{name}: {checked} points");
            // The marker.
            // (The legend's glyph is the smaller circle.)
            let marks: Vec<&&Element> = p
                .iter()
                .filter(|e| e.tag == "circle" && e.attr("r") == Some("6"))
                .collect();
            assert_eq!(marks.len(), 1, "{name}: one driving frequency");
            let steady = &d.steady[0];
            let r = value(&steady.frequency) / wn;
            let expected = if upper {
                // Independent of the plot's formula: the derivation's exact amplitude.
                value(&steady.amplitude) * wn * wn / f0
            } else {
                f(r)
            };
            let (cx, cy) = (marks[0].num("cx"), marks[0].num("cy"));
            assert!((tx.value(cx) - r).abs() <= 1.0 / tx.b, "{name}: r = {r}");
            assert!(
                (ty.value(cy) - expected).abs() <= 1.5 / ty.b.abs(),
                "{name}: marker at {} vs {expected}",
                ty.value(cy)
            );
        }
    }
}

/// The magnification of the textbook is the derivation's exact steady amplitude, to rounding:
/// X = (f0 / omega_n^2) / sqrt((1 - r^2)^2 + (2 zeta r)^2), and the phase is atan2(Bs, As).
#[test]
fn magnification_agrees_with_the_derivation() {
    for name in DAMPED {
        let d = from_file(name);
        let (zeta, wn, f0) = damped_numbers(&d);
        let steady = &d.steady[0];
        let r = value(&steady.frequency) / wn;
        let (m, phase) = frequency_response(r, zeta);
        let x = value(&steady.amplitude);
        assert!(
            (f0 / (wn * wn) * m - x).abs() <= 1e-12 * x,
            "{name}: {} vs {x}",
            f0 / (wn * wn) * m
        );
        // A cosine force: the phase of X cos(omega t - phi) is the lag behind the force.
        assert!(
            (phase.to_radians() - steady.phase).abs() <= 1e-12,
            "{name}: {phase} deg vs {} rad",
            steady.phase
        );
    }
}

/// The textbook's magnification factor `1/sqrt((1 - r^2)^2 + (2 zeta r)^2)` and phase
/// `atan2(2 zeta r, 1 - r^2)` in degrees, for a drive of constant amplitude (Inman §2.2):
/// the independent reference for the curves, which the engine sweeps from its own solution.
fn frequency_response(r: f64, zeta: f64) -> (f64, f64) {
    let detuning = (1.0 - r) * (1.0 + r);
    let damping = 2.0 * zeta * r;
    (
        1.0 / detuning.hypot(damping),
        damping.atan2(detuning).to_degrees(),
    )
}

#[test]
fn frequency_response_only_for_damped_systems() {
    let templates = Templates::new().expect("templates");
    for (name, damped) in [
        ("spring_mass", false),
        ("spring_pendulum", false),
        ("damped_light", true),
        ("damped_pendulum", true),
    ] {
        let d = from_file(name);
        let files = render_all(&d, &templates).unwrap_or_else(|e| panic!("{name}: {e}"));
        let has = files.iter().any(|(n, _)| n == "frequency_response.svg");
        assert_eq!(has, damped, "{name}");
        if !damped {
            match frequency_response_svg(&d) {
                Err(EmitError::Plot(m)) => assert!(m.contains("damped"), "{m}"),
                other => panic!("{name}: {:?}", other.map(|s| s.len())),
            }
        }
    }
}

/// Readable at any scale (issue #19): an amplitude of about 4e-4 m (k = 250000 N/m, so the
/// static deflection F0/k is 4e-4 m) still gets at least three distinct y tick labels, each a
/// plain number that reads back to where it is drawn, and the curve's extremes lie within
/// the labelled range.
#[test]
fn small_amplitudes_get_distinct_readable_tick_labels() {
    let d = spring_mass("Small amplitude", "8.16", "0.0004", 10.0, Some("250000"));
    let svg = render(&d, None);
    let els = elements(&svg);
    let labels: Vec<&str> = of_tag(&els, "text")
        .into_iter()
        .filter(|e| e.attr("text-anchor") == Some("end") && e.attr("transform").is_none())
        .map(|e| e.text.as_str())
        .collect();
    let mut distinct = labels.clone();
    distinct.sort();
    distinct.dedup();
    assert!(distinct.len() >= 3, "{labels:?}");
    assert_eq!(distinct.len(), labels.len(), "repeated labels: {labels:?}");
    for l in &labels {
        let v: f64 = l
            .parse()
            .unwrap_or_else(|_| panic!("{l:?} is not a number"));
        assert!(v.abs() < 1e-2, "{l:?} is not at the scale of the motion");
        assert!(l.len() <= 8, "{l:?} is too long to read");
    }
    let (_, y) = axes(&els);
    let values: Vec<f64> = curve(&els).iter().map(|p| y.value(p.1)).collect();
    let peak = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(peak > 1e-4 && peak < 1e-3, "peak {peak}");
}

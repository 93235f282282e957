//! `harmonic variants` (issue 21): determinism by seed, distinct variants on the ranges and
//! steps, every answer against an independent route (the textbook formulas of PHYSICS.md,
//! `harmonic eval` of the variant written out as its own derivation file, and a plain RK4
//! integration that shares nothing with the engine), the Moodle quiz read back with an XML
//! parser, and the two LaTeX documents compiled, the student sheet without the answers.

use quick_xml::events::Event;
use quick_xml::Reader;
use serde_json::Value;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");
const SPRING_MASS: &str = "examples/variants/spring_mass.toml";
const PENDULUM: &str = "examples/variants/spring_pendulum.toml";

fn harmonic(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_harmonic"))
        .args(args)
        .current_dir(ROOT)
        .output()
        .expect("run harmonic")
}

/// Runs `harmonic variants FILE --count N --seed S --out DIR` and returns the folder written.
fn variants(file: &str, count: usize, seed: u64, out: &Path) -> PathBuf {
    let o = harmonic(&[
        "variants",
        file,
        "--count",
        &count.to_string(),
        "--seed",
        &seed.to_string(),
        "--out",
        out.to_str().expect("utf-8"),
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{file}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(stdout.lines().count(), 1, "a one-line summary: {stdout}");
    assert!(
        stdout.contains(&format!("{count} variants written")),
        "{stdout}"
    );
    let name = Path::new(file).file_stem().unwrap().to_string_lossy();
    out.join(name.as_ref()).join("variants")
}

fn json(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("variants.json")).unwrap()).unwrap()
}

/// An exact value of variants.json (`"25/2"`, `"4*pi"`) as a number, by its own route.
fn exact(v: &Value) -> f64 {
    let s = v["exact"].as_str().expect("exact");
    let f = if let Some(n) = s.strip_suffix("*pi") {
        n.parse::<f64>().unwrap() * std::f64::consts::PI
    } else if s == "pi" {
        std::f64::consts::PI
    } else if let Some((n, d)) = s.split_once('/') {
        n.parse::<f64>().unwrap() / d.parse::<f64>().unwrap()
    } else {
        s.parse::<f64>().unwrap()
    };
    let value = v["value"].as_f64().unwrap();
    assert!((f - value).abs() <= 1e-15 * value.abs(), "{s} vs {value}");
    f
}

fn close(a: f64, b: f64, rel: f64, what: &str) {
    assert!(
        (a - b).abs() <= rel * b.abs().max(1e-300),
        "{what}: {a} vs {b} (relative {:e})",
        (a - b).abs() / b.abs()
    );
}

fn param(v: &Value, name: &str) -> f64 {
    exact(&v["parameters"][name])
}

/// The variant's own derivation file: the example with every varied value replaced by the
/// variant's exact value and the `vary` and `[exercise]` removed.
fn variant_file(source: &str, v: &Value) -> String {
    let mut out = String::new();
    let mut in_exercise = false;
    for line in source.lines() {
        if line.starts_with('[') {
            in_exercise = line.trim() == "[exercise]";
        }
        if in_exercise {
            continue;
        }
        let name = line.split('=').next().unwrap_or("").trim();
        if let (Some(at), Some(p)) = (line.find(", vary ="), v["parameters"].get(name)) {
            let head = &line[..at];
            let start = head.find("value = \"").unwrap() + "value = \"".len();
            let end = start + head[start..].find('"').unwrap();
            out.push_str(&format!(
                "{}{}{} }}\n",
                &head[..start],
                p["exact"].as_str().unwrap(),
                &head[end..]
            ));
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

/// `harmonic eval FILE --at t` of a derivation file's text: `(x, x')`.
fn eval_at(text: &str, t: f64) -> (f64, f64) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("variant.toml");
    std::fs::write(&path, text).unwrap();
    let o = harmonic(&["eval", path.to_str().unwrap(), "--at", &t.to_string()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let line = String::from_utf8_lossy(&o.stdout).into_owned();
    let cols: Vec<f64> = line
        .split_whitespace()
        .map(|c| c.parse().unwrap())
        .collect();
    (cols[1], cols[2])
}

/// Plain RK4 of `q'' = (f(t) - c q) / a` from `(q0, v0)` with step `dt` up to `t_end`:
/// the value at each step.
fn rk4(a: f64, c: f64, f: impl Fn(f64) -> f64, q0: f64, v0: f64, dt: f64, t_end: f64) -> Vec<f64> {
    let acc = |t: f64, q: f64| (f(t) - c * q) / a;
    let (mut q, mut v) = (q0, v0);
    let steps = (t_end / dt).round() as usize;
    let mut out = vec![q];
    for i in 0..steps {
        let t = i as f64 * dt;
        let (k1q, k1v) = (v, acc(t, q));
        let (k2q, k2v) = (v + 0.5 * dt * k1v, acc(t + 0.5 * dt, q + 0.5 * dt * k1q));
        let (k3q, k3v) = (v + 0.5 * dt * k2v, acc(t + 0.5 * dt, q + 0.5 * dt * k2q));
        let (k4q, k4v) = (v + dt * k3v, acc(t + dt, q + dt * k3q));
        q += dt / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
        v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        out.push(q);
    }
    out
}

/// The largest |q| of samples, refined by the parabola through the largest and its
/// neighbours.
fn sampled_peak(q: &[f64]) -> f64 {
    let (i, _) = q
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
        .unwrap();
    if i == 0 || i + 1 == q.len() {
        return q[i].abs();
    }
    let (y0, y1, y2) = (q[i - 1].abs(), q[i].abs(), q[i + 1].abs());
    let denom = y0 - 2.0 * y1 + y2;
    if denom == 0.0 {
        return y1;
    }
    y1 - (y0 - y2).powi(2) / (8.0 * denom)
}

#[test]
fn same_seed_same_bytes_and_another_seed_other_variants() {
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    let c = tempfile::tempdir().unwrap();
    let da = variants(SPRING_MASS, 25, 11, a.path());
    let db = variants(SPRING_MASS, 25, 11, b.path());
    let dc = variants(SPRING_MASS, 25, 12, c.path());
    for f in ["variants.json", "problems.tex", "answers.tex", "quiz.xml"] {
        let x = std::fs::read(da.join(f)).unwrap();
        let y = std::fs::read(db.join(f)).unwrap();
        assert!(!x.is_empty(), "{f} is empty");
        assert!(x == y, "{f} differs between two runs with the same seed");
    }
    let sets = |d: &Path| -> Vec<String> {
        json(d)["variants"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v["parameters"].to_string())
            .collect()
    };
    assert_ne!(sets(&da), sets(&dc), "another seed gives other variants");
    assert_eq!(json(&da)["seed"], 11);
}

/// The library gives the same variants on one thread as on several: the accepted sets are the
/// first sensible ones in the seeded order, whichever thread derived them.
#[test]
fn threads_do_not_change_the_result() {
    let source = std::fs::read_to_string(Path::new(ROOT).join(SPRING_MASS)).unwrap();
    let run = |threads| {
        let options = harmonic::variants::Options {
            count: 12,
            seed: 5,
            threads,
        };
        harmonic::variants::generate(SPRING_MASS, &source, &options, &|_, _| {}).unwrap()
    };
    let one = run(1);
    let three = run(3);
    assert_eq!(one, three);
    assert_eq!(one.variants.len(), 12);
}

#[test]
fn variants_are_distinct_on_the_ranges_and_steps_and_away_from_resonance() {
    let out = tempfile::tempdir().unwrap();
    let dir = variants(SPRING_MASS, 60, 3, out.path());
    let doc = json(&dir);
    let list = doc["variants"].as_array().unwrap();
    assert_eq!(list.len(), 60);
    let mut seen = BTreeSet::new();
    for (i, v) in list.iter().enumerate() {
        assert_eq!(v["id"], i + 1);
        let (k, m, w, f0) = (
            param(v, "k"),
            param(v, "m"),
            param(v, "omega"),
            param(v, "F0"),
        );
        // k = { min = "500", max = "2000", step = "100" }
        assert!(
            (500.0..=2000.0).contains(&k) && (k - 500.0) % 100.0 == 0.0,
            "k = {k}"
        );
        // m = ["5", "8", "10", "12.5"]
        assert!([5.0, 8.0, 10.0, 12.5].contains(&m), "m = {m}");
        // omega = { min = "4", max = "16", step = "0.5" }
        assert!(
            (4.0..=16.0).contains(&w) && (w * 2.0).fract() == 0.0,
            "omega = {w}"
        );
        assert_eq!(f0, 100.0, "F0 does not vary");
        // min_distance_from_resonance = "10%"
        let wn = (k / m).sqrt();
        assert!((w / wn - 1.0).abs() >= 0.1, "omega/omega_n = {}", w / wn);
        assert!(
            seen.insert((k.to_bits(), m.to_bits(), w.to_bits())),
            "variant {} repeats",
            i + 1
        );
    }
}

/// Every answer against the textbook, `harmonic eval` of the variant as its own file, and RK4.
#[test]
fn answers_match_independent_routes() {
    let out = tempfile::tempdir().unwrap();
    let dir = variants(SPRING_MASS, 12, 2024, out.path());
    let source = std::fs::read_to_string(Path::new(ROOT).join(SPRING_MASS)).unwrap();
    let doc = json(&dir);
    let names: Vec<&str> = doc["asked"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        ["natural_frequency", "amplitude", "position_at(0.5)", "peak"]
    );
    for v in doc["variants"].as_array().unwrap() {
        let (k, m, w, f0) = (
            param(v, "k"),
            param(v, "m"),
            param(v, "omega"),
            param(v, "F0"),
        );
        let (x0, v0) = (
            exact(&v["initial"]["position"]),
            exact(&v["initial"]["velocity"]),
        );
        let ans = &v["answers"];
        let get = |n: &str| ans[n].as_f64().unwrap();
        // PHYSICS.md §1: omega_n = sqrt(k/m), X = f0/(omega_n^2 - omega^2), f0 = F0/m.
        let wn = (k / m).sqrt();
        close(get("natural_frequency"), wn, 1e-14, "omega_n");
        close(
            get("amplitude"),
            (f0 / m / (wn * wn - w * w)).abs(),
            1e-12,
            "X",
        );
        // Eq. (12) at t = 0.5 s.
        let t = 0.5;
        let x12 = v0 / wn * (wn * t).sin()
            + (x0 - f0 / m / (wn * wn - w * w)) * (wn * t).cos()
            + f0 / m / (wn * wn - w * w) * (w * t).cos();
        close(get("position_at(0.5)"), x12, 1e-10, "x(0.5) by (12)");
        // `harmonic eval` of the variant's own file.
        let text = variant_file(&source, v);
        let (x_eval, _) = eval_at(&text, t);
        close(get("position_at(0.5)"), x_eval, 1e-12, "x(0.5) by eval");
        // RK4 with nothing from the engine: position at 0.5 s and the peak over 10 s.
        let dt = 1e-4;
        let q = rk4(m, k, |t| f0 * (w * t).cos(), x0, v0, dt, 10.0);
        let scale = get("peak");
        let at_half = q[(t / dt).round() as usize];
        assert!(
            (get("position_at(0.5)") - at_half).abs() <= 1e-8 * scale,
            "x(0.5) by RK4: {} vs {at_half}",
            get("position_at(0.5)")
        );
        close(get("peak"), sampled_peak(&q), 1e-6, "peak by RK4");
        // The verification's error is carried per variant.
        let check = &v["verification"];
        assert_eq!(check["passed"], true);
        assert!(
            check["linear_max_error"].as_f64().unwrap() <= check["tolerance"].as_f64().unwrap()
        );
    }
}

/// The pendulum (small angles; `a = l/2` follows each variant's `l`): the natural frequency
/// of PHYSICS.md §6 and the position by `eval` of the variant's own file.
#[test]
fn pendulum_answers_match_the_formula_and_eval() {
    let out = tempfile::tempdir().unwrap();
    let dir = variants(PENDULUM, 6, 7, out.path());
    let source = std::fs::read_to_string(Path::new(ROOT).join(PENDULUM)).unwrap();
    for v in json(&dir)["variants"].as_array().unwrap() {
        let (m, l, a, k, g) = (
            param(v, "m"),
            param(v, "l"),
            param(v, "a"),
            param(v, "k"),
            param(v, "g"),
        );
        assert_eq!(a, l / 2.0, "a = l/2 follows l");
        let wn = ((m * g * l + k * a * a) / (m * l * l)).sqrt();
        close(
            v["answers"]["natural_frequency"].as_f64().unwrap(),
            wn,
            1e-14,
            "omega_n",
        );
        let (theta, _) = eval_at(&variant_file(&source, v), 1.0);
        close(
            v["answers"]["position_at(1)"].as_f64().unwrap(),
            theta,
            1e-12,
            "theta(1)",
        );
    }
}

/// Text and attributes of the quiz, read with an XML parser: per question its type and, for a
/// numerical one, the answer, the tolerance and the question text.
/// One question of the quiz: its type, and for a numerical one (answer, tolerance, text).
type Question = (String, Option<(f64, f64, String)>);

fn read_quiz(xml: &str) -> Vec<Question> {
    let mut reader = Reader::from_str(xml);
    let mut out = Vec::new();
    let mut path: Vec<String> = Vec::new();
    let mut kind = String::new();
    let (mut answer, mut tolerance, mut text) = (None, None, String::new());
    loop {
        match reader.read_event().expect("well-formed XML") {
            Event::Start(e) => {
                let name = e.name().as_ref().to_string();
                if name == "question" {
                    kind = e
                        .try_get_attribute("type")
                        .unwrap()
                        .map(|a| a.value.to_string())
                        .unwrap_or_default();
                    (answer, tolerance, text) = (None, None, String::new());
                }
                path.push(name);
            }
            Event::End(e) => {
                let name = e.name().as_ref().to_string();
                assert_eq!(path.pop().as_deref(), Some(name.as_str()));
                if name == "question" {
                    let numbers = match (answer, tolerance) {
                        (Some(a), Some(t)) => Some((a, t, text.clone())),
                        _ => None,
                    };
                    out.push((kind.clone(), numbers));
                }
            }
            Event::Text(t) => {
                let s = t
                    .xml_content(quick_xml::XmlVersion::Explicit1_0)
                    .into_owned();
                match path
                    .iter()
                    .rev()
                    .take(2)
                    .map(String::as_str)
                    .collect::<Vec<_>>()[..]
                {
                    ["text", "answer"] => answer = Some(s.trim().parse::<f64>().unwrap()),
                    ["tolerance", "answer"] => tolerance = Some(s.trim().parse::<f64>().unwrap()),
                    _ => {}
                }
            }
            Event::CData(t)
                if path.iter().rev().nth(1).map(String::as_str) == Some("questiontext") =>
            {
                text.push_str(&t.into_inner());
            }
            Event::Eof => break,
            _ => {}
        }
    }
    assert!(path.is_empty());
    out
}

#[test]
fn quiz_has_one_numerical_question_per_answer_with_the_json_values() {
    let out = tempfile::tempdir().unwrap();
    let dir = variants(SPRING_MASS, 10, 9, out.path());
    let doc = json(&dir);
    let xml = std::fs::read_to_string(dir.join("quiz.xml")).unwrap();
    assert!(xml.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>"));
    let questions = read_quiz(&xml);
    let numerical: Vec<_> = questions
        .iter()
        .filter(|(k, _)| k == "numerical")
        .map(|(_, n)| n.clone().expect("an answer and a tolerance"))
        .collect();
    let asked = doc["asked"].as_array().unwrap();
    let list = doc["variants"].as_array().unwrap();
    assert_eq!(numerical.len(), list.len() * asked.len());
    assert_eq!(
        questions.iter().filter(|(k, _)| k == "category").count(),
        list.len()
    );
    let mut i = 0;
    for v in list {
        for a in asked {
            let (answer, tolerance, text) = &numerical[i];
            i += 1;
            let expected = v["answers"][a["name"].as_str().unwrap()].as_f64().unwrap();
            assert_eq!(
                answer.to_bits(),
                expected.to_bits(),
                "answer of question {i}"
            );
            // tolerance = "1%", absolute in the quiz
            close(*tolerance, 0.01 * expected.abs(), 1e-12, "tolerance");
            let unit = a["unit"].as_str().unwrap();
            assert!(
                text.contains(&format!("Give the number in {unit}.")),
                "the unit is in the question text: {text}"
            );
            assert!(text.contains(&format!("variant {}", v["id"])), "{text}");
        }
    }
}

fn pdflatex_available() -> bool {
    Command::new("pdflatex")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
}

fn compile(dir: &Path, name: &str) {
    let out = Command::new("pdflatex")
        .args(["-interaction=nonstopmode", "-halt-on-error", name])
        .current_dir(dir)
        .output()
        .expect("pdflatex runs");
    let log = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "pdflatex failed on {name}:\n{log}");
    assert!(
        !log.contains("Overfull \\hbox"),
        "{name} overflows the margin:\n{log}"
    );
}

/// Six significant digits, as the answer key prints them.
fn six_digits(v: f64) -> String {
    let sci = format!("{v:.5e}");
    let (mantissa, exp) = sci.split_once('e').unwrap();
    let exp: i32 = exp.parse().unwrap();
    let trim = |s: String| {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    };
    if (-4..6).contains(&exp) {
        trim(format!("{v:.*}", usize::try_from(5 - exp).unwrap_or(0)))
    } else {
        format!("{} \\times 10^{{{exp}}}", trim(mantissa.to_string()))
    }
}

#[test]
fn problems_and_answers_compile_and_the_sheet_has_no_answers() {
    let out = tempfile::tempdir().unwrap();
    let dir = variants(PENDULUM, 8, 1, out.path());
    let doc = json(&dir);
    let problems = std::fs::read_to_string(dir.join("problems.tex")).unwrap();
    let answers = std::fs::read_to_string(dir.join("answers.tex")).unwrap();
    let mut checked = 0;
    for v in doc["variants"].as_array().unwrap() {
        for (_, x) in v["answers"].as_object().unwrap() {
            let shown = six_digits(x.as_f64().unwrap().abs());
            assert!(answers.contains(&shown), "the key states {shown}");
            // A value with fewer than three significant digits (an omega_n of 8) may equal a
            // number of the statement by chance; every other one must not be on the sheet.
            if shown
                .trim_start_matches(['0', '.'])
                .chars()
                .filter(char::is_ascii_digit)
                .count()
                < 3
            {
                continue;
            }
            assert!(!problems.contains(&shown), "the sheet gives away {shown}");
            checked += 1;
        }
        assert!(
            problems.contains(&format!("Variant {}", v["id"])),
            "one problem per variant"
        );
    }
    assert!(checked >= 8 * 3, "only {checked} answers checked");
    if !pdflatex_available() {
        eprintln!("SKIPPED pdflatex part of problems_and_answers_compile_and_the_sheet_has_no_answers: pdflatex is not installed (CI installs it; see .ci/run)");
        return;
    }
    compile(&dir, "problems.tex");
    compile(&dir, "answers.tex");
}

/// A range that cannot give the count says how many it can give.
#[test]
fn too_small_a_range_says_how_many_it_can_give() {
    let source = std::fs::read_to_string(Path::new(ROOT).join(SPRING_MASS))
        .unwrap()
        .replace(
            "vary = { min = \"500\", max = \"2000\", step = \"100\" }",
            "vary = [\"1000\", \"1100\"]",
        )
        .replace(
            "vary = { min = \"4\", max = \"16\", step = \"0.5\" }",
            "vary = [\"8.16\", \"10\"]",
        );
    let options = harmonic::variants::Options {
        count: 13,
        seed: 0,
        threads: 2,
    };
    let err = harmonic::variants::generate("x.toml", &source, &options, &|_, _| {})
        .expect_err("16 combinations, 4 of them within 10% of resonance");
    let text = err.to_string();
    // By hand: k in {1000, 1100}, m in {5, 8, 10, 12.5}, omega in {8.16, 10}: the sets with
    // |omega/sqrt(k/m) - 1| >= 0.1.
    let mut sensible = 0;
    for k in [1000.0f64, 1100.0] {
        for m in [5.0, 8.0, 10.0, 12.5] {
            for w in [8.16, 10.0] {
                if (w / (k / m).sqrt() - 1.0f64).abs() >= 0.1 {
                    sensible += 1;
                }
            }
        }
    }
    assert!(sensible < 13);
    assert!(
        text.contains(&format!(
            "give {sensible} distinct sensible variants, but 13 were asked"
        )),
        "{text}"
    );
    assert!(text.contains("help: ask for --count"), "{text}");
}

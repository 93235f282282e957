//! The four files of `harmonic variants`, rendered from a [`VariantSet`]: `variants.json`
//! (serde), `problems.tex` and `answers.tex` (tera templates under `templates/variants/`)
//! and `quiz.xml` (a Moodle XML question bank, written with quick-xml). Like `emit`, this does
//! no algebra: formulas arrive printed and numbers as `f64`s.

use super::{Asked, Value, VariantSet};
use crate::emit::{escape_latex, write_atomic, EmitError};
use crate::format::unit::{self, latex_text as unit_latex};
use crate::model::Quantity;
use indexmap::IndexMap;
use quick_xml::events::{BytesCData, BytesDecl, BytesText, Event};
use quick_xml::Writer;
use serde::Serialize;
use std::path::{Path, PathBuf};

const PROBLEMS_TEMPLATE: &str = "variants/problems.tex";
const ANSWERS_TEMPLATE: &str = "variants/answers.tex";

/// The rendered files: `(file name, contents)`, in the order they are written.
pub struct Files(pub Vec<(&'static str, Vec<u8>)>);

/// A decimal with six significant digits for reading, as LaTeX math (`1.5 \times 10^{-7}`).
fn latex_number(v: f64) -> String {
    let s = crate::format::number::plain(v);
    match s.split_once('e') {
        Some((m, e)) => format!("{m} \\times 10^{{{e}}}"),
        None => s,
    }
}

/// How a quantity is asked, in LaTeX prose (with the coordinate `q`, `\dot{q}`), ending in
/// `(in UNIT)` when `with_unit`.
fn ask_sentence(
    a: &Asked,
    q: &str,
    q_dot: &str,
    duration: f64,
    rotation: bool,
    with_unit: bool,
) -> String {
    let unit = if a.unit.is_empty() || !with_unit {
        String::new()
    } else {
        format!(" (in {})", unit_latex(&a.unit))
    };
    let what = match &a.quantity {
        Quantity::NaturalFrequency => "the natural frequency $\\omega_{n}$".to_string(),
        Quantity::DampingRatio => "the damping ratio $\\zeta$".to_string(),
        Quantity::DampedFrequency => "the damped natural frequency $\\omega_{d}$".to_string(),
        Quantity::Amplitude => "the amplitude $X$ of the steady-state response".to_string(),
        Quantity::Phase => "the phase $\\phi$ of the steady-state response $X \\cos(\\omega t - \\phi)$, with $0 \\le \\phi < 2\\pi$".to_string(),
        Quantity::PositionAt { text, .. } => format!(
            "the {} ${q}$ at $t = {}$~s",
            if rotation { "angle" } else { "position" },
            escape_latex(text)
        ),
        Quantity::VelocityAt { text, .. } => format!(
            "the {} ${q_dot}$ at $t = {}$~s",
            if rotation {
                "angular velocity"
            } else {
                "velocity"
            },
            escape_latex(text)
        ),
        Quantity::Peak => format!(
            "the largest $|{q}(t)|$ for $0 \\le t \\le {}$~s",
            crate::format::number::plain(duration)
        ),
    };
    format!("{what}{unit}")
}

#[derive(Serialize)]
struct JsonValue<'a> {
    exact: &'a str,
    value: f64,
}

impl<'a> From<&'a Value> for JsonValue<'a> {
    fn from(v: &'a Value) -> JsonValue<'a> {
        JsonValue {
            exact: &v.exact,
            value: v.value,
        }
    }
}

#[derive(Serialize)]
struct JsonAsked<'a> {
    name: &'a str,
    unit: &'a str,
}

#[derive(Serialize)]
struct JsonVerification {
    passed: bool,
    linear_max_error: f64,
    model_max_error: f64,
    tolerance: f64,
}

#[derive(Serialize)]
struct JsonVariant<'a> {
    id: usize,
    parameters: IndexMap<&'a str, JsonValue<'a>>,
    initial: IndexMap<&'a str, JsonValue<'a>>,
    answers: IndexMap<&'a str, f64>,
    verification: JsonVerification,
}

#[derive(Serialize)]
struct Json<'a> {
    name: &'a str,
    title: &'a str,
    file: &'a str,
    seed: u64,
    count: usize,
    tolerance: String,
    min_distance_from_resonance: String,
    asked: Vec<JsonAsked<'a>>,
    variants: Vec<JsonVariant<'a>>,
}

/// `1/100` as `"1%"`.
fn percent(q: &crate::expr::Rational) -> String {
    let p = q * crate::expr::Rational::from_integer(100.into());
    let e = crate::expr::Expr::num(p);
    format!("{}%", crate::print::text(&e))
}

/// `variants.json`: the parameters (exact and `f64`), initial conditions, answers and
/// verification of every variant.
pub fn json(set: &VariantSet) -> String {
    let doc = Json {
        name: &set.name,
        title: &set.title,
        file: &set.file,
        seed: set.seed,
        count: set.variants.len(),
        tolerance: percent(&set.tolerance),
        min_distance_from_resonance: percent(&set.min_distance_from_resonance),
        asked: set
            .asked
            .iter()
            .map(|a| JsonAsked {
                name: &a.name,
                unit: &a.unit,
            })
            .collect(),
        variants: set
            .variants
            .iter()
            .map(|v| JsonVariant {
                id: v.id,
                parameters: v
                    .parameters
                    .iter()
                    .map(|p| (p.name.as_str(), (&p.value).into()))
                    .collect(),
                initial: [("position", &v.initial[0]), ("velocity", &v.initial[1])]
                    .into_iter()
                    .map(|(k, x)| (k, x.into()))
                    .collect(),
                answers: set
                    .asked
                    .iter()
                    .zip(&v.answers)
                    .map(|(a, x)| (a.name.as_str(), *x))
                    .collect(),
                verification: JsonVerification {
                    passed: v.verification.linear_max_error <= v.verification.tolerance,
                    linear_max_error: v.verification.linear_max_error,
                    model_max_error: v.verification.model_max_error,
                    tolerance: v.verification.tolerance,
                },
            })
            .collect(),
    };
    let mut s =
        serde_json::to_string_pretty(&doc).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    s.push('\n');
    s
}

#[derive(Serialize)]
struct Row {
    symbol: String,
    value: String,
    unit: String,
    about: String,
}

#[derive(Serialize)]
struct AnswerRow {
    what: String,
    value: String,
    unit: String,
}

#[derive(Serialize)]
struct TexVariant {
    id: usize,
    rows: Vec<Row>,
    omega_n: String,
    omega_n_value: String,
    eom_lhs: String,
    eom_rhs: String,
    response: Vec<String>,
    answers: Vec<AnswerRow>,
    linear_error: String,
}

#[derive(Serialize)]
struct Term {
    label: String,
    latex: String,
}

#[derive(Serialize)]
struct Case {
    condition: String,
    response: Vec<String>,
}

#[derive(Serialize)]
struct Tex {
    title: String,
    file: String,
    seed: u64,
    count: usize,
    q: String,
    unit: String,
    rotation: bool,
    energy: bool,
    small_angle: bool,
    inertia: String,
    potential: String,
    terms: Vec<Term>,
    prescribed: Vec<Term>,
    asks: Vec<String>,
    variants: Vec<TexVariant>,
    eom_lhs: String,
    eom_rhs: String,
    omega_n: String,
    amplitudes: Vec<Term>,
    cases: Vec<Case>,
    tolerance: String,
}

/// Response terms grouped two to a line, for `align*`.
fn lines(terms: &[String]) -> Vec<String> {
    terms.chunks(2).map(|c| c.join(" ")).collect()
}

fn tex_context(set: &VariantSet) -> Tex {
    let st = &set.statement;
    let rotation = st.motion == "rotation";
    let asks: Vec<String> = set
        .asked
        .iter()
        .map(|a| ask_sentence(a, &st.q, &st.q_dot, set.duration, rotation, true))
        .collect();
    let variants = set
        .variants
        .iter()
        .map(|v| {
            let mut rows: Vec<Row> = v
                .parameters
                .iter()
                .filter_map(|p| {
                    let (_, symbol, unit, about) = st.parameters.iter().find(|x| x.0 == p.name)?;
                    Some(Row {
                        symbol: symbol.clone(),
                        value: p.value.latex.clone(),
                        unit: unit_latex(unit),
                        about: escape_latex(about),
                    })
                })
                .collect();
            rows.push(Row {
                symbol: format!("{}(0)", st.q),
                value: v.initial[0].latex.clone(),
                unit: unit_latex(&st.unit),
                about: "initial position".into(),
            });
            rows.push(Row {
                symbol: format!("{}(0)", st.q_dot),
                value: v.initial[1].latex.clone(),
                unit: unit_latex(&unit::rate(&st.unit)),
                about: "initial velocity".into(),
            });
            let answers = set
                .asked
                .iter()
                .zip(&v.answers)
                .zip(&asks)
                .map(|((a, x), _)| AnswerRow {
                    // Without "(in unit)": the unit follows the value.
                    what: ask_sentence(a, &st.q, &st.q_dot, set.duration, rotation, false),
                    value: format!("${}$", latex_number(*x)),
                    unit: if a.unit.is_empty() {
                        String::new()
                    } else {
                        unit_latex(&a.unit)
                    },
                })
                .collect();
            TexVariant {
                id: v.id,
                rows,
                omega_n: v.omega_n_latex.clone(),
                omega_n_value: latex_number(v.omega_n),
                eom_lhs: v.equation_latex.0.clone(),
                eom_rhs: v.equation_latex.1.clone(),
                response: lines(&v.response_latex),
                answers,
                linear_error: latex_number(v.verification.linear_max_error),
            }
        })
        .collect();
    let terms = |ts: &[(String, String)]| {
        ts.iter()
            .map(|(label, latex)| Term {
                label: escape_latex(label),
                latex: latex.clone(),
            })
            .collect()
    };
    Tex {
        title: escape_latex(&set.title),
        file: escape_latex(&set.file),
        seed: set.seed,
        count: set.variants.len(),
        q: st.q.clone(),
        unit: unit_latex(&st.unit),
        rotation,
        energy: st.energy,
        small_angle: st.small_angle,
        inertia: st.inertia.clone(),
        potential: st.potential.clone(),
        terms: terms(&st.terms),
        prescribed: st
            .prescribed
            .iter()
            .map(|(about, name, latex)| Term {
                label: escape_latex(about),
                latex: format!("{name}(t) = {latex}"),
            })
            .collect(),
        asks,
        variants,
        eom_lhs: set.symbolic.equation.0.clone(),
        eom_rhs: set.symbolic.equation.1.clone(),
        omega_n: set.symbolic.omega_n.clone(),
        amplitudes: set
            .symbolic
            .amplitudes
            .iter()
            .map(|(l, r)| Term {
                label: l.clone(),
                latex: r.clone(),
            })
            .collect(),
        cases: set
            .symbolic
            .cases
            .iter()
            .map(|(condition, response)| Case {
                condition: condition.clone(),
                response: lines(response),
            })
            .collect(),
        tolerance: escape_latex(&percent(&set.tolerance)),
    }
}

fn templates() -> Result<tera::Tera, EmitError> {
    let mut tera = tera::Tera::default();
    tera.autoescape_on(vec![]);
    tera.add_raw_templates([
        (
            PROBLEMS_TEMPLATE,
            include_str!("../../templates/variants/problems.tex.tera"),
        ),
        (
            ANSWERS_TEMPLATE,
            include_str!("../../templates/variants/answers.tex.tera"),
        ),
    ])
    .map_err(|e| EmitError::Template {
        name: "variants".into(),
        message: e.to_string(),
    })?;
    Ok(tera)
}

/// `problems.tex` and `answers.tex`.
pub fn latex(set: &VariantSet) -> Result<(String, String), EmitError> {
    let tera = templates()?;
    let ctx = tera::Context::from_serialize(tex_context(set)).map_err(|e| EmitError::Template {
        name: "variants".into(),
        message: e.to_string(),
    })?;
    let render = |name: &str| {
        tera.render(name, &ctx)
            .map_err(|e| crate::emit::template_error(name, &e))
    };
    Ok((render(PROBLEMS_TEMPLATE)?, render(ANSWERS_TEMPLATE)?))
}

fn xml_error(e: std::io::Error) -> EmitError {
    EmitError::Io {
        path: "quiz.xml".into(),
        message: e.to_string(),
    }
}

/// `quiz.xml`: a Moodle XML question bank, one `numerical` question per asked quantity per
/// variant, in a category per variant; the unit is in the question text and the tolerance is
/// absolute: the relative tolerance times the answer.
pub fn quiz(set: &VariantSet) -> Result<String, EmitError> {
    let st = &set.statement;
    let rotation = st.motion == "rotation";
    let relative = crate::expr::Expr::num(set.tolerance.clone())
        .eval_f64(&Default::default())
        .unwrap_or(0.01);
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    let result: std::io::Result<()> = (|| {
        w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
        w.create_element("quiz").write_inner_content(|w| {
            for v in &set.variants {
                let category = format!("$course$/harmonic/{}/variant {}", set.name, v.id);
                w.create_element("question")
                    .with_attribute(("type", "category"))
                    .write_inner_content(|w| {
                        w.create_element("category").write_inner_content(|w| {
                            w.create_element("text")
                                .write_text_content(BytesText::new(&category))?;
                            Ok(())
                        })?;
                        Ok(())
                    })?;
                let table = html_table(set, v);
                for (a, x) in set.asked.iter().zip(&v.answers) {
                    let what = ask_sentence(a, &st.q, &st.q_dot, set.duration, rotation, false);
                    let html = format!(
                        "<p>{}</p>{table}<p>Find {}. Give the number in {}.</p>",
                        crate::format::escape::escape_html(&format!(
                            "{}, variant {}.",
                            set.title, v.id
                        )),
                        latex_prose_to_html(&what),
                        if a.unit.is_empty() {
                            "plain numbers (it has no unit)".to_string()
                        } else {
                            crate::format::escape::escape_html(&a.unit)
                        }
                    );
                    let tolerance = relative * x.abs();
                    w.create_element("question")
                        .with_attribute(("type", "numerical"))
                        .write_inner_content(|w| {
                            w.create_element("name").write_inner_content(|w| {
                                w.create_element("text").write_text_content(BytesText::new(
                                    &format!("{} variant {}: {}", set.name, v.id, a.name),
                                ))?;
                                Ok(())
                            })?;
                            w.create_element("questiontext")
                                .with_attribute(("format", "html"))
                                .write_inner_content(|w| {
                                    w.create_element("text")
                                        .write_cdata_content(BytesCData::new(&html))?;
                                    Ok(())
                                })?;
                            w.create_element("defaultgrade")
                                .write_text_content(BytesText::new("1"))?;
                            w.create_element("penalty")
                                .write_text_content(BytesText::new("0.3333333"))?;
                            w.create_element("hidden")
                                .write_text_content(BytesText::new("0"))?;
                            w.create_element("answer")
                                .with_attribute(("fraction", "100"))
                                .write_inner_content(|w| {
                                    w.create_element("text")
                                        .write_text_content(BytesText::new(&format!("{x:?}")))?;
                                    w.create_element("tolerance").write_text_content(
                                        BytesText::new(&format!("{tolerance:?}")),
                                    )?;
                                    Ok(())
                                })?;
                            w.create_element("unitgradingtype")
                                .write_text_content(BytesText::new("0"))?;
                            w.create_element("showunits")
                                .write_text_content(BytesText::new("3"))?;
                            Ok(())
                        })?;
                }
            }
            Ok(())
        })?;
        Ok(())
    })();
    result.map_err(xml_error)?;
    let mut s = String::from_utf8(w.into_inner()).map_err(|e| EmitError::Io {
        path: "quiz.xml".into(),
        message: e.to_string(),
    })?;
    s.push('\n');
    Ok(s)
}

/// LaTeX prose with `$...$` math as HTML with MathJax's `\(...\)` (Moodle's MathJax filter
/// sets it); `~` is a space.
fn latex_prose_to_html(s: &str) -> String {
    let mut out = String::new();
    let mut math = false;
    for c in s.chars() {
        match c {
            '$' => {
                out.push_str(if math { "\\)" } else { "\\(" });
                math = !math;
            }
            '~' if !math => out.push(' '),
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            c => out.push(c),
        }
    }
    out
}

/// The variant's values as an HTML table (symbols in MathJax).
fn html_table(set: &VariantSet, v: &super::Variant) -> String {
    let st = &set.statement;
    let mut rows = String::new();
    for p in &v.parameters {
        let Some((_, symbol, unit, about)) = st.parameters.iter().find(|x| x.0 == p.name) else {
            continue;
        };
        rows.push_str(&format!(
            "<tr><td>\\({symbol}\\)</td><td>\\({}\\)</td><td>{}</td><td>{}</td></tr>",
            p.value.latex,
            crate::format::escape::escape_html(unit),
            crate::format::escape::escape_html(about)
        ));
    }
    for (i, (name, unit)) in [("(0)", st.unit.clone()), ("(0)", unit::rate(&st.unit))]
        .into_iter()
        .enumerate()
    {
        let symbol = if i == 0 { &st.q } else { &st.q_dot };
        rows.push_str(&format!(
            "<tr><td>\\({symbol}{name}\\)</td><td>\\({}\\)</td><td>{}</td><td>initial {}</td></tr>",
            v.initial[i].latex,
            crate::format::escape::escape_html(&unit),
            if i == 0 { "position" } else { "velocity" }
        ));
    }
    format!("<table><tr><th>Symbol</th><th>Value</th><th>Unit</th><th>Description</th></tr>{rows}</table>")
}

/// Renders the four files.
pub fn render(set: &VariantSet) -> Result<Files, EmitError> {
    let (problems, answers) = latex(set)?;
    Ok(Files(vec![
        ("variants.json", json(set).into_bytes()),
        ("problems.tex", problems.into_bytes()),
        ("answers.tex", answers.into_bytes()),
        ("quiz.xml", quiz(set)?.into_bytes()),
    ]))
}

/// Writes the files into `out/NAME/variants/`, each atomically; a symbolic link in place of
/// either folder is refused. Returns the folder.
pub fn write(set: &VariantSet, files: &Files, out: &Path) -> Result<PathBuf, EmitError> {
    let valid = set.name.starts_with(|c: char| c.is_ascii_lowercase())
        && set
            .name
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
    let named = out.join(&set.name);
    let dir = named.join("variants");
    if !valid {
        return Err(EmitError::Io {
            path: named.display().to_string(),
            message: "the name must match [a-z][a-z0-9_]*".into(),
        });
    }
    for d in [&named, &dir] {
        if std::fs::symlink_metadata(d).is_ok_and(|m| m.file_type().is_symlink()) {
            return Err(EmitError::Io {
                path: d.display().to_string(),
                message: "is a symbolic link; refusing to write through it".into(),
            });
        }
    }
    std::fs::create_dir_all(&dir).map_err(|e| EmitError::Io {
        path: dir.display().to_string(),
        message: e.to_string(),
    })?;
    for (name, contents) in &files.0 {
        write_atomic(&dir.join(name), contents)?;
    }
    Ok(dir)
}

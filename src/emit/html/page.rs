//! The page's content: the problem, the solution and the derivation step by step, as MathML
//! and escaped HTML.

use super::*;

/// Everything the template needs, already printed and escaped.
#[derive(Debug, Serialize)]
pub(super) struct PageContext {
    /// The title, escaped.
    pub(super) title: String,
    /// The derivation file, escaped.
    pub(super) file: String,
    /// The duration in s, as a number.
    pub(super) duration: String,
    /// The problem statement.
    pub(super) problem: ProblemContext,
    /// The solution in brief.
    pub(super) solution: SolutionContext,
    /// The steps, grouped by stage.
    pub(super) stages: Vec<StageContext>,
    /// The interactive part, when the response can be evaluated in the page.
    pub(super) explore: Option<ExploreContext>,
    /// Why there is no interactive part, as HTML (empty when there is one).
    pub(super) no_explore: String,
    /// A `[drive]` waveform: the response harmonic by harmonic.
    pub(super) fourier: Option<FourierPage>,
}

/// The response to a `[drive]` waveform, harmonic by harmonic.
#[derive(Debug, Serialize)]
pub(super) struct FourierPage {
    /// The sentence of the step `harmonic-response`, HTML.
    pub(super) note: String,
    /// The bar chart of the amplitudes, inline SVG.
    pub(super) chart: String,
}

/// The problem statement.
#[derive(Debug, Serialize)]
pub(super) struct ProblemContext {
    /// What moves and how it is described, HTML.
    pub(super) system: String,
    /// The heading of the list of terms.
    pub(super) terms_heading: String,
    /// The labelled terms (forces, moments, energies).
    pub(super) terms: Vec<LabelledContext>,
    /// The approximation, HTML (empty without one).
    pub(super) approximation: String,
    /// The parameters and the initial conditions.
    pub(super) data: Vec<DataRow>,
    /// What is asked, HTML.
    pub(super) task: String,
}

/// One labelled term: a force, a moment or an energy.
#[derive(Debug, Serialize)]
pub(super) struct LabelledContext {
    /// The label, escaped.
    pub(super) label: String,
    /// The term, inline MathML.
    pub(super) math: String,
}

/// One row of the data table.
#[derive(Debug, Serialize)]
pub(super) struct DataRow {
    /// The symbol, inline MathML.
    pub(super) symbol: String,
    /// The value, inline MathML (empty without one).
    pub(super) value: String,
    /// A decimal reading of the value, when it is not already one.
    pub(super) decimal: String,
    /// The unit, escaped.
    pub(super) unit: String,
    /// The description, escaped.
    pub(super) about: String,
}

/// The solution in brief.
#[derive(Debug, Serialize)]
pub(super) struct SolutionContext {
    /// The collected equation of motion and the standard form, display MathML.
    pub(super) equations: Vec<String>,
    /// The natural frequency (symbolic, then with the numbers), display MathML.
    pub(super) natural_frequency: Vec<String>,
    /// The natural frequency as a decimal, with its unit (empty without numbers).
    pub(super) natural_frequency_decimal: String,
    /// The forcing amplitudes, display MathML.
    pub(super) amplitudes: Vec<String>,
    /// The general response, case by case.
    pub(super) general: Vec<CaseContext>,
    /// The response with the numbers, display MathML (empty without numbers).
    pub(super) response: String,
    /// The peak of the response at the file's numbers, text (empty without numbers).
    pub(super) peak: String,
}

/// One case of the general response.
#[derive(Debug, Serialize)]
pub(super) struct CaseContext {
    /// The condition, inline MathML (empty for the only case).
    pub(super) condition: String,
    /// `q(t) = …`, display MathML.
    pub(super) response: String,
    /// True for the case that the file's numbers select.
    pub(super) applies: bool,
}

/// The steps of one stage.
#[derive(Debug, Serialize)]
pub(super) struct StageContext {
    /// The heading.
    pub(super) title: &'static str,
    /// The `id` of its section.
    pub(super) id: &'static str,
    /// The number of the first step (for `<ol start>`).
    pub(super) start: usize,
    /// The steps.
    pub(super) steps: Vec<StepContext>,
}

/// One step.
#[derive(Debug, Serialize)]
pub(super) struct StepContext {
    /// The rule id.
    pub(super) rule: &'static str,
    /// The sentence, HTML.
    pub(super) text: String,
    /// The condition, inline MathML (empty when the step always holds).
    pub(super) condition: String,
    /// The module's equation numbers, escaped (empty without).
    pub(super) cites: String,
    /// The equations, display MathML.
    pub(super) equations: Vec<String>,
}

pub(super) fn page(d: &Derivation) -> PageContext {
    let (explore, no_explore) = match explore(d) {
        Ok(e) => (Some(e), String::new()),
        Err(why) => (None, why),
    };
    let mut problem = problem(d);
    if let Some(f) = &d.fourier {
        let count = f.terms.len();
        problem.terms.push(LabelledContext {
            label: escape_html(&f.label),
            math: format!(
                "a {} wave of peak value {} and period {}, replaced by the first {count} nonzero term{} of its Fourier series",
                f.waveform.name(),
                inline(&print::mathml(&f.amplitude)),
                inline(&print::mathml(&f.period)),
                if count == 1 { "" } else { "s" }
            ),
        });
    }
    PageContext {
        fourier: fourier_page(d),
        title: escape_html(&d.model.title),
        file: escape_html(&d.model.file),
        duration: number(d.model.duration),
        problem,
        solution: solution(d),
        stages: stages(d),
        explore,
        no_explore,
    }
}

/// The bar chart of the response's amplitude per harmonic (the harmonic nearest resonance in
/// red), from `Derivation::fourier`.
pub(super) fn fourier_page(d: &Derivation) -> Option<FourierPage> {
    let f = d.fourier.as_ref()?;
    let step = d
        .steps
        .steps()
        .iter()
        .find(|s| s.rule == crate::steps::Rule::HarmonicResponse)?;
    let note = print::sentence::sentence(&crate::emit::sentence::Html, &step.text);
    let bars: Vec<(u32, f64)> = f
        .terms
        .iter()
        .filter_map(|t| t.amplitude_value.map(|x| (t.n, x)))
        .collect();
    let top = bars.iter().map(|b| b.1).fold(0.0, f64::max);
    if !(top.is_finite() && top > 0.0) {
        return Some(FourierPage {
            note,
            chart: String::new(),
        });
    }
    let y_max = nice_ceil(top);
    let n_max = f.terms.last().map_or(1, |t| t.n) + 1;
    let (left, right, top_px, bottom) = (70.0, 940.0, 20.0, 250.0);
    let x_of = |n: f64| left + (right - left) * n / f64::from(n_max);
    let y_of = |v: f64| bottom - (bottom - top_px) * v / y_max;
    let unit = unit::html(&d.model.coordinate.unit);
    let mut svg = format!(
        "<svg class=\"bars\" viewBox=\"0 0 960 290\" role=\"img\" aria-labelledby=\"bars-title bars-desc\">\n\
         <title id=\"bars-title\">Amplitude of the response per harmonic</title>\n\
         <desc id=\"bars-desc\">One bar per kept harmonic n of the drive: the amplitude of the particular solution at n times the fundamental frequency{}; the harmonic nearest the natural frequency is red.</desc>\n",
        if unit.is_empty() { String::new() } else { format!(", in {unit}") }
    );
    for k in 0..=4 {
        let v = y_max * f64::from(k) / 4.0;
        let y = y_of(v);
        svg.push_str(&format!(
            "<line x1=\"{left}\" x2=\"{right}\" y1=\"{y:.1}\" y2=\"{y:.1}\" stroke=\"#ddd\"/><text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\" font-size=\"13\">{}</text>\n",
            left - 6.0,
            y + 4.0,
            number(v)
        ));
    }
    let width = ((right - left) / f64::from(n_max) * 0.6).clamp(3.0, 40.0);
    for (n, x) in &bars {
        let cx = x_of(f64::from(*n));
        let y = y_of(*x);
        let fill = if f.closest == Some(*n) {
            "#b22"
        } else {
            "#236"
        };
        svg.push_str(&format!(
            "<rect x=\"{:.1}\" y=\"{y:.1}\" width=\"{width:.1}\" height=\"{:.1}\" fill=\"{fill}\"><title>n = {n}: {}</title></rect>\n",
            cx - width / 2.0,
            bottom - y,
            number(*x)
        ));
        svg.push_str(&format!(
            "<text x=\"{cx:.1}\" y=\"{:.1}\" text-anchor=\"middle\" font-size=\"13\">{n}</text>\n",
            bottom + 18.0
        ));
    }
    svg.push_str(&format!(
        "<line x1=\"{left}\" x2=\"{right}\" y1=\"{bottom}\" y2=\"{bottom}\" stroke=\"#333\"/>\n\
         <text x=\"{:.1}\" y=\"284\" text-anchor=\"middle\" font-size=\"14\">harmonic n</text>\n\
         <text x=\"16\" y=\"{:.1}\" text-anchor=\"middle\" font-size=\"14\" transform=\"rotate(-90 16 {:.1})\">amplitude{}</text>\n</svg>",
        (left + right) / 2.0,
        (top_px + bottom) / 2.0,
        (top_px + bottom) / 2.0,
        if unit.is_empty() { String::new() } else { format!(" ({unit})") }
    ));
    Some(FourierPage { note, chart: svg })
}

/// `f(args)` in MathML, with brackets that do not stretch (as the printer sets them around
/// short content).
pub(super) fn applied(f: &str, args: &str) -> String {
    format!("<mrow>{f}<mrow><mo stretchy=\"false\">(</mo>{args}<mo stretchy=\"false\">)</mo></mrow></mrow>")
}

/// The coordinate's name as plain text for labels: `theta` reads `θ`; a name with
/// subscripts stays as written.
pub(super) fn plain_name(q: &str) -> String {
    let markup = print::mathml(&Expr::var(q));
    match markup
        .strip_prefix("<mi>")
        .and_then(|rest| rest.strip_suffix("</mi>"))
    {
        Some(name) if !name.contains('<') => name.replace("&amp;", "&").replace("&lt;", "<"),
        _ => q.to_string(),
    }
}

pub(super) fn q_mathml(q: &str, primes: u8) -> String {
    print::mathml(&Expr::sym(Symbol::with_primes(q, primes)))
}

pub(super) fn labelled(t: &Term) -> LabelledContext {
    LabelledContext {
        label: escape_html(&t.label),
        math: inline(&print::mathml(&t.expr)),
    }
}

pub(super) fn problem(d: &Derivation) -> ProblemContext {
    let m = &d.model;
    let q = &m.coordinate.symbol;
    let qm = inline(&q_mathml(q, 0));
    let unit = unit::html(&m.coordinate.unit);
    let in_unit = if unit.is_empty() {
        String::new()
    } else {
        format!(", in {unit}")
    };
    let (system, terms_heading, terms) = match (&m.system, m.coordinate.motion) {
        (System::Balance { inertia, terms }, Motion::Translation) => (
            format!(
                "A mass {} moves along {qm} (its displacement{in_unit}); {} is time in s. The forces on it in the direction of {qm}:",
                inline(&print::mathml(&inertia.expr)),
                inline("<mi>t</mi>")
            ),
            "Forces",
            terms.iter().map(labelled).collect(),
        ),
        (System::Balance { inertia, terms }, Motion::Rotation) => (
            format!(
                "A body with moment of inertia {} about its pivot turns about it; {qm} is its angle{in_unit}, and {} is time in s. The moments about the pivot:",
                inline(&print::mathml(&inertia.expr)),
                inline("<mi>t</mi>")
            ),
            "Moments",
            terms.iter().map(labelled).collect(),
        ),
        (
            System::Energy {
                kinetic,
                potential,
                dissipation,
                forces,
            },
            motion,
        ) => {
            let what = match motion {
                Motion::Translation => "displacement",
                Motion::Rotation => "angle",
            };
            let mut rows = vec![
                LabelledContext {
                    label: "kinetic energy T".to_string(),
                    math: inline(&print::mathml(&kinetic.expr)),
                },
                LabelledContext {
                    label: "potential energy V".to_string(),
                    math: inline(&print::mathml(&potential.expr)),
                },
            ];
            if let Some(dis) = dissipation {
                rows.push(LabelledContext {
                    label: "dissipation function D".to_string(),
                    math: inline(&print::mathml(&dis.expr)),
                });
            }
            rows.extend(forces.iter().map(|f| LabelledContext {
                label: format!("generalised force: {}", escape_html(&f.label)),
                math: inline(&print::mathml(&f.expr)),
            }));
            (
                format!(
                    "The system is described by its energies, in the generalised coordinate {qm} (its {what}{in_unit}); {} is time in s:",
                    inline("<mi>t</mi>")
                ),
                "Energies and generalised forces",
                rows,
            )
        }
    };
    let approximation = match m.approximation {
        Approximation::SmallAngle => {
            let qe = Expr::var(q);
            let approx = |lhs: Expr, rhs: Expr| {
                inline(&format!(
                    "<mrow>{}<mo>≈</mo>{}</mrow>",
                    print::mathml(&lhs),
                    print::mathml(&rhs)
                ))
            };
            format!(
                "The angles are small: the equation of motion is linearised about {} (the small-angle approximation {} and {}).",
                inline(&format!("<mrow>{}<mo>=</mo><mn>0</mn></mrow>", q_mathml(q, 0))),
                approx(Expr::sin(qe.clone()), qe.clone()),
                approx(Expr::cos(qe), Expr::one()),
            )
        }
        Approximation::None => String::new(),
    };
    let mut data: Vec<DataRow> = m
        .parameters
        .iter()
        .map(|p| DataRow {
            symbol: inline(&print::mathml(&Expr::var(&p.name))),
            value: p
                .value
                .as_ref()
                .map(|v| value_mathml_given(p.written.as_ref(), p.given.as_ref(), v))
                .unwrap_or_default(),
            decimal: p.value.as_ref().map(decimal_reading).unwrap_or_default(),
            unit: unit::html(p.si_unit()),
            about: escape_html(&p.about),
        })
        .collect();
    let (x0, v0) = match &d.initial {
        Some((a, b)) => (Some(a), Some(b)),
        None => (None, None),
    };
    let (position, velocity) = match m.coordinate.motion {
        Motion::Translation => ("initial position", "initial velocity"),
        Motion::Rotation => ("initial angle", "initial angular velocity"),
    };
    for (primes, sym, exact, written, given, about, unit) in [
        (
            0,
            format!("{q}0"),
            x0,
            &m.initial_position.expr,
            &m.initial_position_given,
            position,
            unit::html(&m.coordinate.unit),
        ),
        (
            1,
            "v0".to_string(),
            v0,
            &m.initial_velocity.expr,
            &m.initial_velocity_given,
            velocity,
            unit::html(&unit::rate(&m.coordinate.unit)),
        ),
    ] {
        let shown = exact.unwrap_or(written);
        data.push(DataRow {
            symbol: inline(&format!(
                "<mrow>{}<mo>=</mo>{}</mrow>",
                print::mathml(&Expr::var(&sym)),
                applied(&q_mathml(q, primes), "<mn>0</mn>")
            )),
            value: value_mathml_given(None, given.as_ref(), shown),
            decimal: decimal_reading(shown),
            unit,
            about: about.to_string(),
        });
    }
    let task = format!(
        "Find the equation of motion and the response {} for {}.",
        inline(&applied(&q_mathml(q, 0), "<mi>t</mi>")),
        inline(&format!(
            "<mrow><mn>0</mn><mo>≤</mo><mi>t</mi><mo>≤</mo><mn>{}</mn><mtext>&#xA0;s</mtext></mrow>",
            number(m.duration)
        ))
    );
    ProblemContext {
        system,
        terms_heading: terms_heading.to_string(),
        terms,
        approximation,
        data,
        task,
    }
}

/// The decimal that is exactly `e`, if there is one (`8.16` for `204/25`).
pub(super) fn exact_decimal(e: &Expr) -> Option<String> {
    e.as_num().and_then(number::exact_decimal)
}

/// A value as inline MathML: as written when that is an expression (`l/2`, `4*pi`), then
/// the exact value as a decimal where one shows it exactly (`10^-8` and `2 × 10^11` with an
/// exponent), else as printed.
/// [`value_mathml`], with the value as given in a unit other than SI first when there is one:
/// `b h³/12 = 625/3 mm⁴ = 2.08333×10⁻¹⁰`.
pub(super) fn value_mathml_given(
    written: Option<&Expr>,
    given: Option<&crate::model::Given>,
    exact: &Expr,
) -> String {
    let Some(g) = given else {
        return value_mathml(written, exact);
    };
    let number = |e: &Expr| match exact_decimal(e) {
        Some(dec) => format!("<mn>{}</mn>", dec.replace('-', "−")),
        None => print::mathml(e),
    };
    let si = value_mathml(None, exact);
    let si = si
        .strip_prefix("<math>")
        .and_then(|s| s.strip_suffix("</math>"))
        .unwrap_or(&si);
    let mut parts = Vec::new();
    if let Some(w) = written.filter(|w| w.has_symbols()) {
        parts.push(print::mathml(w));
    }
    parts.push(format!(
        "{}<mtext>&#xA0;{}</mtext>",
        number(&g.value),
        unit::html(&g.unit)
    ));
    // A rational SI value that no decimal shows exactly is read by its decimal beside the
    // value (`decimal_reading`), as in the worked example.
    if !exact
        .as_num()
        .is_some_and(|q| exact_decimal(exact).is_none() && !q.is_integer())
    {
        parts.push(si.to_string());
    }
    inline(&format!("<mrow>{}</mrow>", parts.join("<mo>=</mo>")))
}

pub(super) fn value_mathml(written: Option<&Expr>, exact: &Expr) -> String {
    // A value that the decimal for reading shows exactly with an exponent (`10^-8`).
    let scientific = exact
        .as_num()
        .and_then(number::exact)
        .filter(|v| number::plain(*v).contains('e'))
        .map(|v| {
            use print::sentence::Markup;
            crate::emit::sentence::Html.decimal(v)
        });
    let exact_ml = match (scientific, exact_decimal(exact)) {
        (Some(ml), _) => ml,
        (None, Some(dec)) => format!("<mn>{}</mn>", dec.replace('-', "−")),
        (None, None) => print::mathml(exact),
    };
    let written_ml = written
        .filter(|w| w.as_num().is_none())
        .map(print::mathml)
        .filter(|w| *w != exact_ml);
    match written_ml {
        Some(w) => inline(&format!("<mrow>{w}<mo>=</mo>{exact_ml}</mrow>")),
        None => inline(&exact_ml),
    }
}

/// `≈ 0.785398` for a value that its decimal does not show exactly; empty otherwise.
pub(super) fn decimal_reading(e: &Expr) -> String {
    match (e.to_f64(), exact_decimal(e)) {
        (Some(v), None) => format!("≈ {}", number::html(v)),
        _ => String::new(),
    }
}

pub(super) fn solution(d: &Derivation) -> SolutionContext {
    let q = &d.model.coordinate.symbol;
    let step = |stage: Stage, rule: Rule| {
        d.steps
            .steps()
            .iter()
            .find(|s| s.stage == stage && s.rule == rule)
    };
    let mut equations = vec![equation_block(&d.eom.linear)];
    if let Some(s) = step(Stage::Model, Rule::StandardForm) {
        equations.extend(s.equations.iter().map(equation_block));
    }
    let natural_frequency = step(Stage::Model, Rule::NaturalFrequency)
        .map(|s| s.equations.iter().map(equation_block).collect())
        .unwrap_or_default();
    let wn = d.standard.omega_n_value.as_ref().and_then(Expr::to_f64);
    let natural_frequency_decimal = wn
        .map(|w| {
            format!(
                "{} rad/s, a natural period of {} s",
                number::html(w),
                number::html(2.0 * std::f64::consts::PI / w)
            )
        })
        .unwrap_or_default();
    let amplitudes = d.standard.amplitudes.iter().map(equation_block).collect();
    let single = d.general.len() == 1;
    // The case that the file's numbers select comes first.
    let applying = d.applying_case();
    let mut general: Vec<CaseContext> = d
        .general
        .iter()
        .enumerate()
        .map(|(i, c)| CaseContext {
            condition: match (&c.condition, single) {
                (Some(cond), false) => condition_mathml(cond),
                _ => String::new(),
            },
            response: response_block(q, &c.response),
            applies: !single && applying == Some(i),
        })
        .collect();
    general.sort_by_key(|c| !c.applies);
    let response = d
        .numeric
        .as_ref()
        .map(|c| response_block(q, &c.response))
        .unwrap_or_default();
    let peak = d
        .numeric
        .as_ref()
        .and_then(|_| {
            let n = PAGE_SAMPLES - 1;
            let times: Vec<f64> = (0..=n)
                .map(|i| d.model.duration * i as f64 / n as f64)
                .collect();
            let rows = crate::evaluate(d, &times).ok()?;
            let peak = rows.iter().map(|r| r.1.abs()).fold(0.0, f64::max);
            peak.is_finite().then(|| {
                let unit = unit::html(&d.model.coordinate.unit);
                format!("{} {unit}", number::html(peak)).trim().to_string()
            })
        })
        .unwrap_or_default();
    SolutionContext {
        equations,
        natural_frequency,
        natural_frequency_decimal,
        amplitudes,
        general,
        response,
        peak,
    }
}

/// `q(t) = response` as display MathML.
pub(super) fn response_block(q: &str, response: &Expr) -> String {
    let lhs = applied(&q_mathml(q, 0), "<mi>t</mi>");
    block(&format!(
        "<mrow>{lhs}<mo>=</mo>{}</mrow>",
        print::mathml(response)
    ))
}

/// The id of a stage's section on the page.
pub(super) fn stage_id(stage: Stage) -> &'static str {
    match stage {
        Stage::Model => "steps-model",
        Stage::General => "steps-general",
        Stage::Numeric => "steps-numeric",
    }
}

pub(super) fn stages(d: &Derivation) -> Vec<StageContext> {
    let q = &d.model.coordinate.symbol;
    let mut out: Vec<StageContext> = Vec::new();
    let mut current = None;
    for (i, s) in d.steps.steps().iter().enumerate() {
        if current != Some(s.stage) {
            current = Some(s.stage);
            let (title, id) = (s.stage.title(), stage_id(s.stage));
            // A stage that comes back (the log ends in the model stage) keeps a unique id.
            let id = if out.iter().any(|st| st.id == id) {
                ""
            } else {
                id
            };
            out.push(StageContext {
                title,
                id,
                start: i + 1,
                steps: Vec::new(),
            });
        }
        if let Some(last) = out.last_mut() {
            last.steps.push(step_context(s, q));
        }
    }
    out
}

pub(super) fn step_context(s: &Step, q: &str) -> StepContext {
    StepContext {
        rule: s.rule.id(),
        text: print::sentence::sentence(&crate::emit::sentence::Html, &s.text),
        condition: s
            .condition
            .as_ref()
            .map(condition_mathml)
            .unwrap_or_default(),
        cites: s.cites.map(escape_html).unwrap_or_default(),
        equations: s
            .equations
            .iter()
            .map(
                |e| match e.lhs.as_sym().and_then(|n| lagrange_label(n.name(), q)) {
                    Some(label) => block(&format!(
                        "<mrow>{label}<mo>=</mo>{}</mrow>",
                        print::mathml(&e.rhs)
                    )),
                    None => equation_block(e),
                },
            )
            .collect(),
    }
}

/// The MathML of a row of the Lagrange step named for a partial derivative (`dT/dq'`).
pub(super) fn lagrange_label(name: &str, q: &str) -> Option<String> {
    let p = Partial::named(name, q)?;
    let x = q_mathml(q, u8::from(p.velocity));
    let partial = format!(
        "<mfrac><mrow><mo>∂</mo><mi>{}</mi></mrow><mrow><mo>∂</mo>{x}</mrow></mfrac>",
        p.energy
    );
    Some(if p.time_derivative {
        format!("<mrow><mfrac><mi>d</mi><mrow><mi>d</mi><mi>t</mi></mrow></mfrac>{partial}</mrow>")
    } else {
        partial
    })
}

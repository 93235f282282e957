//! The context of the worked example: the problem, the equation of motion, the solution
//! with the numbers, the check and the other cases.

use super::*;
use crate::steps::lagrange::Partial;

/// A labelled force, moment or generalised force.
#[derive(Debug, Serialize)]
pub(super) struct LabelledTerm {
    /// The label, escaped.
    pub(super) label: String,
    /// The term, LaTeX math.
    pub(super) latex: String,
    /// True when the term reads as negative (and is not a sum).
    pub(super) negative: bool,
    /// The term without its leading minus when `negative`.
    pub(super) magnitude: String,
}

pub(super) fn labelled(t: &Term) -> LabelledTerm {
    let printed = latex(&t.expr);
    let is_sum = matches!(t.expr.node(), Node::Add(_));
    let magnitude = printed.strip_prefix('-').filter(|_| !is_sum);
    LabelledTerm {
        label: escape_latex(&t.label),
        negative: magnitude.is_some(),
        magnitude: magnitude.unwrap_or(&printed).to_string(),
        latex: printed.clone(),
    }
}

/// One row of the data table.
#[derive(Debug, Serialize)]
pub(super) struct DataRow {
    /// The symbol, LaTeX math.
    pub(super) symbol: String,
    /// The value, LaTeX math (empty when the file gives none).
    pub(super) value: String,
    /// The unit, LaTeX text.
    pub(super) unit: String,
    /// The description, escaped.
    pub(super) about: String,
}

/// How a value reads: as written, then exact, then decimal, as far as they differ.
pub(super) fn value_latex(written: &str, exact: Option<&Expr>) -> String {
    let mut parts = vec![written.to_string()];
    if let Some(e) = exact {
        match e.as_num().and_then(exact_reading) {
            Some(dec) => {
                if dec != written {
                    parts.push(format!("= {dec}"));
                }
            }
            None => {
                let exact_tex = latex(e);
                if exact_tex != written {
                    parts.push(format!("= {exact_tex}"));
                }
                if let Some(v) = e.to_f64() {
                    parts.push(format!("\\approx {}", decimal(v)));
                }
            }
        }
    }
    parts.join(" ")
}

/// A value as given in a unit other than SI, LaTeX math: `200\,\mathrm{GPa}`.
pub(super) fn given_latex(g: &Given) -> String {
    let number = g
        .value
        .as_num()
        .and_then(exact_reading)
        .unwrap_or_else(|| latex(&g.value));
    format!("{number}\\,{}", unit::latex_math(&g.unit))
}

/// A value given in a unit other than SI, then in SI: exactly where a decimal shows it or the
/// value has pi in it (`20 \pi`), otherwise by its decimal (the table stays narrow; the step
/// `unit-conversion` has every exact value).
pub(super) fn converted_latex(given: &str, exact: Option<&Expr>) -> String {
    match exact {
        Some(e) if e.as_num().is_some_and(|q| exact_reading(q).is_none()) => match e.to_f64() {
            Some(v) => format!("{given} \\approx {}", decimal(v)),
            None => given.to_string(),
        },
        _ => value_latex(given, exact),
    }
}

/// The written form of a parameter's value: a number as a decimal where one shows it
/// exactly, an expression printed.
pub(super) fn written_latex(written: &Expr) -> String {
    written
        .as_num()
        .and_then(exact_reading)
        .unwrap_or_else(|| latex(written))
}

/// The equation of motion section.
#[derive(Debug, Serialize)]
pub(super) struct EomCtx {
    /// `\ddot{x}`.
    pub(super) acceleration: String,
    /// The inertia (balance form), LaTeX math.
    pub(super) inertia: String,
    /// The balance terms.
    pub(super) terms: Vec<LabelledTerm>,
    /// Lagrange: the derivatives of T and V (lhs is a LaTeX label).
    pub(super) lagrange: Vec<Row>,
    /// Rayleigh's dissipation function `D`, when the file gives one.
    pub(super) dissipation: Option<String>,
    /// `T`, LaTeX math.
    pub(super) kinetic: String,
    /// `V`, LaTeX math.
    pub(super) potential: String,
    /// `Q`, LaTeX math.
    pub(super) generalised: String,
    /// Lagrange's equation as it comes out, before any approximation.
    pub(super) original: Row,
    /// The generalised forces.
    pub(super) forces: Vec<LabelledTerm>,
    /// The terms changed by the small-angle approximation.
    pub(super) approximated: Vec<ApproxCtx>,
    /// The collected linear equation.
    pub(super) linear: Row,
    /// The prescribed motions and the derivatives of them that the system uses.
    pub(super) prescribed: Vec<Row>,
    /// The plain multiples of `t` read as rates (`3 t`), LaTeX math.
    pub(super) rates: Vec<String>,
    /// Forcing terms that multiply sinusoids, each rewritten as a sum (product-to-sum).
    pub(super) product_to_sum: Vec<Row>,
    /// The sentence of that step (with the identities it used), LaTeX.
    pub(super) product_to_sum_text: String,
    /// The prescribed motions as the problem states them.
    pub(super) motions: Vec<MotionCtx>,
}

/// A prescribed motion for the problem statement.
#[derive(Debug, Serialize)]
pub(super) struct MotionCtx {
    /// Its name, LaTeX math.
    pub(super) name: String,
    /// Its expression in `t`, LaTeX math.
    pub(super) expr: String,
    /// Its description, escaped ("prescribed motion" when the file gives none).
    pub(super) about: String,
}

#[derive(Debug, Serialize)]
pub(super) struct ApproxCtx {
    pub(super) label: String,
    pub(super) before: String,
    pub(super) after: String,
}

/// The standard-form section.
#[derive(Debug, Serialize)]
pub(super) struct StandardCtx {
    /// The inertia coefficient divided by.
    pub(super) divisor: String,
    /// The standard form (one row).
    pub(super) equation: Vec<Row>,
    /// `\omega_{n}^{2}` symbolic.
    pub(super) omega_n_squared: String,
    /// `\omega_{n}` symbolic.
    pub(super) omega_n: String,
    /// `\omega_{n}` with numbers: exact, then decimal, as far as they differ.
    pub(super) omega_n_value: Option<String>,
    /// The natural frequency in Hz and the period, when there are numbers.
    pub(super) frequency_hz: Option<String>,
    /// The natural period in s.
    pub(super) period: Option<String>,
    /// The amplitude abbreviations, with decimals where there are numbers.
    pub(super) amplitudes: Vec<Row>,
    /// The standard form with the numbers.
    pub(super) numeric: Option<Row>,
}

/// The numeric solution section.
#[derive(Debug, Serialize)]
pub(super) struct NumericCtx {
    /// The steps with the numbers (before the beats or resonance step).
    pub(super) case: CaseCtx,
    /// The exact response, `q(t) = …`, tagged with the module's number.
    pub(super) response: Row,
    /// The response with decimal coefficients, `q(t) \approx …`.
    pub(super) response_decimal: Option<Row>,
    /// True when `response` names the sum of the transient and the steady state, whose
    /// decimals follow, because its exact form is too long.
    pub(super) split_below: bool,
    /// The largest |q| over the plotted time and when.
    pub(super) peak: Option<String>,
    /// When the peak occurs.
    pub(super) peak_time: Option<String>,
    /// `x(0)`, `\dot{x}(0)` with the numbers.
    pub(super) x0: String,
    /// `\dot{x}(0)`.
    pub(super) v0: String,
}

#[derive(Debug, Serialize)]
pub(super) struct BeatsCtx {
    pub(super) rows: Vec<Row>,
    pub(super) envelope: String,
    pub(super) carrier: String,
    pub(super) amplitude: String,
    pub(super) carrier_period: String,
    pub(super) envelope_period: String,
    pub(super) beat_period: String,
    pub(super) tag: Option<String>,
}

#[derive(Debug, Serialize)]
pub(super) struct GrowthCtx {
    pub(super) rate: String,
    pub(super) envelope: String,
    pub(super) tag: Option<String>,
}

#[derive(Debug, Serialize)]
pub(super) struct PlotCtx {
    /// Seconds plotted.
    pub(super) duration: String,
    /// Column names and rows (`t x [upper lower]`), each row ending in `\\`.
    pub(super) table: String,
    /// True when the table has the envelope columns `upper` and `lower` (drawn dashed).
    pub(super) envelope: bool,
    /// True when the table has the column `steady`, the steady state of a damped system
    /// (drawn dashed).
    pub(super) steady: bool,
    /// The integrated original equation, for approximated models: `t x` rows.
    pub(super) original: Option<String>,
    /// `k` when the tick labels of the response axis are multiplied by `10^k` (and the axis
    /// shows `10^{-k}`), so that small or large amplitudes get distinct labels.
    pub(super) y_scale: Option<i32>,
}

#[derive(Debug, Serialize)]
pub(super) struct VerifyCtx {
    pub(super) passed: bool,
    pub(super) relative_tolerance: String,
    pub(super) points: usize,
    pub(super) tolerance: String,
    pub(super) integrator_tolerance: String,
    pub(super) linear_max_error: String,
    pub(super) linear_max_error_time: String,
    pub(super) peak_closed_form: String,
    pub(super) peak_closed_form_time: String,
    pub(super) peak_linear: String,
    pub(super) peak_linear_time: String,
    pub(super) approximated: bool,
    pub(super) peak_original: String,
    pub(super) peak_original_time: String,
    pub(super) model_max_error: String,
    pub(super) model_max_error_time: String,
    /// `|peak_original - peak_linear| / peak_original` in percent.
    pub(super) peak_difference_percent: String,
    /// True when the linear model's peak is below the original's.
    pub(super) underestimates: bool,
}

/// Everything the worked-example template reads.
#[derive(Debug, Serialize)]
pub(super) struct WorkedExample {
    /// The picture of the system beside the problem statement.
    pub(super) sketch: SketchCtx,
    /// A `[drive]` waveform: its series, the plot of the truncated drive and the response's
    /// harmonics.
    pub(super) fourier: Option<FourierCtx>,
    pub(super) title: String,
    pub(super) file: String,
    pub(super) name: String,
    /// `x`.
    pub(super) q: String,
    /// `\dot{x}`.
    pub(super) qdot: String,
    /// `\ddot{x}`.
    pub(super) qddot: String,
    /// The natural frequency with the numbers, exact (empty without numbers).
    pub(super) wn: String,
    /// `x_{0}`, `v_{0}`: the general solution's names for the initial values.
    pub(super) x0_sym: String,
    pub(super) v0_sym: String,
    pub(super) unit: String,
    pub(super) rate_unit: String,
    pub(super) rotation: bool,
    pub(super) energy: bool,
    pub(super) small_angle: bool,
    pub(super) has_numbers: bool,
    pub(super) missing: Vec<String>,
    pub(super) duration: String,
    pub(super) data: Vec<DataRow>,
    pub(super) initial: Vec<DataRow>,
    /// Some value is given in a unit other than SI (the table then says it is converted).
    pub(super) converted: bool,
    pub(super) eom: EomCtx,
    pub(super) standard: StandardCtx,
    pub(super) homogeneous: Option<StepCtx>,
    pub(super) general: Vec<CaseCtx>,
    /// Why the numbers select the case worked out in `general`, LaTeX (with `--cases
    /// applying`, when there are other cases).
    pub(super) selection: Option<String>,
    /// The cases the numbers do not select, in short (the "Other cases" section).
    pub(super) other_cases: Vec<OtherCaseCtx>,
    pub(super) numeric_values: Option<StepCtx>,
    pub(super) numeric: Option<NumericCtx>,
    pub(super) beats: Option<BeatsCtx>,
    pub(super) growth: Option<GrowthCtx>,
    /// The damping ratio, regime and damped frequency (damped systems).
    pub(super) damping: Option<DampingCtx>,
    /// The regime of the numeric solution (`undamped` without damping or numbers).
    pub(super) numeric_regime: &'static str,
    /// The damping ratio with the numbers, LaTeX math (empty without).
    pub(super) damping_zeta: String,
    /// True when a forcing term has an exponential factor (its exponent, not its frequency,
    /// is compared with the characteristic roots).
    pub(super) exponential_drive: bool,
    /// Transient, steady state, amplitude and phase (damped systems with numbers).
    pub(super) steady: Option<SteadyCtx>,
    /// The transmissibilities or the normalised amplitude (base excitation, unbalance).
    pub(super) ratios: Option<RatiosCtx>,
    pub(super) plot: Option<PlotCtx>,
    pub(super) verification: Option<VerifyCtx>,
    pub(super) verify_error: Option<String>,
}

/// The damping ratio, the regime and the damped frequency of a damped system.
#[derive(Debug, Serialize)]
pub(super) struct DampingCtx {
    /// `\zeta` in the parameters, LaTeX math.
    pub(super) zeta: String,
    /// `\zeta` with the numbers: exact, then decimal, as far as they differ.
    pub(super) zeta_value: Option<String>,
    /// The regime with the numbers (`underdamped`, `critically-damped`, `overdamped`).
    pub(super) regime: Option<&'static str>,
    /// `\omega_d` with the numbers, when underdamped.
    pub(super) omega_d_value: Option<String>,
    /// The damped period `2 pi / omega_d`, in s.
    pub(super) damped_period: Option<String>,
}

pub(super) fn damping_ctx(d: &Derivation) -> Option<DampingCtx> {
    let damping = d.damping.as_ref()?;
    let wd = damping.omega_d_value.as_ref();
    Some(DampingCtx {
        zeta: latex(&damping.zeta),
        zeta_value: damping.zeta_value.as_ref().map(constant_latex),
        regime: damping.regime.map(regime_id),
        omega_d_value: wd.map(constant_latex),
        damped_period: wd
            .and_then(Expr::to_f64)
            .map(|w| decimal(2.0 * std::f64::consts::PI / w)),
    })
}

pub(super) fn first_step(d: &Derivation, stage: Stage, rule: Rule) -> Option<(usize, &Step)> {
    d.steps
        .steps()
        .iter()
        .enumerate()
        .find(|(_, s)| s.stage == stage && s.rule == rule)
        .map(|(i, s)| (i + 1, s))
}

/// The TikZ sketch of the system (`derive::sketch`): the template draws one per kind.
#[derive(Debug, Serialize)]
pub(super) struct SketchCtx {
    /// The kind's name in the file (`vertical`, ...).
    pub(super) kind: &'static str,
    /// A damper is drawn.
    pub(super) damper: bool,
    /// A pendulum's spring is drawn.
    pub(super) spring: bool,
    /// The static equilibrium of a hanging mass is marked.
    pub(super) gravity: bool,
    /// The coordinate, LaTeX.
    pub(super) q: String,
    /// The base's motion, LaTeX (`y(t)`; empty without one).
    pub(super) base: String,
}

impl SketchCtx {
    pub(super) fn new(d: &Derivation) -> SketchCtx {
        let s = crate::derive::sketch(d);
        SketchCtx {
            kind: s.kind.name(),
            damper: s.damper,
            spring: s.spring,
            gravity: s.gravity,
            q: sym_latex(&d.model.coordinate.symbol, 0),
            base: d.model.prescribed.first().map_or(String::new(), |p| {
                format!("{}(t)", latex(&Expr::var(&p.name)))
            }),
        }
    }
}

impl WorkedExample {
    pub(super) fn new(
        d: &Derivation,
        report: Option<&Report>,
        verify_error: Option<String>,
        cases: Cases,
    ) -> WorkedExample {
        let m = &d.model;
        let q = &m.coordinate.symbol;
        let values = m.values();
        let values_f64: BTreeMap<Symbol, f64> = values
            .iter()
            .filter_map(|(s, v)| v.to_f64().map(|x| (s.clone(), x)))
            .collect();
        let data = m
            .parameters
            .iter()
            .map(|p| DataRow {
                symbol: latex(&Expr::var(&p.name)),
                value: match (&p.written, &p.given) {
                    (Some(written), Some(g)) => {
                        let mut given = given_latex(g);
                        if written.has_symbols() {
                            given = format!("{} = {given}", latex(written));
                        }
                        converted_latex(&given, p.value.as_ref())
                    }
                    (Some(written), None) => value_latex(&written_latex(written), p.value.as_ref()),
                    (None, _) => String::new(),
                },
                unit: unit::latex_text(p.si_unit()),
                about: escape_latex(&p.about),
            })
            .collect();
        let (x0, v0) = match &d.initial {
            Some((a, b)) => (Some(a), Some(b)),
            None => (None, None),
        };
        let init_value = |t: &Term, given: &Option<Given>, exact: Option<&Expr>| {
            let written = match given {
                Some(g) => return converted_latex(&given_latex(g), exact),
                None => t
                    .expr
                    .as_num()
                    .and_then(exact_reading)
                    .unwrap_or_else(|| latex(&t.expr)),
            };
            value_latex(&written, exact)
        };
        let converted = m.parameters.iter().any(|p| p.given.is_some())
            || m.initial_position_given.is_some()
            || m.initial_velocity_given.is_some();
        let x0_sym = latex(&Expr::var(&format!("{q}0")));
        let v0_sym = latex(&Expr::var("v0"));
        let initial = vec![
            DataRow {
                symbol: format!("{x0_sym} = {}(0)", sym_latex(q, 0)),
                value: init_value(&m.initial_position, &m.initial_position_given, x0),
                unit: unit::latex_text(&m.coordinate.unit),
                about: "initial ".to_string()
                    + match m.coordinate.motion {
                        Motion::Translation => "position",
                        Motion::Rotation => "angle",
                    },
            },
            DataRow {
                symbol: format!("{v0_sym} = {}(0)", sym_latex(q, 1)),
                value: init_value(&m.initial_velocity, &m.initial_velocity_given, v0),
                unit: unit::latex_text(&unit::rate(&m.coordinate.unit)),
                about: "initial ".to_string()
                    + match m.coordinate.motion {
                        Motion::Translation => "velocity",
                        Motion::Rotation => "angular velocity",
                    },
            },
        ];

        let eom = eom_ctx(d);
        let standard = standard_ctx(d, &values_f64);

        // The general solution: the shared homogeneous step, then one block per case.
        let general_steps: Vec<(usize, &Step)> = d
            .steps
            .steps()
            .iter()
            .enumerate()
            .filter(|(_, s)| s.stage == Stage::General)
            .map(|(i, s)| (i + 1, s))
            .collect();
        let cite = cites_module(d);
        // A damped system shows each regime's homogeneous solution in its case.
        let homogeneous = general_steps
            .iter()
            .find(|(_, s)| s.rule == Rule::Homogeneous)
            .filter(|_| cite)
            .map(|(i, s)| step_ctx(*i, s, Target::Latex, cite));
        let (general_view, numeric_view) = if cite {
            (CaseView::Full, CaseView::Full)
        } else {
            (CaseView::DampedGeneral, CaseView::DampedNumeric)
        };
        let general = d
            .general
            .iter()
            .map(|c| {
                let steps: Vec<(usize, &Step)> = general_steps
                    .iter()
                    .filter(|(_, s)| s.condition.is_some() && s.condition == c.condition)
                    .copied()
                    .collect();
                case_ctx(&steps, Some(c), general_view, false)
            })
            .collect::<Vec<_>>();
        // With a single unconditional case, its steps carry no condition.
        let general = if d.general.len() == 1 && d.general[0].condition.is_none() {
            let steps: Vec<(usize, &Step)> = general_steps
                .iter()
                .filter(|(_, s)| !matches!(s.rule, Rule::Homogeneous | Rule::Check))
                .copied()
                .collect();
            vec![case_ctx(&steps, d.general.first(), general_view, false)]
        } else {
            general
        };
        // The case that the numbers select is worked out; the others are summarised.
        let applying = (cases == Cases::Applying && general.len() > 1)
            .then(|| d.applying_case())
            .flatten();
        let (general, selection, other_cases) = match applying {
            Some(i) => {
                let selection = selection_latex(d, &d.general[i]);
                let mut general = general;
                let chosen = general.remove(i);
                let others = general
                    .iter()
                    .map(|c| OtherCaseCtx::of(c, &chosen))
                    .collect();
                (vec![chosen], selection, others)
            }
            None => (general, None, Vec::new()),
        };

        let numeric_values = first_step(d, Stage::Numeric, Rule::Numeric)
            .map(|(i, s)| step_ctx(i, s, Target::Latex, cite));
        let numeric = d.numeric.as_ref().map(|case| {
            let steps: Vec<(usize, &Step)> = d
                .steps
                .steps()
                .iter()
                .enumerate()
                .filter(|(_, s)| {
                    s.stage == Stage::Numeric
                        && !matches!(
                            s.rule,
                            Rule::Numeric
                                | Rule::Check
                                | Rule::Beats
                                | Rule::Resonance
                                | Rule::Response
                                | Rule::SteadyState
                                | Rule::FrequencyRatio
                        )
                })
                .map(|(i, s)| (i + 1, s))
                .collect();
            let response_step = first_step(d, Stage::Numeric, Rule::Response);
            let (peak, peak_time) = match report {
                Some(r) => (
                    Some(decimal(r.peak_closed_form)),
                    Some(decimal(r.peak_closed_form_time)),
                ),
                None => (None, None),
            };
            let response = Row::new(
                format!("{}(t)", sym_latex(q, 0)),
                "=",
                latex(&case.response),
                response_step
                    .and_then(|(_, s)| s.cites)
                    .filter(|_| cite)
                    .map(escape_latex),
            );
            let response_decimal = decimal_response(&case.response)
                .map(|dec| Row::new(format!("{}(t)", sym_latex(q, 0)), "\\approx", dec, None));
            // An exact response longer than a few lines is shown by its decimals alone.
            let (response, response_decimal) = match response_decimal {
                Some(dec) if response.lines.len() > MAX_EXACT_LINES + 1 => (
                    Row {
                        tag: response.tag,
                        ..dec
                    },
                    None,
                ),
                other => (response, other),
            };
            NumericCtx {
                case: case_ctx(&steps, Some(case), numeric_view, true),
                response,
                response_decimal,
                split_below: false,
                peak,
                peak_time,
                x0: x0.map(constant_latex).unwrap_or_default(),
                v0: v0.map(constant_latex).unwrap_or_default(),
            }
        });

        // The transient and steady state below show the response's decimals, split; the
        // total response then shows its exact form alone.
        let steady = steady_ctx(d);
        let mut numeric = numeric;
        // A response too long for its exact form is already shown by its decimals; it is then
        // named as the sum of the parts below instead of being written out twice.
        if let (Some(n), Some(st)) = (numeric.as_mut(), steady.as_ref()) {
            if !st.split.is_empty() {
                n.response_decimal = None;
                if n.response.rel == "\\approx" {
                    let parts: Vec<&str> = st.split.iter().map(|r| r.lhs.as_str()).collect();
                    n.response = Row {
                        tag: n.response.tag.take(),
                        ..Row::new(n.response.lhs.clone(), "=", parts.join(" + "), None)
                    };
                    n.split_below = true;
                }
            }
        }

        let beats = d.beats.as_ref().map(|b| {
            let step = first_step(d, Stage::Numeric, Rule::Beats);
            let period = |e: &Expr| constant_latex(e);
            BeatsCtx {
                // The first equation is (13), the first number of the step's range.
                rows: step
                    .map(|(_, s)| {
                        let first = s.cites.and_then(|c| c.split(['–', '-', ',']).next());
                        rows(&s.equations[..s.equations.len().min(1)], first)
                    })
                    .unwrap_or_default(),
                envelope: latex(&b.envelope),
                carrier: latex(&b.carrier),
                amplitude: constant_latex(&b.amplitude),
                carrier_period: period(&b.carrier_period),
                envelope_period: period(&b.envelope_period),
                beat_period: period(&b.beat_period),
                tag: step.and_then(|(_, s)| s.cites).map(escape_latex),
            }
        });
        let growth = d.growth.as_ref().map(|g| GrowthCtx {
            rate: constant_latex(&g.rate),
            envelope: latex(&g.envelope),
            tag: first_step(d, Stage::Numeric, Rule::Resonance)
                .and_then(|(_, s)| s.cites)
                .map(escape_latex),
        });

        let plot = plot_ctx(d, report);
        let verification = report.map(verify_ctx);
        let missing = m
            .missing_values()
            .iter()
            .map(|s| latex(&Expr::var(s)))
            .collect();
        WorkedExample {
            sketch: SketchCtx::new(d),
            fourier: fourier_ctx(d),
            title: escape_latex(&m.title),
            file: escape_latex(&m.file),
            name: escape_latex(&m.name),
            q: sym_latex(q, 0),
            qdot: sym_latex(q, 1),
            qddot: sym_latex(q, 2),
            wn: d
                .standard
                .omega_n_value
                .as_ref()
                .map(latex)
                .unwrap_or_default(),
            x0_sym,
            v0_sym,
            unit: unit::latex_text(&m.coordinate.unit),
            rate_unit: unit::latex_text(&unit::rate(&m.coordinate.unit)),
            rotation: m.coordinate.motion == Motion::Rotation,
            energy: matches!(m.system, System::Energy { .. }),
            small_angle: m.approximation == Approximation::SmallAngle,
            has_numbers: d.numeric.is_some(),
            missing,
            duration: decimal(m.duration),
            data,
            initial,
            converted,
            eom,
            standard,
            homogeneous,
            general,
            selection,
            other_cases,
            numeric_values,
            numeric,
            beats,
            growth,
            damping: damping_ctx(d),
            damping_zeta: d
                .damping
                .as_ref()
                .and_then(|z| z.zeta_value.as_ref())
                .map(constant_latex)
                .unwrap_or_default(),
            numeric_regime: regime_id(d.numeric.as_ref().map_or(Regime::Undamped, |c| c.regime)),
            exponential_drive: d
                .general
                .iter()
                .chain(&d.numeric)
                .any(|c| c.frequencies.iter().any(|f| !f.rate.is_zero())),
            steady,
            ratios: ratios_ctx(d),
            plot,
            verification,
            verify_error: verify_error.map(|e| prose_latex(&e)),
        }
    }
}

/// The LaTeX of a row of the Lagrange step named for a partial derivative (`dT/dq'` gives
/// `\frac{\partial T}{\partial \dot{q}}`).
pub(super) fn lagrange_label(name: &str, q: &str) -> Option<String> {
    let p = Partial::named(name, q)?;
    let x = sym_latex(q, u8::from(p.velocity));
    let partial = format!("\\frac{{\\partial {}}}{{\\partial {x}}}", p.energy);
    Some(if p.time_derivative {
        format!("\\frac{{d}}{{dt}} {partial}")
    } else {
        partial
    })
}

pub(super) fn eom_ctx(d: &Derivation) -> EomCtx {
    let m = &d.model;
    let q = &m.coordinate.symbol;
    let (inertia, terms, forces) = match &m.system {
        System::Balance { inertia, terms } => (
            latex(&inertia.expr),
            terms.iter().map(labelled).collect(),
            Vec::new(),
        ),
        System::Energy { forces, .. } => (
            String::new(),
            Vec::new(),
            forces.iter().map(labelled).collect(),
        ),
    };
    let (mut kinetic, mut potential, mut generalised) =
        (String::new(), String::new(), String::new());
    let dissipation = match &m.system {
        System::Energy {
            dissipation: Some(d),
            ..
        } => Some(latex(&d.expr)),
        _ => None,
    };
    let mut lagrange = Vec::new();
    if let Some((_, s)) = first_step(d, Stage::Model, Rule::Lagrange) {
        for e in &s.equations {
            let mut r = row(e);
            match e.lhs.as_sym().map(|n| n.name()) {
                Some("T") => kinetic = r.rhs,
                Some("V") => potential = r.rhs,
                Some("Q") => generalised = r.rhs,
                Some(name) => {
                    if let Some(label) = lagrange_label(name, q) {
                        r.lhs = label;
                    }
                    lagrange.push(r);
                }
                None => lagrange.push(r),
            }
        }
    }
    let product_to_sum = first_step(d, Stage::Model, Rule::ProductToSum).map(|(_, s)| s);
    let linear_cite = first_step(d, Stage::Model, Rule::EquationOfMotion)
        .and_then(|(_, s)| s.cites)
        .filter(|_| cites_module(d));
    let lagrange = pair_short_rows(lagrange);
    EomCtx {
        acceleration: sym_latex(q, 2),
        inertia,
        terms,
        lagrange,
        dissipation,
        kinetic,
        potential,
        generalised,
        original: row(&d.eom.original),
        forces,
        approximated: d
            .eom
            .approximated
            .iter()
            .map(|a| ApproxCtx {
                label: escape_latex(&a.label),
                before: latex(&a.before),
                after: latex(&a.after),
            })
            .collect(),
        linear: rows(std::slice::from_ref(&d.eom.linear), linear_cite).remove(0),
        rates: m.rates.iter().map(latex).collect(),
        motions: m
            .prescribed
            .iter()
            .map(|p| MotionCtx {
                name: latex(&Expr::var(&p.name)),
                expr: latex(&p.expr),
                about: if p.about.is_empty() {
                    "motion".to_string()
                } else {
                    escape_latex(&p.about)
                },
            })
            .collect(),
        product_to_sum: product_to_sum
            .map(|s| s.equations.iter().map(row).collect())
            .unwrap_or_default(),
        product_to_sum_text: product_to_sum
            .map(|s| sentence(&Latex, &s.text))
            .unwrap_or_default(),
        prescribed: first_step(d, Stage::Model, Rule::PrescribedMotion)
            .map(|(_, s)| {
                s.equations
                    .iter()
                    .filter(|e| {
                        e.lhs
                            .as_sym()
                            .is_some_and(|y| m.prescribed.iter().any(|p| p.name == y.name()))
                    })
                    .map(row)
                    .collect()
            })
            .unwrap_or_default(),
    }
}

pub(super) fn standard_ctx(d: &Derivation, values: &BTreeMap<Symbol, f64>) -> StandardCtx {
    let s = &d.standard;
    let equation = first_step(d, Stage::Model, Rule::StandardForm)
        .map(|(_, st)| rows(&st.equations, st.cites.filter(|_| cites_module(d))))
        .unwrap_or_default();
    let numeric = first_step(d, Stage::Numeric, Rule::Check)
        .map(|(_, st)| rows(&st.equations, None))
        .and_then(|mut r| (!r.is_empty()).then(|| r.remove(0)));
    let wn = s.omega_n_value.as_ref();
    let wn_f = wn.and_then(Expr::to_f64);
    let amplitudes = s
        .amplitudes
        .iter()
        .map(|a| {
            let mut r = row(a);
            if let Ok(v) = a.rhs.eval_f64(values) {
                if d.numeric.is_some() && v.is_finite() {
                    r.rhs_read = format!("{} = {}", r.rhs, decimal(v));
                }
            }
            r
        })
        .collect();
    let amplitudes = pair_short_rows(amplitudes);
    StandardCtx {
        divisor: latex(&d.eom.inertia),
        equation,
        omega_n_squared: latex(&s.omega_n_squared),
        omega_n: latex(&s.omega_n),
        omega_n_value: wn.map(constant_latex),
        frequency_hz: wn_f.map(|w| decimal(w / (2.0 * std::f64::consts::PI))),
        period: wn_f.map(|w| decimal(2.0 * std::f64::consts::PI / w)),
        amplitudes,
        numeric,
    }
}

pub(super) fn verify_ctx(r: &Report) -> VerifyCtx {
    let diff = if r.peak_original > 0.0 {
        100.0 * (r.peak_original - r.peak_linear).abs() / r.peak_original
    } else {
        0.0
    };
    VerifyCtx {
        passed: r.passed(),
        relative_tolerance: decimal(crate::verify::RELATIVE_TOLERANCE),
        points: r.samples.len(),
        tolerance: decimal(r.tolerance()),
        integrator_tolerance: decimal(r.integrator_tolerance),
        linear_max_error: decimal(r.linear_max_error),
        linear_max_error_time: decimal(r.linear_max_error_time),
        peak_closed_form: decimal(r.peak_closed_form),
        peak_closed_form_time: decimal(r.peak_closed_form_time),
        peak_linear: decimal(r.peak_linear),
        peak_linear_time: decimal(r.peak_linear_time),
        approximated: r.approximated,
        peak_original: decimal(r.peak_original),
        peak_original_time: decimal(r.peak_original_time),
        model_max_error: decimal(r.model_max_error),
        model_max_error_time: decimal(r.model_max_error_time),
        peak_difference_percent: number::parts(diff, 2).0,
        underestimates: r.peak_linear < r.peak_original,
    }
}

//! The cases of the general solution in the worked example: the one the file's numbers
//! select, written out, and the others in the compact "Other cases" section.

use super::*;

/// One case of the solution (a resonance outcome or a damping regime), with its steps.
#[derive(Debug, Serialize)]
pub(super) struct CaseCtx {
    /// The condition, LaTeX math.
    pub(super) condition: Option<String>,
    /// The damping regime (`undamped`, `underdamped`, `critically-damped`, `overdamped`).
    pub(super) regime: &'static str,
    /// True at exact resonance.
    pub(super) resonant: bool,
    /// The number of forcing frequencies (each gets its own guess).
    pub(super) groups: usize,
    /// The steps of the case (each with the frequency decision where the rule is
    /// `resonance-test`).
    pub(super) steps: Vec<CaseStep>,
}

#[derive(Debug, Serialize)]
pub(super) struct CaseStep {
    #[serde(flatten)]
    pub(super) step: StepCtx,
    /// The frequency decision of a `resonance-test` step.
    pub(super) frequency: Option<FreqCtx>,
    /// True for the `particular-solution` step that sums those of several forcing
    /// frequencies.
    pub(super) combined: bool,
    /// True when the step's equations would fill more than [`MAX_DISPLAY_LINES`] lines: the
    /// worked example then points to the step log instead of printing them.
    pub(super) long: bool,
}

/// The most display lines the worked example gives one step's equations.
pub(super) const MAX_DISPLAY_LINES: usize = 12;

/// The display lines `rows` take in the worked example; a row that cannot be broken and is
/// far wider than a line (a single long fraction) counts as more than a step may take.
pub(super) fn display_lines(rows: &[Row]) -> usize {
    rows.iter()
        .map(|r| {
            let width = visual_width(&r.lhs) + visual_width(&r.rhs_read);
            if r.lines.is_empty() && width > 1.25 * LINE_WIDTH {
                MAX_DISPLAY_LINES + 1
            } else {
                r.lines.len().max(1)
            }
        })
        .sum()
}

/// A constant too wide for its line (the exact form the core leaves unsimplified, often with
/// `pi`) is shown by its decimal alone. In an aligned block the widest left side counts for every row.
pub(super) fn fit_constants(rows: &mut [Row], equations: &[Equation]) {
    let lhs = rows
        .iter()
        .map(|r| visual_width(&r.lhs))
        .fold(0.0, f64::max);
    for (r, e) in rows.iter_mut().zip(equations) {
        if !is_constant(&e.rhs) || lhs + visual_width(&r.rhs_read) <= CONSTANT_WIDTH {
            continue;
        }
        if let Some(v) = e.rhs.to_f64() {
            r.rel = "\\approx";
            r.rhs_read = decimal(v);
            r.lines = Vec::new();
            r.whole = false;
        }
    }
}

/// The most lines an exact expression of time gets in the worked example's numbers.
pub(super) const MAX_EXACT_LINES: usize = 2;

/// With the numbers, an expression of time whose exact coefficients would take more than
/// [`MAX_EXACT_LINES`] lines (a particular solution over `400 π^2 - 553`) is shown with its
/// coefficients as decimals; the exact form is in the step log.
pub(super) fn fit_responses(rows: &mut [Row], equations: &[Equation]) {
    for (r, e) in rows.iter_mut().zip(equations) {
        if r.lines.len() <= MAX_EXACT_LINES {
            continue;
        }
        if let Some(dec) = decimal_response(&e.rhs) {
            let (lines, whole) = equation_lines(&r.lhs, "\\approx", &dec);
            r.rel = "\\approx";
            r.rhs_read = dec;
            r.lines = lines;
            r.whole = whole;
        }
    }
}

/// The widest `lhs = constant` line shown exactly (in the units of [`visual_width`]).
pub(super) const CONSTANT_WIDTH: f64 = LINE_WIDTH - 10.0;

/// `= exact \approx decimal` for a constant that fits [`CONSTANT_WIDTH`], else
/// `\approx decimal`: the relation and the value of an aligned row.
pub(super) fn constant_relation(lhs: &str, e: &Expr) -> String {
    let exact = constant_latex(e);
    match e.to_f64() {
        Some(v) if visual_width(lhs) + visual_width(&exact) > CONSTANT_WIDTH => {
            format!("\\approx {}", decimal(v))
        }
        _ => format!("= {exact}"),
    }
}

/// A constant whose exact form is shown elsewhere, by its decimal: `= 0.01` where that is
/// exact, `\approx 0.282429` otherwise.
pub(super) fn decimal_relation(e: &Expr) -> String {
    if let Some(dec) = e.as_num().and_then(exact_reading) {
        return format!("= {dec}");
    }
    match e.to_f64() {
        Some(v) => format!("\\approx {}", decimal(v)),
        None => format!("= {}", latex(e)),
    }
}

/// How much of a case the worked example shows.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum CaseView {
    /// Every step (undamped).
    Full,
    /// Damped, with the numbers: the substitution is folded into the matching of
    /// coefficients (its left side is one long line).
    DampedNumeric,
    /// Damped, in symbols: also without the solved constants and the response, which the
    /// core leaves unsimplified and far too long for a page (they are in the step log).
    DampedGeneral,
}

pub(super) fn case_ctx(
    steps: &[(usize, &Step)],
    case: Option<&Case>,
    view: CaseView,
    numeric: bool,
) -> CaseCtx {
    let cite = view == CaseView::Full;
    let mut freqs = case.map(|c| c.frequencies.iter()).into_iter().flatten();
    let groups = case.map_or(0, |c| c.frequencies.len());
    let mut seen_particular = 0;
    let shown = |s: &Step| match view {
        CaseView::Full => true,
        // The general case above already says why no forcing term resonates and what the
        // guess is; with the numbers the coefficients follow at once.
        CaseView::DampedNumeric => !matches!(
            s.rule,
            Rule::Substitute | Rule::ResonanceTest | Rule::GuessParticular
        ),
        CaseView::DampedGeneral => !matches!(s.rule, Rule::Substitute | Rule::Response),
    };
    let steps = steps
        .iter()
        .filter(|(_, s)| shown(s))
        .map(|(i, s)| {
            if s.rule == Rule::ParticularSolution {
                seen_particular += 1;
            }
            let mut step = step_ctx(*i, s, Target::Latex, cite);
            if view != CaseView::Full {
                fit_constants(&mut step.rows, &s.equations);
            }
            if numeric {
                fit_responses(&mut step.rows, &s.equations);
            }
            let long = display_lines(&step.rows) > MAX_DISPLAY_LINES;
            if s.rule == Rule::InitialConditions && (long || view == CaseView::DampedGeneral) {
                // The two equations for A_1 and A_2, not their long solution.
                step.rows.truncate(2);
            }
            CaseStep {
                long,
                step,
                frequency: if s.rule == Rule::ResonanceTest {
                    freqs.next().map(freq_ctx)
                } else {
                    None
                },
                // solve records one particular solution per frequency, then their sum.
                combined: groups > 1
                    && s.rule == Rule::ParticularSolution
                    && seen_particular > groups,
            }
        })
        .collect::<Vec<CaseStep>>();
    // Constants too long to show: the sentence that says so covers the response too.
    let constants_long = steps
        .iter()
        .any(|c| c.long && c.step.rule == Rule::InitialConditions.id());
    let steps = steps
        .into_iter()
        .filter(|c| !(constants_long && c.step.rule == Rule::Response.id()))
        .collect();
    CaseCtx {
        condition: case.and_then(|c| c.condition.as_ref()).map(condition_latex),
        regime: regime_id(case.map_or(Regime::Undamped, |c| c.regime)),
        resonant: case.is_some_and(|c| c.resonant),
        groups,
        steps,
    }
}

/// A case of the general solution that the file's numbers do not select: its condition and
/// its result (the homogeneous solution of its regime, when damped, and the particular
/// solution).
#[derive(Debug, Serialize)]
pub(super) struct OtherCaseCtx {
    /// The condition, LaTeX math.
    pub(super) condition: String,
    /// The damping regime id.
    pub(super) regime: &'static str,
    /// True at exact resonance.
    pub(super) resonant: bool,
    /// The result.
    pub(super) rows: Vec<Row>,
    /// True when the particular solution is that of the case worked out (`rows` then hold
    /// the homogeneous solution alone).
    pub(super) same_particular: bool,
}

impl OtherCaseCtx {
    /// The short form of a fully built case, beside the case `chosen` that is worked out.
    pub(super) fn of(case: &CaseCtx, chosen: &CaseCtx) -> OtherCaseCtx {
        let rows_of = |case: &CaseCtx, rule: &str| {
            case.steps
                .iter()
                .rev()
                .find(|s| s.step.rule == rule)
                .map(|s| s.step.rows.clone())
                .unwrap_or_default()
        };
        let particular = rows_of(case, "particular-solution");
        let same_particular = !particular.is_empty()
            && case.regime != "undamped"
            && particular
                .iter()
                .map(|r| &r.rhs)
                .eq(rows_of(chosen, "particular-solution")
                    .iter()
                    .map(|r| &r.rhs));
        let mut rows = rows_of(case, "homogeneous");
        if !same_particular {
            rows.extend(particular);
        }
        OtherCaseCtx {
            condition: case.condition.clone().unwrap_or_default(),
            regime: case.regime,
            resonant: case.resonant,
            rows,
            same_particular,
        }
    }
}

/// Why the file's numbers select the case `case`: the damping ratio against 1 and each
/// forcing frequency against the natural frequency, with the numbers, as LaTeX prose.
pub(super) fn selection_latex(d: &Derivation, case: &Case) -> Option<String> {
    let numeric = d.numeric.as_ref()?;
    let mut facts = Vec::new();
    if let Some(zeta) = d.damping.as_ref().and_then(|z| z.zeta_value.as_ref()) {
        let rel = match numeric.regime {
            Regime::Underdamped => "<",
            Regime::CriticallyDamped => "=",
            Regime::Overdamped => ">",
            Regime::Undamped => return None,
        };
        let zeta = constant_latex(zeta);
        facts.push(if rel == "=" && zeta == "1" {
            "$\\zeta = 1$".to_string()
        } else {
            format!("$\\zeta = {zeta} {rel} 1$")
        });
    } else {
        let wn = d.standard.omega_n_value.as_ref()?;
        let values = d.model.values();
        // The frequencies as the file writes them: those of the case without resonance (a
        // resonant case writes its frequency as omega_n).
        let written = d
            .general
            .iter()
            .min_by_key(|c| c.frequencies.iter().filter(|f| f.multiplicity > 0).count())
            .unwrap_or(case);
        for (general, number) in written.frequencies.iter().zip(&numeric.frequencies) {
            if number.frequency.is_zero() {
                continue;
            }
            let symbol = &general.frequency;
            let written = if symbol.subs(&values) == *symbol {
                String::new()
            } else {
                format!("{} = ", latex(symbol))
            };
            facts.push(if number.multiplicity > 0 {
                format!("${written}\\omega_{{n}} = {}$", constant_latex(wn))
            } else {
                format!(
                    "${written}{} \\ne \\omega_{{n}} = {}$",
                    constant_latex(&number.frequency),
                    constant_latex(wn)
                )
            });
        }
    }
    if facts.is_empty() {
        return None;
    }
    Some(facts.join(" and "))
}

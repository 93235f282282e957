//! From a [`Model`] to a complete [`Derivation`]: the balance (Newton or Euler) or Lagrange's
//! equation, the small-angle linearisation, the collected equation of motion, the standard
//! form, and the solution (general symbolic form first, then the file's numbers), with every
//! step recorded as it happens.
//!
//! **Invariant:** derive does no parsing and no IO; it reads the `Model` and writes `Expr`s.

mod beats;
mod damping;
mod periodic;
mod ratios;
mod sketch;
mod sweep;

pub use beats::{Beats, Growth, BEATS_RELATIVE_DETUNING};
pub use damping::{Damping, SteadyState};
pub use periodic::{Fourier, FourierTerm};
pub use ratios::{FrequencyRatio, FrequencyRatios, RatioKind};
pub use sketch::{sketch, Sketch};
pub use sweep::{sweep, Sweep, SweepPoint};

use crate::expr::{Expr, Symbol};
use crate::model::{Approximation, Model, Motion, System, Term};
use crate::parse::Span;
use crate::sentence;
use crate::solve::quasi::QuasiPolynomial;
use crate::solve::{self, Case, Problem, SolveError};
use crate::steps::lagrange::Partial;
use crate::steps::{Equation, Formula, Inline, Op, Rule, Sentence, Stage, StepLog};
use std::collections::BTreeMap;

/// Why a model has no derivation.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum DeriveError {
    /// A nonlinear term without the small-angle approximation.
    #[error("the term `{label}` ({term}) is nonlinear in {coordinate}")]
    Nonlinear {
        /// The term's label.
        label: String,
        /// The term as printed.
        term: String,
        /// The coordinate.
        coordinate: String,
        /// Where the term is in the file.
        span: Option<Span>,
    },
    /// A forcing term outside the family undetermined coefficients handles.
    #[error(
        "the term `{label}` ({term}) is not a forcing that undetermined coefficients can handle"
    )]
    UnsupportedForcing {
        /// The term's label.
        label: String,
        /// The term as printed.
        term: String,
        /// Where the term is in the file.
        span: Option<Span>,
    },
    /// The coefficient of the second derivative vanishes.
    #[error("the inertia (the coefficient of {0}'') is zero, so there is no equation of motion")]
    ZeroInertia(String),
    /// The inertia coefficient is negative.
    #[error("the inertia (the coefficient of {coordinate}'') is {value}, which is not positive")]
    NegativeInertia {
        /// The coordinate.
        coordinate: String,
        /// The coefficient with the numbers.
        value: String,
    },
    /// `c/a <= 0`.
    #[error("there is no restoring stiffness: omega_n^2 = {0} is not positive")]
    NoRestoringForce(String),
    /// A velocity term that adds energy: the coefficient of `q'` in the standard form is
    /// negative, so the free motion grows instead of decaying.
    #[error("the damping adds energy: the coefficient of {coordinate}' in the standard form is {value}, which is negative")]
    NegativeDamping {
        /// The coordinate.
        coordinate: String,
        /// The coefficient of `q'` in the standard form, with the numbers.
        value: String,
        /// The label of the term that pushes along the velocity, if one term does.
        label: Option<String>,
        /// That term with the opposite sign, as a suggestion.
        suggestion: Option<String>,
        /// Where that term is in the file.
        span: Option<Span>,
    },
    /// Coefficients that depend on time or on the coordinate.
    #[error("the coefficient `{coefficient}` depends on time or on the coordinate; only constant coefficients are supported")]
    VariableCoefficient {
        /// The coefficient.
        coefficient: String,
        /// The term that makes it vary, where it is in the file.
        span: Option<Span>,
    },
    /// The second derivative enters nonlinearly.
    #[error("the equation is not linear in the second derivative: `{0}`")]
    NotSolvableForAcceleration(String),
    /// The solver refused.
    #[error("{0}")]
    Solve(#[from] SolveError),
    /// An operation of the symbolic core failed.
    #[error("{0}")]
    Op(#[from] crate::expr::OpError),
    /// The self-check found a nonzero residual (a bug; never expected).
    #[error("internal error: the solution does not satisfy {0}")]
    CheckFailed(String),
}

impl DeriveError {
    /// Where the fault is in the file, if known.
    pub fn span(&self) -> Option<Span> {
        match self {
            DeriveError::Nonlinear { span, .. }
            | DeriveError::UnsupportedForcing { span, .. }
            | DeriveError::NegativeDamping { span, .. }
            | DeriveError::VariableCoefficient { span, .. } => *span,
            _ => None,
        }
    }

    /// A few words on the text at [`span`](Self::span), shown after the carets of the report;
    /// `None` for the errors that have no span.
    pub fn label(&self) -> Option<String> {
        match self {
            DeriveError::Nonlinear {
                coordinate,
                span: Some(_),
                ..
            } => Some(format!("not linear in {coordinate}")),
            DeriveError::UnsupportedForcing { span: Some(_), .. } => {
                Some("not a polynomial times an exponential and a sinusoid of t".into())
            }
            DeriveError::NegativeDamping {
                coordinate,
                span: Some(_),
                ..
            } => Some(format!("pushes along the velocity {coordinate}'")),
            DeriveError::VariableCoefficient { span: Some(_), .. } => {
                Some("a coefficient that changes with time".into())
            }
            _ => None,
        }
    }

    /// A suggestion for the user, if one is known.
    pub fn help(&self) -> Option<String> {
        match self {
            DeriveError::Nonlinear { .. } => Some(
                "add `approximation = \"small-angle\"` at the top of the file to linearise about 0; a forcing term must be free of the coordinate (a polynomial in t times exp(a*t) times cos(w*t) or sin(w*t))"
                    .into(),
            ),
            DeriveError::UnsupportedForcing { .. } => Some(
                "a forcing term may be a polynomial in t times exp(a*t) times cos(w*t) or sin(w*t), any factor left out (a constant, t^2, exp(-t/tau), t*sin(w*t)), and sums of those".into(),
            ),
            DeriveError::VariableCoefficient { .. } => Some(
                "the inertia, damping and stiffness must be constants; a forcing term may be a polynomial in t times exp(a*t) times cos(w*t) or sin(w*t), free of the coordinate".into(),
            ),
            DeriveError::ZeroInertia(_) => Some("give the mass or moment of inertia a nonzero value".into()),
            DeriveError::NoRestoringForce(_) => Some(
                "check the signs of the restoring terms: a spring acting against the motion is `-k*x`".into(),
            ),
            DeriveError::NegativeInertia { .. } => {
                Some("give the mass or moment of inertia a positive value".into())
            }
            DeriveError::NegativeDamping {
                label,
                suggestion,
                coordinate,
                ..
            } => Some(match (label, suggestion) {
                (Some(label), Some(suggestion)) => format!(
                    "a damper acts against the velocity: did you mean `{suggestion}` for the term `{label}`?"
                ),
                _ => format!(
                    "a damper acts against the velocity: its force is `-c*{coordinate}'` with c > 0"
                ),
            }),
            _ => None,
        }
    }
}

/// A term changed by the small-angle approximation.
#[derive(Clone, Debug)]
pub struct Approximated {
    /// The term's label.
    pub label: String,
    /// Before.
    pub before: Expr,
    /// After.
    pub after: Expr,
}

/// The equation of motion, before and after approximation, and collected.
#[derive(Clone, Debug)]
pub struct EquationOfMotion {
    /// As the balance or Lagrange's equation gives it, before any approximation.
    pub original: Equation,
    /// `original.lhs - original.rhs`, zero along a motion (used by the numerical check).
    pub original_residual: Expr,
    /// The terms that the approximation changed.
    pub approximated: Vec<Approximated>,
    /// `a q'' + b q' + c q = F(t)`.
    pub linear: Equation,
    /// `a`.
    pub inertia: Expr,
    /// `b`.
    pub damping: Expr,
    /// `c`.
    pub stiffness: Expr,
    /// `F(t)`.
    pub forcing: Expr,
}

/// The standard form `q'' + omega_n^2 q = f(t)`, symbolic and, where the file gives all
/// values, numeric.
#[derive(Clone, Debug)]
pub struct StandardForm {
    /// `omega_n^2 = c / a`.
    pub omega_n_squared: Expr,
    /// `omega_n`.
    pub omega_n: Expr,
    /// `f(t) = F(t) / a`.
    pub forcing: Expr,
    /// The abbreviations for the forcing amplitudes, e.g. `f0 = F0/m`.
    pub amplitudes: Vec<Equation>,
    /// `omega_n` with the file's numbers.
    pub omega_n_value: Option<Expr>,
    /// `f(t)` with the file's numbers.
    pub forcing_value: Option<Expr>,
}

/// Everything derived from one file.
#[derive(Clone, Debug)]
pub struct Derivation {
    /// The model.
    pub model: Model,
    /// The equation of motion.
    pub eom: EquationOfMotion,
    /// The standard form.
    pub standard: StandardForm,
    /// The textbook's general solution, one case per resonance outcome.
    pub general: Vec<Case>,
    /// The solution with the file's numbers (absent when a parameter has no value).
    pub numeric: Option<Case>,
    /// `q(0)` and `q'(0)` with numbers.
    pub initial: Option<(Expr, Expr)>,
    /// The product form near resonance, where it applies.
    pub beats: Option<Beats>,
    /// The growing envelope at exact resonance, where it applies.
    pub growth: Option<Growth>,
    /// The damping ratio, regime and damped frequency (absent without a `q'` term).
    pub damping: Option<Damping>,
    /// The steady state as amplitude and phase per forcing frequency (damped systems).
    pub steady: Vec<SteadyState>,
    /// The transmissibilities of a base-excited system or the normalised amplitude of an
    /// unbalance-driven one, as functions of the frequency ratio (left out of the JSON for
    /// any other forcing).
    pub ratios: Option<FrequencyRatios>,
    /// A `[drive]` waveform's Fourier series and the response harmonic by harmonic (left out
    /// of the JSON without a drive).
    pub fourier: Option<Fourier>,
    /// Every step, in order.
    pub steps: StepLog,
}

impl Derivation {
    /// The response with numbers, if every parameter has a value.
    pub fn response(&self) -> Option<&Expr> {
        self.numeric.as_ref().map(|c| &c.response)
    }

    /// The index of the general case that the file's numbers select: the one with the
    /// numeric case's damping regime and, for each forcing frequency (with the file's values
    /// substituted), the numeric case's resonance multiplicity. `None` without numbers or
    /// when no general case matches.
    pub fn applying_case(&self) -> Option<usize> {
        let numeric = self.numeric.as_ref()?;
        // With a `[drive]` the general case solves one representative harmonic
        // `n omega_0`: it applies when the numbers make some harmonic resonant exactly when
        // its own multiplicity says so.
        if let Some(f) = &self.fourier {
            let resonant = f.terms.iter().any(|t| t.resonant);
            let representative = Expr::mul([Expr::var("n"), Expr::var("omega_0")]);
            return self.general.iter().position(|c| {
                c.regime == numeric.regime
                    && c.frequencies.iter().any(|fr| {
                        fr.frequency == representative && (fr.multiplicity > 0) == resonant
                    })
            });
        }
        let mut values = self.model.values();
        // A resonant case writes its frequency as omega_n.
        values.insert(Symbol::new("omega_n"), self.standard.omega_n_value.clone()?);
        // A case at a damped root writes its exponent in zeta and omega_d.
        if let Some(d) = &self.damping {
            if let Some(z) = &d.zeta_value {
                values.insert(Symbol::new("zeta"), z.clone());
            }
            if let Some(wd) = &d.omega_d_value {
                values.insert(Symbol::new("omega_d"), wd.clone());
            }
        }
        let same = |a: &Expr, b: &Expr| Expr::sub(a, &b.subs(&values)).together().is_zero();
        let multiplicity = |g: &crate::solve::FrequencyCase| {
            numeric
                .frequencies
                .iter()
                .find(|f| same(&f.frequency, &g.frequency) && same(&f.rate, &g.rate))
                .map(|f| f.multiplicity)
        };
        self.general.iter().position(|c| {
            c.regime == numeric.regime
                && c.frequencies.len() == numeric.frequencies.len()
                && c.frequencies
                    .iter()
                    .all(|f| multiplicity(f) == Some(f.multiplicity))
        })
    }
}

/// Derives the equation of motion and its solution.
pub fn derive(model: &Model) -> Result<Derivation, DeriveError> {
    derive_model(model.clone())
}

/// The sentence of the `unit-conversion` step: each value the file gives in a unit other than
/// SI, as given and in SI (`E = 200 GPa = 2e11 Pa`), with a decimal where the SI value is not
/// one; `None` when every value is SI.
fn conversions(model: &Model) -> Option<Sentence> {
    use crate::model::Given;
    use crate::steps::{Formula, Op, Operand};
    let q = &model.coordinate.symbol;
    let given = model
        .parameters
        .iter()
        .filter_map(|p| Some((Expr::var(&p.name), p.given.as_ref()?, p.value.as_ref()?)))
        .chain(
            [
                (
                    format!("{q}0"),
                    &model.initial_position_given,
                    &model.initial_position,
                ),
                (
                    "v0".to_string(),
                    &model.initial_velocity_given,
                    &model.initial_velocity,
                ),
            ]
            .into_iter()
            .filter_map(|(name, g, t)| Some((Expr::var(&name), g.as_ref()?, &t.expr))),
        )
        .collect::<Vec<(Expr, &Given, &Expr)>>();
    if given.is_empty() {
        return None;
    }
    let quantity = |o: Operand, unit: &str| Operand::Quantity(Box::new(o), unit.to_string());
    let mut text = sentence!["The values given in units other than SI are converted exactly to SI, in which every result below is: "];
    for (i, (lhs, g, si)) in given.iter().enumerate() {
        if i > 0 {
            text = text.and(if i + 1 == given.len() { " and " } else { ", " });
        }
        let mut f = Formula::rel(
            lhs.clone(),
            Op::Eq,
            quantity(Operand::Expr(g.value.clone()), &g.unit),
        )
        .then(Op::Eq, quantity(Operand::Expr((*si).clone()), &g.si_unit));
        let exact_decimal = si.as_num().and_then(crate::format::number::exact).is_some();
        if !exact_decimal {
            if let Some(v) = si.to_f64() {
                f = f.then(Op::Approx, quantity(Operand::Decimal(v), &g.si_unit));
            }
        }
        text = text.and(f);
    }
    Some(text.and("."))
}

/// [`derive()`], taking the model (which the derivation keeps) rather than copying it.
pub fn derive_model(owned: Model) -> Result<Derivation, DeriveError> {
    let model = &owned;
    let mut log = StepLog::new();
    log.set_stage(Stage::Model);
    let q = &model.coordinate.symbol;
    let qs = [
        model.coordinate.symbol_with(0),
        model.coordinate.symbol_with(1),
        model.coordinate.symbol_with(2),
    ];
    let qe: Vec<Expr> = qs.iter().cloned().map(Expr::sym).collect();

    // 0. The values given in units other than SI, converted (everything below is SI), and the
    // assumption the file's plain frequencies rest on, stated before anything uses them.
    if let Some(text) = conversions(model) {
        log.push(Rule::UnitConversion, text, Vec::new());
    }
    if !model.rates.is_empty() {
        let mut text = sentence!["The time in "];
        for (i, r) in model.rates.iter().enumerate() {
            if i > 0 {
                text = text.and(if i + 1 == model.rates.len() {
                    " and "
                } else {
                    ", "
                });
            }
            text = text.and(r);
        }
        text = text.and(
            " is multiplied by a plain number, which is read as a frequency in rad/s (a rate in 1/s), so that the argument of the sinusoid is dimensionless.",
        );
        log.push(Rule::PlainRate, text, Vec::new());
    }

    // 0b. A `[drive]` waveform: its Fourier series, as one more term of the balance (or one
    // more generalised force) from here on.
    let expanded = periodic::expand(model, &mut log);
    let (model, series) = match &expanded {
        Some((working, series)) => (working, series.as_slice()),
        None => (model, &[][..]),
    };

    // 1. The balance or Lagrange's equation, as labelled pieces of `lhs = rhs`, with the
    // prescribed motions substituted: after the balance as the file writes it, and into the
    // energies before Lagrange's equation differentiates them (a motion of t has a total
    // time derivative of its own).
    let prescribed = prescribed_values(model)?;
    let motions: BTreeMap<Symbol, Expr> = prescribed.iter().cloned().collect();
    let substitute = |t: &mut Term| t.expr = t.expr.subs(&motions);
    let (lhs_terms, rhs_terms) = match &model.system {
        System::Balance { .. } => {
            let (mut l, mut r) = equation_pieces(model, &qs, &mut log)?;
            if !prescribed.is_empty() {
                l.iter_mut().chain(&mut r).for_each(substitute);
                record_prescribed(model, &prescribed, Some((&l, &r)), &mut log);
            }
            (l, r)
        }
        System::Energy { .. } if !prescribed.is_empty() => {
            record_prescribed(model, &prescribed, None, &mut log);
            let mut substituted = model.clone();
            substituted
                .system
                .terms_mut()
                .into_iter()
                .for_each(substitute);
            equation_pieces(&substituted, &qs, &mut log)?
        }
        System::Energy { .. } => equation_pieces(model, &qs, &mut log)?,
    };
    let join = |ts: &[Term]| Expr::add(ts.iter().map(|t| t.expr.clone()).collect::<Vec<_>>());
    let original = Equation::new(join(&lhs_terms), join(&rhs_terms));
    let original_residual = Expr::sub(&original.lhs, &original.rhs);

    // 2. Linearise, or insist on linearity.
    let mut approximated = Vec::new();
    let (lhs_lin, rhs_lin) = match model.approximation {
        Approximation::SmallAngle => {
            let mut lin = |ts: &[Term]| -> Result<Vec<Term>, DeriveError> {
                ts.iter()
                    .map(|t| {
                        let after = t.expr.series(&qs, 1)?;
                        if after != t.expr {
                            approximated.push(Approximated {
                                label: t.label.clone(),
                                before: t.expr.clone(),
                                after: after.clone(),
                            });
                        }
                        Ok(Term {
                            expr: after,
                            ..t.clone()
                        })
                    })
                    .collect()
            };
            let l = lin(&lhs_terms)?;
            let r = lin(&rhs_terms)?;
            let changes: Vec<Equation> = approximated
                .iter()
                .map(|a| Equation::new(a.before.clone(), a.after.clone()))
                .collect();
            let qv = Expr::sym(qs[0].clone());
            let text = if approximated.is_empty() {
                sentence![
                    "The small-angle approximation changes nothing: the equation is already linear in ",
                    qv,
                    "."
                ]
            } else {
                let mut text = sentence![
                    "For small angles, ",
                    Formula::rel(Expr::sin(qv.clone()), Op::Approx, &qv),
                    " and ",
                    Formula::rel(Expr::cos(qv.clone()), Op::Approx, Expr::one()),
                    " (a first-order Taylor expansion about ",
                    Formula::rel(&qv, Op::Eq, Expr::zero()),
                    ", jointly in ",
                    &qv,
                    " and its derivatives); this changes the "
                ];
                for (i, a) in approximated.iter().enumerate() {
                    if i > 0 {
                        text = text.and(" and ");
                    }
                    text = text.and(Inline::Name(a.label.clone()));
                }
                text.and(if approximated.len() == 1 {
                    " term."
                } else {
                    " terms."
                })
            };
            log.push(Rule::SmallAngle, text, changes);
            (l, r)
        }
        Approximation::None => {
            for t in lhs_terms.iter().chain(&rhs_terms) {
                if !is_linear(&t.expr, &qs) {
                    return Err(DeriveError::Nonlinear {
                        label: t.label.clone(),
                        term: t.expr.to_string(),
                        coordinate: q.clone(),
                        span: Some(t.span),
                    });
                }
            }
            (lhs_terms.clone(), rhs_terms.clone())
        }
    };

    // A forcing term that multiplies sinusoids (or raises one to a power) becomes a sum of
    // harmonic terms by the product-to-sum identities.
    let mut rewritten = Vec::new();
    let mut to_sums = |ts: Vec<Term>| -> Vec<Term> {
        ts.into_iter()
            .map(|t| {
                if qs.iter().any(|s| t.expr.contains(s)) {
                    return t;
                }
                match solve::products_to_sums(&t.expr) {
                    Some(sum) => {
                        rewritten
                            .push((t.label.clone(), Equation::new(t.expr.clone(), sum.clone())));
                        Term { expr: sum, ..t }
                    }
                    None => t,
                }
            })
            .collect()
    };
    let (lhs_lin, rhs_lin) = (to_sums(lhs_lin), to_sums(rhs_lin));
    if !rewritten.is_empty() {
        let mut text = sentence!["The forcing term "];
        for (i, (label, _)) in rewritten.iter().enumerate() {
            if i > 0 {
                text = text.and(" and ");
            }
            text = text.and(Inline::Name(label.clone()));
        }
        let (a, b) = (Expr::var("A"), Expr::var("B"));
        let (sum, difference) = (Expr::add([a.clone(), b.clone()]), Expr::sub(&a, &b));
        let half = |f: Expr| Expr::mul([Expr::ratio(1, 2), f]);
        let identities = [
            (
                Expr::mul([Expr::cos(a.clone()), Expr::cos(b.clone())]),
                Expr::add([
                    half(Expr::cos(difference.clone())),
                    half(Expr::cos(sum.clone())),
                ]),
            ),
            (
                Expr::mul([Expr::sin(a.clone()), Expr::sin(b.clone())]),
                Expr::sub(
                    &half(Expr::cos(difference.clone())),
                    &half(Expr::cos(sum.clone())),
                ),
            ),
            (
                Expr::mul([Expr::sin(a), Expr::cos(b)]),
                Expr::add([half(Expr::sin(sum)), half(Expr::sin(difference))]),
            ),
        ];
        text = text.and(" multiplies sinusoids of the time; the product-to-sum identities ");
        let n = identities.len();
        for (i, (product, sum)) in identities.into_iter().enumerate() {
            if i > 0 {
                text = text.and(if i + 1 == n { " and " } else { ", " });
            }
            text = text.and(Formula::rel(product, Op::Eq, sum));
        }
        text = text.and(" write it as a sum of single sines and cosines, which undetermined coefficients solve frequency by frequency.");
        log.push(
            Rule::ProductToSum,
            text,
            rewritten.into_iter().map(|(_, e)| e).collect(),
        );
    }

    // Every term free of the coordinate is forcing: check it here, to point at it in the file.
    for t in lhs_lin.iter().chain(&rhs_lin) {
        if !qs.iter().any(|s| t.expr.contains(s)) && solve::check_forcing(&t.expr).is_err() {
            return Err(DeriveError::UnsupportedForcing {
                label: t.label.clone(),
                term: t.expr.to_string(),
                span: Some(t.span),
            });
        }
    }

    // 3. Collect a q'' + b q' + c q = F(t).
    let residual = Expr::sub(&join(&lhs_lin), &join(&rhs_lin)).expand();
    let p2 = residual.polynomial_in(&qs[2])?;
    if p2.degree() > 1 {
        return Err(DeriveError::NotSolvableForAcceleration(
            residual.to_string(),
        ));
    }
    let a = p2.coeff(1);
    let p1 = p2.coeff(0).polynomial_in(&qs[1])?;
    let b = p1.coeff(1);
    let p0 = p1.coeff(0).polynomial_in(&qs[0])?;
    let c = p0.coeff(1);
    let forcing = Expr::neg(&p0.coeff(0));
    let depends = |e: &Expr| e.contains(&solve::time()) || qs.iter().any(|s| e.contains(s));
    for coeff in [&a, &b, &c] {
        if depends(coeff) {
            // The term whose coefficient of the coordinate (or a derivative) varies.
            let varying = lhs_lin.iter().chain(&rhs_lin).find(|t| {
                qs.iter().any(|q| {
                    t.expr
                        .expand()
                        .polynomial_in(q)
                        .is_ok_and(|p| p.degree() >= 1 && depends(&p.coeff(1)))
                })
            });
            return Err(DeriveError::VariableCoefficient {
                coefficient: coeff.to_string(),
                span: varying.map(|t| t.span),
            });
        }
    }
    if p1.degree() > 1 || p0.degree() > 1 || qs.iter().any(|s| forcing.contains(s)) {
        return Err(DeriveError::Nonlinear {
            label: "equation of motion".into(),
            term: residual.to_string(),
            coordinate: q.clone(),
            span: None,
        });
    }
    let values = model.values();
    let all_values = model.missing_values().is_empty();
    if a.is_identically_zero() || (all_values && a.subs(&values).is_identically_zero()) {
        return Err(DeriveError::ZeroInertia(q.clone()));
    }
    let value_of = |e: &Expr| {
        let e = if all_values {
            e.subs(&values)
        } else {
            e.clone()
        };
        e.to_f64()
    };
    if let Some(v) = value_of(&a).filter(|v| *v < 0.0) {
        return Err(DeriveError::NegativeInertia {
            coordinate: q.clone(),
            value: format!("{v}"),
        });
    }
    // A velocity term must take energy out: b / a >= 0. The term to blame is the one whose
    // own coefficient of q' has the wrong sign (on the right of the balance, a damper is
    // `-c q'`; on the left, as Lagrange's dissipation gives it, `+c q'`).
    if let Some(v) = value_of(&Expr::div(&b, &a)).filter(|v| *v < 0.0) {
        let a_sign = value_of(&a).map_or(1.0, f64::signum);
        let blame = |side: f64, ts: &[Term]| -> Option<Term> {
            ts.iter()
                .find(|t| {
                    t.expr
                        .expand()
                        .polynomial_in(&qs[1])
                        .ok()
                        .and_then(|p| value_of(&p.coeff(1)))
                        .is_some_and(|coeff| side * a_sign * coeff < 0.0)
                })
                .cloned()
        };
        let term = blame(1.0, &lhs_lin).or_else(|| blame(-1.0, &rhs_lin));
        return Err(DeriveError::NegativeDamping {
            coordinate: q.clone(),
            value: format!("{v}"),
            label: term.as_ref().map(|t| t.label.clone()),
            suggestion: term.as_ref().map(|t| Expr::neg(&t.expr).to_string()),
            span: term.map(|t| t.span),
        });
    }
    let linear = Equation::new(
        Expr::add([
            Expr::mul([a.clone(), qe[2].clone()]),
            Expr::mul([b.clone(), qe[1].clone()]),
            Expr::mul([c.clone(), qe[0].clone()]),
        ]),
        forcing.clone(),
    );
    log.push_cited(
        Rule::EquationOfMotion,
        sentence![
            "Collecting the terms in ",
            &qe[2],
            ", ",
            &qe[1],
            " and ",
            &qe[0],
            " gives the equation of motion."
        ],
        vec![linear.clone()],
        undamped_cite(&b, "(2)"),
    );

    // 4. Standard form and natural frequency.
    let omega_n_squared = Expr::div(&c, &a).together();
    let f_t = Expr::div(&forcing, &a).expand();
    let damping = Expr::div(&b, &a).together();
    let omega_n_sym = Expr::var("omega_n");
    log.push_cited(
        Rule::StandardForm,
        "Dividing by the inertia coefficient gives the standard form.",
        vec![Equation::new(
            Expr::add([
                qe[2].clone(),
                Expr::mul([damping.clone(), qe[1].clone()]),
                Expr::mul([omega_n_squared.clone(), qe[0].clone()]),
            ]),
            f_t.clone(),
        )],
        undamped_cite(&b, "(3)"),
    );
    let omega_n_sq_value = all_values.then(|| omega_n_squared.subs(&values).together());
    if let Some(w2) = &omega_n_sq_value {
        if let Some(v) = w2.to_f64() {
            if v <= 0.0 {
                return Err(DeriveError::NoRestoringForce(w2.to_string()));
            }
        }
    } else if let Some(n) = omega_n_squared.as_num() {
        if !num_traits::Signed::is_positive(n) {
            return Err(DeriveError::NoRestoringForce(omega_n_squared.to_string()));
        }
    }
    let omega_n = solve::natural_frequency(&omega_n_squared);
    let omega_n_value = omega_n_sq_value.as_ref().map(solve::natural_frequency);
    // As shown, with its radicals combined: sqrt(3*E*I/(l^3*m)), not sqrt(3)*sqrt(E*I/(l^3*m)).
    let mut nf = vec![Equation::new(
        omega_n_sym.clone(),
        omega_n.combine_radicals(&|_| false),
    )];
    if let Some(v) = &omega_n_value {
        if v != &omega_n {
            nf.push(Equation::new(omega_n_sym.clone(), v.clone()));
        }
    }
    log.push_cited(
        Rule::NaturalFrequency,
        if all_values {
            "The natural frequency is the square root of the coefficient of the coordinate, first in symbols and then with the numbers (rad/s)."
        } else {
            "The natural frequency is the square root of the coefficient of the coordinate (assumed positive, since some parameters have no value)."
        },
        nf,
        undamped_cite(&b, "(3)"),
    );

    // 5. The forcing amplitudes per unit inertia: f(t) = sum of f_j g_j(t).
    // With a `[drive]`, the general solution is found for one harmonic `f_n sin(n omega_0 t)`
    // standing for all of them (by linearity the drive's response is their sum), so that its
    // size does not grow with the number of harmonics; the numbers below solve them all.
    let (generic_forcing, amplitudes) = match model.drive.as_ref().filter(|_| !series.is_empty()) {
        Some(drive) => {
            let own = Expr::div(&crate::fourier::sum(series), &a).expand();
            let (rest, mut defs) = abbreviate_forcing(&Expr::sub(&f_t, &own).expand(), model);
            let (shape, def) = periodic::representative(drive, &a);
            defs.push(def);
            (Expr::add([rest, shape]), defs)
        }
        None => abbreviate_forcing(&f_t, model),
    };
    if !amplitudes.is_empty() {
        let text = if model.drive.is_some() {
            periodic::abbreviation_sentence()
        } else {
            "Abbreviate the forcing per unit inertia.".into()
        };
        log.push_cited(
            Rule::ForcingAmplitude,
            text,
            amplitudes.clone(),
            undamped_cite(&b, "(3)"),
        );
    }

    // 5b. Damping: the ratio, the regime and the damped frequency.
    let damping_info = damping::damping(&a, &b, &c, &qe, all_values.then_some(&values), &mut log)?;

    // Base excitation and unbalance: the frequency ratios, with the numbers after their steady
    // state (before the check that ends the numeric part), else in symbols before the general
    // solution.
    let ratio_input = ratios::Equation3 {
        abc: [a.clone(), b.clone(), c.clone()],
        forcing: &forcing,
    };
    let mut ratios = None;
    if !all_values || omega_n_value.is_none() {
        ratios = ratios::frequency_ratios(model, &ratio_input, None, None, &mut log);
    }

    // 6. The general solution, in the textbook's symbols (one problem per damping regime).
    log.set_stage(Stage::General);
    let x0_sym = Expr::var(&format!("{q}0"));
    let v0_sym = Expr::var("v0");
    let general_problem = Problem::undamped(
        q,
        omega_n_sym.clone(),
        generic_forcing.clone(),
        x0_sym.clone(),
        v0_sym.clone(),
    );
    let general_problems = if damping_info.is_some() {
        damping::general_problems(&general_problem)
    } else {
        vec![(general_problem, BTreeMap::new())]
    };
    let mut general = Vec::new();
    for (problem, aliases) in &general_problems {
        let cases = solve::solve(problem, &mut log)?;
        for case in &cases {
            check(problem, case, aliases, &mut log, false)?;
        }
        general.extend(cases);
    }

    // 7. The file's numbers.
    let mut numeric = None;
    let mut initial = None;
    let mut beats = None;
    let mut growth = None;
    let mut steady = Vec::new();
    let mut fourier = None;
    let forcing_value = all_values.then(|| f_t.subs(&values).expand());
    if let (Some(wn), Some(fv)) = (&omega_n_value, &forcing_value) {
        log.set_stage(Stage::Numeric);
        let x0 = model.initial_position.expr.subs(&values);
        let v0 = model.initial_velocity.expr.subs(&values);
        log.push(
            Rule::Numeric,
            "With the numbers of the problem:",
            vec![
                Equation::new(omega_n_sym.clone(), wn.clone()),
                Equation::new(x0_sym.clone(), x0.clone()),
                Equation::new(v0_sym.clone(), v0.clone()),
            ],
        );
        let problem = Problem {
            damping: damping.subs(&values),
            ..Problem::undamped(q, wn.clone(), fv.clone(), x0.clone(), v0.clone())
        };
        let mut cases = solve::solve(&problem, &mut log)?;
        if let [case] = cases.as_slice() {
            beats = beats::beats(&problem, case, &mut log);
            growth = beats::growth(case, &mut log);
            steady = damping::steady_state(case, q, &mut log);
            let zeta = damping_info
                .as_ref()
                .and_then(|z| z.zeta_value.as_ref())
                .map_or(Some(0.0), |z| z.to_f64());
            let numbers = wn.to_f64().zip(zeta).map(|(wn, z)| (&values, wn, z));
            let steady_phase = match steady.as_slice() {
                [s] => Some(s.phase),
                _ => None,
            };
            ratios = ratios::frequency_ratios(model, &ratio_input, numbers, steady_phase, &mut log);
        }
        if let [case] = cases.as_slice() {
            fourier = periodic::response(model, series, Some(case), Some(wn), &mut log);
        }
        for case in &cases {
            check(&problem, case, &BTreeMap::new(), &mut log, true)?;
        }
        if cases.len() == 1 {
            numeric = Some(cases.remove(0));
        }
        initial = Some((x0, v0));
    }
    if fourier.is_none() {
        fourier = periodic::response(model, series, None, None, &mut log);
    }
    log.set_stage(Stage::Model);
    Ok(Derivation {
        model: owned,
        eom: EquationOfMotion {
            original,
            original_residual,
            approximated,
            linear,
            inertia: a,
            damping: b,
            stiffness: c,
            forcing,
        },
        standard: StandardForm {
            omega_n_squared,
            omega_n,
            forcing: f_t,
            amplitudes,
            omega_n_value,
            forcing_value,
        },
        general,
        numeric,
        initial,
        beats,
        growth,
        damping: damping_info,
        steady,
        ratios,
        fourier,
        steps: log,
    })
}

/// The module's equation numbers describe the undamped system only.
fn undamped_cite(damping: &Expr, eq: &'static str) -> Option<&'static str> {
    damping.is_identically_zero().then_some(eq)
}

/// The labelled pieces of `lhs = rhs` from the balance or from Lagrange's equation,
/// recording the step.
fn equation_pieces(
    model: &Model,
    qs: &[Symbol; 3],
    log: &mut StepLog,
) -> Result<(Vec<Term>, Vec<Term>), DeriveError> {
    let q = &model.coordinate.symbol;
    let qe: Vec<Expr> = qs.iter().cloned().map(Expr::sym).collect();
    match &model.system {
        System::Balance { inertia, terms } => {
            let lhs = vec![Term {
                label: "inertia".into(),
                expr: Expr::mul([inertia.expr.clone(), qe[2].clone()]),
                span: inertia.span,
            }];
            let mut labels = Sentence::default();
            for (i, t) in terms.iter().enumerate() {
                if i > 0 {
                    labels = labels.and(", ");
                }
                labels = labels.and(Inline::Name(t.label.clone()));
            }
            let (rule, text) = match model.coordinate.motion {
                Motion::Translation => (
                    Rule::NewtonSecondLaw,
                    sentence!["Summing the forces on the mass in the ", &qe[0], " direction ("]
                        .extend(labels)
                        .and("), Newton's second law says that their sum equals the mass times the acceleration."),
                ),
                Motion::Rotation => (
                    Rule::MomentBalance,
                    sentence!["Summing the moments about the pivot ("]
                        .extend(labels)
                        .and("): their sum equals the moment of inertia about the pivot times the angular acceleration."),
                ),
            };
            let rhs = Expr::add(terms.iter().map(|t| t.expr.clone()).collect::<Vec<_>>());
            let eqs = vec![Equation::new(lhs[0].expr.clone(), rhs)];
            // The module's Eq. (2) is the undamped balance.
            let damped = terms.iter().any(|t| t.expr.contains(&qs[1]));
            log.push_cited(rule, text, eqs, (!damped).then_some("(2)"));
            Ok((lhs, terms.clone()))
        }
        System::Energy {
            kinetic,
            potential,
            dissipation,
            forces,
        } => {
            let dt_dqp = kinetic.expr.diff(&qs[1])?;
            let ddt = dt_dqp.diff_t(q)?.expand();
            let dt_dq = kinetic.expr.diff(&qs[0])?;
            let dv_dq = potential.expr.diff(&qs[0])?.expand();
            let mut lhs = vec![
                Term {
                    label: "d/dt(dT/dq')".into(),
                    expr: ddt.clone(),
                    span: kinetic.span,
                },
                Term {
                    label: "-dT/dq".into(),
                    expr: Expr::neg(&dt_dq),
                    span: kinetic.span,
                },
                Term {
                    label: "potential".into(),
                    expr: dv_dq.clone(),
                    span: potential.span,
                },
            ];
            let mut eqs = vec![
                Equation::new(Expr::var("T"), kinetic.expr.clone()),
                Equation::new(Expr::var("V"), potential.expr.clone()),
                Equation::new(Expr::var(&Partial::KINETIC_VELOCITY.name(q)), dt_dqp),
                Equation::new(Expr::var(&Partial::KINETIC_RATE.name(q)), ddt),
                Equation::new(Expr::var(&Partial::KINETIC_COORDINATE.name(q)), dt_dq),
                Equation::new(Expr::var(&Partial::POTENTIAL.name(q)), dv_dq),
            ];
            if let Some(d) = dissipation {
                let dd = d.expr.diff(&qs[1])?;
                eqs.push(Equation::new(
                    Expr::var(&Partial::DISSIPATION.name(q)),
                    dd.clone(),
                ));
                lhs.push(Term {
                    label: "dissipation".into(),
                    expr: dd,
                    span: d.span,
                });
            }
            let rhs_e = Expr::add(forces.iter().map(|t| t.expr.clone()).collect::<Vec<_>>());
            eqs.push(Equation::new(Expr::var("Q"), rhs_e));
            // The equation in the names of the rows below (`dT/dq'`, ...).
            let mut sides = vec![
                Expr::var(&Partial::KINETIC_RATE.name(q)),
                Expr::neg(&Expr::var(&Partial::KINETIC_COORDINATE.name(q))),
                Expr::var(&Partial::POTENTIAL.name(q)),
            ];
            if dissipation.is_some() {
                sides.push(Expr::var(&Partial::DISSIPATION.name(q)));
            }
            let mut text = sentence![
                "Lagrange's equation ",
                Formula::rel(Expr::add(sides), Op::Eq, Expr::var("Q")),
                ", with the kinetic energy ",
                Expr::var("T"),
                ", the potential energy ",
                Expr::var("V"),
            ];
            if dissipation.is_some() {
                text = text.and(", the dissipation function ").and(Expr::var("D"));
            }
            text = text
                .and(" and the generalised force ")
                .and(Expr::var("Q"))
                .and(".");
            log.push(Rule::Lagrange, text, eqs);
            Ok((lhs, forces.clone()))
        }
    }
}

/// True if every term of the expanded expression has degree at most 1 in `qs` jointly and the
/// coordinate appears nowhere else (not inside a function or a fractional power).
fn is_linear(e: &Expr, qs: &[Symbol; 3]) -> bool {
    let is_q = |s: &Symbol| qs.contains(s);
    e.expand().terms().iter().all(|term| {
        let mut degree = 0u32;
        for f in term.factors() {
            let (b, x) = f.split_pow();
            match (b.as_sym(), x.as_num()) {
                (Some(s), Some(k)) if is_q(s) => {
                    if !k.is_integer() || num_traits::Signed::is_negative(k) {
                        return false;
                    }
                    degree += num_traits::ToPrimitive::to_u32(&k.to_integer()).unwrap_or(u32::MAX);
                }
                _ if f.contains_where(&is_q) => return false,
                _ => {}
            }
        }
        degree <= 1
    })
}

/// Writes `f(t)` as `sum f_j g_j(t)` with amplitude symbols `f0` (one term) or `f_1, f_2, …`.
fn abbreviate_forcing(f_t: &Expr, model: &Model) -> (Expr, Vec<Equation>) {
    let t = solve::time();
    // The time-dependent factors of a term, and the rest.
    let split = |term: &Expr| {
        let (mut shape, mut amp) = (Vec::new(), Vec::new());
        for f in term.factors() {
            if f.contains(&t) {
                shape.push(f.clone());
            } else {
                amp.push(f.clone());
            }
        }
        (Expr::mul(shape), Expr::mul(amp))
    };
    let mut by_shape: BTreeMap<Expr, Vec<Expr>> = BTreeMap::new();
    for term in f_t.terms() {
        if term.is_zero() {
            continue;
        }
        let (shape, amp) = split(term);
        by_shape.entry(shape).or_default().push(amp);
    }
    // The shapes in the order of the file's terms that bring them (the first such term).
    let file_terms: &[Term] = match &model.system {
        System::Balance { terms, .. } => terms,
        System::Energy { forces, .. } => forces,
    };
    let coordinate = [0, 1, 2].map(|p| model.coordinate.symbol_with(p));
    let position = |shape: &Expr| {
        file_terms.iter().position(|term| {
            term.expr
                .expand()
                .terms()
                .iter()
                .any(|u| !coordinate.iter().any(|q| u.contains(q)) && &split(u).0 == shape)
        })
    };
    let mut shapes: Vec<(usize, Expr, Vec<Expr>)> = by_shape
        .into_iter()
        .map(|(shape, amps)| (position(&shape).unwrap_or(usize::MAX), shape, amps))
        .collect();
    shapes.sort_by(|a, b| a.0.cmp(&b.0).then_with(|| a.1.cmp(&b.1)));
    let taken =
        |n: &str| model.parameters.iter().any(|p| p.name == n) || n == model.coordinate.symbol;
    // A bare amplitude that already is one symbol (or a number) needs no abbreviation; the
    // others are numbered f_1, f_2, ... in that order, or called f0 when there is one.
    let abbreviated = shapes
        .iter()
        .filter(|(_, _, amps)| {
            let amp = Expr::add(amps.clone());
            amp.as_sym().is_none() && amp.as_num().is_none()
        })
        .count();
    let mut generic = Vec::new();
    let mut defs = Vec::new();
    for (_, shape, amps) in shapes {
        let amp = Expr::add(amps);
        if amp.as_sym().is_some() || amp.as_num().is_some() {
            generic.push(Expr::mul([amp, shape]));
            continue;
        }
        let mut name = if abbreviated == 1 {
            "f0".to_string()
        } else {
            format!("f_{}", defs.len() + 1)
        };
        while taken(&name) {
            name.push('_');
        }
        defs.push(Equation::new(Expr::var(&name), amp));
        generic.push(Expr::mul([Expr::var(&name), shape]));
    }
    (Expr::add(generic), defs)
}

/// The check by basis functions: the response, its velocity and the forcing read as
/// quasi-polynomials (sums of `c t^k exp(a t) cos/sin(w t)`), the residual of the equation of
/// motion is formed coefficient by coefficient, and the initial values are the coefficients
/// at `t = 0`. `true` proves every residual zero (each coefficient vanishes); `false` only
/// means that this route could not show it (a response of another shape, or one basis
/// function written two ways), and the caller then simplifies the whole residual.
fn quasi_check(p: &Problem, case: &Case, x: &Expr, v: &Expr, omega2: &Expr) -> bool {
    let (Some(xq), Some(vq), Some(fq)) = (
        QuasiPolynomial::parse(&x.expand()),
        QuasiPolynomial::parse(&v.expand()),
        QuasiPolynomial::parse(&case.forcing.expand()),
    ) else {
        return false;
    };
    let mut residual = vq.derivative();
    residual.add_scaled(&vq, &p.damping);
    residual.add_scaled(&xq, omega2);
    residual.add_scaled(&fq, &Expr::int(-1));
    residual.coefficients_vanish()
        && Expr::sub(&xq.at_zero(), &p.x0).is_identically_zero()
        && Expr::sub(&vq.at_zero(), &p.v0).is_identically_zero()
}

/// Each prescribed motion `y` and its derivatives `y'`, `y''` (by `t`) as expressions.
fn prescribed_values(model: &Model) -> Result<Vec<(Symbol, Expr)>, DeriveError> {
    let t = solve::time();
    let mut out = Vec::new();
    for p in &model.prescribed {
        let mut e = p.expr.clone();
        for primes in 0..=2u8 {
            out.push((Symbol::with_primes(&p.name, primes), e.clone()));
            e = e.diff(&t)?;
        }
    }
    Ok(out)
}

/// Records the `prescribed-motion` step: each prescribed motion (`values`, from
/// [`prescribed_values`]) and the derivatives of it that the system uses, and, for a balance,
/// the balance after substitution.
fn record_prescribed(
    model: &Model,
    values: &[(Symbol, Expr)],
    balance: Option<(&[Term], &[Term])>,
    log: &mut StepLog,
) {
    let written = model.system.terms();
    let used = |s: &Symbol| written.iter().any(|t| t.expr.contains(s));
    let mut eqs: Vec<Equation> = values
        .iter()
        .filter(|(s, _)| s.primes() == 0 || used(s))
        .map(|(s, e)| Equation::new(Expr::sym(s.clone()), e.clone()))
        .collect();
    let mut names = Sentence::default();
    for (i, p) in model.prescribed.iter().enumerate() {
        if i > 0 {
            names = names.and(" and ");
        }
        names = names.and(Expr::var(&p.name));
    }
    let text = match balance {
        Some((lhs, rhs)) => {
            let join = |ts: &[Term]| Expr::add(ts.iter().map(|t| t.expr.clone()).collect::<Vec<_>>());
            eqs.push(Equation::new(join(lhs), join(rhs)));
            sentence!["The prescribed motion "]
                .extend(names)
                .and(" is a known function of time; with it and its derivatives the balance reads as below.")
        }
        None => sentence!["The prescribed motion "]
            .extend(names)
            .and(" is a known function of time, substituted into the energies before Lagrange's equation differentiates them."),
    };
    log.push(Rule::PrescribedMotion, text, eqs);
}

/// Substitutes the solution into the equation of motion and the initial conditions; the
/// residuals must vanish identically. Records the `check` step.
fn check(
    p: &Problem,
    case: &Case,
    aliases: &BTreeMap<Symbol, Expr>,
    log: &mut StepLog,
    numeric: bool,
) -> Result<(), DeriveError> {
    let t = solve::time();
    let x = &case.response.subs(aliases);
    // The case's velocity is `expand(d/dt response)`, exactly what differentiating `x` here
    // would compute again; the aliases are constants, so substituting them commutes with
    // d/dt. The acceleration is differentiated from it.
    let v = case.velocity.subs(aliases);
    let omega2 = Expr::powi(&p.omega_n, 2);
    if !quasi_check(p, case, x, &v, &omega2) {
        let acc = v.diff(&t)?;
        let residual = Expr::add([
            acc,
            Expr::mul([p.damping.clone(), v.clone()]),
            Expr::mul([omega2.clone(), x.clone()]),
            Expr::neg(&case.forcing),
        ]);
        let at0: BTreeMap<Symbol, Expr> = [(t, Expr::zero())].into_iter().collect();
        let r0 = Expr::sub(&x.subs(&at0), &p.x0);
        let r1 = Expr::sub(&v.subs(&at0), &p.v0);
        for (what, r) in [
            ("the equation of motion", &residual),
            ("q(0)", &r0),
            ("q'(0)", &r1),
        ] {
            if !r.is_identically_zero() {
                return Err(DeriveError::CheckFailed(format!("{what} (residual {r})")));
            }
        }
    }
    let q = &p.coordinate;
    log.push(
        Rule::Check,
        sentence![
            if numeric {
                "Check: substituting the numeric response into the equation below and into the initial conditions leaves a residual that simplifies to exactly 0."
            } else {
                "Check: substituting the general response into the equation below and into the initial conditions leaves a residual that simplifies to exactly 0."
            }
        ],
        vec![Equation::new(
            Expr::add([
                Expr::sym(Symbol::with_primes(q, 2)),
                Expr::mul([p.damping.clone(), Expr::sym(Symbol::with_primes(q, 1))]),
                Expr::mul([omega2, Expr::var(q)]),
            ]),
            case.forcing.clone(),
        )],
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `x'' + 9 x = 2 cos(5 t)` with `x(0) = 1/10`, `x'(0) = 0`, solved.
    fn solved() -> (Problem, Case) {
        let t = Expr::time();
        let p = Problem::undamped(
            "x",
            Expr::int(3),
            Expr::mul([Expr::int(2), Expr::cos(Expr::mul([Expr::int(5), t]))]),
            Expr::ratio(1, 10),
            Expr::zero(),
        );
        let mut cases = solve::solve(&p, &mut StepLog::new()).expect("solves");
        (p, cases.remove(0))
    }

    /// `c cos(w t)` and its derivative.
    fn wave(c: Expr, w: i64) -> (Expr, Expr) {
        let arg = Expr::mul([Expr::int(w), Expr::time()]);
        (
            Expr::mul([c.clone(), Expr::cos(arg.clone())]),
            Expr::mul([Expr::int(-w), c, Expr::sin(arg)]),
        )
    }

    fn checked(p: &Problem, case: &Case) -> Result<(), DeriveError> {
        check(p, case, &BTreeMap::new(), &mut StepLog::new(), true)
    }

    fn perturbed(case: &Case, (dx, dv): (Expr, Expr)) -> Case {
        Case {
            response: Expr::add([case.response.clone(), dx]).expand(),
            velocity: Expr::add([case.velocity.clone(), dv]).expand(),
            ..case.clone()
        }
    }

    #[test]
    fn the_solution_passes_its_check() {
        let (p, case) = solved();
        assert!(checked(&p, &case).is_ok());
    }

    #[test]
    fn a_response_off_the_equation_fails_the_check() {
        let (p, case) = solved();
        // A forced-frequency term too many: x(0) changes too, but the equation fails first.
        let wrong = perturbed(&case, wave(Expr::ratio(1, 1000), 5));
        match checked(&p, &wrong) {
            Err(DeriveError::CheckFailed(what)) => {
                assert!(what.starts_with("the equation of motion"), "{what}")
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_homogeneous_term_too_many_fails_on_the_initial_position() {
        let (p, case) = solved();
        // cos(3 t) solves the homogeneous equation, so only x(0) is wrong.
        let wrong = perturbed(&case, wave(Expr::ratio(1, 1000), 3));
        match checked(&p, &wrong) {
            Err(DeriveError::CheckFailed(what)) => assert!(what.starts_with("q(0)"), "{what}"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_wrong_velocity_fails_the_check() {
        let (p, case) = solved();
        let (_, dv) = wave(Expr::ratio(1, 1000), 3);
        let wrong = perturbed(&case, (Expr::zero(), dv));
        assert!(matches!(
            checked(&p, &wrong),
            Err(DeriveError::CheckFailed(_))
        ));
    }
}

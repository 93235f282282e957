//! A `[drive]` waveform: its Fourier series (step `fourier-series`), added to the balance as
//! one more term, and the response read harmonic by harmonic off the particular solution
//! (step `harmonic-response`), with the harmonic nearest resonance named.
//!
//! The series is the forcing the solver handles like any other sum of sinusoids of distinct
//! frequencies; nothing here solves anything. The amplitudes come from
//! [`solve::steady::steady_state`] of the numeric particular solution.

use crate::expr::{Expr, Symbol};
use crate::fourier::{self, SeriesTerm, Waveform};
use crate::model::{Model, Motion, PeriodicDrive, System, Term};
use crate::sentence;
use crate::solve::{self, Case};
use crate::steps::{Equation, Formula, Op, Rule, Sentence, StepLog};
use std::collections::BTreeMap;

/// The Fourier series of the drive and the response harmonic by harmonic.
#[derive(Clone, Debug)]
pub struct Fourier {
    /// The waveform.
    pub waveform: Waveform,
    /// The label of the term the drive brings to the balance.
    pub label: String,
    /// The peak value `A` of the waveform, in parameters.
    pub amplitude: Expr,
    /// The period `T`, in parameters.
    pub period: Expr,
    /// `omega_0 = 2 pi / T`.
    pub omega_0: Expr,
    /// `omega_0` with the file's numbers.
    pub omega_0_value: Option<Expr>,
    /// The kept terms, by increasing harmonic index.
    pub terms: Vec<FourierTerm>,
    /// The harmonic index `n` whose frequency `n omega_0` is nearest `omega_n` (with numbers).
    pub closest: Option<u32>,
}

/// One kept harmonic of the drive and of the response.
#[derive(Clone, Debug)]
pub struct FourierTerm {
    /// The harmonic index `n`.
    pub n: u32,
    /// `b_n`, the drive's sine coefficient, exact in parameters.
    pub coefficient: Expr,
    /// `b_n` with the file's numbers.
    pub coefficient_value: Option<Expr>,
    /// `n omega_0`, in parameters.
    pub frequency: Expr,
    /// `n omega_0` with the file's numbers.
    pub frequency_value: Option<Expr>,
    /// The amplitude `X_n` of the particular solution at `n omega_0`, exact (absent without
    /// numbers, or at exact resonance, where the term grows with `t`).
    pub amplitude: Option<Expr>,
    /// `X_n` as a float.
    pub amplitude_value: Option<f64>,
    /// `r_n = n omega_0 / omega_n`.
    pub ratio: Option<f64>,
    /// `n omega_0 = omega_n` exactly: the modification rule applied to this harmonic.
    pub resonant: bool,
}

impl Fourier {
    /// The truncated series at `t` with the file's numbers, and the exact waveform there.
    pub fn values_at(&self, t: f64) -> Option<(f64, f64)> {
        let none = BTreeMap::new();
        let a = self.amplitude_value()?;
        let period = self.period_value()?;
        let mut sum = 0.0;
        for term in &self.terms {
            let b = term.coefficient_value.as_ref()?.eval_f64(&none).ok()?;
            let w = term.frequency_value.as_ref()?.eval_f64(&none).ok()?;
            sum += b * (w * t).sin();
        }
        Some((sum, a * self.waveform.unit_value(t / period)))
    }

    /// `A` as a float, if it has a value.
    pub fn amplitude_value(&self) -> Option<f64> {
        let b1 = self.terms.first()?;
        let unit = self.waveform.unit_coefficient(b1.n);
        let b = b1.coefficient_value.as_ref()?;
        let ratio = Expr::div(b, &unit);
        ratio.to_f64()
    }

    /// `T` as a float, if it has a value.
    pub fn period_value(&self) -> Option<f64> {
        let w0 = self.omega_0_value.as_ref()?.to_f64()?;
        Some(std::f64::consts::TAU / w0)
    }
}

/// The symbol the steps give the drive: `F` for a force, `M` for a moment.
fn drive_symbol(model: &Model) -> Expr {
    Expr::var(match model.coordinate.motion {
        Motion::Translation => "F",
        Motion::Rotation => "M",
    })
}

/// Expands the model's drive, if it has one, into its series, records the step
/// `fourier-series`, and returns the model with the series appended to the balance's terms
/// (or the generalised forces), with the series.
pub(super) fn expand(model: &Model, log: &mut StepLog) -> Option<(Model, Vec<SeriesTerm>)> {
    let drive = model.drive.as_ref()?;
    let terms = fourier::series(
        drive.waveform,
        &drive.amplitude,
        &drive.period,
        drive.harmonics,
    );
    let sum = fourier::sum(&terms);
    record_series(model, drive, &terms, &sum, log);
    let term = Term {
        label: drive.label.clone(),
        expr: sum,
        span: drive.span,
    };
    let mut working = model.clone();
    match &mut working.system {
        System::Balance { terms, .. } => terms.push(term),
        System::Energy { forces, .. } => forces.push(term),
    }
    Some((working, terms))
}

fn record_series(
    model: &Model,
    drive: &PeriodicDrive,
    terms: &[SeriesTerm],
    sum: &Expr,
    log: &mut StepLog,
) {
    let (a, period) = (&drive.amplitude, &drive.period);
    let f = drive_symbol(model);
    let t = Expr::time();
    let w0 = Expr::var("omega_0");
    let n = Expr::var("n");
    let what = match drive.waveform {
        Waveform::Square => " is a square wave of peak value ",
        Waveform::Triangle => " is a triangle wave of peak value ",
        Waveform::Sawtooth => " is a sawtooth wave of peak value ",
    };
    let mut text = sentence!["The drive "]
        .and(crate::steps::Inline::Name(drive.label.clone()))
        .and(what)
        .and(a)
        .and(" and period ")
        .and(period)
        .and(": ");
    let pieces = drive.waveform.pieces(a, period);
    let closed = drive.waveform == Waveform::Triangle;
    for (i, (value, from, to)) in pieces.iter().enumerate() {
        if i > 0 {
            text = text.and(" and ");
        }
        let op = if closed { Op::Le } else { Op::Lt };
        text = text
            .and(Formula::rel(&f, Op::Eq, value))
            .and(" for ")
            .and(Formula::rel(from, op, &t).then(op, to));
    }
    text = text.and(", repeated with period ").and(period).and(
        ". It is odd with zero mean, so its Fourier series has sines only; with the fundamental frequency ",
    );
    text = text
        .and(Formula::rel(&w0, Op::Eq, fourier::fundamental(period)))
        .and(" the coefficient of ")
        .and(Expr::sin(Expr::mul([n.clone(), w0.clone(), t.clone()])))
        .and(" is ")
        .and(Formula::rel(
            Expr::var("b_n"),
            Op::Eq,
            Expr::mul([a.clone(), drive.waveform.coefficient_formula(&n)]),
        ));
    text = match drive.waveform {
        Waveform::Square | Waveform::Triangle => text
            .and(" for odd ")
            .and(&n)
            .and(" (0 for even ")
            .and(&n)
            .and(")"),
        Waveform::Sawtooth => text
            .and(" for every ")
            .and(Formula::rel(&n, Op::Gt, Expr::zero())),
    };
    let count = terms.len();
    let kept = sentence![if count == 1 {
        ". Keeping the first nonzero term ("
    } else {
        ". Keeping the first "
    }];
    text = text.extend(kept);
    if count > 1 {
        text = text.and(format!("{count} nonzero terms (").as_str());
    }
    let indices: Vec<Expr> = terms.iter().map(|s| Expr::int(i64::from(s.n))).collect();
    text = text.extend(index_list(&n, &indices));
    text = text.and("), the drive is the sum below, one sinusoid per harmonic, which undetermined coefficients solve term by term.");
    let mut eqs = vec![Equation::new(w0, fourier::fundamental(period))];
    eqs.push(Equation::new(f, sum.clone()));
    log.push(Rule::FourierSeries, text, eqs);
}

/// `n = 1, 3, 5, 7` (up to four indices), or `n = 1, 3, …, 9`: the first index as a
/// formula, the others as numbers in prose.
fn index_list(n: &Expr, indices: &[Expr]) -> Sentence {
    let mut text = sentence![Formula::rel(n, Op::Eq, indices[0].clone())];
    if indices.len() <= 4 {
        for e in &indices[1..] {
            text = text.and(", ").and(e);
        }
    } else {
        text = text
            .and(", ")
            .and(&indices[1])
            .and(", …, ")
            .and(&indices[indices.len() - 1]);
    }
    text
}

/// The forcing per unit inertia of harmonic `n` of the drive, `f_n sin(n omega_0 t)`, which
/// the general solution solves for every harmonic at once, and the definition of `f_n`
/// (`inertia` the coefficient of the acceleration).
pub(super) fn representative(drive: &PeriodicDrive, inertia: &Expr) -> (Expr, Equation) {
    let (n, w0, f_n) = (Expr::var("n"), Expr::var("omega_0"), Expr::var("f_n"));
    let shape = Expr::mul([
        f_n.clone(),
        Expr::sin(Expr::mul([n.clone(), w0, Expr::time()])),
    ]);
    let b_n = Expr::mul([
        drive.amplitude.clone(),
        drive.waveform.coefficient_formula(&n),
    ]);
    (shape, Equation::new(f_n, Expr::div(&b_n, inertia)))
}

/// The sentence of the `forcing-amplitude` step with a drive.
pub(super) fn abbreviation_sentence() -> Sentence {
    let (n, w0) = (Expr::var("n"), Expr::var("omega_0"));
    sentence![
        "Abbreviate the forcing per unit inertia. For the drive, one harmonic stands for all: the general solution below is found for the forcing ",
        Expr::mul([
            Expr::var("f_n"),
            Expr::sin(Expr::mul([n.clone(), w0, Expr::time()])),
        ]),
        " of harmonic ",
        n,
        ", and by linearity the response to the drive is the sum of these over the kept harmonics (with the numbers, below, they are solved together)."
    ]
}

/// Reads the numeric particular solution harmonic by harmonic, names the harmonic nearest
/// resonance, and records the step `harmonic-response`.
pub(super) fn response(
    model: &Model,
    series: &[SeriesTerm],
    numeric: Option<&Case>,
    omega_n_value: Option<&Expr>,
    log: &mut StepLog,
) -> Option<Fourier> {
    let drive = model.drive.as_ref()?;
    let values: BTreeMap<Symbol, Expr> = model.values();
    let all = model.missing_values().is_empty();
    let wn = omega_n_value.filter(|_| all).and_then(Expr::to_f64);
    let steady = numeric.map(|c| solve::steady::steady_state(&c.particular).harmonics);
    let mut terms = Vec::new();
    for s in series {
        let frequency_value = all.then(|| s.frequency.subs(&values));
        let coefficient_value = all.then(|| s.coefficient.subs(&values));
        let same = |w: &Expr| {
            frequency_value
                .as_ref()
                .is_some_and(|v| w == v || Expr::sub(w, v).together().is_zero())
        };
        let resonant = numeric.is_some_and(|c| {
            c.frequencies
                .iter()
                .any(|f| f.multiplicity > 0 && same(&f.frequency))
        });
        let harmonic = steady
            .as_ref()
            .and_then(|hs| hs.iter().find(|h| same(&h.frequency)))
            .filter(|_| !resonant);
        let amplitude_value = harmonic.and_then(|h| h.values()).map(|(_, x, _)| x);
        let ratio = frequency_value
            .as_ref()
            .and_then(Expr::to_f64)
            .zip(wn)
            .map(|(w, wn)| w / wn);
        terms.push(FourierTerm {
            n: s.n,
            coefficient: s.coefficient.clone(),
            coefficient_value,
            frequency: s.frequency.clone(),
            frequency_value,
            amplitude: harmonic.map(|h| h.amplitude.clone()),
            amplitude_value,
            ratio,
            resonant,
        });
    }
    let closest = terms
        .iter()
        .filter_map(|t| t.ratio.map(|r| (t.n, (r - 1.0).abs())))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(n, _)| n);
    let omega_0 = fourier::fundamental(&drive.period);
    let omega_0_value = all.then(|| omega_0.subs(&values));
    let out = Fourier {
        waveform: drive.waveform,
        label: drive.label.clone(),
        amplitude: drive.amplitude.clone(),
        period: drive.period.clone(),
        omega_0,
        omega_0_value,
        terms,
        closest,
    };
    if numeric.is_some() {
        record_response(model, &out, omega_n_value, log);
    }
    Some(out)
}

fn record_response(model: &Model, f: &Fourier, omega_n: Option<&Expr>, log: &mut StepLog) {
    let w0 = Expr::var("omega_0");
    let n_sym = Expr::var("n");
    let damped = model
        .system
        .terms()
        .iter()
        .any(|t| t.expr.contains(&model.coordinate.symbol_with(1)));
    let mut text = sentence![
        "By linearity each harmonic of the drive brings its own term to the particular solution; read off it per frequency, the amplitude ",
        Expr::var("C_n"),
        " of the response at ",
        Expr::mul([n_sym.clone(), w0.clone()]),
        if damped {
            " is the steady-state amplitude of that harmonic"
        } else {
            " is that of the forced part of the motion (without damping the free vibration never decays)"
        },
    ];
    let mut eqs = Vec::new();
    for t in &f.terms {
        if let Some(x) = &t.amplitude {
            eqs.push(Equation::define(&format!("C_{}", t.n), x.clone()));
        }
    }
    let resonant: Vec<&FourierTerm> = f.terms.iter().filter(|t| t.resonant).collect();
    for t in &resonant {
        text = text
            .and("; the harmonic ")
            .and(Formula::rel(&n_sym, Op::Eq, Expr::int(i64::from(t.n))))
            .and(" is exactly at the natural frequency, so its term grows with ")
            .and(Expr::time())
            .and(" (the modification rule) and has no amplitude");
    }
    text = text.and(".");
    let closest = f.closest.and_then(|n| f.terms.iter().find(|t| t.n == n));
    if let (Some(c), Some(wn), Some(fv)) = (
        closest,
        omega_n,
        closest.and_then(|c| c.frequency_value.as_ref()),
    ) {
        let n = Expr::int(i64::from(c.n));
        let ratio = Expr::div(fv, wn);
        text = text
            .and(" The harmonic closest to resonance is ")
            .and(Formula::rel(&n_sym, Op::Eq, n.clone()))
            .and(", at ")
            .and(
                Formula::rel(Expr::mul([n, w0.clone()]), Op::Eq, fv.clone())
                    .then(Op::Approx, fv.to_f64().unwrap_or(f64::NAN)),
            )
            .and(" rad/s against ")
            .and(Formula::rel(Expr::var("omega_n"), Op::Eq, wn.clone()))
            .and(" rad/s: the frequency ratio is ");
        let mut r = Formula::rel(Expr::var(&format!("r_{}", c.n)), Op::Eq, ratio);
        if let Some(v) = c.ratio {
            r = r.then(Op::Approx, v);
        }
        text = text.and(r);
        let largest = f
            .terms
            .iter()
            .filter_map(|t| t.amplitude_value.map(|x| (t.n, x)))
            .max_by(|a, b| a.1.total_cmp(&b.1));
        text = match largest {
            _ if c.resonant => text.and(", exact resonance."),
            Some((n, _)) if n == c.n => {
                text.and(", and its amplitude is the largest of the response's harmonics.")
            }
            Some((n, _)) => text
                .and(", but the largest amplitude of the response is that of the harmonic ")
                .and(Formula::rel(&n_sym, Op::Eq, Expr::int(i64::from(n))))
                .and(", whose drive is stronger."),
            None => text.and("."),
        };
    }
    log.push(Rule::HarmonicResponse, text, eqs);
}

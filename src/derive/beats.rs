//! The product form near resonance (beats) and the growing envelope at exact resonance.

use crate::expr::{Expr, Func, Node};
use crate::sentence;
use crate::solve::{time, Case, Problem};
use crate::steps::{Equation, Formula, Op, Operand, Rule, StepLog};

/// How close to `omega_n` a forcing frequency must be, relative to `omega_n`, for the
/// response to be presented as beats.
pub const BEATS_RELATIVE_DETUNING: f64 = 0.1;

/// The beat form (15) of the response `X (cos(w t) - cos(w_n t))`.
#[derive(Clone, Debug)]
pub struct Beats {
    /// `2 f0 / (w_n^2 - w^2)`.
    pub amplitude: Expr,
    /// The slow envelope `2 f0/(w_n^2 - w^2) sin((w_n - w) t / 2)`; it is drawn as ± itself.
    pub envelope: Expr,
    /// The fast carrier `sin((w_n + w) t / 2)`.
    pub carrier: Expr,
    /// The carrier's period `4 pi / (w_n + w)`.
    pub carrier_period: Expr,
    /// The envelope term's period `4 pi / |w_n - w|`.
    pub envelope_period: Expr,
    /// The audible beat period `2 pi / |w_n - w|` (loudness pulses twice per envelope period).
    pub beat_period: Expr,
}

/// The linear growth of the response at exact resonance: the envelope is `± rate * t`.
#[derive(Clone, Debug)]
pub struct Growth {
    /// The growth rate, e.g. `f0 / (2 w_n)`.
    pub rate: Expr,
    /// `rate * t`.
    pub envelope: Expr,
}

/// The beat form, when the forcing is one cosine near `omega_n` and the system starts at rest.
pub fn beats(p: &Problem, case: &Case, log: &mut StepLog) -> Option<Beats> {
    if case.resonant || !p.x0.is_zero() || !p.v0.is_zero() || !p.damping.is_zero() {
        return None;
    }
    let [term] = p.forcing.terms() else {
        return None;
    };
    let (f0, rest) = term.split_coeff();
    let Node::Func(Func::Cos, arg) = rest.node() else {
        return None;
    };
    let w = arg.polynomial_in(&time()).ok()?.coeff(1);
    let (wv, wnv) = (w.to_f64()?, p.omega_n.to_f64()?);
    if (wv - wnv).abs() > BEATS_RELATIVE_DETUNING * wnv {
        return None;
    }
    let t = Expr::time();
    let wn = &p.omega_n;
    let x = Expr::div(
        &Expr::num(f0),
        &Expr::sub(&Expr::powi(wn, 2), &Expr::powi(&w, 2)),
    );
    let amplitude = Expr::mul([Expr::int(2), x.clone()]);
    let half = |e: Expr| Expr::mul([e, Expr::ratio(1, 2), t.clone()]);
    let detuning = Expr::sub(wn, &w);
    let abs_detuning = if wnv >= wv {
        detuning.clone()
    } else {
        Expr::neg(&detuning)
    };
    let envelope = Expr::mul([amplitude.clone(), Expr::sin(half(detuning))]);
    let carrier = Expr::sin(half(Expr::add([wn.clone(), w.clone()])));
    let four_pi = Expr::mul([Expr::int(4), Expr::pi()]);
    let beats = Beats {
        carrier_period: Expr::div(&four_pi, &Expr::add([wn.clone(), w.clone()])),
        envelope_period: Expr::div(&four_pi, &abs_detuning),
        beat_period: Expr::div(&Expr::mul([Expr::int(2), Expr::pi()]), &abs_detuning),
        amplitude,
        envelope: envelope.clone(),
        carrier: carrier.clone(),
    };
    let q = Expr::var(&p.coordinate);
    log.push_cited(
        Rule::Beats,
        sentence![
            "The forcing frequency is close to the natural frequency and the system starts at rest, so the response is a fast carrier inside a slow envelope (",
            identity(&w, wn),
            "). The envelope term has period ",
            Expr::var("T_envelope"),
            "; the loudness pulses twice per envelope period, so the audible beat period is ",
            Expr::var("T_beat"),
            "."
        ],
        vec![
            Equation::new(q.clone(), Expr::mul([x, Expr::sub(&Expr::cos(Expr::mul([w.clone(), t.clone()])), &Expr::cos(Expr::mul([wn.clone(), t.clone()])))])),
            Equation::new(q, Expr::mul([envelope, carrier])),
            Equation::define("T_carrier", beats.carrier_period.clone()),
            Equation::define("T_envelope", beats.envelope_period.clone()),
            Equation::define("T_beat", beats.beat_period.clone()),
        ],
        Some("(13)–(17)"),
    );
    Some(beats)
}

/// `cos(w t) - cos(wn t) = -2 sin((w + wn) t/2) sin((w - wn) t/2)`, the identity behind the
/// product form.
fn identity(w: &Expr, wn: &Expr) -> Formula {
    let t = Expr::time();
    let half = |f: Expr| Expr::mul([Expr::ratio(1, 2), f, t.clone()]);
    Formula::rel(
        Expr::sub(
            &Expr::cos(Expr::mul([w.clone(), t.clone()])),
            &Expr::cos(Expr::mul([wn.clone(), t.clone()])),
        ),
        Op::Eq,
        Expr::mul([
            Expr::int(-2),
            Expr::sin(half(Expr::add([w.clone(), wn.clone()]))),
            Expr::sin(half(Expr::sub(w, wn))),
        ]),
    )
}

/// The growth rate at exact resonance: the size of the coefficients of `t cos` and `t sin`.
pub fn growth(case: &Case, log: &mut StepLog) -> Option<Growth> {
    // Only a sinusoid at an undamped root grows without bound; a drive at a damped root
    // (an exponential factor) decays with it.
    if !case.resonant
        || case
            .frequencies
            .iter()
            .any(|f| f.multiplicity > 0 && !f.rate.is_zero())
    {
        return None;
    }
    let t = time();
    let mut squares = Vec::new();
    for term in case.particular.terms() {
        let mut has_t = false;
        let mut coeff = Vec::new();
        for f in term.factors() {
            if f.as_sym() == Some(&t) {
                has_t = true;
            } else if !f.contains(&t) {
                coeff.push(f.clone());
            }
        }
        if has_t {
            squares.push(Expr::powi(&Expr::mul(coeff), 2));
        }
    }
    if squares.is_empty() {
        return None;
    }
    let rate = Expr::sqrt(Expr::add(squares).together());
    let envelope = Expr::mul([rate.clone(), Expr::time()]);
    log.push_cited(
        Rule::Resonance,
        sentence![
            "At resonance the amplitude grows linearly without bound; the envelope of the response is ",
            Formula::rel(
                Expr::var("envelope"),
                Op::Eq,
                Operand::PlusMinus(Expr::zero(), envelope.clone())
            ),
            "."
        ],
        vec![Equation::define("envelope", envelope.clone())],
        Some("(21)"),
    );
    Some(Growth { rate, envelope })
}

//! Solving `q'' + b q' + omega_n^2 q = f(t)` by undetermined coefficients, with initial
//! conditions.
//!
//! The forcing is split into groups of one exponent `a + i w` each (`t^k e^(a t) cos(w t)`,
//! `t^k e^(a t) sin(w t)`; `a = 0` without an exponential, polynomials at `w = 0`). For each
//! group the guess is `t^s` times the general polynomial-times-exponential-times-trigonometric
//! form, where `s` is the multiplicity of `a + i w` as a root of the characteristic
//! polynomial: that is the modification rule, and exact resonance is nothing more than
//! `s = 1` (a drive at a damped system's own decaying mode is `s = 1` too, and a drive at the
//! double root of critical damping `s = 2`). The guess is substituted, coefficients of like functions are
//! equated, and the linear system is solved exactly.
//!
//! **Invariant:** the solver decides every equality it relies on exactly, or says it cannot:
//! with symbolic parameters it returns one [`Case`] per outcome, each with its condition.

mod linear;
pub mod quasi;
mod resonance;
pub mod steady;

pub use resonance::{Decision, Reason};

use crate::expr::{Expr, Func, Node, Symbol};
use crate::sentence;
use crate::steps::{Condition, Equation, Formula, Op, Operand, Rule, Sentence, StepLog};
use num_traits::Signed;
use std::collections::BTreeMap;

/// Why the solver refused.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SolveError {
    /// A forcing term outside the family polynomial in t × e^(a t) × cos/sin(w t).
    #[error("the forcing term `{0}` is not of the form polynomial in t × exp(a t) × cos or sin of (w t); undetermined coefficients cannot handle it")]
    UnsupportedForcing(String),
    /// An equality could not be decided.
    #[error("cannot decide whether {0}")]
    Undecidable(String),
    /// The linear system for the coefficients was singular.
    #[error("the equations for the undetermined coefficients are singular")]
    Singular,
    /// A resonant particular solution derived on its own failed its check (a bug).
    #[error("internal error: the particular solution {0} does not satisfy its equation")]
    ParticularCheck(String),
    /// An operation of the symbolic core failed.
    #[error("{0}")]
    Op(#[from] crate::expr::OpError),
}

/// The problem in standard form: `q'' + damping q' + omega_n^2 q = forcing`.
#[derive(Clone, Debug)]
pub struct Problem {
    /// The coordinate's name.
    pub coordinate: String,
    /// The coefficient of `q'` (zero for the undamped module).
    pub damping: Expr,
    /// The natural frequency (positive).
    pub omega_n: Expr,
    /// The forcing per unit inertia, `f(t)`.
    pub forcing: Expr,
    /// `q(0)`.
    pub x0: Expr,
    /// `q'(0)`.
    pub v0: Expr,
    /// The damping regime, when the caller has fixed it (a case of a symbolic damping ratio);
    /// `None` to decide it from the numbers.
    pub regime: Option<Regime>,
    /// The symbol to write for the damped frequency in the underdamped case (e.g. `omega_d`),
    /// or `None` to write its value.
    pub damped_frequency: Option<Expr>,
    /// A condition that holds for the whole problem (e.g. `zeta < 1`), joined to the cases'.
    pub condition: Option<Condition>,
}

impl Problem {
    /// `e` as shown: with `omega_n` taken out of radicals when it is a symbol (it is
    /// positive), so that `sqrt(omega_n^2 zeta^2 - omega_n^2)` reads `omega_n sqrt(zeta^2 - 1)`.
    /// The algebra keeps `e` as it is.
    pub fn shown(&self, e: &Expr) -> Expr {
        match self.omega_n.as_sym() {
            Some(wn) => e.pull_radical_squares(&|s: &Symbol| s == wn),
            None => e.clone(),
        }
    }

    /// An undamped problem with no fixed regime.
    pub fn undamped(coordinate: &str, omega_n: Expr, forcing: Expr, x0: Expr, v0: Expr) -> Problem {
        Problem {
            coordinate: coordinate.to_string(),
            damping: Expr::zero(),
            omega_n,
            forcing,
            x0,
            v0,
            regime: None,
            damped_frequency: None,
            condition: None,
        }
    }

    /// The operator of the equation applied to `x(t)`: `x'' + damping x' + omega_n^2 x`.
    pub fn operator(&self, x: &Expr) -> Result<Expr, SolveError> {
        let t = time();
        let v = x.diff(&t)?;
        Ok(Expr::add([
            v.diff(&t)?,
            Expr::mul([self.damping.clone(), v]),
            Expr::mul([Expr::powi(&self.omega_n, 2), x.clone()]),
        ]))
    }
}

/// The kind of the characteristic roots of `r^2 + b r + omega_n^2`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Regime {
    /// `b = 0`: roots `±i omega_n`.
    Undamped,
    /// `0 < zeta < 1`: complex roots `-zeta omega_n ± i omega_d`.
    Underdamped,
    /// `zeta = 1`: the double root `-omega_n`.
    CriticallyDamped,
    /// `zeta > 1`: two real negative roots.
    Overdamped,
}

impl Regime {
    /// A short name, e.g. "underdamped".
    pub fn name(self) -> &'static str {
        match self {
            Regime::Undamped => "undamped",
            Regime::Underdamped => "underdamped",
            Regime::CriticallyDamped => "critically damped",
            Regime::Overdamped => "overdamped",
        }
    }
}

/// One kind of function in a guess: `t^power * cos(freq t)` or `t^power * sin(freq t)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Trig {
    /// cos (or 1 at frequency 0).
    Cos,
    /// sin.
    Sin,
}

/// The forcing terms of one exponent `rate + i freq`: `t^k e^(rate t) cos/sin(freq t)`.
#[derive(Clone, Debug)]
struct Group {
    /// The exponential rate (zero without an exponential factor).
    rate: Expr,
    freq: Expr,
    /// `(power of t, trig) -> coefficient`.
    coeffs: BTreeMap<(u32, Trig), Expr>,
}

/// Whether a forcing frequency is at resonance, and why that is known.
#[derive(Clone, Debug)]
pub struct FrequencyCase {
    /// The forcing frequency.
    pub frequency: Expr,
    /// The exponential rate of the forcing terms (`e^(rate t)`; left out of the JSON when 0).
    pub rate: Expr,
    /// The multiplicity `s` used by the modification rule.
    pub multiplicity: u32,
    /// How the comparison with `omega_n` was decided.
    pub reason: Reason,
}

/// The solution in one case.
#[derive(Clone, Debug)]
pub struct Case {
    /// The condition of this case (`None` when decided from numbers).
    pub condition: Option<Condition>,
    /// Each forcing frequency and its resonance decision.
    pub frequencies: Vec<FrequencyCase>,
    /// The homogeneous solution with constants `A_1`, `A_2`.
    pub homogeneous: Expr,
    /// The particular solution.
    pub particular: Expr,
    /// The constants from the initial conditions.
    pub constants: Vec<Equation>,
    /// The response `q(t)`.
    pub response: Expr,
    /// Its time derivative.
    pub velocity: Expr,
    /// True when some forcing frequency is exactly at resonance.
    pub resonant: bool,
    /// The forcing as solved in this case (a symbolic frequency set to `omega_n` in its
    /// resonance case).
    pub forcing: Expr,
    /// The damping regime of this case.
    pub regime: Regime,
    /// The homogeneous part of the response with its constants: the transient when damped.
    pub transient: Expr,
}

/// The symbol `t`.
pub fn time() -> Symbol {
    match Expr::time().node() {
        Node::Sym(t) => t.clone(),
        _ => Symbol::new("t"),
    }
}

/// Solves the problem. With symbolic parameters the result holds one case per resonance
/// outcome, each with its condition; with numbers, exactly one case.
pub fn solve(p: &Problem, log: &mut StepLog) -> Result<Vec<Case>, SolveError> {
    let groups = classify(&p.forcing)?;
    let regime = match p.regime {
        Some(r) => r,
        None => regime_of(&p.damping, &p.omega_n)?,
    };
    let q = Symbol::new(&p.coordinate);
    let (homogeneous, text, homogeneous_cite) = homogeneous_solution(p, regime);
    log.set_condition(p.condition.clone());
    log.push_cited(
        Rule::Homogeneous,
        text,
        vec![Equation::new(
            Expr::sym(q.derivative(0)),
            p.shown(&homogeneous),
        )],
        homogeneous_cite,
    );

    // The module's equations describe sinusoids and polynomials only.
    let module_form = groups.iter().all(|g| g.rate.is_zero());
    // Decide resonance for each group; undecided ones split the cases.
    let matches: Vec<Match> = groups.iter().map(|g| decide(p, regime, g)).collect();
    let undecided: Vec<usize> = (0..groups.len())
        .filter(|&i| matches[i].multiplicity.is_none())
        .collect();
    // Per scenario and group: the multiplicity and, for an assumed root, the root it is
    // retuned to.
    type Scenario = (Option<Condition>, Vec<(u32, Option<(Expr, Expr)>)>);
    let mut scenarios: Vec<Scenario> = Vec::new();
    let base: Vec<(u32, Option<(Expr, Expr)>)> = matches
        .iter()
        .map(|m| (m.multiplicity.unwrap_or(0), None))
        .collect();
    if undecided.is_empty() {
        scenarios.push((None, base));
    } else {
        let general = Condition(
            undecided
                .iter()
                .flat_map(|&i| matches[i].if_root.iter().map(move |r| (i, r)))
                .map(|(i, r)| r.relation(&groups[i], Op::Ne))
                .collect(),
        );
        scenarios.push((Some(general), base.clone()));
        let per_case: &[usize] = if undecided.len() <= MAX_RESONANCE_CASES {
            &undecided
        } else {
            &[]
        };
        for &i in per_case {
            for root in &matches[i].if_root {
                let mut s = base.clone();
                s[i] = (
                    root.multiplicity,
                    Some((root.rate.clone(), root.freq_value.clone())),
                );
                scenarios.push((Some(root.condition(&groups[i])), s));
            }
        }
    }
    let mut cases = Vec::new();
    for (condition, plan) in scenarios {
        let resonant: Vec<bool> = plan.iter().map(|(m, _)| *m > 0).collect();
        let condition = Condition::join(p.condition.as_ref(), condition.as_ref());
        log.set_condition(condition.clone());
        let mut freq_cases = Vec::new();
        let mut particular_terms = Vec::new();
        // The unknown coefficients are numbered through the case: X_1, X_2, ... (one index).
        let mut unknowns_used = 0;
        let mut forcing_terms = Vec::new();
        let mut shown_terms = Vec::new();
        for (i, g) in groups.iter().enumerate() {
            let mut g = g.clone();
            let reason = matches[i].reason.clone();
            let original = g.clone();
            if let (_, Some((rate, freq))) = &plan[i] {
                // In the resonance case the forcing's exponent is the root itself.
                g = retune(&g, rate, freq);
            }
            let s = plan[i].0;
            let why = reason.sentence();
            let text = if !original.rate.is_zero() {
                exponent_sentence(&original, s, why)
            } else if resonant[i] {
                sentence![
                    "The forcing frequency ",
                    original.freq.clone(),
                    " equals the natural frequency ",
                    &p.omega_n,
                    " ("
                ]
                .extend(why)
                .and(").")
            } else if g.freq.is_zero() {
                sentence!["The forcing has frequency 0 ("]
                    .extend(why)
                    .and(").")
            } else if regime != Regime::Undamped {
                sentence!["The forcing frequency is ", &g.freq, "; "]
                    .extend(why)
                    .and(".")
            } else {
                sentence![
                    "The forcing frequency ",
                    &g.freq,
                    " differs from the natural frequency ",
                    &p.omega_n,
                    " ("
                ]
                .extend(why)
                .and(").")
            };
            log.push(Rule::ResonanceTest, text, vec![]);
            freq_cases.push(FrequencyCase {
                frequency: g.freq.clone(),
                rate: g.rate.clone(),
                multiplicity: s,
                reason,
            });
            let forcing = group_expr(&g);
            let (xp, shown) =
                particular_for_group(p, &g, &forcing, s, groups.len(), &mut unknowns_used, log)?;
            forcing_terms.push(forcing);
            particular_terms.push(xp);
            shown_terms.push(shown);
        }
        let particular = Expr::add(particular_terms);
        // As shown: each coefficient one simplified fraction times its function.
        let shown_particular = Expr::add(shown_terms);
        if groups.len() > 1 {
            log.push(
                Rule::ParticularSolution,
                "By linearity the particular solution is the sum of those for each forcing frequency.",
                vec![Equation::new(Expr::var(&format!("{}_p", p.coordinate)), shown_particular.clone())],
            );
        }
        let total = Expr::add([homogeneous.clone(), particular.clone()]);
        log.push_cited(
            Rule::TotalSolution,
            "The equation is linear, so the total solution is the homogeneous solution plus the particular solution.",
            vec![Equation::new(Expr::var(&p.coordinate), p.shown(&Expr::add([homogeneous.clone(), shown_particular.clone()])))],
            cite(p, if resonant.iter().any(|&r| r) { "(20)" } else { "(8), (9)" })
                .filter(|_| module_form),
        );
        // Initial conditions: q(0) = x0, q'(0) = v0, linear in A_1, A_2.
        let at0: BTreeMap<Symbol, Expr> = [(time(), Expr::zero())].into_iter().collect();
        let by_substitution =
            || -> Result<_, SolveError> { Ok((total.subs(&at0), total.diff(&time())?.subs(&at0))) };
        let (x_at0, v_at0) = match quasi::value_and_slope_at_zero(&total.expand()) {
            Some(found) => {
                debug_assert_eq!(
                    Some(&found),
                    by_substitution().ok().as_ref(),
                    "initial values of {total:?}"
                );
                found
            }
            None => by_substitution()?,
        };
        // The given value on the left, so that a long right side breaks into lines.
        let eq_pos = Equation::new(p.x0.clone(), x_at0);
        let eq_vel = Equation::new(p.v0.clone(), v_at0);
        // As shown: the terms free of the constants as one fraction, its denominator written
        // as the particular solution shows it, the numerator collected by the amplitudes and
        // the initial values.
        let known = shown_denominators(&shown_particular);
        let mut syms: Vec<Symbol> = groups.iter().flat_map(amplitude_symbols).collect();
        syms.extend(
            [&p.x0, &p.v0]
                .into_iter()
                .filter_map(|e| e.as_sym().cloned()),
        );
        let shown_ic = |e: &Expr| -> Expr {
            let (with, free): (Vec<Expr>, Vec<Expr>) =
                e.terms().iter().cloned().partition(|t| {
                    t.contains(&Symbol::new("A_1")) || t.contains(&Symbol::new("A_2"))
                });
            let mut terms = with;
            terms.push(not_much_longer(Expr::add(free), |e| {
                e.display_fraction_with(&syms, &known)
            }));
            Expr::add(terms)
        };
        let unknowns = [Symbol::new("A_1"), Symbol::new("A_2")];
        let sol = linear::solve_linear(
            &[
                Expr::sub(&eq_pos.lhs, &eq_pos.rhs),
                Expr::sub(&eq_vel.lhs, &eq_vel.rhs),
            ],
            &unknowns,
        )?;
        let constants: Vec<Equation> = unknowns
            .iter()
            .zip(&sol)
            .map(|(u, v)| Equation::new(Expr::sym(u.clone()), v.clone()))
            .collect();
        let mut ic_eqs: Vec<Equation> = [eq_pos, eq_vel]
            .iter()
            .map(|q| Equation::new(q.lhs.clone(), p.shown(&shown_ic(&q.rhs))))
            .collect();
        ic_eqs.extend(constants.iter().map(|c| {
            Equation::new(
                c.lhs.clone(),
                not_much_longer(p.shown(&c.rhs), |e| e.display_fraction_with(&syms, &known)),
            )
        }));
        log.push_cited(
            Rule::InitialConditions,
            sentence![
                "Setting ",
                Formula::rel(Expr::time(), Op::Eq, Expr::zero()),
                " in the total solution and in its derivative and equating them to the initial position and velocity gives two linear equations for ",
                Expr::var("A_1"),
                " and ",
                Expr::var("A_2"),
                "."
            ],
            ic_eqs,
            cite(p, "(10), (11)").filter(|_| module_form),
        );
        let values: BTreeMap<Symbol, Expr> = unknowns.iter().cloned().zip(sol).collect();
        // The particular solution is free of A_1 and A_2, and no term of it combines with
        // one of the homogeneous solution (those have a constant each): the response is the
        // transient plus the particular solution.
        let transient = homogeneous.subs(&values).expand();
        let response = Expr::add([transient.clone(), particular.clone()]).expand();
        debug_assert_eq!(response, total.subs(&values).expand(), "response");
        let velocity = response.diff(&time())?.expand();
        log.push_cited(
            Rule::Response,
            "Substituting the constants gives the total response.",
            vec![Equation::new(Expr::var(&p.coordinate), p.shown(&response))],
            cite(p, response_citation(&groups, &resonant)).filter(|_| module_form),
        );
        cases.push(Case {
            condition,
            frequencies: freq_cases,
            homogeneous: homogeneous.clone(),
            particular,
            constants,
            resonant: resonant.iter().any(|&r| r),
            forcing: Expr::add(forcing_terms),
            regime,
            transient,
            response,
            velocity,
        });
    }
    if undecided.len() > MAX_RESONANCE_CASES {
        // Too many frequencies for a case each: by linearity, resonance of one of them changes
        // only its own particular solution, so give that once per frequency.
        for &i in &undecided {
            let Some(root) = matches[i].if_root.first() else {
                continue;
            };
            let g = retune(&groups[i], &root.rate, &root.freq_value);
            let condition = root.condition(&groups[i]);
            log.set_condition(Condition::join(p.condition.as_ref(), Some(&condition)));
            log.push(
                Rule::ResonanceTest,
                sentence![
                    "If the forcing frequency ",
                    &groups[i].freq,
                    " equals the natural frequency ",
                    &p.omega_n,
                    ", only the particular solution for this forcing changes (the equation is linear); the constants ",
                    Expr::var("A_1"),
                    " and ",
                    Expr::var("A_2"),
                    " then follow from the initial conditions as in the general case."
                ],
                vec![],
            );
            let forcing = group_expr(&g);
            let (xp, _) = particular_for_group(
                p,
                &g,
                &forcing,
                root.multiplicity,
                groups.len(),
                &mut 0,
                log,
            )?;
            // No case check covers it: check it here.
            let residual = Expr::sub(&p.operator(&xp)?, &forcing);
            if !residual.is_identically_zero() {
                return Err(SolveError::ParticularCheck(xp.to_string()));
            }
        }
    }
    log.set_condition(None);
    Ok(cases)
}

/// What the modification rule needs to know about one group: the multiplicity of its
/// exponent `rate + i freq` among the characteristic roots, decided or not.
struct Match {
    /// `Some(s)` when decided; `None` when it depends on the parameters.
    multiplicity: Option<u32>,
    reason: Reason,
    /// The roots that the exponent may equal when undecided: each is a case of its own.
    if_root: Vec<RootMatch>,
}

/// A characteristic root `rate ± i freq` that an undecided exponent may equal, with the
/// multiplicity it has then.
struct RootMatch {
    multiplicity: u32,
    rate: Expr,
    /// As the conditions write it (`omega_d` where the problem names the damped frequency).
    freq: Expr,
    /// Its value in the problem's symbols, which the retuned group uses so that the
    /// substitution cancels exactly.
    freq_value: Expr,
}

impl RootMatch {
    /// `exponent op root`: a frequency against `omega_n` without an exponential, a rate
    /// against a real root, else the complex pair `rate ± i freq`.
    fn relation(&self, g: &Group, op: Op) -> Formula {
        if g.rate.is_zero() && self.rate.is_zero() {
            return Formula::rel(&g.freq, op, &self.freq);
        }
        if g.freq.is_zero() && self.freq.is_zero() {
            return Formula::rel(&g.rate, op, &self.rate);
        }
        Formula::rel(
            exponent(&g.rate, &g.freq),
            op,
            exponent(&self.rate, &self.freq),
        )
    }

    /// The condition under which the exponent is this root.
    fn condition(&self, g: &Group) -> Condition {
        if g.rate.is_zero() == self.rate.is_zero() && (g.rate.is_zero() || g.freq.is_zero()) {
            return Condition(vec![self.relation(g, Op::Eq)]);
        }
        Condition(vec![
            Formula::rel(&g.rate, Op::Eq, &self.rate),
            Formula::rel(&g.freq, Op::Eq, &self.freq),
        ])
    }
}

/// `rate ± i freq` for a sentence (the rate alone at frequency 0).
fn exponent(rate: &Expr, freq: &Expr) -> Operand {
    if freq.is_zero() {
        Operand::Expr(rate.clone())
    } else {
        Operand::PlusMinus(rate.clone(), Expr::mul([Expr::var("i"), freq.clone()]))
    }
}

/// The resonance test of a group with an exponential factor.
fn exponent_sentence(g: &Group, s: u32, why: Sentence) -> Sentence {
    let text = sentence![
        "The forcing's exponent ",
        Formula::rel(Expr::var("s"), Op::Eq, exponent(&g.rate, &g.freq)),
    ];
    if s > 0 {
        text.and(format!(
            " is a root of the characteristic equation of multiplicity {s} ("
        ))
        .extend(why)
        .and(").")
    } else {
        text.and(" is not a root of the characteristic equation (")
            .extend(why)
            .and(").")
    }
}

/// The exact comparison of `a` and `b`: `Some(true)` equal, `Some(false)` different,
/// `None` when it depends on the parameters.
fn same(a: &Expr, b: &Expr) -> Option<bool> {
    resonance::sign(&Expr::sub(a, b)).map(|o| o == std::cmp::Ordering::Equal)
}

/// The multiplicity of a group's exponent `rate + i freq` among the characteristic roots of
/// the regime: the modification rule's `s`.
fn decide(p: &Problem, regime: Regime, g: &Group) -> Match {
    let decided = |m: u32, reason: Reason| Match {
        multiplicity: Some(m),
        reason,
        if_root: Vec::new(),
    };
    if g.rate.is_zero() {
        // A sinusoid or a polynomial: only an undamped system has roots on the imaginary axis.
        if regime != Regime::Undamped {
            return decided(0, Reason::Damped);
        }
        if g.freq.is_zero() {
            return decided(0, Reason::ZeroFrequency);
        }
        return match resonance::decide_equal(&g.freq, &p.omega_n) {
            Decision::Equal(why) => decided(1, why),
            Decision::Distinct(why) => decided(0, why),
            Decision::Unknown => Match {
                multiplicity: None,
                reason: Reason::Assumed,
                if_root: vec![RootMatch {
                    multiplicity: 1,
                    rate: Expr::zero(),
                    freq: p.omega_n.clone(),
                    freq_value: p.omega_n.clone(),
                }],
            },
        };
    }
    // The exponent s = rate + i freq is a root of P(z) = z^2 + b z + omega_n^2 exactly when
    // P(s) = 0: for freq != 0, rate = -b/2 and freq^2 = omega_n^2 - b^2/4; for freq = 0,
    // P(rate) = 0, a double root when also P'(rate) = 2 rate + b = 0. Each is decided on
    // polynomials in the parameters, exactly.
    let wn = &p.omega_n;
    let decay = Expr::mul([Expr::ratio(-1, 2), p.damping.clone()]);
    // omega_n sqrt(1 - (decay/omega_n)^2): omega_n sqrt(1 - zeta^2) in the general case.
    let scaled_root = |inside: Expr| Expr::mul([wn.clone(), Expr::sqrt(inside)]);
    let decay_ratio_sq = Expr::powi(&Expr::div(&decay, wn), 2);
    let mut if_root = Vec::new();
    match regime {
        Regime::Undamped => return decided(0, Reason::ExponentOffAxis),
        Regime::Underdamped if g.freq.is_zero() => {
            return decided(0, Reason::RootKind { real_roots: false });
        }
        Regime::CriticallyDamped | Regime::Overdamped if !g.freq.is_zero() => {
            return decided(0, Reason::RootKind { real_roots: true });
        }
        Regime::Underdamped => {
            let wd_squared = Expr::sub(&Expr::powi(wn, 2), &Expr::powi(&decay, 2));
            let freq_squared = Expr::powi(&g.freq, 2);
            match (same(&g.rate, &decay), same(&freq_squared, &wd_squared)) {
                (Some(true), Some(true)) => {
                    return decided(1, Reason::ExactRoot { equal: true });
                }
                (Some(false), _) | (_, Some(false)) => {}
                _ => {
                    let value = scaled_root(Expr::sub(&Expr::one(), &decay_ratio_sq));
                    if_root.push(RootMatch {
                        multiplicity: 1,
                        rate: decay,
                        freq: p.damped_frequency.clone().unwrap_or_else(|| value.clone()),
                        freq_value: value,
                    });
                }
            }
        }
        Regime::CriticallyDamped => match same(&g.rate, &decay) {
            Some(true) => return decided(2, Reason::ExactRoot { equal: true }),
            Some(false) => {}
            None => if_root.push(RootMatch {
                multiplicity: 2,
                rate: decay,
                freq: Expr::zero(),
                freq_value: Expr::zero(),
            }),
        },
        Regime::Overdamped => {
            let at_rate = Expr::add([
                Expr::powi(&g.rate, 2),
                Expr::mul([p.damping.clone(), g.rate.clone()]),
                Expr::powi(wn, 2),
            ]);
            match same(&at_rate, &Expr::zero()) {
                Some(true) => return decided(1, Reason::ExactRoot { equal: true }),
                Some(false) => {}
                None => {
                    let spread = scaled_root(Expr::sub(&decay_ratio_sq, &Expr::one()));
                    for rate in [
                        Expr::add([decay.clone(), spread.clone()]),
                        Expr::sub(&decay, &spread),
                    ] {
                        if_root.push(RootMatch {
                            multiplicity: 1,
                            rate,
                            freq: Expr::zero(),
                            freq_value: Expr::zero(),
                        });
                    }
                }
            }
        }
    }
    if if_root.is_empty() {
        decided(0, Reason::ExactRoot { equal: false })
    } else {
        Match {
            multiplicity: None,
            reason: Reason::Assumed,
            if_root,
        }
    }
}

/// The largest number of forcing frequencies that cannot be compared with `omega_n` for
/// which the general solution is written out once per resonance case (the general case and
/// one case per frequency equal to `omega_n`). With more, the general solution has the
/// general case only, and each frequency's resonant particular solution is derived on its
/// own: the number of cases times their length would grow with the square of the number of
/// frequencies.
pub const MAX_RESONANCE_CASES: usize = 3;

/// Decides the damping regime from the sign of `b^2 - 4 omega_n^2`.
pub fn regime_of(damping: &Expr, omega_n: &Expr) -> Result<Regime, SolveError> {
    if damping.is_zero() {
        return Ok(Regime::Undamped);
    }
    let disc = Expr::sub(
        &Expr::powi(damping, 2),
        &Expr::mul([Expr::int(4), Expr::powi(omega_n, 2)]),
    );
    match resonance::sign(&disc) {
        Some(std::cmp::Ordering::Less) => Ok(Regime::Underdamped),
        Some(std::cmp::Ordering::Equal) => Ok(Regime::CriticallyDamped),
        Some(std::cmp::Ordering::Greater) => Ok(Regime::Overdamped),
        None => Err(SolveError::Undecidable(format!(
            "the damping ratio is below, at or above 1 ({disc} against 0)"
        ))),
    }
}

/// The homogeneous solution with constants `A_1`, `A_2`, its explanation and citation.
fn homogeneous_solution(p: &Problem, regime: Regime) -> (Expr, Sentence, Option<&'static str>) {
    let t = Expr::time();
    let (a1, a2) = (Expr::var("A_1"), Expr::var("A_2"));
    let wn = &p.omega_n;
    let decay = Expr::mul([Expr::ratio(-1, 2), p.damping.clone()]);
    let exp_of = |rate: &Expr| Expr::func(Func::Exp, Expr::mul([rate.clone(), t.clone()]));
    let r = Expr::var("r");
    let i = Expr::var("i");
    // The characteristic equation of this problem, with its own coefficients.
    let characteristic = Formula::rel(
        Operand::Sum(vec![
            Expr::powi(&r, 2),
            Expr::mul([p.damping.clone(), r.clone()]),
            Expr::powi(wn, 2),
        ]),
        Op::Eq,
        Expr::zero(),
    );
    let opening = |kind: &str, roots: Formula| {
        sentence![
            "The characteristic equation ",
            characteristic.clone(),
            " has ",
            kind,
            " ",
            roots
        ]
    };
    let constants = sentence![
        ", with the constants ",
        a1.clone(),
        " and ",
        a2.clone(),
        "."
    ];
    match regime {
        Regime::Undamped => {
            let wt = Expr::mul([wn.clone(), t.clone()]);
            let roots = Formula::rel(
                r.clone(),
                Op::Eq,
                Operand::PlusMinus(Expr::zero(), Expr::mul([i, wn.clone()])),
            );
            (
                Expr::add([
                    Expr::mul([a1.clone(), Expr::sin(wt.clone())]),
                    Expr::mul([a2.clone(), Expr::cos(wt)]),
                ]),
                opening("the roots", roots)
                    .and(", so the homogeneous solution is a sine and a cosine of the natural frequency")
                    .extend(constants),
                Some("(9)"),
            )
        }
        Regime::Underdamped => {
            let wd = p.damped_frequency.clone().unwrap_or_else(|| {
                Expr::sqrt(Expr::sub(&Expr::powi(wn, 2), &Expr::powi(&decay, 2)).together())
            });
            let roots = Formula::rel(
                r.clone(),
                Op::Eq,
                Operand::PlusMinus(decay.clone(), Expr::mul([i, wd.clone()])),
            );
            let wdt = Expr::mul([wd, t.clone()]);
            (
                Expr::mul([
                    exp_of(&decay),
                    Expr::add([
                        Expr::mul([a1.clone(), Expr::sin(wdt.clone())]),
                        Expr::mul([a2.clone(), Expr::cos(wdt)]),
                    ]),
                ]),
                opening("the complex roots", roots)
                    .and(", so the homogeneous solution is a decaying oscillation at the damped frequency")
                    .extend(constants),
                None,
            )
        }
        Regime::CriticallyDamped => (
            Expr::mul([
                exp_of(&decay),
                Expr::add([a1.clone(), Expr::mul([a2.clone(), t.clone()])]),
            ]),
            opening("the double root", Formula::rel(r.clone(), Op::Eq, &decay))
                .and(", so the homogeneous solution is a first-degree polynomial in ")
                .and(t.clone())
                .and(" times a decaying exponential")
                .extend(constants),
            None,
        ),
        Regime::Overdamped => {
            let root = Expr::sqrt(Expr::sub(&Expr::powi(&decay, 2), &Expr::powi(wn, 2)).together());
            let r1 = Expr::add([decay.clone(), root.clone()]);
            let r2 = Expr::sub(&decay, &root);
            (
                Expr::add([
                    Expr::mul([a1.clone(), exp_of(&r1)]),
                    Expr::mul([a2.clone(), exp_of(&r2)]),
                ]),
                opening(
                    "two real negative roots",
                    Formula::rel(
                        r.clone(),
                        Op::Eq,
                        Operand::PlusMinus(decay.clone(), p.shown(&root)),
                    ),
                )
                .and(", so the homogeneous solution is a sum of two decaying exponentials")
                .extend(constants),
                None,
            )
        }
    }
}

/// The module's equation numbers for a group: none for an exponential drive, which the
/// module does not treat.
fn cite_for(p: &Problem, g: &Group, eq: &'static str) -> Option<&'static str> {
    if g.rate.is_zero() {
        cite(p, eq)
    } else {
        None
    }
}

/// The module's equation numbers apply to the undamped system only.
fn cite(p: &Problem, eq: &'static str) -> Option<&'static str> {
    p.damping.is_zero().then_some(eq)
}

/// The module's equation for the total response: (21) at resonance, (22) for sine forcing,
/// (12) otherwise.
fn response_citation(groups: &[Group], resonant: &[bool]) -> &'static str {
    let sine = groups
        .iter()
        .any(|g| g.coeffs.keys().any(|(_, kind)| *kind == Trig::Sin));
    if sine {
        "(22)"
    } else if resonant.iter().any(|&r| r) {
        "(21)"
    } else {
        "(12)"
    }
}

/// The group with its exponent replaced by a characteristic root (the resonance case of a
/// symbolic exponent): `freq = omega_n` without damping.
fn retune(g: &Group, rate: &Expr, freq: &Expr) -> Group {
    Group {
        rate: rate.clone(),
        freq: freq.clone(),
        coeffs: g.coeffs.clone(),
    }
}

fn trig_of(kind: Trig, freq: &Expr) -> Expr {
    let arg = Expr::mul([freq.clone(), Expr::time()]);
    match kind {
        Trig::Cos => Expr::cos(arg),
        Trig::Sin => Expr::sin(arg),
    }
}

/// `t^k * e^(rate t) * cos/sin(freq t)` (no exponential at rate 0, a plain power of t times
/// it at frequency 0).
fn basis_function(k: u32, kind: Trig, rate: &Expr, freq: &Expr) -> Expr {
    let tk = Expr::powi(&Expr::time(), i64::from(k));
    let mut factors = vec![tk];
    if !rate.is_zero() {
        factors.push(Expr::func(
            Func::Exp,
            Expr::mul([rate.clone(), Expr::time()]),
        ));
    }
    if !freq.is_zero() {
        factors.push(trig_of(kind, freq));
    }
    Expr::mul(factors)
}

/// The particular solution for the forcing `rhs` of one group (its `group_expr`), with the
/// modification rule's multiplicity `s`.
fn particular_for_group(
    p: &Problem,
    g: &Group,
    rhs: &Expr,
    s: u32,
    ngroups: usize,
    unknowns_used: &mut usize,
    log: &mut StepLog,
) -> Result<(Expr, Expr), SolveError> {
    let degree = g.coeffs.keys().map(|(k, _)| *k).max().unwrap_or(0);
    let kinds: &[Trig] = if g.freq.is_zero() {
        &[Trig::Cos]
    } else {
        &[Trig::Cos, Trig::Sin]
    };
    // Without damping, L = D^2 + omega_n^2 maps t^j cos and t^j sin into the class of the same
    // parity (j + [sin]) mod 2; the guess needs only the classes that the forcing has.
    let parity = |k: u32, kind: Trig| (k + u32::from(kind == Trig::Sin)) % 2;
    let classes: Vec<u32> = g.coeffs.keys().map(|&(k, kind)| parity(k, kind)).collect();
    // The guess multiplied by t^shift: t^(j + shift) cos and sin for each power j of the
    // forcing's polynomial (the usual guess is shift = 0).
    let basis_for = |shift: u32| {
        let mut basis = Vec::new();
        for j in 0..=degree {
            for &kind in kinds {
                let k = j + shift;
                if p.damping.is_zero() && g.rate.is_zero() && !classes.contains(&parity(k, kind)) {
                    continue;
                }
                basis.push((k, kind));
            }
        }
        basis
    };
    let basis = basis_for(s);
    let first = *unknowns_used;
    *unknowns_used += basis.len();
    let name = |i: usize| {
        if ngroups == 1 && basis.len() == 1 {
            "X".to_string()
        } else {
            format!("X_{}", first + i + 1)
        }
    };
    let unknowns: Vec<Symbol> = (0..basis.len()).map(|i| Symbol::new(&name(i))).collect();
    let guess = Expr::add(
        basis
            .iter()
            .zip(&unknowns)
            .map(|(&(k, kind), u)| {
                Expr::mul([
                    Expr::sym(u.clone()),
                    basis_function(k, kind, &g.rate, &g.freq),
                ])
            })
            .collect::<Vec<_>>(),
    );
    let xp_name = format!("{}_p", p.coordinate);
    if s > 0 {
        // The usual guess is the forcing's own form, built as the guess is, without t^s.
        let plain = basis_for(0)
            .into_iter()
            .enumerate()
            .map(|(i, (k, kind))| {
                Expr::mul([
                    Expr::var(&name(i)),
                    basis_function(k, kind, &g.rate, &g.freq),
                ])
            })
            .collect::<Vec<_>>();
        let power = Expr::powi(&Expr::time(), i64::from(s));
        let mut text = sentence![
            "The usual guess ",
            Expr::add(plain),
            if g.rate.is_zero() {
                ", of the forcing's own form, solves the homogeneous equation, because its frequency is a root of the characteristic equation; by the modification rule it is multiplied by "
            } else {
                ", of the forcing's own form, solves the homogeneous equation, because its exponent is a root of the characteristic equation; by the modification rule it is multiplied by "
            },
            power,
        ];
        if p.damping.is_zero() && g.rate.is_zero() {
            text =
                text.and(" (without damping, only the terms of the forcing's parity are needed)");
        }
        log.push_cited(
            Rule::ModificationRule,
            text.and("."),
            vec![Equation::new(Expr::var(&xp_name), guess.clone())],
            Some("(18)"),
        );
    } else {
        log.push_cited(
            Rule::GuessParticular,
            "Undetermined coefficients: guess a particular solution of the same form as the forcing.",
            vec![Equation::new(Expr::var(&xp_name), guess.clone())],
            cite_for(p, g, "(4)"),
        );
    }
    // L[guess] = forcing of this group.
    let lhs = p.operator(&guess)?.expand();
    log.push_cited(
        Rule::Substitute,
        "Substitute the guess into the equation of motion.",
        vec![Equation::new(lhs.clone(), rhs.clone())],
        cite_for(p, g, if s > 0 { "(19)" } else { "(5)" }),
    );
    let lhs_c = decompose(&lhs, &g.rate, &g.freq)?;
    let mut rows: std::collections::BTreeSet<(u32, Trig)> = lhs_c.keys().cloned().collect();
    rows.extend(g.coeffs.keys().cloned());
    let equations: Vec<Expr> = rows
        .iter()
        .map(|r| {
            Expr::sub(
                lhs_c.get(r).unwrap_or(&Expr::zero()),
                g.coeffs.get(r).unwrap_or(&Expr::zero()),
            )
        })
        .collect();
    let values = linear::solve_linear(&equations, &unknowns)?;
    // As shown: each coefficient over one denominator, factored where shorter, its numerator
    // collected by the forcing's amplitudes.
    let amplitudes = amplitude_symbols(g);
    let shown: Vec<Expr> = values
        .iter()
        .map(|v| v.display_fraction(&amplitudes))
        .collect();
    let eqs: Vec<Equation> = unknowns
        .iter()
        .zip(&shown)
        .map(|(u, v)| Equation::new(Expr::sym(u.clone()), v.clone()))
        .collect();
    log.push_cited(
        Rule::MatchCoefficients,
        "Equate the coefficients of like functions on both sides and solve for the unknown coefficients.",
        eqs,
        cite_for(p, g, if s > 0 { "(19)" } else { "(6)" }),
    );
    let map: BTreeMap<Symbol, Expr> = unknowns.into_iter().zip(values).collect();
    let xp = guess.subs(&map).expand();
    let shown_xp = Expr::add(
        basis
            .iter()
            .zip(shown)
            .map(|(&(k, kind), c)| Expr::mul([c, basis_function(k, kind, &g.rate, &g.freq)]))
            .collect::<Vec<_>>(),
    );
    debug_assert!(
        Expr::sub(&shown_xp, &xp).is_identically_zero(),
        "shown particular solution {shown_xp:?}"
    );
    log.push_cited(
        Rule::ParticularSolution,
        "The particular solution for this forcing.",
        vec![Equation::new(Expr::var(&xp_name), shown_xp.clone())],
        cite_for(p, g, if s > 0 { "(18), (19)" } else { "(7)" }),
    );
    Ok((xp, shown_xp))
}

/// `shown(e)`, unless `e`'s terms have more than one sum in their denominators (terms of
/// several frequencies: one denominator would multiply theirs, and its numerator would be far
/// longer than the sum, as for the harmonics of a periodic drive) or it is more than a
/// quarter longer than `e`.
fn not_much_longer(e: Expr, shown: impl Fn(&Expr) -> Expr) -> Expr {
    let sums = e
        .terms()
        .iter()
        .flat_map(|t| t.factors().iter().map(Expr::split_pow))
        .filter(|(b, x)| {
            matches!(b.node(), Node::Add(_))
                && x.as_num()
                    .is_some_and(|q| q.is_integer() && num_traits::Signed::is_negative(q))
        })
        .map(|(b, _)| b)
        .collect::<std::collections::BTreeSet<Expr>>();
    if sums.len() > 1 {
        return e;
    }
    let s = shown(&e);
    if 4 * crate::expr::display_size(&s) <= 5 * crate::expr::display_size(&e) {
        s
    } else {
        e
    }
}

/// The sums in the denominators of the terms of `e` (the forms a shown result is written in).
fn shown_denominators(e: &Expr) -> Vec<Expr> {
    let mut out: Vec<Expr> = Vec::new();
    for t in e.terms() {
        for f in t.factors() {
            let (b, x) = f.split_pow();
            if matches!(b.node(), Node::Add(_))
                && x.as_num().is_some_and(num_traits::Signed::is_negative)
                && !out.contains(&b)
            {
                out.push(b);
            }
        }
    }
    out
}

/// The symbols that are a forcing coefficient of the group on their own (times a number):
/// the amplitudes that a shown coefficient's numerator is collected by.
fn amplitude_symbols(g: &Group) -> Vec<Symbol> {
    let mut out: Vec<Symbol> = Vec::new();
    for c in g.coeffs.values() {
        let (_, rest) = c.split_coeff();
        if let Some(s) = rest.as_sym() {
            if !out.contains(s) {
                out.push(s.clone());
            }
        }
    }
    out
}

fn group_expr(g: &Group) -> Expr {
    Expr::add(
        g.coeffs
            .iter()
            .map(|(&(k, kind), c)| {
                Expr::mul([c.clone(), basis_function(k, kind, &g.rate, &g.freq)])
            })
            .collect::<Vec<_>>(),
    )
}

/// Splits an expanded sum into `(power of t, trig) -> coefficient` for one exponent.
fn decompose(
    e: &Expr,
    rate: &Expr,
    freq: &Expr,
) -> Result<BTreeMap<(u32, Trig), Expr>, SolveError> {
    let mut out: BTreeMap<(u32, Trig), Vec<Expr>> = BTreeMap::new();
    for term in e.expand().terms() {
        let (k, kind, rate_found, freq_found, rest) = split_term(term)?;
        if rate_found != *rate || (freq_found != *freq && !(freq.is_zero() && freq_found.is_zero()))
        {
            return Err(SolveError::UnsupportedForcing(term.to_string()));
        }
        out.entry((k, kind)).or_default().push(rest);
    }
    Ok(out
        .into_iter()
        .map(|(key, v)| (key, Expr::add(v)))
        .filter(|(_, c)| !c.is_zero())
        .collect())
}

/// `c * t^k * e^(a t) * cos(w t)` -> `(k, Cos, a, w, c)`; a term free of trig functions has
/// frequency 0, one without an exponential the rate 0.
fn split_term(term: &Expr) -> Result<(u32, Trig, Expr, Expr, Expr), SolveError> {
    let unsupported = || SolveError::UnsupportedForcing(term.to_string());
    let (basis, coeff) = quasi::split_term(term).ok_or_else(unsupported)?;
    let (kind, freq) = basis.trig.unwrap_or((Trig::Cos, Expr::zero()));
    let rate = basis.rate.unwrap_or_else(Expr::zero);
    Ok((basis.k, kind, rate, freq, Expr::mul_of_factors(coeff)))
}

/// Checks that undetermined coefficients can handle a forcing term.
pub fn check_forcing(forcing: &Expr) -> Result<(), SolveError> {
    classify(forcing).map(|_| ())
}

/// The most factors of one product that [`products_to_sums`] rewrites (a power counts its
/// exponent): each factor doubles the number of terms.
pub const MAX_TRIG_PRODUCT: u32 = 8;

/// `forcing` with every product of sines and cosines of `t` (and every positive integer
/// power of one) rewritten as a sum of single sines and cosines by the product-to-sum
/// identities, `cos A cos B = (cos(A - B) + cos(A + B))/2`, `sin A sin B = (cos(A - B) -
/// cos(A + B))/2`, `sin A cos B = (sin(A + B) + sin(A - B))/2`; `None` when there is no such
/// product (or one of more than [`MAX_TRIG_PRODUCT`] factors).
pub fn products_to_sums(forcing: &Expr) -> Option<Expr> {
    let t = time();
    let trig = |f: &Expr| match f.node() {
        Node::Func(func @ (Func::Cos | Func::Sin), arg) if arg.contains(&t) => {
            Some((*func, arg.clone()))
        }
        _ => None,
    };
    let mut changed = false;
    let mut out = Vec::new();
    for term in forcing.expand().terms() {
        let (mut trigs, mut rest) = (Vec::new(), Vec::new());
        for f in term.factors() {
            if let Some(one) = trig(f) {
                trigs.push(one);
                continue;
            }
            if let Node::Pow(b, x) = f.node() {
                let n = x.as_num().filter(|q| q.is_integer() && q.is_positive());
                if let (Some(one), Some(n)) = (trig(b), n.and_then(num_traits::ToPrimitive::to_u32))
                {
                    if n <= MAX_TRIG_PRODUCT {
                        trigs.extend(std::iter::repeat_n(one, n as usize));
                        continue;
                    }
                }
            }
            rest.push(f.clone());
        }
        if trigs.len() < 2 {
            out.push(term.clone());
            continue;
        }
        if trigs.len() > MAX_TRIG_PRODUCT as usize {
            return None;
        }
        changed = true;
        rest.push(reduce_product(&trigs));
        out.push(Expr::mul(rest));
    }
    changed.then(|| Expr::add(out).expand())
}

/// The product of `trigs` as a sum of single sines and cosines.
fn reduce_product(trigs: &[(Func, Expr)]) -> Expr {
    let [(f1, a), (f2, b), rest @ ..] = trigs else {
        return Expr::mul(
            trigs
                .iter()
                .map(|(f, u)| Expr::func(*f, u.clone()))
                .collect::<Vec<_>>(),
        );
    };
    let plus = Expr::add([a.clone(), b.clone()]).expand();
    let minus = Expr::sub(a, b).expand();
    let half = Expr::ratio(1, 2);
    let pieces = match (f1, f2) {
        (Func::Cos, Func::Cos) => [(half.clone(), Func::Cos, minus), (half, Func::Cos, plus)],
        (Func::Sin, Func::Sin) => [
            (half.clone(), Func::Cos, minus),
            (Expr::ratio(-1, 2), Func::Cos, plus),
        ],
        (Func::Sin, _) => [(half.clone(), Func::Sin, plus), (half, Func::Sin, minus)],
        _ => [
            (half.clone(), Func::Sin, plus),
            (Expr::ratio(-1, 2), Func::Sin, minus),
        ],
    };
    Expr::add(
        pieces
            .into_iter()
            .map(|(c, f, arg)| {
                let single = Expr::func(f, arg.clone());
                // cos 0 = 1 and sin 0 = 0 leave no factor to combine further.
                let value = if matches!(single.node(), Node::Func(..)) {
                    let mut next = vec![(f, arg)];
                    next.extend(rest.iter().cloned());
                    reduce_product(&next)
                } else {
                    Expr::mul([single, reduce_product(rest)])
                };
                Expr::mul([c, value])
            })
            .collect::<Vec<_>>(),
    )
}

/// Groups the forcing by frequency. Phases `cos(w t + phi)` are expanded by angle addition.
fn classify(forcing: &Expr) -> Result<Vec<Group>, SolveError> {
    let expanded = expand_phases(&forcing.expand())?.expand();
    // (rate, frequency) -> (power of t, trig) -> coefficient terms.
    type Terms = BTreeMap<(u32, Trig), Vec<Expr>>;
    let mut groups: BTreeMap<(Expr, Expr), Terms> = BTreeMap::new();
    if expanded.is_zero() {
        return Ok(Vec::new());
    }
    for term in expanded.terms() {
        let (k, kind, rate, freq, rest) = split_term(term)?;
        groups
            .entry((rate, freq))
            .or_default()
            .entry((k, kind))
            .or_default()
            .push(rest);
    }
    Ok(groups
        .into_iter()
        .map(|((rate, freq), cs)| Group {
            rate,
            freq,
            coeffs: cs
                .into_iter()
                .map(|(key, v)| (key, Expr::add(v)))
                .filter(|(_, c)| !c.is_zero())
                .collect(),
        })
        .filter(|g| !g.coeffs.is_empty())
        .collect())
}

/// Rewrites `cos(w t + phi)` and `sin(w t + phi)` with the angle-addition formulas.
fn expand_phases(e: &Expr) -> Result<Expr, SolveError> {
    let t = time();
    Ok(match e.node() {
        Node::Func(f @ (Func::Cos | Func::Sin), arg) if arg.contains(&t) => {
            let poly = match arg.polynomial_in(&t) {
                Ok(p) if p.degree() == 1 => p,
                _ => return Ok(e.clone()),
            };
            let phase = poly.coeff(0);
            if phase.is_zero() {
                return Ok(e.clone());
            }
            let wt = Expr::mul([poly.coeff(1), Expr::time()]);
            let (c, s) = (Expr::cos(wt.clone()), Expr::sin(wt));
            let (cp, sp) = (Expr::cos(phase.clone()), Expr::sin(phase));
            match f {
                Func::Cos => Expr::sub(&Expr::mul([cp, c]), &Expr::mul([sp, s])),
                _ => Expr::add([Expr::mul([sp, c]), Expr::mul([cp, s])]),
            }
        }
        Node::Add(_) | Node::Mul(_) => {
            let mut err = None;
            let out = e.map_children(&mut |c| match expand_phases(c) {
                Ok(v) => v,
                Err(x) => {
                    err = Some(x);
                    c.clone()
                }
            });
            if let Some(x) = err {
                return Err(x);
            }
            out
        }
        _ => e.clone(),
    })
}

/// `sqrt(x)` simplified: used for `omega_n = sqrt(c/a)`.
pub fn natural_frequency(stiffness_over_inertia: &Expr) -> Expr {
    Expr::sqrt(stiffness_over_inertia.together())
}

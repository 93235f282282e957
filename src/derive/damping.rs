//! Viscous damping: the damping ratio, the regime, the damped frequency, the general
//! problems of each regime, and the steady state as amplitude and phase.

use crate::expr::{Expr, Symbol};
use crate::solve::{self, Case, Problem, Regime};
use crate::steps::{Equation, Rule, StepLog};
use serde::Serialize;
use std::collections::BTreeMap;

/// The damping of the system (absent when the equation has no `q'` term).
#[derive(Clone, Debug, Serialize)]
pub struct Damping {
    /// `zeta = b / (2 sqrt(a c))`, in the parameters.
    pub zeta: Expr,
    /// `zeta` with the file's numbers.
    pub zeta_value: Option<Expr>,
    /// The regime with the file's numbers.
    pub regime: Option<Regime>,
    /// `omega_d = omega_n sqrt(1 - zeta^2)` with the file's numbers, when underdamped.
    pub omega_d_value: Option<Expr>,
}

fn value(e: &Expr) -> Option<f64> {
    e.eval_f64(&BTreeMap::new()).ok()
}

/// Records the `damping-ratio` and `damped-frequency` steps for `a q'' + b q' + c q`.
pub fn damping(
    a: &Expr,
    b: &Expr,
    c: &Expr,
    values: Option<&BTreeMap<Symbol, Expr>>,
    log: &mut StepLog,
) -> Result<Option<Damping>, solve::SolveError> {
    if b.is_identically_zero() {
        return Ok(None);
    }
    let zeta_sym = Expr::var("zeta");
    let zeta = Expr::div(
        b,
        &Expr::mul([
            Expr::int(2),
            Expr::sqrt(Expr::mul([a.clone(), c.clone()]).together()),
        ]),
    );
    let zeta_value = values.map(|v| {
        let z = zeta.subs(v);
        Expr::div(&z.as_numer_denom().0, &z.as_numer_denom().1)
    });
    let mut eqs = vec![Equation::new(zeta_sym.clone(), zeta.clone())];
    if let Some(z) = &zeta_value {
        eqs.push(Equation::new(zeta_sym.clone(), z.clone()));
    }
    log.push(
        Rule::DampingRatio,
        "The damping ratio compares the damping coefficient with the critical damping 2 sqrt(k m): with it the standard form reads q'' + 2 zeta omega_n q' + omega_n^2 q = f(t).",
        eqs,
    );
    let mut regime = None;
    let mut omega_d_value = None;
    if let (Some(v), Some(z)) = (values, &zeta_value) {
        let wn2 = Expr::div(c, a).subs(v).together();
        let damping_coeff = Expr::div(b, a).subs(v).together();
        let r = solve::regime_of(&damping_coeff, &Expr::sqrt(wn2.clone()))?;
        regime = Some(r);
        let symbolic = Expr::mul([
            Expr::var("omega_n"),
            Expr::sqrt(Expr::sub(&Expr::one(), &Expr::powi(&zeta_sym, 2))),
        ]);
        match r {
            Regime::Underdamped => {
                let wd = Expr::sqrt(
                    Expr::sub(&wn2, &Expr::powi(&Expr::mul([Expr::ratio(1, 2), damping_coeff]), 2)).together(),
                );
                log.push(
                    Rule::DampedFrequency,
                    format!("zeta = {} < 1: the system is underdamped and oscillates at the damped frequency omega_d.", fmt(z)),
                    vec![Equation::define("omega_d", symbolic), Equation::define("omega_d", wd.clone())],
                );
                omega_d_value = Some(wd);
            }
            Regime::CriticallyDamped => log.push(
                Rule::DampedFrequency,
                "zeta = 1: the system is critically damped; omega_d = 0 and it returns to rest without oscillating, as fast as possible.",
                vec![],
            ),
            Regime::Overdamped => log.push(
                Rule::DampedFrequency,
                format!("zeta = {} > 1: the system is overdamped and returns to rest without oscillating.", fmt(z)),
                vec![],
            ),
            Regime::Undamped => {}
        }
    }
    Ok(Some(Damping {
        zeta,
        zeta_value,
        regime,
        omega_d_value,
    }))
}

fn fmt(e: &Expr) -> String {
    match (e.as_num(), value(e)) {
        (Some(_), _) | (None, None) => e.to_string(),
        (None, Some(v)) => format!("{e} ≈ {v:.6}"),
    }
}

/// The general problems of a damped system in the textbook's symbols, one per regime, each
/// with its condition, and the aliases its check needs (`omega_d` in terms of `zeta`).
pub fn general_problems(base: &Problem) -> Vec<(Problem, BTreeMap<Symbol, Expr>)> {
    let zeta = Expr::var("zeta");
    let wn = base.omega_n.clone();
    let two_zeta_wn = Expr::mul([Expr::int(2), zeta.clone(), wn.clone()]);
    let omega_d = Expr::mul([
        wn.clone(),
        Expr::sqrt(Expr::sub(&Expr::one(), &Expr::powi(&zeta, 2))),
    ]);
    let under = Problem {
        damping: two_zeta_wn.clone(),
        regime: Some(Regime::Underdamped),
        damped_frequency: Some(Expr::var("omega_d")),
        condition: Some("zeta < 1".into()),
        ..base.clone()
    };
    let critical = Problem {
        damping: Expr::mul([Expr::int(2), wn.clone()]),
        regime: Some(Regime::CriticallyDamped),
        condition: Some("zeta = 1".into()),
        ..base.clone()
    };
    let over = Problem {
        damping: two_zeta_wn,
        regime: Some(Regime::Overdamped),
        condition: Some("zeta > 1".into()),
        ..base.clone()
    };
    let aliases: BTreeMap<Symbol, Expr> = [(Symbol::new("omega_d"), omega_d)].into_iter().collect();
    vec![
        (under, aliases),
        (critical, BTreeMap::new()),
        (over, BTreeMap::new()),
    ]
}

/// The steady state at one forcing frequency: `X cos(omega t - phi)`.
#[derive(Clone, Debug, Serialize)]
pub struct SteadyState {
    /// The forcing frequency.
    pub frequency: Expr,
    /// The coefficient of `cos(omega t)` in the particular solution.
    pub cos_coefficient: Expr,
    /// The coefficient of `sin(omega t)`.
    pub sin_coefficient: Expr,
    /// `X = sqrt(As^2 + Bs^2)`.
    pub amplitude: Expr,
    /// `phi` in radians, in `[0, 2 pi)`: `X cos(omega t - phi) = As cos(omega t) + Bs sin(omega t)`
    /// (the one convention of every artifact and of `eval --steady-state`).
    pub phase: f64,
    /// The forcing per unit inertia at this frequency, `f cos(omega t - psi)`, read off the
    /// forcing itself as the steady state is read off the particular solution: `f`, exact.
    pub forcing_amplitude: Option<Expr>,
    /// `psi` in radians, in `[0, 2 pi)` (NaN without a forcing at this frequency).
    pub forcing_phase: f64,
}

/// The particular solution of a damped case as amplitude and phase, per forcing frequency,
/// and the split of the response into transient and steady state.
pub fn steady_state(case: &Case, coordinate: &str, log: &mut StepLog) -> Vec<SteadyState> {
    if case.regime == Regime::Undamped {
        return Vec::new();
    }
    let mut out = Vec::new();
    let mut eqs = Vec::new();
    let forcing = solve::steady::steady_state(&case.forcing).harmonics;
    for h in solve::steady::steady_state(&case.particular).harmonics {
        if h.frequency.is_zero() {
            continue;
        }
        let drive = forcing.iter().find(|f| f.frequency == h.frequency);
        eqs.push(Equation::define("X", h.amplitude.clone()));
        out.push(SteadyState {
            phase: h.phase,
            frequency: h.frequency,
            cos_coefficient: h.cos_coefficient,
            sin_coefficient: h.sin_coefficient,
            amplitude: h.amplitude,
            forcing_amplitude: drive.map(|f| f.amplitude.clone()),
            forcing_phase: drive.map_or(f64::NAN, |f| f.phase),
        });
    }
    if !out.is_empty() {
        eqs.push(Equation::new(
            Expr::var(&format!("{coordinate}_transient")),
            case.transient.clone(),
        ));
        eqs.push(Equation::new(
            Expr::var(&format!("{coordinate}_steady")),
            case.particular.clone(),
        ));
        let phases = out
            .iter()
            .map(|s| format!("phi = {:.6} rad at omega = {}", s.phase, s.frequency))
            .collect::<Vec<_>>()
            .join("; ");
        log.push(
            Rule::SteadyState,
            format!("The homogeneous part decays, so it is the transient; the particular solution is the steady state X cos(omega t - phi), with amplitude X = sqrt(As^2 + Bs^2) and phase phi in [0, 2 pi) given by cos(phi) = As/X and sin(phi) = Bs/X ({phases})."),
            eqs,
        );
    }
    out
}

//! Viscous damping: the damping ratio, the regime, the damped frequency, the general
//! problems of each regime, and the steady state as amplitude and phase.

use crate::expr::{Expr, Symbol};
use crate::sentence;
use crate::solve::{self, Case, Problem, Regime};
use crate::steps::{Condition, Equation, Formula, Op, Operand, Rule, StepLog};
use std::collections::BTreeMap;

/// The damping of the system (absent when the equation has no `q'` term).
#[derive(Clone, Debug)]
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

/// Records the `damping-ratio` and `damped-frequency` steps for `a q'' + b q' + c q`, with
/// `qe` holding `q`, `q'` and `q''`.
pub fn damping(
    a: &Expr,
    b: &Expr,
    c: &Expr,
    qe: &[Expr],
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
    let critical = Expr::mul([
        Expr::int(2),
        Expr::sqrt(Expr::mul([a.clone(), c.clone()]).together()),
    ]);
    let mut eqs = vec![
        Equation::define("c_c", critical),
        Equation::new(zeta_sym.clone(), zeta.clone()),
    ];
    if let Some(z) = &zeta_value {
        eqs.push(Equation::new(zeta_sym.clone(), z.clone()));
    }
    let omega_n = Expr::var("omega_n");
    let left_side = Formula::from(Operand::Sum(vec![
        qe[2].clone(),
        Expr::mul([
            Expr::int(2),
            zeta_sym.clone(),
            omega_n.clone(),
            qe[1].clone(),
        ]),
        Expr::mul([Expr::powi(&omega_n, 2), qe[0].clone()]),
    ]));
    log.push(
        Rule::DampingRatio,
        sentence![
            "The damping ratio compares the damping coefficient ",
            b,
            " with the critical damping ",
            Expr::var("c_c"),
            ", twice the square root of the inertia times the stiffness; with it the left side of the standard form reads ",
            left_side,
            "."
        ],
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
                    sentence![
                        ratio(&zeta_sym, z).then(Op::Lt, Expr::one()),
                        ": the system is underdamped and oscillates at the damped frequency ",
                        Expr::var("omega_d"),
                        "."
                    ],
                    vec![Equation::define("omega_d", symbolic), Equation::define("omega_d", wd.clone())],
                );
                omega_d_value = Some(wd);
            }
            Regime::CriticallyDamped => log.push(
                Rule::DampedFrequency,
                sentence![
                    Formula::rel(&zeta_sym, Op::Eq, Expr::one()),
                    ": the system is critically damped and returns to rest without oscillating, as fast as possible."
                ],
                vec![],
            ),
            Regime::Overdamped => log.push(
                Rule::DampedFrequency,
                sentence![
                    ratio(&zeta_sym, z).then(Op::Gt, Expr::one()),
                    ": the system is overdamped and returns to rest without oscillating."
                ],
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

/// `zeta = z`, with `≈` and a decimal when `z` is not a plain number.
fn ratio(zeta: &Expr, z: &Expr) -> Formula {
    let exact = Formula::rel(zeta, Op::Eq, z);
    match (z.as_num(), z.to_f64()) {
        (None, Some(v)) => exact.then(Op::Approx, v),
        _ => exact,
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
        condition: Some(Condition::rel(zeta.clone(), Op::Lt, Expr::one())),
        ..base.clone()
    };
    let critical = Problem {
        damping: Expr::mul([Expr::int(2), wn.clone()]),
        regime: Some(Regime::CriticallyDamped),
        condition: Some(Condition::rel(zeta.clone(), Op::Eq, Expr::one())),
        ..base.clone()
    };
    let over = Problem {
        damping: two_zeta_wn,
        regime: Some(Regime::Overdamped),
        condition: Some(Condition::rel(zeta.clone(), Op::Gt, Expr::one())),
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
#[derive(Clone, Debug)]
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

/// A phase difference in degrees, in `(-180, 180]`.
pub fn lag_degrees(radians: f64) -> f64 {
    let mut lag = radians.to_degrees() % 360.0;
    if lag <= -180.0 {
        lag += 360.0;
    } else if lag > 180.0 {
        lag -= 360.0;
    }
    lag
}

impl SteadyState {
    /// With the file's numbers and `omega_n`: the frequency ratio `r = omega/omega_n`, the
    /// magnification `X omega_n^2/f` (the amplitude over the static deflection of the drive
    /// at this frequency) and the lag `phi - psi` of the response behind that drive in
    /// degrees, `(-180, 180]`; `None` without a drive at this frequency or without numbers.
    pub fn magnification(&self, omega_n: f64) -> Option<(f64, f64, f64)> {
        // X from the coefficients: the exact amplitude, a radical over one denominator, loses
        // digits to cancellation in floating point where the coefficients do not.
        let (w, a, b, f) = (
            self.frequency.to_f64()?,
            self.cos_coefficient.to_f64()?,
            self.sin_coefficient.to_f64()?,
            self.forcing_amplitude.as_ref()?.to_f64()?,
        );
        Some((
            (w / omega_n).abs(),
            a.hypot(b) * omega_n * omega_n / f,
            lag_degrees(self.phase - self.forcing_phase),
        ))
    }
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
        let (x, a_s, b_s, phi) = (
            Expr::var("X"),
            Expr::var("A_s"),
            Expr::var("B_s"),
            Expr::var("phi"),
        );
        // The frequency in the form: the forcing's own when there is one, else a name.
        let omega = match out.as_slice() {
            [only] => only.frequency.clone(),
            _ => Expr::var("omega"),
        };
        let form = Expr::mul([
            x.clone(),
            Expr::cos(Expr::sub(&Expr::mul([omega, Expr::time()]), &phi)),
        ]);
        let mut text = sentence![
            "The homogeneous part decays, so it is the transient; the particular solution is the steady state, ",
            form,
            if out.len() == 1 { "" } else { " at each forcing frequency" },
            ", where ",
            Formula::rel(
                &x,
                Op::Eq,
                Expr::sqrt(Expr::add([Expr::powi(&a_s, 2), Expr::powi(&b_s, 2)]))
            ),
            " for the coefficients ",
            &a_s,
            " of the cosine and ",
            &b_s,
            " of the sine, and the phase ",
            Formula::rel(Expr::zero(), Op::Le, &phi).then(Op::Lt, Expr::mul([Expr::int(2), Expr::pi()])),
            " has ",
            Formula::rel(Expr::cos(phi.clone()), Op::Eq, Expr::div(&a_s, &x)),
            " and ",
            Formula::rel(Expr::sin(phi.clone()), Op::Eq, Expr::div(&b_s, &x)),
            " ("
        ];
        for (i, s) in out.iter().enumerate() {
            if i > 0 {
                text = text.and("; ");
            }
            text = text
                .and(Formula::rel(&phi, Op::Approx, s.phase))
                .and(" rad at the frequency ")
                .and(&s.frequency);
        }
        log.push(Rule::SteadyState, text.and(")."), eqs);
    }
    out
}

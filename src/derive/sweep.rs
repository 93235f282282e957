//! The frequency response of the system itself: the steady state of the derivation's general
//! solution while the driving frequency sweeps, for the system's damping ratio or another.
//!
//! Nothing here is a textbook formula. The general cases (one per damping regime) hold the
//! particular solution in the symbols `omega_n`, `zeta` and the forcing abbreviations `f_j`;
//! the cosine and sine coefficients at the first driving frequency are read off it, and off
//! the forcing, by [`crate::solve::steady`], and evaluated with the file's numbers, the
//! chosen `zeta`, and the drive parameter set to give `omega = r omega_n`. So a forcing whose
//! amplitude grows with the frequency (a rotating unbalance, a moving base) is swept with its
//! amplitude growing, exactly as the derivation says.

use super::Derivation;
use crate::expr::{Expr, Symbol};
use crate::solve::{steady, Regime};
use std::collections::BTreeMap;

/// The steady state at one point of the sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweepPoint {
    /// The amplitude `X` of the response at the driving frequency.
    pub amplitude: f64,
    /// The amplitude `f` of the forcing per unit inertia at that frequency.
    pub forcing: f64,
    /// The lag `phi - psi` of the response behind the forcing, in degrees, in `(-180, 180]`.
    pub lag: f64,
}

/// What a sweep needs, prepared once from a damped derivation with numbers.
#[derive(Clone, Debug)]
pub struct Sweep {
    /// The parameter that sets the driving frequency.
    pub drive: Symbol,
    /// `omega_n` with the file's numbers.
    pub omega_n: f64,
    /// The file's driving frequency over `omega_n`.
    pub ratio: f64,
    /// The forcing amplitude `f` at the file's driving frequency.
    pub reference_forcing: f64,
    /// The driving frequency per unit of the drive parameter.
    per_unit: f64,
    /// Per regime: the cosine and sine coefficients of the particular solution and of the
    /// forcing at the first driving frequency, in the general case's symbols.
    cases: Vec<(Regime, [Expr; 4])>,
    /// The parameters' values (the drive is overwritten at each point).
    params: BTreeMap<Symbol, f64>,
    /// The forcing abbreviations `f_j` in the parameters.
    amplitudes: Vec<(Symbol, Expr)>,
}

fn number(e: &Expr, env: &BTreeMap<Symbol, f64>) -> Option<f64> {
    e.eval_f64(env).ok().filter(|v| v.is_finite())
}

/// The cosine and sine coefficients of `e` at `frequency`.
fn coefficients(e: &Expr, frequency: &Expr) -> Option<(Expr, Expr)> {
    steady::steady_state(e)
        .harmonics
        .into_iter()
        .find(|h| &h.frequency == frequency)
        .map(|h| (h.cos_coefficient, h.sin_coefficient))
}

/// The sweep of a damped derivation whose first driving frequency is set by exactly one
/// parameter with a value (`omega`, or `2*omega`); `None` otherwise.
pub fn sweep(d: &Derivation) -> Option<Sweep> {
    d.damping.as_ref()?;
    let params: BTreeMap<Symbol, f64> = d
        .model
        .values()
        .iter()
        .filter_map(|(s, v)| number(v, &BTreeMap::new()).map(|x| (s.clone(), x)))
        .collect();
    let omega_n = number(d.standard.omega_n_value.as_ref()?, &BTreeMap::new())?;
    let first = d.general.first()?;
    let frequency = steady::steady_state(&first.forcing)
        .harmonics
        .into_iter()
        .map(|h| h.frequency)
        .find(|w| !w.is_zero())?;
    let mut in_frequency = frequency
        .symbols()
        .into_iter()
        .filter(|s| params.contains_key(s));
    let (Some(drive), None) = (in_frequency.next(), in_frequency.next()) else {
        return None;
    };
    let at = |value: f64| {
        let mut env = params.clone();
        env.insert(drive.clone(), value);
        number(&frequency, &env)
    };
    let per_unit = at(1.0)?;
    let linear = at(2.0).is_some_and(|w| (w - 2.0 * per_unit).abs() <= 1e-12 * w.abs());
    if per_unit == 0.0 || !linear {
        return None;
    }
    let ratio = at(*params.get(&drive)?)? / omega_n;
    let mut cases = Vec::new();
    for case in &d.general {
        let (a, b) = coefficients(&case.particular, &frequency)?;
        let (fa, fb) = coefficients(&case.forcing, &frequency)?;
        cases.push((case.regime, [a, b, fa, fb]));
    }
    let amplitudes = d
        .standard
        .amplitudes
        .iter()
        .filter_map(|a| Some((a.lhs.as_sym()?.clone(), a.rhs.clone())))
        .collect();
    let mut out = Sweep {
        drive,
        omega_n,
        ratio,
        reference_forcing: 0.0,
        per_unit,
        cases,
        params,
        amplitudes,
    };
    let zeta = number(d.damping.as_ref()?.zeta_value.as_ref()?, &BTreeMap::new())?;
    out.reference_forcing = out.at(ratio, zeta)?.forcing;
    Some(out)
}

impl Sweep {
    /// The steady state at `r = omega/omega_n` with the damping ratio `zeta`, from the
    /// general case of its regime; `None` where that has no finite value.
    pub fn at(&self, r: f64, zeta: f64) -> Option<SweepPoint> {
        let regime = if (zeta - 1.0).abs() <= 1e-12 {
            Regime::CriticallyDamped
        } else if zeta < 1.0 {
            Regime::Underdamped
        } else {
            Regime::Overdamped
        };
        let [a, b, fa, fb] = &self.cases.iter().find(|(g, _)| *g == regime)?.1;
        let mut env = self.params.clone();
        env.insert(self.drive.clone(), r * self.omega_n / self.per_unit);
        let amplitudes: Vec<(Symbol, f64)> = self
            .amplitudes
            .iter()
            .map(|(s, e)| Some((s.clone(), number(e, &env)?)))
            .collect::<Option<_>>()?;
        env.extend(amplitudes);
        env.insert(Symbol::new("omega_n"), self.omega_n);
        env.insert(Symbol::new("zeta"), zeta);
        if zeta < 1.0 {
            env.insert(
                Symbol::new("omega_d"),
                self.omega_n * (1.0 - zeta * zeta).sqrt(),
            );
        }
        let (a, b, fa, fb) = (
            number(a, &env)?,
            number(b, &env)?,
            number(fa, &env)?,
            number(fb, &env)?,
        );
        Some(SweepPoint {
            amplitude: a.hypot(b),
            forcing: fa.hypot(fb),
            lag: super::damping::lag_degrees(steady::phase(a, b) - steady::phase(fa, fb)),
        })
    }

    /// `X omega_n^2` over the forcing amplitude at the file's frequency, and the lag in
    /// degrees, at `r` for `zeta`: the magnification of a constant drive, and for a drive that
    /// grows with the frequency the growing response on the same scale.
    pub fn magnification(&self, r: f64, zeta: f64) -> Option<(f64, f64)> {
        let p = self.at(r, zeta)?;
        Some((
            p.amplitude * self.omega_n * self.omega_n / self.reference_forcing,
            p.lag,
        ))
    }

    /// True when the forcing amplitude changes with the driving frequency.
    pub fn amplitude_varies(&self, zeta: f64) -> bool {
        let f = |r: f64| self.at(r, zeta).map(|p| p.forcing);
        match (f(0.5 * self.ratio.max(0.1)), f(2.0 * self.ratio.max(0.1))) {
            (Some(a), Some(b)) => (a - b).abs() > 1e-9 * a.abs().max(b.abs()),
            _ => false,
        }
    }
}

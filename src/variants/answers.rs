//! The asked quantities of one variant, read off that variant's own derivation: the natural
//! frequency, damping ratio and damped frequency the derivation states, the steady state of
//! its particular solution (`harmonic::steady_state`, the amplitude and phase the worked
//! example claims), and its closed form evaluated as `harmonic eval` evaluates it.

use crate::derive::Derivation;
use crate::expr::Expr;
use crate::model::Quantity;
use std::collections::BTreeMap;

/// Grid intervals over the duration for the search of the peak, before it is refined.
const PEAK_GRID: usize = 4000;

fn number(e: &Expr) -> Option<f64> {
    e.eval_f64(&BTreeMap::new())
        .ok()
        .filter(|v: &f64| v.is_finite())
}

/// Why a quantity has no value for a derivation (a sentence fragment: "the system is ...").
pub type NotApplicable = String;

/// The nonzero driving frequencies of a forcing (symbolic or numeric), each once.
pub fn drive_frequencies(forcing: &Expr) -> Vec<Expr> {
    crate::solve::steady::steady_state(forcing)
        .harmonics
        .into_iter()
        .map(|h| h.frequency)
        .filter(|w| !w.is_zero())
        .collect()
}

/// The unit of a quantity, for a coordinate in `unit`.
pub fn unit_of(q: &Quantity, unit: &str) -> String {
    match q {
        Quantity::NaturalFrequency | Quantity::DampedFrequency => "rad/s".into(),
        Quantity::DampingRatio => String::new(),
        Quantity::Phase => "rad".into(),
        Quantity::Amplitude | Quantity::PositionAt { .. } | Quantity::Peak => unit.into(),
        Quantity::VelocityAt { .. } => format!("{unit}/s"),
    }
}

/// Why a quantity cannot be asked of this system at all (whatever the numbers), if it cannot.
pub fn structurally_inapplicable(q: &Quantity, d: &Derivation) -> Option<(String, String)> {
    let damped = !d.eom.damping.is_zero();
    match q {
        Quantity::DampingRatio | Quantity::DampedFrequency if !damped => Some((
            format!("`{}` does not apply: the system has no damping", q.name()),
            format!(
                "add a damper term (such as -c*{}'), or remove `{}` from `ask`",
                d.model.coordinate.symbol,
                q.name()
            ),
        )),
        Quantity::Amplitude | Quantity::Phase => {
            let drives = drive_frequencies(&d.standard.forcing);
            match drives.len() {
                1 => None,
                0 => Some((
                    format!(
                        "`{}` does not apply: the system has no periodic drive",
                        q.name()
                    ),
                    format!(
                        "a steady-state amplitude needs a drive such as F0*cos(omega*t); ask for position_at(T) or peak instead of `{}`",
                        q.name()
                    ),
                )),
                n => Some((
                    format!(
                        "`{}` does not apply: the system is driven at {n} frequencies",
                        q.name()
                    ),
                    "the amplitude and phase are asked of a single drive; ask for position_at(T) or peak instead".to_string(),
                )),
            }
        }
        _ => None,
    }
}

/// The value of `q` for the derivation `d` (which has numbers), or why it has none.
pub fn answer(q: &Quantity, d: &Derivation) -> Result<f64, NotApplicable> {
    let none = || format!("`{}` has no numeric value", q.name());
    match q {
        Quantity::NaturalFrequency => d
            .standard
            .omega_n_value
            .as_ref()
            .and_then(number)
            .ok_or_else(none),
        Quantity::DampingRatio => d
            .damping
            .as_ref()
            .and_then(|z| z.zeta_value.as_ref())
            .and_then(number)
            .ok_or_else(none),
        Quantity::DampedFrequency => d
            .damping
            .as_ref()
            .and_then(|z| z.omega_d_value.as_ref())
            .and_then(number)
            .ok_or_else(|| "the variant is not underdamped, so it has no damped frequency".into()),
        Quantity::Amplitude | Quantity::Phase => {
            let steady = crate::steady_state(d)?;
            if steady.notes.iter().any(|n| n.starts_with("resonance")) {
                return Err(
                    "the variant is at resonance: its response grows without a steady amplitude"
                        .into(),
                );
            }
            let periodic: Vec<&(f64, f64, f64)> =
                steady.harmonics.iter().filter(|h| h.0 != 0.0).collect();
            let [(_, x, phi)] = periodic.as_slice() else {
                return Err(format!(
                    "the variant's steady state has {} frequencies, not one",
                    periodic.len()
                ));
            };
            Ok(if matches!(q, Quantity::Amplitude) {
                *x
            } else {
                *phi
            })
        }
        Quantity::PositionAt { t, .. } | Quantity::VelocityAt { t, .. } => {
            let t = number(&Expr::num(t.clone())).ok_or_else(none)?;
            let rows = crate::evaluate(d, &[t])?;
            let (_, x, v) = rows.first().copied().ok_or_else(none)?;
            let value = if matches!(q, Quantity::PositionAt { .. }) {
                x
            } else {
                v
            };
            Some(value).filter(|v| v.is_finite()).ok_or_else(none)
        }
        Quantity::Peak => peak(d).ok_or_else(none),
    }
}

/// The largest `|q(t)|` for `t` in `[0, duration]`: the largest grid value, refined where
/// the velocity changes sign next to it (bisection on the velocity of the closed form).
pub fn peak(d: &Derivation) -> Option<f64> {
    let duration = d.model.duration;
    let times: Vec<f64> = (0..=PEAK_GRID)
        .map(|i| duration * i as f64 / PEAK_GRID as f64)
        .collect();
    let rows = crate::evaluate(d, &times).ok()?;
    let (best, _) = rows
        .iter()
        .enumerate()
        .max_by(|a, b| a.1 .1.abs().total_cmp(&b.1 .1.abs()))?;
    let mut value = rows[best].1.abs();
    let at = |t: f64| {
        crate::evaluate(d, &[t])
            .ok()
            .and_then(|r| r.first().copied())
    };
    for (lo, hi) in [
        (best.checked_sub(1), Some(best)),
        (Some(best), Some(best + 1)),
    ] {
        let (Some(lo), Some(hi)) = (lo, hi) else {
            continue;
        };
        let (Some(a), Some(b)) = (rows.get(lo), rows.get(hi)) else {
            continue;
        };
        if a.2.signum() == b.2.signum() {
            continue;
        }
        let (mut t0, mut t1, v0) = (a.0, b.0, a.2);
        for _ in 0..60 {
            let mid = 0.5 * (t0 + t1);
            let Some((_, _, v)) = at(mid) else {
                break;
            };
            if v.signum() == v0.signum() {
                t0 = mid;
            } else {
                t1 = mid;
            }
        }
        if let Some((_, x, _)) = at(0.5 * (t0 + t1)) {
            value = value.max(x.abs());
        }
    }
    value.is_finite().then_some(value)
}

//! The asked quantities of one variant, read off that variant's own derivation: the natural
//! frequency, damping ratio and damped frequency the derivation states, the steady state of
//! its particular solution (`harmonic::steady_state`, the amplitude and phase the worked
//! example claims), and its closed form evaluated as `harmonic eval` evaluates it.

use crate::derive::Derivation;
use crate::expr::Expr;
use crate::model::Quantity;

/// Grid intervals over the duration for the search of the peak, before it is refined.
const PEAK_GRID: usize = 4000;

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
        Quantity::VelocityAt { .. } => crate::format::unit::rate(unit),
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
            .and_then(Expr::to_f64)
            .ok_or_else(none),
        Quantity::DampingRatio => d
            .damping
            .as_ref()
            .and_then(|z| z.zeta_value.as_ref())
            .and_then(Expr::to_f64)
            .ok_or_else(none),
        Quantity::DampedFrequency => d
            .damping
            .as_ref()
            .and_then(|z| z.omega_d_value.as_ref())
            .and_then(Expr::to_f64)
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
            let t = Expr::num(t.clone()).to_f64().ok_or_else(none)?;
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

/// The largest `|q(t)|` for `t` in `[0, duration]`: the largest value on a grid, refined
/// three times on a grid of 64 intervals around the best point so far (the closed form
/// evaluated as `harmonic eval` does, in four batches).
pub fn peak(d: &Derivation) -> Option<f64> {
    let duration = d.model.duration;
    let grid = |lo: f64, hi: f64, n: usize| -> Vec<f64> {
        (0..=n)
            .map(|i| lo + (hi - lo) * i as f64 / n as f64)
            .collect()
    };
    let mut times = grid(0.0, duration, PEAK_GRID);
    let mut step = duration / PEAK_GRID as f64;
    let mut value = 0.0f64;
    for _ in 0..4 {
        let rows = crate::evaluate(d, &times).ok()?;
        let best = rows.iter().max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))?;
        value = value.max(best.1.abs());
        let (lo, hi) = ((best.0 - step).max(0.0), (best.0 + step).min(duration));
        times = grid(lo, hi, 64);
        step = (hi - lo) / 64.0;
    }
    value.is_finite().then_some(value)
}

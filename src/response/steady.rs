//! The steady state of the response with the file's numbers, as `harmonic eval
//! --steady-state` prints it.

use crate::derive::Derivation;
use crate::solve::{steady, Regime};

/// The steady state of the response with the file's numbers, as `harmonic eval
/// --steady-state` prints it: one `(omega, X, phi)` per frequency of the particular solution,
/// with `x_ss(t) = sum X cos(omega t - phi)` and `phi` in `[0, 2 pi)` (a constant part is
/// `omega = 0`), and the notes that qualify it (no damping, resonance, a non-periodic part, no
/// periodic forcing), each a sentence.
pub fn steady_state(d: &Derivation) -> Result<SteadyStateReport, String> {
    let case = d
        .numeric
        .as_ref()
        .ok_or("the steady state needs a value for every parameter")?;
    let split = steady::steady_state(&case.particular);
    let mut lines = Vec::new();
    for h in &split.harmonics {
        let (w, x, phi) = h.values().ok_or_else(|| {
            format!(
                "the steady state at omega = {} has no numeric value",
                h.frequency
            )
        })?;
        lines.push((w, x, phi));
    }
    let mut notes = Vec::new();
    if case.regime == Regime::Undamped {
        notes.push(
            "no damping: the free vibration at omega_n never decays, so these are the harmonics of the particular solution, not the whole motion after a transient".to_string(),
        );
    }
    for term in &split.resonant {
        notes.push(format!(
            "resonance: the particular solution's term {term} grows with t and has no steady amplitude"
        ));
    }
    for term in &split.polynomial {
        notes.push(format!(
            "the particular solution's term {term} is not periodic"
        ));
    }
    let drives = steady::steady_state(&case.forcing).harmonics;
    if !drives.iter().any(|h| !h.frequency.is_zero()) {
        notes.push("no periodic forcing: there is no driving frequency".to_string());
    }
    Ok(SteadyStateReport {
        harmonics: lines,
        notes,
    })
}

/// What [`steady_state`] found (the numbers; `derive::SteadyState` holds the exact forms).
#[derive(Clone, Debug, PartialEq)]
pub struct SteadyStateReport {
    /// `(omega, X, phi)` per frequency, by increasing frequency.
    pub harmonics: Vec<(f64, f64, f64)>,
    /// The sentences that qualify them.
    pub notes: Vec<String>,
}

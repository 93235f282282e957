//! The steady state read off a particular solution: per driving frequency, the amplitude and
//! phase of `x_ss(t) = sum X_i cos(omega_i t - phi_i)`.
//!
//! This is the one place where an amplitude or a phase is computed: from the particular
//! solution that undetermined coefficients found, whatever the forcing (one or several
//! drives, sine and cosine parts, constants), never from a textbook formula for one drive.

use crate::expr::{Expr, Func, Node};
use std::collections::BTreeMap;

/// One frequency of the steady state: `A cos(omega t) + B sin(omega t) = X cos(omega t - phi)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Harmonic {
    /// The frequency `omega` (rad/s), 0 for a constant part.
    pub frequency: Expr,
    /// `A`, the coefficient of `cos(omega t)`.
    pub cos_coefficient: Expr,
    /// `B`, the coefficient of `sin(omega t)` (0 for a constant part).
    pub sin_coefficient: Expr,
    /// `X = sqrt(A^2 + B^2)`, exact.
    pub amplitude: Expr,
    /// `phi` in `[0, 2 pi)`, in radians: `cos(phi) = A/X`, `sin(phi) = B/X` (0 where `X = 0`);
    /// NaN where `A` or `B` has no numeric value.
    pub phase: f64,
}

impl Harmonic {
    /// The numeric values `(omega, X, phi)`, if the frequency and coefficients have numbers.
    pub fn values(&self) -> Option<(f64, f64, f64)> {
        let (w, a, b) = (
            self.frequency.to_f64()?,
            self.cos_coefficient.to_f64()?,
            self.sin_coefficient.to_f64()?,
        );
        Some((w, a.hypot(b), self.phase))
    }
}

/// A particular solution split into its periodic harmonics and the rest.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SteadyState {
    /// The harmonics, by increasing frequency (as `Expr` order sorts them).
    pub harmonics: Vec<Harmonic>,
    /// Terms that grow: a power of `t` times a sinusoid (resonance).
    pub resonant: Vec<Expr>,
    /// Terms that are a polynomial in `t` of positive degree (polynomial forcing).
    pub polynomial: Vec<Expr>,
}

/// `phi` in `[0, 2 pi)` with `cos(phi) = a/X` and `sin(phi) = b/X`.
pub fn phase(a: f64, b: f64) -> f64 {
    if a == 0.0 && b == 0.0 {
        return 0.0;
    }
    let phi = b.atan2(a);
    if phi < 0.0 {
        // atan2 is in (-pi, pi]; adding 2 pi to a tiny negative angle can round to 2 pi.
        let shifted = phi + std::f64::consts::TAU;
        if shifted >= std::f64::consts::TAU {
            0.0
        } else {
            shifted
        }
    } else {
        phi
    }
}

/// Reads `particular` (a sum of `c cos(w t)`, `c sin(w t)`, constants, and terms with powers
/// of `t`) as harmonics by frequency and the non-periodic rest.
pub fn steady_state(particular: &Expr) -> SteadyState {
    let t = super::time();
    let mut by_freq: BTreeMap<Expr, (Vec<Expr>, Vec<Expr>)> = BTreeMap::new();
    let (mut resonant, mut polynomial) = (Vec::new(), Vec::new());
    for term in particular.terms() {
        let mut rest = Vec::new();
        let mut trig = None;
        for f in term.factors() {
            match f.node() {
                Node::Func(func @ (Func::Cos | Func::Sin), arg)
                    if trig.is_none() && f.contains(&t) =>
                {
                    match arg.polynomial_in(&t) {
                        Ok(p) if p.degree() == 1 && p.coeff(0).is_zero() => {
                            trig = Some((*func, p.coeff(1)));
                        }
                        _ => rest.push(f.clone()),
                    }
                }
                _ => rest.push(f.clone()),
            }
        }
        let coefficient = Expr::mul(rest);
        if coefficient.contains(&t) {
            if trig.is_some() {
                resonant.push(term.clone());
            } else {
                polynomial.push(term.clone());
            }
            continue;
        }
        match trig {
            Some((Func::Cos, w)) => by_freq.entry(w).or_default().0.push(coefficient),
            Some((_, w)) => by_freq.entry(w).or_default().1.push(coefficient),
            None => by_freq.entry(Expr::zero()).or_default().0.push(coefficient),
        }
    }
    let harmonics = by_freq
        .into_iter()
        // A zero particular solution (no forcing) has no harmonic, not one of amplitude 0.
        .filter(|(_, (cs, ss))| cs.iter().chain(ss).any(|c| !c.is_zero()))
        .map(|(frequency, (cs, ss))| {
            let (a, b) = (Expr::add(cs), Expr::add(ss));
            let amplitude =
                Expr::sqrt(Expr::add([Expr::powi(&a, 2), Expr::powi(&b, 2)]).together());
            let phase = match (a.to_f64(), b.to_f64()) {
                (Some(x), Some(y)) => phase(x, y),
                _ => f64::NAN,
            };
            Harmonic {
                frequency,
                cos_coefficient: a,
                sin_coefficient: b,
                amplitude,
                phase,
            }
        })
        .collect();
    SteadyState {
        harmonics,
        resonant,
        polynomial,
    }
}

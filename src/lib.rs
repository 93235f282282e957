//! harmonic: a derivation engine for forced mechanical vibration.
//!
//! See `ARCHITECTURE.md` for the map of the modules and their invariants.
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod derive;
pub mod expr;
pub mod model;
pub mod parse;
pub mod print;
pub mod solve;
pub mod steps;
pub mod units;

pub use expr::{Expr, Func, Node, Rational, Symbol};

pub mod cli_expr;
pub mod emit;
#[doc(hidden)]
pub mod fuzzing;
pub mod report;
pub mod variants;
pub mod verify;

/// Evaluates the numeric response and its velocity at `times`: rows `(t, q(t), q'(t))`.
///
/// Undamped and within a relative 1e-3 of resonance, the closed form (12) would lose digits to
/// cancellation; there the response is evaluated in the product form with `sin(d t/2)/d`,
/// `d = omega_n - omega` computed exactly, which is smooth through `d = 0` (PHYSICS.md §3).
pub fn evaluate(d: &derive::Derivation, times: &[f64]) -> Result<Vec<(f64, f64, f64)>, String> {
    match numeric_response(d)? {
        Response::Smooth(near) => Ok(times
            .iter()
            .map(|&tv| {
                let (x, v) = near.at(tv);
                (tv, x, v)
            })
            .collect()),
        Response::Closed(case) => closed_form(case, times),
    }
}

/// The steady state of the response with the file's numbers, as `harmonic eval
/// --steady-state` prints it: one `(omega, X, phi)` per frequency of the particular solution,
/// with `x_ss(t) = sum X cos(omega t - phi)` and `phi` in `[0, 2 pi)` (a constant part is
/// `omega = 0`), and the notes that qualify it (no damping, resonance, a non-periodic part, no
/// periodic forcing), each a sentence.
pub fn steady_state(d: &derive::Derivation) -> Result<SteadyStateReport, String> {
    let case = d
        .numeric
        .as_ref()
        .ok_or("the steady state needs a value for every parameter")?;
    let split = solve::steady::steady_state(&case.particular);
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
    if case.regime == solve::Regime::Undamped {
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
    let drives = solve::steady::steady_state(&case.forcing).harmonics;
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

/// The positions of [`evaluate`] alone, for the plots: the same `q(t)` column where
/// [`evaluate`] succeeds, without evaluating the velocity. Where only the velocity fails (a
/// non-finite value), [`evaluate`] is an error and this still gives the positions, which is
/// all a plot shows.
pub(crate) fn evaluate_positions(
    d: &derive::Derivation,
    times: &[f64],
) -> Result<Vec<f64>, String> {
    match numeric_response(d)? {
        Response::Smooth(near) => Ok(times.iter().map(|&tv| near.at(tv).0).collect()),
        Response::Closed(case) => {
            let t = [Symbol::new("t")];
            let x = case.response.compile(&t).map_err(|e| e.to_string())?;
            times
                .iter()
                .map(|&tv| x.eval(&[tv]).map_err(|e| e.to_string()))
                .collect()
        }
    }
}

/// How [`evaluate`] evaluates the numeric response.
enum Response<'a> {
    /// The smooth form near resonance.
    Smooth(near_resonance::Smooth),
    /// The closed form of the numeric case.
    Closed(&'a solve::Case),
}

/// The numeric response of `d`, or why there is none.
fn numeric_response(d: &derive::Derivation) -> Result<Response<'_>, String> {
    let Some(case) = &d.numeric else {
        let missing = d.model.missing_values();
        return Err(if missing.is_empty() {
            "the response could not be decided numerically".to_string()
        } else {
            format!("these parameters have no value: {}", missing.join(", "))
        });
    };
    if !case.resonant {
        if let Some(near) = near_resonance::Smooth::of(d) {
            return Ok(Response::Smooth(near));
        }
    }
    Ok(Response::Closed(case))
}

/// The rows of [`evaluate`] from the closed form of `case`.
fn closed_form(case: &solve::Case, times: &[f64]) -> Result<Vec<(f64, f64, f64)>, String> {
    let t = [Symbol::new("t")];
    let x = case.response.compile(&t).map_err(|e| e.to_string())?;
    let v = case.velocity.compile(&t).map_err(|e| e.to_string())?;
    times
        .iter()
        .map(|&tv| {
            let xv = x.eval(&[tv]).map_err(|e| e.to_string())?;
            let vv = v.eval(&[tv]).map_err(|e| e.to_string())?;
            Ok((tv, xv, vv))
        })
        .collect()
}

/// True when the numeric response is undamped, not exactly resonant, and some forcing
/// frequency is within a relative 1e-3 of omega_n: there the closed form (12) loses digits,
/// and [`evaluate`] (and the emitted `position`) use the smooth product form.
pub fn near_resonance(d: &derive::Derivation) -> bool {
    d.numeric.as_ref().is_some_and(|c| !c.resonant) && near_resonance::Smooth::of(d).is_some()
}

mod near_resonance {
    //! The undamped response near resonance without cancellation (PHYSICS.md §3).
    //!
    //! Close to `omega = omega_n`, evaluating (12) term by term subtracts two nearly equal
    //! cosines and divides by the small `omega_n^2 - omega^2`. Written with the half sum
    //! `h = (omega_n + omega) t / 2` and the half difference `e = (omega_n - omega) t / 2`, the
    //! response from rest to `cos(omega t)` is `(t^2 / 2) sinc(h) sinc(e)`, smooth through
    //! `omega = omega_n`, where it is the resonance solution (21).

    use crate::derive::Derivation;
    use crate::expr::{Expr, Func, Node, Symbol};

    /// A relative detuning `|omega - omega_n| / omega_n` below which (12) would lose more than
    /// about three digits, and the smooth form is used instead.
    const NEAR: f64 = 1e-3;

    /// One forcing term `a cos(w t) + b sin(w t)`, with `d = omega_n - w` computed exactly.
    struct Term {
        w: f64,
        d: f64,
        a: f64,
        b: f64,
    }

    /// The undamped response as free vibration plus one smooth forced response per frequency.
    pub(super) struct Smooth {
        wn: f64,
        x0: f64,
        v0: f64,
        terms: Vec<Term>,
    }

    fn number(e: &Expr) -> Option<f64> {
        e.eval_f64(&Default::default()).ok()
    }

    impl Smooth {
        /// The smooth form, when the system is undamped, its numeric forcing is a sum of
        /// constants times `cos(w t)` or `sin(w t)`, and some frequency is near `omega_n`.
        pub(super) fn of(d: &Derivation) -> Option<Smooth> {
            if !d.eom.damping.is_zero() {
                return None;
            }
            let wn_e = d.standard.omega_n_value.as_ref()?;
            let forcing = d.standard.forcing_value.as_ref()?;
            let (x0, v0) = d.initial.as_ref()?;
            let t = Symbol::new("t");
            let wn = number(wn_e)?;
            let mut terms: Vec<(Expr, Term)> = Vec::new();
            for term in forcing.expand().terms() {
                if term.is_zero() {
                    continue;
                }
                let mut trig = None;
                let mut coeff = Vec::new();
                for f in term.factors() {
                    if !f.contains(&t) {
                        coeff.push(f.clone());
                        continue;
                    }
                    match f.node() {
                        Node::Func(g @ (Func::Sin | Func::Cos), u) if trig.is_none() => {
                            let p = u.polynomial_in(&t).ok()?;
                            if p.degree() != 1 || !p.coeff(0).is_zero() || p.coeff(1).contains(&t) {
                                return None;
                            }
                            trig = Some((*g == Func::Sin, p.coeff(1)));
                        }
                        _ => return None,
                    }
                }
                let c = number(&Expr::mul(coeff))?;
                let (is_sin, w_e) = trig.unwrap_or((false, Expr::zero()));
                let index = match terms.iter().position(|(w, _)| *w == w_e) {
                    Some(i) => i,
                    None => {
                        let term = Term {
                            w: number(&w_e)?,
                            d: number(&Expr::sub(wn_e, &w_e))?,
                            a: 0.0,
                            b: 0.0,
                        };
                        terms.push((w_e, term));
                        terms.len() - 1
                    }
                };
                if is_sin {
                    terms[index].1.b += c;
                } else {
                    terms[index].1.a += c;
                }
            }
            let near = terms.iter().any(|(_, term)| term.d.abs() <= NEAR * wn);
            near.then(|| Smooth {
                wn,
                x0: number(x0).unwrap_or(f64::NAN),
                v0: number(v0).unwrap_or(f64::NAN),
                terms: terms.into_iter().map(|(_, term)| term).collect(),
            })
            .filter(|s| s.x0.is_finite() && s.v0.is_finite() && wn > 0.0)
        }

        /// `(q(t), q'(t))`.
        pub(super) fn at(&self, t: f64) -> (f64, f64) {
            let (sin_n, cos_n) = (self.wn * t).sin_cos();
            let mut x = self.x0 * cos_n + self.v0 * sin_n / self.wn;
            let mut v = self.v0 * cos_n - self.wn * self.x0 * sin_n;
            for term in &self.terms {
                let (c, c_dot, s, s_dot) = forced(self.wn, term.w, term.d, t);
                x += term.a * c + term.b * s;
                v += term.a * c_dot + term.b * s_dot;
            }
            (x, v)
        }
    }

    /// The responses from rest of `q'' + wn^2 q = cos(w t)` and `= sin(w t)` with their
    /// velocities, `(c, c', s, s')`, given `d = wn - w` (see the emitted `forced`).
    fn forced(wn: f64, w: f64, d: f64, t: f64) -> (f64, f64, f64, f64) {
        let h = 0.5 * (wn + w) * t;
        let e = 0.5 * d * t;
        let (sin_h, cos_h) = h.sin_cos();
        let (sin_e, cos_e) = e.sin_cos();
        let sinc_h = sinc(h, sin_h);
        let sinc_e = sinc(e, sin_e);
        let c = 0.5 * t * t * sinc_h * sinc_e;
        let c_dot = 0.5 * t * (cos_h * sinc_e + sinc_h * cos_e);
        let s = 0.5 * t / wn * (sinc_h * cos_e - cos_h * sinc_e);
        (c, c_dot, s, w * c)
    }

    /// `sin(u) / u` from `u` and `sin(u)`; 1 at `u = 0` (exact in f64 for `|u| < 1e-8`).
    fn sinc(u: f64, sin_u: f64) -> f64 {
        if u.abs() < 1e-8 {
            1.0
        } else {
            sin_u / u
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every derivation file of the repository, derived.
    fn derivations() -> Vec<(String, derive::Derivation)> {
        let mut out = Vec::new();
        let mut files: Vec<_> = std::fs::read_dir("derivations")
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        files.push("tests/fixtures/model/contract.toml".into());
        files.sort();
        for f in files {
            let name = f.display().to_string();
            let text = std::fs::read_to_string(&f).unwrap();
            out.push((name.clone(), report::derive_source(&name, &text).unwrap()));
        }
        out
    }

    fn grid(duration: f64, n: usize) -> Vec<f64> {
        (0..=n).map(|i| duration * i as f64 / n as f64).collect()
    }

    /// Where `evaluate` succeeds, `evaluate_positions` gives its position column bit for
    /// bit; where it fails, so do the positions unless only the velocity failed.
    fn assert_positions_match(name: &str, d: &derive::Derivation, times: &[f64]) {
        let full = evaluate(d, times);
        let fast = evaluate_positions(d, times);
        match (&full, &fast) {
            (Ok(rows), Ok(b)) => {
                let a: Vec<u64> = rows.iter().map(|r| r.1.to_bits()).collect();
                let b: Vec<u64> = b.iter().map(|x| x.to_bits()).collect();
                assert_eq!(a, b, "{name}");
            }
            (Err(_), Err(_)) => {}
            _ => panic!("{name}: evaluate {full:?}, positions {fast:?}"),
        }
    }

    #[test]
    fn positions_are_the_positions_of_evaluate() {
        for (name, d) in derivations() {
            for times in [
                grid(d.model.duration, 600),
                grid(3.0 * d.model.duration, 97),
                vec![],
                vec![0.5],
                vec![-2.0, 1e3, 0.0],
                vec![f64::NAN, 1.0],
                vec![1e200],
            ] {
                assert_positions_match(&name, &d, &times);
            }
        }
    }

    #[test]
    fn positions_do_not_need_the_velocity() {
        let (_, base) = derivations()
            .into_iter()
            .find(|(n, _)| n.ends_with("spring_mass.toml"))
            .unwrap();
        let times = grid(10.0, 600);
        let mut d = base.clone();
        d.numeric.as_mut().unwrap().velocity = parse::parse_expr("1/(t - 5)").unwrap();
        assert!(evaluate(&d, &times).is_err());
        let positions = evaluate_positions(&d, &times).unwrap();
        let expected: Vec<u64> = evaluate(&base, &times)
            .unwrap()
            .iter()
            .map(|r| r.1.to_bits())
            .collect();
        let got: Vec<u64> = positions.iter().map(|x| x.to_bits()).collect();
        assert_eq!(got, expected);
        // A failing position is still an error.
        d.numeric.as_mut().unwrap().response = parse::parse_expr("1/(t - 2)").unwrap();
        assert!(evaluate_positions(&d, &times).is_err());
    }

    /// With the `sync` feature a derivation is made on one thread and used on another.
    #[cfg(feature = "sync")]
    #[test]
    fn derivations_cross_threads_with_the_sync_feature() {
        let (name, d) = std::thread::spawn(|| {
            derivations()
                .into_iter()
                .find(|(n, _)| n.ends_with("spring_mass.toml"))
                .expect("bundled")
        })
        .join()
        .expect("thread");
        assert!(name.ends_with("spring_mass.toml"));
        assert!(evaluate(&d, &[0.0, 1.0]).is_ok());
    }
}

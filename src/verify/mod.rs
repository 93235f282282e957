//! The numerical check of a derivation: integrate the linear equation of motion (the one the
//! closed form solves) and the original equation (before any approximation) with Dop853 at
//! tight tolerances, and compare both with the closed-form response on a uniform time grid.
//!
//! **Invariant:** verify only reads a [`Derivation`]; floating point enters here and nowhere
//! upstream. Failures are values ([`VerifyError`]), never panics.

mod integrate;

pub use integrate::{Eom, Point, INTEGRATOR_TOLERANCE};

use crate::derive::Derivation;
use crate::model::Approximation;
use serde::Serialize;
use std::fmt::Write as _;

/// The number of grid points [`verify`] compares on (2000 intervals).
pub const DEFAULT_POINTS: usize = 2001;

/// The pass limit as a fraction of the peak of the closed form.
pub const RELATIVE_TOLERANCE: f64 = 1e-8;

/// The pass limit for a response that is identically zero.
pub const TOLERANCE_FLOOR: f64 = 1e-12;

/// Why a derivation could not be checked numerically.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum VerifyError {
    /// Some parameters have no value, so there is no numeric closed form.
    #[error("cannot verify: these parameters have no value: {}", .0.join(", "))]
    MissingValues(Vec<String>),
    /// The derivation has no numeric closed form for another reason.
    #[error("cannot verify: the derivation has no numeric closed-form response")]
    NoClosedForm,
    /// The duration is not a positive number of seconds.
    #[error("cannot verify: the duration {0} s is not a positive number of seconds")]
    Duration(f64),
    /// Fewer than two grid points were asked for.
    #[error("cannot verify on {0} points: at least 2 are needed")]
    Points(usize),
    /// The original equation cannot be solved for the second derivative.
    #[error("cannot integrate the original equation: {0}")]
    NotExplicit(String),
    /// A symbol other than time, the coordinate and its velocity is left after substitution.
    #[error("cannot integrate: `{0}` has no value")]
    UnknownSymbol(String),
    /// The coefficient of the second derivative vanished.
    #[error("cannot integrate: the coefficient of the second derivative is zero at t = {t} s")]
    ZeroInertia {
        /// When.
        t: f64,
    },
    /// An expression could not be evaluated.
    #[error("cannot evaluate {what} at t = {t} s: {message}")]
    Eval {
        /// What was being evaluated.
        what: String,
        /// When.
        t: f64,
        /// Why not.
        message: String,
    },
    /// The integrator gave up.
    #[error("the numerical integration failed: {0}")]
    Integration(String),
}

/// The closed form and both integrations at one time.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// The closed-form response.
    pub closed: f64,
    /// The integrated linear equation of motion.
    pub linear: f64,
    /// The integrated original equation (no approximation).
    pub original: f64,
}

/// The outcome of the numerical check.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// The model's name.
    pub name: String,
    /// The coordinate's symbol.
    pub coordinate: String,
    /// The coordinate's unit.
    pub unit: String,
    /// Seconds integrated.
    pub duration: f64,
    /// True when the model asks for the small-angle approximation.
    pub approximated: bool,
    /// The integrator's relative and absolute tolerance (on the state scaled by the peaks).
    pub integrator_tolerance: f64,
    /// `max |closed - linear|` over the grid.
    pub linear_max_error: f64,
    /// Where that maximum is.
    pub linear_max_error_time: f64,
    /// `max |closed - original|` over the grid: the cost of the approximation, if any.
    pub model_max_error: f64,
    /// Where that maximum is.
    pub model_max_error_time: f64,
    /// `max |closed|`.
    pub peak_closed_form: f64,
    /// Where that maximum is.
    pub peak_closed_form_time: f64,
    /// `max |linear|`.
    pub peak_linear: f64,
    /// Where that maximum is.
    pub peak_linear_time: f64,
    /// `max |original|`.
    pub peak_original: f64,
    /// Where that maximum is.
    pub peak_original_time: f64,
    /// Every grid point (for the plot and the LaTeX table; not in the JSON).
    pub samples: Vec<Sample>,
}

/// The JSON view of a [`Report`]: everything but the samples, plus the verdict.
#[derive(Serialize)]
struct ReportJson<'a> {
    name: &'a str,
    coordinate: &'a str,
    unit: &'a str,
    duration: f64,
    points: usize,
    approximated: bool,
    passed: bool,
    tolerance: f64,
    integrator_tolerance: f64,
    linear_max_error: f64,
    linear_max_error_time: f64,
    model_max_error: f64,
    model_max_error_time: f64,
    peak_closed_form: f64,
    peak_closed_form_time: f64,
    peak_linear: f64,
    peak_linear_time: f64,
    peak_original: f64,
    peak_original_time: f64,
}

impl Serialize for Report {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        ReportJson {
            name: &self.name,
            coordinate: &self.coordinate,
            unit: &self.unit,
            duration: self.duration,
            points: self.samples.len(),
            approximated: self.approximated,
            passed: self.passed(),
            tolerance: self.tolerance(),
            integrator_tolerance: self.integrator_tolerance,
            linear_max_error: self.linear_max_error,
            linear_max_error_time: self.linear_max_error_time,
            model_max_error: self.model_max_error,
            model_max_error_time: self.model_max_error_time,
            peak_closed_form: self.peak_closed_form,
            peak_closed_form_time: self.peak_closed_form_time,
            peak_linear: self.peak_linear,
            peak_linear_time: self.peak_linear_time,
            peak_original: self.peak_original,
            peak_original_time: self.peak_original_time,
        }
        .serialize(s)
    }
}

/// The largest `|f(sample)|` and its time (the first one on ties); `(0, 0)` if empty.
fn peak(samples: &[Sample], f: impl Fn(&Sample) -> f64) -> (f64, f64) {
    samples.iter().fold((0.0, 0.0), |(best, at), s| {
        let v = f(s).abs();
        if v > best {
            (v, s.t)
        } else {
            (best, at)
        }
    })
}

impl Report {
    /// The pass limit: [`RELATIVE_TOLERANCE`] times the peak of the closed form, at least
    /// [`TOLERANCE_FLOOR`].
    pub fn tolerance(&self) -> f64 {
        (RELATIVE_TOLERANCE * self.peak_closed_form).max(TOLERANCE_FLOOR)
    }

    /// True when the closed form agrees with the integrated linear equation within
    /// [`Report::tolerance`].
    pub fn passed(&self) -> bool {
        self.linear_max_error <= self.tolerance()
    }

    /// The report as pretty-printed JSON, without the samples.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }

    /// The closed form, the linear integration and the original integration at the grid
    /// point nearest to `t`.
    pub fn sample_at(&self, t: f64) -> Option<&Sample> {
        self.samples
            .iter()
            .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
    }

    /// A short fixed-width table of the check, ending in PASS or FAIL.
    pub fn table(&self) -> String {
        let u = &self.unit;
        let q = &self.coordinate;
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{}: closed form vs Dop853 (rtol = atol = {:e}), {} points over {} s",
            self.name,
            self.integrator_tolerance,
            self.samples.len(),
            self.duration
        );
        let _ = writeln!(
            s,
            "{:<40} {:>16} {:>10}",
            "quantity",
            format!("value ({u})"),
            "at t (s)"
        );
        let rows = [
            (
                format!("peak |{q}|, closed form"),
                self.peak_closed_form,
                self.peak_closed_form_time,
            ),
            (
                format!("peak |{q}|, linear equation"),
                self.peak_linear,
                self.peak_linear_time,
            ),
            (
                format!("peak |{q}|, original equation"),
                self.peak_original,
                self.peak_original_time,
            ),
            (
                "max |closed - linear|".into(),
                self.linear_max_error,
                self.linear_max_error_time,
            ),
            (
                "max |closed - original|".into(),
                self.model_max_error,
                self.model_max_error_time,
            ),
        ];
        for (label, value, at) in rows {
            let _ = writeln!(s, "{label:<40} {value:>16.6e} {at:>10.4}");
        }
        let _ = writeln!(
            s,
            "{:<40} {:>16.6e}",
            format!("tolerance ({RELATIVE_TOLERANCE:e} x peak)"),
            self.tolerance()
        );
        if self.approximated {
            let change = if self.peak_closed_form > 0.0 {
                format!(
                    " ({:+.2} %)",
                    100.0 * (self.peak_original - self.peak_closed_form) / self.peak_closed_form
                )
            } else {
                String::new()
            };
            let _ = writeln!(
                s,
                "small-angle approximation: the linear model peaks at {:.4} {u}, the nonlinear equation at {:.4} {u}{change}",
                self.peak_closed_form, self.peak_original
            );
        }
        let _ = writeln!(
            s,
            "{}: the closed form {} the integrated linear equation (max error {:.3e} {u}, limit {:.3e} {u})",
            if self.passed() { "PASS" } else { "FAIL" },
            if self.passed() { "agrees with" } else { "disagrees with" },
            self.linear_max_error,
            self.tolerance()
        );
        s
    }
}

/// Checks the derivation on [`DEFAULT_POINTS`] grid points.
pub fn verify(d: &Derivation) -> Result<Report, VerifyError> {
    verify_with(d, DEFAULT_POINTS)
}

/// Checks the derivation on `points` equally spaced times from 0 to the model's duration.
pub fn verify_with(d: &Derivation, points: usize) -> Result<Report, VerifyError> {
    let setup = integrate::Setup::new(d)?;
    let scale = scales(d, &setup.grid(points)?)?;
    let linear = setup.integrate(d, Eom::Linear, points, scale)?;
    let original = setup.integrate(d, Eom::Original, points, scale)?;
    // Dense output places its points at accumulated multiples of the step, so the closed form
    // is evaluated at the integrator's own times.
    let times: Vec<f64> = linear.iter().map(|p| p.t).collect();
    if original.iter().map(|p| p.t).ne(times.iter().copied()) {
        return Err(VerifyError::Integration(
            "the two integrations returned different output times".into(),
        ));
    }
    let closed = closed_form(d, &times)?;
    let samples: Vec<Sample> = closed
        .iter()
        .zip(&linear)
        .zip(&original)
        .map(|((c, l), o)| Sample {
            t: c.t,
            closed: c.q,
            linear: l.q,
            original: o.q,
        })
        .collect();
    let (linear_max_error, linear_max_error_time) = peak(&samples, |s| s.closed - s.linear);
    let (model_max_error, model_max_error_time) = peak(&samples, |s| s.closed - s.original);
    let (peak_closed_form, peak_closed_form_time) = peak(&samples, |s| s.closed);
    let (peak_linear, peak_linear_time) = peak(&samples, |s| s.linear);
    let (peak_original, peak_original_time) = peak(&samples, |s| s.original);
    Ok(Report {
        name: d.model.name.clone(),
        coordinate: d.model.coordinate.symbol.clone(),
        unit: d.model.coordinate.unit.clone(),
        duration: d.model.duration,
        approximated: d.model.approximation == Approximation::SmallAngle,
        integrator_tolerance: INTEGRATOR_TOLERANCE,
        linear_max_error,
        linear_max_error_time,
        model_max_error,
        model_max_error_time,
        peak_closed_form,
        peak_closed_form_time,
        peak_linear,
        peak_linear_time,
        peak_original,
        peak_original_time,
        samples,
    })
}

/// Integrates one equation of motion from the derivation's initial values and returns it at
/// `points` equally spaced times from 0 to the model's duration (the times are the dense
/// output's, accumulated multiples of the spacing, so within rounding of `i * spacing`).
pub fn integrate(d: &Derivation, eom: Eom, points: usize) -> Result<Vec<Point>, VerifyError> {
    let setup = integrate::Setup::new(d)?;
    let scale = scales(d, &setup.grid(points)?)?;
    setup.integrate(d, eom, points, scale)
}

/// The closed-form response and velocity at `times`, evaluated as `harmonic eval` evaluates
/// them (`crate::evaluate`: the smooth form near resonance where it applies, the compiled
/// closed form otherwise), so that a rounding artefact of a naive evaluation is never
/// reported as a disagreement with the integration.
pub fn closed_form(d: &Derivation, times: &[f64]) -> Result<Vec<Point>, VerifyError> {
    if d.numeric.is_none() {
        return Err(integrate::missing(d));
    }
    let rows = crate::evaluate(d, times).map_err(|message| VerifyError::Eval {
        what: "the closed-form response".to_string(),
        t: times.first().copied().unwrap_or(0.0),
        message,
    })?;
    Ok(rows
        .into_iter()
        .map(|(t, q, v)| Point { t, q, v })
        .collect())
}

/// The peaks of the closed form's position and velocity on the grid (the integrator's state
/// scales).
fn scales(d: &Derivation, grid: &[f64]) -> Result<(f64, f64), VerifyError> {
    Ok(closed_form(d, grid)?
        .iter()
        .fold((0.0, 0.0), |(sq, sv), p| {
            (p.q.abs().max(sq), p.v.abs().max(sv))
        }))
}

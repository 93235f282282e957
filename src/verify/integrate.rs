//! The two equations of motion as first-order systems for `ode_solvers::Dop853`.
//!
//! The state is `y = (q / sq, q' / sv, t)`: scaled by `sq` and `sv`, the peaks of the closed
//! form's position and velocity, so that one absolute tolerance suits every model whatever
//! its units and amplitude; and carrying the time as a component (`t' = 1`), so that the
//! system is autonomous (see [`Rhs`]'s `system` for why).

use super::VerifyError;
use crate::derive::Derivation;
use crate::expr::{Compiled, Expr, Symbol};
use crate::solve;
use ode_solvers::{Dop853, OutputType, System, Vector3};
use std::cell::RefCell;

/// The integrator's relative and absolute tolerance (on the scaled state).
pub const INTEGRATOR_TOLERANCE: f64 = 1e-13;

/// The most steps one integration may take.
const MAX_STEPS: u32 = 1_000_000;

/// Which equation of motion to integrate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Eom {
    /// `inertia q'' + damping q' + stiffness q = forcing`, the equation the closed form solves.
    Linear,
    /// The balance (or Lagrange's equation) before any approximation.
    Original,
}

/// One point of an integrated trajectory.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Point {
    /// Time, s.
    pub t: f64,
    /// The coordinate `q(t)`.
    pub q: f64,
    /// Its velocity `q'(t)`.
    pub v: f64,
}

/// The acceleration `q''` as a function of `(t, q, q')`, all parameter values substituted.
/// The expressions are compiled with the slots `(t, q, q')`.
enum Acceleration {
    /// `q'' = e`.
    Explicit(Compiled),
    /// `a q'' + b = 0`, so `q'' = -b / a`.
    Implicit { a: Compiled, b: Compiled },
}

/// What every integration of a derivation shares: the symbols, the initial values (as `f64`)
/// and the duration.
pub(super) struct Setup {
    t: Symbol,
    q: Symbol,
    v: Symbol,
    q0: f64,
    v0: f64,
    duration: f64,
}

impl Setup {
    pub(super) fn new(d: &Derivation) -> Result<Setup, VerifyError> {
        let duration = d.model.duration;
        if !(duration.is_finite() && duration > 0.0) {
            return Err(VerifyError::Duration(duration));
        }
        let Some((x0, v0)) = &d.initial else {
            return Err(missing(d));
        };
        let constant = |what: &str, e: &Expr| {
            e.eval(&|_: &Symbol| None::<f64>)
                .map_err(|source| VerifyError::Eval {
                    what: what.to_string(),
                    t: 0.0,
                    message: source.to_string(),
                })
        };
        Ok(Setup {
            t: solve::time(),
            q: d.model.coordinate.symbol_with(0),
            v: d.model.coordinate.symbol_with(1),
            q0: constant("the initial position", x0)?,
            v0: constant("the initial velocity", v0)?,
            duration,
        })
    }

    /// `points` equally spaced times from 0 to the duration.
    pub(super) fn grid(&self, points: usize) -> Result<Vec<f64>, VerifyError> {
        if points < 2 {
            return Err(VerifyError::Points(points));
        }
        let n = (points - 1) as f64;
        Ok((0..points).map(|i| self.duration * i as f64 / n).collect())
    }

    /// The acceleration of the chosen equation, with the parameter values substituted.
    fn acceleration(&self, d: &Derivation, eom: Eom) -> Result<Acceleration, VerifyError> {
        let values = d.model.values();
        let exprs = match eom {
            Eom::Linear => {
                let e = &d.eom;
                let q = Expr::sym(self.q.clone());
                let v = Expr::sym(self.v.clone());
                let rest = Expr::sub(
                    &e.forcing,
                    &Expr::add([
                        Expr::mul([e.damping.clone(), v]),
                        Expr::mul([e.stiffness.clone(), q]),
                    ]),
                );
                let inertia = e.inertia.subs(&values);
                if inertia.is_identically_zero() {
                    return Err(VerifyError::ZeroInertia { t: 0.0 });
                }
                vec![Expr::div(&rest, &e.inertia).subs(&values)]
            }
            Eom::Original => {
                let acc = self.q.derivative(2);
                let residual = d.eom.original_residual.subs(&values);
                let p = residual
                    .polynomial_in(&acc)
                    .map_err(|e| VerifyError::NotExplicit(e.to_string()))?;
                if p.degree() != 1 {
                    return Err(VerifyError::NotExplicit(format!(
                        "the original equation `{residual} = 0` is not linear in {acc}"
                    )));
                }
                vec![p.coeff(1), p.coeff(0)]
            }
        };
        let allowed = [self.t.clone(), self.q.clone(), self.v.clone()];
        let mut compiled = Vec::with_capacity(exprs.len());
        for e in &exprs {
            if let Some(s) = e.symbols().into_iter().find(|s| !allowed.contains(s)) {
                return Err(VerifyError::UnknownSymbol(s.to_string()));
            }
            compiled.push(
                e.compile(&allowed)
                    .map_err(|e| VerifyError::UnknownSymbol(e.to_string()))?,
            );
        }
        let acc = match (compiled.pop(), compiled.pop()) {
            (Some(b), Some(a)) => Acceleration::Implicit { a, b },
            (Some(e), None) => Acceleration::Explicit(e),
            _ => return Err(VerifyError::NoClosedForm),
        };
        Ok(acc)
    }

    /// Integrates `eom` and returns it at the [`Setup::grid`] times, with the state scaled
    /// by `scale = (sq, sv)`.
    pub(super) fn integrate(
        &self,
        d: &Derivation,
        eom: Eom,
        points: usize,
        scale: (f64, f64),
    ) -> Result<Vec<Point>, VerifyError> {
        let grid = self.grid(points)?;
        let fix = |s: f64| if s.is_finite() && s > 0.0 { s } else { 1.0 };
        let (sq, sv) = (fix(scale.0), fix(scale.1));
        let acc = self.acceleration(d, eom)?;
        let error = RefCell::new(None);
        let system = Rhs {
            acc: &acc,
            sq,
            sv,
            error: &error,
        };
        let dx = self.duration / (points - 1) as f64;
        // ode_solvers 0.6 may place the point at `x_end` by extrapolating the step before the
        // last; ending half a grid step beyond the last point keeps every point interpolated.
        let x_end = self.duration + 0.5 * dx;
        let y0 = Vector3::new(self.q0 / sq, self.v0 / sv, 0.0);
        let tol = INTEGRATOR_TOLERANCE;
        let mut stepper = Dop853::from_param(
            system,
            0.0,
            x_end,
            dx,
            y0,
            tol,
            tol,
            0.9,
            0.0,
            0.333,
            6.0,
            x_end,
            0.0,
            MAX_STEPS,
            1000,
            OutputType::Dense,
        );
        let outcome = stepper.integrate();
        if let Some(e) = error.take() {
            return Err(e);
        }
        outcome.map_err(|e| VerifyError::Integration(e.to_string()))?;
        let (ts, ys) = stepper.results().get();
        if ts.len() < points || ys.len() < points {
            return Err(VerifyError::Integration(format!(
                "the integrator returned {} of {points} points",
                ts.len().min(ys.len())
            )));
        }
        // The dense output sits at accumulated sums of `dx`, a few ulps off the grid; move each
        // point onto its grid time with a second-order Taylor step (the shift is ~1e-13 s).
        grid.iter()
            .zip(ts.iter().zip(ys))
            .map(|(&t, (&tx, y))| {
                let (q, v) = (y[0] * sq, y[1] * sv);
                let shift = t - tx;
                if shift.abs() > 1e-3 * dx {
                    return Err(VerifyError::Integration(format!(
                        "the integrator's output time {tx} s is off the grid time {t} s"
                    )));
                }
                let a = system_acceleration(&acc, tx, q, v)?;
                Ok(Point {
                    t,
                    q: q + shift * (v + 0.5 * shift * a),
                    v: v + shift * a,
                })
            })
            .collect()
    }
}

/// The missing-values error for `d`.
pub(super) fn missing(d: &Derivation) -> VerifyError {
    let names = d.model.missing_values();
    if names.is_empty() {
        VerifyError::NoClosedForm
    } else {
        VerifyError::MissingValues(names.iter().map(|s| s.to_string()).collect())
    }
}

/// The right-hand side `y' = f(t, y)` on the scaled state.
struct Rhs<'a> {
    acc: &'a Acceleration,
    sq: f64,
    sv: f64,
    /// The first evaluation failure; the integration stops at the next accepted step.
    error: &'a RefCell<Option<VerifyError>>,
}

/// `q''` at `(t, q, q')`.
fn system_acceleration(acc: &Acceleration, t: f64, q: f64, v: f64) -> Result<f64, VerifyError> {
    let state = [t, q, v];
    let eval = |what: &str, e: &Compiled| {
        e.eval(&state).map_err(|source| VerifyError::Eval {
            what: what.to_string(),
            t,
            message: source.to_string(),
        })
    };
    match acc {
        Acceleration::Explicit(e) => eval("the acceleration", e),
        Acceleration::Implicit { a, b } => {
            let a = eval("the coefficient of the acceleration", a)?;
            if a == 0.0 {
                return Err(VerifyError::ZeroInertia { t });
            }
            let b = eval("the original equation", b)?;
            let acc = -b / a;
            if acc.is_finite() {
                Ok(acc)
            } else {
                Err(VerifyError::Eval {
                    what: "the acceleration".into(),
                    t,
                    message: "not a finite number".into(),
                })
            }
        }
    }
}

impl System<f64, Vector3<f64>> for Rhs<'_> {
    /// The time is the third state component, not the stepper's `x`: ode_solvers 0.6.2 has
    /// `c_12 = 0` instead of 1 in its DOP853 tableau (srenevey/ode-solvers PR #42), which
    /// corrupts non-autonomous systems; its `a` coefficients are right, so an autonomous
    /// system integrates correctly.
    fn system(&self, _x: f64, y: &Vector3<f64>, dy: &mut Vector3<f64>) {
        let (q, v, t) = (y[0] * self.sq, y[1] * self.sv, y[2]);
        dy[2] = 1.0;
        match system_acceleration(self.acc, t, q, v) {
            Ok(a) => {
                dy[0] = v / self.sq;
                dy[1] = a / self.sv;
            }
            Err(e) => {
                dy[0] = 0.0;
                dy[1] = 0.0;
                let mut slot = self.error.borrow_mut();
                if slot.is_none() {
                    *slot = Some(e);
                }
            }
        }
    }

    fn solout(&mut self, _x: f64, _y: &Vector3<f64>, _dy: &Vector3<f64>) -> bool {
        self.error.borrow().is_some()
    }
}

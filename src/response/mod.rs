//! How the response is evaluated with numbers: the response plan.
//!
//! A [`Plan`] is the derivation's standard form `q'' + a1 q' + a0 q = f(t)` in the file's
//! parameters, its initial conditions, and its forcing per unit inertia as a sum of
//! [`Drive`]s `Re[c t^k e^(s t)]`. It is built once from the [`Derivation`] and used by every
//! evaluation with numbers:
//!
//! - [`evaluate`] (`harmonic eval`, `verify`, the plots and the worked example's figures)
//!   evaluates the file's closed form, compiled, where it is accurate, and otherwise the
//!   plan's [`Numbers`] with [`kernel::response`];
//! - the emitted `solution.rs` prints the plan in Rust (its `response_with` fills the
//!   kernel's arguments from the `Parameters`) and copies [`kernel`] verbatim;
//! - the page prints the plan in JavaScript for the same kernel, written once in its template.
//!
//! The closed form counts as accurate when no two of the nodes (the characteristic roots and
//! each drive's `s` and its conjugate) lie within a relative [`NEAR`] of each other: there
//! the closed form's terms would cancel, by a relative `1e-16 / NEAR` at most elsewhere.

pub mod kernel;

pub mod steady;

use std::collections::BTreeMap;

use crate::derive::Derivation;
use crate::expr::{Expr, Func, Node, Symbol};
use crate::solve::{self, time};

/// The relative distance of two nodes below which a closed form would lose digits to
/// cancellation, and [`evaluate`] uses the kernel instead.
pub const NEAR: f64 = 1e-2;

/// One forcing term `Re[c t^k e^(s t)]` in the file's parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Drive {
    /// The real and imaginary parts of the complex amplitude `c`.
    pub c: (Expr, Expr),
    /// The real and imaginary parts of the complex frequency `s`.
    pub s: (Expr, Expr),
    /// The power of `t`.
    pub k: u32,
}

/// The standard form, the initial conditions and the drives, in the file's parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// The coefficient of `q'` in the standard form.
    pub a1: Expr,
    /// The coefficient of `q` (`omega_n^2`).
    pub a0: Expr,
    /// `q(0)`.
    pub x0: Expr,
    /// `q'(0)`.
    pub v0: Expr,
    /// The forcing per unit inertia, term by term.
    pub drives: Vec<Drive>,
}

/// A [`Plan`] with numbers: the kernel's arguments.
#[derive(Clone, Debug, PartialEq)]
pub struct Numbers {
    /// The coefficient of `q'`.
    pub a1: f64,
    /// The coefficient of `q`.
    pub a0: f64,
    /// `q(0)`.
    pub x0: f64,
    /// `q'(0)`.
    pub v0: f64,
    /// The drives.
    pub drives: Vec<kernel::Drive>,
}

impl Plan {
    /// The plan of `d`, or `None` when its forcing is not a sum of polynomials times
    /// exponentials, sines and cosines of expressions linear in `t`.
    pub fn of(d: &Derivation) -> Option<Plan> {
        let a1 = Expr::div(&d.eom.damping, &d.eom.inertia).together();
        Some(Plan {
            a1,
            a0: d.standard.omega_n_squared.clone(),
            x0: d.model.initial_position.expr.clone(),
            v0: d.model.initial_velocity.expr.clone(),
            drives: drives(&d.standard.forcing)?,
        })
    }

    /// The plan with `values` substituted and evaluated, if every number is finite.
    pub fn numbers(&self, values: &BTreeMap<Symbol, Expr>) -> Option<Numbers> {
        let number = |e: &Expr| e.subs(values).to_f64();
        let complex = |(re, im): &(Expr, Expr)| Some(kernel::C::new(number(re)?, number(im)?));
        let drives = self
            .drives
            .iter()
            .map(|dr| {
                Some(kernel::Drive {
                    c: complex(&dr.c)?,
                    s: complex(&dr.s)?,
                    k: dr.k,
                })
            })
            .collect::<Option<Vec<_>>>()?;
        Some(Numbers {
            a1: number(&self.a1)?,
            a0: number(&self.a0)?,
            x0: number(&self.x0)?,
            v0: number(&self.v0)?,
            drives,
        })
    }
}

impl Numbers {
    /// `(q(t), q'(t))`.
    pub fn at(&self, t: f64) -> (f64, f64) {
        kernel::response(self.a1, self.a0, self.x0, self.v0, &self.drives, t)
    }

    /// True when two nodes (the characteristic roots, each drive's `s` and its conjugate) lie
    /// within a relative [`NEAR`] of each other, or on each other: near or at a resonance,
    /// or near or at critical damping. There a closed form cancels or divides by a small
    /// difference, and only the kernel keeps every digit.
    pub fn confluent(&self) -> bool {
        let (l1, l2) = kernel::roots(self.a1, self.a0);
        let scale = l1.abs().max(l2.abs());
        let near = |a: kernel::C, b: kernel::C| (a - b).abs() <= NEAR * scale;
        near(l1, l2)
            || self.drives.iter().any(|d| {
                let conj = kernel::C::new(d.s.re, -d.s.im);
                [l1, l2].iter().any(|&l| near(d.s, l) || near(conj, l))
            })
    }
}

/// The forcing `f` as drives `Re[c t^k e^(s t)]`, terms of equal `k` and `s` summed, in order
/// of first appearance; `None` for a term outside that class.
fn drives(f: &Expr) -> Option<Vec<Drive>> {
    let t = time();
    let mut out: Vec<Drive> = Vec::new();
    for term in f.expand().terms() {
        if term.is_zero() {
            continue;
        }
        let mut k = 0u32;
        let mut coefficient = Vec::new();
        let mut rate = Expr::zero();
        let mut trig: Option<(Func, Expr, Expr)> = None;
        for factor in term.factors() {
            if !factor.contains(&t) {
                coefficient.push(factor.clone());
                continue;
            }
            match factor.node() {
                Node::Sym(s) if *s == t => k += 1,
                Node::Pow(base, e) if base.as_sym() == Some(&t) => {
                    let n = e.as_num()?;
                    if !n.is_integer() || n <= &Default::default() {
                        return None;
                    }
                    k += u32::try_from(n.to_integer()).ok()?;
                }
                Node::Func(g, u) => {
                    let p = u.polynomial_in(&t).ok()?;
                    if p.degree() != 1 || p.coeff(1).contains(&t) {
                        return None;
                    }
                    match g {
                        Func::Exp => {
                            rate = Expr::add([rate, p.coeff(1)]);
                            coefficient.push(Expr::func(Func::Exp, p.coeff(0)));
                        }
                        Func::Sin | Func::Cos if trig.is_none() => {
                            trig = Some((*g, p.coeff(1), p.coeff(0)));
                        }
                        _ => return None,
                    }
                }
                _ => return None,
            }
        }
        let a = Expr::mul(coefficient);
        // A cos(w t + p) = Re[A e^(i p) e^(i w t)]; A sin(w t + p) = Re[-i A e^(i p) e^(i w t)].
        let (w, re, im) = match trig {
            None => (Expr::zero(), a, Expr::zero()),
            Some((g, w, p)) => {
                let (cos_p, sin_p) = (Expr::cos(p.clone()), Expr::sin(p));
                if g == Func::Cos {
                    (w, Expr::mul([a.clone(), cos_p]), Expr::mul([a, sin_p]))
                } else {
                    (
                        w,
                        Expr::mul([a.clone(), sin_p]),
                        Expr::neg(&Expr::mul([a, cos_p])),
                    )
                }
            }
        };
        let s = (rate, w);
        match out.iter_mut().find(|dr| dr.k == k && dr.s == s) {
            Some(dr) => {
                dr.c = (
                    Expr::add([dr.c.0.clone(), re]),
                    Expr::add([dr.c.1.clone(), im]),
                )
            }
            None => out.push(Drive { c: (re, im), s, k }),
        }
    }
    Some(out)
}

/// Evaluates the numeric response and its velocity at `times`: rows `(t, q(t), q'(t))`.
///
/// The compiled closed form where it is accurate, the kernel where two nodes meet or nearly
/// meet (see the module docs).
pub fn evaluate(d: &Derivation, times: &[f64]) -> Result<Vec<(f64, f64, f64)>, String> {
    match method(d)? {
        Method::Kernel(n) => Ok(times
            .iter()
            .map(|&tv| {
                let (x, v) = n.at(tv);
                (tv, x, v)
            })
            .collect()),
        Method::Closed(case) => {
            let t = [time()];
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
    }
}

/// The positions of [`evaluate`] alone, for the plots: the same `q(t)` column where
/// [`evaluate`] succeeds, without evaluating the velocity. Where only the velocity fails (a
/// non-finite value), [`evaluate`] is an error and this still gives the positions, which is
/// all a plot shows.
pub(crate) fn evaluate_positions(d: &Derivation, times: &[f64]) -> Result<Vec<f64>, String> {
    match method(d)? {
        Method::Kernel(n) => Ok(times.iter().map(|&tv| n.at(tv).0).collect()),
        Method::Closed(case) => {
            let x = case
                .response
                .compile(&[time()])
                .map_err(|e| e.to_string())?;
            times
                .iter()
                .map(|&tv| x.eval(&[tv]).map_err(|e| e.to_string()))
                .collect()
        }
    }
}

/// True when [`evaluate`] uses the kernel for the file's numbers: two nodes meet or nearly
/// meet (see [`Numbers::confluent`]). The emitted `position` then evaluates the plan too.
pub fn uses_kernel(d: &Derivation) -> bool {
    matches!(method(d), Ok(Method::Kernel(_)))
}

/// How [`evaluate`] evaluates the numeric response.
enum Method<'a> {
    /// The plan's numbers, with the kernel.
    Kernel(Numbers),
    /// The compiled closed form of the numeric case.
    Closed(&'a solve::Case),
}

/// The method for `d`'s numbers, or why there are none.
fn method(d: &Derivation) -> Result<Method<'_>, String> {
    let Some(case) = &d.numeric else {
        let missing = d.model.missing_values();
        return Err(if missing.is_empty() {
            "the response could not be decided numerically".to_string()
        } else {
            format!("these parameters have no value: {}", missing.join(", "))
        });
    };
    let numbers = Plan::of(d).and_then(|plan| plan.numbers(&d.model.values()));
    Ok(match numbers {
        Some(n) if n.confluent() => Method::Kernel(n),
        _ => Method::Closed(case),
    })
}

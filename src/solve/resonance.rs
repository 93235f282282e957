//! Deciding exactly whether a forcing frequency equals the natural frequency.

use crate::expr::{Expr, Node};
use std::collections::BTreeMap;

/// The outcome of comparing two frequencies, with the reason, so the steps can say how.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Decision {
    /// Proved equal.
    Equal(String),
    /// Proved different.
    Distinct(String),
    /// Depends on symbolic parameters.
    Unknown,
}

/// True if `e` is a polynomial in pi with rational coefficients (numbers and powers of pi).
fn is_pi_polynomial(e: &Expr) -> bool {
    e.terms().iter().all(|t| {
        t.factors().iter().all(|f| match f.node() {
            Node::Num(_) | Node::Pi => true,
            Node::Pow(b, x) => {
                matches!(b.node(), Node::Pi) && x.as_num().is_some_and(|q| q.is_integer())
            }
            _ => false,
        })
    })
}

/// Compares two positive frequencies `w` and `wn` through `w^2 - wn^2`, which is exact for
/// the squares of radicals: rationals compare exactly; a nonzero polynomial in pi with
/// rational coefficients is nonzero because pi is transcendental; anything else numeric is
/// decided by a floating-point margin far above the rounding error, or not at all.
pub fn decide_equal(w: &Expr, wn: &Expr) -> Decision {
    let diff = Expr::sub(&Expr::powi(w, 2), &Expr::powi(wn, 2)).expand();
    if diff.has_symbols() {
        return Decision::Unknown;
    }
    if let Some(q) = diff.as_num() {
        return if num_traits::Zero::is_zero(q) {
            Decision::Equal("exact rational arithmetic".into())
        } else {
            Decision::Distinct("exact rational arithmetic: their squares differ".into())
        };
    }
    if diff.is_identically_zero() {
        return Decision::Equal("their squares are identical after simplification".into());
    }
    if is_pi_polynomial(&diff) {
        return Decision::Distinct(format!(
            "{diff} is a nonzero polynomial in pi with rational coefficients, and pi is transcendental"
        ));
    }
    let env = BTreeMap::new();
    match (diff.eval_f64(&env), Expr::powi(wn, 2).eval_f64(&env)) {
        (Ok(d), Ok(s)) if d.abs() > 1e-6 * s.abs().max(1.0) => Decision::Distinct(format!(
            "their squares differ by {d:e}, far more than the rounding error of the evaluation"
        )),
        _ => Decision::Unknown,
    }
}

/// The sign of a constant expression: exact for rationals and for polynomials in pi with
/// rational coefficients whose value is far from 0, otherwise by a wide floating-point
/// margin; `None` when it depends on symbols or is too close to 0 to tell.
pub fn sign(e: &Expr) -> Option<std::cmp::Ordering> {
    use std::cmp::Ordering;
    let e = e.expand();
    if e.has_symbols() {
        return None;
    }
    if let Some(q) = e.as_num() {
        return Some(q.cmp(&num_traits::Zero::zero()));
    }
    if e.is_identically_zero() {
        return Some(Ordering::Equal);
    }
    let v = e.eval_f64(&BTreeMap::new()).ok()?;
    // Nonzero for certain (the expression is not identically zero); the margin makes the
    // rounding error of the evaluation irrelevant.
    if v.abs()
        > 1e-9
            * (1.0
                + e.terms()
                    .iter()
                    .filter_map(|t| t.eval_f64(&BTreeMap::new()).ok())
                    .map(f64::abs)
                    .sum::<f64>())
    {
        Some(if v > 0.0 {
            Ordering::Greater
        } else {
            Ordering::Less
        })
    } else {
        None
    }
}

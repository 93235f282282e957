//! Deciding exactly whether a forcing frequency equals the natural frequency.

use crate::expr::{Expr, Node};
use crate::sentence;
use crate::steps::{Formula, Op, Sentence};
use std::collections::BTreeMap;

/// How the solver decided whether a forcing frequency is a root of the characteristic
/// equation.
#[derive(Clone, Debug, PartialEq)]
pub enum Reason {
    /// With damping every characteristic root has a negative real part, and a forcing
    /// frequency is on the imaginary axis.
    Damped,
    /// Frequency 0 is not a root because `omega_n > 0`.
    ZeroFrequency,
    /// The squares of the two frequencies are rationals, compared exactly.
    ExactRational {
        /// True when they are equal.
        equal: bool,
    },
    /// The squares are identical after simplification.
    IdenticalSquares,
    /// The difference of the squares is a nonzero polynomial in pi with rational
    /// coefficients, and pi is transcendental.
    Transcendental {
        /// `w^2 - omega_n^2`.
        difference: Expr,
    },
    /// The squares differ by far more than the rounding error of their evaluation.
    Rounding {
        /// `w^2 - omega_n^2`, evaluated.
        difference: f64,
    },
    /// The case assumes it (a symbolic frequency).
    Assumed,
    /// Without damping the roots `±i omega_n` are imaginary, and an exponential forcing's
    /// exponent has a nonzero real part.
    ExponentOffAxis,
    /// The roots are real and the exponent complex, or the other way round.
    RootKind {
        /// True when the roots are real (critically and overdamped).
        real_roots: bool,
    },
    /// The exponent's real and imaginary parts compared exactly with a root's.
    ExactRoot {
        /// True when they are equal.
        equal: bool,
    },
}

impl Reason {
    /// The reason as a clause (no capital, no full stop).
    pub fn sentence(&self) -> Sentence {
        match self {
            Reason::Damped => sentence![
                "with damping the characteristic roots have a negative real part, so no forcing term duplicates a homogeneous solution"
            ],
            Reason::ZeroFrequency => sentence![
                "a constant or polynomial forcing has frequency 0, and 0 is not a root because ",
                Formula::rel(Expr::var("omega_n"), Op::Gt, Expr::zero())
            ],
            Reason::ExactRational { equal: true } => sentence!["exact rational arithmetic"],
            Reason::ExactRational { equal: false } => {
                sentence!["exact rational arithmetic: their squares differ"]
            }
            Reason::IdenticalSquares => {
                sentence!["their squares are identical after simplification"]
            }
            Reason::Transcendental { difference } => sentence![
                "the difference of their squares, ",
                difference,
                ", is a nonzero polynomial in ",
                Expr::pi(),
                " with rational coefficients, and ",
                Expr::pi(),
                " is transcendental"
            ],
            Reason::Rounding { difference } => sentence![
                "their squares differ by about ",
                *difference,
                ", far more than the rounding error of the evaluation"
            ],
            Reason::Assumed => sentence!["assumed in this case"],
            Reason::ExponentOffAxis => sentence![
                "without damping the characteristic roots are imaginary, and the exponent has a nonzero real part"
            ],
            Reason::RootKind { real_roots: true } => sentence![
                "the characteristic roots are real and the exponent is not"
            ],
            Reason::RootKind { real_roots: false } => sentence![
                "the characteristic roots are complex and the exponent is real"
            ],
            Reason::ExactRoot { equal: true } => sentence![
                "its real and imaginary parts equal those of a characteristic root, compared exactly"
            ],
            Reason::ExactRoot { equal: false } => sentence![
                "compared exactly, it differs from every characteristic root"
            ],
        }
    }
}

/// The outcome of comparing two frequencies, with the reason, so the steps can say how.
#[derive(Clone, Debug, PartialEq)]
pub enum Decision {
    /// Proved equal.
    Equal(Reason),
    /// Proved different.
    Distinct(Reason),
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
            Decision::Equal(Reason::ExactRational { equal: true })
        } else {
            Decision::Distinct(Reason::ExactRational { equal: false })
        };
    }
    if diff.is_identically_zero() {
        return Decision::Equal(Reason::IdenticalSquares);
    }
    if is_pi_polynomial(&diff) {
        return Decision::Distinct(Reason::Transcendental { difference: diff });
    }
    let env = BTreeMap::new();
    match (diff.eval_f64(&env), Expr::powi(wn, 2).eval_f64(&env)) {
        (Ok(d), Ok(s)) if d.abs() > 1e-6 * s.abs().max(1.0) => {
            Decision::Distinct(Reason::Rounding { difference: d })
        }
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
    let v = e.to_f64()?;
    // Nonzero for certain (the expression is not identically zero); the margin makes the
    // rounding error of the evaluation irrelevant.
    if v.abs()
        > 1e-9
            * (1.0
                + e.terms()
                    .iter()
                    .filter_map(|t| t.to_f64())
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

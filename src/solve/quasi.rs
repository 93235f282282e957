//! Quasi-polynomials in `t`: sums of `c * t^k * exp(a t) * cos(w t)` (or `sin`, or neither),
//! with coefficients `c` free of `t`, kept as the basis functions in ascending order, each with
//! its coefficient terms.
//!
//! The responses of the solver are such sums. Differentiating one term by term and evaluating
//! it at `t = 0` need no canonical rebuilding of the whole expression, which is what makes the
//! self-check cheap: the residual of the equation of motion vanishes when the coefficient of
//! every basis function does.

use super::Trig;
use crate::expr::{Expr, Func, Node};
use num_traits::{Signed, ToPrimitive};
use smallvec::SmallVec;

/// A basis function `t^k * exp(rate t) * trig(freq t)`.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Basis {
    /// The power of `t`.
    pub k: u32,
    /// The exponential rate, if there is an exponential factor.
    pub rate: Option<Expr>,
    /// The trigonometric factor and its frequency, if there is one.
    pub trig: Option<(Trig, Expr)>,
}

/// A quasi-polynomial: each basis function with the terms of its coefficient (their sum).
#[derive(Clone, Debug, Default)]
pub struct QuasiPolynomial {
    /// Coefficient terms by basis function, the bases distinct and ascending. A response has a
    /// handful of basis functions, so a sorted vector is cheaper than a map.
    terms: Vec<(Basis, Vec<Expr>)>,
}

/// `u = c * t` with `c` free of `t`: returns `c` (as `polynomial_in` finds it, which is the
/// general route; a product with the factor `t`, or a sum of such, is read directly).
fn linear_coefficient(u: &Expr) -> Option<Expr> {
    let general = || {
        let p = u.polynomial_in(&crate::solve::time()).ok()?;
        (p.degree() == 1 && p.coeff(0).is_zero()).then(|| p.coeff(1))
    };
    let direct = match u.node() {
        Node::Add(ts) => ts
            .iter()
            .map(monomial_coefficient)
            .collect::<Option<Vec<_>>>()
            .map(Expr::add),
        _ => monomial_coefficient(u),
    };
    match direct {
        Some(c) => {
            debug_assert_eq!(Some(&c), general().as_ref(), "coefficient of t in {u:?}");
            Some(c)
        }
        None => general(),
    }
}

/// `u = c * t` for a product `u` (or `t` itself) with one factor `t` and the others free of
/// it: returns `c`.
fn monomial_coefficient(u: &Expr) -> Option<Expr> {
    let t = Expr::time();
    if *u == t {
        return Some(Expr::one());
    }
    let fs = u.factors();
    let at = fs.iter().position(|f| *f == t)?;
    let t_sym = crate::solve::time();
    if fs
        .iter()
        .enumerate()
        .any(|(i, f)| i != at && f.contains(&t_sym))
    {
        return None;
    }
    Some(Expr::mul_of_factors(
        fs.iter()
            .enumerate()
            .filter(|&(i, _)| i != at)
            .map(|(_, f)| f),
    ))
}

/// The factors of a term's coefficient (inline: a coefficient rarely has more than six).
pub type CoefficientFactors<'a> = SmallVec<[&'a Expr; 6]>;

/// A term `c * t^k * exp(a t) * trig(w t)` as its basis function and the factors of `c`.
pub fn split_term(term: &Expr) -> Option<(Basis, CoefficientFactors<'_>)> {
    let t_sym = crate::solve::time();
    let t = Expr::time();
    let mut basis = Basis {
        k: 0,
        rate: None,
        trig: None,
    };
    let mut coeff = CoefficientFactors::new();
    for f in term.factors() {
        if !f.contains(&t_sym) {
            coeff.push(f);
            continue;
        }
        match f.node() {
            _ if *f == t => basis.k += 1,
            Node::Pow(b, x) if *b == t => {
                let n = x
                    .as_num()
                    .filter(|q| q.is_integer() && q.is_positive())
                    .and_then(|q| q.to_integer().to_u32())?;
                basis.k = basis.k.checked_add(n)?;
            }
            Node::Func(Func::Exp, u) if basis.rate.is_none() => {
                basis.rate = Some(linear_coefficient(u)?);
            }
            Node::Func(g @ (Func::Cos | Func::Sin), u) if basis.trig.is_none() => {
                let kind = if *g == Func::Cos {
                    Trig::Cos
                } else {
                    Trig::Sin
                };
                basis.trig = Some((kind, linear_coefficient(u)?));
            }
            _ => return None,
        }
    }
    Some((basis, coeff))
}

/// The value and the time derivative at `t = 0` of a sum of terms
/// `c * t^k * exp(a t) * trig(w t)`, term by term: the value is `c` for `k = 0` without a sine;
/// the derivative is `c` for `k = 1` without a sine, and for `k = 0` it is `a c` (with an
/// exponential, without a sine) plus `w c` (with a sine). Each is the product and the sum that
/// substituting `t = 0` into the expression and into its derivative builds. `None` if a term
/// is of another shape.
pub fn value_and_slope_at_zero(e: &Expr) -> Option<(Expr, Expr)> {
    let mut value = Vec::new();
    let mut slope = Vec::new();
    for term in e.terms() {
        let (basis, coeff) = split_term(term)?;
        let sine = matches!(basis.trig, Some((Trig::Sin, _)));
        match basis.k {
            0 => {
                if !sine {
                    value.push(Expr::mul_of_factors(coeff.iter().copied()));
                    if let Some(a) = &basis.rate {
                        slope.push(Expr::mul(coeff.iter().copied().chain([a]).cloned()));
                    }
                } else if let Some((_, w)) = &basis.trig {
                    slope.push(Expr::mul(coeff.iter().copied().chain([w]).cloned()));
                }
            }
            1 if !sine => slope.push(Expr::mul_of_factors(coeff)),
            _ => {}
        }
    }
    Some((Expr::add(value), Expr::add(slope)))
}

impl QuasiPolynomial {
    /// Reads an expanded sum; `None` if a term depends on `t` in another way (a power of a
    /// trigonometric function, a product of two of them, an argument not linear in `t`...).
    pub fn parse(e: &Expr) -> Option<QuasiPolynomial> {
        let mut out = QuasiPolynomial::default();
        if e.is_zero() {
            return Some(out);
        }
        for term in e.terms() {
            let (basis, coeff) = split_term(term)?;
            out.slot(basis).push(Expr::mul_of_factors(coeff));
        }
        Some(out)
    }

    /// Adds `factor * other` (with `factor` free of `t`).
    pub fn add_scaled(&mut self, other: &QuasiPolynomial, factor: &Expr) {
        if factor.is_zero() {
            return;
        }
        for (b, cs) in &other.terms {
            let slot = self.slot(b.clone());
            slot.extend(cs.iter().map(|c| Expr::mul([factor.clone(), c.clone()])));
        }
    }

    /// The coefficient terms of `basis`, inserted (empty) in order if it is new.
    fn slot(&mut self, basis: Basis) -> &mut Vec<Expr> {
        let i = match self.terms.binary_search_by(|(b, _)| b.cmp(&basis)) {
            Ok(i) => i,
            Err(i) => {
                self.terms.insert(i, (basis, Vec::new()));
                i
            }
        };
        &mut self.terms[i].1
    }

    /// The time derivative, term by term:
    /// `d/dt [t^k e^(a t) cos(w t)] = k t^(k-1) e cos + a t^k e cos - w t^k e sin`, and
    /// `d/dt [t^k e^(a t) sin(w t)] = k t^(k-1) e sin + a t^k e sin + w t^k e cos`.
    pub fn derivative(&self) -> QuasiPolynomial {
        let mut out = QuasiPolynomial::default();
        for (b, cs) in &self.terms {
            let coeff = Expr::add(cs.iter().cloned());
            if coeff.is_zero() {
                continue;
            }
            let mut push = |basis: Basis, c: Expr| out.slot(basis).push(c);
            if b.k > 0 {
                push(
                    Basis {
                        k: b.k - 1,
                        ..b.clone()
                    },
                    Expr::mul([Expr::int(i64::from(b.k)), coeff.clone()]),
                );
            }
            if let Some(a) = &b.rate {
                push(b.clone(), Expr::mul([a.clone(), coeff.clone()]));
            }
            if let Some((kind, w)) = &b.trig {
                let (other, sign) = match kind {
                    Trig::Cos => (Trig::Sin, -1),
                    Trig::Sin => (Trig::Cos, 1),
                };
                push(
                    Basis {
                        trig: Some((other, w.clone())),
                        ..b.clone()
                    },
                    Expr::mul([Expr::int(sign), w.clone(), coeff]),
                );
            }
        }
        out
    }

    /// The value at `t = 0`: the coefficients of the basis functions without a power of `t`
    /// and without a sine (`exp(0) = cos(0) = 1`).
    pub fn at_zero(&self) -> Expr {
        Expr::add(
            self.terms
                .iter()
                .filter(|(b, _)| b.k == 0 && !matches!(b.trig, Some((Trig::Sin, _))))
                .flat_map(|(_, cs)| cs.iter().cloned())
                .collect::<Vec<_>>(),
        )
    }

    /// True if the coefficient of every basis function is identically zero. (`false` does
    /// not prove the sum nonzero: two basis functions written differently may be equal.)
    pub fn coefficients_vanish(&self) -> bool {
        self.terms
            .iter()
            .all(|(_, cs)| Expr::add(cs.iter().cloned()).is_identically_zero())
    }

    /// The sum as an expression (for tests).
    #[cfg(test)]
    pub fn to_expr(&self) -> Expr {
        let t = Expr::time();
        Expr::add(
            self.terms
                .iter()
                .map(|(b, cs)| {
                    let mut fs = vec![
                        Expr::add(cs.iter().cloned()),
                        Expr::powi(&t, i64::from(b.k)),
                    ];
                    if let Some(a) = &b.rate {
                        fs.push(Expr::func(Func::Exp, Expr::mul([a.clone(), t.clone()])));
                    }
                    if let Some((kind, w)) = &b.trig {
                        let arg = Expr::mul([w.clone(), t.clone()]);
                        fs.push(match kind {
                            Trig::Cos => Expr::cos(arg),
                            Trig::Sin => Expr::sin(arg),
                        });
                    }
                    Expr::mul(fs)
                })
                .collect::<Vec<_>>(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse::parse_expr;

    fn qp(s: &str) -> QuasiPolynomial {
        QuasiPolynomial::parse(&parse_expr(s).unwrap().expand()).unwrap()
    }

    #[test]
    fn derivative_agrees_with_diff() {
        let t = crate::solve::time();
        for s in [
            "3*cos(2*t) - a*sin(w*t)/b",
            "x0*cos(omega_n*t) + f0*t*sin(omega_n*t)/(2*omega_n)",
            "exp(-z*w*t)*(A*cos(wd*t) + B*sin(wd*t)) + t^3*exp(-2*t) + 7",
            "exp(-15*t - 5*t*sqrt(5))/3 - exp(-15*t + 5*t*sqrt(5))*sqrt(5) + sin(204*t/25)",
            "500*cos(t*sqrt(553)/5)/(400*pi^2 - 553) - 500*cos(4*pi*t)/(400*pi^2 - 553)",
        ] {
            let e = parse_expr(s).unwrap().expand();
            let d = qp(s).derivative().to_expr();
            let want = e.diff(&t).unwrap();
            assert!(
                Expr::sub(&d, &want).is_identically_zero(),
                "{s}: {d} vs {want}"
            );
        }
    }

    #[test]
    fn value_at_zero_agrees_with_substitution() {
        let at0 = [(crate::solve::time(), Expr::zero())].into_iter().collect();
        for s in [
            "3*cos(2*t) - a*sin(w*t)/b + c",
            "exp(-z*w*t)*(A*cos(wd*t) + B*sin(wd*t)) + t^3*exp(-2*t) + exp(3*t)",
        ] {
            let e = parse_expr(s).unwrap().expand();
            assert_eq!(qp(s).at_zero(), e.subs(&at0), "{s}");
        }
    }

    #[test]
    fn value_and_slope_at_zero_agree_with_substitution() {
        let t = crate::solve::time();
        let at0 = [(t.clone(), Expr::zero())].into_iter().collect();
        for s in [
            "3*cos(2*t) - a*sin(w*t)/b + c + t*sin(t) + t*cos(w*t)/2 + t^2",
            "A_1*sin(omega_n*t) + A_2*cos(omega_n*t) + f0*t*sin(omega_n*t)/(2*omega_n)",
            "exp(-z*w*t)*(A*cos(wd*t) + B*sin(wd*t)) + t^3*exp(-2*t) + exp(3*t)*t",
            "A*exp(-15*t - 5*t*sqrt(5)) + B*exp(-15*t + 5*t*sqrt(5)) + sin(204*t/25)",
        ] {
            let e = parse_expr(s).unwrap().expand();
            let (value, slope) = value_and_slope_at_zero(&e).unwrap();
            assert_eq!(value, e.subs(&at0), "{s}");
            assert_eq!(slope, e.diff(&t).unwrap().subs(&at0), "{s}");
        }
        assert!(value_and_slope_at_zero(&parse_expr("cos(t)^2").unwrap()).is_none());
    }

    #[test]
    fn other_dependence_on_t_is_refused() {
        for s in [
            "cos(t)^2",
            "cos(t)*sin(2*t)",
            "cos(t^2)",
            "exp(t + 1)",
            "exp(t + t^2)",
            "1/t",
            "t^(1/2)",
            "exp(t)*exp(t*a)",
        ] {
            let e = parse_expr(s).unwrap().expand();
            assert!(QuasiPolynomial::parse(&e).is_none(), "{s}");
        }
    }

    #[test]
    fn nonzero_coefficients_are_seen() {
        let mut q = qp("cos(w*t) + t");
        assert!(!q.coefficients_vanish());
        q.add_scaled(&qp("cos(w*t) + t"), &Expr::int(-1));
        assert!(q.coefficients_vanish());
    }
}

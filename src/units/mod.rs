//! Physical dimensions (mass, length, time) and dimension checking of expressions.
//!
//! A [`Dimension`] holds exact rational exponents of M, L and T; radians are dimensionless.
//! [`Unit::parse`] reads unit strings such as `N*m/rad`, `m/s^2`, `kN/mm` or `deg/s` into a
//! dimension, an exact factor to SI (a rational times a power of pi) and the SI unit;
//! [`parse_unit`] reads SI unit strings only, into their dimension. [`infer`] works out the
//! dimension of an [`Expr`] from the dimensions of its symbols, rejecting sums of unlike terms
//! and dimensioned arguments to `sin`, `cos`, `tan` and `exp`.
//!
//! [`infer`] tracks dimensions only: the model converts every value to SI first, so a scaled
//! unit (`g`, `mm`, `km`) never reaches it as anything but its dimension.

mod parse;

pub use parse::{parse_unit, suggest, Unit, UnitError, UnitName, KNOWN_UNITS};

use crate::expr::{rat_add, rat_mul, rat_sub, Expr, Func, Node, Rational, Symbol};
use num_bigint::BigInt;
use num_traits::{One, Signed, Zero};
use std::fmt;
use std::ops::{Div, Mul};

/// The dimension of a quantity: exponents of mass (M), length (L) and time (T).
///
/// Exponents are exact rationals, so `sqrt(k/m)` with `k` in N/m and `m` in kg is exactly T^-1.
/// It displays as a readable SI unit string (see the [`fmt::Display`] impl).
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct Dimension {
    m: Rational,
    l: Rational,
    t: Rational,
}

fn int(n: i64) -> Rational {
    Rational::from_integer(BigInt::from(n))
}

impl Dimension {
    /// M^m L^l T^t for integer exponents.
    pub fn new(m: i64, l: i64, t: i64) -> Dimension {
        Dimension::from_exponents(int(m), int(l), int(t))
    }

    /// M^m L^l T^t for rational exponents.
    pub fn from_exponents(m: Rational, l: Rational, t: Rational) -> Dimension {
        Dimension { m, l, t }
    }

    /// The dimension of a pure number (and of an angle in radians).
    pub fn dimensionless() -> Dimension {
        Dimension::new(0, 0, 0)
    }

    /// The exponent of mass.
    pub fn m(&self) -> &Rational {
        &self.m
    }

    /// The exponent of length.
    pub fn l(&self) -> &Rational {
        &self.l
    }

    /// The exponent of time.
    pub fn t(&self) -> &Rational {
        &self.t
    }

    /// True if every exponent is zero.
    pub fn is_dimensionless(&self) -> bool {
        self.m.is_zero() && self.l.is_zero() && self.t.is_zero()
    }

    /// This dimension raised to the power `q`: every exponent times `q`.
    pub fn pow(&self, q: &Rational) -> Dimension {
        Dimension::from_exponents(
            rat_mul(&self.m, q),
            rat_mul(&self.l, q),
            rat_mul(&self.t, q),
        )
    }

    /// This dimension raised to the integer power `n`.
    pub fn powi(&self, n: i64) -> Dimension {
        self.pow(&int(n))
    }

    /// The reciprocal dimension.
    pub fn recip(&self) -> Dimension {
        self.powi(-1)
    }
}

impl Mul<&Dimension> for &Dimension {
    type Output = Dimension;
    fn mul(self, rhs: &Dimension) -> Dimension {
        Dimension::from_exponents(
            rat_add(&self.m, &rhs.m),
            rat_add(&self.l, &rhs.l),
            rat_add(&self.t, &rhs.t),
        )
    }
}

impl Div<&Dimension> for &Dimension {
    type Output = Dimension;
    fn div(self, rhs: &Dimension) -> Dimension {
        Dimension::from_exponents(
            rat_sub(&self.m, &rhs.m),
            rat_sub(&self.l, &rhs.l),
            rat_sub(&self.t, &rhs.t),
        )
    }
}

impl Mul for Dimension {
    type Output = Dimension;
    fn mul(self, rhs: Dimension) -> Dimension {
        &self * &rhs
    }
}

impl Div for Dimension {
    type Output = Dimension;
    fn div(self, rhs: Dimension) -> Dimension {
        &self / &rhs
    }
}

/// `unit`, `unit^2` or `unit^(1/2)` for a positive exponent.
fn power(unit: &str, e: &Rational) -> String {
    if e.is_one() {
        unit.to_string()
    } else if e.is_integer() {
        format!("{unit}^{e}")
    } else {
        format!("{unit}^({e})")
    }
}

/// A readable SI unit string that [`parse_unit`] reads back to the same dimension.
///
/// M^1 L^a T^-2 is written with newtons as `N*m^(a-1)` (`N`, `N/m`, `N*m`); anything else as
/// `kg`, `m` and `s` with positive exponents in the numerator and negative ones in the
/// denominator (`m/s^2`, `kg*m^2`, `kg/(m*s)`, `1/s`). A dimensionless value is `1`.
impl fmt::Display for Dimension {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let factors = if self.m.is_one() && self.t == int(-2) {
            vec![("N", Rational::one()), ("m", &self.l - Rational::one())]
        } else {
            vec![
                ("kg", self.m.clone()),
                ("m", self.l.clone()),
                ("s", self.t.clone()),
            ]
        };
        let numer: Vec<String> = factors
            .iter()
            .filter(|(_, e)| e.is_positive())
            .map(|(u, e)| power(u, e))
            .collect();
        let denom: Vec<String> = factors
            .iter()
            .filter(|(_, e)| e.is_negative())
            .map(|(u, e)| power(u, &-e))
            .collect();
        let numer = if numer.is_empty() {
            "1".to_string()
        } else {
            numer.join("*")
        };
        match denom.len() {
            0 => write!(f, "{numer}"),
            1 => write!(f, "{numer}/{}", denom[0]),
            _ => write!(f, "{numer}/({})", denom.join("*")),
        }
    }
}

impl fmt::Debug for Dimension {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Dimension({self})")
    }
}

impl std::str::FromStr for Dimension {
    type Err = UnitError;
    fn from_str(s: &str) -> Result<Dimension, UnitError> {
        parse_unit(s)
    }
}

/// Why an expression has no consistent dimension. Expressions are shown in plain text.
#[derive(Clone, PartialEq, Eq, Debug, thiserror::Error)]
pub enum DimError {
    /// The symbol (shown with its primes) has no known dimension.
    #[error("unknown symbol `{0}`: its dimension is not known")]
    UnknownSymbol(String),
    /// Two terms of a sum have different dimensions.
    #[error(
        "terms of a sum must have the same dimension: `{first}` is {first_dim} but `{term}` is {term_dim}"
    )]
    Sum {
        /// The first term of the sum.
        first: String,
        /// Its dimension.
        first_dim: Box<Dimension>,
        /// The first term that disagrees with it.
        term: String,
        /// Its dimension.
        term_dim: Box<Dimension>,
    },
    /// A power with a non-numeric exponent whose base or exponent has a dimension.
    #[error(
        "`{power}`: a power with a non-numeric exponent needs a dimensionless base and exponent, \
         found base {base} and exponent {exponent}"
    )]
    Power {
        /// The whole power.
        power: String,
        /// The dimension of the base.
        base: Box<Dimension>,
        /// The dimension of the exponent.
        exponent: Box<Dimension>,
    },
    /// A function applied to an argument with a dimension.
    #[error("argument of {} must be dimensionless, found {found} (argument `{arg}`)", .func.name())]
    FuncArg {
        /// The function.
        func: Func,
        /// The argument.
        arg: String,
        /// The dimension of the argument.
        found: Box<Dimension>,
    },
}

/// True for `t` times plain numbers (and `pi`): `3*t`, `t/2`, `2*pi*t`, `t`.
fn is_plain_rate(term: &Expr) -> bool {
    let factors = term.factors();
    factors
        .iter()
        .filter(|f| f.as_sym().is_some_and(Symbol::is_time))
        .count()
        == 1
        && factors
            .iter()
            .all(|f| f.as_sym().is_some_and(Symbol::is_time) || !f.has_symbols())
}

/// The terms `c*t` with a plain number `c` in the arguments of `sin`, `cos`, `tan` and `exp`
/// in `e`, each once, in the order met: [`infer`] reads each as a rate of `c` rad/s (1/s)
/// times the time, and the derivation states that it did.
pub fn plain_rates(e: &Expr) -> Vec<Expr> {
    fn walk(e: &Expr, out: &mut Vec<Expr>) {
        match e.node() {
            Node::Func(_, arg) => {
                for t in arg.terms() {
                    if is_plain_rate(t) && !out.contains(t) {
                        out.push(t.clone());
                    }
                }
                walk(arg, out);
            }
            Node::Add(xs) | Node::Mul(xs) => xs.iter().for_each(|x| walk(x, out)),
            Node::Pow(b, x) => {
                walk(b, out);
                walk(x, out);
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(e, &mut out);
    out
}

/// The dimension of `e`, given the dimension of each symbol (`None` for an unknown symbol).
///
/// Numbers and π are dimensionless; the terms of a sum must share one dimension; a product
/// multiplies dimensions; a power with a numeric exponent scales the base's exponents, any other
/// power needs a dimensionless base and exponent; `sin`, `cos`, `tan` and `exp` need a
/// dimensionless argument and give a dimensionless result.
pub fn infer(
    e: &Expr,
    dim_of: &dyn Fn(&Symbol) -> Option<Dimension>,
) -> Result<Dimension, DimError> {
    match e.node() {
        Node::Num(_) | Node::Pi => Ok(Dimension::dimensionless()),
        Node::Sym(s) => dim_of(s).ok_or_else(|| DimError::UnknownSymbol(s.to_string())),
        Node::Add(terms) => {
            let mut dims = terms.iter().map(|t| infer(t, dim_of).map(|d| (t, d)));
            let Some(first) = dims.next() else {
                return Ok(Dimension::dimensionless());
            };
            let (first, first_dim) = first?;
            for next in dims {
                let (term, term_dim) = next?;
                if term_dim != first_dim {
                    return Err(DimError::Sum {
                        first: first.to_string(),
                        first_dim: Box::new(first_dim),
                        term: term.to_string(),
                        term_dim: Box::new(term_dim),
                    });
                }
            }
            Ok(first_dim)
        }
        Node::Mul(factors) => factors
            .iter()
            .try_fold(Dimension::dimensionless(), |acc, f| {
                Ok(acc * infer(f, dim_of)?)
            }),
        Node::Pow(base, exp) => {
            let base_dim = infer(base, dim_of)?;
            if let Some(q) = exp.as_num() {
                return Ok(base_dim.pow(q));
            }
            let exp_dim = infer(exp, dim_of)?;
            if base_dim.is_dimensionless() && exp_dim.is_dimensionless() {
                Ok(base_dim)
            } else {
                Err(DimError::Power {
                    power: e.to_string(),
                    base: Box::new(base_dim),
                    exponent: Box::new(exp_dim),
                })
            }
        }
        Node::Func(func, arg) => {
            // A plain number times `t` (`3*t`, `2*pi*t`) is read as a rate in rad/s (1/s)
            // times the time: dimensionless (see `plain_rates`).
            let found = if arg.terms().iter().any(is_plain_rate) {
                let mut found = Dimension::dimensionless();
                for term in arg.terms().iter().filter(|t| !is_plain_rate(t)) {
                    let d = infer(term, dim_of)?;
                    if !d.is_dimensionless() {
                        found = d;
                        break;
                    }
                }
                found
            } else {
                infer(arg, dim_of)?
            };
            if found.is_dimensionless() {
                Ok(found)
            } else {
                Err(DimError::FuncArg {
                    func: *func,
                    arg: arg.to_string(),
                    found: Box::new(found),
                })
            }
        }
    }
}

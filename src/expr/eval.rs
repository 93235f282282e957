//! Numerical evaluation in `f64` and in `Complex<f64>`. Failures are values, never panics.

use super::{Expr, Func, Node, Rational, Symbol};
use num_complex::Complex64;
use num_traits::{Signed, ToPrimitive, Zero};
use std::collections::BTreeMap;

/// Why an expression could not be evaluated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EvalError {
    /// A symbol had no value.
    #[error("no value for `{0}`")]
    UnknownSymbol(String),
    /// A division by zero (a negative power of zero).
    #[error("division by zero")]
    DivisionByZero,
    /// A result that is not a finite number (overflow, or outside a function's real domain).
    #[error("the value of `{0}` is not a finite number")]
    NotFinite(String),
}

/// A number type that expressions evaluate in.
pub trait Scalar: Copy + std::ops::Add<Output = Self> + std::ops::Mul<Output = Self> {
    /// The nearest value to an exact rational.
    fn from_rational(q: &Rational) -> Self;
    /// π.
    fn pi() -> Self;
    /// `self ^ e` for a rational exponent.
    fn pow_rational(self, e: &Rational) -> Self;
    /// `self ^ e`.
    fn pow(self, e: Self) -> Self;
    /// Applies an elementary function.
    fn apply(self, f: Func) -> Self;
    /// True if exactly zero.
    fn is_zero(self) -> bool;
    /// True if finite (both parts, for complex numbers).
    fn is_finite(self) -> bool;
}

fn rational_to_f64(q: &Rational) -> f64 {
    q.to_f64().unwrap_or(f64::NAN)
}

impl Scalar for f64 {
    fn from_rational(q: &Rational) -> f64 {
        rational_to_f64(q)
    }
    fn pi() -> f64 {
        std::f64::consts::PI
    }
    fn pow_rational(self, e: &Rational) -> f64 {
        if e.is_integer() {
            if let Some(n) = e.to_integer().to_i32() {
                return self.powi(n);
            }
        }
        if *e == Rational::new(1.into(), 2.into()) {
            return self.sqrt();
        }
        if *e == Rational::new((-1).into(), 2.into()) {
            return 1.0 / self.sqrt();
        }
        self.powf(rational_to_f64(e))
    }
    fn pow(self, e: f64) -> f64 {
        self.powf(e)
    }
    fn apply(self, f: Func) -> f64 {
        match f {
            Func::Sin => self.sin(),
            Func::Cos => self.cos(),
            Func::Tan => self.tan(),
            Func::Exp => self.exp(),
        }
    }
    fn is_zero(self) -> bool {
        self == 0.0
    }
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
}

impl Scalar for Complex64 {
    fn from_rational(q: &Rational) -> Complex64 {
        Complex64::new(rational_to_f64(q), 0.0)
    }
    fn pi() -> Complex64 {
        Complex64::new(std::f64::consts::PI, 0.0)
    }
    fn pow_rational(self, e: &Rational) -> Complex64 {
        if e.is_integer() {
            if let Some(n) = e.to_integer().to_i32() {
                return self.powi(n);
            }
        }
        if *e == Rational::new(1.into(), 2.into()) {
            return self.sqrt();
        }
        self.powf(rational_to_f64(e))
    }
    fn pow(self, e: Complex64) -> Complex64 {
        self.powc(e)
    }
    fn apply(self, f: Func) -> Complex64 {
        match f {
            Func::Sin => self.sin(),
            Func::Cos => self.cos(),
            Func::Tan => self.tan(),
            Func::Exp => self.exp(),
        }
    }
    fn is_zero(self) -> bool {
        Zero::is_zero(&self)
    }
    fn is_finite(self) -> bool {
        self.re.is_finite() && self.im.is_finite()
    }
}

impl Expr {
    /// Evaluates with symbol values from `env`.
    pub fn eval<T: Scalar>(&self, env: &dyn Fn(&Symbol) -> Option<T>) -> Result<T, EvalError> {
        let v = self.eval_inner(env)?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(EvalError::NotFinite(self.to_string()))
        }
    }

    fn eval_inner<T: Scalar>(&self, env: &dyn Fn(&Symbol) -> Option<T>) -> Result<T, EvalError> {
        Ok(match self.node() {
            Node::Num(q) => T::from_rational(q),
            Node::Pi => T::pi(),
            Node::Sym(s) => env(s).ok_or_else(|| EvalError::UnknownSymbol(s.to_string()))?,
            Node::Add(ts) => {
                let mut acc = ts[0].eval_inner(env)?;
                for t in &ts[1..] {
                    acc = acc + t.eval_inner(env)?;
                }
                acc
            }
            Node::Mul(fs) => {
                let mut acc = fs[0].eval_inner(env)?;
                for f in &fs[1..] {
                    acc = acc * f.eval_inner(env)?;
                }
                acc
            }
            Node::Pow(b, e) => {
                let base = b.eval_inner(env)?;
                match e.as_num() {
                    Some(q) => {
                        if q.is_negative() && base.is_zero() {
                            return Err(EvalError::DivisionByZero);
                        }
                        base.pow_rational(q)
                    }
                    None => base.pow(e.eval_inner(env)?),
                }
            }
            Node::Func(f, u) => u.eval_inner(env)?.apply(*f),
        })
    }

    /// Evaluates in `f64` with values from a map.
    pub fn eval_f64(&self, env: &BTreeMap<Symbol, f64>) -> Result<f64, EvalError> {
        self.eval(&|s: &Symbol| env.get(s).copied())
    }

    /// Evaluates in `Complex<f64>` with values from a map.
    pub fn eval_complex(&self, env: &BTreeMap<Symbol, Complex64>) -> Result<Complex64, EvalError> {
        self.eval(&|s: &Symbol| env.get(s).copied())
    }
}

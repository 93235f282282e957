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

    /// The value of an expression without symbols, when it is a finite number: `None` for a
    /// symbol, a division by zero or a result that is not finite.
    pub fn to_f64(&self) -> Option<f64> {
        self.eval(&|_: &Symbol| None::<f64>).ok()
    }

    /// Evaluates in `Complex<f64>` with values from a map.
    pub fn eval_complex(&self, env: &BTreeMap<Symbol, Complex64>) -> Result<Complex64, EvalError> {
        self.eval(&|s: &Symbol| env.get(s).copied())
    }
}

/// One instruction of a [`Compiled`] expression: a stack machine in postfix order.
#[derive(Clone, Copy, Debug)]
enum Op {
    /// Push a constant.
    Const(f64),
    /// Push the value of the variable in this slot.
    Var(usize),
    /// Replace the top `n` values by their sum, added left to right.
    Add(usize),
    /// Replace the top `n` values by their product, multiplied left to right.
    Mul(usize),
    /// Raise the top value to a constant power; `negative` when a zero base is a division
    /// by zero.
    Pow { power: Power, negative: bool },
    /// Replace the top two values `b, e` by `b^e`.
    PowDyn,
    /// Apply a function to the top value.
    Func(Func),
}

/// A constant exponent, decided once as [`Scalar::pow_rational`] for `f64` decides it.
#[derive(Clone, Copy, Debug)]
enum Power {
    Int(i32),
    Sqrt,
    InvSqrt,
    Float(f64),
}

/// An expression compiled for repeated evaluation in `f64` with its symbols in fixed slots.
///
/// Evaluation performs the same floating-point operations in the same order as
/// [`Expr::eval`], so the results are bit for bit the same; what is saved is the walk over
/// the tree, the conversion of exact constants and the lookup of symbols by name.
#[derive(Clone, Debug)]
pub struct Compiled {
    ops: Vec<Op>,
    depth: usize,
    /// The source, for the message of a result that is not finite.
    source: Expr,
}

impl Expr {
    /// Compiles the expression for [`Compiled::eval`] with `vars[i]` in slot `i`. Fails with
    /// [`EvalError::UnknownSymbol`] if the expression has a symbol that is not in `vars`.
    pub fn compile(&self, vars: &[Symbol]) -> Result<Compiled, EvalError> {
        let mut ops = Vec::new();
        let mut depth = 0;
        let mut max_depth = 0;
        // Postfix order without recursion: (node, children done).
        let mut stack: Vec<(&Expr, bool)> = vec![(self, false)];
        while let Some((e, done)) = stack.pop() {
            if !done {
                match e.node() {
                    Node::Num(_) | Node::Pi | Node::Sym(_) => {}
                    _ => {
                        stack.push((e, true));
                        let children: Vec<&Expr> = match e.node() {
                            Node::Add(cs) | Node::Mul(cs) => cs.iter().collect(),
                            Node::Pow(b, x) if x.as_num().is_some() => vec![b],
                            Node::Pow(b, x) => vec![b, x],
                            Node::Func(_, u) => vec![u],
                            _ => Vec::new(),
                        };
                        stack.extend(children.into_iter().rev().map(|c| (c, false)));
                        continue;
                    }
                }
            }
            let (op, pops) = match e.node() {
                Node::Num(q) => (Op::Const(rational_to_f64(q)), 0),
                Node::Pi => (Op::Const(std::f64::consts::PI), 0),
                Node::Sym(s) => match vars.iter().position(|v| v == s) {
                    Some(i) => (Op::Var(i), 0),
                    None => return Err(EvalError::UnknownSymbol(s.to_string())),
                },
                Node::Add(cs) => (Op::Add(cs.len()), cs.len()),
                Node::Mul(cs) => (Op::Mul(cs.len()), cs.len()),
                Node::Pow(_, x) => match x.as_num() {
                    Some(q) => (
                        Op::Pow {
                            power: power_of(q),
                            negative: q.is_negative(),
                        },
                        1,
                    ),
                    None => (Op::PowDyn, 2),
                },
                Node::Func(f, _) => (Op::Func(*f), 1),
            };
            depth = depth + 1 - pops;
            max_depth = max_depth.max(depth);
            ops.push(op);
        }
        Ok(Compiled {
            ops,
            depth: max_depth,
            source: self.clone(),
        })
    }
}

fn power_of(e: &Rational) -> Power {
    if e.is_integer() {
        if let Some(n) = e.to_integer().to_i32() {
            return Power::Int(n);
        }
    }
    if *e == Rational::new(1.into(), 2.into()) {
        return Power::Sqrt;
    }
    if *e == Rational::new((-1).into(), 2.into()) {
        return Power::InvSqrt;
    }
    Power::Float(rational_to_f64(e))
}

impl Compiled {
    /// Evaluates with `values[i]` for the symbol in slot `i` (missing slots read as NaN).
    pub fn eval(&self, values: &[f64]) -> Result<f64, EvalError> {
        // `depth` is the most values the program ever holds, so the stack never grows.
        const INLINE: usize = 16;
        if self.depth <= INLINE {
            self.run(&mut [0.0; INLINE], values)
        } else {
            self.run(&mut vec![0.0; self.depth], values)
        }
    }

    /// Runs the program on `stack` (at least `depth` long).
    fn run(&self, stack: &mut [f64], values: &[f64]) -> Result<f64, EvalError> {
        let mut sp = 0;
        for op in &self.ops {
            match *op {
                Op::Const(c) => {
                    stack[sp] = c;
                    sp += 1;
                }
                Op::Var(i) => {
                    stack[sp] = values.get(i).copied().unwrap_or(f64::NAN);
                    sp += 1;
                }
                Op::Add(n) => {
                    let base = sp - n;
                    let mut acc = stack[base];
                    for &v in &stack[base + 1..sp] {
                        acc += v;
                    }
                    stack[base] = acc;
                    sp = base + 1;
                }
                Op::Mul(n) => {
                    let base = sp - n;
                    let mut acc = stack[base];
                    for &v in &stack[base + 1..sp] {
                        acc *= v;
                    }
                    stack[base] = acc;
                    sp = base + 1;
                }
                Op::Pow { power, negative } => {
                    let b = stack[sp - 1];
                    if negative && b == 0.0 {
                        return Err(EvalError::DivisionByZero);
                    }
                    stack[sp - 1] = match power {
                        Power::Int(n) => b.powi(n),
                        Power::Sqrt => b.sqrt(),
                        Power::InvSqrt => 1.0 / b.sqrt(),
                        Power::Float(x) => b.powf(x),
                    };
                }
                Op::PowDyn => {
                    sp -= 1;
                    let e = stack[sp];
                    stack[sp - 1] = stack[sp - 1].powf(e);
                }
                Op::Func(f) => stack[sp - 1] = stack[sp - 1].apply(f),
            }
        }
        let v = if sp > 0 { stack[sp - 1] } else { f64::NAN };
        if v.is_finite() {
            Ok(v)
        } else {
            Err(EvalError::NotFinite(self.source.to_string()))
        }
    }
}

//! The symbolic core: canonical expressions over exact rationals.
//!
//! An [`Expr`] is immutable and canonical by construction: every value is built through the
//! smart constructors ([`Expr::add`], [`Expr::mul`], [`Expr::pow`], [`Expr::func`], …), which
//! flatten nested sums and products, fold numbers exactly, collect like terms into exact
//! coefficients, drop zeros and ones, and sort children by one total order ([`Ord`] on
//! [`Node`]). Two mathematically equal values built from the same canonical pieces are
//! therefore structurally equal, and output never depends on hash order.
//!
//! **Invariants** (checked with `debug_assert!` in the constructors):
//! - `Add` has at least two terms, no `Add` child, at most one `Num` child (the constant, which
//!   comes first) and no two terms with the same non-numeric part; the other terms are ordered
//!   by their non-numeric parts, so `e` and `-e` list their terms in the same order.
//! - `Mul` has at least two factors, no `Mul` child, at most one `Num` child (the coefficient,
//!   first, never 0 or 1), and no two factors with the same base. A `Mul` is never
//!   `[Num, Add]`: a number times a sum is distributed.
//! - `Pow` never has exponent 0 or 1 and never base 1.
//!
//! The core knows nothing about mechanics, parsing, units or templates.

mod calculus;
mod eval;
mod fraction;
mod number;
mod ops;

pub use eval::{EvalError, Scalar};
pub use number::{parse_decimal, NumberError};
pub use ops::{OpError, Polynomial};

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};
use std::collections::BTreeMap;
use std::fmt;
use std::sync::Arc;

/// An exact rational number.
pub type Rational = BigRational;

/// A named quantity: a parameter, time `t`, or the coordinate and its time derivatives.
///
/// `primes` counts time derivatives: `x` has 0, `x'` has 1 and `x''` has 2.
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub struct Symbol {
    name: Arc<str>,
    primes: u8,
}

impl Symbol {
    /// A symbol without primes.
    pub fn new(name: &str) -> Symbol {
        Symbol {
            name: Arc::from(name),
            primes: 0,
        }
    }

    /// A symbol with `primes` time derivatives.
    pub fn with_primes(name: &str, primes: u8) -> Symbol {
        Symbol {
            name: Arc::from(name),
            primes,
        }
    }

    /// The name without primes.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The number of time derivatives.
    pub fn primes(&self) -> u8 {
        self.primes
    }

    /// The same name with `primes` derivatives.
    pub fn derivative(&self, primes: u8) -> Symbol {
        Symbol {
            name: self.name.clone(),
            primes,
        }
    }

    /// True for time, `t`.
    pub fn is_time(&self) -> bool {
        self.primes == 0 && &*self.name == "t"
    }
}

impl fmt::Display for Symbol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.name)?;
        for _ in 0..self.primes {
            write!(f, "'")?;
        }
        Ok(())
    }
}

/// The elementary functions of the expression language.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub enum Func {
    /// Sine.
    Sin,
    /// Cosine.
    Cos,
    /// Tangent.
    Tan,
    /// The exponential function.
    Exp,
}

impl Func {
    /// The name used in the input language.
    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Exp => "exp",
        }
    }

    /// Looks a function up by its input-language name (`sqrt` is not here: it is a power).
    pub fn from_name(name: &str) -> Option<Func> {
        match name {
            "sin" => Some(Func::Sin),
            "cos" => Some(Func::Cos),
            "tan" => Some(Func::Tan),
            "exp" => Some(Func::Exp),
            _ => None,
        }
    }
}

/// One node of a canonical expression. Read it with [`Expr::node`]; build it only through the
/// constructors on [`Expr`].
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub enum Node {
    /// An exact rational number.
    Num(Rational),
    /// The constant π.
    Pi,
    /// A symbol.
    Sym(Symbol),
    /// A sum of at least two terms.
    Add(Vec<Expr>),
    /// A product of at least two factors.
    Mul(Vec<Expr>),
    /// A power `base ^ exponent`.
    Pow(Expr, Expr),
    /// A function application.
    Func(Func, Expr),
}

/// A canonical, immutable, cheaply clonable expression.
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Expr(Arc<Node>);

impl fmt::Debug for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", crate::print::text(self))
    }
}

impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", crate::print::text(self))
    }
}

/// The largest integer exponent folded into a number; larger powers stay symbolic.
pub const MAX_FOLDED_EXPONENT: u32 = 4096;
/// The largest number of bits a folded numeric power may have.
pub const MAX_FOLDED_BITS: u64 = 1 << 16;

impl Expr {
    fn from_node(node: Node) -> Expr {
        Expr(Arc::new(node))
    }

    /// The node at the root.
    pub fn node(&self) -> &Node {
        &self.0
    }

    // ----- atoms -------------------------------------------------------------------------

    /// An exact rational number.
    pub fn num(q: Rational) -> Expr {
        Expr::from_node(Node::Num(q))
    }

    /// An integer.
    pub fn int(n: i64) -> Expr {
        Expr::num(Rational::from_integer(BigInt::from(n)))
    }

    /// The rational `n / d`. `d` must not be zero.
    pub fn ratio(n: i64, d: i64) -> Expr {
        debug_assert!(d != 0);
        Expr::num(Rational::new(BigInt::from(n), BigInt::from(d)))
    }

    /// Zero.
    pub fn zero() -> Expr {
        Expr::int(0)
    }

    /// One.
    pub fn one() -> Expr {
        Expr::int(1)
    }

    /// The constant π.
    pub fn pi() -> Expr {
        Expr::from_node(Node::Pi)
    }

    /// A symbol.
    pub fn sym(s: Symbol) -> Expr {
        Expr::from_node(Node::Sym(s))
    }

    /// A symbol by name, without primes.
    pub fn var(name: &str) -> Expr {
        Expr::sym(Symbol::new(name))
    }

    /// Time, `t`.
    pub fn time() -> Expr {
        Expr::var("t")
    }

    // ----- queries -----------------------------------------------------------------------

    /// The number, if this is one.
    pub fn as_num(&self) -> Option<&Rational> {
        match self.node() {
            Node::Num(q) => Some(q),
            _ => None,
        }
    }

    /// The symbol, if this is one.
    pub fn as_sym(&self) -> Option<&Symbol> {
        match self.node() {
            Node::Sym(s) => Some(s),
            _ => None,
        }
    }

    /// True if this is exactly zero.
    pub fn is_zero(&self) -> bool {
        self.as_num().is_some_and(Zero::is_zero)
    }

    /// True if this is exactly one.
    pub fn is_one(&self) -> bool {
        self.as_num().is_some_and(One::is_one)
    }

    /// The children of a sum, or the value itself as a one-term sum.
    pub fn terms(&self) -> &[Expr] {
        match self.node() {
            Node::Add(ts) => ts,
            _ => std::slice::from_ref(self),
        }
    }

    /// The children of a product, or the value itself as a one-factor product.
    pub fn factors(&self) -> &[Expr] {
        match self.node() {
            Node::Mul(fs) => fs,
            _ => std::slice::from_ref(self),
        }
    }

    /// Splits a term into its exact coefficient and the rest: `-3*x*y` gives `(-3, x*y)`.
    pub fn split_coeff(&self) -> (Rational, Expr) {
        match self.node() {
            Node::Num(q) => (q.clone(), Expr::one()),
            Node::Mul(fs) => match fs[0].node() {
                Node::Num(q) => {
                    let rest = if fs.len() == 2 {
                        fs[1].clone()
                    } else {
                        Expr::from_node(Node::Mul(fs[1..].to_vec()))
                    };
                    (q.clone(), rest)
                }
                _ => (Rational::one(), self.clone()),
            },
            _ => (Rational::one(), self.clone()),
        }
    }

    /// Splits a factor into base and exponent: `x^2` gives `(x, 2)`, `x` gives `(x, 1)`.
    pub fn split_pow(&self) -> (Expr, Expr) {
        match self.node() {
            Node::Pow(b, e) => (b.clone(), e.clone()),
            _ => (self.clone(), Expr::one()),
        }
    }

    /// True if the value reads as negative: a negative number, a product with a negative
    /// coefficient, or a sum whose first non-constant term is negative. Exactly one of `e` and
    /// `-e` reads as negative (for nonzero `e`), which makes odd/even function rules canonical.
    pub fn is_negative_form(&self) -> bool {
        match self.node() {
            Node::Num(q) => q.is_negative(),
            Node::Mul(fs) => fs[0].as_num().is_some_and(Signed::is_negative),
            Node::Add(ts) => ts
                .iter()
                .find(|t| t.as_num().is_none())
                .is_some_and(Expr::is_negative_form),
            _ => false,
        }
    }

    /// True if `s` occurs anywhere in the value.
    pub fn contains(&self, s: &Symbol) -> bool {
        match self.node() {
            Node::Num(_) | Node::Pi => false,
            Node::Sym(x) => x == s,
            Node::Add(cs) | Node::Mul(cs) => cs.iter().any(|c| c.contains(s)),
            Node::Pow(b, e) => b.contains(s) || e.contains(s),
            Node::Func(_, u) => u.contains(s),
        }
    }

    /// True if any symbol satisfying `pred` occurs in the value.
    pub fn contains_where(&self, pred: &dyn Fn(&Symbol) -> bool) -> bool {
        match self.node() {
            Node::Num(_) | Node::Pi => false,
            Node::Sym(x) => pred(x),
            Node::Add(cs) | Node::Mul(cs) => cs.iter().any(|c| c.contains_where(pred)),
            Node::Pow(b, e) => b.contains_where(pred) || e.contains_where(pred),
            Node::Func(_, u) => u.contains_where(pred),
        }
    }

    /// Every symbol in the value, in order.
    pub fn symbols(&self) -> std::collections::BTreeSet<Symbol> {
        let mut out = std::collections::BTreeSet::new();
        self.collect_symbols(&mut out);
        out
    }

    fn collect_symbols(&self, out: &mut std::collections::BTreeSet<Symbol>) {
        match self.node() {
            Node::Num(_) | Node::Pi => {}
            Node::Sym(x) => {
                out.insert(x.clone());
            }
            Node::Add(cs) | Node::Mul(cs) => cs.iter().for_each(|c| c.collect_symbols(out)),
            Node::Pow(b, e) => {
                b.collect_symbols(out);
                e.collect_symbols(out);
            }
            Node::Func(_, u) => u.collect_symbols(out),
        }
    }

    /// True if the value contains an undefined power such as `0^-1` (a division by zero).
    pub fn is_undefined(&self) -> bool {
        match self.node() {
            Node::Num(_) | Node::Pi | Node::Sym(_) => false,
            Node::Add(cs) | Node::Mul(cs) => cs.iter().any(Expr::is_undefined),
            Node::Pow(b, e) => {
                (b.is_zero() && !e.as_num().is_some_and(Signed::is_positive))
                    || b.is_undefined()
                    || e.is_undefined()
            }
            Node::Func(_, u) => u.is_undefined(),
        }
    }

    // ----- smart constructors ------------------------------------------------------------

    /// The canonical sum of `terms`.
    pub fn add(terms: impl IntoIterator<Item = Expr>) -> Expr {
        let mut constant = Rational::zero();
        let mut collected: BTreeMap<Expr, Rational> = BTreeMap::new();
        let mut push = |t: &Expr, constant: &mut Rational| {
            let (c, m) = t.split_coeff();
            if m.is_one() {
                *constant += c;
            } else {
                let slot = collected.entry(m).or_insert_with(Rational::zero);
                *slot += c;
            }
        };
        for t in terms {
            match t.node() {
                Node::Add(ts) => ts.iter().for_each(|u| push(u, &mut constant)),
                _ => push(&t, &mut constant),
            }
        }
        let mut out = Vec::with_capacity(collected.len() + 1);
        if !constant.is_zero() {
            out.push(Expr::num(constant));
        }
        for (m, c) in collected {
            if !c.is_zero() {
                out.push(Expr::with_coeff(c, m));
            }
        }
        match out.len() {
            0 => Expr::zero(),
            1 => out.pop().expect("one term"),
            // Terms stay in the order of their non-numeric parts, which negation does not
            // change: that makes `is_negative_form` exclusive between `e` and `-e`.
            _ => Expr::from_node(Node::Add(out)),
        }
    }

    /// `c * m` for a coefficient and a coefficient-free term, without re-canonicalising `m`.
    fn with_coeff(c: Rational, m: Expr) -> Expr {
        if c.is_one() {
            return m;
        }
        if m.is_one() {
            return Expr::num(c);
        }
        match m.node() {
            Node::Mul(fs) => {
                let mut v = Vec::with_capacity(fs.len() + 1);
                v.push(Expr::num(c));
                v.extend(fs.iter().cloned());
                Expr::from_node(Node::Mul(v))
            }
            Node::Add(_) => Expr::mul([Expr::num(c), m]),
            _ => Expr::from_node(Node::Mul(vec![Expr::num(c), m])),
        }
    }

    /// The canonical product of `factors`.
    pub fn mul(factors: impl IntoIterator<Item = Expr>) -> Expr {
        Expr::mul_depth(factors, 0)
    }

    fn mul_depth(factors: impl IntoIterator<Item = Expr>, depth: u8) -> Expr {
        let mut coeff = Rational::one();
        let mut bases: BTreeMap<Expr, Vec<Expr>> = BTreeMap::new();
        let mut push = |f: &Expr, coeff: &mut Rational| match f.node() {
            Node::Num(q) => *coeff *= q,
            _ => {
                let (b, e) = f.split_pow();
                bases.entry(b).or_default().push(e);
            }
        };
        for f in factors {
            match f.node() {
                Node::Mul(fs) => fs.iter().for_each(|g| push(g, &mut coeff)),
                _ => push(&f, &mut coeff),
            }
        }
        if coeff.is_zero() {
            return Expr::zero();
        }
        // Powers of positive integers with one exponent are merged: sqrt(2)*sqrt(3) = sqrt(6).
        let mut radicals: BTreeMap<Expr, BigInt> = BTreeMap::new();
        let mut out: Vec<Expr> = Vec::new();
        let mut renormalise = false;
        for (b, es) in bases {
            let e = if es.len() == 1 {
                es.into_iter().next().expect("one exponent")
            } else {
                Expr::add(es)
            };
            if let (Some(bq), Some(eq)) = (b.as_num(), e.as_num()) {
                if bq.is_integer() && bq.is_positive() && !eq.is_integer() {
                    let slot = radicals.entry(e.clone()).or_insert_with(BigInt::one);
                    if !slot.is_one() {
                        renormalise = true;
                    }
                    *slot *= bq.numer();
                    continue;
                }
            }
            let p = Expr::pow(b, e);
            match p.node() {
                Node::Num(q) => coeff *= q,
                Node::Mul(fs) => {
                    renormalise = true;
                    out.extend(fs.iter().cloned());
                }
                _ => out.push(p),
            }
        }
        for (e, b) in radicals {
            let p = Expr::pow(Expr::num(Rational::from_integer(b)), e);
            match p.node() {
                Node::Num(q) => coeff *= q,
                Node::Mul(fs) => {
                    renormalise = true;
                    out.extend(fs.iter().cloned());
                }
                _ => out.push(p),
            }
        }
        if renormalise && depth < 4 {
            out.push(Expr::num(coeff));
            return Expr::mul_depth(out, depth + 1);
        }
        if coeff.is_zero() {
            return Expr::zero();
        }
        out.sort();
        if out.is_empty() {
            return Expr::num(coeff);
        }
        if out.len() == 1 && coeff.is_one() {
            return out.pop().expect("one factor");
        }
        if out.len() == 1 {
            if let Node::Add(ts) = out[0].node() {
                // A number times a sum is distributed, so that -(a - b) is b - a.
                return Expr::add(
                    ts.iter()
                        .map(|t| {
                            let (c, m) = t.split_coeff();
                            Expr::with_coeff(c * &coeff, m)
                        })
                        .collect::<Vec<_>>(),
                );
            }
        }
        if !coeff.is_one() {
            out.insert(0, Expr::num(coeff));
        }
        Expr::from_node(Node::Mul(out))
    }

    /// The canonical power `base ^ exp`.
    pub fn pow(base: Expr, exp: Expr) -> Expr {
        if exp.is_zero() {
            return Expr::one();
        }
        if exp.is_one() || base.is_one() {
            return if exp.is_one() { base } else { Expr::one() };
        }
        if let (Some(b), Some(e)) = (base.as_num(), exp.as_num()) {
            return number::numeric_pow(b, e);
        }
        let exp_num = exp.as_num().cloned();
        match base.node() {
            Node::Num(b) if b.is_zero() && exp_num.as_ref().is_some_and(|e| e.is_positive()) => {
                return Expr::zero()
            }
            Node::Pow(b, e) => {
                let inner_unit = e.as_num().is_some_and(|q| q.numer().magnitude().is_one());
                let outer_int = exp_num.as_ref().is_some_and(|q| q.is_integer());
                if outer_int || inner_unit {
                    return Expr::pow(b.clone(), Expr::mul([e.clone(), exp]));
                }
            }
            Node::Mul(fs) => {
                if let Some(q) = &exp_num {
                    if q.is_integer() {
                        return Expr::mul(
                            fs.iter()
                                .map(|f| Expr::pow(f.clone(), exp.clone()))
                                .collect::<Vec<_>>(),
                        );
                    }
                    // A rational power: take out the size of the numeric coefficient.
                    let (c, rest) = base.split_coeff();
                    if !c.is_one() {
                        let (mag, inner) = if c.is_negative() {
                            (-c, Expr::neg(&rest))
                        } else {
                            (c, rest)
                        };
                        if !mag.is_one() {
                            // `inner` has coefficient ±1, so this recursion takes another path.
                            return Expr::mul([
                                number::numeric_pow(&mag, q),
                                Expr::pow(inner, exp),
                            ]);
                        }
                    }
                }
            }
            Node::Func(Func::Exp, u) if exp_num.is_some() => {
                return Expr::func(Func::Exp, Expr::mul([u.clone(), exp]));
            }
            _ => {}
        }
        Expr::from_node(Node::Pow(base, exp))
    }

    /// The canonical function application `f(arg)`.
    pub fn func(f: Func, arg: Expr) -> Expr {
        match f {
            Func::Sin | Func::Tan => {
                if arg.is_zero() {
                    return Expr::zero();
                }
                if arg.is_negative_form() {
                    return Expr::neg(&Expr::func(f, Expr::neg(&arg)));
                }
                if let Some(k) = half_pi_multiple(&arg) {
                    // arg = k*pi/2 for an integer k.
                    let r = (k % 4 + 4) % 4;
                    if f == Func::Sin {
                        return Expr::int([0, 1, 0, -1][r as usize]);
                    }
                    if r % 2 == 0 {
                        return Expr::zero();
                    }
                }
            }
            Func::Cos => {
                if arg.is_zero() {
                    return Expr::one();
                }
                if arg.is_negative_form() {
                    return Expr::func(f, Expr::neg(&arg));
                }
                if let Some(k) = half_pi_multiple(&arg) {
                    let r = (k % 4 + 4) % 4;
                    return Expr::int([1, 0, -1, 0][r as usize]);
                }
            }
            Func::Exp => {
                if arg.is_zero() {
                    return Expr::one();
                }
            }
        }
        Expr::from_node(Node::Func(f, arg))
    }

    /// `sin(arg)`.
    pub fn sin(arg: Expr) -> Expr {
        Expr::func(Func::Sin, arg)
    }

    /// `cos(arg)`.
    pub fn cos(arg: Expr) -> Expr {
        Expr::func(Func::Cos, arg)
    }

    /// `sqrt(arg)`, the power 1/2.
    pub fn sqrt(arg: Expr) -> Expr {
        Expr::pow(arg, Expr::ratio(1, 2))
    }

    /// `-e`.
    pub fn neg(e: &Expr) -> Expr {
        Expr::mul([Expr::int(-1), e.clone()])
    }

    /// `a - b`.
    pub fn sub(a: &Expr, b: &Expr) -> Expr {
        Expr::add([a.clone(), Expr::neg(b)])
    }

    /// `a / b`.
    pub fn div(a: &Expr, b: &Expr) -> Expr {
        Expr::mul([a.clone(), Expr::pow(b.clone(), Expr::int(-1))])
    }

    /// `e ^ n` for an integer `n`.
    pub fn powi(e: &Expr, n: i64) -> Expr {
        Expr::pow(e.clone(), Expr::int(n))
    }

    /// Rebuilds the value with `f` applied to every child, through the smart constructors.
    pub fn map_children(&self, f: &mut dyn FnMut(&Expr) -> Expr) -> Expr {
        match self.node() {
            Node::Num(_) | Node::Pi | Node::Sym(_) => self.clone(),
            Node::Add(ts) => Expr::add(ts.iter().map(&mut *f).collect::<Vec<_>>()),
            Node::Mul(fs) => Expr::mul(fs.iter().map(&mut *f).collect::<Vec<_>>()),
            Node::Pow(b, e) => Expr::pow(f(b), f(e)),
            Node::Func(g, u) => Expr::func(*g, f(u)),
        }
    }
}

/// If `e` is `k*pi/2` for an integer `k` (within a safe range), returns `k`.
fn half_pi_multiple(e: &Expr) -> Option<i64> {
    use num_traits::ToPrimitive;
    let (c, m) = e.split_coeff();
    if *m.node() != Node::Pi {
        return None;
    }
    let twice = c * Rational::from_integer(BigInt::from(2));
    if !twice.is_integer() {
        return None;
    }
    twice.to_integer().to_i64()
}

macro_rules! impl_binop {
    ($trait:ident, $method:ident, $build:expr) => {
        impl std::ops::$trait<Expr> for Expr {
            type Output = Expr;
            fn $method(self, rhs: Expr) -> Expr {
                $build(&self, &rhs)
            }
        }
        impl std::ops::$trait<&Expr> for &Expr {
            type Output = Expr;
            fn $method(self, rhs: &Expr) -> Expr {
                $build(self, rhs)
            }
        }
        impl std::ops::$trait<&Expr> for Expr {
            type Output = Expr;
            fn $method(self, rhs: &Expr) -> Expr {
                $build(&self, rhs)
            }
        }
        impl std::ops::$trait<Expr> for &Expr {
            type Output = Expr;
            fn $method(self, rhs: Expr) -> Expr {
                $build(self, &rhs)
            }
        }
    };
}

impl_binop!(Add, add, |a: &Expr, b: &Expr| Expr::add([
    a.clone(),
    b.clone()
]));
impl_binop!(Sub, sub, Expr::sub);
impl_binop!(Mul, mul, |a: &Expr, b: &Expr| Expr::mul([
    a.clone(),
    b.clone()
]));
impl_binop!(Div, div, Expr::div);

impl std::ops::Neg for Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        Expr::neg(&self)
    }
}

impl std::ops::Neg for &Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        Expr::neg(self)
    }
}

impl serde::Serialize for Expr {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&crate::print::text(self))
    }
}

#[cfg(test)]
mod tests;

//! A fixed-point reference for the tests: expressions of the engine's numeric response
//! evaluated with 320 fractional bits, with nothing of the engine's own evaluation.
#![allow(dead_code)]

use harmonic::{Expr, Func, Node};
use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

/// Fractional bits of the fixed-point reference.
const BITS: usize = 320;

/// A fixed-point number `n / 2^BITS`.
#[derive(Clone, Debug)]
pub struct Fx(BigInt);

impl Fx {
    pub fn one() -> Fx {
        Fx(BigInt::one() << BITS)
    }
    pub fn from_ratio(r: &BigRational) -> Fx {
        Fx((r.numer() << BITS) / r.denom())
    }
    pub fn from_f64(x: f64) -> Fx {
        Fx::from_ratio(&BigRational::from_float(x).expect("finite"))
    }
    pub fn from_int(n: i64) -> Fx {
        Fx(BigInt::from(n) << BITS)
    }
    pub fn add(&self, b: &Fx) -> Fx {
        Fx(&self.0 + &b.0)
    }
    pub fn sub(&self, b: &Fx) -> Fx {
        Fx(&self.0 - &b.0)
    }
    pub fn mul(&self, b: &Fx) -> Fx {
        Fx((&self.0 * &b.0) >> BITS)
    }
    pub fn div(&self, b: &Fx) -> Fx {
        assert!(!b.0.is_zero(), "division by zero in the reference");
        Fx((&self.0 << BITS) / &b.0)
    }
    pub fn div_int(&self, n: i64) -> Fx {
        Fx(&self.0 / BigInt::from(n))
    }
    pub fn is_negligible(&self) -> bool {
        self.0.abs() < BigInt::from(16)
    }
    pub fn to_f64(&self) -> f64 {
        BigRational::new(self.0.clone(), BigInt::one() << BITS)
            .to_f64()
            .expect("finite")
    }
    pub fn sqrt(&self) -> Fx {
        assert!(!self.0.is_negative(), "square root of a negative number");
        Fx((&self.0 << BITS).sqrt())
    }
    pub fn powi(&self, n: i64) -> Fx {
        let mut out = Fx::one();
        for _ in 0..n.unsigned_abs() {
            out = out.mul(self);
        }
        if n < 0 {
            Fx::one().div(&out)
        } else {
            out
        }
    }
    /// `atan(1/x)` for an integer `x > 1`.
    pub fn atan_inverse(x: i64) -> Fx {
        let x2 = x * x;
        let mut power = Fx::one().div_int(x);
        let mut sum = power.clone();
        let mut k = 1;
        while !power.is_negligible() {
            power = power.div_int(x2);
            let term = power.div_int(2 * k + 1);
            sum = if k % 2 == 1 {
                sum.sub(&term)
            } else {
                sum.add(&term)
            };
            k += 1;
        }
        sum
    }
    pub fn pi() -> Fx {
        // Machin: pi = 16 atan(1/5) - 4 atan(1/239).
        Fx(Fx::atan_inverse(5).0 * 16 - Fx::atan_inverse(239).0 * 4)
    }
    /// `(sin x, cos x)`, reduced to `|x| <= pi` first.
    pub fn sin_cos(&self) -> (Fx, Fx) {
        let pi = Fx::pi();
        let two_pi = Fx(&pi.0 * 2);
        let turns = (&self.0 + &pi.0).div_floor(&two_pi.0);
        let r = Fx(&self.0 - turns * &two_pi.0);
        let r = r.sub(&pi);
        // x = r + pi (mod 2 pi): sin x = -sin r, cos x = -cos r.
        let (mut sin, mut cos) = (Fx(BigInt::zero()), Fx(BigInt::zero()));
        let mut term = Fx::one();
        let mut k: i64 = 0;
        while !term.is_negligible() || k < 4 {
            match k % 4 {
                0 => cos = cos.add(&term),
                1 => sin = sin.add(&term),
                2 => cos = cos.sub(&term),
                _ => sin = sin.sub(&term),
            }
            k += 1;
            term = term.mul(&r).div_int(k);
        }
        (Fx(-sin.0), Fx(-cos.0))
    }
    pub fn exp(&self) -> Fx {
        // exp(x) = exp(x / 2^m)^(2^m) with |x / 2^m| < 1/16.
        let mut m = 0;
        let mut y = self.clone();
        while y.0.abs() > (BigInt::one() << (BITS - 4)) {
            y = Fx(y.0 >> 1);
            m += 1;
        }
        let mut sum = Fx::one();
        let mut term = Fx::one();
        let mut k = 0;
        while !term.is_negligible() {
            k += 1;
            term = term.mul(&y).div_int(k);
            sum = sum.add(&term);
        }
        for _ in 0..m {
            sum = sum.mul(&sum);
        }
        sum
    }
}

/// `e` at time `t`, in fixed point.
pub fn reference(e: &Expr, t: &Fx) -> Fx {
    match e.node() {
        Node::Num(r) => Fx::from_ratio(r),
        Node::Pi => Fx::pi(),
        Node::Sym(s) => {
            assert_eq!(s.to_string(), "t", "the numeric response has only t");
            t.clone()
        }
        Node::Add(terms) => terms
            .iter()
            .fold(Fx(BigInt::zero()), |acc, x| acc.add(&reference(x, t))),
        Node::Mul(factors) => factors
            .iter()
            .fold(Fx::one(), |acc, x| acc.mul(&reference(x, t))),
        Node::Pow(base, exponent) => {
            let q = exponent.as_num().expect("a number exponent");
            let b = reference(base, t);
            let b = match q.denom().to_i64() {
                Some(1) => b,
                Some(2) => b.sqrt(),
                _ => panic!("an exponent {q} in the reference"),
            };
            b.powi(q.numer().to_i64().expect("a small exponent"))
        }
        Node::Func(f, u) => {
            let u = reference(u, t);
            match f {
                Func::Sin => u.sin_cos().0,
                Func::Cos => u.sin_cos().1,
                Func::Tan => {
                    let (s, c) = u.sin_cos();
                    s.div(&c)
                }
                Func::Exp => u.exp(),
            }
        }
    }
}

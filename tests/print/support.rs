//! Test support: a deterministic expression generator, the values of its symbols and a bound
//! on the size of intermediate values for numeric tolerances.

use harmonic::{Expr, Func, Node, Symbol};
use num_traits::ToPrimitive;

/// A 64-bit linear congruential generator (Knuth's MMIX constants): deterministic everywhere.
pub struct Lcg(u64);

impl Lcg {
    pub fn new(seed: u64) -> Lcg {
        Lcg(seed)
    }

    pub fn below(&mut self, n: u64) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 33) % n
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len() as u64) as usize]
    }
}

/// The symbols the generator uses, with the value each takes in numeric checks. Reserved
/// Rust words and primes are in the list on purpose.
pub const VARS: &[(&str, u8, f64)] = &[
    ("x", 0, 0.7),
    ("y", 0, 1.3),
    ("z", 0, -0.45),
    ("omega_n", 0, 2.1),
    ("F0", 0, 0.9),
    ("x", 1, 0.35),
    ("x", 2, -1.2),
    ("self", 0, 1.7),
    ("type", 0, 0.55),
    ("theta", 0, 0.25),
    ("t", 0, 1.1),
];

/// The value of a generator symbol.
pub fn value(s: &Symbol) -> f64 {
    VARS.iter()
        .find(|(n, p, _)| *n == s.name() && *p == s.primes())
        .map_or(f64::NAN, |(_, _, v)| *v)
}

fn leaf(rng: &mut Lcg) -> Expr {
    match rng.below(20) {
        0..=9 => {
            let (name, primes, _) = *rng.pick(VARS);
            Expr::sym(Symbol::with_primes(name, primes))
        }
        10..=13 => Expr::int(rng.below(10) as i64 - 4),
        14..=16 => Expr::ratio(rng.below(9) as i64 - 4, rng.below(6) as i64 + 2),
        17 => Expr::pi(),
        _ => Expr::sqrt(Expr::int(rng.below(12) as i64 + 2)),
    }
}

/// A random expression of at most `depth` levels, built through the smart constructors.
pub fn expr(rng: &mut Lcg, depth: u32) -> Expr {
    if depth == 0 || rng.below(10) < 2 {
        return leaf(rng);
    }
    let sub = |rng: &mut Lcg| expr(rng, depth - 1);
    match rng.below(16) {
        0 | 1 => sub(rng) + sub(rng),
        2 => sub(rng) - sub(rng),
        3 | 4 => sub(rng) * sub(rng),
        5 | 6 => sub(rng) / sub(rng),
        7 => Expr::powi(&sub(rng), *rng.pick(&[-3, -2, -1, 2, 3])),
        8 => Expr::sqrt(sub(rng)),
        9 => {
            let (n, d) = *rng.pick(&[(1, 3), (3, 2), (-1, 2), (2, 3), (-3, 2)]);
            Expr::pow(sub(rng), Expr::ratio(n, d))
        }
        10 => Expr::sin(sub(rng)),
        11 => Expr::cos(sub(rng)),
        12 => Expr::func(Func::Exp, leaf(rng) * leaf(rng)),
        13 => -sub(rng),
        14 => Expr::func(Func::Tan, sub(rng)),
        _ => Expr::ratio(rng.below(19) as i64 - 9, rng.below(7) as i64 + 1) * sub(rng),
    }
}

/// `count` well-defined generated expressions (no division by zero).
pub fn exprs(seed: u64, count: usize, depth: u32) -> Vec<Expr> {
    let mut rng = Lcg::new(seed);
    let mut out = Vec::with_capacity(count);
    while out.len() < count {
        let e = expr(&mut rng, depth);
        if !e.is_undefined() {
            out.push(e);
        }
    }
    out
}

/// A bound on the size of the values met while evaluating `e` in f64 (every term and factor
/// taken with its magnitude), used to scale the tolerance of numeric comparisons.
pub fn magnitude(e: &Expr, env: &dyn Fn(&Symbol) -> f64) -> f64 {
    match e.node() {
        Node::Num(q) => q.to_f64().unwrap_or(f64::NAN).abs(),
        Node::Pi => std::f64::consts::PI,
        Node::Sym(s) => env(s).abs(),
        Node::Add(ts) => ts.iter().map(|t| magnitude(t, env)).sum(),
        Node::Mul(fs) => fs.iter().map(|f| magnitude(f, env)).product(),
        Node::Pow(b, x) => {
            let b = magnitude(b, env);
            match x.as_num().and_then(|q| q.to_f64()) {
                Some(q) => b.powf(q),
                None => b.powf(magnitude(x, env)),
            }
        }
        Node::Func(Func::Exp, u) => magnitude(u, env).exp(),
        Node::Func(..) => 1.0,
    }
}

/// The values of the generator symbols, for `Expr::eval_f64`.
pub fn env() -> std::collections::BTreeMap<Symbol, f64> {
    VARS.iter()
        .map(|(n, p, v)| (Symbol::with_primes(n, *p), *v))
        .collect()
}

/// The value rebuilt bottom-up through the smart constructors. A canonical value is a fixed
/// point; one that is not cannot be expected to survive any round trip.
pub fn rebuild(e: &Expr) -> Expr {
    e.map_children(&mut |c: &Expr| rebuild(c))
}

/// True if a negative number is raised to a fractional power somewhere: the input language
/// refuses to write such a value (it is not real).
pub fn has_negative_radical(e: &Expr) -> bool {
    match e.node() {
        Node::Num(_) | Node::Pi | Node::Sym(_) => false,
        Node::Add(cs) | Node::Mul(cs) => cs.iter().any(has_negative_radical),
        Node::Pow(b, x) => {
            let negative_base = b.as_num().is_some_and(|q| q < &num_traits::Zero::zero());
            let fractional = x.as_num().is_some_and(|q| !q.is_integer());
            (negative_base && fractional) || has_negative_radical(b) || has_negative_radical(x)
        }
        Node::Func(_, u) => has_negative_radical(u),
    }
}

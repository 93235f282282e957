//! Display forms: rewrites that keep the value of an expression and make a shown result read
//! as a textbook writes it. They are applied where a derivation records what it shows, never
//! inside the algebra.
//!
//! The rules (each keeps the value wherever the input is defined; `tests/expr_props.rs`
//! checks each on random expressions):
//! - `one-fraction` ([`Expr::over_one_denominator`]): a sum of fractions, or fractions nested
//!   in a denominator, is brought over one denominator, keeping sums that have no denominator
//!   as they are written (a power of a sum is not multiplied out).
//! - `factor` ([`Expr::factor_shorter`]): a polynomial is written as its content (the gcd of
//!   its coefficients and the common power of each atom) times the rest, and the rest as the
//!   square of a polynomial when it is one, when that is shorter than the polynomial as
//!   written and expanded.
//! - `collect` ([`Expr::collect_by`]): the terms of a polynomial are grouped by their powers
//!   of the given symbols, each group's cofactor factored as above.
//! - `radical-squares` ([`Expr::pull_radical_squares`]): the perfect `q`-th powers of the
//!   content of a radical `u^(p/q)` are taken out, a symbol's only when the caller says it
//!   is positive: `sqrt(omega_n^2 zeta^2 - omega_n^2) = omega_n sqrt(zeta^2 - 1)`.
//! - `combine-radicals` ([`Expr::combine_radicals`]): the radicals of one exponent in a
//!   product become one, when all their bases but one are positive:
//!   `sqrt(3) sqrt(E I/(l^3 m)) = sqrt(3 E I/(l^3 m))`. Its result is **not canonical** (the
//!   constructors would split the number out again): it is for printing only, and any
//!   constructor applied to it gives the canonical form back.

use super::{Expr, Node, Rational, Symbol};
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::collections::BTreeMap;

/// Which symbols the caller knows to be positive reals.
pub type Positive<'a> = &'a dyn Fn(&Symbol) -> bool;

/// The largest integer exponent of a sum that the rules raise a numerator or denominator to.
const MAX_POWER: i64 = 64;

/// The most terms a polynomial may have for the perfect-square test.
const MAX_SQUARE_TERMS: usize = 64;

/// A size of an expression for choosing between equal forms: the number of its nodes, a
/// number counting one more for every ten bits of its numerator and denominator (about three
/// digits).
pub fn display_size(e: &Expr) -> usize {
    match e.node() {
        Node::Num(q) => 1 + ((q.numer().bits() + q.denom().bits()) / 10) as usize,
        Node::Pi | Node::Sym(_) => 1,
        Node::Add(cs) | Node::Mul(cs) => 1 + cs.iter().map(display_size).sum::<usize>(),
        Node::Pow(b, x) => 1 + display_size(b) + display_size(x),
        Node::Func(_, u) => 1 + display_size(u),
    }
}

/// The first of `candidates` with the least [`display_size`] (ties keep the earlier one).
fn shortest(candidates: Vec<Expr>) -> Expr {
    let mut best: Option<(usize, Expr)> = None;
    for c in candidates {
        let n = display_size(&c);
        if best.as_ref().is_none_or(|(m, _)| n < *m) {
            best = Some((n, c));
        }
    }
    best.map(|(_, e)| e).unwrap_or_else(Expr::zero)
}

// ---------------------------------------------------------------------------------------
// one-fraction

/// A denominator: a positive integer times powers of bases (positive integer exponents).
#[derive(Clone, Debug)]
struct Den {
    k: BigInt,
    bases: BTreeMap<Expr, i64>,
}

impl Den {
    fn one() -> Den {
        Den {
            k: BigInt::one(),
            bases: BTreeMap::new(),
        }
    }

    fn int(k: BigInt) -> Den {
        Den {
            k,
            bases: BTreeMap::new(),
        }
    }

    fn mul(mut self, o: &Den) -> Den {
        self.k *= &o.k;
        for (b, e) in &o.bases {
            *self.bases.entry(b.clone()).or_insert(0) += e;
        }
        self
    }

    fn pow(&self, n: i64) -> Den {
        let mut out = Den::int(num_traits::pow(self.k.clone(), n as usize));
        for (b, e) in &self.bases {
            out.bases.insert(b.clone(), e * n);
        }
        out
    }

    fn lcm(mut self, o: &Den) -> Den {
        self.k = self.k.lcm(&o.k);
        for (b, e) in &o.bases {
            let slot = self.bases.entry(b.clone()).or_insert(0);
            *slot = (*slot).max(*e);
        }
        self
    }

    /// `self / o` as an expression, for a multiple `self` of `o`.
    fn quotient(&self, o: &Den) -> Expr {
        let mut fs = vec![Expr::num(Rational::from_integer(&self.k / &o.k))];
        for (b, e) in &self.bases {
            let n = e - o.bases.get(b).copied().unwrap_or(0);
            if n != 0 {
                fs.push(Expr::powi(b, n));
            }
        }
        Expr::mul(fs)
    }

    fn to_expr(&self) -> Expr {
        let mut fs = vec![Expr::num(Rational::from_integer(self.k.clone()))];
        fs.extend(self.bases.iter().map(|(b, e)| Expr::powi(b, *e)));
        Expr::mul(fs)
    }
}

/// The integer exponent of a power when it is one of moderate size.
fn small_int(x: &Expr) -> Option<i64> {
    x.as_num()
        .filter(|q| q.is_integer())
        .and_then(|q| q.numer().to_i64())
        .filter(|n| n.abs() <= MAX_POWER)
}

/// A numerator `n` raised to `k` as a denominator: the integer part of its coefficient and
/// its factors go below, its sign and the denominator of its coefficient stay above.
fn into_den(n: &Expr, k: i64) -> (Expr, Den) {
    let (c, rest) = n.split_coeff();
    let mut up = Rational::from_integer(c.denom().clone());
    if c.is_negative() && k % 2 != 0 {
        up = -up;
    }
    let mut den = Den::int(c.numer().abs());
    den = den.pow(k);
    let up = Expr::num(num_traits::pow(up, k as usize));
    if !rest.is_one() {
        for f in rest.factors() {
            let (b, e) = f.split_pow();
            match small_int(&e) {
                Some(m) if m > 0 => *den.bases.entry(b).or_insert(0) += m * k,
                _ => *den.bases.entry(f.clone()).or_insert(0) += k,
            }
        }
    }
    (up, den)
}

/// `e` as a numerator with no denominator in it over a [`Den`], keeping sums as written.
fn frac(e: &Expr) -> (Expr, Den) {
    match e.node() {
        Node::Num(q) => (
            Expr::num(Rational::from_integer(q.numer().clone())),
            Den::int(q.denom().clone()),
        ),
        Node::Pow(b, x) => match small_int(x) {
            Some(n) if n > 0 => {
                let (nb, db) = frac(b);
                (Expr::powi(&nb, n), db.pow(n))
            }
            Some(n) if n < 0 => {
                let (nb, db) = frac(b);
                if nb.is_zero() {
                    // An undefined power of 0 stays as it is.
                    return (e.clone(), Den::one());
                }
                let (up, den) = into_den(&nb, -n);
                (Expr::mul([up, Expr::powi(&db.to_expr(), -n)]), den)
            }
            _ if x.as_num().is_some_and(Signed::is_negative) && !b.is_zero() => {
                let mut den = Den::one();
                den.bases.insert(Expr::pow(e.clone(), Expr::int(-1)), 1);
                (Expr::one(), den)
            }
            _ => (e.clone(), Den::one()),
        },
        Node::Mul(fs) => {
            let mut nums = Vec::with_capacity(fs.len());
            let mut den = Den::one();
            for f in fs {
                let (n, d) = frac(f);
                nums.push(n);
                den = den.mul(&d);
            }
            (Expr::mul(nums), den)
        }
        Node::Add(ts) => {
            let parts: Vec<(Expr, Den)> = ts.iter().map(frac).collect();
            let lcm = parts.iter().fold(Den::one(), |l, (_, d)| l.lcm(d));
            let num = Expr::add(
                parts
                    .iter()
                    .map(|(n, d)| Expr::mul([n.clone(), lcm.quotient(d)]))
                    .collect::<Vec<_>>(),
            );
            (num, lcm)
        }
        Node::Sym(_) | Node::Pi | Node::Func(..) => (e.clone(), Den::one()),
    }
}

impl Expr {
    /// Rule `one-fraction`: the value as one numerator over one denominator, neither with a
    /// denominator in it; sums without a denominator stay as written, so
    /// `f/(4 w^2/tau^2 + (a + 1/tau^2)^2)` is `f tau^4/(4 w^2 tau^2 + (a tau^2 + 1)^2)`.
    /// Function arguments and radicals are left as they are.
    pub fn over_one_denominator(&self) -> Expr {
        let (n, d) = frac(self);
        Expr::div(&n, &d.to_expr())
    }
}

// ---------------------------------------------------------------------------------------
// factor, collect

/// A monomial: atoms to positive integer powers.
type Mono = BTreeMap<Expr, i64>;

/// A polynomial term: an exact coefficient times a monomial.
#[derive(Clone, Debug, PartialEq)]
struct Term {
    c: Rational,
    m: Mono,
}

/// The terms of an expanded polynomial in its atoms (anything but a number raised to a
/// positive integer power, or to 1); `None` when a term has a denominator.
fn poly_of(e: &Expr) -> Option<Vec<Term>> {
    let mut out = Vec::new();
    for t in e.expand().terms() {
        let (c, rest) = t.split_coeff();
        let mut m = Mono::new();
        if !rest.is_one() {
            for f in rest.factors() {
                let (b, x) = f.split_pow();
                match small_int(&x) {
                    Some(n) if n > 0 => *m.entry(b).or_insert(0) += n,
                    _ if x.as_num().is_some_and(|q| !q.is_positive()) => return None,
                    _ => *m.entry(f.clone()).or_insert(0) += 1,
                }
            }
        }
        out.push(Term { c, m });
    }
    Some(out)
}

fn mono_expr(m: &Mono) -> Expr {
    Expr::mul(m.iter().map(|(b, e)| Expr::powi(b, *e)).collect::<Vec<_>>())
}

fn term_expr(t: &Term) -> Expr {
    Expr::mul([Expr::num(t.c.clone()), mono_expr(&t.m)])
}

fn poly_expr(ts: &[Term]) -> Expr {
    Expr::add(ts.iter().map(term_expr).collect::<Vec<_>>())
}

/// The content of a polynomial: the gcd of its coefficients (negative when every
/// coefficient is) and the least power of each atom of every term.
fn content(ts: &[Term]) -> (Rational, Mono) {
    let mut num = BigInt::zero();
    let mut den = BigInt::one();
    for t in ts {
        num = num.gcd(t.c.numer());
        den = den.lcm(t.c.denom());
    }
    if num.is_zero() {
        // Only zero coefficients (a sum that expands to 0): nothing to take out.
        num = BigInt::one();
    }
    let mut c = Rational::new(num, den);
    if ts.iter().all(|t| t.c.is_negative()) {
        c = -c;
    }
    let mut m = ts.first().map(|t| t.m.clone()).unwrap_or_default();
    for t in ts.iter().skip(1) {
        m = m
            .into_iter()
            .filter_map(|(b, e)| t.m.get(&b).map(|f| (b, e.min(*f))))
            .collect();
    }
    (c, m)
}

fn divide(ts: &[Term], c: &Rational, m: &Mono) -> Vec<Term> {
    ts.iter()
        .map(|t| {
            let mut q = t.m.clone();
            for (b, e) in m {
                if let Some(slot) = q.get_mut(b) {
                    *slot -= e;
                }
            }
            q.retain(|_, e| *e != 0);
            Term { c: &t.c / c, m: q }
        })
        .collect()
}

fn degree(m: &Mono) -> i64 {
    m.values().sum()
}

/// The graded lexicographic order of monomials (compatible with multiplication).
fn grlex(a: &Mono, b: &Mono) -> std::cmp::Ordering {
    degree(a).cmp(&degree(b)).then_with(|| {
        let mut atoms: Vec<&Expr> = a.keys().chain(b.keys()).collect();
        atoms.sort();
        atoms.dedup();
        for x in atoms {
            let (ea, eb) = (
                a.get(x).copied().unwrap_or(0),
                b.get(x).copied().unwrap_or(0),
            );
            if ea != eb {
                return ea.cmp(&eb);
            }
        }
        std::cmp::Ordering::Equal
    })
}

/// The exact square root of a rational, if it has one.
fn rational_sqrt(q: &Rational) -> Option<Rational> {
    if q.is_negative() {
        return None;
    }
    let (n, d) = (q.numer().sqrt(), q.denom().sqrt());
    (&n * &n == *q.numer() && &d * &d == *q.denom()).then(|| Rational::new(n, d))
}

/// `(a + b + ...)^2` expanded and collected, as terms.
fn square(ts: &[Term]) -> Vec<Term> {
    let mut out: Vec<Term> = Vec::new();
    for a in ts {
        for b in ts {
            let mut m = a.m.clone();
            for (x, e) in &b.m {
                *m.entry(x.clone()).or_insert(0) += e;
            }
            let c = &a.c * &b.c;
            match out.iter_mut().find(|t| t.m == m) {
                Some(t) => t.c += c,
                None => out.push(Term { c, m }),
            }
        }
    }
    out.retain(|t| !t.c.is_zero());
    out
}

fn same_poly(a: &[Term], b: &[Term]) -> bool {
    a.len() == b.len() && a.iter().all(|t| b.contains(t))
}

/// `q` with `q^2 = p`, by the square-root algorithm of polynomials: the leading term of `q`
/// is the square root of that of `p`, and each next one is the leading term of the
/// remainder over twice it.
fn poly_sqrt(p: &[Term]) -> Option<Vec<Term>> {
    if p.len() < 3 || p.len() > MAX_SQUARE_TERMS {
        return None;
    }
    let lead =
        |ts: &[Term]| -> Option<Term> { ts.iter().max_by(|a, b| grlex(&a.m, &b.m)).cloned() };
    let first = lead(p)?;
    let c = rational_sqrt(&first.c).filter(|c| !c.is_zero())?;
    let mut m = Mono::new();
    for (x, e) in &first.m {
        if e % 2 != 0 {
            return None;
        }
        m.insert(x.clone(), e / 2);
    }
    let q0 = Term { c, m };
    let mut q = vec![q0.clone()];
    for _ in 0..p.len() {
        let sq = square(&q);
        // The remainder p - q^2.
        let mut rem: Vec<Term> = p.to_vec();
        for t in &sq {
            match rem.iter_mut().find(|r| r.m == t.m) {
                Some(r) => r.c -= &t.c,
                None => rem.push(Term {
                    c: -t.c.clone(),
                    m: t.m.clone(),
                }),
            }
        }
        rem.retain(|t| !t.c.is_zero());
        if rem.is_empty() {
            return same_poly(&square(&q), p).then_some(q);
        }
        let r = lead(&rem)?;
        // The next term is r / (2 q0), which must be a monomial.
        let mut m = r.m.clone();
        for (x, e) in &q0.m {
            let slot = m.entry(x.clone()).or_insert(0);
            *slot -= e;
            if *slot < 0 {
                return None;
            }
        }
        m.retain(|_, e| *e != 0);
        if grlex(&m, &q0.m) != std::cmp::Ordering::Less {
            return None;
        }
        q.push(Term {
            c: &r.c / (Rational::from_integer(BigInt::from(2)) * &q0.c),
            m,
        });
    }
    None
}

/// `c` and `k` with `e = c k` for a rational `c` and one of the `known` sums `k`.
fn known_multiple(e: &Expr, known: &[Expr]) -> Option<(Rational, Expr)> {
    if known.is_empty() || !matches!(e.node(), Node::Add(_)) {
        return None;
    }
    let ex = e.expand();
    let lead = |x: &Expr| x.terms().iter().find(|t| t.as_num().is_none()).cloned();
    let (ec, erest) = lead(&ex)?.split_coeff();
    for k in known {
        let kx = k.expand();
        if kx.terms().len() != ex.terms().len() {
            continue;
        }
        let Some(kl) = kx
            .terms()
            .iter()
            .find(|t| t.split_coeff().1 == erest)
            .cloned()
        else {
            continue;
        };
        let c = &ec / kl.split_coeff().0;
        if Expr::mul([Expr::num(c.clone()), kx]) == ex {
            return Some((c, k.clone()));
        }
    }
    None
}

/// A polynomial as its content times the rest, the rest as a square where it is one (or as
/// a multiple of a `known` sum).
fn factored(ts: &[Term], known: &[Expr]) -> (Rational, Expr) {
    let (c, m) = content(ts);
    let rest = divide(ts, &c, &m);
    let outside = mono_expr(&m);
    if let Some((k, form)) = known_multiple(&poly_expr(&rest), known) {
        return (c * k, Expr::mul([outside, form]));
    }
    if let Some(q) = poly_sqrt(&rest) {
        return (c, Expr::mul([outside, Expr::powi(&poly_expr(&q), 2)]));
    }
    let neg: Vec<Term> = rest
        .iter()
        .map(|t| Term {
            c: -t.c.clone(),
            m: t.m.clone(),
        })
        .collect();
    if let Some(q) = poly_sqrt(&neg) {
        return (-c, Expr::mul([outside, Expr::powi(&poly_expr(&q), 2)]));
    }
    (c, Expr::mul([outside, poly_expr(&rest)]))
}

/// A number times a factored form (the number stays apart from a sum where another factor
/// is there to keep it).
fn times(c: Rational, fs: Vec<Expr>) -> Expr {
    let mut all = vec![Expr::num(c)];
    all.extend(fs);
    Expr::mul(all)
}

/// The content of the polynomial times its rest collected by `syms`.
fn content_collected(ts: &[Term], syms: &[Symbol], known: &[Expr]) -> Option<Expr> {
    let (c, m) = content(ts);
    if c.is_one() && m.is_empty() {
        return None;
    }
    let rest = divide(ts, &c, &m);
    let inner = collected(&rest, syms, known)?;
    Some(times(c, vec![mono_expr(&m), inner]))
}

/// The terms grouped by their powers of `syms`, each cofactor [`factored`].
fn collected(ts: &[Term], syms: &[Symbol], known: &[Expr]) -> Option<Expr> {
    let keys: Vec<Expr> = syms.iter().map(|s| Expr::sym(s.clone())).collect();
    let mut groups: BTreeMap<Vec<i64>, Vec<Term>> = BTreeMap::new();
    for t in ts {
        let powers: Vec<i64> = keys
            .iter()
            .map(|k| t.m.get(k).copied().unwrap_or(0))
            .collect();
        let mut m = t.m.clone();
        for k in &keys {
            m.remove(k);
        }
        groups
            .entry(powers)
            .or_default()
            .push(Term { c: t.c.clone(), m });
    }
    if groups.len() == ts.len() {
        return None;
    }
    Some(Expr::add(
        groups
            .iter()
            .map(|(powers, rest)| {
                let mut fs: Vec<Expr> = keys
                    .iter()
                    .zip(powers)
                    .map(|(k, &e)| Expr::powi(k, e))
                    .collect();
                let (c, f) = factored(rest, known);
                fs.push(f);
                times(c, fs)
            })
            .collect::<Vec<_>>(),
    ))
}

impl Expr {
    /// Rule `factor`: a sum that is a polynomial in its atoms, written as the shortest of its
    /// content times the rest (the rest as a square where it is one), the sum as written and
    /// its expansion; in a product or power, each sum factor so. Anything else is unchanged.
    pub fn factor_shorter(&self) -> Expr {
        self.collect_with(&[], &[])
    }

    /// Rule `collect` (with rule `factor`): as [`factor_shorter`](Expr::factor_shorter), with
    /// the terms grouped by their powers of `syms` as one more candidate, preferred on a tie.
    pub fn collect_by(&self, syms: &[Symbol]) -> Expr {
        self.collect_with(syms, &[])
    }

    /// [`collect_by`](Expr::collect_by), with a sum (or a cofactor) that is a rational
    /// multiple of one of the `known` sums written as that multiple of it: the forms already
    /// shown (`(omega_n^2 - omega^2)^2 + (2 zeta omega_n omega)^2`) are recognised in their
    /// expansions.
    pub fn collect_with(&self, syms: &[Symbol], known: &[Expr]) -> Expr {
        match self.node() {
            Node::Add(_) => {
                let Some(ts) = poly_of(self) else {
                    return self.clone();
                };
                let mut candidates = Vec::new();
                if let Some(c) = collected(&ts, syms, known) {
                    candidates.push(c);
                }
                if let Some(c) = content_collected(&ts, syms, known) {
                    candidates.push(c);
                }
                let (c, f) = factored(&ts, known);
                candidates.push(times(c, vec![f]));
                // As written, with the sums in its terms tidied.
                candidates.push(Expr::add(
                    self.terms()
                        .iter()
                        .map(|t| match t.node() {
                            Node::Mul(_) | Node::Pow(..) => t.collect_with(syms, known),
                            _ => t.clone(),
                        })
                        .collect::<Vec<_>>(),
                ));
                candidates.push(self.clone());
                candidates.push(self.expand());
                shortest(candidates)
            }
            Node::Mul(fs) => Expr::mul(
                fs.iter()
                    .map(|f| f.collect_with(syms, known))
                    .collect::<Vec<_>>(),
            ),
            Node::Pow(b, x) if matches!(b.node(), Node::Add(_)) => {
                Expr::pow(b.collect_with(syms, known), x.clone())
            }
            _ => self.clone(),
        }
    }

    /// Rules `one-fraction`, `factor` and `collect` together: the value over one
    /// denominator, its numerator and the bases of its denominator each factored (the
    /// numerator also collected by `syms`) where that is shorter.
    pub fn display_fraction(&self, syms: &[Symbol]) -> Expr {
        self.display_fraction_with(syms, &[])
    }

    /// [`display_fraction`](Expr::display_fraction) with the `known` sums recognised (see
    /// [`collect_with`](Expr::collect_with)); a base of the denominator that is `c` times a
    /// known sum is that sum, `c` going to the numerator.
    pub fn display_fraction_with(&self, syms: &[Symbol], known: &[Expr]) -> Expr {
        if self.as_num().is_some() {
            return self.clone();
        }
        let (n, d) = frac(self);
        let mut num = vec![n.collect_with(syms, known)];
        let mut den = vec![Expr::num(Rational::from_integer(d.k.clone()))];
        for (b, e) in &d.bases {
            let (c, m) = poly_of(b)
                .map(|ts| content(&ts))
                .unwrap_or_else(|| (Rational::one(), Mono::new()));
            let primitive = poly_of(b).map(|ts| poly_expr(&divide(&ts, &c, &m)));
            match primitive.and_then(|p| known_multiple(&p, known)) {
                Some((k, form)) => {
                    // b = c m k form: the number to the numerator, the rest below.
                    num.push(Expr::powi(&Expr::num(&c * &k), -*e));
                    den.push(Expr::powi(&mono_expr(&m), *e));
                    den.push(Expr::powi(&form, *e));
                }
                None => den.push(Expr::powi(&b.collect_with(syms, known), *e)),
            }
        }
        cancel_numeric_content(&Expr::div(&Expr::mul(num), &Expr::mul(den)))
    }
}

/// A product with the numeric content of each sum factor (`100 pi^2 - 200` has 100) moved
/// to its coefficient, where the contents of the numerator and the denominator cancel (a
/// number times a lone sum is distributed again: canonical forms keep no such product).
fn cancel_numeric_content(e: &Expr) -> Expr {
    let Node::Mul(fs) = e.node() else {
        return e.clone();
    };
    let mut coeff = Rational::one();
    let mut out = Vec::with_capacity(fs.len() + 1);
    for f in fs {
        let (b, x) = f.split_pow();
        let k = small_int(&x);
        let ts = match (b.node(), k) {
            (Node::Add(_), Some(_)) => poly_of(&b),
            _ => None,
        };
        match (ts, k) {
            (Some(ts), Some(k)) => {
                let (c, _) = content(&ts);
                let prim: Vec<Expr> = b
                    .terms()
                    .iter()
                    .map(|t| Expr::mul([Expr::num(c.recip()), t.clone()]))
                    .collect();
                coeff *= num_traits::pow::Pow::pow(&c, k as i32);
                out.push(Expr::powi(&Expr::add(prim), k));
            }
            _ => match f.as_num() {
                Some(q) => coeff *= q,
                None => out.push(f.clone()),
            },
        }
    }
    // An integer coefficient reads better: the coefficient's denominator goes back into the
    // first sum of the denominator (`(1/40) (a)/(b)` is `a/(40 b)`).
    if !coeff.is_integer() {
        let d = Expr::num(Rational::from_integer(coeff.denom().clone()));
        if let Some(f) = out.iter_mut().find(|f| {
            let (b, x) = f.split_pow();
            matches!(b.node(), Node::Add(_)) && x == Expr::int(-1)
        }) {
            *f = Expr::pow(Expr::mul([d, f.split_pow().0]), Expr::int(-1));
            coeff = Rational::from_integer(coeff.numer().clone());
        }
    }
    out.insert(0, Expr::num(coeff));
    Expr::mul(out)
}

// ---------------------------------------------------------------------------------------
// radical-squares, combine-radicals

/// The largest `k` with `k^q` dividing `n` (`n > 0`), found from the canonical radical:
/// `n^(1/q) = k m^(1/q)`.
fn perfect_part(n: &BigInt, q: &BigInt) -> BigInt {
    let root = Expr::pow(
        Expr::num(Rational::from_integer(n.clone())),
        Expr::num(Rational::new(BigInt::one(), q.clone())),
    );
    let (k, _) = root.split_coeff();
    if k.is_integer() && k.is_positive() {
        k.to_integer()
    } else {
        BigInt::one()
    }
}

/// True if the value is known positive: positive numbers, pi, positive symbols, and
/// products, sums and real powers of those.
fn known_positive(e: &Expr, positive: Positive<'_>) -> bool {
    match e.node() {
        Node::Num(q) => q.is_positive(),
        Node::Pi => true,
        Node::Sym(s) => positive(s),
        Node::Add(cs) | Node::Mul(cs) => cs.iter().all(|c| known_positive(c, positive)),
        Node::Pow(b, x) => x.as_num().is_some() && known_positive(b, positive),
        Node::Func(super::Func::Exp, u) => !u.has_func() || u.as_num().is_some(),
        Node::Func(..) => false,
    }
}

/// `u^x` (x = p/q, not an integer) with the perfect `q`-th powers of `u`'s content taken
/// out: the integer parts of its coefficient and the positive symbols' powers.
fn pull_one(u: &Expr, x: &Rational, positive: Positive<'_>) -> Option<Expr> {
    let ts = poly_of(u)?;
    let (c, m) = content(&ts);
    let q = x.denom().to_i64().filter(|q| *q > 1 && *q <= MAX_POWER)?;
    let mut out_c = Rational::one();
    let mut taken_c = Rational::one();
    let (kn, kd) = (
        perfect_part(&c.numer().abs(), x.denom()),
        perfect_part(c.denom(), x.denom()),
    );
    if !kn.is_one() || !kd.is_one() {
        let k = Rational::new(kn, kd);
        out_c = num_traits::pow(k.clone(), q as usize);
        taken_c = k;
    }
    let mut out_m = Mono::new();
    let mut taken = vec![];
    for (b, e) in &m {
        let Node::Sym(s) = b.node() else { continue };
        if !positive(s) || *e < q {
            continue;
        }
        let j = e / q;
        out_m.insert(b.clone(), j * q);
        taken.push(Expr::pow(
            b.clone(),
            Expr::num(x * Rational::from_integer(BigInt::from(j * q))),
        ));
    }
    if out_c.is_one() && out_m.is_empty() {
        return None;
    }
    let rest = poly_expr(&divide(&ts, &out_c, &out_m));
    // (k^q s^(jq) r)^(p/q) = k^p s^(jp) r^(p/q) for k, s > 0.
    taken.push(Expr::pow(
        Expr::num(taken_c),
        Expr::num(Rational::from_integer(x.numer().clone())),
    ));
    taken.push(Expr::pow(rest, Expr::num(x.clone())));
    Some(Expr::mul(taken))
}

impl Expr {
    /// Rule `radical-squares`: in every radical `u^(p/q)` (from the leaves up), the perfect
    /// `q`-th powers of the content of the polynomial `u` are taken out: the integer ones of
    /// its coefficient, and those of the symbols that `positive` says are positive (only
    /// there is `(s^2)^(1/2) = s`).
    pub fn pull_radical_squares(&self, positive: Positive<'_>) -> Expr {
        if !self.has_symbols() {
            return self.clone();
        }
        let e = self.map_children(&mut |c| c.pull_radical_squares(positive));
        if let Node::Pow(u, x) = e.node() {
            if let Some(q) = x.as_num().filter(|q| !q.is_integer()) {
                if let Some(pulled) = pull_one(u, q, positive) {
                    return pulled;
                }
            }
        }
        e
    }

    /// Rule `combine-radicals`: in every product (from the leaves up), the radicals with one
    /// positive exponent `p/q` become one radical of the product of their bases, when all
    /// those bases but at most one are known positive (`positive` for symbols).
    ///
    /// **Not canonical**: the result is built node by node and is meant only to be printed.
    pub fn combine_radicals(&self, positive: Positive<'_>) -> Expr {
        let e = match self.node() {
            Node::Add(cs) | Node::Mul(cs) => {
                let children: super::Children =
                    cs.iter().map(|c| c.combine_radicals(positive)).collect();
                if children.iter().zip(cs).all(|(a, b)| a == b) {
                    self.clone()
                } else {
                    Expr::from_node(match self.node() {
                        Node::Add(_) => Node::Add(children),
                        _ => Node::Mul(children),
                    })
                }
            }
            Node::Pow(b, x) => {
                let nb = b.combine_radicals(positive);
                if nb == *b {
                    self.clone()
                } else {
                    Expr::from_node(Node::Pow(nb, x.clone()))
                }
            }
            Node::Func(f, u) => {
                let nu = u.combine_radicals(positive);
                if nu == *u {
                    self.clone()
                } else {
                    Expr::from_node(Node::Func(*f, nu))
                }
            }
            _ => self.clone(),
        };
        let Node::Mul(fs) = e.node() else { return e };
        let radical = |f: &Expr| -> Option<Rational> {
            match f.node() {
                Node::Pow(_, x) => x
                    .as_num()
                    .filter(|q| !q.is_integer() && q.is_positive())
                    .cloned(),
                _ => None,
            }
        };
        let mut groups: BTreeMap<Rational, Vec<usize>> = BTreeMap::new();
        for (i, f) in fs.iter().enumerate() {
            if let Some(x) = radical(f) {
                groups.entry(x).or_default().push(i);
            }
        }
        let mut out: super::Children = super::Children::new();
        let mut used = vec![false; fs.len()];
        let mut combined: BTreeMap<usize, Expr> = BTreeMap::new();
        for (x, idx) in &groups {
            if idx.len() < 2 {
                continue;
            }
            let bases: Vec<Expr> = idx.iter().map(|&i| fs[i].split_pow().0).collect();
            let unknown = bases
                .iter()
                .filter(|b| !known_positive(b, positive))
                .count();
            if unknown > 1 {
                continue;
            }
            for &i in idx {
                used[i] = true;
            }
            combined.insert(
                idx[0],
                Expr::from_node(Node::Pow(Expr::mul(bases), Expr::num(x.clone()))),
            );
        }
        if combined.is_empty() {
            return e;
        }
        for (i, f) in fs.iter().enumerate() {
            if let Some(c) = combined.remove(&i) {
                out.push(c);
            } else if !used[i] {
                out.push(f.clone());
            }
        }
        if out.len() == 1 {
            return out.pop().unwrap_or(e);
        }
        out.sort();
        Expr::from_node(Node::Mul(out))
    }
}

//! Structural operations: substitution, expansion, collecting polynomials, common denominators.

use super::{Expr, Node, Rational, Symbol};
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::collections::BTreeMap;

/// Why an operation on an expression could not be carried out.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum OpError {
    /// Differentiating `u^v` where `v` depends on the variable needs a logarithm.
    #[error("cannot differentiate `{0}`: its exponent depends on the variable")]
    VariableExponent(String),
    /// A Taylor expansion about a point where the function is not analytic.
    #[error("`{0}` has no Taylor expansion about 0")]
    NotAnalytic(String),
    /// A term is not polynomial in the atom being collected.
    #[error("the term `{term}` is not polynomial in `{atom}`")]
    NotPolynomial {
        /// The offending term.
        term: String,
        /// The atom being collected.
        atom: String,
    },
}

/// A sum collected as a polynomial in one atom: `coeffs[k]` multiplies `atom^k`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Polynomial {
    /// Coefficients by degree; absent degrees are zero. No coefficient contains the atom.
    pub coeffs: BTreeMap<u32, Expr>,
}

impl Polynomial {
    /// The coefficient of `atom^k` (zero if absent).
    pub fn coeff(&self, k: u32) -> Expr {
        self.coeffs.get(&k).cloned().unwrap_or_else(Expr::zero)
    }

    /// The highest degree with a nonzero coefficient (0 for a constant or zero).
    pub fn degree(&self) -> u32 {
        self.coeffs.keys().next_back().copied().unwrap_or(0)
    }
}

/// The largest positive integer power of a sum that `expand` multiplies out.
pub const MAX_EXPANDED_POWER: u32 = 64;

impl Expr {
    /// Replaces symbols by expressions, rebuilding through the smart constructors.
    pub fn subs(&self, map: &BTreeMap<Symbol, Expr>) -> Expr {
        match self.node() {
            Node::Sym(s) => map.get(s).cloned().unwrap_or_else(|| self.clone()),
            Node::Num(_) | Node::Pi => self.clone(),
            _ => self.map_children(&mut |c| c.subs(map)),
        }
    }

    /// Multiplies out products of sums and positive integer powers of sums, everywhere.
    pub fn expand(&self) -> Expr {
        match self.node() {
            Node::Num(_) | Node::Pi | Node::Sym(_) => self.clone(),
            Node::Add(ts) => Expr::add(ts.iter().map(Expr::expand).collect::<Vec<_>>()),
            Node::Mul(fs) => distribute(fs.iter().map(Expr::expand).collect()),
            Node::Pow(b, e) => {
                let b = b.expand();
                let e = e.expand();
                let n = e
                    .as_num()
                    .filter(|q| q.is_integer())
                    .and_then(|q| q.to_integer().to_u32());
                match (b.node(), n) {
                    (Node::Add(_), Some(n)) if n <= MAX_EXPANDED_POWER => {
                        distribute(vec![b.clone(); n as usize])
                    }
                    (Node::Mul(fs), _) if e.as_num().is_some_and(|q| q.is_integer()) => distribute(
                        fs.iter()
                            .map(|f| Expr::pow(f.clone(), e.clone()).expand())
                            .collect(),
                    ),
                    _ => Expr::pow(b, e),
                }
            }
            Node::Func(f, u) => Expr::func(*f, u.expand()),
        }
    }

    /// Collects the (expanded) value as a polynomial in `atom` (a symbol such as `x''`).
    pub fn polynomial_in(&self, atom: &Symbol) -> Result<Polynomial, OpError> {
        let atom_e = Expr::sym(atom.clone());
        let mut coeffs: BTreeMap<u32, Vec<Expr>> = BTreeMap::new();
        let expanded = self.expand();
        for term in expanded.terms() {
            let mut degree = 0u32;
            let mut rest = Vec::new();
            for f in term.factors() {
                let (b, e) = f.split_pow();
                let k = e.as_num().filter(|q| q.is_integer() && q.is_positive());
                match k.and_then(|q| q.to_integer().to_u32()) {
                    Some(k) if b == atom_e => degree += k,
                    _ => rest.push(f.clone()),
                }
            }
            let rest = Expr::mul(rest);
            if rest.contains(atom) {
                return Err(OpError::NotPolynomial {
                    term: term.to_string(),
                    atom: atom.to_string(),
                });
            }
            coeffs.entry(degree).or_default().push(rest);
        }
        Ok(Polynomial {
            coeffs: coeffs
                .into_iter()
                .map(|(k, v)| (k, Expr::add(v)))
                .filter(|(_, c)| !c.is_zero())
                .collect(),
        })
    }

    /// Splits the value into numerator and denominator over a common denominator, with
    /// common numeric, monomial and identical factors cancelled. The numerator is expanded.
    pub fn as_numer_denom(&self) -> (Expr, Expr) {
        if self.is_undefined() {
            // A division by zero stays visible rather than being cancelled away.
            return (self.clone(), Expr::one());
        }
        match self.node() {
            Node::Num(q) => (
                Expr::num(Rational::from_integer(q.numer().clone())),
                Expr::num(Rational::from_integer(q.denom().clone())),
            ),
            Node::Pi | Node::Sym(_) => (self.clone(), Expr::one()),
            Node::Func(f, u) => (Expr::func(*f, u.together()), Expr::one()),
            Node::Pow(b, e) => match e.as_num() {
                Some(q) if q.is_integer() => {
                    let (n, d) = b.as_numer_denom();
                    if q.is_negative() {
                        (Expr::pow(d, -e), Expr::pow(n, -e))
                    } else {
                        (Expr::pow(n, e.clone()), Expr::pow(d, e.clone()))
                    }
                }
                Some(q) if q.is_negative() => (Expr::one(), Expr::pow(b.clone(), -e)),
                _ => (self.clone(), Expr::one()),
            },
            Node::Mul(fs) => {
                let (ns, ds): (Vec<Expr>, Vec<Expr>) = fs.iter().map(Expr::as_numer_denom).unzip();
                cancel(Expr::mul(ns).expand(), Expr::mul(ds))
            }
            Node::Add(ts) => {
                let parts: Vec<(Expr, Expr)> = ts.iter().map(Expr::as_numer_denom).collect();
                let common = lcm_all(parts.iter().map(|(_, d)| d));
                let numer = Expr::add(
                    parts
                        .iter()
                        .map(|(n, d)| Expr::mul([n.clone(), Expr::div(&common, d)]))
                        .collect::<Vec<_>>(),
                )
                .expand();
                cancel(numer, common)
            }
        }
    }

    /// The value as one fraction over a common denominator, cancelled (see `as_numer_denom`).
    pub fn together(&self) -> Expr {
        let (n, d) = self.as_numer_denom();
        Expr::div(&n, &d)
    }

    /// True if the value is identically zero as a rational function of its atoms.
    pub fn is_identically_zero(&self) -> bool {
        self.as_numer_denom().0.is_zero()
    }
}

fn distribute(factors: Vec<Expr>) -> Expr {
    let mut acc: Vec<Expr> = vec![Expr::one()];
    for f in factors {
        let fterms = f.terms();
        let mut next = Vec::with_capacity(acc.len() * fterms.len());
        for a in &acc {
            for b in fterms {
                next.push(Expr::mul([a.clone(), b.clone()]));
            }
        }
        acc = Expr::add(next).terms().to_vec();
    }
    Expr::add(acc)
}

/// A denominator as positive integer coefficient times powers of bases.
fn denom_parts(d: &Expr) -> (BigInt, BTreeMap<Expr, Expr>) {
    let (c, rest) = d.split_coeff();
    let mut map = BTreeMap::new();
    if !rest.is_one() {
        for f in rest.factors() {
            let (b, e) = f.split_pow();
            map.insert(b, e);
        }
    }
    (c.numer().clone(), map)
}

fn lcm_all<'a>(ds: impl Iterator<Item = &'a Expr>) -> Expr {
    let mut coeff = BigInt::one();
    let mut bases: BTreeMap<Expr, Expr> = BTreeMap::new();
    for d in ds {
        let (c, map) = denom_parts(d);
        coeff = coeff.lcm(&c);
        for (b, e) in map {
            match bases.get(&b) {
                Some(old) if !exceeds(&e, old) => {}
                _ => {
                    bases.insert(b, e);
                }
            }
        }
    }
    let mut factors = vec![Expr::num(Rational::from_integer(coeff))];
    factors.extend(bases.into_iter().map(|(b, e)| Expr::pow(b, e)));
    Expr::mul(factors)
}

fn exceeds(a: &Expr, b: &Expr) -> bool {
    match (a.as_num(), b.as_num()) {
        (Some(x), Some(y)) => x > y,
        _ => a != b,
    }
}

/// If `n == r * b` for a rational `r`, returns `r`.
fn rational_multiple(n: &Expr, b: &Expr) -> Option<Rational> {
    let (nt, bt) = (n.terms(), b.terms());
    if nt.len() != bt.len() || n.is_zero() {
        return None;
    }
    let (cn, mn) = nt[0].split_coeff();
    let (cb, mb) = bt[0].split_coeff();
    if mn != mb || cb.is_zero() {
        return None;
    }
    let r = cn / cb;
    let scaled = Expr::mul([Expr::num(r.clone()), b.clone()]);
    (scaled == *n).then_some(r)
}

fn cancel(numer: Expr, denom: Expr) -> (Expr, Expr) {
    if numer.is_zero() {
        return (Expr::zero(), Expr::one());
    }
    let (mut dcoeff, _) = denom.split_coeff();
    let (_, mut dmap) = denom_parts(&denom);
    let mut numer = numer;
    // Identical factors: the numerator is a rational multiple of a sum in the denominator.
    let sums: Vec<Expr> = dmap
        .keys()
        .filter(|b| matches!(b.node(), Node::Add(_)))
        .cloned()
        .collect();
    for b in sums {
        let bx = b.expand();
        while let Some(r) = rational_multiple(&numer, &bx) {
            let e = dmap.get(&b).cloned().unwrap_or_else(Expr::zero);
            if !e.as_num().is_some_and(|q| q >= &Rational::one()) {
                break;
            }
            numer = Expr::num(r);
            let left = Expr::sub(&e, &Expr::one());
            if left.is_zero() {
                dmap.remove(&b);
            } else {
                dmap.insert(b.clone(), left);
            }
        }
    }
    // Monomial factors: the smallest power of each denominator base across numerator terms.
    let bases: Vec<Expr> = dmap
        .keys()
        .filter(|b| !matches!(b.node(), Node::Add(_)))
        .cloned()
        .collect();
    for b in bases {
        let de = match dmap.get(&b).and_then(|e| e.as_num().cloned()) {
            Some(q) => q,
            None => continue,
        };
        let mut least = de.clone();
        for t in numer.terms() {
            let found = t
                .factors()
                .iter()
                .map(Expr::split_pow)
                .find(|(fb, _)| *fb == b)
                .and_then(|(_, e)| e.as_num().cloned());
            match found {
                Some(q) if q.is_positive() => least = least.min(q),
                _ => least = Rational::zero(),
            }
        }
        if least.is_positive() {
            let k = Expr::num(least.clone());
            numer = Expr::mul([numer, Expr::pow(b.clone(), -&k)]).expand();
            let left = de - least;
            if left.is_zero() {
                dmap.remove(&b);
            } else {
                dmap.insert(b, Expr::num(left));
            }
        }
    }
    // Numeric content: make the numerator's coefficients coprime integers.
    let mut g = BigInt::zero();
    let mut l = BigInt::one();
    for t in numer.terms() {
        let c = t.split_coeff().0;
        g = g.gcd(c.numer());
        l = l.lcm(c.denom());
    }
    let content = Rational::new(g, l);
    if !content.is_zero() && !content.is_one() {
        numer = Expr::mul([numer, Expr::num(content.recip())]);
        dcoeff /= content;
    }
    // Move the coefficient's denominator back into the numerator.
    if dcoeff.is_negative() {
        numer = Expr::neg(&numer);
        dcoeff = -dcoeff;
    }
    let mut factors = vec![Expr::num(Rational::from_integer(dcoeff.numer().clone()))];
    if !dcoeff.denom().is_one() {
        numer = Expr::mul([
            numer,
            Expr::num(Rational::from_integer(dcoeff.denom().clone())),
        ]);
    }
    factors.extend(dmap.into_iter().map(|(b, e)| Expr::pow(b, e)));
    (numer, Expr::mul(factors))
}

//! Structural operations: substitution, expansion, collecting polynomials, common denominators.

use super::{Expr, Node, Symbol};
use num_traits::{Signed, ToPrimitive};
use smallvec::SmallVec;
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
        let mask = map.keys().fold(0, |m, s| m | Expr::symbol_bit(s));
        self.subs_masked(map, mask)
    }

    /// `subs`, skipping the subtrees in which no symbol of the map (bits `mask`) occurs.
    fn subs_masked(&self, map: &BTreeMap<Symbol, Expr>, mask: u64) -> Expr {
        if self.misses_symbols(mask) {
            return self.clone();
        }
        match self.node() {
            Node::Sym(s) => map.get(s).cloned().unwrap_or_else(|| self.clone()),
            Node::Num(_) | Node::Pi => self.clone(),
            _ => self.map_children(&mut |c| c.subs_masked(map, mask)),
        }
    }

    /// Multiplies out products of sums and positive integer powers of sums, everywhere.
    pub fn expand(&self) -> Expr {
        if self.is_expanded() {
            #[cfg(debug_assertions)]
            {
                let full = self.expand_full();
                debug_assert_eq!(&full, self, "expand of an expanded value");
            }
            return self.clone();
        }
        self.expand_full()
    }

    /// `expand` without the shortcut for values known to be expanded.
    fn expand_full(&self) -> Expr {
        match self.node() {
            Node::Num(_) | Node::Pi | Node::Sym(_) => self.clone(),
            Node::Add(ts) => Expr::add(ts.iter().map(Expr::expand)),
            Node::Mul(fs) => distribute(fs.iter().map(Expr::expand).collect()),
            Node::Pow(b, e) => {
                let b = b.expand();
                let e = e.expand();
                let n = e
                    .as_num()
                    .filter(|q| q.is_integer())
                    .and_then(|q| q.numer().to_u32());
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
            let mut rest: SmallVec<[&Expr; 8]> = SmallVec::new();
            for f in term.factors() {
                let (b, e) = match f.node() {
                    Node::Pow(b, e) => (b, e.as_num()),
                    _ => (f, None),
                };
                let k = match e {
                    None if !matches!(f.node(), Node::Pow(..)) => Some(1),
                    Some(q) if q.is_integer() && q.is_positive() => q.numer().to_u32(),
                    _ => None,
                };
                match k {
                    Some(k) if *b == atom_e => degree += k,
                    _ => rest.push(f),
                }
            }
            // What remains of a canonical product is canonical.
            let rest = Expr::mul_of_factors(rest);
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
    /// common numeric, monomial and identical factors cancelled. The numerator is expanded;
    /// sums in the denominator are kept as factors with coprime integer coefficients.
    pub fn as_numer_denom(&self) -> (Expr, Expr) {
        let (n, d) = super::fraction::numer_denom(self);
        (n, d.to_expr())
    }

    /// The value as one fraction over a common denominator, cancelled (see `as_numer_denom`).
    pub fn together(&self) -> Expr {
        let (n, d) = self.as_numer_denom();
        Expr::div(&n, &d)
    }

    /// True if the value is identically zero as a rational function of its atoms (powers
    /// with non-integer exponents and function applications count as atoms).
    pub fn is_identically_zero(&self) -> bool {
        // Expanded first: a sum of products of atoms and negative powers is the shape the
        // common-denominator step recognises shared factors in best.
        super::fraction::is_identically_zero(self)
    }
}

fn distribute(factors: Vec<Expr>) -> Expr {
    // Factors that are not sums multiply out to their product, at once rather than one
    // partial product per factor.
    if factors.iter().all(|f| !matches!(f.node(), Node::Add(_))) {
        let p = Expr::mul(factors.iter().cloned());
        let fast = if p.factors().iter().any(|f| matches!(f.node(), Node::Add(_))) {
            p.expand()
        } else {
            p
        };
        #[cfg(debug_assertions)]
        debug_assert_eq!(fast, distribute_stepwise(factors), "expanded product");
        return fast;
    }
    // One sum: the product of the other factors times each of its terms, in one sum.
    let is_sum = |f: &&Expr| matches!(f.node(), Node::Add(_));
    let mut sums = factors.iter().filter(is_sum);
    if let (Some(sum), None) = (sums.next(), sums.next()) {
        let m = Expr::mul(factors.iter().filter(|f| !is_sum(f)).cloned());
        // Radicals can merge into a sum (sqrt(u)*sqrt(u) = u): then step by step.
        if !m.factors().iter().any(|f| is_sum(&f)) {
            let mut terms = Vec::with_capacity(sum.terms().len());
            multiply_terms(&m, sum, &mut terms);
            let fast = Expr::add(terms);
            #[cfg(debug_assertions)]
            debug_assert_eq!(fast, distribute_stepwise(factors), "monomial times a sum");
            return fast;
        }
    }
    distribute_stepwise(factors)
}

/// Pushes the expanded terms of `a * t` for each term `t` of `f`.
fn multiply_terms(a: &Expr, f: &Expr, out: &mut Vec<Expr>) {
    for b in f.terms() {
        let p = Expr::mul([a.clone(), b.clone()]);
        // Radicals can merge into a sum (sqrt(u)*sqrt(u) = u): multiply it out too.
        if p.factors().iter().any(|f| matches!(f.node(), Node::Add(_))) {
            out.extend(p.expand().terms().iter().cloned());
        } else {
            out.push(p);
        }
    }
}

/// [`distribute`] one factor at a time: each partial product's terms times each term of the
/// next factor.
fn distribute_stepwise(factors: Vec<Expr>) -> Expr {
    // The sum of the partial products so far, and its terms.
    let mut sum = Expr::one();
    let mut acc: Vec<Expr> = vec![Expr::one()];
    for f in factors {
        let mut next = Vec::with_capacity(acc.len() * f.terms().len());
        for a in &acc {
            multiply_terms(a, &f, &mut next);
        }
        sum = Expr::add(next);
        acc = sum.terms().to_vec();
    }
    sum
}

//! Differentiation (by a symbol, and by time with the chain rule) and Taylor expansion.

use super::{Expr, Func, Node, OpError, Rational, Symbol};
use num_bigint::BigInt;
use smallvec::SmallVec;
use std::collections::BTreeMap;

impl Expr {
    /// The derivative, where `d(s)` gives the derivative of each symbol. This one mechanism
    /// serves both `diff` (by a symbol) and `diff_t` (by time, through the chain rule).
    pub fn diff_by(&self, d: &dyn Fn(&Symbol) -> Expr) -> Result<Expr, OpError> {
        self.diff_where(d, &|_: &Expr| true)
    }

    /// `diff_by`, where `varies(e)` is false only for subtrees whose derivative is 0 (they
    /// contain no symbol with a nonzero derivative); those are skipped.
    fn diff_where(
        &self,
        d: &dyn Fn(&Symbol) -> Expr,
        varies: &dyn Fn(&Expr) -> bool,
    ) -> Result<Expr, OpError> {
        if !varies(self) {
            return Ok(Expr::zero());
        }
        Ok(match self.node() {
            Node::Num(_) | Node::Pi => Expr::zero(),
            Node::Sym(s) => d(s),
            Node::Add(ts) => Expr::add(
                ts.iter()
                    .map(|t| t.diff_where(d, varies))
                    .collect::<Result<SmallVec<[Expr; 8]>, _>>()?,
            ),
            Node::Mul(fs) => {
                let mut terms: SmallVec<[Expr; 8]> = SmallVec::new();
                for (i, f) in fs.iter().enumerate() {
                    let Some(dfs) = f.derivative_factors(d, varies)? else {
                        continue;
                    };
                    if matches!(dfs.as_slice(), [df] if df.is_one()) {
                        // The other factors of a canonical product: canonical as they stand.
                        terms.push(Expr::mul_of_factors(fs[..i].iter().chain(&fs[i + 1..])));
                        continue;
                    }
                    // One product of the other factors and the derivative's own factors.
                    let mut prod: SmallVec<[Expr; 8]> =
                        SmallVec::with_capacity(fs.len() + dfs.len());
                    prod.extend(fs[..i].iter().cloned());
                    #[cfg(debug_assertions)]
                    let whole = Expr::mul(dfs.iter().cloned());
                    prod.extend(dfs);
                    prod.extend(fs[i + 1..].iter().cloned());
                    let term = Expr::mul(prod);
                    #[cfg(debug_assertions)]
                    {
                        let others = fs[..i].iter().chain(&fs[i + 1..]).cloned();
                        let general = Expr::mul(others.chain([whole]));
                        debug_assert_eq!(term, general, "derivative of the factor {f:?}");
                    }
                    terms.push(term);
                }
                Expr::add(terms)
            }
            Node::Pow(b, e) => {
                let de = e.diff_where(d, varies)?;
                if !de.is_zero() {
                    return Err(OpError::VariableExponent(self.to_string()));
                }
                let db = b.diff_where(d, varies)?;
                if db.is_zero() {
                    return Ok(Expr::zero());
                }
                Expr::mul([
                    e.clone(),
                    Expr::pow(b.clone(), Expr::sub(e, &Expr::one())),
                    db,
                ])
            }
            Node::Func(..) => match self.derivative_factors(d, varies)? {
                Some(factors) => Expr::mul(factors),
                None => Expr::zero(),
            },
        })
    }

    /// The derivative as factors whose product it is, or `None` when it is 0: for a function
    /// application the chain rule's outer derivative and the inner derivative, so that a
    /// product it is a factor of is built once; for anything else the derivative itself.
    ///
    /// Multiplying the factors into the other factors of a product gives what multiplying
    /// their product does: the outer derivative (`cos(u)`, `sin(u)`, `cos(u)^-2`, `exp(u)`)
    /// cannot merge with a factor of `u'`, which is built from parts of `u`, so their
    /// product is never a number times a lone sum (which `Expr::mul` would distribute). A
    /// power's derivative can be (`2 (x + 1)`), so it stays one factor.
    fn derivative_factors(
        &self,
        d: &dyn Fn(&Symbol) -> Expr,
        varies: &dyn Fn(&Expr) -> bool,
    ) -> Result<Option<SmallVec<[Expr; 4]>>, OpError> {
        if !varies(self) {
            return Ok(None);
        }
        let mut out = SmallVec::new();
        match self.node() {
            Node::Func(f, u) => {
                let du = u.diff_where(d, varies)?;
                if du.is_zero() {
                    return Ok(None);
                }
                match f {
                    Func::Sin => out.push(Expr::cos(u.clone())),
                    Func::Cos => out.extend([Expr::int(-1), Expr::sin(u.clone())]),
                    Func::Tan => out.push(Expr::powi(&Expr::cos(u.clone()), -2)),
                    Func::Exp => out.push(self.clone()),
                }
                out.push(du);
            }
            _ => {
                let df = self.diff_where(d, varies)?;
                if df.is_zero() {
                    return Ok(None);
                }
                out.push(df);
            }
        }
        Ok(Some(out))
    }

    /// The partial derivative with respect to `s` (every other symbol is held fixed).
    pub fn diff(&self, s: &Symbol) -> Result<Expr, OpError> {
        // Subtrees whose symbol set lacks `s`'s bit are skipped; a subtree that has the bit
        // without `s` (a hash collision) differentiates to 0 on its own. Testing with
        // `contains` instead would walk every subtree at every level.
        let bit = Expr::symbol_bit(s);
        self.diff_where(
            &|x: &Symbol| {
                if x == s {
                    Expr::one()
                } else {
                    Expr::zero()
                }
            },
            &|e: &Expr| !e.misses_symbols(bit),
        )
    }

    /// The total time derivative, where `coordinate` depends on time: `t` gives 1, the
    /// coordinate with `k` primes gives the same name with `k + 1` primes, parameters give 0.
    pub fn diff_t(&self, coordinate: &str) -> Result<Expr, OpError> {
        self.diff_by(&|x: &Symbol| {
            if x.is_time() {
                Expr::one()
            } else if x.name() == coordinate {
                Expr::sym(x.derivative(x.primes().saturating_add(1)))
            } else {
                Expr::zero()
            }
        })
    }

    /// The Taylor polynomial of total degree `order` about 0, jointly in `vars`:
    /// `sum over |alpha| <= order of d^alpha f(0) / alpha! * vars^alpha`.
    ///
    /// Each mixed partial derivative is taken once, in nondecreasing order of the variables
    /// (`d_x d_y f`, never also `d_y d_x f`), and a branch stops where the derivative is 0.
    /// A variable the value does not contain costs one symbol test. There are
    /// `C(order + m, m)` multi-indices for `m` variables (4 for the small-angle approximation:
    /// three variables to first order); beyond `MAX_TAYLOR_DERIVATIVES` the polynomial comes
    /// from scaling every variable by one `eps` instead, which takes `order` derivatives.
    pub fn series(&self, vars: &[Symbol], order: u32) -> Result<Expr, OpError> {
        let present = vars.iter().filter(|v| self.contains(v)).count();
        if present == 0 {
            // No variable occurs: the Taylor polynomial is the value itself, expanded as the
            // route below returns it (one term, the value at 0, which is the value).
            if self.is_undefined() {
                return Err(OpError::NotAnalytic(self.to_string()));
            }
            return Ok(self.checked_by_scaling(self.expand(), vars, order));
        }
        if multi_indices(order, present) > MAX_TAYLOR_DERIVATIVES {
            return self.series_by_scaling(vars, order);
        }
        let at_zero: BTreeMap<Symbol, Expr> =
            vars.iter().map(|v| (v.clone(), Expr::zero())).collect();
        let mut terms = Vec::new();
        // (derivative, index of the last variable it was taken by, multi-index)
        let mut stack = vec![(self.clone(), 0usize, vec![0u32; vars.len()])];
        while let Some((g, first, alpha)) = stack.pop() {
            let c = g.subs(&at_zero);
            if c.is_undefined() {
                return Err(OpError::NotAnalytic(self.to_string()));
            }
            let degree: u32 = alpha.iter().sum();
            if !c.is_zero() {
                let mut factors = vec![c];
                // alpha! = the product of the factorials of its entries, in machine words
                // while it fits (it does up to order 20).
                let small = alpha
                    .iter()
                    .flat_map(|&k| 2..=u64::from(k))
                    .try_fold(1u64, u64::checked_mul);
                for (v, &k) in vars.iter().zip(&alpha) {
                    if k > 0 {
                        factors.push(Expr::powi(&Expr::sym(v.clone()), i64::from(k)));
                    }
                }
                factors.push(match small.and_then(|f| i64::try_from(f).ok()) {
                    Some(f) => Expr::ratio(1, f),
                    None => {
                        let factorial: BigInt = alpha
                            .iter()
                            .flat_map(|&k| 2..=k)
                            .map(BigInt::from)
                            .product();
                        Expr::num(Rational::new(BigInt::from(1), factorial))
                    }
                });
                terms.push(Expr::mul(factors));
            }
            if degree == order {
                continue;
            }
            for (j, v) in vars.iter().enumerate().skip(first) {
                if !g.contains(v) {
                    continue;
                }
                let dg = g.diff(v)?;
                if dg.is_zero() {
                    continue;
                }
                let mut next = alpha.clone();
                next[j] += 1;
                stack.push((dg, j, next));
            }
        }
        Ok(self.checked_by_scaling(Expr::add(terms).expand(), vars, order))
    }

    /// `direct`, the Taylor polynomial of the value, compared in debug builds with the one by
    /// [`Expr::series_by_scaling`].
    fn checked_by_scaling(&self, direct: Expr, vars: &[Symbol], order: u32) -> Expr {
        #[cfg(debug_assertions)]
        if let Ok(scaled) = self.series_by_scaling(vars, order) {
            debug_assert_eq!(direct, scaled, "Taylor polynomial of {self:?}");
        }
        #[cfg(not(debug_assertions))]
        let _ = (vars, order);
        direct
    }

    /// The Taylor polynomial by the other route (for many variables or a high order, and to
    /// check the direct one in debug builds): each variable `v` is scaled as `eps * v`, the
    /// result is expanded in `eps` to `order`, and `eps` is set back to 1.
    fn series_by_scaling(&self, vars: &[Symbol], order: u32) -> Result<Expr, OpError> {
        let eps = Symbol::new("\u{3b5}");
        let eps_e = Expr::sym(eps.clone());
        let scale: BTreeMap<Symbol, Expr> = vars
            .iter()
            .map(|v| (v.clone(), Expr::mul([eps_e.clone(), Expr::sym(v.clone())])))
            .collect();
        let mut f = self.subs(&scale);
        let at_zero: BTreeMap<Symbol, Expr> = [(eps.clone(), Expr::zero())].into_iter().collect();
        let mut terms = Vec::new();
        let mut factorial = BigInt::from(1);
        for k in 0..=order {
            if k > 0 {
                f = f.diff(&eps)?;
                factorial *= BigInt::from(k);
            }
            let c = f.subs(&at_zero);
            if c.is_undefined() {
                return Err(OpError::NotAnalytic(self.to_string()));
            }
            terms.push(Expr::mul([
                Expr::num(Rational::new(BigInt::from(1), factorial.clone())),
                c,
            ]));
        }
        Ok(Expr::add(terms).expand())
    }
}

/// The most partial derivatives [`Expr::series`] takes one by one (see there).
const MAX_TAYLOR_DERIVATIVES: u64 = 64;

/// `C(order + m, m)`, the number of multi-indices of `m` variables with a sum of at most
/// `order` (saturating).
pub(super) fn multi_indices(order: u32, m: usize) -> u64 {
    let mut c: u64 = 1;
    for i in 1..=m as u64 {
        c = c.saturating_mul(u64::from(order) + i) / i;
    }
    c
}

//! An upper bound on the size of [`Expr::expand`]'s result, computed without expanding, so
//! that the model layer can refuse an expression such as `(a+b+c+d)^60` before anything tries
//! to multiply it out.

use super::{Expr, Node};
use num_traits::{Signed, ToPrimitive};

/// The bound of one subexpression.
#[derive(Clone, Copy)]
struct Bound {
    /// At most this many terms in the expanded value.
    terms: u64,
    /// At most this many terms in any sum of the expanded value, the value itself included
    /// (arguments of functions, bases and exponents of powers that stay powers).
    largest: u64,
}

impl Expr {
    /// An upper bound, in saturating `u64` arithmetic, on the number of terms of the largest
    /// sum in `self.expand()`: the value itself, or a function's argument, or a base or
    /// exponent left unexpanded. It walks the tree once and expands nothing:
    ///
    /// - a number, `pi` or a symbol: 1;
    /// - a sum: the sum of its terms' bounds; a product: the product of its factors' bounds;
    /// - a power `u^e`: with `k` the positive part of `e`'s numeric term rounded up (`k = n`
    ///   for an integer power `n`), the number of monomials of degree `k` in `b` terms,
    ///   `C(b + k - 1, k)`, where `b` bounds `u` (for a product `u`, the product of its
    ///   factors' such bounds). This also covers powers that `expand` leaves alone (`u^65`,
    ///   `sqrt(u)`, `u^x`), since a product of such powers of one sum can merge into an
    ///   integer power that it does multiply out (`sqrt(u)*sqrt(u) = u`);
    /// - a function application: 1 term, its argument bounded on its own.
    pub fn expanded_terms_bound(&self) -> u64 {
        bound(self).largest
    }
}

impl Expr {
    /// An upper bound, in saturating `u64` arithmetic, on the number of terms of the largest
    /// sum that bringing `self` over a common denominator (`together`, `as_numer_denom`,
    /// `is_identically_zero`) builds before it cancels, and of every sum that `expand` builds
    /// ([`Expr::expanded_terms_bound`] is part of it). A sum of fractions `n_i / d_i` has the
    /// numerator `sum n_i prod_{j != i} d_j`, so ten sums `1/(a_i + b_i)` give 10 * 2^9 terms
    /// although each is small; an integer power `u^-k` moves `u^k` into the denominator.
    /// Powers with other exponents and function applications count as single terms, with
    /// their bases and arguments bounded on their own.
    pub fn combined_terms_bound(&self) -> u64 {
        frac(self).largest.max(self.expanded_terms_bound())
    }
}

/// Bounds on the numerator's and the denominator's number of terms over a common
/// denominator, and on the largest sum built on the way.
#[derive(Clone, Copy)]
struct Frac {
    num: u64,
    den: u64,
    largest: u64,
}

fn frac(e: &Expr) -> Frac {
    let atom = |largest: u64| Frac {
        num: 1,
        den: 1,
        largest,
    };
    match e.node() {
        Node::Num(_) | Node::Pi | Node::Sym(_) => atom(1),
        Node::Func(_, u) => atom(frac(u).largest),
        Node::Mul(fs) => fs.iter().map(frac).fold(
            Frac {
                num: 1,
                den: 1,
                largest: 1,
            },
            |acc, f| {
                let num = acc.num.saturating_mul(f.num);
                let den = acc.den.saturating_mul(f.den);
                Frac {
                    num,
                    den,
                    largest: acc.largest.max(f.largest).max(num).max(den),
                }
            },
        ),
        Node::Add(ts) => {
            let parts: Vec<Frac> = ts.iter().map(frac).collect();
            let den = parts.iter().fold(1u64, |acc, f| acc.saturating_mul(f.den));
            // The product of the other denominators, from running products on both sides
            // (saturated products cannot be divided out).
            let mut after = vec![1u64; parts.len() + 1];
            for (i, f) in parts.iter().enumerate().rev() {
                after[i] = after[i + 1].saturating_mul(f.den);
            }
            let (mut num, mut before) = (0u64, 1u64);
            for (f, rest) in parts.iter().zip(&after[1..]) {
                let others = before.saturating_mul(*rest);
                num = num.saturating_add(f.num.saturating_mul(others));
                before = before.saturating_mul(f.den);
            }
            let largest = parts.iter().map(|f| f.largest).max().unwrap_or(1);
            Frac {
                num,
                den,
                largest: largest.max(num).max(den),
            }
        }
        Node::Pow(b, x) => {
            let fb = frac(b);
            let fx = frac(x);
            let inner = fb.largest.max(fx.largest);
            match x
                .as_num()
                .filter(|q| q.is_integer())
                .and_then(|q| q.to_integer().to_i64())
            {
                Some(k) => {
                    let n = k.unsigned_abs();
                    let (num, den) = if k >= 0 {
                        (fb.num, fb.den)
                    } else {
                        (fb.den, fb.num)
                    };
                    let (num, den) = (monomials(num, n), monomials(den, n));
                    Frac {
                        num,
                        den,
                        largest: inner.max(num).max(den),
                    }
                }
                None => atom(inner),
            }
        }
    }
}

fn bound(e: &Expr) -> Bound {
    match e.node() {
        Node::Num(_) | Node::Pi | Node::Sym(_) => Bound {
            terms: 1,
            largest: 1,
        },
        Node::Add(ts) => combine(ts, 0, u64::saturating_add),
        Node::Mul(fs) => combine(fs, 1, u64::saturating_mul),
        Node::Pow(base, exp) => {
            let b = bound(base);
            let x = bound(exp);
            let terms = power_terms(base, b.terms, merge_degree(exp));
            Bound {
                terms,
                largest: terms.max(b.largest).max(x.largest),
            }
        }
        Node::Func(_, arg) => Bound {
            terms: 1,
            largest: bound(arg).largest,
        },
    }
}

/// Terms combined with `op` from `init`; the largest sum is this one or one inside.
fn combine(children: &[Expr], init: u64, op: fn(u64, u64) -> u64) -> Bound {
    let mut terms = init;
    let mut largest = 1;
    for c in children {
        let b = bound(c);
        terms = op(terms, b.terms);
        largest = largest.max(b.largest);
    }
    Bound {
        terms,
        largest: largest.max(terms),
    }
}

/// The bound of `base^k` multiplied out, where `base` has at most `terms` terms.
fn power_terms(base: &Expr, terms: u64, k: u64) -> u64 {
    if k == 0 {
        return 1;
    }
    match base.node() {
        // (f g)^k = f^k g^k: each factor on its own is tighter than the product's terms.
        Node::Mul(fs) => fs.iter().fold(1, |acc, f| {
            acc.saturating_mul(power_terms(f, bound(f).terms, k))
        }),
        _ => monomials(terms, k),
    }
}

/// The degree up to which powers of one base with exponent `e` can combine with others into a
/// power that `expand` multiplies out: the positive part of the numeric term of `e`, rounded
/// up (the symbolic parts of exponents can cancel, their numeric terms add up).
fn merge_degree(e: &Expr) -> u64 {
    let numeric = match e.node() {
        Node::Num(q) => Some(q),
        Node::Add(ts) => ts.iter().find_map(Expr::as_num),
        _ => None,
    };
    match numeric {
        Some(q) if q.is_positive() => q.ceil().to_integer().to_u64().unwrap_or(u64::MAX),
        _ => 0,
    }
}

/// `C(b + k - 1, k)`, the number of monomials of degree `k` in `b` variables, saturating.
fn monomials(b: u64, k: u64) -> u64 {
    if b <= 1 || k == 0 {
        return 1;
    }
    // C(n, r) with n = b + k - 1 and r = min(k, b - 1); each step is C(n - r + i, i).
    let n = u128::from(b) + u128::from(k) - 1;
    let r = u128::from(k.min(b - 1));
    let mut c: u128 = 1;
    let mut i: u128 = 1;
    while i <= r {
        // Every step at least doubles c (n - r >= r), so this ends within 64 steps.
        match c.checked_mul(n - r + i) {
            Some(v) => c = v / i,
            None => return u64::MAX,
        }
        if c >= u128::from(u64::MAX) {
            return u64::MAX;
        }
        i += 1;
    }
    u64::try_from(c).unwrap_or(u64::MAX)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::expr::{Func, Rational};
    use proptest::prelude::*;

    fn v(name: &str) -> Expr {
        Expr::var(name)
    }

    /// The number of terms of the largest sum anywhere in `e` (the value itself included).
    fn largest_sum(e: &Expr) -> u64 {
        let own = e.terms().len() as u64;
        let inner = match e.node() {
            Node::Num(_) | Node::Pi | Node::Sym(_) => 0,
            Node::Add(cs) | Node::Mul(cs) => cs.iter().map(largest_sum).max().unwrap_or(0),
            Node::Pow(b, x) => largest_sum(b).max(largest_sum(x)),
            Node::Func(_, u) => largest_sum(u),
        };
        own.max(inner)
    }

    #[test]
    fn binomials() {
        assert_eq!(monomials(1, 100), 1);
        assert_eq!(monomials(5, 0), 1);
        assert_eq!(monomials(2, 40), 41);
        assert_eq!(monomials(4, 60), 39_711);
        assert_eq!(monomials(3, 2), 6);
        assert_eq!(monomials(1000, 1000), u64::MAX);
        assert_eq!(monomials(u64::MAX, u64::MAX), u64::MAX);
        assert_eq!(monomials(u64::MAX, 1), u64::MAX);
        assert_eq!(monomials(2, u64::MAX), u64::MAX);
    }

    #[test]
    fn examples() {
        let (a, b, c, d, x, y) = (v("a"), v("b"), v("c"), v("d"), v("x"), v("y"));
        let sum4 = Expr::add([a.clone(), b.clone(), c, d]);
        let big = Expr::pow(sum4, Expr::int(60));
        assert_eq!(big.expanded_terms_bound(), 39_711);
        let two = Expr::mul([
            Expr::pow(Expr::add([x.clone(), a]), Expr::int(40)),
            Expr::pow(Expr::add([y.clone(), b]), Expr::int(40)),
        ]);
        assert_eq!(two.expanded_terms_bound(), 41 * 41);
        assert_eq!(two.expand().terms().len(), 41 * 41);
        // Inside a function the argument counts, the application is one term.
        let inner = Expr::func(Func::Cos, Expr::pow(Expr::add([x, y]), Expr::int(3)));
        let outer = Expr::add([inner.clone(), Expr::one()]);
        assert_eq!(outer.expanded_terms_bound(), 4);
        assert_eq!(largest_sum(&outer.expand()), 4);
        assert_eq!(Expr::int(7).expanded_terms_bound(), 1);
    }

    #[test]
    fn merging_radicals_are_covered() {
        // (sqrt(u) + 1)^2 = u + 2 sqrt(u) + 1, with u a sum of three terms.
        let u = Expr::add([v("a"), v("b"), v("c")]);
        let e = Expr::pow(Expr::add([Expr::sqrt(u), Expr::one()]), Expr::int(2));
        assert!(e.expanded_terms_bound() >= largest_sum(&e.expand()));
        // u^x * u^(1-x) = u.
        let u = Expr::add([v("a"), v("b")]);
        let x = v("x");
        let e = Expr::mul([
            Expr::add([Expr::pow(u.clone(), x.clone()), Expr::one()]),
            Expr::add([Expr::pow(u, Expr::sub(&Expr::one(), &x)), Expr::one()]),
        ]);
        assert!(e.expanded_terms_bound() >= largest_sum(&e.expand()));
    }

    /// Random small expressions, built through the smart constructors.
    fn expr() -> impl Strategy<Value = Expr> {
        let leaf = prop_oneof![
            (-3i64..4).prop_map(Expr::int),
            Just(Expr::pi()),
            prop::sample::select(vec!["a", "b", "c", "x"]).prop_map(Expr::var),
        ];
        leaf.prop_recursive(4, 24, 4, |inner| {
            let exponent = prop_oneof![
                (-2i64..5).prop_map(Expr::int),
                prop::sample::select(vec![(1, 2), (3, 2), (-1, 2), (1, 3)])
                    .prop_map(|(n, d)| Expr::num(Rational::new(n.into(), d.into()))),
                Just(v("x")),
                Just(Expr::sub(&Expr::one(), &v("x"))),
            ];
            prop_oneof![
                prop::collection::vec(inner.clone(), 2..4).prop_map(Expr::add),
                prop::collection::vec(inner.clone(), 2..3).prop_map(Expr::mul),
                (inner.clone(), exponent).prop_map(|(b, e)| Expr::pow(b, e)),
                inner.clone().prop_map(Expr::sqrt),
                inner.prop_map(|u| Expr::func(Func::Sin, u)),
            ]
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]

        /// The bound is never below the real size of any sum in the expanded value.
        #[test]
        fn bound_is_an_upper_bound(e in expr()) {
            let bound = e.expanded_terms_bound();
            prop_assume!(bound <= 5_000);
            let real = largest_sum(&e.expand());
            prop_assert!(bound >= real, "{e}: bound {bound}, expanded {real}");
        }

        /// The common-denominator bound is never below the numerator and denominator that
        /// `as_numer_denom` returns.
        #[test]
        fn combined_bound_is_an_upper_bound(e in expr()) {
            let bound = e.combined_terms_bound();
            prop_assume!(bound <= 5_000);
            let (n, d) = e.as_numer_denom();
            let real = largest_sum(&n).max(largest_sum(&d.expand()));
            prop_assert!(bound >= real, "{e}: bound {bound}, over one denominator {real}");
        }

        /// Sums of fractions with distinct denominators, whose numerator is a product sum.
        #[test]
        fn sums_of_fractions(n in 1usize..6, k in 1i64..4) {
            let names = ["a", "b", "c", "d", "e", "f", "g", "h", "i", "j", "k", "l"];
            let e = Expr::add((0..n).map(|i| {
                let d = Expr::add([v(names[2 * i]), v(names[2 * i + 1])]);
                Expr::pow(d, Expr::int(-k))
            }));
            let (num, den) = e.as_numer_denom();
            let real = largest_sum(&num).max(largest_sum(&den.expand()));
            prop_assert!(e.combined_terms_bound() >= real, "{e}");
        }

        /// Products and powers of sums, where the bound matters.
        #[test]
        fn powers_of_sums(
            n in 1usize..5,
            k in 0i64..7,
            m in 1usize..4,
            j in 0i64..5,
        ) {
            let names = ["a", "b", "c", "d", "x"];
            let s1 = Expr::add(names[..n].iter().map(|s| v(s)).chain([Expr::one()]));
            let s2 = Expr::add(names[names.len() - m..].iter().map(|s| v(s)).chain([Expr::int(2)]));
            let e = Expr::mul([Expr::pow(s1, Expr::int(k)), Expr::pow(s2, Expr::int(j))]);
            let real = largest_sum(&e.expand());
            prop_assert!(e.expanded_terms_bound() >= real, "{e}");
        }

        /// Sums of powers of one shared sum, whose products merge (`sqrt(u)*sqrt(u) = u`,
        /// `u^x*u^(1-x) = u`, `u^65*u^-64 = u`) into powers that `expand` multiplies out.
        #[test]
        fn merging_powers(
            n in 2usize..4,
            exps in prop::collection::vec(0usize..8, 2..4),
            consts in prop::collection::vec(1i64..3, 4),
        ) {
            let u = Expr::add(["a", "b", "c"][..n].iter().map(|s| v(s)));
            let x = v("x");
            let exponent = |i: usize| match i {
                0 => Expr::ratio(1, 2),
                1 => Expr::ratio(3, 2),
                2 => Expr::ratio(-1, 2),
                3 => x.clone(),
                4 => Expr::sub(&Expr::one(), &x),
                5 => Expr::int(65),
                6 => Expr::int(-64),
                _ => Expr::add([x.clone(), Expr::int(2)]),
            };
            let e = Expr::mul(exps.iter().zip(&consts).map(|(&i, &c)| {
                Expr::add([Expr::pow(u.clone(), exponent(i)), Expr::int(c)])
            }));
            let real = largest_sum(&e.expand());
            prop_assert!(e.expanded_terms_bound() >= real, "{e}");
        }
    }
}

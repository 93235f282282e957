//! Canonical-form checks, one line a case, built with the constructors (no parser here).

use super::*;

fn x() -> Expr {
    Expr::var("x")
}
fn y() -> Expr {
    Expr::var("y")
}
fn n(k: i64) -> Expr {
    Expr::int(k)
}
fn q(a: i64, b: i64) -> Expr {
    Expr::ratio(a, b)
}

#[track_caller]
fn same(a: Expr, b: Expr) {
    assert_eq!(a.node(), b.node());
}

#[test]
fn numbers_fold() {
    same(n(2) + n(3), n(5));
    same(q(1, 2) + q(1, 3), q(5, 6));
    same(n(6) * q(1, 4), q(3, 2));
    same(Expr::powi(&q(2, 3), -2), q(9, 4));
    same(n(7) - n(7), n(0));
}

#[test]
fn like_terms_collect_and_zeros_drop() {
    same(x() + x(), n(2) * x());
    same(x() - x(), n(0));
    same(x() * x(), Expr::powi(&x(), 2));
    same(x() * Expr::powi(&x(), -1), n(1));
    same(n(3) * x() + y() - n(2) * x(), x() + y());
    same((x() + y()) + (n(1) + x()), n(1) + n(2) * x() + y());
    same(n(0) * x(), n(0));
    same(n(1) * x(), x());
}

#[test]
fn order_is_independent_of_construction() {
    same(x() + y(), y() + x());
    same(x() * y() * n(3), n(3) * y() * x());
    same(
        Expr::add([Expr::sin(x()), y(), n(4), Expr::powi(&x(), 2)]),
        Expr::add([n(4), Expr::powi(&x(), 2), y(), Expr::sin(x())]),
    );
}

#[test]
fn numbers_distribute_over_sums() {
    same(n(2) * (x() + y()), n(2) * x() + n(2) * y());
    same(-(x() - y()), y() - x());
}

#[test]
fn radicals_lose_square_factors() {
    same(Expr::sqrt(n(100)), n(10));
    same(Expr::sqrt(q(553, 25)), Expr::sqrt(n(553)) / n(5));
    same(Expr::sqrt(n(8)), n(2) * Expr::sqrt(n(2)));
    same(Expr::sqrt(n(2)) * Expr::sqrt(n(2)), n(2));
    same(Expr::sqrt(n(2)) * Expr::sqrt(n(3)), Expr::sqrt(n(6)));
    same(Expr::sqrt(q(1, 2)), Expr::sqrt(n(2)) / n(2));
    same(Expr::pow(n(8), q(1, 3)), n(2));
    same(Expr::pow(n(4), q(3, 2)), n(8));
    same(Expr::sqrt(n(4) * x()), n(2) * Expr::sqrt(x()));
}

#[test]
fn powers_of_powers() {
    same(Expr::powi(&Expr::powi(&x(), 2), 3), Expr::powi(&x(), 6));
    same(Expr::powi(&Expr::sqrt(x()), 2), x());
    same(Expr::pow(Expr::sqrt(x()), q(1, 2)), Expr::pow(x(), q(1, 4)));
    // (x^2)^(1/2) = |x| is not x: it stays.
    let r = Expr::sqrt(Expr::powi(&x(), 2));
    assert!(matches!(r.node(), Node::Pow(_, _)));
    assert_ne!(r, x());
    same(Expr::powi(&(n(2) * x()), 2), n(4) * Expr::powi(&x(), 2));
}

#[test]
fn trigonometric_values_and_parity() {
    same(Expr::sin(n(0)), n(0));
    same(Expr::cos(n(0)), n(1));
    same(Expr::sin(-x()), -Expr::sin(x()));
    same(Expr::cos(-x()), Expr::cos(x()));
    same(Expr::sin(y() - x()), -Expr::sin(x() - y()));
    same(Expr::sin(Expr::pi()), n(0));
    same(Expr::cos(Expr::pi()), n(-1));
    same(Expr::sin(Expr::pi() / n(2)), n(1));
    same(Expr::cos(n(4) * Expr::pi()), n(1));
    same(Expr::func(Func::Exp, n(0)), n(1));
    same(Expr::func(Func::Tan, -x()), -Expr::func(Func::Tan, x()));
}

#[test]
fn negative_form_is_exclusive() {
    for e in [
        x() - y(),
        y() - x(),
        n(3) - x(),
        -n(2) * x() * y(),
        x() + n(2),
    ] {
        assert_ne!(
            e.is_negative_form(),
            (-&e).is_negative_form(),
            "{:?}",
            e.node()
        );
    }
}

#[test]
fn expand_multiplies_out() {
    let e = Expr::powi(&(x() + n(1)), 2).expand();
    same(e, Expr::powi(&x(), 2) + n(2) * x() + n(1));
    let e = ((x() + y()) * (x() - y())).expand();
    same(e, Expr::powi(&x(), 2) - Expr::powi(&y(), 2));
    let e = (Expr::sin(x() * (n(1) + y())) * (n(1) + x())).expand();
    same(
        e,
        Expr::sin(x() + x() * y()) + x() * Expr::sin(x() + x() * y()),
    );
}

#[test]
fn polynomial_collects_coefficients() {
    let xpp = Symbol::with_primes("x", 2);
    let e = Expr::var("m") * Expr::sym(xpp.clone()) + Expr::var("k") * x() - Expr::var("F");
    let p = e.polynomial_in(&Symbol::new("x")).expect("polynomial");
    same(p.coeff(1), Expr::var("k"));
    same(
        p.coeff(0),
        Expr::var("m") * Expr::sym(xpp.clone()) - Expr::var("F"),
    );
    assert_eq!(p.degree(), 1);
    let bad = Expr::sin(x()) + x();
    assert!(bad.polynomial_in(&Symbol::new("x")).is_err());
}

#[test]
fn common_denominators_cancel() {
    let e = n(1) / x() + n(1) / y();
    let (num, den) = e.as_numer_denom();
    same(num, x() + y());
    same(den, x() * y());
    // (x^2 y + x y) / (x y^2) = (x + 1) / y
    let e = (Expr::powi(&x(), 2) * y() + x() * y()) / (x() * Expr::powi(&y(), 2));
    same(e.together(), (x() + n(1)) / y());
    // identical factors: (2a - 2b)/(a - b) = 2
    let a = Expr::var("a");
    let b = Expr::var("b");
    same(((n(2) * &a - n(2) * &b) / (&a - &b)).together(), n(2));
    // the resonance residual: X (w^2 - v^2) - f with X = f/(w^2 - v^2)
    let (w, v, f) = (Expr::var("w"), Expr::var("v"), Expr::var("f"));
    let d = Expr::powi(&w, 2) - Expr::powi(&v, 2);
    let r = &f / &d * Expr::powi(&w, 2) - &f / &d * Expr::powi(&v, 2) - &f;
    assert!(r.is_identically_zero());
    // nested: 1/(k/m - v^2) * (k - m v^2) / m = 1
    let (k, m) = (Expr::var("k"), Expr::var("m"));
    let inner = &k / &m - Expr::powi(&v, 2);
    let r = (&k - &m * Expr::powi(&v, 2)) / &m / inner - n(1);
    assert!(r.is_identically_zero());
    assert!(!(x() - y()).is_identically_zero());
    // A sum that reappears times a number (40*(553 - 400 pi^2) is distributed when built)
    // still shares its factor: ((7/40 - 500/s) c - 7/40 c + 500 c/s) = 0.
    let s = n(553) - n(400) * Expr::powi(&Expr::pi(), 2);
    let c = Expr::cos(x());
    let r = (q(7, 40) - n(500) / &s) * &c - q(7, 40) * &c + n(500) * &c / &s;
    assert!(r.is_identically_zero());
    let (_, den) = ((n(1) / &s) + q(1, 40)).as_numer_denom();
    same(den, n(40) * (n(400) * Expr::powi(&Expr::pi(), 2) - n(553)));
}

#[test]
fn derivatives() {
    let xs = Symbol::new("x");
    same(
        Expr::sin(Expr::powi(&x(), 2)).diff(&xs).expect("diff"),
        n(2) * x() * Expr::cos(Expr::powi(&x(), 2)),
    );
    same(
        Expr::sqrt(x()).diff(&xs).expect("diff"),
        Expr::pow(x(), q(-1, 2)) / n(2),
    );
    assert!(Expr::pow(x(), x()).diff(&xs).is_err());
    let xp = Expr::sym(Symbol::with_primes("x", 1));
    let xpp = Expr::sym(Symbol::with_primes("x", 2));
    same(x().diff_t("x").expect("diff"), xp.clone());
    same(
        Expr::powi(&xp, 2).diff_t("x").expect("diff"),
        n(2) * &xp * &xpp,
    );
    same(
        Expr::cos(Expr::var("w") * Expr::time())
            .diff_t("x")
            .expect("diff"),
        -Expr::var("w") * Expr::sin(Expr::var("w") * Expr::time()),
    );
}

#[test]
fn series_linearises() {
    let th = Symbol::new("theta");
    let t = Expr::sym(th.clone());
    same(
        Expr::sin(t.clone())
            .series(std::slice::from_ref(&th), 1)
            .expect("series"),
        t.clone(),
    );
    same(
        Expr::cos(t.clone())
            .series(std::slice::from_ref(&th), 1)
            .expect("series"),
        n(1),
    );
    same(
        (Expr::sin(t.clone()) * Expr::cos(t.clone()))
            .series(std::slice::from_ref(&th), 1)
            .expect("series"),
        t.clone(),
    );
    same(
        Expr::cos(t.clone())
            .series(std::slice::from_ref(&th), 2)
            .expect("series"),
        n(1) - Expr::powi(&t, 2) / n(2),
    );
    let tp = Symbol::with_primes("theta", 1);
    let e = Expr::sin(t.clone()) * Expr::powi(&Expr::sym(tp.clone()), 2) + Expr::sym(tp.clone());
    same(
        e.series(&[th.clone(), tp.clone()], 1).expect("series"),
        Expr::sym(tp),
    );
    assert!((n(1) / t.clone()).series(&[th], 1).is_err());
}

/// Joint Taylor polynomials with mixed terms, against the known expansions: the mixed
/// partial derivatives are each taken once and divided by `alpha!`.
#[test]
fn series_is_joint_in_several_variables() {
    let (x, y) = (Symbol::new("x"), Symbol::new("y"));
    let (xe, ye) = (Expr::sym(x.clone()), Expr::sym(y.clone()));
    let vars = [x.clone(), y.clone()];
    // cos(x) exp(y) = 1 + y + y^2/2 - x^2/2 + ... to total degree 2.
    same(
        (Expr::cos(xe.clone()) * Expr::func(Func::Exp, ye.clone()))
            .series(&vars, 2)
            .expect("series"),
        (n(1) + ye.clone() + Expr::powi(&ye, 2) / n(2) - Expr::powi(&xe, 2) / n(2)).expand(),
    );
    // sin(x + y) = (x + y) - (x + y)^3/6 + ... to total degree 3 (the mixed terms x^2 y / 2
    // and x y^2 / 2 need the divisions by 2! 1!).
    let s = xe.clone() + ye.clone();
    same(
        Expr::sin(s.clone()).series(&vars, 3).expect("series"),
        (s.clone() - Expr::powi(&s, 3) / n(6)).expand(),
    );
    // exp(x y) = 1 + x y + x^2 y^2 / 2 + ...: degree 3 keeps only 1 + x y.
    same(
        Expr::func(Func::Exp, xe.clone() * ye.clone())
            .series(&vars, 3)
            .expect("series"),
        n(1) + xe.clone() * ye.clone(),
    );
    // Order 0 is the value at 0; a variable the value lacks changes nothing.
    same(
        Expr::cos(xe.clone() + n(1))
            .series(&vars, 0)
            .expect("series"),
        Expr::cos(n(1)),
    );
    // Five variables to order 5 have 252 multi-indices, more than are taken one by one:
    // the route by scaling gives sin(s) = s - s^3/6 + s^5/120 for their sum s.
    let five: Vec<Symbol> = ["a", "b", "c", "d", "e"]
        .iter()
        .map(|v| Symbol::new(v))
        .collect();
    let s = Expr::add(five.iter().cloned().map(Expr::sym));
    same(
        Expr::sin(s.clone()).series(&five, 5).expect("series"),
        (s.clone() - Expr::powi(&s, 3) / n(6) + Expr::powi(&s, 5) / n(120)).expand(),
    );
}

#[test]
fn evaluation_errors_are_values() {
    let env: BTreeMap<Symbol, f64> = [(Symbol::new("x"), 0.0)].into_iter().collect();
    assert_eq!((n(1) / x()).eval_f64(&env), Err(EvalError::DivisionByZero));
    assert_eq!(
        y().eval_f64(&env),
        Err(EvalError::UnknownSymbol("y".to_string()))
    );
    assert_eq!((x() + n(2)).eval_f64(&env), Ok(2.0));
    let z = Expr::pow(n(0), n(-1));
    assert!(z.is_undefined());
    assert_eq!(z.eval_f64(&env), Err(EvalError::DivisionByZero));
}

#[test]
fn constants_have_a_finite_value_or_none() {
    assert_eq!(Expr::sqrt(n(2)).to_f64(), Some(std::f64::consts::SQRT_2));
    assert_eq!(
        (Expr::pi() * n(3) / n(4)).to_f64(),
        Some(0.75 * std::f64::consts::PI)
    );
    // A symbol, a division by zero, and a value beyond f64 have none.
    assert_eq!((x() + n(1)).to_f64(), None);
    assert_eq!(Expr::pow(n(0), n(-1)).to_f64(), None);
    assert_eq!(Expr::pow(n(10), n(400)).to_f64(), None);
}

#[test]
fn complex_evaluation() {
    use num_complex::Complex64;
    let env: BTreeMap<Symbol, Complex64> = [(Symbol::new("x"), Complex64::new(0.0, 1.0))]
        .into_iter()
        .collect();
    let v = Expr::powi(&x(), 2).eval_complex(&env).expect("eval");
    assert!((v - Complex64::new(-1.0, 0.0)).norm() < 1e-15);
}

/// Found by the `simplify` fuzz target: `sin(pi)/sin(pi)` is 0 * 0^-1, which must stay a
/// visible division by zero rather than become 0.
#[test]
fn zero_times_a_division_by_zero_stays_undefined() {
    let zero_inv = Expr::pow(Expr::zero(), Expr::int(-1));
    let x = Expr::var("x");
    for e in [
        Expr::mul([Expr::zero(), zero_inv.clone()]),
        Expr::mul([Expr::sin(Expr::pi()), x.clone(), zero_inv.clone()]),
        Expr::div(&Expr::sin(Expr::pi()), &Expr::sin(Expr::pi())),
    ] {
        assert!(e.is_undefined(), "{e}");
        assert!(e.eval_f64(&Default::default()).is_err(), "{e}");
    }
}

/// Found by the `simplify` fuzz target: a power that folds into another base
/// (`exp(-9)^2 = exp(-18)`) next to that base must be collected with it, not left as
/// `exp(-18)*exp(-18)`.
#[test]
fn a_power_folding_into_another_factor_is_collected() {
    let exp = |k: i64| Expr::func(Func::Exp, Expr::int(k));
    let product = Expr::mul([Expr::pow(exp(-9), Expr::int(2)), exp(-18)]);
    assert_eq!(product, exp(-36));
    let nine = Expr::pow(Expr::add([Expr::one(), exp(-9)]), Expr::int(9)).expand();
    for term in nine.terms() {
        let bases: Vec<Expr> = term.factors().iter().map(|f| f.split_pow().0).collect();
        let mut unique = bases.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(bases.len(), unique.len(), "{term}");
    }
}

/// Symbols order by name as strings do, whatever the padded prefixes say first: names
/// shorter and longer than the eight bytes of the prefix, sharing it, ending inside it, with
/// a zero byte, and beyond ASCII.
#[test]
fn symbols_order_by_name_as_strings_do() {
    let names = [
        "",
        "a",
        "a\0",
        "a\0b",
        "ab",
        "omega",
        "omega_n",
        "omega_n2",
        "omega_nn",
        "omega_n_1",
        "omega_n_10",
        "omega_n_2",
        "theta",
        "theta0",
        "x",
        "xx",
        "\u{3b5}",
        "\u{3b5}\u{3b5}",
        "zzzzzzzz",
        "zzzzzzzza",
        "zzzzzzz",
    ];
    for a in names {
        for b in names {
            for (pa, pb) in [(0, 0), (0, 1), (2, 1)] {
                let (sa, sb) = (Symbol::with_primes(a, pa), Symbol::with_primes(b, pb));
                let expected = a.cmp(b).then(pa.cmp(&pb));
                assert_eq!(sa.cmp(&sb), expected, "{a:?}{pa} vs {b:?}{pb}");
                assert_eq!(sa.derivative(pb).cmp(&sb), a.cmp(b), "{a:?} vs {b:?}");
            }
        }
    }
}

/// The number of multi-indices, against counting them.
#[test]
fn multi_indices_are_binomials() {
    for order in 0..6u32 {
        for m in 0..5usize {
            let count = (0..(order as usize + 1).pow(m as u32))
                .filter(|&i| {
                    let digits = (0..m)
                        .map(|j| i / (order as usize + 1).pow(j as u32) % (order as usize + 1));
                    digits.sum::<usize>() <= order as usize
                })
                .count();
            assert_eq!(
                super::calculus::multi_indices(order, m),
                count as u64,
                "{order} {m}"
            );
        }
    }
}

#[test]
fn symbols_keep_their_identity() {
    let xp = Expr::sym(Symbol::with_primes("x", 1));
    assert_eq!(xp, Expr::sym(Symbol::with_primes("x", 1)));
    // Primes and names keep symbols apart.
    assert_ne!(xp, x());
    assert_ne!(Expr::var("xx"), x());
    assert_eq!(Symbol::with_primes("x", 2).primes(), 2);
}

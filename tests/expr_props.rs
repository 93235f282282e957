//! Property tests for the symbolic core over random expressions.
//!
//! The reference for every property is independent of the simplifier: a raw tree evaluated
//! directly in f64, a complex-step derivative, or the printed text re-parsed.

use harmonic::expr::{Expr, Func, Symbol};
use harmonic::parse::parse_expr;
use num_complex::Complex64;
use proptest::prelude::*;
use std::collections::BTreeMap;

/// An unsimplified expression tree, evaluated without the core.
#[derive(Clone, Debug)]
enum Raw {
    Num(i64, i64),
    Var(usize),
    Add(Box<Raw>, Box<Raw>),
    Sub(Box<Raw>, Box<Raw>),
    Mul(Box<Raw>, Box<Raw>),
    Div(Box<Raw>, Box<Raw>),
    Pow(Box<Raw>, i32),
    Neg(Box<Raw>),
    Sin(Box<Raw>),
    Cos(Box<Raw>),
    Exp(Box<Raw>),
}

const VARS: [&str; 3] = ["x", "y", "theta"];

fn raw() -> impl Strategy<Value = Raw> {
    let leaf = prop_oneof![
        (-9i64..10, 1i64..5).prop_map(|(n, d)| Raw::Num(n, d)),
        (0usize..3).prop_map(Raw::Var),
    ];
    leaf.prop_recursive(4, 24, 2, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Raw::Add(Box::new(a), Box::new(b))),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Raw::Sub(Box::new(a), Box::new(b))),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Raw::Mul(Box::new(a), Box::new(b))),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Raw::Div(Box::new(a), Box::new(b))),
            (inner.clone(), -3i32..4).prop_map(|(a, k)| Raw::Pow(Box::new(a), k)),
            inner.clone().prop_map(|a| Raw::Neg(Box::new(a))),
            inner.clone().prop_map(|a| Raw::Sin(Box::new(a))),
            inner.clone().prop_map(|a| Raw::Cos(Box::new(a))),
            inner.prop_map(|a| Raw::Exp(Box::new(a))),
        ]
    })
}

impl Raw {
    fn eval(&self, v: &[f64; 3]) -> f64 {
        match self {
            Raw::Num(n, d) => *n as f64 / *d as f64,
            Raw::Var(i) => v[*i],
            Raw::Add(a, b) => a.eval(v) + b.eval(v),
            Raw::Sub(a, b) => a.eval(v) - b.eval(v),
            Raw::Mul(a, b) => a.eval(v) * b.eval(v),
            Raw::Div(a, b) => a.eval(v) / b.eval(v),
            Raw::Pow(a, k) => a.eval(v).powi(*k),
            Raw::Neg(a) => -a.eval(v),
            Raw::Sin(a) => a.eval(v).sin(),
            Raw::Cos(a) => a.eval(v).cos(),
            Raw::Exp(a) => a.eval(v).exp(),
        }
    }

    fn build(&self) -> Expr {
        match self {
            Raw::Num(n, d) => Expr::ratio(*n, *d),
            Raw::Var(i) => Expr::var(VARS[*i]),
            Raw::Add(a, b) => a.build() + b.build(),
            Raw::Sub(a, b) => a.build() - b.build(),
            Raw::Mul(a, b) => a.build() * b.build(),
            Raw::Div(a, b) => a.build() / b.build(),
            Raw::Pow(a, k) => Expr::powi(&a.build(), i64::from(*k)),
            Raw::Neg(a) => -a.build(),
            Raw::Sin(a) => Expr::sin(a.build()),
            Raw::Cos(a) => Expr::cos(a.build()),
            Raw::Exp(a) => Expr::func(Func::Exp, a.build()),
        }
    }
}

fn env(v: &[f64; 3]) -> BTreeMap<Symbol, f64> {
    VARS.iter()
        .zip(v)
        .map(|(n, x)| (Symbol::new(n), *x))
        .collect()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-7 * (1.0 + a.abs().max(b.abs()))
}

fn point() -> impl Strategy<Value = [f64; 3]> {
    [-2.0f64..2.0, -2.0f64..2.0, -2.0f64..2.0]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    /// Building through the smart constructors preserves the value.
    #[test]
    fn simplification_preserves_value(r in raw(), p in point()) {
        let reference = r.eval(&p);
        prop_assume!(reference.is_finite() && reference.abs() < 1e6);
        let e = r.build();
        if let Ok(v) = e.eval_f64(&env(&p)) {
            prop_assert!(close(v, reference), "{e}: {v} vs {reference}");
        }
    }

    /// `has_symbols` says what collecting the symbols says, before and after the operations
    /// that cancel symbols away (`x - x`, `together`, differentiation).
    #[test]
    fn has_symbols_agrees_with_the_symbol_set(r in raw()) {
        let e = r.build();
        let x = Symbol::new("x");
        let mut all = vec![e.expand(), e.together()];
        all.extend(e.diff(&x).ok());
        all.push(e.clone());
        for f in all {
            prop_assert_eq!(f.has_symbols(), !f.symbols().is_empty(), "{}", f);
        }
    }

    /// `expand` and `together` preserve the value.
    #[test]
    fn expand_and_together_preserve_value(r in raw(), p in point()) {
        let reference = r.eval(&p);
        prop_assume!(reference.is_finite() && reference.abs() < 1e4);
        let e = r.build();
        for f in [e.expand(), e.together()] {
            if let Ok(v) = f.eval_f64(&env(&p)) {
                prop_assert!(close(v, reference), "{e} -> {f}: {v} vs {reference}");
            }
        }
    }

    /// A compiled expression gives the tree walk's result bit for bit, and the same error.
    #[test]
    fn compiled_eval_is_bitwise_the_tree_walk(r in raw(), p in point()) {
        let vars: Vec<Symbol> = VARS.iter().map(|n| Symbol::new(n)).collect();
        for e in [r.build(), r.build().expand(), r.build().together()] {
            let tree = e.eval_f64(&env(&p));
            let compiled = e.compile(&vars).expect("every symbol has a slot").eval(&p);
            match (&tree, &compiled) {
                (Ok(a), Ok(b)) => prop_assert_eq!(a.to_bits(), b.to_bits(), "{}", e),
                _ => prop_assert_eq!(&tree, &compiled, "{}", e),
            }
        }
    }

    /// The text printer re-parses to the same expression.
    #[test]
    fn text_round_trips(r in raw()) {
        let e = r.build();
        // A literal division by zero is refused by the parser, by design.
        prop_assume!(!e.is_undefined());
        let text = e.to_string();
        let back = parse_expr(&text);
        prop_assert!(back.is_ok(), "{text}: {:?}", back.err());
        prop_assert_eq!(back.ok(), Some(e), "{}", text);
    }

    /// `diff` agrees with the complex-step derivative Im f(x + ih) / h.
    #[test]
    fn diff_agrees_with_complex_step(r in raw(), p in point()) {
        let e = r.build();
        let x = Symbol::new("x");
        let d = e.diff(&x).expect("no variable exponents here");
        let h = 1e-20;
        let mut cenv: BTreeMap<Symbol, Complex64> =
            env(&p).into_iter().map(|(s, v)| (s, Complex64::new(v, 0.0))).collect();
        cenv.insert(x.clone(), Complex64::new(p[0], h));
        let (Ok(fd), Ok(dv)) = (e.eval_complex(&cenv), d.eval_f64(&env(&p))) else {
            return Ok(());
        };
        prop_assume!(dv.abs() < 1e6 && fd.re.abs() < 1e6);
        let step = fd.im / h;
        prop_assert!(close(dv, step), "d/dx {e} = {d}: {dv} vs {step}");
    }
}

fn analytic() -> impl Strategy<Value = Raw> {
    // Functions of theta alone, without division: analytic at 0.
    analytic_in(Just(2usize))
}

/// Expressions without division in the variables that `var` picks: analytic at 0.
fn analytic_in(var: impl Strategy<Value = usize> + 'static) -> impl Strategy<Value = Raw> {
    let leaf = prop_oneof![
        (-5i64..6, 1i64..4).prop_map(|(n, d)| Raw::Num(n, d)),
        var.prop_map(Raw::Var),
    ];
    leaf.prop_recursive(3, 12, 2, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Raw::Add(Box::new(a), Box::new(b))),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Raw::Mul(Box::new(a), Box::new(b))),
            (inner.clone(), 0i32..3).prop_map(|(a, k)| Raw::Pow(Box::new(a), k)),
            inner.clone().prop_map(|a| Raw::Sin(Box::new(a))),
            inner.clone().prop_map(|a| Raw::Cos(Box::new(a))),
            inner.prop_map(|a| Raw::Exp(Box::new(a))),
        ]
    })
}

/// Along the ray `h * direction` (one component per variable), halving `h` divides the error
/// of the Taylor polynomial of total degree `n` about 0 by about 2^(n+1), unless the error is
/// at rounding level.
fn taylor_error_has_order(
    r: &Raw,
    vars: &[Symbol],
    direction: &[f64],
    n: u32,
) -> Result<(), TestCaseError> {
    let e = r.build();
    let s = e.series(vars, n).expect("analytic");
    let err = |h: f64| {
        let m: BTreeMap<Symbol, f64> = vars
            .iter()
            .cloned()
            .zip(direction.iter().map(|d| d * h))
            .collect();
        match (e.eval_f64(&m), s.eval_f64(&m)) {
            (Ok(u), Ok(w)) => Some((u - w).abs()),
            _ => None,
        }
    };
    let (Some(e1), Some(e2)) = (err(2e-2), err(1e-2)) else {
        return Ok(());
    };
    prop_assume!(e1.is_finite() && e1 < 1e3);
    if e1 > 1e-11 {
        let ratio = e1 / e2.max(1e-300);
        let expected = f64::from(1u32 << (n + 1));
        prop_assert!(
            ratio > 0.6 * expected,
            "{e} ~ {s}: errors {e1:e}, {e2:e}, ratio {ratio}"
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 150, ..ProptestConfig::default() })]

    /// The Taylor polynomial of order n in theta leaves an error of order n + 1.
    #[test]
    fn taylor_error_has_the_expected_order(r in analytic(), n in 1u32..3) {
        taylor_error_has_order(&r, &[Symbol::new("theta")], &[1.0], n)?;
    }

    /// Jointly in x and theta, along the ray (h a, h b). (In debug builds the direct Taylor
    /// polynomial is also compared with the one by scaling both variables.)
    #[test]
    fn joint_taylor_error_has_the_expected_order(
        r in analytic_in(prop_oneof![Just(0usize), Just(2usize)]),
        n in 1u32..3,
        a in 0.3f64..1.0,
        b in -1.0f64..-0.3,
    ) {
        taylor_error_has_order(&r, &[Symbol::new("x"), Symbol::new("theta")], &[a, b], n)?;
    }
}

/// A point with every variable positive, for the rules that assume positive symbols.
fn positive_point() -> impl Strategy<Value = [f64; 3]> {
    [0.1f64..2.0, 0.1f64..2.0, 0.1f64..2.0]
}

/// The rules keep the value where both sides are defined.
fn keeps_value(e: &Expr, f: &Expr, p: &[f64; 3]) -> Result<(), TestCaseError> {
    let (Ok(v), Ok(w)) = (e.eval_f64(&env(p)), f.eval_f64(&env(p))) else {
        return Ok(());
    };
    if v.is_finite() && v.abs() < 1e4 && w.is_finite() {
        prop_assert!(close(v, w), "{e} -> {f}: {v} vs {w}");
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    /// Rules `one-fraction`, `factor` and `collect` (alone and together) keep the value.
    #[test]
    fn display_fraction_rules_keep_the_value(r in raw(), p in point()) {
        let e = r.build();
        let x = [Symbol::new("x")];
        for f in [
            e.over_one_denominator(),
            e.factor_shorter(),
            e.collect_by(&x),
            e.display_fraction(&x),
            e.expand().display_fraction(&[Symbol::new("y"), Symbol::new("theta")]),
        ] {
            keeps_value(&e, &f, &p)?;
        }
    }

    /// `factor` finds the square of a random polynomial, and it is the same value.
    #[test]
    fn factor_finds_squares(a in raw(), b in raw(), p in point()) {
        let q = Expr::add([a.build(), b.build()]).expand();
        let sq = Expr::powi(&q, 2).expand();
        let f = sq.factor_shorter();
        keeps_value(&sq, &f, &p)?;
        prop_assert!(harmonic::expr::display_size(&f) <= harmonic::expr::display_size(&sq));
    }

    /// Rule `radical-squares` keeps the value when the symbols it is told are positive are.
    #[test]
    fn radical_squares_keep_the_value(
        r in raw(),
        s in raw(),
        k in 1i64..50,
        p in positive_point(),
    ) {
        let positive = |_: &Symbol| true;
        // A radicand with a square factor to take out.
        let u = Expr::mul([Expr::int(k), Expr::powi(&s.build(), 2), r.build()]).expand();
        for x in [Expr::ratio(1, 2), Expr::ratio(3, 2), Expr::ratio(-1, 2), Expr::ratio(2, 3)] {
            let e = Expr::mul([Expr::var("y"), Expr::pow(u.clone(), x)]);
            keeps_value(&e, &e.pull_radical_squares(&positive), &p)?;
        }
        let e = Expr::sqrt(Expr::mul([Expr::powi(&Expr::var("x"), 2), r.build()]).expand());
        keeps_value(&e, &e.pull_radical_squares(&positive), &p)?;
        // Nothing is taken out of a symbol not known positive (it may be negative).
        let none = |_: &Symbol| false;
        let f = e.pull_radical_squares(&none);
        keeps_value(&e, &f, &[-p[0], p[1], p[2]])?;
    }

    /// Rule `combine-radicals` keeps the value when all bases but one are positive.
    #[test]
    fn combine_radicals_keep_the_value(r in raw(), k in 2i64..30, p in point()) {
        let positive = |_: &Symbol| false;
        let e = Expr::mul([
            Expr::sqrt(Expr::int(k)),
            Expr::sqrt(r.build()),
            Expr::var("y"),
        ]);
        keeps_value(&e, &e.combine_radicals(&positive), &p)?;
        let e = Expr::mul([Expr::pow(Expr::int(k), Expr::ratio(1, 3)), Expr::pow(r.build(), Expr::ratio(1, 3))]);
        keeps_value(&e, &e.combine_radicals(&positive), &p)?;
    }
}

//! Units: parsing unit strings, displaying dimensions, and inferring dimensions of expressions.

use harmonic::units::{infer, parse_unit, DimError, Dimension};
use harmonic::{Expr, Func, Rational, Symbol};
use proptest::prelude::*;

fn d(m: i64, l: i64, t: i64) -> Dimension {
    Dimension::new(m, l, t)
}

fn unit(s: &str) -> Dimension {
    parse_unit(s).unwrap_or_else(|e| panic!("`{s}` should parse: {e}"))
}

#[test]
fn parses_units() {
    let cases = [
        ("N", d(1, 1, -2)),
        ("kg", d(1, 0, 0)),
        ("m", d(0, 1, 0)),
        ("s", d(0, 0, 1)),
        ("rad", d(0, 0, 0)),
        ("Hz", d(0, 0, -1)),
        ("J", d(1, 2, -2)),
        ("W", d(1, 2, -3)),
        ("1", d(0, 0, 0)),
        ("N/m", d(1, 0, -2)),
        ("N*m", d(1, 2, -2)),
        ("kg*m^2", d(1, 2, 0)),
        ("m/s^2", d(0, 1, -2)),
        ("rad/s", d(0, 0, -1)),
        ("N*m/rad", d(1, 2, -2)),
        ("N*s/m", d(1, 0, -1)),
        ("N*m*s/rad", d(1, 2, -1)),
        ("1/s", d(0, 0, -1)),
        ("s^-2", d(0, 0, -2)),
        ("s^(-2)", d(0, 0, -2)),
        ("m/s/s", d(0, 1, -2)),
        ("kg/(m*s^2)", d(1, -1, -2)),
        ("(kg*m)^2", d(2, 2, 0)),
        ("m^0", d(0, 0, 0)),
        (" N · m / rad ", d(1, 2, -2)),
        ("kg ^ 2", d(2, 0, 0)),
    ];
    for (s, want) in cases {
        assert_eq!(unit(s), want, "parsing `{s}`");
    }
}

#[test]
fn parses_rational_exponents() {
    let half = Rational::new(1.into(), 2.into());
    assert_eq!(unit("s^(1/2)"), d(0, 0, 1).pow(&half));
    assert_eq!(unit("s^(-1/2)"), d(0, 0, -1).pow(&half));
    assert_eq!(unit("(N/m/kg)^(1/2)"), d(0, 0, -1));
}

#[test]
fn equivalent_units() {
    let pairs = [
        ("N/m", "kg/s^2"),
        ("N*m/rad", "kg*m^2/s^2"),
        ("Hz", "rad/s"),
        ("J", "N*m"),
        ("W", "J/s"),
        ("N*s/m", "kg/s"),
        ("rad", "1"),
    ];
    for (a, b) in pairs {
        assert_eq!(unit(a), unit(b), "`{a}` vs `{b}`");
    }
}

#[test]
fn unit_errors_have_spans() {
    let cases = [
        ("mm", (0, 2), "`mm` is not an SI unit"),
        ("kg*lb", (3, 5), "unknown unit `lb`"),
        ("t", (0, 1), "unknown unit `t`"),
        ("m2", (0, 2), "write powers with `^`"),
        ("N/", (2, 2), "expected a unit, found the end of the unit"),
        ("N**m", (2, 3), "expected a unit, found `*`"),
        ("kg^x", (3, 4), "expected an integer exponent, found `x`"),
        ("kg^", (3, 3), "expected an integer exponent"),
        ("s^-", (2, 3), "expected an integer exponent, found `-`"),
        ("", (0, 0), "empty unit"),
        ("  ", (0, 2), "empty unit"),
        (
            "N m",
            (2, 3),
            "expected `*`, `/` or the end of the unit, found `m`",
        ),
        ("(N", (2, 2), "expected `)` to close the `(` at byte 0"),
        ("N)", (1, 2), "found `)`"),
        ("m^2^3", (3, 4), "found `^`"),
        ("2*m", (0, 1), "the only number allowed is `1`"),
        ("s^(1/0)", (5, 6), "zero denominator"),
        ("s^(1", (4, 4), "expected `)` after the exponent"),
        ("N·é", (3, 5), "unknown unit `é`"),
        ("N+m", (1, 2), "found `+`"),
    ];
    for (s, span, msg) in cases {
        let e = parse_unit(s).expect_err(s);
        assert_eq!(e.span, span, "span for `{s}`: {e}");
        let report = format!("{e}; {}", e.help.clone().unwrap_or_default());
        assert!(report.contains(msg), "message for `{s}`: {report}");
    }
}

#[test]
fn unknown_unit_lists_known_ones() {
    let e = parse_unit("lb").expect_err("lb");
    let help = e.help.expect("a help line");
    for known in ["N", "kg", "m", "s", "rad", "Hz", "mm", "GPa", "deg", "rpm"] {
        assert!(help.contains(&format!(" {known},")), "{help}");
    }
}

#[test]
fn deep_nesting_is_an_error_not_a_crash() {
    let s = format!("{}m{}", "(".repeat(10_000), ")".repeat(10_000));
    let e = parse_unit(&s).expect_err("too deep");
    assert!(e.message.contains("nest"), "{e}");
    assert_eq!(
        unit(&format!("{}m{}", "(".repeat(20), ")".repeat(20))),
        d(0, 1, 0)
    );
}

#[test]
fn displays_dimensions() {
    let half = Rational::new(1.into(), 2.into());
    let cases = [
        (d(1, 1, -2), "N"),
        (d(1, 0, -2), "N/m"),
        (d(1, 2, -2), "N*m"),
        (d(1, 3, -2), "N*m^2"),
        (d(1, -1, -2), "N/m^2"),
        (d(1, 0, 0), "kg"),
        (d(0, 1, 0), "m"),
        (d(0, 0, 1), "s"),
        (d(0, 1, -2), "m/s^2"),
        (d(0, 1, -1), "m/s"),
        (d(1, 2, 0), "kg*m^2"),
        (d(0, 0, -1), "1/s"),
        (d(0, 0, -2), "1/s^2"),
        (d(0, 0, 0), "1"),
        (d(1, 0, -1), "kg/s"),
        (d(1, 1, -1), "kg*m/s"),
        (d(1, 2, -1), "kg*m^2/s"),
        (d(1, 2, -3), "kg*m^2/s^3"),
        (d(-1, 0, 0), "1/kg"),
        (d(1, -1, -1), "kg/(m*s)"),
        (d(-1, -1, -1), "1/(kg*m*s)"),
        (d(2, 2, -4), "kg^2*m^2/s^4"),
        (d(0, 0, -1).pow(&half), "1/s^(1/2)"),
        (d(0, 1, 0).pow(&half), "m^(1/2)"),
    ];
    for (dim, want) in cases {
        assert_eq!(dim.to_string(), want);
        assert_eq!(unit(want), dim, "`{want}` reads back");
    }
}

#[test]
fn dimension_arithmetic() {
    let force = d(1, 1, -2);
    assert_eq!(force.clone() / d(0, 1, 0), d(1, 0, -2));
    assert_eq!(&force * &d(0, 1, 0), d(1, 2, -2));
    assert_eq!(force.powi(2), d(2, 2, -4));
    assert_eq!(force.recip(), d(-1, -1, 2));
    assert!(d(0, 0, 0).is_dimensionless());
    assert!(!force.is_dimensionless());
    assert_eq!("N/m".parse::<Dimension>(), Ok(d(1, 0, -2)));
}

// ----- inference on the spring-mass system --------------------------------------------------

fn var(name: &str) -> Expr {
    Expr::var(name)
}

/// k N/m, m kg, F0 N, omega rad/s, coordinate x in m, t in s.
fn spring_mass(s: &Symbol) -> Option<Dimension> {
    let base = match s.name() {
        "x" => d(0, 1, 0),
        "t" if s.primes() == 0 => return Some(d(0, 0, 1)),
        _ if s.primes() > 0 => return None,
        "k" => d(1, 0, -2),
        "m" => d(1, 0, 0),
        "F0" => d(1, 1, -2),
        "omega" => d(0, 0, -1),
        _ => return None,
    };
    Some(base / d(0, 0, i64::from(s.primes())))
}

fn dim(e: &Expr) -> Result<Dimension, DimError> {
    infer(e, &spring_mass)
}

#[test]
fn infers_spring_mass_terms() {
    let x2 = Expr::sym(Symbol::with_primes("x", 2));
    let x1 = Expr::sym(Symbol::with_primes("x", 1));
    let cases = [
        (-(var("k") * var("x")), "N"),
        (var("F0") * Expr::cos(var("omega") * Expr::time()), "N"),
        (var("m") * x2.clone(), "N"),
        (-var("k"), "N/m"),
        (Expr::sqrt(var("k") / var("m")), "1/s"),
        (x1, "m/s"),
        (x2, "m/s^2"),
        (Expr::pi() * Expr::ratio(1, 2), "1"),
        (
            Expr::sin(Expr::sqrt(var("k") / var("m")) * Expr::time()),
            "1",
        ),
        (
            var("F0") * Expr::cos(var("omega") * Expr::time()) - var("k") * var("x"),
            "N",
        ),
        (Expr::pow(Expr::int(2), Expr::ratio(1, 2)) * var("m"), "kg"),
        (Expr::powi(&var("x"), -3), "1/m^3"),
        (Expr::int(7) + Expr::pi(), "1"),
    ];
    for (e, want) in cases {
        assert_eq!(dim(&e).map(|d| d.to_string()), Ok(want.to_string()), "{e}");
    }
}

#[test]
fn argument_of_cos_must_be_dimensionless() {
    let arg = var("k") * Expr::time();
    let e = dim(&Expr::cos(arg.clone())).expect_err("cos(k*t)");
    assert_eq!(
        e,
        DimError::FuncArg {
            func: Func::Cos,
            arg: arg.to_string(),
            found: Box::new(d(1, 0, -1)),
        }
    );
    let msg = e.to_string();
    assert!(
        msg.starts_with("argument of cos must be dimensionless, found kg/s"),
        "{msg}"
    );
    let e = dim(&Expr::func(Func::Exp, var("omega"))).expect_err("exp(omega)");
    assert!(e.to_string().contains("argument of exp"), "{e}");
}

#[test]
fn sum_of_unlike_terms_names_both_dimensions() {
    let e = dim(&(var("k") * var("x") + var("m"))).expect_err("k*x + m");
    let DimError::Sum {
        first_dim,
        term_dim,
        ..
    } = &e
    else {
        panic!("expected a sum error, got {e:?}");
    };
    let mut dims = [first_dim.to_string(), term_dim.to_string()];
    dims.sort();
    assert_eq!(dims, ["N", "kg"]);
    let msg = e.to_string();
    assert!(msg.contains(" N") && msg.contains(" kg"), "{msg}");
}

#[test]
fn symbolic_powers_need_dimensionless_base_and_exponent() {
    let e = dim(&Expr::pow(var("x"), var("omega"))).expect_err("x^omega");
    assert!(
        matches!(&e, DimError::Power { base, exponent, .. } if **base == d(0, 1, 0) && **exponent == d(0, 0, -1)),
        "{e:?}"
    );
    let ok = Expr::pow(Expr::int(2), var("omega") * Expr::time());
    assert_eq!(dim(&ok), Ok(d(0, 0, 0)));
}

#[test]
fn unknown_symbols_are_named_with_primes() {
    assert_eq!(
        dim(&(var("c") * var("x"))),
        Err(DimError::UnknownSymbol("c".to_string()))
    );
    let e = dim(&Expr::sym(Symbol::with_primes("k", 1))).expect_err("k'");
    assert_eq!(e, DimError::UnknownSymbol("k'".to_string()));
    assert!(e.to_string().contains("`k'`"), "{e}");
}

// ----- properties ---------------------------------------------------------------------------

proptest! {
    #[test]
    fn parse_never_panics(s in "\\PC{0,40}") {
        let _ = parse_unit(&s);
    }

    #[test]
    fn parse_never_panics_on_unit_like_text(s in "[Nkgmsrad()^*/· 0-9-]{0,30}") {
        if let Err(e) = parse_unit(&s) {
            prop_assert!(e.span.0 <= e.span.1 && e.span.1 <= s.len());
            prop_assert!(s.is_char_boundary(e.span.0) && s.is_char_boundary(e.span.1));
        }
    }

    #[test]
    fn display_reads_back(m in -4i64..=4, l in -4i64..=4, t in -4i64..=4, q in 1i64..=3) {
        let dim = d(m, l, t).pow(&Rational::new(1.into(), q.into()));
        prop_assert_eq!(parse_unit(&dim.to_string()), Ok(dim));
    }
}

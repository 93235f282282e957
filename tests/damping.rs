//! Viscous damping (PHYSICS.md §7): exact damping ratios and regimes, the closed forms of each
//! regime, the steady state, and agreement with numerical integration.

use harmonic::derive::Derivation;
use harmonic::expr::Expr;
use harmonic::parse::parse_expr;
use harmonic::report::derive_source;
use harmonic::solve::Regime;
use harmonic::steps::Rule;

fn damped(name: &str) -> Derivation {
    let path = format!("{}/derivations/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let src = std::fs::read_to_string(&path).expect("fixture");
    derive_source(&path, &src).unwrap_or_else(|f| panic!("{f}"))
}

fn e(s: &str) -> Expr {
    parse_expr(s).unwrap_or_else(|err| panic!("{s}: {err:?}"))
}

#[track_caller]
fn same_value(actual: &Expr, expected: &Expr) {
    let diff = Expr::sub(actual, expected);
    assert!(
        diff.is_identically_zero(),
        "\n  actual   {actual}\n  expected {expected}"
    );
}

const NAMES: [&str; 6] = [
    "damped_light",
    "damped_critical",
    "damped_over",
    "damped_resonance",
    "damped_pendulum",
    "damped_pendulum_energy",
];

#[test]
fn damping_ratio_is_exact_and_classified() {
    for (name, zeta, regime) in [
        ("damped_light", "1/20", Regime::Underdamped),
        ("damped_critical", "1", Regime::CriticallyDamped),
        ("damped_over", "3/2", Regime::Overdamped),
        ("damped_resonance", "1/10", Regime::Underdamped),
    ] {
        let d = damped(name);
        let damping = d.damping.as_ref().expect("damped");
        assert_eq!(damping.zeta, e("c/(2*sqrt(k*m))"), "{name}");
        assert_eq!(damping.zeta_value.as_ref(), Some(&e(zeta)), "{name}");
        assert_eq!(damping.regime, Some(regime), "{name}");
        assert_eq!(d.numeric.as_ref().map(|c| c.regime), Some(regime), "{name}");
    }
    let light = damped("damped_light");
    assert_eq!(
        light.damping.as_ref().and_then(|d| d.omega_d_value.clone()),
        Some(e("sqrt(399)/2")),
        "omega_d = omega_n sqrt(1 - zeta^2) = 10 sqrt(399/400)"
    );
}

/// As = f0 (wn^2 - w^2)/D, Bs = 2 zeta wn w f0/D, D = (wn^2 - w^2)^2 + (2 zeta wn w)^2.
#[test]
fn particular_solution_matches_section_7() {
    for (name, zeta) in [
        ("damped_light", "1/20"),
        ("damped_critical", "1"),
        ("damped_over", "3/2"),
    ] {
        let d = damped(name);
        let (wn, w, f0, z) = (e("10"), e("204/25"), e("10"), e(zeta));
        let d2 = Expr::sub(&Expr::powi(&wn, 2), &Expr::powi(&w, 2));
        let two_zwnw = Expr::mul([Expr::int(2), z, wn.clone(), w.clone()]);
        let big_d = Expr::add([Expr::powi(&d2, 2), Expr::powi(&two_zwnw, 2)]);
        let a_s = Expr::div(&Expr::mul([f0.clone(), d2]), &big_d);
        let b_s = Expr::div(&Expr::mul([two_zwnw, f0]), &big_d);
        let expected = a_s.clone() * e("cos(204*t/25)") + b_s.clone() * e("sin(204*t/25)");
        same_value(&d.numeric.as_ref().expect("numeric").particular, &expected);
        let steady = &d.steady[0];
        same_value(
            &steady.amplitude,
            &Expr::sqrt(Expr::add([Expr::powi(&a_s, 2), Expr::powi(&b_s, 2)])),
        );
        let (x, y) = (
            a_s.eval_f64(&Default::default()).expect("value"),
            b_s.eval_f64(&Default::default()).expect("value"),
        );
        assert!((steady.phase - y.atan2(x)).abs() < 1e-15, "{name}");
    }
}

#[test]
fn homogeneous_forms_of_each_regime() {
    let light = damped("damped_light");
    assert_eq!(
        light.numeric.as_ref().expect("numeric").homogeneous,
        e("exp(-t/2)*(A_1*sin(sqrt(399)*t/2) + A_2*cos(sqrt(399)*t/2))")
    );
    // Critical: (A1 + A2 t) e^(-omega_n t), exact, with no 0/0 from omega_d = 0.
    let critical = damped("damped_critical");
    assert_eq!(
        critical.numeric.as_ref().expect("numeric").homogeneous,
        e("(A_1 + A_2*t)*exp(-10*t)")
    );
    // Overdamped with exact radicals: r = -15 ± 5 sqrt(5).
    let over = damped("damped_over");
    assert_eq!(
        over.numeric.as_ref().expect("numeric").homogeneous,
        e("A_1*exp((-15 + 5*sqrt(5))*t) + A_2*exp((-15 - 5*sqrt(5))*t)")
    );
}

#[test]
fn general_form_states_every_regime() {
    let d = damped("damped_light");
    let conditions: Vec<Option<String>> = d
        .general
        .iter()
        .map(|c| c.condition.as_ref().map(ToString::to_string))
        .collect();
    let want = ["zeta < 1", "zeta = 1", "zeta > 1"].map(|c| Some(c.to_string()));
    assert_eq!(conditions, want);
    let regimes: Vec<Regime> = d.general.iter().map(|c| c.regime).collect();
    assert_eq!(
        regimes,
        [
            Regime::Underdamped,
            Regime::CriticallyDamped,
            Regime::Overdamped
        ]
    );
    for rule in [Rule::DampingRatio, Rule::DampedFrequency, Rule::SteadyState] {
        assert!(d.steps.steps().iter().any(|s| s.rule == rule), "{rule:?}");
    }
}

#[test]
fn damped_resonance_has_no_secular_growth() {
    let d = damped("damped_resonance");
    let case = d.numeric.as_ref().expect("numeric");
    assert!(!case.resonant, "no modification rule with damping");
    assert!(d.growth.is_none());
    // Steady amplitude f0 / (2 zeta omega_n^2) = 10 / (2 * 1/10 * 100) = 1/2, phase pi/2.
    assert_eq!(d.steady[0].amplitude, e("1/2"));
    assert!((d.steady[0].phase - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    same_value(&case.particular, &e("sin(10*t)/2"));
}

#[test]
fn energy_form_with_dissipation_equals_the_balance() {
    let b = damped("damped_pendulum");
    let l = damped("damped_pendulum_energy");
    same_value(&b.eom.original_residual, &l.eom.original_residual);
    same_value(&b.eom.damping, &l.eom.damping);
    same_value(&b.eom.damping, &e("c"));
    assert_eq!(b.response(), l.response());
}

#[test]
fn closed_forms_agree_with_integration() {
    for name in NAMES {
        let d = damped(name);
        let report = harmonic::verify::verify(&d).unwrap_or_else(|err| panic!("{name}: {err}"));
        assert!(
            report.linear_max_error <= 1e-9 * report.peak_closed_form,
            "{name}: {} vs peak {}",
            report.linear_max_error,
            report.peak_closed_form
        );
        if !name.contains("pendulum") {
            assert!(
                report.model_max_error <= 1e-9 * report.peak_closed_form,
                "{name}"
            );
        }
    }
}

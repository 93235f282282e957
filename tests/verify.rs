//! The numerical check (src/verify) against PHYSICS.md §5–6: the closed form against Dop853,
//! the cost of the small-angle approximation, an independent check of the integrator against
//! closed forms written out by hand, and failures as values.

use harmonic::derive::Derivation;
use harmonic::expr::{Expr, Symbol};
use harmonic::report::derive_source;
use harmonic::verify::{closed_form, integrate, verify, verify_with, Eom, Point, VerifyError};

fn derive_file(name: &str) -> Derivation {
    let path = format!("{}/derivations/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let src = std::fs::read_to_string(&path).expect("derivation file");
    derive_source(&path, &src).unwrap_or_else(|f| panic!("{f}"))
}

fn derive_text(src: &str) -> Derivation {
    derive_source("case.toml", src).unwrap_or_else(|f| panic!("{f}"))
}

/// The point of `points` at time `t` (the grid holds `t` exactly).
fn point_at(points: &[Point], t: f64) -> Point {
    *points
        .iter()
        .find(|p| p.t == t)
        .unwrap_or_else(|| panic!("no grid point at t = {t}"))
}

#[test]
fn spring_mass_closed_form_agrees_with_both_integrations() {
    let d = derive_file("spring_mass");
    let r = verify(&d).expect("verify");
    assert!(!r.approximated);
    assert_eq!(r.duration, 10.0);
    assert_eq!(r.samples.len(), harmonic::verify::DEFAULT_POINTS);
    assert!(r.peak_closed_form > 0.29, "peak {}", r.peak_closed_form);
    let limit = 1e-9 * r.peak_closed_form;
    assert!(
        r.linear_max_error < limit,
        "linear error {:e} (limit {limit:e})",
        r.linear_max_error
    );
    // The equation is linear as written, so the original equation is the same one.
    assert!(
        r.model_max_error < limit,
        "model error {:e} (limit {limit:e})",
        r.model_max_error
    );
    assert!((r.peak_linear - r.peak_closed_form).abs() < limit);
    assert!((r.peak_original - r.peak_closed_form).abs() < limit);
    assert!(r.passed());
    assert_eq!(r.tolerance(), 1e-8 * r.peak_closed_form);
    let table = r.table();
    assert!(table.contains("PASS"), "{table}");
    assert!(!table.contains("small-angle"), "{table}");
}

#[test]
fn pendulum_peaks_and_the_cost_of_the_small_angle_approximation() {
    let d = derive_file("spring_pendulum");
    assert_eq!(d.model.duration, 2.0);
    let r = verify(&d).expect("verify");
    assert!(r.approximated);
    assert!(
        (r.peak_closed_form - 0.4695).abs() < 0.001,
        "closed-form peak {}",
        r.peak_closed_form
    );
    assert!(
        (r.peak_original - 0.475).abs() < 0.003,
        "nonlinear peak {}",
        r.peak_original
    );
    // The approximation costs something visible, far above the integration error.
    assert!(r.peak_original - r.peak_closed_form > 1e-3);
    assert!(
        r.model_max_error > 1e-3,
        "model error {}",
        r.model_max_error
    );
    let limit = 1e-9 * r.peak_closed_form;
    assert!(
        r.linear_max_error < limit,
        "linear error {:e} (limit {limit:e})",
        r.linear_max_error
    );
    assert!(r.passed());
    let table = r.table();
    assert!(table.contains("small-angle approximation"), "{table}");
    assert!(
        table.contains("0.4695") && table.contains("0.4748"),
        "{table}"
    );
    assert!(table.contains("PASS"), "{table}");
}

#[test]
fn the_energy_route_verifies_like_the_balance_route() {
    let a = verify(&derive_file("spring_pendulum")).expect("verify");
    let b = verify(&derive_file("spring_pendulum_energy")).expect("verify");
    assert!(b.passed());
    assert!((a.peak_original - b.peak_original).abs() < 1e-9);
    assert!((a.model_max_error - b.model_max_error).abs() < 1e-9);
}

#[test]
fn a_wrong_closed_form_fails() {
    let d = derive_file("spring_mass");
    let case = d.numeric.as_ref().expect("numeric");
    // A relative error of 1e-7, ten times the pass limit.
    let mut slightly = d.clone();
    slightly.numeric.as_mut().unwrap().response =
        Expr::mul([Expr::ratio(10_000_001, 10_000_000), case.response.clone()]);
    let r = verify(&slightly).expect("verify");
    assert!(
        !r.passed(),
        "error {:e}, limit {:e}",
        r.linear_max_error,
        r.tolerance()
    );
    assert!(r.linear_max_error > 5e-8 * r.peak_closed_form);
    assert!(r.table().contains("FAIL"));
    assert!(r.to_json().contains("\"passed\": false"));
    // A wrong sign of the homogeneous part.
    let mut wrong = d.clone();
    let t = Expr::time();
    wrong.numeric.as_mut().unwrap().response = Expr::add([
        case.response.clone(),
        Expr::ratio(1, 500) * Expr::sin(Expr::int(10) * t),
    ]);
    assert!(!verify(&wrong).expect("verify").passed());
}

/// PHYSICS §5, written out by hand in f64: x(t) = sin(10 t)/1000 - 151029/522100 cos(10 t)
/// + 3125/10442 cos(204 t/25).
#[test]
fn integrator_against_the_hand_written_spring_mass_response() {
    let d = derive_file("spring_mass");
    let exact = |t: f64| {
        (10.0 * t).sin() / 1000.0 - 151029.0 / 522100.0 * (10.0 * t).cos()
            + 3125.0 / 10442.0 * (8.16 * t).cos()
    };
    for eom in [Eom::Linear, Eom::Original] {
        let pts = integrate(&d, eom, 1001).expect("integrate");
        assert_eq!(pts.len(), 1001);
        assert_eq!(pts[0].t, 0.0);
        assert_eq!(pts[1000].t, 10.0);
        assert_eq!((pts[0].q, pts[0].v), (0.01, 0.01));
        let err = pts
            .iter()
            .map(|p| (p.q - exact(p.t)).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-10, "{eom:?}: max error {err:e}");
    }
}

/// PHYSICS §6: theta(0.5) ≈ -0.3741197, theta(1) ≈ -0.1502468, theta(2) ≈ -0.4695100.
#[test]
fn integrator_against_the_physics_values_of_the_pendulum() {
    let d = derive_file("spring_pendulum");
    let pts = integrate(&d, Eom::Linear, 2001).expect("integrate");
    for (t, expected) in [(0.5, -0.3741197), (1.0, -0.1502468), (2.0, -0.4695100)] {
        let p = point_at(&pts, t);
        assert!(
            (p.q - expected).abs() < 1e-7,
            "theta({t}) = {} (expected {expected})",
            p.q
        );
    }
    // And against theta(t) = (7/40 - X) cos(sqrt(553) t/5) + X cos(4 pi t), X = 500/(553 - 400 pi^2).
    let x = 500.0 / (553.0 - 400.0 * std::f64::consts::PI.powi(2));
    let wn = 553f64.sqrt() / 5.0;
    let exact = |t: f64| (0.175 - x) * (wn * t).cos() + x * (4.0 * std::f64::consts::PI * t).cos();
    let err = pts
        .iter()
        .map(|p| (p.q - exact(p.t)).abs())
        .fold(0.0, f64::max);
    assert!(err < 1e-10, "max error {err:e}");
    // The report's samples carry the same numbers.
    let r = verify(&d).expect("verify");
    let s = r.sample_at(0.5).expect("sample");
    assert_eq!(s.t, 0.5);
    assert!((s.closed - -0.3741197).abs() < 1e-7 && (s.linear - -0.3741197).abs() < 1e-7);
    assert!(s.original != s.linear, "the nonlinear equation differs");
}

#[test]
fn the_original_equation_is_the_full_moment_balance() {
    // theta'' = (-m g l sin(theta) - k a^2 sin(theta) cos(theta) + M0 cos(omega t)) / (m l^2),
    // integrated here with a hand-written classical RK4 at a small fixed step.
    let d = derive_file("spring_pendulum");
    let (m, l, a, k, g, m0, w) = (2.0, 0.5, 0.25, 20.0, 9.81, 10.0, 4.0 * std::f64::consts::PI);
    let f = |t: f64, th: f64, v: f64| {
        (
            v,
            (-m * g * l * th.sin() - k * a * a * th.sin() * th.cos() + m0 * (w * t).cos())
                / (m * l * l),
        )
    };
    let (mut t, mut th, mut v) = (0.0f64, 0.175f64, 0.0f64);
    let h = 1e-4;
    for _ in 0..20_000 {
        let (k1, l1) = f(t, th, v);
        let (k2, l2) = f(t + h / 2.0, th + h / 2.0 * k1, v + h / 2.0 * l1);
        let (k3, l3) = f(t + h / 2.0, th + h / 2.0 * k2, v + h / 2.0 * l2);
        let (k4, l4) = f(t + h, th + h * k3, v + h * l3);
        th += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        v += h / 6.0 * (l1 + 2.0 * l2 + 2.0 * l3 + l4);
        t += h;
    }
    let pts = integrate(&d, Eom::Original, 2001).expect("integrate");
    let end = point_at(&pts, 2.0);
    assert!(
        (end.q - th).abs() < 1e-9,
        "theta(2) = {} vs RK4 {th}",
        end.q
    );
    assert!((end.v - v).abs() < 1e-8, "theta'(2) = {} vs RK4 {v}", end.v);
}

#[test]
fn json_has_the_summary_and_not_the_samples() {
    let r = verify(&derive_file("spring_pendulum")).expect("verify");
    let json = r.to_json();
    assert_eq!(json, r.to_json(), "deterministic");
    let v: serde_json::Value = serde_json::from_str(&json).expect("valid JSON");
    for key in [
        "linear_max_error",
        "model_max_error",
        "peak_closed_form",
        "peak_original",
        "peak_linear",
        "duration",
        "tolerance",
        "passed",
        "approximated",
    ] {
        assert!(v.get(key).is_some(), "missing {key} in {json}");
    }
    assert!(v.get("samples").is_none());
    assert_eq!(v["passed"], true);
    assert_eq!(v["approximated"], true);
    assert_eq!(v["points"], 2001);
    assert_eq!(v["linear_max_error"].as_f64(), Some(r.linear_max_error));
    assert_eq!(v["tolerance"].as_f64(), Some(r.tolerance()));
    // The fixed key order: the verdict first, the measurements after.
    let order = [
        "\"passed\"",
        "\"tolerance\"",
        "\"linear_max_error\"",
        "\"model_max_error\"",
        "\"peak_closed_form\"",
    ];
    let at: Vec<usize> = order.iter().map(|k| json.find(k).expect(k)).collect();
    assert!(at.windows(2).all(|w| w[0] < w[1]), "{json}");
}

#[test]
fn missing_values_are_named() {
    let src = r#"
name = "symbolic"
title = "no numbers"

[coordinate]
symbol = "x"
unit = "m"
motion = "translation"

[parameters]
k     = { unit = "N/m" }
m     = { value = "10", unit = "kg" }
F0    = { value = "100", unit = "N" }
omega = { unit = "rad/s" }

[initial]
position = "0"
velocity = "0"

[balance]
inertia = "m"
terms = [
  { label = "spring", expr = "-k*x" },
  { label = "applied force", expr = "F0*cos(omega*t)" },
]
"#;
    let d = derive_text(src);
    assert!(d.numeric.is_none());
    let err = verify(&d).expect_err("no numbers");
    assert_eq!(
        err,
        VerifyError::MissingValues(vec!["k".into(), "omega".into()])
    );
    let msg = err.to_string();
    assert!(msg.contains('k') && msg.contains("omega"), "{msg}");
    assert!(integrate(&d, Eom::Linear, 11).is_err());
    assert!(closed_form(&d, &[0.0]).is_err());
}

#[test]
fn a_vanishing_coefficient_of_the_acceleration_is_an_error_not_a_panic() {
    // Replace the pendulum's original equation by (theta - 7/40) theta'' + B(theta, theta', t):
    // its coefficient of theta'' vanishes at the initial angle 7/40.
    let d = derive_file("spring_pendulum");
    let acc = Symbol::with_primes("theta", 2);
    let b = d
        .eom
        .original_residual
        .polynomial_in(&acc)
        .expect("polynomial")
        .coeff(0);
    let mut vanishing = d.clone();
    vanishing.eom.original_residual = Expr::add([
        Expr::mul([
            Expr::sub(&Expr::var("theta"), &Expr::ratio(7, 40)),
            Expr::sym(acc.clone()),
        ]),
        b.clone(),
    ]);
    let err = verify(&vanishing).expect_err("zero inertia at t = 0");
    assert_eq!(err, VerifyError::ZeroInertia { t: 0.0 }, "{err}");
    assert!(err.to_string().contains("zero"), "{err}");
    // The linear equation does not use the original one.
    assert!(integrate(&vanishing, Eom::Linear, 11).is_ok());
    // Quadratic in the acceleration: no explicit equation.
    let mut quadratic = d.clone();
    quadratic.eom.original_residual = Expr::add([Expr::powi(&Expr::sym(acc), 2), b]);
    let err = verify(&quadratic).expect_err("not linear in theta''");
    assert!(matches!(err, VerifyError::NotExplicit(_)), "{err}");
}

#[test]
fn a_zero_response_passes_with_the_floor_tolerance() {
    let src = r#"
name = "rest"
title = "at rest"
duration = 1.0

[coordinate]
symbol = "x"
unit = "m"
motion = "translation"

[parameters]
k = { value = "1000", unit = "N/m" }
m = { value = "10", unit = "kg" }

[initial]
position = "0"
velocity = "0"

[balance]
inertia = "m"
terms = [ { label = "spring", expr = "-k*x" } ]
"#;
    let d = derive_text(src);
    let r = verify(&d).expect("verify");
    assert_eq!(r.peak_closed_form, 0.0);
    assert_eq!(r.linear_max_error, 0.0);
    assert_eq!(r.tolerance(), harmonic::verify::TOLERANCE_FLOOR);
    assert!(r.passed());
}

#[test]
fn too_few_points_is_an_error() {
    let d = derive_file("spring_mass");
    assert_eq!(verify_with(&d, 1).unwrap_err(), VerifyError::Points(1));
    assert_eq!(verify_with(&d, 2).expect("two points").samples.len(), 2);
}

#[test]
fn every_derivation_file_verifies() {
    let dir = format!("{}/derivations", env!("CARGO_MANIFEST_DIR"));
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .expect("derivations")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    names.sort();
    assert!(names.len() >= 2);
    for path in names {
        let src = std::fs::read_to_string(&path).expect("read");
        let d = derive_source(&path.display().to_string(), &src).unwrap_or_else(|f| panic!("{f}"));
        if d.numeric.is_none() {
            continue;
        }
        let r = verify(&d).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(r.passed(), "{}:\n{}", path.display(), r.table());
        if !r.approximated {
            assert!(
                r.model_max_error <= r.tolerance(),
                "{}:\n{}",
                path.display(),
                r.table()
            );
        }
    }
}

//! Random valid models: every one derives, its solution satisfies the equation of motion and
//! the initial conditions exactly (the derivation's last step is the symbolic check, which
//! fails the derivation otherwise), and numerically (the closed form against integration).

use harmonic::report::derive_source;
use harmonic::steps::Rule;
use proptest::prelude::*;

/// A decimal literal with up to two decimals, e.g. "12.5".
fn decimal(lo: u32, hi: u32) -> impl Strategy<Value = String> {
    (lo..hi, 0u32..100).prop_map(|(i, f)| format!("{i}.{f:02}"))
}

#[derive(Debug, Clone)]
struct Model {
    k: String,
    m: String,
    c: Option<String>,
    forcing: Vec<(String, String, bool)>,
    x0: String,
    v0: String,
}

fn model() -> impl Strategy<Value = Model> {
    (
        decimal(1, 2000),
        decimal(1, 50),
        prop::option::of(decimal(0, 40)),
        prop::collection::vec((decimal(0, 200), decimal(0, 30), any::<bool>()), 0..4),
        decimal(0, 2),
        decimal(0, 2),
    )
        .prop_map(|(k, m, c, forcing, x0, v0)| Model {
            k,
            m,
            c,
            forcing,
            x0,
            v0,
        })
}

fn toml(m: &Model) -> String {
    let mut params = format!(
        "k = {{ value = \"{}\", unit = \"N/m\" }}\nm = {{ value = \"{}\", unit = \"kg\" }}\n",
        m.k, m.m
    );
    let mut terms = vec!["{ label = \"spring\", expr = \"-k*x\" }".to_string()];
    if let Some(c) = &m.c {
        params.push_str(&format!("c = {{ value = \"{c}\", unit = \"N*s/m\" }}\n"));
        terms.push("{ label = \"damper\", expr = \"-c*x'\" }".into());
    }
    for (i, (f, w, sine)) in m.forcing.iter().enumerate() {
        params.push_str(&format!(
            "F{i} = {{ value = \"{f}\", unit = \"N\" }}\nw{i} = {{ value = \"{w}\", unit = \"rad/s\" }}\n"
        ));
        let func = if *sine { "sin" } else { "cos" };
        terms.push(format!(
            "{{ label = \"force {i}\", expr = \"F{i}*{func}(w{i}*t)\" }}"
        ));
    }
    format!(
        "name = \"random\"\ntitle = \"random\"\nduration = 3.0\n\n[coordinate]\nsymbol = \"x\"\nunit = \"m\"\nmotion = \"translation\"\n\n[parameters]\n{params}\n[initial]\nposition = \"{}\"\nvelocity = \"{}\"\n\n[balance]\ninertia = \"m\"\nterms = [\n  {}\n]\n",
        m.x0,
        m.v0,
        terms.join(",\n  ")
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn random_models_solve_exactly_and_numerically(m in model()) {
        let src = toml(&m);
        let d = derive_source("random.toml", &src).map_err(|f| TestCaseError::fail(format!("{src}\n{f}")))?;
        prop_assert_eq!(d.steps.last().map(|s| s.rule), Some(Rule::Check));
        let report = harmonic::verify::verify_with(&d, 301).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!(
            report.linear_max_error <= 1e-8 * report.peak_closed_form.max(1e-12),
            "{src}\nerror {} vs peak {}", report.linear_max_error, report.peak_closed_form
        );
    }
}

fn value(text: &str) -> f64 {
    text.parse().expect("a decimal")
}

/// Every numeric claim of a random model's derivation against an independent route: the
/// natural frequency `sqrt(k/m)`, the damping ratio `c/(2 sqrt(k m))` and its regime, and the
/// steady state (amplitude and phase per frequency, from `eval --steady-state`'s numbers and,
/// when damped, from the derivation's own `steady` and its lag behind the drive) against the
/// complex transfer function `1/(k - m w^2 + i c w)` applied to each frequency's phasor.
fn check_claims(m: &Model) -> Result<(), TestCaseError> {
    use num_complex::Complex64;
    let src = toml(m);
    let d = derive_source("random.toml", &src)
        .map_err(|f| TestCaseError::fail(format!("{src}\n{f}")))?;
    let (k, mass) = (value(&m.k), value(&m.m));
    let c = m.c.as_deref().map_or(0.0, value);
    let num = |e: &harmonic::expr::Expr| e.eval_f64(&Default::default()).expect("a number");
    let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-9 * scale.max(1e-300);
    let wn = (k / mass).sqrt();
    let stated_wn = num(d.standard.omega_n_value.as_ref().expect("omega_n"));
    prop_assert!(
        close(stated_wn, wn, wn),
        "{src}\nomega_n {stated_wn} vs {wn}"
    );
    if let Some(damping) = &d.damping {
        let zeta = c / (2.0 * (k * mass).sqrt());
        let stated = num(damping.zeta_value.as_ref().expect("zeta"));
        prop_assert!(close(stated, zeta, zeta), "{src}\nzeta {stated} vs {zeta}");
        // A damper term with c = 0 leaves the system undamped.
        let want = if zeta == 0.0 {
            harmonic::solve::Regime::Undamped
        } else if zeta < 1.0 {
            harmonic::solve::Regime::Underdamped
        } else if zeta > 1.0 {
            harmonic::solve::Regime::Overdamped
        } else {
            harmonic::solve::Regime::CriticallyDamped
        };
        prop_assert_eq!(damping.regime, Some(want), "{}", src);
    }
    // The phasor of the forcing per frequency (cos -> 1, sin -> -i), summed over the drives.
    let mut phasors: Vec<(f64, Complex64)> = Vec::new();
    for (f, w, sine) in &m.forcing {
        let (f, w) = (value(f), value(w));
        let p = if *sine && w != 0.0 {
            Complex64::new(0.0, -f)
        } else if *sine {
            Complex64::new(0.0, 0.0)
        } else {
            Complex64::new(f, 0.0)
        };
        match phasors.iter_mut().find(|(x, _)| *x == w) {
            Some((_, q)) => *q += p,
            None => phasors.push((w, p)),
        }
    }
    phasors.retain(|(_, p)| p.norm() > 0.0);
    let resonant = c == 0.0
        && phasors
            .iter()
            .any(|(w, _)| (w * w * mass - k).abs() <= 1e-12 * k);
    if resonant {
        return Ok(());
    }
    let report = harmonic::steady_state(&d).map_err(TestCaseError::fail)?;
    let expected = |w: f64, p: Complex64| {
        let z = p / Complex64::new(k - mass * w * w, c * w);
        (z.norm(), (-z.arg()).rem_euclid(std::f64::consts::TAU), z)
    };
    prop_assert_eq!(report.harmonics.len(), phasors.len(), "{}", src);
    for &(w, p) in &phasors {
        let (x, phi, _) = expected(w, p);
        let line = report
            .harmonics
            .iter()
            .find(|h| (h.0 - w).abs() <= 1e-12 * w.max(1.0));
        let Some(&(_, stated_x, stated_phi)) = line else {
            return Err(TestCaseError::fail(format!("{src}\nno harmonic at {w}")));
        };
        prop_assert!(close(stated_x, x, x), "{src}\nX at {w}: {stated_x} vs {x}");
        if x > 1e-12 {
            let dphi = (stated_phi - phi).rem_euclid(std::f64::consts::TAU);
            prop_assert!(
                dphi.min(std::f64::consts::TAU - dphi) <= 1e-8,
                "{src}\nphi at {w}: {stated_phi} vs {phi}"
            );
        }
        // Damped: the derivation's own steady state and its lag behind the drive.
        if let Some(st) = d
            .steady
            .iter()
            .find(|s| (num(&s.frequency) - w).abs() <= 1e-12 * w.max(1.0))
        {
            if let Some((r, magnification, lag)) = st.magnification(wn) {
                let f = p.norm() / mass;
                prop_assert!(close(r, w / wn, 1.0), "{src}\nr at {w}");
                prop_assert!(
                    close(magnification, x * wn * wn / f, magnification),
                    "{src}\nX wn^2/f at {w}"
                );
                let want_lag = (p.arg() - expected(w, p).2.arg())
                    .to_degrees()
                    .rem_euclid(360.0);
                let want_lag = if want_lag > 180.0 {
                    want_lag - 360.0
                } else {
                    want_lag
                };
                prop_assert!(
                    (lag - want_lag).abs() <= 1e-7,
                    "{src}\nlag at {w}: {lag} vs {want_lag}"
                );
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn random_models_claim_only_what_is_true(m in model()) {
        check_claims(&m)?;
    }
}

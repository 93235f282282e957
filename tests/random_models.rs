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

//! Derivations against the mathematics of PHYSICS.md: exact closed forms compared as
//! expressions, values at the stated precision, and the two derivation routes against each
//! other.

use harmonic::derive::Derivation;
use harmonic::expr::{Expr, Symbol};
use harmonic::parse::parse_expr;
use harmonic::report::derive_source;
use harmonic::steps::Rule;

fn derive_file(name: &str) -> Derivation {
    let path = format!("{}/derivations/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    let src = std::fs::read_to_string(&path).expect("derivation file");
    derive_source(&path, &src).unwrap_or_else(|f| panic!("{f}"))
}

fn e(s: &str) -> Expr {
    parse_expr(s).unwrap_or_else(|err| panic!("{s}: {err:?}"))
}

/// The difference simplifies to exactly zero.
#[track_caller]
fn same_value(actual: &Expr, expected: &Expr) {
    let diff = Expr::sub(actual, expected);
    assert!(
        diff.is_identically_zero(),
        "\n  actual   {actual}\n  expected {expected}\n  diff     {}",
        diff.expand()
    );
}

fn at(d: &Derivation, t: f64) -> f64 {
    harmonic::evaluate(d, &[t]).expect("numeric")[0].1
}

const SPRING_MASS_SYSTEM: &str = r#"
[coordinate]
symbol = "x"
unit = "m"
motion = "translation"

[initial]
position = "0.01"
velocity = "0.01"

[balance]
inertia = "m"
terms = [
  { label = "spring", expr = "-k*x" },
  { label = "applied force", expr = "F0*cos(omega*t)" },
]
"#;

fn spring_mass_with(params: &str, header: &str) -> Result<Derivation, String> {
    let src = format!(
        "name = \"case\"\ntitle = \"case\"\n{header}\n[parameters]\n{params}\n{SPRING_MASS_SYSTEM}"
    );
    derive_source("case.toml", &src).map_err(|f| f.to_string())
}

#[test]
fn example_1_exact_response() {
    let d = derive_file("spring_mass");
    let x = d.response().expect("numeric");
    let expected = e("sin(10*t)/1000 - 151029/522100*cos(10*t) + 3125/10442*cos(204*t/25)");
    assert_eq!(x, &expected, "structurally identical, not just equal");
    assert_eq!(d.standard.omega_n_value.as_ref(), Some(&Expr::int(10)));
    let xp = e("3125/10442*cos(204*t/25)");
    assert_eq!(d.numeric.as_ref().map(|c| &c.particular), Some(&xp));
}

#[test]
fn example_1_values_match_the_exact_formula() {
    let d = derive_file("spring_mass");
    for t in [0.0f64, 0.3, 1.0, 2.5, 7.0, 10.0] {
        let exact = (10.0 * t).sin() / 1000.0 - 151029.0 / 522100.0 * (10.0 * t).cos()
            + 3125.0 / 10442.0 * (8.16 * t).cos();
        assert!((at(&d, t) - exact).abs() < 1e-12, "t = {t}");
    }
}

#[test]
fn example_2_pendulum_exact_response() {
    let d = derive_file("spring_pendulum");
    assert_eq!(d.standard.omega_n_value.as_ref(), Some(&e("sqrt(553)/5")));
    let x = e("500/(553 - 400*pi^2)");
    let expected = (e("7/40") - &x) * e("cos(sqrt(553)*t/5)") + &x * e("cos(4*pi*t)");
    same_value(d.response().expect("numeric"), &expected);
    assert_eq!(
        d.standard.forcing_value.as_ref(),
        Some(&e("20*cos(4*pi*t)"))
    );
    // The exact formula of PHYSICS.md §6, evaluated independently in f64.
    let big_x = 500.0 / (553.0 - 400.0 * std::f64::consts::PI.powi(2));
    let wn = 553f64.sqrt() / 5.0;
    for t in [0.0f64, 0.25, 0.5, 1.0, 1.5, 2.0] {
        let exact =
            (0.175 - big_x) * (wn * t).cos() + big_x * (4.0 * std::f64::consts::PI * t).cos();
        assert!((at(&d, t) - exact).abs() < 1e-12, "t = {t}");
    }
    for (t, v) in [(0.5, -0.3741197), (1.0, -0.1502468), (2.0, -0.4695100)] {
        assert!((at(&d, t) - v).abs() < 1e-7, "theta({t}) = {}", at(&d, t));
    }
}

#[test]
fn pendulum_small_angle_changes_gravity_and_spring() {
    let d = derive_file("spring_pendulum");
    let labels: Vec<&str> = d
        .eom
        .approximated
        .iter()
        .map(|a| a.label.as_str())
        .collect();
    assert_eq!(labels, ["gravity", "spring"]);
    assert_eq!(d.eom.approximated[0].after, e("-m*g*l*theta"));
    assert_eq!(d.eom.approximated[1].after, e("-k*a^2*theta"));
    same_value(&d.eom.stiffness, &e("m*g*l + k*a^2"));
    same_value(&d.eom.inertia, &e("m*l^2"));
    assert!(d.steps.steps().iter().any(|s| s.rule == Rule::SmallAngle));
}

#[test]
fn balance_and_energy_forms_agree() {
    let b = derive_file("spring_pendulum");
    let l = derive_file("spring_pendulum_energy");
    // The original (nonlinear) equations agree as expressions, not only after linearising.
    same_value(&b.eom.original_residual, &l.eom.original_residual);
    same_value(&b.eom.inertia, &l.eom.inertia);
    same_value(&b.eom.stiffness, &l.eom.stiffness);
    same_value(&b.eom.forcing, &l.eom.forcing);
    assert_eq!(b.response(), l.response());
    assert!(l.steps.steps().iter().any(|s| s.rule == Rule::Lagrange));
}

#[test]
fn general_form_reproduces_eq_12_and_21() {
    let d = derive_file("spring_mass");
    assert_eq!(
        d.general.len(),
        2,
        "the general case and the resonance case"
    );
    let general = &d.general[0];
    assert_eq!(
        general
            .condition
            .as_ref()
            .map(ToString::to_string)
            .as_deref(),
        Some("omega != omega_n")
    );
    let eq12 = e("v0/omega_n*sin(omega_n*t) + (x0 - f0/(omega_n^2 - omega^2))*cos(omega_n*t) + f0/(omega_n^2 - omega^2)*cos(omega*t)");
    same_value(&general.response, &eq12);
    let resonance = &d.general[1];
    assert_eq!(
        resonance
            .condition
            .as_ref()
            .map(ToString::to_string)
            .as_deref(),
        Some("omega = omega_n")
    );
    assert!(resonance.resonant);
    let eq21 = e("v0/omega_n*sin(omega_n*t) + x0*cos(omega_n*t) + f0/(2*omega_n)*t*sin(omega_n*t)");
    same_value(&resonance.response, &eq21);
    // The modification rule produced the resonance guess (18): X t sin(omega_n t).
    let guess = d
        .steps
        .steps()
        .iter()
        .find(|s| s.rule == Rule::ModificationRule)
        .expect("modification rule step");
    assert_eq!(guess.equations[0].rhs, e("X*t*sin(omega_n*t)"));
    // The sentence names the guess that fails: the forcing's own cosine, not the sine.
    assert_usual_guess(&d, "X*cos(omega_n*t)");
}

/// Every modification-rule sentence names `usual` (the forcing's own form) as the usual guess:
/// its first piece of mathematics is that expression itself.
#[track_caller]
fn assert_usual_guess(d: &Derivation, usual: &str) {
    use harmonic::steps::{Formula, Inline};
    let want = Formula::from(e(usual));
    let sentences: Vec<&harmonic::steps::Sentence> = d
        .steps
        .steps()
        .iter()
        .filter(|s| s.rule == Rule::ModificationRule && s.stage == harmonic::steps::Stage::General)
        .map(|s| &s.text)
        .collect();
    assert!(!sentences.is_empty(), "no modification-rule step");
    for s in sentences {
        assert!(s.to_string().starts_with("The usual guess "), "{s}");
        let first = s.0.iter().find_map(|p| match p {
            Inline::Math(f) => Some(f),
            _ => None,
        });
        assert_eq!(
            first,
            Some(&want),
            "{s} should name {want} as the usual guess"
        );
    }
}

#[test]
fn sine_forcing_reproduces_eq_22() {
    let d = derive_file("sine_forcing");
    let eq22 = e("(v0/omega_n - omega*f0/(omega_n*(omega_n^2 - omega^2)))*sin(omega_n*t) + x0*cos(omega_n*t) + f0/(omega_n^2 - omega^2)*sin(omega*t)");
    same_value(&d.general[0].response, &eq22);
    // At resonance: x_p = -(f0/(2 omega_n)) t cos(omega_n t), A1 = v0/omega_n + f0/(2 omega_n^2).
    let res = &d.general[1];
    same_value(&res.particular, &e("-f0/(2*omega_n)*t*cos(omega_n*t)"));
    same_value(&res.constants[0].rhs, &e("v0/omega_n + f0/(2*omega_n^2)"));
    same_value(&res.constants[1].rhs, &e("x0"));
    assert_usual_guess(&d, "X*sin(omega_n*t)");
    // And with the numbers (omega_n = 10, f0 = 10, omega = 6, x0 = 0.01, v0 = 0.05):
    let expected =
        e("(5/100/10 - 6*10/(10*(100 - 36)))*sin(10*t) + 1/100*cos(10*t) + 10/64*sin(6*t)");
    same_value(d.response().expect("numeric"), &expected);
}

#[test]
fn exact_resonance_uses_the_modification_rule() {
    let d = derive_file("resonance");
    let case = d.numeric.as_ref().expect("numeric");
    assert!(case.resonant);
    assert_eq!(case.frequencies[0].multiplicity, 1);
    // x = v0/wn sin + x0 cos + f0/(2 wn) t sin with wn = 10, f0 = 10.
    same_value(
        &case.response,
        &e("1/1000*sin(10*t) + 1/100*cos(10*t) + 1/2*t*sin(10*t)"),
    );
    let growth = d.growth.as_ref().expect("growth");
    assert_eq!(growth.rate, Expr::ratio(1, 2));
}

#[test]
fn beats_product_form_equals_the_response() {
    let d = derive_file("beats");
    let b = d.beats.as_ref().expect("beats apply");
    let product = Expr::mul([b.envelope.clone(), b.carrier.clone()]);
    // The product form (15) and the response (13) agree numerically (they are not equal as
    // rational functions of sin and cos atoms; the identity is trigonometric).
    for t in [0.1, 1.3, 4.0, 9.9, 14.2] {
        let env = [(Symbol::new("t"), t)].into_iter().collect();
        let p = product.eval_f64(&env).expect("eval");
        assert!((p - at(&d, t)).abs() < 1e-12, "t = {t}");
    }
    assert_eq!(b.envelope_period, e("4*pi"));
    assert_eq!(b.beat_period, e("2*pi"));
    assert_eq!(b.carrier_period, e("4*pi/19"));
    assert_eq!(b.amplitude, e("20/19"));
}

#[test]
fn constant_and_harmonic_forcing_superpose() {
    let d = derive_file("vertical_spring");
    let case = d.numeric.as_ref().expect("numeric");
    assert_eq!(case.frequencies.len(), 2);
    // Static deflection m g / k = 4*9.81/400 and the harmonic part f0/(wn^2 - w^2) cos(5t).
    same_value(&case.particular, &e("981/10000 + 5/75*cos(5*t)"));
}

#[test]
fn every_derivation_ends_with_a_check() {
    for entry in
        std::fs::read_dir(format!("{}/derivations", env!("CARGO_MANIFEST_DIR"))).expect("dir")
    {
        let path = entry.expect("entry").path();
        let name = path
            .file_stem()
            .expect("stem")
            .to_string_lossy()
            .into_owned();
        let d = derive_file(&name);
        let last = d.steps.last().expect("steps");
        assert_eq!(last.rule, Rule::Check, "{name}");
    }
}

#[test]
fn symbolic_parameters_keep_both_cases_and_eval_names_them() {
    let d = spring_mass_with(
        "k = { unit = \"N/m\" }\nm = { value = \"10\", unit = \"kg\" }\nF0 = { value = \"100\", unit = \"N\" }\nomega = { value = \"8\", unit = \"rad/s\" }",
        "",
    )
    .expect("derives in general form");
    assert!(d.numeric.is_none());
    assert_eq!(d.general.len(), 2);
    same_value(&d.standard.omega_n, &e("sqrt(k/m)"));
    let err = harmonic::evaluate(&d, &[1.0]).expect_err("k has no value");
    assert!(err.contains('k'), "{err}");
}

#[test]
fn polynomial_forcing() {
    // x'' + 4 x = t^2 (per unit mass): x_p = t^2/4 - 1/8.
    let src = r#"
name = "ramp"
title = "ramp"
[coordinate]
symbol = "x"
unit = "m"
motion = "translation"
[parameters]
k = { value = "4", unit = "N/m" }
m = { value = "1", unit = "kg" }
c2 = { value = "1", unit = "N/s^2" }
[initial]
position = "0"
velocity = "0"
[balance]
inertia = "m"
terms = [ { label = "spring", expr = "-k*x" }, { label = "ramp", expr = "c2*t^2" } ]
"#;
    let d = derive_source("ramp.toml", src).unwrap_or_else(|f| panic!("{f}"));
    same_value(
        &d.numeric.as_ref().expect("numeric").particular,
        &e("t^2/4 - 1/8"),
    );
}

#[test]
fn resonance_with_radicals_is_decided_exactly() {
    // omega = sqrt(553)/5 is exactly the pendulum's natural frequency.
    let src = std::fs::read_to_string(format!(
        "{}/derivations/spring_pendulum.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .expect("file")
    .replace("value = \"4*pi\"", "value = \"sqrt(553)/5\"");
    let d = derive_source("res.toml", &src).unwrap_or_else(|f| panic!("{f}"));
    assert!(d.numeric.as_ref().expect("numeric").resonant);
}

#[track_caller]
fn refused(params: &str, header: &str, needle: &str) {
    match spring_mass_with(params, header) {
        Ok(_) => panic!("expected a refusal containing {needle:?}"),
        Err(msg) => assert!(
            msg.contains(needle),
            "{msg}\n--- does not contain {needle:?}"
        ),
    }
}

const PARAMS: &str = "k = { value = \"1000\", unit = \"N/m\" }\nm = { value = \"10\", unit = \"kg\" }\nF0 = { value = \"100\", unit = \"N\" }\nomega = { value = \"8.16\", unit = \"rad/s\" }";

#[test]
fn refusals_name_their_cause() {
    refused(&PARAMS.replace("\"10\"", "\"0\""), "", "inertia");
    refused(&PARAMS.replace("\"1000\"", "\"-1000\""), "", "restoring");
}

#[test]
fn nonlinear_term_without_approximation_is_refused_with_position() {
    let src = std::fs::read_to_string(format!(
        "{}/derivations/spring_pendulum.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .expect("file")
    .replace(
        "approximation = \"small-angle\"",
        "approximation = \"none\"",
    );
    let msg = derive_source("p.toml", &src)
        .expect_err("nonlinear")
        .to_string();
    assert!(msg.contains("gravity"), "{msg}");
    assert!(msg.contains("nonlinear"), "{msg}");
    assert!(msg.contains("approximation = \"small-angle\""), "{msg}");
    let line = src
        .lines()
        .position(|l| l.contains("-m*g*l*sin(theta)"))
        .expect("line")
        + 1;
    let col = src
        .lines()
        .nth(line - 1)
        .and_then(|l| l.find("-m*g*l"))
        .expect("col")
        + 1;
    assert!(msg.contains(&format!("p.toml:{line}:{col}")), "{msg}");
}

#[test]
fn unsupported_forcing_is_refused() {
    let src = format!(
        "name = \"case\"\ntitle = \"case\"\n[parameters]\n{PARAMS}\n{}",
        SPRING_MASS_SYSTEM.replace("F0*cos(omega*t)", "F0*exp(omega^2*t^2)")
    );
    let msg = derive_source("case.toml", &src)
        .expect_err("unsupported")
        .to_string();
    assert!(msg.contains("undetermined coefficients"), "{msg}");
}

/// More forcing frequencies than `MAX_RESONANCE_CASES` that cannot be compared with
/// omega_n: one general case (each group's term is (12)'s f_j/(omega_n^2 - omega_j^2)
/// cos(omega_j t)), and for each frequency its own resonant particular solution, (21)'s
/// f_j t sin(omega_n t)/(2 omega_n), under the condition omega_j = omega_n.
#[test]
fn many_symbolic_frequencies_give_one_case_and_a_resonant_particular_each() {
    let n = harmonic::solve::MAX_RESONANCE_CASES + 2;
    let mut terms = String::from("  { label = \"spring\", expr = \"-k*x\" },\n");
    for j in 1..=n {
        terms.push_str(&format!(
            "  {{ label = \"drive {j}\", expr = \"F*cos({j}*w*t)\" }},\n"
        ));
    }
    let src = format!(
        "name = \"many\"\ntitle = \"many\"\n[coordinate]\nsymbol = \"x\"\nunit = \"m\"\n\
         motion = \"translation\"\n[parameters]\nk = {{ value = \"1000\", unit = \"N/m\" }}\n\
         m = {{ value = \"10\", unit = \"kg\" }}\nF = {{ value = \"1\", unit = \"N\" }}\n\
         w = {{ value = \"1/7\", unit = \"rad/s\" }}\n[initial]\nposition = \"0\"\n\
         velocity = \"0\"\n[balance]\ninertia = \"m\"\nterms = [\n{terms}]\n"
    );
    let d = derive_source("many.toml", &src).unwrap_or_else(|f| panic!("{f}"));
    assert_eq!(d.general.len(), 1, "only the general case is written out");
    let general = &d.general[0];
    let conditions: Vec<String> = (1..=n).map(|j| format!("{j}*w != omega_n")).collect();
    let conditions: Vec<String> = conditions.iter().map(|c| c.replace("1*w", "w")).collect();
    assert_eq!(
        general.condition.as_ref().map(ToString::to_string),
        Some(conditions.join(" and "))
    );
    // Every drive has the amplitude F, so every f_j is F/m, however the groups are numbered.
    let amplitudes: std::collections::BTreeMap<Symbol, Expr> = d
        .standard
        .amplitudes
        .iter()
        .map(|a| (a.lhs.as_sym().expect("f_j").clone(), a.rhs.clone()))
        .collect();
    assert_eq!(amplitudes.len(), n);
    assert!(amplitudes.values().all(|f| *f == e("F/m")));
    // By linearity the particular solution is the sum of (12)'s terms.
    let steady: Vec<Expr> = (1..=n)
        .map(|j| e(&format!("F/m/(omega_n^2 - ({j}*w)^2)*cos({j}*w*t)")))
        .collect();
    same_value(&general.particular.subs(&amplitudes), &Expr::add(steady));
    for j in 1..=n {
        let freq = if j == 1 {
            "w".to_string()
        } else {
            format!("{j}*w")
        };
        let condition = format!("{freq} = omega_n");
        let particular = d
            .steps
            .steps()
            .iter()
            .filter(|s| s.rule == Rule::ParticularSolution)
            .find(|s| s.condition.as_ref().map(ToString::to_string) == Some(condition.clone()))
            .unwrap_or_else(|| panic!("no resonant particular for {condition}"));
        same_value(
            &particular.equations[0].rhs.subs(&amplitudes),
            &e("F/m*t*sin(omega_n*t)/(2*omega_n)"),
        );
    }
    // The numbers still give one exact, checked case.
    assert!(d.numeric.is_some());
}

/// The modification-rule sentence of every stage names the forcing's own function as the
/// usual guess, for a cosine and for a sine drive at exact resonance: the torsional disk of
/// `tests/fixtures/claims/torsional_resonance.toml` (omega = omega_n = 50 rad/s), as written
/// and with its drive turned into a sine.
#[test]
fn the_modification_rule_names_the_drive_own_function_at_resonance() {
    let path = format!(
        "{}/tests/fixtures/claims/torsional_resonance.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let cosine = std::fs::read_to_string(&path).expect("fixture");
    let sine = cosine.replace("M0*cos(omega*t)", "M0*sin(omega*t)");
    assert_ne!(sine, cosine);
    for (src, own, other) in [(&cosine, "cos", "sin"), (&sine, "sin", "cos")] {
        let d = derive_source(&path, src).unwrap_or_else(|f| panic!("{f}"));
        assert!(
            d.numeric.as_ref().is_some_and(|c| c.resonant),
            "exact resonance"
        );
        for (stage, w) in [
            (harmonic::steps::Stage::General, "omega_n"),
            (harmonic::steps::Stage::Numeric, "50"),
        ] {
            let step = d
                .steps
                .steps()
                .iter()
                .find(|s| s.rule == Rule::ModificationRule && s.stage == stage)
                .unwrap_or_else(|| panic!("a {stage:?} modification-rule step"));
            let first = step.text.0.iter().find_map(|p| match p {
                harmonic::steps::Inline::Math(f) => Some(f.to_string()),
                _ => None,
            });
            assert_eq!(
                first.as_deref(),
                Some(harmonic::print::text(&e(&format!("X*{own}({w}*t)"))).as_str()),
                "{}",
                step.text
            );
            // Without damping only the other parity is needed: t times the other function.
            assert_eq!(step.equations[0].rhs, e(&format!("X*t*{other}({w}*t)")));
        }
    }
}

/// Forcing abbreviations are numbered by the position of their term in the file, and the
/// unknown coefficients carry one index through the case: a weight (no abbreviation: `g` is
/// one symbol) and two drives written `F2` before `F1` give `f_1 = F2/m`, `f_2 = F1/m`, and
/// `X_1 ... X_4`.
#[test]
fn names_follow_the_file() {
    let src = SPRING_MASS_SYSTEM.replace(
        r#"{ label = "applied force", expr = "F0*cos(omega*t)" },"#,
        r#"{ label = "weight", expr = "m*g" },
  { label = "second drive", expr = "F2*sin(w2*t)" },
  { label = "first drive", expr = "F1*cos(w1*t)" },"#,
    );
    let params = r#"k = { value = "100", unit = "N/m" }
m = { value = "1", unit = "kg" }
g = { value = "9.81", unit = "m/s^2" }
F1 = { value = "1", unit = "N" }
F2 = { value = "2", unit = "N" }
w1 = { value = "3", unit = "rad/s" }
w2 = { value = "7", unit = "rad/s" }"#;
    let text = format!("name = \"names\"\ntitle = \"names\"\n\n[parameters]\n{params}\n{src}");
    let d = derive_source("names.toml", &text).unwrap_or_else(|f| panic!("{f}"));
    let abbreviations: Vec<(String, Expr)> = d
        .standard
        .amplitudes
        .iter()
        .map(|a| (a.lhs.to_string(), a.rhs.clone()))
        .collect();
    assert_eq!(
        abbreviations,
        [
            ("f_1".to_string(), e("F2/m")),
            ("f_2".to_string(), e("F1/m"))
        ]
    );
    let unknowns: Vec<String> = d
        .steps
        .steps()
        .iter()
        .filter(|s| s.rule == Rule::MatchCoefficients && s.stage == harmonic::steps::Stage::Numeric)
        .flat_map(|s| s.equations.iter().map(|q| q.lhs.to_string()))
        .collect();
    // The constant (the weight) and the two drives: one coefficient each, without damping.
    assert_eq!(unknowns, ["X_1", "X_2", "X_3"]);
}

//! Prescribed motions (`[prescribed]`): a base excitation written with `y = Y sin(omega t)`
//! and `-k*(x - y) - c*(x' - y')` gives the equation of motion of the same problem expanded by
//! hand, by the balance and by Lagrange's equation (a second route), and the step log records
//! the substitution.

use harmonic::derive::Derivation;
use harmonic::report::derive_source;
use harmonic::steps::Rule;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn bundled() -> String {
    std::fs::read_to_string(format!("{ROOT}/derivations/base_excitation.toml")).expect("file")
}

fn derive(text: &str) -> Derivation {
    derive_source("base.toml", text).unwrap_or_else(|f| panic!("{f}\n{text}"))
}

/// The same problem with the base motion expanded by hand.
fn expanded() -> String {
    let text = bundled();
    let start = text.find("[prescribed]").expect("a [prescribed] table");
    let end = text.find("[balance]").expect("[balance]");
    format!("{}{}", &text[..start], &text[end..])
        .replace("-k*(x - y)", "-k*(x - Y*sin(omega*t))")
        .replace("-c*(x' - y')", "-c*(x' - Y*omega*cos(omega*t))")
}

/// The same problem from its energies, with the base motion in V and D.
fn energies() -> String {
    let text = bundled();
    let end = text.find("[balance]").expect("[balance]");
    format!(
        "{}[energy]\nkinetic = \"m*x'^2/2\"\npotential = \"k*(x - y)^2/2\"\ndissipation = \"c*(x' - y')^2/2\"\nforces = []\n",
        &text[..end]
    )
}

#[track_caller]
fn same_equation(a: &Derivation, b: &Derivation) {
    for (x, y) in [
        (&a.eom.inertia, &b.eom.inertia),
        (&a.eom.damping, &b.eom.damping),
        (&a.eom.stiffness, &b.eom.stiffness),
        (&a.eom.forcing, &b.eom.forcing),
    ] {
        assert!(
            harmonic::expr::Expr::sub(x, y).is_identically_zero(),
            "{x} differs from {y}"
        );
    }
    assert_eq!(a.response(), b.response(), "the responses differ");
}

#[test]
fn a_prescribed_base_motion_is_the_motion_expanded_by_hand() {
    let with = derive(&bundled());
    let by_hand = derive(&expanded());
    same_equation(&with, &by_hand);
    assert!(by_hand.model.prescribed.is_empty());
    // The step after the balance substitutes y and y' (y'' is not used).
    let rules: Vec<Rule> = with.steps.steps().iter().map(|s| s.rule).collect();
    assert_eq!(&rules[..2], [Rule::NewtonSecondLaw, Rule::PrescribedMotion]);
    let step = &with.steps.steps()[1];
    let lhs: Vec<String> = step.equations.iter().map(|e| e.lhs.to_string()).collect();
    assert_eq!(lhs[..2], ["y", "y'"]);
    assert_eq!(step.equations[1].rhs.to_string(), "Y*omega*cos(omega*t)");
}

#[test]
fn lagrange_with_a_prescribed_motion_gives_the_same_equation() {
    let with = derive(&energies());
    let balance = derive(&bundled());
    same_equation(&with, &balance);
    let rules: Vec<Rule> = with.steps.steps().iter().map(|s| s.rule).collect();
    assert_eq!(&rules[..2], [Rule::PrescribedMotion, Rule::Lagrange]);
}

#[test]
fn the_json_names_the_prescribed_motion() {
    let d = derive(&bundled());
    let json = serde_json::from_str::<serde_json::Value>(&harmonic::emit::json(&d)).expect("json");
    let p = &json["model"]["prescribed"][0];
    assert_eq!(p["name"], "y");
    assert_eq!(p["expr"], "Y*sin(omega*t)");
    assert_eq!(p["unit"], "m");
}

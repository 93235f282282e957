//! The display rules of the core (`one-fraction`, `factor`, `collect`, `radical-squares`,
//! `combine-radicals`), one case a line, and the shown steps of derivations that use them.
//! The expected forms are worked out by hand; a canonical form is compared structurally
//! with the parsed expectation, so the check does not depend on the printers' order.

use harmonic::expr::{Expr, Symbol};
use harmonic::parse::parse_expr;
use harmonic::steps::Rule;

fn e(s: &str) -> Expr {
    parse_expr(s).expect(s)
}

fn syms(names: &[&str]) -> Vec<Symbol> {
    names.iter().map(|n| Symbol::new(n)).collect()
}

#[track_caller]
fn same(got: Expr, want: &str) {
    assert_eq!(got, e(want), "got {got}, want {want}");
}

#[test]
fn one_fraction() {
    same(e("1/a + 1/b").over_one_denominator(), "(a + b)/(a*b)");
    same(
        e("f0*(a + 1/tau^2)/(4*w^2/tau^2 + (a + 1/tau^2)^2)").over_one_denominator(),
        "f0*tau^2*(a*tau^2 + 1)/(4*w^2*tau^2 + (a*tau^2 + 1)^2)",
    );
    // Already one fraction: unchanged, the sum of squares as written.
    let x1 = "f0*(omega_n^2 - omega^2)/((omega_n^2 - omega^2)^2 + 4*zeta^2*omega^2*omega_n^2)";
    same(e(x1).display_fraction(&syms(&["f0"])), x1);
}

#[test]
fn factor() {
    same(
        e("omega^4 + 2*omega^2*omega_n^2 + omega_n^4").factor_shorter(),
        "(omega^2 + omega_n^2)^2",
    );
    same(
        e("-f0*omega^2 + f0*omega_n^2").factor_shorter(),
        "f0*(omega_n^2 - omega^2)",
    );
    same(
        e("4*a^2 - 12*a*b + 9*b^2").factor_shorter(),
        "(2*a - 3*b)^2",
    );
    same(e("-x^2 - 2*x - 1").factor_shorter(), "-(x + 1)^2");
    // Not a square, and shorter as written.
    let s = "(omega_n^2 - omega^2)^2 + 4*zeta^2*omega^2*omega_n^2";
    same(e(s).factor_shorter(), s);
    same(e("x^2 + y^2").factor_shorter(), "x^2 + y^2");
}

#[test]
fn collect() {
    same(
        e("-2*f_1*omega*omega_n - f_2*omega^2 + f_2*omega_n^2").collect_by(&syms(&["f_1", "f_2"])),
        "f_2*(omega_n^2 - omega^2) - 2*f_1*omega*omega_n",
    );
}

#[test]
fn radical_squares() {
    let wn = |s: &Symbol| s.name() == "omega_n";
    let none = |_: &Symbol| false;
    let r = e("sqrt(omega_n^2*zeta^2 - omega_n^2)");
    same(r.pull_radical_squares(&wn), "omega_n*sqrt(zeta^2 - 1)");
    // omega_n may be negative as far as the core knows: nothing comes out.
    same(
        r.pull_radical_squares(&none),
        "sqrt(omega_n^2*zeta^2 - omega_n^2)",
    );
    same(
        e("sqrt(12*x^2 + 12)").pull_radical_squares(&none),
        "2*sqrt(3*x^2 + 3)",
    );
    same(
        e("(8*a^3*b - 8*a^3)^(1/3)").pull_radical_squares(&|s: &Symbol| s.name() == "a"),
        "2*a*(b - 1)^(1/3)",
    );
}

#[test]
fn combine_radicals() {
    let none = |_: &Symbol| false;
    let c = e("sqrt(3)*sqrt(E*I/(l^3*m))").combine_radicals(&none);
    assert_eq!(c.to_string(), "sqrt(3*E*I/(l^3*m))");
    // Two bases of unknown sign stay apart (sqrt(-1)*sqrt(-1) is not sqrt(1)).
    assert_eq!(
        e("sqrt(x)*sqrt(y)").combine_radicals(&none).to_string(),
        "sqrt(x)*sqrt(y)"
    );
}

/// The equations of every step of `rule` in the file's derivation.
fn shown(file: &str, rule: Rule) -> Vec<Vec<(Expr, Expr)>> {
    let text = std::fs::read_to_string(file).expect(file);
    let d = harmonic::report::derive_source(file, &text).expect("derives");
    d.steps
        .steps()
        .iter()
        .filter(|s| s.rule == rule)
        .map(|s| {
            s.equations
                .iter()
                .map(|q| (q.lhs.clone(), q.rhs.clone()))
                .collect()
        })
        .collect()
}

#[track_caller]
fn has_step(steps: &[Vec<(Expr, Expr)>], want: &[(&str, &str)]) {
    let want: Vec<(Expr, Expr)> = want.iter().map(|(l, r)| (e(l), e(r))).collect();
    assert!(
        steps.contains(&want),
        "no step shows {want:?}; the steps show:\n{}",
        steps
            .iter()
            .map(|s| s
                .iter()
                .map(|(l, r)| format!("  {l} = {r}"))
                .collect::<Vec<_>>()
                .join("\n"))
            .collect::<Vec<_>>()
            .join("\n--\n")
    );
}

#[test]
fn overdamped_roots_take_omega_n_out() {
    let steps = shown("derivations/damped_over.toml", Rule::Homogeneous);
    has_step(
        &steps,
        &[(
            "x",
            "A_1*exp(t*(-omega_n*zeta + omega_n*sqrt(zeta^2 - 1))) + A_2*exp(t*(-omega_n*zeta - omega_n*sqrt(zeta^2 - 1)))",
        )],
    );
}

#[test]
fn critically_damped_coefficients_are_factored_and_collected() {
    let den = "(omega^2 + omega_n^2)^2";
    let steps = shown("derivations/damped_critical.toml", Rule::MatchCoefficients);
    has_step(
        &steps,
        &[
            ("X_1", &format!("f0*(omega_n^2 - omega^2)/{den}")),
            ("X_2", &format!("2*f0*omega*omega_n/{den}")),
        ],
    );
    let steps = shown("derivations/base_excitation.toml", Rule::MatchCoefficients);
    has_step(
        &steps,
        &[
            (
                "X_1",
                &format!("(f_2*(omega_n^2 - omega^2) - 2*f_1*omega*omega_n)/{den}"),
            ),
            (
                "X_2",
                &format!("(f_1*(omega_n^2 - omega^2) + 2*f_2*omega*omega_n)/{den}"),
            ),
        ],
    );
    let steps = shown("derivations/damped_critical.toml", Rule::ParticularSolution);
    has_step(
        &steps,
        &[(
            "x_p",
            &format!("f0*(omega_n^2 - omega^2)*cos(omega*t)/{den} + 2*f0*omega*omega_n*sin(omega*t)/{den}"),
        )],
    );
}

#[test]
fn decaying_drive_coefficients_are_one_fraction() {
    // x'' + omega_n^2 x = f0 e^(-t/tau) cos(omega t): with P = omega_n^2 + 1/tau^2 - omega^2
    // and Q = -2 omega/tau, X_1 = f0 P/(P^2 + Q^2) and X_2 = f0 Q/(P^2 + Q^2); times tau^4/tau^4.
    let p = "(omega_n^2*tau^2 - omega^2*tau^2 + 1)";
    let den = format!("(4*omega^2*tau^2 + {p}^2)");
    let file = "tests/fixtures/simplify/decaying_drive.toml";
    has_step(
        &shown(file, Rule::MatchCoefficients),
        &[
            ("X_1", &format!("f0*tau^2*{p}/{den}")),
            ("X_2", &format!("-2*f0*omega*tau^3/{den}")),
        ],
    );
    has_step(
        &shown(file, Rule::ParticularSolution),
        &[(
            "x_p",
            &format!(
                "f0*tau^2*{p}*exp(-t/tau)*cos(omega*t)/{den} - 2*f0*omega*tau^3*exp(-t/tau)*sin(omega*t)/{den}"
            ),
        )],
    );
}

#[test]
fn natural_frequency_is_one_radical() {
    let steps = shown(
        "tests/fixtures/simplify/cantilever_symbolic.toml",
        Rule::NaturalFrequency,
    );
    let printed: Vec<String> = steps[0].iter().map(|(l, r)| format!("{l} = {r}")).collect();
    assert_eq!(printed[0], "omega_n = sqrt(3*E*I/(l^3*m))");
}

//! The derivation-file loader: the examples load with exact values, and each bad input is
//! reported with its message at the right line and column, several at once.

use harmonic::model::{load, Approximation, Model, ModelError, Motion, System, Term};
use harmonic::parse::parse_expr;
use harmonic::{Expr, Symbol};

/// Contract 1 of DESIGN.md, verbatim.
const CONTRACT: &str = include_str!("fixtures/model/contract.toml");
const SPRING_MASS: &str = include_str!("../derivations/spring_mass.toml");
const PENDULUM: &str = include_str!("../derivations/spring_pendulum.toml");
const PENDULUM_ENERGY: &str = include_str!("../derivations/spring_pendulum_energy.toml");

fn ok(file: &str, src: &str) -> Model {
    load(file, src).unwrap_or_else(|errors| {
        let shown: Vec<String> = errors.iter().map(|e| e.render(file, src)).collect();
        panic!("{file} should load:\n{}", shown.join("\n\n"))
    })
}

fn errors(src: &str) -> Vec<ModelError> {
    match load("bad.toml", src) {
        Ok(_) => panic!("should be refused:\n{src}"),
        Err(e) => e,
    }
}

fn e(src: &str) -> Expr {
    parse_expr(src).unwrap_or_else(|err| panic!("`{src}`: {err}"))
}

/// The contract file with the first occurrence of `from` replaced by `to`.
fn contract_with(from: &str, to: &str) -> String {
    assert!(CONTRACT.contains(from), "the contract has no `{from}`");
    CONTRACT.replacen(from, to, 1)
}

fn param_value(model: &Model, name: &str) -> Option<Expr> {
    model
        .parameters
        .iter()
        .find(|p| p.name == name)
        .unwrap_or_else(|| panic!("no parameter `{name}`"))
        .value
        .clone()
}

fn labels(terms: &[Term]) -> Vec<&str> {
    terms.iter().map(|t| t.label.as_str()).collect()
}

/// The rendered errors as (message, location) pairs: `error: {message}` and ` --> {location}`.
fn rendered(src: &str) -> Vec<(String, String, Option<String>)> {
    errors(src)
        .iter()
        .map(|err| {
            let text = err.render("bad.toml", src);
            let mut lines = text.lines();
            let message = lines
                .next()
                .and_then(|l| l.strip_prefix("error: "))
                .unwrap_or_else(|| panic!("no `error:` line in\n{text}"))
                .to_string();
            let location = lines
                .next()
                .and_then(|l| l.trim_start().strip_prefix("--> "))
                .unwrap_or_else(|| panic!("no `-->` line in\n{text}"))
                .to_string();
            let help = text
                .lines()
                .find_map(|l| l.trim_start().strip_prefix("= help: "))
                .map(str::to_string);
            (message, location, help)
        })
        .collect()
}

/// Checks the errors of `src`: each expected entry is (message, `line:col`); a message ending in
/// `…` is a prefix.
fn check(case: &str, src: &str, expected: &[(&str, &str)]) {
    let found = rendered(src);
    let shown: Vec<String> = found.iter().map(|(m, l, _)| format!("{l}: {m}")).collect();
    assert_eq!(
        found.len(),
        expected.len(),
        "{case}: errors were\n{}",
        shown.join("\n")
    );
    for ((message, location, _), (want, at)) in found.iter().zip(expected) {
        let want_location = if at.is_empty() {
            "bad.toml".to_string()
        } else {
            format!("bad.toml:{at}")
        };
        match want.strip_suffix('…') {
            Some(prefix) => assert!(message.starts_with(prefix), "{case}: message `{message}`"),
            None => assert_eq!(message, want, "{case}"),
        }
        assert_eq!(location, &want_location, "{case}: location of `{message}`");
    }
}

// ----- files that load ---------------------------------------------------------------------------

#[test]
fn contract_example_loads_exactly() {
    let model = ok("contract.toml", CONTRACT);
    assert_eq!(model.name, "spring_mass");
    assert_eq!(model.title, "Spring-mass oscillator");
    assert_eq!(model.file, "contract.toml");
    assert_eq!(model.duration, 10.0);
    assert_eq!(model.approximation, Approximation::None);
    assert_eq!(model.coordinate.symbol, "x");
    assert_eq!(model.coordinate.unit, "m");
    assert_eq!(model.coordinate.motion, Motion::Translation);
    let names: Vec<&str> = model.parameters.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["k", "m", "F0", "omega"]);
    assert_eq!(param_value(&model, "k"), Some(Expr::int(1000)));
    assert_eq!(param_value(&model, "omega"), Some(Expr::ratio(204, 25)));
    assert_eq!(model.parameters[3].written, Some(Expr::ratio(204, 25)));
    assert_eq!(model.parameters[3].unit, "rad/s");
    assert_eq!(model.parameters[3].dimension.to_string(), "1/s");
    assert_eq!(model.parameters[0].about, "spring stiffness");
    assert_eq!(model.initial_position.expr, Expr::ratio(1, 100));
    assert_eq!(model.initial_velocity.expr, Expr::ratio(1, 100));
    let System::Balance { inertia, terms } = &model.system else {
        panic!("expected a balance");
    };
    assert_eq!(inertia.expr, e("m"));
    assert_eq!(labels(terms), ["spring", "applied force"]);
    assert_eq!(terms[0].expr, e("-k*x"));
    assert_eq!(terms[1].expr, e("F0*cos(omega*t)"));
    // The span is the expression's text inside the quotes.
    let span = terms[0].span;
    assert_eq!(&CONTRACT[span.start..span.end], "-k*x");
    assert!(model.missing_values().is_empty());
    assert_eq!(model.values().get(&Symbol::new("m")), Some(&Expr::int(10)));
}

#[test]
fn module_examples_load() {
    for (file, src, name) in [
        ("spring_mass.toml", SPRING_MASS, "spring_mass"),
        ("spring_pendulum.toml", PENDULUM, "spring_pendulum"),
        (
            "spring_pendulum_energy.toml",
            PENDULUM_ENERGY,
            "spring_pendulum_energy",
        ),
    ] {
        assert_eq!(ok(file, src).name, name, "{file}");
    }
}

#[test]
fn spring_mass_example_has_the_table_1_values() {
    let model = ok("spring_mass.toml", SPRING_MASS);
    assert_eq!(model.title, "Spring-mass oscillator (Example 1)");
    let values: Vec<Option<Expr>> = model.parameters.iter().map(|p| p.value.clone()).collect();
    let expected = [
        Expr::int(1000),
        Expr::int(10),
        Expr::int(100),
        Expr::ratio(204, 25),
    ];
    assert_eq!(values, expected.map(Some));
    assert_eq!(model.duration, 10.0);
    assert_eq!(model.initial_position.expr, Expr::ratio(1, 100));
    assert_eq!(model.initial_velocity.expr, Expr::ratio(1, 100));
}

fn check_pendulum_common(model: &Model) {
    let names: Vec<&str> = model.parameters.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["m", "l", "a", "k", "g", "M0", "omega"]);
    let values = [
        ("m", Expr::int(2)),
        ("l", Expr::ratio(1, 2)),
        ("a", Expr::ratio(1, 4)),
        ("k", Expr::int(20)),
        ("g", Expr::ratio(981, 100)),
        ("M0", Expr::int(10)),
        ("omega", Expr::int(4) * Expr::pi()),
    ];
    for (name, value) in values {
        assert_eq!(param_value(model, name), Some(value), "{name}");
    }
    let a = model.parameters.iter().find(|p| p.name == "a");
    assert_eq!(
        a.and_then(|p| p.written.clone()),
        Some(Expr::mul([Expr::ratio(1, 2), Expr::var("l")]))
    );
    assert_eq!(model.coordinate.symbol, "theta");
    assert_eq!(model.coordinate.motion, Motion::Rotation);
    assert!(model.coordinate.dimension.is_dimensionless());
    assert_eq!(model.approximation, Approximation::SmallAngle);
    assert_eq!(model.duration, 2.0);
    assert_eq!(model.initial_position.expr, Expr::ratio(7, 40));
    assert_eq!(model.initial_velocity.expr, Expr::zero());
}

#[test]
fn spring_pendulum_in_balance_form() {
    let model = ok("spring_pendulum.toml", PENDULUM);
    check_pendulum_common(&model);
    let System::Balance { inertia, terms } = &model.system else {
        panic!("expected a balance");
    };
    assert_eq!(inertia.expr, e("m*l^2"));
    assert_eq!(labels(terms), ["gravity", "spring", "motor"]);
    let exprs: Vec<&Expr> = terms.iter().map(|t| &t.expr).collect();
    let expected = [
        e("-m*g*l*sin(theta)"),
        e("-k*a^2*sin(theta)*cos(theta)"),
        e("M0*cos(omega*t)"),
    ];
    assert_eq!(exprs, expected.iter().collect::<Vec<_>>());
}

#[test]
fn spring_pendulum_in_energy_form() {
    let model = ok("spring_pendulum_energy.toml", PENDULUM_ENERGY);
    check_pendulum_common(&model);
    let System::Energy {
        kinetic,
        potential,
        dissipation,
        forces,
    } = &model.system
    else {
        panic!("expected energies");
    };
    assert_eq!(kinetic.expr, e("1/2*m*l^2*theta'^2"));
    assert_eq!(
        potential.expr,
        e("m*g*l*(1 - cos(theta)) + 1/2*k*(a*sin(theta))^2")
    );
    assert!(dissipation.is_none());
    assert_eq!(labels(forces), ["motor"]);
    assert_eq!(forces[0].expr, e("M0*cos(omega*t)"));
}

#[test]
fn a_parameter_without_value_stays_symbolic() {
    let src = contract_with(
        r#"k     = { value = "1000", unit = "N/m", about = "spring stiffness" }"#,
        r#"k     = { unit = "N/m" }"#,
    );
    let model = ok("symbolic.toml", &src);
    let k = &model.parameters[0];
    assert_eq!((k.name.as_str(), &k.value, &k.written), ("k", &None, &None));
    assert_eq!(k.about, "");
    assert_eq!(k.dimension.to_string(), "N/m");
    assert_eq!(model.missing_values(), ["k"]);
    assert!(!model.values().contains_key(&Symbol::new("k")));
}

#[test]
fn values_and_initial_conditions_accepted() {
    // (replace, by, parameter or initial key, expected exact value)
    let cases = [
        (
            "position = \"0.01\"",
            "position = 0.01",
            "position",
            Expr::ratio(1, 100),
        ),
        (
            "position = \"0.01\"",
            "position = -2",
            "position",
            Expr::int(-2),
        ),
        (
            "position = \"0.01\"",
            "position = \"F0/k\"",
            "position",
            e("F0/k"),
        ),
        (
            "velocity = \"0.01\"",
            "velocity = 1e-3",
            "velocity",
            Expr::ratio(1, 1000),
        ),
        ("value = \"1000\"", "value = 1000", "k", Expr::int(1000)),
        ("value = \"100\"", "value = 'k/k*100'", "F0", Expr::int(100)),
        (
            "value = \"8.16\"",
            "value = 'sqrt(k/m)*0.816'",
            "omega",
            Expr::ratio(204, 25),
        ),
        (
            "value = \"8.16\"",
            "value = \"sqrt(k/m)\"",
            "omega",
            Expr::int(10),
        ),
        (
            "value = \"8.16\"",
            "value = 8.16",
            "omega",
            Expr::ratio(204, 25),
        ),
        (
            "value = \"8.16\"",
            "value = \"2*pi\"",
            "omega",
            Expr::int(2) * Expr::pi(),
        ),
    ];
    for (from, to, key, want) in cases {
        let model = ok("case.toml", &contract_with(from, to));
        let got = match key {
            "position" => model.initial_position.expr.clone(),
            "velocity" => model.initial_velocity.expr.clone(),
            name => param_value(&model, name).unwrap_or_else(Expr::zero),
        };
        assert_eq!(got, want, "{to}");
    }
}

#[test]
fn parameters_keep_file_order_and_strings_may_be_multi_line() {
    // A parameter written as its own [parameters.NAME] table still comes in file order.
    let src = contract_with(
        "F0    = { value = \"100\",  unit = \"N\",   about = \"force amplitude\" }\n",
        "",
    )
    .replacen(
        "[initial]",
        "[parameters.F0]\nvalue = \"\"\"\n100\"\"\"\nunit = 'N'\n\n[initial]",
        1,
    )
    .replacen("\"-k*x\"", "'''-k*x'''", 1);
    let model = ok("order.toml", &src);
    let names: Vec<&str> = model.parameters.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["k", "m", "omega", "F0"]);
    assert_eq!(param_value(&model, "F0"), Some(Expr::int(100)));
    let System::Balance { terms, .. } = &model.system else {
        panic!("expected a balance");
    };
    assert_eq!(terms[0].expr, e("-k*x"));
    // In a multi-line string the error points at the whole value (4 lines lower now).
    let bad = src.replacen("'''-k*x'''", "'''-q*x'''", 1);
    check("multi-line", &bad, &[("unknown symbol `q`", "29:30")]);
}

#[test]
fn symbolic_parameters_may_set_the_initial_conditions() {
    let src = contract_with("position = \"0.01\"", "position = \"x0\"")
        .replacen("velocity = \"0.01\"", "velocity = \"v0\"", 1)
        .replacen(
            "[initial]",
            "x0 = { unit = \"m\" }\nv0 = { unit = \"m/s\" }\n\n[initial]",
            1,
        );
    let model = ok("symbolic.toml", &src);
    assert_eq!(model.initial_position.expr, e("x0"));
    assert_eq!(model.initial_velocity.expr, e("v0"));
    assert_eq!(model.missing_values(), ["x0", "v0"]);
}

#[test]
fn a_value_cannot_use_a_parameter_without_value() {
    let src = contract_with("{ value = \"1000\", unit", "{ unit").replacen(
        "value = \"100\"",
        "value = \"k/10\"",
        1,
    );
    check(
        "uses symbolic",
        &src,
        &[("parameter `F0` uses `k`, which has no value", "15:20")],
    );
}

#[test]
fn defaults_apply() {
    let src = contract_with("duration = 10.0 ", "").replacen("approximation = \"none\"", "", 1);
    let model = ok("defaults.toml", &src);
    assert_eq!(model.duration, 10.0);
    assert_eq!(model.approximation, Approximation::None);
}

/// (case, replace, by, [(message, line:col)]).
type BadCase = (
    &'static str,
    &'static str,
    &'static str,
    &'static [(&'static str, &'static str)],
);

// ----- files that are refused --------------------------------------------------------------------

#[test]
fn bad_inputs_are_reported_where_they_are() {
    // (case, replace, by, [(message, line:col)]); line:col counted in tests/fixtures/model/contract.toml.
    let cases: &[BadCase] = &[
        ("unbalanced parenthesis", "\"F0*cos(omega*t)\"", "\"F0*cos(omega*t\"", &[("unclosed parenthesis", "26:44")]),
        ("unknown symbol", "\"-k*x\"", "\"-q*x\"", &[("unknown symbol `q`", "25:32")]),
        ("malformed number", "value = \"1000\"", "value = \"1.0.0\"", &[("malformed number `1.0.0`", "13:20")]),
        ("unit mismatch", "\"-k*x\"", "\"-k\"", &[("the term `spring` is N/m, expected N", "25:31")]),
        ("invalid name", "\"spring_mass\"", "\"../evil\"", &[("invalid name `../evil`: it names the output folder, so it must match [a-z][a-z0-9_]*", "1:8")]),
        ("division by zero (parser)", "value = \"1000\"", "value = \"1000/(10 - 10)\"", &[("division by zero", "13:25")]),
        ("division by zero (value)", "value = \"10\"", "value = \"k/(k - 1000)\"", &[("division by zero in the value of `m`", "14:20")]),
        ("unknown key", "inertia = \"m\"", "intertia = \"m\"", &[("unknown field `intertia`, expected `inertia` or `terms`", "23:1")]),
        ("bad unit", "unit = \"N/m\"", "unit = \"N/lb\"", &[("invalid unit: unknown unit `lb`…", "13:37")]),
        ("unknown symbol in a call", "omega*t", "w*t", &[("unknown symbol `w`", "26:45")]),
        ("later parameter", "value = \"10\"", "value = \"F0/10\"", &[("parameter `m` uses `F0`, which is defined after it", "14:20")]),
        ("time in a value", "value = \"10\"", "value = \"10*t\"", &[("parameter `m` uses time `t`", "14:23")]),
        ("coordinate in a value", "value = \"10\"", "value = \"x\"", &[("parameter `m` uses the coordinate `x`", "14:20")]),
        ("value dimension", "value = \"100\"", "value = \"k*10\"", &[("the value of `F0` is N/m, but its unit is `N`", "15:20")]),
        ("primed parameter", "\"-k*x\"", "\"-k'*x\"", &[("`k'`: `k` has no derivatives", "25:32")]),
        ("third derivative", "\"-k*x\"", "\"-k*x'''\"", &[("`x'''`: derivatives of `x` beyond the second cannot appear", "25:34")]),
        ("dimensioned cosine", "cos(omega*t)", "cos(m*t)", &[("in the term `applied force`: argument of cos must be dimensionless…", "26:38")]),
        ("time in initial", "position = \"0.01\"", "position = \"t\"", &[("the initial position may not depend on time `t`", "19:13")]),
        ("initial dimension", "velocity = \"0.01\"", "velocity = \"F0/k\"", &[("the initial velocity is m, expected m/s (the unit of `x` per second)", "20:13")]),
        ("inertia dimension", "inertia = \"m\"", "inertia = \"k\"", &[("the inertia is N/m, expected a mass, kg", "23:12")]),
        ("bad motion", "\"translation\"", "\"sliding\"", &[("unknown motion `sliding`", "10:10")]),
        ("bad approximation", "\"none\"", "\"linear\"", &[("unknown approximation `linear`", "4:17")]),
        ("bad duration", "duration = 10.0", "duration = -1", &[("the duration must be a positive number of seconds, found -1", "3:12")]),
        ("coordinate is a parameter", "symbol = \"x\"", "symbol = \"k\"", &[("the coordinate `k` has the name of a parameter", "8:10"), ("unknown symbol `x`", "25:34")]),
        ("coordinate is time", "symbol = \"x\"", "symbol = \"t\"", &[("invalid coordinate: `t` is time and cannot be redefined", "8:10"), ("unknown symbol `x`", "25:34")]),
        ("parameter named pi", "omega = {", "pi = {", &[("invalid parameter name: `pi` is the constant π and cannot be redefined", "16:1"), ("unknown symbol `omega`", "26:45")]),
        ("escaped string points at the value", "\"-k*x\"", "\"-q\\u002Ax\"", &[("unknown symbol `q`", "25:30")]),
        ("string where a table is expected", "k     = { value = \"1000\", unit = \"N/m\", about = \"spring stiffness\" }", "k = \"1000\"", &[("invalid type: string \"1000\", expected a parameter table…", "13:5")]),
        ("number where a string is expected", "unit = \"m\"", "unit = 1", &[("invalid type: integer `1`, expected a string", "9:8")]),
        ("duplicate label", "label = \"applied force\"", "label = \"spring\"", &[("two terms are labelled `spring`", "26:13")]),
        ("both forms", "# [energy]\n# kinetic   = \"1/2*m*l^2*theta'^2\"", "[energy]\nkinetic   = \"1/2*m*x'^2\"\npotential = \"1/2*k*x^2\"", &[("both [balance] and [energy] are given", "30:1")]),
        ("missing coordinate", "[coordinate]\nsymbol = \"x\"                      # x' and x'' denote its first and second time derivatives; t is time\nunit = \"m\"\nmotion = \"translation\"            # or \"rotation\"\n", "", &[("missing table [coordinate]", "")]),
        ("missing unit", "unit = \"m\"\n", "", &[("[coordinate] has no `unit`", "7:1")]),
        ("unknown table", "[balance]", "[other]", &[("unknown field `other`, expected one of…", "22:2")]),
    ];
    for (case, from, to, expected) in cases {
        check(case, &contract_with(from, to), expected);
    }
}

#[test]
fn the_help_lines_say_how_to_fix_it() {
    let cases = [
        (
            "\"-k*x\"",
            "\"-q*x\"",
            "parameters are k, m, F0, omega; the coordinate is x (x', x'')",
        ),
        (
            "\"-k*x\"",
            "\"-k\"",
            "`k` is N/m, so the term `-k` is N/m where N is needed: did you mean `-k*x`?",
        ),
        (
            "\"-k*x\"",
            "\"-k - k*m/m\"",
            "the term `-k - k*m/m` is N/m where N is needed: did you mean `(-k - k*m/m)*x`?",
        ),
        (
            "\"-k*x\"",
            "\"-k*omga*x/omega\"",
            "did you mean `omega`? parameters are k, m, F0, omega; the coordinate is x (x', x'')",
        ),
        (
            "inertia = \"m\"",
            "intertia = \"m\"",
            "did you mean `inertia`?",
        ),
        (
            "\"spring_mass\"",
            "\"../evil\"",
            "use lower-case letters, digits and `_`, e.g. name = \"evil\"",
        ),
        (
            "value = \"10\"",
            "value = \"F0/10\"",
            "a value may use numbers, pi and the parameters above it; move `F0` above `m`",
        ),
    ];
    for (from, to, help) in cases {
        let src = contract_with(from, to);
        let found = rendered(&src);
        assert_eq!(found.len(), 1, "{to}: {found:?}");
        assert_eq!(found[0].2.as_deref(), Some(help), "{to}");
    }
}

#[test]
fn not_toml_at_all() {
    let src = "This is not a derivation file.\n";
    check(
        "not TOML",
        src,
        &[("invalid TOML: key with no value, expected `=`", "1:6")],
    );
    let help = rendered(src).remove(0).2;
    assert!(help.is_some_and(|h| h.contains("TOML")));
}

#[test]
fn missing_tables_have_help_and_no_position() {
    let src = "name = \"a\"\ntitle = \"A\"\n";
    let found = rendered(src);
    let messages: Vec<&str> = found.iter().map(|(m, _, _)| m.as_str()).collect();
    assert_eq!(
        messages,
        [
            "missing table [coordinate]",
            "missing table [initial]",
            "missing table [balance] or [energy]"
        ]
    );
    assert!(found
        .iter()
        .all(|(_, at, help)| at == "bad.toml" && help.is_some()));
    let rendered_missing = errors(src)[0].render("f.toml", src);
    assert!(
        rendered_missing.starts_with("error: missing table [coordinate]\n --> f.toml\n"),
        "{rendered_missing}"
    );
}

#[test]
fn independent_errors_are_reported_together() {
    let src = contract_with("\"-k*x\"", "\"-q*x\"")
        .replacen("omega*t", "w*t", 1)
        .replacen("\"spring_mass\"", "\"Spring\"", 1)
        .replacen("unit = \"N/m\"", "unit = \"N/lb\"", 1);
    check(
        "four errors",
        &src,
        &[
            ("invalid name `Spring`: …", "1:8"),
            ("invalid unit: unknown unit `lb`…", "13:37"),
            ("unknown symbol `q`", "25:32"),
            ("unknown symbol `w`", "26:45"),
        ],
    );
}

#[test]
fn energy_form_checks() {
    let base = PENDULUM_ENERGY;
    let cases: &[(&str, &str, &str)] = &[
        (
            "\"1/2*m*l^2*theta'^2\"",
            "\"1/2*m*l*theta'^2\"",
            "the kinetic energy is N, expected N*m",
        ),
        (
            "\"1/2*m*l^2*theta'^2\"",
            "\"1/2*m*l^2*theta''^2\"",
            "the kinetic energy may not use `theta''`",
        ),
        (
            "\"M0*cos(omega*t)\"",
            "\"M0/l*cos(omega*t)\"",
            "the generalised force `motor` is N, expected N*m",
        ),
        (
            "forces    =",
            "dissipation = \"m*theta'\"\nforces    =",
            "the dissipation function is kg/s, expected kg*m^2/s^3",
        ),
    ];
    for (from, to, message) in cases {
        assert!(base.contains(from), "{from}");
        let src = base.replacen(from, to, 1);
        let found = rendered(&src);
        let messages: Vec<&str> = found.iter().map(|(m, _, _)| m.as_str()).collect();
        assert_eq!(messages, [*message], "{to}");
    }
}

#[test]
fn limits_on_the_size_of_the_system() {
    use harmonic::parse::{MAX_EXPANDED_TERMS, MAX_EXPRESSION_TERMS, MAX_SYSTEM_TERMS};
    let started = std::time::Instant::now();
    // Terms of the balance: 256 load, 258 do not; the error points at the 257th, `spring`.
    let list = |n: usize| {
        let terms: Vec<String> = (0..n)
            .map(|i| format!("  {{ label = \"s{i}\", expr = \"-k*x/{n}\" }},\n"))
            .collect();
        format!("{}  {{ label = \"spring\"", terms.concat())
    };
    ok(
        "t.toml",
        &contract_with("  { label = \"spring\"", &list(MAX_SYSTEM_TERMS - 2)),
    );
    let src = contract_with("  { label = \"spring\"", &list(MAX_SYSTEM_TERMS));
    let line = src
        .lines()
        .position(|l| l.contains("label = \"spring\""))
        .expect("spring")
        + 1;
    check(
        "balance terms",
        &src,
        &[(
            "[balance] lists 258 terms; at most 256 are allowed",
            &format!("{line}:3"),
        )],
    );
    // Generalised forces of the energy form.
    let forces: Vec<String> = (0..=MAX_SYSTEM_TERMS)
        .map(|i| format!("{{ label = \"m{i}\", expr = \"M0*cos(omega*t)\" }}, "))
        .collect();
    let src = PENDULUM_ENERGY.replacen(
        "forces    = [",
        &format!("forces = [{}", forces.concat()),
        1,
    );
    let found = rendered(&src);
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(
        found[0]
            .0
            .starts_with("[energy] lists 258 generalised forces"),
        "{found:?}"
    );

    // Written terms of one expression: 1000 load, 1001 do not (also in a parameter's value).
    let sum = |n: usize| vec!["x"; n].join("+");
    let src = contract_with(
        "\"-k*x\"",
        &format!(
            "\"-k*({})/{MAX_EXPRESSION_TERMS}\"",
            sum(MAX_EXPRESSION_TERMS)
        ),
    );
    ok("t.toml", &src);
    let src = contract_with(
        "\"-k*x\"",
        &format!("\"-k*({})\"", sum(MAX_EXPRESSION_TERMS + 1)),
    );
    let (line, text) = src
        .lines()
        .enumerate()
        .find(|(_, l)| l.contains("-k*(x+x"))
        .expect("the long sum");
    // The 1001st term is the `x` after the 1000th `+`.
    let plus = text
        .match_indices('+')
        .nth(MAX_EXPRESSION_TERMS - 1)
        .expect("+")
        .0;
    check(
        "expression terms",
        &src,
        &[(
            "the expression has 1001 terms; an expression may have at most 1000",
            &format!("{}:{}", line + 1, plus + 2),
        )],
    );
    let value = format!(
        "value = \"{}\"",
        vec!["1"; MAX_EXPRESSION_TERMS + 1].join("+")
    );
    let found = rendered(&contract_with("value = \"1000\"", &value));
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(
        found[0].0.starts_with("the expression has 1001 terms"),
        "{found:?}"
    );
    // 100000 terms (the parser takes them) are refused at once.
    let src = contract_with("\"-k*x\"", &format!("\"-k*({})\"", sum(100_000)));
    assert!(rendered(&src)[0]
        .0
        .starts_with("the expression has 100000 terms"));

    // Expansion: refused before anything multiplies out, pointing at the power.
    let ratios = |expr: &str| {
        let params = "a = { unit = \"1\" }\nb = { unit = \"1\" }\nc = { unit = \"1\" }\n\
                      d = { value = \"1/7\", unit = \"1\" }\n\n[initial]";
        contract_with("F0*cos(omega*t)", expr).replacen("[initial]", params, 1)
    };
    let cases = [
        ("F0*(a+b+c+d)^60*cos(omega*t)", "(a+b+c+d)^60", 39_711),
        ("F0*(a+b)^40*(c+d)^40", "F0*(a+b)^40*(c+d)^40", 1681),
        ("F0*cos(omega*t + (a+b+c)^2000)", "(a+b+c)^2000", 2_003_001),
        // The first part too large on its own is underlined.
        ("F0*(a+b)^10000*(c+d)^10000", "(a+b)^10000", 10001),
    ];
    for (expr, part, bound) in cases {
        let src = ratios(expr);
        let found = errors(&src);
        assert_eq!(found.len(), 1, "{expr}: {found:?}");
        assert!(bound > MAX_EXPANDED_TERMS);
        let span = found[0].span.expect("a span");
        assert_eq!(&src[span.start..span.end], part, "{expr}");
        assert_eq!(
            found[0].label.as_deref(),
            Some(format!("gives up to {bound} terms").as_str()),
            "{expr}"
        );
    }
    // At the limit it loads: C(16 + 3, 3) = 969 terms.
    ok("t.toml", &ratios("F0*(a+b+c+d)^16*cos(omega*t)"));
    let value = "value = \"(1+pi+sqrt(2)+sqrt(3))^20\"";
    let found = rendered(&contract_with("value = \"1000\"", value));
    assert!(
        found[0]
            .0
            .starts_with("the expression is too large to multiply out"),
        "{found:?}"
    );
    assert!(
        started.elapsed().as_secs() < 20,
        "the limits are checked quickly"
    );
}

#[test]
fn no_panic_on_odd_input() {
    let odd = [
        "",
        "\u{0}",
        "name = \"é\"\n",
        "[coordinate]\nsymbol = \"\"\nunit = \"\"\nmotion = \"\"\n",
        "[parameters]\n\"\" = { unit = \"\" }\n\"k'\" = { value = \"\", unit = \"m\" }\n",
        "[initial]\nposition = nan\nvelocity = inf\n",
        "[balance]\ninertia = \"\"\nterms = [{}]\n",
        "[energy]\nkinetic = \"\"\nforces = [{ label = \"\" }]\n",
        "[parameters]\na = { value = \"b\", unit = \"m\" }\nb = { value = \"a\", unit = \"m\" }\n",
        "name = \"a\"\ntitle = \"é\u{301}\"\n[coordinate]\nsymbol = \"é\"\nunit = \"m²\"\nmotion = \"rotation\"\n",
    ];
    for src in odd {
        let errs = errors(src);
        assert!(!errs.is_empty());
        for err in &errs {
            let _ = err.render("odd.toml", src);
        }
    }
}

proptest::proptest! {
    /// Any edit of the contract file loads or is refused, never panics, and every error renders.
    #[test]
    fn edits_never_panic(at in 0usize..2000, len in 0usize..8, insert in "[ -~é\n\"'\\\\]{0,6}") {
        let chars: Vec<char> = CONTRACT.chars().collect();
        let at = at.min(chars.len());
        let end = (at + len).min(chars.len());
        let edited: String = chars[..at]
            .iter()
            .chain(insert.chars().collect::<Vec<_>>().iter())
            .chain(chars[end..].iter())
            .collect();
        if let Err(errors) = load("edit.toml", &edited) {
            proptest::prop_assert!(!errors.is_empty());
            for err in errors {
                let text = err.render("edit.toml", &edited);
                proptest::prop_assert!(text.starts_with("error: "));
                // The fallback for a model left incomplete without a reason must never show.
                proptest::prop_assert!(err.message != "the derivation file is incomplete");
            }
        }
    }
}

#[test]
fn every_file_in_derivations_loads() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/derivations");
    let mut count = 0;
    for entry in std::fs::read_dir(dir).expect("derivations/ is readable") {
        let path = entry.expect("a directory entry").path();
        if path.extension().is_some_and(|e| e == "toml") {
            let src = std::fs::read_to_string(&path).expect("a readable file");
            ok(&path.display().to_string(), &src);
            count += 1;
        }
    }
    assert!(count >= 3, "only {count} derivation files");
}

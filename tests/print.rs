//! The printers: LaTeX and Rust golden cases, text round-trips through the parser, and Rust
//! output compiled with rustc (and clippy, where installed) and checked numerically.

#[path = "print/support.rs"]
mod support;

use harmonic::parse::parse_expr;
use harmonic::print::{latex, latex_equation, rust, rust_ident, text};
use harmonic::{Expr, Symbol};
use std::path::Path;
use std::process::Command;
use support::{env, exprs, has_negative_radical, magnitude, rebuild, value, VARS};

fn p(src: &str) -> Expr {
    parse_expr(src).unwrap_or_else(|e| panic!("{src:?} does not parse: {e:?}"))
}

/// Checks a printer over one-line cases `input => expected`, reporting every mismatch.
fn check(printer: fn(&Expr) -> String, cases: &[(&str, &str)]) {
    let failures: Vec<String> = cases
        .iter()
        .filter_map(|(input, want)| {
            let got = printer(&p(input));
            (got != *want).then(|| format!("{input:?}\n   want {want:?}\n    got {got:?}"))
        })
        .collect();
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

#[test]
fn latex_golden() {
    check(
        latex,
        &[
            ("m*x'' + k*x", r"m \ddot{x} + k x"),
            ("k*x + m*x''", r"m \ddot{x} + k x"),
            ("m*x'' + c*x' + k*x", r"m \ddot{x} + c \dot{x} + k x"),
            ("F0*cos(omega*t)", r"F_{0} \cos\left(\omega t\right)"),
            ("x'' + omega_n^2*x", r"\ddot{x} + \omega_{n}^{2} x"),
            (
                "x'' + 2*zeta*omega_n*x' + omega_n^2*x",
                r"\ddot{x} + 2 \zeta \omega_{n} \dot{x} + \omega_{n}^{2} x",
            ),
            ("sqrt(k/m)", r"\sqrt{\frac{k}{m}}"),
            (
                "f0/(omega_n^2 - omega^2)",
                r"\frac{f_{0}}{\omega_{n}^{2} - \omega^{2}}",
            ),
            (
                "-151029/522100*cos(10*t)",
                r"-\frac{151029}{522100} \cos\left(10 t\right)",
            ),
            ("sqrt(553)/5", r"\frac{\sqrt{553}}{5}"),
            ("500/(553 - 400*pi^2)", r"\frac{500}{553 - 400 \pi^{2}}"),
            ("t*sin(omega_n*t)", r"t \sin\left(\omega_{n} t\right)"),
            ("-x*(r-1)", r"-x \left(r - 1\right)"),
            ("exp(-zeta*omega_n*t)", r"e^{-\zeta \omega_{n} t}"),
            (
                "exp(-t/tau)*cos(omega_d*t)",
                r"e^{-\frac{t}{\tau}} \cos\left(\omega_{d} t\right)",
            ),
            ("theta''", r"\ddot{\theta}"),
            ("x'", r"\dot{x}"),
            ("x'''", r"x^{(3)}"),
            ("x'''^2", r"\left(x^{(3)}\right)^{2}"),
            ("8.16*t", r"\frac{204}{25} t"),
            ("-2/3", r"-\frac{2}{3}"),
            ("T_envelope", r"T_{\mathrm{envelope}}"),
            ("x0 + v0*t", r"x_{0} + v_{0} t"),
            ("Omega*t + phi", r"\phi + \Omega t"),
            (
                "F0/k*cos(omega*t)",
                r"\frac{F_{0}}{k} \cos\left(\omega t\right)",
            ),
            (
                "F0*t*sin(omega_n*t)/(2*m*omega_n)",
                r"\frac{F_{0} t}{2 m \omega_{n}} \sin\left(\omega_{n} t\right)",
            ),
            ("cos(t)/m", r"\frac{\cos\left(t\right)}{m}"),
            ("1/sqrt(x)", r"\frac{1}{\sqrt{x}}"),
            ("x^-2", r"\frac{1}{x^{2}}"),
            ("3/(4*y^2)", r"\frac{3}{4 y^{2}}"),
            ("x^(1/3)", r"\sqrt[3]{x}"),
            ("(a + b)^(3/2)", r"\left(a + b\right)^{3/2}"),
            ("sin(theta)^2", r"\sin^{2}\left(\theta\right)"),
            ("1 - cos(theta)", r"1 - \cos\left(\theta\right)"),
            ("3*2^t", r"3 \cdot 2^{t}"),
            ("2*pi*f*t", r"2 \pi f t"),
            ("sqrt(2)*x", r"\sqrt{2} x"),
            ("3*sqrt(2)/4*x", r"\frac{3 \sqrt{2}}{4} x"),
            ("m*g*l*sin(theta)", r"g l m \sin\left(\theta\right)"),
            ("tan(omega*t)", r"\tan\left(\omega t\right)"),
            ("(1/2)^t", r"\left(\frac{1}{2}\right)^{t}"),
        ],
    );
}

#[test]
fn latex_equations_share_the_coordinate() {
    let cases = [
        (
            "m*x'' + k*x",
            "F0*cos(omega*t)",
            r"m \ddot{x} + k x = F_{0} \cos\left(\omega t\right)",
        ),
        ("x + y", "y'", r"y + x = \dot{y}"),
        (
            "x",
            "A*cos(omega_n*t) + B*sin(omega_n*t)",
            r"x = A \cos\left(\omega_{n} t\right) + B \sin\left(\omega_{n} t\right)",
        ),
    ];
    for (lhs, rhs, want) in cases {
        let (l, r) = latex_equation(&p(lhs), &p(rhs));
        assert_eq!(format!("{l} = {r}"), want, "{lhs} = {rhs}");
    }
}

#[test]
fn text_cases() {
    check(
        text,
        &[
            ("x'' + omega_n^2*x", "x'' + omega_n^2*x"),
            ("3 + x", "x + 3"),
            ("a - b", "a - b"),
            ("-x*(r-1)", "-x*(r - 1)"),
            ("8.16*t", "204*t/25"),
            ("-3.5", "-7/2"),
            ("sqrt(553)/5", "sqrt(553)/5"),
            ("1/sqrt(x)", "1/sqrt(x)"),
            ("x^-2", "1/x^2"),
            ("2^-x", "1/2^x"),
            ("3*x/(4*y^2)", "3*x/(4*y^2)"),
            ("x/(a + b)/2", "(1/2)*x/(a + b)"),
            ("-x^2", "-x^2"),
            ("(-x)^(1/3)", "(-x)^(1/3)"),
            ("x^(3/2)", "x^(3/2)"),
            ("(x^y)^(1/3)", "(x^y)^(1/3)"),
            ("x^y^z", "x^(y^z)"),
            ("exp(-zeta*omega_n*t)", "exp(-zeta*omega_n*t)"),
            ("-pi", "-pi"),
            ("-(x + 1)*sin(y)", "(-x - 1)*sin(y)"),
            ("-((x + 1)*sin(y))", "-((x + 1)*sin(y))"),
            ("z - (x + 1)*sin(y)", "z - (x + 1)*sin(y)"),
            ("0", "0"),
            ("theta'''", "theta'''"),
        ],
    );
}

#[test]
fn rust_cases() {
    check(
        rust,
        &[
            ("-x*(r-1)", "-x * (r - 1.0)"),
            ("-x^2", "-x.powi(2)"),
            ("sqrt(-x)", "(-x).sqrt()"),
            ("(-x)^(1/3)", "(-x).powf(1.0 / 3.0)"),
            ("sin(a + b)", "(a + b).sin()"),
            ("sin(x)^2", "x.sin().powi(2)"),
            ("8.16*t", "(204.0 / 25.0) * t"),
            ("8.16", "204.0 / 25.0"),
            ("-3.5", "-7.0 / 2.0"),
            ("2", "2.0"),
            ("x - 1", "x - 1.0"),
            ("3/(4*x)", "3.0 / (4.0 * x)"),
            ("1/x", "1.0 / x"),
            ("x/(y*z)", "x / (y * z)"),
            ("x^(1/3)", "x.powf(1.0 / 3.0)"),
            ("x^y", "x.powf(y)"),
            ("1/x^(3/2)", "1.0 / x.powf(3.0 / 2.0)"),
            ("sqrt(2)", "2.0_f64.sqrt()"),
            ("-sqrt(2)", "-(2.0_f64.sqrt())"),
            ("1/6 - tan(1)", "-(1.0_f64.tan()) + 1.0 / 6.0"),
            ("-sqrt(2)*sin(x)", "-(2.0_f64.sqrt() * x.sin())"),
            ("-sqrt(2)*x", "-x * 2.0_f64.sqrt()"),
            ("x - sqrt(2)", "x - 2.0_f64.sqrt()"),
            ("sqrt(2 + sqrt(3))", "(3.0_f64.sqrt() + 2.0_f64).sqrt()"),
            ("cos(1)", "1.0_f64.cos()"),
            ("pi", "std::f64::consts::PI"),
            ("sqrt(pi)", "std::f64::consts::PI.sqrt()"),
            ("x'' + omega_n^2*x", "x_ddot + x * omega_n.powi(2)"),
            ("exp(-zeta*omega_n*t)", "(-omega_n * t * zeta).exp()"),
            ("F0*cos(omega*t)", "F0 * (omega * t).cos()"),
            ("self + type", "self_ + type_"),
            ("100000000000000000000*x", "1e20 * x"),
        ],
    );
}

#[test]
fn rust_identifiers() {
    let cases: &[(&str, u8, &str)] = &[
        ("x", 0, "x"),
        ("x", 1, "x_dot"),
        ("x", 2, "x_ddot"),
        ("x", 3, "x_d3"),
        ("omega_n", 0, "omega_n"),
        ("F0", 0, "F0"),
        ("self", 0, "self_"),
        ("Self", 0, "Self_"),
        ("type", 0, "type_"),
        ("fn", 0, "fn_"),
        ("gen", 0, "gen_"),
        ("yield", 0, "yield_"),
        ("type", 1, "type_dot"),
        ("ω", 0, "omega"),
        ("a-b", 0, "a_b"),
        ("1x", 0, "v_1x"),
        ("_", 0, "v__"),
    ];
    for (name, primes, want) in cases {
        assert_eq!(
            rust_ident(&Symbol::with_primes(name, *primes)),
            *want,
            "{name}"
        );
    }
}

#[test]
fn text_round_trips_through_the_parser() {
    let mut failures = Vec::new();
    let mut not_fixed_points = Vec::new();
    let mut checked = 0;
    for e in exprs(0x5eed, 3000, 4) {
        if has_negative_radical(&e) {
            continue;
        }
        if rebuild(&e) != e {
            // Not the printer's business: the constructors do not reproduce this value.
            not_fixed_points.push(text(&e));
            continue;
        }
        checked += 1;
        let t = text(&e);
        match parse_expr(&t) {
            Ok(back) if back == e => {}
            Ok(back) => failures.push(format!("{t}\n    re-parsed as {}", text(&back))),
            Err(err) => failures.push(format!("{t}\n    does not parse: {err:?}")),
        }
    }
    if !not_fixed_points.is_empty() {
        let n = not_fixed_points.len().min(5);
        eprintln!(
            "{} generated values are not fixed points of the constructors, e.g. {:?}",
            not_fixed_points.len(),
            &not_fixed_points[..n]
        );
    }
    let shown: Vec<&String> = failures.iter().take(20).collect();
    assert!(
        failures.is_empty(),
        "{} failures:\n{shown:#?}",
        failures.len()
    );
    assert!(checked >= 2000, "only {checked} values were checked");
}

#[test]
fn printers_are_total_and_deterministic() {
    for e in exprs(0xfeed, 1000, 5) {
        assert_eq!(latex(&e), latex(&e.clone()));
        assert_eq!(rust(&e), rust(&e.clone()));
        assert!(!latex(&e).is_empty() && !rust(&e).is_empty());
    }
}

/// Parameters of the generated functions, in `VARS` order.
fn params() -> String {
    let names: Vec<String> = VARS
        .iter()
        .map(|(n, primes, _)| format!("{}: f64", rust_ident(&Symbol::with_primes(n, *primes))))
        .collect();
    names.join(", ")
}

/// A crate with one function per expression. The allowed lints belong to the harness (many
/// parameters, some unused, `F0` not snake case), not to the printed expressions.
fn generated_source(es: &[Expr], with_main: bool) -> String {
    let mut src =
        String::from("#![allow(non_snake_case, unused_variables, clippy::too_many_arguments)]\n");
    for (i, e) in es.iter().enumerate() {
        src.push_str(&format!(
            "pub fn f{i}({}) -> f64 {{\n    {}\n}}\n",
            params(),
            rust(e)
        ));
    }
    if with_main {
        let args: Vec<String> = VARS.iter().map(|(_, _, v)| format!("{v:?}")).collect();
        src.push_str("fn main() {\n");
        for i in 0..es.len() {
            src.push_str(&format!(
                "    println!(\"{{:?}}\", f{i}({}));\n",
                args.join(", ")
            ));
        }
        src.push_str("}\n");
    }
    src
}

fn run(cmd: &mut Command, what: &str) -> String {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("{what}: cannot run: {e}"));
    assert!(
        out.status.success(),
        "{what} failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn workdir() -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix("harmonic-print-")
        .tempdir_in(std::env::temp_dir())
        .expect("temporary directory")
}

#[test]
fn rust_output_compiles_and_agrees_with_the_tree() {
    let es = exprs(0xc0de, 200, 4);
    let dir = workdir();
    let src = dir.path().join("printed.rs");
    let bin = dir.path().join("printed");
    std::fs::write(&src, generated_source(&es, true)).expect("write source");
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".to_string());
    run(
        Command::new(rustc)
            .args(["--edition", "2021", "-O", "-D", "warnings", "-o"])
            .arg(&bin)
            .arg(&src),
        "rustc",
    );
    let stdout = run(&mut Command::new(&bin), "the compiled program");
    let values: Vec<f64> = stdout
        .lines()
        .map(|l| l.parse().unwrap_or_else(|_| panic!("not a number: {l}")))
        .collect();
    assert_eq!(values.len(), es.len());
    let env = env();
    let mut checked = 0;
    for (e, got) in es.iter().zip(values) {
        // Values that are not finite (a root of a negative number, an overflow) are skipped.
        let Ok(want) = e.eval_f64(&env) else {
            continue;
        };
        let scale = 1.0 + magnitude(e, &value).max(want.abs());
        assert!(
            (got - want).abs() <= 1e-9 * scale,
            "{}\n  rust {}\n  got {got}, eval_f64 gives {want}",
            text(e),
            rust(e)
        );
        checked += 1;
    }
    assert!(checked >= 120, "only {checked} finite cases were compared");
}

fn clippy_driver() -> Option<std::path::PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join("clippy-driver"))
        .find(|p| Path::new(p).is_file())
}

#[test]
fn rust_output_is_clippy_clean() {
    let Some(driver) = clippy_driver() else {
        eprintln!("clippy-driver is not installed; skipping the clippy check");
        return;
    };
    let mut es = exprs(0xc1a9, 300, 4);
    es.extend(
        [
            "-sqrt(2)",
            "-x*(y-1)",
            "sqrt(-x)",
            "8.16*t",
            "100000000000000000000*x",
        ]
        .map(p),
    );
    let dir = workdir();
    let src = dir.path().join("printed.rs");
    std::fs::write(&src, generated_source(&es, false)).expect("write source");
    run(
        Command::new(driver)
            .args(["--edition", "2021", "--crate-type", "lib", "-D", "warnings"])
            .args(["-W", "clippy::all", "--out-dir"])
            .arg(dir.path())
            .arg(&src),
        "clippy",
    );
}

/// Conventional notation (issue #19): in every display printer a product reads the number,
/// the parameters in the order the file writes them, time, the coordinate, the functions; a
/// sum of parameters starts with a positive term. The orders asserted are those of the file
/// `derivations/spring_pendulum.toml` (`-m*g*l*sin(theta)`, `-k*a^2*sin(theta)*cos(theta)`,
/// inertia `m*l^2`) and of the textbook (`ω_n^2 - ω^2`, `2 ζ ω_n ω`).
#[test]
fn products_read_in_the_files_order() {
    let d = harmonic::report::derive_source(
        "derivations/spring_pendulum.toml",
        &std::fs::read_to_string("derivations/spring_pendulum.toml").expect("bundled file"),
    )
    .unwrap_or_else(|f| panic!("{f}"));
    let steps = harmonic::emit::steps_text(&d);
    for want in [
        "m*l^2*theta'' = -m*g*l*sin(theta) - k*a^2*sin(theta)*cos(theta) + M0*cos(omega*t)",
        "-k*a^2*sin(theta)*cos(theta) = -k*a^2*theta",
        "m*l^2*theta'' + (m*g*l + k*a^2)*theta = M0*cos(omega*t)",
        "omega_n = sqrt((m*g*l + k*a^2)/(m*l^2))",
    ] {
        assert!(steps.contains(want), "{want:?} not in\n{steps}");
    }
    let tex = harmonic::emit::steps_latex(&d);
    for want in [
        r"m l^{2} \ddot{\theta} + \left(m g l + k a^{2}\right) \theta",
        r"&= -k a^{2} \theta",
    ] {
        assert!(tex.contains(want), "{want:?} not in\n{tex}");
    }
    // Outside a derivation the same expressions keep the storage order of names, but the
    // coordinate's derivatives still read last in a product and a positive term first.
    assert_eq!(text(&p("theta''*l^2*m")), "m*l^2*theta''");
    assert_eq!(text(&p("-omega^2 + omega_n^2")), "omega_n^2 - omega^2");
    assert_eq!(text(&p("sin(t*sqrt(6)*10)")), "sin(10*sqrt(6)*t)");
    let order = harmonic::print::ReadingOrder {
        coordinate: Some("theta".into()),
        names: vec!["m".into(), "g".into(), "l".into()],
    };
    harmonic::print::with_reading_order(&order, || {
        assert_eq!(text(&p("g*l*m*theta")), "m*g*l*theta");
        assert_eq!(latex(&p("g*l*m*theta")), r"m g l \theta");
        assert_eq!(text(&p("2*omega*omega_n*zeta")), "2*zeta*omega_n*omega");
        // The coordinate inside a function does not put a negative term before the constant,
        // but as a factor it still leads, and a constant forcing stays last.
        assert_eq!(text(&p("m*g*l*(1 - cos(theta))")), "m*g*l*(1 - cos(theta))");
        assert_eq!(latex(&p("1 - cos(theta)")), r"1 - \cos\left(\theta\right)");
        assert_eq!(text(&p("5 - 100*theta")), "-100*theta + 5");
        assert_eq!(text(&p("1 - sin(theta) + theta")), "theta - sin(theta) + 1");
    });
    // The order is restored afterwards.
    assert_eq!(text(&p("g*l*m*theta")), "g*l*m*theta");
}

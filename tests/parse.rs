//! The expression parser: precedence, numbers, symbols, errors with their spans, rendering.

use harmonic::parse::{
    parse_ast, parse_expr, position, render_diagnostic, symbols, translate, AstKind, ParseError,
    Position, Span, MAX_DEPTH, MAX_INPUT_BYTES, MAX_NUMBER_BITS,
};
use harmonic::{Expr, Func, Symbol};

fn expr(src: &str) -> Expr {
    parse_expr(src).unwrap_or_else(|e| panic!("`{src}` should parse: {}", e.render("t", src)))
}

fn err(src: &str) -> ParseError {
    match parse_expr(src) {
        Ok(_) => panic!("`{src}` should be refused"),
        Err(e) => e,
    }
}

fn x() -> Expr {
    Expr::var("x")
}

#[test]
fn equivalent_forms_are_equal() {
    let cases = [
        ("-x^2", "-(x^2)"),
        ("a-b-c", "(a-b)-c"),
        ("a/b/c", "(a/b)/c"),
        ("a/b*c", "(a/b)*c"),
        ("a-b+c", "(a-b)+c"),
        ("a^b^c", "a^(b^c)"),
        ("a+b*c", "a+(b*c)"),
        ("a*b^c", "a*(b^c)"),
        ("-a*b", "(-a)*b"),
        ("-a^-b", "-(a^(-b))"),
        ("2^-1", "1/2"),
        ("x^-1", "1/x"),
        ("a - -b", "a + b"),
        ("--x", "x"),
        ("  x\t+\n1 ", "x+1"),
        ("sin(x)^2", "(sin(x))^2"),
        ("sqrt(x)", "x^(1/2)"),
        ("2*pi*t", "t*pi*2"),
        ("(((x)))", "x"),
        ("x'' * m", "m*x''"),
        ("1/2*m*v^2", "m*v^2/2"),
        ("a-b", "a+(-1)*b"),
        ("a/b", "a*b^-1"),
        ("1e3", "1000"),
        ("1E+3", "1000"),
        ("2.5e-3", "1/400"),
        ("1.", "1"),
        ("cos(-x)", "cos(x)"),
        ("sin(pi/2)", "1"),
        ("sqrt(100)", "10"),
    ];
    for (a, b) in cases {
        assert_eq!(expr(a), expr(b), "`{a}` vs `{b}`");
    }
}

#[test]
fn values() {
    let cases = [
        ("2^3^2", Expr::int(512)),
        ("(2^3)^2", Expr::int(64)),
        ("-2^2", Expr::int(-4)),
        ("(-2)^2", Expr::int(4)),
        ("8.16", Expr::ratio(204, 25)),
        ("1e-3", Expr::ratio(1, 1000)),
        (".5", Expr::ratio(1, 2)),
        ("0.000", Expr::zero()),
        ("10 - 2 - 3", Expr::int(5)),
        ("12 / 2 / 3", Expr::int(2)),
        ("2^-2", Expr::ratio(1, 4)),
        ("pi", Expr::pi()),
        ("x", x()),
        ("x - x", Expr::zero()),
        ("-x", Expr::neg(&x())),
        ("x^2", Expr::powi(&x(), 2)),
        ("x^10000", Expr::powi(&x(), 10000)),
        ("exp(x)", Expr::func(Func::Exp, x())),
        ("tan(x)", Expr::func(Func::Tan, x())),
        ("cos(omega*t)", Expr::cos(Expr::var("omega") * Expr::time())),
        ("a - b", Expr::sub(&Expr::var("a"), &Expr::var("b"))),
        ("a / b", Expr::div(&Expr::var("a"), &Expr::var("b"))),
        ("sqrt(2)", Expr::sqrt(Expr::int(2))),
        ("0^0", Expr::one()),
    ];
    for (src, want) in cases {
        assert_eq!(expr(src), want, "`{src}`");
    }
}

#[test]
fn primes_make_derivative_symbols() {
    let cases = [
        ("x", Symbol::new("x")),
        ("x'", Symbol::with_primes("x", 1)),
        ("theta''", Symbol::with_primes("theta", 2)),
        ("_a1'''", Symbol::with_primes("_a1", 3)),
        ("F0", Symbol::new("F0")),
    ];
    for (src, want) in cases {
        assert_eq!(expr(src), Expr::sym(want), "`{src}`");
    }
}

#[test]
fn symbols_are_listed_with_spans() {
    let src = "m*x'' + k*x - F0*cos(omega*t) + pi";
    let got: Vec<(String, usize, usize)> = symbols(&parse_ast(src).expect("parses"))
        .into_iter()
        .map(|(s, span)| (s.to_string(), span.start, span.end))
        .collect();
    let want = [
        ("m", 0, 1),
        ("x''", 2, 5),
        ("k", 8, 9),
        ("x", 10, 11),
        ("F0", 14, 16),
        ("omega", 21, 26),
        ("t", 27, 28),
    ];
    let want: Vec<(String, usize, usize)> = want
        .iter()
        .map(|&(s, a, b)| (s.to_string(), a, b))
        .collect();
    assert_eq!(got, want);
}

#[test]
fn spans_of_nodes() {
    let ast = parse_ast(" -(a + b)^2 ").expect("parses");
    assert_eq!(ast.span, Span::new(1, 11));
    let AstKind::Neg(pow) = &ast.kind else {
        panic!("expected a negation, got {ast:?}")
    };
    let AstKind::Pow { base, exp } = &pow.kind else {
        panic!("expected a power, got {pow:?}")
    };
    assert_eq!((base.span, exp.span), (Span::new(2, 9), Span::new(10, 11)));
    let call = parse_ast("sin (x, y)").expect("parses");
    let AstKind::Call {
        name,
        name_span,
        args,
    } = &call.kind
    else {
        panic!("expected a call, got {call:?}")
    };
    assert_eq!(
        (name.as_str(), *name_span, args.len()),
        ("sin", Span::new(0, 3), 2)
    );
    assert_eq!(call.span, Span::new(0, 10));
}

/// `(source, message, column of the first caret, number of carets)`; everything is on line 1.
#[test]
fn errors_point_at_the_fault() {
    let cases = [
        ("", "empty expression", 1, 1),
        ("   ", "empty expression", 4, 1),
        ("(x + 1", "unclosed parenthesis", 1, 1),
        ("((x) + 1", "unclosed parenthesis", 1, 1),
        ("sin(x", "unclosed parenthesis", 4, 1),
        ("x + 1)", "unexpected `)`", 6, 1),
        (")", "unexpected `)`", 1, 1),
        ("f(x), y", "unexpected `,`", 5, 1),
        ("(x, y)", "unexpected `,`", 3, 1),
        ("2x", "implicit multiplication is not supported", 1, 2),
        ("3 + 2 x", "implicit multiplication is not supported", 5, 3),
        ("(a)(b)", "implicit multiplication is not supported", 4, 1),
        ("2(x)", "implicit multiplication is not supported", 2, 1),
        ("x +", "expected an expression after `+`", 3, 1),
        ("x * ", "expected an expression after `*`", 3, 1),
        ("x^", "expected an expression after `^`", 2, 1),
        ("-", "expected an expression after `-`", 1, 1),
        (
            "x + * y",
            "expected an expression after `+`, found `*`",
            5,
            1,
        ),
        (
            "(x + )",
            "expected an expression after `+`, found `)`",
            6,
            1,
        ),
        ("()", "expected an expression after `(`, found `)`", 2, 1),
        ("*x", "unexpected `*`", 1, 1),
        ("+x", "unexpected `+`", 1, 1),
        ("x @ y", "unexpected character `@`", 3, 1),
        ("ω * x", "unexpected character `ω`", 1, 1),
        ("x ' ", "unexpected character `'`", 3, 1),
        ("1.2.3", "malformed number `1.2.3`", 1, 5),
        ("1e+", "malformed number `1e+`", 1, 3),
        ("x''''", "too many primes on `x` (at most 3)", 1, 5),
        ("foo(x) + 1", "unknown function `foo`", 1, 3),
        ("2 * x(t)", "unknown function `x`", 5, 1),
        ("sin(x, y)", "`sin` takes one argument, found 2", 1, 9),
        ("sqrt()", "`sqrt` takes one argument, found 0", 1, 6),
        ("1/0", "division by zero", 3, 1),
        ("x / (a - a)", "division by zero", 5, 7),
        ("0^-1", "division by zero", 1, 4),
        ("0^x", "zero raised to a symbolic power is undefined", 1, 3),
        (
            "x^1000000",
            "exponent too large (at most 10000 in absolute value)",
            3,
            7,
        ),
        (
            "x^-10001",
            "exponent too large (at most 10000 in absolute value)",
            3,
            6,
        ),
        (
            "2^10^10",
            "exponent too large (at most 10000 in absolute value)",
            3,
            5,
        ),
        (
            "1e99999",
            "decimal exponent too large in `1e99999` (at most 1000 in absolute value)",
            1,
            7,
        ),
        ("pi'", "`pi` is a constant and has no derivatives", 1, 3),
        ("2*sin", "`sin` is a function", 3, 3),
        (
            "tan(pi/2)",
            "`tan` is undefined at odd multiples of `pi/2`",
            1,
            9,
        ),
        (
            "sqrt(-4)",
            "the square root of a negative number is not real",
            1,
            8,
        ),
        (
            "(-8)^(1/3)",
            "a negative number raised to a fractional power is not real",
            1,
            10,
        ),
    ];
    for (src, message, column, carets) in cases {
        let e = err(src);
        assert_eq!(e.message, message, "message for `{src}`");
        let at = position(src, e.span.start);
        assert_eq!((at.line, at.column), (1, column), "column for `{src}`");
        let len = src
            .get(e.span.start..e.span.end)
            .map_or(0, |s| s.chars().count());
        assert_eq!(len.max(1), carets, "carets for `{src}`");
    }
}

#[test]
fn helps() {
    let cases = [
        ("2x", "write `2*x`"),
        ("k 2.5", "write `k*2.5`"),
        ("x' y", "write `x'*y`"),
        ("(a)(b)", "write `*` between the factors"),
        ("(x", "add the missing `)`"),
        ("foo(x)", "the functions are sin, cos, tan, exp, sqrt"),
        ("sin + 1", "call it: `sin(...)`"),
    ];
    for (src, help) in cases {
        assert_eq!(err(src).help.as_deref(), Some(help), "help for `{src}`");
    }
}

#[test]
fn deep_nesting_is_a_clean_error() {
    let n = 200_000;
    let too_deep = "expression nested too deeply (at most 256 levels)";
    let cases = [
        format!("{}x{}", "(".repeat(n), ")".repeat(n)),
        "(".repeat(n),
        format!("{}x", "-".repeat(n)),
        format!("x{}", "^x".repeat(n)),
        format!("{}x{}", "sin(".repeat(n), ")".repeat(n)),
        format!("{}x{}", "(-".repeat(n), ")".repeat(n)),
    ];
    for src in &cases {
        let e = err(src);
        assert_eq!(e.message, too_deep, "{}", &src[..20]);
        assert!(e.span.start < 4 * MAX_DEPTH + 4, "{}", &src[..20]);
    }
    let e = err(&cases[0]);
    assert_eq!(e.span, Span::new(MAX_DEPTH, MAX_DEPTH + 1));
}

#[test]
fn nesting_up_to_the_limit_is_fine() {
    let d = MAX_DEPTH;
    let cases = [
        format!("{}x{}", "(".repeat(d), ")".repeat(d)),
        format!("{}x{}", "sin(".repeat(d), ")".repeat(d)),
        format!("{}x", "-".repeat(d)),
        format!("{}x{}", "((-".repeat(d / 3), "))".repeat(d / 3)),
        format!("x{}", "^x".repeat(d)),
        format!("{}x", "2^-".repeat(d / 2)),
    ];
    // Parsing and translation use explicit stacks, so a small thread stack is enough.
    let small = std::thread::Builder::new().stack_size(256 * 1024);
    let ok = small.spawn(move || cases.iter().all(|src| parse_expr(src).is_ok()));
    assert_eq!(ok.map(|h| h.join().ok()).ok().flatten(), Some(true));
    let e = err(&format!("{}x{}", "(".repeat(d + 1), ")".repeat(d + 1)));
    assert_eq!(e.span, Span::new(d, d + 1));
}

#[test]
fn long_flat_sums_are_fine() {
    let src = vec!["x"; 100_000].join(" + ");
    assert_eq!(expr(&src), Expr::int(100_000) * x());
    let src = format!("1{}", " - 1".repeat(50_000));
    assert_eq!(expr(&src), Expr::int(-49_999));
}

#[test]
fn exact_arithmetic_is_bounded() {
    let too_large = format!(
        "the exact numbers of this expression are too large (at most about {MAX_NUMBER_BITS} bits may be combined)"
    );
    let cases = [
        vec!["3"; 5000].join("*"),
        vec!["1.001"; 500].join(" * "),
        format!("x*({})", ["1e999"; 3].join(" + 2*")),
        (2..2000)
            .map(|n| format!("1/{n}"))
            .collect::<Vec<_>>()
            .join("+"),
        (2..2000)
            .map(|n| format!("sqrt({n})"))
            .collect::<Vec<_>>()
            .join("*"),
    ];
    for src in &cases {
        assert_eq!(err(src).message, too_large, "{}", &src[..20]);
    }
    // A long polynomial with many decimals is fine.
    let poly: Vec<String> = (0..60)
        .map(|k| format!("0.{:09}*x^{k}", 123_456_789 + k))
        .collect();
    expr(&poly.join(" + "));
    assert_eq!(expr(&vec!["3"; 1000].join("*")), expr("3^1000"));
}

#[test]
fn input_length_is_limited() {
    let src = format!("x{}", " ".repeat(MAX_INPUT_BYTES));
    let e = err(&src);
    assert!(
        e.message.starts_with("expression too long"),
        "{}",
        e.message
    );
    assert_eq!(expr(&format!("x{}", " ".repeat(MAX_INPUT_BYTES - 1))), x());
}

#[test]
fn translate_of_parse_ast_is_parse_expr() {
    for src in ["1/2*m*x'^2", "F0*cos(omega*t) - k*x", "sqrt(k/m)"] {
        let ast = parse_ast(src).expect("parses");
        assert_eq!(translate(&ast), parse_expr(src), "`{src}`");
    }
}

#[test]
fn positions_count_chars() {
    let src = "ab\nωx = 1\n";
    let cases = [
        (0, 1, 1),
        (2, 1, 3),
        (3, 2, 1),
        (5, 2, 2),
        (4, 2, 1),
        (99, 3, 1),
    ];
    for (offset, line, column) in cases {
        assert_eq!(
            position(src, offset),
            Position { line, column },
            "offset {offset}"
        );
    }
}

#[test]
fn renders_implicit_multiplication_on_line_two() {
    let src = "m = 10\nk = 2x\n";
    let e = err("2x");
    assert_eq!(e.label, "a number followed by a symbol");
    let shown = render_diagnostic(
        "spring.toml",
        src,
        Some(e.span.shifted(11)),
        &e.message,
        Some(&e.label),
        e.help.as_deref(),
    );
    let want = "\
error: implicit multiplication is not supported
  --> spring.toml:2:5
  |
2 | k = 2x
  |     ^^ a number followed by a symbol
  |
  = help: write `2*x`
";
    assert_eq!(shown, want);
}

#[test]
fn renders_an_error_at_the_end_of_a_line() {
    let src = "x'' +\nk";
    let e = ParseError::new(
        "expected an expression after `+`",
        Span::new(5, 5),
        "nothing follows this",
    );
    let want = "\
error: expected an expression after `+`
  --> in.txt:1:6
  |
1 | x'' +
  |      ^ nothing follows this
";
    assert_eq!(e.render("in.txt", src), want);
}

#[test]
fn renders_with_non_ascii_tabs_and_wide_line_numbers() {
    let src = format!("{}\tω = 2 @ x", "\n".repeat(11));
    let e = err("ω");
    assert_eq!(e.span, Span::new(0, 2));
    let at = src.find('@').expect("has @");
    let shown = render_diagnostic("f", &src, Some(Span::new(at, at + 1)), "bad", None, None);
    // The column counts chars (the tab is one); the tab is drawn as four spaces, above and
    // below, so the caret stays under the `@`.
    let want = "\
error: bad
   --> f:12:8
   |
12 |     ω = 2 @ x
   |           ^
";
    assert_eq!(shown, want);
    // A double-width char counts one column but takes two cells.
    let src = "k = 中 @";
    let at = src.find('@').expect("has @");
    let shown = render_diagnostic(
        "f",
        src,
        Some(Span::new(at, at + 1)),
        "bad",
        Some("l"),
        None,
    );
    assert!(shown.contains(" --> f:1:7\n"), "{shown}");
    assert!(shown.contains("1 | k = 中 @\n  |        ^ l\n"), "{shown}");
}

#[test]
fn renders_an_error_without_a_span() {
    let shown = render_diagnostic("f.toml", "a = 1\n", None, "missing", None, Some("add it"));
    assert_eq!(shown, "error: missing\n --> f.toml\n = help: add it\n");
    let shown = render_diagnostic("f.toml", "", None, "missing", None, None);
    assert_eq!(shown, "error: missing\n --> f.toml\n");
}

#[test]
fn rendering_never_panics_on_odd_spans() {
    let src = "ωω\nx";
    for (a, b) in [(1, 1), (3, 1), (0, 99), (99, 99), (4, 5), (0, 6)] {
        let shown = render_diagnostic("f", src, Some(Span::new(a, b)), "m", Some("l"), Some("h"));
        assert!(shown.contains('^'), "{shown}");
        // The carets stay on the span's first line.
        let caret_lines = shown.lines().filter(|l| l.contains('^')).count();
        assert_eq!(caret_lines, 1, "{shown}");
        assert!(shown.is_ascii() || shown.contains('ω'), "{shown}");
    }
    for src in ["", "\n", "\r\n", "a\r\nb", "\t\t"] {
        for at in 0..=src.len() {
            let shown = render_diagnostic("f", src, Some(Span::new(at, at)), "m", None, None);
            assert!(
                shown.contains('^') && shown.ends_with('\n'),
                "{src:?} {at}: {shown}"
            );
            assert!(!shown.contains('\r'), "{src:?} {at}: {shown}");
        }
    }
}

proptest::proptest! {
    /// Any input gives a value or an error whose span lies inside the input, and renders.
    #[test]
    fn never_panics(src in "[-+*/^()., 0-9eExy'_a-z@ω\t\n]{0,40}") {
        if let Err(e) = parse_expr(&src) {
            proptest::prop_assert!(e.span.start <= e.span.end && e.span.end <= src.len());
            proptest::prop_assert!(e.render("f", &src).contains('^'));
        }
    }
}

/// Found by the `parse_expr` fuzz target: `0.402^300` folds to one rational, whose printed
/// literal costs more of the exact-number budget than the power did, and equal bases merge
/// their exponents past the exponent limit. The printed text must parse back to the same
/// value or be refused by one of those limits, never fail otherwise.
#[test]
fn fuzz_printed_text_parses_or_meets_a_limit() {
    for src in [
        "111-.4111-.402^3.4111-.402^300",
        "19/999999999999999999899^9919/999999999999999999899^991-z1-z",
        "4^.44*5^.44*5^.44",
        "0.402^300",
        "1 - 0.402^300 + 3/7",
    ] {
        let e = expr(src);
        let printed = harmonic::print::text(&e);
        match parse_expr(&printed) {
            Ok(back) => assert_eq!(back, e, "{src} printed as {printed}"),
            Err(error) => assert!(
                error
                    .message
                    .contains("exact numbers of this expression are too large")
                    || error.message.contains("exponent too large"),
                "{src} printed as {printed}: {error:?}"
            ),
        }
    }
}

/// Found by the `parse_expr` fuzz target: radicals whose exponents differ until their canonical
/// form (`4^(11/25)` is `4194304^(1/25)`, `5^(22/25)` is `2384185791015625^(1/25)`) are merged
/// too, so the product is the same whatever the order in which it was built.
#[test]
fn fuzz_radicals_merge_after_canonical_form() {
    let merged = expr("10^(22/25)");
    for src in [
        "4^.44*5^.44*5^.44",
        "5^.44*4^.44*5^.44",
        "4^(11/25)*5^(22/25)",
        "(4*25)^(11/25)",
    ] {
        assert_eq!(expr(src), merged, "{src}");
    }
}

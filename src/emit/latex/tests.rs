//! Unit tests of the LaTeX layout.

use super::*;

/// A substituted guess: a left side of eight terms, far wider than a line, equal to one
/// forcing term. The whole equation is broken at its terms, the relation leads the right
/// side's line, every line fits, and nothing is lost or reordered.
#[test]
fn a_wide_left_side_breaks_with_the_equation() {
    let term = |s: &str, f: &str| {
        format!("{s} \\frac{{2 \\omega X_{{1}}}}{{\\tau}} e^{{-\\frac{{t}}{{\\tau}}}} \\{f}\\left(\\omega t\\right)")
    };
    let terms: Vec<String> = (0..8)
        .map(|i| {
            term(
                if i % 3 == 2 { "-" } else { "+" },
                if i % 2 == 0 { "sin" } else { "cos" },
            )
        })
        .collect();
    let lhs = terms.join(" ").trim_start_matches("+ ").to_string();
    let rhs = "f_{0} e^{-\\frac{t}{\\tau}} \\cos\\left(\\omega t\\right)";
    let (lines, whole) = equation_lines(&lhs, "=", rhs);
    assert!(whole, "{lines:?}");
    assert!(lines.len() >= 3, "{lines:?}");
    for (i, l) in lines.iter().enumerate() {
        let indent = if i == 0 { 0.0 } else { 6.0 };
        assert!(
            visual_width(l) + indent <= LINE_WIDTH,
            "line {i} too wide: {l}"
        );
    }
    assert_eq!(lines.join(" "), format!("{lhs} = {rhs}"));
    assert!(lines
        .last()
        .is_some_and(|l| l.starts_with("= ") || l.contains(" = ")));
    // A narrow left side stays before the alignment point; a short equation is not broken.
    let (lines, whole) = equation_lines("x_{p}", "=", &lhs);
    assert!(!whole && lines.len() >= 2);
    assert_eq!(lines.join(" "), lhs);
    assert_eq!(equation_lines("x", "=", rhs), (Vec::new(), false));
}

#[test]
fn small_and_large_axes_are_scaled() {
    assert_eq!(tick_scale(4e-4), Some(4));
    assert_eq!(tick_scale(0.0123), Some(2));
    assert_eq!(tick_scale(2.5e5), Some(-5));
    assert_eq!(tick_scale(0.3), None);
    assert_eq!(tick_scale(0.0), None);
}

#[test]
fn conditions() {
    use crate::steps::{Condition, Op};
    let (w1, w2, wn) = (Expr::var("w1"), Expr::var("w2"), Expr::var("omega_n"));
    let c = Condition::rel(w1, Op::Ne, wn.clone()).and(&Condition::rel(w2, Op::Eq, wn));
    assert_eq!(
        condition_latex(&c),
        "w_{1} \\neq \\omega_{n} \\text{ and } w_{2} = \\omega_{n}"
    );
}

//! The [`Markup`]s of the emitters: how a step's sentence and condition look in LaTeX, in
//! Markdown (GitHub's `$…$` math) and in HTML with MathML. The walk over the pieces is
//! [`crate::print::sentence`]'s; this module only says how each kind of piece is set.

use crate::expr::Expr;
use crate::format::escape::escape_html;
use crate::format::escape::{escape_latex, escape_markdown};
use crate::format::number::plain as plain_decimal;
use crate::print::sentence::Markup;
use crate::steps::Op;

/// LaTeX text with `$…$` math.
pub struct Latex;

/// The LaTeX of a relation sign.
fn latex_op(op: Op) -> &'static str {
    match op {
        Op::Eq => " = ",
        Op::Ne => " \\neq ",
        Op::Lt => " < ",
        Op::Le => " \\leq ",
        Op::Gt => " > ",
        Op::Approx => " \\approx ",
    }
}

impl Markup for Latex {
    fn prose(&self, text: &str) -> String {
        escape_latex(text)
    }
    fn name(&self, name: &str) -> String {
        format!("\\texttt{{{}}}", escape_latex(name))
    }
    fn expr(&self, e: &Expr) -> String {
        crate::print::latex(e)
    }
    fn decimal(&self, v: f64) -> String {
        crate::format::number::latex(v)
    }
    fn op(&self, op: Op) -> String {
        latex_op(op).to_string()
    }
    fn plus_minus(&self, unary: bool) -> String {
        if unary { "\\pm " } else { " \\pm " }.to_string()
    }
    fn sign(&self, negative: bool) -> String {
        if negative { " - " } else { " + " }.to_string()
    }
    fn inline(&self, body: String) -> String {
        format!("${body}$")
    }
    fn unit(&self, unit: &str) -> String {
        format!("\\,{}", crate::format::unit::latex_math(unit))
    }
}

/// Markdown text with GitHub's `$…$` math (LaTeX inside).
pub struct Markdown;

impl Markup for Markdown {
    fn prose(&self, text: &str) -> String {
        escape_markdown(text)
    }
    fn name(&self, name: &str) -> String {
        format!("`{}`", name.replace('`', "'"))
    }
    fn expr(&self, e: &Expr) -> String {
        Latex.expr(e)
    }
    fn decimal(&self, v: f64) -> String {
        Latex.decimal(v)
    }
    fn op(&self, op: Op) -> String {
        Latex.op(op)
    }
    fn plus_minus(&self, unary: bool) -> String {
        Latex.plus_minus(unary)
    }
    fn sign(&self, negative: bool) -> String {
        Latex.sign(negative)
    }
    fn inline(&self, body: String) -> String {
        format!("${body}$")
    }
    fn unit(&self, unit: &str) -> String {
        Latex.unit(unit)
    }
}

/// HTML text with inline MathML.
pub struct Html;

impl Markup for Html {
    fn prose(&self, text: &str) -> String {
        escape_html(text)
    }
    fn name(&self, name: &str) -> String {
        format!("<code>{}</code>", escape_html(name))
    }
    fn expr(&self, e: &Expr) -> String {
        crate::print::mathml(e)
    }
    fn decimal(&self, v: f64) -> String {
        let plain = plain_decimal(v).replace('-', "−");
        match plain.split_once('e') {
            Some((mantissa, exp)) => format!(
                "<mrow><mn>{mantissa}</mn><mo>×</mo><msup><mn>10</mn><mn>{exp}</mn></msup></mrow>"
            ),
            None => format!("<mn>{plain}</mn>"),
        }
    }
    fn op(&self, op: Op) -> String {
        let sign = match op {
            Op::Eq => "=",
            Op::Ne => "≠",
            Op::Lt => "&lt;",
            Op::Le => "≤",
            Op::Gt => "&gt;",
            Op::Approx => "≈",
        };
        format!("<mo>{sign}</mo>")
    }
    fn plus_minus(&self, _unary: bool) -> String {
        "<mo>±</mo>".to_string()
    }
    fn sign(&self, negative: bool) -> String {
        if negative {
            "<mo>−</mo>"
        } else {
            "<mo>+</mo>"
        }
        .to_string()
    }
    fn inline(&self, body: String) -> String {
        format!("<math><mrow>{body}</mrow></math>")
    }
    fn unit(&self, unit: &str) -> String {
        format!("<mtext>&#xA0;{}</mtext>", crate::format::unit::html(unit))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::print::sentence::{condition, sentence};
    use crate::steps::{Condition, Formula, Inline, Operand};

    fn example() -> crate::steps::Sentence {
        crate::sentence![
            "The roots ",
            Formula::rel(
                Expr::var("r"),
                Op::Eq,
                Operand::PlusMinus(Expr::zero(), Expr::var("omega_n"))
            ),
            " of the ",
            Inline::Name("spring_1".into()),
            " term & ",
            Formula::rel(Expr::var("zeta"), Op::Approx, 0.5),
            "."
        ]
    }

    #[test]
    fn each_target_sets_math_names_and_prose_its_own_way() {
        assert_eq!(
            sentence(&Latex, &example()),
            "The roots $r = \\pm \\omega_{n}$ of the \\texttt{spring\\_1} term \\& $\\zeta \\approx 0.5$."
        );
        assert_eq!(
            sentence(&Markdown, &example()),
            "The roots $r = \\pm \\omega_{n}$ of the `spring_1` term & $\\zeta \\approx 0.5$."
        );
        let html = sentence(&Html, &example());
        assert!(html.contains("<code>spring_1</code> term &amp; "), "{html}");
        assert!(html.contains("<mo>±</mo><msub><mi>ω</mi>"), "{html}");
        assert!(html.contains("<mo>≈</mo><mn>0.5</mn>"), "{html}");
    }

    #[test]
    fn conditions_join_their_relations_with_and() {
        let c = Condition::rel(Expr::var("omega"), Op::Ne, Expr::var("omega_n"))
            .and(&Condition::rel(Expr::var("zeta"), Op::Lt, Expr::one()));
        assert_eq!(
            condition(&Latex, &c),
            "$\\omega \\neq \\omega_{n}$ and $\\zeta < 1$"
        );
        assert!(condition(&Html, &c).contains("<mo>≠</mo>"));
    }
}

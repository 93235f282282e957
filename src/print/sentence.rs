//! Printing a step's [`Sentence`] and [`Condition`] for one target.
//!
//! A target is a [`Markup`]: how it escapes prose, how it prints one expression and one
//! relation sign, and how it sets mathematics inside a line. The walk over the pieces is
//! written once, here; nothing is parsed back from text.

use crate::expr::Expr;
use crate::steps::{Condition, Formula, Inline, Op, Operand, Sentence};

/// How one output format prints the pieces of a sentence.
pub trait Markup {
    /// Prose, escaped.
    fn prose(&self, text: &str) -> String;
    /// A name from the input file, set as code.
    fn name(&self, name: &str) -> String;
    /// One expression, as the body of a formula.
    fn expr(&self, e: &Expr) -> String;
    /// A decimal rounded for reading, as the body of a formula.
    fn decimal(&self, v: f64) -> String;
    /// A relation sign (or `±`), as the body of a formula, with its spacing.
    fn op(&self, op: Op) -> String;
    /// The `±` sign, with its spacing: between two operands, or `unary` before one.
    fn plus_minus(&self, unary: bool) -> String;
    /// The sign between two terms of a sum: ` + `, or ` - ` when `negative`.
    fn sign(&self, negative: bool) -> String;
    /// A formula's body set inside a line of prose.
    fn inline(&self, body: String) -> String;
    /// A unit (as written in a file, `N/m^2`) after a value, with the space before it.
    fn unit(&self, unit: &str) -> String;
}

/// The body of one operand.
fn operand(m: &impl Markup, o: &Operand) -> String {
    match o {
        Operand::Expr(e) => m.expr(e),
        Operand::Decimal(v) => m.decimal(*v),
        Operand::PlusMinus(center, offset) if center.is_zero() => {
            format!("{}{}", m.plus_minus(true), m.expr(offset))
        }
        Operand::PlusMinus(center, offset) => {
            format!(
                "{}{}{}",
                m.expr(center),
                m.plus_minus(false),
                m.expr(offset)
            )
        }
        Operand::Sum(terms) => {
            let mut out = String::new();
            for t in terms.iter().filter(|t| !t.is_zero()) {
                if out.is_empty() {
                    out.push_str(&m.expr(t));
                } else if t.is_negative_form() {
                    out.push_str(&m.sign(true));
                    out.push_str(&m.expr(&Expr::neg(t)));
                } else {
                    out.push_str(&m.sign(false));
                    out.push_str(&m.expr(t));
                }
            }
            if out.is_empty() {
                out = m.expr(&Expr::zero());
            }
            out
        }
        Operand::Quantity(value, unit) => {
            let body = match value.as_ref() {
                Operand::Expr(e) => match e.as_num().and_then(crate::format::number::exact) {
                    Some(v) => m.decimal(v),
                    None => m.expr(e),
                },
                other => operand(m, other),
            };
            format!("{body}{}", m.unit(unit))
        }
    }
}

/// The body of a formula (without the inline wrapper).
pub fn formula_body(m: &impl Markup, f: &Formula) -> String {
    let mut out = operand(m, &f.first);
    for (op, rhs) in &f.chain {
        out.push_str(&m.op(*op));
        out.push_str(&operand(m, rhs));
    }
    out
}

/// A formula set inside a line.
pub fn formula(m: &impl Markup, f: &Formula) -> String {
    m.inline(formula_body(m, f))
}

/// A sentence: prose escaped, mathematics set inline, names as code.
pub fn sentence(m: &impl Markup, s: &Sentence) -> String {
    s.0.iter()
        .map(|piece| match piece {
            Inline::Text(t) => m.prose(t),
            Inline::Math(f) => formula(m, f),
            Inline::Name(n) => m.name(n),
        })
        .collect()
}

/// A condition: each relation set inline, joined by the prose ` and `.
pub fn condition(m: &impl Markup, c: &Condition) -> String {
    c.0.iter()
        .map(|f| formula(m, f))
        .collect::<Vec<_>>()
        .join(&m.prose(" and "))
}

/// Plain text: prose as it is, mathematics in the input language, names in backquotes.
pub struct Plain;

impl Markup for Plain {
    fn prose(&self, text: &str) -> String {
        text.to_string()
    }
    fn name(&self, name: &str) -> String {
        format!("`{name}`")
    }
    fn expr(&self, e: &Expr) -> String {
        super::text(e)
    }
    fn decimal(&self, v: f64) -> String {
        crate::format::number::plain(v)
    }
    fn op(&self, op: Op) -> String {
        format!(" {} ", op.text())
    }
    fn plus_minus(&self, unary: bool) -> String {
        if unary { "±" } else { " ± " }.to_string()
    }
    fn unit(&self, unit: &str) -> String {
        format!(" {}", unit.trim())
    }
    fn sign(&self, negative: bool) -> String {
        if negative { " - " } else { " + " }.to_string()
    }
    fn inline(&self, body: String) -> String {
        body
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_sentences_print_each_piece_by_its_kind() {
        let omega = Expr::var("omega");
        let wn = Expr::var("omega_n");
        let s = crate::sentence![
            "The frequency ",
            omega.clone(),
            " differs from ",
            Formula::rel(wn.clone(), Op::Eq, Expr::int(10)),
            " in the ",
            Inline::Name("spring".into()),
            " term."
        ];
        assert_eq!(
            s.to_string(),
            "The frequency omega differs from omega_n = 10 in the `spring` term."
        );
        let c = Condition::rel(omega.clone(), Op::Ne, wn.clone()).and(&Condition::rel(
            Expr::var("zeta"),
            Op::Lt,
            Expr::one(),
        ));
        assert_eq!(c.to_string(), "omega != omega_n and zeta < 1");
        let roots = Formula::rel(
            Expr::var("r"),
            Op::Eq,
            Operand::PlusMinus(Expr::zero(), Expr::mul([Expr::var("i"), wn])),
        );
        assert_eq!(roots.to_string(), "r = ±i*omega_n");
        let r = Expr::var("r");
        let polynomial = Formula::from(Operand::Sum(vec![
            Expr::powi(&r, 2),
            Expr::zero(),
            Expr::mul([Expr::int(-3), r.clone()]),
            Expr::var("omega_n"),
        ]));
        assert_eq!(polynomial.to_string(), "r^2 - 3*r + omega_n");
        assert_eq!(
            Formula::rel(Expr::var("zeta"), Op::Approx, 0.0707106781).to_string(),
            "zeta ≈ 0.0707107"
        );
    }
}

//! Printers for [`Expr`]: plain text, LaTeX, MathML, Rust and JavaScript.
//!
//! Storage order is not display order. They share one precedence table (`prec`), one
//! `parenthesize` helper and one layout of a product (`shape`: quotients `a * b^-1`,
//! negative terms `-1 * b` and roots `u^(1/2)` read back as `a/b`, `a - b` and `sqrt(u)`).
//! Two traits hold the operator rules once for each kind of target: `code::CodeTarget` for
//! Rust and JavaScript (a target says how it writes a literal, π, a name, a call and a
//! power) and `math::MathTarget` for LaTeX and MathML (a target says how it writes a number,
//! a fraction, a root, a name and a sign; the trait lays out the reading order of
//! `shape::ReadingOrder`). The text printer writes into one buffer and is its own.
//!
//! **Invariants:** [`text`] re-parses to the same canonical expression; [`rust`] is an `f64`
//! expression whose brackets come from the tree. Printing does no algebra and never panics.

mod code;
mod js;
mod latex;
mod math;
mod mathml;
mod prec;
mod rust;
pub mod sentence;
mod shape;
mod text;

use crate::expr::Expr;
use code::CodeTarget;
use math::MathTarget;

pub use js::js_ident;
pub use rust::rust_ident;
pub use shape::{with_reading_order, OrderGuard, ReadingOrder};

/// Plain text in the input language that re-parses to the same expression:
/// `x'' + x*omega_n^2`, `204*t/25`, `sqrt(553)/5`, `-x*(r - 1)`.
///
/// A sum keeps its canonical order with the constant moved to the end.
pub fn text(e: &Expr) -> String {
    text::TextPrinter::for_expr(e).print(e).text
}

/// The length in bytes of [`text`] in storage order (sums with their constant last, products
/// as stored), written into a buffer kept per thread instead of a new string: for comparing
/// the printed lengths of candidate forms in the derivation, which must not depend on the
/// reading order its artifacts are displayed in.
pub(crate) fn text_len(e: &Expr) -> usize {
    thread_local! {
        static BUFFER: std::cell::RefCell<String> = const { std::cell::RefCell::new(String::new()) };
    }
    BUFFER.with(|b| {
        let mut b = b.borrow_mut();
        b.clear();
        text::TextPrinter::in_storage_order().write_into(e, &mut b);
        b.len()
    })
}

/// LaTeX math (without `$` delimiters), ordered for reading: `m \ddot{x} + k x`,
/// `\frac{F_{0}}{k} \cos\left(\omega t\right)`, `\omega_{n}^{2} x`.
pub fn latex(e: &Expr) -> String {
    latex::LatexPrinter::for_exprs(&[e]).print(e).text
}

/// The two sides of the LaTeX equation `lhs = rhs`. Both are ordered with the same
/// coordinates (the names that appear with primes on either side).
pub fn latex_equation(lhs: &Expr, rhs: &Expr) -> (String, String) {
    let printer = latex::LatexPrinter::for_exprs(&[lhs, rhs]);
    (printer.print(lhs).text, printer.print(rhs).text)
}

/// A Rust `f64` expression, with symbols named by [`rust_ident`]:
/// `(204.0 / 25.0) * t`, `x.powi(2)`, `(omega * t).cos()`, `std::f64::consts::PI`.
pub fn rust(e: &Expr) -> String {
    rust::RustPrinter::new().print(e).text
}

/// MathML presentation markup (one element, without the `<math>` wrapper), ordered for
/// reading as [`latex`] is: `<msub><mi>F</mi><mn>0</mn></msub>` for `F0`.
pub fn mathml(e: &Expr) -> String {
    mathml::MathmlPrinter::for_exprs(&[e]).print(e).text
}

/// The MathML equation `lhs = rhs` as one `<mrow>`, both sides ordered with the same
/// coordinates.
pub fn mathml_equation(lhs: &Expr, rhs: &Expr) -> String {
    let printer = mathml::MathmlPrinter::for_exprs(&[lhs, rhs]);
    format!(
        "<mrow>{}<mo>=</mo>{}</mrow>",
        printer.print(lhs).text,
        printer.print(rhs).text
    )
}

/// A JavaScript expression (strict mode), with symbols named by [`js_ident`]:
/// `(204 / 25) * t`, `Math.pow(x, 2)`, `Math.cos(omega * t)`, `Math.PI`.
pub fn js(e: &Expr) -> String {
    js::JsPrinter::new().print(e).text
}

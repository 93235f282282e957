//! Printers for `Expr`: plain text, LaTeX and Rust (stub, being written).
use crate::expr::Expr;
/// Plain text that re-parses to the same expression.
pub fn text(e: &Expr) -> String {
    format!("{:?}", e.node())
}

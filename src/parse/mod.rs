//! The expression parser: text → spanned syntax tree ([`AstNode`]) → canonical [`Expr`].
//!
//! The pipeline has two steps, as in regex-syntax: [`parse_ast`] checks the syntax and keeps a
//! byte [`Span`] on every node, then [`translate`] builds the canonical [`Expr`] through the
//! smart constructors and reports meaning errors (unknown function, division by zero, …) at the
//! span of the offending node. [`parse_expr`] does both.
//!
//! Grammar (whitespace is allowed between tokens; there is no implicit multiplication):
//!
//! ```text
//! sum     = product { ("+" | "-") product }
//! product = unary { ("*" | "/") unary }
//! unary   = "-" unary | power
//! power   = atom [ "^" unary ]                  right-associative; `2^-1` is allowed
//! atom    = number | ident | ident "(" [ sum { "," sum } ] ")" | "(" sum ")"
//! number  = ( digits [ "." [digits] ] | "." digits ) [ ("e" | "E") ["+" | "-"] digits ]
//! ident   = [A-Za-z_][A-Za-z0-9_]* { "'" }      the primes count time derivatives
//! ```
//!
//! So `-x^2` is `-(x^2)`, `a-b-c` is `(a-b)-c` and `a^b^c` is `a^(b^c)`.
//!
//! **Input-safety promise:** no input makes the parser panic or overflow the stack. Inputs longer
//! than [`MAX_INPUT_BYTES`] are refused, and nesting (parentheses, calls, unary minus, powers)
//! deeper than [`MAX_DEPTH`] is an error found before the recursion descends. Runs of `+ -` and
//! `* /` are stored as flat [`AstKind::Chain`]s, so long sums do not deepen the tree.
//!
//! Parsing knows nothing about parameters or units: the model layer checks the names returned
//! by [`symbols`] and renders its own errors with [`render_diagnostic`].

mod ast;
mod diag;
mod lexer;
mod parser;
mod translate;

pub use ast::{symbols, AstKind, AstNode, BinOp};
pub use diag::{position, render_diagnostic, ParseError, Position, Span};
pub use parser::parse_ast;
pub use translate::translate;

use crate::expr::Expr;

/// The longest accepted input, in bytes (1 MiB).
pub const MAX_INPUT_BYTES: usize = 1 << 20;
/// The deepest accepted nesting of parentheses, calls, unary minus and powers.
pub const MAX_DEPTH: usize = 256;
/// The most primes accepted after a name by the parser (the model layer may accept fewer).
pub const MAX_PRIMES: u8 = 3;
/// The largest absolute value of a numeric exponent, so that `x^1000000` cannot blow up later.
pub const MAX_POWER_EXPONENT: u32 = 10_000;
/// The functions of the expression language, in the order error messages list them.
pub const FUNCTIONS: [&str; 5] = ["sin", "cos", "tan", "exp", "sqrt"];

/// Parses and translates an expression: `parse_expr("8.16")` is the exact number 204/25.
pub fn parse_expr(src: &str) -> Result<Expr, ParseError> {
    translate(&parse_ast(src)?)
}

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
//! **Input-safety promise:** no input makes parsing or translation panic, overflow the stack or
//! run long. Neither recurses: nesting lives on explicit stacks. Inputs longer than
//! [`MAX_INPUT_BYTES`] are refused; nesting (parentheses, calls, unary minus, powers) deeper than
//! [`MAX_DEPTH`] is an error, so the trees and expressions handed to later, recursive stages
//! stay shallow; runs of `+ -` and `* /` are flat [`AstKind::Chain`]s, so long sums do not
//! deepen them. [`MAX_POWER_EXPONENT`] and [`MAX_NUMBER_BITS`] bound the exact arithmetic.
//! The limits on the size of a derivation file's system ([`MAX_SYSTEM_TERMS`],
//! [`MAX_EXPRESSION_TERMS`], [`MAX_EXPANDED_TERMS`]) are defined here with the others and
//! checked by the model layer.
//!
//! Parsing knows nothing about parameters or units: the model layer checks the names returned
//! by [`symbols`] and renders its own errors with [`render_diagnostic`], the one renderer of
//! error reports.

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
/// About how many bits of exact numbers the sums and products of one expression may combine
/// (see [`translate`]). Ordinary inputs use a few hundred; the bound keeps the slow exact
/// arithmetic of pathological inputs such as `3*3*3*…` under half a second (release build).
pub const MAX_NUMBER_BITS: u64 = 1 << 13;
/// The most terms a `[balance]` may list, and the most generalised forces an `[energy]` may
/// list (checked by the model layer).
pub const MAX_SYSTEM_TERMS: usize = 256;
/// The most terms one expression of a derivation file may write out: each binary `+` or `-`, at
/// any depth, starts one more (checked by the model layer; [`parse_expr`] itself takes any).
pub const MAX_EXPRESSION_TERMS: usize = 1000;
/// The most terms that multiplying out one expression of a derivation file, or bringing it over
/// one denominator, may give, as bounded by [`Expr::combined_terms_bound`] before anything is
/// expanded (checked by the model layer): `(a+b+c+d)^60` would give 39711,
/// `(x+a)^40*(y+b)^40` 1681, and twelve fractions `1/(a_i+b_i)` 24576.
pub const MAX_EXPANDED_TERMS: u64 = 1000;
/// The most nonzero terms of a `[drive]` waveform's Fourier series (`harmonics`). With damping
/// the exact numeric solution's cost grows about as the fourth power of the count (the
/// initial-condition constants sum one exact fraction in pi per harmonic, and their numbers
/// grow): 25 take about 2 s in a release build, 30 about 4 s, 50 would take 35 s.
pub const MAX_HARMONICS: u32 = 30;
/// The functions of the expression language, in the order error messages list them.
pub const FUNCTIONS: [&str; 5] = ["sin", "cos", "tan", "exp", "sqrt"];

/// Parses and translates an expression: `parse_expr("8.16")` is the exact number 204/25.
pub fn parse_expr(src: &str) -> Result<Expr, ParseError> {
    translate(&parse_ast(src)?)
}

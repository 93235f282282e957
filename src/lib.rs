//! harmonic: a derivation engine for forced mechanical vibration.
//!
//! See `ARCHITECTURE.md` for the map of the modules and their invariants.
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod expr;
pub mod parse;
pub mod print;
pub mod units;

pub use expr::{Expr, Func, Node, Rational, Symbol};

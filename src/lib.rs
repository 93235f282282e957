//! harmonic: a derivation engine for forced mechanical vibration.
//!
//! See `ARCHITECTURE.md` for the map of the modules and their invariants.
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod derive;
pub mod expr;
pub mod model;
pub mod parse;
pub mod print;
pub mod solve;
pub mod steps;
pub mod units;

pub use expr::{Expr, Func, Node, Rational, Symbol};

pub mod cli_expr;
pub mod emit;
pub mod report;
pub mod verify;

/// Evaluates the numeric response and its velocity at `times`: rows `(t, q(t), q'(t))`.
pub fn evaluate(d: &derive::Derivation, times: &[f64]) -> Result<Vec<(f64, f64, f64)>, String> {
    let Some(case) = &d.numeric else {
        let missing = d.model.missing_values();
        return Err(if missing.is_empty() {
            "the response could not be decided numerically".to_string()
        } else {
            format!("these parameters have no value: {}", missing.join(", "))
        });
    };
    let t = Symbol::new("t");
    times
        .iter()
        .map(|&tv| {
            let env = |s: &Symbol| (s == &t).then_some(tv);
            let x = case.response.eval(&env).map_err(|e| e.to_string())?;
            let v = case.velocity.eval(&env).map_err(|e| e.to_string())?;
            Ok((tv, x, v))
        })
        .collect()
}

//! The simplifier: an expression built from fuzzer bytes through the smart constructors must
//! have the value of the same tree evaluated directly, wherever both are finite; so must its
//! expansion and its form over a common denominator.
#![no_main]

use harmonic::expr::{Expr, Func, Symbol};
use libfuzzer_sys::fuzz_target;
use std::collections::BTreeMap;

/// Decodes bytes into (expression, direct f64 value) at x = 0.7, y = -1.3.
fn build(bytes: &mut std::slice::Iter<'_, u8>, depth: u32) -> Option<(Expr, f64)> {
    let op = *bytes.next()?;
    if depth > 6 {
        return Some((Expr::var("x"), 0.7));
    }
    Some(match op % 12 {
        0 => {
            let n = i64::from(*bytes.next()? % 19) - 9;
            let d = i64::from(*bytes.next()? % 7) + 1;
            (Expr::ratio(n, d), n as f64 / d as f64)
        }
        1 => (Expr::var("x"), 0.7),
        2 => (Expr::var("y"), -1.3),
        3 => (Expr::pi(), std::f64::consts::PI),
        4 | 5 | 6 | 7 => {
            let (a, va) = build(bytes, depth + 1)?;
            let (b, vb) = build(bytes, depth + 1)?;
            match op % 12 {
                4 => (a + b, va + vb),
                5 => (a - b, va - vb),
                6 => (a * b, va * vb),
                _ => (a / b, va / vb),
            }
        }
        8 => {
            let (a, va) = build(bytes, depth + 1)?;
            let k = i32::from(*bytes.next()? % 7) - 3;
            (Expr::powi(&a, i64::from(k)), va.powi(k))
        }
        9 => {
            let (a, va) = build(bytes, depth + 1)?;
            (Expr::sin(a), va.sin())
        }
        10 => {
            let (a, va) = build(bytes, depth + 1)?;
            (Expr::cos(a), va.cos())
        }
        _ => {
            let (a, va) = build(bytes, depth + 1)?;
            (Expr::func(Func::Exp, a), va.exp())
        }
    })
}

fuzz_target!(|data: &[u8]| {
    let Some((e, direct)) = build(&mut data.iter(), 0) else {
        return;
    };
    if !direct.is_finite() || direct.abs() > 1e6 {
        return;
    }
    let env: BTreeMap<Symbol, f64> = [(Symbol::new("x"), 0.7), (Symbol::new("y"), -1.3)]
        .into_iter()
        .collect();
    for form in [e.clone(), e.expand(), e.together()] {
        if let Ok(v) = form.eval_f64(&env) {
            assert!(
                (v - direct).abs() <= 1e-6 * (1.0 + direct.abs()),
                "{e} -> {form}: {v} vs {direct}"
            );
        }
    }
});

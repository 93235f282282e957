//! `harmonic expr`: simplify an expression and apply one operation, for checking a step by hand.

use crate::expr::{Expr, Symbol};
use crate::parse::{parse_expr, ParseError};
use std::collections::BTreeMap;

fn render(what: &str, src: &str, e: &ParseError) -> String {
    e.render(what, src)
}

fn parse_symbol(s: &str) -> Result<Symbol, String> {
    let e = parse_expr(s).map_err(|e| render("<symbol>", s, &e))?;
    e.as_sym()
        .cloned()
        .ok_or_else(|| format!("error: `{s}` is not a symbol\n"))
}

/// Runs the command and returns what to print, or a rendered error.
pub fn run(
    expression: &str,
    latex: bool,
    rust: bool,
    diff: Option<&str>,
    series: Option<&str>,
    subs: &[String],
) -> Result<String, String> {
    let mut e: Expr =
        parse_expr(expression).map_err(|err| render("<expression>", expression, &err))?;
    if !subs.is_empty() {
        let mut map = BTreeMap::new();
        for s in subs {
            let Some((name, value)) = s.split_once('=') else {
                return Err(format!("error: `--subs {s}` must read name=value\n"));
            };
            let sym = parse_symbol(name.trim())?;
            let v = parse_expr(value).map_err(|err| render("<value>", value, &err))?;
            map.insert(sym, v);
        }
        e = e.subs(&map);
    }
    if let Some(d) = diff {
        let s = parse_symbol(d.trim())?;
        e = e.diff(&s).map_err(|err| format!("error: {err}\n"))?;
    }
    if let Some(spec) = series {
        let Some((vars, order)) = spec.rsplit_once(':') else {
            return Err(format!("error: `--series {spec}` must read SYMBOL:ORDER\n"));
        };
        let order: u32 = match order.trim().parse() {
            Ok(n) if n <= 12 => n,
            _ => {
                return Err(format!(
                    "error: the series order `{order}` must be an integer from 0 to 12\n"
                ))
            }
        };
        let vars = vars
            .split(',')
            .map(|v| parse_symbol(v.trim()))
            .collect::<Result<Vec<_>, _>>()?;
        e = e
            .series(&vars, order)
            .map_err(|err| format!("error: {err}\n"))?;
    }
    if e.is_undefined() {
        return Err("error: the expression divides by zero\n".to_string());
    }
    Ok(if latex {
        crate::print::latex(&e)
    } else if rust {
        crate::print::rust(&e)
    } else {
        crate::print::text(&e)
    })
}

//! The decimal form of a response: the exact response term by term, each constant factor
//! evaluated.

use super::*;

/// The response with every constant factor as a decimal:
/// `0.001 \sin\left(10 t\right) - 0.289272 \cos\left(10 t\right) + …`. Frequencies inside
/// `sin`/`cos` of `c t` are decimals too. `None` if a constant does not evaluate.
pub(in crate::emit) fn decimal_response(e: &Expr) -> Option<String> {
    let t = crate::solve::time();
    // (time-dependent part as printed, summed coefficient), in order of first appearance:
    // terms that differ only in their constant (7/40 cos(w t) and X cos(w t)) are one term.
    let mut terms: Vec<(String, f64)> = Vec::new();
    for term in e.terms() {
        let mut coeff = 1.0;
        let mut powers = Vec::new();
        let mut others = Vec::new();
        for f in term.factors() {
            if !f.contains(&t) {
                coeff *= f.to_f64()?;
            } else if f.as_sym() == Some(&t)
                || matches!(f.node(), Node::Pow(b, _) if b.as_sym() == Some(&t))
            {
                powers.push(latex(f));
            } else {
                others.push(time_factor(f, &t)?);
            }
        }
        powers.extend(others);
        let body = powers.join(" ");
        match terms.iter_mut().find(|(b, _)| *b == body) {
            Some((_, c)) => *c += coeff,
            None => terms.push((body, coeff)),
        }
    }
    let mut out = String::new();
    for (body, coeff) in terms.iter().filter(|(_, c)| *c != 0.0) {
        let magnitude = decimal(coeff.abs());
        let shown = match (body.is_empty(), magnitude == "1") {
            (true, _) => magnitude,
            (false, true) => body.clone(),
            (false, false) => format!("{magnitude} {body}"),
        };
        let sign = match (out.is_empty(), *coeff < 0.0) {
            (true, false) => "",
            (true, true) => "-",
            (false, false) => " + ",
            (false, true) => " - ",
        };
        out.push_str(sign);
        out.push_str(&shown);
    }
    if out.is_empty() {
        out.push('0');
    }
    Some(out)
}

/// A time-dependent factor: `sin(c t)` with `c` as a decimal, otherwise as printed.
pub(super) fn time_factor(f: &Expr, t: &Symbol) -> Option<String> {
    let Node::Func(func, arg) = f.node() else {
        // A sum is one factor of the product: bracketed, or the terms after the first would
        // lose the other factors (`(A_1 sin + A_2 cos) e^{-t/2}`).
        return Some(match f.node() {
            Node::Add(_) => format!("\\left({}\\right)", latex(f)),
            _ => latex(f),
        });
    };
    let mut c = 1.0;
    let mut has_t = false;
    for g in arg.factors() {
        if g.as_sym() == Some(t) && !has_t {
            has_t = true;
        } else if !g.contains(t) {
            c *= g.to_f64()?;
        } else {
            return Some(latex(f));
        }
    }
    if !has_t {
        return Some(latex(f));
    }
    let inner = if c == 1.0 {
        "t".to_string()
    } else if c == -1.0 {
        "-t".to_string()
    } else {
        format!("{} t", decimal(c))
    };
    Some(match func {
        Func::Sin => format!("\\sin\\left({inner}\\right)"),
        Func::Cos => format!("\\cos\\left({inner}\\right)"),
        Func::Tan => format!("\\tan\\left({inner}\\right)"),
        Func::Exp => format!("e^{{{inner}}}"),
    })
}

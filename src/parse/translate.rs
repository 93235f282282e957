//! From the syntax tree to the canonical [`Expr`], through the smart constructors.

use super::ast::{AstKind, AstNode, BinOp};
use super::{ParseError, Span, FUNCTIONS, MAX_NUMBER_BITS, MAX_POWER_EXPONENT};
use crate::expr::{parse_decimal, Expr, Func, Node, NumberError, Rational, Symbol};
use num_traits::Signed;

/// Builds the canonical expression of a syntax tree. Errors point at the offending node:
/// malformed numbers, unknown functions, wrong argument counts, division by (an expression that
/// simplifies to) zero, numeric exponents beyond [`MAX_POWER_EXPONENT`], `pi'`, a function
/// name used as a value, `tan` at an odd multiple of `pi/2`, real roots of negative numbers, and
/// sums and products whose exact numbers would outgrow [`MAX_NUMBER_BITS`].
///
/// The tree is walked with an explicit stack, so a deep tree built by hand cannot overflow the
/// call stack here (later stages recurse over the result, though: keep to
/// [`MAX_DEPTH`](super::MAX_DEPTH)).
pub fn translate(ast: &AstNode) -> Result<Expr, ParseError> {
    // Post-order: a node is built once the values of its children are on `done`.
    // Room for the usual expression, so that the stacks rarely grow.
    let mut todo: Vec<(&AstNode, Option<usize>)> = Vec::with_capacity(32);
    todo.push((ast, None));
    let mut done: Vec<Expr> = Vec::with_capacity(16);
    let mut budget = MAX_NUMBER_BITS;
    while let Some((node, arity)) = todo.pop() {
        let Some(arity) = arity else {
            check_call(node)?;
            let children = node.children();
            todo.push((node, Some(children.len())));
            todo.extend(children.into_iter().rev().map(|c| (c, None)));
            continue;
        };
        let start = done.len().saturating_sub(arity);
        let value = build(node, &done[start..], &mut budget)?;
        done.truncate(start);
        done.push(value);
    }
    done.pop()
        .ok_or_else(|| ParseError::new("internal error: nothing translated", ast.span, "here"))
}

/// Checks a call's name and argument count before its arguments are translated.
fn check_call(node: &AstNode) -> Result<(), ParseError> {
    let AstKind::Call {
        name,
        name_span,
        args,
    } = &node.kind
    else {
        return Ok(());
    };
    if !FUNCTIONS.contains(&name.as_str()) {
        let message = format!("unknown function `{name}`");
        let help = format!("the functions are {}", FUNCTIONS.join(", "));
        let error = ParseError::new(message, *name_span, "unknown function");
        return Err(error.with_help(help));
    }
    if args.len() != 1 {
        let message = format!("`{name}` takes one argument, found {}", args.len());
        let label = match args.len() {
            0 => "called with no argument".to_string(),
            n => format!("called with {n} arguments"),
        };
        return Err(ParseError::new(message, node.span, label));
    }
    Ok(())
}

/// One node from the values of its children.
fn build(node: &AstNode, values: &[Expr], budget: &mut u64) -> Result<Expr, ParseError> {
    let span = node.span;
    match (&node.kind, values) {
        (AstKind::Number(text), []) => parse_decimal(text).map(Expr::num).map_err(|e| match e {
            NumberError::Malformed => {
                ParseError::new(format!("malformed number `{text}`"), span, "not a number")
            }
            NumberError::ExponentTooLarge { max } => ParseError::new(
                format!("decimal exponent too large in `{text}` (at most {max} in absolute value)"),
                span,
                format!("a decimal exponent beyond ±{max}"),
            )
            .with_help(format!(
                "numbers are held exactly, so a literal's exponent must lie between -{max} and {max}"
            )),
        }),
        (AstKind::Ident { name, primes }, []) => ident(name, *primes, span),
        (AstKind::Neg(_), [u]) => Ok(Expr::neg(u)),
        (AstKind::Paren(_), [u]) => Ok(u.clone()),
        (AstKind::Chain { rest, .. }, [first, others @ ..]) => {
            chain(first, rest, others, span, budget)
        }
        (AstKind::Pow { exp, .. }, [b, e]) => power(b, e, exp.span, span),
        (AstKind::Call { name, .. }, [u]) => call(name, u, span),
        _ => Err(ParseError::new(
            "internal error: malformed syntax tree",
            span,
            "here",
        )),
    }
}

fn ident(name: &str, primes: u8, span: Span) -> Result<Expr, ParseError> {
    if name == "pi" {
        return match primes {
            0 => Ok(Expr::pi()),
            _ => Err(ParseError::new(
                "`pi` is a constant and has no derivatives",
                span,
                "a constant with primes",
            )),
        };
    }
    if primes == 0 && FUNCTIONS.contains(&name) {
        let error = ParseError::new(
            format!("`{name}` is a function"),
            span,
            "a function without `(...)`",
        );
        return Err(error.with_help(format!("call it: `{name}(...)`")));
    }
    Ok(Expr::sym(Symbol::with_primes(name, primes)))
}

/// A sum or product built in one call, which is fast for long runs. The parser puts only
/// `+ -` or only `* /` in one chain; should a hand-built chain mix them, what came before a
/// change of kind is folded first, as left-associativity requires.
fn chain(
    first: &Expr,
    rest: &[(BinOp, AstNode)],
    values: &[Expr],
    span: Span,
    budget: &mut u64,
) -> Result<Expr, ParseError> {
    let mut build = |additive: bool, items: Vec<Expr>| {
        let bits = combined_bits(additive, &items);
        if bits > *budget {
            let message = format!(
                "the exact numbers of this expression are too large (at most about \
                 {MAX_NUMBER_BITS} bits may be combined)"
            );
            let label = "exact numbers too large to combine";
            return Err(ParseError::new(message, span, label));
        }
        *budget -= bits;
        Ok(if additive {
            Expr::add(items)
        } else {
            Expr::mul(items)
        })
    };
    let mut items = vec![first.clone()];
    let mut additive = true;
    for (i, ((op, node), v)) in rest.iter().zip(values).enumerate() {
        if i > 0 && op.is_additive() != additive {
            items = vec![build(additive, items)?];
        }
        additive = op.is_additive();
        items.push(match op {
            BinOp::Add | BinOp::Mul => v.clone(),
            BinOp::Sub => Expr::neg(v),
            BinOp::Div if v.is_zero() => {
                return Err(ParseError::new(
                    "division by zero",
                    node.span,
                    "this divisor is zero",
                ))
            }
            BinOp::Div => Expr::pow(v.clone(), Expr::int(-1)),
        });
    }
    build(additive, items)
}

/// About how many bits the exact numbers combined by a sum or product of `items` can grow to:
/// a sum keeps the largest numerator of its coefficients but multiplies their denominators; a
/// product multiplies its coefficients and numeric bases, and adds the exponents of equal
/// bases. Exact arithmetic on large rationals is slow (every step takes a gcd), so
/// [`translate`] spends at most [`MAX_NUMBER_BITS`] of these on one expression.
fn combined_bits(additive: bool, items: &[Expr]) -> u64 {
    let size = |n: &num_bigint::BigInt| {
        if n.magnitude() <= &1u32.into() {
            0
        } else {
            n.bits()
        }
    };
    let (mut numer, mut denom) = (0, 0);
    for item in items {
        let parts = if additive {
            item.terms()
        } else {
            item.factors()
        };
        for part in parts {
            // The coefficient and what follows it, read in place (`split_coeff` without
            // building the rest): a coefficient of 1 has no bits.
            let (c, rest) = match part.node() {
                Node::Num(q) => (Some(q), None),
                Node::Mul(fs) => match (fs[0].as_num(), fs.as_slice()) {
                    (Some(q), [_, only]) => (Some(q), Some(only)),
                    (Some(q), _) => (Some(q), None),
                    (None, _) => (None, None),
                },
                _ => (None, Some(part)),
            };
            let (cn, cd) = c.map_or((0, 0), |q| (size(q.numer()), size(q.denom())));
            numer = if additive { numer.max(cn) } else { numer + cn };
            denom += cd;
            if let (false, Some(Node::Pow(b, e))) = (additive, rest.map(Expr::node)) {
                let e = match e.node() {
                    Node::Num(q) => Some(q),
                    Node::Mul(fs) => fs[0].as_num(),
                    _ => None,
                };
                let b = b.as_num().map_or(0, |q| size(q.numer()) + size(q.denom()));
                let (en, ed) = e.map_or((0, 0), |q| (size(q.numer()), size(q.denom())));
                numer += b + en;
                denom += ed;
            }
        }
    }
    numer + denom
}

fn power(b: &Expr, e: &Expr, exp_span: Span, span: Span) -> Result<Expr, ParseError> {
    let e_num = e.as_num();
    if e_num.is_some_and(|q| q.abs() > Rational::from_integer(MAX_POWER_EXPONENT.into())) {
        let message =
            format!("exponent too large (at most {MAX_POWER_EXPONENT} in absolute value)");
        let label = format!("an exponent beyond ±{MAX_POWER_EXPONENT}");
        return Err(ParseError::new(message, exp_span, label));
    }
    if b.is_zero() && !e.is_zero() && !e_num.is_some_and(Signed::is_positive) {
        return Err(match e_num {
            Some(_) => ParseError::new("division by zero", span, "zero to a negative power"),
            None => ParseError::new(
                "zero raised to a symbolic power is undefined",
                span,
                "zero to a symbolic power",
            ),
        });
    }
    if b.as_num().is_some_and(Signed::is_negative) && e_num.is_some_and(|q| !q.is_integer()) {
        let message = "a negative number raised to a fractional power is not real";
        return Err(ParseError::new(message, span, "not a real number"));
    }
    Ok(Expr::pow(b.clone(), e.clone()))
}

/// A call whose name and argument count [`check_call`] has accepted.
fn call(name: &str, u: &Expr, span: Span) -> Result<Expr, ParseError> {
    match Func::from_name(name) {
        None if u.as_num().is_some_and(Signed::is_negative) => Err(ParseError::new(
            "the square root of a negative number is not real",
            span,
            "not a real number",
        )),
        None => Ok(Expr::sqrt(u.clone())),
        Some(Func::Tan) if odd_half_pi(u) => Err(ParseError::new(
            "`tan` is undefined at odd multiples of `pi/2`",
            span,
            "tan is infinite here",
        )),
        Some(f) => Ok(Expr::func(f, u.clone())),
    }
}

/// True if `e` is `k*pi/2` for an odd integer `k`.
fn odd_half_pi(e: &Expr) -> bool {
    let (c, m) = e.split_coeff();
    let twice = c * Rational::from_integer(2.into());
    *m.node() == Node::Pi && twice.is_integer() && twice.to_integer().bit(0)
}

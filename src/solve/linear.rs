//! Exact solution of small linear systems over expressions (Gaussian elimination).

use super::SolveError;
use crate::expr::{Expr, Node, Symbol};

/// Solves `equations[i] = 0` for `unknowns`, where each equation is linear in the unknowns.
/// Pivots are entries that are not identically zero; results are expanded.
pub fn solve_linear(equations: &[Expr], unknowns: &[Symbol]) -> Result<Vec<Expr>, SolveError> {
    let n = unknowns.len();
    // Rows: coefficients of each unknown, then the negated constant (the right side).
    let mut rows: Vec<Vec<Expr>> = Vec::with_capacity(equations.len());
    for e in equations {
        let row = match row_by_terms(e, unknowns) {
            Some(row) => {
                debug_assert_eq!(
                    Some(&row),
                    row_by_derivatives(e, unknowns).ok().as_ref(),
                    "row of {e:?}"
                );
                row
            }
            None => row_by_derivatives(e, unknowns)?,
        };
        rows.push(row);
    }
    if let Some(values) = cramer_2x2(&rows) {
        return Ok(values);
    }
    let mut pivot_row = 0;
    let mut pivots = Vec::with_capacity(n);
    for col in 0..n {
        let Some(r) = (pivot_row..rows.len()).find(|&r| !rows[r][col].is_identically_zero()) else {
            return Err(SolveError::Singular);
        };
        rows.swap(pivot_row, r);
        let p = rows[pivot_row][col].clone();
        // Dividing by 1, or dividing 0, changes nothing (unless the divisor is undefined,
        // which `Expr::mul` keeps visible).
        if !p.is_one() {
            for entry in &mut rows[pivot_row][col..] {
                if !entry.is_zero() || p.is_undefined() {
                    *entry = Expr::div(entry, &p);
                }
            }
        }
        let pivot = rows[pivot_row].clone();
        for (r, row) in rows.iter_mut().enumerate() {
            if r == pivot_row || row[col].is_identically_zero() {
                continue;
            }
            let f = row[col].clone();
            for (entry, pv) in row[col..].iter_mut().zip(&pivot[col..]) {
                // Subtracting a multiple of 0 changes nothing (with the same exception).
                if !pv.is_zero() || f.is_undefined() {
                    *entry = Expr::sub(entry, &Expr::mul([f.clone(), pv.clone()]));
                }
            }
        }
        pivots.push(pivot_row);
        pivot_row += 1;
    }
    // Any remaining row must read 0 = 0.
    if rows[pivot_row..]
        .iter()
        .any(|r| !r[n].is_identically_zero())
    {
        return Err(SolveError::Singular);
    }
    Ok(pivots.into_iter().map(|r| simplest(&rows[r][n])).collect())
}

/// Two equations in two unknowns by Cramer's rule, `x_i = det_i / det`, with the
/// determinants as products and sums of the entries (not expanded): the cosine and sine
/// coefficients of one frequency come out over `(omega_n^2 - w^2)^2 + (2 zeta omega_n w)^2`
/// instead of with a fraction nested in their denominators, as elimination leaves them.
/// `None` when the system is not 2 x 2 or its determinant is identically zero.
fn cramer_2x2(rows: &[Vec<Expr>]) -> Option<Vec<Expr>> {
    let [r0, r1] = rows else { return None };
    let ([a, b, e], [c, d, f]) = (r0.as_slice(), r1.as_slice()) else {
        return None;
    };
    let det2 = |p: &Expr, q: &Expr, r: &Expr, s: &Expr| {
        Expr::sub(
            &Expr::mul([p.clone(), s.clone()]),
            &Expr::mul([q.clone(), r.clone()]),
        )
    };
    let det = det2(a, b, c, d);
    if det.is_identically_zero() {
        return None;
    }
    Some(vec![
        simplest(&Expr::div(&det2(e, b, f, d), &det)),
        simplest(&Expr::div(&det2(a, e, c, f), &det)),
    ])
}

/// A row of the system: the derivative of `e` by each unknown, then `-e` with every unknown
/// set to 0.
fn row_by_derivatives(e: &Expr, unknowns: &[Symbol]) -> Result<Vec<Expr>, SolveError> {
    let zero_all: std::collections::BTreeMap<Symbol, Expr> =
        unknowns.iter().map(|u| (u.clone(), Expr::zero())).collect();
    let mut row = Vec::with_capacity(unknowns.len() + 1);
    for u in unknowns {
        row.push(e.diff(u)?);
    }
    row.push(Expr::neg(&e.subs(&zero_all)));
    Ok(row)
}

/// [`row_by_derivatives`] read off the terms, when every term is free of the unknowns or a
/// product with one unknown to the first power as a factor and none elsewhere: that
/// unknown's coefficient gets the other factors (the product rule's one term), and the
/// constant gets the free terms. `None` for any other shape.
fn row_by_terms(e: &Expr, unknowns: &[Symbol]) -> Option<Vec<Expr>> {
    let mask = unknowns.iter().fold(0, |m, u| m | Expr::symbol_bit(u));
    let free = |x: &Expr| x.misses_symbols(mask) || !unknowns.iter().any(|u| x.contains(u));
    let mut coefficients: Vec<Vec<Expr>> = vec![Vec::new(); unknowns.len()];
    let mut constant = Vec::new();
    for t in e.terms() {
        if free(t) {
            constant.push(t.clone());
            continue;
        }
        let factors = t.factors();
        let (i, k) = factors
            .iter()
            .enumerate()
            .find_map(|(i, f)| match f.node() {
                Node::Sym(s) => unknowns.iter().position(|u| u == s).map(|k| (i, k)),
                _ => None,
            })?;
        let others = || factors[..i].iter().chain(&factors[i + 1..]);
        if !others().all(&free) {
            return None;
        }
        coefficients[k].push(Expr::mul_of_factors(others()));
    }
    let mut row: Vec<Expr> = coefficients.into_iter().map(Expr::add).collect();
    row.push(Expr::neg(&Expr::add(constant)));
    Some(row)
}

/// The shortest (in print) of the value as it stands, expanded, and over a common
/// denominator; ties keep the earlier candidate, so the choice is deterministic.
///
/// The common denominator is not tried for a sum over more than
/// [`MAX_COMBINED_DENOMINATORS`] distinct symbolic denominators: its numerator would have a
/// term for every product of one term of each other denominator, so it grows exponentially
/// and cannot be the shortest.
pub fn simplest(e: &Expr) -> Expr {
    // A number is its own simplest form, and so is a sum's common denominator when there is
    // none to take: a polynomial with integer coefficients over one denominator is its
    // expansion, already a candidate.
    if e.as_num().is_some() {
        return e.clone();
    }
    // Nor has a monomial (a product of powers of atoms) another form: it is expanded, and
    // over a common denominator it is itself.
    if is_monomial(e) {
        debug_assert_eq!(e.together(), *e, "together of the monomial {e:?}");
        return e.clone();
    }
    let mut candidates = vec![e.clone(), e.expand()];
    if !integer_polynomial(e) && symbolic_denominators(e) <= MAX_COMBINED_DENOMINATORS {
        candidates.push(e.together());
    }
    let mut best = candidates[0].clone();
    let mut best_len = crate::print::text_len(&best);
    for (i, c) in candidates.iter().enumerate().skip(1) {
        // A candidate equal to an earlier one prints the same and cannot be shorter.
        if candidates[..i].contains(c) {
            continue;
        }
        let len = crate::print::text_len(c);
        if len < best_len {
            best = c.clone();
            best_len = len;
        }
    }
    best
}

/// True if no sum occurs in `e`, and every power has a number exponent and a base that is an
/// atom (a symbol, pi or a number).
fn is_monomial(e: &Expr) -> bool {
    e.factors().iter().all(|f| match f.node() {
        Node::Num(_) | Node::Sym(_) | Node::Pi => true,
        Node::Pow(b, x) => {
            x.as_num().is_some() && matches!(b.node(), Node::Num(_) | Node::Sym(_) | Node::Pi)
        }
        _ => false,
    })
}

/// See [`simplest`].
const MAX_COMBINED_DENOMINATORS: usize = 3;

/// True if `e` is a polynomial in its atoms with integer coefficients (no denominator at all),
/// so that `together(e)` is `expand(e)`.
fn integer_polynomial(e: &Expr) -> bool {
    fn integral(e: &Expr) -> bool {
        match e.node() {
            Node::Num(q) => q.is_integer(),
            Node::Add(cs) | Node::Mul(cs) => cs.iter().all(integral),
            Node::Pow(b, x) => integral(b) && x.as_num().is_some(),
            _ => true,
        }
    }
    let yes = e.is_polynomial_form() && integral(e);
    debug_assert!(!yes || e.together() == e.expand(), "together of {e:?}");
    yes
}

/// The number of distinct sums raised to a negative power among the factors of the terms
/// of `e`: the symbolic denominators that bringing `e` over one denominator would multiply.
fn symbolic_denominators(e: &Expr) -> usize {
    let mut bases = std::collections::BTreeSet::new();
    for t in e.terms() {
        for f in t.factors() {
            let (b, x) = f.split_pow();
            if b.terms().len() > 1 && x.as_num().is_some_and(num_traits::Signed::is_negative) {
                bases.insert(b);
            }
        }
    }
    bases.len()
}

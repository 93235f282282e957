//! Equations as LaTeX rows: the printed sides of an aligned display, the estimate of their
//! width and the breaking of a long sum into lines that fit the page.

use super::*;

/// One line of an aligned display: `lhs &= rhs` with an optional module tag.
#[derive(Clone, Debug, Serialize)]
pub(in crate::emit) struct Row {
    /// The left side.
    pub lhs: String,
    /// The relation: `=`, or `\approx` for a decimal form.
    pub rel: &'static str,
    /// The right side.
    pub rhs: String,
    /// `rhs` with constants shown as decimals where exact, or with `\approx` decimals.
    pub rhs_read: String,
    /// The module's equation number(s) for this line, escaped, e.g. `(10)`.
    pub tag: Option<String>,
    /// `rhs_read` broken into lines when it is too wide for one (empty when it fits); lines
    /// after the first start with their sign.
    pub lines: Vec<String>,
    /// True when `lines` hold the whole equation, `lhs`, the relation and `rhs`, because the
    /// left side is too wide to stand before the alignment point.
    pub whole: bool,
}

impl Row {
    /// A row from printed sides; `rhs_read` is `rhs`.
    pub(in crate::emit) fn new(
        lhs: String,
        rel: &'static str,
        rhs: String,
        tag: Option<String>,
    ) -> Row {
        let (lines, whole) = equation_lines(&lhs, rel, &rhs);
        Row {
            lines,
            whole,
            rhs_read: rhs.clone(),
            lhs,
            rel,
            rhs,
            tag,
        }
    }
}

/// The width of a display line, in the units of [`visual_width`] (about one letter of 11 pt
/// math each), that fits the text width of the worked example with room for a tag.
pub(in crate::emit) const LINE_WIDTH: f64 = 60.0;

/// Short rows of an aligned display, two to a line (`a &= b & c &= d`), where both fit the
/// line with room between them; a row with a tag or broken into lines stands alone.
pub(in crate::emit) fn pair_short_rows(rows: Vec<Row>) -> Vec<Row> {
    let width = |r: &Row| visual_width(&r.lhs) + visual_width(&r.rhs_read) + 2.0;
    let alone = |r: &Row| r.tag.is_some() || !r.lines.is_empty();
    let mut out: Vec<Row> = Vec::with_capacity(rows.len());
    let mut rows = rows.into_iter().peekable();
    while let Some(first) = rows.next() {
        let second = rows.next_if(|second| {
            !alone(&first) && !alone(second) && width(&first) + width(second) + 8.0 <= LINE_WIDTH
        });
        out.push(match second {
            Some(second) => Row {
                rhs_read: format!(
                    "{} & {} &{} {}",
                    first.rhs_read, second.lhs, second.rel, second.rhs_read
                ),
                ..first
            },
            None => first,
        });
    }
    out
}

/// A rough width of LaTeX math: a letter or digit counts 1, a binary operator with its
/// spacing 1.6, a function name its letters, a fraction its wider part, a sub- or superscript
/// 0.6 of its content. Good enough to decide where to break a long sum.
pub(in crate::emit) fn visual_width(s: &str) -> f64 {
    let chars: Vec<char> = s.chars().collect();
    width_of(&chars)
}

pub(in crate::emit) fn width_of(cs: &[char]) -> f64 {
    let mut w = 0.0;
    let mut i = 0;
    while i < cs.len() {
        match cs[i] {
            '\\' => {
                let start = i + 1;
                let mut j = start;
                while j < cs.len() && cs[j].is_ascii_alphabetic() {
                    j += 1;
                }
                let name: String = cs[start..j].iter().collect();
                i = j;
                match name.as_str() {
                    "" => {
                        i += 1;
                        w += 0.3;
                    }
                    "frac" | "tfrac" | "dfrac" => {
                        let (a, next) = group(cs, i);
                        let (b, next) = group(cs, next);
                        i = next;
                        w += width_of(a).max(width_of(b)) + 0.6;
                    }
                    "left" | "right" => {
                        if i < cs.len() && cs[i] != '\\' {
                            i += 1;
                        }
                        w += 0.5;
                    }
                    "sqrt" => {
                        let (a, next) = group(cs, i);
                        i = next;
                        w += width_of(a) + 1.5;
                    }
                    "text" | "mathrm" | "dot" | "ddot" | "hat" | "bar" => {
                        let (a, next) = group(cs, i);
                        i = next;
                        w += width_of(a);
                    }
                    "sin" | "cos" | "tan" => w += 2.5,
                    "quad" => w += 1.5,
                    "qquad" => w += 3.0,
                    "cdot" | "times" | "approx" | "neq" | "pm" => w += 1.6,
                    _ => w += 1.0,
                }
            }
            '{' | '}' | ' ' => i += 1,
            '_' | '^' => {
                let (a, next) = group(cs, i + 1);
                i = next;
                w += 0.6 * width_of(a);
            }
            '+' | '-' | '=' => {
                i += 1;
                w += 1.6;
            }
            _ => {
                i += 1;
                w += 1.0;
            }
        }
    }
    w
}

/// The brace group (or single character) at `i`, and the index after it.
pub(in crate::emit) fn group(cs: &[char], i: usize) -> (&[char], usize) {
    if i >= cs.len() {
        return (&[], i);
    }
    if cs[i] != '{' {
        return (&cs[i..i + 1], i + 1);
    }
    let mut depth = 0usize;
    for (j, &c) in cs.iter().enumerate().skip(i) {
        match c {
            '{' => depth += 1,
            '}' => {
                depth = depth.saturating_sub(1);
                if depth == 0 {
                    return (&cs[i + 1..j], j + 1);
                }
            }
            _ => {}
        }
    }
    (&cs[i + 1..], cs.len())
}

/// The top-level terms of a printed sum, each but the first starting with `+ ` or `- `:
/// splits at ` + ` and ` - ` outside braces and `\left…\right`.
pub(in crate::emit) fn split_sum(s: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut depth = 0i32;
    let mut start = 0;
    let bytes = s.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        let rest = &s[i..];
        if rest.starts_with("\\left") {
            depth += 1;
            i += 5;
            continue;
        }
        if rest.starts_with("\\right") {
            depth -= 1;
            i += 6;
            continue;
        }
        match bytes[i] {
            b'{' => depth += 1,
            b'}' => depth -= 1,
            b' ' if depth == 0
                && (rest.starts_with(" + ") || rest.starts_with(" - "))
                && i > start =>
            {
                out.push(s[start..i].to_string());
                start = i + 1;
                i += 3;
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    out.push(s[start..].to_string());
    out
}

/// `rhs` broken into lines of whole terms when `lhs = rhs` is wider than [`LINE_WIDTH`];
/// empty when it fits on one line.
pub(in crate::emit) fn break_lines(lhs: &str, rhs: &str) -> Vec<String> {
    let first_budget = LINE_WIDTH - visual_width(lhs) - 2.0;
    if visual_width(rhs) <= first_budget {
        return Vec::new();
    }
    fill_lines(split_sum(rhs), first_budget)
}

/// The lines of `lhs rel rhs` when it is too wide for one, and whether they hold the whole
/// equation ([`break_whole`]) or only its right side ([`break_lines`]).
pub(in crate::emit) fn equation_lines(lhs: &str, rel: &str, rhs: &str) -> (Vec<String>, bool) {
    match break_whole(lhs, rel, rhs) {
        Some(lines) => (lines, true),
        None => (break_lines(lhs, rhs), false),
    }
}

/// The whole of `lhs rel rhs` broken into lines of whole terms, for an equation whose left
/// side is too wide to stand before the alignment point (the substituted guess, a sum of many
/// terms): the lines of the left side's terms, then the relation and the right side's terms.
/// `None` when the left side is narrow enough for [`break_lines`].
pub(in crate::emit) fn break_whole(lhs: &str, rel: &str, rhs: &str) -> Option<Vec<String>> {
    if visual_width(lhs) <= LINE_WIDTH / 2.0 || visual_width(lhs) + visual_width(rhs) <= LINE_WIDTH
    {
        return None;
    }
    let mut terms = split_sum(lhs);
    let mut right = split_sum(rhs).into_iter();
    if let Some(first) = right.next() {
        terms.push(format!("{rel} {first}"));
    }
    terms.extend(right);
    let lines = fill_lines(terms, LINE_WIDTH - 2.0);
    (!lines.is_empty()).then_some(lines)
}

/// Terms filled into lines, about equally (continuation lines are indented, so they get a
/// budget of `LINE_WIDTH - 6`; the first gets `first_budget`); empty when one line holds all.
pub(in crate::emit) fn fill_lines(terms: Vec<String>, first_budget: f64) -> Vec<String> {
    let total: f64 = terms.iter().map(|t| visual_width(t)).sum();
    let count = (total / (LINE_WIDTH - 6.0)).ceil().max(2.0);
    let target = total / count;
    let mut lines: Vec<String> = Vec::new();
    let mut current = String::new();
    for term in terms {
        let budget = if lines.is_empty() {
            first_budget
        } else {
            LINE_WIDTH - 6.0
        };
        let candidate = if current.is_empty() {
            term.clone()
        } else {
            format!("{current} {term}")
        };
        let width = visual_width(&candidate);
        let full = width > budget || (width > target + 4.0 && (lines.len() as f64) < count - 1.0);
        if !current.is_empty() && full {
            lines.push(std::mem::replace(&mut current, term));
        } else {
            current = candidate;
        }
    }
    if !current.is_empty() {
        lines.push(current);
    }
    if lines.len() < 2 {
        return Vec::new();
    }
    lines
}

pub(in crate::emit) fn row(e: &Equation) -> Row {
    let (lhs, rhs) = latex_equation(&e.lhs, &e.rhs);
    let rhs_read = if is_constant(&e.rhs) {
        constant_latex(&e.rhs)
    } else {
        rhs.clone()
    };
    let (lines, whole) = equation_lines(&lhs, "=", &rhs_read);
    Row {
        lines,
        whole,
        lhs,
        rel: "=",
        rhs,
        rhs_read,
        tag: None,
    }
}

/// The rows of a step, with its citation spread over them: one number per row when there are
/// enough rows (`(10), (11)` tags the first two), otherwise all on the first row.
pub(in crate::emit) fn rows(equations: &[Equation], cites: Option<&str>) -> Vec<Row> {
    let mut out: Vec<Row> = equations.iter().map(row).collect();
    if let Some(c) = cites {
        let parts: Vec<&str> = c.split(", ").collect();
        if parts.len() > 1 && parts.len() <= out.len() {
            for (r, p) in out.iter_mut().zip(parts) {
                r.tag = Some(escape_latex(p));
            }
        } else if let Some(first) = out.first_mut() {
            first.tag = Some(escape_latex(c));
        }
    }
    out
}

/// A case condition as LaTeX math: its relations joined by `\text{ and }`.
pub(in crate::emit) fn condition_latex(c: &Condition) -> String {
    c.0.iter()
        .map(|f| formula_body(&Latex, f))
        .collect::<Vec<_>>()
        .join(" \\text{ and } ")
}

pub(in crate::emit) fn sym_latex(name: &str, primes: u8) -> String {
    latex(&Expr::sym(Symbol::with_primes(name, primes)))
}

//! A recursive-descent parser for unit strings.
//!
//! ```text
//! unit     := product end
//! product  := power (('*' | '·' | '/') power)*          left-associative: N*m/rad, m/s/s
//! power    := atom ('^' exponent)?
//! atom     := name | '1' | '(' product ')'
//! exponent := integer | '(' integer ('/' integer)? ')'   s^-2, m^(2), s^(-1/2)
//! integer  := '-'? digit+
//! ```
//!
//! Spaces may surround any token but never stand for multiplication.

use super::Dimension;
use crate::expr::Rational;
use num_bigint::BigInt;
use num_traits::Zero;

/// The unit names [`parse_unit`] knows, with their exponents of mass, length and time.
pub const KNOWN_UNITS: &[(&str, [i64; 3])] = &[
    ("N", [1, 1, -2]),
    ("kg", [1, 0, 0]),
    ("m", [0, 1, 0]),
    ("s", [0, 0, 1]),
    ("rad", [0, 0, 0]),
    ("Hz", [0, 0, -1]),
    ("J", [1, 2, -2]),
    ("W", [1, 2, -3]),
];

/// How deeply parentheses may nest in a unit string.
const MAX_DEPTH: usize = 32;

/// A unit string that does not parse: what is wrong and where.
#[derive(Clone, PartialEq, Eq, Debug, thiserror::Error)]
#[error("{message}")]
pub struct UnitError {
    /// What is wrong, naming the offending text.
    pub message: String,
    /// The byte range `(start, end)` of the offending text within the unit string; empty at the
    /// end of the string when more was expected.
    pub span: (usize, usize),
    /// A few words on the offending text, shown after the carets of an error report.
    pub label: String,
}

/// Parses a unit string such as `N/m`, `kg*m^2`, `N*m*s/rad` or `1` into its dimension.
///
/// Known units are listed in [`KNOWN_UNITS`]; `1` is dimensionless. Prefixed or scaled units
/// (`mm`, `g`) are rejected.
pub fn parse_unit(s: &str) -> Result<Dimension, UnitError> {
    let mut p = Parser {
        s,
        pos: 0,
        depth: 0,
    };
    p.skip_ws();
    if p.pos == s.len() {
        return Err(UnitError {
            message: "empty unit: write `1` for a dimensionless quantity".to_string(),
            span: (0, s.len()),
            label: "an empty unit".to_string(),
        });
    }
    let d = p.product()?;
    p.skip_ws();
    if p.pos < s.len() {
        return Err(p.error(
            "expected `*`, `/` or the end of the unit",
            "`*` or `/` expected before this",
        ));
    }
    Ok(d)
}

struct Parser<'a> {
    s: &'a str,
    pos: usize,
    depth: usize,
}

impl<'a> Parser<'a> {
    fn rest(&self) -> &'a str {
        &self.s[self.pos..]
    }

    fn peek(&self) -> Option<char> {
        self.rest().chars().next()
    }

    fn bump(&mut self) {
        self.pos += self.peek().map_or(0, char::len_utf8);
    }

    fn eat(&mut self, c: char) -> bool {
        self.skip_ws();
        let found = self.peek() == Some(c);
        if found {
            self.bump();
        }
        found
    }

    fn skip_ws(&mut self) {
        while self.peek().is_some_and(char::is_whitespace) {
            self.bump();
        }
    }

    /// The longest run at the current position whose characters satisfy `pred`.
    fn take_while(&mut self, pred: impl Fn(char) -> bool) -> &'a str {
        let start = self.pos;
        while self.peek().is_some_and(&pred) {
            self.bump();
        }
        &self.s[start..self.pos]
    }

    /// "`{what}`, found `X`", spanning the word or character at the current position.
    fn error(&self, what: &str, label: &str) -> UnitError {
        let rest = self.rest();
        let len = match rest.chars().next() {
            None => 0,
            Some(c) if c.is_alphanumeric() => rest
                .find(|c: char| !c.is_alphanumeric() && c != '_')
                .unwrap_or(rest.len()),
            Some(c) => c.len_utf8(),
        };
        let found = match len {
            0 => "the end of the unit".to_string(),
            _ => format!("`{}`", &rest[..len]),
        };
        UnitError {
            message: format!("{what}, found {found}"),
            span: (self.pos, self.pos + len),
            label: label.to_string(),
        }
    }

    fn product(&mut self) -> Result<Dimension, UnitError> {
        let mut d = self.power()?;
        loop {
            if self.eat('*') || self.eat('·') {
                d = d * self.power()?;
            } else if self.eat('/') {
                d = d / self.power()?;
            } else {
                return Ok(d);
            }
        }
    }

    fn power(&mut self) -> Result<Dimension, UnitError> {
        let base = self.atom()?;
        if self.eat('^') {
            Ok(base.pow(&self.exponent()?))
        } else {
            Ok(base)
        }
    }

    fn atom(&mut self) -> Result<Dimension, UnitError> {
        self.skip_ws();
        let start = self.pos;
        match self.peek() {
            Some('(') => {
                if self.depth >= MAX_DEPTH {
                    return Err(UnitError {
                        message: format!("parentheses nest more than {MAX_DEPTH} deep"),
                        span: (start, start + 1),
                        label: format!("level {} of nesting opens here", MAX_DEPTH + 1),
                    });
                }
                self.bump();
                self.depth += 1;
                let d = self.product()?;
                self.depth -= 1;
                if !self.eat(')') {
                    return Err(self.error(
                        &format!("expected `)` to close the `(` at byte {start}"),
                        "`)` expected here",
                    ));
                }
                Ok(d)
            }
            Some(c) if c.is_ascii_digit() => {
                let digits = self.take_while(|c| c.is_ascii_digit());
                if digits == "1" {
                    Ok(Dimension::dimensionless())
                } else {
                    Err(UnitError {
                        message: format!(
                            "`{digits}` in a unit: the only number allowed is `1` (dimensionless)"
                        ),
                        span: (start, self.pos),
                        label: "a number other than `1`".to_string(),
                    })
                }
            }
            Some(c) if c.is_alphabetic() => {
                let name = self.take_while(|c| c.is_alphanumeric() || c == '_');
                lookup(name).ok_or_else(|| UnitError {
                    message: unknown_unit(name),
                    span: (start, self.pos),
                    label: "unknown unit".to_string(),
                })
            }
            _ => Err(self.error("expected a unit", "a unit expected here")),
        }
    }

    fn exponent(&mut self) -> Result<Rational, UnitError> {
        if !self.eat('(') {
            return Ok(Rational::from_integer(self.integer()?));
        }
        let numer = self.integer()?;
        let mut denom = BigInt::from(1);
        if self.eat('/') {
            self.skip_ws();
            let start = self.pos;
            denom = self.integer()?;
            if denom.is_zero() {
                return Err(UnitError {
                    message: "exponent has a zero denominator".to_string(),
                    span: (start, self.pos),
                    label: "a zero denominator".to_string(),
                });
            }
        }
        if !self.eat(')') {
            return Err(self.error("expected `)` after the exponent", "`)` expected here"));
        }
        Ok(Rational::new(numer, denom))
    }

    fn integer(&mut self) -> Result<BigInt, UnitError> {
        self.skip_ws();
        let start = self.pos;
        let negative = self.peek() == Some('-');
        if negative {
            self.bump();
        }
        let digits = self.take_while(|c| c.is_ascii_digit());
        match digits.parse::<BigInt>() {
            Ok(n) if negative => Ok(-n),
            Ok(n) => Ok(n),
            Err(_) => {
                self.pos = start;
                Err(self.error("expected an integer exponent", "an integer expected here"))
            }
        }
    }
}

fn lookup(name: &str) -> Option<Dimension> {
    KNOWN_UNITS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, [m, l, t])| Dimension::new(*m, *l, *t))
}

fn unknown_unit(name: &str) -> String {
    let known: Vec<&str> = KNOWN_UNITS.iter().map(|(n, _)| *n).collect();
    let mut message = format!(
        "unknown unit `{name}` (known units: {}, and 1 for dimensionless",
        known.join(", ")
    );
    if name.ends_with(|c: char| c.is_ascii_digit()) {
        message.push_str("; write powers with `^`, as in `m^2`");
    } else if known
        .iter()
        .any(|k| name.len() > k.len() && name.ends_with(k))
    {
        message.push_str("; prefixes such as `mm` or `km` are not supported");
    }
    message.push(')');
    message
}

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
//! Spaces may surround any token but never stand for multiplication. Each name carries an exact
//! factor to SI (see [`KNOWN_UNITS`]); the factors multiply and take powers along with the
//! dimensions, and the SI unit is written out in the same shape as the string.

use super::Dimension;
use crate::expr::{Expr, Rational};
use num_bigint::BigInt;
use num_traits::Zero;

/// One unit name [`Unit::parse`] knows: its dimension, its exact factor to SI
/// (`numer/denom * pi^pi_power`) and the SI unit its values convert to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UnitName {
    /// The name, as written in a unit string (`mm`, `GPa`, `deg`).
    pub name: &'static str,
    /// Exponents of mass, length and time.
    pub dimension: [i64; 3],
    /// The numerator of the factor to SI.
    pub numer: i64,
    /// The denominator of the factor to SI.
    pub denom: i64,
    /// The power of pi in the factor to SI (`deg` is pi/180, `rpm` is 2 pi/60).
    pub pi_power: i64,
    /// The SI unit a value in this unit converts to (`mm` gives `m`, `rpm` gives `rad/s`);
    /// the name itself for an SI unit.
    pub si: &'static str,
}

const fn si(name: &'static str, dimension: [i64; 3]) -> UnitName {
    UnitName {
        name,
        dimension,
        numer: 1,
        denom: 1,
        pi_power: 0,
        si: name,
    }
}

const fn scaled(
    name: &'static str,
    dimension: [i64; 3],
    (numer, denom): (i64, i64),
    si: &'static str,
) -> UnitName {
    UnitName {
        name,
        dimension,
        numer,
        denom,
        pi_power: 0,
        si,
    }
}

const FORCE: [i64; 3] = [1, 1, -2];
const PRESSURE: [i64; 3] = [1, -1, -2];
const LENGTH: [i64; 3] = [0, 1, 0];
const MASS: [i64; 3] = [1, 0, 0];

/// The unit names [`Unit::parse`] knows: the SI ones, then the scaled and non-SI ones, each
/// with its exact factor to SI. Prefixes exist only as listed here (`mm`, `kN`, `GPa`, ...):
/// no prefix is applied to any other name.
pub const KNOWN_UNITS: &[UnitName] = &[
    si("N", FORCE),
    si("kg", MASS),
    si("m", LENGTH),
    si("s", [0, 0, 1]),
    si("rad", [0, 0, 0]),
    si("Hz", [0, 0, -1]),
    si("J", [1, 2, -2]),
    si("W", [1, 2, -3]),
    si("Pa", PRESSURE),
    scaled("mm", LENGTH, (1, 1000), "m"),
    scaled("cm", LENGTH, (1, 100), "m"),
    scaled("km", LENGTH, (1000, 1), "m"),
    scaled("g", MASS, (1, 1000), "kg"),
    scaled("kN", FORCE, (1000, 1), "N"),
    scaled("MN", FORCE, (1_000_000, 1), "N"),
    scaled("kPa", PRESSURE, (1000, 1), "Pa"),
    scaled("MPa", PRESSURE, (1_000_000, 1), "Pa"),
    scaled("GPa", PRESSURE, (1_000_000_000, 1), "Pa"),
    UnitName {
        name: "deg",
        dimension: [0, 0, 0],
        numer: 1,
        denom: 180,
        pi_power: 1,
        si: "rad",
    },
    // One revolution (2 pi rad) per minute (60 s).
    UnitName {
        name: "rpm",
        dimension: [0, 0, -1],
        numer: 1,
        denom: 30,
        pi_power: 1,
        si: "rad/s",
    },
];

impl UnitName {
    /// The exact factor to SI.
    pub fn scale(&self) -> Expr {
        Expr::mul([
            Expr::num(Rational::new(self.numer.into(), self.denom.into())),
            Expr::pow(Expr::pi(), Expr::int(self.pi_power)),
        ])
    }

    /// Its dimension.
    pub fn dim(&self) -> Dimension {
        let [m, l, t] = self.dimension;
        Dimension::new(m, l, t)
    }
}

/// A parsed unit: its dimension, its exact factor to SI and the SI unit it converts to.
///
/// A value `v` in this unit is `v * scale` in SI. The scale is a rational times a power of pi
/// (`deg` is pi/180), raised to the unit string's powers (`mm^4` is 10^-12).
#[derive(Clone, Debug, PartialEq)]
pub struct Unit {
    /// The dimension (of the SI unit too).
    pub dimension: Dimension,
    /// The exact factor to SI, a number (with pi): 1 for an SI unit.
    pub scale: Expr,
    /// The SI unit written the way the unit string is (`kN/mm` gives `N/m`, `g*cm^2` gives
    /// `kg*m^2`, `deg/s` gives `rad/s`); the string as written (trimmed) when every name in
    /// it is SI.
    pub si: String,
}

impl Unit {
    /// True when the unit is SI (its scale is 1).
    pub fn is_si(&self) -> bool {
        self.scale.is_one()
    }

    /// Parses a unit string such as `N/m`, `kN/mm`, `g*cm^2`, `deg/s` or `1`.
    pub fn parse(s: &str) -> Result<Unit, UnitError> {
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
                help: None,
            });
        }
        let u = p.product()?;
        p.skip_ws();
        if p.pos < s.len() {
            return Err(p.error(
                "expected `*`, `/` or the end of the unit",
                "`*` or `/` expected before this",
            ));
        }
        let si = if u.scale.is_one() && !u.renamed {
            s.trim().to_string()
        } else {
            u.text
        };
        Ok(Unit {
            dimension: u.dim,
            scale: u.scale,
            si,
        })
    }
}

/// A unit as far as it has been parsed: the SI text is built as it goes.
struct Partial {
    dim: Dimension,
    scale: Expr,
    /// The SI unit.
    text: String,
    /// True when the text is one name (or a parenthesised group) that binds tighter than
    /// `^` and `/` (`rad/s` does not: it needs brackets under a power or after `/`).
    atomic: bool,
    /// Some name in it was replaced by its SI unit.
    renamed: bool,
}

impl Partial {
    fn bracketed(&self) -> String {
        if self.atomic {
            self.text.clone()
        } else {
            format!("({})", self.text)
        }
    }
}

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
    /// How to fix it, when that is known (the nearest known unit for an unknown one).
    pub help: Option<String>,
}

/// Parses an SI unit string such as `N/m`, `kg*m^2`, `N*m*s/rad` or `1` into its dimension.
///
/// Known units are listed in [`KNOWN_UNITS`]; `1` is dimensionless. A scaled or non-SI unit
/// (`mm`, `g`, `deg`) is refused here, since a dimension alone would lose its factor: read
/// it with [`Unit::parse`].
pub fn parse_unit(s: &str) -> Result<Dimension, UnitError> {
    let u = Unit::parse(s)?;
    if u.is_si() {
        Ok(u.dimension)
    } else {
        Err(UnitError {
            message: format!(
                "`{}` is not an SI unit (a value in it is {} in {})",
                s.trim(),
                crate::print::text(&u.scale),
                u.si
            ),
            span: (0, s.len()),
            label: "not an SI unit".to_string(),
            help: None,
        })
    }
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
            help: None,
        }
    }

    fn product(&mut self) -> Result<Partial, UnitError> {
        let mut u = self.power()?;
        loop {
            let op = if self.eat('*') || self.eat('·') {
                '*'
            } else if self.eat('/') {
                '/'
            } else {
                return Ok(u);
            };
            let rhs = self.power()?;
            let (dim, scale, text) = if op == '*' {
                (
                    &u.dim * &rhs.dim,
                    Expr::mul([u.scale, rhs.scale]),
                    format!("{}*{}", u.text, rhs.text),
                )
            } else {
                (
                    &u.dim / &rhs.dim,
                    Expr::div(&u.scale, &rhs.scale),
                    format!("{}/{}", u.text, rhs.bracketed()),
                )
            };
            u = Partial {
                dim,
                scale,
                text,
                atomic: false,
                renamed: u.renamed || rhs.renamed,
            };
        }
    }

    fn power(&mut self) -> Result<Partial, UnitError> {
        let base = self.atom()?;
        if !self.eat('^') {
            return Ok(base);
        }
        self.skip_ws();
        let start = self.pos;
        let e = self.exponent()?;
        let written: String = self.s[start..self.pos]
            .chars()
            .filter(|c| !c.is_whitespace())
            .collect();
        Ok(Partial {
            dim: base.dim.pow(&e),
            scale: Expr::pow(base.scale.clone(), Expr::num(e)),
            text: format!("{}^{written}", base.bracketed()),
            atomic: false,
            renamed: base.renamed,
        })
    }

    fn atom(&mut self) -> Result<Partial, UnitError> {
        self.skip_ws();
        let start = self.pos;
        match self.peek() {
            Some('(') => {
                if self.depth >= MAX_DEPTH {
                    return Err(UnitError {
                        message: format!("parentheses nest more than {MAX_DEPTH} deep"),
                        span: (start, start + 1),
                        label: format!("level {} of nesting opens here", MAX_DEPTH + 1),
                        help: None,
                    });
                }
                self.bump();
                self.depth += 1;
                let inner = self.product()?;
                self.depth -= 1;
                if !self.eat(')') {
                    return Err(self.error(
                        &format!("expected `)` to close the `(` at byte {start}"),
                        "`)` expected here",
                    ));
                }
                Ok(Partial {
                    text: inner.bracketed(),
                    atomic: true,
                    ..inner
                })
            }
            Some(c) if c.is_ascii_digit() => {
                let digits = self.take_while(|c| c.is_ascii_digit());
                if digits == "1" {
                    Ok(Partial {
                        dim: Dimension::dimensionless(),
                        scale: Expr::one(),
                        text: "1".to_string(),
                        atomic: true,
                        renamed: false,
                    })
                } else {
                    Err(UnitError {
                        message: format!(
                            "`{digits}` in a unit: the only number allowed is `1` (dimensionless)"
                        ),
                        span: (start, self.pos),
                        label: "a number other than `1`".to_string(),
                        help: None,
                    })
                }
            }
            Some(c) if c.is_alphabetic() => {
                let name = self.take_while(|c| c.is_alphanumeric() || c == '_');
                let known = lookup(name).ok_or_else(|| UnitError {
                    message: format!("unknown unit `{name}`"),
                    span: (start, self.pos),
                    label: "unknown unit".to_string(),
                    help: Some(unknown_unit_help(name)),
                })?;
                Ok(Partial {
                    dim: known.dim(),
                    scale: known.scale(),
                    text: known.si.to_string(),
                    atomic: !known.si.contains(['/', '*']),
                    renamed: known.si != known.name,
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
                    help: None,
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

fn lookup(name: &str) -> Option<&'static UnitName> {
    KNOWN_UNITS.iter().find(|u| u.name == name)
}

/// Units written out as words (lower case, singular), and their names.
const SPELLED_OUT: &[(&str, &str)] = &[
    ("second", "s"),
    ("sec", "s"),
    ("meter", "m"),
    ("metre", "m"),
    ("millimeter", "mm"),
    ("millimetre", "mm"),
    ("gram", "g"),
    ("kilogram", "kg"),
    ("newton", "N"),
    ("pascal", "Pa"),
    ("radian", "rad"),
    ("degree", "deg"),
    ("hertz", "Hz"),
    ("joule", "J"),
    ("watt", "W"),
];

/// `name` as known units joined by `*` (`Nm` is `N*m`, `kNm` is `kN*m`), preferring the
/// longest name at each point; `None` unless there are at least two.
fn split_into_units(name: &str) -> Option<String> {
    fn walk(rest: &str) -> Option<Vec<&'static str>> {
        if rest.is_empty() {
            return Some(Vec::new());
        }
        let mut names: Vec<&'static str> = KNOWN_UNITS
            .iter()
            .map(|u| u.name)
            .filter(|n| rest.starts_with(n))
            .collect();
        names.sort_by_key(|n| std::cmp::Reverse(n.len()));
        names.into_iter().find_map(|n| {
            let mut tail = walk(&rest[n.len()..])?;
            tail.insert(0, n);
            Some(tail)
        })
    }
    walk(name)
        .filter(|parts| parts.len() >= 2)
        .map(|p| p.join("*"))
}

/// The known unit nearest to an unknown name, if one is near: the same name in other
/// letter case (`RPM`), a plural (`kgs`), a product of known names written without `*` (`Nm`), a known name
/// that starts the word (`degree`, `kgs`: the longest), or one within a small edit distance
/// (`Gpa`, `mn`, `kN` for `KN`).
pub fn suggest(name: &str) -> Option<String> {
    let lower = name.to_lowercase();
    let singular = lower.strip_suffix('s').unwrap_or(&lower);
    if let Some((_, unit)) = SPELLED_OUT
        .iter()
        .find(|(word, _)| *word == lower || *word == singular)
    {
        return Some(unit.to_string());
    }
    let names = || KNOWN_UNITS.iter().map(|u| u.name);
    let same_case: Vec<&str> = names().filter(|n| n.to_lowercase() == lower).collect();
    if let [only] = same_case.as_slice() {
        return Some(only.to_string());
    }
    // A plural (`kgs`, `degs`); one-letter names are left to the products (`Ns` is `N*s`).
    if let Some(stem) = name.strip_suffix('s').filter(|stem| stem.len() >= 2) {
        if lookup(stem).is_some() {
            return Some(stem.to_string());
        }
    }
    if let Some(product) = split_into_units(name) {
        return Some(product);
    }
    // A known name that begins the word, at least two letters of it (`s` would begin
    // too much).
    if let Some(prefix) = names()
        .filter(|n| n.len() >= 2 && lower.starts_with(&n.to_lowercase()))
        .max_by_key(|n| n.len())
    {
        return Some(prefix.to_string());
    }
    // Any one-letter name is one edit from any other: only longer words are compared.
    let len = name.chars().count();
    if len < 3 {
        return None;
    }
    let limit = (len / 3).max(1);
    names()
        .map(|n| (strsim::levenshtein(&lower, &n.to_lowercase()), n))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, n)| n.to_string())
}

/// The help for an unknown unit: the nearest known one, and every known one.
fn unknown_unit_help(name: &str) -> String {
    let known: Vec<&str> = KNOWN_UNITS.iter().map(|u| u.name).collect();
    let mut help = String::new();
    if let Some(best) = suggest(name) {
        help.push_str(&format!("did you mean `{best}`? "));
    }
    if name.ends_with(|c: char| c.is_ascii_digit()) {
        help.push_str("write powers with `^`, as in `m^2`; ");
    }
    help.push_str(&format!(
        "the known units are {}, and 1 for a pure number; combine them with `*`, `/` and `^`",
        known.join(", ")
    ));
    help
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64, d: i64) -> Expr {
        Expr::num(Rational::new(n.into(), d.into()))
    }

    fn pi_times(n: i64, d: i64) -> Expr {
        Expr::mul([q(n, d), Expr::pi()])
    }

    /// `value unit` in SI: the value times the unit's exact scale.
    fn si_value(value: i64, unit: &str) -> Expr {
        let u = Unit::parse(unit).unwrap_or_else(|e| panic!("`{unit}`: {e}"));
        Expr::mul([Expr::int(value), u.scale])
    }

    fn dim(unit: &str) -> Dimension {
        Unit::parse(unit).expect(unit).dimension
    }

    #[test]
    fn each_unit_converts_exactly() {
        let ten = |k: u32| Expr::int(10_i64.pow(k));
        let cases: Vec<(i64, &str, Expr, [i64; 3])> = vec![
            // 5 deg = 5 pi/180 rad = pi/36 rad.
            (5, "deg", pi_times(1, 36), [0, 0, 0]),
            // 1200 rev/min = 1200 * 2 pi / 60 rad/s = 40 pi rad/s.
            (1200, "rpm", pi_times(40, 1), [0, 0, -1]),
            (200, "GPa", Expr::mul([Expr::int(2), ten(11)]), [1, -1, -2]),
            (3, "kN/mm", Expr::mul([Expr::int(3), ten(6)]), [1, 0, -2]),
            (2, "g", q(1, 500), [1, 0, 0]),
            (10, "mm^4", q(1, 10_i64.pow(11)), [0, 4, 0]),
            (7, "N*s/m", Expr::int(7), [1, 0, -1]),
            (7, "N*m/rad", Expr::int(7), [1, 2, -2]),
            (7, "kg*m^2", Expr::int(7), [1, 2, 0]),
            (50, "Hz", Expr::int(50), [0, 0, -1]),
            (3, "cm", q(3, 100), [0, 1, 0]),
            (3, "km", Expr::int(3000), [0, 1, 0]),
            (3, "kPa", Expr::int(3000), [1, -1, -2]),
            (3, "MPa", Expr::int(3_000_000), [1, -1, -2]),
            (3, "MN", Expr::int(3_000_000), [1, 1, -2]),
            (3, "Pa", Expr::int(3), [1, -1, -2]),
            (3, "kN", Expr::int(3000), [1, 1, -2]),
            (3, "mm", q(3, 1000), [0, 1, 0]),
            // 1 g cm^2 = 10^-3 kg * 10^-4 m^2.
            (1, "g*cm^2", q(1, 10_000_000), [1, 2, 0]),
            (10, "deg/s", pi_times(1, 18), [0, 0, -1]),
            (5, "mm/s", q(1, 200), [0, 1, -1]),
            (2, "N/mm", Expr::int(2000), [1, 0, -2]),
            (
                1,
                "1/rpm",
                Expr::div(&Expr::int(30), &Expr::pi()),
                [0, 0, 1],
            ),
        ];
        for (value, unit, want, [m, l, t]) in cases {
            assert_eq!(si_value(value, unit), want, "{value} {unit}");
            assert_eq!(dim(unit), Dimension::new(m, l, t), "dimension of {unit}");
        }
    }

    #[test]
    fn pa_is_newton_per_square_metre() {
        assert_eq!(dim("Pa"), dim("N/m^2"));
        assert_eq!(dim("GPa"), dim("kN/mm^2"));
        // 1 kN/mm^2 = 10^3 N / 10^-6 m^2 = 10^9 Pa = 1 GPa.
        assert_eq!(si_value(1, "kN/mm^2"), si_value(1, "GPa"));
        assert!(Unit::parse("Pa").expect("Pa").is_si());
    }

    #[test]
    fn the_si_unit_keeps_the_shape_of_the_string() {
        for (unit, si) in [
            ("GPa", "Pa"),
            ("kN/mm", "N/m"),
            ("g*cm^2", "kg*m^2"),
            ("mm^4", "m^4"),
            ("deg/s", "rad/s"),
            ("rpm", "rad/s"),
            ("rpm^2", "(rad/s)^2"),
            ("N*m/rpm", "N*m/(rad/s)"),
            ("kN · m / deg", "N*m/rad"),
            ("(kN*mm)^2", "(N*m)^2"),
            (" N*m/rad ", "N*m/rad"),
            ("kg/(m*s^2)", "kg/(m*s^2)"),
        ] {
            assert_eq!(Unit::parse(unit).expect(unit).si, si, "{unit}");
        }
    }

    #[test]
    fn a_dimension_alone_needs_an_si_unit() {
        assert_eq!(parse_unit("N/m"), Ok(Dimension::new(1, 0, -2)));
        let e = parse_unit("mm").expect_err("mm is scaled");
        assert!(e.message.contains("not an SI unit"), "{e}");
    }

    #[test]
    fn unknown_units_suggest_the_nearest_known_one() {
        for (written, want) in [
            ("kgs", "kg"),
            ("degree", "deg"),
            ("degrees", "deg"),
            ("RPM", "rpm"),
            ("Rpm", "rpm"),
            ("Nm", "N*m"),
            ("kNm", "kN*m"),
            ("Gpa", "GPa"),
            ("gpa", "GPa"),
            ("KN", "kN"),
            ("hz", "Hz"),
            ("sec", "s"),
            ("seconds", "s"),
            ("metre", "m"),
            ("grams", "g"),
            ("radians", "rad"),
            ("Mpa", "MPa"),
            ("kpa", "kPa"),
            ("Rad", "rad"),
            ("Ns", "N*s"),
            ("degs", "deg"),
        ] {
            assert_eq!(suggest(written).as_deref(), Some(want), "{written}");
            let e = Unit::parse(written).expect_err(written);
            let help = e.help.unwrap_or_default();
            assert!(
                help.starts_with(&format!("did you mean `{want}`?")),
                "{written}: {help}"
            );
        }
        assert_eq!(suggest("xyz"), None);
        assert_eq!(
            suggest("t"),
            None,
            "`t` is not a unit, and nothing is near it"
        );
        assert!(Unit::parse("t").is_err(), "`t` (tonne) is not a unit");
    }
}

//! Units as written in a file (`N*m/s^2`, `kg m^2`, `s^(-1/2)`), read once into [`Token`]s and
//! printed per target: LaTeX text ([`latex_text`]), LaTeX math ([`latex_math`]), Unicode text
//! for plots and pages ([`unicode`], [`html`]); and the unit of a rate ([`rate`]).

use crate::format::escape::{escape_html, escape_latex};

/// One piece of a unit string.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Token {
    /// A character of a name or an operator other than a product (`k`, `g`, `/`, `(`).
    Char(char),
    /// A product: `*` or `·`.
    Times,
    /// A space (which a unit string may put around its operators).
    Space,
    /// An exponent without its spaces, `2` or `-1/2`, and whether it was bracketed.
    Power {
        /// The exponent's text.
        exp: String,
        /// Written `^(…)`.
        bracketed: bool,
    },
}

/// The tokens of `unit`. An exponent is `^` followed by an integer (`^2`, `^-1`) or a
/// bracketed text (`^(-1/2)`).
pub fn tokens(unit: &str) -> Vec<Token> {
    let mut out = Vec::new();
    let mut chars = unit.trim().chars().peekable();
    while let Some(c) = chars.next() {
        out.push(match c {
            '*' | '·' => Token::Times,
            ' ' => Token::Space,
            '^' => {
                let mut exp = String::new();
                let bracketed = chars.peek() == Some(&'(');
                if bracketed {
                    chars.next();
                }
                while let Some(&n) = chars.peek() {
                    let ok = if bracketed {
                        n != ')'
                    } else {
                        n.is_ascii_digit() || (n == '-' && exp.is_empty())
                    };
                    if !ok {
                        break;
                    }
                    if !n.is_whitespace() {
                        exp.push(n);
                    }
                    chars.next();
                }
                if bracketed && chars.peek() == Some(&')') {
                    chars.next();
                }
                Token::Power { exp, bracketed }
            }
            c => Token::Char(c),
        });
    }
    out
}

/// LaTeX text: `m/s^2` is `m/s$^{2}$`, `N*m` is `N\,m`, `1` is `1`.
pub fn latex_text(unit: &str) -> String {
    latex_tokens(unit, |exp| format!("$^{{{exp}}}$"))
}

/// LaTeX math (upright): `N/m^2` is `\mathrm{N/m^{2}}`, `kg*m^2` is `\mathrm{kg\,m^{2}}`,
/// `s^(-1/2)` is `\mathrm{s^{-1/2}}`.
pub fn latex_math(unit: &str) -> String {
    format!(
        "\\mathrm{{{}}}",
        latex_tokens(unit, |exp| format!("^{{{exp}}}"))
    )
}

/// The LaTeX of the tokens of `unit` (spaces dropped, products as thin spaces), with `power`
/// writing an escaped exponent.
fn latex_tokens(unit: &str, power: impl Fn(&str) -> String) -> String {
    let mut out = String::new();
    for t in tokens(unit) {
        match t {
            Token::Times => out.push_str("\\,"),
            Token::Space => {}
            Token::Power { exp, .. } => out.push_str(&power(&escape_latex(&exp))),
            Token::Char(c) => out.push_str(&escape_latex(c.encode_utf8(&mut [0; 4]))),
        }
    }
    out
}

/// Unicode text: `m/s^2` is `m/s²`, `N*m` is `N·m`, `s^-1` is `s⁻¹`; an exponent without
/// superscript characters keeps its caret (`s^(1/2)`).
pub fn unicode(unit: &str) -> String {
    let mut out = String::new();
    for t in tokens(unit) {
        match t {
            Token::Times => out.push('·'),
            Token::Space => out.push(' '),
            Token::Char(c) => out.push(c),
            Token::Power { exp, bracketed } => {
                match exp.chars().map(superscript).collect::<Option<String>>() {
                    Some(s) if !exp.is_empty() => out.push_str(&s),
                    _ if bracketed => out.push_str(&format!("^({exp})")),
                    _ => out.push_str(&format!("^{exp}")),
                }
            }
        }
    }
    out
}

/// [`unicode`] escaped for HTML, and nothing for the unit `1` (a dimensionless value).
pub fn html(unit: &str) -> String {
    let out = escape_html(&unicode(unit));
    if out == "1" {
        String::new()
    } else {
        out
    }
}

/// The unit of the rate of change of a quantity in `unit`: `m` gives `m/s`, `N*m` gives
/// `(N*m)/s`, `1` gives `1/s`.
pub fn rate(unit: &str) -> String {
    match unit.trim() {
        "1" | "" => "1/s".to_string(),
        u if u.contains(['/', '*', ' ']) => format!("({u})/s"),
        u => format!("{u}/s"),
    }
}

/// The superscript of a digit or a minus sign.
fn superscript(c: char) -> Option<char> {
    Some(match c {
        '-' => '⁻',
        '0' => '⁰',
        '1' => '¹',
        '2' => '²',
        '3' => '³',
        '4'..='9' => char::from_u32(0x2074 + (c as u32 - '4' as u32))?,
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_target() {
        let cases: &[(&str, &str, &str, &str)] = &[
            ("m/s^2", "m/s$^{2}$", "\\mathrm{m/s^{2}}", "m/s²"),
            ("N*m", "N\\,m", "\\mathrm{N\\,m}", "N·m"),
            ("N * m", "N\\,m", "\\mathrm{N\\,m}", "N · m"),
            ("s^-1", "s$^{-1}$", "\\mathrm{s^{-1}}", "s⁻¹"),
            ("s^(-1/2)", "s$^{-1/2}$", "\\mathrm{s^{-1/2}}", "s^(-1/2)"),
            ("m^4", "m$^{4}$", "\\mathrm{m^{4}}", "m⁴"),
            ("rad", "rad", "\\mathrm{rad}", "rad"),
            ("1", "1", "\\mathrm{1}", "1"),
        ];
        for (unit, text, math, uni) in cases {
            assert_eq!(latex_text(unit), *text, "{unit}");
            assert_eq!(latex_math(unit), *math, "{unit}");
            assert_eq!(unicode(unit), *uni, "{unit}");
        }
        assert_eq!(html("1"), "");
        assert_eq!(html("N*m"), "N·m");
    }

    #[test]
    fn rates() {
        assert_eq!(rate("m"), "m/s");
        assert_eq!(rate("rad"), "rad/s");
        assert_eq!(rate("N*m"), "(N*m)/s");
        assert_eq!(rate("1"), "1/s");
    }
}

//! The MathML printer: presentation markup that browsers display natively (MathML Core, as
//! Chromium and Firefox implement it), laid out like the LaTeX printer's output.
//!
//! The layout (reading order, coefficients, fractions) is [`MathTarget`]'s, shared with the
//! LaTeX printer, so that the web page and the worked example read the same.
//!
//! Every fragment is exactly one element (a sequence is wrapped in `<mrow>`), so any fragment
//! can be a child of `<msup>`, `<mfrac>` or `<msqrt>`. Juxtaposed factors are separated by an
//! invisible times (U+2062), or by a middle dot before a factor that starts with a digit; a
//! function name is followed by a function application (U+2061). Minus is U+2212. Text inside
//! elements is escaped for XML (`& < > "`).

use super::math::MathTarget;
use super::prec::{Brackets, Doc, Prec};
use super::shape::{reading_order, ReadingOrder};
use crate::expr::{Expr, Func, Rational, Symbol};
use crate::format::escape::escape_html;
use crate::format::names::{greek_letter, split_name};
use num_bigint::BigInt;
use num_traits::Signed;
use std::collections::BTreeSet;
use std::rc::Rc;

/// The settings table of the MathML printer.
struct MathmlSettings {
    /// Brackets around a tall fragment (a fraction or a root): they stretch with it.
    brackets: Brackets,
    /// Brackets around a fragment of one line's height. Stretchy fences around short content
    /// are set with extra space in some fonts, so these do not stretch.
    flat_brackets: Brackets,
    /// Between two factors.
    juxtapose: &'static str,
    /// Between two factors when the second starts with a digit.
    numeric_times: &'static str,
    /// The minus sign, as an operator.
    minus: &'static str,
    /// The plus sign, as an operator.
    plus: &'static str,
    /// The constant π.
    pi: &'static str,
    /// After a function name.
    apply: &'static str,
    /// The accent for one time derivative (a dot above; `<mover>` without `accent="true"`,
    /// which some fonts then fail to draw).
    dot: &'static str,
    /// The accent for two time derivatives (two dots above).
    ddot: &'static str,
}

const SETTINGS: MathmlSettings = MathmlSettings {
    brackets: Brackets {
        open: "<mrow><mo>(</mo>",
        close: "<mo>)</mo></mrow>",
    },
    flat_brackets: Brackets {
        open: "<mrow><mo stretchy=\"false\">(</mo>",
        close: "<mo stretchy=\"false\">)</mo></mrow>",
    },
    juxtapose: "<mo>\u{2062}</mo>",
    numeric_times: "<mo>·</mo>",
    minus: "<mo>−</mo>",
    plus: "<mo>+</mo>",
    pi: "<mi>π</mi>",
    apply: "<mo>\u{2061}</mo>",
    dot: "<mo>˙</mo>",
    ddot: "<mo>¨</mo>",
};

/// Prints expressions as MathML presentation markup.
pub(crate) struct MathmlPrinter {
    s: &'static MathmlSettings,
    /// Names that appear with primes somewhere in what is printed.
    coordinates: BTreeSet<String>,
    /// The reading order of the names, from the derivation being printed.
    order: Rc<ReadingOrder>,
}

impl MathmlPrinter {
    /// A printer for one equation or expression: the coordinates are the names that appear
    /// with primes in any of `exprs`.
    pub(crate) fn for_exprs(exprs: &[&Expr]) -> MathmlPrinter {
        let coordinates = exprs
            .iter()
            .flat_map(|e| e.symbols())
            .filter(|s| s.primes() > 0)
            .map(|s| s.name().to_string())
            .collect();
        MathmlPrinter {
            s: &SETTINGS,
            coordinates,
            order: reading_order(),
        }
    }
}

impl MathTarget for MathmlPrinter {
    fn order(&self) -> &ReadingOrder {
        &self.order
    }

    fn coordinates(&self) -> &BTreeSet<String> {
        &self.coordinates
    }

    fn integer(&self, n: &BigInt) -> String {
        mn(n)
    }

    fn frac(&self, top: &str, bottom: &str) -> String {
        format!("<mfrac>{top}{bottom}</mfrac>")
    }

    fn pi(&self) -> &'static str {
        self.s.pi
    }

    fn sym(&self, s: &Symbol) -> Doc {
        let parts = split_name(s.name());
        let base = piece(parts.base);
        let base = match s.primes() {
            1 => format!("<mover>{base}{}</mover>", self.s.dot),
            2 => format!("<mover>{base}{}</mover>", self.s.ddot),
            _ => base,
        };
        let subs = match parts.subs.as_slice() {
            [] => None,
            [one] => Some(piece(one)),
            many => {
                let pieces: Vec<String> = many.iter().map(|p| piece(p)).collect();
                Some(format!("<mrow>{}</mrow>", pieces.join("<mo>,</mo>")))
            }
        };
        let order = (s.primes() >= 3)
            .then(|| format!("<mrow><mo>(</mo><mn>{}</mn><mo>)</mo></mrow>", s.primes()));
        match (subs, order) {
            (None, None) => Doc::atom(base),
            (Some(sub), None) => Doc::atom(format!("<msub>{base}{sub}</msub>")),
            (None, Some(n)) => Doc::new(format!("<msup>{base}{n}</msup>"), Prec::Pow),
            (Some(sub), Some(n)) => {
                Doc::new(format!("<msubsup>{base}{sub}{n}</msubsup>"), Prec::Pow)
            }
        }
    }

    fn func(&self, f: Func, u: &Expr) -> Doc {
        let arg = self.print(u).text;
        let b = self.brackets_for(&arg);
        match func_name(f) {
            Some(name) => Doc::atom(format!(
                "<mrow><mi>{name}</mi>{}{}{arg}{}</mrow>",
                self.s.apply, b.open, b.close
            )),
            None => Doc::new(format!("<msup><mi>e</mi>{arg}</msup>"), Prec::Pow),
        }
    }

    fn root(&self, radicand: &str, n: &BigInt, square: bool) -> Doc {
        if square {
            Doc::atom(format!("<msqrt>{radicand}</msqrt>"))
        } else {
            Doc::atom(format!("<mroot>{radicand}{}</mroot>", mn(n)))
        }
    }

    fn trig_power(&self, f: Func, n: &BigInt, u: &Expr) -> Option<Doc> {
        let name = func_name(f)?;
        let arg = self.print(u).text;
        let b = self.brackets_for(&arg);
        Some(Doc::atom(format!(
            "<mrow><msup><mi>{name}</mi>{}</msup>{}{}{arg}{}</mrow>",
            self.signed_integer(n),
            self.s.apply,
            b.open,
            b.close
        )))
    }

    fn superscript(&self, base: &str, exp: &str) -> Doc {
        Doc::new(format!("<msup>{base}{exp}</msup>"), Prec::Pow)
    }

    fn slash(&self, q: &Rational) -> String {
        let slash = format!(
            "<mrow>{}<mo>/</mo>{}</mrow>",
            mn(&q.numer().abs()),
            mn(q.denom())
        );
        if q.is_negative() {
            format!("<mrow>{}{slash}</mrow>", self.s.minus)
        } else {
            slash
        }
    }

    fn sign(&self, sign: &'static str) -> &'static str {
        match sign {
            " + " => self.s.plus,
            " - " => self.s.minus,
            _ => "",
        }
    }

    /// Stretching brackets around a fraction or a root, fixed ones otherwise.
    fn brackets_for(&self, inner: &str) -> Brackets {
        if ["<mfrac", "<msqrt", "<mroot"]
            .iter()
            .any(|t| inner.contains(t))
        {
            self.s.brackets
        } else {
            self.s.flat_brackets
        }
    }

    /// A middle dot before a factor that starts with a digit.
    fn times(&self, next: &str) -> &'static str {
        if ["<mn>", "<msup><mn>"].iter().any(|p| next.starts_with(p)) {
            self.s.numeric_times
        } else {
            self.s.juxtapose
        }
    }

    fn group(&self, seq: String) -> String {
        format!("<mrow>{seq}</mrow>")
    }

    /// A product stays a product (as in the shared [`Doc::negated`]); anything tighter
    /// becomes a negation.
    fn negated(&self, doc: Doc) -> Doc {
        let prec = doc.prec.min(Prec::Neg);
        Doc::new(format!("<mrow>{}{}</mrow>", self.s.minus, doc.text), prec)
    }
}

impl MathmlPrinter {
    /// An integer, with its sign as an operator.
    fn signed_integer(&self, n: &BigInt) -> String {
        if n.is_negative() {
            format!("<mrow>{}{}</mrow>", self.s.minus, mn(&n.abs()))
        } else {
            mn(n)
        }
    }
}

/// `<mn>n</mn>` for a non-negative integer.
fn mn(n: &BigInt) -> String {
    format!("<mn>{n}</mn>")
}

/// The name of a trigonometric function; `None` for the exponential.
fn func_name(f: Func) -> Option<&'static str> {
    match f {
        Func::Sin => Some("sin"),
        Func::Cos => Some("cos"),
        Func::Tan => Some("tan"),
        Func::Exp => None,
    }
}

/// One piece of a name: a Greek letter, digits, or a name (one letter is italic, a longer
/// name upright, as MathML Core displays `<mi>` by default).
fn piece(p: &str) -> String {
    if let Some(letter) = greek_letter(p) {
        return format!("<mi>{letter}</mi>");
    }
    if !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()) {
        return format!("<mn>{p}</mn>");
    }
    format!("<mi>{}</mi>", escape_html(p))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse::parse_expr;

    fn ml(src: &str) -> String {
        let e = parse_expr(src).unwrap_or_else(|err| panic!("{src}: {err:?}"));
        MathmlPrinter::for_exprs(&[&e]).print(&e).text
    }

    /// Checks that the markup is balanced and that every element with a fixed number of
    /// children (`msup`, `mfrac`, ...) has that many; returns the number of top-level
    /// elements.
    fn check_structure(markup: &str) -> Result<usize, String> {
        // A stack of (tag, number of child elements so far).
        let mut stack: Vec<(String, usize)> = vec![("(root)".to_string(), 0)];
        let mut rest = markup;
        while let Some(open) = rest.find('<') {
            let close = rest[open..]
                .find('>')
                .ok_or_else(|| format!("unclosed tag in {markup}"))?
                + open;
            let tag = &rest[open + 1..close];
            if let Some(name) = tag.strip_prefix('/') {
                let (top, children) = stack.pop().ok_or("too many closing tags")?;
                if top != name {
                    return Err(format!("</{name}> closes <{top}> in {markup}"));
                }
                let want = match name {
                    "msup" | "msub" | "mfrac" | "mroot" | "mover" => Some(2),
                    "msubsup" => Some(3),
                    _ => None,
                };
                if want.is_some_and(|w| w != children) {
                    return Err(format!("<{name}> has {children} children in {markup}"));
                }
            } else {
                let name = tag.split(' ').next().unwrap_or_default().to_string();
                if let Some(parent) = stack.last_mut() {
                    parent.1 += 1;
                }
                stack.push((name, 0));
            }
            rest = &rest[close + 1..];
        }
        match stack.as_slice() {
            [(_, n)] => Ok(*n),
            _ => Err(format!("unbalanced markup {markup}")),
        }
    }

    #[test]
    fn golden() {
        let cases: &[(&str, &str)] = &[
            ("x", "<mi>x</mi>"),
            ("omega_n", "<msub><mi>ω</mi><mi>n</mi></msub>"),
            ("F0", "<msub><mi>F</mi><mn>0</mn></msub>"),
            ("T_envelope", "<msub><mi>T</mi><mi>envelope</mi></msub>"),
            ("x'", "<mover><mi>x</mi><mo>˙</mo></mover>"),
            (
                "theta''",
                "<mover><mi>θ</mi><mo>¨</mo></mover>",
            ),
            (
                "x'''",
                "<msup><mi>x</mi><mrow><mo>(</mo><mn>3</mn><mo>)</mo></mrow></msup>",
            ),
            ("-2/3", "<mrow><mo>−</mo><mfrac><mn>2</mn><mn>3</mn></mfrac></mrow>"),
            (
                "m*x'' + k*x",
                "<mrow><mrow><mi>m</mi><mo>\u{2062}</mo><mover><mi>x</mi><mo>¨</mo></mover></mrow><mo>+</mo><mrow><mi>k</mi><mo>\u{2062}</mo><mi>x</mi></mrow></mrow>",
            ),
            (
                "F0*cos(omega*t)",
                "<mrow><msub><mi>F</mi><mn>0</mn></msub><mo>\u{2062}</mo><mrow><mi>cos</mi><mo>\u{2061}</mo><mrow><mo stretchy=\"false\">(</mo><mrow><mi>ω</mi><mo>\u{2062}</mo><mi>t</mi></mrow><mo stretchy=\"false\">)</mo></mrow></mrow></mrow>",
            ),
            ("sqrt(553)/5", "<mfrac><msqrt><mn>553</mn></msqrt><mn>5</mn></mfrac>"),
            (
                "f0/(omega_n^2 - omega^2)",
                "<mfrac><msub><mi>f</mi><mn>0</mn></msub><mrow><msup><msub><mi>ω</mi><mi>n</mi></msub><mn>2</mn></msup><mo>−</mo><msup><mi>ω</mi><mn>2</mn></msup></mrow></mfrac>",
            ),
            (
                "exp(-t)",
                "<msup><mi>e</mi><mrow><mo>−</mo><mi>t</mi></mrow></msup>",
            ),
            (
                "sin(t)^2",
                "<mrow><msup><mi>sin</mi><mn>2</mn></msup><mo>\u{2061}</mo><mrow><mo stretchy=\"false\">(</mo><mi>t</mi><mo stretchy=\"false\">)</mo></mrow></mrow>",
            ),
            (
                "x^(3/2)",
                "<msup><mi>x</mi><mrow><mn>3</mn><mo>/</mo><mn>2</mn></mrow></msup>",
            ),
            ("x^(1/3)", "<mroot><mi>x</mi><mn>3</mn></mroot>"),
            (
                "sin(x/y)",
                "<mrow><mi>sin</mi><mo>\u{2061}</mo><mrow><mo>(</mo><mfrac><mi>x</mi><mi>y</mi></mfrac><mo>)</mo></mrow></mrow>",
            ),
            ("2*pi", "<mrow><mn>2</mn><mo>\u{2062}</mo><mi>π</mi></mrow>"),
            ("2*3^(1/2)", "<mrow><mn>2</mn><mo>\u{2062}</mo><msqrt><mn>3</mn></msqrt></mrow>"),
            (
                "-x*(r - 1)",
                "<mrow><mo>−</mo><mrow><mi>x</mi><mo>\u{2062}</mo><mrow><mo stretchy=\"false\">(</mo><mrow><mi>r</mi><mo>−</mo><mn>1</mn></mrow><mo stretchy=\"false\">)</mo></mrow></mrow></mrow>",
            ),
        ];
        let failures: Vec<String> = cases
            .iter()
            .filter_map(|(src, want)| {
                let got = ml(src);
                (got != *want).then(|| format!("{src:?}\n   want {want}\n    got {got}"))
            })
            .collect();
        assert!(failures.is_empty(), "\n{}", failures.join("\n"));
    }

    #[test]
    fn one_well_formed_element() {
        let sources = [
            "x'' + omega_n^2*x",
            "-151029/522100*cos(10*t) + sin(10*t)/1000 + 3125/10442*cos(204*t/25)",
            "(7/40 - 500/(553 - 400*pi^2))*cos(sqrt(553)*t/5)",
            "f0*t*sin(omega_n*t)/(2*omega_n)",
            "x_a_b''' + x_a_b'",
            "2*x'''^2 - sqrt(2)/3*y^(-3/2)",
            "exp(-zeta*omega_n*t)*cos(omega_d*t)/m",
            "1/sqrt(x) + 1/(x*y)^2 - (x + 1)^(2/3)",
            "-(1/2)*m*l^2*theta'^2 + m*g*l*(1 - cos(theta))",
        ];
        for src in sources {
            let markup = ml(src);
            assert_eq!(check_structure(&markup), Ok(1), "{src}");
        }
    }

    /// The single Latin letters of a LaTeX string, in order (command names skipped).
    fn latex_letters(tex: &str) -> Vec<char> {
        let mut out = Vec::new();
        let mut chars = tex.chars().peekable();
        while let Some(c) = chars.next() {
            if c == '\\' {
                while chars.peek().is_some_and(|n| n.is_ascii_alphabetic()) {
                    chars.next();
                }
            } else if c.is_ascii_alphabetic() {
                out.push(c);
            }
        }
        out
    }

    /// The single Latin letters of `<mi>` elements, in order.
    fn mathml_letters(markup: &str) -> Vec<char> {
        markup
            .split("<mi>")
            .skip(1)
            .filter_map(|rest| rest.split("</mi>").next())
            .filter(|name| name.len() == 1 && name.chars().all(|c| c.is_ascii_alphabetic()))
            .filter_map(|name| name.chars().next())
            .collect()
    }

    /// MathML reads in the LaTeX printer's order (the two keep their own copies of the
    /// ordering rules; this catches one changing without the other).
    #[test]
    fn same_reading_order_as_latex() {
        let sources = [
            "k*x + m*x''",
            "x*(g*l*m + k*a^2) + m*l^2*x''",
            "-b*x' + a*x - c*x'' + 3",
            "t*sin(w*t)*f/(2*w) + v*sin(w*t)/w + y*cos(w*t)",
            "exp(-a*t)*(b*t + c)*x/m",
            "(a + b)^2*t*x + y/(a - b)",
        ];
        for src in sources {
            let e = parse_expr(src).unwrap_or_else(|err| panic!("{src}: {err:?}"));
            let tex = crate::print::latex(&e);
            assert_eq!(
                mathml_letters(&ml(src)),
                latex_letters(&tex),
                "{src}: {tex}"
            );
        }
    }

    #[test]
    fn escapes_text() {
        assert_eq!(
            escape_html("a<b & \"c\">"),
            "a&lt;b &amp; &quot;c&quot;&gt;"
        );
    }
}

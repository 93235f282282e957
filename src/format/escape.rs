//! Escaping free text (titles, labels, descriptions, step sentences) for LaTeX, Markdown and
//! HTML.
//!
//! Equations never pass through here: they are printed by [`crate::print`]. What does pass
//! through is text a user or the engine wrote, which may contain LaTeX's special characters
//! (`\ & % $ # _ { } ~ ^`), the few Unicode symbols the engine's sentences use (`≈ ± − ∂ ′`,
//! dashes, Greek letters) and backquoted code.

use super::names::greek_latex;

/// Unicode characters the engine's sentences (or a user's text) use, with their LaTeX; Greek
/// letters come from the one table, [`greek_latex`].
/// Everything else outside ASCII and the Latin letters of T1 fonts becomes `[U+XXXX]`, so
/// that pdflatex never stops on an unknown character.
const UNICODE: &[(char, &str)] = &[
    ('≈', "$\\approx$"),
    ('±', "$\\pm$"),
    ('∓', "$\\mp$"),
    ('−', "$-$"),
    ('∂', "$\\partial$"),
    ('′', "$'$"),
    ('″', "$''$"),
    ('×', "$\\times$"),
    ('·', "$\\cdot$"),
    ('÷', "$\\div$"),
    ('≠', "$\\neq$"),
    ('≤', "$\\leq$"),
    ('≥', "$\\geq$"),
    ('→', "$\\to$"),
    ('∞', "$\\infty$"),
    ('√', "$\\surd$"),
    ('°', "$^\\circ$"),
    ('²', "$^{2}$"),
    ('³', "$^{3}$"),
    ('–', "--"),
    ('—', "---"),
    ('‘', "`"),
    ('’', "'"),
    ('“', "``"),
    ('”', "''"),
    ('…', "\\ldots{}"),
    ('\u{a0}', "~"),
];

/// Escapes text for LaTeX text mode (also valid inside `\text{…}` in math mode).
///
/// `\ & % $ # _ { } ~ ^` are escaped, `< > |` get their text commands (they print wrongly in
/// some font encodings), the Unicode symbols of `UNICODE` are mapped, Latin letters with
/// accents are kept (the document uses T1 fonts with UTF-8 input), and any other character
/// becomes `[U+XXXX]`. Control characters, newlines included, become spaces (a blank line
/// would end a paragraph inside a heading or a table cell).
pub fn escape_latex(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + text.len() / 8);
    for c in text.chars() {
        match c {
            '\\' => out.push_str("\\textbackslash{}"),
            '&' | '%' | '$' | '#' | '_' | '{' | '}' => {
                out.push('\\');
                out.push(c);
            }
            '~' => out.push_str("\\textasciitilde{}"),
            '^' => out.push_str("\\textasciicircum{}"),
            '<' => out.push_str("\\textless{}"),
            '>' => out.push_str("\\textgreater{}"),
            '|' => out.push_str("\\textbar{}"),
            c if c.is_control() => out.push(' '),
            c if c.is_ascii() => out.push(c),
            c => match UNICODE.iter().find(|(u, _)| *u == c) {
                Some((_, tex)) => out.push_str(tex),
                None => match greek_latex(c.encode_utf8(&mut [0; 4])) {
                    Some(tex) => out.push_str(&format!("${tex}$")),
                    None if is_t1_letter(c) => out.push(c),
                    None => out.push_str(&format!("[U+{:04X}]", u32::from(c))),
                },
            },
        }
    }
    out
}

/// Latin letters with diacritics that pdflatex with `[T1]{fontenc}` and UTF-8 input prints
/// (Latin-1 Supplement and Latin Extended-A letters, without the `×` and `÷` signs).
fn is_t1_letter(c: char) -> bool {
    matches!(c, '\u{c0}'..='\u{17f}') && c != '×' && c != '÷' && c.is_alphabetic()
}

/// Escapes a sentence for LaTeX and sets its backquoted spans (`` `gravity` ``) in
/// typewriter type. An unpaired backquote is printed as itself.
pub fn prose_latex(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 16);
    let mut rest = text;
    while let Some(open) = rest.find('`') {
        let after = &rest[open + 1..];
        let Some(close) = after.find('`') else {
            break;
        };
        out.push_str(&escape_latex(&rest[..open]));
        out.push_str("\\texttt{");
        out.push_str(&escape_latex(&after[..close]));
        out.push('}');
        rest = &after[close + 1..];
    }
    out.push_str(&escape_latex(&rest.replace('`', "'")));
    out
}

/// Escapes a sentence for Markdown: ASCII punctuation that Markdown (or GitHub's `$` math)
/// would read is backslash-escaped; backquoted code spans are kept as they are.
pub fn escape_markdown(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 16);
    let mut in_code = false;
    let closes = text.matches('`').count();
    let mut seen = 0;
    for c in text.chars() {
        if c == '`' {
            seen += 1;
            // An unpaired last backquote is escaped instead of opening a span.
            if in_code || seen < closes || closes.is_multiple_of(2) {
                in_code = !in_code;
                out.push(c);
            } else {
                out.push_str("\\`");
            }
            continue;
        }
        if !in_code
            && matches!(
                c,
                '\\' | '*' | '_' | '$' | '<' | '>' | '[' | ']' | '~' | '#' | '|'
            )
        {
            out.push('\\');
        }
        if c == '\n' && !in_code {
            out.push(' ');
            continue;
        }
        out.push(c);
    }
    out
}

/// Escapes text for HTML (element content and quoted attribute values).
pub fn escape_html(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c if c.is_control() && c != '\n' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// Escapes the characters that are special to LaTeX inside `\mathrm{…}` in math mode.
pub fn escape_latex_math(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '\\' => out.push_str("\\backslash{}"),
            '{' | '}' | '#' | '$' | '%' | '&' | '_' => {
                out.push('\\');
                out.push(c);
            }
            '^' => out.push_str("\\hat{}"),
            '~' => out.push_str("\\sim{}"),
            _ => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn latex_special_characters() {
        let cases: &[(&str, &str)] = &[
            ("plain text", "plain text"),
            ("omega_n", "omega\\_n"),
            ("50% & $5 #1", "50\\% \\& \\$5 \\#1"),
            ("{a}", "\\{a\\}"),
            ("a\\b", "a\\textbackslash{}b"),
            ("x^2 ~ y", "x\\textasciicircum{}2 \\textasciitilde{} y"),
            (
                "a < b > c | d",
                "a \\textless{} b \\textgreater{} c \\textbar{} d",
            ),
            ("x'' and x'(0)", "x'' and x'(0)"),
        ];
        for (input, want) in cases {
            assert_eq!(escape_latex(input), *want, "{input:?}");
        }
    }

    #[test]
    fn latex_unicode() {
        let cases: &[(&str, &str)] = &[
            ("sin(θ) ≈ θ", "sin($\\theta$) $\\approx$ $\\theta$"),
            ("r = ±i", "r = $\\pm$i"),
            ("a − b", "a $-$ b"),
            ("∂T/∂x′", "$\\partial$T/$\\partial$x$'$"),
            ("(13)–(17)", "(13)--(17)"),
            ("10°", "10$^\\circ$"),
            ("l'Hôpital, Übung", "l'Hôpital, Übung"),
            ("N·m", "N$\\cdot$m"),
            ("snow ☃", "snow [U+2603]"),
            ("tab\there", "tab here"),
            ("two\n\nlines", "two  lines"),
        ];
        for (input, want) in cases {
            assert_eq!(escape_latex(input), *want, "{input:?}");
        }
    }

    #[test]
    fn latex_prose_code_spans() {
        assert_eq!(
            prose_latex("changes the `gravity` and `spring_1` terms"),
            "changes the \\texttt{gravity} and \\texttt{spring\\_1} terms"
        );
        assert_eq!(prose_latex("a `lonely quote"), "a 'lonely quote");
        assert_eq!(prose_latex("no code"), "no code");
    }

    #[test]
    fn markdown() {
        assert_eq!(escape_markdown("omega_n * 2"), "omega\\_n \\* 2");
        assert_eq!(
            escape_markdown("the `spring_1` term"),
            "the `spring_1` term"
        );
        assert_eq!(escape_markdown("$5 <b>"), "\\$5 \\<b\\>");
        assert_eq!(escape_markdown("a ` b"), "a \\` b");
        assert_eq!(escape_markdown("`a` and ` b"), "`a` and \\` b");
    }
}

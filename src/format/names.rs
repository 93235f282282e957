//! Symbol names: the Greek-letter table and the split of a name into base and subscripts.
//!
//! One table serves the printers: LaTeX turns `omega` (or `ω`) into `\omega`, MathML turns
//! `omega` into the letter `ω`, and the Rust and JavaScript printers turn `ω` into the
//! identifier `omega`.

/// Greek letters: the spelled-out name, the Unicode letter and the LaTeX command.
/// `omicron` has no command of its own in LaTeX and prints as a Latin `o`.
const GREEK: &[(&str, char, &str)] = &[
    ("alpha", 'α', "\\alpha"),
    ("beta", 'β', "\\beta"),
    ("gamma", 'γ', "\\gamma"),
    ("delta", 'δ', "\\delta"),
    ("epsilon", 'ε', "\\epsilon"),
    ("varepsilon", 'ϵ', "\\varepsilon"),
    ("zeta", 'ζ', "\\zeta"),
    ("eta", 'η', "\\eta"),
    ("theta", 'θ', "\\theta"),
    ("vartheta", 'ϑ', "\\vartheta"),
    ("iota", 'ι', "\\iota"),
    ("kappa", 'κ', "\\kappa"),
    ("lambda", 'λ', "\\lambda"),
    ("mu", 'μ', "\\mu"),
    ("nu", 'ν', "\\nu"),
    ("xi", 'ξ', "\\xi"),
    ("omicron", 'ο', "o"),
    ("pi", 'π', "\\pi"),
    ("rho", 'ρ', "\\rho"),
    ("sigma", 'σ', "\\sigma"),
    ("varsigma", 'ς', "\\varsigma"),
    ("tau", 'τ', "\\tau"),
    ("upsilon", 'υ', "\\upsilon"),
    ("phi", 'φ', "\\phi"),
    ("varphi", 'ϕ', "\\varphi"),
    ("chi", 'χ', "\\chi"),
    ("psi", 'ψ', "\\psi"),
    ("omega", 'ω', "\\omega"),
    ("Gamma", 'Γ', "\\Gamma"),
    ("Delta", 'Δ', "\\Delta"),
    ("Theta", 'Θ', "\\Theta"),
    ("Lambda", 'Λ', "\\Lambda"),
    ("Xi", 'Ξ', "\\Xi"),
    ("Pi", 'Π', "\\Pi"),
    ("Sigma", 'Σ', "\\Sigma"),
    ("Upsilon", 'Υ', "\\Upsilon"),
    ("Phi", 'Φ', "\\Phi"),
    ("Psi", 'Ψ', "\\Psi"),
    ("Omega", 'Ω', "\\Omega"),
];

/// The LaTeX command for a Greek letter spelled out (`omega`) or written as one Unicode
/// letter (`ω`).
pub(crate) fn greek_latex(piece: &str) -> Option<&'static str> {
    // The letters are not ASCII and the names are ASCII of 2 to 10 bytes: an ASCII piece can
    // only be a name, and most pieces (`x`, `k`, `0`) are neither.
    if piece.is_ascii() {
        if !(2..=10).contains(&piece.len()) {
            return None;
        }
        return GREEK
            .iter()
            .find(|(name, _, _)| *name == piece)
            .map(|(_, _, tex)| *tex);
    }
    let mut chars = piece.chars();
    let single = match (chars.next(), chars.next()) {
        (Some(c), None) => Some(c),
        _ => None,
    };
    GREEK
        .iter()
        .find(|(name, letter, _)| *name == piece || Some(*letter) == single)
        .map(|(_, _, tex)| *tex)
}

/// The Unicode letter of a Greek letter spelled out (`omega` gives `ω`) or already written as
/// one Unicode letter.
pub(crate) fn greek_letter(piece: &str) -> Option<char> {
    let mut chars = piece.chars();
    let single = match (chars.next(), chars.next()) {
        (Some(c), None) => Some(c),
        _ => None,
    };
    GREEK
        .iter()
        .find(|(name, letter, _)| *name == piece || Some(*letter) == single)
        .map(|(_, letter, _)| *letter)
}

/// The spelled-out name of a Unicode Greek letter: `ω` gives `omega`.
pub(crate) fn greek_ascii(c: char) -> Option<&'static str> {
    GREEK
        .iter()
        .find(|(_, letter, _)| *letter == c)
        .map(|(name, _, _)| *name)
}

/// A name split for display: `omega_n` is `omega` with subscript `n`, `F0` is `F` with
/// subscript `0`, `x_a_b` is `x` with subscripts `a` and `b`.
#[derive(Debug, PartialEq, Eq)]
pub(crate) struct NameParts<'a> {
    /// The part before the first underscore (or before the trailing digits).
    pub(crate) base: &'a str,
    /// The subscripts, in order; empty for a plain name.
    pub(crate) subs: Vec<&'a str>,
}

/// Splits a name at its first underscore, or else before its trailing digits.
///
/// A name that starts with an underscore or a digit, or that is all digits, is not split.
pub(crate) fn split_name(name: &str) -> NameParts<'_> {
    let starts_plain = name
        .chars()
        .next()
        .is_some_and(|c| c != '_' && !c.is_ascii_digit());
    if !starts_plain {
        return NameParts {
            base: name,
            subs: Vec::new(),
        };
    }
    if let Some(i) = name.find('_') {
        let subs: Vec<&str> = name[i + 1..].split('_').filter(|s| !s.is_empty()).collect();
        return NameParts {
            base: &name[..i],
            subs,
        };
    }
    let digits = name.len() - name.trim_end_matches(|c: char| c.is_ascii_digit()).len();
    if digits > 0 {
        let cut = name.len() - digits;
        return NameParts {
            base: &name[..cut],
            subs: vec![&name[cut..]],
        };
    }
    NameParts {
        base: name,
        subs: Vec::new(),
    }
}

/// A symbol name for display: Greek names become Greek letters and a subscript (after an
/// underscore, or trailing digits) becomes Unicode subscripts where they exist:
/// `theta` → `θ`, `phi_1` → `φ₁`, `x2` → `x₂`, `q_left` → `q_left`.
pub fn display_symbol(name: &str) -> String {
    let (base, sub) = match name.find('_') {
        Some(i) if i > 0 => (&name[..i], &name[i + 1..]),
        _ => {
            let digits = name.trim_end_matches(|c: char| c.is_ascii_digit());
            if digits.is_empty() {
                (name, "")
            } else {
                (digits, &name[digits.len()..])
            }
        }
    };
    let mut out = match greek_letter(base) {
        Some(c) => c.to_string(),
        None => base.to_string(),
    };
    if sub.is_empty() {
        return out;
    }
    match sub.chars().map(subscript).collect::<Option<String>>() {
        Some(s) => out.push_str(&s),
        None => {
            out.push('_');
            out.push_str(sub);
        }
    }
    out
}

/// The Unicode subscript of a digit or of one of the letters that have one.
fn subscript(c: char) -> Option<char> {
    Some(match c {
        '0'..='9' => char::from_u32(0x2080 + (c as u32 - '0' as u32))?,
        'a' => 'ₐ',
        'e' => 'ₑ',
        'o' => 'ₒ',
        'x' => 'ₓ',
        'h' => 'ₕ',
        'k' => 'ₖ',
        'l' => 'ₗ',
        'm' => 'ₘ',
        'n' => 'ₙ',
        'p' => 'ₚ',
        's' => 'ₛ',
        't' => 'ₜ',
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splits_names() {
        let cases: &[(&str, &str, &[&str])] = &[
            ("x", "x", &[]),
            ("omega_n", "omega", &["n"]),
            ("F0", "F", &["0"]),
            ("x12", "x", &["12"]),
            ("T_envelope", "T", &["envelope"]),
            ("x_a_b", "x", &["a", "b"]),
            ("_x", "_x", &[]),
            ("12", "12", &[]),
            ("x_", "x", &[]),
        ];
        for (name, base, subs) in cases {
            let p = split_name(name);
            assert_eq!((p.base, p.subs.as_slice()), (*base, *subs), "{name}");
        }
    }

    /// [`greek_latex`] is the first entry of the table with the piece as its name or letter.
    #[test]
    fn greek_latex_is_the_table_lookup() {
        let reference = |piece: &str| {
            let mut chars = piece.chars();
            let single = match (chars.next(), chars.next()) {
                (Some(c), None) => Some(c),
                _ => None,
            };
            GREEK
                .iter()
                .find(|(name, letter, _)| *name == piece || Some(*letter) == single)
                .map(|(_, _, tex)| *tex)
        };
        assert!(GREEK.iter().all(|(name, letter, _)| name.is_ascii()
            && (2..=10).contains(&name.len())
            && !letter.is_ascii()));
        let mut pieces: Vec<String> = vec![String::new(), "omegas".into(), "Ωx".into()];
        for (name, letter, _) in GREEK {
            pieces.extend([name.to_string(), letter.to_string(), name.to_uppercase()]);
            pieces.push(format!("{name}{name}"));
            pieces.push(name[1..].to_string());
        }
        pieces.extend((0u8..128).map(|b| char::from(b).to_string()));
        pieces
            .extend(["mathrm", "envelope", "carrier", "abcdefghijk", "é", "ωω"].map(String::from));
        for p in &pieces {
            assert_eq!(greek_latex(p), reference(p), "{p:?}");
        }
    }

    #[test]
    fn greek() {
        assert_eq!(greek_latex("omega"), Some("\\omega"));
        assert_eq!(greek_latex("ω"), Some("\\omega"));
        assert_eq!(greek_latex("Omega"), Some("\\Omega"));
        assert_eq!(greek_latex("omegas"), None);
        assert_eq!(greek_ascii('θ'), Some("theta"));
        assert_eq!(greek_letter("omega"), Some('ω'));
        assert_eq!(greek_letter("Ω"), Some('Ω'));
        assert_eq!(greek_letter("omegas"), None);
    }

    #[test]
    fn symbols() {
        assert_eq!(display_symbol("theta"), "θ");
        assert_eq!(display_symbol("x"), "x");
        assert_eq!(display_symbol("phi_1"), "φ₁");
        assert_eq!(display_symbol("x2"), "x₂");
        assert_eq!(display_symbol("omega_n"), "ωₙ");
        assert_eq!(display_symbol("q_left"), "q_left");
        assert_eq!(display_symbol("Theta"), "Θ");
        assert_eq!(display_symbol("thetas"), "thetas");
    }
}

//! The one precedence table and the one bracketing helper shared by every printer.

/// How tightly a printed fragment binds, loosest first.
///
/// The order is the same in all three targets: a sum binds loosest, then a product or
/// quotient, then unary minus, then a power (`x^2`, `\dot{x}^{(3)}`, `x.powi(2)`), and an atom
/// (a name, a non-negative integer, a function call, anything already bracketed) binds tightest.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Debug)]
pub(crate) enum Prec {
    /// `a + b`, `a - b`.
    Add,
    /// `a*b`, `a/b`, `204/25`.
    Mul,
    /// `-a`.
    Neg,
    /// `a^b` and method calls.
    Pow,
    /// Names, non-negative integers, function calls, bracketed text.
    Atom,
}

/// A printed fragment together with how tightly it binds.
#[derive(Clone, Debug)]
pub(crate) struct Doc {
    /// The printed text.
    pub(crate) text: String,
    /// How tightly `text` binds.
    pub(crate) prec: Prec,
}

impl Doc {
    /// A fragment with the given precedence.
    pub(crate) fn new(text: impl Into<String>, prec: Prec) -> Doc {
        Doc {
            text: text.into(),
            prec,
        }
    }

    /// A fragment that never needs brackets.
    pub(crate) fn atom(text: impl Into<String>) -> Doc {
        Doc::new(text, Prec::Atom)
    }

    /// The fragment with a leading minus sign. A product stays a product (`-a*b` reads as
    /// `(-a)*b`, which has the same value); anything tighter becomes a negation.
    pub(crate) fn negated(self) -> Doc {
        let prec = self.prec.min(Prec::Neg);
        Doc::new(format!("-{}", self.text), prec)
    }
}

/// The bracket pair of a target: `(` `)` for text and Rust, `\left(` `\right)` for LaTeX.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Brackets {
    /// The opening bracket.
    pub(crate) open: &'static str,
    /// The closing bracket.
    pub(crate) close: &'static str,
}

/// Plain round brackets.
pub(crate) const ROUND: Brackets = Brackets {
    open: "(",
    close: ")",
};

/// The text of `doc`, bracketed if it binds more loosely than its context requires.
pub(crate) fn parenthesize(doc: Doc, min: Prec, brackets: Brackets) -> String {
    if doc.prec < min {
        format!("{}{}{}", brackets.open, doc.text, brackets.close)
    } else {
        doc.text
    }
}

/// `doc` bracketed as [`parenthesize`] would, as a fragment again.
pub(crate) fn bracketed(doc: Doc, min: Prec, brackets: Brackets) -> Doc {
    if doc.prec < min {
        Doc::atom(parenthesize(doc, min, brackets))
    } else {
        doc
    }
}

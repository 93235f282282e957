//! Tokens, recognised one at a time with nom; the parser asks for the next one when it needs it.

use super::{ParseError, Span, MAX_PRIMES};
use nom::branch::alt;
use nom::bytes::complete::take_while1;
use nom::character::complete::{char, digit1, one_of, satisfy};
use nom::combinator::{opt, recognize};
use nom::{IResult, Parser};

/// The kinds of token.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(super) enum Tok {
    Num,
    Ident { primes: u8 },
    Plus,
    Minus,
    Star,
    Slash,
    Caret,
    LParen,
    RParen,
    Comma,
    Eof,
}

impl Tok {
    /// True for the tokens an operand can start with (a minus is handled before these).
    pub(super) fn starts_operand(self) -> bool {
        matches!(self, Tok::Num | Tok::Ident { .. } | Tok::LParen)
    }
}

/// A token and its span.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(super) struct Token {
    pub tok: Tok,
    pub span: Span,
}

// nom 8.0.0 bug (rust-bakery/nom#1808, fixed after the release): on `&str`, the complete
// `take_while`, `digit0` and friends return a wrong remainder when they reach the end of the
// input, which breaks `recognize`. Only their `…1` forms are used here, inside `opt`.

/// `digits [. [digits]] | . digits`, then an optional exponent `e[+-]digits`.
fn number(input: &str) -> IResult<&str, &str> {
    let mantissa = alt((
        recognize((digit1, opt((char('.'), opt(digit1))))),
        recognize((char('.'), digit1)),
    ));
    let exponent = (one_of("eE"), opt(one_of("+-")), digit1);
    recognize((mantissa, opt(exponent))).parse(input)
}

/// `[A-Za-z_][A-Za-z0-9_]*`, then the primes.
fn ident(input: &str) -> IResult<&str, (&str, &str)> {
    let word = |c: char| c.is_ascii_alphanumeric() || c == '_';
    let first = satisfy(|c| c.is_ascii_alphabetic() || c == '_');
    let name = recognize((first, opt(take_while1(word))));
    let primes = opt(take_while1(|c| c == '\''));
    (name, primes)
        .map(|(name, primes)| (name, primes.unwrap_or("")))
        .parse(input)
}

/// Hands out the tokens of `src` one by one, skipping whitespace.
pub(super) struct Lexer<'a> {
    src: &'a str,
    pos: usize,
}

impl<'a> Lexer<'a> {
    pub(super) fn new(src: &'a str) -> Lexer<'a> {
        Lexer { src, pos: 0 }
    }

    fn token(&mut self, tok: Tok, len: usize) -> Token {
        let span = Span::new(self.pos, self.pos + len);
        self.pos += len;
        Token { tok, span }
    }

    /// The next token; [`Tok::Eof`] (an empty span at the end) once the input is used up.
    pub(super) fn next_token(&mut self) -> Result<Token, ParseError> {
        let rest = &self.src[self.pos..];
        let rest = rest.trim_start();
        self.pos = self.src.len() - rest.len();
        let Some(c) = rest.chars().next() else {
            return Ok(self.token(Tok::Eof, 0));
        };
        let simple = match c {
            '+' => Some(Tok::Plus),
            '-' => Some(Tok::Minus),
            '*' => Some(Tok::Star),
            '/' => Some(Tok::Slash),
            '^' => Some(Tok::Caret),
            '(' => Some(Tok::LParen),
            ')' => Some(Tok::RParen),
            ',' => Some(Tok::Comma),
            _ => None,
        };
        if let Some(tok) = simple {
            return Ok(self.token(tok, 1));
        }
        if let Ok((after, text)) = number(rest) {
            return self.number_tail(text.len(), after);
        }
        if let Ok((_, (name, primes))) = ident(rest) {
            let tok = self.token(Tok::Ident { primes: 0 }, name.len() + primes.len());
            return match u8::try_from(primes.len()) {
                Ok(n) if n <= MAX_PRIMES => Ok(Token {
                    tok: Tok::Ident { primes: n },
                    ..tok
                }),
                _ => Err(ParseError::new(
                    format!("too many primes on `{name}` (at most {MAX_PRIMES})"),
                    tok.span,
                    format!("{} primes", primes.len()),
                )),
            };
        }
        let shown = if c.is_control() {
            c.escape_debug().to_string()
        } else {
            c.to_string()
        };
        Err(ParseError::new(
            format!("unexpected character `{shown}`"),
            Span::new(self.pos, self.pos + c.len_utf8()),
            "not a number, a name or an operator",
        ))
    }

    /// Finishes a number of `len` bytes followed by `after`, refusing `1e+` and `1.2.3`.
    fn number_tail(&mut self, len: usize, after: &str) -> Result<Token, ParseError> {
        let b = after.as_bytes();
        let (bad, label) = match (b.first(), b.get(1)) {
            (Some(b'e' | b'E'), Some(b'+' | b'-')) => (2, "an exponent with no digits"),
            (Some(b'.'), _) => (
                after
                    .bytes()
                    .take_while(|c| c.is_ascii_alphanumeric() || matches!(c, b'.' | b'_'))
                    .count(),
                "a number has at most one `.`",
            ),
            _ => (0, ""),
        };
        let token = self.token(Tok::Num, len + bad);
        if bad == 0 {
            return Ok(token);
        }
        let text = &self.src[token.span.start..token.span.end];
        Err(ParseError::new(
            format!("malformed number `{text}`"),
            token.span,
            label,
        ))
    }
}

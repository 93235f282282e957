//! An operator-precedence parser without recursion: nesting lives on an explicit stack, so even
//! input refused for its depth cannot overflow the call stack, whatever the frame sizes.

use super::ast::{AstKind, AstNode, BinOp};
use super::lexer::{Lexer, Tok, Token};
use super::{ParseError, Span, MAX_DEPTH, MAX_INPUT_BYTES};
use std::mem;

/// Parses an expression into a spanned syntax tree; see the [module docs](super) for the
/// grammar and the limits.
pub fn parse_ast(src: &str) -> Result<AstNode, ParseError> {
    if src.len() > MAX_INPUT_BYTES {
        let message = format!(
            "expression too long: {} bytes (at most {MAX_INPUT_BYTES})",
            src.len()
        );
        let label = format!("the expression starts here and runs past {MAX_INPUT_BYTES} bytes");
        return Err(ParseError::new(message, Span::new(0, 0), label));
    }
    let mut lexer = Lexer::new(src);
    let cur = lexer.next_token()?;
    let mut p = Parser {
        src,
        lexer,
        cur,
        prev: None,
        depth: 0,
        level: Level::default(),
        outer: Vec::new(),
    };
    loop {
        let Some(mut operand) = p.operand()? else {
            continue;
        };
        loop {
            match p.after(operand)? {
                Next::Operand => break,
                Next::Closed(group) => operand = group,
                Next::Done(root) => return Ok(root),
            }
        }
    }
}

fn spanned(kind: AstKind, start: usize, end: usize) -> AstNode {
    AstNode {
        kind,
        span: Span::new(start, end),
    }
}

/// `a op1 b op2 … last` from the operands before `last`, each with the operator after it.
fn chain(before: Vec<(AstNode, BinOp)>, last: AstNode) -> AstNode {
    let mut items = before.into_iter();
    let Some((first, mut op)) = items.next() else {
        return last;
    };
    let mut rest = Vec::with_capacity(items.len() + 1);
    for (node, next_op) in items {
        rest.push((op, node));
        op = next_op;
    }
    let (start, end) = (first.span.start, last.span.end);
    rest.push((op, last));
    let first = Box::new(first);
    spanned(AstKind::Chain { first, rest }, start, end)
}

/// Something waiting for the operand being read: `-` or `base ^`.
enum Prefix {
    Neg(Token),
    Pow(AstNode),
}

/// The sum being read at one level of parentheses.
#[derive(Default)]
struct Level {
    /// The finished products, each with the `+` or `-` after it.
    terms: Vec<(AstNode, BinOp)>,
    /// The finished factors of the current product, each with the `*` or `/` after it.
    factors: Vec<(AstNode, BinOp)>,
    /// The prefixes of the current factor, innermost last.
    prefixes: Vec<Prefix>,
}

/// What opened a level.
enum Open {
    Paren(Token),
    Call {
        name: Token,
        open: Token,
        args: Vec<AstNode>,
    },
}

/// What comes after an operand.
enum Next {
    /// Another operand must be read.
    Operand,
    /// A parenthesis or call closed; it is the next operand.
    Closed(AstNode),
    /// The whole input is parsed.
    Done(AstNode),
}

struct Parser<'a> {
    src: &'a str,
    lexer: Lexer<'a>,
    /// The lookahead token.
    cur: Token,
    /// The token consumed last.
    prev: Option<Token>,
    /// The nesting depth: open parentheses and calls and pending prefixes, at most MAX_DEPTH.
    depth: usize,
    /// The level being read.
    level: Level,
    /// The enclosing levels, each with what opened the level inside it.
    outer: Vec<(Open, Level)>,
}

impl Parser<'_> {
    /// Consumes the lookahead and returns it.
    fn bump(&mut self) -> Result<Token, ParseError> {
        let tok = self.cur;
        self.cur = self.lexer.next_token()?;
        self.prev = Some(tok);
        Ok(tok)
    }

    fn text(&self, span: Span) -> &str {
        self.src.get(span.start..span.end).unwrap_or("")
    }

    /// Enters one level of nesting opened by the token at `at`, or refuses to.
    fn enter(&mut self, at: Span) -> Result<(), ParseError> {
        if self.depth >= MAX_DEPTH {
            let message = format!("expression nested too deeply (at most {MAX_DEPTH} levels)");
            let label = format!("level {} of nesting opens here", MAX_DEPTH + 1);
            return Err(ParseError::new(message, at, label));
        }
        self.depth += 1;
        Ok(())
    }

    /// Starts a new level inside the current one.
    fn open(&mut self, open: Open) {
        let parent = mem::take(&mut self.level);
        self.outer.push((open, parent));
    }

    /// Reads an operand: `Some` for a number or a name, `None` after a prefix or an opening
    /// parenthesis (the operand is then still to come).
    fn operand(&mut self) -> Result<Option<AstNode>, ParseError> {
        let tok = self.cur;
        let (start, end) = (tok.span.start, tok.span.end);
        match tok.tok {
            Tok::Minus => {
                self.bump()?;
                self.enter(tok.span)?;
                self.level.prefixes.push(Prefix::Neg(tok));
                Ok(None)
            }
            Tok::Num => {
                self.bump()?;
                let text = self.text(tok.span).to_string();
                Ok(Some(spanned(AstKind::Number(text), start, end)))
            }
            Tok::Ident { primes } => {
                self.bump()?;
                if self.cur.tok != Tok::LParen {
                    let name = self.text(tok.span).trim_end_matches('\'').to_string();
                    return Ok(Some(spanned(AstKind::Ident { name, primes }, start, end)));
                }
                let open = self.bump()?;
                self.enter(open.span)?;
                if self.cur.tok == Tok::RParen {
                    let close = self.bump()?;
                    self.depth -= 1;
                    return Ok(Some(self.call(tok, Vec::new(), close)));
                }
                let args = Vec::new();
                self.open(Open::Call {
                    name: tok,
                    open,
                    args,
                });
                Ok(None)
            }
            Tok::LParen => {
                self.bump()?;
                self.enter(tok.span)?;
                self.open(Open::Paren(tok));
                Ok(None)
            }
            _ => Err(self.expected_operand()),
        }
    }

    /// Handles what follows a complete operand: `^`, a binary operator, or the end of a level.
    fn after(&mut self, operand: AstNode) -> Result<Next, ParseError> {
        self.no_juxtaposition(&operand)?;
        if self.cur.tok == Tok::Caret {
            let caret = self.bump()?;
            self.enter(caret.span)?;
            self.level.prefixes.push(Prefix::Pow(operand));
            return Ok(Next::Operand);
        }
        let factor = self.apply_prefixes(operand);
        let op = match self.cur.tok {
            Tok::Plus => Some(BinOp::Add),
            Tok::Minus => Some(BinOp::Sub),
            Tok::Star => Some(BinOp::Mul),
            Tok::Slash => Some(BinOp::Div),
            _ => None,
        };
        if let Some(op) = op {
            self.bump()?;
            if op.is_additive() {
                let product = chain(mem::take(&mut self.level.factors), factor);
                self.level.terms.push((product, op));
            } else {
                self.level.factors.push((factor, op));
            }
            return Ok(Next::Operand);
        }
        let level = mem::take(&mut self.level);
        let sum = chain(level.terms, chain(level.factors, factor));
        let Some((open, parent)) = self.outer.pop() else {
            return match self.cur.tok {
                Tok::Eof => Ok(Next::Done(sum)),
                _ => Err(self.unexpected()),
            };
        };
        self.level = parent;
        match open {
            Open::Call {
                name,
                open,
                mut args,
            } => {
                args.push(sum);
                if self.cur.tok == Tok::Comma {
                    self.bump()?;
                    self.open(Open::Call { name, open, args });
                    return Ok(Next::Operand);
                }
                let close = self.close(open)?;
                Ok(Next::Closed(self.call(name, args, close)))
            }
            Open::Paren(open) => {
                let close = self.close(open)?;
                let paren = AstKind::Paren(Box::new(sum));
                Ok(Next::Closed(spanned(
                    paren,
                    open.span.start,
                    close.span.end,
                )))
            }
        }
    }

    /// Wraps a finished operand in the pending `-` and `base ^` of its level.
    fn apply_prefixes(&mut self, mut node: AstNode) -> AstNode {
        while let Some(prefix) = self.level.prefixes.pop() {
            self.depth -= 1;
            let end = node.span.end;
            node = match prefix {
                Prefix::Neg(minus) => spanned(AstKind::Neg(Box::new(node)), minus.span.start, end),
                Prefix::Pow(base) => {
                    let start = base.span.start;
                    let (base, exp) = (Box::new(base), Box::new(node));
                    spanned(AstKind::Pow { base, exp }, start, end)
                }
            };
        }
        node
    }

    fn call(&self, name: Token, args: Vec<AstNode>, close: Token) -> AstNode {
        let kind = AstKind::Call {
            name: self.text(name.span).to_string(),
            name_span: name.span,
            args,
        };
        spanned(kind, name.span.start, close.span.end)
    }

    /// Consumes the `)` matching `open` and leaves its level of nesting.
    fn close(&mut self, open: Token) -> Result<Token, ParseError> {
        match self.cur.tok {
            Tok::RParen => {
                self.depth -= 1;
                self.bump()
            }
            Tok::Eof => Err(ParseError::new(
                "unclosed parenthesis",
                open.span,
                "this `(` is never closed",
            )
            .with_help("add the missing `)`")),
            _ => Err(self.unexpected()),
        }
    }

    /// Refuses an operand directly after `left`, as in `2x`, `2 x` or `(a)(b)`.
    fn no_juxtaposition(&self, left: &AstNode) -> Result<(), ParseError> {
        if !self.cur.tok.starts_operand() {
            return Ok(());
        }
        let message = "implicit multiplication is not supported";
        let kind = |k: &AstKind| match k {
            AstKind::Number(_) => Some("a number"),
            AstKind::Ident { .. } => Some("a symbol"),
            _ => None,
        };
        let right = match self.cur.tok {
            Tok::Num => Some("a number"),
            Tok::Ident { .. } => Some("a symbol"),
            _ => None,
        };
        Err(match (kind(&left.kind), right) {
            (Some(l_kind), Some(r_kind)) => {
                let (l, r) = (self.text(left.span), self.text(self.cur.span));
                let span = Span::new(left.span.start, self.cur.span.end);
                let label = format!("{l_kind} followed by {r_kind}");
                ParseError::new(message, span, label).with_help(format!("write `{l}*{r}`"))
            }
            _ => ParseError::new(message, self.cur.span, "a factor with no `*` before it")
                .with_help("write `*` between the factors"),
        })
    }

    fn unexpected(&self) -> ParseError {
        let message = format!("unexpected `{}`", self.text(self.cur.span));
        let label = match self.cur.tok {
            Tok::RParen => "this `)` has no matching `(`",
            Tok::Comma => "a `,` outside the arguments of a function",
            _ if self.prev.is_none() => "an expression cannot start with this",
            _ => "not expected here",
        };
        ParseError::new(message, self.cur.span, label)
    }

    /// The error for a token that cannot start an operand.
    fn expected_operand(&self) -> ParseError {
        match (self.prev, self.cur.tok) {
            (None, Tok::Eof) => ParseError::new(
                "empty expression",
                self.cur.span,
                "an expression is needed here",
            ),
            (None, _) => self.unexpected(),
            (Some(prev), Tok::Eof) => ParseError::new(
                format!("expected an expression after `{}`", self.text(prev.span)),
                prev.span,
                "nothing follows this",
            ),
            (Some(prev), _) => ParseError::new(
                format!(
                    "expected an expression after `{}`, found `{}`",
                    self.text(prev.span),
                    self.text(self.cur.span)
                ),
                self.cur.span,
                "an expression was expected here",
            ),
        }
    }
}

//! The spanned syntax tree produced by [`parse_ast`](super::parse_ast).

use super::Span;
use crate::expr::Symbol;

/// A binary operator of a left-associative [`AstKind::Chain`].
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum BinOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
}

impl BinOp {
    /// The operator as written.
    pub fn symbol(self) -> &'static str {
        match self {
            BinOp::Add => "+",
            BinOp::Sub => "-",
            BinOp::Mul => "*",
            BinOp::Div => "/",
        }
    }

    /// True for `+` and `-`.
    pub fn is_additive(self) -> bool {
        matches!(self, BinOp::Add | BinOp::Sub)
    }
}

/// The children of a node, in source order (inline for up to four).
pub type Children<'a> = smallvec::SmallVec<[&'a AstNode; 4]>;

/// One node of the syntax tree with the span of its source text.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct AstNode {
    /// What the node is.
    pub kind: AstKind,
    /// The source text it covers, parentheses and call arguments included.
    pub span: Span,
}

/// The kinds of syntax-tree node.
#[derive(Clone, PartialEq, Eq, Debug)]
pub enum AstKind {
    /// A numeric literal as written, such as `8.16` or `1e-3`.
    Number(String),
    /// A name and the number of primes after it: `x''` has name `x` and 2 primes.
    Ident {
        /// The name without primes.
        name: String,
        /// How many `'` follow the name.
        primes: u8,
    },
    /// Unary minus.
    Neg(Box<AstNode>),
    /// A left-associative run `first op1 a1 op2 a2 …` of one precedence level: the parser puts
    /// only `+ -` or only `* /` in one chain, and `rest` is never empty. Long sums stay flat.
    Chain {
        /// The first operand.
        first: Box<AstNode>,
        /// The operators and the operands after them, left to right.
        rest: Vec<(BinOp, AstNode)>,
    },
    /// `base ^ exp`.
    Pow {
        /// The base.
        base: Box<AstNode>,
        /// The exponent.
        exp: Box<AstNode>,
    },
    /// A function call `name(args, …)`; the number of arguments is checked by translation.
    Call {
        /// The function name as written (primes included, if any).
        name: String,
        /// The span of the name.
        name_span: Span,
        /// The arguments.
        args: Vec<AstNode>,
    },
    /// A parenthesised expression.
    Paren(Box<AstNode>),
}

impl AstNode {
    /// The direct subexpressions, left to right.
    pub fn children(&self) -> Children<'_> {
        match &self.kind {
            AstKind::Number(_) | AstKind::Ident { .. } => Children::new(),
            AstKind::Neg(u) | AstKind::Paren(u) => smallvec::smallvec![&**u],
            AstKind::Chain { first, rest } => {
                let mut v: Children<'_> = smallvec::smallvec![&**first];
                v.extend(rest.iter().map(|(_, u)| u));
                v
            }
            AstKind::Pow { base, exp } => smallvec::smallvec![&**base, &**exp],
            AstKind::Call { args, .. } => args.iter().collect(),
        }
    }
}

/// Every identifier that translates to a [`Symbol`], with its span, in source order; `pi` is
/// left out (it is the constant π) and function names are not identifiers. The model layer
/// uses this to report unknown symbols where they are written.
pub fn symbols(ast: &AstNode) -> Vec<(Symbol, Span)> {
    let mut out = Vec::new();
    let mut todo = vec![ast];
    while let Some(node) = todo.pop() {
        if let AstKind::Ident { name, primes } = &node.kind {
            if !(name == "pi" && *primes == 0) {
                out.push((Symbol::with_primes(name, *primes), node.span));
            }
        }
        todo.extend(node.children().into_iter().rev());
    }
    out
}

//! The symbolic core: canonical expressions over exact rationals.
//!
//! An [`Expr`] is immutable and canonical by construction: every value is built through the
//! smart constructors ([`Expr::add`], [`Expr::mul`], [`Expr::pow`], [`Expr::func`], …), which
//! flatten nested sums and products, fold numbers exactly, collect like terms into exact
//! coefficients, drop zeros and ones, and sort children by one total order ([`Ord`] on
//! [`Node`]). Two mathematically equal values built from the same canonical pieces are
//! therefore structurally equal, and output never depends on hash order.
//!
//! **Invariants** (checked with `debug_assert!` in the constructors):
//! - `Add` has at least two terms, no `Add` child, at most one `Num` child (the constant, which
//!   comes first) and no two terms with the same non-numeric part; the other terms are ordered
//!   by their non-numeric parts, so `e` and `-e` list their terms in the same order.
//! - `Mul` has at least two factors, no `Mul` child, at most one `Num` child (the coefficient,
//!   first, never 0 or 1), and no two factors with the same base. A `Mul` is never
//!   `[Num, Add]`: a number times a sum is distributed.
//! - `Pow` never has exponent 0 or 1 and never base 1.
//!
//! The core knows nothing about mechanics, parsing, units or templates.

mod bound;
mod calculus;
mod eval;
mod fraction;
mod number;
mod ops;
mod simplify;
mod small;

pub use eval::{Compiled, EvalError, Scalar};
pub use number::{parse_decimal, NumberError};
pub use ops::{OpError, Polynomial};
pub use simplify::{display_size, Positive};
pub(crate) use small::{rat_add, rat_mul, rat_sub};

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};
use small::Q;
use smallvec::SmallVec;
use std::cmp::Ordering;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt;
/// The shared pointer of expression nodes: `Rc` by default (one thread owns an expression and
/// its reference counts are plain integers), `Arc` with the `sync` feature (expressions and
/// derivations can then be sent between threads, at the cost of atomic counts).
#[cfg(not(feature = "sync"))]
use std::rc::Rc as Shared;
#[cfg(feature = "sync")]
use std::sync::Arc as Shared;

/// An exact rational number.
pub type Rational = BigRational;

/// A named quantity: a parameter, time `t`, or the coordinate and its time derivatives.
///
/// `primes` counts time derivatives: `x` has 0, `x'` has 1 and `x''` has 2.
#[derive(Clone, Debug)]
pub struct Symbol {
    name: Shared<str>,
    primes: u8,
    /// The hash of the name, computed once (for the structural hash and the symbol bit).
    name_hash: u64,
    /// The first eight bytes of the name, big-endian and padded with zero bytes: where two
    /// prefixes differ they order the names as the whole names do (see [`Symbol::cmp`]).
    prefix: u64,
}

/// Equal names and primes; the stored hashes decide most inequalities at once.
impl PartialEq for Symbol {
    fn eq(&self, other: &Symbol) -> bool {
        self.name_hash == other.name_hash && self.primes == other.primes && self.name == other.name
    }
}

impl Eq for Symbol {}

/// By name, then by primes (the hash plays no part in the order).
///
/// The padded prefixes decide first. Where they first differ, at byte `i`, the names agree
/// on the bytes before `i`, and either both names have a byte at `i`, which orders them in
/// both comparisons alike, or one name has ended at or before `i`: then the other has zero
/// bytes from there up to `i` and a nonzero byte at `i`, so the ended name is a prefix of it
/// and comes first in both comparisons. Equal prefixes leave the decision to the whole names.
impl Ord for Symbol {
    fn cmp(&self, other: &Symbol) -> Ordering {
        let by_name = match self.prefix.cmp(&other.prefix) {
            Ordering::Equal => self.name.cmp(&other.name),
            decided => {
                debug_assert_eq!(decided, self.name.cmp(&other.name), "{self:?} {other:?}");
                decided
            }
        };
        by_name.then_with(|| self.primes.cmp(&other.primes))
    }
}

impl PartialOrd for Symbol {
    fn partial_cmp(&self, other: &Symbol) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl std::hash::Hash for Symbol {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.name.hash(state);
        self.primes.hash(state);
    }
}

impl Symbol {
    /// A symbol without primes.
    pub fn new(name: &str) -> Symbol {
        Symbol::with_primes(name, 0)
    }

    /// A symbol with `primes` time derivatives.
    pub fn with_primes(name: &str, primes: u8) -> Symbol {
        let name_hash = name_hash(name);
        let mut prefix = [0u8; 8];
        let head = &name.as_bytes()[..name.len().min(8)];
        prefix[..head.len()].copy_from_slice(head);
        Symbol {
            name: Shared::from(name),
            primes,
            name_hash,
            prefix: u64::from_be_bytes(prefix),
        }
    }

    /// The name without primes.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The number of time derivatives.
    pub fn primes(&self) -> u8 {
        self.primes
    }

    /// The same name with `primes` derivatives.
    pub fn derivative(&self, primes: u8) -> Symbol {
        Symbol {
            name: self.name.clone(),
            primes,
            name_hash: self.name_hash,
            prefix: self.prefix,
        }
    }

    /// True for time, `t`.
    pub fn is_time(&self) -> bool {
        self.primes == 0 && &*self.name == "t"
    }
}

impl fmt::Display for Symbol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.name)?;
        for _ in 0..self.primes {
            write!(f, "'")?;
        }
        Ok(())
    }
}

/// The elementary functions of the expression language.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub enum Func {
    /// Sine.
    Sin,
    /// Cosine.
    Cos,
    /// Tangent.
    Tan,
    /// The exponential function.
    Exp,
}

impl Func {
    /// The name used in the input language.
    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Exp => "exp",
        }
    }

    /// Looks a function up by its input-language name (`sqrt` is not here: it is a power).
    pub fn from_name(name: &str) -> Option<Func> {
        match name {
            "sin" => Some(Func::Sin),
            "cos" => Some(Func::Cos),
            "tan" => Some(Func::Tan),
            "exp" => Some(Func::Exp),
            _ => None,
        }
    }
}

/// One node of a canonical expression. Read it with [`Expr::node`]; build it only through the
/// constructors on [`Expr`].
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub enum Node {
    /// An exact rational number.
    Num(Rational),
    /// The constant π.
    Pi,
    /// A symbol.
    Sym(Symbol),
    /// A sum of at least two terms.
    Add(Children),
    /// A product of at least two factors.
    Mul(Children),
    /// A power `base ^ exponent`.
    Pow(Expr, Expr),
    /// A function application.
    Func(Func, Expr),
}

/// The terms of a sum or the factors of a product: up to six are stored in the node itself
/// (as many as fit in the space a number takes), so most nodes are one allocation.
pub type Children = SmallVec<[Expr; 6]>;

const _: () = assert!(std::mem::size_of::<Node>() <= 72, "Node grew");

/// A canonical, immutable, cheaply clonable expression.
///
/// Equality, order and hashing are those of the [`Node`] (structural); shared subtrees compare
/// equal without being walked.
#[derive(Clone)]
pub struct Expr(Shared<Inner>);

/// A node with facts about its subtree, computed once when it is built.
struct Inner {
    node: Node,
    /// A structural hash: equal nodes have equal hashes.
    hash: u64,
    /// `EXPANDED`, `HAS_FUNC`, `UNDEFINED`, `HAS_DENOMINATOR`.
    flags: u8,
    /// One bit per symbol that occurs (a bit chosen by the symbol's hash): a clear bit proves
    /// the absence of every symbol that maps to it.
    symbols: u64,
    /// For a number whose numerator and denominator fit machine words, the two (the
    /// denominator is positive); `(0, 0)` otherwise.
    small: (i64, i64),
}

/// `expand` would return the value unchanged.
const EXPANDED: u8 = 1;
/// A function application occurs.
const HAS_FUNC: u8 = 2;
/// `is_undefined` holds.
const UNDEFINED: u8 = 4;
/// A power whose exponent is not a positive number occurs (a denominator, or an exponent
/// `numer_denom` treats as an atom): without it and without functions, the value is a
/// polynomial in its atoms with rational coefficients.
const HAS_DENOMINATOR: u8 = 8;

fn mix(h: u64, x: u64) -> u64 {
    (h.rotate_left(5) ^ x).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95)
}

fn hash_bytes(mut h: u64, bytes: &[u8]) -> u64 {
    let mut chunks = bytes.chunks_exact(8);
    for chunk in &mut chunks {
        h = mix(h, u64::from_le_bytes(chunk.try_into().expect("8 bytes")));
    }
    let rest = chunks.remainder();
    if !rest.is_empty() {
        // The last bytes little-endian in one word, as if padded with zeros.
        let w = rest
            .iter()
            .rev()
            .fold(0u64, |w, &b| (w << 8) | u64::from(b));
        h = mix(h, w);
    }
    mix(h, bytes.len() as u64)
}

fn hash_bigint(h: u64, n: &BigInt) -> u64 {
    use num_traits::ToPrimitive;
    match n.to_i64() {
        Some(v) => mix(h, v as u64),
        None => {
            let (sign, digits) = n.to_u64_digits();
            let mut h = mix(h, sign as u64 + 0x9e37);
            for d in digits {
                h = mix(h, d);
            }
            h
        }
    }
}

impl Symbol {
    fn structural_hash(&self) -> u64 {
        mix(self.name_hash, u64::from(self.primes))
    }
}

/// The hash of a symbol's name.
fn name_hash(name: &str) -> u64 {
    hash_bytes(0x5eed, name.as_bytes())
}

impl Inner {
    fn new(node: Node) -> Inner {
        let kind = u64::from(kind_index(&node));
        let mut h = mix(0xcbf2_9ce4_8422_2325, kind);
        let (flags, symbols) = match &node {
            Node::Num(q) => {
                h = hash_bigint(hash_bigint(h, q.numer()), q.denom());
                (EXPANDED, 0)
            }
            Node::Pi => (EXPANDED, 0),
            Node::Sym(s) => {
                let sh = s.structural_hash();
                h = mix(h, sh);
                (EXPANDED, 1u64 << (sh % 64))
            }
            Node::Add(cs) | Node::Mul(cs) => {
                let mut flags = EXPANDED;
                let mut symbols = 0;
                let is_mul = matches!(node, Node::Mul(_));
                for c in cs {
                    h = mix(h, c.0.hash);
                    flags |= c.0.flags & (HAS_FUNC | UNDEFINED | HAS_DENOMINATOR);
                    flags &= c.0.flags | !EXPANDED;
                    symbols |= c.0.symbols;
                    if is_mul && matches!(c.node(), Node::Add(_)) {
                        flags &= !EXPANDED;
                    }
                }
                (flags, symbols)
            }
            Node::Pow(b, e) => {
                h = mix(mix(h, b.0.hash), e.0.hash);
                let mut flags = (b.0.flags | e.0.flags) & (HAS_FUNC | UNDEFINED | HAS_DENOMINATOR);
                if !e.as_num().is_some_and(Signed::is_positive) {
                    flags |= HAS_DENOMINATOR;
                }
                flags |= b.0.flags & e.0.flags & EXPANDED;
                let int = e.as_num().filter(|q| q.is_integer());
                let expands = match b.node() {
                    Node::Add(_) => int.is_some_and(|q| {
                        q.is_positive()
                            && num_traits::ToPrimitive::to_u32(q.numer())
                                .is_some_and(|n| n <= ops::MAX_EXPANDED_POWER)
                    }),
                    Node::Mul(_) => int.is_some(),
                    _ => false,
                };
                if expands {
                    flags &= !EXPANDED;
                }
                if b.is_zero() && !e.as_num().is_some_and(Signed::is_positive) {
                    flags |= UNDEFINED;
                }
                (flags, b.0.symbols | e.0.symbols)
            }
            Node::Func(f, u) => {
                h = mix(mix(h, *f as u64), u.0.hash);
                (
                    HAS_FUNC | (u.0.flags & (EXPANDED | UNDEFINED | HAS_DENOMINATOR)),
                    u.0.symbols,
                )
            }
        };
        let small = match &node {
            Node::Num(q) => {
                use num_traits::ToPrimitive;
                match (q.numer().to_i64(), q.denom().to_i64()) {
                    (Some(n), Some(d)) => (n, d),
                    _ => (0, 0),
                }
            }
            _ => (0, 0),
        };
        Inner {
            node,
            hash: h,
            flags,
            symbols,
            small,
        }
    }
}

impl std::hash::Hash for Expr {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        state.write_u64(self.0.hash);
    }
}

impl PartialEq for Expr {
    fn eq(&self, other: &Expr) -> bool {
        Shared::ptr_eq(&self.0, &other.0)
            || (self.0.hash == other.0.hash && self.0.node == other.0.node)
    }
}

impl Eq for Expr {}

impl PartialOrd for Expr {
    fn partial_cmp(&self, other: &Expr) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Expr {
    fn cmp(&self, other: &Expr) -> Ordering {
        if Shared::ptr_eq(&self.0, &other.0) {
            return Ordering::Equal;
        }
        // Two numbers that fit machine words: their values are at hand, positive denominators.
        let ((an, ad), (bn, bd)) = (self.0.small, other.0.small);
        if ad != 0 && bd != 0 {
            let fast = (i128::from(an) * i128::from(bd)).cmp(&(i128::from(bn) * i128::from(ad)));
            debug_assert_eq!(fast, self.0.node.cmp(&other.0.node), "order of numbers");
            return fast;
        }
        self.0.node.cmp(&other.0.node)
    }
}

/// The order of nodes: first by kind (the declaration order of [`Node`]), then by contents,
/// numbers by value. Written out rather than derived so that numbers that fit machine words
/// compare by one cross-multiplication; `Ratio`'s own order divides `BigInt`s.
impl Ord for Node {
    fn cmp(&self, other: &Node) -> Ordering {
        match (self, other) {
            (Node::Num(a), Node::Num(b)) => cmp_rational(a, b),
            (Node::Pi, Node::Pi) => Ordering::Equal,
            (Node::Sym(a), Node::Sym(b)) => a.cmp(b),
            (Node::Add(a), Node::Add(b)) | (Node::Mul(a), Node::Mul(b)) => a.cmp(b),
            (Node::Pow(a, x), Node::Pow(b, y)) => a.cmp(b).then_with(|| x.cmp(y)),
            (Node::Func(f, u), Node::Func(g, v)) => f.cmp(g).then_with(|| u.cmp(v)),
            _ => kind_index(self).cmp(&kind_index(other)),
        }
    }
}

impl PartialOrd for Node {
    fn partial_cmp(&self, other: &Node) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The order of two rationals by value (denominators are positive).
fn cmp_rational(a: &Rational, b: &Rational) -> Ordering {
    use num_traits::ToPrimitive;
    match (
        a.numer().to_i64(),
        a.denom().to_i64(),
        b.numer().to_i64(),
        b.denom().to_i64(),
    ) {
        (Some(an), Some(ad), Some(bn), Some(bd)) => {
            (i128::from(an) * i128::from(bd)).cmp(&(i128::from(bn) * i128::from(ad)))
        }
        _ => a.cmp(b),
    }
}

/// The position of a node kind in the derived order of [`Node`] (its declaration order).
fn kind_index(n: &Node) -> u8 {
    match n {
        Node::Num(_) => 0,
        Node::Pi => 1,
        Node::Sym(_) => 2,
        Node::Add(_) => 3,
        Node::Mul(_) => 4,
        Node::Pow(..) => 5,
        Node::Func(..) => 6,
    }
}

/// The order of the non-numeric parts of two terms, each given as its factors without the
/// coefficient (one factor stands for itself, several for their product), exactly as `Ord`
/// orders the expressions they stand for.
fn rest_cmp(a: &[Expr], b: &[Expr]) -> Ordering {
    fn one_vs_product(x: &Expr, fs: &[Expr]) -> Ordering {
        match x.node() {
            Node::Mul(xs) => xs.as_slice().cmp(fs),
            other => kind_index(other).cmp(&4),
        }
    }
    match (a.len(), b.len()) {
        (1, 1) => a[0].cmp(&b[0]),
        (1, _) => one_vs_product(&a[0], b),
        (_, 1) => one_vs_product(&b[0], a).reverse(),
        _ => a.cmp(b),
    }
}

/// A fast, deterministic hasher for the number table (FxHash's multiply-rotate).
#[derive(Default)]
struct WordHasher(u64);

impl std::hash::Hasher for WordHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        self.0 = hash_bytes(self.0, bytes);
    }
    fn write_i64(&mut self, n: i64) {
        self.0 = mix(self.0, n as u64);
    }
    fn write_u64(&mut self, n: u64) {
        self.0 = mix(self.0, n);
    }
}

type NumberTable =
    std::collections::HashMap<(i64, i64), Expr, std::hash::BuildHasherDefault<WordHasher>>;

/// The most numbers the per-thread table keeps before it starts over.
const NUMBER_TABLE_LIMIT: usize = 4096;

thread_local! {
    /// Numbers that fit machine words, shared within a thread so that building one is a
    /// lookup rather than three allocations.
    static NUMBERS: std::cell::RefCell<NumberTable> = std::cell::RefCell::new(NumberTable::default());
}

/// The shared number `n / d` (`d > 0`, reduced), built with `make` the first time.
fn shared_number(n: i64, d: i64, make: impl FnOnce() -> Rational) -> Expr {
    if d == 1 {
        if let Some(e) = small_int(n) {
            return e;
        }
    }
    NUMBERS.with(|table| {
        let mut table = table.borrow_mut();
        if let Some(e) = table.get(&(n, d)) {
            return e.clone();
        }
        if table.len() >= NUMBER_TABLE_LIMIT {
            table.clear();
        }
        let e = Expr::from_node(Node::Num(make()));
        table.insert((n, d), e.clone());
        e
    })
}

/// The small integers, built once per thread and shared.
fn small_int(n: i64) -> Option<Expr> {
    const LOW: i64 = -2;
    const HIGH: i64 = 4;
    thread_local! {
        static CACHE: Vec<Expr> = (LOW..=HIGH)
            .map(|k| Expr::from_node(Node::Num(Rational::from_integer(BigInt::from(k)))))
            .collect();
    }
    if !(LOW..=HIGH).contains(&n) {
        return None;
    }
    let i = usize::try_from(n - LOW).ok()?;
    CACHE.with(|cache| cache.get(i).cloned())
}

/// One term of a sum being collected: its factors without the coefficient, and the term
/// itself (reused when nothing combines with it; its coefficient is `term.coeff_q()`). Small,
/// so that sorting moves little.
struct Collected<'a> {
    rest: &'a [Expr],
    term: &'a Expr,
}

impl fmt::Debug for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", crate::print::text(self))
    }
}

impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", crate::print::text(self))
    }
}

/// The largest integer exponent folded into a number; larger powers stay symbolic.
pub const MAX_FOLDED_EXPONENT: u32 = 4096;
/// The largest number of bits a folded numeric power may have.
pub const MAX_FOLDED_BITS: u64 = 1 << 16;

impl Expr {
    fn from_node(node: Node) -> Expr {
        Expr(Shared::new(Inner::new(node)))
    }

    /// The value of a number as an accumulator (machine words when it fits). Only for `Num`.
    fn q(&self) -> Q {
        match (self.0.small, self.node()) {
            ((n, d), _) if d != 0 => Q::Small(n, d),
            (_, Node::Num(q)) => Q::of(q),
            _ => {
                debug_assert!(false, "q() of a non-number");
                Q::zero()
            }
        }
    }

    /// The node at the root.
    pub fn node(&self) -> &Node {
        &self.0.node
    }

    /// True if `expand` returns the value unchanged (known from its structure).
    pub(crate) fn is_expanded(&self) -> bool {
        self.0.flags & EXPANDED != 0
    }

    /// True if a function application occurs.
    pub(crate) fn has_func(&self) -> bool {
        self.0.flags & HAS_FUNC != 0
    }

    /// True if the value is a polynomial in its atoms (symbols, pi, powers with positive
    /// exponents that are not integers) with rational coefficients: no function application,
    /// no power with a negative or symbolic exponent, nothing undefined.
    pub(crate) fn is_polynomial_form(&self) -> bool {
        self.0.flags & (HAS_FUNC | UNDEFINED | HAS_DENOMINATOR) == 0
    }

    // ----- atoms -------------------------------------------------------------------------

    /// An exact rational number.
    pub fn num(q: Rational) -> Expr {
        use num_traits::ToPrimitive;
        match (q.numer().to_i64(), q.denom().to_i64()) {
            (Some(n), Some(d)) => shared_number(n, d, || q),
            _ => Expr::from_node(Node::Num(q)),
        }
    }

    /// The number held by an accumulator.
    fn num_q(q: &Q) -> Expr {
        match q {
            Q::Small(n, d) => shared_number(*n, *d, || q.to_rational()),
            Q::Big(r) => Expr::num((**r).clone()),
        }
    }

    /// An integer.
    pub fn int(n: i64) -> Expr {
        small_int(n)
            .unwrap_or_else(|| Expr::from_node(Node::Num(Rational::from_integer(BigInt::from(n)))))
    }

    /// The rational `n / d`. `d` must not be zero.
    pub fn ratio(n: i64, d: i64) -> Expr {
        assert_ne!(d, 0, "Expr::ratio({n}, 0)");
        // Reduced in machine words, and shared like every small number.
        let (n, d) = (i128::from(n), i128::from(d));
        Expr::num_q(&small::from_i128(n * d.signum(), d.abs()))
    }

    /// Zero.
    pub fn zero() -> Expr {
        Expr::int(0)
    }

    /// One.
    pub fn one() -> Expr {
        Expr::int(1)
    }

    /// The constant π.
    pub fn pi() -> Expr {
        Expr::from_node(Node::Pi)
    }

    /// A symbol.
    pub fn sym(s: Symbol) -> Expr {
        Expr::from_node(Node::Sym(s))
    }

    /// A symbol by name, without primes.
    pub fn var(name: &str) -> Expr {
        Expr::sym(Symbol::new(name))
    }

    /// Time, `t`.
    pub fn time() -> Expr {
        thread_local! {
            /// One node for `t` per thread: equality with it is then a pointer comparison.
            static TIME: Expr = Expr::var("t");
        }
        TIME.with(Expr::clone)
    }

    // ----- queries -----------------------------------------------------------------------

    /// The number, if this is one.
    pub fn as_num(&self) -> Option<&Rational> {
        match self.node() {
            Node::Num(q) => Some(q),
            _ => None,
        }
    }

    /// The symbol, if this is one.
    pub fn as_sym(&self) -> Option<&Symbol> {
        match self.node() {
            Node::Sym(s) => Some(s),
            _ => None,
        }
    }

    /// True if this is exactly zero.
    pub fn is_zero(&self) -> bool {
        self.as_num().is_some_and(Zero::is_zero)
    }

    /// True if this is exactly one.
    pub fn is_one(&self) -> bool {
        self.as_num().is_some_and(One::is_one)
    }

    /// The children of a sum, or the value itself as a one-term sum.
    pub fn terms(&self) -> &[Expr] {
        match self.node() {
            Node::Add(ts) => ts,
            _ => std::slice::from_ref(self),
        }
    }

    /// The children of a product, or the value itself as a one-factor product.
    pub fn factors(&self) -> &[Expr] {
        match self.node() {
            Node::Mul(fs) => fs,
            _ => std::slice::from_ref(self),
        }
    }

    /// Splits a term into its exact coefficient and the rest: `-3*x*y` gives `(-3, x*y)`.
    pub fn split_coeff(&self) -> (Rational, Expr) {
        match self.node() {
            Node::Num(q) => (q.clone(), Expr::one()),
            Node::Mul(fs) => match fs[0].node() {
                Node::Num(q) => {
                    let rest = if fs.len() == 2 {
                        fs[1].clone()
                    } else {
                        Expr::from_node(Node::Mul(fs[1..].iter().cloned().collect()))
                    };
                    (q.clone(), rest)
                }
                _ => (Rational::one(), self.clone()),
            },
            _ => (Rational::one(), self.clone()),
        }
    }

    /// The numeric coefficient of a term, as [`split_coeff`](Expr::split_coeff) gives it,
    /// without building the rest.
    fn coeff_q(&self) -> Q {
        match self.node() {
            Node::Num(_) => self.q(),
            Node::Mul(fs) if matches!(fs[0].node(), Node::Num(_)) => fs[0].q(),
            _ => Q::one(),
        }
    }

    /// Splits a factor into base and exponent: `x^2` gives `(x, 2)`, `x` gives `(x, 1)`.
    pub fn split_pow(&self) -> (Expr, Expr) {
        match self.node() {
            Node::Pow(b, e) => (b.clone(), e.clone()),
            _ => (self.clone(), Expr::one()),
        }
    }

    /// True if the value reads as negative: a negative number, a product with a negative
    /// coefficient, or a sum whose first non-constant term is negative. Exactly one of `e` and
    /// `-e` reads as negative (for nonzero `e`), which makes odd/even function rules canonical.
    pub fn is_negative_form(&self) -> bool {
        match self.node() {
            Node::Num(q) => q.is_negative(),
            Node::Mul(fs) => fs[0].as_num().is_some_and(Signed::is_negative),
            Node::Add(ts) => ts
                .iter()
                .find(|t| t.as_num().is_none())
                .is_some_and(Expr::is_negative_form),
            _ => false,
        }
    }

    /// True if `s` occurs anywhere in the value.
    pub fn contains(&self, s: &Symbol) -> bool {
        if self.misses_symbols(Expr::symbol_bit(s)) {
            return false;
        }
        self.contains_walk(s)
    }

    fn contains_walk(&self, s: &Symbol) -> bool {
        match self.node() {
            Node::Num(_) | Node::Pi => false,
            Node::Sym(x) => x == s,
            Node::Add(cs) | Node::Mul(cs) => cs.iter().any(|c| c.contains(s)),
            Node::Pow(b, e) => b.contains(s) || e.contains(s),
            Node::Func(_, u) => u.contains(s),
        }
    }

    /// True if any symbol satisfying `pred` occurs in the value.
    pub fn contains_where(&self, pred: &dyn Fn(&Symbol) -> bool) -> bool {
        match self.node() {
            Node::Num(_) | Node::Pi => false,
            Node::Sym(x) => pred(x),
            Node::Add(cs) | Node::Mul(cs) => cs.iter().any(|c| c.contains_where(pred)),
            Node::Pow(b, e) => b.contains_where(pred) || e.contains_where(pred),
            Node::Func(_, u) => u.contains_where(pred),
        }
    }

    /// True if a symbol occurs: what `!e.symbols().is_empty()` says, read from the symbol set
    /// of the root (every symbol sets a bit of it) without collecting the symbols.
    pub fn has_symbols(&self) -> bool {
        self.0.symbols != 0
    }

    /// Every symbol in the value, in order.
    pub fn symbols(&self) -> std::collections::BTreeSet<Symbol> {
        let mut out = std::collections::BTreeSet::new();
        self.collect_symbols(&mut out);
        out
    }

    fn collect_symbols(&self, out: &mut std::collections::BTreeSet<Symbol>) {
        match self.node() {
            Node::Num(_) | Node::Pi => {}
            Node::Sym(x) => {
                out.insert(x.clone());
            }
            Node::Add(cs) | Node::Mul(cs) => cs.iter().for_each(|c| c.collect_symbols(out)),
            Node::Pow(b, e) => {
                b.collect_symbols(out);
                e.collect_symbols(out);
            }
            Node::Func(_, u) => u.collect_symbols(out),
        }
    }

    /// True if the value contains an undefined power such as `0^-1` (a division by zero).
    pub fn is_undefined(&self) -> bool {
        let known = self.0.flags & UNDEFINED != 0;
        debug_assert_eq!(known, self.is_undefined_walk());
        known
    }

    fn is_undefined_walk(&self) -> bool {
        match self.node() {
            Node::Num(_) | Node::Pi | Node::Sym(_) => false,
            Node::Add(cs) | Node::Mul(cs) => cs.iter().any(Expr::is_undefined_walk),
            Node::Pow(b, e) => {
                (b.is_zero() && !e.as_num().is_some_and(Signed::is_positive))
                    || b.is_undefined_walk()
                    || e.is_undefined_walk()
            }
            Node::Func(_, u) => u.is_undefined_walk(),
        }
    }

    // ----- smart constructors ------------------------------------------------------------

    /// The canonical sum of `terms`.
    pub fn add(terms: impl IntoIterator<Item = Expr>) -> Expr {
        let terms: SmallVec<[Expr; 8]> = terms.into_iter().collect();
        Expr::add_slice(&terms)
    }

    /// The canonical sum of the terms of a slice.
    fn add_slice(terms: &[Expr]) -> Expr {
        if let [only] = terms {
            return only.clone();
        }
        let mut constant = Q::zero();
        // The only numeric term, when there is exactly one (reused as it is).
        let mut constant_term: Option<&Expr> = None;
        let mut constants = 0usize;
        let mut items: SmallVec<[Collected<'_>; 16]> = SmallVec::new();
        for t in terms {
            let inner: &[Expr] = match t.node() {
                Node::Add(ts) => ts,
                _ => std::slice::from_ref(t),
            };
            for u in inner {
                match u.node() {
                    Node::Num(_) => {
                        constants += 1;
                        constant_term = Some(u);
                        constant = constant.add(&u.q());
                    }
                    Node::Mul(fs) => match fs[0].node() {
                        Node::Num(_) => items.push(Collected {
                            rest: &fs[1..],
                            term: u,
                        }),
                        _ => items.push(Collected { rest: fs, term: u }),
                    },
                    _ => items.push(Collected {
                        rest: std::slice::from_ref(u),
                        term: u,
                    }),
                }
            }
        }
        items.sort_by(|a, b| rest_cmp(a.rest, b.rest));
        let mut out = Children::with_capacity(items.len() + 1);
        if !constant.is_zero() {
            out.push(match (constants, constant_term) {
                (1, Some(c)) => c.clone(),
                _ => Expr::num_q(&constant),
            });
        }
        let mut i = 0;
        while i < items.len() {
            let mut j = i + 1;
            while j < items.len() && rest_cmp(items[i].rest, items[j].rest) == Ordering::Equal {
                j += 1;
            }
            if j == i + 1 {
                out.push(items[i].term.clone());
            } else {
                let mut c = items[i].term.coeff_q();
                for item in &items[i + 1..j] {
                    c = c.add(&item.term.coeff_q());
                }
                if !c.is_zero() {
                    out.push(Expr::with_coeff_rest(&c, &items[i]));
                }
            }
            i = j;
        }
        match out.len() {
            0 => Expr::zero(),
            1 => out.pop().expect("one term"),
            // Terms stay in the order of their non-numeric parts, which negation does not
            // change: that makes `is_negative_form` exclusive between `e` and `-e`.
            _ => Expr::from_node(Node::Add(out)),
        }
    }

    /// `c * rest` for a collected term, reusing the term's own nodes where they fit.
    fn with_coeff_rest(c: &Q, item: &Collected<'_>) -> Expr {
        let rest = item.rest;
        // The term without its coefficient, when it has none, is the rest itself.
        let whole = match item.term.node() {
            Node::Mul(fs) => fs.len() == rest.len(),
            _ => true,
        };
        if c.is_one() {
            return if rest.len() == 1 {
                rest[0].clone()
            } else if whole {
                item.term.clone()
            } else {
                Expr::from_node(Node::Mul(rest.iter().cloned().collect()))
            };
        }
        if let Node::Mul(fs) = item.term.node() {
            if !whole && c.equals(fs[0].as_num().expect("coefficient")) {
                return item.term.clone();
            }
        }
        if rest.len() == 1 {
            if let Node::Add(_) = rest[0].node() {
                return Expr::mul([Expr::num_q(c), rest[0].clone()]);
            }
        }
        let mut v = Children::with_capacity(rest.len() + 1);
        v.push(Expr::num_q(c));
        v.extend(rest.iter().cloned());
        Expr::from_node(Node::Mul(v))
    }

    /// `k * t` for a term `t` of a canonical sum and a nonzero number `k`: `t`'s coefficient
    /// times `k`, in front of `t`'s other factors, which stay canonical as they are.
    fn scaled_term(t: &Expr, k: &Q) -> Expr {
        let (coeff, rest): (Q, &[Expr]) = match t.node() {
            Node::Num(_) => return Expr::num_q(&t.q().mul(k)),
            Node::Mul(fs) => match fs[0].node() {
                Node::Num(_) => (fs[0].q(), &fs[1..]),
                _ => (Q::one(), fs),
            },
            _ => (Q::one(), std::slice::from_ref(t)),
        };
        let coeff = coeff.mul(k);
        Expr::with_coeff_rest(&coeff, &Collected { rest, term: t })
    }

    /// The product of some of the factors of one canonical product, in their order: `Expr::mul`
    /// of them, built directly, since what remains of a canonical product is canonical (except
    /// a number times a sum, which is distributed).
    pub fn mul_of_factors<'a>(factors: impl IntoIterator<Item = &'a Expr>) -> Expr {
        let factors: Children = factors.into_iter().cloned().collect();
        match factors.as_slice() {
            [] => return Expr::one(),
            [one] => return one.clone(),
            [n, s] if n.as_num().is_some() && matches!(s.node(), Node::Add(_)) => {
                return Expr::mul_slice(&factors)
            }
            _ => {}
        }
        #[cfg(debug_assertions)]
        let general = Expr::mul_slice(&factors);
        let e = Expr::from_node(Node::Mul(factors));
        #[cfg(debug_assertions)]
        debug_assert_eq!(e, general, "factors of a canonical product");
        e
    }

    /// The canonical product of `factors`.
    pub fn mul(factors: impl IntoIterator<Item = Expr>) -> Expr {
        let factors: SmallVec<[Expr; 8]> = factors.into_iter().collect();
        Expr::mul_slice(&factors)
    }

    /// The canonical product of the factors of a slice.
    fn mul_slice(factors: &[Expr]) -> Expr {
        // Zero times a division by zero is not zero: keep the undefined factors visible.
        if factors.iter().any(Expr::is_undefined) && factors.iter().any(Expr::is_zero) {
            let undefined: Vec<Expr> = factors
                .iter()
                .filter(|f| f.is_undefined())
                .cloned()
                .collect();
            return Expr::mul_depth(undefined, 0);
        }
        match Expr::mul_fast(factors) {
            Some(e) => {
                #[cfg(debug_assertions)]
                {
                    let slow = Expr::mul_depth(factors.iter().cloned(), 0);
                    debug_assert_eq!(e, slow, "fast product of {factors:?}");
                }
                e
            }
            None => Expr::mul_depth(factors.iter().cloned(), 0),
        }
    }

    /// The product when at most one factor is a power of a number and repeated bases are of
    /// the kinds `merge_powers` merges: then every factor is (or merges into) its own
    /// canonical power, and the product is the coefficient times the sorted factors. `None`
    /// when the general path is needed.
    fn mul_fast(factors: &[Expr]) -> Option<Expr> {
        // Repeated bases merged (declared first: `out` may borrow from it).
        let merged: SmallVec<[Expr; 12]>;
        let mut coeff = Q::one();
        // The only numeric factor different from one, reused when it is the coefficient.
        let mut coeff_factor: Option<&Expr> = None;
        let mut numbers = 0usize;
        let mut out: SmallVec<[&Expr; 12]> = SmallVec::new();
        // The only factor other than the number one, returned as it is.
        let mut sole: Option<&Expr> = None;
        let mut others = 0usize;
        for f in factors {
            if f.is_one() {
                continue;
            }
            others += 1;
            sole = Some(f);
            let inner: &[Expr] = match f.node() {
                Node::Mul(fs) => fs,
                _ => std::slice::from_ref(f),
            };
            for g in inner {
                match g.node() {
                    Node::Num(_) => {
                        numbers += 1;
                        coeff_factor = Some(g);
                        // The first number is the coefficient so far (times 1).
                        coeff = if numbers == 1 {
                            g.q()
                        } else {
                            coeff.mul(&g.q())
                        };
                    }
                    _ => out.push(g),
                }
            }
        }
        if others == 0 {
            return Some(Expr::one());
        }
        if others == 1 {
            return sole.cloned();
        }
        if coeff.is_zero() {
            return Some(Expr::zero());
        }
        if out.len() > 12 {
            return None;
        }
        let mut radicals = 0;
        let mut repeated = false;
        for (i, f) in out.iter().enumerate() {
            let b = match f.node() {
                Node::Pow(b, _) => b,
                _ => *f,
            };
            if b.as_num().is_some() {
                radicals += 1;
                if radicals > 1 {
                    return None;
                }
            }
            for g in &out[i + 1..] {
                let c = match g.node() {
                    Node::Pow(c, _) => c,
                    _ => *g,
                };
                if b == c {
                    repeated = true;
                }
            }
        }
        let mut out: SmallVec<[&Expr; 12]> = if repeated {
            merged = Expr::merge_powers(&out)?;
            merged.iter().collect()
        } else {
            out
        };
        out.sort();
        if out.is_empty() {
            return Some(match (numbers, coeff_factor) {
                (1, Some(c)) => c.clone(),
                _ => Expr::num_q(&coeff),
            });
        }
        if out.len() == 1 && coeff.is_one() {
            return Some(out[0].clone());
        }
        if out.len() == 1 {
            if let Node::Add(ts) = out[0].node() {
                // A number times a sum is distributed, as on the general path.
                let terms: SmallVec<[Expr; 8]> =
                    ts.iter().map(|t| Expr::scaled_term(t, &coeff)).collect();
                return Some(Expr::add_slice(&terms));
            }
        }
        let mut v = Children::with_capacity(out.len() + 1);
        if !coeff.is_one() {
            v.push(match (numbers, coeff_factor) {
                (1, Some(c)) => c.clone(),
                _ => Expr::num_q(&coeff),
            });
        }
        v.extend(out.into_iter().cloned());
        Some(Expr::from_node(Node::Mul(v)))
    }

    /// Factors with the same base merged by adding their exponents, for the bases whose
    /// powers with a number exponent never fold into anything else (symbols, pi, sums, sine,
    /// cosine and tangent): what the general path does for them. `None` when a repeated base
    /// is of another kind (numbers, exponentials) or has a symbolic exponent.
    fn merge_powers(factors: &[&Expr]) -> Option<SmallVec<[Expr; 12]>> {
        fn split(f: &Expr) -> Option<(&Expr, Q)> {
            let (b, q) = match f.node() {
                Node::Pow(b, e) => (b, e.as_num().map(|_| e.q())?),
                _ => (f, Q::one()),
            };
            let mergeable = matches!(
                b.node(),
                Node::Sym(_)
                    | Node::Pi
                    | Node::Add(_)
                    | Node::Func(Func::Sin | Func::Cos | Func::Tan, _)
            );
            mergeable.then_some((b, q))
        }
        /// A base, its exponent sum if every factor so far has a mergeable base and a number
        /// exponent, and the factor itself while it is alone.
        type Group<'a> = (&'a Expr, Option<Q>, Option<&'a Expr>);
        let mut groups: SmallVec<[Group<'_>; 12]> = SmallVec::new();
        for f in factors {
            let base = match f.node() {
                Node::Pow(b, _) => b,
                _ => *f,
            };
            let exponent = split(f).map(|(_, q)| q);
            match groups.iter_mut().find(|(b, _, _)| *b == base) {
                Some(slot) => {
                    let sum = slot.1.as_ref()?.add(&exponent?);
                    slot.1 = Some(sum);
                    slot.2 = None;
                }
                None => groups.push((base, exponent, Some(*f))),
            }
        }
        let mut out = SmallVec::new();
        for (base, q, alone) in groups {
            match (alone, q) {
                (Some(f), _) => out.push(f.clone()),
                (None, Some(q)) if q.is_zero() => {}
                (None, Some(q)) => out.push(Expr::pow(base.clone(), Expr::num_q(&q))),
                (None, None) => return None,
            }
        }
        Some(out)
    }

    fn mul_depth(factors: impl IntoIterator<Item = Expr>, depth: u8) -> Expr {
        let mut coeff = Q::one();
        let mut bases: BTreeMap<Expr, Vec<Expr>> = BTreeMap::new();
        let mut push = |f: &Expr, coeff: &mut Q| match f.node() {
            Node::Num(_) => *coeff = coeff.mul(&f.q()),
            _ => {
                let (b, e) = f.split_pow();
                bases.entry(b).or_default().push(e);
            }
        };
        for f in factors {
            match f.node() {
                Node::Mul(fs) => fs.iter().for_each(|g| push(g, &mut coeff)),
                _ => push(&f, &mut coeff),
            }
        }
        if coeff.is_zero() {
            return Expr::zero();
        }
        // Powers of positive integers with one exponent are merged: sqrt(2)*sqrt(3) = sqrt(6).
        let mut radicals: BTreeMap<Expr, BigInt> = BTreeMap::new();
        let mut out = Children::new();
        let mut renormalise = false;
        for (b, es) in bases {
            let e = if es.len() == 1 {
                es.into_iter().next().expect("one exponent")
            } else {
                Expr::add(es)
            };
            if let (Some(bq), Some(eq)) = (b.as_num(), e.as_num()) {
                if bq.is_integer() && bq.is_positive() && !eq.is_integer() {
                    let slot = radicals.entry(e.clone()).or_insert_with(BigInt::one);
                    if !slot.is_one() {
                        renormalise = true;
                    }
                    *slot *= bq.numer();
                    continue;
                }
            }
            let p = Expr::pow(b, e);
            match p.node() {
                Node::Num(_) => coeff = coeff.mul(&p.q()),
                Node::Mul(fs) => {
                    renormalise = true;
                    out.extend(fs.iter().cloned());
                }
                _ => out.push(p),
            }
        }
        // A radical's canonical form can change its exponent (4^(11/25) = 4194304^(1/25)), so
        // two radicals of different exponents here can end with the same one: merge again.
        let mut exponents: BTreeSet<Expr> = BTreeSet::new();
        for (e, b) in radicals {
            let p = Expr::pow(Expr::num(Rational::from_integer(b)), e);
            match p.node() {
                Node::Num(_) => coeff = coeff.mul(&p.q()),
                Node::Mul(fs) => {
                    renormalise = true;
                    out.extend(fs.iter().cloned());
                }
                Node::Pow(b, e) if b.as_num().is_some() && e.as_num().is_some() => {
                    if !exponents.insert(e.clone()) {
                        renormalise = true;
                    }
                    out.push(p.clone());
                }
                _ => out.push(p),
            }
        }
        // A power can fold into another base (exp(-9)^2 = exp(-18)), which may be one of the
        // other factors: collect again.
        if !renormalise && out.len() > 1 {
            let mut seen: BTreeSet<Expr> = BTreeSet::new();
            renormalise = !out.iter().all(|f| seen.insert(f.split_pow().0));
        }
        if renormalise && depth < 4 {
            out.push(Expr::num_q(&coeff));
            return Expr::mul_depth(out, depth + 1);
        }
        if coeff.is_zero() {
            return Expr::zero();
        }
        out.sort();
        if out.is_empty() {
            return Expr::num_q(&coeff);
        }
        if out.len() == 1 && coeff.is_one() {
            return out.pop().expect("one factor");
        }
        if out.len() == 1 {
            if let Node::Add(ts) = out[0].node() {
                // A number times a sum is distributed, so that -(a - b) is b - a.
                let terms: SmallVec<[Expr; 8]> =
                    ts.iter().map(|t| Expr::scaled_term(t, &coeff)).collect();
                return Expr::add_slice(&terms);
            }
        }
        if !coeff.is_one() {
            out.insert(0, Expr::num_q(&coeff));
        }
        Expr::from_node(Node::Mul(out))
    }

    /// The canonical power `base ^ exp`.
    pub fn pow(base: Expr, exp: Expr) -> Expr {
        if exp.is_zero() {
            return Expr::one();
        }
        if exp.is_one() || base.is_one() {
            return if exp.is_one() { base } else { Expr::one() };
        }
        if let (Some(b), Some(e)) = (base.as_num(), exp.as_num()) {
            return number::numeric_pow(b, e);
        }
        // What is known of a numeric exponent (borrowed, not cloned: `exp` moves below).
        let exp_is_num = exp.as_num().is_some();
        let exp_is_int = exp.as_num().is_some_and(|q| q.is_integer());
        match base.node() {
            Node::Num(b) if b.is_zero() && exp.as_num().is_some_and(|e| e.is_positive()) => {
                return Expr::zero()
            }
            Node::Pow(b, e) => {
                let inner_unit = e.as_num().is_some_and(|q| q.numer().magnitude().is_one());
                if exp_is_int || inner_unit {
                    return Expr::pow(b.clone(), Expr::mul([e.clone(), exp]));
                }
            }
            Node::Mul(fs) => {
                if let Some(q) = exp.as_num() {
                    if exp_is_int {
                        return Expr::mul(
                            fs.iter()
                                .map(|f| Expr::pow(f.clone(), exp.clone()))
                                .collect::<Vec<_>>(),
                        );
                    }
                    // A rational power: take out the size of the numeric coefficient.
                    let (c, rest) = base.split_coeff();
                    if !c.is_one() {
                        let (mag, inner) = if c.is_negative() {
                            (-c, Expr::neg(&rest))
                        } else {
                            (c, rest)
                        };
                        if !mag.is_one() {
                            // `inner` has coefficient ±1, so this recursion takes another path.
                            return Expr::mul([
                                number::numeric_pow(&mag, q),
                                Expr::pow(inner, exp),
                            ]);
                        }
                    }
                }
            }
            Node::Func(Func::Exp, u) if exp_is_num => {
                return Expr::func(Func::Exp, Expr::mul([u.clone(), exp]));
            }
            _ => {}
        }
        Expr::from_node(Node::Pow(base, exp))
    }

    /// The canonical function application `f(arg)`.
    pub fn func(f: Func, arg: Expr) -> Expr {
        match f {
            Func::Sin | Func::Tan => {
                if arg.is_zero() {
                    return Expr::zero();
                }
                if arg.is_negative_form() {
                    return Expr::neg(&Expr::func(f, Expr::neg(&arg)));
                }
                if let Some(k) = half_pi_multiple(&arg) {
                    // arg = k*pi/2 for an integer k.
                    let r = (k % 4 + 4) % 4;
                    if f == Func::Sin {
                        return Expr::int([0, 1, 0, -1][r as usize]);
                    }
                    if r % 2 == 0 {
                        return Expr::zero();
                    }
                }
            }
            Func::Cos => {
                if arg.is_zero() {
                    return Expr::one();
                }
                if arg.is_negative_form() {
                    return Expr::func(f, Expr::neg(&arg));
                }
                if let Some(k) = half_pi_multiple(&arg) {
                    let r = (k % 4 + 4) % 4;
                    return Expr::int([1, 0, -1, 0][r as usize]);
                }
            }
            Func::Exp => {
                if arg.is_zero() {
                    return Expr::one();
                }
            }
        }
        Expr::from_node(Node::Func(f, arg))
    }

    /// `sin(arg)`.
    pub fn sin(arg: Expr) -> Expr {
        Expr::func(Func::Sin, arg)
    }

    /// `cos(arg)`.
    pub fn cos(arg: Expr) -> Expr {
        Expr::func(Func::Cos, arg)
    }

    /// `sqrt(arg)`, the power 1/2.
    pub fn sqrt(arg: Expr) -> Expr {
        Expr::pow(arg, Expr::ratio(1, 2))
    }

    /// `-e`.
    pub fn neg(e: &Expr) -> Expr {
        let general = || Expr::mul([Expr::int(-1), e.clone()]);
        let minus_one = Q::Small(-1, 1);
        let fast = match e.node() {
            // Negating a term keeps its non-numeric part, so the terms of a sum stay distinct
            // and in their order (the constant first): the sum is built as it stands.
            Node::Add(ts) => Expr::from_node(Node::Add(
                ts.iter()
                    .map(|t| Expr::scaled_term(t, &minus_one))
                    .collect(),
            )),
            Node::Num(_) | Node::Pi | Node::Sym(_) | Node::Mul(_) | Node::Func(..) => {
                Expr::scaled_term(e, &minus_one)
            }
            Node::Pow(..) => return general(),
        };
        debug_assert_eq!(fast, general(), "-({e:?})");
        fast
    }

    /// `a - b`.
    pub fn sub(a: &Expr, b: &Expr) -> Expr {
        // `a` and the negated terms of a sum `b` in one canonical sum, rather than the
        // canonical sum `-b` first and then another with `a`: the terms of `b` are distinct,
        // and so are their negatives, so `-b` would merge none of them.
        if let Node::Add(ts) = b.node() {
            let minus_one = Q::Small(-1, 1);
            let mut terms: SmallVec<[Expr; 8]> = SmallVec::with_capacity(ts.len() + 1);
            terms.push(a.clone());
            terms.extend(ts.iter().map(|t| Expr::scaled_term(t, &minus_one)));
            let fused = Expr::add_slice(&terms);
            debug_assert_eq!(fused, Expr::add([a.clone(), Expr::neg(b)]), "{a:?} - {b:?}");
            return fused;
        }
        Expr::add([a.clone(), Expr::neg(b)])
    }

    /// `a / b`.
    pub fn div(a: &Expr, b: &Expr) -> Expr {
        Expr::mul([a.clone(), Expr::pow(b.clone(), Expr::int(-1))])
    }

    /// `e ^ n` for an integer `n`.
    pub fn powi(e: &Expr, n: i64) -> Expr {
        Expr::pow(e.clone(), Expr::int(n))
    }

    /// Rebuilds the value with `f` applied to every child, through the smart constructors.
    ///
    /// When `f` returns every child unchanged, the value itself is returned (rebuilding a
    /// canonical value from its own children gives it back).
    pub fn map_children(&self, f: &mut dyn FnMut(&Expr) -> Expr) -> Expr {
        let same = |old: &[Expr], new: &[Expr]| {
            old.iter().zip(new).all(|(a, b)| Shared::ptr_eq(&a.0, &b.0))
        };
        let rebuilt = match self.node() {
            Node::Num(_) | Node::Pi | Node::Sym(_) => return self.clone(),
            Node::Add(ts) => {
                let new: SmallVec<[Expr; 8]> = ts.iter().map(&mut *f).collect();
                if same(ts, &new) {
                    None
                } else {
                    Some(Expr::add_slice(&new))
                }
            }
            Node::Mul(fs) => {
                let new: SmallVec<[Expr; 8]> = fs.iter().map(&mut *f).collect();
                if same(fs, &new) {
                    None
                } else {
                    Some(Expr::mul_slice(&new))
                }
            }
            Node::Pow(b, e) => {
                let (nb, ne) = (f(b), f(e));
                if Shared::ptr_eq(&nb.0, &b.0) && Shared::ptr_eq(&ne.0, &e.0) {
                    None
                } else {
                    Some(Expr::pow(nb, ne))
                }
            }
            Node::Func(g, u) => {
                let nu = f(u);
                if Shared::ptr_eq(&nu.0, &u.0) {
                    None
                } else {
                    Some(Expr::func(*g, nu))
                }
            }
        };
        match rebuilt {
            Some(e) => e,
            None => {
                debug_assert_eq!(self, &self.rebuild(), "rebuilding a canonical value");
                self.clone()
            }
        }
    }

    /// The value rebuilt from its own children through the smart constructors.
    fn rebuild(&self) -> Expr {
        match self.node() {
            Node::Num(_) | Node::Pi | Node::Sym(_) => self.clone(),
            Node::Add(ts) => Expr::add_slice(ts),
            Node::Mul(fs) => Expr::mul_depth(fs.iter().cloned(), 0),
            Node::Pow(b, e) => Expr::pow(b.clone(), e.clone()),
            Node::Func(g, u) => Expr::func(*g, u.clone()),
        }
    }

    /// True if no symbol of `mask` (bits as in the symbol set of a node) can occur.
    pub(crate) fn misses_symbols(&self, mask: u64) -> bool {
        self.0.symbols & mask == 0
    }

    /// The bit of a symbol in the symbol sets of nodes.
    pub(crate) fn symbol_bit(s: &Symbol) -> u64 {
        1u64 << (s.structural_hash() % 64)
    }
}

/// If `e` is `k*pi/2` for an integer `k` (within a safe range), returns `k`.
fn half_pi_multiple(e: &Expr) -> Option<i64> {
    use num_traits::ToPrimitive;
    let c = match e.node() {
        Node::Pi => return Some(2),
        Node::Mul(fs) if fs.len() == 2 && *fs[1].node() == Node::Pi => fs[0].as_num()?,
        _ => return None,
    };
    let twice = c * Rational::from_integer(BigInt::from(2));
    if !twice.is_integer() {
        return None;
    }
    twice.to_integer().to_i64()
}

macro_rules! impl_binop {
    ($trait:ident, $method:ident, $build:expr) => {
        impl std::ops::$trait<Expr> for Expr {
            type Output = Expr;
            fn $method(self, rhs: Expr) -> Expr {
                $build(&self, &rhs)
            }
        }
        impl std::ops::$trait<&Expr> for &Expr {
            type Output = Expr;
            fn $method(self, rhs: &Expr) -> Expr {
                $build(self, rhs)
            }
        }
        impl std::ops::$trait<&Expr> for Expr {
            type Output = Expr;
            fn $method(self, rhs: &Expr) -> Expr {
                $build(&self, rhs)
            }
        }
        impl std::ops::$trait<Expr> for &Expr {
            type Output = Expr;
            fn $method(self, rhs: Expr) -> Expr {
                $build(self, &rhs)
            }
        }
    };
}

impl_binop!(Add, add, |a: &Expr, b: &Expr| Expr::add([
    a.clone(),
    b.clone()
]));
impl_binop!(Sub, sub, Expr::sub);
impl_binop!(Mul, mul, |a: &Expr, b: &Expr| Expr::mul([
    a.clone(),
    b.clone()
]));
impl_binop!(Div, div, Expr::div);

impl std::ops::Neg for Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        Expr::neg(&self)
    }
}

impl std::ops::Neg for &Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        Expr::neg(self)
    }
}

#[cfg(test)]
mod tests;

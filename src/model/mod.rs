//! The derivation file (Contract 1 of DESIGN.md), read with serde + toml and validated into a
//! [`Model`]: parameters resolved to exact values, expressions parsed, units checked.
//!
//! **Invariant:** a `Model` is fully checked: every expression parses, names only known
//! symbols, and has the right dimension. Later stages never see source text, only `Expr`s and
//! the source spans kept for error messages.

mod error;
mod load;
mod quick_toml;
mod raw;

pub use error::ModelError;
pub use load::{load, DEFAULT_DURATION};

use crate::expr::{Expr, Symbol};
use crate::parse::Span;
use crate::units::Dimension;
use serde::Serialize;

/// Whether the coordinate is a displacement or an angle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Motion {
    /// A displacement; the balance is a force balance (Newton).
    Translation,
    /// An angle; the balance is a moment balance about a pivot (Euler).
    Rotation,
}

/// Which approximation the file asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Approximation {
    /// The equation of motion must be linear as written.
    None,
    /// Linearise jointly in the coordinate and its derivatives about 0.
    SmallAngle,
}

/// The generalised coordinate.
#[derive(Clone, Debug, Serialize)]
pub struct Coordinate {
    /// Its symbol, e.g. `x` or `theta`.
    pub symbol: String,
    /// Its unit as written, e.g. `m` or `rad`.
    pub unit: String,
    /// Its dimension.
    pub dimension: Dimension,
    /// Translation or rotation.
    pub motion: Motion,
}

impl Coordinate {
    /// The coordinate with `primes` time derivatives, as a symbol.
    pub fn symbol_with(&self, primes: u8) -> Symbol {
        Symbol::with_primes(&self.symbol, primes)
    }
}

/// One parameter of the system.
#[derive(Clone, Debug, Serialize)]
pub struct Parameter {
    /// Its name, e.g. `k`.
    pub name: String,
    /// Its value as written in the file (before the parameters above it are substituted),
    /// if any.
    pub written: Option<Expr>,
    /// Its exact value (numbers and π only: earlier parameters substituted), if it has one.
    pub value: Option<Expr>,
    /// Its unit as written.
    pub unit: String,
    /// Its dimension.
    pub dimension: Dimension,
    /// The description, e.g. "spring stiffness".
    pub about: String,
}

/// A labelled expression from the file (a balance term or a generalised force).
#[derive(Clone, Debug, Serialize)]
pub struct Term {
    /// The label, e.g. "spring".
    pub label: String,
    /// The expression, in parameters, the coordinate and its derivatives, and `t`.
    pub expr: Expr,
    /// Where the expression's text is in the file.
    #[serde(skip)]
    pub span: Span,
}

/// A known motion of another point, a function of `t` (`[prescribed]`), such as the
/// displacement of a moving base. It and its primes may appear in the system's expressions;
/// the derivation substitutes them.
#[derive(Clone, Debug, Serialize)]
pub struct Prescribed {
    /// Its name, e.g. `y`.
    pub name: String,
    /// The motion, in `t`, numbers, `pi` and parameters.
    pub expr: Expr,
    /// Its unit as written.
    pub unit: String,
    /// Its dimension.
    pub dimension: Dimension,
    /// The description, e.g. "displacement of the base".
    pub about: String,
}

/// How the equation of motion is to be found.
#[derive(Clone, Debug, Serialize)]
#[serde(rename_all = "kebab-case", tag = "form")]
pub enum System {
    /// Sum of terms = inertia × second derivative (Newton or Euler).
    Balance {
        /// Mass, or moment of inertia about the pivot.
        inertia: Term,
        /// The forces or moments.
        terms: Vec<Term>,
    },
    /// Lagrange's equation from energies and generalised forces.
    Energy {
        /// Kinetic energy T.
        kinetic: Term,
        /// Potential energy V.
        potential: Term,
        /// Rayleigh's dissipation function D, if given.
        dissipation: Option<Term>,
        /// Generalised forces Q.
        forces: Vec<Term>,
    },
}

impl System {
    /// Every expression the file writes for the system, in file order: the inertia and the
    /// terms of a balance, or the energies and the generalised forces.
    pub fn terms(&self) -> Vec<&Term> {
        match self {
            System::Balance { inertia, terms } => std::iter::once(inertia).chain(terms).collect(),
            System::Energy {
                kinetic,
                potential,
                dissipation,
                forces,
            } => [kinetic, potential]
                .into_iter()
                .chain(dissipation)
                .chain(forces)
                .collect(),
        }
    }

    /// [`System::terms`], to change them in place.
    pub fn terms_mut(&mut self) -> Vec<&mut Term> {
        match self {
            System::Balance { inertia, terms } => std::iter::once(inertia).chain(terms).collect(),
            System::Energy {
                kinetic,
                potential,
                dissipation,
                forces,
            } => [kinetic, potential]
                .into_iter()
                .chain(dissipation)
                .chain(forces)
                .collect(),
        }
    }
}

/// A validated derivation file.
#[derive(Clone, Debug, Serialize)]
pub struct Model {
    /// The file name the model came from (for messages and generated comments).
    pub file: String,
    /// `[a-z][a-z0-9_]*`: names the output folder.
    pub name: String,
    /// A human title.
    pub title: String,
    /// Seconds plotted and verified.
    pub duration: f64,
    /// The approximation asked for.
    pub approximation: Approximation,
    /// The coordinate.
    pub coordinate: Coordinate,
    /// The parameters, in file order.
    pub parameters: Vec<Parameter>,
    /// `q(0)`.
    pub initial_position: Term,
    /// `q'(0)`.
    pub initial_velocity: Term,
    /// The prescribed motions, in file order.
    pub prescribed: Vec<Prescribed>,
    /// The plain multiples of `t` in arguments of `sin`, `cos`, `tan` and `exp` (`3*t`), each
    /// read as a rate in rad/s (1/s) times the time; each once, by expression in file order.
    pub rates: Vec<Expr>,
    /// The balance or the energies.
    pub system: System,
}

impl Model {
    /// The exact values of the parameters that have one (earlier parameters substituted).
    pub fn values(&self) -> std::collections::BTreeMap<Symbol, Expr> {
        self.parameters
            .iter()
            .filter_map(|p| p.value.clone().map(|v| (Symbol::new(&p.name), v)))
            .collect()
    }

    /// The names of parameters without a value.
    pub fn missing_values(&self) -> Vec<&str> {
        self.parameters
            .iter()
            .filter(|p| p.value.is_none())
            .map(|p| p.name.as_str())
            .collect()
    }
}

//! The derivation file (Contract 1 of DESIGN.md), read with serde + toml and validated into a
//! [`Model`]: parameters resolved to exact values, expressions parsed, units checked.
//!
//! **Invariant:** a `Model` is fully checked: every expression parses, names only known
//! symbols, and has the right dimension. Later stages never see source text, only `Expr`s and
//! the source spans kept for error messages.

mod error;
mod load;
mod raw;

pub use error::ModelError;
pub use load::{load, DEFAULT_DURATION};

use crate::expr::{Expr, Rational, Symbol};
use crate::parse::Span;
use crate::units::Dimension;

/// Whether the coordinate is a displacement or an angle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    /// A displacement; the balance is a force balance (Newton).
    Translation,
    /// An angle; the balance is a moment balance about a pivot (Euler).
    Rotation,
}

/// Which approximation the file asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Approximation {
    /// The equation of motion must be linear as written.
    None,
    /// Linearise jointly in the coordinate and its derivatives about 0.
    SmallAngle,
}

/// What kind of system a file describes, for its pictures (the page's animation and the
/// worked example's sketch): the optional top-level key `sketch`, or what
/// `derive::sketch` infers.
/// Its name in the file is [`SystemKind::name`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SystemKind {
    /// `"horizontal"`: a mass on a spring, sliding horizontally.
    HorizontalSpringMass,
    /// `"vertical"`: a mass hanging from a spring, its weight shifting the equilibrium.
    VerticalSpringMass,
    /// `"pendulum"`: a mass on a rod swinging about a pivot under gravity.
    Pendulum,
    /// `"torsional"`: a disk on an elastic shaft.
    TorsionalDisk,
    /// `"base"`: a mass on a spring (and damper) whose base moves.
    BaseExcited,
    /// `"unbalance"`: a machine on its mounts with a rotating eccentric mass.
    RotatingUnbalance,
}

impl SystemKind {
    /// Every kind with its name in the file, in the order of the documentation.
    pub const NAMES: [(&'static str, SystemKind); 6] = [
        ("horizontal", SystemKind::HorizontalSpringMass),
        ("vertical", SystemKind::VerticalSpringMass),
        ("pendulum", SystemKind::Pendulum),
        ("torsional", SystemKind::TorsionalDisk),
        ("base", SystemKind::BaseExcited),
        ("unbalance", SystemKind::RotatingUnbalance),
    ];

    /// The kind's name in the file (`"vertical"`).
    pub fn name(self) -> &'static str {
        Self::NAMES
            .iter()
            .find(|(_, k)| *k == self)
            .map_or("horizontal", |(n, _)| n)
    }

    /// The kind that a file's name stands for.
    pub fn from_name(name: &str) -> Option<SystemKind> {
        Self::NAMES
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, k)| *k)
    }
}

/// The generalised coordinate.
#[derive(Clone, Debug)]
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
#[derive(Clone, Debug)]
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
    /// The value as given and the factor to SI, when the unit is not SI (`200` in `GPa`);
    /// `value` is then the SI value. Absent (and not in the JSON) for an SI unit.
    pub given: Option<Given>,
    /// How the value varies between the problem variants of `harmonic variants`, if it does
    /// (not part of the derivation, so not in its JSON).
    pub vary: Option<Vary>,
}

impl Parameter {
    /// The SI unit of [`Parameter::value`]: the unit as written when it is SI, otherwise the
    /// SI unit it converts to (`N/m` for `kN/mm`).
    pub fn si_unit(&self) -> &str {
        self.given.as_ref().map_or(&self.unit, |g| &g.si_unit)
    }
}

/// A value given in a unit that is not SI (`200 GPa`, `5 deg`), kept for display beside the
/// SI value that everything downstream uses.
#[derive(Clone, Debug)]
pub struct Given {
    /// The value in the given unit, exact (numbers and pi only).
    pub value: Expr,
    /// The unit as written, e.g. `GPa`.
    pub unit: String,
    /// The exact factor to SI: the SI value is `value * scale`.
    pub scale: Expr,
    /// The SI unit the value converts to, e.g. `Pa`.
    pub si_unit: String,
}

impl Given {
    /// The given value and unit for `unit` (a value in it is `value`, an exact number in SI),
    /// or `None` for an SI unit. A value written as a number is `given * scale`; one written
    /// with parameters is a quantity already (its parameters are SI values), so its given value
    /// is `value / scale`.
    pub fn of(si_value: &Expr, unit: &str, parsed: &crate::units::Unit) -> Option<Given> {
        (!parsed.is_si()).then(|| Given {
            value: Expr::div(si_value, &parsed.scale),
            unit: unit.trim().to_string(),
            scale: parsed.scale.clone(),
            si_unit: parsed.si.clone(),
        })
    }
}

/// A parameter's `vary`: the values it takes in the problem variants of `harmonic variants`.
#[derive(Clone, Debug)]
pub struct Vary {
    /// Where `vary` is in the file.
    pub span: Span,
    /// The values.
    pub values: VaryValues,
}

/// The values of a [`Vary`].
#[derive(Clone, Debug)]
pub enum VaryValues {
    /// `vary = ["800", "1000"]`: each an expression of numbers, `pi` and the parameters above
    /// it (which take the variant's values), with its span; distinct as written.
    List(Vec<(Expr, Span)>),
    /// `vary = { min, max, step }`: `min`, `min + step`, ... up to `max`, exact rationals
    /// with `min <= max` and `step > 0`.
    Range {
        /// The first value.
        min: Rational,
        /// No value is above it.
        max: Rational,
        /// The spacing.
        step: Rational,
    },
}

impl Vary {
    /// How many values there are (saturating at `u64::MAX`).
    pub fn count(&self) -> u64 {
        match &self.values {
            VaryValues::List(v) => v.len() as u64,
            VaryValues::Range { min, max, step } => {
                let steps = ((max - min) / step).floor().to_integer();
                u64::try_from(steps).map_or(u64::MAX, |n| n.saturating_add(1))
            }
        }
    }

    /// Value number `i` (from 0) of a range, or `None` for a list or past the end.
    pub fn range_value(&self, i: u64) -> Option<Rational> {
        match &self.values {
            VaryValues::Range { min, step, .. } if i < self.count() => {
                Some(min + step * Rational::from_integer(i.into()))
            }
            _ => None,
        }
    }
}

/// What the problem variants ask (`[exercise]`), and how they are kept sensible.
#[derive(Clone, Debug)]
pub struct Exercise {
    /// The quantities asked, in file order; `None` when the table gives no `ask` (the
    /// defaults then apply).
    pub ask: Option<Vec<Ask>>,
    /// The relative tolerance of the quiz answers (`"1%"` is 1/100).
    pub tolerance: Rational,
    /// Every drive's `|omega/omega_n - 1|` is at least this (0 allows resonance).
    pub min_distance_from_resonance: Rational,
    /// Where the table is.
    pub span: Span,
}

/// The relative tolerance of the quiz answers when `[exercise]` gives none: 1 %.
pub const DEFAULT_TOLERANCE_PERCENT: i64 = 1;
/// The smallest distance from resonance when `[exercise]` gives none: 10 %.
pub const DEFAULT_MIN_DISTANCE_PERCENT: i64 = 10;

/// One asked quantity, with where it is written.
#[derive(Clone, Debug, PartialEq)]
pub struct Ask {
    /// The quantity.
    pub quantity: Quantity,
    /// Where the name is in the file.
    pub span: Span,
}

/// A quantity a problem variant can ask for.
#[derive(Clone, Debug, PartialEq)]
pub enum Quantity {
    /// `natural_frequency`: omega_n, rad/s.
    NaturalFrequency,
    /// `damping_ratio`: zeta (a system with damping).
    DampingRatio,
    /// `damped_frequency`: omega_d = omega_n sqrt(1 - zeta^2), rad/s (underdamped).
    DampedFrequency,
    /// `amplitude`: the steady-state amplitude X at the one driving frequency.
    Amplitude,
    /// `phase`: the lag phi of `X cos(omega t - phi)`, rad, in [0, 2 pi).
    Phase,
    /// `position_at(T)`: q(T).
    PositionAt {
        /// T, seconds.
        t: Rational,
        /// T as written.
        text: String,
    },
    /// `velocity_at(T)`: q'(T).
    VelocityAt {
        /// T, seconds.
        t: Rational,
        /// T as written.
        text: String,
    },
    /// `peak`: the largest |q(t)| for t in [0, duration].
    Peak,
}

impl Quantity {
    /// The names `ask` accepts (`T` a time in seconds).
    pub const NAMES: [&'static str; 8] = [
        "natural_frequency",
        "damping_ratio",
        "damped_frequency",
        "amplitude",
        "phase",
        "position_at(T)",
        "velocity_at(T)",
        "peak",
    ];

    /// The name, as `ask` writes it (`position_at(0.5)`): the key of the answer.
    pub fn name(&self) -> String {
        match self {
            Quantity::NaturalFrequency => "natural_frequency".into(),
            Quantity::DampingRatio => "damping_ratio".into(),
            Quantity::DampedFrequency => "damped_frequency".into(),
            Quantity::Amplitude => "amplitude".into(),
            Quantity::Phase => "phase".into(),
            Quantity::PositionAt { text, .. } => format!("position_at({text})"),
            Quantity::VelocityAt { text, .. } => format!("velocity_at({text})"),
            Quantity::Peak => "peak".into(),
        }
    }
}

/// A labelled expression from the file (a balance term or a generalised force).
#[derive(Clone, Debug)]
pub struct Term {
    /// The label, e.g. "spring".
    pub label: String,
    /// The expression, in parameters, the coordinate and its derivatives, and `t`.
    pub expr: Expr,
    /// Where the expression's text is in the file.
    pub span: Span,
}

/// A known motion of another point, a function of `t` (`[prescribed]`), such as the
/// displacement of a moving base. It and its primes may appear in the system's expressions;
/// the derivation substitutes them.
#[derive(Clone, Debug)]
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
#[derive(Clone, Debug)]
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

impl Model {
    /// The reading order for printing this model's expressions (see
    /// [`crate::print::ReadingOrder`]).
    pub fn reading_order(&self) -> crate::print::ReadingOrder {
        crate::print::ReadingOrder {
            coordinate: Some(self.coordinate.symbol.clone()),
            names: self.written_order.clone(),
        }
    }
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
#[derive(Clone, Debug)]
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
    /// The top-level `sketch` key: the kind of system to draw, where inference cannot tell
    /// (left out of the JSON when absent).
    pub sketch: Option<SystemKind>,
    /// The coordinate.
    pub coordinate: Coordinate,
    /// The parameters, in file order.
    pub parameters: Vec<Parameter>,
    /// `q(0)`.
    pub initial_position: Term,
    /// `q'(0)`.
    pub initial_velocity: Term,
    /// `q(0)` as given, when `[initial]` gives it in a unit that is not SI
    /// (`{ value = "5", unit = "deg" }`); `initial_position` is the SI value.
    pub initial_position_given: Option<Given>,
    /// `q'(0)` as given, when in a unit that is not SI.
    pub initial_velocity_given: Option<Given>,
    /// The prescribed motions, in file order.
    pub prescribed: Vec<Prescribed>,
    /// The plain multiples of `t` in arguments of `sin`, `cos`, `tan` and `exp` (`3*t`), each
    /// read as a rate in rad/s (1/s) times the time; each once, by expression in file order.
    pub rates: Vec<Expr>,
    /// The balance or the energies.
    pub system: System,
    /// `[exercise]`, for `harmonic variants` (not part of the derivation, so not in its JSON).
    pub exercise: Option<Exercise>,
    /// `[drive]`: a standard periodic waveform acting as one more term of the balance (or
    /// generalised force), expanded by `derive` into its Fourier series (left out of the JSON
    /// when absent).
    pub drive: Option<PeriodicDrive>,
    /// The parameters in the order the file first writes them in the system's expressions
    /// (the terms of a balance before its inertia), then the rest in declaration order: the
    /// reading order of the names in printed products (`m g l sin θ` where the file writes
    /// `-m*g*l*sin(theta)`).
    pub written_order: Vec<String>,
}

/// A standard periodic waveform driving the system (`[drive]`): a force for a translation, a
/// moment for a rotation, a generalised force with `[energy]`.
#[derive(Clone, Debug)]
pub struct PeriodicDrive {
    /// The waveform.
    pub waveform: crate::fourier::Waveform,
    /// The peak value `A`, in parameters (checked to have the balance terms' unit).
    pub amplitude: Expr,
    /// The period `T`, in parameters, in s (positive with the file's numbers).
    pub period: Expr,
    /// The number of nonzero terms of the series kept, `1..=MAX_HARMONICS`.
    pub harmonics: u32,
    /// The label of the term it brings to the balance.
    pub label: String,
    /// Where `[drive]` is in the file.
    pub span: Span,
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

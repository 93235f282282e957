//! The documented format of `derivation.json` (and of `harmonic derive FILE --json`): a
//! [`Record`] of plain data, built from a [`Derivation`] and serialised with serde.
//!
//! The record types are the format: the internal types of the engine may change without
//! changing the output, and a change here is a change of the format, versioned by
//! [`SCHEMA_VERSION`]. A change that removes or renames a field, or changes its type, bumps
//! the version; adding an optional field does not.
//!
//! Conventions of every part:
//!
//! - **Expressions** are strings in the input language of the derivation files (the text form
//!   of `harmonic::print::text`, e.g. `"-c*x' - k*x + F0*cos(omega*t)"`), with products
//!   written in the file's reading order. Primes are time derivatives (`x''`), `t` is the time
//!   in seconds, and names are the file's parameters, its coordinate and the derivation's
//!   symbols (`omega_n`, `zeta`, `omega_d`, `A_1`, `A_2`, `f0`, ...).
//! - **Quantities with numbers** are in SI units: seconds, radians, rad/s, and the SI unit of
//!   the coordinate (`m` or `rad`); a value given in another unit is converted exactly.
//! - A field documented as **null** is always present and `null` when the value does not
//!   exist; a field documented as **absent** is left out of the object.
//! - A decimal (`f64`) that is not finite is written as `null`.
//!
//! Every record type rejects unknown fields when read back (`deny_unknown_fields`).

use crate::derive::Derivation;
use crate::expr::Expr;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The version of the format, the first key of every `derivation.json`.
pub const SCHEMA_VERSION: u32 = 1;

/// The JSON Schema (draft 2020-12) of [`Record`], generated from these types, with their
/// documentation as the descriptions: the text of `docs/derivation.schema.json`.
pub fn json_schema() -> String {
    let schema = schemars::schema_for!(Record);
    let mut s = serde_json::to_string_pretty(&schema).unwrap_or_default();
    s.push('\n');
    s
}

/// An expression as text in the input language.
fn text(e: &Expr) -> String {
    crate::print::text(e)
}

/// An optional expression as text.
fn text_opt(e: Option<&Expr>) -> Option<String> {
    e.map(text)
}

/// A decimal, `None` when it is not finite (serde_json writes such a value as `null`).
fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// An optional decimal, `None` when absent or not finite.
fn finite_opt(v: Option<f64>) -> Option<f64> {
    v.and_then(finite)
}

/// `derivation.json`: everything derived from one file.
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Record {
    /// The version of this format, [`SCHEMA_VERSION`].
    pub schema_version: u32,
    /// The checked derivation file.
    pub model: Model,
    /// The equation of motion, before and after approximation, and collected.
    pub eom: EquationOfMotion,
    /// The standard form `q'' + 2 zeta omega_n q' + omega_n^2 q = f(t)`.
    pub standard: StandardForm,
    /// The textbook's general solution, one case per resonance outcome (and damping regime).
    pub general: Vec<Case>,
    /// The solution with the file's numbers; null when a parameter has no value.
    pub numeric: Option<Case>,
    /// `[q(0), q'(0)]` with the file's numbers (SI units); null without numbers.
    pub initial: Option<(String, String)>,
    /// The product (beat) form of the response near resonance; null where it does not apply
    /// (the forcing is not one cosine near `omega_n`, damping, or a start away from rest).
    pub beats: Option<Beats>,
    /// The linearly growing envelope at exact resonance; null where it does not apply.
    pub growth: Option<Growth>,
    /// The damping ratio, regime and damped frequency; null when the equation has no `q'`
    /// term.
    pub damping: Option<Damping>,
    /// The steady state as amplitude and phase, one entry per forcing frequency (empty
    /// without damping or without numbers).
    pub steady: Vec<SteadyState>,
    /// The transmissibilities of a base-excited system or the normalised amplitude of an
    /// unbalance-driven one; absent for any other forcing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ratios: Option<FrequencyRatios>,
    /// A `[drive]` waveform's Fourier series and the response harmonic by harmonic; absent
    /// without a `[drive]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fourier: Option<Fourier>,
    /// Every step of the derivation, in the order it happened.
    pub steps: Vec<Step>,
}

impl From<&Derivation> for Record {
    /// The record of `d`. Expressions are printed with the reading order in force (the one
    /// [`crate::emit::json`] installs for `d`).
    fn from(d: &Derivation) -> Record {
        Record {
            schema_version: SCHEMA_VERSION,
            model: (&d.model).into(),
            eom: (&d.eom).into(),
            standard: (&d.standard).into(),
            general: d.general.iter().map(Case::from).collect(),
            numeric: d.numeric.as_ref().map(Case::from),
            initial: d.initial.as_ref().map(|(x, v)| (text(x), text(v))),
            beats: d.beats.as_ref().map(Beats::from),
            growth: d.growth.as_ref().map(Growth::from),
            damping: d.damping.as_ref().map(Damping::from),
            steady: d.steady.iter().map(SteadyState::from).collect(),
            ratios: d.ratios.as_ref().map(FrequencyRatios::from),
            fourier: d.fourier.as_ref().map(Fourier::from),
            steps: d.steps.steps().iter().map(Step::from).collect(),
        }
    }
}

/// A [`Derivation`] is serde-serialisable as its [`Record`], the documented format, with the
/// reading order of its file: `serde_json::to_string_pretty(&d)` is `derivation.json` without
/// its final newline.
impl Serialize for Derivation {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        super::in_reading_order(self, || Record::from(self).serialize(s))
    }
}

// ---------------------------------------------------------------------------------------
// The model

/// The checked derivation file.
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Model {
    /// The path of the file as given to `harmonic derive` (e.g. `derivations/beats.toml`).
    pub file: String,
    /// The file's `name`, `[a-z][a-z0-9_]*`: the name of the output folder.
    pub name: String,
    /// The file's `title`.
    pub title: String,
    /// The seconds plotted and verified (the file's `duration`, or the default).
    pub duration: f64,
    /// The approximation the file asks for.
    pub approximation: Approximation,
    /// The file's top-level `sketch` key; absent when the file does not give it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sketch: Option<SystemKind>,
    /// The generalised coordinate.
    pub coordinate: Coordinate,
    /// The parameters, in file order.
    pub parameters: Vec<Parameter>,
    /// `q(0)` (SI units), labelled `initial position`.
    pub initial_position: Term,
    /// `q'(0)` (SI units), labelled `initial velocity`.
    pub initial_velocity: Term,
    /// `q(0)` as given, when `[initial]` gives it in a unit that is not SI
    /// (`{ value = "5", unit = "deg" }`); absent otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_position_given: Option<Given>,
    /// `q'(0)` as given, when in a unit that is not SI; absent otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_velocity_given: Option<Given>,
    /// The prescribed motions (`[prescribed]`), in file order (empty without them).
    pub prescribed: Vec<Prescribed>,
    /// The plain multiples of `t` in arguments of `sin`, `cos`, `tan` and `exp` (`3*t`),
    /// each read as a rate in rad/s (1/s) times the time; expressions such as `3`, each once,
    /// by expression in file order.
    pub rates: Vec<String>,
    /// The balance or the energies.
    pub system: System,
    /// The file's `[drive]`; absent without one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drive: Option<PeriodicDrive>,
}

impl From<&crate::model::Model> for Model {
    fn from(m: &crate::model::Model) -> Model {
        Model {
            file: m.file.clone(),
            name: m.name.clone(),
            title: m.title.clone(),
            duration: m.duration,
            approximation: m.approximation.into(),
            sketch: m.sketch.map(SystemKind::from),
            coordinate: (&m.coordinate).into(),
            parameters: m.parameters.iter().map(Parameter::from).collect(),
            initial_position: (&m.initial_position).into(),
            initial_velocity: (&m.initial_velocity).into(),
            initial_position_given: m.initial_position_given.as_ref().map(Given::from),
            initial_velocity_given: m.initial_velocity_given.as_ref().map(Given::from),
            prescribed: m.prescribed.iter().map(Prescribed::from).collect(),
            rates: m.rates.iter().map(text).collect(),
            system: (&m.system).into(),
            drive: m.drive.as_ref().map(PeriodicDrive::from),
        }
    }
}

/// The approximation a file asks for (its `approximation`).
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum Approximation {
    /// `"none"`: the equation of motion is linear as written.
    None,
    /// `"small-angle"`: linearised jointly in the coordinate and its derivatives about 0.
    SmallAngle,
}

impl From<crate::model::Approximation> for Approximation {
    fn from(a: crate::model::Approximation) -> Approximation {
        match a {
            crate::model::Approximation::None => Approximation::None,
            crate::model::Approximation::SmallAngle => Approximation::SmallAngle,
        }
    }
}

/// The kind of system a file's `sketch` key names, for its pictures.
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum SystemKind {
    /// `"horizontal"`: a mass on a spring, sliding horizontally.
    Horizontal,
    /// `"vertical"`: a mass hanging from a spring.
    Vertical,
    /// `"pendulum"`: a mass on a rod swinging about a pivot under gravity.
    Pendulum,
    /// `"torsional"`: a disk on an elastic shaft.
    Torsional,
    /// `"base"`: a mass on a spring (and damper) whose base moves.
    Base,
    /// `"unbalance"`: a machine on its mounts with a rotating eccentric mass.
    Unbalance,
}

impl From<crate::model::SystemKind> for SystemKind {
    fn from(k: crate::model::SystemKind) -> SystemKind {
        use crate::model::SystemKind as K;
        match k {
            K::HorizontalSpringMass => SystemKind::Horizontal,
            K::VerticalSpringMass => SystemKind::Vertical,
            K::Pendulum => SystemKind::Pendulum,
            K::TorsionalDisk => SystemKind::Torsional,
            K::BaseExcited => SystemKind::Base,
            K::RotatingUnbalance => SystemKind::Unbalance,
        }
    }
}

/// The generalised coordinate (`[coordinate]`).
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Coordinate {
    /// Its symbol, e.g. `x` or `theta`.
    pub symbol: String,
    /// Its unit as written in the file, e.g. `m` or `rad`.
    pub unit: String,
    /// Its dimension, written as an SI unit (e.g. `m`; `1` for an angle).
    pub dimension: String,
    /// Translation or rotation.
    pub motion: Motion,
}

impl From<&crate::model::Coordinate> for Coordinate {
    fn from(c: &crate::model::Coordinate) -> Coordinate {
        Coordinate {
            symbol: c.symbol.clone(),
            unit: c.unit.clone(),
            dimension: c.dimension.to_string(),
            motion: c.motion.into(),
        }
    }
}

/// Whether the coordinate is a displacement or an angle.
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum Motion {
    /// `"translation"`: a displacement; the balance is a force balance.
    Translation,
    /// `"rotation"`: an angle; the balance is a moment balance about a pivot.
    Rotation,
}

impl From<crate::model::Motion> for Motion {
    fn from(m: crate::model::Motion) -> Motion {
        match m {
            crate::model::Motion::Translation => Motion::Translation,
            crate::model::Motion::Rotation => Motion::Rotation,
        }
    }
}

/// One parameter (`[parameters]`).
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Parameter {
    /// Its name, e.g. `k`.
    pub name: String,
    /// Its value as written in the file (an expression, before the parameters above it are
    /// substituted); null when the file gives no value.
    pub written: Option<String>,
    /// Its exact value in SI units (numbers and `pi` only: earlier parameters substituted);
    /// null when the file gives no value.
    pub value: Option<String>,
    /// Its unit as written in the file, e.g. `N/m` or `GPa`.
    pub unit: String,
    /// Its dimension, written as an SI unit (e.g. `kg/s`).
    pub dimension: String,
    /// The file's description, e.g. `spring stiffness`.
    pub about: String,
    /// The value as given and the factor to SI, when the unit is not SI (`200` in `GPa`);
    /// absent for an SI unit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub given: Option<Given>,
}

impl From<&crate::model::Parameter> for Parameter {
    fn from(p: &crate::model::Parameter) -> Parameter {
        Parameter {
            name: p.name.clone(),
            written: text_opt(p.written.as_ref()),
            value: text_opt(p.value.as_ref()),
            unit: p.unit.clone(),
            dimension: p.dimension.to_string(),
            about: p.about.clone(),
            given: p.given.as_ref().map(Given::from),
        }
    }
}

/// A value given in a unit that is not SI (`200 GPa`, `5 deg`).
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Given {
    /// The value in the given unit, exact (an expression of numbers and `pi`).
    pub value: String,
    /// The unit as written, e.g. `GPa`.
    pub unit: String,
    /// The exact factor to SI (an expression of numbers and `pi`): the SI value is
    /// `value * scale`.
    pub scale: String,
    /// The SI unit the value converts to, e.g. `Pa`.
    pub si_unit: String,
}

impl From<&crate::model::Given> for Given {
    fn from(g: &crate::model::Given) -> Given {
        Given {
            value: text(&g.value),
            unit: g.unit.clone(),
            scale: text(&g.scale),
            si_unit: g.si_unit.clone(),
        }
    }
}

/// A labelled expression from the file (a balance term, an energy, a generalised force, an
/// initial condition).
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Term {
    /// The label, e.g. `spring` (the file's, or `inertia`, `kinetic`, ... for the fixed
    /// parts).
    pub label: String,
    /// The expression, in the parameters, the coordinate and its derivatives, and `t`.
    pub expr: String,
}

impl From<&crate::model::Term> for Term {
    fn from(t: &crate::model::Term) -> Term {
        Term {
            label: t.label.clone(),
            expr: text(&t.expr),
        }
    }
}

/// A prescribed motion (`[prescribed]`), such as the displacement of a moving base.
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Prescribed {
    /// Its name, e.g. `y`.
    pub name: String,
    /// The motion, an expression in `t`, numbers, `pi` and parameters.
    pub expr: String,
    /// Its unit as written.
    pub unit: String,
    /// Its dimension, written as an SI unit.
    pub dimension: String,
    /// The file's description, e.g. `displacement of the base`.
    pub about: String,
}

impl From<&crate::model::Prescribed> for Prescribed {
    fn from(p: &crate::model::Prescribed) -> Prescribed {
        Prescribed {
            name: p.name.clone(),
            expr: text(&p.expr),
            unit: p.unit.clone(),
            dimension: p.dimension.to_string(),
            about: p.about.clone(),
        }
    }
}

/// How the equation of motion is found: the key `form` is `"balance"` or `"energy"`.
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(rename_all = "kebab-case", tag = "form", deny_unknown_fields)]
pub enum System {
    /// `"balance"` (`[balance]`): sum of terms = inertia × second derivative.
    Balance {
        /// The mass, or the moment of inertia about the pivot (label `inertia`).
        inertia: Term,
        /// The forces or moments, in file order.
        terms: Vec<Term>,
    },
    /// `"energy"` (`[energy]`): Lagrange's equation from energies and generalised forces.
    Energy {
        /// The kinetic energy T (label `kinetic`).
        kinetic: Term,
        /// The potential energy V (label `potential`).
        potential: Term,
        /// Rayleigh's dissipation function D; null when the file gives none.
        dissipation: Option<Term>,
        /// The generalised forces Q, in file order.
        forces: Vec<Term>,
    },
}

impl From<&crate::model::System> for System {
    fn from(s: &crate::model::System) -> System {
        match s {
            crate::model::System::Balance { inertia, terms } => System::Balance {
                inertia: inertia.into(),
                terms: terms.iter().map(Term::from).collect(),
            },
            crate::model::System::Energy {
                kinetic,
                potential,
                dissipation,
                forces,
            } => System::Energy {
                kinetic: kinetic.into(),
                potential: potential.into(),
                dissipation: dissipation.as_ref().map(Term::from),
                forces: forces.iter().map(Term::from).collect(),
            },
        }
    }
}

/// A standard periodic waveform driving the system (`[drive]`).
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PeriodicDrive {
    /// The waveform.
    pub waveform: Waveform,
    /// The peak value `A`, an expression in the parameters (a force, a moment or a
    /// generalised force).
    pub amplitude: String,
    /// The period `T` in seconds, an expression in the parameters.
    pub period: String,
    /// The number of nonzero terms of the series kept.
    pub harmonics: u32,
    /// The label of the term the drive brings to the balance.
    pub label: String,
}

impl From<&crate::model::PeriodicDrive> for PeriodicDrive {
    fn from(p: &crate::model::PeriodicDrive) -> PeriodicDrive {
        PeriodicDrive {
            waveform: p.waveform.into(),
            amplitude: text(&p.amplitude),
            period: text(&p.period),
            harmonics: p.harmonics,
            label: p.label.clone(),
        }
    }
}

/// A standard periodic waveform (see `harmonic::fourier` for the definitions).
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum Waveform {
    /// `"square"`: `+A` on the first half period, `-A` on the second.
    Square,
    /// `"triangle"`: a symmetric triangle through 0 at `t = 0`, peak `A` at `T/4`.
    Triangle,
    /// `"sawtooth"`: a ramp from `-A` to `A` over one period, through 0 at `t = 0`.
    Sawtooth,
}

impl From<crate::fourier::Waveform> for Waveform {
    fn from(w: crate::fourier::Waveform) -> Waveform {
        match w {
            crate::fourier::Waveform::Square => Waveform::Square,
            crate::fourier::Waveform::Triangle => Waveform::Triangle,
            crate::fourier::Waveform::Sawtooth => Waveform::Sawtooth,
        }
    }
}

// ---------------------------------------------------------------------------------------
// The equation of motion and the standard form

/// `lhs = rhs`.
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Equation {
    /// The left side, an expression.
    pub lhs: String,
    /// The right side, an expression.
    pub rhs: String,
}

impl From<&crate::steps::Equation> for Equation {
    fn from(e: &crate::steps::Equation) -> Equation {
        Equation {
            lhs: text(&e.lhs),
            rhs: text(&e.rhs),
        }
    }
}

/// A term changed by the small-angle approximation.
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Approximated {
    /// The term's label in the file.
    pub label: String,
    /// The term before, an expression.
    pub before: String,
    /// The term after, an expression.
    pub after: String,
}

impl From<&crate::derive::Approximated> for Approximated {
    fn from(a: &crate::derive::Approximated) -> Approximated {
        Approximated {
            label: a.label.clone(),
            before: text(&a.before),
            after: text(&a.after),
        }
    }
}

/// The equation of motion, before and after approximation, and collected.
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct EquationOfMotion {
    /// As the balance or Lagrange's equation gives it, before any approximation (prescribed
    /// motions substituted).
    pub original: Equation,
    /// `original.lhs - original.rhs`, zero along a motion.
    pub original_residual: String,
    /// The terms that the approximation changed (empty without one).
    pub approximated: Vec<Approximated>,
    /// `a q'' + b q' + c q = F(t)`.
    pub linear: Equation,
    /// `a`, an expression.
    pub inertia: String,
    /// `b`, an expression (`0` without damping).
    pub damping: String,
    /// `c`, an expression.
    pub stiffness: String,
    /// `F(t)`, an expression in `t`.
    pub forcing: String,
}

impl From<&crate::derive::EquationOfMotion> for EquationOfMotion {
    fn from(e: &crate::derive::EquationOfMotion) -> EquationOfMotion {
        EquationOfMotion {
            original: (&e.original).into(),
            original_residual: text(&e.original_residual),
            approximated: e.approximated.iter().map(Approximated::from).collect(),
            linear: (&e.linear).into(),
            inertia: text(&e.inertia),
            damping: text(&e.damping),
            stiffness: text(&e.stiffness),
            forcing: text(&e.forcing),
        }
    }
}

/// The standard form: the equation of motion divided by its inertia coefficient.
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct StandardForm {
    /// `omega_n^2 = c / a`, an expression in the parameters.
    pub omega_n_squared: String,
    /// `omega_n` in rad/s, an expression in the parameters.
    pub omega_n: String,
    /// `f(t) = F(t) / a`, an expression in the parameters and `t`.
    pub forcing: String,
    /// The abbreviations for the forcing amplitudes per unit inertia, e.g. `f0 = F0/m`.
    pub amplitudes: Vec<Equation>,
    /// `omega_n` with the file's numbers (rad/s, exact); null without numbers.
    pub omega_n_value: Option<String>,
    /// `f(t)` with the file's numbers (exact); null without numbers.
    pub forcing_value: Option<String>,
}

impl From<&crate::derive::StandardForm> for StandardForm {
    fn from(s: &crate::derive::StandardForm) -> StandardForm {
        StandardForm {
            omega_n_squared: text(&s.omega_n_squared),
            omega_n: text(&s.omega_n),
            forcing: text(&s.forcing),
            amplitudes: s.amplitudes.iter().map(Equation::from).collect(),
            omega_n_value: text_opt(s.omega_n_value.as_ref()),
            forcing_value: text_opt(s.forcing_value.as_ref()),
        }
    }
}

// ---------------------------------------------------------------------------------------
// The solution

/// The solution in one case.
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// The conditions of this case, all holding at once, each a relation in the input
    /// language (e.g. `omega != omega_n`, `zeta < 1`); null when the case is decided from
    /// the file's numbers.
    pub condition: Option<Vec<String>>,
    /// Each forcing frequency and its resonance decision.
    pub frequencies: Vec<FrequencyCase>,
    /// The homogeneous solution with the constants `A_1`, `A_2`, an expression in `t`.
    pub homogeneous: String,
    /// The particular solution, an expression in `t`.
    pub particular: String,
    /// The constants from the initial conditions (`A_1 = ...`, `A_2 = ...`).
    pub constants: Vec<Equation>,
    /// The response `q(t)`, in the coordinate's SI unit.
    pub response: String,
    /// Its time derivative `q'(t)`.
    pub velocity: String,
    /// True when some forcing frequency is exactly at resonance.
    pub resonant: bool,
    /// The forcing per unit inertia as solved in this case (a symbolic frequency set to
    /// `omega_n` in its resonance case), an expression in `t`.
    pub forcing: String,
    /// The damping regime of this case.
    pub regime: Regime,
    /// The homogeneous part of the response with its constants: the transient when damped.
    pub transient: String,
}

impl From<&crate::solve::Case> for Case {
    fn from(c: &crate::solve::Case) -> Case {
        Case {
            condition: c.condition.as_ref().map(condition),
            frequencies: c.frequencies.iter().map(FrequencyCase::from).collect(),
            homogeneous: text(&c.homogeneous),
            particular: text(&c.particular),
            constants: c.constants.iter().map(Equation::from).collect(),
            response: text(&c.response),
            velocity: text(&c.velocity),
            resonant: c.resonant,
            forcing: text(&c.forcing),
            regime: c.regime.into(),
            transient: text(&c.transient),
        }
    }
}

/// A condition as its relations in the input language.
fn condition(c: &crate::steps::Condition) -> Vec<String> {
    c.0.iter().map(ToString::to_string).collect()
}

/// The kind of the characteristic roots of `r^2 + b r + omega_n^2`.
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum Regime {
    /// `"undamped"`: roots `±i omega_n`.
    Undamped,
    /// `"underdamped"`: `0 < zeta < 1`, complex roots `-zeta omega_n ± i omega_d`.
    Underdamped,
    /// `"critically-damped"`: `zeta = 1`, the double root `-omega_n`.
    CriticallyDamped,
    /// `"overdamped"`: `zeta > 1`, two real negative roots.
    Overdamped,
}

impl From<crate::solve::Regime> for Regime {
    fn from(r: crate::solve::Regime) -> Regime {
        match r {
            crate::solve::Regime::Undamped => Regime::Undamped,
            crate::solve::Regime::Underdamped => Regime::Underdamped,
            crate::solve::Regime::CriticallyDamped => Regime::CriticallyDamped,
            crate::solve::Regime::Overdamped => Regime::Overdamped,
        }
    }
}

/// Whether a forcing frequency is at resonance, and why that is known.
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FrequencyCase {
    /// The forcing frequency (rad/s), an expression.
    pub frequency: String,
    /// The exponential rate of the forcing terms (`e^(rate t)`, 1/s), an expression; absent
    /// when it is 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate: Option<String>,
    /// The multiplicity `s` of the modification rule (the guess is multiplied by `t^s`; 0 off
    /// resonance).
    pub multiplicity: u32,
    /// How the comparison with the characteristic roots was decided.
    pub reason: Reason,
}

impl From<&crate::solve::FrequencyCase> for FrequencyCase {
    fn from(f: &crate::solve::FrequencyCase) -> FrequencyCase {
        FrequencyCase {
            frequency: text(&f.frequency),
            rate: (!f.rate.is_zero()).then(|| text(&f.rate)),
            multiplicity: f.multiplicity,
            reason: (&f.reason).into(),
        }
    }
}

/// How the solver decided whether a forcing frequency is a root of the characteristic
/// equation: the key `kind` names the reason, other keys are its data. (The reasons without
/// data are empty struct variants, so that an unknown key beside `kind` is refused too.)
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Reason {
    /// `"damped"`: with damping every characteristic root has a negative real part, and a
    /// forcing frequency is on the imaginary axis.
    Damped {},
    /// `"zero-frequency"`: frequency 0 is not a root because `omega_n > 0`.
    ZeroFrequency {},
    /// `"exact-rational"`: the squares of the two frequencies are rationals, compared
    /// exactly.
    ExactRational {
        /// True when they are equal.
        equal: bool,
    },
    /// `"identical-squares"`: the squares are identical after simplification.
    IdenticalSquares {},
    /// `"transcendental"`: the difference of the squares is a nonzero polynomial in pi with
    /// rational coefficients, and pi is transcendental.
    Transcendental {
        /// `w^2 - omega_n^2`, an expression.
        difference: String,
    },
    /// `"rounding"`: the squares differ by far more than the rounding error of their
    /// evaluation.
    Rounding {
        /// `w^2 - omega_n^2` evaluated, in (rad/s)^2; null if not finite.
        difference: Option<f64>,
    },
    /// `"assumed"`: the case assumes it (a symbolic frequency).
    Assumed {},
    /// `"exponent-off-axis"`: without damping the roots `±i omega_n` are imaginary, and an
    /// exponential forcing's exponent has a nonzero real part.
    ExponentOffAxis {},
    /// `"root-kind"`: the roots are real and the exponent complex, or the other way round.
    RootKind {
        /// True when the roots are real (critically and overdamped).
        real_roots: bool,
    },
    /// `"exact-root"`: the exponent's real and imaginary parts compared exactly with a
    /// root's.
    ExactRoot {
        /// True when they are equal.
        equal: bool,
    },
}

impl From<&crate::solve::Reason> for Reason {
    fn from(r: &crate::solve::Reason) -> Reason {
        use crate::solve::Reason as R;
        match r {
            R::Damped => Reason::Damped {},
            R::ZeroFrequency => Reason::ZeroFrequency {},
            R::ExactRational { equal } => Reason::ExactRational { equal: *equal },
            R::IdenticalSquares => Reason::IdenticalSquares {},
            R::Transcendental { difference } => Reason::Transcendental {
                difference: text(difference),
            },
            R::Rounding { difference } => Reason::Rounding {
                difference: finite(*difference),
            },
            R::Assumed => Reason::Assumed {},
            R::ExponentOffAxis => Reason::ExponentOffAxis {},
            R::RootKind { real_roots } => Reason::RootKind {
                real_roots: *real_roots,
            },
            R::ExactRoot { equal } => Reason::ExactRoot { equal: *equal },
        }
    }
}

/// The beat form of the response `X (cos(w t) - cos(w_n t))` near resonance.
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Beats {
    /// `2 f0 / (w_n^2 - w^2)`, an expression.
    pub amplitude: String,
    /// The slow envelope `2 f0/(w_n^2 - w^2) sin((w_n - w) t / 2)`, an expression in `t`
    /// (drawn as ± itself).
    pub envelope: String,
    /// The fast carrier `sin((w_n + w) t / 2)`, an expression in `t`.
    pub carrier: String,
    /// The carrier's period `4 pi / (w_n + w)` in seconds, an expression.
    pub carrier_period: String,
    /// The envelope term's period `4 pi / |w_n - w|` in seconds, an expression.
    pub envelope_period: String,
    /// The audible beat period `2 pi / |w_n - w|` in seconds, an expression.
    pub beat_period: String,
}

impl From<&crate::derive::Beats> for Beats {
    fn from(b: &crate::derive::Beats) -> Beats {
        Beats {
            amplitude: text(&b.amplitude),
            envelope: text(&b.envelope),
            carrier: text(&b.carrier),
            carrier_period: text(&b.carrier_period),
            envelope_period: text(&b.envelope_period),
            beat_period: text(&b.beat_period),
        }
    }
}

/// The linear growth of the response at exact resonance: the envelope is `± rate * t`.
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Growth {
    /// The growth rate, e.g. `f0/(2*omega_n)`, an expression.
    pub rate: String,
    /// `rate * t`, an expression in `t`.
    pub envelope: String,
}

impl From<&crate::derive::Growth> for Growth {
    fn from(g: &crate::derive::Growth) -> Growth {
        Growth {
            rate: text(&g.rate),
            envelope: text(&g.envelope),
        }
    }
}

/// The damping of the system.
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Damping {
    /// `zeta = b / (2 sqrt(a c))`, an expression in the parameters.
    pub zeta: String,
    /// `zeta` with the file's numbers (exact); null without numbers.
    pub zeta_value: Option<String>,
    /// The regime with the file's numbers; null without numbers.
    pub regime: Option<Regime>,
    /// `omega_d = omega_n sqrt(1 - zeta^2)` with the file's numbers (rad/s, exact); null
    /// without numbers or unless underdamped.
    pub omega_d_value: Option<String>,
}

impl From<&crate::derive::Damping> for Damping {
    fn from(d: &crate::derive::Damping) -> Damping {
        Damping {
            zeta: text(&d.zeta),
            zeta_value: text_opt(d.zeta_value.as_ref()),
            regime: d.regime.map(Regime::from),
            omega_d_value: text_opt(d.omega_d_value.as_ref()),
        }
    }
}

/// The steady state at one forcing frequency: `X cos(omega t - phi)`.
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SteadyState {
    /// The forcing frequency `omega` (rad/s), an expression.
    pub frequency: String,
    /// The coefficient `As` of `cos(omega t)` in the particular solution, an expression.
    pub cos_coefficient: String,
    /// The coefficient `Bs` of `sin(omega t)`, an expression.
    pub sin_coefficient: String,
    /// `X = sqrt(As^2 + Bs^2)`, an expression, in the coordinate's SI unit.
    pub amplitude: String,
    /// `phi` in radians, in `[0, 2 pi)`, such that
    /// `X cos(omega t - phi) = As cos(omega t) + Bs sin(omega t)`; null if not finite.
    pub phase: Option<f64>,
    /// The forcing per unit inertia at this frequency is `f cos(omega t - psi)`: `f`, exact,
    /// an expression; null without a forcing at this frequency.
    pub forcing_amplitude: Option<String>,
    /// `psi` in radians, in `[0, 2 pi)`; null without a forcing at this frequency.
    pub forcing_phase: Option<f64>,
}

impl From<&crate::derive::SteadyState> for SteadyState {
    fn from(s: &crate::derive::SteadyState) -> SteadyState {
        SteadyState {
            frequency: text(&s.frequency),
            cos_coefficient: text(&s.cos_coefficient),
            sin_coefficient: text(&s.sin_coefficient),
            amplitude: text(&s.amplitude),
            phase: finite(s.phase),
            forcing_amplitude: text_opt(s.forcing_amplitude.as_ref()),
            forcing_phase: finite(s.forcing_phase),
        }
    }
}

/// The frequency ratios of a base-excited or unbalance-driven system.
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FrequencyRatios {
    /// The driving frequency `omega` (a parameter, rad/s), an expression.
    pub frequency: String,
    /// `r = omega/omega_n` with the file's numbers; null without numbers.
    pub ratio: Option<f64>,
    /// The dimensionless quantities as functions of `r`.
    pub quantities: Vec<FrequencyRatio>,
    /// The lag of the steady state behind the base motion or the unbalance force, in radians
    /// in `(-pi, pi]`, with the file's numbers of a damped system; null otherwise.
    pub lag: Option<f64>,
    /// What the lag is behind: `"base motion"` or `"unbalance force"`.
    pub behind: String,
}

impl From<&crate::derive::FrequencyRatios> for FrequencyRatios {
    fn from(r: &crate::derive::FrequencyRatios) -> FrequencyRatios {
        FrequencyRatios {
            frequency: text(&r.frequency),
            ratio: finite_opt(r.ratio),
            quantities: r.quantities.iter().map(FrequencyRatio::from).collect(),
            lag: finite_opt(r.lag),
            behind: r.behind.to_string(),
        }
    }
}

/// One dimensionless steady-state quantity as a function of `r` (and `zeta`).
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FrequencyRatio {
    /// Which quantity.
    pub kind: RatioKind,
    /// Its name, an expression, e.g. `X/Y` or `F_T/(k*Y)`.
    pub name: String,
    /// The exact formula, an expression in `r`, `zeta` (absent without damping) and, where
    /// the system's structure leaves one, ratios of parameters.
    pub formula: String,
    /// The value with the file's numbers; null without numbers.
    pub value: Option<f64>,
}

impl From<&crate::derive::FrequencyRatio> for FrequencyRatio {
    fn from(r: &crate::derive::FrequencyRatio) -> FrequencyRatio {
        FrequencyRatio {
            kind: r.kind.into(),
            name: text(&r.name),
            formula: text(&r.formula),
            value: finite_opt(r.value),
        }
    }
}

/// Which quantity a [`FrequencyRatio`] is.
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum RatioKind {
    /// `"displacement-transmissibility"`: `X/Y`, the response amplitude over the base
    /// motion's.
    DisplacementTransmissibility,
    /// `"force-transmissibility"`: `F_T/(k Y)`, the amplitude of the force transmitted to the
    /// base over the stiffness times the base motion's amplitude.
    ForceTransmissibility,
    /// `"normalised-amplitude"`: `m X/(m0 e)`, the response amplitude times the inertia over
    /// the factor `C` of the forcing amplitude `C omega^2`.
    NormalisedAmplitude,
}

impl From<crate::derive::RatioKind> for RatioKind {
    fn from(k: crate::derive::RatioKind) -> RatioKind {
        use crate::derive::RatioKind as K;
        match k {
            K::DisplacementTransmissibility => RatioKind::DisplacementTransmissibility,
            K::ForceTransmissibility => RatioKind::ForceTransmissibility,
            K::NormalisedAmplitude => RatioKind::NormalisedAmplitude,
        }
    }
}

/// A `[drive]` waveform's Fourier series and the response harmonic by harmonic.
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Fourier {
    /// The waveform.
    pub waveform: Waveform,
    /// The label of the term the drive brings to the balance.
    pub label: String,
    /// The peak value `A`, an expression in the parameters.
    pub amplitude: String,
    /// The period `T` in seconds, an expression in the parameters.
    pub period: String,
    /// `omega_0 = 2 pi / T` (rad/s), an expression.
    pub omega_0: String,
    /// `omega_0` with the file's numbers (exact); null without numbers.
    pub omega_0_value: Option<String>,
    /// The kept terms, by increasing harmonic index.
    pub terms: Vec<FourierTerm>,
    /// The harmonic index `n` whose frequency `n omega_0` is nearest `omega_n`; null without
    /// numbers.
    pub closest: Option<u32>,
}

impl From<&crate::derive::Fourier> for Fourier {
    fn from(f: &crate::derive::Fourier) -> Fourier {
        Fourier {
            waveform: f.waveform.into(),
            label: f.label.clone(),
            amplitude: text(&f.amplitude),
            period: text(&f.period),
            omega_0: text(&f.omega_0),
            omega_0_value: text_opt(f.omega_0_value.as_ref()),
            terms: f.terms.iter().map(FourierTerm::from).collect(),
            closest: f.closest,
        }
    }
}

/// One kept harmonic of the drive and of the response.
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FourierTerm {
    /// The harmonic index `n`.
    pub n: u32,
    /// `b_n`, the drive's sine coefficient, exact, an expression in the parameters.
    pub coefficient: String,
    /// `b_n` with the file's numbers (exact); null without numbers.
    pub coefficient_value: Option<String>,
    /// `n omega_0` (rad/s), an expression in the parameters.
    pub frequency: String,
    /// `n omega_0` with the file's numbers (exact); null without numbers.
    pub frequency_value: Option<String>,
    /// The amplitude `X_n` of the particular solution at `n omega_0`, exact; null without
    /// numbers, or at exact resonance (where the term grows with `t`).
    pub amplitude: Option<String>,
    /// `X_n` as a decimal; null where `amplitude` is.
    pub amplitude_value: Option<f64>,
    /// `r_n = n omega_0 / omega_n`; null without numbers.
    pub ratio: Option<f64>,
    /// True when `n omega_0 = omega_n` exactly (the modification rule applied to this
    /// harmonic).
    pub resonant: bool,
}

impl From<&crate::derive::FourierTerm> for FourierTerm {
    fn from(t: &crate::derive::FourierTerm) -> FourierTerm {
        FourierTerm {
            n: t.n,
            coefficient: text(&t.coefficient),
            coefficient_value: text_opt(t.coefficient_value.as_ref()),
            frequency: text(&t.frequency),
            frequency_value: text_opt(t.frequency_value.as_ref()),
            amplitude: text_opt(t.amplitude.as_ref()),
            amplitude_value: finite_opt(t.amplitude_value),
            ratio: finite_opt(t.ratio),
            resonant: t.resonant,
        }
    }
}

// ---------------------------------------------------------------------------------------
// The step log

/// One step of the derivation.
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Step {
    /// The stable id of the rule applied, e.g. `newton-second-law` (see
    /// [`crate::steps::Rule::id`]).
    pub rule: String,
    /// Whether the step is about the model, the general solution or the file's numbers.
    pub stage: Stage,
    /// One sentence of explanation, as its pieces in order.
    pub text: Vec<Inline>,
    /// The equations this step produced.
    pub equations: Vec<Equation>,
    /// The module's equation numbers this step corresponds to, e.g. `(12)`; null when none.
    pub cites: Option<String>,
    /// The conditions under which the step holds, each a relation in the input language
    /// (e.g. `omega != omega_n`); null when it holds unconditionally.
    pub condition: Option<Vec<String>>,
}

impl From<&crate::steps::Step> for Step {
    fn from(s: &crate::steps::Step) -> Step {
        Step {
            rule: s.rule.id().to_string(),
            stage: s.stage.into(),
            text: s.text.0.iter().map(Inline::from).collect(),
            equations: s.equations.iter().map(Equation::from).collect(),
            cites: s.cites.map(str::to_string),
            condition: s.condition.as_ref().map(condition),
        }
    }
}

/// The part of the derivation a step belongs to.
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum Stage {
    /// `"model"`: the model's own equations (balance, approximation, standard form).
    Model,
    /// `"general"`: the textbook's general symbolic solution.
    General,
    /// `"numeric"`: the file's numbers.
    Numeric,
}

impl From<crate::steps::Stage> for Stage {
    fn from(s: crate::steps::Stage) -> Stage {
        match s {
            crate::steps::Stage::Model => Stage::Model,
            crate::steps::Stage::General => Stage::General,
            crate::steps::Stage::Numeric => Stage::Numeric,
        }
    }
}

/// One piece of a step's sentence: an object with the single key `text`, `math` or `name`.
#[derive(Serialize, Deserialize, JsonSchema, Debug, Clone, PartialEq)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum Inline {
    /// `{"text": ...}`: prose, with no mathematics in it.
    Text(String),
    /// `{"math": ...}`: mathematics in the input language: one operand or a chain of
    /// relations (`omega != omega_n`), where `≈` marks a decimal rounded for reading (six
    /// significant digits), `±` a pair, and a unit may follow a value (`200 GPa`).
    Math(String),
    /// `{"name": ...}`: a name from the input file (a term's label).
    Name(String),
}

impl From<&crate::steps::Inline> for Inline {
    fn from(i: &crate::steps::Inline) -> Inline {
        match i {
            crate::steps::Inline::Text(s) => Inline::Text(s.clone()),
            crate::steps::Inline::Math(f) => Inline::Math(f.to_string()),
            crate::steps::Inline::Name(s) => Inline::Name(s.clone()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::Reason as R;

    /// Every reason, as the JSON writes it and reads it back.
    #[test]
    fn every_reason_round_trips() {
        let cases = [
            (R::Damped, r#"{"kind":"damped"}"#),
            (R::ZeroFrequency, r#"{"kind":"zero-frequency"}"#),
            (
                R::ExactRational { equal: true },
                r#"{"kind":"exact-rational","equal":true}"#,
            ),
            (R::IdenticalSquares, r#"{"kind":"identical-squares"}"#),
            (
                R::Transcendental {
                    difference: Expr::sub(&Expr::pi(), &Expr::int(3)),
                },
                r#"{"kind":"transcendental","difference":"pi - 3"}"#,
            ),
            (
                R::Rounding { difference: 0.25 },
                r#"{"kind":"rounding","difference":0.25}"#,
            ),
            (
                R::Rounding {
                    difference: f64::INFINITY,
                },
                r#"{"kind":"rounding","difference":null}"#,
            ),
            (R::Assumed, r#"{"kind":"assumed"}"#),
            (R::ExponentOffAxis, r#"{"kind":"exponent-off-axis"}"#),
            (
                R::RootKind { real_roots: false },
                r#"{"kind":"root-kind","real_roots":false}"#,
            ),
            (
                R::ExactRoot { equal: false },
                r#"{"kind":"exact-root","equal":false}"#,
            ),
        ];
        for (reason, json) in cases {
            let record = Reason::from(&reason);
            assert_eq!(serde_json::to_string(&record).unwrap(), json);
            assert_eq!(serde_json::from_str::<Reason>(json).unwrap(), record);
        }
        assert!(serde_json::from_str::<Reason>(r#"{"kind":"exact-root"}"#).is_err());
        assert!(serde_json::from_str::<Reason>(r#"{"kind":"guessed"}"#).is_err());
        assert!(serde_json::from_str::<Reason>(r#"{"kind":"damped","why":1}"#).is_err());
    }

    /// Every piece of a sentence, and a step's stage and rule.
    #[test]
    fn every_inline_piece_and_stage() {
        use crate::steps::{Formula, Op};
        let pieces = [
            (crate::steps::Inline::Text("so".into()), r#"{"text":"so"}"#),
            (
                crate::steps::Inline::Math(Formula::rel(
                    Expr::var("omega"),
                    Op::Ne,
                    Expr::var("omega_n"),
                )),
                r#"{"math":"omega != omega_n"}"#,
            ),
            (
                crate::steps::Inline::Name("spring".into()),
                r#"{"name":"spring"}"#,
            ),
        ];
        for (piece, json) in pieces {
            let record = Inline::from(&piece);
            assert_eq!(serde_json::to_string(&record).unwrap(), json);
            assert_eq!(serde_json::from_str::<Inline>(json).unwrap(), record);
        }
        for (stage, json) in [
            (crate::steps::Stage::Model, r#""model""#),
            (crate::steps::Stage::General, r#""general""#),
            (crate::steps::Stage::Numeric, r#""numeric""#),
        ] {
            assert_eq!(serde_json::to_string(&Stage::from(stage)).unwrap(), json);
        }
        for (regime, json) in [
            (crate::solve::Regime::Undamped, r#""undamped""#),
            (crate::solve::Regime::Underdamped, r#""underdamped""#),
            (
                crate::solve::Regime::CriticallyDamped,
                r#""critically-damped""#,
            ),
            (crate::solve::Regime::Overdamped, r#""overdamped""#),
        ] {
            assert_eq!(serde_json::to_string(&Regime::from(regime)).unwrap(), json);
        }
    }

    /// Every sketch kind is written as the file's name for it.
    #[test]
    fn every_sketch_kind_is_its_file_name() {
        for (name, kind) in crate::model::SystemKind::NAMES {
            assert_eq!(
                serde_json::to_string(&SystemKind::from(kind)).unwrap(),
                format!("\"{name}\"")
            );
        }
    }

    /// Every waveform is written as the file's name for it.
    #[test]
    fn every_waveform_is_its_file_name() {
        for name in crate::fourier::Waveform::NAMES {
            let w = crate::fourier::Waveform::from_name(name).unwrap();
            assert_eq!(
                serde_json::to_string(&Waveform::from(w)).unwrap(),
                format!("\"{name}\"")
            );
        }
    }
}

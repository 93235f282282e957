//! The step log: what the derivation did, recorded as it happens (never reconstructed).
//!
//! Each [`Step`] has a stable [`Rule`] id, one [`Sentence`] of explanation, the equations, as
//! `Expr`s, and the [`Condition`] under which it holds. A sentence is a sequence of
//! [`Inline`] pieces, prose or mathematics; a condition is a list of relations. No string
//! holds mathematics: every emitter prints the pieces with its own printer
//! ([`crate::print::sentence`]) and never parses text back. Printers and templates decide how
//! steps look; this module only records them.

pub mod lagrange;

use crate::expr::Expr;

/// The stable identifiers of derivation rules.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Rule {
    /// Sum of forces = mass × acceleration.
    NewtonSecondLaw,
    /// Sum of moments about the pivot = moment of inertia × angular acceleration.
    MomentBalance,
    /// Lagrange's equation from kinetic and potential energy.
    Lagrange,
    /// The prescribed motions (and their derivatives) substituted.
    PrescribedMotion,
    /// Values given in units other than SI converted exactly to SI.
    UnitConversion,
    /// A plain number times `t` in a sinusoid's argument read as a rate in rad/s.
    PlainRate,
    /// First-order Taylor expansion about the equilibrium.
    SmallAngle,
    /// Products of sinusoids in the forcing rewritten as sums (product-to-sum identities).
    ProductToSum,
    /// A `[drive]` waveform expanded into its truncated Fourier series.
    FourierSeries,
    /// The equation collected as `a q'' + b q' + c q = F(t)`.
    EquationOfMotion,
    /// Divided by the inertia coefficient.
    StandardForm,
    /// `omega_n = sqrt(c / a)`.
    NaturalFrequency,
    /// Abbreviations for the forcing amplitudes per unit inertia.
    ForcingAmplitude,
    /// `zeta = c / (2 sqrt(k m))`.
    DampingRatio,
    /// `omega_d = omega_n sqrt(1 - zeta^2)` and the damping regime.
    DampedFrequency,
    /// The damped response split into transient and steady state (amplitude and phase).
    SteadyState,
    /// Base excitation or unbalance: the transmissibilities or the normalised amplitude as
    /// functions of the frequency ratio.
    FrequencyRatio,
    /// The homogeneous solution from the characteristic roots.
    Homogeneous,
    /// Is a forcing frequency equal to the natural frequency?
    ResonanceTest,
    /// The undetermined-coefficients guess.
    GuessParticular,
    /// The guess multiplied by `t^s` because it duplicates a homogeneous solution.
    ModificationRule,
    /// The guess substituted into the equation of motion.
    Substitute,
    /// Coefficients of like functions equated and solved.
    MatchCoefficients,
    /// The particular solution.
    ParticularSolution,
    /// Homogeneous plus particular solution.
    TotalSolution,
    /// Constants from the initial conditions.
    InitialConditions,
    /// The total response.
    Response,
    /// The product form of the response near resonance.
    Beats,
    /// The growing envelope at resonance.
    Resonance,
    /// The response to a periodic drive read harmonic by harmonic, with the harmonic nearest
    /// resonance.
    HarmonicResponse,
    /// Numbers substituted for the parameters.
    Numeric,
    /// The solution substituted back into the equation of motion and the initial conditions.
    Check,
}

impl Rule {
    /// The stable id, e.g. `newton-second-law`.
    pub fn id(self) -> &'static str {
        match self {
            Rule::NewtonSecondLaw => "newton-second-law",
            Rule::MomentBalance => "moment-balance",
            Rule::Lagrange => "lagrange",
            Rule::PrescribedMotion => "prescribed-motion",
            Rule::UnitConversion => "unit-conversion",
            Rule::PlainRate => "plain-rate",
            Rule::SmallAngle => "small-angle",
            Rule::ProductToSum => "product-to-sum",
            Rule::FourierSeries => "fourier-series",
            Rule::EquationOfMotion => "equation-of-motion",
            Rule::StandardForm => "standard-form",
            Rule::NaturalFrequency => "natural-frequency",
            Rule::ForcingAmplitude => "forcing-amplitude",
            Rule::DampingRatio => "damping-ratio",
            Rule::DampedFrequency => "damped-frequency",
            Rule::SteadyState => "steady-state",
            Rule::FrequencyRatio => "frequency-ratio",
            Rule::Homogeneous => "homogeneous",
            Rule::ResonanceTest => "resonance-test",
            Rule::GuessParticular => "guess-particular",
            Rule::ModificationRule => "modification-rule",
            Rule::Substitute => "substitute",
            Rule::MatchCoefficients => "match-coefficients",
            Rule::ParticularSolution => "particular-solution",
            Rule::TotalSolution => "total-solution",
            Rule::InitialConditions => "initial-conditions",
            Rule::Response => "response",
            Rule::Beats => "beats",
            Rule::Resonance => "resonance",
            Rule::HarmonicResponse => "harmonic-response",
            Rule::Numeric => "numeric",
            Rule::Check => "check",
        }
    }
}

/// `lhs = rhs`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Equation {
    /// Left side.
    pub lhs: Expr,
    /// Right side.
    pub rhs: Expr,
}

impl Equation {
    /// `lhs = rhs`.
    pub fn new(lhs: Expr, rhs: Expr) -> Equation {
        Equation { lhs, rhs }
    }

    /// `name = rhs` for a symbol name.
    pub fn define(name: &str, rhs: Expr) -> Equation {
        Equation::new(Expr::var(name), rhs)
    }
}

/// Whether a step is about the general symbolic form or the file's numbers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// The model's own equations (balance, approximation, standard form).
    Model,
    /// The textbook's general symbolic solution.
    General,
    /// The file's numbers.
    Numeric,
}

impl Stage {
    /// The heading of the stage in every step log.
    pub fn title(self) -> &'static str {
        match self {
            Stage::Model => "Equation of motion",
            Stage::General => "General solution",
            Stage::Numeric => "With the numbers",
        }
    }
}

/// A relation between two sides of a [`Formula`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    /// `=`
    Eq,
    /// `!=`
    Ne,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `≈` (the right side is a rounded decimal).
    Approx,
}

impl Op {
    /// The operator as plain text (the input language's, and `≈`).
    pub fn text(self) -> &'static str {
        match self {
            Op::Eq => "=",
            Op::Ne => "!=",
            Op::Lt => "<",
            Op::Le => "<=",
            Op::Gt => ">",
            Op::Approx => "≈",
        }
    }
}

/// One side of a relation.
#[derive(Clone, Debug, PartialEq)]
pub enum Operand {
    /// An exact expression.
    Expr(Expr),
    /// A value rounded for reading (printed with six significant digits).
    Decimal(f64),
    /// `center ± offset` (a pair of roots), with `center` zero for `±offset`.
    PlusMinus(Expr, Expr),
    /// A sum written in the order given (a polynomial by descending powers), where printers
    /// would otherwise order the terms their own way; zero terms are left out.
    Sum(Vec<Expr>),
    /// A value with its unit (`200 GPa`, `2 × 10^11 Pa`): the value (an exact number is shown
    /// as a decimal where one shows it exactly) and the unit as written in a file.
    Quantity(Box<Operand>, String),
}

impl From<Expr> for Operand {
    fn from(e: Expr) -> Operand {
        Operand::Expr(e)
    }
}

impl From<&Expr> for Operand {
    fn from(e: &Expr) -> Operand {
        Operand::Expr(e.clone())
    }
}

impl From<f64> for Operand {
    fn from(v: f64) -> Operand {
        Operand::Decimal(v)
    }
}

/// A piece of mathematics in a sentence: one operand, or a chain `a = b < c`.
#[derive(Clone, Debug, PartialEq)]
pub struct Formula {
    /// The first operand.
    pub first: Operand,
    /// Each further relation and its right side.
    pub chain: Vec<(Op, Operand)>,
}

impl Formula {
    /// `lhs op rhs`.
    pub fn rel(lhs: impl Into<Operand>, op: Op, rhs: impl Into<Operand>) -> Formula {
        Formula {
            first: lhs.into(),
            chain: vec![(op, rhs.into())],
        }
    }

    /// This formula continued by `op rhs`.
    pub fn then(mut self, op: Op, rhs: impl Into<Operand>) -> Formula {
        self.chain.push((op, rhs.into()));
        self
    }
}

impl From<Operand> for Formula {
    fn from(first: Operand) -> Formula {
        Formula {
            first,
            chain: Vec::new(),
        }
    }
}

impl From<Expr> for Formula {
    fn from(e: Expr) -> Formula {
        Formula {
            first: Operand::Expr(e),
            chain: Vec::new(),
        }
    }
}

impl From<&Expr> for Formula {
    fn from(e: &Expr) -> Formula {
        e.clone().into()
    }
}

impl std::fmt::Display for Formula {
    /// The formula in the input language (`omega != omega_n`).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&crate::print::sentence::formula(
            &crate::print::sentence::Plain,
            self,
        ))
    }
}

/// One piece of a [`Sentence`].
#[derive(Clone, Debug, PartialEq)]
pub enum Inline {
    /// Prose, with no mathematics in it.
    Text(String),
    /// Mathematics.
    Math(Formula),
    /// A name from the input file (a term's label), set as code.
    Name(String),
}

impl From<&str> for Inline {
    fn from(s: &str) -> Inline {
        Inline::Text(s.to_string())
    }
}

impl From<String> for Inline {
    fn from(s: String) -> Inline {
        Inline::Text(s)
    }
}

impl From<Expr> for Inline {
    fn from(e: Expr) -> Inline {
        Inline::Math(e.into())
    }
}

impl From<&Expr> for Inline {
    fn from(e: &Expr) -> Inline {
        Inline::Math(e.into())
    }
}

impl From<f64> for Inline {
    /// A decimal rounded for reading.
    fn from(v: f64) -> Inline {
        Inline::Math(Formula {
            first: Operand::Decimal(v),
            chain: Vec::new(),
        })
    }
}

impl From<Formula> for Inline {
    fn from(f: Formula) -> Inline {
        Inline::Math(f)
    }
}

/// A sentence of explanation: prose and mathematics, in order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sentence(pub Vec<Inline>);

impl Sentence {
    /// This sentence followed by `more`.
    pub fn and(mut self, more: impl Into<Inline>) -> Sentence {
        self.0.push(more.into());
        self
    }

    /// This sentence followed by every piece of `other`.
    pub fn extend(mut self, other: Sentence) -> Sentence {
        self.0.extend(other.0);
        self
    }
}

impl From<&str> for Sentence {
    fn from(s: &str) -> Sentence {
        Sentence(vec![s.into()])
    }
}

impl std::fmt::Display for Sentence {
    /// Prose as it is, mathematics in the input language, names in backquotes.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&crate::print::sentence::sentence(
            &crate::print::sentence::Plain,
            self,
        ))
    }
}

/// `sentence!["The frequency ", omega, " is ", Formula::rel(..), "."]`: a [`Sentence`] of
/// pieces that convert to [`Inline`] (strings are prose, `Expr`s and formulas mathematics).
#[macro_export]
macro_rules! sentence {
    ($($piece:expr),* $(,)?) => {
        $crate::steps::Sentence(vec![$($crate::steps::Inline::from($piece)),*])
    };
}

/// The conditions under which a step or case holds, all at once (`omega != omega_n` and
/// `zeta < 1`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Condition(pub Vec<Formula>);

impl Condition {
    /// The single relation `lhs op rhs`.
    pub fn rel(lhs: impl Into<Operand>, op: Op, rhs: impl Into<Operand>) -> Condition {
        Condition(vec![Formula::rel(lhs, op, rhs)])
    }

    /// Both conditions.
    pub fn and(&self, other: &Condition) -> Condition {
        Condition(self.0.iter().chain(&other.0).cloned().collect())
    }

    /// `a and b`, where either may be absent.
    pub fn join(a: Option<&Condition>, b: Option<&Condition>) -> Option<Condition> {
        match (a, b) {
            (Some(a), Some(b)) => Some(a.and(b)),
            (a, b) => a.or(b).cloned(),
        }
    }
}

impl std::fmt::Display for Condition {
    /// The relations in the input language, joined by ` and `.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&crate::print::sentence::condition(
            &crate::print::sentence::Plain,
            self,
        ))
    }
}

/// One recorded step.
#[derive(Clone, Debug)]
pub struct Step {
    /// The rule applied.
    pub rule: Rule,
    /// General or numeric.
    pub stage: Stage,
    /// One sentence of explanation.
    pub text: Sentence,
    /// The equations this step produced.
    pub equations: Vec<Equation>,
    /// The module's equation numbers this step corresponds to, e.g. "(12)".
    pub cites: Option<&'static str>,
    /// A condition under which the step holds, e.g. `omega != omega_n`.
    pub condition: Option<Condition>,
}

/// The log of steps, in the order they happened.
#[derive(Clone, Debug, Default)]
pub struct StepLog {
    steps: Vec<Step>,
    stage: Option<Stage>,
    condition: Option<Condition>,
}

impl StepLog {
    /// An empty log.
    pub fn new() -> StepLog {
        StepLog::default()
    }

    /// Sets the stage for the steps recorded from now on.
    pub fn set_stage(&mut self, stage: Stage) {
        self.stage = Some(stage);
    }

    /// Sets (or clears) the condition for the steps recorded from now on.
    pub fn set_condition(&mut self, condition: Option<Condition>) {
        self.condition = condition;
    }

    /// Records a step.
    pub fn push(&mut self, rule: Rule, text: impl Into<Sentence>, equations: Vec<Equation>) {
        self.push_cited(rule, text, equations, None);
    }

    /// Records a step that corresponds to numbered equations of the module.
    pub fn push_cited(
        &mut self,
        rule: Rule,
        text: impl Into<Sentence>,
        equations: Vec<Equation>,
        cites: Option<&'static str>,
    ) {
        self.steps.push(Step {
            rule,
            stage: self.stage.unwrap_or(Stage::Model),
            text: text.into(),
            equations,
            cites,
            condition: self.condition.clone(),
        });
    }

    /// The steps.
    pub fn steps(&self) -> &[Step] {
        &self.steps
    }

    /// The last step.
    pub fn last(&self) -> Option<&Step> {
        self.steps.last()
    }
}

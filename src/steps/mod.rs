//! The step log: what the derivation did, recorded as it happens (never reconstructed).
//!
//! Each [`Step`] has a stable [`Rule`] id, one sentence of explanation and the equations, as
//! `Expr`s. Printers and templates decide how steps look; this module only records them.

use crate::expr::Expr;
use serde::Serialize;

/// The stable identifiers of derivation rules.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Rule {
    /// Sum of forces = mass × acceleration.
    NewtonSecondLaw,
    /// Sum of moments about the pivot = moment of inertia × angular acceleration.
    MomentBalance,
    /// Lagrange's equation from kinetic and potential energy.
    Lagrange,
    /// First-order Taylor expansion about the equilibrium.
    SmallAngle,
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
            Rule::SmallAngle => "small-angle",
            Rule::EquationOfMotion => "equation-of-motion",
            Rule::StandardForm => "standard-form",
            Rule::NaturalFrequency => "natural-frequency",
            Rule::ForcingAmplitude => "forcing-amplitude",
            Rule::DampingRatio => "damping-ratio",
            Rule::DampedFrequency => "damped-frequency",
            Rule::SteadyState => "steady-state",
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
            Rule::Numeric => "numeric",
            Rule::Check => "check",
        }
    }
}

/// `lhs = rhs`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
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
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Stage {
    /// The model's own equations (balance, approximation, standard form).
    Model,
    /// The textbook's general symbolic solution.
    General,
    /// The file's numbers.
    Numeric,
}

/// One recorded step.
#[derive(Clone, Debug, Serialize)]
pub struct Step {
    /// The rule applied.
    pub rule: Rule,
    /// General or numeric.
    pub stage: Stage,
    /// One sentence of explanation.
    pub text: String,
    /// The equations this step produced.
    pub equations: Vec<Equation>,
    /// The module's equation numbers this step corresponds to, e.g. "(12)".
    pub cites: Option<&'static str>,
    /// A condition under which the step holds, e.g. `omega != omega_n`.
    pub condition: Option<String>,
}

/// The log of steps, in the order they happened.
#[derive(Clone, Debug, Default, Serialize)]
#[serde(transparent)]
pub struct StepLog {
    steps: Vec<Step>,
    #[serde(skip)]
    stage: Option<Stage>,
    #[serde(skip)]
    condition: Option<String>,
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
    pub fn set_condition(&mut self, condition: Option<String>) {
        self.condition = condition;
    }

    /// Records a step.
    pub fn push(&mut self, rule: Rule, text: impl Into<String>, equations: Vec<Equation>) {
        self.push_cited(rule, text, equations, None);
    }

    /// Records a step that corresponds to numbered equations of the module.
    pub fn push_cited(
        &mut self,
        rule: Rule,
        text: impl Into<String>,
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

//! What kind of system a derivation describes, for its pictures: the page's animation and the
//! worked example's sketch draw the same [`Sketch`].
//!
//! The file's `sketch` key decides when it is given. Otherwise the kind is inferred from the
//! derivation, never from labels or names:
//!
//! - a **rotation** is a pendulum when gravity acts on it (a balance term, the potential or a
//!   generalised force uses an acceleration parameter such as `g`), a torsional disk on a
//!   shaft otherwise;
//! - a **translation** is base-excited or driven by a rotating unbalance when
//!   [`super::ratios`] recognised it as such (its displacement transmissibility or normalised
//!   amplitude), base-excited too when it has a prescribed motion the ratios could not use;
//!   otherwise a mass hanging from a vertical spring when gravity acts on it, and a mass
//!   sliding on a horizontal spring when not.
//!
//! The damper is drawn when the equation of motion has a velocity term, and a pendulum's
//! spring when its stiffness has a part that gravity does not give (`k a^2` beside `m g l`).

use super::{Derivation, RatioKind};
use crate::expr::Symbol;
use crate::model::{Model, Motion, System, SystemKind};
use crate::units::Dimension;

/// The picture of a system.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Sketch {
    /// The kind of system.
    pub kind: SystemKind,
    /// True when the equation of motion has a damping term: a damper is drawn.
    pub damper: bool,
    /// True when the stiffness has a term without gravity: a pendulum's spring is drawn (the
    /// other kinds always have one).
    pub spring: bool,
    /// True when gravity acts on the system (a term uses an acceleration parameter): for a
    /// hanging mass the static equilibrium is marked.
    pub gravity: bool,
    /// True when the file's `sketch` key chose the kind (false: inferred).
    pub given: bool,
}

/// The picture of a derivation's system.
pub fn sketch(d: &Derivation) -> Sketch {
    let damper = !d.eom.damping.is_zero();
    let accelerations = accelerations(&d.model);
    let uses_gravity = |e: &crate::expr::Expr| {
        let used = e.symbols();
        accelerations.iter().any(|g| used.contains(g))
    };
    let gravity = gravity_terms(&d.model).into_iter().any(uses_gravity);
    let spring = d
        .eom
        .stiffness
        .expand()
        .terms()
        .iter()
        .any(|t| !t.is_zero() && !uses_gravity(t));
    if let Some(kind) = d.model.sketch {
        return Sketch {
            kind,
            damper,
            spring,
            gravity,
            given: true,
        };
    }
    let kind = match d.model.coordinate.motion {
        Motion::Rotation if gravity => SystemKind::Pendulum,
        Motion::Rotation => SystemKind::TorsionalDisk,
        Motion::Translation => {
            let ratio = d
                .ratios
                .as_ref()
                .and_then(|r| r.quantities.first())
                .map(|q| q.kind);
            match ratio {
                Some(RatioKind::NormalisedAmplitude) => SystemKind::RotatingUnbalance,
                Some(_) => SystemKind::BaseExcited,
                None if !d.model.prescribed.is_empty() => SystemKind::BaseExcited,
                None if gravity => SystemKind::VerticalSpringMass,
                None => SystemKind::HorizontalSpringMass,
            }
        }
    };
    Sketch {
        kind,
        damper,
        spring,
        gravity,
        given: false,
    }
}

/// The parameters that stand for gravity: those with the dimension of an acceleration (`g`,
/// L T^-2) and those whose values use one (a weight `W = m*g`), in file order (a value uses
/// earlier parameters only).
fn accelerations(m: &Model) -> Vec<Symbol> {
    let acceleration = Dimension::new(0, 1, -2);
    let mut out: Vec<Symbol> = Vec::new();
    for p in &m.parameters {
        let uses = p.written.as_ref().is_some_and(|w| {
            let used = w.symbols();
            out.iter().any(|g| used.contains(g))
        });
        if p.dimension == acceleration || uses {
            out.push(Symbol::new(&p.name));
        }
    }
    out
}

/// The expressions in which gravity acts when it acts on the system: the balance terms, or
/// the potential energy and the generalised forces (not the inertia or the kinetic energy).
fn gravity_terms(m: &Model) -> Vec<&crate::expr::Expr> {
    match &m.system {
        System::Balance { terms, .. } => terms.iter().map(|t| &t.expr).collect(),
        System::Energy {
            potential, forces, ..
        } => std::iter::once(potential)
            .chain(forces)
            .map(|t| &t.expr)
            .collect(),
    }
}

//! The names of the rows of the Lagrange step: each partial derivative of an energy is a row
//! whose left side is a symbol named for it (`dT/dtheta'`, `d/dt(dT/dtheta')`), which the
//! text output prints as it is and the LaTeX and MathML outputs set as `∂T/∂θ̇`. The names are
//! made and read here only.

/// A partial derivative in Lagrange's equation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Partial {
    /// The energy: `T` (kinetic), `V` (potential) or `D` (Rayleigh's dissipation function).
    pub energy: char,
    /// With respect to the velocity `q'` rather than the coordinate `q`.
    pub velocity: bool,
    /// Its time derivative, `d/dt(…)`.
    pub time_derivative: bool,
}

impl Partial {
    /// `∂T/∂q'`, `d/dt(∂T/∂q')`, `∂T/∂q`, `∂V/∂q`, `∂D/∂q'`: every row the step has, in order.
    pub const ALL: [Partial; 5] = [
        Partial::of('T', true, false),
        Partial::of('T', true, true),
        Partial::of('T', false, false),
        Partial::of('V', false, false),
        Partial::of('D', true, false),
    ];

    const fn of(energy: char, velocity: bool, time_derivative: bool) -> Partial {
        Partial {
            energy,
            velocity,
            time_derivative,
        }
    }

    /// `∂T/∂q'`.
    pub const KINETIC_VELOCITY: Partial = Partial::ALL[0];
    /// `d/dt(∂T/∂q')`.
    pub const KINETIC_RATE: Partial = Partial::ALL[1];
    /// `∂T/∂q`.
    pub const KINETIC_COORDINATE: Partial = Partial::ALL[2];
    /// `∂V/∂q`.
    pub const POTENTIAL: Partial = Partial::ALL[3];
    /// `∂D/∂q'`.
    pub const DISSIPATION: Partial = Partial::ALL[4];

    /// The name of its row for the coordinate `q`: `dT/dq'`, `d/dt(dT/dq')`.
    pub fn name(self, q: &str) -> String {
        let prime = if self.velocity { "'" } else { "" };
        let partial = format!("d{}/d{q}{prime}", self.energy);
        if self.time_derivative {
            format!("d/dt({partial})")
        } else {
            partial
        }
    }

    /// The partial derivative a row's name stands for, for the coordinate `q`.
    pub fn named(name: &str, q: &str) -> Option<Partial> {
        Partial::ALL.into_iter().find(|p| p.name(q) == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_read_back() {
        assert_eq!(Partial::KINETIC_RATE.name("theta"), "d/dt(dT/dtheta')");
        assert_eq!(Partial::POTENTIAL.name("x"), "dV/dx");
        for p in Partial::ALL {
            assert_eq!(Partial::named(&p.name("x"), "x"), Some(p));
        }
        assert_eq!(Partial::named("dT/dy", "x"), None);
    }
}

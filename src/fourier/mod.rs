//! Standard periodic waveforms and their Fourier series, with exact coefficients.
//!
//! A waveform of peak value `A` and period `T` (`omega_0 = 2 pi / T`) is one of
//!
//! - `square`: `A` on `0 < t < T/2`, `-A` on `T/2 < t < T`;
//!   `(4 A / pi) sum_{n odd} sin(n omega_0 t) / n`;
//! - `triangle`: `4 A t / T` on `-T/4 <= t <= T/4` and `2 A - 4 A t / T` on `T/4 <= t <= 3T/4`
//!   (0 at `t = 0`, rising to `A` at `T/4`);
//!   `(8 A / pi^2) sum_{n odd} (-1)^((n-1)/2) sin(n omega_0 t) / n^2`;
//! - `sawtooth`: `2 A t / T` on `-T/2 < t < T/2` (rising through 0 at `t = 0`, dropping from
//!   `A` to `-A` at `t = T/2`); `(2 A / pi) sum_{n >= 1} (-1)^(n+1) sin(n omega_0 t) / n`.
//!
//! Each is odd with zero mean, so its series has sines only. `harmonics` counts the nonzero
//! terms kept: the harmonic indices are the first `harmonics` odd numbers for the square and
//! triangle waves, `1..=harmonics` for the sawtooth.
//!
//! **Invariant:** this module knows nothing of models, units or steps; it writes `Expr`s (the
//! coefficients are rationals times powers of pi, exactly) and evaluates the waveform itself
//! in `f64` for plots and tests.

use crate::expr::Expr;

/// A standard periodic waveform.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Waveform {
    /// `+A` on the first half period, `-A` on the second.
    Square,
    /// A symmetric triangle through 0 at `t = 0`, peak `A` at `T/4`.
    Triangle,
    /// A ramp from `-A` to `A` over one period, through 0 at `t = 0`.
    Sawtooth,
}

impl Waveform {
    /// The names a file may write, in this order.
    pub const NAMES: [&'static str; 3] = ["square", "triangle", "sawtooth"];

    /// The waveform named `name`, if any.
    pub fn from_name(name: &str) -> Option<Waveform> {
        match name {
            "square" => Some(Waveform::Square),
            "triangle" => Some(Waveform::Triangle),
            "sawtooth" => Some(Waveform::Sawtooth),
            _ => None,
        }
    }

    /// The name, as a file writes it.
    pub fn name(self) -> &'static str {
        match self {
            Waveform::Square => "square",
            Waveform::Triangle => "triangle",
            Waveform::Sawtooth => "sawtooth",
        }
    }

    /// The index of nonzero term number `k` (from 0): `2k + 1`, or `k + 1` for the sawtooth.
    pub fn index(self, k: u32) -> u32 {
        match self {
            Waveform::Square | Waveform::Triangle => 2 * k + 1,
            Waveform::Sawtooth => k + 1,
        }
    }

    /// The indices of the first `count` nonzero terms.
    pub fn indices(self, count: u32) -> Vec<u32> {
        (0..count).map(|k| self.index(k)).collect()
    }

    /// `b_n / A`, exactly: the sine coefficient of harmonic `n` for a unit peak value (0 for
    /// the even harmonics of the square and triangle waves).
    pub fn unit_coefficient(self, n: u32) -> Expr {
        let n = i64::from(n);
        match self {
            Waveform::Square if n % 2 == 1 => {
                Expr::mul([Expr::ratio(4, n), Expr::powi(&Expr::pi(), -1)])
            }
            Waveform::Triangle if n % 2 == 1 => {
                let sign = if (n - 1) / 2 % 2 == 0 { 1 } else { -1 };
                Expr::mul([Expr::ratio(8 * sign, n * n), Expr::powi(&Expr::pi(), -2)])
            }
            Waveform::Sawtooth => {
                let sign = if n % 2 == 1 { 2 } else { -2 };
                Expr::mul([Expr::ratio(sign, n), Expr::powi(&Expr::pi(), -1)])
            }
            _ => Expr::zero(),
        }
    }

    /// `b_n / A` as a formula in the harmonic index `n` (a symbol), for the step's sentence,
    /// valid for the indices the waveform keeps (odd `n` for the square and triangle waves).
    pub fn coefficient_formula(self, n: &Expr) -> Expr {
        let inv_pi = |k: i64| Expr::powi(&Expr::pi(), -k);
        match self {
            Waveform::Square => Expr::mul([Expr::int(4), inv_pi(1), Expr::powi(n, -1)]),
            Waveform::Triangle => Expr::mul([
                Expr::int(8),
                inv_pi(2),
                Expr::powi(n, -2),
                Expr::pow(
                    Expr::int(-1),
                    Expr::mul([Expr::ratio(1, 2), Expr::sub(n, &Expr::one())]),
                ),
            ]),
            Waveform::Sawtooth => Expr::mul([
                Expr::int(2),
                inv_pi(1),
                Expr::powi(n, -1),
                Expr::pow(Expr::int(-1), Expr::add([n.clone(), Expr::one()])),
            ]),
        }
    }

    /// The waveform of unit peak value at the phase `s = t / T` (any real number), in `f64`:
    /// the exact waveform the series converges to (at a jump, the mean of the two sides).
    pub fn unit_value(self, s: f64) -> f64 {
        let s = s - s.floor(); // in [0, 1)
        match self {
            Waveform::Square => {
                if s == 0.0 || s == 0.5 {
                    0.0
                } else if s < 0.5 {
                    1.0
                } else {
                    -1.0
                }
            }
            Waveform::Triangle => {
                if s <= 0.25 {
                    4.0 * s
                } else if s <= 0.75 {
                    2.0 - 4.0 * s
                } else {
                    4.0 * s - 4.0
                }
            }
            Waveform::Sawtooth => {
                if s == 0.5 {
                    0.0
                } else if s < 0.5 {
                    2.0 * s
                } else {
                    2.0 * s - 2.0
                }
            }
        }
    }

    /// The pieces of one period for the definition in the step: `(value, from, to)` with the
    /// value a function of `t`, for a peak value `a` and period `period`.
    pub fn pieces(self, a: &Expr, period: &Expr) -> Vec<(Expr, Expr, Expr)> {
        let t = Expr::time();
        let frac = |n: i64, d: i64| Expr::mul([Expr::ratio(n, d), period.clone()]);
        let ramp = |k: i64| Expr::mul([Expr::int(k), a.clone(), t.clone(), Expr::powi(period, -1)]);
        match self {
            Waveform::Square => vec![
                (a.clone(), Expr::zero(), frac(1, 2)),
                (Expr::neg(a), frac(1, 2), period.clone()),
            ],
            Waveform::Triangle => vec![
                (ramp(4), frac(-1, 4), frac(1, 4)),
                (
                    Expr::sub(&Expr::mul([Expr::int(2), a.clone()]), &ramp(4)),
                    frac(1, 4),
                    frac(3, 4),
                ),
            ],
            Waveform::Sawtooth => vec![(ramp(2), frac(-1, 2), frac(1, 2))],
        }
    }
}

/// One kept term of a series: `coefficient * sin(frequency * t)`.
#[derive(Clone, Debug)]
pub struct SeriesTerm {
    /// The harmonic index `n`.
    pub n: u32,
    /// `b_n`, exact, in the amplitude's parameters.
    pub coefficient: Expr,
    /// `n omega_0 = 2 pi n / T`, in the period's parameters.
    pub frequency: Expr,
}

impl SeriesTerm {
    /// `b_n sin(n omega_0 t)`.
    pub fn expr(&self) -> Expr {
        Expr::mul([
            self.coefficient.clone(),
            Expr::sin(Expr::mul([self.frequency.clone(), Expr::time()])),
        ])
    }
}

/// `omega_0 = 2 pi / T`.
pub fn fundamental(period: &Expr) -> Expr {
    Expr::mul([Expr::int(2), Expr::pi(), Expr::powi(period, -1)])
}

/// The first `count` nonzero terms of the series of `waveform` with peak value `amplitude`
/// and period `period`.
pub fn series(waveform: Waveform, amplitude: &Expr, period: &Expr, count: u32) -> Vec<SeriesTerm> {
    let w0 = fundamental(period);
    waveform
        .indices(count)
        .into_iter()
        .map(|n| SeriesTerm {
            n,
            coefficient: Expr::mul([waveform.unit_coefficient(n), amplitude.clone()]),
            frequency: Expr::mul([Expr::int(i64::from(n)), w0.clone()]),
        })
        .collect()
}

/// The sum of the terms.
pub fn sum(terms: &[SeriesTerm]) -> Expr {
    Expr::add(terms.iter().map(SeriesTerm::expr).collect::<Vec<_>>())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    fn f(e: &Expr) -> f64 {
        e.eval_f64(&BTreeMap::new()).unwrap()
    }

    /// `b_n = 2 ∫_0^1 w(s) sin(2 pi n s) ds` by the midpoint rule, for a unit period.
    fn quadrature(w: Waveform, n: u32) -> f64 {
        let m = 200_000;
        let h = 1.0 / f64::from(m);
        (0..m)
            .map(|i| {
                let s = (f64::from(i) + 0.5) * h;
                w.unit_value(s) * (std::f64::consts::TAU * f64::from(n) * s).sin()
            })
            .sum::<f64>()
            * 2.0
            * h
    }

    #[test]
    fn coefficients_match_quadrature() {
        for w in [Waveform::Square, Waveform::Triangle, Waveform::Sawtooth] {
            for n in 1..=8 {
                let exact = f(&w.unit_coefficient(n));
                let q = quadrature(w, n);
                assert!((exact - q).abs() < 1e-6, "{w:?} n={n}: {exact} vs {q}");
            }
        }
    }

    #[test]
    fn the_formula_gives_the_coefficients() {
        for w in [Waveform::Square, Waveform::Triangle, Waveform::Sawtooth] {
            for n in w.indices(6) {
                let sym = Expr::var("n");
                let values: BTreeMap<_, _> =
                    [(crate::expr::Symbol::new("n"), Expr::int(i64::from(n)))].into();
                let formula = w.coefficient_formula(&sym).subs(&values);
                assert_eq!(formula, w.unit_coefficient(n), "{w:?} n={n}");
            }
        }
    }
}

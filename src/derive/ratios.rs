//! The dimensionless quantities that base-excitation and rotating-unbalance problems ask
//! for, as functions of the frequency ratio `r = omega/omega_n` and the damping ratio `zeta`:
//! the displacement transmissibility `X/Y`, the force transmissibility `F_T/(k Y)` and the
//! normalised amplitude `m X/(m0 e)`.
//!
//! They are recognised from the equation's structure, never from labels:
//!
//! - **base excitation**: the file has one prescribed motion `y` with a harmonic at the
//!   driving frequency and no term of the file depends on `t` except through it, so the
//!   forcing is the base motion acting through the connecting elements;
//! - **unbalance**: the forcing's amplitude at the driving frequency `omega` is `C omega^2`
//!   with `C` free of `omega`.
//!
//! Each quantity is the modulus of a ratio of complex amplitudes at `s = i omega`: the
//! equation `a q'' + b q' + c q = F(t)` gives the steady state `Q = F / E(i omega)` with
//! `E(s) = a s^2 + b s + c`, the forcing over the base motion's amplitude is read off the
//! forcing's own cosine and sine coefficients, and the transmitted force is the sum of the
//! terms that contain `y`, linear in `q`, `y` and their derivatives. Every part is a
//! polynomial in `omega`, made dimensionless term by term with `omega = r omega_n`,
//! `omega_n^2 = c/a` and `omega_n = b/(2 a zeta)`; nothing here is a textbook formula.

use crate::expr::{Expr, Symbol};
use crate::model::{Model, System};
use crate::sentence;
use crate::solve::steady;
use crate::steps::{Equation, Formula, Op, Rule, StepLog};
use std::collections::BTreeMap;

/// Which quantity a [`FrequencyRatio`] is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RatioKind {
    /// `X/Y`: the response amplitude over the base motion's.
    DisplacementTransmissibility,
    /// `F_T/(k Y)`: the amplitude of the force transmitted to the base over the stiffness
    /// times the base motion's amplitude.
    ForceTransmissibility,
    /// `m X/(m0 e)`: the response amplitude times the inertia over the factor `C` of the
    /// forcing amplitude `C omega^2`.
    NormalisedAmplitude,
}

/// One dimensionless steady-state quantity as a function of `r` (and `zeta`).
#[derive(Clone, Debug)]
pub struct FrequencyRatio {
    /// Which quantity.
    pub kind: RatioKind,
    /// Its name as an expression, e.g. `X/Y` or `F_T/(k Y)`.
    pub name: Expr,
    /// The exact formula in `r`, `zeta` (absent without damping) and, where the system's
    /// structure leaves one, ratios of parameters.
    pub formula: Expr,
    /// The value at the file's numbers.
    pub value: Option<f64>,
}

/// The frequency ratios of a derivation, the driving frequency and the lag.
#[derive(Clone, Debug)]
pub struct FrequencyRatios {
    /// The driving frequency (a parameter).
    pub frequency: Expr,
    /// `r = omega/omega_n` at the file's numbers.
    pub ratio: Option<f64>,
    /// The quantities, in the order above.
    pub quantities: Vec<FrequencyRatio>,
    /// The lag of the steady state behind the base motion or the unbalance force, in
    /// radians in `(-pi, pi]`, from the phases of the steady-state contract
    /// (`q_ss = X cos(omega t - phi)`), at the file's numbers of a damped system.
    pub lag: Option<f64>,
    /// What the lag is behind: `"base motion"` or `"unbalance force"`.
    pub behind: &'static str,
}

/// A complex amplitude as exact real and imaginary parts.
#[derive(Clone, Debug)]
struct Complex {
    re: Expr,
    im: Expr,
}

impl Complex {
    fn mul(&self, o: &Complex) -> Complex {
        Complex {
            re: Expr::sub(
                &Expr::mul([self.re.clone(), o.re.clone()]),
                &Expr::mul([self.im.clone(), o.im.clone()]),
            )
            .expand(),
            im: Expr::add([
                Expr::mul([self.re.clone(), o.im.clone()]),
                Expr::mul([self.im.clone(), o.re.clone()]),
            ])
            .expand(),
        }
    }

    fn add(&self, o: &Complex) -> Complex {
        Complex {
            re: Expr::add([self.re.clone(), o.re.clone()]).expand(),
            im: Expr::add([self.im.clone(), o.im.clone()]).expand(),
        }
    }

    /// `sum_j p_j (i w)^j`.
    fn polynomial_at(coeffs: &[Expr], w: &Expr) -> Complex {
        let (mut re, mut im) = (Vec::new(), Vec::new());
        for (j, p) in coeffs.iter().enumerate() {
            let term = Expr::mul([p.clone(), Expr::powi(w, j as i64)]);
            match j % 4 {
                0 => re.push(term),
                1 => im.push(term),
                2 => re.push(Expr::neg(&term)),
                _ => im.push(Expr::neg(&term)),
            }
        }
        Complex {
            re: Expr::add(re).expand(),
            im: Expr::add(im).expand(),
        }
    }
}

/// The dimensionless form of a polynomial `p` in the driving frequency `w` divided by
/// `scale`: each `p_j w^j` becomes `p_j omega_n^j r^j / scale` with `omega_n^2 = c/a` and,
/// for odd `j` with damping, `omega_n = b/(2 a zeta)`. `None` if `p` is not a polynomial in
/// `w` or a term keeps `w`.
fn dimensionless(p: &Expr, scale: &Expr, w: &Symbol, abc: &[Expr; 3]) -> Option<Expr> {
    let [a, b, c] = abc;
    let poly = p.expand().polynomial_in(w).ok()?;
    let wn2 = Expr::div(c, a);
    let (r, zeta) = (Expr::var("r"), Expr::var("zeta"));
    let mut terms = Vec::new();
    for (&j, coeff) in &poly.coeffs {
        let j = i64::from(j);
        let omega_n_power = if j % 2 == 0 || b.is_identically_zero() {
            Expr::pow(wn2.clone(), Expr::ratio(j, 2))
        } else {
            Expr::mul([
                Expr::pow(wn2.clone(), Expr::ratio(j + 1, 2)),
                Expr::div(&Expr::mul([Expr::int(2), a.clone(), zeta.clone()]), b),
            ])
        };
        let factor = Expr::div(&Expr::mul([coeff.clone(), omega_n_power]), scale).together();
        terms.push(Expr::mul([factor, Expr::powi(&r, j)]));
    }
    let out = Expr::add(terms);
    (!out.contains(w)).then_some(out)
}

/// `|n| / |e|` in dimensionless form: `sqrt(n_re^2 + n_im^2) / sqrt(e_re^2 + e_im^2)` with
/// `n` divided by `scale` and `e` by `c`.
fn modulus_ratio(
    n: &Complex,
    scale: &Expr,
    e: &Complex,
    w: &Symbol,
    abc: &[Expr; 3],
) -> Option<Expr> {
    let squares = |z: &Complex, s: &Expr| -> Option<Expr> {
        let re = dimensionless(&z.re, s, w, abc)?;
        let im = dimensionless(&z.im, s, w, abc)?;
        Some(Expr::add([Expr::powi(&re, 2), Expr::powi(&im, 2)]))
    };
    let top = squares(n, scale)?;
    let bottom = squares(e, &abc[2])?;
    Some(Expr::div(
        &sqrt_nonnegative(&top),
        &sqrt_nonnegative(&bottom),
    ))
}

/// `sqrt(e)` with the even powers of `r` and `zeta` (both non-negative by definition) that
/// divide every term of `e` taken out: `sqrt(4 r^6 zeta^2 + r^4) = r^2 sqrt(4 r^2 zeta^2 + 1)`.
fn sqrt_nonnegative(e: &Expr) -> Expr {
    let expanded = e.expand();
    let mut outside = Vec::new();
    let mut inside = e.clone();
    for name in ["r", "zeta"] {
        let s = Symbol::new(name);
        let Ok(p) = expanded.polynomial_in(&s) else {
            continue;
        };
        let Some(&low) = p.coeffs.keys().next() else {
            continue;
        };
        let even = i64::from(low / 2 * 2);
        if even > 0 {
            let power = Expr::powi(&Expr::sym(s), even);
            inside = Expr::div(&inside, &power).expand();
            outside.push(Expr::powi(&Expr::sym(Symbol::new(name)), even / 2));
        }
    }
    outside.push(Expr::sqrt(inside));
    Expr::mul(outside)
}

/// `|c|` for a coefficient that is a product (a negative form loses its sign), else
/// `sqrt(c^2)`.
fn magnitude(c: &Expr) -> Expr {
    if c.is_negative_form() {
        Expr::neg(c)
    } else {
        c.clone()
    }
}

/// The amplitude `sqrt(a^2 + b^2)` of `a cos + b sin`, as the coefficient itself when the
/// other is zero.
fn amplitude(a: &Expr, b: &Expr) -> Expr {
    if a.is_zero() {
        magnitude(b)
    } else if b.is_zero() {
        magnitude(a)
    } else {
        Expr::sqrt(Expr::add([Expr::powi(a, 2), Expr::powi(b, 2)]))
    }
}

/// The phase `psi` of `a cos + b sin = A cos(w t - psi)` with the file's numbers.
fn phase_at(a: &Expr, b: &Expr, env: &BTreeMap<Symbol, f64>) -> Option<f64> {
    let (a, b) = (a.eval_f64(env).ok()?, b.eval_f64(env).ok()?);
    Some(steady::phase(a, b))
}

/// True if `e` mentions the time other than through a prescribed motion.
fn mentions_time(e: &Expr) -> bool {
    e.contains_where(&|s: &Symbol| s.is_time())
}

/// The inputs of [`frequency_ratios`]: the collected equation `a q'' + b q' + c q = F(t)`.
pub struct Equation3<'a> {
    /// `a`, `b`, `c`.
    pub abc: [Expr; 3],
    /// `F(t)`.
    pub forcing: &'a Expr,
}

/// The frequency ratios of a base-excited or unbalance-driven system, recording the step
/// `frequency-ratio`; `None` (and no step) for any other forcing.
///
/// `values` are the file's exact values (absent when a parameter has none), `omega_n` and
/// `zeta` their numbers, and `steady` the phase `phi` of the numeric steady state at the
/// driving frequency.
pub fn frequency_ratios(
    model: &Model,
    eq: &Equation3,
    numbers: Option<(&BTreeMap<Symbol, Expr>, f64, f64)>,
    steady_phase: Option<f64>,
    log: &mut StepLog,
) -> Option<FrequencyRatios> {
    let [a, b, c] = &eq.abc;
    if model.parameters.iter().any(|p| p.name == "r") {
        return None;
    }
    // One driving frequency, a parameter.
    let harmonics: Vec<steady::Harmonic> = steady::steady_state(eq.forcing)
        .harmonics
        .into_iter()
        .filter(|h| !h.frequency.is_zero())
        .collect();
    let [drive] = harmonics.as_slice() else {
        return None;
    };
    let w = drive.frequency.as_sym()?.clone();
    let wx = Expr::sym(w.clone());
    let e = Complex::polynomial_at(&[c.clone(), b.clone(), a.clone()], &wx);
    // The forcing's complex amplitude: fa cos + fb sin = Re[(fa - i fb) e^(i w t)].
    let forcing = Complex {
        re: drive.cos_coefficient.clone(),
        im: Expr::neg(&drive.sin_coefficient),
    };
    let (r, zeta) = (Expr::var("r"), Expr::var("zeta"));
    let x = Expr::var("X");
    let mut quantities = Vec::new();
    let behind;
    let reference_phase;
    let text;
    let mut connection = Vec::new();
    if let [motion] = model.prescribed.as_slice() {
        // Base excitation: the forcing comes from the prescribed motion alone.
        if model.system.terms().iter().any(|t| mentions_time(&t.expr)) {
            return None;
        }
        let base = steady::steady_state(&motion.expr)
            .harmonics
            .into_iter()
            .find(|h| h.frequency == drive.frequency)?;
        let (ya, yb) = (&base.cos_coefficient, &base.sin_coefficient);
        // (fa - i fb) / (ya - i yb) = (fa - i fb)(ya + i yb) / (ya^2 + yb^2).
        let y2 = Expr::add([Expr::powi(ya, 2), Expr::powi(yb, 2)]);
        let per_base = forcing.mul(&Complex {
            re: Expr::div(ya, &y2),
            im: Expr::div(yb, &y2),
        });
        let per_base = Complex {
            re: per_base.re.together(),
            im: per_base.im.together(),
        };
        let y_amp = amplitude(ya, yb);
        let transmissibility = modulus_ratio(&per_base, c, &e, &w, &eq.abc)?;
        quantities.push(FrequencyRatio {
            kind: RatioKind::DisplacementTransmissibility,
            name: Expr::div(&x, &y_amp),
            formula: transmissibility,
            value: None,
        });
        // The transmitted force: the terms that contain the prescribed motion, linear in
        // the coordinate, the motion and their derivatives, evaluated on the steady state.
        if let Some((u, v, labels)) = transmitted(model, &motion.name) {
            connection = labels;
            // T = U(s) Q + V(s) Y with Q = F/E: T/Y = (U F/Y + V E)/E.
            let n = Complex::polynomial_at(&u, &wx)
                .mul(&per_base)
                .add(&Complex::polynomial_at(&v, &wx).mul(&e));
            let scale = Expr::mul([c.clone(), c.clone()]);
            if let Some(f) = modulus_ratio(&n, &scale, &e, &w, &eq.abc) {
                quantities.push(FrequencyRatio {
                    kind: RatioKind::ForceTransmissibility,
                    name: Expr::div(&Expr::var("F_T"), &Expr::mul([c.clone(), y_amp.clone()])),
                    formula: f,
                    value: None,
                });
            }
        }
        behind = "base motion";
        reference_phase = (base.cos_coefficient.clone(), base.sin_coefficient.clone());
        text = sentence![
            "The forcing comes only from the prescribed motion ",
            Formula::rel(Expr::var(&motion.name), Op::Eq, &motion.expr),
            ", so the steady-state amplitude over the base's, ",
            quantities[0].name.clone(),
            ", is the displacement transmissibility",
        ];
    } else if model.prescribed.is_empty() {
        // Unbalance: the forcing amplitude at w is C w^2 with C free of w.
        let w2 = Expr::powi(&wx, 2);
        let (ca, cb) = (
            Expr::div(&drive.cos_coefficient, &w2).together(),
            Expr::div(&drive.sin_coefficient, &w2).together(),
        );
        if ca.contains(&w) || cb.contains(&w) {
            return None;
        }
        let big_c = amplitude(&ca, &cb);
        // a X / C = |a F / C| / |E|.
        let n = Complex {
            re: Expr::div(&Expr::mul([a.clone(), forcing.re.clone()]), &big_c).expand(),
            im: Expr::div(&Expr::mul([a.clone(), forcing.im.clone()]), &big_c).expand(),
        };
        let formula = modulus_ratio(&n, c, &e, &w, &eq.abc)?;
        let name = Expr::div(&Expr::mul([a.clone(), x.clone()]), &big_c);
        behind = "unbalance force";
        reference_phase = (drive.cos_coefficient.clone(), drive.sin_coefficient.clone());
        text = sentence![
            "The forcing amplitude at the driving frequency is ",
            Expr::mul([big_c.clone(), w2]),
            ", which grows with the square of ",
            wx.clone(),
            ", so the steady-state amplitude is normalised as ",
            name.clone(),
        ];
        quantities.push(FrequencyRatio {
            kind: RatioKind::NormalisedAmplitude,
            name,
            formula,
            value: None,
        });
    } else {
        return None;
    }

    // With the numbers.
    let mut ratio = None;
    let mut lag = None;
    if let Some((values, omega_n, zeta_value)) = numbers {
        let mut env: BTreeMap<Symbol, f64> = values
            .iter()
            .filter_map(|(s, v)| Some((s.clone(), v.to_f64()?)))
            .collect();
        let rv = env.get(&w).map(|wv| wv / omega_n);
        if let Some(rv) = rv {
            env.insert(Symbol::new("r"), rv);
            env.insert(Symbol::new("zeta"), zeta_value);
            for q in &mut quantities {
                q.value = q.formula.eval_f64(&env).ok().filter(|v| v.is_finite());
            }
        }
        ratio = rv;
        let psi = phase_at(&reference_phase.0, &reference_phase.1, &env);
        lag = match (steady_phase, psi) {
            (Some(phi), Some(psi)) if !b.is_identically_zero() => {
                Some(super::damping::lag_degrees(phi - psi).to_radians())
            }
            _ => None,
        };
    }

    // The step.
    let mut text = text;
    if quantities.len() > 1 {
        text = text.and("; the force that the ");
        for (i, label) in connection.iter().enumerate() {
            if i > 0 {
                text = text.and(if i + 1 == connection.len() {
                    " and "
                } else {
                    ", "
                });
            }
            text = text.and(crate::steps::Inline::Name(label.clone()));
        }
        text = text.and(if connection.len() == 1 {
            " passes"
        } else {
            " pass"
        });
        text = text.and(" to the base, over the stiffness times the base amplitude, ");
        text = text
            .and(quantities[1].name.clone())
            .and(", is the force transmissibility");
    }
    text = text.and(". In the frequency ratio ").and(Formula::rel(
        &r,
        Op::Eq,
        Expr::div(&wx, &Expr::var("omega_n")),
    ));
    if !b.is_identically_zero() {
        text = text.and(" and the damping ratio ").and(zeta.clone());
    }
    text = text
        .and(", the steady state of the equation of motion at ")
        .and(wx.clone());
    text = text.and(" gives the formulas below");
    if let Some(rv) = ratio {
        text = text
            .and("; with the numbers, ")
            .and(Formula::rel(&r, Op::Approx, rv));
        for q in &quantities {
            if let Some(v) = q.value {
                text = text
                    .and(", ")
                    .and(Formula::rel(q.name.clone(), Op::Approx, v));
            }
        }
        if let Some(lag) = lag {
            text = text
                .and(", and the steady state lags the ")
                .and(behind)
                .and(" by ")
                .and(Formula::rel(Expr::var("theta"), Op::Approx, lag))
                .and(" rad (")
                .and(Formula::rel(
                    Expr::var("theta"),
                    Op::Approx,
                    lag.to_degrees(),
                ))
                .and("°)");
        }
    }
    let eqs = quantities
        .iter()
        .map(|q| Equation::new(q.name.clone(), q.formula.clone()))
        .collect();
    log.push(Rule::FrequencyRatio, text.and("."), eqs);
    Some(FrequencyRatios {
        frequency: wx,
        ratio,
        quantities,
        lag,
        behind,
    })
}

/// The coefficients `U_j` and `V_j` of the transmitted force `T = sum U_j q^(j) + V_j y^(j)`:
/// the sum of the balance's terms that contain the prescribed motion `y`, when it is linear
/// with constant coefficients. `None` for energies or a nonlinear connection.
fn transmitted(model: &Model, motion: &str) -> Option<(Vec<Expr>, Vec<Expr>, Vec<String>)> {
    let System::Balance { terms, .. } = &model.system else {
        return None;
    };
    let is_motion = |s: &Symbol| s.name() == motion;
    let labels = terms
        .iter()
        .filter(|t| t.expr.contains_where(&is_motion))
        .map(|t| t.label.clone())
        .collect();
    let t = Expr::add(
        terms
            .iter()
            .filter(|t| t.expr.contains_where(&is_motion))
            .map(|t| t.expr.clone())
            .collect::<Vec<_>>(),
    );
    let q = &model.coordinate;
    let mut u = Vec::new();
    let mut v = Vec::new();
    let mut rebuilt = Vec::new();
    for j in 0..=2u8 {
        let qj = q.symbol_with(j);
        let yj = Symbol::with_primes(motion, j);
        let (du, dv) = (t.diff(&qj).ok()?, t.diff(&yj).ok()?);
        for d in [&du, &dv] {
            if d.contains_where(&|s: &Symbol| s.name() == q.symbol || is_motion(s) || s.is_time()) {
                return None;
            }
        }
        rebuilt.push(Expr::mul([du.clone(), Expr::sym(qj)]));
        rebuilt.push(Expr::mul([dv.clone(), Expr::sym(yj)]));
        u.push(du);
        v.push(dv);
    }
    Expr::sub(&t, &Expr::add(rebuilt))
        .is_identically_zero()
        .then_some((u, v, labels))
}

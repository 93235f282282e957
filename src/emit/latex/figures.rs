//! The figures of the worked example: the response plot, the steady state and its
//! frequency response, the transmissibility ratios and a waveform's Fourier series, as
//! pgfplots tables.

use super::*;

/// The steady state of a damped system with numbers.
#[derive(Debug, Serialize)]
pub(super) struct SteadyCtx {
    /// The split of the response: `q_transient = …`, `q_steady = …`.
    pub(super) split: Vec<Row>,
    /// One entry per forcing frequency.
    pub(super) frequencies: Vec<SteadyFreqCtx>,
    /// The magnification and the phase (in degrees) against r for the file's damping ratio,
    /// as pgfplots table rows `r m phase` (with the header).
    pub(super) curve: Option<String>,
    /// The largest r plotted.
    pub(super) r_max: String,
    /// The operating points (r, magnification, lag in degrees), as plot numbers.
    pub(super) points: Vec<[String; 3]>,
    /// The drive's amplitude changes with its frequency (the curve is then the amplitude
    /// over the static deflection of the drive at the file's frequency).
    pub(super) varies: bool,
}

/// The amplitude and phase at one forcing frequency.
#[derive(Debug, Serialize)]
pub(super) struct SteadyFreqCtx {
    /// The frequency, LaTeX math (exact, then decimal).
    pub(super) frequency: String,
    /// True for a constant force (frequency 0).
    pub(super) zero: bool,
    /// The coefficient of the cosine in the steady state, by its decimal (`\approx 0.282429`):
    /// the particular solution above shows it exactly.
    pub(super) cos_coefficient: String,
    /// The coefficient of the sine, likewise.
    pub(super) sin_coefficient: String,
    /// `X = sqrt(As^2 + Bs^2)`, likewise.
    pub(super) amplitude: String,
    /// `phi` in `[0, 2 pi)` rad, decimal.
    pub(super) phase: String,
    /// `phi` in degrees, decimal.
    pub(super) phase_degrees: String,
    /// `r = omega / omega_n`, decimal.
    pub(super) ratio: String,
    /// The forcing amplitude per unit inertia at this frequency: relation and value.
    pub(super) forcing_amplitude: Option<String>,
    /// The forcing's phase `psi` in degrees, decimal.
    pub(super) forcing_phase_degrees: String,
    /// `X omega_n^2 / f`, decimal.
    pub(super) magnification: String,
    /// The lag `phi - psi` behind the drive, in degrees, decimal.
    pub(super) lag_degrees: String,
    /// True when the frequency is exactly the natural frequency.
    pub(super) resonance: bool,
    /// The row of the table that lists several frequencies: `omega`, `r`, `X`, `phi` (deg),
    /// `f`, `psi` (deg), the magnification and the lag (deg), decimals (`f` and after are
    /// empty without a forcing amplitude).
    pub(super) row: Vec<String>,
}

/// Points of the magnification curve in the worked example.
pub(super) const CURVE_POINTS: usize = 301;

pub(super) fn steady_ctx(d: &Derivation) -> Option<SteadyCtx> {
    if d.steady.is_empty() {
        return None;
    }
    let wn_expr = d.standard.omega_n_value.as_ref()?;
    let wn = wn_expr.to_f64()?;
    let zeta = d
        .damping
        .as_ref()
        .and_then(|z| z.zeta_value.as_ref())
        .and_then(Expr::to_f64)?;
    // Each part with decimal coefficients: its exact terms are those of the total response
    // just above.
    let split = first_step(d, Stage::Numeric, Rule::SteadyState)
        .map(|(_, s)| {
            s.equations
                .iter()
                .filter(|e| e.lhs != Expr::var("X"))
                .map(|e| {
                    let exact = row(e);
                    match decimal_response(&e.rhs) {
                        Some(dec) => Row::new(exact.lhs, "\\approx", dec, None),
                        None => exact,
                    }
                })
                .collect()
        })
        .unwrap_or_default();
    let frequencies: Vec<SteadyFreqCtx> = d
        .steady
        .iter()
        .map(|st| {
            let w = st.frequency.to_f64().unwrap_or(f64::NAN);
            let r = w / wn;
            let (_, m, lag) = st.magnification(wn).unwrap_or((r, f64::NAN, f64::NAN));
            let zero = st.frequency.is_zero();
            SteadyFreqCtx {
                frequency: constant_latex(&st.frequency),
                zero,
                // The particular solution just above shows them exactly.
                cos_coefficient: decimal_relation(&st.cos_coefficient),
                sin_coefficient: decimal_relation(&st.sin_coefficient),
                amplitude: constant_relation("X", &st.amplitude),
                phase: decimal(st.phase),
                phase_degrees: decimal(st.phase.to_degrees()),
                ratio: decimal(r),
                magnification: decimal(m),
                lag_degrees: decimal(lag),
                forcing_amplitude: st
                    .forcing_amplitude
                    .as_ref()
                    .map(|f| constant_relation("f", f)),
                forcing_phase_degrees: decimal(st.forcing_phase.to_degrees()),
                resonance: &st.frequency == wn_expr,
                row: {
                    let mut row = vec![
                        decimal(w),
                        decimal(r),
                        st.amplitude.to_f64().map(decimal).unwrap_or_default(),
                        decimal(st.phase.to_degrees()),
                    ];
                    if let Some(f) = st.forcing_amplitude.as_ref().and_then(Expr::to_f64) {
                        row.extend([
                            decimal(f),
                            decimal(st.forcing_phase.to_degrees()),
                            decimal(m),
                            decimal(lag),
                        ]);
                    } else {
                        row.extend(std::iter::repeat_n(String::new(), 4));
                    }
                    row
                },
            }
        })
        .collect();
    let points = d
        .steady
        .iter()
        .filter(|st| !st.frequency.is_zero())
        .filter_map(|st| {
            let (r, m, lag) = st.magnification(wn)?;
            Some([plot_number(r), plot_number(m), plot_number(lag)])
        })
        .collect();
    let r_top = d
        .steady
        .iter()
        .filter_map(|st| st.frequency.to_f64())
        .map(|w| w / wn)
        .fold(0.0, f64::max);
    let r_max = if r_top > 2.4 {
        (1.25 * r_top).ceil()
    } else {
        3.0
    };
    // The curve is the derivation's own sweep of the driving frequency.
    let sweep = crate::derive::sweep(d);
    let curve = (zeta.is_finite() && zeta > 0.0 && r_max.is_finite())
        .then(|| {
            let sweep = sweep.as_ref()?;
            let mut table = String::with_capacity(CURVE_POINTS * 36);
            table.push_str("r m phase \\\\\n");
            for i in 0..CURVE_POINTS {
                let r = r_max * i as f64 / (CURVE_POINTS - 1) as f64;
                let Some((m, lag)) = sweep.magnification(r, zeta) else {
                    continue;
                };
                table.push_str(&plot_number(r));
                table.push(' ');
                table.push_str(&plot_number(m));
                table.push(' ');
                table.push_str(&plot_number(lag));
                table.push_str(" \\\\\n");
            }
            Some(table)
        })
        .flatten();
    Some(SteadyCtx {
        split,
        frequencies,
        curve,
        r_max: plot_number(r_max),
        points,
        varies: sweep.is_some_and(|s| s.amplitude_varies(zeta)),
    })
}

/// The `frequency-ratio` step for the worked example: its sentence, its formulas and, per
/// quantity, a pgfplots table of the formula against `r` for the damping ratios of the
/// frequency-response figure and the system's own.
#[derive(Debug, Serialize)]
pub(super) struct RatiosCtx {
    /// The step's sentence, LaTeX.
    pub(super) text: String,
    /// The formulas.
    pub(super) rows: Vec<Row>,
    /// One plot per quantity.
    pub(super) plots: Vec<RatioPlotCtx>,
    /// The upper end of the `r` axis.
    pub(super) r_max: String,
}

/// One quantity against `r`.
#[derive(Debug, Serialize)]
pub(super) struct RatioPlotCtx {
    /// The quantity's name, LaTeX math.
    pub(super) name: String,
    /// `r` then one column per damping ratio, rows separated by `\\`.
    pub(super) table: String,
    /// The columns after `r`: `(column name, legend entry, true for the system's own)`.
    pub(super) columns: Vec<(String, String, bool)>,
    /// The problem's point `(r, value)`, when it has numbers.
    pub(super) point: Option<[String; 2]>,
    /// The upper end of the value axis.
    pub(super) y_max: String,
}

pub(super) fn ratios_ctx(d: &Derivation) -> Option<RatiosCtx> {
    let ratios = d.ratios.as_ref()?;
    let (_, step) = d
        .steps
        .steps()
        .iter()
        .enumerate()
        .find(|(_, s)| s.rule == Rule::FrequencyRatio)?;
    let zeta_system = d
        .damping
        .as_ref()
        .and_then(|z| z.zeta_value.as_ref())
        .and_then(Expr::to_f64)
        .unwrap_or(0.0);
    let r_max = match ratios.ratio {
        Some(r) if r > 2.4 => (1.25 * r).ceil(),
        _ => 3.0,
    };
    let mut zetas: Vec<(f64, bool)> = if d.damping.is_some() {
        crate::emit::plot::FREQUENCY_RESPONSE_ZETAS
            .iter()
            .filter(|z| (**z - zeta_system).abs() > 1e-12)
            .map(|&z| (z, false))
            .collect()
    } else {
        Vec::new()
    };
    zetas.push((zeta_system, true));
    let mut env: BTreeMap<Symbol, f64> = d
        .model
        .values()
        .iter()
        .filter_map(|(s, v)| Some((s.clone(), v.to_f64()?)))
        .collect();
    let mut plots = Vec::new();
    for q in &ratios.quantities {
        let mut table = String::from("r");
        let columns: Vec<(String, String, bool)> = zetas
            .iter()
            .enumerate()
            .map(|(i, &(z, own))| {
                let legend = if own && d.damping.is_some() {
                    format!("$\\zeta = {}$ (this system)", decimal(z))
                } else if own {
                    "undamped".to_string()
                } else {
                    format!("$\\zeta = {}$", decimal(z))
                };
                (format!("q{i}"), legend, own)
            })
            .collect();
        for (c, _, _) in &columns {
            table.push(' ');
            table.push_str(c);
        }
        table.push_str(" \\\\\n");
        let mut top: f64 = 1.0;
        for i in 0..CURVE_POINTS {
            let r = r_max * i as f64 / (CURVE_POINTS - 1) as f64;
            table.push_str(&plot_number(r));
            env.insert(Symbol::new("r"), r);
            for &(z, _) in &zetas {
                env.insert(Symbol::new("zeta"), z);
                let v = q.formula.eval_f64(&env).ok().filter(|v| v.is_finite());
                table.push(' ');
                match v {
                    Some(v) => {
                        top = top.max(v.min(RATIO_CAP));
                        table.push_str(&plot_number(v));
                    }
                    None => table.push_str("nan"),
                }
            }
            table.push_str(" \\\\\n");
        }
        plots.push(RatioPlotCtx {
            name: latex(&q.name),
            table,
            columns,
            point: ratios
                .ratio
                .zip(q.value)
                .map(|(r, v)| [plot_number(r), plot_number(v)]),
            y_max: plot_number((1.06 * top).min(RATIO_CAP)),
        });
    }
    Some(RatiosCtx {
        text: sentence(&Latex, &step.text),
        rows: rows(&step.equations, None),
        plots,
        r_max: plot_number(r_max),
    })
}

/// The largest value a ratio plot shows (lightly damped curves peak far higher).
pub(super) const RATIO_CAP: f64 = 6.0;

/// The power of ten that brings tick labels of an axis whose values reach `largest` in
/// magnitude to between 1 and 10 (`4e-4` gives 4), when plain decimals would not read well
/// (below 0.05 or from 10^4); `None` otherwise.
pub(super) fn tick_scale(largest: f64) -> Option<i32> {
    (largest.is_finite() && largest > 0.0 && !(0.05..1e4).contains(&largest))
        .then(|| -(largest.log10().floor() as i32))
}

pub(super) fn plot_ctx(d: &Derivation, report: Option<&Report>) -> Option<PlotCtx> {
    let duration = d.model.duration;
    if !(duration.is_finite() && duration > 0.0) {
        return None;
    }
    let n = PLOT_SAMPLES - 1;
    let times: Vec<f64> = (0..=n).map(|i| duration * i as f64 / n as f64).collect();
    let samples = crate::response::evaluate_positions(d, &times).ok()?;
    let envelope = d
        .beats
        .as_ref()
        .map(|b| &b.envelope)
        .or(d.growth.as_ref().map(|g| &g.envelope));
    let t = [crate::solve::time()];
    let envelope = envelope.map(|e| e.compile(&t)).transpose().ok()?;
    // The steady state of a damped system, drawn under the response.
    let steady = d
        .numeric
        .as_ref()
        .filter(|_| !d.steady.is_empty())
        .map(|c| c.particular.compile(&t))
        .transpose()
        .ok()?;
    let columns = 2 + 2 * usize::from(envelope.is_some()) + usize::from(steady.is_some());
    let mut table = String::with_capacity(16 + samples.len() * (4 + 12 * columns));
    table.push_str(match (envelope.is_some(), steady.is_some()) {
        (true, _) => "t x upper lower \\\\\n",
        (false, true) => "t x steady \\\\\n",
        (false, false) => "t x \\\\\n",
    });
    for (tv, x) in times.iter().zip(&samples) {
        if !x.is_finite() {
            return None;
        }
        table.push_str(&plot_number(*tv));
        table.push(' ');
        table.push_str(&plot_number(*x));
        if let Some(env) = &envelope {
            let e = env.eval(&[*tv]).ok()?;
            table.push(' ');
            table.push_str(&plot_number(e));
            table.push(' ');
            table.push_str(&plot_number(-e));
        } else if let Some(p) = &steady {
            let v = p.eval(&[*tv]).ok()?;
            table.push(' ');
            table.push_str(&plot_number(v));
        }
        table.push_str(" \\\\\n");
    }
    let table = table;
    let original = report
        .filter(|r| r.approximated && !r.samples.is_empty())
        .map(|r| {
            let stride = r.samples.len().div_ceil(PLOT_SAMPLES).max(1);
            let mut s = String::with_capacity(16 + PLOT_SAMPLES * 28);
            s.push_str("t x \\\\\n");
            let last = r.samples.len() - 1;
            for (i, p) in r.samples.iter().enumerate() {
                if (i % stride == 0 || i == last) && p.original.is_finite() {
                    s.push_str(&plot_number(p.t));
                    s.push(' ');
                    s.push_str(&plot_number(p.original));
                    s.push_str(" \\\\\n");
                }
            }
            s
        });
    Some(PlotCtx {
        duration: plot_number(duration),
        y_scale: tick_scale(samples.iter().fold(0.0, |m: f64, x| m.max(x.abs()))),
        table,
        envelope: envelope.is_some(),
        steady: envelope.is_none() && steady.is_some(),
        original,
    })
}

/// A number for a pgfplots table or option: plain ASCII, 7 significant digits.
pub(super) fn plot_number(x: f64) -> String {
    number::plain_sig(x, PLOT_DIGITS)
}

/// A `[drive]` waveform in the worked example.
#[derive(Debug, Serialize)]
pub(super) struct FourierCtx {
    /// The drive's label, escaped.
    pub(super) label: String,
    /// `square`, `triangle` or `sawtooth`.
    pub(super) waveform: &'static str,
    /// The peak value and the period, LaTeX math.
    pub(super) amplitude: String,
    pub(super) period: String,
    /// The number of kept terms.
    pub(super) count: usize,
    /// The drive's symbol in the balance (`F` or `M`), LaTeX math.
    pub(super) symbol: String,
    /// The step `fourier-series`: its sentence and equations.
    pub(super) series_text: String,
    pub(super) series: Vec<Row>,
    /// Over two periods: `t series exact` rows for pgfplots (empty without numbers).
    pub(super) table: String,
    /// `2 T`, seconds.
    pub(super) t_max: String,
    /// The step `harmonic-response`, if solved with numbers.
    pub(super) response_text: String,
    pub(super) response: Vec<Row>,
    /// Per harmonic: `n`, `n omega_0`, `b_n`, `C_n` (or empty at resonance), `r_n`.
    pub(super) harmonics: Vec<[String; 5]>,
    /// `(n,C_n)` coordinates of the bar chart.
    pub(super) bars: String,
    /// The largest harmonic index kept.
    pub(super) n_max: u32,
    /// The unit of the drive (`N` or `N m`), LaTeX text.
    pub(super) drive_unit: &'static str,
}

pub(super) fn fourier_ctx(d: &Derivation) -> Option<FourierCtx> {
    let f = d.fourier.as_ref()?;
    let series = first_step(d, Stage::Model, Rule::FourierSeries).map(|(_, s)| s)?;
    let response = first_step(d, Stage::Numeric, Rule::HarmonicResponse).map(|(_, s)| s);
    let mut table = String::new();
    let mut t_max = String::new();
    if let Some(period) = f.period_value() {
        let samples = 480;
        t_max = plot_number(2.0 * period);
        table.push_str("t series exact \\\\ ");
        for i in 0..=samples {
            let t = 2.0 * period * f64::from(i) / f64::from(samples);
            if let Some((sum, exact)) = f.values_at(t) {
                table.push_str(&format!(
                    "{} {} {} \\\\ ",
                    plot_number(t),
                    plot_number(sum),
                    plot_number(exact)
                ));
            }
        }
    }
    let mut bars = String::new();
    let harmonics = f
        .terms
        .iter()
        .map(|t| {
            let show = |v: Option<f64>| v.map(decimal).unwrap_or_default();
            if let Some(x) = t.amplitude_value {
                bars.push_str(&format!("({},{})", t.n, plot_number(x)));
            }
            [
                t.n.to_string(),
                show(t.frequency_value.as_ref().and_then(Expr::to_f64)),
                show(t.coefficient_value.as_ref().and_then(Expr::to_f64)),
                show(t.amplitude_value),
                show(t.ratio),
            ]
        })
        .collect();
    let symbol = match d.model.coordinate.motion {
        Motion::Translation => "F",
        Motion::Rotation => "M",
    };
    Some(FourierCtx {
        label: escape_latex(&f.label),
        waveform: f.waveform.name(),
        amplitude: latex(&f.amplitude),
        period: latex(&f.period),
        count: f.terms.len(),
        symbol: latex(&Expr::var(symbol)),
        series_text: sentence(&Latex, &series.text),
        series: series.equations.iter().map(row).collect(),
        table,
        t_max,
        response_text: response
            .map(|s| sentence(&Latex, &s.text))
            .unwrap_or_default(),
        response: response
            .map(|s| s.equations.iter().map(row).collect())
            .unwrap_or_default(),
        harmonics,
        bars,
        n_max: f.terms.last().map_or(1, |t| t.n),
        drive_unit: match d.model.coordinate.motion {
            Motion::Translation => "N",
            Motion::Rotation => "N\\,m",
        },
    })
}

/// Significant digits of a [`plot_number`].
pub(super) const PLOT_DIGITS: usize = 7;

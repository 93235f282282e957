//! `response.svg`: the closed-form response over `[0, duration]`, the numerical-integration
//! samples overlaid as markers, and the envelope (± itself, dashed) for beats and resonance.
//!
//! Drawn with plotters' SVG backend into a `String`. No font is needed: without plotters'
//! `ttf`/`ab_glyph` features the SVG backend writes `<text>` elements itself and plotters
//! estimates text extents from the character count (only used for layout), so nothing is
//! read from the system at run time.
//!
//! The output is deterministic: plotters writes integer pixel coordinates, the drawing order
//! is fixed, and nothing is taken from a hash map, the clock or a random source.
//!
//! A dashed envelope is drawn with plotters' `DashedLineSeries`, which the SVG backend writes
//! as many short `<polyline>` segments (it has no `stroke-dasharray`).
//!
//! A derivation without numbers (some parameter has no value) has nothing to plot: it gets a
//! small SVG with the title and a sentence saying so, not an error, so that the other
//! artifacts of a symbolic derivation are still written.
//!
//! A damped system also shows its steady state, dashed, in `response.svg`, and gets a second
//! picture, `frequency_response.svg`: `X omega_n^2 / f` against `r = omega/omega_n` for its
//! damping ratio and for [`FREQUENCY_RESPONSE_ZETAS`], with the lag `phi - psi` in a second
//! panel below and the driving frequency marked on both. The curves are the derivation's own
//! sweep of the driving frequency ([`crate::derive::Sweep`]), not a textbook formula: for a
//! drive of constant amplitude they are the magnification factor, and for one that grows
//! with the frequency (unbalance, base excitation) the amplitude grows with it, over the
//! drive `f` at the file's frequency.

use super::EmitError;
use crate::derive::Derivation;
use crate::expr::{Expr, Symbol};
use crate::model::Approximation;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// The picture's size in pixels.
const SIZE: (u32, u32) = (960, 540);
/// Points of the closed-form curve (and of each envelope curve).
const GRID: usize = 2000;
/// At most this many numerical-integration samples are drawn as markers.
const MARKERS: usize = 100;
/// The font family (resolved by whatever renders the SVG).
const FONT: &str = "sans-serif";

const RESPONSE_COLOR: RGBColor = RGBColor(31, 119, 180);
const SAMPLE_COLOR: RGBColor = RGBColor(214, 39, 40);
const ENVELOPE_COLOR: RGBColor = RGBColor(80, 80, 80);
const STEADY_COLOR: RGBColor = RGBColor(255, 127, 14);

/// Tick labels requested on each axis (plotters picks round values, at most this many).
const X_LABELS: usize = 11;
const Y_LABELS: usize = 9;

/// Dash and gap of the envelope, in pixels.
const DASH: (i32, i32) = (7, 5);

/// Renders `response.svg`. `samples` are `(t, q)` points from the numerical integration of
/// the original (un-approximated) equation of motion, drawn as markers (thinned to about 100;
/// non-finite points are skipped); pass `None` to draw the closed form alone.
///
/// Without numbers (`d.numeric` is `None`) the result is a small SVG saying there is nothing
/// to plot. Errors: a duration that is not a positive finite number, a response (or envelope)
/// that cannot be evaluated or is not finite on `[0, duration]`, or a drawing failure.
pub fn response_svg(d: &Derivation, samples: Option<&[(f64, f64)]>) -> Result<String, EmitError> {
    super::in_reading_order(d, || {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
            root.fill(&WHITE).map_err(plot_error)?;
            if d.numeric.is_some() {
                draw_response(&root, d, samples)?;
            } else {
                draw_nothing(&root, d)?;
            }
            root.present().map_err(plot_error)?;
        }
        Ok(svg)
    })
}

/// `response.svg` as [`render_all`](super::render_all) writes it: with numbers, the markers
/// are the numerical integration of the original (un-approximated) equation of motion from
/// the check `render_all` ran once ([`verify`](crate::verify::verify)); without numbers, the "nothing to plot" picture.
///
/// If the integration fails, the plot is drawn without markers (and without their legend
/// entry) rather than withholding every artifact: the failure itself is the business of
/// `harmonic verify`, which reports it and exits non-zero.
pub(crate) fn response_artifact(
    d: &Derivation,
    check: Option<&Result<crate::verify::Report, String>>,
) -> Result<Vec<u8>, EmitError> {
    let samples: Option<Vec<(f64, f64)>> = match check {
        Some(Ok(report)) => Some(report.samples.iter().map(|s| (s.t, s.original)).collect()),
        _ => None,
    };
    Ok(response_svg(d, samples.as_deref())?.into_bytes())
}

fn plot_error(e: impl std::fmt::Display) -> EmitError {
    EmitError::Plot(e.to_string())
}

/// The curves to draw, in data coordinates.
struct Curves {
    response: Vec<(f64, f64)>,
    /// `+e(t)` on the grid, when an envelope applies.
    envelope: Option<Vec<(f64, f64)>>,
    /// The steady state of a damped system on the grid.
    steady: Option<Vec<(f64, f64)>>,
    markers: Vec<(f64, f64)>,
}

impl Curves {
    fn compute(d: &Derivation, samples: Option<&[(f64, f64)]>) -> Result<Curves, EmitError> {
        let duration = d.model.duration;
        if !(duration.is_finite() && duration > 0.0) {
            return Err(EmitError::Plot(format!(
                "the duration must be a positive number of seconds, not {duration}"
            )));
        }
        let times: Vec<f64> = (0..GRID)
            .map(|i| duration * i as f64 / (GRID - 1) as f64)
            .collect();
        let rows = crate::evaluate(d, &times).map_err(EmitError::Plot)?;
        let response: Vec<(f64, f64)> = rows.iter().map(|&(t, x, _)| (t, x)).collect();
        if let Some(&(t, _)) = response.iter().find(|(_, x)| !x.is_finite()) {
            return Err(EmitError::Plot(format!(
                "the response is not finite at t = {t}"
            )));
        }
        let envelope_expr = d
            .beats
            .as_ref()
            .map(|b| &b.envelope)
            .or(d.growth.as_ref().map(|g| &g.envelope));
        let envelope = envelope_expr.map(|e| sample_expr(e, &times)).transpose()?;
        let steady = d
            .numeric
            .as_ref()
            .filter(|_| !d.steady.is_empty())
            .map(|c| sample_expr(&c.particular, &times))
            .transpose()?
            .filter(|s| s.iter().all(|(_, x)| x.is_finite()));
        let markers = samples.map(thin).unwrap_or_default();
        Ok(Curves {
            response,
            envelope,
            steady,
            markers,
        })
    }

    /// The y range: every drawn value, padded by 6% of the span on each side.
    fn y_range(&self) -> (f64, f64) {
        let envelope = self.envelope.iter().flatten().flat_map(|&(_, e)| [e, -e]);
        let values = self
            .response
            .iter()
            .chain(&self.markers)
            .chain(self.steady.iter().flatten())
            .map(|&(_, x)| x)
            .chain(envelope);
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
        if !(lo.is_finite() && hi.is_finite()) {
            return (-1.0, 1.0);
        }
        let span = hi - lo;
        if span <= f64::EPSILON * hi.abs().max(lo.abs()).max(f64::MIN_POSITIVE) {
            // A constant response: centre it in a band of its own size (or ±1 around 0).
            let half = if hi.abs() > 0.0 { hi.abs() } else { 1.0 };
            return (lo - half, hi + half);
        }
        (lo - 0.06 * span, hi + 0.06 * span)
    }
}

/// The fewest decimals (at most 9) that print every tick value exactly enough to tell
/// neighbours apart, so that all labels of an axis share one format.
fn decimals(ticks: &[f64]) -> usize {
    let step = ticks
        .windows(2)
        .map(|w| (w[1] - w[0]).abs())
        .fold(f64::INFINITY, f64::min);
    let step = if step.is_finite() && step > 0.0 {
        step
    } else {
        1.0
    };
    (0..=9)
        .find(|&k| {
            let scale = 10f64.powi(k as i32);
            ticks
                .iter()
                .all(|v| ((v * scale).round() / scale - v).abs() <= 1e-6 * step)
        })
        .unwrap_or(9)
}

/// A tick label with `decimals` decimals; never `-0`.
fn tick_label(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// One chart's ranges, axis titles, number of y tick labels and top and bottom margins.
struct Axes<'a> {
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    x_desc: &'a str,
    y_desc: &'a str,
    y_labels: usize,
    margin_top: u32,
    margin_bottom: u32,
}

/// A chart on `area` with its grid and axes drawn in the plots' one style: X_LABELS x tick
/// labels, and each axis's labels with as many decimals as its ticks need.
fn styled_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    axes: Axes,
) -> Result<ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>, EmitError> {
    let x_decimals = decimals(&RangedCoordf64::from(axes.x.clone()).key_points(X_LABELS));
    let y_decimals = decimals(&RangedCoordf64::from(axes.y.clone()).key_points(axes.y_labels));
    let mut chart = ChartBuilder::on(area)
        .margin_left(10)
        .margin_right(30)
        .margin_top(axes.margin_top)
        .margin_bottom(axes.margin_bottom)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(axes.x, axes.y)
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .x_desc(axes.x_desc)
        .y_desc(axes.y_desc)
        .x_labels(X_LABELS)
        .y_labels(axes.y_labels)
        .x_label_formatter(&|v| tick_label(*v, x_decimals))
        .y_label_formatter(&|v| tick_label(*v, y_decimals))
        .label_style((FONT, 17).into_font())
        .axis_desc_style((FONT, 19).into_font())
        .light_line_style(TRANSPARENT)
        .bold_line_style(RGBColor(220, 220, 220))
        .draw()
        .map_err(plot_error)?;
    Ok(chart)
}

/// `e(t)` at each time (an envelope or a steady state).
fn sample_expr(e: &Expr, times: &[f64]) -> Result<Vec<(f64, f64)>, EmitError> {
    let compiled = e
        .compile(&[Symbol::new("t")])
        .map_err(|err| EmitError::Plot(format!("the curve: {err}")))?;
    times
        .iter()
        .map(|&tv| {
            compiled
                .eval(&[tv])
                .map(|v| (tv, v))
                .map_err(|err| EmitError::Plot(format!("the curve at t = {tv}: {err}")))
        })
        .collect()
}

/// About `MARKERS` evenly spaced samples (by index), the finite ones only, always including
/// the last.
fn thin(samples: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let finite: Vec<(f64, f64)> = samples
        .iter()
        .copied()
        .filter(|(t, x)| t.is_finite() && x.is_finite())
        .collect();
    let n = finite.len();
    if n <= MARKERS {
        return finite;
    }
    let mut picked: Vec<(f64, f64)> = (0..MARKERS)
        .map(|i| finite[i * (n - 1) / (MARKERS - 1)])
        .collect();
    picked.dedup_by(|a, b| a == b);
    picked
}

/// One legend entry: the glyph and its label.
enum Glyph {
    Line,
    Dashed,
    Marker,
    /// The dashed steady state of a damped system.
    Steady,
}

fn draw_response<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    d: &Derivation,
    samples: Option<&[(f64, f64)]>,
) -> Result<(), EmitError>
where
    DB::ErrorType: 'static,
{
    let curves = Curves::compute(d, samples)?;
    let duration = d.model.duration;
    let q = crate::format::names::display_symbol(&d.model.coordinate.symbol);
    let unit = crate::format::unit::unicode(&d.model.coordinate.unit);

    let body = root
        .titled(&d.model.title, (FONT, 24).into_font())
        .map_err(plot_error)?;
    let (header, body) = body.split_vertically(30);

    let mut legend = vec![(Glyph::Line, format!("{q}(t), closed form"))];
    if !curves.markers.is_empty() {
        // The samples integrate the original equation: under the small-angle approximation
        // they differ from the closed form, and the legend says why.
        legend.push((
            Glyph::Marker,
            match d.model.approximation {
                Approximation::SmallAngle => "numerical integration (nonlinear equation)",
                Approximation::None => "numerical integration",
            }
            .to_string(),
        ));
    }
    if curves.envelope.is_some() {
        let what = if d.beats.is_some() {
            "beat envelope"
        } else {
            "resonance envelope"
        };
        legend.push((Glyph::Dashed, format!("± {what}")));
    }
    if curves.steady.is_some() {
        legend.push((Glyph::Steady, "steady state".to_string()));
    }
    draw_legend(&header, &legend)?;

    let (y_lo, y_hi) = curves.y_range();
    let y_desc = if unit.is_empty() {
        q.clone()
    } else {
        format!("{q} ({unit})")
    };
    let mut chart = styled_chart(
        &body,
        Axes {
            x: 0.0..duration,
            y: y_lo..y_hi,
            x_desc: "t (s)",
            y_desc: &y_desc,
            y_labels: Y_LABELS,
            margin_top: 0,
            margin_bottom: 10,
        },
    )?;

    if y_lo < 0.0 && y_hi > 0.0 {
        chart
            .draw_series(LineSeries::new(
                [(0.0, 0.0), (duration, 0.0)],
                RGBColor(150, 150, 150),
            ))
            .map_err(plot_error)?;
    }
    if let Some(envelope) = &curves.envelope {
        for sign in [1.0, -1.0] {
            chart
                .draw_series(DashedLineSeries::new(
                    envelope.iter().map(|&(t, e)| (t, sign * e)),
                    DASH.0,
                    DASH.1,
                    ENVELOPE_COLOR.stroke_width(2),
                ))
                .map_err(plot_error)?;
        }
    }
    if let Some(steady) = &curves.steady {
        chart
            .draw_series(DashedLineSeries::new(
                steady.iter().copied(),
                DASH.0,
                DASH.1,
                STEADY_COLOR.stroke_width(2),
            ))
            .map_err(plot_error)?;
    }
    chart
        .draw_series(LineSeries::new(
            curves.response.iter().copied(),
            RESPONSE_COLOR.stroke_width(2),
        ))
        .map_err(plot_error)?;
    chart
        .draw_series(
            curves
                .markers
                .iter()
                .map(|&p| Circle::new(p, 4, SAMPLE_COLOR.stroke_width(2))),
        )
        .map_err(plot_error)?;
    Ok(())
}

/// The legend as one centred row: glyph, label, glyph, label, …
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(Glyph, String)],
) -> Result<(), EmitError>
where
    DB::ErrorType: 'static,
{
    const GLYPH: i32 = 30;
    const GAP: i32 = 8;
    const SPACING: i32 = 36;
    let style = TextStyle::from((FONT, 16).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    let mut widths = Vec::with_capacity(entries.len());
    for (_, label) in entries {
        let (w, _) = area.estimate_text_size(label, &style).map_err(plot_error)?;
        widths.push(i32::try_from(w).unwrap_or(i32::MAX / 8));
    }
    let total: i32 = widths.iter().map(|w| GLYPH + GAP + w).sum::<i32>()
        + SPACING * (entries.len() as i32 - 1).max(0);
    let (area_w, area_h) = area.dim_in_pixel();
    let mut x = ((area_w as i32 - total) / 2).max(0);
    let y = area_h as i32 / 2;
    for ((glyph, label), w) in entries.iter().zip(widths) {
        let a = (x, y);
        let b = (x + GLYPH, y);
        match glyph {
            Glyph::Line => area.draw(&PathElement::new([a, b], RESPONSE_COLOR.stroke_width(2))),
            Glyph::Dashed => area.draw(&DashedPathElement::new(
                [a, b],
                DASH.0,
                DASH.1,
                ENVELOPE_COLOR.stroke_width(2),
            )),
            Glyph::Marker => area.draw(&Circle::new(
                (x + GLYPH / 2, y),
                4,
                SAMPLE_COLOR.stroke_width(2),
            )),
            Glyph::Steady => area.draw(&DashedPathElement::new(
                [a, b],
                DASH.0,
                DASH.1,
                STEADY_COLOR.stroke_width(2),
            )),
        }
        .map_err(plot_error)?;
        area.draw(&Text::new(label.as_str(), (x + GLYPH + GAP, y), &style))
            .map_err(plot_error)?;
        x += GLYPH + GAP + w + SPACING;
    }
    Ok(())
}

/// The picture for a derivation without numbers.
fn draw_nothing<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    d: &Derivation,
) -> Result<(), EmitError>
where
    DB::ErrorType: 'static,
{
    let body = root
        .titled(&d.model.title, (FONT, 24).into_font())
        .map_err(plot_error)?;
    let missing = d.model.missing_values();
    let message = if missing.is_empty() {
        "Nothing to plot: the response could not be evaluated numerically.".to_string()
    } else {
        format!(
            "Nothing to plot: these parameters have no value: {}.",
            missing.join(", ")
        )
    };
    let (w, h) = body.dim_in_pixel();
    let style = TextStyle::from((FONT, 18).into_font()).pos(Pos::new(HPos::Center, VPos::Center));
    body.draw(&Text::new(message, (w as i32 / 2, h as i32 / 2), &style))
        .map_err(plot_error)?;
    Ok(())
}

// ---------------------------------------------------------------------------------------
// frequency_response.svg

/// The damping ratios of `frequency_response.svg` besides the system's own.
pub const FREQUENCY_RESPONSE_ZETAS: [f64; 5] = [0.05, 0.1, 0.25, 0.5, 1.0];

/// The picture's size in pixels: the magnification above, the phase below.
const FR_SIZE: (u32, u32) = (960, 860);
/// The height of the upper panel (below the title).
const FR_UPPER: u32 = 470;
/// The largest value a transmissibility panel shows (lightly damped curves peak far higher).
const FR_RATIO_CAP: f64 = 6.0;
/// Points of each curve (uniform in r; the resonance peak of each damping ratio is added).
const FR_GRID: usize = 1201;
/// The magnification axis ends at most at this many times the highest peak of the standard
/// damping ratios (a very lightly damped system is cut off at the top, not squeezing the
/// others flat).
const FR_PEAK_CAP: f64 = 4.0;

/// The colours of [`FREQUENCY_RESPONSE_ZETAS`], in order; the system's own curve is drawn
/// thicker in [`SYSTEM_COLOR`].
const ZETA_COLORS: [RGBColor; 5] = [
    RGBColor(31, 119, 180),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(127, 127, 127),
];
const SYSTEM_COLOR: RGBColor = RGBColor(214, 39, 40);

/// One curve of the frequency response.
struct ZetaCurve {
    label: String,
    color: RGBColor,
    width: u32,
    /// `(r, magnification, phase in degrees)`.
    points: Vec<(f64, f64, f64)>,
}

/// The system's damping ratio and, per driving frequency, its ratio `r`, magnification and lag
/// (see [`crate::derive::SteadyState::magnification`]), when the derivation has numbers.
fn operating(d: &Derivation) -> (Option<f64>, Vec<(f64, f64, f64)>) {
    let zeta = d
        .damping
        .as_ref()
        .and_then(|z| z.zeta_value.as_ref())
        .and_then(Expr::to_f64);
    let wn = d.standard.omega_n_value.as_ref().and_then(Expr::to_f64);
    let points = match wn {
        Some(wn) if wn > 0.0 => d
            .steady
            .iter()
            .filter(|s| !s.frequency.is_zero())
            .filter_map(|s| s.magnification(wn))
            .collect(),
        _ => Vec::new(),
    };
    (zeta, points)
}

/// A number for a label: its shortest form when that is short (`0.05`, `1.5`), else 4
/// significant digits without trailing zeros.
fn short_number(v: f64) -> String {
    let shortest = format!("{v}");
    if shortest.len() <= 6 {
        return shortest;
    }
    let magnitude = v.abs().log10().floor();
    let decimals = if magnitude.is_finite() {
        (3.0 - magnitude).clamp(0.0, 12.0) as usize
    } else {
        3
    };
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// The curves of the frequency response, from the derivation's own sweep (see
/// [`crate::derive::Sweep`]): the system's damping ratio and [`FREQUENCY_RESPONSE_ZETAS`],
/// each on a uniform grid in `r` with its highest point found to within rounding, so that a
/// sharp peak is drawn at its height. Empty without a sweep.
fn zeta_curves(
    system: Option<f64>,
    r_max: f64,
    sweep: Option<&crate::derive::Sweep>,
) -> Vec<ZetaCurve> {
    let Some(sweep) = sweep else {
        return Vec::new();
    };
    curves_of(system, r_max, &|r, zeta| sweep.magnification(r, zeta))
}

/// The curves of `f(r, zeta) = (value, lag in degrees)` for the system's damping ratio and
/// [`FREQUENCY_RESPONSE_ZETAS`], as [`zeta_curves`] draws them.
fn curves_of(
    system: Option<f64>,
    r_max: f64,
    f: &dyn Fn(f64, f64) -> Option<(f64, f64)>,
) -> Vec<ZetaCurve> {
    let mut zetas: Vec<(f64, bool)> = FREQUENCY_RESPONSE_ZETAS
        .iter()
        .filter(|z| system.is_none_or(|s| (s - **z).abs() > 1e-12 * z.abs()))
        .map(|&z| (z, false))
        .collect();
    if let Some(s) = system.filter(|s| s.is_finite() && *s > 0.0) {
        zetas.push((s, true));
    }
    let grid: Vec<f64> = (0..FR_GRID)
        .map(|i| r_max * i as f64 / (FR_GRID - 1) as f64)
        .collect();
    let mut standard = 0;
    zetas
        .into_iter()
        .map(|(zeta, own)| {
            let color = if own {
                SYSTEM_COLOR
            } else {
                let c = ZETA_COLORS[standard % ZETA_COLORS.len()];
                standard += 1;
                c
            };
            let at = |r: f64| f(r, zeta).map(|(m, lag)| (r, m, lag));
            let mut points: Vec<(f64, f64, f64)> = grid.iter().filter_map(|&r| at(r)).collect();
            if let Some(peak) = refined_peak(&points, |r| at(r).map(|p| p.1)) {
                if let Some(p) = at(peak) {
                    points.push(p);
                    points.sort_by(|a, b| a.0.total_cmp(&b.0));
                }
            }
            ZetaCurve {
                label: if own {
                    format!("ζ = {} (this system)", short_number(zeta))
                } else {
                    format!("ζ = {}", short_number(zeta))
                },
                color,
                width: if own { 3 } else { 2 },
                points,
            }
        })
        .collect()
}

/// The abscissa of the highest point of `f` between the neighbours of the highest sample
/// (golden-section search), if that sample is inside the grid.
fn refined_peak(points: &[(f64, f64, f64)], f: impl Fn(f64) -> Option<f64>) -> Option<f64> {
    let i =
        (1..points.len().saturating_sub(1)).max_by(|&a, &b| points[a].1.total_cmp(&points[b].1))?;
    if points[i].1 < points[i - 1].1 || points[i].1 < points[i + 1].1 {
        return None;
    }
    let (mut lo, mut hi) = (points[i - 1].0, points[i + 1].0);
    let golden = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..60 {
        let (x1, x2) = (hi - golden * (hi - lo), lo + golden * (hi - lo));
        if f(x1)? < f(x2)? {
            lo = x1;
        } else {
            hi = x2;
        }
    }
    Some(0.5 * (lo + hi))
}

/// The runs of a curve inside `y <= y_max`, each ending where it crosses `y_max`.
fn clip_above(points: &[(f64, f64)], y_max: f64) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    for (i, &(x, y)) in points.iter().enumerate() {
        let inside = y <= y_max;
        if i > 0 {
            let (x0, y0) = points[i - 1];
            if (y0 <= y_max) != inside && y != y0 {
                let crossing = (x0 + (x - x0) * (y_max - y0) / (y - y0), y_max);
                current.push(crossing);
                if !inside {
                    runs.push(std::mem::take(&mut current));
                }
            }
        }
        if inside {
            current.push((x, y));
        }
    }
    if !current.is_empty() {
        runs.push(current);
    }
    runs.into_iter().filter(|r| r.len() >= 2).collect()
}

/// Renders `frequency_response.svg` for a damped derivation: the swept `X omega_n^2 / f`
/// against `r = omega/omega_n` for the system's damping ratio (thick, red) and for
/// [`FREQUENCY_RESPONSE_ZETAS`], with the lag `phi - psi` in degrees in a second panel
/// below; the driving frequencies are marked with the derivation's numbers. Without a sweep
/// (no numbers, or no single parameter that sets the driving frequency) only the marks are
/// drawn.
///
/// Errors: a derivation without damping, or a drawing failure.
pub fn frequency_response_svg(d: &Derivation) -> Result<String, EmitError> {
    super::in_reading_order(d, || {
        if d.damping.is_none() {
            return Err(EmitError::Plot(
                "the frequency response is drawn for damped systems only".to_string(),
            ));
        }
        let (zeta, ratios) = operating(d);
        let r_top = ratios.iter().map(|p| p.0).fold(0.0, f64::max);
        let r_max = if r_top > 2.4 {
            (1.25 * r_top).ceil()
        } else {
            3.0
        };
        let sweep = crate::derive::sweep(d);
        // Base excitation and unbalance: the derivation's own dimensionless quantities, the
        // first above, the second (the force transmissibility) in place of the lag below.
        let quantities: Vec<&crate::derive::FrequencyRatio> =
            d.ratios.iter().flat_map(|r| &r.quantities).collect();
        let ratio_curves = |q: &crate::derive::FrequencyRatio| {
            let env: std::collections::BTreeMap<crate::expr::Symbol, f64> = d
                .model
                .values()
                .iter()
                .filter_map(|(s, v)| Some((s.clone(), v.eval_f64(&Default::default()).ok()?)))
                .collect();
            let formula = q.formula.clone();
            let lag = |r: f64, z: f64| {
                sweep
                    .as_ref()
                    .and_then(|s| s.magnification(r, z))
                    .map_or(f64::NAN, |p| p.1)
            };
            curves_of(zeta, r_max, &move |r, z| {
                let mut env = env.clone();
                env.insert(crate::expr::Symbol::new("r"), r);
                env.insert(crate::expr::Symbol::new("zeta"), z);
                let v = formula.eval_f64(&env).ok().filter(|v| v.is_finite())?;
                Some((v, lag(r, z)))
            })
        };
        let curves = match quantities.first() {
            Some(q) => ratio_curves(q),
            None => zeta_curves(zeta, r_max, sweep.as_ref()),
        };
        let lower_curves = quantities.get(1).map(|q| ratio_curves(q));
        let ratios = match (&d.ratios, quantities.first()) {
            (Some(fr), Some(q)) => fr
                .ratio
                .zip(q.value)
                .map(|(r, v)| (r, v, ratios.first().map_or(f64::NAN, |p| p.2)))
                .into_iter()
                .collect(),
            _ => ratios,
        };
        let varies = match (&sweep, zeta) {
            (Some(s), Some(z)) => s.amplitude_varies(z),
            _ => false,
        };
        let standard_peak = curves
            .iter()
            .filter(|c| c.color != SYSTEM_COLOR)
            .flat_map(|c| c.points.iter().map(|p| p.1))
            .fold(1.0, f64::max);
        let peak = curves
            .iter()
            .flat_map(|c| c.points.iter().map(|p| p.1))
            .fold(1.0, f64::max);
        let m_max = 1.06 * peak.min(FR_PEAK_CAP * standard_peak);
        // The driving frequencies, as the worked example states them: read off the numeric
        // solution.
        let points: Vec<(f64, f64, f64)> =
            ratios.iter().copied().filter(|p| p.1 <= m_max).collect();

        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, FR_SIZE).into_drawing_area();
            root.fill(&WHITE).map_err(plot_error)?;
            let body = root
                .titled(
                    &format!("{}: frequency response", d.model.title),
                    (FONT, 24).into_font(),
                )
                .map_err(plot_error)?;
            let (upper, lower) = body.split_vertically(FR_UPPER);
            // The magnification.
            let y_desc = match quantities.first() {
                Some(q) => ratio_label(&q.name),
                None if varies => "X ωₙ²/f, f the drive at the file's ω".to_string(),
                None => "magnification X ωₙ²/f".to_string(),
            };
            let mut chart = styled_chart(
                &upper,
                Axes {
                    x: 0.0..r_max,
                    y: 0.0..m_max,
                    x_desc: "r = ω/ωₙ",
                    y_desc: &y_desc,
                    y_labels: Y_LABELS,
                    margin_top: 10,
                    margin_bottom: 0,
                },
            )?;
            for c in &curves {
                let style = c.color.stroke_width(c.width);
                let xy: Vec<(f64, f64)> = c.points.iter().map(|p| (p.0, p.1)).collect();
                chart
                    .draw_series(
                        clip_above(&xy, m_max)
                            .into_iter()
                            .map(move |run| PathElement::new(run, style)),
                    )
                    .map_err(plot_error)?
                    .label(c.label.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], style));
            }
            if !points.is_empty() {
                chart
                    .draw_series(
                        points
                            .iter()
                            .map(|p| Circle::new((p.0, p.1), 6, BLACK.filled())),
                    )
                    .map_err(plot_error)?
                    .label("driving frequency")
                    .legend(|(x, y)| Circle::new((x + 12, y), 5, BLACK.filled()));
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .margin(12)
                .label_font((FONT, 16).into_font())
                .background_style(WHITE)
                .border_style(RGBColor(180, 180, 180))
                .draw()
                .map_err(plot_error)?;

            if let (Some(lower_curves), Some(q)) = (&lower_curves, quantities.get(1)) {
                let top = lower_curves
                    .iter()
                    .flat_map(|c| c.points.iter().map(|p| p.1))
                    .fold(1.0, f64::max)
                    .min(FR_RATIO_CAP);
                let y_max = 1.06 * top;
                let mut chart = styled_chart(
                    &lower,
                    Axes {
                        x: 0.0..r_max,
                        y: 0.0..y_max,
                        x_desc: "r = ω/ωₙ",
                        y_desc: &ratio_label(&q.name),
                        y_labels: Y_LABELS,
                        margin_top: 20,
                        margin_bottom: 10,
                    },
                )?;
                for c in lower_curves {
                    let style = c.color.stroke_width(c.width);
                    let xy: Vec<(f64, f64)> = c.points.iter().map(|p| (p.0, p.1)).collect();
                    chart
                        .draw_series(
                            clip_above(&xy, y_max)
                                .into_iter()
                                .map(move |run| PathElement::new(run, style)),
                        )
                        .map_err(plot_error)?;
                }
                if let (Some(r), Some(v)) = (d.ratios.as_ref().and_then(|x| x.ratio), q.value) {
                    chart
                        .draw_series(std::iter::once(Circle::new((r, v), 6, BLACK.filled())))
                        .map_err(plot_error)?;
                }
            }

            // The phase.
            if lower_curves.is_none() {
                let mut chart = styled_chart(
                    &lower,
                    Axes {
                        x: 0.0..r_max,
                        y: 0.0..180.0,
                        x_desc: "r = ω/ωₙ",
                        y_desc: "lag φ − ψ (°)",
                        y_labels: 10,
                        margin_top: 20,
                        margin_bottom: 10,
                    },
                )?;
                for c in &curves {
                    chart
                        .draw_series(LineSeries::new(
                            c.points.iter().map(|p| (p.0, p.2)),
                            c.color.stroke_width(c.width),
                        ))
                        .map_err(plot_error)?;
                }
                chart
                    .draw_series(
                        points
                            .iter()
                            .map(|p| Circle::new((p.0, p.2), 6, BLACK.filled())),
                    )
                    .map_err(plot_error)?;
            }
            root.present().map_err(plot_error)?;
        }
        Ok(svg)
    })
}

/// A quantity's name as plain text for an axis: `F_T/(Y*k)` → `F_T/(Y k)`, Greek names and
/// subscripts as [`display_symbol`](crate::format::names::display_symbol) writes them.
fn ratio_label(e: &Expr) -> String {
    let text = crate::print::text(e).replace('*', " ");
    let mut out = String::new();
    let mut word = String::new();
    for ch in text.chars().chain(std::iter::once('\0')) {
        if ch.is_alphanumeric() || ch == '_' {
            word.push(ch);
            continue;
        }
        if !word.is_empty() {
            out.push_str(&crate::format::names::display_symbol(&word));
            word.clear();
        }
        if ch != '\0' {
            out.push(ch);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinning() {
        let s: Vec<(f64, f64)> = (0..1001).map(|i| (i as f64, 0.0)).collect();
        let t = thin(&s);
        assert_eq!(t.len(), MARKERS);
        assert_eq!(t.first(), Some(&(0.0, 0.0)));
        assert_eq!(t.last(), Some(&(1000.0, 0.0)));
        let few: Vec<(f64, f64)> = vec![(0.0, 1.0), (1.0, f64::NAN)];
        assert_eq!(thin(&few), vec![(0.0, 1.0)]);
    }
}

//! The page's interactive part: the driving-frequency sliders, the readouts and the script
//! context (the response plan printed as JavaScript, the base motion, the animation's kind).

use super::*;

/// The slider, the readouts, the plot and the animation.
#[derive(Debug, Serialize)]
pub(super) struct ExploreContext {
    /// The coordinate, inline MathML.
    pub(super) q: String,
    /// The coordinate as plain text, escaped (for SVG text, which shows no MathML).
    pub(super) q_text: String,
    /// The coordinate's unit, escaped (may be empty).
    pub(super) unit: String,
    /// One slider per driving parameter (none without one).
    pub(super) sliders: Vec<SliderContext>,
    /// The kind of system the animation draws (`SystemKind::name`: `horizontal`, ...).
    pub(super) sketch: &'static str,
    /// The base's motion as plain text, escaped (`y(t)`; empty without one).
    pub(super) base_text: String,
    /// The generated script: the model's data and functions.
    pub(super) script: ScriptContext,
    /// The number of grid points.
    pub(super) samples: usize,
    /// The duration, as a number.
    pub(super) duration: String,
    /// True when the equation has a damping term: the animation draws a damper.
    pub(super) damped: bool,
    /// True when a pendulum's stiffness has a part gravity does not give: its spring is drawn.
    pub(super) spring: bool,
}

/// The driving-frequency slider.
#[derive(Debug, Serialize)]
pub(super) struct SliderContext {
    /// The parameter, inline MathML.
    pub(super) symbol: String,
    /// The parameter's name, escaped: the key of the page's link (`?omega_b=VALUE`).
    pub(super) key: String,
    /// Its unit, escaped.
    pub(super) unit: String,
    /// The range and step, as numbers.
    pub(super) min: String,
    /// The upper end.
    pub(super) max: String,
    /// The step of the slider (the number field takes any value).
    pub(super) step: String,
    /// The file's value, as a number.
    pub(super) value: String,
    /// True when the forcing frequency is the parameter itself (then "set to omega_n" is
    /// offered).
    pub(super) is_frequency: bool,
}

/// The generated part of the script.
#[derive(Debug, Serialize)]
pub(super) struct ScriptContext {
    /// `"name": value` entries of the parameters' values.
    pub(super) defaults: Vec<String>,
    /// The initial position, a JavaScript expression.
    pub(super) q0: String,
    /// The initial velocity, a JavaScript expression.
    pub(super) v0: String,
    /// The keys of the driving parameters, string literals.
    pub(super) drives: Vec<String>,
    /// The kind of system the animation draws, a string literal.
    pub(super) sketch: String,
    /// `$base($P, t)`: the prescribed motion that moves a base-excited system's base (the
    /// first one; `0` without one).
    pub(super) base: JsFunction,
    /// The coordinate's name, a string literal.
    pub(super) q: String,
    /// The coordinate's unit, a string literal.
    pub(super) unit: String,
    /// The duration, a number.
    pub(super) duration: String,
    /// The number of grid points.
    pub(super) samples: usize,
    /// The beats threshold, a number.
    pub(super) beats: String,
    /// The resonance tolerance, a number.
    pub(super) tolerance: String,
    /// `$plan`.
    pub(super) plan: JsFunction,
}

/// The body of a generated function of `($P, $q0, $v0, t)`.
#[derive(Debug, Serialize, Default)]
pub(super) struct JsFunction {
    /// Statements.
    pub(super) lines: Vec<String>,
    /// The returned expression.
    pub(super) value: String,
}

/// The parameter locals of a generated function: (local symbol, key of `$P`).
pub(super) struct Scope {
    pub(super) params: Vec<(Symbol, String)>,
}

impl Scope {
    /// A function body returning `value` (which reads `reads`), with the parameter locals
    /// that it needs. Errors name a symbol that nothing binds.
    pub(super) fn function(
        &self,
        value: String,
        reads: BTreeSet<Symbol>,
    ) -> Result<JsFunction, String> {
        let mut lines = Vec::new();
        let mut bound = BTreeSet::new();
        for (local, key) in &self.params {
            if reads.contains(local) {
                lines.push(format!(
                    "const {} = $P[{}];",
                    js_ident(local),
                    js_string(key)
                ));
                bound.insert(local.clone());
            }
        }
        if let Some(s) = reads.iter().find(|s| !bound.contains(s)) {
            return Err(format!(
                "The response uses <code>{}</code>, which is not a parameter.",
                escape_html(&s.to_string())
            ));
        }
        Ok(JsFunction { lines, value })
    }
}

/// The nice number at or above `x > 0`: 1, 2, 2.5 or 5 times a power of ten.
pub(super) fn nice_ceil(x: f64) -> f64 {
    let exp = x.log10().floor() as i32;
    let scaled = |m: f64| {
        if exp >= 0 {
            m * 10f64.powi(exp)
        } else {
            m / 10f64.powi(-exp)
        }
    };
    [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .map(scaled)
        .find(|v| *v >= x)
        .unwrap_or_else(|| scaled(10.0))
}

pub(super) fn explore(d: &Derivation) -> Result<ExploreContext, String> {
    let m = &d.model;
    let missing = m.missing_values();
    if !missing.is_empty() {
        return Err(format!(
            "Some parameters have no value in the file ({}), so there is nothing to plot or animate.",
            missing
                .iter()
                .map(|n| inline(&print::mathml(&Expr::var(n))))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    let (Some((x0, v0)), Some(wn_value)) = (&d.initial, d.standard.omega_n_value.as_ref()) else {
        return Err("The response has no numbers, so there is nothing to plot.".to_string());
    };
    let duration = m.duration;
    if !(duration.is_finite() && duration > 0.0) {
        return Err("The duration is not a positive number of seconds.".to_string());
    }
    let plan = Plan::of(d).ok_or_else(|| {
        "The forcing is not a sum of polynomials times sines and cosines of t, so the page cannot evaluate the response.".to_string()
    })?;
    let drives = drive_params(d, &plan);
    let picture = crate::derive::sketch(d);
    let sketch = picture.kind.name();
    let base = base_function(d)?;
    let keys: Vec<&Parameter> = drives.iter().map(|(p, _)| *p).collect();
    let script = script(d, x0, v0, &keys, sketch, base, plan_function(d, &plan)?);
    let sliders = drives
        .iter()
        .filter_map(|(p, w)| slider(p, w, wn_value))
        .collect();
    let unit = unit::html(&m.coordinate.unit);
    Ok(ExploreContext {
        sketch,
        base_text: m.prescribed.first().map_or(String::new(), |p| {
            escape_html(&format!("{}(t)", plain_name(&p.name)))
        }),
        q: inline(&q_mathml(&m.coordinate.symbol, 0)),
        q_text: escape_html(&plain_name(&m.coordinate.symbol)),
        unit,
        sliders,
        script,
        samples: PAGE_SAMPLES,
        duration: number(duration),
        damped: !d.eom.damping.is_zero(),
        spring: picture.spring,
    })
}

/// The nonzero forcing frequencies of the plan, in order.
pub(super) fn frequencies(plan: &Plan) -> Vec<Expr> {
    plan.drives
        .iter()
        .map(|dr| dr.s.1.clone())
        .filter(|w| !w.is_zero())
        .collect()
}

/// The driving parameters, in file order: for each nonzero forcing frequency, the only
/// parameter with a value in it, with the first frequency it sets; each parameter once.
pub(super) fn drive_params<'a>(d: &'a Derivation, plan: &Plan) -> Vec<(&'a Parameter, Expr)> {
    let mut out: Vec<(&Parameter, Expr)> = Vec::new();
    // A waveform's frequencies are all set by its period: no driving-frequency parameter.
    if d.model.drive.is_some() {
        return out;
    }
    for w in frequencies(plan) {
        let in_freq = w.symbols();
        let mut candidates = d
            .model
            .parameters
            .iter()
            .filter(|p| p.value.is_some() && in_freq.contains(&Symbol::new(&p.name)));
        if let (Some(p), None) = (candidates.next(), candidates.next()) {
            if !out.iter().any(|(q, _)| q.name == p.name) {
                out.push((p, w));
            }
        }
    }
    // In the file's order of the parameters.
    out.sort_by_key(|(p, _)| d.model.parameters.iter().position(|q| q.name == p.name));
    out
}

pub(super) fn slider(p: &Parameter, first: &Expr, wn: &Expr) -> Option<SliderContext> {
    let w0 = p.value.as_ref().and_then(Expr::to_f64)?;
    let wn = wn.to_f64()?;
    let top = (2.0 * wn).max(1.25 * w0.abs());
    if !(top.is_finite() && top > 0.0) {
        return None;
    }
    let max = nice_ceil(top);
    let step = max / 1000.0;
    Some(SliderContext {
        symbol: inline(&print::mathml(&Expr::var(&p.name))),
        key: escape_html(&p.name),
        unit: unit::html(p.si_unit()),
        min: "0".to_string(),
        max: number(max),
        step: number(step),
        value: number(w0),
        is_frequency: first.as_sym() == Some(&Symbol::new(&p.name)),
    })
}

/// `$plan($P, $q0, $v0)`: the response plan with the parameters' values.
pub(super) fn plan_function(d: &Derivation, plan: &Plan) -> Result<JsFunction, String> {
    let (scope, rename) = param_scope(d);
    let mut reads = BTreeSet::new();
    let mut js = |e: &Expr| {
        let e = if rename.is_empty() {
            e.clone()
        } else {
            e.subs(&rename)
        };
        reads.extend(e.symbols());
        print::js(&e)
    };
    let drives: Vec<String> = plan
        .drives
        .iter()
        .map(|dr| {
            format!(
                "{{ c: [{}, {}], s: [{}, {}], k: {} }}",
                js(&dr.c.0),
                js(&dr.c.1),
                js(&dr.s.0),
                js(&dr.s.1),
                dr.k
            )
        })
        .collect();
    let value = format!(
        "{{ a1: {}, a0: {}, x0: $q0, v0: $v0, drives: [{}] }}",
        js(&plan.a1),
        js(&plan.a0),
        drives.join(", ")
    );
    scope.function(value, reads)
}

/// `$base($P, t)`: the first prescribed motion, in the parameters' values (`0` without one).
pub(super) fn base_function(d: &Derivation) -> Result<JsFunction, String> {
    let Some(motion) = d.model.prescribed.first() else {
        return Ok(JsFunction {
            lines: Vec::new(),
            value: "0".to_string(),
        });
    };
    let (scope, rename) = param_scope(d);
    let e = motion.expr.subs(&rename);
    let reads = e.symbols().into_iter().filter(|s| !s.is_time()).collect();
    scope.function(print::js(&e), reads)
}

/// The parameter locals of a generated function, and the renaming of the parameters whose
/// names are not JavaScript identifiers.
pub(super) fn param_scope(d: &Derivation) -> (Scope, BTreeMap<Symbol, Expr>) {
    let mut names = Names::default();
    let mut params = Vec::new();
    let mut rename: BTreeMap<Symbol, Expr> = BTreeMap::new();
    for p in &d.model.parameters {
        let sym = Symbol::new(&p.name);
        let local = Symbol::new(&names.fresh(&js_ident(&sym)));
        if local != sym {
            rename.insert(sym, Expr::sym(local.clone()));
        }
        params.push((local, p.name.clone()));
    }
    (Scope { params }, rename)
}

/// The script's context: the data of the model and its plan.
pub(super) fn script(
    d: &Derivation,
    x0: &Expr,
    v0: &Expr,
    drives: &[&Parameter],
    sketch: &str,
    base: JsFunction,
    plan: JsFunction,
) -> ScriptContext {
    let m = &d.model;
    let defaults = m
        .parameters
        .iter()
        .map(|p| {
            let v = p.value.as_ref().map_or("NaN".to_string(), print::js);
            format!("{}: {v}", js_string(&p.name))
        })
        .collect();
    ScriptContext {
        defaults,
        q0: print::js(x0),
        v0: print::js(v0),
        drives: drives.iter().map(|p| js_string(&p.name)).collect(),
        sketch: js_string(sketch),
        base,
        q: js_string(&plain_name(&m.coordinate.symbol)),
        unit: js_string(&m.coordinate.unit),
        duration: number(m.duration),
        samples: PAGE_SAMPLES,
        beats: number(BEATS_RELATIVE_DETUNING),
        tolerance: number(RESONANCE_TOLERANCE),
        plan,
    }
}

//! The LaTeX worked example, the LaTeX step fragment and the Markdown step log: escaping, the
//! exact LaTeX of key equations for the module's two examples, the data table, determinism,
//! every rule id in order, and pdflatex over every generated document (every file in
//! `derivations/`, plus documents with awkward text and with symbolic parameters).

use harmonic::derive::Derivation;
use harmonic::emit::{
    escape_latex, render_all, steps_document, steps_fragment, steps_latex, steps_markdown,
    worked_example, worked_example_checked, Templates,
};
use harmonic::report::derive_source;
use std::path::{Path, PathBuf};
use std::process::Command;

fn derivations_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("derivations")
}

/// Every derivation file, sorted by name.
fn derivation_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(derivations_dir())
        .expect("derivations/ exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no derivation files");
    files
}

fn derive_text(file: &str, source: &str) -> Derivation {
    derive_source(file, source).unwrap_or_else(|f| panic!("{file} does not derive:\n{f}"))
}

fn derive_file(path: &Path) -> Derivation {
    let source = std::fs::read_to_string(path).expect("readable");
    derive_text(
        &format!(
            "derivations/{}",
            path.file_name().unwrap().to_string_lossy()
        ),
        &source,
    )
}

fn example(name: &str) -> Derivation {
    derive_file(&derivations_dir().join(format!("{name}.toml")))
}

fn templates() -> Templates {
    Templates::new().expect("the embedded templates compile")
}

fn tex(d: &Derivation) -> String {
    worked_example_checked(d, &templates()).expect("the worked example renders")
}

/// Fails with every expected snippet that is missing, not just the first.
fn assert_contains_all(doc: &str, what: &str, snippets: &[&str]) {
    let missing: Vec<&&str> = snippets.iter().filter(|s| !doc.contains(**s)).collect();
    assert!(
        missing.is_empty(),
        "{what} lacks:\n{}",
        missing
            .iter()
            .map(|s| format!("  {s}"))
            .collect::<Vec<_>>()
            .join("\n")
    );
}

// ----- escaping ------------------------------------------------------------------------------

#[test]
fn escape_latex_cases() {
    let cases: &[(&str, &str)] = &[
        ("spring", "spring"),
        ("omega_n", "omega\\_n"),
        ("100% & $ # {x}", "100\\% \\& \\$ \\# \\{x\\}"),
        ("a\\b", "a\\textbackslash{}b"),
        ("x^2 ~ y", "x\\textasciicircum{}2 \\textasciitilde{} y"),
        ("sin(theta) ≈ theta", "sin(theta) $\\approx$ theta"),
        ("r = ±i omega_n", "r = $\\pm$i omega\\_n"),
        ("cos A − cos B", "cos A $-$ cos B"),
        ("∂T/∂x", "$\\partial$T/$\\partial$x"),
        ("x' and x''", "x' and x''"),
        ("θ′", "$\\theta$$'$"),
        ("(13)–(17)", "(13)--(17)"),
        ("l'Hôpital", "l'Hôpital"),
        ("a\nb", "a b"),
        ("☃", "[U+2603]"),
    ];
    let failures: Vec<String> = cases
        .iter()
        .filter_map(|(input, want)| {
            let got = escape_latex(input);
            (got != *want).then(|| format!("{input:?}\n   want {want:?}\n    got {got:?}"))
        })
        .collect();
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

// ----- the module's examples -----------------------------------------------------------------

#[test]
fn spring_mass_worked_example() {
    let doc = tex(&example("spring_mass"));
    assert_contains_all(
        &doc,
        "spring_mass worked example",
        &[
            // the data table, with the initial conditions
            r"$k$ & $1000$ & N/m & spring stiffness \\",
            r"$m$ & $10$ & kg & mass \\",
            r"$F_{0}$ & $100$ & N & amplitude of the driving force \\",
            r"$\omega$ & $8.16$ & rad/s & driving frequency (exactly 204/25) \\",
            r"$x_{0} = x(0)$ & $0.01$ & m & initial position \\",
            r"$v_{0} = \dot{x}(0)$ & $0.01$ & m/s & initial velocity \\",
            // the free-body sum, term by term with the labels, and the equation of motion (2)
            r"m \ddot{x} =",
            r"- \underbrace{k x}_{\text{spring}}",
            r"+ \underbrace{F_{0} \cos\left(\omega t\right)}_{\text{applied force}}",
            r"m \ddot{x} + k x = F_{0} \cos\left(\omega t\right) \tag*{(2)}",
            // standard form (3) and the natural frequency, symbolic then numeric
            r"\ddot{x} + \frac{k x}{m} = \frac{F_{0}}{m} \cos\left(\omega t\right) \tag*{(3)}",
            r"\omega_{n} = \sqrt{\frac{k}{m}} = 10\ \mathrm{rad/s}",
            r"$\omega_{n} = 10$~rad/s",
            r"f_{0} = \frac{F_{0}}{m} = 10",
            // the general solution: guess (4), amplitude (6), total response (12)
            r"x_{p} = X \cos\left(\omega t\right) \tag*{(4)}",
            r"X = \frac{f_{0}}{\omega_{n}^{2} - \omega^{2}} \tag*{(6)}",
            r"\frac{v_{0}}{\omega_{n}} \sin\left(\omega_{n} t\right)",
            // the resonance case, with its condition, and the modification rule (18)
            // (the case that the numbers select in full, the resonance case in short)
            r"With the numbers of Table~1, $\omega = 8.16 \ne \omega_{n} = 10$, so the case $\omega \neq \omega_{n}$ applies.",
            r"\subsection*{Case $\omega \neq \omega_{n}$}",
            r"\paragraph{Case $\omega = \omega_{n}$: resonance.} The particular solution is",
            r"x_{p} = \frac{f_{0} t}{2 \omega_{n}} \sin\left(\omega_{n} t\right) \tag*{(18), (19)}",
            // with the numbers
            r"X = \frac{3125}{10442} \approx 0.299272 \tag*{(6)}",
            r"A_{2} &= -\frac{151029}{522100} \approx -0.289272",
            r"x(t) = \frac{1}{1000} \sin\left(10 t\right) + \frac{3125}{10442} \cos\left(\frac{204}{25} t\right) - \frac{151029}{522100} \cos\left(10 t\right) \tag*{(12)}",
            r"x(t) \approx 0.001 \sin\left(10 t\right) + 0.299272 \cos\left(8.16 t\right) - 0.289272 \cos\left(10 t\right)",
            // the plot and the check
            r"\addplot[thick, blue!70!black] table[x=t, y=x]{\responsetable};",
            r"xmin=0, xmax=10,",
            r"peak of the integrated linear equation",
            r"the closed form is verified",
            // the reference
            r"\emph{Engineering Vibration}, 3rd ed.",
        ],
    );
    // With every case in full (`--cases all`), the resonance case is derived step by step.
    let all = worked_example_checked(
        &example("spring_mass"),
        &templates().with_cases(harmonic::emit::Cases::All),
    )
    .expect("renders");
    assert_contains_all(
        &all,
        "spring_mass worked example with --cases all",
        &[
            r"\subsection*{Case $\omega \neq \omega_{n}$}",
            r"\subsection*{Case $\omega = \omega_{n}$: resonance}",
            r"x_{p} = X t \sin\left(\omega_{n} t\right) \tag*{(18)}",
            r"X = \frac{f_{0}}{2 \omega_{n}} \tag*{(19)}",
        ],
    );
    assert!(!all.contains("Other cases"));
    // The table of the plot starts at x(0) = 0.01 and has one row per sample.
    assert!(
        doc.contains("t x \\\\\n0 0.01 \\\\\n"),
        "the plot table starts at (0, 0.01)"
    );
    let rows = doc
        .lines()
        .filter(|l| l.ends_with(" \\\\") && l.starts_with(|c: char| c.is_ascii_digit()))
        .count();
    assert_eq!(rows, harmonic::emit::PLOT_SAMPLES, "rows of the plot table");
    assert!(
        !doc.contains("original nonlinear"),
        "no approximation, no nonlinear curve"
    );
}

#[test]
fn spring_pendulum_worked_example() {
    let doc = tex(&example("spring_pendulum"));
    assert_contains_all(
        &doc,
        "spring_pendulum worked example",
        &[
            r"$a$ & $\frac{1}{2} l = 0.25$ & m & distance from the pivot to the spring attachment \\",
            r"$g$ & $9.81$ & m/s$^{2}$ & gravitational acceleration \\",
            r"$M_{0}$ & $10$ & N\,m & amplitude of the motor moment \\",
            r"$\omega$ & $4 \pi \approx 12.5664$ & rad/s & driving frequency of the motor \\",
            r"$\theta_{0} = \theta(0)$ & $0.175$ & rad & initial angle \\",
            r"$v_{0} = \dot{\theta}(0)$ & $0$ & rad/s & initial angular velocity \\",
            r"its moment of inertia about the pivot is $J = m l^{2}$",
            r"- \underbrace{m g l \sin\left(\theta\right)}_{\text{gravity}}",
            r"- \underbrace{k a^{2} \sin\left(\theta\right) \cos\left(\theta\right)}_{\text{spring}}",
            r"+ \underbrace{M_{0} \cos\left(\omega t\right)}_{\text{motor}}",
            // the small-angle step: which terms changed, before -> after
            r"The gravity and spring terms are nonlinear in $\theta$.",
            r"\text{gravity:} \quad -m g l \sin\left(\theta\right) &\approx -m g l \theta",
            r"\text{spring:} \quad -k a^{2} \sin\left(\theta\right) \cos\left(\theta\right) &\approx -k a^{2} \theta",
            r"m l^{2} \ddot{\theta} + \left(m g l + k a^{2}\right) \theta = M_{0} \cos\left(\omega t\right) \tag*{(2)}",
            r"\omega_{n} = \sqrt{\frac{m g l + k a^{2}}{m l^{2}}} = \frac{\sqrt{553}}{5} \approx 4.70319\ \mathrm{rad/s}",
            r"f_{0} = \frac{M_{0}}{m l^{2}} = 20",
            r"X = -\frac{500}{400 \pi^{2} - 553} \approx -0.147282 \tag*{(6)}",
            r"\theta(t) \approx 0.322282 \cos\left(4.70319 t\right) - 0.147282 \cos\left(12.5664 t\right)",
            // the resonance decision is exact: pi is transcendental
            r"is a nonzero polynomial in $\pi$",
            // the linear peak (the module reads 0.45 off its plot) against the nonlinear one
            r"peak of the closed form & $0.46951$",
            r"peak of the integrated original equation & $0.4748",
            r"the small-angle approximation underestimates the largest angle",
            r"original nonlinear equation, integrated",
        ],
    );
}

#[test]
fn balance_and_energy_forms_give_the_same_response() {
    let response = |name: &str| {
        let doc = tex(&example(name));
        doc.lines()
            .find(|l| l.trim_start().starts_with(r"\theta(t) = "))
            .unwrap_or_else(|| panic!("{name}: no response line"))
            .to_string()
    };
    assert_eq!(
        response("spring_pendulum"),
        response("spring_pendulum_energy")
    );
    let energy = tex(&example("spring_pendulum_energy"));
    assert_contains_all(
        &energy,
        "spring_pendulum_energy worked example",
        &[
            r"\frac{d}{dt} \frac{\partial T}{\partial \dot{\theta}} - \frac{\partial T}{\partial \theta} + \frac{\partial V}{\partial \theta} = Q,",
            r"\frac{\partial T}{\partial \dot{\theta}} &=",
            r"\frac{\partial V}{\partial \theta} &=",
            r"T &= \frac{1}{2} m l^{2} \dot{\theta}^{2}, \\",
            r"V &= ",
            r"The potential term is nonlinear in $\theta$.",
        ],
    );
}

#[test]
fn beats_and_resonance_sections() {
    let beats = tex(&example("beats"));
    assert_contains_all(
        &beats,
        "beats",
        &[
            r"\subsection*{Beats}",
            r"\tag*{(15)}",
            r"T_{\mathrm{envelope}} = 4 \pi \approx 12.5664~\mathrm{s}. \tag*{(17)}",
            r"the audible beat period is half of it, $T_{\mathrm{beat}} = 2 \pi \approx 6.28319$~s",
            r"table[x=t, y=upper]",
            r"table[x=t, y=lower]",
        ],
    );
    let resonance = tex(&example("resonance"));
    assert_contains_all(
        &resonance,
        "resonance",
        &[
            r"\subsection*{Resonance}",
            r"equals the natural frequency $\omega_{n} = 10$",
            r"x_{p} = X t \sin\left(10 t\right) \tag*{(18)}",
            r"\tag*{(21)}",
            r"0.5 t \sin\left(10 t\right)",
            r"table[x=t, y=upper]",
        ],
    );
}

// ----- viscous damping -----------------------------------------------------------------------

/// The number after `\approx` in the line of `doc` that contains `needle`.
fn number_after(doc: &str, needle: &str) -> f64 {
    let line = doc
        .lines()
        .find(|l| l.contains(needle))
        .unwrap_or_else(|| panic!("no line with {needle:?}"));
    let tail = &line[line.find(needle).expect("found") + needle.len()..];
    let tail = &tail[tail
        .find("\\approx")
        .unwrap_or_else(|| panic!("no \\approx in {line:?}"))
        + "\\approx".len()..];
    let number: String = tail
        .trim_start()
        .chars()
        .take_while(|c| c.is_ascii_digit() || matches!(c, '.' | '-'))
        .collect();
    number
        .parse()
        .unwrap_or_else(|_| panic!("no number in {line:?}"))
}

#[test]
fn damped_worked_examples() {
    for (name, zeta, regime, heading) in [
        (
            "damped_light",
            "0.05",
            "underdamped",
            "Case $\\zeta < 1$: underdamped",
        ),
        (
            "damped_critical",
            "1",
            "critically damped",
            "Case $\\zeta = 1$: critically damped",
        ),
        (
            "damped_over",
            "1.5",
            "overdamped",
            "Case $\\zeta > 1$: overdamped",
        ),
        (
            "damped_resonance",
            "0.1",
            "underdamped",
            "Case $\\zeta < 1$: underdamped",
        ),
    ] {
        let d = example(name);
        let doc = tex(&d);
        let headings = [
            "Case $\\zeta < 1$: underdamped",
            "Case $\\zeta = 1$: critically damped",
            "Case $\\zeta > 1$: overdamped",
        ]
        .map(|h| {
            if h == heading {
                format!("\\subsection*{{{h}}}")
            } else {
                format!("\\paragraph{{{h}.}}")
            }
        });
        let zeta_row = format!(r"\zeta &= \frac{{c}}{{2 \sqrt{{k m}}}} = {zeta}.");
        let regime_sentence =
            format!(", so the system is {regime}, and the homogeneous solution is");
        assert_contains_all(
            &doc,
            name,
            &[
                "Worked example: a damped single-degree-of-freedom system",
                "so its equation numbers are not cited here",
                &zeta_row,
                r"m \ddot{x} + c \dot{x} + k x = F_{0} \cos\left(\omega t\right)",
                r"Comparing it with $\ddot{x} + 2 \zeta \omega_{n} \dot{x} + \omega_{n}^{2} x = f(t)$",
                // The three general cases, each with its homogeneous form: the one that the
                // numbers select in full, the others in short at the end.
                &headings[0],
                &headings[1],
                &headings[2],
                r"\left(A_{1} \sin\left(\omega_{d} t\right) + A_{2} \cos\left(\omega_{d} t\right)\right) e^{-\zeta \omega_{n} t}",
                r"\left(A_{1} + A_{2} t\right) e^{-\omega_{n} t}",
                r"x_{p} = X_{1} \cos\left(\omega t\right) + X_{2} \sin\left(\omega t\right)",
                &regime_sentence,
                // The split, the steady state, amplitude and phase, the magnification.
                r"\subsection*{Transient and steady state}",
                r"x_{\mathrm{transient}} &\approx",
                r"x_{\mathrm{steady}} &\approx",
                r"\section*{Steady-state amplitude and phase}",
                r"~\mathrm{rad} = ",
                r"the drive at this frequency is $f \cos\left(\omega t - \psi\right)$ per unit inertia",
                r"\frac{X \omega_{n}^{2}}{f} \approx",
                r"table[x=r, y=m]{\magnificationtable}",
                r"table[x=t, y=steady]{\responsetable}",
                r"\S\,2.1 and \S\,2.2.",
                r"the closed form is verified",
            ],
        );
        // No prose of the undamped module, and none of its equation numbers.
        for absent in [
            r"r = \pm i\,\omega_{n}",
            r"\tag*{(",
            "Numbers in the right margin",
            "differs from the natural frequency",
            "As long as the driving and natural frequencies are not equal",
        ] {
            assert!(!doc.contains(absent), "{name}: {absent:?} in the document");
        }
        // The magnification X k / F0 = 10 X (k = 1000, F0 = 100), X the exact steady amplitude.
        let x = d.steady[0]
            .amplitude
            .eval_f64(&Default::default())
            .expect("X");
        let shown = number_after(&doc, "\\frac{X \\omega_{n}^{2}}{f}");
        assert!(
            (shown - 10.0 * x).abs() <= 1e-5 * 10.0 * x,
            "{name}: magnification {shown} vs X k/F0 = {}",
            10.0 * x
        );
        // The phase in degrees is the phase in radians.
        let degrees = d.steady[0].phase.to_degrees();
        let line = doc
            .lines()
            .find(|l| l.contains("~\\mathrm{rad} = "))
            .expect("phase line");
        let shown: f64 = line
            .split("~\\mathrm{rad} = ")
            .nth(1)
            .and_then(|t| t.split('^').next())
            .and_then(|t| t.parse().ok())
            .expect("degrees");
        assert!(
            (shown - degrees).abs() <= 1e-4 * degrees.abs().max(1.0),
            "{name}: {line}"
        );
        // The step logs: the damping steps, no module equation numbers.
        let md = steps_markdown(&d);
        assert!(md.contains("treats undamped systems only"), "{name}");
        assert!(
            !md.contains("(Eq."),
            "{name}: an equation number in steps.md"
        );
        for rule in ["damping-ratio", "damped-frequency", "steady-state"] {
            assert!(md.contains(&format!("`{rule}`")), "{name}: {rule}");
        }
        let fragment = steps_latex(&d);
        assert!(
            !fragment.contains("(Eq.~"),
            "{name}: an equation number in the fragment"
        );
        assert!(
            fragment.contains(r"(case $\zeta > 1$)"),
            "{name}: the conditions as math"
        );
    }
    let resonance = tex(&example("damped_resonance"));
    assert!(resonance.contains("The system is driven at its natural frequency, $r = 1$"));
    assert!(resonance.contains(r"\phi &\approx 1.5708~\mathrm{rad} = 90^{\circ}."));
    let pendulum = tex(&example("damped_pendulum"));
    assert!(pendulum.contains("peak of the integrated original equation"));
}

// ----- every derivation file -----------------------------------------------------------------

#[test]
fn every_derivation_renders_deterministically() {
    for path in derivation_files() {
        let name = path.display().to_string();
        let a = derive_file(&path);
        let b = derive_file(&path);
        let t = templates();
        let first = render_all(&a, &t).unwrap_or_else(|e| panic!("{name}: {e}"));
        let second = render_all(&b, &templates()).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(first, second, "{name}: two renders differ");
        let get = |file: &str| {
            first
                .iter()
                .find(|(n, _)| n == file)
                .map(|(_, c)| String::from_utf8(c.clone()).expect("UTF-8"))
                .unwrap_or_else(|| panic!("{name}: no {file}"))
        };
        let md = get("steps.md");
        assert_eq!(
            md,
            steps_markdown(&a),
            "{name}: steps.md = steps --format markdown"
        );
        assert_eq!(md, steps_document(&a, &t).unwrap(), "{name}");
        let tex = get("worked_example.tex");
        assert!(
            tex.starts_with('%') && tex.trim_end().ends_with(r"\end{document}"),
            "{name}"
        );
        assert_eq!(steps_latex(&a), steps_fragment(&a, &t).unwrap(), "{name}");
    }
}

#[test]
fn markdown_has_every_rule_id_in_order() {
    for path in derivation_files() {
        let name = path.display().to_string();
        let d = derive_file(&path);
        let md = steps_markdown(&d);
        let mut from = 0;
        for (i, step) in d.steps.steps().iter().enumerate() {
            let item = format!("{}. `{}`", i + 1, step.rule.id());
            match md[from..].find(&item) {
                Some(at) => from += at + item.len(),
                None => panic!("{name}: step {item} is missing or out of order"),
            }
        }
        for heading in ["## Equation of motion", "## General solution"] {
            assert!(md.contains(heading), "{name}: no {heading}");
        }
        assert_eq!(md.matches("$$").count() % 2, 0, "{name}: unbalanced $$");
        assert!(!md.starts_with('\n'), "{name}: leading blank line");
        assert!(
            md.ends_with('\n') && !md.ends_with("\n\n"),
            "{name}: one final newline"
        );
    }
}

#[test]
fn latex_steps_have_every_rule_id_in_order() {
    let d = example("spring_pendulum");
    let fragment = steps_latex(&d);
    let mut from = 0;
    for step in d.steps.steps() {
        let item = format!(r"\item \texttt{{{}}}", step.rule.id());
        match fragment[from..].find(&item) {
            Some(at) => from += at + item.len(),
            None => panic!("step {item} is missing or out of order"),
        }
    }
    assert!(fragment.contains(r"\subsection*{With the numbers}"));
    assert!(fragment.contains(r"(case $\omega \neq \omega_{n}$)"));
}

// ----- pdflatex --------------------------------------------------------------------------------

fn pdflatex_available() -> bool {
    Command::new("pdflatex")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
}

/// Runs pdflatex on `source` in a fresh temporary directory; panics with the end of the log.
/// Returns the number of pages.
fn compile(name: &str, source: &str) -> usize {
    let dir = tempfile::tempdir().expect("temp dir");
    compile_in(dir.path(), name, source)
}

/// [`compile`] in `dir`, leaving `name.pdf` there.
fn compile_in(dir: &Path, name: &str, source: &str) -> usize {
    let file = dir.join(format!("{name}.tex"));
    std::fs::write(&file, source).expect("write");
    let out = Command::new("pdflatex")
        .args([
            "-interaction=nonstopmode",
            "-halt-on-error",
            "-no-shell-escape",
        ])
        .arg(&file)
        .current_dir(dir)
        .output()
        .expect("pdflatex runs");
    let log = std::fs::read_to_string(dir.join(format!("{name}.log"))).unwrap_or_default();
    let errors: Vec<&str> = log.lines().filter(|l| l.starts_with('!')).collect();
    assert!(
        out.status.success() && dir.join(format!("{name}.pdf")).exists(),
        "pdflatex failed on {name}: {errors:?}\n{}",
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .rev()
            .take(30)
            .collect::<Vec<_>>()
            .into_iter()
            .rev()
            .collect::<Vec<_>>()
            .join("\n")
    );
    assert!(
        !log.contains("Overfull \\hbox"),
        "{name}: an overfull line (text or equation wider than the page)"
    );
    // "Output written on NAME.pdf (5 pages, 123456 bytes)."
    log.split("Output written on")
        .nth(1)
        .and_then(|rest| rest.split('(').nth(1))
        .and_then(|rest| rest.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("{name}: no page count in the log"))
}

/// The response plot of a small amplitude (a rotating unbalance, |x| < 7e-4 m) has distinct,
/// readable tick labels: pgfplots is told the common factor `10^-4`, so the labels read
/// `-5 0 5` instead of `0 0 0` in fixed-point format.
#[test]
fn small_amplitudes_get_readable_tick_labels() {
    if !pdflatex_available() {
        eprintln!("SKIPPED small_amplitudes_get_readable_tick_labels: pdflatex is not installed (CI installs it; see .ci/run)");
        return;
    }
    let d = derive_file(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("derivations/unbalance.toml")
            .as_path(),
    );
    let dir = tempfile::tempdir().expect("temp dir");
    compile_in(dir.path(), "unbalance", &tex(&d));
    let out = Command::new("pdftotext")
        .args(["-layout", "unbalance.pdf", "-"])
        .current_dir(dir.path())
        .output()
        .expect("pdftotext runs (poppler-utils; CI installs it)");
    let text = String::from_utf8_lossy(&out.stdout);
    let plot: Vec<&str> = text
        .lines()
        .skip_while(|l| !l.contains("Plot of the response"))
        .take_while(|l| !l.contains("Check against numerical integration"))
        .collect();
    assert!(!plot.is_empty(), "no plot section in\n{text}");
    assert!(
        plot.iter().any(|l| l.contains("10−4")),
        "no common factor 10^-4 on the axis:\n{}",
        plot.join("\n")
    );
    // The y tick labels are the lines that hold one number and nothing else.
    let ticks: std::collections::BTreeSet<String> = plot
        .iter()
        .map(|l| l.trim().replace('−', "-"))
        .filter(|l| l.parse::<f64>().is_ok())
        .collect();
    assert!(
        ticks.len() >= 3,
        "y tick labels {ticks:?} should be at least three distinct numbers"
    );
}

/// A minimal document around the step fragment.
fn wrap_fragment(fragment: &str) -> String {
    format!(
        "\\documentclass{{article}}\n\\usepackage[T1]{{fontenc}}\n\\usepackage[utf8]{{inputenc}}\n\\usepackage{{lmodern}}\n\\usepackage{{amsmath,amssymb}}\n\\usepackage[margin=2cm]{{geometry}}\n\\begin{{document}}\n{fragment}\n\\end{{document}}\n"
    )
}

/// Runs `job` on every item, on as many threads as the machine has cores (pdflatex is one
/// process per document).
fn in_parallel<T: Sync>(items: &[T], job: impl Fn(&T) + Sync) {
    let workers = std::thread::available_parallelism().map_or(2, |n| n.get());
    let next = std::sync::atomic::AtomicUsize::new(0);
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..workers)
            .map(|_| {
                scope.spawn(|| loop {
                    let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some(item) = items.get(i) else { break };
                    job(item);
                })
            })
            .collect();
        for h in handles {
            h.join().unwrap_or_else(|e| std::panic::resume_unwind(e));
        }
    });
}

#[test]
fn pdflatex_compiles_every_worked_example() {
    if !pdflatex_available() {
        eprintln!("SKIPPED pdflatex_compiles_every_worked_example: pdflatex is not installed (CI installs it; see .ci/run)");
        return;
    }
    let mut documents = Vec::new();
    // The page targets of the worked examples: an undamped system in at most 4 pages, a
    // damped one under a single driving frequency in at most 5, the "Other cases" included.
    let mut targets = Vec::new();
    for path in derivation_files() {
        let d = derive_file(&path);
        let stem = path.file_stem().unwrap().to_string_lossy().to_string();
        let target = match (&d.damping, d.steady.len()) {
            (None, _) => Some(4),
            (Some(_), 1) => Some(5),
            (Some(_), _) => None,
        };
        targets.push((stem.clone(), target));
        let doc = tex(&d);
        // The committed worked example is this document, so compiling it here covers it.
        let committed = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("generated")
            .join(&stem)
            .join("worked_example.tex");
        assert_eq!(
            std::fs::read_to_string(&committed).ok().as_deref(),
            Some(doc.as_str()),
            "{}: not the worked example that the derivation renders (rerun the README's first command)",
            committed.display()
        );
        documents.push((format!("{stem}_steps"), wrap_fragment(&steps_latex(&d))));
        documents.push((stem, doc));
    }
    let pages = std::sync::Mutex::new(std::collections::BTreeMap::new());
    in_parallel(&documents, |(name, source)| {
        let n = compile(name, source);
        pages.lock().expect("pages").insert(name.clone(), n);
    });
    let pages = pages.into_inner().expect("pages");
    // The README lists the page counts: `| 4 | beats, cantilever, … |`.
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md"))
        .expect("README.md");
    let mut listed = std::collections::BTreeMap::new();
    for line in readme.lines() {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        if let [_, count, names, _] = cells.as_slice() {
            if let Ok(count) = count.parse::<usize>() {
                for name in names.split(", ") {
                    let name = name.split(' ').next().unwrap_or_default();
                    listed.insert(name.to_string(), count);
                }
            }
        }
    }
    for (stem, target) in targets {
        assert_eq!(
            listed.get(&stem),
            Some(&pages[&stem]),
            "{stem}: the README's page count is not that of the compiled worked example"
        );
        let n = pages[&stem];
        eprintln!("{stem}: {n} pages");
        if let Some(target) = target {
            assert!(
                n <= target,
                "{stem}: the worked example takes {n} pages, over its target of {target}"
            );
        }
    }
}

/// The packages, classes and libraries that the LaTeX templates load, as the file names that
/// TeX looks up: `\usepackage[...]{a,b}` and `\RequirePackage` give `a.sty`, `b.sty`;
/// `\documentclass` a `.cls`; `\usetikzlibrary` and `\usepgfplotslibrary` their code files.
fn template_tex_files() -> Vec<(String, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("templates");
    let mut found = Vec::new();
    let mut stack = vec![root];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("templates/").flatten() {
            let path = entry.path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap_or_default();
            let shown = path
                .strip_prefix(env!("CARGO_MANIFEST_DIR"))
                .unwrap_or(&path)
                .display()
                .to_string();
            for (command, file) in [
                ("\\usepackage", "{}.sty"),
                ("\\RequirePackage", "{}.sty"),
                ("\\documentclass", "{}.cls"),
                ("\\usetikzlibrary", "tikzlibrary{}.code.tex"),
                ("\\usepgfplotslibrary", "pgfplotslibrary{}.code.tex"),
            ] {
                for (at, _) in text.match_indices(command) {
                    let rest = &text[at + command.len()..];
                    // Skip the options, then read the braced list.
                    let rest = if rest.starts_with('[') {
                        rest.find(']').map_or("", |end| &rest[end + 1..])
                    } else {
                        rest
                    };
                    let Some(list) = rest
                        .strip_prefix('{')
                        .and_then(|r| r.find('}').map(|end| &r[..end]))
                    else {
                        continue;
                    };
                    for name in list.split(',').map(str::trim).filter(|n| !n.is_empty()) {
                        found.push((shown.clone(), file.replace("{}", name)));
                    }
                }
            }
        }
    }
    found.sort();
    found.dedup();
    found
}

/// The Debian package that owns an installed file, if dpkg knows it.
fn debian_package_of(file: &Path) -> Option<String> {
    let real = std::fs::canonicalize(file).ok()?;
    let out = Command::new("dpkg").arg("-S").arg(&real).output().ok()?;
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text.lines().next()?;
    Some(line.split(':').next()?.trim().to_string())
}

/// What to install for a file TeX cannot find: the well-known owners of this project's
/// packages, otherwise how to look it up.
fn provider_hint(file: &str) -> String {
    let known = [
        ("lmodern.sty", "lmodern"),
        ("amssymb.sty", "texlive-base"),
        ("booktabs.sty", "texlive-latex-recommended"),
        ("pgfplots.sty", "texlive-pictures"),
        ("tikz.sty", "texlive-pictures"),
    ];
    match known.iter().find(|(f, _)| *f == file) {
        Some((_, package)) => format!("it is in the Debian package `{package}`"),
        None => format!("`apt-file search {file}` names the Debian package that provides it"),
    }
}

/// Every package, class and library that a LaTeX template loads is installed, and it comes
/// from a Debian package that `.ci/run` installs, so that a fresh machine compiles the worked
/// examples as this one does.
#[test]
fn template_packages_are_installed_by_ci() {
    if !pdflatex_available() {
        eprintln!("SKIPPED template_packages_are_installed_by_ci: pdflatex is not installed (CI installs it; see .ci/run)");
        return;
    }
    let ci = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(".ci/run"))
        .expect(".ci/run");
    let ci_packages: Vec<&str> = ci
        .lines()
        .filter(|l| !l.trim_start().starts_with('#'))
        .flat_map(|l| l.split_whitespace())
        .collect();
    let files = template_tex_files();
    assert!(
        files.iter().any(|(_, f)| f == "amsmath.sty"),
        "the template scan found no packages: {files:?}"
    );
    let mut problems = Vec::new();
    for (template, file) in &files {
        let out = Command::new("kpsewhich")
            .arg(file)
            .output()
            .expect("kpsewhich runs (it comes with pdflatex)");
        let path = String::from_utf8_lossy(&out.stdout).trim().to_string();
        if path.is_empty() {
            problems.push(format!(
                "{template} loads `{file}`, which TeX does not find: {}; add it to .ci/run",
                provider_hint(file)
            ));
            continue;
        }
        match debian_package_of(Path::new(&path)) {
            Some(package) if !ci_packages.contains(&package.as_str()) => problems.push(format!(
                "{template} loads `{file}` ({path}), from the Debian package `{package}`, which .ci/run does not install"
            )),
            Some(_) => {}
            None => eprintln!("note: dpkg does not know who provides {path}; not checked against .ci/run"),
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// Free text with every character LaTeX treats specially, in the title, labels and
/// descriptions, and a parameter without a value (so the solution stays symbolic).
const AWKWARD: &str = r#"
name = "awkward_text"
title = "50% of a_b & #1: {braces} ~ ^ \\ ≈ ± − ∂ θ′ — “quoted” ☃"
duration = 3.0
approximation = "none"

[coordinate]
symbol = "x"
unit = "m"
motion = "translation"

[parameters]
k     = { value = "1000", unit = "N/m", about = "spring_1 stiffness (100% & more) $5 #2" }
m     = { value = "10",   unit = "kg",  about = "mass ~ ^ {x} \\ path" }
F0    = { value = "100",  unit = "N",   about = "force ≈ 100 ± 1 N" }
omega = { value = "8.16", unit = "rad/s", about = "driving frequency" }

[initial]
position = "0.01"
velocity = "0"

[balance]
inertia = "m"
terms = [
  { label = "spring_1 & co. 100%", expr = "-k*x" },
  { label = "force #1 {F} ~ ^", expr = "F0*cos(omega*t)" },
]
"#;

const SYMBOLIC: &str = r#"
name = "symbolic"
title = "Spring-mass without numbers"
approximation = "none"

[coordinate]
symbol = "x"
unit = "m"
motion = "translation"

[parameters]
k     = { unit = "N/m",   about = "spring stiffness" }
m     = { unit = "kg",    about = "mass" }
F0    = { unit = "N",     about = "force amplitude" }
omega = { unit = "rad/s", about = "driving frequency" }

[initial]
position = "0"
velocity = "0"

[balance]
inertia = "m"
terms = [
  { label = "spring", expr = "-k*x" },
  { label = "applied force", expr = "F0*cos(omega*t)" },
]
"#;

#[test]
fn awkward_text_is_escaped() {
    let d = derive_text("awkward.toml", AWKWARD);
    let doc = tex(&d);
    assert_contains_all(
        &doc,
        "awkward text",
        &[
            r"50\% of a\_b \& \#1: \{braces\} \textasciitilde{} \textasciicircum{} \textbackslash{} $\approx$ $\pm$ $-$ $\partial$ $\theta$$'$ --- ``quoted'' [U+2603]",
            r"\item spring\_1 \& co. 100\%: $-k x$",
            r"\underbrace{k x}_{\text{spring\_1 \& co. 100\%}}",
            r"spring\_1 stiffness (100\% \& more) \$5 \#2",
        ],
    );
    let md = steps_markdown(&d);
    assert!(
        md.contains(r"50% of a\_b & \#1: {braces} \~ ^ \\ ≈"),
        "{}",
        md.lines().next().unwrap_or("")
    );
    if pdflatex_available() {
        compile("awkward_text", &doc);
        compile("awkward_text_steps", &wrap_fragment(&steps_latex(&d)));
    } else {
        eprintln!(
            "SKIPPED the pdflatex part of awkward_text_is_escaped: pdflatex is not installed"
        );
    }
}

#[test]
fn symbolic_parameters_give_a_symbolic_document() {
    let d = derive_text("symbolic.toml", SYMBOLIC);
    assert!(d.numeric.is_none());
    let doc = worked_example(&d, &templates(), None).expect("renders");
    assert_eq!(doc, tex(&d), "without numbers there is nothing to verify");
    assert!(doc.contains(r"Some parameters have no value ($k$, $m$, $F_{0}$, $\omega$)"));
    assert!(doc.contains(r"$k$ & (none) & N/m & spring stiffness \\"));
    assert!(doc.contains(r"\omega_{n} = \sqrt{\frac{k}{m}}"));
    assert!(!doc.contains(r"\section*{With the numbers}"));
    assert!(!doc.contains(r"\section*{Plot of the response}"));
    assert!(!doc.contains(r"\section*{Check against numerical integration}"));
    if pdflatex_available() {
        compile("symbolic", &doc);
    } else {
        eprintln!("SKIPPED the pdflatex part of symbolic_parameters_give_a_symbolic_document: pdflatex is not installed");
    }
}

/// The worked example's sketch of each kind of system (`derive::sketch`), with and without a
/// damper, set by the file's `sketch` key: the figure says which it draws, and each compiles
/// without an overfull line. The bundled files (compiled above) are drawn as what they are.
#[test]
fn every_sketch_compiles_with_and_without_a_damper() {
    let mut documents = Vec::new();
    for (file, damper) in [("spring_mass", false), ("damped_light", true)] {
        let source = std::fs::read_to_string(derivations_dir().join(format!("{file}.toml")))
            .expect("the file");
        for (kind, _) in harmonic::model::SystemKind::NAMES {
            let with = source.replacen(
                "\n[coordinate]",
                &format!("\nsketch = \"{kind}\"\n\n[coordinate]"),
                1,
            );
            assert_ne!(with, source);
            let doc = tex(&derive_text(file, &with));
            // Both files' stiffness `k` is free of gravity, so a pendulum has its spring.
            let comment = format!(
                "% The system: {kind}{}{}\n\\begin{{tikzpicture}}",
                if kind == "pendulum" {
                    ", with a spring"
                } else {
                    ""
                },
                if damper { ", with a damper" } else { "" }
            );
            assert!(doc.contains(&comment), "{file} as {kind}: {comment}");
            documents.push((format!("{file}_{kind}"), doc));
        }
    }
    let vertical = tex(&example("vertical_spring"));
    assert!(vertical.contains("% The system: vertical, its static equilibrium marked\n"));
    assert!(vertical.contains("{static\\\\equilibrium}"));
    if !pdflatex_available() {
        eprintln!(
            "SKIPPED every_sketch_compiles_with_and_without_a_damper: pdflatex is not installed"
        );
        return;
    }
    in_parallel(&documents, |(name, source)| {
        compile(name, source);
    });
}

/// What is too long for a page is left to the step log, and says so: the symbolic constants
/// and response of a fading drive (`decaying_drive`), and, with the numbers, an exact
/// particular solution over `π` polynomials (`damped_pendulum`), shown by its decimals. The
/// decimals are those of the exact coefficients shown just above it.
#[test]
fn long_forms_are_left_to_the_step_log() {
    let doc = tex(&example("decaying_drive"));
    let general = &doc[..doc.find(r"\section*{With the numbers}").expect("numbers")];
    assert!(general.contains("Written out it is long"), "{general}");
    assert!(
        !general.contains(r"\\ A_{1} &="),
        "the long constants are not shown"
    );
    let doc = tex(&example("damped_pendulum"));
    let numbers = &doc[doc.find(r"\section*{With the numbers}").expect("numbers")..];
    let x2 = number_after(numbers, r"X_{2} &= ");
    let needle = r"\theta &\approx ";
    let row = &numbers[numbers
        .find(needle)
        .expect("the total solution in decimals")..];
    let shown: f64 = row[needle.len()..]
        .split_whitespace()
        .next()
        .and_then(|s| s.parse().ok())
        .expect("a coefficient");
    assert_eq!(shown, x2, "the sine coefficient is X_2");
    // The homogeneous part stays one factor of its exponential.
    let row = &row[..row.find(r"\end{split}").expect("one display")];
    assert!(
        row.contains(r"\left(A_{1} \sin") && row.contains(r"\right) e^{-0.5 t}"),
        "{row}"
    );
}

/// A step the worked example gives a section of its own is not also listed among the steps
/// with the numbers: the transmissibility of base excitation, and the normalised amplitude of
/// an unbalance, are stated once.
#[test]
fn the_ratio_step_is_stated_once() {
    let mut seen = 0;
    for path in derivation_files() {
        let doc = tex(&derive_file(&path));
        let Some((_, after)) = doc
            .split_once("\\subsection*{Transmissibility}\n\n")
            .or_else(|| doc.split_once("\\subsection*{Normalised amplitude}\n\n"))
        else {
            continue;
        };
        seen += 1;
        let opening: String = after.chars().take(60).collect();
        let count = doc.matches(opening.as_str()).count();
        assert_eq!(
            count,
            1,
            "{}: {opening:?} appears {count} times",
            path.display()
        );
    }
    assert!(
        seen >= 2,
        "base excitation and unbalance have a ratio section"
    );
}

/// With Rayleigh's dissipation function, the problem states D and Lagrange's equation has its
/// term: the derivative dD/dq' that the worked example lists is not left unexplained.
#[test]
fn lagrange_states_the_dissipation_function() {
    let d = example("damped_pendulum_energy");
    let doc = tex(&d);
    assert_contains_all(
        &doc,
        "damped_pendulum_energy",
        &[
            "has the kinetic and potential energies and the dissipation function",
            r"  D &= ",
            r"- \frac{\partial T}{\partial \theta} + \frac{\partial D}{\partial \dot{\theta}} + \frac{\partial V}{\partial \theta} = Q,",
            r"\frac{\partial D}{\partial \dot{\theta}} &= c \dot{\theta}",
        ],
    );
    // Without a dissipation function, neither appears.
    let doc = tex(&example("spring_pendulum_energy"));
    assert!(!doc.contains("dissipation function"));
    assert!(!doc.contains(r"\partial D"));
}

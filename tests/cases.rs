//! The case that applies, first (issue #19): the worked example works out the general case
//! that the file's numbers select and summarises the others under "Other cases"; `--cases
//! all` (`Cases::All`) works out every case in order. The selected case is checked against
//! the numbers directly: the damping ratio's value against 1, and each driving frequency's
//! value against the natural frequency's.

use harmonic::derive::Derivation;
use harmonic::emit::{worked_example, Cases, Templates};
use harmonic::solve::Regime;

fn derivations() -> Vec<(String, Derivation)> {
    let mut files: Vec<_> = std::fs::read_dir("derivations")
        .expect("derivations/")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|f| {
            let name = f.display().to_string();
            let text = std::fs::read_to_string(&f).expect("readable");
            let d = harmonic::report::derive_source(&name, &text).unwrap_or_else(|e| panic!("{e}"));
            (name, d)
        })
        .collect()
}

fn value(e: &harmonic::Expr) -> f64 {
    e.eval_f64(&Default::default()).expect("a number")
}

/// The regime and the resonant frequencies that the numbers give, computed here from the
/// damping ratio and the frequencies' values.
fn expected(d: &Derivation) -> (Regime, usize) {
    let regime = match d.damping.as_ref().and_then(|z| z.zeta_value.as_ref()) {
        None => Regime::Undamped,
        Some(z) => {
            let z = value(z);
            if z < 1.0 {
                Regime::Underdamped
            } else if z == 1.0 {
                Regime::CriticallyDamped
            } else {
                Regime::Overdamped
            }
        }
    };
    let wn = value(d.standard.omega_n_value.as_ref().expect("numbers"));
    let zeta = d
        .damping
        .as_ref()
        .and_then(|z| z.zeta_value.as_ref())
        .map_or(0.0, value);
    // A forcing exponent s = rate + i w is resonant where P(s) = s^2 + 2 zeta wn s + wn^2 = 0.
    let resonant = d
        .numeric
        .as_ref()
        .expect("numbers")
        .frequencies
        .iter()
        .filter(|f| {
            let s = num_complex::Complex64::new(value(&f.rate), value(&f.frequency));
            (s * s + 2.0 * zeta * wn * s + wn * wn).norm() <= 1e-12 * wn * wn
        })
        .count();
    (regime, resonant)
}

#[test]
fn the_worked_example_follows_the_case_that_the_numbers_select() {
    let applying = Templates::new().expect("templates");
    let all = Templates::new().expect("templates").with_cases(Cases::All);
    let mut checked = 0;
    for (name, d) in derivations() {
        if d.numeric.is_none() || d.general.len() < 2 {
            continue;
        }
        let i = d
            .applying_case()
            .unwrap_or_else(|| panic!("{name}: no case applies"));
        let case = &d.general[i];
        let (regime, resonant) = expected(&d);
        assert_eq!(case.regime, regime, "{name}");
        let case_resonant = case
            .frequencies
            .iter()
            .filter(|f| f.multiplicity > 0)
            .count();
        assert_eq!(case_resonant, resonant, "{name}");

        let tex = worked_example(&d, &applying, None).expect("renders");
        assert_eq!(tex.matches("\\subsection*{Case ").count(), 1, "{name}");
        assert_eq!(tex.matches("\\section*{Other cases}").count(), 1, "{name}");
        assert_eq!(
            tex.matches("\\paragraph{Case ").count(),
            d.general.len() - 1,
            "{name}"
        );
        assert!(tex.contains("applies"), "{name}");
        if let Some(z) = d.damping.as_ref().and_then(|z| z.zeta_value.as_ref()) {
            let rel = match regime {
                Regime::Underdamped => "<",
                Regime::CriticallyDamped => "=",
                _ => ">",
            };
            let fact = format!(" {rel} 1$");
            assert!(
                tex.contains(&fact),
                "{name}: the selection does not say zeta = {} {rel} 1",
                value(z)
            );
        }

        let full = worked_example(&d, &all, None).expect("renders");
        assert_eq!(
            full.matches("\\subsection*{Case ").count(),
            d.general.len(),
            "{name}"
        );
        assert!(!full.contains("Other cases"), "{name}");
        checked += 1;
    }
    assert!(checked >= 10, "only {checked} files have several cases");
}

/// The page lists the general cases with the one that applies first, marked.
#[test]
fn the_page_marks_the_case_that_applies() {
    let templates = Templates::new().expect("templates");
    for (name, d) in derivations() {
        if d.numeric.is_none() || d.general.len() < 2 {
            continue;
        }
        let html = harmonic::emit::index_html(&d, &templates).expect("renders");
        let marked = html
            .matches("(the case that this file's numbers select)")
            .count();
        assert_eq!(marked, 1, "{name}");
        let general = &html[html.find("<h3>General response</h3>").expect("general")..];
        let first_if = general.find("<p>If ").expect("a case");
        assert!(
            general[first_if..].starts_with("<p>If ")
                && general[first_if..general[first_if..].find("</p>").unwrap() + first_if]
                    .contains("numbers select"),
            "{name}: the selected case is not first"
        );
    }
}

/// `steps.md` names the case that the numbers select, as the worked example does.
#[test]
fn the_step_log_names_the_case_that_applies() {
    let templates = Templates::new().expect("templates");
    for (name, d) in derivations() {
        if d.numeric.is_none() || d.general.len() < 2 {
            continue;
        }
        let tex = worked_example(&d, &templates, None).expect("renders");
        let from = tex.find(", so the case $").expect("the selection") + ", so the case $".len();
        let condition = &tex[from..from + tex[from..].find('$').expect("its end")];
        let md = harmonic::emit::steps_markdown(&d);
        assert!(
            md.contains(&format!("with the file's numbers the case ${condition}$")),
            "{name}: steps.md does not name ${condition}$"
        );
    }
}

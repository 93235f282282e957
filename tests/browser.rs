//! The interactive page `index.html` in a real browser (headless Chromium, `--dump-dom`): its
//! readouts agree with `harmonic::evaluate` over the same grid at several driving frequencies
//! (off resonance, in the beats range, at exact resonance), its regime word follows the rule,
//! and no script error occurs. A screenshot of every page is saved for review. One browser
//! run per derivation loads all of its states at once (a harness page of iframes), which also
//! takes the screenshot: a Chromium start costs about a second, and a page's layout more. The
//! JavaScript printer is checked against the tree's own evaluation in the browser's JavaScript
//! engine.
//!
//! Without Chromium these tests say so on stderr and pass (CI installs it; see `.ci/run`).

#[allow(dead_code)]
#[path = "print/support.rs"]
mod support;

use harmonic::derive::{Derivation, BEATS_RELATIVE_DETUNING};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::{Condvar, Mutex, OnceLock};
use std::time::{Duration, Instant};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The page's grid: `t_i = duration * i / (SAMPLES - 1)`.
const SAMPLES: usize = 2001;
/// The page's resonance rule: `|w - omega_n| <= RESONANCE_TOLERANCE * omega_n`.
const RESONANCE_TOLERANCE: f64 = 1e-9;
/// How long one browser run may take.
const TIMEOUT: Duration = Duration::from_secs(90);

/// The Chromium binary, if one runs.
fn chromium() -> Option<&'static str> {
    ["chromium", "chromium-browser"].into_iter().find(|b| {
        Command::new(b)
            .arg("--version")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
    })
}

fn skip() -> Option<&'static str> {
    let found = chromium();
    if found.is_none() {
        eprintln!("SKIPPED: chromium is not installed (CI installs it; see .ci/run)");
    }
    found
}

/// At most this many browsers run at once (more only compete for the same cores).
fn max_browsers() -> usize {
    std::thread::available_parallelism().map_or(2, |n| n.get().clamp(2, 8))
}

/// A slot among the browsers that may run at once, held while it lives.
struct Slot;

static RUNNING: Mutex<usize> = Mutex::new(0);
static FREED: Condvar = Condvar::new();

impl Slot {
    fn take() -> Slot {
        let mut running = RUNNING.lock().unwrap_or_else(|e| e.into_inner());
        while *running >= max_browsers() {
            running = FREED.wait(running).unwrap_or_else(|e| e.into_inner());
        }
        *running += 1;
        Slot
    }
}

impl Drop for Slot {
    fn drop(&mut self) {
        let mut running = RUNNING.lock().unwrap_or_else(|e| e.into_inner());
        *running -= 1;
        FREED.notify_one();
    }
}

/// Runs Chromium headless on `url` with a fresh profile and the given extra arguments;
/// returns its standard output.
fn run_chromium(browser: &str, url: &str, extra: &[String]) -> String {
    let _slot = Slot::take();
    let profile = tempfile::tempdir().expect("profile directory");
    let mut child = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--virtual-time-budget=5000",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .args(extra)
        .arg(url)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("start chromium");
    let mut stdout = child.stdout.take().expect("chromium's stdout");
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut stdout, &mut s).map(|_| s)
    });
    let start = Instant::now();
    loop {
        match child.try_wait().expect("wait for chromium") {
            Some(status) => {
                assert!(status.success(), "chromium failed on {url}: {status}");
                break;
            }
            None if start.elapsed() > TIMEOUT => {
                let _ = child.kill();
                let _ = child.wait();
                panic!("chromium took longer than {TIMEOUT:?} on {url}");
            }
            None => std::thread::sleep(Duration::from_millis(50)),
        }
    }
    reader
        .join()
        .expect("reader thread")
        .expect("chromium's output is UTF-8")
}

fn file_url(path: &Path, query: &str) -> String {
    format!("file://{}{query}", path.display())
}

/// The text content of the element with `id` in a dumped DOM (up to its first child tag).
fn text_of(dom: &str, id: &str) -> Option<String> {
    let at = dom.find(&format!("id=\"{id}\""))?;
    let open_end = at + dom[at..].find('>')? + 1;
    let len = dom[open_end..].find('<')?;
    Some(
        dom[open_end..open_end + len]
            .replace("&amp;", "&")
            .replace("&lt;", "<")
            .replace("&gt;", ">"),
    )
}

/// An attribute of the element with `id` in a dumped DOM.
fn attribute_of(dom: &str, id: &str, name: &str) -> Option<String> {
    let at = dom.find(&format!("id=\"{id}\""))?;
    let tag_start = dom[..at].rfind('<')?;
    let tag_end = at + dom[at..].find('>')?;
    let tag = &dom[tag_start..tag_end];
    let key = format!(" {name}=\"");
    let from = tag.find(&key)? + key.len();
    let len = tag[from..].find('"')?;
    Some(tag[from..from + len].to_string())
}

fn derivation_names() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(Path::new(ROOT).join("derivations"))
        .expect("derivations/")
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .filter_map(|p| p.file_stem().map(|s| s.to_string_lossy().into_owned()))
        // A `[drive]` waveform's page has no driving-frequency slider (its period sets every
        // frequency), so the slider cases below do not apply to it.
        .filter(|n| {
            let text =
                std::fs::read_to_string(Path::new(ROOT).join(format!("derivations/{n}.toml")))
                    .unwrap_or_default();
            !text.lines().any(|l| l.trim() == "[drive]")
        })
        .collect();
    names.sort();
    names
}

fn source(name: &str) -> (String, String) {
    let path = format!("derivations/{name}.toml");
    let text = std::fs::read_to_string(Path::new(ROOT).join(&path)).expect("derivation file");
    (path, text)
}

fn derive(path: &str, text: &str) -> Derivation {
    harmonic::report::derive_source(path, text).unwrap_or_else(|f| panic!("{f}"))
}

/// The derivation file with the value of the parameter `omega` replaced by `v`, in rad/s (the
/// page's slider is SI, like every number downstream, also where the file gives `omega` in
/// another unit such as rpm).
fn with_omega(text: &str, v: &str) -> String {
    let mut replaced = 0;
    let lines: Vec<String> = text
        .lines()
        .map(|line| {
            let is_omega = line.trim_start().strip_prefix("omega").is_some_and(|rest| {
                rest.trim_start().starts_with('=') && line.contains("value = \"")
            });
            if !is_omega {
                return line.to_string();
            }
            replaced += 1;
            let start = line
                .find("value = \"")
                .map_or(0, |i| i + "value = \"".len());
            let end = start + line[start..].find('"').unwrap_or(0);
            let line = format!("{}{v}{}", &line[..start], &line[end..]);
            match line.find("unit = \"") {
                Some(at) => {
                    let from = at + "unit = \"".len();
                    let to = from + line[from..].find('"').unwrap_or(0);
                    format!("{}rad/s{}", &line[..from], &line[to..])
                }
                None => line,
            }
        })
        .collect();
    assert_eq!(
        replaced, 1,
        "one `omega = {{ value = \"…\" }}` line expected"
    );
    lines.join("\n") + "\n"
}

/// The peak of |q| over the page's grid, from `harmonic::evaluate`.
fn peak(d: &Derivation) -> f64 {
    let n = SAMPLES - 1;
    let times: Vec<f64> = (0..SAMPLES)
        .map(|i| d.model.duration * i as f64 / n as f64)
        .collect();
    harmonic::evaluate(d, &times)
        .expect("numeric response")
        .iter()
        .map(|r| r.1.abs())
        .fold(0.0, f64::max)
}

fn omega_n(d: &Derivation) -> f64 {
    d.standard
        .omega_n_value
        .as_ref()
        .and_then(|w| w.eval_f64(&Default::default()).ok())
        .expect("omega_n with numbers")
}

/// The nonzero forcing frequency of the numeric solution nearest to `omega_n` (the page's
/// rule reads the frequencies of the forcing, which for `cos(omega t)^2` is `2 omega`).
/// The nonzero frequency of a plain sinusoid (no exponential factor) closest to `omega_n`.
fn nearest_frequency(d: &Derivation) -> Option<f64> {
    let wn = omega_n(d);
    d.numeric
        .as_ref()
        .expect("numbers")
        .frequencies
        .iter()
        .filter(|f| f.rate.is_zero())
        .filter_map(|f| f.frequency.eval_f64(&Default::default()).ok())
        .filter(|w| *w != 0.0)
        .min_by(|a, b| (a - wn).abs().total_cmp(&(b - wn).abs()))
}

/// The page's regime rule, on the frequency alone.
fn regime(w: f64, wn: f64) -> &'static str {
    let detuning = (w - wn).abs();
    if detuning == 0.0 || detuning <= RESONANCE_TOLERANCE * wn {
        "resonance"
    } else if detuning <= BEATS_RELATIVE_DETUNING * wn {
        "beats"
    } else {
        "off-resonance"
    }
}

/// The page's regime of a derivation: by the nearest plain sinusoid, else `exponential
/// drive` when a forcing term has an exponential factor.
fn regime_of(d: &Derivation) -> &'static str {
    match nearest_frequency(d) {
        Some(w) => regime(w, omega_n(d)),
        None if d
            .numeric
            .as_ref()
            .is_some_and(|c| c.frequencies.iter().any(|f| !f.rate.is_zero())) =>
        {
            "exponential drive"
        }
        None => "off-resonance",
    }
}

fn number(dom: &str, id: &str, what: &str) -> f64 {
    let text = text_of(dom, id).unwrap_or_else(|| panic!("{what}: no #{id}"));
    text.trim()
        .parse()
        .unwrap_or_else(|_| panic!("{what}: #{id} is not a number: {text:?}"))
}

/// Checks what every dumped page must show: the scripts ran, and no error was reported.
fn check_ran(dom: &str, what: &str) {
    let html_tag = &dom[dom.find("<html").expect("an <html> tag")..];
    let html_tag = &html_tag[..html_tag.find('>').expect("end of the <html> tag")];
    assert!(
        html_tag.contains("data-ready=\"true\""),
        "{what}: the page's script did not finish"
    );
    let errors = text_of(dom, "errors").unwrap_or_default();
    assert!(errors.trim().is_empty(), "{what}: script errors: {errors}");
}

/// One state of a page: the query, the value the slider should hold, the expected peak and
/// regime.
struct Case {
    query: String,
    omega: f64,
    peak: f64,
    regime: &'static str,
}

fn check_case(dom: &str, name: &str, c: &Case) {
    let what = format!("{name}{}", c.query);
    check_ran(dom, &what);
    let got = number(dom, "peak", &what);
    assert!(
        (got - c.peak).abs() <= 1e-6 * c.peak.abs().max(1e-12),
        "{what}: #peak {got} but evaluate gives {}",
        c.peak
    );
    // A file without an `omega` has no case that sets it (its slider, if any, is checked by
    // the peak).
    if c.omega.is_finite() {
        let omega = number(dom, "omega-value", &what);
        assert!(
            (omega - c.omega).abs() <= 1e-9 * c.omega.abs(),
            "{what}: #omega {omega}, expected {}",
            c.omega
        );
    }
    let regime = text_of(dom, "regime").unwrap_or_default();
    assert_eq!(regime, c.regime, "{what}: #regime");
}

/// The page of every derivation, rendered once for all the tests of this file (in parallel)
/// into `target/tmp/browser-pages/NAME/`.
fn page(name: &str) -> PathBuf {
    static PAGES: OnceLock<PathBuf> = OnceLock::new();
    let root = PAGES.get_or_init(|| {
        let root = Path::new(env!("CARGO_TARGET_TMPDIR")).join("browser-pages");
        let _ = std::fs::remove_dir_all(&root);
        std::fs::create_dir_all(&root).expect("page folder");
        std::thread::scope(|scope| {
            for name in derivation_names() {
                let root = &root;
                scope.spawn(move || {
                    let (path, text) = source(&name);
                    let templates = harmonic::emit::Templates::new().expect("templates");
                    harmonic::emit::write_all(&derive(&path, &text), &templates, root)
                        .unwrap_or_else(|e| panic!("{name}: {e}"));
                });
            }
        });
        root
    });
    root.join(name).join("index.html")
}

fn shortest(x: f64) -> String {
    format!("{x}")
}

/// The cases of one page: the file's own value, then off resonance, two in the beats range
/// (below and above), and exact resonance where `omega_n` is a decimal (so that the
/// derivation, too, decides resonance).
fn cases(name: &str) -> Vec<Case> {
    let (path, text) = source(name);
    let d = derive(&path, &text);
    let wn = omega_n(&d);
    let file_omega = d
        .model
        .parameters
        .iter()
        .find(|p| p.name == "omega")
        .and_then(|p| p.value.as_ref())
        .and_then(|v| v.eval_f64(&Default::default()).ok());
    let own = Case {
        query: String::new(),
        omega: file_omega.unwrap_or(f64::NAN),
        peak: peak(&d),
        regime: regime_of(&d),
    };
    // Without an `omega` or a plain sinusoid (an exponential drive), the file's own case only.
    let (Some(file_omega), Some(nearest)) = (file_omega, nearest_frequency(&d)) else {
        return vec![own];
    };
    let mut out = vec![own];
    // The slider sets omega; the driving frequency is omega times this (2 for cos^2).
    let per_unit = nearest / file_omega;
    let at = |r: f64| shortest((r * wn / per_unit * 1000.0).round() / 1000.0);
    let mut candidates = vec![at(0.6), at(0.95), at(1.04)];
    let exact = shortest(wn / per_unit);
    candidates.push(exact.clone());
    for v in candidates {
        let dv = derive(&path, &with_omega(&text, &v));
        let w: f64 = v.parse().expect("a number");
        let expected = regime_of(&dv);
        if v == exact {
            // Only where omega_n is a decimal number, so that the derivation sees the same
            // frequency (and, undamped, decides resonance exactly).
            let same = format!("{}", omega_n(&dv)) == shortest(w * per_unit);
            let resonant = dv.numeric.as_ref().is_some_and(|c| c.resonant);
            if !(same && (resonant || dv.damping.is_some())) {
                continue;
            }
            assert_eq!(expected, "resonance", "{name} at omega = {v}");
        }
        // The word agrees with the derivation's own decisions where they apply.
        let at_rest = dv
            .initial
            .as_ref()
            .is_some_and(|(x0, v0)| x0.is_zero() && v0.is_zero());
        let one_cosine = dv.numeric.as_ref().is_some_and(|c| {
            c.forcing.terms().len() == 1 && harmonic::print::text(&c.forcing).contains("cos(")
        });
        let undamped = dv.damping.is_none();
        if undamped && at_rest && one_cosine {
            assert_eq!(
                dv.beats.is_some(),
                expected == "beats",
                "{name} at omega = {v}: derive's beats and the page's rule differ"
            );
        }
        if undamped {
            assert_eq!(
                dv.growth.is_some(),
                expected == "resonance",
                "{name} at omega = {v}: derive's resonance and the page's rule differ"
            );
        }
        out.push(Case {
            query: format!("?omega={v}"),
            omega: w,
            peak: peak(&dv),
            regime: expected,
        });
    }
    out
}

/// The dumped DOM of each page in `urls`, in order, from one browser run: a harness page
/// holds each page in an iframe (`--allow-file-access-from-files` lets it read them) and, as
/// each one's script finishes, copies its whole document into a `<textarea>`. A page whose
/// script never finishes gives a DOM without `data-ready`, so `check_ran` fails on it. With
/// `screenshot`, the same run saves a picture of the first page, which fills the window.
fn dump_pages(browser: &str, urls: &[String], screenshot: Option<&Path>) -> Vec<String> {
    dump_pages_after(browser, urls, screenshot, "")
}

/// [`dump_pages`], running `action` (JavaScript statements, with the frame's document as
/// `doc`) on each page once its script has finished, before its document is copied.
fn dump_pages_after(
    browser: &str,
    urls: &[String],
    screenshot: Option<&Path>,
    action: &str,
) -> Vec<String> {
    let tmp = tempfile::tempdir().expect("harness directory");
    let mut html = String::from(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><style>body { margin: 0; } iframe { display: block; border: 0; } textarea { display: none; }</style></head><body>\n",
    );
    for (i, url) in urls.iter().enumerate() {
        html.push_str(&format!(
            "<iframe id=\"frame-{i}\" width=\"{WINDOW_WIDTH}\" height=\"{WINDOW_HEIGHT}\" src=\"{}\"></iframe>\n",
            url.replace('&', "&amp;").replace('"', "&quot;")
        ));
    }
    for i in 0..urls.len() {
        html.push_str(&format!("<textarea id=\"dom-{i}\"></textarea>\n"));
    }
    html.push_str(&format!(
        "<script>\n\"use strict\";\nfunction act(doc) {{\n{action}\n}}\n"
    ));
    html.push_str(
        r#"const copied = new Set();
function poll() {
  const frames = document.querySelectorAll("iframe");
  frames.forEach(function (frame, i) {
    if (copied.has(i)) return;
    const doc = frame.contentDocument;
    const root = doc && doc.documentElement;
    if (root && root.getAttribute("data-ready") === "true") {
      act(doc);
      document.getElementById("dom-" + i).textContent = root.outerHTML;
      copied.add(i);
    }
  });
  if (copied.size < frames.length) { setTimeout(poll, 20); }
}
window.addEventListener("load", poll);
</script>
</body></html>
"#,
    );
    let harness = tmp.path().join("harness.html");
    std::fs::write(&harness, html).expect("write the harness");
    let mut args = vec![
        "--dump-dom".to_string(),
        "--allow-file-access-from-files".to_string(),
    ];
    if let Some(png) = screenshot {
        let _ = std::fs::remove_file(png);
        args.push(format!("--screenshot={}", png.display()));
        args.push(format!("--window-size={WINDOW_WIDTH},{WINDOW_HEIGHT}"));
        args.push("--hide-scrollbars".to_string());
    }
    let dom = run_chromium(browser, &file_url(&harness, ""), &args);
    (0..urls.len())
        .map(|i| {
            let open = format!("<textarea id=\"dom-{i}\">");
            let from = dom.find(&open).map(|at| at + open.len());
            let text = from
                .and_then(|from| {
                    dom[from..]
                        .find("</textarea>")
                        .map(|len| &dom[from..from + len])
                })
                .unwrap_or_default();
            if text.is_empty() {
                // The page never finished: a DOM that `check_ran` rejects.
                return "<html>".to_string();
            }
            // A text node's serialisation escapes exactly these four.
            text.replace("&lt;", "<")
                .replace("&gt;", ">")
                .replace("&nbsp;", "\u{a0}")
                .replace("&amp;", "&")
        })
        .collect()
}

/// One derivation's page in one browser run: its name, its cases and the DOM of each.
type PageRun = (String, Vec<Case>, Vec<String>);

/// The size of the browser window, and of each page's frame in the harness.
const WINDOW_WIDTH: u32 = 1200;
const WINDOW_HEIGHT: u32 = 1600;

/// Every derivation's cases and the dumped DOM of each, from one browser run per derivation
/// (shared by the tests of this file), which also saves the screenshot of the page in the
/// file's own state (the first case) into `target/tmp/browser-screenshots/NAME.png`.
fn page_runs(browser: &'static str) -> &'static [PageRun] {
    static RUNS: OnceLock<Vec<PageRun>> = OnceLock::new();
    RUNS.get_or_init(|| {
        let shots = screenshots_dir();
        std::fs::create_dir_all(&shots).expect("screenshot folder");
        let names = derivation_names();
        std::thread::scope(|scope| {
            let handles: Vec<_> = names
                .iter()
                .map(|name| {
                    let shots = &shots;
                    scope.spawn(move || {
                        let page = page(name);
                        let cases = cases(name);
                        assert!(
                            cases[0].query.is_empty(),
                            "the first case is the file's own"
                        );
                        let urls: Vec<String> =
                            cases.iter().map(|c| file_url(&page, &c.query)).collect();
                        let png = shots.join(format!("{name}.png"));
                        let doms = dump_pages(browser, &urls, Some(&png));
                        (name.clone(), cases, doms)
                    })
                })
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
                .collect()
        })
    })
}

fn screenshots_dir() -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR")).join("browser-screenshots")
}

#[test]
fn pages_match_eval_in_chromium() {
    let Some(browser) = skip() else {
        return;
    };
    let mut resonance_checked = Vec::new();
    for (name, cases, doms) in page_runs(browser) {
        for (c, dom) in cases.iter().zip(doms) {
            check_case(dom, name, c);
        }
        let regimes: Vec<&str> = cases.iter().map(|c| c.regime).collect();
        // A page whose drive is swept (an `omega`, a plain sinusoid) passes through the regimes.
        assert!(
            cases.len() == 1 || (regimes.contains(&"beats") && regimes.contains(&"off-resonance")),
            "{name}: {regimes:?}"
        );
        if regimes.contains(&"resonance") {
            resonance_checked.push(name.clone());
        }
    }
    assert!(
        resonance_checked.len() >= 3,
        "exact resonance was checked on too few pages: {resonance_checked:?}"
    );
}

#[test]
fn query_is_clamped_and_invalid_values_are_ignored() {
    let Some(browser) = skip() else {
        return;
    };
    let (path, text) = source("spring_mass");
    let page = page("spring_mass");
    let html = std::fs::read_to_string(&page).expect("the page");
    let max = attribute_of(&html, "omega-slider", "max").expect("the slider's max");
    let max_v: f64 = max.parse().expect("a number");

    let doms = dump_pages(
        browser,
        &[file_url(&page, "?omega=1e6"), file_url(&page, "?omega=abc")],
        None,
    );
    let dom = &doms[0];
    let d = derive(&path, &with_omega(&text, &max));
    check_case(
        dom,
        "spring_mass",
        &Case {
            query: "?omega=1e6".to_string(),
            omega: max_v,
            peak: peak(&d),
            regime: regime(max_v, omega_n(&d)),
        },
    );
    assert!(text_of(dom, "status").is_some_and(|s| s.contains("outside")));

    let dom = &doms[1];
    check_ran(dom, "spring_mass?omega=abc");
    assert!(text_of(dom, "status").is_some_and(|s| s.starts_with("Ignored")));
    assert_eq!(number(dom, "omega-value", "?omega=abc"), 8.16);
}

#[test]
fn screenshots_for_review() {
    let Some(browser) = skip() else {
        return;
    };
    for (name, _, _) in page_runs(browser) {
        let png = screenshots_dir().join(format!("{name}.png"));
        let bytes = std::fs::read(&png).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(
            bytes.starts_with(b"\x89PNG") && bytes.len() > 20_000,
            "{name}: not a screenshot"
        );
    }
    eprintln!("screenshots for review: {}", screenshots_dir().display());
}

/// The page needs nothing from the network: no external resource of any kind, and a policy
/// that forbids loading one.
#[test]
fn pages_are_self_contained() {
    for name in derivation_names() {
        let html = std::fs::read_to_string(page(&name)).expect("the page");
        for needle in [
            "http:", "https:", "//cdn", " src=", "<link", "url(", "@import", "<iframe",
        ] {
            assert!(
                !html.contains(needle),
                "{name}: the page contains {needle:?}"
            );
        }
        assert!(
            html.contains("content=\"default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'\""),
            "{name}: no content security policy"
        );
        // Every script is inline, and MathML is there for the browser to render.
        assert_eq!(
            html.matches("<script>").count(),
            html.matches("</script>").count()
        );
        assert!(
            html.contains("<math display=\"block\">"),
            "{name}: no MathML"
        );
    }
}

/// The JavaScript printer against the tree's own `f64` evaluation, in the browser's engine.
#[test]
fn js_printer_agrees_with_eval() {
    let Some(browser) = skip() else {
        return;
    };
    use harmonic::print::{js, js_ident};
    use harmonic::Symbol;
    let es = support::exprs(0x15_c0de, 300, 4);
    let mut script = String::from("\"use strict\";\n(function () {\n");
    for (name, primes, v) in support::VARS {
        let ident = js_ident(&Symbol::with_primes(name, *primes));
        script.push_str(&format!("  const {ident} = {v:?};\n"));
    }
    script.push_str("  const out = [];\n");
    for e in &es {
        script.push_str(&format!("  out.push(String({}));\n", js(e)));
    }
    script.push_str("  document.getElementById(\"out\").textContent = out.join(\" \");\n");
    script.push_str("  document.documentElement.setAttribute(\"data-ready\", \"true\");\n})();\n");
    let page = format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"></head><body><pre id=\"errors\"></pre><pre id=\"out\"></pre>\n<script>window.onerror = function (m) {{ document.getElementById(\"errors\").textContent += m; }};</script>\n<script>\n{script}</script></body></html>\n"
    );
    let tmp = tempfile::tempdir().expect("tempdir");
    let file = tmp.path().join("printed.html");
    std::fs::write(&file, page).expect("write the page");
    let dom = run_chromium(browser, &file_url(&file, ""), &["--dump-dom".to_string()]);
    check_ran(&dom, "printed.html");
    let out = text_of(&dom, "out").expect("#out");
    let values: Vec<&str> = out.split(' ').collect();
    assert_eq!(values.len(), es.len());
    let env = support::env();
    let mut checked = 0;
    for (e, got) in es.iter().zip(values) {
        let Ok(want) = e.eval_f64(&env) else {
            continue;
        };
        let got: f64 = got
            .parse()
            .unwrap_or_else(|_| panic!("{}: {got}", harmonic::print::text(e)));
        let scale = 1.0 + support::magnitude(e, &support::value).max(want.abs());
        assert!(
            (got - want).abs() <= 1e-9 * scale,
            "{}\n  js {}\n  got {got}, eval_f64 gives {want}",
            harmonic::print::text(e),
            js(e)
        );
        checked += 1;
    }
    assert!(checked >= 150, "only {checked} finite cases were compared");
}

#[path = "support/sweep.rs"]
mod sweep;

/// Every digit near every resonance in the page (issue #23): with the driving frequency set
/// by the query from a relative 1e-15 to 1 off `omega_n` on both sides and onto it, the
/// page's peak over its grid (the full-precision `data-value` of `#peak`) agrees to 1e-12
/// with `harmonic::evaluate`'s (itself checked against a 320-bit reference in
/// tests/detuning_sweep.rs), for a polynomial factor, a phase with light damping, and an
/// extra term with a tiny damper.
#[test]
fn page_keeps_every_digit_at_every_detuning() {
    let Some(browser) = skip() else {
        return;
    };
    use sweep::{file, frequencies, SHAPES};
    let root = Path::new(env!("CARGO_TARGET_TMPDIR")).join("browser-sweep");
    let _ = std::fs::remove_dir_all(&root);
    let templates = harmonic::emit::Templates::new().expect("templates");
    for (i, (shape, c)) in [
        (&SHAPES[2], None),
        (&SHAPES[4], Some("0.12")),
        (&SHAPES[5], Some("0.0000006")),
    ]
    .into_iter()
    .enumerate()
    {
        let source = |omega: &str| {
            file(shape.forcing, shape.f_unit, shape.g_unit, c, omega)
                .replace("name = \"sweep\"", &format!("name = \"sweep_{i}\""))
        };
        let dir = harmonic::emit::write_all(&derive("sweep.toml", &source("6")), &templates, &root)
            .unwrap_or_else(|e| panic!("{e}"));
        let page = dir.join("index.html");
        let detunings = frequencies();
        let urls: Vec<String> = detunings
            .iter()
            .map(|(_, omega)| file_url(&page, &format!("?omega={omega}")))
            .collect();
        let doms = dump_pages(browser, &urls, None);
        for ((detuning, omega), dom) in detunings.iter().zip(&doms) {
            let what = format!(
                "{} with c = {c:?} at omega = {omega} ({detuning})",
                shape.forcing
            );
            check_ran(dom, &what);
            let got: f64 = attribute_of(dom, "peak", "data-value")
                .and_then(|v| v.parse().ok())
                .unwrap_or_else(|| panic!("{what}: no data-value on #peak"));
            let expected = peak(&derive("sweep.toml", &source(omega)));
            assert!(
                (got - expected).abs() <= 1e-12 * expected,
                "{what}: the page's peak {got:e}, evaluate's {expected:e} (relative {:e})",
                (got - expected).abs() / expected
            );
        }
    }
}

/// The link key is the driving parameter's name: `?omega_b=` where the file calls it
/// `omega_b` (issue #19), and `?omega=` is then not read.
#[test]
fn the_link_key_is_the_parameters_name() {
    let Some(browser) = skip() else {
        return;
    };
    let (path, text) = source("spring_mass");
    let renamed = text
        .replace("omega = {", "omega_b = {")
        .replace("F0*cos(omega*t)", "F0*cos(omega_b*t)")
        .replace("name = \"spring_mass\"", "name = \"spring_mass_b\"");
    let root = Path::new(env!("CARGO_TARGET_TMPDIR")).join("browser-key");
    let _ = std::fs::remove_dir_all(&root);
    let templates = harmonic::emit::Templates::new().expect("templates");
    let dir = harmonic::emit::write_all(&derive(&path, &renamed), &templates, &root)
        .unwrap_or_else(|e| panic!("{e}"));
    let page = dir.join("index.html");
    let html = std::fs::read_to_string(&page).expect("the page");
    assert!(
        html.contains("<code>?omega_b=VALUE</code>"),
        "the help names the key"
    );
    let doms = dump_pages(
        browser,
        &[
            file_url(&page, "?omega_b=9.5"),
            file_url(&page, "?omega=9.5"),
        ],
        None,
    );
    check_ran(&doms[0], "?omega_b=9.5");
    assert_eq!(number(&doms[0], "omega_b-value", "?omega_b=9.5"), 9.5);
    check_ran(&doms[1], "?omega=9.5");
    assert_eq!(number(&doms[1], "omega_b-value", "?omega=9.5"), 8.16);
    assert!(text_of(&doms[1], "status").is_some_and(|s| s.starts_with("Ignored ?omega=9.5")));
}

/// The vertical spring of `derivations/vertical_spring.toml` with a second harmonic force
/// at its own frequency `omega_b` (issue #19): two sliders, with `omega` and `omega_b` set to
/// `w` and `wb`.
fn two_drives(w: &str, wb: &str) -> String {
    let (_, text) = source("vertical_spring");
    let text = text
        .replace("name = \"vertical_spring\"", "name = \"two_drives\"")
        .replace(
            "omega = { value = \"5\",",
            &format!("omega_b = {{ value = \"{wb}\", unit = \"rad/s\", about = \"second driving frequency\" }}\nomega = {{ value = \"{w}\","),
        )
        .replace(
            "  { label = \"applied force\", expr = \"F0*cos(omega*t)\" },",
            "  { label = \"applied force\", expr = \"F0*cos(omega*t)\" },\n  { label = \"second force\", expr = \"F0*sin(omega_b*t)/2\" },",
        );
    assert!(text.contains("omega_b*t") && text.contains("omega_b = {"));
    text
}

/// With two drives the page has two labelled sliders, each moving its own drive: the link
/// keys set either or both, and moving one slider changes its own parameter only. Each
/// state's peak is `harmonic::evaluate`'s for the file with those values.
#[test]
fn two_drives_have_a_slider_each() {
    let Some(browser) = skip() else {
        return;
    };
    let path = "two_drives.toml";
    let root = Path::new(env!("CARGO_TARGET_TMPDIR")).join("browser-two-drives");
    let _ = std::fs::remove_dir_all(&root);
    let templates = harmonic::emit::Templates::new().expect("templates");
    let dir = harmonic::emit::write_all(&derive(path, &two_drives("5", "3")), &templates, &root)
        .unwrap_or_else(|e| panic!("{e}"));
    let page = dir.join("index.html");
    let html = std::fs::read_to_string(&page).expect("the page");
    for key in ["omega", "omega_b"] {
        assert!(html.contains(&format!("id=\"{key}-slider\"")), "{key}");
        assert!(
            html.contains(&format!("<code>?{key}=VALUE</code>")),
            "{key}"
        );
    }
    // The states: the file's, each key alone, both keys, and the second slider moved.
    let states = [
        ("", "5", "3"),
        ("?omega=7", "7", "3"),
        ("?omega_b=9.5", "5", "9.5"),
        ("?omega=7&omega_b=9.5", "7", "9.5"),
    ];
    let mut urls: Vec<String> = states.iter().map(|(q, _, _)| file_url(&page, q)).collect();
    let doms = dump_pages(browser, &urls, None);
    for ((query, w, wb), dom) in states.iter().zip(&doms) {
        check_ran(dom, query);
        assert_eq!(
            number(dom, "omega-value", query),
            w.parse::<f64>().unwrap(),
            "{query}"
        );
        assert_eq!(
            number(dom, "omega_b-value", query),
            wb.parse::<f64>().unwrap(),
            "{query}"
        );
        let expected = peak(&derive(path, &two_drives(w, wb)));
        let got = number(dom, "peak", query);
        assert!(
            (got - expected).abs() <= 1e-6 * expected,
            "{query}: #peak {got}, evaluate {expected}"
        );
    }
    // Moving the second slider (an input event, as a drag gives) sets omega_b alone.
    urls.truncate(1);
    let moved = dump_pages_after(
        browser,
        &urls,
        None,
        r#"const s = doc.getElementById("omega_b-slider"); s.value = "9.5"; s.dispatchEvent(new Event("input"));"#,
    );
    check_ran(&moved[0], "omega_b moved");
    assert_eq!(number(&moved[0], "omega-value", "moved"), 5.0);
    assert_eq!(number(&moved[0], "omega_b-value", "moved"), 9.5);
    let expected = peak(&derive(path, &two_drives("5", "9.5")));
    let got = number(&moved[0], "peak", "moved");
    assert!(
        (got - expected).abs() <= 1e-6 * expected,
        "moved: #peak {got}, evaluate {expected}"
    );
}

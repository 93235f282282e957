//! The `harmonic` command line (Contract 2 of DESIGN.md). Thin: parse arguments, call the
//! library, print. Exit codes: 0 success, 1 the input is wrong, 2 usage error.

use clap::{Parser, Subcommand, ValueEnum};
use harmonic::report::Failure;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The symbolic core allocates many small, short-lived nodes; mimalloc serves them faster
/// than the system allocator (see docs/PERFORMANCE.md).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

#[derive(Parser)]
#[command(
    name = "harmonic",
    version,
    about = "A derivation engine for forced mechanical vibration"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum CasesArg {
    Applying,
    All,
}

#[derive(Clone, Copy, ValueEnum)]
enum StepsFormat {
    Text,
    Markdown,
    Latex,
}

#[derive(Subcommand)]
enum Command {
    /// Derive every file (or every .toml file in every directory) and write DIR/NAME/*.
    Derive {
        /// Derivation files or directories of them.
        #[arg(required = true)]
        inputs: Vec<PathBuf>,
        /// Output directory.
        #[arg(long, default_value = "generated")]
        out: PathBuf,
        /// Print the derivation as JSON on stdout and write no files (one file only).
        #[arg(long)]
        json: bool,
        /// No progress lines on stderr.
        #[arg(long)]
        quiet: bool,
        /// Which cases of the general solution the worked example works out in full: the one
        /// that the file's numbers select, the others summarised at the end (`applying`), or
        /// all of them in order (`all`).
        #[arg(long, value_enum, default_value = "applying")]
        cases: CasesArg,
    },
    /// Print the steps of a derivation.
    Steps {
        /// The derivation file.
        file: PathBuf,
        /// Output format.
        #[arg(long, value_enum, default_value = "text")]
        format: StepsFormat,
    },
    /// Evaluate the response: one line per time, "t x(t) x'(t)".
    Eval {
        /// The derivation file.
        file: PathBuf,
        /// Comma-separated times in seconds.
        #[arg(
            long,
            value_delimiter = ',',
            required_unless_present = "steady_state",
            conflicts_with = "steady_state",
            allow_hyphen_values = true
        )]
        at: Vec<String>,
        /// Print the steady state instead: "omega X phi" per driving frequency, with
        /// x_ss(t) = sum X cos(omega t - phi) and phi in [0, 2 pi); notes start with '#'.
        #[arg(long)]
        steady_state: bool,
    },
    /// Check the closed form against numerical integration.
    Verify {
        /// The derivation file.
        file: PathBuf,
        /// Print the result as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Parse, unit and model checks, and every refusal of `derive` (no files written).
    Check {
        /// The derivation file.
        file: PathBuf,
    },
    /// Problem variants for a class: COUNT parameter sets drawn from the `vary` of the file's
    /// parameters, each derived and verified, written to DIR/NAME/variants/ as variants.json,
    /// problems.tex (the student sheet), answers.tex (the key) and quiz.xml (Moodle XML).
    Variants {
        /// The derivation file.
        file: PathBuf,
        /// How many variants (1 to 10000).
        #[arg(long, allow_hyphen_values = true)]
        count: String,
        /// The seed of the order in which parameter sets are drawn.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Output directory.
        #[arg(long, default_value = "generated")]
        out: PathBuf,
    },
    /// Simplify an expression, and optionally differentiate, expand in series, or substitute.
    Expr {
        /// The expression, e.g. "sqrt(553/25)".
        #[arg(allow_hyphen_values = true)]
        expression: String,
        /// Print LaTeX.
        #[arg(long, conflicts_with = "rust")]
        latex: bool,
        /// Print a Rust f64 expression.
        #[arg(long)]
        rust: bool,
        /// Differentiate with respect to this symbol (primes allowed: x').
        #[arg(long)]
        diff: Option<String>,
        /// Taylor-expand about 0: SYMBOL:ORDER (several symbols: a,b:ORDER).
        #[arg(long)]
        series: Option<String>,
        /// Substitute: name=value (repeatable).
        #[arg(long)]
        subs: Vec<String>,
    },
}

/// The command line as one line, and the span of the value of `--count` in it, for a report
/// with a caret under a count that is refused.
fn command_line_with_count() -> (String, Option<harmonic::parse::Span>) {
    let mut line = String::from("harmonic");
    let mut span = None;
    let mut after_count = false;
    for arg in std::env::args().skip(1) {
        line.push(' ');
        let start = line.len();
        line.push_str(&arg);
        if after_count {
            span = Some(harmonic::parse::Span::new(start, line.len()));
        } else if let Some(v) = arg.strip_prefix("--count=") {
            span = Some(harmonic::parse::Span::new(line.len() - v.len(), line.len()));
        }
        after_count = arg == "--count";
    }
    (line, span)
}

/// `harmonic variants`.
fn variants(file: &Path, count: &str, seed: u64, out: &Path) -> Result<(), Failure> {
    use std::io::IsTerminal;
    let max = harmonic::variants::MAX_COUNT;
    let parsed = count.trim().parse::<u64>().ok();
    let Some(n) = parsed.filter(|n| (1..=max as u64).contains(n)) else {
        let (line, span) = command_line_with_count();
        let message = match parsed {
            Some(0) => "a count of 0 variants writes nothing".to_string(),
            Some(n) => format!("{n} variants are more than the limit of {max}"),
            None => format!("`{count}` is not a number of variants"),
        };
        let label = if parsed.is_some() {
            "out of range"
        } else {
            "not a whole number"
        };
        let help = format!("give --count a whole number from 1 to {max}, e.g. --count 30");
        return Err(Failure {
            messages: vec![harmonic::parse::render_diagnostic(
                "command line",
                &line,
                span,
                &message,
                span.map(|_| label),
                Some(&help),
            )],
        });
    };
    let (name, src) = harmonic::report::read_file(file)?;
    let started = std::time::Instant::now();
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let options = harmonic::variants::Options {
        count: n as usize,
        seed,
        threads,
    };
    let terminal = std::io::stderr().is_terminal();
    let last = std::sync::Mutex::new(std::time::Instant::now());
    let progress = |done: usize, wanted: usize| {
        if !terminal {
            return;
        }
        let Ok(mut last) = last.lock() else {
            return;
        };
        if last.elapsed().as_millis() >= 100 {
            *last = std::time::Instant::now();
            eprint!("\r{name}: {done} parameter sets derived and verified for {wanted} variants");
        }
    };
    let result = harmonic::variants::generate(&name, &src, &options, &progress);
    if terminal {
        eprint!("\r\x1b[2K");
    }
    let set = result?;
    let files = harmonic::variants::output::render(&set).map_err(|e| Failure::plain(&name, e))?;
    let dir = harmonic::variants::write(&set, &files, out).map_err(|e| Failure::plain(&name, e))?;
    println!(
        "{name}: {} variants written to {} ({} derived and verified, {} parameter sets tried, {} questions) in {:.2} s",
        set.variants.len(),
        dir.display(),
        set.variants.len(),
        set.tried,
        set.variants.len() * set.asked.len(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprint!("{f}");
            if !f.to_string().ends_with('\n') {
                eprintln!();
            }
            ExitCode::from(1)
        }
    }
}

fn run(command: Command) -> Result<(), Failure> {
    match command {
        Command::Check { file } => {
            let (name, src) = harmonic::report::read_file(&file)?;
            // Every refusal of `derive` is a refusal here: the derivation (without emitting
            // or verifying anything) takes well under a millisecond.
            let d = harmonic::report::derive_source(&name, &src)?;
            println!(
                "{name}: ok ({}, coordinate {})",
                d.model.title, d.model.coordinate.symbol
            );
            Ok(())
        }
        Command::Steps { file, format } => {
            let (name, src) = harmonic::report::read_file(&file)?;
            let d = harmonic::report::derive_source(&name, &src)?;
            let out = match format {
                StepsFormat::Text => harmonic::emit::steps_text(&d),
                StepsFormat::Markdown => harmonic::emit::steps_markdown(&d),
                StepsFormat::Latex => harmonic::emit::steps_latex(&d),
            };
            print!("{out}");
            Ok(())
        }
        Command::Eval {
            file,
            at,
            steady_state,
        } => {
            let (name, src) = harmonic::report::read_file(&file)?;
            let d = harmonic::report::derive_source(&name, &src)?;
            if steady_state {
                let steady = harmonic::steady_state(&d).map_err(|e| Failure::plain(&name, e))?;
                for note in &steady.notes {
                    println!("# {note}");
                }
                for (w, x, phi) in steady.harmonics {
                    println!("{w:?} {x:?} {phi:?}");
                }
                return Ok(());
            }
            let mut times = Vec::with_capacity(at.len());
            for s in &at {
                match s.trim().parse::<f64>() {
                    Ok(t) if t.is_finite() => times.push(t),
                    _ => {
                        return Err(Failure::plain(
                            &name,
                            format!("`{s}` is not a time in seconds"),
                        ))
                    }
                }
            }
            let rows = harmonic::evaluate(&d, &times).map_err(|e| Failure::plain(&name, e))?;
            for (t, x, v) in rows {
                println!("{t:?} {x:?} {v:?}");
            }
            Ok(())
        }
        Command::Verify { file, json } => {
            let (name, src) = harmonic::report::read_file(&file)?;
            let d = harmonic::report::derive_source(&name, &src)?;
            let report = harmonic::verify::verify(&d).map_err(|e| Failure::plain(&name, e))?;
            if json {
                println!("{}", report.to_json());
            } else {
                print!("{}", report.table());
            }
            if report.passed() {
                Ok(())
            } else {
                Err(Failure::plain(
                    &name,
                    format!(
                        "the closed form disagrees with the integration of the linear equation by {:e} (limit {:e})",
                        report.linear_max_error,
                        report.tolerance()
                    ),
                ))
            }
        }
        Command::Derive {
            inputs,
            out,
            json,
            quiet,
            cases,
        } => {
            let files =
                harmonic::emit::collect_inputs(&inputs).map_err(|e| Failure::plain("derive", e))?;
            if json {
                let [file] = files.as_slice() else {
                    return Err(Failure::plain("derive", "--json takes exactly one file"));
                };
                let (name, src) = harmonic::report::read_file(file)?;
                let d = harmonic::report::derive_source(&name, &src)?;
                println!("{}", harmonic::emit::json(&d));
                return Ok(());
            }
            let templates = harmonic::emit::Templates::new()
                .map_err(|e| Failure::plain("derive", e))?
                .with_cases(match cases {
                    CasesArg::Applying => harmonic::emit::Cases::Applying,
                    CasesArg::All => harmonic::emit::Cases::All,
                });
            let mut failures = Vec::new();
            let total = files.len();
            for (i, file) in files.iter().enumerate() {
                let result = harmonic::report::read_file(file)
                    .and_then(|(name, src)| harmonic::report::derive_source(&name, &src))
                    .and_then(|d| {
                        harmonic::emit::write_all(&d, &templates, &out)
                            .map_err(|e| Failure::plain(&file.display().to_string(), e))
                    });
                match result {
                    Ok(dir) => {
                        if !quiet {
                            eprintln!(
                                "[{}/{}] {} -> {}",
                                i + 1,
                                total,
                                file.display(),
                                dir.display()
                            );
                        }
                    }
                    Err(f) => {
                        eprint!("{f}");
                        failures.push(file.display().to_string());
                    }
                }
            }
            if failures.is_empty() {
                Ok(())
            } else {
                Err(Failure {
                    messages: vec![format!(
                        "error: {} of {} files failed: {}\n",
                        failures.len(),
                        total,
                        failures.join(", ")
                    )],
                })
            }
        }
        Command::Variants {
            file,
            count,
            seed,
            out,
        } => variants(&file, &count, seed, &out),
        Command::Expr {
            expression,
            latex,
            rust,
            diff,
            series,
            subs,
        } => harmonic::cli_expr::run(
            &expression,
            latex,
            rust,
            diff.as_deref(),
            series.as_deref(),
            &subs,
        )
        .map(|s| println!("{s}"))
        .map_err(|e| Failure { messages: vec![e] }),
    }
}

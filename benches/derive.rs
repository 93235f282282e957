//! The benchmarks of issue #5 (criterion). The ids are a contract: outside checks read them
//! from criterion's output, so they must not change.
//!
//! - `derive/spring_mass`, `derive/spring_pendulum`: derivation file text to a complete
//!   `Derivation`, with no file IO.
//! - `emit/spring_mass`: a `Derivation` to all its text artifacts (Rust, LaTeX, Markdown,
//!   JSON); the templates are compiled once, outside the measured loop, and so is the
//!   numerical verification whose report the worked example quotes.
//! - `scale/forcing_terms/N`: derivation of a spring-mass system driven by N cosines of
//!   distinct frequencies, N = 1, 4, 16, 64.
//! - `eval/position`: the generated `position(t)` of `generated/spring_mass/solution.rs`,
//!   with `eval/position_hand` the hand-written closed form it is compared with.
//! - `eval/sample`: the generated batch `sample` over the same grid, per sample.
//!
//! - `variants/spring_mass/100`: `harmonic variants` of `examples/variants/spring_mass.toml`
//!   with `--count 100`, every variant derived and verified on every core, and the four
//!   files rendered (not written).
//!
//! Measurement times are kept short so that `cargo bench` over every id takes a few minutes.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::hint::black_box;
use std::time::Duration;

/// The allocator of the `harmonic` binary (src/main.rs), so that the figures are those of
/// the shipped program.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

#[rustfmt::skip]
#[path = "../generated/spring_mass/solution.rs"]
#[allow(dead_code)]
mod spring_mass;

/// An exactly resonant file, whose `position` evaluates the response kernel.
#[rustfmt::skip]
#[allow(dead_code)]
#[path = "../generated/resonance/solution.rs"]
mod resonance;

const SPRING_MASS: &str = include_str!("../derivations/spring_mass.toml");
const SPRING_PENDULUM: &str = include_str!("../derivations/spring_pendulum.toml");

/// A spring-mass system driven by `n` cosines of distinct frequencies `(2j + 1) w` with
/// `w = 1/7` rad/s (never 10 = omega_n) and amplitudes `j F`, `F = 1` N, j = 1..n.
pub fn forcing_terms_source(n: usize) -> String {
    let mut s = String::from(
        "name = \"forcing_terms\"\ntitle = \"Many forcing terms\"\nduration = 10.0\n\
         approximation = \"none\"\n\n[coordinate]\nsymbol = \"x\"\nunit = \"m\"\n\
         motion = \"translation\"\n\n[parameters]\n\
         k = { value = \"1000\", unit = \"N/m\" }\nm = { value = \"10\", unit = \"kg\" }\n\
         F = { value = \"1\", unit = \"N\" }\nw = { value = \"1/7\", unit = \"rad/s\" }\n\n\
         [initial]\nposition = \"0.01\"\nvelocity = \"0.01\"\n\n[balance]\ninertia = \"m\"\n\
         terms = [\n  { label = \"spring\", expr = \"-k*x\" },\n",
    );
    for j in 1..=n {
        s.push_str(&format!(
            "  {{ label = \"drive {j}\", expr = \"{j}*F*cos({}*w*t)\" }},\n",
            2 * j + 1
        ));
    }
    s.push_str("]\n");
    s
}

fn derive(c: &mut Criterion) {
    let mut g = c.benchmark_group("derive");
    g.warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    for (name, text) in [
        ("spring_mass", SPRING_MASS),
        ("spring_pendulum", SPRING_PENDULUM),
    ] {
        let file = format!("derivations/{name}.toml");
        g.bench_function(name, |b| {
            b.iter(|| harmonic::report::derive_source(black_box(&file), black_box(text)))
        });
    }
    g.finish();
}

fn emit(c: &mut Criterion) {
    let d = harmonic::report::derive_source("derivations/spring_mass.toml", SPRING_MASS)
        .expect("spring_mass derives");
    let templates = harmonic::emit::Templates::new().expect("templates compile");
    let check = Some(harmonic::verify::verify(&d).map_err(|e| e.to_string()));
    assert!(matches!(check, Some(Ok(_))), "spring_mass verifies");
    let mut g = c.benchmark_group("emit");
    g.warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    g.bench_function("spring_mass", |b| {
        b.iter(|| {
            harmonic::emit::text_artifacts(black_box(&d), &templates, check.as_ref())
                .expect("the text artifacts render")
        })
    });
    g.finish();
}

fn scale(c: &mut Criterion) {
    let mut g = c.benchmark_group("scale/forcing_terms");
    g.warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3))
        .sample_size(20);
    let sizes = [1usize, 4, 16, 64];
    for n in sizes {
        let text = forcing_terms_source(n);
        harmonic::report::derive_source("forcing_terms.toml", &text)
            .unwrap_or_else(|e| panic!("forcing_terms/{n}: {e}"));
        g.bench_with_input(BenchmarkId::from_parameter(n), &text, |b, text| {
            b.iter(|| harmonic::report::derive_source("forcing_terms.toml", black_box(text)))
        });
    }
    g.finish();
}

/// The spring-mass response written by hand: `x(t) = A cos(10 t) + B cos(204 t/25) +
/// C sin(10 t)` with the constants precomputed.
fn position_hand(t: f64) -> f64 {
    const A: f64 = -151029.0 / 522100.0;
    const B: f64 = 3125.0 / 10442.0;
    const C: f64 = 1.0 / 1000.0;
    const W: f64 = 204.0 / 25.0;
    let (s, c) = (10.0 * t).sin_cos();
    A * c + B * (W * t).cos() + C * s
}

/// The grid of the evaluation benchmarks: 1000 times over the example's 10 s.
const GRID: usize = 1000;
const DT: f64 = 10.0 / GRID as f64;

fn eval(c: &mut Criterion) {
    let times: Vec<f64> = (0..GRID).map(|i| i as f64 * DT).collect();
    let mut g = c.benchmark_group("eval");
    g.warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .throughput(Throughput::Elements(GRID as u64));
    g.bench_function("position", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for &t in black_box(&times) {
                acc += spring_mass::position(t);
            }
            acc
        })
    });
    g.bench_function("position_hand", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for &t in black_box(&times) {
                acc += position_hand(t);
            }
            acc
        })
    });
    // The response kernel: the parametric form of the same file, and a file at resonance.
    g.bench_function("position_with", |b| {
        let p = spring_mass::Parameters::default();
        b.iter(|| {
            let mut acc = 0.0;
            for &t in black_box(&times) {
                acc += spring_mass::position_with(&p, t);
            }
            acc
        })
    });
    g.bench_function("position_kernel", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for &t in black_box(&times) {
                acc += resonance::position(t);
            }
            acc
        })
    });
    let mut out = vec![0.0; GRID];
    g.bench_function("sample", |b| {
        b.iter(|| {
            spring_mass::sample(black_box(0.0), black_box(DT), &mut out);
            out[GRID - 1]
        })
    });
    g.finish();
}

const SPRING_MASS_CLASS: &str = include_str!("../examples/variants/spring_mass.toml");

fn variants(c: &mut Criterion) {
    let mut g = c.benchmark_group("variants/spring_mass");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(9));
    let options = harmonic::variants::Options {
        count: 100,
        seed: 0,
        threads: std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    g.bench_function("100", |b| {
        b.iter(|| {
            let set = harmonic::variants::generate(
                "examples/variants/spring_mass.toml",
                black_box(SPRING_MASS_CLASS),
                &options,
                &|_, _| {},
            )
            .expect("the variants derive");
            harmonic::variants::output::render(&set).expect("the files render")
        })
    });
    g.finish();
}

criterion_group!(benches, derive, emit, scale, eval, variants);
criterion_main!(benches);

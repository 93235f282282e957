//! harmonic: a derivation engine for forced mechanical vibration.
//!
//! A derivation file describes a single-degree-of-freedom system; [`derive_file`] derives its
//! equation of motion and solves it exactly, recording every step. The [`Derivation`] holds
//! the closed form, and [`evaluate`] gives the response and velocity at any times:
//!
//! ```
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let d = harmonic::derive_file("derivations/spring_mass.toml")?;
//! let case = d.numeric.as_ref().expect("the file gives every number");
//! println!("x(t) = {}", case.response);
//! let rows = harmonic::evaluate(&d, &[0.0, 0.5])?;
//! // The module's Eq. (12): x = sin(10 t)/1000 + 3125 cos(204 t/25)/10442 - 151029 cos(10 t)/522100.
//! let t = 0.5_f64;
//! let x = (10.0 * t).sin() / 1000.0 + 3125.0 * (8.16 * t).cos() / 10442.0
//!     - 151029.0 * (10.0 * t).cos() / 522100.0;
//! assert!((rows[1].1 - x).abs() < 1e-12);
//! assert!((rows[0].1 - 0.01).abs() < 1e-12); // x(0) = x0
//! # Ok(())
//! # }
//! ```
//!
//! The emitters in [`emit`] turn a derivation into its artifacts, and [`verify`] checks the
//! closed form against numerical integration. See `ARCHITECTURE.md` for the map of the
//! modules and their invariants.
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod derive;
pub mod expr;
pub mod format;
pub mod fourier;
pub mod model;
pub mod parse;
pub mod print;
pub mod solve;
pub mod steps;
pub mod units;

pub use expr::{Expr, Func, Node, Rational, Symbol};

pub mod cli_expr;
pub mod emit;
#[doc(hidden)]
pub mod fuzzing;
pub mod report;
pub mod response;
pub mod variants;
pub mod verify;

pub use derive::Derivation;
pub use report::{check_source, derive_file, derive_source, Failure};
pub use response::evaluate;
pub use response::steady::{steady_state, SteadyStateReport};

#[cfg(test)]
mod tests {
    use super::*;

    /// Every derivation file of the repository, derived.
    fn derivations() -> Vec<(String, derive::Derivation)> {
        let mut out = Vec::new();
        let mut files: Vec<_> = std::fs::read_dir("derivations")
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        files.push("tests/fixtures/model/contract.toml".into());
        files.sort();
        for f in files {
            let name = f.display().to_string();
            let text = std::fs::read_to_string(&f).unwrap();
            out.push((name.clone(), report::derive_source(&name, &text).unwrap()));
        }
        out
    }

    fn grid(duration: f64, n: usize) -> Vec<f64> {
        (0..=n).map(|i| duration * i as f64 / n as f64).collect()
    }

    /// Where `evaluate` succeeds, `evaluate_positions` gives its position column bit for
    /// bit; where it fails, so do the positions unless only the velocity failed.
    fn assert_positions_match(name: &str, d: &derive::Derivation, times: &[f64]) {
        let full = evaluate(d, times);
        let fast = response::evaluate_positions(d, times);
        match (&full, &fast) {
            (Ok(rows), Ok(b)) => {
                let a: Vec<u64> = rows.iter().map(|r| r.1.to_bits()).collect();
                let b: Vec<u64> = b.iter().map(|x| x.to_bits()).collect();
                assert_eq!(a, b, "{name}");
            }
            (Err(_), Err(_)) => {}
            _ => panic!("{name}: evaluate {full:?}, positions {fast:?}"),
        }
    }

    #[test]
    fn positions_are_the_positions_of_evaluate() {
        for (name, d) in derivations() {
            for times in [
                grid(d.model.duration, 600),
                grid(3.0 * d.model.duration, 97),
                vec![],
                vec![0.5],
                vec![-2.0, 1e3, 0.0],
                vec![f64::NAN, 1.0],
                vec![1e200],
            ] {
                assert_positions_match(&name, &d, &times);
            }
        }
    }

    #[test]
    fn positions_do_not_need_the_velocity() {
        let (_, base) = derivations()
            .into_iter()
            .find(|(n, _)| n.ends_with("spring_mass.toml"))
            .unwrap();
        let times = grid(10.0, 600);
        let mut d = base.clone();
        d.numeric.as_mut().unwrap().velocity = parse::parse_expr("1/(t - 5)").unwrap();
        assert!(evaluate(&d, &times).is_err());
        let positions = response::evaluate_positions(&d, &times).unwrap();
        let expected: Vec<u64> = evaluate(&base, &times)
            .unwrap()
            .iter()
            .map(|r| r.1.to_bits())
            .collect();
        let got: Vec<u64> = positions.iter().map(|x| x.to_bits()).collect();
        assert_eq!(got, expected);
        // A failing position is still an error.
        d.numeric.as_mut().unwrap().response = parse::parse_expr("1/(t - 2)").unwrap();
        assert!(response::evaluate_positions(&d, &times).is_err());
    }

    /// With the `sync` feature a derivation is made on one thread and used on another.
    #[cfg(feature = "sync")]
    #[test]
    fn derivations_cross_threads_with_the_sync_feature() {
        let (name, d) = std::thread::spawn(|| {
            derivations()
                .into_iter()
                .find(|(n, _)| n.ends_with("spring_mass.toml"))
                .expect("bundled")
        })
        .join()
        .expect("thread");
        assert!(name.ends_with("spring_mass.toml"));
        assert!(evaluate(&d, &[0.0, 1.0]).is_ok());
    }
}

//! The frequency response that `frequency_response.svg` and the worked example draw, swept
//! from the derivation's general solution (`harmonic::derive::sweep`), against the complex
//! transfer function of `m x'' + c x' + k x = F(t)` computed here: for a constant drive the
//! magnification and the lag at any damping ratio and in every regime, for a rotating
//! unbalance `m X/(m0 e)` and for base excitation `X/Y` with the forcing's amplitude changing
//! with the frequency, and at the file's own frequency the numbers the worked example states.

use harmonic::derive::{sweep, Derivation};
use num_complex::Complex64;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn derivation(path: &str) -> Derivation {
    let full = format!("{ROOT}/{path}");
    let text = std::fs::read_to_string(&full).expect("derivation file");
    harmonic::report::derive_source(path, &text).unwrap_or_else(|f| panic!("{f}"))
}

/// The steady state of `x'' + 2 zeta x' + x = force` at the frequency `r` (omega_n = 1) for
/// the complex force amplitude (cos -> 1, sin -> -i): `(|Z|, lag of Z behind the force in
/// degrees, in (-180, 180])`.
fn transfer(r: f64, zeta: f64, force: Complex64) -> (f64, f64) {
    let z = force / Complex64::new(1.0 - r * r, 2.0 * zeta * r);
    let lag = (force.arg() - z.arg()).to_degrees().rem_euclid(360.0);
    (z.norm(), if lag > 180.0 { lag - 360.0 } else { lag })
}

const RATIOS: [f64; 7] = [0.1, 0.5, 0.9, 1.0, 1.1, 2.0, 4.0];
const ZETAS: [f64; 5] = [0.02, 0.3, 0.999, 1.0, 2.5];

#[track_caller]
fn close(actual: f64, expected: f64, what: &str) {
    assert!(
        (actual - expected).abs() <= 1e-9 * expected.abs().max(1.0),
        "{what}: {actual} != {expected}"
    );
}

#[test]
fn a_constant_drive_sweeps_into_the_magnification_of_every_regime() {
    let d = derivation("derivations/damped_light.toml");
    let s = sweep(&d).expect("a sweep of the drive omega");
    assert_eq!(s.drive.name(), "omega");
    for zeta in ZETAS {
        assert!(!s.amplitude_varies(zeta));
        for r in RATIOS {
            let (m, lag) = s.magnification(r, zeta).expect("a point");
            let (want_m, want_lag) = transfer(r, zeta, Complex64::new(1.0, 0.0));
            close(
                m,
                want_m,
                &format!("magnification at r = {r}, zeta = {zeta}"),
            );
            close(lag, want_lag, &format!("lag at r = {r}, zeta = {zeta}"));
        }
    }
}

#[test]
fn a_rotating_unbalance_sweeps_with_the_square_of_the_speed() {
    let d = derivation("derivations/unbalance.toml");
    let s = sweep(&d).expect("a sweep of the speed omega");
    // m = 10, m0 = 0.1, e = 0.05: the force m0 e omega^2 sin(omega t), per unit mass
    // (m0 e/m) omega_n^2 r^2; so m X/(m0 e) = r^2 |H(r)| and the lag is that of H.
    for zeta in ZETAS {
        assert!(s.amplitude_varies(zeta));
        for r in RATIOS {
            let p = s.at(r, zeta).expect("a point");
            let (h, lag) = transfer(r, zeta, Complex64::new(0.0, -1.0));
            close(
                10.0 * p.amplitude / (0.1 * 0.05),
                r * r * h,
                &format!("m X/(m0 e) at r = {r}"),
            );
            close(p.lag, lag, &format!("lag at r = {r}"));
        }
    }
}

#[test]
fn base_excitation_sweeps_into_the_displacement_transmissibility() {
    let d = derivation("derivations/base_excitation.toml");
    let s = sweep(&d).expect("a sweep of the road frequency");
    let (m, k, c, y) = (1007.0_f64, 40000.0_f64, 2000.0_f64, 0.01);
    let zeta = c / (2.0 * (k * m).sqrt());
    assert!(s.amplitude_varies(zeta));
    for r in RATIOS {
        // Inman (2.70): X/Y = sqrt((1 + (2 zeta r)^2) / ((1 - r^2)^2 + (2 zeta r)^2)).
        let two_zr = 2.0 * zeta * r;
        let t_d = ((1.0 + two_zr * two_zr) / ((1.0 - r * r).powi(2) + two_zr * two_zr)).sqrt();
        let p = s.at(r, zeta).expect("a point");
        close(p.amplitude / y, t_d, &format!("X/Y at r = {r}"));
    }
}

#[test]
fn at_the_file_frequency_the_sweep_is_the_stated_steady_state() {
    for path in [
        "derivations/damped_light.toml",
        "derivations/unbalance.toml",
        "derivations/base_excitation.toml",
        "derivations/damped_over.toml",
    ] {
        let d = derivation(path);
        let s = sweep(&d).expect("a sweep");
        let zeta = d
            .damping
            .as_ref()
            .and_then(|z| z.zeta_value.as_ref())
            .unwrap();
        let zeta = zeta.eval_f64(&Default::default()).unwrap();
        let stated = d.steady[0]
            .magnification(s.omega_n)
            .expect("stated numbers");
        let (m, lag) = s.magnification(s.ratio, zeta).expect("a point");
        close(s.ratio, stated.0, &format!("{path}: r"));
        close(m, stated.1, &format!("{path}: magnification"));
        close(lag, stated.2, &format!("{path}: lag"));
    }
}

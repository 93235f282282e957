//! The files of the detuning sweeps: a spring-mass system (omega_n = 6) with each forcing
//! shape that the solver accepts, driven at detunings from 1e-15 to 1 and exactly at 6.
#![allow(dead_code)]

/// A spring-mass file with `k = 36`, `m = 1` (omega_n = 6), damping `c` (or none), and the
/// forcing `forcing` in the parameters `F0` (unit `f_unit`), `G` (unit `g_unit`) and `omega`.
pub fn file(forcing: &str, f_unit: &str, g_unit: &str, c: Option<&str>, omega: &str) -> String {
    let (damper, c_param) = match c {
        Some(c) => (
            "  { label = \"damper\", expr = \"-c*x'\" },\n".to_string(),
            format!("c     = {{ value = \"{c}\", unit = \"N*s/m\" }}\n"),
        ),
        None => (String::new(), String::new()),
    };
    format!(
        r#"name = "sweep"
title = "Detuning sweep"
duration = 10.0
approximation = "none"

[coordinate]
symbol = "x"
unit = "m"
motion = "translation"

[parameters]
k     = {{ value = "36", unit = "N/m" }}
m     = {{ value = "1", unit = "kg" }}
{c_param}F0    = {{ value = "1", unit = "{f_unit}" }}
G     = {{ value = "0.5", unit = "{g_unit}" }}
omega = {{ value = "{omega}", unit = "rad/s" }}

[initial]
position = "0.01"
velocity = "0.01"

[balance]
inertia = "m"
terms = [
  {{ label = "spring", expr = "-k*x" }},
{damper}  {{ label = "drive", expr = "{forcing}" }},
]
"#
    )
}

/// `6 (1 + sign 10^-j)` as an exact decimal.
pub fn detuned(j: usize, below: bool) -> String {
    if below {
        format!("5.{}4", "9".repeat(j - 1))
    } else {
        format!("6.{}6", "0".repeat(j - 1))
    }
}

/// The detuned driving frequencies: 6 (1 -+ 10^-j) for j = 15, 12, 9, 6, 3, 2, 1, and 6 (1 -+ 1/2),
/// 12, and exactly 6.
pub fn frequencies() -> Vec<(String, String)> {
    let mut out = vec![("0".to_string(), "6".to_string())];
    for j in [15, 12, 9, 6, 3, 2, 1] {
        for below in [true, false] {
            let sign = if below { "-" } else { "+" };
            out.push((format!("{sign}1e-{j}"), detuned(j, below)));
        }
    }
    out.push(("-0.5".to_string(), "3".to_string()));
    out.push(("+0.5".to_string(), "9".to_string()));
    out.push(("+1".to_string(), "12".to_string()));
    out
}

/// One forcing shape: the expression and the units of `F0` and `G`.
pub struct Shape {
    pub forcing: &'static str,
    pub f_unit: &'static str,
    pub g_unit: &'static str,
}

pub const SHAPES: &[Shape] = &[
    Shape {
        forcing: "F0*cos(omega*t)",
        f_unit: "N",
        g_unit: "N",
    },
    Shape {
        forcing: "F0*sin(omega*t)",
        f_unit: "N",
        g_unit: "N",
    },
    Shape {
        forcing: "F0*t*cos(omega*t)",
        f_unit: "N/s",
        g_unit: "N",
    },
    Shape {
        forcing: "F0*t^2*sin(omega*t)",
        f_unit: "N/s^2",
        g_unit: "N",
    },
    Shape {
        forcing: "F0*cos(omega*t + pi/6)",
        f_unit: "N",
        g_unit: "N",
    },
    Shape {
        forcing: "F0*cos(omega*t) + G*t",
        f_unit: "N",
        g_unit: "N/s",
    },
    Shape {
        forcing: "F0*sin(omega*t) + G",
        f_unit: "N",
        g_unit: "N",
    },
    Shape {
        forcing: "F0*cos(omega*t) + G*sin(2*omega*t)",
        f_unit: "N",
        g_unit: "N",
    },
];

//! The derivation file as serde reads it: every value keeps its byte span, every table refuses
//! unknown keys, and keys the checker requires are still `Option`s here so that a missing one is
//! reported together with the other errors instead of stopping at the first.

use indexmap::IndexMap;
use serde::de::{self, Deserializer, Visitor};
use serde::Deserialize;
use std::fmt;
use toml::Spanned;

/// The whole file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawFile {
    pub name: Option<Spanned<String>>,
    pub title: Option<Spanned<String>>,
    pub duration: Option<Spanned<f64>>,
    pub approximation: Option<Spanned<String>>,
    pub coordinate: Option<Spanned<RawCoordinate>>,
    /// In the order `toml` hands them out, which is not always file order: sort by key span.
    pub parameters: Option<IndexMap<Spanned<String>, Spanned<RawParameter>>>,
    pub initial: Option<Spanned<RawInitial>>,
    /// Known motions of other points as functions of `t`, in the order `toml` hands them out.
    pub prescribed: Option<IndexMap<Spanned<String>, Spanned<RawPrescribed>>>,
    pub balance: Option<Spanned<RawBalance>>,
    pub energy: Option<Spanned<RawEnergy>>,
}

/// `[coordinate]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawCoordinate {
    pub symbol: Option<Spanned<String>>,
    pub unit: Option<Spanned<String>>,
    pub motion: Option<Spanned<String>>,
}

/// One entry of `[parameters]`.
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a parameter table such as { value = \"1000\", unit = \"N/m\" }"
)]
pub(super) struct RawParameter {
    pub value: Option<Spanned<Text>>,
    pub unit: Option<Spanned<String>>,
    pub about: Option<String>,
}

/// One entry of `[prescribed]`: `y = { expr = "Y*sin(omega_b*t)", unit = "m" }`.
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a prescribed motion such as { expr = \"Y*sin(omega*t)\", unit = \"m\" }"
)]
pub(super) struct RawPrescribed {
    pub expr: Option<Spanned<String>>,
    pub unit: Option<Spanned<String>>,
    pub about: Option<String>,
}

/// `[initial]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawInitial {
    pub position: Option<Spanned<Text>>,
    pub velocity: Option<Spanned<Text>>,
}

/// `[balance]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawBalance {
    pub inertia: Option<Spanned<String>>,
    pub terms: Option<Vec<Spanned<RawTerm>>>,
}

/// `[energy]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawEnergy {
    pub kinetic: Option<Spanned<String>>,
    pub potential: Option<Spanned<String>>,
    pub dissipation: Option<Spanned<String>>,
    pub forces: Option<Vec<Spanned<RawTerm>>>,
}

/// `{ label = "...", expr = "..." }`.
#[derive(Debug, Deserialize)]
#[serde(
    deny_unknown_fields,
    expecting = "a term table such as { label = \"spring\", expr = \"-k*x\" }"
)]
pub(super) struct RawTerm {
    pub label: Option<Spanned<String>>,
    pub expr: Option<Spanned<String>>,
}

/// A value written as a string expression or as a TOML number.
#[derive(Debug)]
pub(super) enum Text {
    /// A string, to be parsed as an expression.
    Expr(String),
    /// A finite number, formatted in its shortest exact decimal form (`0.01` stays `0.01`).
    Number(String),
    /// `nan`, `inf` or `-inf`.
    NotFinite(f64),
}

impl<'de> Deserialize<'de> for Text {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Text, D::Error> {
        struct TextVisitor;
        impl Visitor<'_> for TextVisitor {
            type Value = Text;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "an expression in quotes, or a number")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Text, E> {
                Ok(Text::Expr(v.to_string()))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Text, E> {
                Ok(Text::Number(v.to_string()))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Text, E> {
                Ok(Text::Number(v.to_string()))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Text, E> {
                // `Display` for f64 is the shortest text that reads back to the same float, and
                // never uses an exponent, so the expression parser reads it exactly.
                Ok(if v.is_finite() {
                    Text::Number(format!("{v}"))
                } else {
                    Text::NotFinite(v)
                })
            }
        }
        d.deserialize_any(TextVisitor)
    }
}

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
    /// The picture of the system, where it cannot be inferred.
    pub sketch: Option<Spanned<String>>,
    pub coordinate: Option<Spanned<RawCoordinate>>,
    /// In the order `toml` hands them out, which is not always file order: sort by key span.
    pub parameters: Option<IndexMap<Spanned<String>, Spanned<RawParameter>>>,
    pub initial: Option<Spanned<RawInitial>>,
    /// Known motions of other points as functions of `t`, in the order `toml` hands them out.
    pub prescribed: Option<IndexMap<Spanned<String>, Spanned<RawPrescribed>>>,
    pub balance: Option<Spanned<RawBalance>>,
    pub energy: Option<Spanned<RawEnergy>>,
    /// What `harmonic variants` asks and how it keeps the variants sensible.
    pub exercise: Option<Spanned<RawExercise>>,
    /// A standard periodic waveform driving the system, expanded into its Fourier series.
    pub drive: Option<Spanned<RawDrive>>,
}

/// `[drive]`: `waveform = "square"`, `amplitude`, `period`, `harmonics`, optional `label`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawDrive {
    pub waveform: Option<Spanned<String>>,
    pub amplitude: Option<Spanned<Text>>,
    pub period: Option<Spanned<Text>>,
    pub harmonics: Option<Spanned<i64>>,
    pub label: Option<Spanned<String>>,
}

/// `[exercise]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawExercise {
    pub ask: Option<Spanned<Vec<Spanned<String>>>>,
    pub tolerance: Option<Spanned<Text>>,
    pub min_distance_from_resonance: Option<Spanned<Text>>,
}

/// A parameter's `vary`: a list of values, or a range `{ min, max, step }`.
#[derive(Debug)]
pub(super) enum RawVary {
    /// `vary = ["800", "1000", "1200"]`.
    List(Vec<Spanned<Text>>),
    /// `vary = { min = "500", max = "2000", step = "100" }`.
    Range(RawRange),
}

/// The table form of `vary`.
#[derive(Debug, Default)]
pub(super) struct RawRange {
    pub min: Option<Spanned<Text>>,
    pub max: Option<Spanned<Text>>,
    pub step: Option<Spanned<Text>>,
}

impl<'de> Deserialize<'de> for RawVary {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<RawVary, D::Error> {
        struct VaryVisitor;
        impl<'de> Visitor<'de> for VaryVisitor {
            type Value = RawVary;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(
                    f,
                    "a list of values such as [\"800\", \"1000\"] or a range such as \
                     {{ min = \"500\", max = \"2000\", step = \"100\" }}"
                )
            }
            fn visit_seq<A: de::SeqAccess<'de>>(self, mut seq: A) -> Result<RawVary, A::Error> {
                let mut values = Vec::new();
                while let Some(v) = seq.next_element::<Spanned<Text>>()? {
                    values.push(v);
                }
                Ok(RawVary::List(values))
            }
            fn visit_map<A: de::MapAccess<'de>>(self, mut map: A) -> Result<RawVary, A::Error> {
                let mut range = RawRange::default();
                while let Some(key) = map.next_key::<String>()? {
                    let slot = match key.as_str() {
                        "min" => &mut range.min,
                        "max" => &mut range.max,
                        "step" => &mut range.step,
                        other => {
                            return Err(de::Error::unknown_field(other, &["min", "max", "step"]))
                        }
                    };
                    if slot.is_some() {
                        return Err(de::Error::duplicate_field("min, max or step"));
                    }
                    *slot = Some(map.next_value::<Spanned<Text>>()?);
                }
                Ok(RawVary::Range(range))
            }
        }
        d.deserialize_any(VaryVisitor)
    }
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
    /// How the value varies between problem variants (`harmonic variants`).
    pub vary: Option<Spanned<RawVary>>,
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
    pub position: Option<Spanned<RawInitialValue>>,
    pub velocity: Option<Spanned<RawInitialValue>>,
}

/// An initial condition: an expression in the coordinate's unit, or a table
/// `{ value = "5", unit = "deg" }` with a unit of its own.
#[derive(Debug)]
pub(super) enum RawInitialValue {
    /// `position = "0.01"` or `position = 0.01`.
    Plain(Text),
    /// `position = { value = "5", unit = "deg" }`.
    Table {
        value: Option<Spanned<Text>>,
        unit: Option<Spanned<String>>,
    },
}

impl<'de> Deserialize<'de> for RawInitialValue {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<RawInitialValue, D::Error> {
        struct InitialVisitor;
        impl<'de> Visitor<'de> for InitialVisitor {
            type Value = RawInitialValue;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(
                    f,
                    "an expression in quotes, a number, or a table such as \
                     {{ value = \"5\", unit = \"deg\" }}"
                )
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<RawInitialValue, E> {
                Ok(RawInitialValue::Plain(Text::Expr(v.to_string())))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<RawInitialValue, E> {
                Ok(RawInitialValue::Plain(Text::Number(v.to_string())))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<RawInitialValue, E> {
                Ok(RawInitialValue::Plain(Text::Number(v.to_string())))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<RawInitialValue, E> {
                Ok(RawInitialValue::Plain(Text::from_f64(v)))
            }
            fn visit_map<A: de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> Result<RawInitialValue, A::Error> {
                let (mut value, mut unit) = (None, None);
                while let Some(key) = map.next_key::<String>()? {
                    match key.as_str() {
                        "value" if value.is_none() => value = Some(map.next_value()?),
                        "unit" if unit.is_none() => unit = Some(map.next_value()?),
                        "value" | "unit" => {
                            return Err(de::Error::duplicate_field("value or unit"))
                        }
                        other => return Err(de::Error::unknown_field(other, &["value", "unit"])),
                    }
                }
                Ok(RawInitialValue::Table { value, unit })
            }
        }
        d.deserialize_any(InitialVisitor)
    }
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
#[derive(Clone, Debug)]
pub(super) enum Text {
    /// A string, to be parsed as an expression.
    Expr(String),
    /// A finite number, formatted in its shortest exact decimal form (`0.01` stays `0.01`).
    Number(String),
    /// `nan`, `inf` or `-inf`.
    NotFinite(f64),
}

impl Text {
    /// A TOML float: `Display` for f64 is the shortest text that reads back to the same
    /// float, and never uses an exponent, so the expression parser reads it exactly.
    fn from_f64(v: f64) -> Text {
        if v.is_finite() {
            Text::Number(format!("{v}"))
        } else {
            Text::NotFinite(v)
        }
    }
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
                Ok(Text::from_f64(v))
            }
        }
        d.deserialize_any(TextVisitor)
    }
}

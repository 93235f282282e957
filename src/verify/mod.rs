//! stub
#![allow(missing_docs)]
use crate::derive::Derivation;
pub struct Report { pub linear_max_error: f64 }
impl Report { pub fn to_json(&self) -> String { String::new() } pub fn table(&self) -> String { String::new() } pub fn passed(&self) -> bool { true } pub fn tolerance(&self) -> f64 { 0.0 } }
pub fn verify(_d: &Derivation) -> Result<Report, String> { Err("not yet".into()) }

//! stub
/// stub
#[derive(Debug)]
pub enum EvalError {}
/// stub
pub trait Scalar {}

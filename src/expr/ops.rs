//! stub
/// stub
#[derive(Debug)]
pub enum OpError {}
/// stub
pub struct Polynomial;

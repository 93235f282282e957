//! The expression parser (stub, being written).

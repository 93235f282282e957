//! Units and dimensions (stub, being written).

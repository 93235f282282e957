//! See `harmonic::fuzzing::check` for the property; every input it failed on is kept in
//! `tests/fuzz/check/` and replayed by `tests/fuzz_regressions.rs`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| harmonic::fuzzing::check(data));

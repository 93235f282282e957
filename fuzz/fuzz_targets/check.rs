//! The whole `check` path (TOML, expressions, units, model) on arbitrary files: no panic, and
//! every error renders.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match harmonic::report::check_source("fuzz.toml", text) {
        Ok(_) => {}
        Err(f) => assert!(!f.messages.is_empty()),
    }
});

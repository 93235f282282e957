//! The expression parser on arbitrary text: no panic, and whatever parses prints back to text
//! that parses to the same expression, unless the printed text is over a limit that the input
//! was within: a power folded to one rational (`0.402^300`) prints as a long literal, which
//! costs more of `MAX_NUMBER_BITS` when combined than the power did, and equal bases merge
//! their exponents (`a^9919/a^-991` prints as `a^10910`, over `MAX_POWER_EXPONENT`).
#![no_main]

use harmonic::parse::parse_expr;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(e) = parse_expr(text) {
        let printed = harmonic::print::text(&e);
        match parse_expr(&printed) {
            Ok(back) => assert_eq!(back, e, "{text:?} printed as {printed:?}"),
            Err(err) => assert!(
                err.message.contains("exact numbers of this expression are too large")
                    || err.message.contains("exponent too large"),
                "{text:?} printed as {printed:?}: {err:?}"
            ),
        }
        let _ = harmonic::print::latex(&e);
        let _ = harmonic::print::rust(&e);
    }
});

//! The expression parser on arbitrary text: no panic, and whatever parses prints back to text
//! that parses to the same expression.
#![no_main]

use harmonic::parse::parse_expr;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(e) = parse_expr(text) {
        let printed = harmonic::print::text(&e);
        let back = parse_expr(&printed).expect("printed text parses");
        assert_eq!(back, e, "{text:?} printed as {printed:?}");
        let _ = harmonic::print::latex(&e);
        let _ = harmonic::print::rust(&e);
    }
});

//! Fuzz the `.trc` marker-file reader and the `.sto`/`.mot` table reader: any text must
//! give a table or an error, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use upright_analysis::process::parse_trc;
use upright_analysis::process::table::parse_table;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let _ = parse_trc(text, "fuzz.trc");
    let _ = parse_table(text, "fuzz.mot");
});

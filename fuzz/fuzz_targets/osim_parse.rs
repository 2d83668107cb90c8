//! Fuzz the `.osim` reader: any bytes must give a model or an error, never a panic; an
//! accepted model must survive one inverse-dynamics evaluation at its default state.
#![no_main]

use libfuzzer_sys::fuzz_target;
use upright_model::dynamics::{inverse_dynamics, ForceSet};
use upright_model::{parse_str, ReadOptions};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    for skip in [false, true] {
        if let Ok(model) = parse_str(
            text,
            "fuzz.osim",
            ReadOptions {
                skip_unsupported: skip,
            },
        ) {
            let q = model.default_q();
            let z = vec![0.0; model.ndof()];
            let _ = inverse_dynamics(&model, &q, &z, &z, None, ForceSet::default());
        }
    }
});

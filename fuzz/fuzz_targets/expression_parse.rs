//! Fuzz the expression reader: any text must give an expression or an error, never a
//! panic; an accepted expression must evaluate in f64 and in dual numbers.
#![no_main]

use libfuzzer_sys::fuzz_target;
use num_dual::HyperDual64;
use upright_model::expression::Expression;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(e) = Expression::parse(text, &["q", "qdot"]) {
        let _: f64 = e.eval(&[0.3, -0.7]);
        let _: f64 = e.eval(&[0.0, 0.0]);
        let _: f64 = e.eval(&[]);
        let q = HyperDual64::new(0.0, 1.0, 1.0, 0.0);
        let _: HyperDual64 = e.eval(&[q, HyperDual64::from(0.5)]);
    }
});

//! Truncated and mutated copies of real models never make the reader (or the dynamics and
//! muscle paths on whatever it accepts) panic.

mod common;

use upright_model::dynamics::{inverse_dynamics, ForceSet};
use upright_model::path::PathValues;
use upright_model::{parse_str, ReadOptions};

/// A small deterministic generator (xorshift64*), so failures reproduce.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Parse (both with and without skipping) and, if accepted, run inverse dynamics once.
fn exercise(text: &str) -> bool {
    let mut accepted = false;
    for skip in [false, true] {
        if let Ok(m) = parse_str(
            text,
            "mutant.osim",
            ReadOptions {
                skip_unsupported: skip,
            },
        ) {
            accepted = true;
            let q = m.default_q();
            let z = vec![0.0; m.ndof()];
            let _ = inverse_dynamics(&m, &q, &z, &z, None, ForceSet::default());
            // Muscle paths (points, wraps, ranges) on whatever was accepted.
            let _ = PathValues::new(&m, &q, &z);
        }
    }
    accepted
}

const TOKENS: [&str; 10] = [
    "NaN",
    "-1",
    "inf",
    "",
    "1e308",
    "<",
    "</objects>",
    "/bodyset/nowhere",
    "0 0",
    "\u{0}",
];

fn mutate(rng: &mut Rng, text: &str) -> String {
    let mut s = text.to_string();
    for _ in 0..1 + rng.below(4) {
        let mut at = rng.below(s.len());
        while !s.is_char_boundary(at) {
            at -= 1;
        }
        match rng.below(4) {
            0 => {
                // Delete a span.
                let mut end = (at + 1 + rng.below(200)).min(s.len());
                while !s.is_char_boundary(end) {
                    end -= 1;
                }
                s.replace_range(at..end, "");
            }
            1 => s.insert_str(at, TOKENS[rng.below(TOKENS.len())]),
            2 => {
                // Replace the content of the next element text with a token.
                if let Some(gt) = s[at..].find('>') {
                    let start = at + gt + 1;
                    if let Some(lt) = s[start..].find('<') {
                        s.replace_range(start..start + lt, TOKENS[rng.below(TOKENS.len())]);
                    }
                }
            }
            _ => {
                // Duplicate a span elsewhere.
                let mut end = (at + rng.below(300)).min(s.len());
                while !s.is_char_boundary(end) {
                    end -= 1;
                }
                let piece = s[at..end].to_string();
                let mut to = rng.below(s.len());
                while !s.is_char_boundary(to) {
                    to -= 1;
                }
                s.insert_str(to, &piece);
            }
        }
    }
    s
}

#[test]
fn truncated_and_mutated_models_do_not_panic() {
    let Some(dir) = common::shared_models() else {
        return;
    };
    let mut rng = Rng(0x5EED_1234_ABCD_0001);
    for file in ["2D_gait.osim", "squatToStand_3dof9musc.osim"] {
        let text = std::fs::read_to_string(dir.join(file)).expect("read");
        assert!(exercise(&text), "{file} itself must load");
        // Truncations.
        let step = text.len() / 150;
        for k in 0..150 {
            let mut end = k * step;
            while !text.is_char_boundary(end) {
                end -= 1;
            }
            exercise(&text[..end]);
        }
        // Mutations.
        let mut accepted = 0;
        for _ in 0..300 {
            if exercise(&mutate(&mut rng, &text)) {
                accepted += 1;
            }
        }
        // Some mutants still load (they touched ignored text): the dynamics ran on them.
        assert!(accepted > 0, "{file}: no mutant loaded");
    }
}

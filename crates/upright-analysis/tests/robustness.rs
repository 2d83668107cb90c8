//! Truncated and mutated copies of a real marker file (`.trc`) and a real ground-force
//! file (`.mot`) never make their readers panic: each gives a table or an error naming
//! the file and line.

use std::path::PathBuf;
use upright_analysis::process::parse_trc;
use upright_analysis::process::table::parse_table;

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

const TOKENS: [&str; 12] = [
    "NaN",
    "-1",
    "inf",
    "",
    "1e308",
    "\t",
    "\t\t\t",
    "\n",
    "endheader",
    "Units",
    "mm",
    "\u{0}",
];

/// Replace, delete or insert a few pieces of `text` (on character boundaries).
fn mutate(rng: &mut Rng, text: &str) -> String {
    let mut s: Vec<char> = text.chars().collect();
    for _ in 0..1 + rng.below(4) {
        let at = rng.below(s.len());
        match rng.below(3) {
            0 => {
                let end = (at + 1 + rng.below(20)).min(s.len());
                s.drain(at..end);
            }
            1 => {
                let tok = TOKENS[rng.below(TOKENS.len())];
                s.splice(at..at, tok.chars());
            }
            _ => {
                let end = (at + rng.below(12)).min(s.len());
                let tok = TOKENS[rng.below(TOKENS.len())];
                s.splice(at..end, tok.chars());
            }
        }
    }
    s.into_iter().collect()
}

fn shared(name: &str) -> Option<String> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/opensim-core/gait2354")
        .join(name);
    match std::fs::read_to_string(&p) {
        Ok(t) => Some(t),
        Err(_) => {
            assert!(
                std::env::var_os("UPRIGHT_REQUIRE_SHARED").is_none(),
                "{} not found, and UPRIGHT_REQUIRE_SHARED is set",
                p.display()
            );
            eprintln!("\n*** SKIPPED: {} not found ***\n", p.display());
            None
        }
    }
}

/// The first `lines` lines of `text` (the mutations need not walk the whole file).
fn head(text: &str, lines: usize) -> String {
    text.lines().take(lines).collect::<Vec<_>>().join("\n")
}

/// Parses 3000 truncated or mutated copies of `text` with `parse`; each must give a
/// value or an error starting with the file name `file`, and both must occur.
fn survives<T, E: std::fmt::Display>(
    text: &str,
    file: &str,
    seed: u64,
    parse: impl Fn(&str) -> Result<T, E>,
) {
    assert!(parse(text).is_ok(), "the unmutated copy parses");
    let mut rng = Rng(seed);
    let (mut accepted, mut refused) = (0, 0);
    for k in 0..3000 {
        let t = if k % 10 == 0 {
            text[..rng.below(text.len())].to_string()
        } else {
            mutate(&mut rng, text)
        };
        match parse(&t) {
            Ok(_) => accepted += 1,
            Err(e) => {
                assert!(e.to_string().starts_with(file), "{e}");
                refused += 1;
            }
        }
    }
    assert!(
        accepted > 0 && refused > 0,
        "{accepted} accepted, {refused} refused"
    );
}

#[test]
fn mutated_marker_files_do_not_panic() {
    let Some(text) = shared("subject01_walk1.trc") else {
        return;
    };
    survives(&head(&text, 30), "t.trc:", 0x7472_6300, |t| {
        parse_trc(t, "t.trc")
    });
}

#[test]
fn mutated_force_files_do_not_panic() {
    let Some(text) = shared("subject01_walk1_grf.mot") else {
        return;
    };
    survives(&head(&text, 40), "g.mot", 0x6d6f_7400, |t| {
        parse_table(t, "g.mot")
    });
}

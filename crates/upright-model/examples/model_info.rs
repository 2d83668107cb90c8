//! Print a model summary as JSON: `cargo run -p upright-model --example model_info -- FILE.osim`.

use upright_model::report::summary;
use upright_model::{read_file, ReadOptions};

fn main() {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: model_info FILE.osim [--skip-unsupported]");
        std::process::exit(2);
    };
    let skip = std::env::args().any(|a| a == "--skip-unsupported");
    match read_file(
        &path,
        ReadOptions {
            skip_unsupported: skip,
        },
    ) {
        Ok(m) => match serde_json::to_string_pretty(&summary(&m)) {
            Ok(s) => println!("{s}"),
            Err(e) => eprintln!("{e}"),
        },
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}

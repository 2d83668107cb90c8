//! Command-line values for choices whose enum is defined where it belongs (the
//! transcription scheme, backend and Hessian in `upright-ocp`, the optimiser in
//! `upright-ioc`): parsed by name, the names listed in `--help`.

use clap::builder::{PossibleValuesParser, TypedValueParser};

/// A parser of one of `all`, each written as `name` gives it.
pub fn choice<T: Clone + Send + Sync + 'static>(
    all: &'static [T],
    name: fn(&T) -> &'static str,
) -> impl TypedValueParser<Value = T> {
    PossibleValuesParser::new(all.iter().map(name)).try_map(move |s: String| {
        all.iter().find(|t| name(t) == s).cloned().ok_or_else(|| {
            let names: Vec<&str> = all.iter().map(name).collect();
            format!("`{s}`: accepted: {}", names.join(", "))
        })
    })
}

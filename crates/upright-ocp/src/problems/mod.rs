//! Small known-answer problems used as examples, tests and benchmarks.

pub mod cart_pole;
pub mod ioc_lower;

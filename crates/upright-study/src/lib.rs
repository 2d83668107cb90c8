//! Studies: what a person writes (a TOML study file) turned into predictions and their
//! files.
//!
//! Owns the study-file format ([`study`], checked completely before anything is
//! simulated), the one prediction pipeline ([`prepare`]: parameters, model changes, end
//! postures, the formulation chosen once, transcription, first guess), the result folder
//! ([`results`], [`output`]), the multi-start search ([`search`]), sweeps ([`sweep_run`], [`sweep_table`]), the static posture
//! command ([`static_results`]), the squat-to-stand IOC case ([`ioc_squat`]) and the
//! running of IOC study files ([`ioc_run`]). The
//! processing of measured data and validation are `upright-analysis`'s; the HTML report is
//! `upright-report`'s, which reads what this crate writes.
//!
//! Must not know: how a formulation, goal or constraint computes its functions
//! (`upright-problem`), how a problem is transcribed and solved (`upright-ocp`), the
//! physics (`upright-model`, `upright-sim`), or the command line (`upright-cli`).
#![warn(missing_docs)]

pub mod ioc_run;
pub mod ioc_squat;
pub mod output;
pub mod prepare;
pub mod results;
pub mod search;
pub mod static_results;
pub mod study;
pub mod sweep_run;
pub mod sweep_table;

//! `upright model`: what a model holds, and inverse dynamics at given states.

use crate::CliError;
use clap::{Args, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use upright_model::report::{inverse_dynamics_named, summary, ModelSummary, NamedState};
use upright_model::{read_file, ReadOptions};

/// Arguments of `upright model`.
#[derive(Debug, Args)]
pub struct ModelArgs {
    #[command(subcommand)]
    command: ModelCommand,
}

#[derive(Debug, Subcommand)]
enum ModelCommand {
    /// Bodies, joints, coordinates, forces, contact pairs, actuators, total mass.
    Info {
        /// The `.osim` file.
        file: PathBuf,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
        /// Skip (and list) elements upright does not support instead of failing.
        #[arg(long)]
        skip_unsupported: bool,
    },
    /// Generalised forces, contact forces and centre of mass at the states of a JSON file.
    InverseDynamics {
        /// The `.osim` file.
        file: PathBuf,
        /// JSON list of states `{"q": {name: value}, "u": {...}, "udot": {...}}` (SI, radians).
        #[arg(long)]
        states: PathBuf,
    },
}

fn load(file: &PathBuf, skip: bool) -> Result<upright_model::Model, CliError> {
    Ok(read_file(
        file,
        ReadOptions {
            skip_unsupported: skip,
        },
    )?)
}

/// Runs `upright model`.
pub fn run(args: &ModelArgs) -> Result<ExitCode, CliError> {
    match &args.command {
        ModelCommand::Info {
            file,
            json,
            skip_unsupported,
        } => {
            let m = load(file, *skip_unsupported)?;
            let s = summary(&m);
            if *json {
                println!("{}", serde_json::to_string_pretty(&s)?);
            } else {
                print_summary(&s);
            }
        }
        ModelCommand::InverseDynamics { file, states } => {
            let m = load(file, false)?;
            let text = std::fs::read_to_string(states)
                .map_err(|e| format!("cannot read states file {}: {e}", states.display()))?;
            let list: Vec<NamedState> = serde_json::from_str(&text).map_err(|e| {
                format!(
                    "{}: {e}; expected a JSON list of {{\"q\": {{coordinate: value}}, \"u\": {{...}}, \"udot\": {{...}}}}",
                    states.display()
                )
            })?;
            let mut out = Vec::with_capacity(list.len());
            for (i, st) in list.iter().enumerate() {
                out.push(
                    inverse_dynamics_named(&m, st)
                        .map_err(|e| format!("{}: state {i}: {e}", states.display()))?,
                );
            }
            println!("{}", serde_json::to_string_pretty(&out)?);
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn print_summary(s: &ModelSummary) {
    println!("model {} ({})", s.name, s.file);
    println!(
        "total mass {:.4} kg, gravity {:?} m/s²",
        s.total_mass, s.gravity
    );
    println!("bodies:");
    for b in &s.bodies {
        println!("  {:<24} {:>9.4} kg", b.name, b.mass);
    }
    println!("joints:");
    for j in &s.joints {
        println!(
            "  {:<24} {:<12} {} -> {}",
            j.name, j.kind, j.parent, j.child
        );
        for c in &j.coordinates {
            let coupled = c
                .coupled_to
                .as_ref()
                .map(|n| format!(", coupled to {n}"))
                .unwrap_or_default();
            println!(
                "      {:<28} range [{:.4}, {:.4}] default {:.4} ({:?}{}{}{})",
                c.name,
                c.range[0],
                c.range[1],
                c.default,
                c.motion,
                if c.locked { ", locked" } else { "" },
                if c.clamped { ", clamped" } else { "" },
                coupled
            );
        }
    }
    println!("actuators:");
    for a in &s.actuators {
        println!(
            "  {:<24} on {:<24} optimal force {} control [{}, {}]",
            a.name, a.coordinate, a.optimal_force, a.control_range[0], a.control_range[1]
        );
    }
    println!("forces:");
    for f in &s.forces {
        println!(
            "  {:<24} {:<32} {} {}",
            f.name,
            f.kind,
            f.acts_on,
            if f.applied { "" } else { "(not applied)" }
        );
        if let Some(e) = &f.expression {
            println!("      generalized force = {e}");
        }
    }
    println!("contact pairs (friction {:?}):", s.friction);
    for c in &s.contacts {
        println!(
            "  {:<24} sphere {:<8} on {:<16} r = {} m against {}",
            c.name, c.sphere, c.body, c.radius, c.half_space
        );
    }
    if !s.markers.is_empty() {
        println!("markers ({}):", s.markers.len());
        for m in &s.markers {
            println!(
                "  {:<24} on {:<16} at [{:.5}, {:.5}, {:.5}] m{}",
                m.name,
                m.body,
                m.location[0],
                m.location[1],
                m.location[2],
                if m.fixed { ", fixed" } else { "" }
            );
        }
    }
    if !s.unsupported.is_empty() {
        println!("skipped (unsupported):");
        for u in &s.unsupported {
            println!("  {u:?}");
        }
    }
    for n in &s.notes {
        println!("note: {n}");
    }
}

//! The De Groote-Fregly 2016 properties of a muscle element: read from a
//! `DeGrooteFregly2016Muscle`, or converted from a `Millard2012EquilibriumMuscle` or
//! `Thelen2003Muscle` as Moco's `replaceMuscles` does. Unusable values are errors that
//! name the file, line, element, property, value and what is accepted.

use super::xml::{child, text_of, Ctx};
use crate::error::Result;
use crate::muscle::{
    carried, DeGrooteFregly, MuscleKind, PropertyProblem, Source, TendonDynamicsMode,
    CARRIED_FLAGS, FLAGS, NUMBERS,
};
use roxmltree::Node;

/// The DGF properties of muscle element `n` of model `kind`.
pub(crate) fn read(ctx: &Ctx, n: Node, kind: MuscleKind) -> Result<DeGrooteFregly> {
    let mut m = DeGrooteFregly::default();
    let sources = carried(kind);
    if kind == MuscleKind::DeGrooteFregly2016 {
        for name in NUMBERS {
            if let Some(slot) = m.number_mut(name) {
                *slot = if name.ends_with("_control") {
                    ctx.f64_inf_or(n, name, *slot)?
                } else {
                    ctx.f64_or(n, name, *slot)?
                };
            }
        }
        for name in FLAGS {
            if let Some(slot) = m.flag_mut(name) {
                *slot = ctx.bool_or(n, name, *slot)?;
            }
        }
        m.tendon_compliance_dynamics_mode = match text_of(n, "tendon_compliance_dynamics_mode") {
            None | Some("explicit") => TendonDynamicsMode::Explicit,
            Some("implicit") => TendonDynamicsMode::Implicit,
            Some(other) => {
                return Err(ctx.invalid(
                    n,
                    "tendon_compliance_dynamics_mode",
                    other,
                    "accepted: 'explicit' or 'implicit'",
                ))
            }
        };
        let optimal_force = ctx.f64_or(n, "optimal_force", 1.0)?;
        if optimal_force != 1.0 {
            return Err(ctx.invalid(
                n,
                "optimal_force",
                &optimal_force.to_string(),
                "ignored by DeGrooteFregly2016Muscle (use max_isometric_force): accepted 1 or absent",
            ));
        }
    } else {
        for (name, source) in &sources {
            let v = match *source {
                Source::Property(tag, default) if tag.ends_with("_control") => {
                    ctx.f64_inf_or(n, tag, default)?
                }
                Source::Property(tag, default) => ctx.f64_or(n, tag, default)?,
                Source::Curve(curve, tag, default) => match child(n, curve) {
                    Some(c) => ctx.f64_or(c, tag, default)?,
                    None => default,
                },
                Source::Fixed(v) => v,
            };
            if let Some(slot) = m.number_mut(name) {
                *slot = v;
            }
        }
        for name in CARRIED_FLAGS {
            if let Some(slot) = m.flag_mut(name) {
                *slot = ctx.bool_or(n, name, *slot)?;
            }
        }
    }
    match m.validate() {
        Ok(()) => Ok(m),
        Err(p) => Err(problem(ctx, n, kind, &sources, &p)),
    }
}

/// The error for a rejected value, pointing at the property it was read from.
fn problem(
    ctx: &Ctx,
    n: Node,
    kind: MuscleKind,
    sources: &[(&str, Source)],
    p: &PropertyProblem,
) -> crate::ModelError {
    let accepted = format!("accepted {}", p.accepted);
    if kind == MuscleKind::DeGrooteFregly2016 {
        return ctx.invalid(n, p.property, &p.value, &accepted);
    }
    let why = format!(
        "becomes DeGrooteFregly2016Muscle <{}>, {accepted}",
        p.property
    );
    match sources.iter().find(|(name, _)| *name == p.property) {
        Some((_, Source::Property(tag, _))) => ctx.invalid(n, tag, &p.value, &why),
        Some((_, Source::Curve(curve, tag, _))) => match child(n, curve) {
            Some(c) => ctx.invalid(c, tag, &p.value, &why),
            None => ctx.invalid(n, curve, &p.value, &why),
        },
        _ => ctx.invalid(n, p.property, &p.value, &why),
    }
}

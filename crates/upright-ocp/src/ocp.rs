//! A validated problem: a spec together with its functions.

use crate::error::OcpError;
use crate::functions::OcpFunctions;
use crate::problem::OcpSpec;
use std::collections::HashSet;

/// A problem whose description has been checked; the input to a transcription.
#[derive(Debug, Clone)]
pub struct Ocp<F> {
    spec: OcpSpec,
    functions: F,
}

impl<F: OcpFunctions> Ocp<F> {
    /// Checks `spec` (names unique, bounds ordered and NaN-free, weights finite, at least one
    /// state) and binds it to `functions`.
    pub fn new(spec: OcpSpec, functions: F) -> Result<Self, OcpError> {
        validate(&spec)?;
        Ok(Self { spec, functions })
    }

    /// The description.
    pub fn spec(&self) -> &OcpSpec {
        &self.spec
    }

    /// The functions.
    pub fn functions(&self) -> &F {
        &self.functions
    }

    /// Changes the weights of the integral and endpoint cost terms (in spec order), as a
    /// bilevel loop does between solves.
    pub fn set_weights(&mut self, integral: &[f64], endpoint: &[f64]) -> Result<(), OcpError> {
        check_len(
            "integral cost weights",
            integral.len(),
            self.spec.integral_costs.len(),
        )?;
        check_len(
            "endpoint cost weights",
            endpoint.len(),
            self.spec.endpoint_costs.len(),
        )?;
        for (c, &w) in self.spec.integral_costs.iter_mut().zip(integral) {
            check_weight(&c.name, w)?;
            c.weight = w;
        }
        for (c, &w) in self.spec.endpoint_costs.iter_mut().zip(endpoint) {
            check_weight(&c.name, w)?;
            c.weight = w;
        }
        Ok(())
    }
}

fn check_len(what: &str, got: usize, expected: usize) -> Result<(), OcpError> {
    if got != expected {
        return Err(OcpError::SizeMismatch {
            what: what.to_string(),
            got,
            expected,
        });
    }
    Ok(())
}

fn check_weight(name: &str, w: f64) -> Result<(), OcpError> {
    if !w.is_finite() {
        return Err(OcpError::InvalidWeight {
            name: name.to_string(),
            weight: w,
        });
    }
    Ok(())
}

fn check_bounds(what: &'static str, name: &str, b: &crate::Bounds) -> Result<(), OcpError> {
    if !b.is_valid() {
        return Err(OcpError::InvalidBounds {
            what,
            name: name.to_string(),
            lower: b.lower,
            upper: b.upper,
        });
    }
    Ok(())
}

fn check_unique<'a>(
    what: &'static str,
    names: impl Iterator<Item = &'a str>,
) -> Result<(), OcpError> {
    let mut seen = HashSet::new();
    for n in names {
        if !seen.insert(n) {
            return Err(OcpError::DuplicateName {
                what,
                name: n.to_string(),
            });
        }
    }
    Ok(())
}

fn validate(spec: &OcpSpec) -> Result<(), OcpError> {
    if spec.states.is_empty() {
        return Err(OcpError::NoStates);
    }
    check_unique("state", spec.states.iter().map(|s| s.name.as_str()))?;
    check_unique("control", spec.controls.iter().map(|s| s.name.as_str()))?;
    check_unique("parameter", spec.parameters.iter().map(|s| s.name.as_str()))?;
    check_unique(
        "path constraint",
        spec.path_constraints.iter().map(|s| s.name.as_str()),
    )?;
    check_unique(
        "endpoint constraint",
        spec.endpoint_constraints.iter().map(|s| s.name.as_str()),
    )?;
    check_unique(
        "cost term",
        spec.integral_costs
            .iter()
            .chain(&spec.endpoint_costs)
            .map(|s| s.name.as_str()),
    )?;
    for s in &spec.states {
        check_bounds("state", &s.name, &s.bounds)?;
        check_bounds("initial bound of state", &s.name, &s.initial)?;
        check_bounds("final bound of state", &s.name, &s.r#final)?;
        check_bounds(
            "initial bound of state (within its path bounds)",
            &s.name,
            &s.initial.intersect(&s.bounds),
        )?;
        check_bounds(
            "final bound of state (within its path bounds)",
            &s.name,
            &s.r#final.intersect(&s.bounds),
        )?;
    }
    for c in &spec.controls {
        check_bounds("control", &c.name, &c.bounds)?;
        check_bounds("initial bound of control", &c.name, &c.initial)?;
        check_bounds("final bound of control", &c.name, &c.r#final)?;
        check_bounds(
            "initial bound of control (within its path bounds)",
            &c.name,
            &c.initial.intersect(&c.bounds),
        )?;
        check_bounds(
            "final bound of control (within its path bounds)",
            &c.name,
            &c.r#final.intersect(&c.bounds),
        )?;
    }
    for p in &spec.parameters {
        check_bounds("parameter", &p.name, &p.bounds)?;
    }
    for c in spec
        .path_constraints
        .iter()
        .chain(&spec.endpoint_constraints)
    {
        check_bounds("constraint", &c.name, &c.bounds)?;
    }
    check_bounds("time", "initial time", &spec.initial_time)?;
    check_bounds("time", "final time", &spec.final_time)?;
    if !spec.initial_time.lower.is_finite() || !spec.initial_time.upper.is_finite() {
        return Err(OcpError::InvalidBounds {
            what: "time (must be finite)",
            name: "initial time".into(),
            lower: spec.initial_time.lower,
            upper: spec.initial_time.upper,
        });
    }
    if !spec.final_time.lower.is_finite() || !spec.final_time.upper.is_finite() {
        return Err(OcpError::InvalidBounds {
            what: "time (must be finite)",
            name: "final time".into(),
            lower: spec.final_time.lower,
            upper: spec.final_time.upper,
        });
    }
    if spec.final_time.upper <= spec.initial_time.lower {
        return Err(OcpError::InvalidBounds {
            what: "time (the final time must be able to exceed the initial time)",
            name: "final time".into(),
            lower: spec.final_time.lower,
            upper: spec.final_time.upper,
        });
    }
    for c in spec.integral_costs.iter().chain(&spec.endpoint_costs) {
        check_weight(&c.name, c.weight)?;
    }
    Ok(())
}

//! NLP backends behind one function: [`solve_nlp`].

#[cfg(feature = "ipopt")]
mod ipopt;
mod ripopt_backend;
mod ripopt_kkt;

use crate::error::OcpError;
use crate::nlp::{Iteration, Nlp, NlpOutcome, NlpStart};
use crate::settings::{Backend, HessianMode, SolverSettings};

/// A per-iteration callback; returning `false` stops the solve.
pub type Progress<'a> = &'a mut dyn FnMut(&Iteration) -> bool;

/// Solves `nlp` from `start` with the backend the settings name.
pub fn solve_nlp(
    nlp: &dyn Nlp,
    start: &NlpStart,
    settings: &SolverSettings,
    progress: Option<Progress<'_>>,
) -> Result<NlpOutcome, OcpError> {
    settings.validate()?;
    if start.x.len() != nlp.num_variables() {
        return Err(OcpError::SizeMismatch {
            what: "initial point".into(),
            got: start.x.len(),
            expected: nlp.num_variables(),
        });
    }
    // Every solve stops at its next iteration once a stop is requested (crate::stop).
    let mut user = progress;
    let mut checked = |it: &Iteration| -> bool {
        let go = match user.as_mut() {
            Some(p) => p(it),
            None => true,
        };
        go && !crate::stop::stop_requested()
    };
    let progress: Option<Progress<'_>> = Some(&mut checked);
    if settings.kkt_dump.is_some() && settings.hessian == HessianMode::LimitedMemory {
        return Err(OcpError::InvalidSetting {
            name: "kkt_dump",
            value: "set, with a limited-memory Hessian".into(),
            accepted: "the exact Hessian (the dump assembles the exact one, which L-BFGS does not factorise)",
        });
    }
    if settings.backend == Backend::Ipopt && settings.kkt_dump.is_some() {
        return Err(OcpError::InvalidSetting {
            name: "kkt_dump",
            value: "set, with backend ipopt".into(),
            accepted: "the ripopt backend (IPOPT 3.11 shows no iterate to its callback)",
        });
    }
    match settings.backend {
        Backend::Ripopt => Ok(ripopt_backend::solve(nlp, start, settings, progress)),
        #[cfg(feature = "ipopt")]
        Backend::Ipopt => ipopt::solve(nlp, start, settings, progress),
        #[cfg(not(feature = "ipopt"))]
        Backend::Ipopt => Err(OcpError::BackendUnavailable("ipopt")),
    }
}

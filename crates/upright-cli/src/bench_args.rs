//! The arguments of `upright bench`, shared by its suites.

use crate::choice::choice;
use clap::{Args, ValueEnum};
use upright_ocp::Backend;

/// What to measure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Suite {
    /// The optimal-control core: eq. 5.4 at N = 50..1600 and the cart-pole at N = 100, 400.
    Ocp,
    /// The nominal amputee sit-to-stand (50 intervals) from its first guess, and the
    /// four-member stiffness sweep.
    Sts,
    /// The muscle-driven squat-to-stand (Moco's example problem) at 25 and 50 intervals.
    Squat,
    /// Factorise the KKT matrices in `--dir` (written by `upright predict --kkt-dump`)
    /// with each candidate linear solver and ordering.
    Kkt,
}

/// Arguments of `upright bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// The suite.
    #[arg(value_enum, default_value_t = Suite::Ocp)]
    pub suite: Suite,
    /// Solves per case; the median is reported.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..))]
    pub repeats: u32,
    /// NLP solver.
    #[arg(long, value_parser = choice(&Backend::ALL, Backend::name), default_value = "ripopt")]
    pub solver: Backend,
    /// Evaluate grid points on one thread.
    #[arg(long)]
    pub serial: bool,
    /// `sts`: mesh intervals (default: the studies' own, 50); `squat`: one mesh instead of
    /// 25 and 50.
    #[arg(long)]
    pub intervals: Option<usize>,
    /// `sts`: skip the sweep; `squat`: skip the compliant variant.
    #[arg(long)]
    pub no_sweep: bool,
    /// `kkt`: the folder of KKT matrices.
    #[arg(long)]
    pub dir: Option<std::path::PathBuf>,
}

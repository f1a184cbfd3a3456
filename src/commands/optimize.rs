//! `polyroll optimize` (being written).

use clap::Args;

/// Arguments of `polyroll optimize`.
#[derive(Debug, Args)]
pub struct OptimizeArgs {}

/// Runs the command.
pub fn run(_args: &OptimizeArgs) -> anyhow::Result<std::process::ExitCode> {
    anyhow::bail!("optimize is not implemented yet")
}

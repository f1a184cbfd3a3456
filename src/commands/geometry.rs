//! `polyroll geometry` (being written).

use clap::Args;

/// Arguments of `polyroll geometry`.
#[derive(Debug, Args)]
pub struct GeometryArgs {}

/// Runs the command.
pub fn run(_args: &GeometryArgs) -> anyhow::Result<std::process::ExitCode> {
    anyhow::bail!("geometry is not implemented yet")
}

//! `polyroll analyze` (being written).

use clap::Args;

/// Arguments of `polyroll analyze`.
#[derive(Debug, Args)]
pub struct AnalyzeArgs {}

/// Runs the command.
pub fn run(_args: &AnalyzeArgs) -> anyhow::Result<std::process::ExitCode> {
    anyhow::bail!("analyze is not implemented yet")
}

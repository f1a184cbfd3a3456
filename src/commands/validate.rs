//! `polyroll validate` (being written).

use clap::Args;

/// Arguments of `polyroll validate`.
#[derive(Debug, Args)]
pub struct ValidateArgs {}

/// Runs the command.
pub fn run(_args: &ValidateArgs) -> anyhow::Result<std::process::ExitCode> {
    anyhow::bail!("validate is not implemented yet")
}

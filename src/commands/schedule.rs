//! `polyroll schedule` (being written).

use clap::Args;

/// Arguments of `polyroll schedule`.
#[derive(Debug, Args)]
pub struct ScheduleArgs {}

/// Runs the command.
pub fn run(_args: &ScheduleArgs) -> anyhow::Result<std::process::ExitCode> {
    anyhow::bail!("schedule is not implemented yet")
}

//! `polyroll presets`: the built-in presets.

use clap::Args;
use std::process::ExitCode;

/// Arguments of `polyroll presets`.
#[derive(Debug, Args)]
pub struct PresetsArgs {
    /// Print this preset's TOML instead of the list.
    #[arg(long, value_name = "NAME")]
    pub show: Option<String>,
}

/// Runs the command.
pub fn run(args: &PresetsArgs) -> anyhow::Result<ExitCode> {
    match &args.show {
        Some(name) => print!("{}", polyroll_model::presets::preset_text(name)?),
        None => {
            for (name, about, _) in polyroll_model::presets::PRESETS {
                println!("{name:26} {about}");
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}

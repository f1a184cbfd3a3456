//! Where a command's configuration comes from: `--config FILE` or `--preset NAME`, then
//! `--set key.path=value` overrides.

use clap::Args;
use polyroll_model::Config;

/// The configuration options shared by every command that simulates or analyses a design.
#[derive(Debug, Args, Clone)]
pub struct ConfigSource {
    /// A TOML configuration file (see the README's configuration reference).
    #[arg(long, value_name = "FILE", conflicts_with = "preset")]
    pub config: Option<std::path::PathBuf>,
    /// A built-in preset (`polyroll presets` lists them).
    #[arg(long, value_name = "NAME")]
    pub preset: Option<String>,
    /// Override a field, e.g. `--set ground.friction=0.5 --set sim.dt=0.001` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub overrides: Vec<String>,
}

impl ConfigSource {
    /// Whether any of --config, --preset or --set was given.
    pub fn is_given(&self) -> bool {
        self.config.is_some() || self.preset.is_some() || !self.overrides.is_empty()
    }

    /// Loads and validates the configuration.
    pub fn load(&self) -> anyhow::Result<Config> {
        polyroll_model::source::load(
            self.preset.as_deref(),
            self.config.as_deref(),
            &self.overrides,
        )
        .map_err(anyhow::Error::msg)
    }
}

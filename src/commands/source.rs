//! Where a command's configuration comes from: `--config FILE` or `--preset NAME`, then
//! `--set key.path=value` overrides.

use anyhow::Context;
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
    /// Loads and validates the configuration.
    pub fn load(&self) -> anyhow::Result<Config> {
        match (&self.config, &self.preset) {
            (Some(path), _) => {
                let text = std::fs::read_to_string(path)
                    .with_context(|| format!("reading {}", path.display()))?;
                polyroll_model::config::from_toml_str(&text, &self.overrides).map_err(|e| {
                    // A range error of a field the file sets (not a --set) says its line.
                    let line = match &e {
                        polyroll_model::ModelError::OutOfRange { field, .. }
                            if !self.overrides.iter().any(|o| o.starts_with(field.as_str())) =>
                        {
                            line_of(&text, field)
                        }
                        _ => None,
                    };
                    match line {
                        Some(n) => anyhow::anyhow!("{}, line {n}: {e}", path.display()),
                        None => anyhow::anyhow!("{}: {e}", path.display()),
                    }
                })
            }
            (None, Some(name)) => Ok(polyroll_model::presets::preset(name, &self.overrides)?),
            (None, None) => anyhow::bail!("give --config FILE or --preset NAME"),
        }
    }
}

/// The line (1-based) of `text` where the dotted `field` (`drive.omega`, `frame.inertia[2]`) is
/// set: its key under its `[section]` header. None if it is not written there (a default, an
/// inline table).
fn line_of(text: &str, field: &str) -> Option<usize> {
    let field = field.split('[').next()?;
    let (section, key) = field.rsplit_once('.').unwrap_or(("", field));
    let mut current = String::new();
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        if let Some(header) = t.strip_prefix('[').and_then(|h| h.strip_suffix(']')) {
            current = header.trim().to_string();
        } else if current == section
            && let Some(rest) = t.strip_prefix(key)
            && rest.trim_start().starts_with('=')
        {
            return Some(i + 1);
        }
    }
    None
}

//! Where a design comes from: a TOML file or a built-in preset, then `key=value` overrides. The
//! one loader of the CLI's `--config` / `--preset` / `--set` and of Python's distributed run, so
//! both say the same of a bad file: a range error of a field the file sets gives its line.

use crate::config::{Config, from_toml_str};
use crate::error::ModelError;
use std::path::Path;

/// The validated configuration of `config` (a TOML file) or else `preset`, with `overrides`.
/// The error is one line: the file (and the line of a field it sets), or the preset's error.
pub fn load(
    preset: Option<&str>,
    config: Option<&Path>,
    overrides: &[String],
) -> Result<Config, String> {
    match (config, preset) {
        (Some(path), _) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| format!("reading {}: {e}", path.display()))?;
            from_toml_str(&text, overrides).map_err(|e| {
                let line = match &e {
                    ModelError::OutOfRange { field, .. }
                        if !overrides.iter().any(|o| o.starts_with(field.as_str())) =>
                    {
                        line_of(&text, field)
                    }
                    _ => None,
                };
                match line {
                    Some(n) => format!("{}, line {n}: {e}", path.display()),
                    None => format!("{}: {e}", path.display()),
                }
            })
        }
        (None, Some(name)) => crate::presets::preset(name, overrides).map_err(|e| e.to_string()),
        (None, None) => Err("give --config FILE or --preset NAME".into()),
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

//! Output paths are checked before any work, so that a run never fails at its end on an
//! unwritable path, and a failed command leaves nothing behind.
//!
//! A file: its folder must exist and accept a new file (tried with a probe that is removed at
//! once), or the file must exist and open for writing (without truncating it). A folder: an
//! existing one must accept a new file; a missing one must have a parent that does (the folder
//! itself is created only when the results are written).

use anyhow::{Context, bail};
use std::path::Path;

fn probe(dir: &Path, flag: &str, shown: &Path) -> anyhow::Result<()> {
    let name = format!(".polyroll-write-probe-{}", std::process::id());
    let path = dir.join(name);
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&path)
        .with_context(|| format!("{flag} {}: cannot write there", shown.display()))?;
    let _ = std::fs::remove_file(&path);
    Ok(())
}

fn parent(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Checks that `path` can be written as a file (see the module docs).
pub fn check_file(flag: &str, path: &Path) -> anyhow::Result<()> {
    if path.is_dir() {
        bail!("{flag} {}: is a folder, expected a file", path.display());
    }
    if path.exists() {
        std::fs::OpenOptions::new()
            .append(true)
            .open(path)
            .with_context(|| format!("{flag} {}: cannot write it", path.display()))?;
        return Ok(());
    }
    let dir = parent(path);
    if !dir.is_dir() {
        bail!(
            "{flag} {}: its folder {} does not exist",
            path.display(),
            dir.display()
        );
    }
    probe(dir, flag, path)
}

/// Checks that `path` can be used as an output folder (see the module docs).
pub fn check_dir(flag: &str, path: &Path) -> anyhow::Result<()> {
    if path.exists() {
        if !path.is_dir() {
            bail!("{flag} {}: exists and is not a folder", path.display());
        }
        return probe(path, flag, path);
    }
    let dir = parent(path);
    if !dir.is_dir() {
        bail!(
            "{flag} {}: its parent folder {} does not exist",
            path.display(),
            dir.display()
        );
    }
    probe(dir, flag, path)
}

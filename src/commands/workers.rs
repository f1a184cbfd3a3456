//! The worker threads of the commands that run many rollouts (`optimize`, `sweep`): one rayon
//! pool of `--threads` threads (default: all cores), checked against its stated range.

use anyhow::{Context, bail};

/// Most worker threads `--threads` accepts: far above the cores of any one machine, and below
/// the count at which the threads' own start-up outweighs a short run.
pub const MAX_THREADS: usize = 1024;

/// A pool of `threads` workers (all cores when `None`); an error naming `--threads`, its value
/// and the allowed range for 0 or more than [`MAX_THREADS`].
pub fn pool(threads: Option<usize>) -> anyhow::Result<rayon::ThreadPool> {
    check(threads)?;
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(t) = threads {
        pool = pool.num_threads(t);
    }
    pool.build().context("starting the worker threads")
}

/// Checks `--threads` before any work (see [`pool`]).
pub fn check(threads: Option<usize>) -> anyhow::Result<()> {
    match threads {
        Some(t) if !(1..=MAX_THREADS).contains(&t) => {
            bail!("--threads = {t} is out of range: allowed [1, {MAX_THREADS}]")
        }
        _ => Ok(()),
    }
}

//! Checkpoints: the complete state of a run as JSON, to resume a killed run to the same result.
//!
//! A checkpoint holds the method and its parameters, the settings (seed, budget), the method's
//! state (GA population and archive, CMA-ES mean, covariance, eigen-decomposition, step size and
//! paths, Nelder-Mead simplex and restart count, the hybrid's phase), the counters, the best
//! individual, the history and, if recorded, every individual. No random-generator state is needed:
//! every stream is keyed by (seed, generation, index, purpose) and re-created on demand. Floats are
//! written by serde_json's shortest round-trip form and parsed with its `float_roundtrip`
//! feature, so they come back bit for bit.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::budget::StopReason;
use crate::error::{OptimizeError, Result};
use crate::guard::FailureStats;
use crate::methods::{Method, MethodState};
use crate::record::{GenerationRecord, Individual};
use crate::settings::RunSettings;

/// The checkpoint format written by this version.
pub const CHECKPOINT_FORMAT: u32 = 1;

/// The complete state of a run. Build with [`crate::Optimizer::checkpoint`] (or
/// [`crate::Progress::checkpoint`]); continue with [`crate::resume`] or
/// [`crate::Optimizer::from_checkpoint`], which validate it. Fields are public for inspection and
/// for deliberate edits such as raising `settings.budget` before resuming.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// Format version, [`CHECKPOINT_FORMAT`].
    pub format: u32,
    /// Method and parameters.
    pub method: Method,
    /// Seed, budget, penalty, recording.
    pub settings: RunSettings,
    /// Number of genes.
    pub dimension: usize,
    /// Generations run.
    pub generation: u64,
    /// Evaluations used.
    pub evaluations: u64,
    /// Failure counts.
    pub failures: FailureStats,
    /// Best individual so far (None before the first generation).
    pub best: Option<Individual>,
    /// One record per generation.
    pub history: Vec<GenerationRecord>,
    /// Every individual, when recorded.
    pub individuals: Option<Vec<Individual>>,
    /// The method's state.
    pub state: MethodState,
    /// Why the run ended, if it has.
    pub stop: Option<StopReason>,
    /// Wall-clock seconds so far.
    pub wall_s: f64,
}

impl Checkpoint {
    /// Compact JSON.
    pub fn to_json(&self) -> Result<String> {
        serde_json::to_string(self).map_err(|e| OptimizeError::Checkpoint(e.to_string()))
    }

    /// Parses JSON written by [`Checkpoint::to_json`] (validation happens on resume).
    pub fn from_json(json: &str) -> Result<Self> {
        serde_json::from_str(json).map_err(|e| OptimizeError::Checkpoint(e.to_string()))
    }

    /// Writes the JSON to `path` atomically: to `path.tmp`, then renamed over `path`, so a run
    /// killed while writing leaves the previous checkpoint intact.
    pub fn save(&self, path: &Path) -> Result<()> {
        let io = |e: std::io::Error| OptimizeError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        };
        let mut tmp = path.as_os_str().to_owned();
        tmp.push(".tmp");
        std::fs::write(&tmp, self.to_json()?).map_err(io)?;
        std::fs::rename(&tmp, path).map_err(io)
    }

    /// Reads a checkpoint written by [`Checkpoint::save`].
    pub fn load(path: &Path) -> Result<Self> {
        let json = std::fs::read_to_string(path).map_err(|e| OptimizeError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_json(&json)
    }
}

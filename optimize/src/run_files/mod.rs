//! A run with its folder, the same from `polyroll optimize --out DIR` and from Python's
//! distributed run (`python -m polyroll.distributed`): `run.json` (the settings, for
//! `--resume`), `individuals.csv`, `checkpoint.json`, and at the end `history.csv`,
//! `best.toml` and `history.svg`. A folder written by one resumes in the other.
//!
//! (request, folder, resume?) => [`OpenRun::open`] => (objective, optimizer, writer)
//!   => each generation: [`RunDir::after_generation`] => [`RunDir::finish`]

mod history_svg;
mod problem;
mod request;
mod writer;

pub use history_svg::history_svg;
pub use problem::Problem;
pub use request::{
    DEFAULT_GENERATIONS, DEFAULT_METHOD, DEFAULT_OBJECTIVE, DEFAULT_SEED, GRID4_DEFAULT_ROUNDS,
    POPULATION_RANGE, RunKey, RunRequest, design_hash,
};
pub use writer::{CHECKPOINT_EVERY_S, Finished, RunDir};

use std::path::Path;

use crate::checkpoint::Checkpoint;
use crate::error::{OptimizeError, Result};
use crate::run::Optimizer;
use crate::settings::RunSettings;
use polyroll_model::Config;

/// A run ready to step: its settings (recorded ones when resumed), objective, optimizer and
/// folder.
pub struct OpenRun {
    /// The settings, every default filled in for a new run, those of run.json when resumed.
    pub request: RunRequest,
    /// The objective.
    pub problem: Problem,
    /// The optimizer, new or from checkpoint.json.
    pub optimizer: Optimizer,
    /// The folder's writer.
    pub dir: RunDir,
}

impl OpenRun {
    /// Opens the run `given` asks for in `out`: a new run (the folder created, run.json
    /// written once everything is checked), or with `resume` the run recorded there, whose
    /// settings come from run.json (any given again must be the same) and whose design must
    /// hash as it did. `load` loads the design a request names (its preset or file and
    /// overrides); its error message is passed on as it is.
    pub fn open(
        given: &RunRequest,
        out: &Path,
        resume: bool,
        load: impl Fn(&RunRequest) -> std::result::Result<Config, String>,
    ) -> Result<OpenRun> {
        let key_path = out.join("run.json");
        if !resume {
            check_out(out)?;
        }
        let recorded = resume.then(|| RunKey::load(&key_path)).transpose()?;
        let request = match &recorded {
            Some(key) => given.resumed(key, &key_path)?,
            None => given.clone(),
        };
        let design = request
            .needs_design()
            .then(|| load(&request))
            .transpose()
            .map_err(OptimizeError::Run)?;
        let key = request.key(design.as_ref().map(|c| design_hash(&c.to_toml())));
        if let Some(recorded) = &recorded
            && recorded.design != key.design
        {
            return Err(OptimizeError::Run(format!(
                "--resume: the design differs from the run's (its configuration changed since \
                 the run started: hash {} vs {} in {})",
                key.design.clone().unwrap_or_default(),
                recorded.design.clone().unwrap_or_default(),
                key_path.display()
            )));
        }
        let problem = Problem::build(&request, design)?;
        let objective = problem.objective();
        request.check(objective.dimension())?;
        let optimizer = if resume {
            let path = out.join("checkpoint.json");
            let checkpoint = Checkpoint::load(&path).map_err(|e| {
                OptimizeError::Run(format!("--resume: reading {}: {e}", path.display()))
            })?;
            Optimizer::from_checkpoint(checkpoint)?
        } else {
            let settings = RunSettings::new(request.seed(), request.budget());
            Optimizer::new(objective, request.method()?, settings)?
        };
        // Everything is checked: only now is anything written.
        if !resume {
            std::fs::create_dir_all(out).map_err(|e| OptimizeError::Io {
                path: out.display().to_string(),
                message: e.to_string(),
            })?;
            key.save(&key_path)?;
        }
        let dir = RunDir::open(
            out,
            &problem.names(),
            problem.decoder(),
            resume.then(|| optimizer.generation()),
        )?;
        Ok(OpenRun {
            request,
            problem,
            optimizer,
            dir,
        })
    }
}

/// A new run's folder: a folder or nothing yet, in a parent folder that exists (the CLI's
/// `--out` messages).
fn check_out(out: &Path) -> Result<()> {
    if out.exists() {
        if !out.is_dir() {
            return Err(OptimizeError::Run(format!(
                "--out {}: exists and is not a folder",
                out.display()
            )));
        }
        return Ok(());
    }
    let parent = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !parent.is_dir() {
        return Err(OptimizeError::Run(format!(
            "--out {}: its parent folder {} does not exist",
            out.display(),
            parent.display()
        )));
    }
    Ok(())
}

//! The files of a run's folder as the run goes: individuals.csv row by row, checkpoint.json at
//! most every [`CHECKPOINT_EVERY_S`] of wall time and at the end, then history.csv, best.toml
//! and history.svg. The CLI's in-process run and Python's distributed run write through this.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use super::history_svg::history_svg;
use super::problem::{Decoder, Problem};
use crate::error::{OptimizeError, Result};
use crate::record::{Individual, RunResult};
use crate::run::Optimizer;

/// Wall seconds between checkpoint writes: a killed run loses at most this much.
pub const CHECKPOINT_EVERY_S: f64 = 2.0;

fn io(path: &Path, e: std::io::Error) -> OptimizeError {
    OptimizeError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// A run's folder, open for writing.
pub struct RunDir {
    dir: PathBuf,
    individuals: std::io::BufWriter<std::fs::File>,
    individuals_path: PathBuf,
    /// The genes' values in their units, individuals.csv's columns.
    decode: Decoder,
    last_save: Instant,
}

/// How a finished run ended.
#[derive(Debug, Clone)]
pub struct Finished {
    /// The run's result.
    pub result: RunResult,
    /// Every evaluation failed: no best.toml was written.
    pub all_failed: bool,
}

impl RunDir {
    /// Opens `dir` (which exists) for a run whose decoded genes are `names`, their values in
    /// their units given by `decode` (individuals.csv's columns; the optimizer's genes are in
    /// [0, 1]). individuals.csv is new for a new run; for a run resumed at generation
    /// `resume_at`, the existing file cut to the generations before it (a run killed after its
    /// last checkpoint appended more).
    pub fn open(
        dir: &Path,
        names: &[String],
        decode: Decoder,
        resume_at: Option<u64>,
    ) -> Result<Self> {
        let path = dir.join("individuals.csv");
        let mut text = format!("generation,seed,fitness,{}\n", names.join(","));
        if let Some(generation) = resume_at
            && let Ok(old) = std::fs::read_to_string(&path)
        {
            for line in old.lines().skip(1) {
                let g: Option<u64> = line.split(',').next().and_then(|g| g.parse().ok());
                if g.is_some_and(|g| g < generation) {
                    text.push_str(line);
                    text.push('\n');
                }
            }
        }
        std::fs::write(&path, &text).map_err(|e| io(&path, e))?;
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(&path)
            .map_err(|e| io(&path, e))?;
        Ok(Self {
            dir: dir.to_path_buf(),
            individuals: std::io::BufWriter::new(file),
            individuals_path: path,
            decode,
            last_save: Instant::now(),
        })
    }

    /// After each generation: its individuals appended, and the checkpoint written if
    /// [`CHECKPOINT_EVERY_S`] have passed since the last (after the rows of every checkpointed
    /// generation are on disk).
    pub fn after_generation(&mut self, optimizer: &Optimizer) -> Result<()> {
        self.append(optimizer.last_evaluated())?;
        if self.last_save.elapsed().as_secs_f64() >= CHECKPOINT_EVERY_S {
            self.save_checkpoint(optimizer)?;
        }
        Ok(())
    }

    fn append(&mut self, individuals: &[Individual]) -> Result<()> {
        for i in individuals {
            let values = (self.decode)(&i.genes);
            let genes: Vec<String> = values.iter().map(|g| g.to_string()).collect();
            writeln!(
                self.individuals,
                "{},{},{},{}",
                i.generation,
                i.seed,
                i.fitness,
                genes.join(",")
            )
            .map_err(|e| io(&self.individuals_path, e))?;
        }
        Ok(())
    }

    fn save_checkpoint(&mut self, optimizer: &Optimizer) -> Result<()> {
        self.individuals
            .flush()
            .map_err(|e| io(&self.individuals_path, e))?;
        optimizer
            .checkpoint()
            .save(&self.dir.join("checkpoint.json"))?;
        self.last_save = Instant::now();
        Ok(())
    }

    /// At the end: the checkpoint, history.csv, history.svg and, unless every evaluation
    /// failed, best.toml.
    pub fn finish(&mut self, optimizer: &Optimizer, problem: &Problem) -> Result<Finished> {
        self.save_checkpoint(optimizer)?;
        let result = optimizer
            .result()
            .ok_or_else(|| OptimizeError::Run("no generation ran".into()))?;
        let all_failed = result.evaluations > 0 && result.failures.total >= result.evaluations;
        let mut h = String::from("generation,method,best,mean,stdev,evaluations,failures,wall_s\n");
        for r in &result.history {
            h.push_str(&format!(
                "{},{},{},{},{},{},{},{}\n",
                r.generation,
                r.method.name(),
                r.best,
                r.mean,
                r.stdev,
                r.evaluations,
                r.failures,
                r.wall_s
            ));
        }
        self.write("history.csv", &h)?;
        if !all_failed {
            self.write("best.toml", &problem.best_toml(&result.best_genes)?)?;
        }
        self.write("history.svg", &history_svg(&result.history)?)?;
        Ok(Finished { result, all_failed })
    }

    fn write(&self, name: &str, text: &str) -> Result<()> {
        let path = self.dir.join(name);
        std::fs::write(&path, text).map_err(|e| io(&path, e))
    }
}

impl RunResult {
    /// The run as `polyroll optimize --json` prints it: best fitness, genes and decoded
    /// parameters, evaluations, generations, failures, wall time.
    pub fn summary_json(&self, problem: &Problem) -> serde_json::Value {
        let params: serde_json::Map<String, serde_json::Value> = problem
            .params(&self.best_genes)
            .into_iter()
            .map(|(k, v)| (k, serde_json::json!(v)))
            .collect();
        serde_json::json!({
            "best_fitness": self.best_fitness,
            "best_genes": self.best_genes,
            "best_params": params,
            "evaluations": self.evaluations,
            "generations": self.generations,
            "failures": self.failures.total,
            "wall_time_s": self.wall_s,
        })
    }
}

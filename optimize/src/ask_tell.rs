//! Ask/tell: a run whose evaluations the caller does (in Python, on a cluster), with the very
//! sequence of the run's own methods, so the history is the one [`Optimizer::run`] gives for
//! the same seed and the same fitness values.
//!
//! The run goes on in a thread of its own, against an objective that is [`Objective::batched`]:
//! each batch a method asks for goes to the caller through [`AskTell::ask`] and waits there for
//! [`AskTell::tell`]. No method is rewritten as a state machine, and every method, grid4's
//! streamed rounds included, is asked exactly what it evaluates.
//!
//! (optimizer) => ask -> (genes, seed)... ; tell(fitness...) ; ... ; finish -> (result, optimizer)

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use crate::error::{OptimizeError, Result};
use crate::objective::Objective;
use crate::record::RunResult;
use crate::run::{Optimizer, Progress};
use std::ops::ControlFlow;

/// One batch to evaluate: each individual's genes (in [0, 1]^d) and its rng seed.
pub type Batch = Vec<(Vec<f64>, u64)>;

/// What the run thread sends.
enum FromRun {
    Ask(Batch),
    Done(Box<(Result<RunResult>, Optimizer)>),
}

/// The objective the run thread sees: every batch goes out and its fitness comes back.
struct Remote {
    dimension: usize,
    asks: Mutex<Sender<FromRun>>,
    tells: Mutex<Receiver<Vec<std::result::Result<f64, String>>>>,
}

impl Objective for Remote {
    fn dimension(&self) -> usize {
        self.dimension
    }

    fn evaluate(&self, genes: &[f64], rng_seed: u64) -> std::result::Result<f64, String> {
        self.evaluate_batch(&[(genes.to_vec(), rng_seed)])
            .pop()
            .unwrap_or_else(|| Err("no answer".into()))
    }

    fn batched(&self) -> bool {
        true
    }

    fn evaluate_batch(&self, batch: &[(Vec<f64>, u64)]) -> Vec<std::result::Result<f64, String>> {
        let gone = || vec![Err("the caller stopped telling".to_string()); batch.len()];
        let sent = self
            .asks
            .lock()
            .map(|s| s.send(FromRun::Ask(batch.to_vec())).is_ok())
            .unwrap_or(false);
        if !sent {
            return gone();
        }
        match self.tells.lock().map(|r| r.recv()) {
            Ok(Ok(scores)) => scores,
            _ => gone(),
        }
    }
}

/// An optimizer run driven by its caller's evaluations.
pub struct AskTell {
    asks: Receiver<FromRun>,
    tells: Option<Sender<Vec<std::result::Result<f64, String>>>>,
    thread: Option<JoinHandle<()>>,
    pending: Option<usize>,
    done: Option<Box<(Result<RunResult>, Optimizer)>>,
    /// Set when the caller gives up (drop, or finish before the end): the run thread's
    /// remaining batches score as failures, and its observer is not called again, so nothing
    /// it writes (a run's folder) records generations that were never evaluated.
    cancelled: Arc<AtomicBool>,
}

impl AskTell {
    /// Starts `optimizer`'s run (new or resumed) on its own thread.
    pub fn start(optimizer: Optimizer) -> Self {
        Self::start_observing(optimizer, |_| ControlFlow::Continue(()))
    }

    /// Starts `optimizer`'s run on its own thread, calling `observer` there after every
    /// generation (as [`Optimizer::run_with`] does: write the run's files, stop it).
    pub fn start_observing(
        mut optimizer: Optimizer,
        mut observer: impl FnMut(&Progress<'_>) -> ControlFlow<()> + Send + 'static,
    ) -> Self {
        let (ask_tx, asks) = channel();
        let (tells, tell_rx) = channel();
        let remote = Remote {
            dimension: optimizer.dimension(),
            asks: Mutex::new(ask_tx.clone()),
            tells: Mutex::new(tell_rx),
        };
        let cancelled = Arc::new(AtomicBool::new(false));
        let stop = Arc::clone(&cancelled);
        let thread = std::thread::spawn(move || {
            let result = optimizer.run_with(&remote, |progress| {
                if stop.load(Ordering::SeqCst) {
                    ControlFlow::Break(())
                } else {
                    observer(progress)
                }
            });
            let _ = ask_tx.send(FromRun::Done(Box::new((result, optimizer))));
        });
        Self {
            asks,
            tells: Some(tells),
            thread: Some(thread),
            pending: None,
            done: None,
            cancelled,
        }
    }

    /// The next batch to evaluate, or None when the run has ended ([`AskTell::finish`]).
    /// An error if the previous batch has not been told.
    pub fn ask(&mut self) -> Result<Option<Batch>> {
        if let Some(n) = self.pending {
            return Err(OptimizeError::InvalidParameter {
                field: "ask".into(),
                value: n.to_string(),
                expected: "tell the previous batch's fitness first".into(),
            });
        }
        if self.done.is_some() {
            return Ok(None);
        }
        match self.asks.recv() {
            Ok(FromRun::Ask(batch)) => {
                self.pending = Some(batch.len());
                Ok(Some(batch))
            }
            Ok(FromRun::Done(done)) => {
                self.done = Some(done);
                Ok(None)
            }
            Err(_) => Ok(None),
        }
    }

    /// The fitness of the asked batch, in its order (`Err(message)` for a failed evaluation,
    /// scored as the run's penalty and counted, as in [`Optimizer::run`]).
    pub fn tell(&mut self, fitness: Vec<std::result::Result<f64, String>>) -> Result<()> {
        let Some(n) = self.pending else {
            return Err(OptimizeError::InvalidParameter {
                field: "tell".into(),
                value: fitness.len().to_string(),
                expected: "no batch was asked".into(),
            });
        };
        if fitness.len() != n {
            return Err(OptimizeError::InvalidParameter {
                field: "tell".into(),
                value: fitness.len().to_string(),
                expected: format!("the batch asked has {n} individuals"),
            });
        }
        self.pending = None;
        if let Some(t) = &self.tells {
            let _ = t.send(fitness);
        }
        Ok(())
    }

    /// Waits for the run to end (ask until None first) and returns its result and the
    /// optimizer (history, checkpoint, best).
    pub fn finish(mut self) -> (Result<RunResult>, Optimizer) {
        if self.done.is_none() {
            self.cancelled.store(true, Ordering::SeqCst);
        }
        // A batch asked and not told fails, or the run thread would wait for it forever.
        if let (Some(n), Some(t)) = (self.pending.take(), &self.tells) {
            let _ = t.send(vec![Err("not evaluated".into()); n]);
        }
        while self.done.is_none() {
            // Whatever is still asked fails: the run ends with those scored as failures.
            match self.asks.recv() {
                Ok(FromRun::Ask(batch)) => {
                    if let Some(t) = &self.tells {
                        let _ = t.send(vec![Err("not evaluated".into()); batch.len()]);
                    }
                }
                Ok(FromRun::Done(done)) => self.done = Some(done),
                Err(_) => break,
            }
        }
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
        let done = self.done.take().expect("the run thread reports its end");
        let (result, optimizer) = *done;
        (result, optimizer)
    }
}

impl Drop for AskTell {
    fn drop(&mut self) {
        // Closing the tell channel fails the run thread's pending and later batches, so it
        // ends instead of waiting forever; cancelled first, so its observer records none of
        // them.
        self.cancelled.store(true, Ordering::SeqCst);
        self.tells.take();
        if let Some(thread) = self.thread.take() {
            while let Ok(msg) = self.asks.recv() {
                if matches!(msg, FromRun::Done(_)) {
                    break;
                }
            }
            let _ = thread.join();
        }
    }
}

//! Maps of where a design rolls: a 1D or 2D grid of rollouts over any numeric configuration
//! field (`drive.omega`, `ground.friction`, `sim.dt`, ...), evaluated in parallel and collected in
//! grid order, so the same grid gives the same table on any number of threads.
//!
//! The fields are set through the configuration's own `--set key=value` path (the caller's
//! loader), so a bad key or a value out of its range is refused with the same one-line message
//! as everywhere else, and every point is checked before the first rollout runs.

use polyroll_model::metrics::Summary;
use polyroll_model::{Config, Robot, rollout};
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The most points a sweep accepts (a 1000 x 1000 map).
pub const MAX_SWEEP_POINTS: usize = 1_000_000;

/// One axis of the grid: `key=lo:hi:n`, n values from lo to hi inclusive.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The configuration field, e.g. `drive.omega`.
    pub key: String,
    /// First value, in the field's unit.
    pub lo: f64,
    /// Last value, in the field's unit.
    pub hi: f64,
    /// Number of values, >= 1 (1: lo only).
    pub n: usize,
}

impl Axis {
    /// The n values: lo + (hi - lo) i / (n - 1), the last exactly hi.
    pub fn values(&self) -> Vec<f64> {
        match self.n {
            1 => vec![self.lo],
            n => (0..n)
                .map(|i| {
                    if i + 1 == n {
                        self.hi
                    } else {
                        self.lo + (self.hi - self.lo) * i as f64 / (n - 1) as f64
                    }
                })
                .collect(),
        }
    }
}

/// Parses `key=lo:hi:n[,key=lo:hi:n]`: one or two axes over distinct keys.
pub fn parse_grid(text: &str) -> Result<Vec<Axis>, String> {
    let axes: Vec<Axis> = text
        .split(',')
        .map(|item| {
            let item = item.trim();
            let (key, range) = item.split_once('=').ok_or_else(|| {
                format!("--grid {item:?}: expected key=lo:hi:n, e.g. drive.omega=8:14:20")
            })?;
            let key = key.trim();
            let parts: Vec<&str> = range.split(':').map(str::trim).collect();
            let [lo, hi, n] = parts[..] else {
                return Err(format!("--grid {key}: {range:?} is not lo:hi:n"));
            };
            let number = |s: &str, what: &str| {
                s.parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| format!("--grid {key}: {what} {s:?} is not a finite number"))
            };
            let (lo, hi) = (number(lo, "lo")?, number(hi, "hi")?);
            let n: usize = n
                .parse()
                .ok()
                .filter(|&n| (1..=1000).contains(&n))
                .ok_or_else(|| {
                    format!("--grid {key}: n = {n} is out of range: allowed 1..=1000")
                })?;
            if lo > hi {
                return Err(format!("--grid {key}: lo = {lo} > hi = {hi}"));
            }
            Ok(Axis {
                key: key.to_string(),
                lo,
                hi,
                n,
            })
        })
        .collect::<Result<_, _>>()?;
    if axes.is_empty() || axes.len() > 2 {
        return Err(format!(
            "--grid: {} axes given; allowed 1 or 2 (key=lo:hi:n[,key=lo:hi:n])",
            axes.len()
        ));
    }
    if axes.len() == 2 && axes[0].key == axes[1].key {
        return Err(format!("--grid: {} is given twice", axes[0].key));
    }
    Ok(axes)
}

/// One point of the grid and its rollout.
#[derive(Debug, Clone)]
pub struct SweepPoint {
    /// The value of each axis, in axis order.
    pub values: Vec<f64>,
    /// The rollout's summary (the `simulate --json` object), or why it failed.
    pub summary: Result<Summary, String>,
}

/// The points of the grid in order (the first axis fastest), each as `(key, value)` pairs.
pub fn grid_points(axes: &[Axis]) -> Vec<Vec<(String, f64)>> {
    let values: Vec<Vec<f64>> = axes.iter().map(Axis::values).collect();
    let total: usize = values.iter().map(Vec::len).product();
    (0..total)
        .map(|mut i| {
            axes.iter()
                .zip(&values)
                .map(|(a, v)| {
                    let x = v[i % v.len()];
                    i /= v.len();
                    (a.key.clone(), x)
                })
                .collect()
        })
        .collect()
}

/// Builds the configuration of every point with `load` (which applies the `(key, value)`
/// overrides and validates), before anything runs: the first bad point is the error. Then runs
/// the rollouts in parallel on the current rayon pool, calling `progress(done)` after each, and
/// returns them in grid order.
pub fn run_sweep(
    axes: &[Axis],
    load: impl Fn(&[(String, f64)]) -> Result<Config, String> + Sync,
    progress: impl Fn(usize) + Sync,
) -> Result<Vec<SweepPoint>, String> {
    let points = grid_points(axes);
    if points.len() > MAX_SWEEP_POINTS {
        return Err(format!(
            "--grid: {} points; allowed at most {MAX_SWEEP_POINTS}",
            points.len()
        ));
    }
    let configs: Vec<Config> = points
        .iter()
        .map(|p| {
            load(p).map_err(|e| {
                let at: Vec<String> = p.iter().map(|(k, v)| format!("{k}={v}")).collect();
                format!("--grid point {}: {e}", at.join(","))
            })
        })
        .collect::<Result<_, _>>()?;
    let done = AtomicUsize::new(0);
    Ok(points
        .par_iter()
        .zip(configs.par_iter())
        .map(|(p, config)| {
            let summary = Robot::build(config)
                .map_err(|e| e.to_string())
                .and_then(|robot| rollout::run(&robot, false).map_err(|e| e.to_string()))
                .map(|r| r.summary);
            progress(done.fetch_add(1, Ordering::Relaxed) + 1);
            SweepPoint {
                values: p.iter().map(|(_, v)| *v).collect(),
                summary,
            }
        })
        .collect())
}

/// The scalar metrics of a summary by name, in the `simulate --json` keys (arrays of fixed
/// length split into `_x`, `_y`, `_z`; booleans as 0 / 1; the face sequence and the refusal
/// map left out), in key order.
pub fn metrics(summary: &Summary) -> Vec<(String, f64)> {
    let value = serde_json::to_value(summary).unwrap_or(serde_json::Value::Null);
    let mut out = Vec::new();
    if let serde_json::Value::Object(map) = value {
        for (k, v) in map {
            match v {
                serde_json::Value::Number(x) => out.push((k, x.as_f64().unwrap_or(f64::NAN))),
                serde_json::Value::Bool(b) => out.push((k, f64::from(u8::from(b)))),
                serde_json::Value::Array(a) if a.len() == 3 && k.ends_with("_m") => {
                    for (axis, x) in ["x", "y", "z"].iter().zip(a) {
                        out.push((format!("{k}_{axis}"), x.as_f64().unwrap_or(f64::NAN)));
                    }
                }
                _ => {}
            }
        }
    }
    out
}

/// The names [`metrics`] gives, for checking `--metric` before anything runs.
pub fn metric_names() -> Vec<String> {
    metrics(&Summary::default())
        .into_iter()
        .map(|(k, _)| k)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_parse_with_their_values_and_bad_grids_name_the_problem() {
        let axes = parse_grid("drive.omega=8:14:4, ground.friction=0.5:0.5:1").unwrap();
        assert_eq!(axes[0].values(), vec![8.0, 10.0, 12.0, 14.0]);
        assert_eq!(axes[1].values(), vec![0.5]);
        for (text, needle) in [
            ("drive.omega", "expected key=lo:hi:n"),
            ("drive.omega=8:14", "is not lo:hi:n"),
            ("drive.omega=8:x:3", "hi \"x\""),
            ("drive.omega=8:inf:3", "finite"),
            ("drive.omega=8:14:0", "allowed 1..=1000"),
            ("drive.omega=8:14:1001", "allowed 1..=1000"),
            ("drive.omega=14:8:3", "lo = 14 > hi = 8"),
            ("a=0:1:2,b=0:1:2,c=0:1:2", "3 axes"),
            ("a=0:1:2,a=0:1:3", "given twice"),
        ] {
            let e = parse_grid(text).unwrap_err();
            assert!(e.contains(needle), "{text}: {e}");
        }
    }

    #[test]
    fn points_run_with_the_first_axis_fastest() {
        let axes = parse_grid("a=0:1:2,b=10:30:3").unwrap();
        let got: Vec<(f64, f64)> = grid_points(&axes)
            .iter()
            .map(|p| (p[0].1, p[1].1))
            .collect();
        assert_eq!(
            got,
            [
                (0.0, 10.0),
                (1.0, 10.0),
                (0.0, 20.0),
                (1.0, 20.0),
                (0.0, 30.0),
                (1.0, 30.0)
            ]
        );
    }

    #[test]
    fn metrics_flatten_the_summary() {
        let s = Summary {
            displacement_m: [1.0, 2.0, 3.0],
            mass_contained: true,
            faces_net: -4,
            ..Summary::default()
        };
        let m = metrics(&s);
        let get = |k: &str| m.iter().find(|(n, _)| n == k).map(|(_, v)| *v);
        assert_eq!(get("displacement_m_y"), Some(2.0));
        assert_eq!(get("mass_contained"), Some(1.0));
        assert_eq!(get("faces_net"), Some(-4.0));
        assert_eq!(get("face_sequence"), None);
        assert_eq!(metric_names().len(), m.len());
    }
}

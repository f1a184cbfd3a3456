//! The time series of an analytical report as CSV text (the caller writes the file).
//!
//! Columns [`SERIES_CSV_HEADER`], in the listings' sign convention for every report, so that
//! faithful and corrected series plot on the same axes:
//!
//! | column | meaning | unit |
//! |---|---|---|
//! | `t` | time | s |
//! | `mef` | forward tipping moment, minus the moment about the front edge (> 0 tips forward) | N m |
//! | `meb` | moment about the back edge (> 0 tips backward) | N m |
//! | `mu_needed` | friction needed, `f_side / -f_up` | - |
//! | `f_side` | magnitude of the horizontal force on the frame | N |
//! | `f_up` | the vertical force on the frame that `mu_needed` divided by (minus the normal force; Eq. 10a applied where the report applies it) | N |
//!
//! Numbers are written in Rust's shortest round-trip form (`inf`, `-inf`, `NaN` for
//! non-finite values, which `str::parse::<f64>` reads back).

use std::fmt::Write;

use super::corrected::CorrectedReport;
use super::faithful::{GeneralReport, ListingSeries, SingleValueReport};

/// The CSV header line (without the newline).
pub const SERIES_CSV_HEADER: &str = "t,mef,meb,mu_needed,f_side,f_up";

/// A report with a time series of the six CSV columns.
pub trait AnalyticSeries {
    /// Number of samples.
    fn sample_count(&self) -> usize;
    /// Sample `i`: `[t, mef, meb, mu_needed, f_side, f_up]` (see the module table).
    fn sample(&self, i: usize) -> [f64; 6];
}

impl AnalyticSeries for ListingSeries {
    fn sample_count(&self) -> usize {
        self.t.len()
    }

    fn sample(&self, i: usize) -> [f64; 6] {
        [
            self.t[i],
            self.mef[i],
            self.meb[i],
            self.mu_needed[i],
            self.f_side[i],
            self.f_up_used()[i],
        ]
    }
}

impl AnalyticSeries for SingleValueReport {
    fn sample_count(&self) -> usize {
        self.series.sample_count()
    }

    fn sample(&self, i: usize) -> [f64; 6] {
        self.series.sample(i)
    }
}

impl AnalyticSeries for GeneralReport {
    fn sample_count(&self) -> usize {
        self.series.sample_count()
    }

    fn sample(&self, i: usize) -> [f64; 6] {
        self.series.sample(i)
    }
}

impl AnalyticSeries for CorrectedReport {
    fn sample_count(&self) -> usize {
        self.series.t.len()
    }

    fn sample(&self, i: usize) -> [f64; 6] {
        let s = &self.series;
        [
            s.t[i],
            -s.moment_front[i],
            s.moment_back[i],
            s.mu_needed[i],
            s.f_side[i],
            s.f_up[i],
        ]
    }
}

/// The series as CSV: the header, then one line per sample.
pub fn series_csv<R: AnalyticSeries + ?Sized>(report: &R) -> String {
    let mut out = String::with_capacity(32 + 120 * report.sample_count());
    out.push_str(SERIES_CSV_HEADER);
    out.push('\n');
    for i in 0..report.sample_count() {
        let row = report.sample(i);
        for (k, v) in row.iter().enumerate() {
            if k > 0 {
                out.push(',');
            }
            // Writing to a String cannot fail.
            let _ = write!(out, "{v:?}");
        }
        out.push('\n');
    }
    out
}

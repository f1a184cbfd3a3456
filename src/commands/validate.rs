//! `polyroll validate`: the engine against the closed forms of physics.md, side by side. The
//! cases, the closed forms and the bisections live in `polyroll_model::validate`; this file
//! parses the arguments, prints the table (or the JSON) and writes the CSV and the figures.

use crate::plots::validation::validation_svg;
use anyhow::Context;
use clap::Args;
use polyroll_model::validate::{self, CaseResult, Level, Options, ToleranceKind, step_label};
use std::process::ExitCode;

/// Arguments of `polyroll validate`.
#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// Time step h, in s (repeatable; `1/60` is accepted). Default: 1 ms and 1/60 s; with
    /// --quick, 1 ms.
    #[arg(long = "dt", value_name = "S", value_parser = parse_step)]
    pub dt: Vec<f64>,
    /// Run only the cases whose names start with NAME: a family (`static_tip`, `tip_onset`,
    /// `incline`, `rolling_polygon`, `energy_barrier`, `suspension_frequency`) or a case
    /// (repeatable; see --list).
    #[arg(long = "case", value_name = "NAME")]
    pub cases: Vec<String>,
    /// The reduced set, with fewer bisection steps (under 30 s in release; the test suite's).
    #[arg(long)]
    pub quick: bool,
    /// Print the results as JSON: {"cases": [...], "passed": N, "failed": N, ...}.
    #[arg(long)]
    pub json: bool,
    /// Write validation.csv and one SVG per family (analytic curves, simulated points) here.
    #[arg(long, value_name = "DIR")]
    pub out: Option<std::path::PathBuf>,
    /// List the cases (with --quick: the reduced set) and exit.
    #[arg(long)]
    pub list: bool,
}

/// A step size in s: a number (`0.001`) or a fraction (`1/60`).
fn parse_step(text: &str) -> Result<f64, String> {
    let value = polyroll_model::config::parse_number(text)
        .ok_or_else(|| format!("{text:?}: not a number or a fraction like 1/60"))?;
    if value.is_finite() && (1e-5..=0.05).contains(&value) {
        Ok(value)
    } else {
        Err(format!(
            "{text} = {value} s is out of range: allowed [1e-5, 0.05] s"
        ))
    }
}

/// Runs the command.
pub fn run(args: &ValidateArgs) -> anyhow::Result<ExitCode> {
    if let Some(dir) = &args.out {
        super::output::check_dir("--out", dir)?;
    }
    let level = if args.quick {
        Level::Quick
    } else {
        Level::Full
    };
    if args.list {
        for case in validate::select(level, &args.cases)? {
            println!("{}", case.name);
        }
        return Ok(ExitCode::SUCCESS);
    }
    let options = Options {
        steps: args.dt.clone(),
        filters: args.cases.clone(),
        level,
    };
    let total = validate::select(level, &args.cases)?.len()
        * if args.dt.is_empty() {
            if args.quick {
                validate::QUICK_STEPS.len()
            } else {
                validate::DEFAULT_STEPS.len()
            }
        } else {
            args.dt.len()
        };
    let mut done = 0;
    let report = validate::run(&options, |case, dt, rows| {
        done += 1;
        let failed = rows.iter().filter(|r| !r.pass).count();
        eprintln!(
            "[{done}/{total}] {} at {}: {} ({:.2} s)",
            case.name,
            step_label(dt),
            if failed == 0 {
                "pass".to_string()
            } else {
                format!("{failed} of {} rows FAIL", rows.len())
            },
            rows.first().map(|r| r.wall_time_s).unwrap_or(0.0)
        );
    })?;
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        let csv = dir.join("validation.csv");
        std::fs::write(&csv, report.csv()).with_context(|| format!("writing {}", csv.display()))?;
        for figure in validate::plot::figures(&report) {
            let path = dir.join(format!("{}.svg", figure.family.name()));
            std::fs::write(&path, validation_svg(&figure)?)
                .with_context(|| format!("writing {}", path.display()))?;
        }
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print!("{}", table(&report.cases));
        println!(
            "\n{} passed, {} failed ({} rows) in {:.1} s",
            report.passed,
            report.failed,
            report.cases.len(),
            report.wall_time_s
        );
    }
    Ok(if report.failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The rows as an aligned Markdown table.
pub fn table(rows: &[CaseResult]) -> String {
    let header = [
        "case",
        "h",
        "quantity",
        "unit",
        "analytic",
        "simulated",
        "rel. error",
        "tolerance",
        "result",
        "note",
    ];
    let cells: Vec<[String; 10]> = rows
        .iter()
        .map(|r| {
            let rel = r
                .rel_error
                .filter(|e| e.is_finite())
                .map(|e| format!("{:.3} %", 100.0 * e));
            let error = match (r.tolerance_kind, rel, r.abs_error) {
                (ToleranceKind::Absolute, Some(rel), Some(abs)) => {
                    format!(
                        "{rel} ({} {})",
                        validate::report::format_number(abs),
                        r.unit
                    )
                }
                (ToleranceKind::Absolute, None, Some(abs)) if abs.is_finite() => {
                    format!("({} {})", validate::report::format_number(abs), r.unit)
                }
                (_, Some(rel), _) => rel,
                (ToleranceKind::Outcome, _, _) => String::new(),
                _ => "-".into(),
            };
            [
                r.name.clone(),
                step_label(r.dt),
                r.quantity.clone(),
                r.unit.clone(),
                r.analytic.to_string(),
                r.simulated.to_string(),
                error.trim_end().to_string(),
                r.tolerance_display(),
                if r.pass { "PASS" } else { "FAIL" }.into(),
                r.note.clone().unwrap_or_default(),
            ]
        })
        .collect();
    let mut width = header.map(str::len);
    for row in &cells {
        for (w, c) in width.iter_mut().zip(row) {
            *w = (*w).max(c.chars().count());
        }
    }
    let line = |row: &[String]| {
        let mut s = String::from("|");
        for (i, (c, w)) in row.iter().zip(&width).enumerate() {
            let pad = w - c.chars().count();
            // Numbers right-aligned, text left-aligned.
            if (4..=6).contains(&i) {
                s.push_str(&format!(" {}{c} |", " ".repeat(pad)));
            } else {
                s.push_str(&format!(" {c}{} |", " ".repeat(pad)));
            }
        }
        s.push('\n');
        s
    };
    let mut out = line(&header.map(String::from));
    out.push('|');
    for (i, w) in width.iter().enumerate() {
        let dashes = "-".repeat(*w);
        out.push_str(&if (4..=6).contains(&i) {
            format!("-{dashes}:|")
        } else {
            format!(" {dashes} |")
        });
    }
    out.push('\n');
    for row in &cells {
        out.push_str(&line(row));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::parse_step;

    #[test]
    fn steps_parse_as_numbers_or_fractions() {
        assert_eq!(parse_step("0.001"), Ok(0.001));
        assert_eq!(parse_step("1/60"), Ok(1.0 / 60.0));
        assert!(parse_step("1").is_err());
        assert!(parse_step("abc").is_err());
        assert!(parse_step("1/0").is_err());
    }
}

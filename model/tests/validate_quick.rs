//! `polyroll validate --quick` in the test suite: every quick case passes at 1 ms (its default
//! step); at 1/60 s the families that docs/validation.md reports as passing there still do.

use polyroll_model::validate::{self, Level, Options, Report, step_label};

fn failures(report: &Report) -> String {
    report
        .cases
        .iter()
        .filter(|c| !c.pass)
        .map(|c| {
            format!(
                "{} at {}: {}: analytic {}, simulated {}, tolerance {}{}\n",
                c.name,
                step_label(c.dt),
                c.quantity,
                c.analytic,
                c.simulated,
                c.tolerance_display(),
                c.note
                    .as_deref()
                    .map(|n| format!(" ({n})"))
                    .unwrap_or_default()
            )
        })
        .collect()
}

fn quick(steps: Vec<f64>, filters: &[&str]) -> Report {
    let options = Options {
        steps,
        filters: filters.iter().map(|s| s.to_string()).collect(),
        level: Level::Quick,
    };
    validate::run(&options, |_, _, _| {}).unwrap()
}

#[test]
fn every_quick_case_passes_at_1_ms() {
    let report = quick(Vec::new(), &[]);
    assert!(report.cases.iter().all(|c| c.dt == 1e-3));
    for family in validate::Family::ALL {
        assert!(
            report.cases.iter().any(|c| c.family == family.name()),
            "no quick case of {}",
            family.name()
        );
    }
    assert_eq!(report.failed, 0, "failing rows:\n{}", failures(&report));
}

#[test]
fn quick_cases_that_hold_at_1_60_s_still_do() {
    // rolling_polygon and energy_barrier are documented to fail at 1/60 s (a pivoting frame
    // loses energy at first order in h); the other families pass there.
    let report = quick(
        vec![1.0 / 60.0],
        &["static_tip", "tip_onset", "incline", "suspension_frequency"],
    );
    assert!(report.passed > 0);
    assert_eq!(report.failed, 0, "failing rows:\n{}", failures(&report));
}

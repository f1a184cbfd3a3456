//! The README's rollout tables are what the binary prints: every cell of "What the report's
//! designs really do" (seed-octagon-table4) and of the octagon gait's table (octagon-rolling) is
//! recomputed from `polyroll simulate --json` for its mu and h and compared as the README writes
//! it. A change of the engine that moves these figures fails here until the README is updated
//! (with the command each table names).

mod common;

use common::polyroll;

fn readme() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap()
}

/// The rows of the first table after `heading`, as cells.
fn table_after(text: &str, heading: &str) -> Vec<Vec<String>> {
    let start = text
        .find(heading)
        .unwrap_or_else(|| panic!("README has {heading:?}"));
    text[start..]
        .lines()
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .skip(2)
        .map(|l| {
            l.trim_matches('|')
                .split('|')
                .map(|c| c.trim().to_string())
                .collect()
        })
        .collect()
}

fn summary(preset: &str, mu: &str, h: &str) -> serde_json::Value {
    let dt = if h == "1 ms" { "0.001" } else { "1/60" };
    let (code, out, err) = polyroll(&[
        "simulate",
        "--preset",
        preset,
        "--set",
        &format!("ground.friction={mu}"),
        "--dt",
        dt,
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).unwrap()
}

#[test]
fn the_report_octagon_table_is_what_simulate_prints() {
    let rows = table_after(&readme(), "## What the report's designs really do");
    assert_eq!(rows.len(), 4);
    for row in rows {
        let s = summary("seed-octagon-table4", &row[0], &row[1]);
        let f = |k: &str| s[k].as_f64().unwrap();
        let want = [
            format!("{:.2} m", s["displacement_m"][0].as_f64().unwrap()),
            format!("{:+} ({})", f("faces_net"), f("face_changes")),
            format!("{:.1}", f("slip_ratio")),
            format!("{} ({})", f("hops"), f("hops_above_1cm")),
            format!("{:.1} cm", 100.0 * f("max_clearance_m")),
        ];
        assert_eq!(row[2..7], want, "mu {} h {}", row[0], row[1]);
        let contained = s["mass_contained"].as_bool().unwrap();
        assert_eq!(row[7].starts_with("yes"), contained, "{row:?}");
    }
}

#[test]
fn the_octagon_gait_table_is_what_simulate_prints() {
    let rows = table_after(&readme(), "**2. An octagon gait that rolls**");
    assert_eq!(rows.len(), 4);
    for row in rows {
        let s = summary("octagon-rolling", &row[0], &row[1]);
        let f = |k: &str| s[k].as_f64().unwrap();
        let want = [
            format!("{:+}", f("faces_net")),
            format!("{:.2} m", s["displacement_m"][0].as_f64().unwrap()),
            format!("{}", f("hops_above_1cm")),
            format!("{:.1} mm", 1000.0 * f("max_clearance_m")),
            if s["mass_contained"].as_bool().unwrap() {
                "yes"
            } else {
                "no"
            }
            .to_string(),
        ];
        assert_eq!(row[2..7], want, "mu {} h {}", row[0], row[1]);
    }
}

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

/// The cells a report-octagon row (mu, h) must show from column 2 on; the last (the mass)
/// is compared by its first word, the rest of it being prose.
fn report_octagon_cells(mu: &str, h: &str) -> Vec<String> {
    let s = summary("seed-octagon-table4", mu, h);
    let f = |k: &str| s[k].as_f64().unwrap();
    vec![
        format!("{:.2} m", s["displacement_m"][0].as_f64().unwrap()),
        format!("{:+} ({})", f("faces_net"), f("face_changes")),
        format!("{:.1}", f("slip_ratio")),
        format!("{} ({})", f("hops"), f("hops_above_1cm")),
        format!("{:.1} cm", 100.0 * f("max_clearance_m")),
        yes_no(&s).to_string(),
    ]
}

/// The cells an octagon-gait row (mu, h) must show from column 2 on.
fn octagon_gait_cells(mu: &str, h: &str) -> Vec<String> {
    let s = summary("octagon-rolling", mu, h);
    let f = |k: &str| s[k].as_f64().unwrap();
    vec![
        format!("{:+}", f("faces_net")),
        format!("{:.2} m", s["displacement_m"][0].as_f64().unwrap()),
        format!("{}", f("hops_above_1cm")),
        format!("{:.1} mm", 1000.0 * f("max_clearance_m")),
        yes_no(&s).to_string(),
    ]
}

fn yes_no(s: &serde_json::Value) -> &'static str {
    if s["mass_contained"].as_bool().unwrap() {
        "yes"
    } else {
        "no"
    }
}

/// The README's tables: (heading, rows expected, the cells of a row).
type Cells = fn(&str, &str) -> Vec<String>;
const TABLES: [(&str, usize, Cells); 2] = [
    (
        "## What the report's designs really do",
        4,
        report_octagon_cells,
    ),
    ("**2. An octagon gait that rolls**", 4, octagon_gait_cells),
];

/// A row's cells agree with `want`: equal, except the last, which must start with it.
fn agrees(row: &[String], want: &[String]) -> bool {
    let n = want.len();
    row.len() == n + 2
        && row[2..n + 1] == want[..n - 1]
        && row[n + 1].starts_with(want[n - 1].as_str())
}

#[test]
fn the_readme_tables_are_what_simulate_prints() {
    let text = readme();
    for (heading, count, cells) in TABLES {
        let rows = table_after(&text, heading);
        assert_eq!(rows.len(), count, "{heading}");
        for row in rows {
            let want = cells(&row[0], &row[1]);
            assert!(
                agrees(&row, &want),
                "{heading}, mu {} h {}: README has {:?}, simulate gives {want:?}; regenerate \
                 with `cargo test --release --test readme_figures -- --ignored`",
                row[0],
                row[1],
                &row[2..]
            );
        }
    }
}

/// Rewrites the README's tables with what simulate prints now (keeping a row's prose after
/// the last cell's first word when that word is unchanged):
///     cargo test --release --test readme_figures -- --ignored
#[test]
#[ignore]
fn regenerate_readme_tables() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/README.md");
    let mut text = readme();
    for (heading, _, cells) in TABLES {
        let start = text.find(heading).expect("heading");
        let mut out = String::new();
        let mut in_table = false;
        let mut seen = 0;
        let mut rest = String::new();
        for line in text[start..].split_inclusive('\n') {
            if !rest.is_empty() {
                rest.push_str(line);
                continue;
            }
            if line.starts_with('|') {
                in_table = true;
                seen += 1;
                if seen > 2 {
                    let row: Vec<String> = line
                        .trim_end()
                        .trim_matches('|')
                        .split('|')
                        .map(|c| c.trim().to_string())
                        .collect();
                    let mut want = cells(&row[0], &row[1]);
                    let last = want.len() - 1;
                    if row.len() == want.len() + 2 && row[last + 2].starts_with(want[last].as_str())
                    {
                        want[last] = row[last + 2].clone();
                    }
                    out.push_str(&format!(
                        "| {} | {} | {} |\n",
                        row[0],
                        row[1],
                        want.join(" | ")
                    ));
                    continue;
                }
            } else if in_table {
                rest.push_str(line);
                continue;
            }
            out.push_str(line);
        }
        text = format!("{}{out}{rest}", &text[..start]);
    }
    std::fs::write(path, text).unwrap();
}

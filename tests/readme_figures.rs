//! The README's rollout tables are what the binary prints: every cell of "What the report's
//! designs really do" (seed-octagon-table4) and of the octagon and icosahedron gaits' tables is
//! recomputed from `polyroll simulate --json` for its mu and h and compared as the README writes
//! it, and so is the sentence on the octagon gait with its drive fixed in the frame. A change of
//! the engine that moves these figures fails here until the README is regenerated:
//!     cargo test --release --test readme_figures -- --ignored

mod common;

use common::polyroll;

/// Held by each regenerator over its read, change and write of README.md: the harness runs the
/// two in parallel, and the later write would otherwise drop the earlier one's changes.
static README_WRITE: std::sync::Mutex<()> = std::sync::Mutex::new(());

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
    summary_with(preset, mu, h, &[])
}

fn summary_with(preset: &str, mu: &str, h: &str, extra: &[&str]) -> serde_json::Value {
    let dt = if h == "1 ms" { "0.001" } else { "1/60" };
    let friction = format!("ground.friction={mu}");
    let mut args = vec![
        "simulate", "--preset", preset, "--set", &friction, "--dt", dt,
    ];
    args.extend_from_slice(extra);
    args.push("--json");
    let (code, out, err) = polyroll(&args);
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

/// The cells an icosahedron-gait row (mu, h) must show from column 2 on.
fn icosahedron_gait_cells(mu: &str, h: &str) -> Vec<String> {
    let s = summary("icosahedron-rolling", mu, h);
    let f = |k: &str| s[k].as_f64().unwrap();
    vec![
        format!("{}", f("face_changes")),
        format!("{:+}", f("faces_net")),
        format!("{:.2} m", s["displacement_m"][0].as_f64().unwrap()),
        format!("{}", f("hops_above_1cm")),
        format!("{:.1} mm", 1000.0 * f("max_clearance_m")),
        yes_no(&s).to_string(),
    ]
}

/// The octagon gait with its drive fixed in the frame's axes, as the README's sentence says it.
fn frame_reference_sentence() -> String {
    let s = summary_with(
        "octagon-rolling",
        "0.5",
        "1 ms",
        &["--set", "drive.reference=frame"],
    );
    let hops = s["hops_above_1cm"].as_f64().unwrap();
    format!(
        "it makes {} net faces with {} hop{} above 1 cm and the mass{}",
        s["faces_net"].as_f64().unwrap(),
        hops,
        if hops == 1.0 { "" } else { "s" },
        if s["mass_contained"].as_bool().unwrap() {
            " inside the frame"
        } else {
            " leaving the frame"
        }
    )
}

/// The chaotic report octagon's ranges over five frictions within +-2e-6 of mu, as the
/// README's sentence says them (`polyroll sweep`, the command the README gives).
fn sweep_ranges_sentence() -> String {
    let mut parts = Vec::new();
    let (mut f_lo, mut f_hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (mu, h, dt) in [
        (0.5, "1 ms", "0.001"),
        (0.5, "1/60 s", "1/60"),
        (0.7, "1 ms", "0.001"),
        (0.7, "1/60 s", "1/60"),
    ] {
        let dir = common::scratch(&format!("readme-sweep-{mu}-{}", dt.replace('/', "_")));
        std::fs::create_dir_all(&dir).unwrap();
        let out = dir.join("out");
        let grid = format!("ground.friction={}:{}:5", mu - 2e-6, mu + 2e-6);
        let set = format!("sim.dt={dt}");
        let (code, _, err) = polyroll(&[
            "sweep",
            "--preset",
            "seed-octagon-table4",
            "--set",
            &set,
            "--grid",
            &grid,
            "--metric",
            "displacement_m_x",
            "--metric",
            "faces_net",
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ]);
        assert_eq!(code, 0, "{err}");
        let mut reader = csv::Reader::from_path(out.join("sweep.csv")).unwrap();
        let header = reader.headers().unwrap().clone();
        let col = |name: &str| header.iter().position(|h| h == name).unwrap();
        let (x, faces) = (col("displacement_m_x"), col("faces_net"));
        let (mut x_lo, mut x_hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for row in reader.records() {
            let row = row.unwrap();
            let v: f64 = row[x].parse().unwrap();
            let n: f64 = row[faces].parse().unwrap();
            x_lo = x_lo.min(v);
            x_hi = x_hi.max(v);
            f_lo = f_lo.min(n);
            f_hi = f_hi.max(n);
        }
        let which = if parts.is_empty() {
            format!("mu {mu}, {h}")
        } else {
            format!("{mu}, {h}")
        };
        parts.push(format!("{x_lo:.1} to {x_hi:.1} m ({which})"));
    }
    format!(
        "{}, {}, {} and {}, the net faces {f_lo:+} to {f_hi:+}",
        parts[0], parts[1], parts[2], parts[3]
    )
}

/// The report's manual icosahedron over 50 s at 1/60 s, as the README's sentence says it.
fn manual_icosahedron_sentence() -> String {
    let s = summary_with(
        "seed-icosahedron-manual",
        "0.7",
        "1/60 s",
        &["--duration", "50"],
    );
    let f = |k: &str| s[k].as_f64().unwrap();
    let d = &s["displacement_m"];
    let moved = d[0].as_f64().unwrap().hypot(d[1].as_f64().unwrap());
    let hops = match f("hops") as u64 {
        0 => "without a hop".to_string(),
        1 => format!("with one hop of {:.1} mm", 1000.0 * f("max_clearance_m")),
        n => format!(
            "with {n} hops, the highest {:.1} mm",
            1000.0 * f("max_clearance_m")
        ),
    };
    format!(
        "makes {} face changes (net {:+}) and moves {moved:.2} m while rocking, {hops}",
        f("face_changes"),
        f("faces_net")
    )
}

/// The prototype's schedule executed by its servos (result 5), as the README's sentence says it:
/// `polyroll schedule --preset prototype-icosahedron --json` (exit 1: it is infeasible).
fn prototype_closed_loop_sentence() -> String {
    let (code, out, err) = polyroll(&["schedule", "--preset", "prototype-icosahedron", "--json"]);
    assert_eq!(code, 1, "the prototype's schedule is infeasible: {err}");
    let s: serde_json::Value = serde_json::from_str(&out).unwrap();
    let c = &s["closed_loop"];
    let f = |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap();
    let (intended, executed) = (&c["intended"], &c["executed"]);
    let describe = |v: &serde_json::Value| {
        if f(v, "face_changes") == 0.0 {
            "makes none".to_string()
        } else {
            format!(
                "rocks: {} face changes, {:+} net",
                f(v, "face_changes"),
                f(v, "faces_net")
            )
        }
    };
    let rolls = |v: &serde_json::Value| v["rolls"].as_bool().unwrap();
    let verdict = match (rolls(intended), rolls(executed)) {
        (false, false) => "neither version rolls",
        (true, false) => "only the intended version rolls",
        (false, true) => "only the executed version rolls",
        (true, true) => "both versions roll",
    };
    format!(
        "with {:.1} mm RMS error and {:.3} rad phase, and {verdict} (the intended one {}; the \
         executed one {})",
        1000.0 * f(c, "tracking_rms_m"),
        f(c, "phase_lag_rad"),
        describe(intended),
        describe(executed)
    )
}

/// `polyroll schedule --json` of `preset` with `extra` arguments (exit 1 when infeasible).
fn schedule_json(preset: &str, extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["schedule", "--preset", preset];
    args.extend_from_slice(extra);
    args.push("--json");
    let (code, out, err) = polyroll(&args);
    assert!(code == 0 || code == 1, "{err}");
    serde_json::from_str(&out).unwrap()
}

/// The prototype schedule's speed feasibility (result 5), as the README's sentence says it.
/// Moving Speed units are 0.111 rpm.
fn prototype_speed_sentence() -> String {
    let s = schedule_json("prototype-icosahedron", &[]);
    let f = |k: &str| s[k].as_f64().unwrap();
    let needed = f("max_speed_units_needed");
    format!(
        "need {needed:.0} Moving Speed units ({:.1} rpm) against a ceiling of {:.0} ({:.1} rpm); \
         the largest feasible amplitude at {} Hz is {:.1} mm ({:.0} % of the requested {:.0} mm); \
         a {:.1} mm pulley would make it feasible (Eq. 13 amounts to {:.1} mm)",
        needed * 0.111,
        f("speed_ceiling_units"),
        f("speed_ceiling_rpm"),
        f("frequency_hz"),
        1000.0 * f("max_feasible_amplitude_m"),
        100.0 * f("max_feasible_amplitude_m") / f("amplitude_m"),
        1000.0 * f("amplitude_m"),
        1000.0 * f("pulley_radius_needed_m"),
        1000.0 * f("pulley_radius_m"),
    )
}

/// The icosahedron gait's schedule with a 30 mm pulley (result 5), as the README says it.
fn icosahedron_schedule_sentence() -> String {
    let s = schedule_json("icosahedron-rolling", &["--pulley-radius", "0.03"]);
    let f = |k: &str| s[k].as_f64().unwrap();
    format!(
        "needs {:.0} units ({}, largest feasible amplitude {:.0} mm against its {:.0} mm), and a \
         {:.0} mm pulley would be needed",
        f("max_speed_units_needed"),
        if s["feasible"].as_bool().unwrap() {
            "feasible"
        } else {
            "infeasible"
        },
        1000.0 * f("max_feasible_amplitude_m"),
        1000.0 * f("amplitude_m"),
        1000.0 * f("pulley_radius_needed_m"),
    )
}

/// The README's sentences made of figures: (text before, text after, the figures' words).
/// Compared with line breaks read as spaces; regenerated on one line.
type Sentence = fn() -> String;
const SENTENCES: [(&str, &str, Sentence); 6] = [
    (
        "(`--set drive.reference=frame`) ",
        ". ",
        frame_reference_sentence,
    ),
    (
        "read DIR/sweep.csv)\nthe displacement spans ",
        ": read the",
        sweep_ranges_sentence,
    ),
    (
        "icosahedron (`seed-icosahedron-manual`, 50 s at 1/60 s) ",
        ".\n",
        manual_icosahedron_sentence,
    ),
    (
        "tracks the intended mass motion ",
        ", as `polyroll schedule",
        prototype_closed_loop_sentence,
    ),
    (
        "as the report found. The fastest\nservos ",
        ". Executed as",
        prototype_speed_sentence,
    ),
    (
        "with a 30 mm pulley it ",
        "; it also needs",
        icosahedron_schedule_sentence,
    ),
];

/// Where a sentence's figures are in `text`: (start, end) byte offsets.
fn span(text: &str, before: &str, after: &str) -> (usize, usize) {
    let start = text
        .find(before)
        .unwrap_or_else(|| panic!("README has {before:?}"))
        + before.len();
    let end = start
        + text[start..]
            .find(after)
            .unwrap_or_else(|| panic!("{before:?} ends with {after:?}"));
    (start, end)
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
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
const TABLES: [(&str, usize, Cells); 3] = [
    (
        "## What the report's designs really do",
        4,
        report_octagon_cells,
    ),
    ("**2. An octagon gait that rolls**", 4, octagon_gait_cells),
    (
        "**3. An icosahedron gait that rolls**",
        4,
        icosahedron_gait_cells,
    ),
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
    for (before, after, words) in SENTENCES {
        let (a, b) = span(&text, before, after);
        assert_eq!(
            one_line(&text[a..b]),
            words(),
            "the sentence after {before:?}; regenerate with `cargo test --release --test \
             readme_figures -- --ignored`"
        );
    }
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
    let _one_at_a_time = README_WRITE.lock().unwrap_or_else(|e| e.into_inner());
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
    for (before, after, words) in SENTENCES {
        let (a, b) = span(&text, before, after);
        text = format!("{}{}{}", &text[..a], words(), &text[b..]);
    }
    std::fs::write(path, text).unwrap();
}

/// A validation row: (family, quantity, dt, rel_error, pass).
type ValidationRow = (String, String, f64, f64, bool);

/// `polyroll validate --out DIR`: its table (stdout) and the rows of DIR/validation.csv.
fn validate_run() -> (String, Vec<ValidationRow>) {
    let dir = common::scratch("readme-validate");
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("out");
    let (code, table, err) = polyroll(&["validate", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "validate failed: {err}");
    let mut reader = csv::Reader::from_path(out.join("validation.csv")).unwrap();
    let header = reader.headers().unwrap().clone();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (family, quantity, dt, rel, pass) = (
        col("family"),
        col("quantity"),
        col("dt"),
        col("rel_error"),
        col("pass"),
    );
    let rows = reader
        .records()
        .map(|r| {
            let r = r.unwrap();
            (
                r[family].to_string(),
                r[quantity].to_string(),
                r[dt].parse().unwrap(),
                r[rel].parse().unwrap_or(f64::NAN),
                &r[pass] == "true",
            )
        })
        .collect();
    (table, rows)
}

/// The table without its last line's wall time (" in 1.3 s").
fn without_wall_time(table: &str) -> String {
    match table.rfind(" in ") {
        Some(i) if table[i..].trim_end().ends_with(" s") => table[..i].to_string(),
        _ => table.to_string(),
    }
}

/// x in percent to two significant figures, trailing zeros dropped: 0.023, 0.87, 0.00047.
fn percent(x: f64) -> String {
    let p = 100.0 * x;
    if p == 0.0 {
        return "0".into();
    }
    let decimals = (1 - p.log10().floor() as i32).max(0) as usize;
    let s = format!("{p:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// The README's validation summary sentence, from the run's rows.
fn validation_sentence(rows: &[ValidationRow]) -> String {
    let passed = rows.iter().filter(|r| r.4).count();
    let at = |dt: f64| rows.iter().filter(|r| r.2 == dt).count();
    format!(
        "**{passed} of {} rows pass** ({} at 1 ms, {} at 1/60 s)",
        rows.len(),
        at(1e-3),
        at(1.0 / 60.0)
    )
}

/// The README's headline rows: (the start of the row's first cell, which rows of the run it
/// summarises).
type RowFilter = fn(&str, &str) -> bool;
const HEADLINES: [(&str, RowFilter); 4] = [
    ("| rolling prism speed", |f, q| {
        f == "rolling_polygon" && q == "steady speed along the slope"
    }),
    ("| impact ratio", |_, q| q.starts_with("impact ratio")),
    ("| smallest slope for continuous rolling", |_, q| {
        q == "smallest slope for continuous rolling"
    }),
    ("| smallest spin", |f, q| {
        f == "energy_barrier" && q.starts_with("smallest spin")
    }),
];

/// The largest relative error of the rows `filter` selects at 1 ms and at 1/60 s, as the
/// README's cells ("<= 0.023 %").
fn headline_cells(rows: &[ValidationRow], filter: RowFilter) -> [String; 2] {
    [1e-3, 1.0 / 60.0].map(|dt| {
        let worst = rows
            .iter()
            .filter(|r| r.2 == dt && filter(&r.0, &r.1))
            .fold(0.0f64, |a, r| a.max(r.3));
        format!("<= {} %", percent(worst))
    })
}

/// The README's headline line starting with `start`, its cells.
fn headline_line<'a>(text: &'a str, start: &str) -> &'a str {
    text.lines()
        .find(|l| l.starts_with(start))
        .unwrap_or_else(|| panic!("README has a row {start:?}"))
}

#[test]
fn the_validation_figures_are_what_validate_prints() {
    let (table, rows) = validate_run();
    let committed = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/docs/validation_results.md"
    ))
    .unwrap();
    assert!(
        without_wall_time(&committed) == without_wall_time(&table),
        "docs/validation_results.md differs from `polyroll validate`; regenerate with `cargo \
         test --release --test readme_figures -- --ignored`"
    );
    let text = readme();
    assert!(
        text.contains(&validation_sentence(&rows)),
        "README's validation count: {}",
        validation_sentence(&rows)
    );
    for (start, filter) in HEADLINES {
        let line = headline_line(&text, start);
        let cells: Vec<&str> = line.trim_matches('|').split('|').map(str::trim).collect();
        let want = headline_cells(&rows, filter);
        assert_eq!(cells[1..3], want, "README's {start:?} row");
    }
}

/// Rewrites docs/validation_results.md and the README's validation figures from a run:
///     cargo test --release --test readme_figures -- --ignored
#[test]
#[ignore]
fn regenerate_validation_figures() {
    let _one_at_a_time = README_WRITE.lock().unwrap_or_else(|e| e.into_inner());
    let (table, rows) = validate_run();
    std::fs::write(
        concat!(env!("CARGO_MANIFEST_DIR"), "/docs/validation_results.md"),
        &table,
    )
    .unwrap();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/README.md");
    let mut text = readme();
    let (a, b) = span(&text, "Latest full run: ", ". Headline");
    text = format!("{}{}{}", &text[..a], validation_sentence(&rows), &text[b..]);
    for (start, filter) in HEADLINES {
        let line = headline_line(&text, start).to_string();
        let mut cells: Vec<String> = line
            .trim_matches('|')
            .split('|')
            .map(|c| c.trim().to_string())
            .collect();
        let [ms, hz] = headline_cells(&rows, filter);
        cells[1] = ms;
        cells[2] = hz;
        text = text.replace(&line, &format!("| {} |", cells.join(" | ")));
    }
    std::fs::write(path, text).unwrap();
}

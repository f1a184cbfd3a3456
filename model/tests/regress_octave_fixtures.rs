//! The faithful port against GNU Octave 7.3 running the report's listings
//! (`tests/fixtures/`, made by `tests/fixtures/octave/run.sh`; quirks in its README).
//!
//! Symptom guarded against: a "faithful" model that silently differs from what the report's
//! code computes (a fixed sign, a unit, a clip, the time grid), which would make every
//! comparison with the report meaningless. Tolerance 1e-12 relative; most values agree to
//! the last bit, and the tests report how many.

use std::collections::BTreeMap;
use std::path::PathBuf;

use polyroll_model::analytic::faithful::{GENE_NAMES, SolidKind};
use polyroll_model::analytic::{
    SingleValueInputs, find_vars, general_fitness, rolling_check_general, series_csv, single_value,
};
use serde_json::Value;

const REL: f64 = 1e-12;

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join("fixtures")
        .join(name)
}

/// A fixture number: a JSON number or one of the strings "Infinity", "-Infinity", "NaN".
fn num(v: &Value) -> f64 {
    match v {
        Value::Number(n) => n.as_f64().unwrap(),
        Value::String(s) => match s.as_str() {
            "Infinity" => f64::INFINITY,
            "-Infinity" => f64::NEG_INFINITY,
            "NaN" => f64::NAN,
            other => panic!("not a fixture number: {other}"),
        },
        other => panic!("not a fixture number: {other}"),
    }
}

fn nums(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(num).collect()
}

/// Counts comparisons and bit-exact agreements; panics on the first value off by more than
/// `REL` relative to `scale` (the value itself unless a series scale is given).
#[derive(Default)]
struct Tally {
    compared: usize,
    bit_exact: usize,
    worst_rel: f64,
}

impl Tally {
    fn check(&mut self, what: &str, got: f64, want: f64, scale: f64) {
        self.compared += 1;
        if got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()) {
            self.bit_exact += 1;
            return;
        }
        if got == want {
            // +0 vs -0.
            self.bit_exact += 1;
            return;
        }
        let rel = (got - want).abs() / scale.abs().max(want.abs()).max(f64::MIN_POSITIVE);
        self.worst_rel = self.worst_rel.max(rel);
        assert!(
            rel <= REL,
            "{what}: got {got:e}, Octave {want:e} (relative {rel:e})"
        );
    }

    fn report(&self, what: &str) {
        eprintln!(
            "{what}: {} values, {} bit-exact, worst relative deviation {:e}",
            self.compared, self.bit_exact, self.worst_rel
        );
    }
}

fn read_csv(name: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut reader = csv::Reader::from_path(fixture(name)).unwrap();
    let header = reader
        .headers()
        .unwrap()
        .iter()
        .map(str::to_string)
        .collect();
    let rows = reader
        .records()
        .map(|r| {
            r.unwrap()
                .iter()
                .map(|s| s.parse::<f64>().unwrap())
                .collect()
        })
        .collect();
    (header, rows)
}

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

#[test]
fn single_value_listing_reproduces_every_number_of_the_json() {
    let json: BTreeMap<String, Value> =
        serde_json::from_str(&std::fs::read_to_string(fixture("seed_matlab_single.json")).unwrap())
            .unwrap();
    let inputs = SingleValueInputs::report();
    assert_eq!(inputs.kind, SolidKind::Prism);
    let r = single_value(&inputs).unwrap();
    let mut tally = Tally::default();
    let mut scalar = |key: &str, got: f64| tally_scalar(&mut tally, &json, key, got);

    // The printed quantities.
    scalar("forward_moment_max", r.forward_moment_max);
    scalar("backward_moment_max", r.backward_moment_max);
    scalar("tip_check", r.tip_check);
    scalar("max_mu_needed", r.max_mu_needed);
    scalar("friction_check", r.friction_check);
    scalar("work", r.work);
    scalar("deltaEf", r.delta_ef);
    // Inputs as the listing holds them.
    scalar("l", inputs.l);
    scalar("mf", inputs.mf);
    scalar("mm", inputs.mm);
    scalar("n", inputs.n);
    scalar("rm", inputs.rm);
    scalar("mu", inputs.mu);
    scalar("omega", inputs.omega);
    scalar("phi", inputs.phi);
    scalar("tsnum", inputs.tsnum);
    // Intermediates.
    scalar("ri", r.geometry.ri);
    scalar("ro", r.ro);
    scalar("pod", r.pod);
    scalar("r1", r.r1);
    scalar("r2", r.r2);
    scalar("n_samples", r.series.t.len() as f64);
    scalar("t_last", *r.series.t.last().unwrap());
    scalar("F_up_max", r.f_up_max);
    scalar("maxf", r.maxf);
    scalar("minf", r.minf);
    scalar("maxb", r.maxb);
    scalar("ampf", r.ampf);
    scalar("maxmu_needed", r.max_mu_needed);
    scalar("start_tip_count", r.start_tip.len() as f64);
    scalar("pt_tipping_min", r.pt_tipping_min);
    scalar("Ek_min", r.ek_min);
    scalar("k", r.k);

    let vectors: [(&str, Vec<f64>); 7] = [
        ("deltaEm", r.delta_em.clone()),
        ("g", polyroll_model::analytic::faithful::G_LISTING.to_vec()),
        ("ef", r.geometry.ef.to_vec()),
        ("eb", r.geometry.eb.to_vec()),
        ("po", r.po.to_vec()),
        // MATLAB's find() is 1-based.
        (
            "start_tip",
            r.start_tip.iter().map(|&i| (i + 1) as f64).collect(),
        ),
        ("Ek_at_start_tip", r.ek_at_start_tip.clone()),
    ];
    for (key, got) in vectors {
        let want = match &json[key] {
            Value::Array(_) => nums(&json[key]),
            v => vec![num(v)],
        };
        assert_eq!(got.len(), want.len(), "{key}: length");
        for (k, (g, w)) in got.iter().zip(&want).enumerate() {
            tally.check(&format!("{key}[{k}]"), *g, *w, *w);
        }
    }
    assert_eq!(json["E_check"].as_str().unwrap(), r.e_check());
    assert!(r.energy_check_works);
    assert_eq!(json["octave_version"].as_str().unwrap(), "7.3.0");
    tally.report("seed_matlab_single.json");
}

fn tally_scalar(tally: &mut Tally, json: &BTreeMap<String, Value>, key: &str, got: f64) {
    let want = num(json
        .get(key)
        .unwrap_or_else(|| panic!("fixture has no {key}")));
    tally.check(key, got, want, want);
}

#[test]
fn single_value_listing_reproduces_the_series_row_by_row() {
    let (header, rows) = read_csv("seed_matlab_single_series.csv");
    let r = single_value(&SingleValueInputs::report()).unwrap();
    let s = &r.series;
    assert_eq!(rows.len(), s.t.len());
    assert_eq!(rows.len(), 63);
    let columns: [(&str, &Vec<f64>); 7] = [
        ("t", &s.t),
        ("mef", &s.mef),
        ("meb", &s.meb),
        ("mu_needed", &s.mu_needed),
        ("F_side", &s.f_side),
        ("F_up", &s.f_up),
        ("F_up2", &s.f_up_clipped),
    ];
    let mut tally = Tally::default();
    for (name, ours) in columns {
        let c = column(&header, name);
        // Values near a zero crossing are compared relative to the column's scale.
        let scale = rows.iter().map(|row| row[c].abs()).fold(0.0, f64::max);
        for (i, row) in rows.iter().enumerate() {
            tally.check(&format!("{name}[{i}]"), ours[i], row[c], scale * 1e-3);
        }
    }
    // Quirk 3: the listing's mu_needed divides by the unclipped F_up, never by F_up2.
    for row in &rows {
        let (side, up, mu) = (
            row[column(&header, "F_side")],
            row[column(&header, "F_up")],
            row[column(&header, "mu_needed")],
        );
        assert_eq!(mu, side / -up);
    }
    tally.report("seed_matlab_single_series.csv");
}

#[test]
fn series_csv_writes_the_fixture_series_back() {
    let (header, rows) = read_csv("seed_matlab_single_series.csv");
    let r = single_value(&SingleValueInputs::report()).unwrap();
    let text = series_csv(&r);
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), "t,mef,meb,mu_needed,f_side,f_up");
    let ours: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(ours.len(), rows.len());
    let names = ["t", "mef", "meb", "mu_needed", "F_side", "F_up"];
    let mut tally = Tally::default();
    for (row, theirs) in ours.iter().zip(&rows) {
        for (k, name) in names.iter().enumerate() {
            let want = theirs[column(&header, name)];
            tally.check(name, row[k], want, want.abs().max(1e-3));
        }
    }
    tally.report("series_csv round trip");
}

#[test]
fn single_value_listing_prints_what_octave_printed() {
    let want = std::fs::read_to_string(fixture("seed_matlab_single.stdout.txt")).unwrap();
    let r = single_value(&SingleValueInputs::report()).unwrap();
    assert_eq!(r.listing_stdout(), want);
}

/// The README's generator: Park-Miller minimal standard, x0 = 20100324, row by row.
fn fixture_genes() -> Vec<[f64; 12]> {
    let mut genes = vec![[0.0; 12], [1.0; 12], [0.5; 12]];
    let mut x: u64 = 20_100_324;
    for _ in 0..21 {
        let mut row = [0.0; 12];
        for g in &mut row {
            x = (16_807 * x) % 2_147_483_647;
            *g = x as f64 / 2_147_483_647.0;
        }
        genes.push(row);
    }
    genes
}

#[test]
fn rolling_check_general_reproduces_all_24_gene_rows() {
    let (header, rows) = read_csv("seed_genes.csv");
    let genes = fixture_genes();
    assert_eq!(rows.len(), 24);
    let mut tally = Tally::default();
    for (row_index, (row, genome)) in rows.iter().zip(&genes).enumerate() {
        let col = |name: &str| row[column(&header, name)];
        for (k, g) in genome.iter().enumerate() {
            assert_eq!(*g, col(&format!("g{}", k + 1)), "row {row_index} gene {k}");
        }
        let v = find_vars(genome);
        let r = rolling_check_general(genome).unwrap();
        let got = [
            ("mf", v.mf),
            ("mm", v.mm),
            ("pox", v.pox),
            ("poy", v.poy),
            ("l", v.l),
            ("n", v.n),
            ("r1", v.r[0]),
            ("r2", v.r[1]),
            ("rm", v.rm),
            ("mu", v.mu),
            ("phi", v.phi),
            ("omega", v.omega),
            ("ri", v.ri),
            ("idealness_raw", v.idealness),
            ("po_x", v.po[0]),
            ("po_y", v.po[1]),
            ("pod", v.pod),
            ("r1_frac", v.r1_frac),
            ("r2_frac", v.r2_frac),
            ("n_samples", r.series.t.len() as f64),
            ("work", r.work),
            ("idealness", r.idealness),
            ("fitness", r.fitness),
            ("tip_check", r.tip_check),
            ("friction_check", r.friction_check),
            ("mu_needed_max", r.mu_needed_max),
            ("maxf", r.maxf),
            ("maxb", r.maxb),
            ("ampf", r.ampf),
        ];
        for (name, value) in got {
            let want = col(name);
            tally.check(&format!("row {} {name}", row_index + 1), value, want, want);
        }
        assert_eq!(r.vars, v);
        // The objective's one-pass fitness is the same double as the listing's.
        let fast = general_fitness(genome).unwrap();
        assert_eq!(fast.to_bits(), r.fitness.to_bits(), "row {row_index}");
        tally.check(
            &format!("row {} general_fitness", row_index + 1),
            fast,
            col("fitness"),
            col("fitness"),
        );
        assert_eq!(r.series.t.len(), 629);
        // Quirk 18: every row has work < 0.
        assert!(r.work < 0.0 && r.fitness < 0.0);
    }
    tally.report("seed_genes.csv");
}

#[test]
fn inert_genes_change_nothing() {
    // Quirk 6: g2 (mm), g5 (l), g6 (n), g10 (mu) have scalar ranges in find_vars.
    let base = [0.3; 12];
    let r0 = rolling_check_general(&base).unwrap();
    for k in [1, 4, 5, 9] {
        let mut g = base;
        g[k] = 0.9;
        let r = rolling_check_general(&g).unwrap();
        assert_eq!(r.fitness, r0.fitness, "gene {}", GENE_NAMES[k]);
    }
    let mut g = base;
    g[0] = 0.9;
    assert_ne!(rolling_check_general(&g).unwrap().fitness, r0.fitness);
}

#[test]
fn non_finite_genes_are_errors_not_panics() {
    let mut g = [0.5; 12];
    g[11] = f64::NAN;
    let err = rolling_check_general(&g).unwrap_err();
    assert!(err.to_string().contains("omegain"), "{err}");
    g[11] = -10.0; // omega = 11.5 - 15 < 0
    assert!(rolling_check_general(&g).is_err());
}

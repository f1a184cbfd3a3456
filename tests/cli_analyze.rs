//! `polyroll analyze` reproduces the report's MATLAB listings as run in GNU Octave (the
//! fixtures in model/tests/fixtures), through the command line.

mod common;

use common::polyroll;

fn fixture(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/model/tests/fixtures/{name}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .expect("fixture")
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b.abs().max(1e-300)
}

#[test]
fn faithful_single_value_matches_octave() {
    let (code, out, err) = polyroll(&[
        "analyze",
        "--preset",
        "seed-matlab-single",
        "--faithful",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let got: serde_json::Value = serde_json::from_str(&out).unwrap();
    let want: serde_json::Value =
        serde_json::from_str(&fixture("seed_matlab_single.json")).unwrap();
    for (k, w) in [
        ("forward_moment_max", "forward_moment_max"),
        ("backward_moment_max", "backward_moment_max"),
        ("tip_check", "tip_check"),
        ("max_mu_needed", "max_mu_needed"),
        ("friction_check", "friction_check"),
        ("work", "work"),
        ("delta_ef_j", "deltaEf"),
        ("k", "k"),
    ] {
        let (a, b) = (got[k].as_f64().unwrap(), want[w].as_f64().unwrap());
        assert!(close(a, b), "{k}: {a} vs Octave {b}");
    }
    assert!(close(
        got["delta_em_j"][0].as_f64().unwrap(),
        want["deltaEm"].as_f64().unwrap()
    ));
    assert_eq!(got["energy_check"], want["E_check"]);
}

#[test]
fn seed_genes_match_rolling_check_general_in_octave() {
    let text = fixture("seed_genes.csv");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for line in lines {
        let v: Vec<&str> = line.split(',').collect();
        let genes = v[..12].join(",");
        let (code, out, err) = polyroll(&["analyze", "--seed-genes", &genes, "--json"]);
        assert_eq!(code, 0, "{err}");
        let got: serde_json::Value = serde_json::from_str(&out).unwrap();
        for k in ["work", "idealness", "fitness"] {
            let want: f64 = v[col(k)].parse().unwrap();
            let a = got[k].as_f64().unwrap();
            assert!(close(a, want), "genes {genes}: {k} {a} vs Octave {want}");
        }
    }
}

#[test]
fn bad_input_is_one_line_and_status_2() {
    let (code, _, err) = polyroll(&["analyze", "--seed-genes", "0.5,2,0,0,0,0,0,0,0,0,0,0"]);
    assert_eq!(code, 2);
    assert!(err.contains("g2 = 2") && err.contains("[0, 1]"), "{err}");
    let (code, _, err) = polyroll(&[
        "simulate",
        "--preset",
        "seed-octagon-table4",
        "--set",
        "ground.friction=-1",
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("ground.friction = -1") && err.lines().count() == 1,
        "{err}"
    );
}

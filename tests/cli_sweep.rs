//! `polyroll sweep`: each point of the table is the rollout `simulate` gives for the same
//! overrides; bad grids, keys, values and metrics exit 2 with one line and write nothing; the
//! same table on 1 and 2 threads.

mod common;

use common::{polyroll, scratch};

const SHORT: [&str; 4] = ["--set", "sim.duration=3", "--set", "sim.dt=0.002"];

#[test]
fn each_row_is_the_rollout_simulate_gives() {
    let dir = scratch("rows");
    let d = dir.to_string_lossy().into_owned();
    let mut args = vec![
        "sweep",
        "--preset",
        "octagon-rolling",
        "--grid",
        "drive.omega=8:10:2,ground.friction=0.4:0.8:2",
        "--metric",
        "faces_net",
        "--metric",
        "displacement_m_x",
        "--out",
        &d,
        "--quiet",
    ];
    args.extend(SHORT);
    let (code, _, err) = polyroll(&args);
    assert_eq!(code, 0, "{err}");
    let mut csv = csv::Reader::from_path(dir.join("sweep.csv")).unwrap();
    let header = csv.headers().unwrap().clone();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let rows: Vec<csv::StringRecord> = csv.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 4);
    for (i, row) in rows.iter().enumerate() {
        let (omega, mu) = (&row[col("drive.omega")], &row[col("ground.friction")]);
        // The first axis runs fastest.
        assert_eq!(omega.parse::<f64>().unwrap(), [8.0, 10.0][i % 2]);
        assert_eq!(mu.parse::<f64>().unwrap(), [0.4, 0.8][i / 2]);
        let set_omega = format!("drive.omega={omega}");
        let set_mu = format!("ground.friction={mu}");
        let mut sim = vec![
            "simulate",
            "--preset",
            "octagon-rolling",
            "--json",
            "--set",
            &set_omega,
            "--set",
            &set_mu,
        ];
        sim.extend(SHORT);
        let (code, out, err) = polyroll(&sim);
        assert_eq!(code, 0, "{err}");
        let s: serde_json::Value = serde_json::from_str(&out).unwrap();
        assert_eq!(
            row[col("faces_net")].parse::<f64>().unwrap(),
            s["faces_net"].as_f64().unwrap()
        );
        assert_eq!(
            row[col("displacement_m_x")].parse::<f64>().unwrap(),
            s["displacement_m"][0].as_f64().unwrap(),
            "row {i}"
        );
    }
    for m in ["faces_net", "displacement_m_x"] {
        let svg = std::fs::read_to_string(dir.join(format!("map_{m}.svg"))).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.contains("the design"),
            "map_{m}.svg"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn one_and_two_threads_write_the_same_table() {
    let mut tables = Vec::new();
    for threads in ["1", "2"] {
        let dir = scratch(&format!("threads{threads}"));
        let d = dir.to_string_lossy().into_owned();
        let mut args = vec![
            "sweep",
            "--preset",
            "icosahedron-rolling",
            "--grid",
            "drive.r1=0.02:0.06:3",
            "--threads",
            threads,
            "--out",
            &d,
            "--quiet",
        ];
        args.extend(SHORT);
        let (code, _, err) = polyroll(&args);
        assert_eq!(code, 0, "{err}");
        let text = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
        // wall_time_s differs; drop that column.
        let mut r = csv::Reader::from_reader(text.as_bytes());
        let wall = r
            .headers()
            .unwrap()
            .iter()
            .position(|h| h == "wall_time_s")
            .unwrap();
        let rows: Vec<Vec<String>> = r
            .records()
            .map(|row| {
                let row = row.unwrap();
                row.iter()
                    .enumerate()
                    .filter(|(i, _)| *i != wall)
                    .map(|(_, v)| v.to_string())
                    .collect()
            })
            .collect();
        tables.push(rows);
        let _ = std::fs::remove_dir_all(&dir);
    }
    assert_eq!(tables[0], tables[1]);
}

#[test]
fn bad_input_exits_2_with_one_line_and_writes_nothing() {
    for (grid, metric, needle) in [
        ("drive.omegax=8:10:2", "faces_net", "unknown field `omegax`"),
        (
            "ground.friction=-1:0.5:2",
            "faces_net",
            "ground.friction = -1 is out of range",
        ),
        ("drive.omega=8:10", "faces_net", "is not lo:hi:n"),
        ("drive.omega=8:10:0", "faces_net", "allowed 1..=1000"),
        (
            "drive.omega=8:10:2",
            "faces",
            "--metric \"faces\" is not a metric",
        ),
        ("sim.dt=0:0.01:2", "faces_net", "sim.dt"),
    ] {
        let dir = scratch("bad");
        let d = dir.to_string_lossy().into_owned();
        let (code, out, err) = polyroll(&[
            "sweep",
            "--preset",
            "octagon-rolling",
            "--grid",
            grid,
            "--metric",
            metric,
            "--out",
            &d,
        ]);
        assert_eq!(code, 2, "{grid}: {out}{err}");
        assert_eq!(err.trim().lines().count(), 1, "{grid}: {err}");
        assert!(err.contains(needle), "{grid}: {err}");
        assert!(!dir.exists(), "{grid}: {} was written", dir.display());
    }
}

#[test]
fn the_octagon_gait_sits_inside_its_rolling_region() {
    // 5 x 5 rollouts of 30 s around octagon-rolling's (omega, r1) = (9.288, 0.1058): the grid
    // point nearest the design and its four neighbours roll (>= 10 net faces forward).
    let dir = scratch("region");
    let d = dir.to_string_lossy().into_owned();
    let (code, _, err) = polyroll(&[
        "sweep",
        "--preset",
        "octagon-rolling",
        "--grid",
        "drive.omega=8.788:9.788:5,drive.r1=0.0958:0.1158:5",
        "--quiet",
        "--out",
        &d,
    ]);
    assert_eq!(code, 0, "{err}");
    let mut csv = csv::Reader::from_path(dir.join("sweep.csv")).unwrap();
    let faces = csv
        .headers()
        .unwrap()
        .iter()
        .position(|h| h == "faces_net")
        .unwrap();
    let f: Vec<f64> = csv
        .records()
        .map(|r| r.unwrap()[faces].parse().unwrap())
        .collect();
    let at = |i: usize, j: usize| f[j * 5 + i];
    for (i, j) in [(2, 2), (1, 2), (3, 2), (2, 1), (2, 3)] {
        assert!(at(i, j) >= 10.0, "point ({i}, {j}): {} faces", at(i, j));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

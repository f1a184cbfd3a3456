//! The shipped prototype gait's files (`docs/gaits/`) are what `polyroll schedule --preset
//! prototype-rolling` writes today: the RoboPlus motion, the CSV, the SYNC_WRITE packets (and
//! their hex dump) and the plot of goals against the co-simulated horns and of the speeds
//! against the ceiling, over one loop. Regenerate them with
//! `cargo test --release --test gait_exports -- --ignored`.

mod common;

use common::{polyroll, scratch};
use std::path::{Path, PathBuf};

/// (file name, schedule arguments after the preset) of every shipped file.
const FILES: [(&str, &[&str]); 4] = [
    (
        "prototype-rolling.mtn",
        &["--format", "mtn", "--no-closed-loop"],
    ),
    (
        "prototype-rolling.csv",
        &["--format", "csv", "--no-closed-loop"],
    ),
    (
        "prototype-rolling.syncwrite",
        &["--format", "syncwrite", "--no-closed-loop"],
    ),
    ("prototype-rolling.svg", &["--format", "csv", "--plot"]),
];

fn shipped() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/gaits")
}

/// Writes every file into `dir`; returns their paths (the SYNC_WRITE's hex dump too).
fn write_all(dir: &Path) -> Vec<PathBuf> {
    std::fs::create_dir_all(dir).unwrap();
    let mut written = Vec::new();
    for (name, args) in FILES {
        let target = dir.join(name);
        let mut all: Vec<String> = vec![
            "schedule".into(),
            "--preset".into(),
            "prototype-rolling".into(),
        ];
        all.extend(args.iter().map(|a| a.to_string()));
        if name.ends_with(".svg") {
            // The plot goes beside a CSV written to a scratch name.
            all.push(target.display().to_string());
            all.push("--out".into());
            all.push(dir.join("plot-run.csv").display().to_string());
        } else {
            all.push("--out".into());
            all.push(target.display().to_string());
        }
        let (code, _, err) = polyroll(&all);
        assert_eq!(code, 0, "{name}: {err}");
        written.push(target.clone());
        if name.ends_with(".syncwrite") {
            let mut txt = target.into_os_string();
            txt.push(".txt");
            written.push(PathBuf::from(txt));
        }
    }
    written
}

#[test]
fn the_shipped_gait_files_are_what_schedule_writes() {
    let dir = scratch("gait");
    for path in write_all(&dir) {
        let name = path.file_name().unwrap();
        let fresh = std::fs::read(&path).unwrap();
        let kept = std::fs::read(shipped().join(name))
            .unwrap_or_else(|e| panic!("docs/gaits/{}: {e}", name.to_string_lossy()));
        assert!(
            fresh == kept,
            "docs/gaits/{} differs from what schedule writes now; regenerate with \
             `cargo test --release --test gait_exports -- --ignored`",
            name.to_string_lossy()
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
#[ignore = "regenerates docs/gaits/"]
fn regenerate_the_shipped_gait_files() {
    write_all(&shipped());
    let _ = std::fs::remove_file(shipped().join("plot-run.csv"));
}

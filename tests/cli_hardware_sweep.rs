//! The prototype's hardware figures from the CLI: `optimize --objective prototype --hardware-sweep`
//! (one row per hardware variant in hardware_sweep.csv and a bar in hardware_sweep.svg; refused
//! for any other objective) and `schedule --plot` (intended beside executed).

mod common;

use common::{polyroll, scratch};

#[test]
fn the_sweep_writes_its_table_and_figure() {
    let dir = scratch("hwsweep");
    let d = dir.to_string_lossy().into_owned();
    let (code, out, err) = polyroll(&[
        "optimize",
        "--objective",
        "prototype",
        "--preset",
        "prototype-icosahedron",
        "--set",
        "sim.duration=0.3",
        "--hardware-sweep",
        "--budget",
        "4",
        "--population",
        "4",
        "--quiet",
        "--out",
        &d,
    ]);
    assert_eq!(code, 0, "{err}");
    let csv = std::fs::read_to_string(dir.join("hardware_sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 12, "{csv}");
    assert!(out.contains("| ideal-servos |"), "{out}");
    let svg = std::fs::read_to_string(dir.join("hardware_sweep.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("mx28"));
    let (code, _, err) = polyroll(&[
        "optimize",
        "--objective",
        "robust",
        "--preset",
        "prototype-icosahedron",
        "--hardware-sweep",
        "--out",
        &format!("{d}-robust"),
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--hardware-sweep needs --objective prototype"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `schedule --plot` of a strings design shows the co-simulated horns beside the goals and the
/// executed peak speeds beside those needed; with `--no-closed-loop` only the goals.
#[test]
fn the_schedule_plot_shows_intended_and_executed() {
    let dir = scratch("schedplot");
    std::fs::create_dir_all(&dir).unwrap();
    for (extra, executed) in [(None, true), (Some("--no-closed-loop"), false)] {
        let svg = dir.join(format!("plot-{executed}.svg"));
        let s = svg.to_string_lossy().into_owned();
        let mut args = vec![
            "schedule",
            "--preset",
            "prototype-icosahedron",
            "--allow-infeasible",
            "--plot",
            &s,
            "--json",
        ];
        args.extend(extra);
        let (code, _, err) = polyroll(&args);
        assert!(code == 0 || code == 1, "{err}");
        let text = std::fs::read_to_string(&svg).unwrap();
        assert_eq!(text.contains("peak speed executed"), executed);
        assert_eq!(text.contains("executed (lines)"), executed);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A strings design whose drive a sensor turns (face or heading reference) has no servo
/// schedule: refused in one line naming the field and the allowed value.
#[test]
fn a_sensor_turned_strings_drive_has_no_schedule() {
    for reference in ["face", "heading"] {
        let set = format!("drive.reference=\"{reference}\"");
        let (code, _, err) = polyroll(&[
            "schedule",
            "--preset",
            "prototype-icosahedron",
            "--set",
            &set,
        ]);
        assert_eq!(code, 2, "{err}");
        assert!(
            err.contains(&format!("drive.reference = \"{reference}\""))
                && err.contains("allowed \"frame\" or the open-loop \"sequence\""),
            "{err}"
        );
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
}

/// A design without strings whose drive a sensor turns still gets its schedule (the anchors
/// give the kinematics and speeds), and the report says, in its text and its JSON, that the
/// schedule is the loop in the frame's axes and not the whole drive; a frame-fixed or
/// open-loop drive gets no such note.
#[test]
fn a_sensor_turned_drive_without_strings_is_scheduled_with_a_note() {
    let args = |preset: &'static str, json: bool| {
        let mut a = vec![
            "schedule",
            "--preset",
            preset,
            "--pulley-radius",
            "0.06",
            "--no-closed-loop",
        ];
        if json {
            a.push("--json");
        }
        a
    };
    // icosahedron-rolling: the spring suspension with the heading reference.
    let (_, out, _) = polyroll(&args("icosahedron-rolling", true));
    let report: serde_json::Value = serde_json::from_str(&out).unwrap();
    let note = report["drive_note"].as_str().unwrap_or_default();
    assert!(
        note.starts_with("drive.reference = \"heading\"") && note.contains("frame's axes"),
        "{note}"
    );
    let (_, _, text) = polyroll(&args("icosahedron-rolling", false));
    assert!(
        text.contains("  note: drive.reference = \"heading\""),
        "{text}"
    );
    // seed-icosahedron-manual: frame-fixed; prototype-rolling: the open-loop sequence.
    for preset in ["seed-icosahedron-manual", "prototype-rolling"] {
        let (_, out, err) = polyroll(&args(preset, true));
        let report: serde_json::Value = serde_json::from_str(&out).expect(&err);
        assert!(
            report["drive_note"].is_null(),
            "{preset}: {}",
            report["drive_note"]
        );
    }
}

//! RoboPlus `.mtn` motions: write -> read round trips, the 8 ms quantisation rules, the text
//! layout, reader errors with line numbers, and splitting a cyclic gait into looping pages.

use polyroll_hardware::mtn::{MAX_STEPS_PER_PAGE, MTN_SERVO_COUNT};
use polyroll_hardware::{
    HardwareError, Motion, Page, PauseTime, Step, StepTime, Ticks, split_cycle_into_pages,
};

/// The octagon prototype's four string servos.
const SERVO_IDS: [u8; 4] = [1, 2, 3, 4];

/// Pose `k` of a deterministic test gait: every servo at a different position.
fn pose(k: usize, time_s: f64) -> Step {
    let positions: Vec<(u8, Ticks)> = SERVO_IDS
        .iter()
        .map(|&id| {
            let raw = (k * 61 + usize::from(id) * 97) % 1024;
            (id, Ticks::new(raw as u16).unwrap())
        })
        .collect();
    Step::from_ids(&positions, 0.008 * (k % 3) as f64, time_s).unwrap()
}

fn sample_motion() -> Motion {
    let mut first = Page::new("swing", vec![pose(0, 0.2), pose(1, 0.224), pose(2, 2.04)]);
    first.next = 2;
    first.exit = 3;
    first.repeat = 4;
    first.speed_rate = 1.25;
    first.inertial_force = 127;
    first.compliance[2] = 7;
    first.compliance[3] = 1;
    let second = Page::new("hold with spaces", vec![pose(3, 0.072)]);
    let empty = Page::new("", Vec::new());
    Motion::for_servos(&SERVO_IDS, vec![first, second, empty]).unwrap()
}

#[test]
fn write_then_read_gives_identical_motion() {
    let motion = sample_motion();
    let text = motion.to_mtn_string();
    let back = Motion::from_mtn_str(&text).unwrap();
    assert_eq!(back, motion);
    for (page, page_back) in motion.pages().iter().zip(back.pages()) {
        for (step, step_back) in page.steps.iter().zip(&page_back.steps) {
            assert_eq!(step.positions, step_back.positions);
        }
    }
    // Writing again gives the same bytes.
    assert_eq!(back.to_mtn_string(), text);
}

#[test]
fn layout_matches_hardware_md() {
    let text = sample_motion().to_mtn_string();
    assert!(text.starts_with("\u{feff}type=motion\n"));
    assert_eq!(text.as_bytes()[..3], [0xEF, 0xBB, 0xBF]);
    let lines: Vec<&str> = text.trim_start_matches('\u{feff}').lines().collect();
    assert_eq!(lines[0], "type=motion");
    assert_eq!(lines[1], "version=1.01");
    assert_eq!(
        lines[2],
        "enable=0 1 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0"
    );
    assert_eq!(lines[3], format!("motor_type={}", vec!["0"; 26].join(" ")));
    assert_eq!(lines[4], "page_begin");
    assert_eq!(lines[5], "name=swing");
    assert_eq!(
        lines[6],
        "compliance=5 5 7 1 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5 5"
    );
    assert_eq!(lines[7], "play_param=2 3 4 1.25 127");
    // pose(0): IDs 1..4 at 97, 194, 291, 388; pause 0 s, time 0.2 s (25 units).
    assert_eq!(
        lines[8],
        format!(
            "step=0 97 194 291 388 {} 0.000 0.200",
            vec!["0"; 21].join(" ")
        )
    );
    assert!(lines[9].ends_with(" 0.008 0.224"), "{}", lines[9]);
    assert!(lines[10].ends_with(" 0.016 2.040"), "{}", lines[10]);
    assert_eq!(lines[11], "page_end");
    assert_eq!(lines[13], "name=hold with spaces");
    assert_eq!(lines[16].split_whitespace().count(), MTN_SERVO_COUNT + 2);
    assert_eq!(lines.last(), Some(&"page_end"));
    assert_eq!(lines.len(), 12 + 6 + 5);
}

#[test]
fn reader_skips_bom_trailer_crlf_and_blank_lines() {
    let motion = sample_motion();
    let text = motion.to_mtn_string();
    let with_trailer = format!("{text}\u{1c}\n");
    assert_eq!(Motion::from_mtn_str(&with_trailer).unwrap(), motion);
    let crlf = text.replace('\n', "\r\n") + "1c";
    assert_eq!(Motion::from_mtn_str(&crlf).unwrap(), motion);
    let no_bom = text.trim_start_matches('\u{feff}');
    assert_eq!(Motion::from_mtn_str(no_bom).unwrap(), motion);
    let spaced = text.replace("page_end\n", "page_end\n\n");
    assert_eq!(Motion::from_mtn_str(&spaced).unwrap(), motion);
    // A trailer only counts at the very end.
    let inner = text.replacen("page_end\n", "page_end\nxx\n", 1);
    assert!(matches!(
        Motion::from_mtn_str(&inner),
        Err(HardwareError::MalformedMtn { .. })
    ));
}

fn line_of(err: &HardwareError) -> usize {
    match err {
        HardwareError::MalformedMtn { line, .. } | HardwareError::MtnValue { line, .. } => *line,
        other => panic!("no line number in {other}"),
    }
}

#[test]
fn reader_errors_carry_line_numbers() {
    let text = sample_motion().to_mtn_string();
    let lines: Vec<String> = text.split('\n').map(str::to_owned).collect();
    let with = |line_index: usize, new_line: &str| {
        let mut changed = lines.clone();
        changed[line_index] = new_line.to_owned();
        changed.join("\n")
    };
    let step = |pause: &str, time: &str| {
        format!(
            "step=0 97 194 291 388 {} {pause} {time}",
            vec!["0"; 21].join(" ")
        )
    };

    // Time out of range on line 9 (index 8).
    let err = Motion::from_mtn_str(&with(8, &step("0.000", "2.100"))).unwrap_err();
    assert_eq!(line_of(&err), 9, "{err}");
    assert_eq!(err.field(), Some("step time_s"));
    // Pause not a number.
    let err = Motion::from_mtn_str(&with(8, &step("abc", "0.200"))).unwrap_err();
    assert_eq!(line_of(&err), 9, "{err}");
    // Wrong value count on the enable line.
    let err = Motion::from_mtn_str(&with(2, "enable=0 1")).unwrap_err();
    assert_eq!(line_of(&err), 3, "{err}");
    // Softness 8 on the compliance line.
    let err = Motion::from_mtn_str(&with(6, &format!("compliance={}", vec!["8"; 26].join(" "))))
        .unwrap_err();
    assert_eq!(line_of(&err), 7, "{err}");
    assert!(
        err.to_string().contains("compliance of servo ID 0"),
        "{err}"
    );
    // Inertial force 128.
    let err = Motion::from_mtn_str(&with(7, "play_param=2 3 4 1.25 128")).unwrap_err();
    assert_eq!(line_of(&err), 8, "{err}");
    assert!(err.to_string().contains("inertial_force"), "{err}");
    // Next page 9 does not exist (3 pages).
    let err = Motion::from_mtn_str(&with(7, "play_param=9 3 4 1.25 32")).unwrap_err();
    assert_eq!(line_of(&err), 8, "{err}");
    assert!(err.to_string().contains("next"), "{err}");
    // Speed rate 0.
    let err = Motion::from_mtn_str(&with(7, "play_param=2 3 4 0 32")).unwrap_err();
    assert_eq!(line_of(&err), 8, "{err}");
    // Wrong first line.
    let err = Motion::from_mtn_str(&with(0, "\u{feff}type=pose")).unwrap_err();
    assert_eq!(line_of(&err), 1, "{err}");
    // Truncated file: no page_end.
    let truncated: String = lines[..10].join("\n");
    let err = Motion::from_mtn_str(&truncated).unwrap_err();
    assert_eq!(line_of(&err), 11, "{err}");
    // An eighth step.
    let mut eight = lines[..5].to_vec();
    eight.extend([
        "name=x".to_owned(),
        lines[6].clone(),
        "play_param=0 0 1 1.0 32".to_owned(),
    ]);
    for _ in 0..8 {
        eight.push(step("0.000", "0.200"));
    }
    eight.push("page_end".to_owned());
    let err = Motion::from_mtn_str(&eight.join("\n")).unwrap_err();
    assert_eq!(line_of(&err), 16, "{err}");
    assert!(err.to_string().contains("step count"), "{err}");
}

#[test]
fn disabled_servo_values_are_ignored_and_enabled_ones_checked() {
    let text = sample_motion().to_mtn_string();
    // ID 0 is disabled: any integer there reads as absent.
    let odd = text.replace("step=0 97 ", "step=4000 97 ");
    assert_eq!(Motion::from_mtn_str(&odd).unwrap(), sample_motion());
    // ID 1 is enabled: 1024 ticks is out of range.
    let bad = text.replace("step=0 97 ", "step=0 1024 ");
    let err = Motion::from_mtn_str(&bad).unwrap_err();
    assert!(err.to_string().contains("position of servo ID 1"), "{err}");
    assert!(err.to_string().contains("0..=1023"), "{err}");
}

#[test]
fn quantisation_rounds_to_8_ms_and_rejects_what_rounds_outside() {
    // Nearest multiple of 8 ms.
    assert_eq!(StepTime::from_seconds(0.2).unwrap().units(), 25);
    assert_eq!(StepTime::from_seconds(0.203).unwrap().units(), 25);
    assert_eq!(StepTime::from_seconds(0.205).unwrap().units(), 26);
    assert_eq!(StepTime::from_seconds(0.2222).unwrap().seconds(), 0.224);
    // Time range 0.072..=2.04 s: values rounding onto the ends are accepted...
    assert_eq!(StepTime::from_seconds(0.0681).unwrap().units(), 9);
    assert_eq!(StepTime::from_seconds(2.0439).unwrap().units(), 255);
    // ... values rounding past them are errors, not clamps.
    for bad in [0.0679, 0.0, -0.1, 2.0441, 3.0, f64::NAN, f64::INFINITY] {
        let err = StepTime::from_seconds(bad).unwrap_err();
        assert_eq!(err.field(), Some("step time_s"), "{bad}");
        assert!(err.to_string().contains("0.072..=2.04 s"), "{err}");
    }
    // Pause range 0..=2.04 s.
    assert_eq!(PauseTime::from_seconds(0.0).unwrap(), PauseTime::ZERO);
    assert_eq!(PauseTime::from_seconds(0.0039).unwrap().units(), 0);
    assert_eq!(PauseTime::from_seconds(0.0041).unwrap().units(), 1);
    assert_eq!(PauseTime::from_seconds(2.0439).unwrap().units(), 255);
    for bad in [-0.0041, 2.0441, f64::NAN] {
        let err = PauseTime::from_seconds(bad).unwrap_err();
        assert_eq!(err.field(), Some("step pause_s"), "{bad}");
    }
    assert!(StepTime::from_units(8).is_err());
    // Every representable time survives the 3-decimal text form.
    for units in StepTime::MIN_UNITS..=StepTime::MAX_UNITS {
        let time = StepTime::from_units(units).unwrap();
        let text = format!("{:.3}", time.seconds());
        assert_eq!(StepTime::from_seconds(text.parse().unwrap()).unwrap(), time);
    }
}

#[test]
fn motion_validation_names_what_is_wrong() {
    // A position for a disabled servo.
    let step = Step::from_ids(&[(1, Ticks::CENTER), (9, Ticks::CENTER)], 0.0, 0.1).unwrap();
    let err = Motion::for_servos(&[1], vec![Page::new("p", vec![step])]).unwrap_err();
    assert!(err.to_string().contains("disabled servo ID 9"), "{err}");
    // A missing position for an enabled servo.
    let step = Step::from_ids(&[(1, Ticks::CENTER)], 0.0, 0.1).unwrap();
    let err = Motion::for_servos(&[1, 2], vec![Page::new("p", vec![step.clone()])]).unwrap_err();
    assert!(err.to_string().contains("enabled servo ID 2"), "{err}");
    // Eight steps.
    let err = Motion::for_servos(&[1], vec![Page::new("p", vec![step.clone(); 8])]).unwrap_err();
    assert!(err.field().unwrap().contains("step count"), "{err}");
    // Inertial force and references.
    let mut page = Page::new("p", vec![step.clone()]);
    page.inertial_force = 200;
    let err = Motion::for_servos(&[1], vec![page]).unwrap_err();
    assert_eq!(err.field(), Some("page 1 inertial_force"));
    let mut page = Page::new("p", vec![step.clone()]);
    page.next = 2;
    assert!(Motion::for_servos(&[1], vec![page]).is_err());
    let mut page = Page::new("p\nq", vec![step.clone()]);
    page.next = 1;
    assert!(Motion::for_servos(&[1], vec![page]).is_err());
    // Servo IDs are 0..=25.
    assert_eq!(
        Step::from_ids(&[(26, Ticks::CENTER)], 0.0, 0.1)
            .unwrap_err()
            .field(),
        Some("mtn servo_id")
    );
    assert!(Motion::for_servos(&[26], vec![]).is_err());
    // 255 pages are fine, 256 are not.
    let pages = vec![Page::new("p", vec![step.clone()]); 255];
    assert!(Motion::for_servos(&[1], pages).is_ok());
    let pages = vec![Page::new("p", vec![step]); 256];
    assert_eq!(
        Motion::for_servos(&[1], pages).unwrap_err().field(),
        Some("page_count")
    );
}

#[test]
fn sixteen_poses_split_into_three_looping_pages() {
    let poses: Vec<Step> = (0..16).map(|k| pose(k, 0.112)).collect();
    let pages = split_cycle_into_pages(&poses, "roll", 1).unwrap();
    assert_eq!(pages.len(), 3);
    let sizes: Vec<usize> = pages.iter().map(|page| page.steps.len()).collect();
    assert_eq!(sizes, vec![7, 7, 2]);
    let nexts: Vec<u8> = pages.iter().map(|page| page.next).collect();
    assert_eq!(nexts, vec![2, 3, 1]);
    assert_eq!(pages[0].name, "roll_1");
    assert_eq!(pages[2].name, "roll_3");

    // Following `next` from page 1 visits every pose once, in order, and returns to page 1.
    let motion = Motion::for_servos(&SERVO_IDS, pages).unwrap();
    let mut visited = Vec::new();
    let mut page_number = 1usize;
    loop {
        let page = &motion.pages()[page_number - 1];
        visited.extend(page.steps.iter().cloned());
        page_number = usize::from(page.next);
        if page_number == 1 {
            break;
        }
    }
    assert_eq!(visited, poses);

    // And the file round trip keeps the chain.
    let back = Motion::from_mtn_str(&motion.to_mtn_string()).unwrap();
    assert_eq!(back, motion);
}

#[test]
fn page_splitting_edge_cases() {
    let poses: Vec<Step> = (0..7).map(|k| pose(k, 0.2)).collect();
    let single = split_cycle_into_pages(&poses, "p", 5).unwrap();
    assert_eq!(single.len(), 1);
    assert_eq!(single[0].next, 5, "a one-page cycle loops onto itself");
    let two: Vec<Step> = (0..2).map(|k| pose(k, 0.2)).collect();
    // The report's prototype: two poses per cycle.
    let report = split_cycle_into_pages(&two, "hop", 1).unwrap();
    assert_eq!(report.len(), 1);
    assert_eq!(report[0].steps.len(), 2);
    assert!((report[0].duration_s() - 0.4 - 0.008).abs() < 1e-12);

    assert!(split_cycle_into_pages(&[], "p", 1).is_err());
    assert_eq!(
        split_cycle_into_pages(&poses, "p", 0).unwrap_err().field(),
        Some("first_page_number")
    );
    let many: Vec<Step> = (0..15).map(|k| pose(k, 0.2)).collect();
    assert!(split_cycle_into_pages(&many, "p", 253).is_ok());
    assert_eq!(
        split_cycle_into_pages(&many, "p", 254).unwrap_err().field(),
        Some("last_page_number")
    );
    assert_eq!(many.len().div_ceil(MAX_STEPS_PER_PAGE), 3);
}

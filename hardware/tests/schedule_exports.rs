//! Round trips of every export: CSV parses back to the same times, goals and speeds; `.mtn`
//! parses back to the same poses on looping pages with 8 ms step times; SYNC_WRITE packets (binary
//! and hex dump) parse back with verified checksums, and a corrupted byte is caught.

mod common;

use common::{octagon, octagon_schedule, prototype, schedule};
use polyroll_hardware::mtn::MAX_STEPS_PER_PAGE;
use polyroll_hardware::{
    HardwareError, Motion, Schedule, ScheduleOptions, ServoId, motion_poses, mtn_timing,
    parse_hex_dump, parse_schedule_csv, read_syncwrite_bytes, schedule_to_csv,
    schedule_to_hex_dump, schedule_to_motion, schedule_to_packets, schedule_to_syncwrite_bytes,
};

/// The prototype with K = 4 (0.111 s steps) for 3 cycles, and the octagon's 4 servos with K = 6.
fn schedules() -> Vec<Schedule> {
    vec![schedule(&prototype(&[]), 4, 3), octagon_schedule(6, 2)]
}

#[test]
fn csv_round_trip() {
    for schedule in schedules() {
        let text = schedule_to_csv(&schedule);
        let header = text.lines().next().unwrap();
        assert!(
            header.starts_with("t_s,goal_1,speed_1,goal_2,speed_2"),
            "{header}"
        );
        let table = parse_schedule_csv(&text).unwrap();
        assert_eq!(table.servo_ids, schedule.servo_ids());
        assert_eq!(table.rows.len(), schedule.steps().len());
        for (row, step) in table.rows.iter().zip(schedule.steps()) {
            assert!((row.time_s - step.time_s).abs() <= 5e-7);
            let expected: Vec<_> = step
                .goals
                .iter()
                .copied()
                .zip(step.speeds.clone())
                .collect();
            assert_eq!(row.commands, expected);
        }
        // CRLF line endings read the same.
        assert_eq!(
            parse_schedule_csv(&text.replace('\n', "\r\n")).unwrap(),
            table
        );
    }
}

#[test]
fn csv_reader_reports_bad_lines() {
    let text = schedule_to_csv(&octagon_schedule(6, 1));
    let bad_goal = text.replacen("\n0.000000,", "\n0.000000,1024,1,", 1);
    let err = parse_schedule_csv(&bad_goal).unwrap_err();
    assert!(
        matches!(err, HardwareError::MalformedExport { line: 2, .. }),
        "{err}"
    );
    let mut lines: Vec<&str> = text.lines().collect();
    lines[0] = "t_s,goal_1,speed_2";
    let err = parse_schedule_csv(&lines.join("\n")).unwrap_err();
    assert!(
        matches!(err, HardwareError::MalformedExport { line: 1, .. }),
        "{err}"
    );
}

#[test]
fn mtn_round_trip_gives_the_same_poses() {
    for schedule in schedules() {
        let motion = schedule_to_motion(&schedule, "gait").unwrap();
        let text = motion.to_mtn_string();
        let back = Motion::from_mtn_str(&text).unwrap();
        assert_eq!(back, motion);
        let ids: Vec<u8> = schedule.servo_ids().iter().map(|id| id.get()).collect();
        let poses = motion_poses(&back, &ids).unwrap();
        let expected: Vec<_> = schedule.steps().iter().map(|s| s.goals.clone()).collect();
        assert_eq!(poses, expected);
        // Pages of at most 7 steps, chained so that the last returns to the first.
        let pages = back.pages();
        assert_eq!(
            pages.len(),
            schedule.steps().len().div_ceil(MAX_STEPS_PER_PAGE)
        );
        for (index, page) in pages.iter().enumerate() {
            assert!(page.steps.len() <= MAX_STEPS_PER_PAGE);
            let next = if index + 1 == pages.len() {
                1
            } else {
                index + 2
            };
            assert_eq!(usize::from(page.next), next);
        }
        // Every step time is the schedule's, quantised to 8 ms.
        let timing = mtn_timing(&schedule).unwrap();
        assert!((timing.quantised_step_s - schedule.step_s()).abs() <= 0.004 + 1e-12);
        for step in pages.iter().flat_map(|p| &p.steps) {
            assert_eq!(step.time.units(), timing.step_units);
            assert_eq!(step.pause.units(), 0);
        }
    }
}

#[test]
fn mtn_step_time_quantisation_and_limits() {
    let robot = prototype(&[]);
    // 2.25 Hz with 2 steps: 0.2222 s -> 28 x 8 ms = 0.224 s, playing at 2.232 Hz.
    let timing = mtn_timing(&schedule(&robot, 2, 1)).unwrap();
    assert_eq!(timing.step_units, 28);
    assert!((timing.quantised_step_s - 0.224).abs() < 1e-12);
    assert!((timing.played_frequency_hz - 1.0 / 0.448).abs() < 1e-9);
    // 6 steps: 0.0741 s -> 9 units = 0.072 s, the shortest Time allowed.
    assert_eq!(mtn_timing(&schedule(&robot, 6, 1)).unwrap().step_units, 9);
    // 8 steps: 0.0556 s is below 0.072 s: an error naming the step time.
    let err = schedule_to_motion(&schedule(&robot, 8, 1), "gait").unwrap_err();
    assert_eq!(err.field(), Some("step time_s"), "{err}");
    // A 0.2 Hz drive with 2 steps: 2.5 s per step is above 2.04 s.
    let slow = prototype(&["drive.omega=1.2566370614359172"]);
    assert!(mtn_timing(&schedule(&slow, 2, 1)).is_err());
    // Servo IDs above 25 do not fit a motion.
    let (geometry, path, mut options) = common::parts(&robot, 2);
    options.servo_ids = (20..32).map(|id| ServoId::new(id).unwrap()).collect();
    let high = Schedule::build(&geometry, &path, &options).unwrap();
    assert_eq!(
        schedule_to_motion(&high, "gait").unwrap_err().field(),
        Some("mtn servo_id")
    );
}

#[test]
fn syncwrite_round_trip_with_checksums() {
    for schedule in schedules() {
        let bytes = schedule_to_syncwrite_bytes(&schedule).unwrap();
        let n = schedule.servo_count();
        // One packet per step of 5 N + 8 bytes: FF FF FE LEN 83 1E 04 (ID PL PH SL SH) x N CHK.
        assert_eq!(bytes.len(), schedule.steps().len() * (5 * n + 8));
        assert_eq!(
            &bytes[..7],
            &[0xFF, 0xFF, 0xFE, (5 * n + 4) as u8, 0x83, 0x1E, 0x04]
        );
        let packets = read_syncwrite_bytes(&bytes).unwrap();
        assert_eq!(packets.len(), schedule.steps().len());
        for (j, packet) in packets.iter().enumerate() {
            assert_eq!(packet, &schedule.commands(j));
        }
        // The hex dump reads back to the same bytes, times and commands.
        let dump = parse_hex_dump(&schedule_to_hex_dump(&schedule).unwrap()).unwrap();
        assert_eq!(dump.bytes, bytes);
        assert_eq!(dump.packets, packets);
        for (t, step) in dump.times_s.iter().zip(schedule.steps()) {
            assert!((t - step.time_s).abs() <= 5e-7);
        }
        assert_eq!(schedule_to_packets(&schedule).unwrap().len(), packets.len());
    }
}

#[test]
fn syncwrite_corruption_is_caught() {
    let schedule = octagon_schedule(6, 1);
    let mut bytes = schedule_to_syncwrite_bytes(&schedule).unwrap();
    // Flip a goal byte of the second packet (28 bytes per 4-servo packet).
    bytes[28 + 8] ^= 0x01;
    match read_syncwrite_bytes(&bytes).unwrap_err() {
        HardwareError::ChecksumMismatch { offset, .. } => assert_eq!(offset, 28),
        other => panic!("unexpected {other}"),
    }
    // A truncated stream is malformed.
    let whole = schedule_to_syncwrite_bytes(&schedule).unwrap();
    assert!(matches!(
        read_syncwrite_bytes(&whole[..whole.len() - 1]).unwrap_err(),
        HardwareError::MalformedPacket { .. }
    ));
    // In the hex dump, a changed byte names its line (2 comment lines, then packets).
    let dump = schedule_to_hex_dump(&schedule).unwrap();
    let mut lines: Vec<String> = dump.lines().map(str::to_string).collect();
    let last = lines[3].rfind(' ').unwrap();
    let checksum = u8::from_str_radix(&lines[3][last + 1..], 16).unwrap();
    lines[3] = format!("{} {:02X}", &lines[3][..last], checksum ^ 0xFF);
    match parse_hex_dump(&lines.join("\n")).unwrap_err() {
        HardwareError::MalformedExport { line, reason, .. } => {
            assert_eq!(line, 4);
            assert!(reason.contains("checksum"), "{reason}");
        }
        other => panic!("unexpected {other}"),
    }
}

#[test]
fn ids_are_configurable() {
    let robot = octagon();
    let (geometry, path, mut options) = common::parts(&robot, 4);
    options.mapping = polyroll_hardware::StringMapping::pulley(0.03).unwrap();
    options.servo_ids = [7, 3, 11, 20].map(|id| ServoId::new(id).unwrap()).to_vec();
    let schedule = Schedule::build(&geometry, &path, &options).unwrap();
    let table = parse_schedule_csv(&schedule_to_csv(&schedule)).unwrap();
    assert_eq!(table.servo_ids, options.servo_ids);
    let motion = schedule_to_motion(&schedule, "octagon").unwrap();
    let enabled: Vec<usize> = (0..26).filter(|&id| motion.enable()[id]).collect();
    assert_eq!(enabled, vec![3, 7, 11, 20]);
    let packets = read_syncwrite_bytes(&schedule_to_syncwrite_bytes(&schedule).unwrap()).unwrap();
    let ids: Vec<u8> = packets[0].iter().map(|(id, _, _)| id.get()).collect();
    assert_eq!(ids, vec![7, 3, 11, 20]);
    let _ = ScheduleOptions::new(4).unwrap();
}

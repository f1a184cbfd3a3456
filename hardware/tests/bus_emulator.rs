//! The bus layer against the emulator in process, through a real pseudo-terminal pair: the
//! manual's packets, the emulator's error flags, a stop that leaves the servos holding; and a
//! property test that no goal outside 0-1023 or a servo's angle limits is ever written.

use std::collections::BTreeMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use polyroll_hardware::bus::{Bus, BusConfig, BusError};
use polyroll_hardware::control_table as ct;
use polyroll_hardware::emulator::{Emulator, Faults, serve};
use polyroll_hardware::play::{PlayOptions, Playlist, play};
use polyroll_hardware::{
    InstructionPacket, ServoId, SpeedUnits, StatusError, Ticks, parse_instruction_packets,
};

/// The emulator served on one end of a pty pair in a thread; the bus on the other end.
fn rig(
    ids: &[u8],
    faults: Faults,
) -> (
    Bus<serialport::TTYPort>,
    Arc<AtomicBool>,
    std::thread::JoinHandle<Emulator>,
) {
    let (mut master, slave) = serialport::TTYPort::pair().unwrap();
    let mut emulator = Emulator::new(ids, 11.1, faults).unwrap();
    let stop = Arc::new(AtomicBool::new(false));
    let s = stop.clone();
    let handle = std::thread::spawn(move || {
        serve(&mut master, &mut emulator, &s).unwrap();
        emulator
    });
    let config = BusConfig {
        latency_s: 0.01,
        ..BusConfig::default()
    };
    (Bus::new(slave, config), stop, handle)
}

fn id(n: u8) -> ServoId {
    ServoId::new(n).unwrap()
}

#[test]
fn the_emulator_answers_like_the_manual_says() {
    let (mut bus, stop, handle) = rig(&[1, 2], Faults::default());
    assert!(bus.ping(id(1)).unwrap());
    assert!(!bus.ping(id(7)).unwrap(), "an absent servo stays silent");
    assert_eq!(bus.read_u16(id(2), ct::MODEL_NUMBER).unwrap(), 12);
    // The manual's WRITE vector: ID 1, address 0x0C, data 0x64 0xAA.
    let manual = [0xFF, 0xFF, 0x01, 0x05, 0x03, 0x0C, 0x64, 0xAA, 0xDC];
    let packet = &parse_instruction_packets(&manual).unwrap()[0];
    assert_eq!(packet.encode(), manual);
    bus.transact(packet, 0).unwrap();
    assert_eq!(bus.read(id(1), 0x0C, 2).unwrap(), vec![0x64, 0xAA]);
    // A goal outside the angle limits is refused with the angle-limit flag and not applied.
    bus.write(id(1), ct::CCW_ANGLE_LIMIT, &700u16.to_le_bytes())
        .unwrap();
    match bus.write(id(1), ct::GOAL_POSITION, &800u16.to_le_bytes()) {
        Err(BusError::Servo { id: 1, errors, .. }) => {
            assert!(errors.contains(StatusError::AngleLimit))
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(bus.read_u16(id(1), ct::GOAL_POSITION).unwrap(), 512);
    // A write to a read-only register carries the range flag.
    match bus.write(id(1), ct::PRESENT_POSITION, &[0, 0]) {
        Err(BusError::Servo { errors, .. }) => assert!(errors.contains(StatusError::Range)),
        other => panic!("{other:?}"),
    }
    stop.store(true, Ordering::Relaxed);
    handle.join().unwrap();
}

#[test]
fn an_overload_mid_play_stops_it_and_the_other_servos_hold() {
    let ids: Vec<u8> = (1..=4).collect();
    let faults = Faults {
        overload: Some((3, 30)),
        ..Faults::default()
    };
    let (mut bus, stop, handle) = rig(&ids, faults);
    // A square wave between 400 and 600 at 0.05 s steps, Moving Speed 300.
    let steps: Vec<Vec<(Ticks, SpeedUnits)>> = (0..200)
        .map(|k| {
            let g = if k % 2 == 0 { 400 } else { 600 };
            vec![(Ticks::new(g).unwrap(), SpeedUnits::new(300).unwrap()); 4]
        })
        .collect();
    let list = Playlist {
        servo_ids: ids.iter().map(|&i| id(i)).collect(),
        step_s: 0.05,
        steps,
    };
    let never = AtomicBool::new(false);
    let report = play(
        &mut bus,
        &list,
        &PlayOptions::default(),
        &never,
        &mut |_| {},
    )
    .unwrap();
    let reason = report.stopped.expect("the overload stops the play");
    assert!(reason.contains("servo 3 reports overload"), "{reason}");
    assert!(report.steps < 200);
    // Holding: the other servos do not move any more.
    let before: Vec<u16> = [1, 2, 4]
        .iter()
        .map(|&i| bus.present(id(i)).unwrap().position)
        .collect();
    std::thread::sleep(Duration::from_millis(300));
    let after: Vec<u16> = [1, 2, 4]
        .iter()
        .map(|&i| bus.present(id(i)).unwrap().position)
        .collect();
    assert_eq!(before, after);
    stop.store(true, Ordering::Relaxed);
    handle.join().unwrap();
}

/// xorshift64, for the property test.
fn rng(seed: u64) -> impl FnMut(u64) -> u64 {
    let mut x = seed;
    move |n| {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x % n
    }
}

#[test]
fn no_goal_outside_the_limits_is_ever_written() {
    // 2000 random playlists and random angle limits: `check` accepts exactly those whose goals
    // all lie inside every servo's limits (and whose speeds are not 0), and every packet of an
    // accepted one carries only such goals.
    let mut r = rng(0x1234_5678_9ABC_DEF1);
    let mut accepted = 0;
    for _ in 0..2000 {
        let n = 1 + r(12) as usize;
        let ids: Vec<ServoId> = (1..=n as u8).map(id).collect();
        let limits: BTreeMap<u8, (u16, u16)> = ids
            .iter()
            .map(|i| {
                let cw = r(400) as u16;
                (
                    i.get(),
                    (cw, cw + 200 + r(u64::from(1023 - cw - 200) + 1) as u16),
                )
            })
            .collect();
        let steps: Vec<Vec<(Ticks, SpeedUnits)>> = (0..1 + r(6))
            .map(|_| {
                ids.iter()
                    .map(|i| {
                        let (cw, ccw) = limits[&i.get()];
                        // Mostly inside, sometimes anywhere in 0..=1023.
                        let g = if r(20) == 0 {
                            r(1024) as u16
                        } else {
                            cw + r(u64::from(ccw - cw) + 1) as u16
                        };
                        let s = if r(50) == 0 { 0 } else { 1 + r(1023) as u16 };
                        (
                            Ticks::new(g).unwrap(),
                            SpeedUnits::from_register(s).unwrap(),
                        )
                    })
                    .collect()
            })
            .collect();
        let list = Playlist {
            servo_ids: ids.clone(),
            step_s: 0.1,
            steps,
        };
        let inside = list.steps.iter().all(|step| {
            ids.iter().zip(step).all(|(i, (g, s))| {
                let (cw, ccw) = limits[&i.get()];
                (cw..=ccw).contains(&g.get()) && s.get() != 0
            })
        });
        assert_eq!(list.check(&limits).is_ok(), inside);
        if inside {
            accepted += 1;
            for k in 0..list.steps.len() {
                let bytes = list.packet(k).encode();
                let packet: &InstructionPacket = &parse_instruction_packets(&bytes).unwrap()[0];
                for (sid, goal, _) in packet.goal_positions_and_speeds().unwrap() {
                    let (cw, ccw) = limits[&sid.get()];
                    assert!(goal.get() <= 1023 && (cw..=ccw).contains(&goal.get()));
                }
            }
        }
    }
    assert!(accepted > 100 && accepted < 2000, "{accepted} accepted");
}

//! Protocol 1.0 packets: the byte-exact vectors of `docs/hardware.md`, parse-back round trips
//! of every packet type, checksum corruption, status error bits and bus timing.

use polyroll_hardware::protocol::{BITS_PER_BYTE, instruction_code};
use polyroll_hardware::{
    HardwareError, Instruction, InstructionPacket, ServoId, SpeedUnits, StatusError, StatusErrors,
    StatusPacket, SyncWriteEntry, Ticks, bus_time_s, checksum, parse_instruction_packets,
    parse_status_packets, split_frames, sync_write_goal_position_and_speed,
};

fn id(raw: u8) -> ServoId {
    ServoId::new(raw).unwrap()
}

fn ticks(raw: u16) -> Ticks {
    Ticks::new(raw).unwrap()
}

fn speed(raw: u16) -> SpeedUnits {
    SpeedUnits::new(raw).unwrap()
}

/// Parses a hex dump such as "FF FF 01".
fn hex(text: &str) -> Vec<u8> {
    text.split_whitespace()
        .map(|byte| u8::from_str_radix(byte, 16).unwrap())
        .collect()
}

/// The two-servo command of the hardware.md vector: ID 0 -> 0x010 at 0x150, ID 1 -> 0x220 at 0x360.
fn two_servo_commands() -> Vec<(ServoId, Ticks, SpeedUnits)> {
    vec![
        (id(0), ticks(0x010), speed(0x150)),
        (id(1), ticks(0x220), speed(0x360)),
    ]
}

fn four_servo_commands() -> Vec<(ServoId, Ticks, SpeedUnits)> {
    let mut commands = two_servo_commands();
    commands.push((id(2), ticks(0x030), speed(0x170)));
    commands.push((id(3), ticks(0x220), speed(0x380)));
    commands
}

#[test]
fn vector_write_to_id_1() {
    let packet = InstructionPacket::write(id(1), 0x0C, &[0x64, 0xAA]).unwrap();
    assert_eq!(packet.encode(), hex("FF FF 01 05 03 0C 64 AA DC"));
}

#[test]
fn vector_sync_write_two_servos() {
    let packet = sync_write_goal_position_and_speed(&two_servo_commands()).unwrap();
    assert_eq!(
        packet.encode(),
        hex("FF FF FE 0E 83 1E 04 00 10 00 50 01 01 20 02 60 03 67")
    );
}

#[test]
fn vector_sync_write_four_servos() {
    let packet = sync_write_goal_position_and_speed(&four_servo_commands()).unwrap();
    assert_eq!(
        packet.encode(),
        hex("FF FF FE 18 83 1E 04 00 10 00 50 01 01 20 02 60 03 02 30 00 70 01 03 20 02 80 03 12")
    );
}

#[test]
fn sync_write_length_rule() {
    // LEN = (L + 1) N + 4, total = LEN + 4.
    for servo_count in 1..=50u8 {
        let commands: Vec<_> = (0..servo_count)
            .map(|raw| (id(raw), Ticks::CENTER, speed(100)))
            .collect();
        let bytes = sync_write_goal_position_and_speed(&commands)
            .unwrap()
            .encode();
        assert_eq!(usize::from(bytes[3]), 5 * usize::from(servo_count) + 4);
        assert_eq!(bytes.len(), usize::from(bytes[3]) + 4);
    }
    // 51 servos need 257 parameter bytes: more than one packet holds.
    let too_many: Vec<_> = (0..51)
        .map(|raw| (id(raw), Ticks::CENTER, speed(100)))
        .collect();
    let err = sync_write_goal_position_and_speed(&too_many).unwrap_err();
    assert_eq!(err.field(), Some("instruction_packet_parameter_count"));
}

#[test]
fn sync_write_rejects_duplicate_ids_and_empty_lists() {
    let duplicate = [
        (id(3), Ticks::CENTER, speed(1)),
        (id(3), Ticks::MAX, speed(2)),
    ];
    assert!(matches!(
        sync_write_goal_position_and_speed(&duplicate),
        Err(HardwareError::InvalidPacket { .. })
    ));
    assert!(sync_write_goal_position_and_speed(&[]).is_err());
    let broadcast_entry = SyncWriteEntry {
        id: ServoId::BROADCAST,
        data: vec![0; 4],
    };
    assert!(InstructionPacket::sync_write(0x1E, 4, vec![broadcast_entry]).is_err());
    let short_entry = SyncWriteEntry {
        id: id(1),
        data: vec![0; 3],
    };
    assert!(InstructionPacket::sync_write(0x1E, 4, vec![short_entry]).is_err());
    // SYNC_WRITE must go to the broadcast ID.
    let unicast = InstructionPacket::new(
        id(1),
        Instruction::SyncWrite {
            start_address: 0x1E,
            data_length: 4,
            entries: vec![SyncWriteEntry {
                id: id(1),
                data: vec![0; 4],
            }],
        },
    );
    assert!(unicast.is_err());
}

#[test]
fn ids_are_validated() {
    let err = ServoId::new(254).unwrap_err();
    assert_eq!(err.field(), Some("servo_id"));
    assert!(err.to_string().contains("254"), "{err}");
    assert!(err.to_string().contains("0..=253"), "{err}");
    assert!(ServoId::new(255).is_err());
    assert!(ServoId::from_byte(255).is_err());
    assert_eq!(ServoId::from_byte(0xFE).unwrap(), ServoId::BROADCAST);
    assert!(ServoId::BROADCAST.is_broadcast());
}

/// One packet of every instruction type.
fn every_instruction_packet() -> Vec<InstructionPacket> {
    vec![
        InstructionPacket::ping(id(1)),
        InstructionPacket::read(id(2), 36, 2).unwrap(),
        InstructionPacket::write(id(1), 0x0C, &[0x64, 0xAA]).unwrap(),
        InstructionPacket::reg_write(id(7), 30, &[0x00, 0x02]).unwrap(),
        InstructionPacket::action(ServoId::BROADCAST),
        InstructionPacket::reset(id(253)),
        sync_write_goal_position_and_speed(&four_servo_commands()).unwrap(),
        InstructionPacket::sync_write(
            24,
            1,
            vec![
                SyncWriteEntry {
                    id: id(1),
                    data: vec![1],
                },
                SyncWriteEntry {
                    id: id(9),
                    data: vec![0],
                },
            ],
        )
        .unwrap(),
    ]
}

#[test]
fn every_instruction_type_round_trips_alone_and_in_a_stream() {
    let packets = every_instruction_packet();
    let codes: Vec<u8> = packets.iter().map(|p| p.instruction().code()).collect();
    for code in [
        instruction_code::PING,
        instruction_code::READ,
        instruction_code::WRITE,
        instruction_code::REG_WRITE,
        instruction_code::ACTION,
        instruction_code::RESET,
        instruction_code::SYNC_WRITE,
    ] {
        assert!(
            codes.contains(&code),
            "instruction 0x{code:02X} not covered"
        );
    }
    let mut stream = Vec::new();
    for packet in &packets {
        let bytes = packet.encode();
        assert_eq!(bytes.len(), packet.encoded_len());
        assert_eq!(
            parse_instruction_packets(&bytes).unwrap(),
            vec![packet.clone()]
        );
        stream.extend_from_slice(&bytes);
    }
    assert_eq!(parse_instruction_packets(&stream).unwrap(), packets);

    let frames = split_frames(&stream).unwrap();
    let mut offset = 0;
    for (frame, packet) in frames.iter().zip(&packets) {
        assert_eq!(frame.offset, offset);
        offset += packet.encoded_len();
    }
}

#[test]
fn sync_write_payload_decodes_back_to_commands() {
    let commands = four_servo_commands();
    let bytes = sync_write_goal_position_and_speed(&commands)
        .unwrap()
        .encode();
    let parsed = parse_instruction_packets(&bytes).unwrap();
    assert_eq!(parsed.len(), 1);
    assert_eq!(parsed[0].goal_positions_and_speeds().unwrap(), commands);

    // The explicit "no speed control" value survives the round trip as itself.
    let unlimited = [(id(4), Ticks::MAX, SpeedUnits::no_speed_control())];
    let bytes = sync_write_goal_position_and_speed(&unlimited)
        .unwrap()
        .encode();
    let decoded = parse_instruction_packets(&bytes).unwrap()[0]
        .goal_positions_and_speeds()
        .unwrap();
    assert!(decoded[0].2.is_no_speed_control());

    // A position above 1023 ticks in a packet is reported, not clamped.
    let mut bad = hex("FF FF FE 09 83 1E 04 05 00 04 10 00");
    let chk = checksum(&bad[2..]);
    bad.push(chk);
    let packet = &parse_instruction_packets(&bad).unwrap()[0];
    assert_eq!(
        packet.goal_positions_and_speeds().unwrap_err().field(),
        Some("position_ticks")
    );

    // Other packets are not goal-position SYNC_WRITEs.
    assert!(
        InstructionPacket::ping(id(1))
            .goal_positions_and_speeds()
            .is_err()
    );
}

#[test]
fn checksum_corruption_is_detected() {
    let good = sync_write_goal_position_and_speed(&two_servo_commands())
        .unwrap()
        .encode();
    // Flip each bit of every byte covered by the checksum, and of the checksum itself.
    for index in 2..good.len() {
        for bit in 0..8 {
            let mut bytes = good.clone();
            bytes[index] ^= 1 << bit;
            let result = parse_instruction_packets(&bytes);
            assert!(
                result.is_err(),
                "flip of byte {index} bit {bit} not detected"
            );
            if index > 3 {
                // ID or LEN corruption may show up as an invalid ID or truncation instead.
                assert!(
                    matches!(
                        result,
                        Err(HardwareError::ChecksumMismatch { offset: 0, .. })
                    ),
                    "byte {index} bit {bit}: {result:?}"
                );
            }
        }
    }
    // In a stream, the error names the offset of the bad packet.
    let mut stream = InstructionPacket::ping(id(1)).encode();
    let mut second = good.clone();
    let last = second.len() - 1;
    second[last] = second[last].wrapping_add(1);
    stream.extend_from_slice(&second);
    match parse_instruction_packets(&stream) {
        Err(HardwareError::ChecksumMismatch {
            offset,
            expected,
            found,
        }) => {
            assert_eq!(offset, 6);
            assert_eq!(expected, 0x67);
            assert_eq!(found, 0x68);
        }
        other => panic!("expected a checksum mismatch, got {other:?}"),
    }
}

#[test]
fn malformed_streams_are_rejected_with_offsets() {
    let ping = InstructionPacket::ping(id(1)).encode();
    // Truncated.
    assert!(matches!(
        parse_instruction_packets(&ping[..ping.len() - 1]),
        Err(HardwareError::MalformedPacket { offset: 0, .. })
    ));
    // Garbage between packets.
    let mut stream = ping.clone();
    stream.push(0x00);
    stream.extend_from_slice(&ping);
    assert!(matches!(
        parse_instruction_packets(&stream),
        Err(HardwareError::MalformedPacket { offset: 6, .. })
    ));
    // Unknown instruction with a valid checksum.
    let mut unknown = vec![0xFF, 0xFF, 0x01, 0x02, 0x42];
    unknown.push(checksum(&unknown[2..]));
    assert!(matches!(
        parse_instruction_packets(&unknown),
        Err(HardwareError::MalformedPacket { .. })
    ));
    // SYNC_WRITE payload not a multiple of L + 1.
    let mut ragged = vec![0xFF, 0xFF, 0xFE, 0x06, 0x83, 0x1E, 0x04, 0x01, 0x00];
    ragged.push(checksum(&ragged[2..]));
    assert!(matches!(
        parse_instruction_packets(&ragged),
        Err(HardwareError::MalformedPacket { .. })
    ));
    // Empty stream: no packets.
    assert!(parse_instruction_packets(&[]).unwrap().is_empty());
}

#[test]
fn status_packets_round_trip_with_all_error_bits() {
    for bits in 0..=0x7Fu8 {
        let errors = StatusErrors::from_byte(bits).unwrap();
        let packet = StatusPacket::new(id(5), errors, vec![0x20, 0x02]).unwrap();
        let parsed = parse_status_packets(&packet.encode()).unwrap();
        assert_eq!(parsed, vec![packet]);
        let flags: Vec<StatusError> = errors.iter().collect();
        assert_eq!(StatusErrors::from_flags(&flags), errors);
        assert_eq!(flags.len(), bits.count_ones() as usize);
    }
    // Bit positions from the manual: 0 voltage, 1 angle limit, 2 overheating, 3 range,
    // 4 checksum, 5 overload, 6 instruction.
    let expected_bits = [
        (StatusError::InputVoltage, 0x01),
        (StatusError::AngleLimit, 0x02),
        (StatusError::Overheating, 0x04),
        (StatusError::Range, 0x08),
        (StatusError::Checksum, 0x10),
        (StatusError::Overload, 0x20),
        (StatusError::Instruction, 0x40),
    ];
    for (flag, mask) in expected_bits {
        assert_eq!(flag.mask(), mask);
        assert!(StatusErrors::from_byte(mask).unwrap().contains(flag));
    }
    // Reserved bit 7.
    let mut reserved = vec![0xFF, 0xFF, 0x01, 0x02, 0x80];
    reserved.push(checksum(&reserved[2..]));
    assert!(parse_status_packets(&reserved).is_err());
    // A status packet cannot come from the broadcast ID.
    assert!(StatusPacket::new(ServoId::BROADCAST, StatusErrors::NONE, vec![]).is_err());
    // The e-Manual's PING reply from ID 1: FF FF 01 02 00 FC.
    let reply = parse_status_packets(&hex("FF FF 01 02 00 FC")).unwrap();
    assert_eq!(reply[0].id(), id(1));
    assert!(reply[0].errors().is_empty());
}

#[test]
fn bus_time_of_a_twelve_servo_sync_write() {
    // hardware.md: a 68-byte 12-servo packet takes about 0.7 ms at 1 Mbps (10 bits a byte).
    let commands: Vec<_> = (0..12)
        .map(|raw| (id(raw), Ticks::CENTER, speed(300)))
        .collect();
    let packet = sync_write_goal_position_and_speed(&commands).unwrap();
    assert_eq!(packet.encoded_len(), 68);
    let time_s = packet.bus_time_s(1_000_000.0).unwrap();
    assert!((time_s - 68.0 * BITS_PER_BYTE / 1e6).abs() < 1e-15);
    assert!((time_s - 0.7e-3).abs() < 0.05e-3, "{time_s}");
    assert_eq!(
        bus_time_s(10, 0.0).unwrap_err().field(),
        Some("baud_rate_bps")
    );
    assert!(bus_time_s(10, f64::NAN).is_err());
}

#[test]
fn builders_reject_empty_payloads() {
    assert!(InstructionPacket::read(id(1), 36, 0).is_err());
    assert!(InstructionPacket::write(id(1), 30, &[]).is_err());
    assert!(InstructionPacket::reg_write(id(1), 30, &[]).is_err());
    assert!(InstructionPacket::write(id(1), 30, &[0; 252]).is_ok());
    assert_eq!(
        InstructionPacket::write(id(1), 30, &[0; 253])
            .unwrap_err()
            .field(),
        Some("instruction_packet_parameter_count")
    );
}

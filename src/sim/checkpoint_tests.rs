//! Tests of the checkpoint format (`checkpoint.rs`): the committed format-1 fixture, the
//! round trip, truncation, corruption and version refusal.

use super::*;

/// A checkpoint written by granlift 0.1.0 before checksums (format 1), of the 20-particle
/// scene `tests/fixtures/checkpoint_format1.ron` after 200 steps.
const FORMAT1: &[u8] = include_bytes!("../../tests/fixtures/checkpoint_format1.bin");

fn radius(s: u8) -> f64 {
    [0.0025, 0.005][s as usize % 2]
}

fn legacy() -> Checkpoint {
    decode(FORMAT1, "v1.bin", &radius).expect("format 1 is read")
}

#[test]
fn format_1_is_read_and_named() {
    let ck = legacy();
    assert_eq!(ck.format, 1);
    assert_eq!(format_of(FORMAT1), Some(1));
    assert_eq!(format_name(1), "format 1 (no checksum)");
    assert_eq!(
        (ck.meta.step, ck.state.n(), ck.state.glued.len()),
        (200, 20, 6)
    );
    // every position is a real one (the fixture's box is 0.03 m wide and the flow low)
    assert!(ck.state.kin.iter().all(|k| k.x.is_finite() && k.x.y < 0.1));
}

#[test]
fn format_2_round_trips_and_ends_with_its_checksum() {
    let ck = legacy();
    let bytes = encode(&ck.meta, &ck.state, &ck.history);
    assert_eq!(format_of(&bytes), Some(VERSION));
    // format 2 is format 1 with the version changed and the SHA-256 appended: the same
    // metadata offset and the same arrays (the metadata JSON itself is re-serialised)
    let meta_len = |b: &[u8]| u64::from_le_bytes(b[18..26].try_into().unwrap()) as usize;
    let (m2, m1) = (meta_len(&bytes), meta_len(FORMAT1));
    assert_eq!(
        &bytes[HEAD_LEN + m2..bytes.len() - SUM_LEN],
        &FORMAT1[HEAD_LEN + m1..]
    );
    assert_eq!(
        &bytes[bytes.len() - SUM_LEN..],
        &sha256(&bytes[..bytes.len() - SUM_LEN])
    );
    let back = decode(&bytes, "v2.bin", &radius).unwrap();
    assert_eq!(back.format, 2);
    assert_eq!(back.state, ck.state);
    assert_eq!(back.history, ck.history);
    // the accumulators (a serde_json::Value) are compared apart; `encode` fills the
    // image counts from the state (none crossed the box here: all zero)
    let blank = |m: &CheckpointMeta| CheckpointMeta {
        observers: serde_json::Value::Null,
        image: vec![],
        ..m.clone()
    };
    assert_eq!(blank(&back.meta), blank(&ck.meta));
    assert_eq!(back.meta.image, vec![0; 2 * ck.state.n()]);
    assert_eq!(
        back.meta.observers["slab"]["samples"],
        ck.meta.observers["slab"]["samples"]
    );
}

#[test]
fn a_truncated_checkpoint_says_so_at_every_length() {
    let ck = legacy();
    let bytes = encode(&ck.meta, &ck.state, &ck.history);
    for cut in [
        0,
        5,
        14,
        20,
        30,
        HEAD_LEN + 100,
        bytes.len() / 2,
        bytes.len() - 1,
    ] {
        let e = decode(&bytes[..cut], "t.bin", &radius).unwrap_err();
        match (cut, &e) {
            (
                _,
                CheckpointError::Truncated {
                    found, expected, ..
                },
            ) => {
                assert_eq!(*found, cut);
                assert!(*expected > cut, "{e}");
            }
            // the metadata itself cut in the middle is not JSON any more
            (_, CheckpointError::Corrupt { .. }) if cut < HEAD_LEN + 1000 => {}
            _ => panic!("cut at {cut}: {e}"),
        }
    }
    // a format-1 file has no checksum, but its length is still checked
    let e = decode(&FORMAT1[..FORMAT1.len() - 7], "t1.bin", &radius).unwrap_err();
    assert!(matches!(e, CheckpointError::Truncated { .. }), "{e}");
}

#[test]
fn any_flipped_byte_is_caught() {
    let ck = legacy();
    let bytes = encode(&ck.meta, &ck.state, &ck.history);
    for k in (MAGIC.len() + 4..bytes.len()).step_by(97) {
        let mut b = bytes.clone();
        b[k] ^= 0x10;
        let e = decode(&b, "f.bin", &radius).unwrap_err();
        assert!(
            matches!(
                e,
                CheckpointError::Corrupt { .. } | CheckpointError::Truncated { .. }
            ),
            "byte {k}: {e}"
        );
    }
}

#[test]
fn an_unknown_version_is_refused_with_both_versions_named() {
    let ck = legacy();
    let mut bytes = encode(&ck.meta, &ck.state, &ck.history);
    bytes[MAGIC.len()..MAGIC.len() + 4].copy_from_slice(&7u32.to_le_bytes());
    let e = decode(&bytes, "v7.bin", &radius).unwrap_err().to_string();
    assert!(
        e.contains("format 7") && e.contains("formats 1 and 2"),
        "{e}"
    );
    let e = decode(b"not a checkpoint at all", "x.bin", &radius).unwrap_err();
    assert!(matches!(e, CheckpointError::Magic { .. }), "{e}");
}

//! Checkpoints: a restart must see exactly what was saved, or refuse loudly.
//!
//! Expected: values come back bit for bit (including -0.0, subnormals, infinities and
//! NaN payloads); a truncated file, a flipped byte, a missing file, a missing item, a
//! foreign format version and inconsistent lengths are each refused with an error
//! naming the file; a failed write leaves the previous checkpoint readable.

use octograin::io::{
    read_checkpoint, tmp_path, write_checkpoint, Checkpoint, IoError, CHECKPOINT_FORMAT_VERSION,
};
use octograin::parallel::Comm;
use std::path::Path;

/// A value no other stored number shares, so its bytes can be found in the file.
const MARKER: f64 = 1234.5678;

fn sample() -> Checkpoint {
    let leaves: Vec<u64> = (0..64u64).map(|i| i * 8 + (1 << 60)).collect();
    let n = leaves.len();
    let mut u: Vec<f64> = (0..n).map(|i| (i as f64 * 0.1).sin() / 3.0).collect();
    u[0] = MARKER;
    u[1] = -0.0;
    u[2] = f64::MIN_POSITIVE / 7.0;
    u[3] = f64::NEG_INFINITY;
    u[4] = f64::from_bits(0x7ff8_0000_dead_beef);
    Checkpoint {
        format_version: CHECKPOINT_FORMAT_VERSION,
        step: 4200,
        time: 0.1 + 0.2,
        domain_roots: [2, 1, 3],
        domain_origin: [-0.5, 0.0, 1e-300],
        root_size: 1.0 / 3.0,
        periodic: [true, false, true],
        leaves,
        fields: vec![
            ("u".into(), u),
            ("p".into(), (0..n).map(|i| -(i as f64) / 7.0).collect()),
        ],
        case_text: "[flow]\nre = 100 # Reynolds, ρ U L / μ\n".into(),
    }
}

use crate::common::Scratch;

const PREFIX: &str = "io_checkpoint";

fn bits(ck: &Checkpoint) -> Vec<u64> {
    let mut v = vec![ck.time.to_bits(), ck.root_size.to_bits()];
    v.extend(ck.domain_origin.iter().map(|x| x.to_bits()));
    for (_, f) in &ck.fields {
        v.extend(f.iter().map(|x| x.to_bits()));
    }
    v
}

fn assert_identical(a: &Checkpoint, b: &Checkpoint) {
    assert_eq!(bits(a), bits(b), "f64 values must round-trip bit for bit");
    assert_eq!(
        (a.format_version, a.step, a.domain_roots, a.periodic),
        (b.format_version, b.step, b.domain_roots, b.periodic)
    );
    assert_eq!(a.leaves, b.leaves);
    assert_eq!(
        a.fields.iter().map(|f| &f.0).collect::<Vec<_>>(),
        b.fields.iter().map(|f| &f.0).collect::<Vec<_>>()
    );
    assert_eq!(a.case_text, b.case_text);
}

fn assert_names_file(err: &IoError, path: &Path) {
    let msg = err.to_string();
    assert!(
        msg.contains(&path.display().to_string()),
        "error must name {}: {msg}",
        path.display()
    );
}

#[test]
fn round_trip_is_bit_identical() {
    let dir = Scratch::new(PREFIX, "roundtrip");
    let path = dir.join("run.ck.h5");
    let ck = sample();
    write_checkpoint(&Comm::Serial, &path, &ck).unwrap();
    assert!(
        !tmp_path(&path).exists(),
        "the tmp file must be renamed away"
    );
    let back = read_checkpoint(&Comm::Serial, &path).unwrap();
    assert_identical(&ck, &back);
    assert_eq!(ck.checksum(), back.checksum());
}

#[test]
fn empty_checkpoint_round_trips() {
    let dir = Scratch::new(PREFIX, "empty");
    let path = dir.join("run.ck.h5");
    let ck = Checkpoint {
        leaves: vec![],
        fields: vec![],
        case_text: String::new(),
        ..sample()
    };
    write_checkpoint(&Comm::Serial, &path, &ck).unwrap();
    assert_identical(&ck, &read_checkpoint(&Comm::Serial, &path).unwrap());
}

#[test]
fn truncated_file_is_refused_naming_the_path() {
    let dir = Scratch::new(PREFIX, "truncated");
    let path = dir.join("run.ck.h5");
    write_checkpoint(&Comm::Serial, &path, &sample()).unwrap();
    let len = std::fs::metadata(&path).unwrap().len();
    std::fs::OpenOptions::new()
        .write(true)
        .open(&path)
        .unwrap()
        .set_len(len / 2)
        .unwrap();
    let err = read_checkpoint(&Comm::Serial, &path).unwrap_err();
    assert!(
        matches!(err, IoError::NotHdf5 { .. } | IoError::Hdf5 { .. }),
        "{err}"
    );
    assert_names_file(&err, &path);
}

#[test]
fn flipped_byte_in_the_data_is_caught_by_the_checksum() {
    let dir = Scratch::new(PREFIX, "flipped");
    let path = dir.join("run.ck.h5");
    write_checkpoint(&Comm::Serial, &path, &sample()).unwrap();
    let mut bytes = std::fs::read(&path).unwrap();
    let marker = MARKER.to_le_bytes();
    let at = bytes
        .windows(8)
        .position(|w| w == marker)
        .expect("field data stored verbatim");
    bytes[at] ^= 0x01; // lowest mantissa bit: still a perfectly plausible number
    std::fs::write(&path, &bytes).unwrap();
    let err = read_checkpoint(&Comm::Serial, &path).unwrap_err();
    assert!(matches!(err, IoError::ChecksumMismatch { .. }), "{err}");
    assert!(
        err.to_string().contains("corrupt: checksum mismatch"),
        "{err}"
    );
    assert_names_file(&err, &path);
}

#[test]
fn missing_file_is_refused() {
    let dir = Scratch::new(PREFIX, "missing");
    let path = dir.join("run.ck.h5");
    let err = read_checkpoint(&Comm::Serial, &path).unwrap_err();
    assert!(matches!(err, IoError::Missing { .. }), "{err}");
    assert_names_file(&err, &path);
}

#[test]
fn file_that_is_not_hdf5_is_refused() {
    let dir = Scratch::new(PREFIX, "text");
    let path = dir.join("run.ck.h5");
    std::fs::write(&path, "this is a case file, not a checkpoint\n").unwrap();
    let err = read_checkpoint(&Comm::Serial, &path).unwrap_err();
    assert!(matches!(err, IoError::NotHdf5 { .. }), "{err}");
    assert_names_file(&err, &path);
}

#[test]
fn failed_write_leaves_the_previous_checkpoint_intact() {
    let dir = Scratch::new(PREFIX, "failed-write");
    let path = dir.join("run.ck.h5");
    let first = sample();
    write_checkpoint(&Comm::Serial, &path, &first).unwrap();
    // A directory squatting on the tmp name makes creating the new file fail.
    std::fs::create_dir(tmp_path(&path)).unwrap();
    let second = Checkpoint {
        step: first.step + 1,
        ..sample()
    };
    let err = write_checkpoint(&Comm::Serial, &path, &second).unwrap_err();
    assert!(err.to_string().contains("run.ck.h5.tmp"), "{err}");
    assert_identical(&first, &read_checkpoint(&Comm::Serial, &path).unwrap());
}

#[test]
fn invalid_checkpoint_is_not_written() {
    let dir = Scratch::new(PREFIX, "invalid");
    let path = dir.join("run.ck.h5");
    let first = sample();
    write_checkpoint(&Comm::Serial, &path, &first).unwrap();
    let mut bad = sample();
    bad.fields[1].1.pop();
    let err = write_checkpoint(&Comm::Serial, &path, &bad).unwrap_err();
    assert!(matches!(err, IoError::Inconsistent { .. }), "{err}");
    assert!(err.to_string().contains("`p`"), "{err}");
    assert_identical(&first, &read_checkpoint(&Comm::Serial, &path).unwrap());
}

/// Write a good checkpoint, then damage it with `edit` through the HDF5 library.
fn edited(name: &str, edit: impl FnOnce(&hdf5::File)) -> IoError {
    let dir = Scratch::new(PREFIX, name);
    let path = dir.join("run.ck.h5");
    write_checkpoint(&Comm::Serial, &path, &sample()).unwrap();
    {
        let f = hdf5::File::open_rw(&path).unwrap();
        edit(&f);
    }
    let err = read_checkpoint(&Comm::Serial, &path).unwrap_err();
    assert_names_file(&err, &path);
    err
}

#[test]
fn missing_dataset_is_named() {
    let err = edited("no-dataset", |f| f.unlink("fields/u").unwrap());
    assert!(
        matches!(&err, IoError::MissingItem { name, .. } if name == "fields/u"),
        "{err}"
    );
    assert!(err.to_string().contains("dataset `fields/u`"), "{err}");
}

#[test]
fn missing_attribute_is_named() {
    let err = edited("no-attr", |f| f.delete_attr("time").unwrap());
    assert!(err.to_string().contains("attribute `time`"), "{err}");
}

#[test]
fn other_format_version_is_refused_naming_the_allowed_ones() {
    let err = edited("version", |f| {
        f.delete_attr("format_version").unwrap();
        f.new_attr_builder()
            .with_data(&[99u32])
            .create("format_version")
            .unwrap();
    });
    assert!(
        matches!(err, IoError::FormatVersion { found: 99, .. }),
        "{err}"
    );
    assert!(err.to_string().contains("allowed: [1]"), "{err}");
}

#[test]
fn field_shorter_than_the_leaves_is_refused() {
    let err = edited("lengths", |f| {
        f.unlink("fields/p").unwrap();
        f.group("fields")
            .unwrap()
            .new_dataset_builder()
            .with_data(&[1.0f64, 2.0])
            .create("p")
            .unwrap();
    });
    assert!(matches!(err, IoError::Inconsistent { .. }), "{err}");
    assert!(
        err.to_string()
            .contains("field `p` has 2 values but there are 64 leaves"),
        "{err}"
    );
}

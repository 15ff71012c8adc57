//! Checkpoint files: a serialized run state, framed so that a damaged file is recognized instead
//! of being half-read.
//!
//! Layout: the 12-byte magic `AEOLIANCKPT\n`, the format version (u32, little endian), the payload
//! length (u64) and its CRC-32 (u32), then the payload (postcard: a compact binary serde format that
//! keeps every `f64` bit for bit, NaN included, which JSON cannot). The file is written atomically
//! (temporary name, then rename), so a run killed while saving leaves the previous checkpoint.

use std::path::Path;

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::{CheckpointError, CheckpointProblem, Error, Result};

/// First bytes of every checkpoint.
pub const MAGIC: &[u8; 12] = b"AEOLIANCKPT\n";
/// Version of the payload layout; files of another version are refused (4: the bed model's state
/// may be a splash bed's, and the DEM's contacts carry rolling springs; 5: the profiles hold q/m
/// per size class and bin; 6: the grains waiting out `bed.rest_time`; 7: a splash bed's grains
/// carry their spins).
pub const FORMAT: u32 = 7;
const HEADER: usize = MAGIC.len() + 4 + 8 + 4;

/// Writes `value` to `path` as a checkpoint, atomically.
pub fn write<T: Serialize>(path: &Path, value: &T) -> Result<()> {
    let payload = postcard::to_allocvec(value).map_err(CheckpointError::Encode)?;
    let mut bytes = Vec::with_capacity(HEADER + payload.len());
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&FORMAT.to_le_bytes());
    bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&crc32fast::hash(&payload).to_le_bytes());
    bytes.extend_from_slice(&payload);
    crate::output::write_atomic(path, |w| w.write_all(&bytes))?;
    Ok(())
}

/// Reads a checkpoint written by [`write()`], with a clear error for a missing, foreign, truncated
/// or corrupted file.
pub fn read<T: DeserializeOwned>(path: &Path) -> Result<T> {
    let bytes = std::fs::read(path).map_err(Error::io("read the checkpoint", path))?;
    let broken = |problem| -> Error {
        CheckpointError::Unusable {
            path: path.to_path_buf(),
            problem,
        }
        .into()
    };
    if bytes.len() < HEADER || &bytes[..MAGIC.len()] != MAGIC {
        return Err(broken(CheckpointProblem::NotACheckpoint));
    }
    let field = |at: usize, n: usize| &bytes[MAGIC.len() + at..MAGIC.len() + at + n];
    let format = u32::from_le_bytes(field(0, 4).try_into().expect("4 bytes"));
    if format != FORMAT {
        return Err(broken(CheckpointProblem::Format {
            found: format,
            expected: FORMAT,
        }));
    }
    let len = u64::from_le_bytes(field(4, 8).try_into().expect("8 bytes")) as usize;
    let crc = u32::from_le_bytes(field(12, 4).try_into().expect("4 bytes"));
    let payload = &bytes[HEADER..];
    if payload.len() != len {
        return Err(broken(CheckpointProblem::Truncated {
            found: payload.len(),
            expected: len,
        }));
    }
    if crc32fast::hash(payload) != crc {
        return Err(broken(CheckpointProblem::Checksum));
    }
    postcard::from_bytes(payload).map_err(|e| broken(CheckpointProblem::Decode(e)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, PartialEq, serde::Serialize, serde::Deserialize)]
    struct Sample {
        x: Vec<f64>,
        name: String,
    }

    #[test]
    fn round_trips_every_bit_and_refuses_damage() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("c.bin");
        let value = Sample {
            x: vec![0.1, f64::NAN, -0.0, 1e-300],
            name: "a".into(),
        };
        write(&path, &value).unwrap();
        let back: Sample = read(&path).unwrap();
        assert_eq!(back.x[0].to_bits(), value.x[0].to_bits());
        assert!(back.x[1].is_nan());
        assert_eq!(back.x[2].to_bits(), (-0.0f64).to_bits());
        // Flip one payload bit: the checksum catches it.
        let mut bytes = std::fs::read(&path).unwrap();
        let last = bytes.len() - 1;
        bytes[last] ^= 1;
        std::fs::write(&path, &bytes).unwrap();
        let problem = |path: &Path| match read::<Sample>(path) {
            Err(Error::Checkpoint(CheckpointError::Unusable { path: p, problem })) => {
                assert_eq!(p, path);
                problem
            }
            other => panic!("not an unusable checkpoint: {:?}", other.err()),
        };
        assert_eq!(problem(&path), CheckpointProblem::Checksum);
        // Truncate it.
        std::fs::write(&path, &bytes[..bytes.len() - 3]).unwrap();
        let e = problem(&path);
        assert!(matches!(e, CheckpointProblem::Truncated { .. }), "{e}");
        assert!(e.to_string().contains("truncated"), "{e}");
        // Another build's format.
        let mut other = bytes.clone();
        other[MAGIC.len()..MAGIC.len() + 4].copy_from_slice(&(FORMAT + 1).to_le_bytes());
        std::fs::write(&path, &other).unwrap();
        assert_eq!(
            problem(&path),
            CheckpointProblem::Format {
                found: FORMAT + 1,
                expected: FORMAT
            }
        );
        // Not a checkpoint at all.
        std::fs::write(&path, b"hello").unwrap();
        assert_eq!(problem(&path), CheckpointProblem::NotACheckpoint);
        // No file: an I/O error naming it.
        let missing = dir.path().join("none.bin");
        match read::<Sample>(&missing) {
            Err(Error::Io { path, source, .. }) => {
                assert_eq!(path, missing);
                assert_eq!(source.kind(), std::io::ErrorKind::NotFound);
            }
            other => panic!("not an I/O error: {:?}", other.err()),
        }
    }
}

//! Output files, written so that a reader never sees half a file: each file is written to a
//! temporary name in the same folder, flushed, and renamed over the final name (an atomic replace on
//! POSIX file systems). An interrupted command leaves the previous version or nothing, never a
//! truncated CSV.

use std::fs::{self, File};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::{Error, Result};

/// An output folder.
#[derive(Clone, Debug)]
pub struct OutDir {
    path: PathBuf,
}

impl OutDir {
    /// Creates the folder (and its parents) if needed, and checks that it can be written.
    pub fn create(path: impl Into<PathBuf>) -> Result<Self> {
        let path = path.into();
        fs::create_dir_all(&path).map_err(Error::io("create the output folder", &path))?;
        // A probe of its own: the tasks of a Slurm array (and the threads of a sweep) open the same
        // folder at once, and a shared probe name let one remove another's (a failed task, seen).
        static PROBES: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        let probe = path.join(format!(
            ".aeolian-write-test.{}.{}",
            std::process::id(),
            PROBES.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
        ));
        File::create_new(&probe)
            .and_then(|_| fs::remove_file(&probe))
            .map_err(Error::io("write in the output folder", &path))?;
        Ok(Self { path })
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The path of a file in the folder.
    pub fn file(&self, name: &str) -> PathBuf {
        self.path.join(name)
    }

    /// A sub-folder, created if needed.
    pub fn sub(&self, name: &str) -> Result<Self> {
        Self::create(self.path.join(name))
    }

    /// Writes `name` atomically with `write` (see the module docs).
    pub fn write_with(
        &self,
        name: &str,
        write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
    ) -> Result<PathBuf> {
        write_atomic(&self.file(name), write)
    }

    /// Writes `name` atomically from bytes.
    pub fn write_bytes(&self, name: &str, bytes: &[u8]) -> Result<PathBuf> {
        self.write_with(name, |w| w.write_all(bytes))
    }

    /// Writes `value` as pretty JSON to `name`, atomically.
    pub fn write_json(&self, name: &str, value: &serde_json::Value) -> Result<PathBuf> {
        self.write_with(name, |w| {
            serde_json::to_writer_pretty(&mut *w, value)?;
            w.write_all(b"\n")
        })
    }

    /// Writes a CSV file atomically: one header line, then the rows `rows` writes.
    pub fn write_csv(
        &self,
        name: &str,
        header: &[&str],
        rows: impl FnOnce(&mut csv::Writer<&mut dyn Write>) -> csv::Result<()>,
    ) -> Result<PathBuf> {
        self.write_with(name, |w| {
            let mut writer = csv::Writer::from_writer(w);
            writer.write_record(header)?;
            rows(&mut writer)?;
            writer.flush()?;
            Ok(())
        })
    }
}

/// Writes `path` through a temporary file in the same folder and renames it into place. What
/// `write` writes is I/O only (a CSV or JSON writer's errors convert to `std::io::Error`), so a
/// failure is an [`Error::Io`] on `path`, whatever step of the write it was.
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<PathBuf> {
    let folder = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .ok_or_else(|| Error::NoFileName {
            path: path.to_path_buf(),
        })?
        .to_string_lossy();
    let temporary = folder.join(format!(".{name}.{}.tmp", std::process::id()));
    let result = (|| -> std::io::Result<()> {
        let file = File::create(&temporary)?;
        let mut out = BufWriter::new(file);
        write(&mut out)?;
        let file = out.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()
    })();
    if let Err(e) = result {
        let _ = fs::remove_file(&temporary);
        return Err(Error::io("write", path)(e));
    }
    fs::rename(&temporary, path).map_err(Error::io("rename the temporary file to", path))?;
    Ok(path.to_path_buf())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn many_processes_or_threads_may_open_the_same_folder_at_once() {
        // The tasks of a Slurm array open the sweep's folder together; with one probe name for all,
        // one task removed another's probe and failed ("cannot write in the output folder").
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("shared");
        std::thread::scope(|s| {
            for _ in 0..8 {
                s.spawn(|| {
                    for _ in 0..200 {
                        OutDir::create(&path).unwrap();
                    }
                });
            }
        });
        // No probe is left behind.
        assert_eq!(fs::read_dir(&path).unwrap().count(), 0);
    }

    #[test]
    fn a_failed_write_leaves_neither_the_file_nor_a_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let out = OutDir::create(dir.path()).unwrap();
        let err = out.write_with("data.csv", |w| {
            w.write_all(b"half a line")?;
            Err(std::io::Error::other("interrupted"))
        });
        assert!(err.is_err());
        let left: Vec<_> = fs::read_dir(dir.path()).unwrap().collect();
        assert!(left.is_empty(), "{left:?}");
    }

    #[test]
    fn a_folder_that_cannot_be_created_is_an_io_error_on_its_path() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("a-file");
        fs::write(&file, b"").unwrap();
        let under = file.join("out");
        match OutDir::create(&under) {
            Err(Error::Io { action, path, .. }) => {
                assert_eq!(action, "create the output folder");
                assert_eq!(path, under);
            }
            other => panic!("not an I/O error: {other:?}"),
        }
    }

    #[test]
    fn a_write_replaces_the_previous_version_whole() {
        let dir = tempfile::tempdir().unwrap();
        let out = OutDir::create(dir.path()).unwrap();
        out.write_bytes("a.txt", b"first").unwrap();
        out.write_bytes("a.txt", b"second").unwrap();
        assert_eq!(fs::read_to_string(out.file("a.txt")).unwrap(), "second");
    }
}

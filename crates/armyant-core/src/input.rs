//! Files in and out: reading an input file whole with a size cap
//! ([`read_text`]), and writing a file atomically ([`write_atomic`]).
//!
//! Scenario, rule and model files are small text files. [`read_text`]
//! refuses what is not a regular file (a FIFO would block for ever,
//! `/dev/zero` would read until memory ran out) and anything larger than
//! its cap, before reading, and reads at most the cap even if the file
//! grows meanwhile.

use std::io::{Read as _, Write as _};
use std::path::Path;

/// The cap of [`read_text`] for scenario, rule and model files: 64 MiB.
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// Reads a regular file of at most `cap` bytes as UTF-8 text. Errors are
/// `std::io::Error`s whose message says what was wrong (not a regular
/// file, too large, not UTF-8); the caller names the path.
pub fn read_text(path: &Path, cap: u64) -> std::io::Result<String> {
    let invalid = |msg: String| std::io::Error::new(std::io::ErrorKind::InvalidInput, msg);
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(invalid("not a regular file".into()));
    }
    if meta.len() > cap {
        return Err(invalid(format!(
            "{} bytes, more than the {cap} bytes an input file may have",
            meta.len()
        )));
    }
    let mut bytes = Vec::with_capacity(usize::try_from(meta.len()).unwrap_or(0));
    std::fs::File::open(path)?
        .take(cap + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > cap {
        return Err(invalid(format!(
            "more than the {cap} bytes an input file may have"
        )));
    }
    String::from_utf8(bytes).map_err(|_| invalid("not UTF-8 text".into()))
}

/// Writes `contents` to `path` atomically: a temporary file in the same
/// folder (made if missing), synced, then renamed over `path`, so a reader
/// sees the old file or the new one, never half of one.
pub fn write_atomic(path: &Path, contents: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    std::fs::create_dir_all(dir)?;
    let name = path
        .file_name()
        .map_or_else(|| "file".into(), |n| n.to_string_lossy().into_owned());
    let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(contents)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_small_text_file_is_read() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.toml");
        std::fs::write(&p, "x = 1\n").unwrap();
        assert_eq!(read_text(&p, 100).unwrap(), "x = 1\n");
    }

    #[test]
    fn large_files_directories_devices_and_binary_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("big");
        std::fs::write(&p, vec![b'a'; 101]).unwrap();
        assert!(
            read_text(&p, 100)
                .unwrap_err()
                .to_string()
                .contains("more than")
        );
        assert!(
            read_text(dir.path(), 100)
                .unwrap_err()
                .to_string()
                .contains("regular")
        );
        let zero = Path::new("/dev/zero");
        if zero.exists() {
            assert!(
                read_text(zero, 100)
                    .unwrap_err()
                    .to_string()
                    .contains("regular")
            );
        }
        std::fs::write(&p, [0xff, 0xfe]).unwrap();
        assert!(
            read_text(&p, 100)
                .unwrap_err()
                .to_string()
                .contains("UTF-8")
        );
    }

    #[test]
    fn an_atomic_write_replaces_the_file_whole_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("sub/a.json");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        assert_eq!(
            std::fs::read_dir(dir.path().join("sub")).unwrap().count(),
            1
        );
    }
}

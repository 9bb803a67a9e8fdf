//! Reading input files within a cap, and writing one output file so that an interrupted run
//! never leaves a truncated file behind (a set of outputs: [`super::output_set`]).

use std::io::{self, Read, Write};
use std::path::Path;

/// A path's extension in lower case (`None` without one, or when it is not UTF-8): what
/// an input's or output's format is told by.
pub(crate) fn extension_of(path: &Path) -> Option<String> {
    path.extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
}

/// Writes `bytes` to `path` atomically: into a temporary file of a unique name in the same
/// folder (made by `tempfile`, so two writers of one path never share it), flushed to disk,
/// then renamed over `path`. A reader sees the old file or the new one, never half. The
/// folder is not synced: a file that must survive a power cut belongs to an
/// [`OutputSet`](super::output_set::OutputSet), whose commit syncs the folders.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let prefix = format!(".{name}.tmp-");
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix);
    // An output gets the mode a plain `File::create` gives it (0666 less the umask), not
    // the temporary file's private 0600.
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    let mut tmp = builder.tempfile_in(dir)?;
    tmp.write_all(bytes)?;
    tmp.as_file().sync_all()?;
    // On error the temporary file is removed when `tmp` drops.
    tmp.persist(path).map(drop).map_err(|e| e.error)
}

/// Flushes a folder's entries to disk (names created, renamed or removed in it), so a
/// rename survives a power cut. A no-op where folders cannot be opened (Windows).
pub fn sync_dir(dir: &Path) -> io::Result<()> {
    #[cfg(unix)]
    {
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        std::fs::File::open(dir)?.sync_all()
    }
    #[cfg(not(unix))]
    {
        let _ = dir;
        Ok(())
    }
}

/// Reads a whole file of at most `max_bytes`, counting what is actually read: the size a
/// file reports is only a hint (devices and pipes report 0), so at most `max_bytes + 1`
/// bytes are read, and one more than the cap is an error. A regular file known to be too
/// large is refused before anything is read. The file is opened and read once, so a pipe
/// (`reach plan <(...)`) works.
pub fn read_capped(path: &Path, max_bytes: u64) -> io::Result<Vec<u8>> {
    let file = std::fs::File::open(path)?;
    let reported = file.metadata()?.len();
    if reported > max_bytes {
        return Err(io::Error::new(
            io::ErrorKind::InvalidData,
            format!("file is {reported} bytes, more than the limit of {max_bytes} bytes"),
        ));
    }
    let mut bytes = Vec::with_capacity(usize::try_from(reported).unwrap_or(0));
    file.take(max_bytes.saturating_add(1))
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max_bytes {
        return Err(io::Error::new(
            io::ErrorKind::InvalidData,
            format!("more than the limit of {max_bytes} bytes"),
        ));
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_at_the_cap_is_read_and_one_byte_more_is_refused() {
        let d = std::env::temp_dir().join(format!("reach-fsutil-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let p = d.join("f");
        std::fs::write(&p, b"12345").unwrap();
        assert_eq!(read_capped(&p, 5).unwrap(), b"12345");
        let e = read_capped(&p, 4).unwrap_err();
        assert_eq!(
            e.to_string(),
            "file is 5 bytes, more than the limit of 4 bytes"
        );
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn an_atomic_write_gets_the_mode_file_create_gives() {
        use std::os::unix::fs::PermissionsExt;
        let d = tempfile::tempdir().unwrap();
        let (a, b) = (d.path().join("a"), d.path().join("b"));
        std::fs::File::create(&a).unwrap();
        write_atomic(&b, b"x").unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&b), mode(&a));
    }

    #[cfg(unix)]
    #[test]
    fn a_device_reporting_size_0_is_capped_by_what_is_read() {
        let e = read_capped(Path::new("/dev/zero"), 1000).unwrap_err();
        assert_eq!(e.to_string(), "more than the limit of 1000 bytes");
        assert!(read_capped(Path::new("/dev/null"), 0).unwrap().is_empty());
    }
}

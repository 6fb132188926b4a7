//! Reading a file that the user, or an archive someone sent, names: a regular file of bounded
//! size, checked before a byte is read. A named pipe would block the read forever, a device
//! (`/dev/zero`) or a huge file would be read without end, and a directory gives an OS error
//! that does not say what was expected.

use std::io::Read;
use std::path::Path;

/// Largest study file (or file it extends): the paper's study is 9 kB.
pub const MAX_STUDY_BYTES: u64 = 1 << 20;

/// Largest archive member read (`results.json`, `manifest.json`, `shard.json`, `units.cbor`):
/// the paper-pem archive's results are 41 MB.
pub const MAX_ARCHIVE_MEMBER_BYTES: u64 = 1 << 30;

/// The bytes of `path` when it is a regular file (symbolic links followed) of at most `limit`
/// bytes; otherwise an error saying what it is.
pub fn read_regular(path: &Path, limit: u64) -> std::io::Result<Vec<u8>> {
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!("not a regular file ({})", kind(&meta.file_type())),
        ));
    }
    let too_large = |len: u64| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!("{len} bytes, more than the {limit} this input may have"),
        )
    };
    if meta.len() > limit {
        return Err(too_large(meta.len()));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(limit + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

/// What a file that is not a regular file is, in words.
fn kind(t: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a named pipe";
        }
        if t.is_char_device() || t.is_block_device() {
            return "a device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() {
        "a directory"
    } else {
        "not a file"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn directories_devices_and_large_files_are_refused_before_reading() {
        let dir = std::env::temp_dir().join(format!("spurlab-file-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let e = read_regular(&dir, 10).unwrap_err();
        assert!(e.to_string().contains("a directory"), "{e}");
        #[cfg(unix)]
        {
            let e = read_regular(Path::new("/dev/zero"), 10).unwrap_err();
            assert!(e.to_string().contains("a device"), "{e}");
        }
        let big = dir.join("big");
        std::fs::write(&big, [b'a'; 11]).unwrap();
        let e = read_regular(&big, 10).unwrap_err();
        assert!(e.to_string().contains("11 bytes"), "{e}");
        assert_eq!(read_regular(&big, 11).unwrap().len(), 11);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

//! Reading a user's file: a size limit before anything is read into memory, and UTF-8 errors
//! that say where the bad byte is. Shared by the scenario and airframe loaders.

use std::io::Read;
use std::path::Path;

/// Why [`read_limited`] refused a file.
#[derive(Debug)]
pub(crate) enum ReadLimitedError {
    /// Opening or reading failed.
    Io(std::io::Error),
    /// The file has more than `limit` bytes.
    TooLarge {
        /// The limit, bytes.
        limit: u64,
    },
}

/// Reads at most `limit` bytes of `path`; a longer file is refused without reading the rest
/// (a FIFO or `/dev/zero` given by mistake ends too).
pub(crate) fn read_limited(path: &Path, limit: u64) -> Result<Vec<u8>, ReadLimitedError> {
    let file = std::fs::File::open(path).map_err(ReadLimitedError::Io)?;
    let mut bytes = Vec::new();
    file.take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(ReadLimitedError::Io)?;
    if bytes.len() as u64 > limit {
        return Err(ReadLimitedError::TooLarge { limit });
    }
    Ok(bytes)
}

/// The bytes as text, or the 1-based line and column of the first byte that is not UTF-8 with
/// a message saying so.
pub(crate) fn utf8_or_line(bytes: Vec<u8>) -> Result<String, (u32, u32, String)> {
    String::from_utf8(bytes).map_err(|e| {
        let valid = e.utf8_error().valid_up_to();
        let upto = &e.as_bytes()[..valid];
        let line = 1 + upto.iter().filter(|&&b| b == b'\n').count();
        let line_start = upto.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        // Column in characters of the valid text before the bad byte, 1-based.
        let column = 1 + String::from_utf8_lossy(&upto[line_start..]).chars().count();
        (
            u32::try_from(line).unwrap_or(u32::MAX),
            u32::try_from(column).unwrap_or(u32::MAX),
            format!("not valid UTF-8 (byte offset {valid})"),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_byte_is_located() {
        let (line, column, message) = utf8_or_line(b"a = 1\nbc\xffd\n".to_vec()).unwrap_err();
        assert_eq!((line, column), (2, 3));
        assert!(message.contains("byte offset 8"), "{message}");
    }

    #[test]
    fn long_files_are_refused_at_the_limit() -> std::io::Result<()> {
        let dir = tempfile::tempdir()?;
        let path = dir.path().join("f");
        std::fs::write(&path, b"12345")?;
        assert!(matches!(read_limited(&path, 5), Ok(b) if b.len() == 5));
        assert!(matches!(
            read_limited(&path, 4),
            Err(ReadLimitedError::TooLarge { limit: 4 })
        ));
        Ok(())
    }
}

//! The library file: a one-line header naming the format, the body's length and its
//! checksum, then the body (JSON). A reader refuses another format, a body of another length
//! (a truncated file) and a body whose checksum differs (a changed file).

use super::{Library, LibraryError};

/// The format tag of this version of the library file.
pub const LIBRARY_FORMAT: &str = "reachbot-library/1";

/// FNV-1a, 64 bits (Fowler, Noll and Vo; offset basis 0xcbf29ce484222325, prime
/// 0x100000001b3): detects accidental change and truncation, not a deliberate forgery.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The file's bytes: `reachbot-library/1 bytes=N fnv1a64=HEX\n` then the body.
pub(super) fn encode(lib: &Library) -> Vec<u8> {
    let mut body = serde_json::to_string(lib).expect("a library serialises");
    body.push('\n');
    let mut out = format!(
        "{LIBRARY_FORMAT} bytes={} fnv1a64={:016x}\n",
        body.len(),
        fnv1a64(body.as_bytes())
    )
    .into_bytes();
    out.extend_from_slice(body.as_bytes());
    out
}

/// Reads the file's bytes back; `origin` names it in errors.
pub(super) fn decode(bytes: &[u8], origin: &str) -> Result<Library, LibraryError> {
    let bad = |message: String| LibraryError::File {
        path: origin.to_string(),
        message,
    };
    let nl = bytes
        .iter()
        .position(|&b| b == b'\n')
        .ok_or_else(|| bad(format!("no header line: not a {LIBRARY_FORMAT} file")))?;
    let header = std::str::from_utf8(&bytes[..nl]).map_err(|_| {
        bad(format!(
            "the header is not text: not a {LIBRARY_FORMAT} file"
        ))
    })?;
    let mut parts = header.split(' ');
    let format = parts.next().unwrap_or_default();
    if format != LIBRARY_FORMAT {
        return Err(bad(format!(
            "format is {:?}; this tool reads {LIBRARY_FORMAT:?}",
            format.chars().take(40).collect::<String>()
        )));
    }
    let field = |p: Option<&str>, key: &str| {
        p.and_then(|s| s.strip_prefix(key))
            .map(str::to_string)
            .ok_or_else(|| bad(format!("the header has no `{key}` field")))
    };
    let len: usize = field(parts.next(), "bytes=")?
        .parse()
        .map_err(|_| bad("the header's `bytes=` is not a number".into()))?;
    let sum = u64::from_str_radix(&field(parts.next(), "fnv1a64=")?, 16)
        .map_err(|_| bad("the header's `fnv1a64=` is not 16 hex digits".into()))?;
    let body = &bytes[nl + 1..];
    if body.len() != len {
        return Err(bad(format!(
            "the body is {} bytes, the header says {len}: the file is truncated or was changed",
            body.len()
        )));
    }
    let got = fnv1a64(body);
    if got != sum {
        return Err(bad(format!(
            "checksum mismatch (header {sum:016x}, body {got:016x}): the file was changed"
        )));
    }
    serde_json::from_slice(body).map_err(|e| bad(format!("the body does not parse: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a64_reference_values() {
        // The published test vectors of FNV-1a 64.
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
    }
}

//! OMG CDR (XCDR1, "plain CDR"), the payload format of ROS 2 messages on
//! every RMW, rmw_zenoh included.
//!
//! A payload is a 4-byte encapsulation header — `00 01 00 00` for
//! little-endian CDR, `00 00 00 00` for big-endian — then the message's
//! fields in declaration order, each primitive aligned to its own size
//! (at most 8) counted from the first byte *after* the header. Strings are
//! a `u32` length that counts a terminating NUL, the bytes, then the NUL;
//! sequences are a `u32` element count then the elements; fixed arrays
//! (`float64[36]`) are the elements alone.
//!
//! armyant writes little-endian and reads both. The reader never panics and
//! never allocates more than the payload can hold: a truncated payload, a
//! length past the end, a string without its NUL or not UTF-8, or an unknown
//! header is a [`CdrError`].

/// Why a payload could not be decoded.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CdrError {
    /// Fewer than 4 bytes: no encapsulation header.
    #[error("payload of {0} bytes has no 4-byte CDR encapsulation header")]
    NoHeader(usize),
    /// The header names a representation other than plain CDR (BE or LE).
    #[error("unsupported CDR encapsulation {0:02x} {1:02x} (want 00 01 or 00 00)")]
    Encapsulation(u8, u8),
    /// The payload ended inside a field.
    #[error("payload ends at byte {len} while reading {what} at byte {at}")]
    Truncated {
        /// What was being read.
        what: &'static str,
        /// Offset of the read (from the start of the payload).
        at: usize,
        /// Payload length.
        len: usize,
    },
    /// A string without its terminating NUL.
    #[error("string at byte {0} is not NUL-terminated")]
    Unterminated(usize),
    /// A string that is not UTF-8.
    #[error("string at byte {0} is not UTF-8")]
    NotUtf8(usize),
    /// A declared size over the largest armyant accepts.
    #[error("{what} of {size} elements is over the limit of {max}")]
    TooLarge {
        /// What was being read.
        what: &'static str,
        /// The declared size.
        size: u64,
        /// The limit.
        max: u64,
    },
    /// Bytes left over after the last field.
    #[error("{0} bytes left after the last field")]
    Trailing(usize),
}

/// Writes a little-endian CDR payload, header included.
#[derive(Debug, Clone)]
pub struct CdrWriter {
    buf: Vec<u8>,
}

impl Default for CdrWriter {
    fn default() -> Self {
        Self::new()
    }
}

impl CdrWriter {
    /// An empty payload holding only the little-endian header.
    pub fn new() -> Self {
        Self {
            buf: vec![0x00, 0x01, 0x00, 0x00],
        }
    }

    fn align(&mut self, n: usize) {
        let body = self.buf.len() - 4;
        let pad = (n - body % n) % n;
        self.buf.resize(self.buf.len() + pad, 0);
    }

    /// A `uint8`.
    pub fn u8(&mut self, v: u8) {
        self.buf.push(v);
    }

    /// A `string`: length counting the NUL, bytes, NUL.
    pub fn string(&mut self, s: &str) {
        self.u32(s.len() as u32 + 1);
        self.buf.extend_from_slice(s.as_bytes());
        self.buf.push(0);
    }

    /// A `float32[]` sequence.
    pub fn f32_seq(&mut self, v: &[f32]) {
        self.u32(v.len() as u32);
        for &x in v {
            self.f32(x);
        }
    }

    /// A `uint8[]` sequence: its count, then the bytes.
    pub fn u8_seq(&mut self, v: &[u8]) {
        self.u32(v.len() as u32);
        self.buf.extend_from_slice(v);
    }

    /// The payload.
    pub fn finish(self) -> Vec<u8> {
        self.buf
    }
}

/// Reads a CDR payload of either byte order.
#[derive(Debug, Clone)]
pub struct CdrReader<'a> {
    buf: &'a [u8],
    pos: usize,
    little: bool,
}

impl<'a> CdrReader<'a> {
    /// Checks the encapsulation header and starts after it.
    pub fn new(buf: &'a [u8]) -> Result<Self, CdrError> {
        if buf.len() < 4 {
            return Err(CdrError::NoHeader(buf.len()));
        }
        let little = match (buf[0], buf[1]) {
            (0x00, 0x01) => true,
            (0x00, 0x00) => false,
            (a, b) => return Err(CdrError::Encapsulation(a, b)),
        };
        Ok(Self {
            buf,
            pos: 4,
            little,
        })
    }

    fn align(&mut self, n: usize) {
        let body = self.pos - 4;
        self.pos += (n - body % n) % n;
    }

    fn take<const N: usize>(&mut self, what: &'static str) -> Result<[u8; N], CdrError> {
        self.align(N.min(8));
        let end = self.pos.checked_add(N).filter(|&e| e <= self.buf.len());
        let Some(end) = end else {
            return Err(CdrError::Truncated {
                what,
                at: self.pos,
                len: self.buf.len(),
            });
        };
        let mut out = [0u8; N];
        out.copy_from_slice(&self.buf[self.pos..end]);
        self.pos = end;
        Ok(out)
    }

    /// A `uint8`.
    pub fn u8(&mut self) -> Result<u8, CdrError> {
        Ok(self.take::<1>("uint8")?[0])
    }

    /// A `string` (a zero length is read as the empty string).
    pub fn string(&mut self) -> Result<String, CdrError> {
        let n = self.u32()? as usize;
        let at = self.pos;
        if n > self.buf.len() - self.pos {
            return Err(CdrError::Truncated {
                what: "string",
                at,
                len: self.buf.len(),
            });
        }
        if n == 0 {
            return Ok(String::new());
        }
        let bytes = &self.buf[at..at + n];
        self.pos += n;
        let Some((&0, text)) = bytes.split_last() else {
            return Err(CdrError::Unterminated(at));
        };
        String::from_utf8(text.to_vec()).map_err(|_| CdrError::NotUtf8(at))
    }

    /// A `float32[]` sequence; its count is checked against the bytes left
    /// before anything is allocated.
    pub fn f32_seq(&mut self) -> Result<Vec<f32>, CdrError> {
        let n = self.u32()? as usize;
        if n > (self.buf.len() - self.pos) / 4 {
            return Err(CdrError::Truncated {
                what: "float32[] sequence",
                at: self.pos,
                len: self.buf.len(),
            });
        }
        (0..n).map(|_| self.f32()).collect()
    }

    /// A `uint8[]` sequence; its count is checked against the bytes left
    /// before anything is allocated.
    pub fn u8_seq(&mut self) -> Result<Vec<u8>, CdrError> {
        let n = self.u32()? as usize;
        if n > self.buf.len() - self.pos {
            return Err(CdrError::Truncated {
                what: "uint8[] sequence",
                at: self.pos,
                len: self.buf.len(),
            });
        }
        let out = self.buf[self.pos..self.pos + n].to_vec();
        self.pos += n;
        Ok(out)
    }

    /// Bytes not read yet.
    pub fn remaining(&self) -> usize {
        self.buf.len().saturating_sub(self.pos)
    }

    /// Fails on anything but up to 3 bytes of padding after the last field
    /// (some writers pad the payload to a multiple of 4).
    pub fn finish(self) -> Result<(), CdrError> {
        match self.remaining() {
            n if n <= 3 && self.buf[self.pos..].iter().all(|&b| b == 0) => Ok(()),
            n => Err(CdrError::Trailing(n)),
        }
    }
}

/// The fixed-size primitives, each aligned to its own size: a
/// [`CdrWriter`] and a [`CdrReader`] method per type, named after it (the
/// string names the CDR type in errors).
macro_rules! primitives {
    ($($(#[$doc:meta])* $t:ident $name:literal;)*) => {
        impl CdrWriter {
            $(
                $(#[$doc])*
                pub fn $t(&mut self, v: $t) {
                    self.align(size_of::<$t>());
                    self.buf.extend_from_slice(&v.to_le_bytes());
                }
            )*
        }

        impl CdrReader<'_> {
            $(
                $(#[$doc])*
                pub fn $t(&mut self) -> Result<$t, CdrError> {
                    let b = self.take::<{ size_of::<$t>() }>($name)?;
                    Ok(if self.little {
                        $t::from_le_bytes(b)
                    } else {
                        $t::from_be_bytes(b)
                    })
                }
            )*
        }
    };
}

primitives! {
    /// An `int32`.
    i32 "int32";
    /// A `uint32`.
    u32 "uint32";
    /// A `float32`.
    f32 "float32";
    /// A `float64`.
    f64 "float64";
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn alignment_counts_from_after_the_header() {
        let mut w = CdrWriter::new();
        w.u8(7);
        w.f64(1.0);
        let b = w.finish();
        // header, one byte, 7 bytes of padding, then the double.
        assert_eq!(b.len(), 4 + 8 + 8);
        assert_eq!(&b[..5], &[0, 1, 0, 0, 7]);
        assert_eq!(&b[12..], &1.0f64.to_le_bytes());
        let mut r = CdrReader::new(&b).unwrap();
        assert_eq!(r.u8().unwrap(), 7);
        assert_eq!(r.f64().unwrap(), 1.0);
        r.finish().unwrap();
    }

    #[test]
    fn strings_carry_their_nul() {
        let mut w = CdrWriter::new();
        w.string("laser");
        let b = w.finish();
        assert_eq!(&b[4..8], &6u32.to_le_bytes());
        assert_eq!(&b[8..], b"laser\0");
        assert_eq!(CdrReader::new(&b).unwrap().string().unwrap(), "laser");
    }

    #[test]
    fn big_endian_payloads_are_read_too() {
        let mut b = vec![0, 0, 0, 0];
        b.extend_from_slice(&2.5f64.to_be_bytes());
        assert_eq!(CdrReader::new(&b).unwrap().f64().unwrap(), 2.5);
    }

    #[test]
    fn hostile_lengths_are_errors_not_allocations() {
        let mut b = vec![0, 1, 0, 0];
        b.extend_from_slice(&u32::MAX.to_le_bytes());
        assert!(matches!(
            CdrReader::new(&b).unwrap().f32_seq(),
            Err(CdrError::Truncated { .. })
        ));
        assert!(matches!(
            CdrReader::new(&b).unwrap().string(),
            Err(CdrError::Truncated { .. })
        ));
        assert!(matches!(
            CdrReader::new(&[1, 2]),
            Err(CdrError::NoHeader(2))
        ));
        assert!(matches!(
            CdrReader::new(&[7, 7, 0, 0]),
            Err(CdrError::Encapsulation(7, 7))
        ));
    }

    #[test]
    fn a_string_without_nul_is_refused() {
        let mut b = vec![0, 1, 0, 0];
        b.extend_from_slice(&2u32.to_le_bytes());
        b.extend_from_slice(b"ab");
        assert_eq!(
            CdrReader::new(&b).unwrap().string(),
            Err(CdrError::Unterminated(8))
        );
    }
}

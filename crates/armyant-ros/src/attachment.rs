//! The attachment rmw_zenoh (Jazzy and later) puts on every published
//! sample, and without which its subscribers drop the sample.
//!
//! 33 bytes in zenoh-ext serialisation: the sequence number (`i64`, LE),
//! the source timestamp (`i64` ns since the Unix epoch, LE), then the
//! publisher's 16-byte GID as a length-prefixed byte sequence (`0x10`, the
//! LEB128 length 16, then the bytes). Source: `rmw_zenoh_cpp`'s
//! `AttachmentData::serialize_to_zbytes` (serialises the three fields in
//! that order with `zenoh::ext::Serializer`); the layout is checked in
//! `python/tests/test_ros_fake_robot.py` against the `eclipse-zenoh`
//! package's own `zenoh.ext.z_serialize`.

/// Size of a publisher GID (`RMW_GID_STORAGE_SIZE`).
pub const GID_LEN: usize = 16;

/// Length of an encoded attachment.
pub const ATTACHMENT_LEN: usize = 8 + 8 + 1 + GID_LEN;

/// One sample's attachment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Attachment {
    /// Per-publisher sequence number, from 1.
    pub sequence_number: i64,
    /// When the sample was published (ns since the Unix epoch).
    pub source_timestamp: i64,
    /// The publisher's GID.
    pub source_gid: [u8; GID_LEN],
}

/// Why an attachment could not be read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "attachment of {len} bytes is not rmw_zenoh's (want {ATTACHMENT_LEN}: i64, i64, 0x10, 16 bytes)"
)]
pub struct AttachmentError {
    /// Its length.
    pub len: usize,
}

impl Attachment {
    /// The 33 bytes.
    pub fn encode(&self) -> [u8; ATTACHMENT_LEN] {
        let mut out = [0u8; ATTACHMENT_LEN];
        out[..8].copy_from_slice(&self.sequence_number.to_le_bytes());
        out[8..16].copy_from_slice(&self.source_timestamp.to_le_bytes());
        out[16] = GID_LEN as u8;
        out[17..].copy_from_slice(&self.source_gid);
        out
    }

    /// Reads the 33 bytes.
    pub fn decode(bytes: &[u8]) -> Result<Attachment, AttachmentError> {
        let err = AttachmentError { len: bytes.len() };
        if bytes.len() != ATTACHMENT_LEN || bytes[16] != GID_LEN as u8 {
            return Err(err);
        }
        let i64_at = |i: usize| {
            let mut b = [0u8; 8];
            b.copy_from_slice(&bytes[i..i + 8]);
            i64::from_le_bytes(b)
        };
        let mut gid = [0u8; GID_LEN];
        gid.copy_from_slice(&bytes[17..]);
        Ok(Attachment {
            sequence_number: i64_at(0),
            source_timestamp: i64_at(8),
            source_gid: gid,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thirty_three_bytes_round_trip() {
        let a = Attachment {
            sequence_number: 1,
            source_timestamp: 2,
            source_gid: std::array::from_fn(|i| i as u8),
        };
        let b = a.encode();
        assert_eq!(b.len(), 33);
        assert_eq!(&b[..9], &[1, 0, 0, 0, 0, 0, 0, 0, 2]);
        assert_eq!(b[16], 0x10);
        assert_eq!(Attachment::decode(&b), Ok(a));
        assert!(Attachment::decode(&b[..32]).is_err());
        let mut bad = b;
        bad[16] = 3;
        assert!(Attachment::decode(&bad).is_err());
    }
}

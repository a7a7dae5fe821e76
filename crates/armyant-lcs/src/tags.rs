//! [`TagLayout`]: reserved bit positions that mark where a message came from
//! or where a posting goes (SPEC §1 "Tags").

use crate::condition::{Symbol, Ternary};
use crate::error::LcsError;
use crate::message::Message;
use serde::{Deserialize, Serialize};

/// Where tag bits sit in a message and which tag values mean what.
///
/// `positions[j]` is a bit position counted from the left; `sensor[j]`,
/// `internal[j]` and `effector[j]` are the tag bit at that position for a
/// sensor message, an internal (board) posting and an effector (output)
/// posting. Tag columns of every classifier are invariant under the genetic
/// operators.
///
/// An empty layout (no positions) is allowed: then no posting counts as an
/// effector posting unless
/// [`all_postings_to_output`](crate::LcsParams::all_postings_to_output) is set.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TagLayout {
    /// Tag bit positions, counted from the left.
    pub positions: Vec<usize>,
    /// Tag value of a sensor message.
    pub sensor: Vec<bool>,
    /// Tag value of an internal posting (goes to the board).
    pub internal: Vec<bool>,
    /// Tag value of an effector posting (goes to the output interface).
    pub effector: Vec<bool>,
}

/// What a message's tag bits say it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TagKind {
    /// Carries the sensor tag.
    Sensor,
    /// Carries the internal tag.
    Internal,
    /// Carries the effector tag.
    Effector,
    /// Carries none of them (or the layout is empty).
    Untagged,
}

impl TagLayout {
    /// The empty layout: no tag bits.
    pub fn none() -> TagLayout {
        TagLayout::default()
    }

    /// The SPIE animat's layout, armyant's choice: the seed's Figure 3 only
    /// says the two leftmost bits are reserved tags, so armyant fixes
    /// positions `[0, 1]` with sensor `01`, internal `10`, effector `11`.
    pub fn animat() -> TagLayout {
        TagLayout {
            positions: vec![0, 1],
            sensor: vec![false, true],
            internal: vec![true, false],
            effector: vec![true, true],
        }
    }

    /// True when there are no tag bits.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// Checks the layout against a message length `l`.
    pub fn validate(&self, message_len: usize) -> Result<(), LcsError> {
        for (i, &p) in self.positions.iter().enumerate() {
            if p >= message_len {
                return Err(LcsError::TagPositionOutOfRange {
                    position: p,
                    message_len,
                });
            }
            if self.positions[..i].contains(&p) {
                return Err(LcsError::TagPositionDuplicated(p));
            }
        }
        for (which, v) in [
            ("sensor", &self.sensor),
            ("internal", &self.internal),
            ("effector", &self.effector),
        ] {
            if v.len() != self.positions.len() {
                return Err(LcsError::TagValueLength {
                    which,
                    expected: self.positions.len(),
                    found: v.len(),
                });
            }
        }
        if !self.is_empty() && (self.effector == self.sensor || self.effector == self.internal) {
            return Err(LcsError::EffectorTagNotDistinct);
        }
        Ok(())
    }

    /// True when `m` carries `tag` at the tag positions (false for an empty
    /// layout, or when a position lies outside `m`).
    pub fn carries(&self, m: &Message, tag: &[bool]) -> bool {
        !self.is_empty()
            && self
                .positions
                .iter()
                .zip(tag)
                .all(|(&p, &b)| p < m.len() && m.get(p) == b)
    }

    /// What `m`'s tag bits say it is (effector is checked first).
    pub fn kind(&self, m: &Message) -> TagKind {
        if self.carries(m, &self.effector) {
            TagKind::Effector
        } else if self.carries(m, &self.internal) {
            TagKind::Internal
        } else if self.carries(m, &self.sensor) {
            TagKind::Sensor
        } else {
            TagKind::Untagged
        }
    }

    /// Writes `tag` into the tag columns of a word.
    pub fn stamp(&self, word: &mut Ternary, tag: &[bool]) {
        for (&p, &b) in self.positions.iter().zip(tag) {
            if p < word.len() {
                word.set(p, Symbol::from_bit(b));
            }
        }
    }

    /// Writes `tag` into the tag bits of a message.
    pub fn stamp_message(&self, m: &mut Message, tag: &[bool]) {
        for (&p, &b) in self.positions.iter().zip(tag) {
            if p < m.len() {
                m.set(p, b);
            }
        }
    }

    /// A mask of length `message_len`: `true` at tag columns.
    pub fn protected_columns(&self, message_len: usize) -> Vec<bool> {
        let mut mask = vec![false; message_len];
        for &p in &self.positions {
            if let Some(x) = mask.get_mut(p) {
                *x = true;
            }
        }
        mask
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_animat_layout_recognises_its_three_tags() {
        let t = TagLayout::animat();
        assert_eq!(t.kind(&"010000".parse().unwrap()), TagKind::Sensor);
        assert_eq!(t.kind(&"100000".parse().unwrap()), TagKind::Internal);
        assert_eq!(t.kind(&"110000".parse().unwrap()), TagKind::Effector);
        assert_eq!(t.kind(&"000000".parse().unwrap()), TagKind::Untagged);
    }

    #[test]
    fn an_empty_layout_marks_nothing_as_effector() {
        let t = TagLayout::none();
        assert_eq!(t.kind(&"11".parse().unwrap()), TagKind::Untagged);
        assert!(t.validate(2).is_ok());
    }
}

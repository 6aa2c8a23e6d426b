//! Link fault counters and sequence-number tracking, the same at both ends.

use crate::frame::FrameError;

/// Link counters; each saturates at `u32::MAX`, never wraps.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LinkStats {
    /// Valid frames received.
    pub frames: u32,
    /// Frames dropped for a broken COBS encoding.
    pub cobs_errors: u32,
    /// Frames dropped for a bad CRC.
    pub crc_errors: u32,
    /// Frames dropped for a wrong length: too short or too long for a frame,
    /// or a payload length that does not fit the message.
    pub length_errors: u32,
    /// Frames with a valid CRC and length but another version, an unknown
    /// kind or a field out of range.
    pub malformed: u32,
    /// Frames lost, from gaps in the sequence numbers.
    pub lost_frames: u32,
    /// Frames older than the last one accepted (dropped), and `Samples`
    /// behind the sample index already reached (dropped).
    pub out_of_order: u32,
    /// Repeats of the last frame accepted (not applied again).
    pub duplicates: u32,
    /// Gaps in the sample index (each handed on as a gap).
    pub sample_gaps: u32,
    /// Receive overruns (bytes lost by the UART, or samples lost by a full
    /// queue), as reported by the platform.
    pub overruns: u32,
}

pub(crate) fn bump(c: &mut u32, n: u32) {
    *c = c.saturating_add(n);
}

impl LinkStats {
    /// Counts a dropped frame.
    pub fn record_frame_error(&mut self, e: FrameError) {
        match e {
            FrameError::Cobs => bump(&mut self.cobs_errors, 1),
            FrameError::Crc => bump(&mut self.crc_errors, 1),
            FrameError::TooLong | FrameError::TooShort => bump(&mut self.length_errors, 1),
        }
    }

    /// Counts the outcome of a sequence check.
    pub fn record_seq(&mut self, check: SeqCheck) {
        match check {
            SeqCheck::First | SeqCheck::InOrder => {}
            SeqCheck::Gap(n) => bump(&mut self.lost_frames, u32::from(n)),
            SeqCheck::Duplicate => bump(&mut self.duplicates, 1),
            SeqCheck::Stale => bump(&mut self.out_of_order, 1),
        }
    }

    /// Counts `n` overruns.
    pub fn record_overruns(&mut self, n: u32) {
        bump(&mut self.overruns, n);
    }

    pub(crate) fn record_frame(&mut self) {
        bump(&mut self.frames, 1);
    }

    pub(crate) fn record_sample_gap(&mut self) {
        bump(&mut self.sample_gaps, 1);
    }

    pub(crate) fn record_stale_samples(&mut self) {
        bump(&mut self.out_of_order, 1);
    }

    /// Frames received but dropped as corrupt or invalid.
    pub fn corrupt(&self) -> u32 {
        self.cobs_errors
            .saturating_add(self.crc_errors)
            .saturating_add(self.length_errors)
            .saturating_add(self.malformed)
    }

    /// Every fault counted (corrupt, lost, out of order, duplicate, sample
    /// gaps, overruns).
    pub fn faults(&self) -> u32 {
        self.corrupt()
            .saturating_add(self.lost_frames)
            .saturating_add(self.out_of_order)
            .saturating_add(self.duplicates)
            .saturating_add(self.sample_gaps)
            .saturating_add(self.overruns)
    }
}

/// Where a received sequence number stands against the last one accepted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SeqCheck {
    /// The first frame seen: accepted.
    First,
    /// The next one: accepted.
    InOrder,
    /// Ahead by one more than the next: this many frames were lost; accepted.
    Gap(u16),
    /// The same as the last one accepted: a repeat, not applied again.
    Duplicate,
    /// Older than the last one accepted: out of order, dropped.
    Stale,
}

impl SeqCheck {
    /// Whether the frame is new and is to be applied.
    pub fn accepted(self) -> bool {
        matches!(self, SeqCheck::First | SeqCheck::InOrder | SeqCheck::Gap(_))
    }
}

/// Tracks a sender's `u16` sequence numbers with serial-number arithmetic
/// (RFC 1982): up to 32767 ahead is a gap, up to 32768 behind is stale.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SeqTracker {
    last: Option<u16>,
}

impl SeqTracker {
    /// A tracker that has seen nothing.
    pub const fn new() -> Self {
        Self { last: None }
    }

    /// Forgets the last sequence number; the next one is accepted as first.
    pub fn reset(&mut self) {
        self.last = None;
    }

    /// Restarts at `seq` (as if it had just been accepted).
    pub fn restart_at(&mut self, seq: u16) {
        self.last = Some(seq);
    }

    /// The last sequence number accepted.
    pub fn last(&self) -> Option<u16> {
        self.last
    }

    /// Checks `seq`, and accepts it when it is new.
    pub fn check(&mut self, seq: u16) -> SeqCheck {
        let Some(last) = self.last else {
            self.last = Some(seq);
            return SeqCheck::First;
        };
        if seq == last {
            return SeqCheck::Duplicate;
        }
        let ahead = seq.wrapping_sub(last.wrapping_add(1));
        if ahead < 0x8000 {
            self.last = Some(seq);
            if ahead == 0 {
                SeqCheck::InOrder
            } else {
                SeqCheck::Gap(ahead)
            }
        } else {
            SeqCheck::Stale
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sequence_checks_with_wrap() {
        let mut t = SeqTracker::new();
        assert_eq!(t.check(0xFFFE), SeqCheck::First);
        assert_eq!(t.check(0xFFFF), SeqCheck::InOrder);
        assert_eq!(t.check(0xFFFF), SeqCheck::Duplicate);
        assert_eq!(t.check(0x0000), SeqCheck::InOrder);
        assert_eq!(t.check(0x0003), SeqCheck::Gap(2));
        assert_eq!(t.check(0x0001), SeqCheck::Stale);
        assert_eq!(t.check(0xFFF0), SeqCheck::Stale);
        assert_eq!(t.check(0x0004), SeqCheck::InOrder);
        assert_eq!(t.last(), Some(4));
    }
}

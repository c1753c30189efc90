//! Annex-B NAL unit splitting for a byte stream that arrives in arbitrary pieces.
//!
//! Hand-written because openh264's `NalParser` panics when its very first feed is a single byte
//! and holds every NAL unit until the next start code arrives; a live stream needs both fixed.
//! Start codes may be 3 (`00 00 01`) or 4 (`00 00 00 01`) bytes and may be split across pushes;
//! bytes before the first start code are junk and are counted, not kept.

use std::collections::VecDeque;

/// The 4-byte start code every [`Nal`] carries in front of its payload, so that a NAL (or a run
/// of them) can go to a decoder as it is.
pub const START_CODE: [u8; 4] = [0, 0, 0, 1];

/// NAL unit types the pipeline cares about (H.264 table 7-1).
pub mod nal_type {
    /// Coded slice of a non-IDR picture (P or I slice).
    pub const SLICE: u8 = 1;
    /// Coded slice of an IDR picture: decoding can (re)start here.
    pub const IDR: u8 = 5;
    /// Supplemental enhancement information.
    pub const SEI: u8 = 6;
    /// Sequence parameter set.
    pub const SPS: u8 = 7;
    /// Picture parameter set.
    pub const PPS: u8 = 8;
    /// Access unit delimiter.
    pub const AUD: u8 = 9;
}

/// One NAL unit: a 4-byte start code followed by the payload (header byte first), with trailing
/// zero bytes removed (they belong to the byte stream, not to the unit).
#[derive(Clone, PartialEq, Eq)]
pub struct Nal {
    bytes: Vec<u8>,
}

impl Nal {
    /// Wraps a payload (without start code) as a NAL unit.
    pub fn from_payload(payload: &[u8]) -> Nal {
        let mut bytes = Vec::with_capacity(payload.len() + 4);
        bytes.extend_from_slice(&START_CODE);
        bytes.extend_from_slice(payload);
        Nal { bytes }
    }

    /// Start code and payload, ready for a decoder.
    pub fn annex_b(&self) -> &[u8] {
        &self.bytes
    }

    /// The unit without its start code (header byte first).
    pub fn payload(&self) -> &[u8] {
        &self.bytes[4..]
    }

    /// `nal_unit_type` (0..32); 0 for an empty unit.
    pub fn nal_type(&self) -> u8 {
        self.payload().first().map_or(0, |h| h & 0x1f)
    }

    /// A coded slice (types 1 to 5): part of a picture.
    pub fn is_vcl(&self) -> bool {
        (1..=5).contains(&self.nal_type())
    }

    /// True when this slice starts a new picture (`first_mb_in_slice == 0`, whose exp-Golomb code
    /// is the single bit `1`). Used to find picture boundaries from start codes alone.
    pub fn is_first_slice(&self) -> bool {
        is_first_slice(self.payload())
    }

    /// Consumes the unit, returning start code and payload.
    pub fn into_annex_b(self) -> Vec<u8> {
        self.bytes
    }
}

impl std::fmt::Debug for Nal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Nal(type {}, {} bytes)",
            self.nal_type(),
            self.payload().len()
        )
    }
}

/// [`Nal::is_first_slice`] on the first bytes of a payload.
pub fn is_first_slice(payload: &[u8]) -> bool {
    matches!(payload, [h, b, ..] if (1..=5).contains(&(h & 0x1f)) && b & 0x80 != 0)
}

/// Counters that tell how clean the stream was.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SplitterStats {
    /// Bytes pushed in total.
    pub bytes_in: u64,
    /// NAL units handed out.
    pub nals_out: u64,
    /// Bytes thrown away: before the first start code, after a reset, or in an oversized unit.
    pub junk_bytes: u64,
    /// Units dropped because they grew beyond the size limit (a broken stream, not real video).
    pub oversized: u64,
    /// Units that were empty (two start codes in a row), skipped.
    pub empty: u64,
}

/// Splits an Annex-B byte stream into NAL units, whatever the size of the pieces pushed.
///
/// A unit is complete when the next start code arrives, or when the caller knows the stream
/// paused at a unit boundary and calls [`NalSplitter::finish`] (the Tello frame rule does this).
#[derive(Debug)]
pub struct NalSplitter {
    /// Bytes of the unit being collected (after its start code), or junk while `in_nal` is false
    /// (only the last two bytes matter then).
    buf: Vec<u8>,
    /// Number of leading bytes of `buf` already searched for a start code.
    scanned: usize,
    in_nal: bool,
    max_nal: usize,
    /// The current unit overflowed `max_nal`: discard until the next start code.
    discarding: bool,
    out: VecDeque<Nal>,
    stats: SplitterStats,
}

impl Default for NalSplitter {
    fn default() -> Self {
        Self::new()
    }
}

impl NalSplitter {
    /// A key frame at 960×720 is about 35 KB; 4 MiB bounds memory on a broken stream.
    pub const DEFAULT_MAX_NAL: usize = 4 << 20;

    /// A splitter with the default unit size limit.
    pub fn new() -> Self {
        Self::with_max_nal(Self::DEFAULT_MAX_NAL)
    }

    /// A splitter that drops units larger than `max_nal` bytes.
    pub fn with_max_nal(max_nal: usize) -> Self {
        NalSplitter {
            buf: Vec::with_capacity(64 * 1024),
            scanned: 0,
            in_nal: false,
            max_nal: max_nal.max(16),
            discarding: false,
            out: VecDeque::new(),
            stats: SplitterStats::default(),
        }
    }

    /// Adds the next piece of the stream (any length, including 0).
    pub fn push(&mut self, data: &[u8]) {
        self.stats.bytes_in += data.len() as u64;
        self.buf.extend_from_slice(data);
        self.scan();
    }

    /// Declares that the stream is at a unit boundary (a Tello frame ended, or the file ended):
    /// the unit being collected is complete. The next bytes must begin with a start code;
    /// anything before it is junk.
    pub fn finish(&mut self) {
        if self.in_nal {
            let len = self.buf.len();
            self.emit(len);
        } else {
            self.stats.junk_bytes += self.buf.len() as u64;
        }
        self.buf.clear();
        self.scanned = 0;
        self.in_nal = false;
        self.discarding = false;
    }

    /// Forgets everything pending (for example after the source was restarted).
    pub fn reset(&mut self) {
        self.stats.junk_bytes += self.buf.len() as u64;
        self.buf.clear();
        self.scanned = 0;
        self.in_nal = false;
        self.discarding = false;
        self.out.clear();
    }

    /// The next complete unit, in stream order.
    pub fn pop(&mut self) -> Option<Nal> {
        self.out.pop_front()
    }

    /// Number of complete units waiting to be popped.
    pub fn ready(&self) -> usize {
        self.out.len()
    }

    /// Bytes held for the unit not yet complete.
    pub fn pending_bytes(&self) -> usize {
        self.buf.len()
    }

    /// The first bytes of the unit being collected (its header), once a start code has been seen;
    /// lets a caller know what comes next before the unit is complete.
    pub fn pending_head(&self) -> Option<&[u8]> {
        (self.in_nal && !self.discarding && !self.buf.is_empty())
            .then(|| &self.buf[..self.buf.len().min(2)])
    }

    /// Whether a unit has begun (a start code was seen) and is not yet complete.
    pub fn in_unit(&self) -> bool {
        self.in_nal
    }

    pub fn stats(&self) -> SplitterStats {
        self.stats
    }

    fn scan(&mut self) {
        // A start code is `00 00 01`; resume two bytes back so codes split across pushes are found.
        let mut i = self.scanned.max(2);
        while i < self.buf.len() {
            // Fast path: look for the next 0x01 byte preceded by two zeros.
            match self.buf[i..].iter().position(|&b| b == 1) {
                None => break,
                Some(off) => i += off,
            }
            if self.buf[i - 1] == 0 && self.buf[i - 2] == 0 {
                // Start code ends at i; the previous unit (if any) ends before the zeros.
                if self.in_nal {
                    self.emit(i - 2);
                } else {
                    // Zeros just before the code belong to it (4-byte form), not to the junk.
                    let junk = self.buf[..i - 2]
                        .iter()
                        .rposition(|&b| b != 0)
                        .map_or(0, |p| p + 1);
                    self.stats.junk_bytes += junk as u64;
                }
                self.buf.drain(..=i);
                self.in_nal = true;
                self.discarding = false;
                i = 2;
                continue;
            }
            i += 1;
        }
        // Outside a unit only a trailing run of zeros can matter (the start of a start code
        // split across pushes); inside an overflowing unit the same holds.
        if !self.in_nal || self.discarding || self.buf.len() > self.max_nal {
            if self.in_nal && !self.discarding {
                self.stats.oversized += 1;
                self.discarding = true;
            }
            let zeros = self.buf.iter().rev().take_while(|&&b| b == 0).count();
            let keep = zeros.min(3);
            self.stats.junk_bytes += (self.buf.len() - zeros) as u64;
            let cut = self.buf.len() - keep;
            self.buf.drain(..cut);
        }
        self.scanned = self.buf.len();
    }

    /// Emits `buf[..end]` as a unit (trailing zeros removed) unless it is empty or discarded.
    fn emit(&mut self, end: usize) {
        if self.discarding {
            self.stats.junk_bytes += end as u64;
            return;
        }
        let mut e = end;
        while e > 0 && self.buf[e - 1] == 0 {
            e -= 1;
        }
        if e == 0 {
            self.stats.empty += 1;
            return;
        }
        self.out.push_back(Nal::from_payload(&self.buf[..e]));
        self.stats.nals_out += 1;
    }
}

/// Splits a complete in-memory Annex-B stream into its units.
pub fn split_all(stream: &[u8]) -> Vec<Nal> {
    let mut s = NalSplitter::new();
    s.push(stream);
    s.finish();
    std::iter::from_fn(|| s.pop()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn payloads(s: &mut NalSplitter) -> Vec<Vec<u8>> {
        std::iter::from_fn(|| s.pop())
            .map(|n| n.payload().to_vec())
            .collect()
    }

    #[test]
    fn splits_three_and_four_byte_start_codes_and_skips_leading_junk() {
        let stream = [
            9, 9, 0, 0, 0, 1, 0x67, 1, 2, 0, 0, 1, 0x68, 3, 0, 0, 0, 1, 0x65, 4, 5,
        ];
        let mut s = NalSplitter::new();
        s.push(&stream);
        // The last unit is not complete until the stream says so.
        assert_eq!(payloads(&mut s), vec![vec![0x67, 1, 2], vec![0x68, 3]]);
        s.finish();
        assert_eq!(payloads(&mut s), vec![vec![0x65, 4, 5]]);
        assert_eq!(s.stats().junk_bytes, 2);
    }

    #[test]
    fn single_byte_feeds_give_the_same_units() {
        let stream = [
            0, 0, 1, 0x67, 7, 0, 0, 0, 1, 0x68, 8, 0, 0, 1, 0x41, 0x9a, 0,
        ];
        let mut whole = NalSplitter::new();
        whole.push(&stream);
        whole.finish();
        let mut bytewise = NalSplitter::new();
        for b in stream {
            bytewise.push(&[b]);
        }
        bytewise.finish();
        let a = payloads(&mut whole);
        assert_eq!(a.len(), 3);
        assert_eq!(a, payloads(&mut bytewise));
        assert_eq!(a[2], vec![0x41, 0x9a], "trailing zero removed");
    }

    #[test]
    fn first_slice_flag_reads_first_mb_in_slice() {
        assert!(Nal::from_payload(&[0x65, 0x88]).is_first_slice());
        assert!(!Nal::from_payload(&[0x65, 0x48]).is_first_slice());
        assert!(!Nal::from_payload(&[0x67, 0x88]).is_first_slice());
    }

    #[test]
    fn oversized_units_are_dropped_and_the_stream_recovers() {
        let mut s = NalSplitter::with_max_nal(32);
        s.push(&[0, 0, 1, 0x41]);
        s.push(&[0xaa; 100]);
        s.push(&[0, 0, 1, 0x41, 1]);
        s.finish();
        assert_eq!(payloads(&mut s), vec![vec![0x41, 1]]);
        assert_eq!(s.stats().oversized, 1);
    }
}

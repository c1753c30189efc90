//! Annex-B NAL unit splitting for a byte stream that arrives in arbitrary pieces.
//!
//! The start-code state machine is h264-reader's [`AnnexBReader`] (used by RTSP clients; with
//! what is built around it, 2.7× fewer instructions than the splitter this module had, see
//! docs/video.md). Around it, what
//! a live stream from the network needs: a size limit per unit, units handed out the moment the
//! stream says they are complete ([`NalSplitter::finish`], the Tello frame rule), the head of a
//! unit before it is complete, and counters. Start codes may be 3 (`00 00 01`) or 4
//! (`00 00 00 01`) bytes and may be split across pushes; bytes before the first start code are
//! junk and are counted, not kept. (openh264's own `NalParser` was no option: it panics when its
//! very first feed is a single byte and holds every unit until the next start code arrives.)

use std::collections::VecDeque;

use h264_reader::annexb::AnnexBReader;
use h264_reader::push::NalFragmentHandler;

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
    /// Bytes thrown away: non-zero bytes outside any unit (before the first start code, or
    /// after [`NalSplitter::finish`] until the next one), and every byte of a unit dropped by
    /// [`NalSplitter::reset`] or for its size. Zero padding between units is not junk.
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
pub struct NalSplitter {
    reader: AnnexBReader<Units>,
    /// Non-zero bytes pushed: with [`Units::nonzero_in_units`] and the start codes, what tells
    /// junk apart from padding without a second scan for start codes.
    nonzero_in: u64,
}

/// What [`AnnexBReader`] hands its pieces of units to.
struct Units {
    /// The unit being collected, start code first; empty between units.
    cur: Vec<u8>,
    max_nal: usize,
    /// The current unit overflowed `max_nal` (or was reset): drop the rest of it.
    discarding: bool,
    out: VecDeque<Nal>,
    /// Units begun (each had a start code, whose `01` byte is not junk).
    started: u64,
    /// Non-zero bytes that went into units, kept or dropped.
    nonzero_in_units: u64,
    /// Bytes of dropped units (all of them junk, zeros too).
    dropped: u64,
    stats: SplitterStats,
}

/// Non-zero bytes, counted in 64-byte blocks with a byte-wide sum the compiler vectorises
/// (a plain `filter().count()` cost 3 instructions a byte, more than finding the start codes).
fn nonzero(bytes: &[u8]) -> u64 {
    let blocks = bytes.chunks_exact(64);
    let rest = blocks.remainder().iter().filter(|&&b| b != 0).count() as u64;
    blocks
        .map(|b| b.iter().fold(0u8, |n, &x| n + (x != 0) as u8) as u64)
        .sum::<u64>()
        + rest
}

impl NalFragmentHandler for Units {
    fn nal_fragment(&mut self, bufs: &[&[u8]], end: bool) {
        if self.cur.is_empty() && !self.discarding && (!bufs.is_empty() || end) {
            self.started += 1;
            self.cur.extend_from_slice(&START_CODE);
        }
        for b in bufs {
            self.nonzero_in_units += nonzero(b);
            if self.discarding {
                self.dropped += b.len() as u64;
            } else if self.cur.len() - START_CODE.len() + b.len() > self.max_nal {
                self.stats.oversized += 1;
                self.dropped += (self.cur.len() - START_CODE.len() + b.len()) as u64;
                self.cur.clear();
                self.discarding = true;
            } else {
                self.cur.extend_from_slice(b);
            }
        }
        if end {
            if self.discarding {
                self.discarding = false;
            } else {
                self.emit();
            }
        }
    }
}

impl Units {
    /// Hands out the collected unit, trailing zeros removed (they belong to the byte stream).
    fn emit(&mut self) {
        let mut bytes = std::mem::take(&mut self.cur);
        while bytes.len() > START_CODE.len() && bytes.last() == Some(&0) {
            bytes.pop();
        }
        if bytes.len() == START_CODE.len() {
            self.stats.empty += 1;
            return;
        }
        self.out.push_back(Nal { bytes });
        self.stats.nals_out += 1;
    }
}

impl Default for NalSplitter {
    fn default() -> Self {
        Self::new()
    }
}

impl std::fmt::Debug for NalSplitter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let u = self.reader.fragment_handler_ref();
        f.debug_struct("NalSplitter")
            .field("pending_bytes", &self.pending_bytes())
            .field("ready", &u.out.len())
            .field("max_nal", &u.max_nal)
            .field("stats", &self.stats())
            .finish()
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
            reader: AnnexBReader::for_fragment_handler(Units {
                cur: Vec::new(),
                max_nal: max_nal.max(16),
                discarding: false,
                out: VecDeque::new(),
                started: 0,
                nonzero_in_units: 0,
                dropped: 0,
                stats: SplitterStats::default(),
            }),
            nonzero_in: 0,
        }
    }

    fn units(&mut self) -> &mut Units {
        self.reader.fragment_handler_mut()
    }

    /// Adds the next piece of the stream (any length, including 0).
    pub fn push(&mut self, data: &[u8]) {
        self.nonzero_in += nonzero(data);
        self.units().stats.bytes_in += data.len() as u64;
        self.reader.push(data);
    }

    /// Declares that the stream is at a unit boundary (a Tello frame ended, or the file ended):
    /// the unit being collected is complete. The next bytes must begin with a start code;
    /// anything before it is junk.
    pub fn finish(&mut self) {
        self.reader.reset();
        self.units().discarding = false;
    }

    /// Forgets everything pending (for example after the source was restarted).
    pub fn reset(&mut self) {
        let u = self.units();
        if !u.cur.is_empty() {
            u.dropped += (u.cur.len() - START_CODE.len()) as u64;
            u.cur.clear();
        }
        u.discarding = true;
        u.out.clear();
        self.reader.reset();
        self.units().discarding = false;
    }

    /// The next complete unit, in stream order.
    pub fn pop(&mut self) -> Option<Nal> {
        self.units().out.pop_front()
    }

    /// Number of complete units waiting to be popped.
    pub fn ready(&self) -> usize {
        self.reader.fragment_handler_ref().out.len()
    }

    /// Bytes held for the unit not yet complete.
    pub fn pending_bytes(&self) -> usize {
        let u = self.reader.fragment_handler_ref();
        u.cur.len().saturating_sub(START_CODE.len())
    }

    /// The first bytes of the unit being collected (its header), once its first byte has
    /// arrived; lets a caller know what comes next before the unit is complete.
    pub fn pending_head(&self) -> Option<&[u8]> {
        let u = self.reader.fragment_handler_ref();
        let p = u.cur.get(START_CODE.len()..)?;
        (!p.is_empty()).then(|| &p[..p.len().min(2)])
    }

    /// Whether a unit has begun (a start code and at least one byte of it were seen) and is
    /// not yet complete.
    pub fn in_unit(&self) -> bool {
        let u = self.reader.fragment_handler_ref();
        !u.cur.is_empty() || u.discarding
    }

    /// Counters so far, for logs and the end-of-run report.
    pub fn stats(&self) -> SplitterStats {
        let u = self.reader.fragment_handler_ref();
        // Non-zero bytes outside units, less each start code's `01`, are junk.
        let outside = self
            .nonzero_in
            .saturating_sub(u.nonzero_in_units + u.started);
        SplitterStats {
            junk_bytes: outside + u.dropped,
            ..u.stats
        }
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
    fn junk_after_a_frame_boundary_is_counted_and_padding_is_not() {
        let mut s = NalSplitter::new();
        s.push(&[0, 0, 0, 1, 0x41, 0x9a, 7]);
        s.finish(); // the Tello's short datagram: the unit is complete
        assert_eq!(payloads(&mut s), vec![vec![0x41, 0x9a, 7]]);
        // A lost datagram: the next one starts inside a unit (junk), then a start code.
        s.push(&[0x33, 0, 0x44, 0x55, 0, 0, 0, 0, 1, 0x65, 0x88]);
        s.push(&[0, 0, 0, 0]); // padding
        s.finish();
        assert_eq!(payloads(&mut s), vec![vec![0x65, 0x88]]);
        assert_eq!(s.stats().junk_bytes, 3, "0x33, 0x44 and 0x55");
        assert_eq!(s.stats().nals_out, 2);
        // reset drops the unit being collected, as junk.
        s.push(&[0, 0, 1, 0x41, 1, 2]);
        s.reset();
        s.finish();
        assert_eq!(s.pop(), None);
        assert_eq!(s.stats().junk_bytes, 6);
    }

    #[test]
    fn the_head_of_a_unit_is_known_before_it_is_complete() {
        let mut s = NalSplitter::new();
        s.push(&[0, 0, 0, 1]);
        assert_eq!(s.pending_head(), None);
        s.push(&[0x65]);
        assert_eq!(s.pending_head(), Some(&[0x65][..]));
        s.push(&[0x88, 1, 2]);
        assert_eq!(s.pending_head(), Some(&[0x65, 0x88][..]));
        assert!(s.in_unit());
        assert_eq!(s.ready(), 0);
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

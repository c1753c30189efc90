//! Access units from Tello datagrams: the 1460-byte rule first, start codes as the fallback.
//!
//! The Tello splits each frame into datagrams of at most 1460 bytes and the datagram that ends a
//! frame is shorter. Trusting that rule hands a complete picture to the decoder the moment its
//! last datagram arrives, with no frame of latency spent waiting for the next start code. When
//! the rule is broken (a frame whose size is an exact multiple of 1460, a lost last datagram, a
//! different sender), picture boundaries are found from the NAL units themselves: a parameter
//! set, delimiter or first slice of a new picture closes the previous one.

use std::collections::VecDeque;
use std::time::Instant;

use super::nal::{is_first_slice, nal_type, Nal, NalSplitter, SplitterStats};

/// The Tello's datagram size: a shorter datagram ends a frame.
pub const TELLO_DATAGRAM: usize = 1460;

/// Largest access unit kept (2 MiB; a 960×720 key frame is about 35 KB). Anything on the
/// drone's Wi-Fi can send to the video port, and a stream of SEI units or continuation slices
/// never closes a unit: past this the unit is dropped and counted, and so is the rest of it.
pub const MAX_ACCESS_UNIT: usize = 2 << 20;

/// How an access unit was known to be complete.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Boundary {
    /// A datagram shorter than the full size ended it (the fast path).
    ShortDatagram,
    /// The next picture's first NAL unit arrived (the fallback).
    StartCode,
    /// The stream ended.
    EndOfStream,
}

/// One coded picture with the parameter sets that came just before it.
#[derive(Debug, Clone)]
pub struct AccessUnit {
    /// The NAL units in stream order, each with its start code.
    pub nals: Vec<Nal>,
    /// When the datagram (or chunk) that completed the unit arrived: the start of the
    /// frame-to-command latency the pilot measures.
    pub arrived: Instant,
    /// How the unit was known to be complete: the fallback's share says whether the datagram rule
    /// holds for a sender.
    pub boundary: Boundary,
}

impl AccessUnit {
    /// The whole unit as one Annex-B buffer, as openh264 wants it.
    pub fn to_annex_b(&self) -> Vec<u8> {
        let mut v = Vec::with_capacity(self.nals.iter().map(|n| n.annex_b().len()).sum());
        for n in &self.nals {
            v.extend_from_slice(n.annex_b());
        }
        v
    }

    /// Whether decoding can start here (the unit holds an IDR slice).
    pub fn is_idr(&self) -> bool {
        self.nals.iter().any(|n| n.nal_type() == nal_type::IDR)
    }

    /// Whether the unit holds a coded picture at all.
    pub fn has_picture(&self) -> bool {
        self.nals.iter().any(Nal::is_vcl)
    }
}

/// Counters for the assembler and its splitter.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct AssemblerStats {
    /// Datagrams (or file chunks) fed in.
    pub datagrams: u64,
    /// Datagrams with no payload, ignored.
    pub empty_datagrams: u64,
    /// Datagrams longer than the configured size (the rule cannot apply to them).
    pub oversized_datagrams: u64,
    /// Access units handed out.
    pub units_out: u64,
    /// Units closed by the datagram rule.
    pub by_short_datagram: u64,
    /// Units closed by start codes because the rule did not (fallback).
    pub by_start_code: u64,
    /// Units dropped because they grew past [`MAX_ACCESS_UNIT`].
    pub oversized_units: u64,
    /// Bytes of NAL units thrown away with them.
    pub oversized_bytes: u64,
    /// The Annex-B splitter's own counters.
    pub splitter: SplitterStats,
}

/// Turns datagrams (or file chunks) into access units.
#[derive(Debug)]
pub struct FrameAssembler {
    splitter: NalSplitter,
    /// Full datagram size; `None` for byte streams (files), where only start codes count.
    datagram_size: Option<usize>,
    current: Vec<Nal>,
    /// Bytes held in `current`.
    current_bytes: usize,
    /// The unit being collected overflowed: its remaining NAL units are dropped until the next
    /// one that begins a unit.
    overflowed: bool,
    out: VecDeque<AccessUnit>,
    stats: AssemblerStats,
}

impl FrameAssembler {
    /// Assembler for the Tello's video datagrams (1460 bytes).
    pub fn tello() -> Self {
        Self::with_datagram_size(TELLO_DATAGRAM)
    }

    /// Assembler for a sender whose full datagrams are `size` bytes.
    pub fn with_datagram_size(size: usize) -> Self {
        FrameAssembler {
            // No single NAL unit may exceed the unit cap either.
            splitter: NalSplitter::with_max_nal(MAX_ACCESS_UNIT),
            datagram_size: Some(size.max(1)),
            current: Vec::new(),
            current_bytes: 0,
            overflowed: false,
            out: VecDeque::new(),
            stats: AssemblerStats::default(),
        }
    }

    /// Assembler for a byte stream without datagram boundaries (an `.h264` file).
    pub fn stream() -> Self {
        FrameAssembler {
            datagram_size: None,
            ..Self::tello()
        }
    }

    /// Feeds one datagram; complete units become available from [`FrameAssembler::pop`].
    pub fn push_datagram(&mut self, data: &[u8], arrived: Instant) {
        self.stats.datagrams += 1;
        if data.is_empty() {
            self.stats.empty_datagrams += 1;
            return;
        }
        self.splitter.push(data);
        self.collect(arrived);
        match self.datagram_size {
            Some(size) if data.len() < size => {
                // The rule: this datagram ended a frame, so its last NAL unit is complete.
                self.splitter.finish();
                self.collect(arrived);
                self.close_if_picture(arrived, Boundary::ShortDatagram);
            }
            Some(size) if data.len() > size => self.stats.oversized_datagrams += 1,
            _ => {}
        }
    }

    /// Feeds a piece of a byte stream with no datagram meaning.
    pub fn push_bytes(&mut self, data: &[u8], arrived: Instant) {
        self.splitter.push(data);
        self.collect(arrived);
    }

    /// Ends the stream: whatever is pending becomes the last unit.
    pub fn finish(&mut self, arrived: Instant) {
        self.splitter.finish();
        self.collect(arrived);
        if !self.current.is_empty() {
            self.close(arrived, Boundary::EndOfStream);
        }
    }

    /// The next complete access unit.
    pub fn pop(&mut self) -> Option<AccessUnit> {
        self.out.pop_front()
    }

    /// Drains every complete unit.
    pub fn drain(&mut self) -> impl Iterator<Item = AccessUnit> + '_ {
        self.out.drain(..)
    }

    /// Counters so far, for logs and the end-of-run report.
    pub fn stats(&self) -> AssemblerStats {
        AssemblerStats {
            splitter: self.splitter.stats(),
            ..self.stats
        }
    }

    /// Forgets pending data (for example when a stream restarts).
    pub fn reset(&mut self) {
        self.splitter.reset();
        self.current.clear();
        self.current_bytes = 0;
        self.overflowed = false;
        self.out.clear();
    }

    /// Bytes held for the unit not yet complete (never more than [`MAX_ACCESS_UNIT`]) and in
    /// the splitter.
    pub fn pending_bytes(&self) -> usize {
        self.current_bytes + self.splitter.pending_bytes()
    }

    fn collect(&mut self, arrived: Instant) {
        while let Some(nal) = self.splitter.pop() {
            if self.overflowed {
                if !begins_unit(nal.payload()) {
                    self.stats.oversized_bytes += nal.annex_b().len() as u64;
                    continue;
                }
                self.overflowed = false;
            }
            if self.starts_new_unit(nal.payload()) {
                self.close(arrived, Boundary::StartCode);
            }
            let len = nal.annex_b().len();
            if self.current_bytes + len > MAX_ACCESS_UNIT {
                self.stats.oversized_units += 1;
                self.stats.oversized_bytes += (self.current_bytes + len) as u64;
                tracing::warn!(
                    "video: an access unit grew past {} MiB: dropped (is something else sending to the video port?)",
                    MAX_ACCESS_UNIT >> 20
                );
                self.current.clear();
                self.current_bytes = 0;
                self.overflowed = true;
                continue;
            }
            self.current_bytes += len;
            self.current.push(nal);
        }
        // The header of the next unit is enough to know the picture before it is complete:
        // no need to wait for the whole next NAL unit.
        if let Some(head) = self.splitter.pending_head() {
            if head.len() >= 2 && self.starts_new_unit(head) {
                self.close(arrived, Boundary::StartCode);
            }
        }
    }

    /// H.264 7.4.1.2.3, reduced to what a Baseline/Main stream needs: after a picture's slices,
    /// a delimiter, SEI, parameter set or first slice of another picture begins the next unit.
    fn starts_new_unit(&self, head: &[u8]) -> bool {
        let Some(&h) = head.first() else {
            return false;
        };
        if !self.current.iter().any(Nal::is_vcl) {
            return false;
        }
        match h & 0x1f {
            nal_type::AUD | nal_type::SEI | nal_type::SPS | nal_type::PPS => true,
            14..=18 => true,
            _ => is_first_slice(head),
        }
    }

    fn close_if_picture(&mut self, arrived: Instant, boundary: Boundary) {
        // Parameter sets arrive in their own short datagrams: keep them for the picture after.
        if self.current.iter().any(Nal::is_vcl) {
            self.close(arrived, boundary);
        }
    }

    fn close(&mut self, arrived: Instant, boundary: Boundary) {
        let nals = std::mem::take(&mut self.current);
        self.current_bytes = 0;
        match boundary {
            Boundary::ShortDatagram => self.stats.by_short_datagram += 1,
            Boundary::StartCode => self.stats.by_start_code += 1,
            Boundary::EndOfStream => {}
        }
        self.stats.units_out += 1;
        self.out.push_back(AccessUnit {
            nals,
            arrived,
            boundary,
        });
    }
}

/// A NAL unit that can only begin an access unit: a delimiter, parameter set or the first
/// slice of a picture (an SEI or a continuation slice cannot).
fn begins_unit(payload: &[u8]) -> bool {
    match payload.first().map(|h| h & 0x1f) {
        Some(nal_type::AUD | nal_type::SPS | nal_type::PPS) => true,
        _ => is_first_slice(payload),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nal(bytes: &[u8]) -> Vec<u8> {
        let mut v = vec![0, 0, 0, 1];
        v.extend_from_slice(bytes);
        v
    }

    #[test]
    fn short_datagrams_close_pictures_and_parameter_sets_join_the_next_one() {
        let t = Instant::now();
        let mut a = FrameAssembler::with_datagram_size(8);
        a.push_datagram(&nal(&[0x67, 1]), t); // SPS, short
        a.push_datagram(&nal(&[0x68, 2]), t); // PPS, short
        assert!(a.pop().is_none(), "parameter sets wait for their picture");
        let idr = nal(&[0x65, 0x88, 3, 4, 5, 6, 7, 8]); // 12 bytes: 8 + 4
        a.push_datagram(&idr[..8], t);
        assert!(a.pop().is_none());
        a.push_datagram(&idr[8..], t);
        let u = a.pop().expect("unit closed by the short datagram");
        assert_eq!(u.boundary, Boundary::ShortDatagram);
        assert!(u.is_idr());
        let types: Vec<u8> = u.nals.iter().map(Nal::nal_type).collect();
        assert_eq!(types, vec![7, 8, 5]);
    }

    #[test]
    fn start_codes_close_pictures_when_the_rule_is_broken() {
        let t = Instant::now();
        let mut a = FrameAssembler::with_datagram_size(4);
        // Every datagram is exactly full size, so the rule never fires.
        let mut stream = nal(&[0x41, 0x80, 1, 2]);
        stream.extend(nal(&[0x41, 0x80, 3, 4]));
        for c in stream.chunks(4) {
            a.push_datagram(c, t);
        }
        let u = a
            .pop()
            .expect("first picture closed by the second's first slice");
        assert_eq!(u.boundary, Boundary::StartCode);
        assert_eq!(u.nals[0].payload(), &[0x41, 0x80, 1, 2]);
        assert!(a.pop().is_none());
        a.finish(t);
        assert_eq!(a.pop().unwrap().boundary, Boundary::EndOfStream);
    }

    /// 200 MB of continuation slices (and then of SEI units) in full-size datagrams never close
    /// a unit: memory stays under the cap, the overflow is counted, and the stream recovers at
    /// the next picture.
    #[test]
    fn the_unit_cap_holds_against_200_mb_of_junk() {
        let t = Instant::now();
        let mut a = FrameAssembler::tello();
        // A first slice opens a picture, then continuation slices (first_mb_in_slice != 0).
        let mut first = nal(&[0x41, 0x80]);
        first.resize(TELLO_DATAGRAM, 0x55);
        a.push_datagram(&first, t);
        let mut cont = nal(&[0x41, 0x40]);
        cont.resize(TELLO_DATAGRAM, 0x55);
        let mut sei = nal(&[0x06, 0x05]);
        sei.resize(TELLO_DATAGRAM, 0x66);
        let total = 200_000_000usize;
        let n = total / TELLO_DATAGRAM;
        let mut max_pending = 0;
        for i in 0..n {
            a.push_datagram(if i < n / 2 { &cont } else { &sei }, t);
            if i % 1000 == 0 {
                max_pending = max_pending.max(a.pending_bytes());
            }
            assert!(a.pop().is_none(), "nothing complete came out of junk");
        }
        let st = a.stats();
        assert!(
            max_pending <= MAX_ACCESS_UNIT + TELLO_DATAGRAM,
            "pending {max_pending}"
        );
        assert_eq!(st.datagrams as usize, n + 1);
        assert!(st.oversized_units >= 1, "{st:?}");
        assert!(
            st.oversized_bytes as usize >= total - 2 * MAX_ACCESS_UNIT,
            "the junk was dropped and counted: {st:?}"
        );
        // A real picture afterwards still comes through.
        a.push_datagram(&nal(&[0x67, 1]), t);
        a.push_datagram(&nal(&[0x68, 2]), t);
        a.push_datagram(&nal(&[0x65, 0x88, 3, 4]), t);
        let u = a.pop().expect("the stream recovered");
        assert!(u.is_idr());
        assert!(u.to_annex_b().len() < 100);
    }
}

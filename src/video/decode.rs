//! openh264 decoding to grayscale frames, with the bookkeeping a lossy live stream needs.
//!
//! Only the luma plane is used (markers are black and white), copied row by row out of
//! openh264's strided buffer (stride 1024 for a 960-wide picture); no RGB conversion.
//!
//! Robustness rules, because openh264 is C++ and its input comes from the network:
//! - decoding starts at the first IDR picture once an SPS and a PPS have been seen;
//! - only well-formed NAL units of the types a Baseline/Main stream needs (slices, SPS, PPS) are
//!   fed; SEI, delimiters and unknown types are dropped;
//! - each SPS is parsed here first: unsupported profiles give [`VideoError::UnsupportedProfile`]
//!   (High too, unless [`DecoderOptions::allow_high_profile`]: openh264 would decode it without
//!   complaint, so the check has to be ours), malformed ones (absurd sizes, truncated) are dropped;
//! - when a picture fails to decode (a lost datagram), later pictures are dropped until the next
//!   IDR, so every frame handed out decoded cleanly.
//!
//! B-frames (Main and High streams from files, never the Tello's) come out of openh264 in display
//! order, later than they go in: openh264 holds pictures until the ones shown before them have
//! been decoded. A held picture is not a failure, and [`Decoder::flush`] hands out what is still
//! held at the end of a stream. Live decoding asks openh264 to hand each picture out at once
//! (no frame of latency) until the stream shows a B slice, then drops pictures until the next
//! IDR and reorders from there (at most one group of pictures, once); files are decoded for
//! display order from the start ([`DecoderOptions::display_order`]). openh264's B pictures are
//! not always FFmpeg's to the pixel (a few pixels per picture on x264 clips, docs/video.md).

use image::GrayImage;
use openh264::decoder::{DecodeOptions, Flush};

use super::assemble::AccessUnit;
use super::nal::{nal_type, split_all, Nal, START_CODE};
use super::sps::{parse_sps, SpsInfo};
use super::VideoError;

/// Decoder choices.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct DecoderOptions {
    /// Also decode 8-bit 4:2:0 High-profile streams (default: refuse them with
    /// [`VideoError::UnsupportedProfile`]). openh264 0.9 decoded the x264 High clip in testdata/
    /// bit-exactly (same luma as ffmpeg); the Tello itself sends Main, so this is opt-in.
    pub allow_high_profile: bool,
    /// Let openh264 hold pictures until they can be handed out in display order, from the first
    /// picture on (files: B-frames in the right order, at the cost of one picture of delay on
    /// Main streams, which openh264 buffers even without B-frames). Off (live video), pictures
    /// are handed out as soon as they are decoded until the first B slice is seen.
    pub display_order: bool,
}

/// What happened to the pictures fed so far.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct DecoderStats {
    /// Access units (or buffers) given to the decoder.
    pub units_in: u64,
    /// Pictures decoded and handed out.
    pub decoded: u64,
    /// Pictures openh264 rejected (corrupt or missing data).
    pub failed: u64,
    /// Pictures decoded and held by openh264 for display order (B-frames), not yet handed out.
    pub held: u64,
    /// Pictures not fed: before the first IDR, or after a failure until the next IDR.
    pub dropped: u64,
    /// NAL units thrown away: malformed, unsupported or not needed (SEI, delimiters, …).
    pub ignored_nals: u64,
    /// Times decoding restarted at an IDR after a failure.
    pub recoveries: u64,
    /// The most recent decoder complaint, for logs and reports.
    pub last_error: Option<String>,
    /// Time spent in openh264 and copying luma out: the decoder's share of the frame budget.
    pub busy: std::time::Duration,
    /// How long openh264's own decode call took for the last picture handed out (no file
    /// reading, splitting or luma copy): what `detect --json` reports as `decode_ms`.
    pub last_decode: std::time::Duration,
}

/// An openh264 decoder that hands out luma frames and counts what it could not decode.
pub struct Decoder {
    inner: openh264::decoder::Decoder,
    waiting_for_idr: bool,
    failed_since_idr: bool,
    have_sps: bool,
    have_pps: bool,
    sps: Option<SpsInfo>,
    buf: Vec<u8>,
    stats: DecoderStats,
    options: DecoderOptions,
    /// A B slice has been seen: openh264 reorders, so pictures are not flushed out early.
    reordering: bool,
    /// The latest SPS and PPS (Annex-B), to prime a fresh openh264.
    last_sps: Vec<u8>,
    last_pps: Vec<u8>,
}

impl std::fmt::Debug for Decoder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Decoder")
            .field("waiting_for_idr", &self.waiting_for_idr)
            .field("sps", &self.sps)
            .field("stats", &self.stats)
            .finish()
    }
}

impl Decoder {
    /// A decoder waiting for its first IDR picture (Baseline and Main profiles).
    pub fn new() -> Result<Self, VideoError> {
        Self::with_options(DecoderOptions::default())
    }

    /// A decoder with explicit options.
    pub fn with_options(options: DecoderOptions) -> Result<Self, VideoError> {
        let inner = openh264::decoder::Decoder::new().map_err(|e| {
            VideoError::Codec(format!("could not create the openh264 decoder: {e}"))
        })?;
        Ok(Decoder {
            inner,
            waiting_for_idr: true,
            failed_since_idr: false,
            have_sps: false,
            have_pps: false,
            sps: None,
            buf: Vec::with_capacity(256 * 1024),
            stats: DecoderStats::default(),
            options,
            reordering: false,
            last_sps: Vec::new(),
            last_pps: Vec::new(),
        })
    }

    /// Counters so far, for logs and the end-of-run report.
    pub fn stats(&self) -> &DecoderStats {
        &self.stats
    }

    /// The last accepted sequence parameter set.
    pub fn sps(&self) -> Option<&SpsInfo> {
        self.sps.as_ref()
    }

    /// Drops pictures until the next IDR, for a caller that knows data was lost (for example
    /// a backlog it had to throw away).
    pub fn resync(&mut self) {
        self.waiting_for_idr = true;
        self.failed_since_idr = true;
    }

    /// Whether pictures are being dropped until the next IDR.
    pub fn waiting_for_idr(&self) -> bool {
        self.waiting_for_idr
    }

    /// Decodes one access unit. `Ok(None)` when it held no picture, or the picture was dropped
    /// or failed (see [`Decoder::stats`]). The only error is an unsupported or impossible stream.
    pub fn decode_unit(&mut self, unit: &AccessUnit) -> Result<Option<GrayImage>, VideoError> {
        self.decode_nals(&unit.nals)
    }

    /// Decodes an Annex-B buffer holding one picture (plus parameter sets).
    pub fn decode(&mut self, annex_b: &[u8]) -> Result<Option<GrayImage>, VideoError> {
        let nals = split_all(annex_b);
        self.decode_nals(&nals)
    }

    /// Decodes the NAL units of one picture.
    pub fn decode_nals(&mut self, nals: &[Nal]) -> Result<Option<GrayImage>, VideoError> {
        self.stats.units_in += 1;
        self.buf.clear();
        let mut has_slice = false;
        let mut has_idr = false;
        let mut params_start_over = false;
        let mut b_starts = false;
        for nal in nals {
            let p = nal.payload();
            if p.len() < 2 || p[0] & 0x80 != 0 {
                self.stats.ignored_nals += 1;
                continue;
            }
            match nal.nal_type() {
                nal_type::SPS => match parse_sps(p, self.options.allow_high_profile) {
                    Ok(info) => {
                        if self.sps.is_some_and(|s| {
                            (s.coded_width, s.coded_height) != (info.coded_width, info.coded_height)
                        }) {
                            params_start_over = true;
                        }
                        self.sps = Some(info);
                        self.have_sps = true;
                        self.last_sps = nal.annex_b().to_vec();
                    }
                    Err(e @ VideoError::UnsupportedProfile { .. }) => {
                        // Nothing of this stream may reach openh264 until a supported SPS.
                        self.have_sps = false;
                        self.have_pps = false;
                        self.sps = None;
                        self.waiting_for_idr = true;
                        self.stats.ignored_nals += 1;
                        if nals.iter().any(Nal::is_vcl) {
                            self.stats.dropped += 1;
                        }
                        return Err(e);
                    }
                    Err(e) => {
                        self.stats.ignored_nals += 1;
                        self.stats.last_error = Some(e.to_string());
                        continue;
                    }
                },
                nal_type::PPS => {
                    if !self.have_sps {
                        self.stats.ignored_nals += 1;
                        continue;
                    }
                    self.have_pps = true;
                    self.last_pps = nal.annex_b().to_vec();
                }
                nal_type::SLICE => {
                    has_slice = true;
                    if !self.reordering && slice_type(p) == Some(SLICE_TYPE_B) {
                        self.reordering = true;
                        b_starts = true;
                    }
                }
                nal_type::IDR => {
                    has_slice = true;
                    has_idr = true;
                }
                _ => {
                    self.stats.ignored_nals += 1;
                    continue;
                }
            }
            self.buf.extend_from_slice(&START_CODE);
            self.buf.extend_from_slice(p);
        }
        if params_start_over {
            // A new picture size: the old references are useless.
            self.waiting_for_idr = true;
        }
        if b_starts && !self.options.display_order {
            // Live decoding handed pictures out at once, flushing openh264's display-order
            // queue, which B-frames need intact (after such flushes openh264 runs out of
            // picture buffers): a fresh openh264, primed with the parameter sets, reordering
            // from the next IDR.
            self.waiting_for_idr = true;
            self.stats.last_error =
                Some("the stream has B-frames: decoding in display order from the next IDR".into());
            match openh264::decoder::Decoder::new() {
                Ok(fresh) => {
                    self.inner = fresh;
                    let primed = [self.last_sps.as_slice(), self.last_pps.as_slice()].concat();
                    if !primed.is_empty() {
                        let no_flush = DecodeOptions::new().flush_after_decode(Flush::NoFlush);
                        let _ = self.inner.decode_with_options(&primed, no_flush);
                    }
                }
                Err(e) => self.stats.last_error = Some(format!("restarting openh264: {e}")),
            }
        }

        if self.waiting_for_idr {
            let ready = has_idr && self.have_sps && self.have_pps;
            if !ready {
                if has_slice {
                    self.stats.dropped += 1;
                }
                // Keep the parameter sets so the decoder is primed for the coming IDR.
                self.buf = keep_parameter_sets(&self.buf);
                if !self.buf.is_empty() {
                    // Parameter sets only: no picture can come of them, and a flush here would
                    // take out (and lose) a picture held for display order.
                    let no_flush = DecodeOptions::new().flush_after_decode(Flush::NoFlush);
                    let _ = self.inner.decode_with_options(&self.buf, no_flush);
                }
                return Ok(None);
            }
            self.waiting_for_idr = false;
            if self.failed_since_idr {
                self.stats.recoveries += 1;
                self.failed_since_idr = false;
            }
        }
        if self.buf.is_empty() {
            return Ok(None);
        }

        let started = std::time::Instant::now();
        let hold = self.reordering || self.options.display_order;
        // Flushing after each call (the crate's default) hands out a picture openh264 holds for
        // display order before the ones shown ahead of it: only without B-frames.
        let flush = if hold { Flush::NoFlush } else { Flush::Flush };
        let decoded = self
            .inner
            .decode_with_options(&self.buf, DecodeOptions::new().flush_after_decode(flush));
        let call = started.elapsed();
        let result = match decoded {
            Ok(Some(yuv)) => {
                let img = luma_to_gray(&yuv);
                if !(has_slice && hold) {
                    // A held picture came out and none joined (with a picture held, one joins
                    // and one leaves: the count stays).
                    self.stats.held = self.stats.held.saturating_sub(1);
                }
                match img {
                    Some(img) => {
                        self.stats.decoded += 1;
                        self.stats.last_decode = call;
                        Ok(Some(img))
                    }
                    None => {
                        self.fail("decoder returned an inconsistent picture buffer".into());
                        Ok(None)
                    }
                }
            }
            Ok(None) if has_slice && hold => {
                self.stats.held += 1;
                Ok(None)
            }
            Ok(None) => {
                if has_slice {
                    self.fail("decoder returned no picture for a complete unit".into());
                }
                Ok(None)
            }
            Err(e) => {
                if has_slice {
                    self.fail(e.to_string());
                } else {
                    self.stats.last_error = Some(e.to_string());
                }
                Ok(None)
            }
        };
        self.stats.busy += started.elapsed();
        result
    }

    /// Hands out, in display order, the pictures openh264 still holds (B-frames, or the one
    /// picture of delay of [`DecoderOptions::display_order`]): call it at the end of a stream.
    pub fn flush(&mut self) -> Vec<GrayImage> {
        let mut out = Vec::new();
        match self.inner.flush_remaining() {
            Ok(pictures) => {
                for yuv in &pictures {
                    if let Some(img) = luma_to_gray(yuv) {
                        out.push(img);
                    }
                }
            }
            Err(e) => self.stats.last_error = Some(format!("flushing the decoder: {e}")),
        }
        let lost = self.stats.held.saturating_sub(out.len() as u64);
        self.stats.decoded += out.len() as u64;
        self.stats.failed += lost;
        self.stats.held = 0;
        out
    }

    fn fail(&mut self, why: String) {
        self.stats.failed += 1;
        self.stats.last_error = Some(why);
        self.waiting_for_idr = true;
        self.failed_since_idr = true;
    }
}

/// The SPS and PPS units of an Annex-B buffer built by [`Decoder::decode_nals`].
fn keep_parameter_sets(buf: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    for nal in split_all(buf) {
        if matches!(nal.nal_type(), nal_type::SPS | nal_type::PPS) {
            out.extend_from_slice(nal.annex_b());
        }
    }
    out
}

/// `slice_type % 5` of a B slice.
const SLICE_TYPE_B: u32 = 1;

/// `slice_type % 5` of a slice NAL unit (header byte included): the second exp-Golomb code of
/// the slice header, after `first_mb_in_slice`. `None` when the unit ends first.
fn slice_type(payload: &[u8]) -> Option<u32> {
    use h264_reader::rbsp::{decode_nal, BitRead, BitReader};
    // Both codes lie in the first bytes: only those are unescaped, not the whole slice.
    let head = &payload[..payload.len().min(32)];
    let rbsp = decode_nal(head).ok()?;
    let mut bits = BitReader::new(&*rbsp);
    bits.read_ue("first_mb_in_slice").ok()?;
    bits.read_ue("slice_type").ok().map(|t| t % 5)
}

/// Copies the luma plane, row by row because of the stride.
fn luma_to_gray(yuv: &openh264::decoder::DecodedYUV<'_>) -> Option<GrayImage> {
    use openh264::formats::YUVSource;
    let (w, h) = yuv.dimensions();
    let stride = yuv.strides().0;
    let y = yuv.y();
    if w == 0 || h == 0 || stride < w || y.len() < stride * (h - 1) + w {
        return None;
    }
    let mut out = Vec::with_capacity(w * h);
    for row in 0..h {
        out.extend_from_slice(&y[row * stride..row * stride + w]);
    }
    GrayImage::from_raw(w as u32, h as u32, out)
}

/// How the openh264 linked into this binary was built: what the build script found (see
/// `build.rs`) and the CPU features openh264 itself selects its kernels by.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Openh264Build {
    /// `nasm` (x86 NASM kernels), `neon` (arm NEON kernels) or `none` (plain C++), as decided
    /// when this crate was built.
    pub asm: &'static str,
    /// Why, in one line (the nasm version found, or what was missing).
    pub why: &'static str,
    /// `WelsCPUFeatureDetect`, the flags openh264's decoder picks its functions with: 0 when it
    /// was compiled without assembly, whatever the CPU.
    pub cpu_flags: u32,
}

// openh264's C entry point (codec/common/inc/cpu.h), in openh264-sys2's static library.
extern "C" {
    fn WelsCPUFeatureDetect(number_of_logic_processors: *mut i32) -> u32;
}

/// What the build script decided about openh264's assembly, checked against the library itself.
pub fn openh264_build() -> Openh264Build {
    let mut cores = 0i32;
    // SAFETY: the function only runs cpuid (or reads the build's constants) and writes the
    // core count through the pointer, which is valid for the call.
    let cpu_flags = unsafe { WelsCPUFeatureDetect(&mut cores) };
    Openh264Build {
        asm: env!("HOPDRONE_OPENH264_ASM"),
        why: env!("HOPDRONE_OPENH264_ASM_WHY"),
        cpu_flags,
    }
}

impl Openh264Build {
    /// Whether the decoder runs SIMD kernels (the library's own answer).
    pub fn simd(&self) -> bool {
        self.cpu_flags != 0
    }

    /// Whether the build script's answer matches the library's: they differ when nasm was
    /// installed or removed after openh264 was compiled.
    pub fn consistent(&self) -> bool {
        (self.asm != "none") == self.simd()
    }

    /// One line for reports, with what to do when the kernels are missing.
    pub fn describe(&self) -> String {
        let kernels = match (self.asm, self.simd()) {
            ("nasm", true) => "yes (x86 NASM kernels)".to_string(),
            ("neon", true) => "yes (arm NEON kernels)".to_string(),
            (_, false) => "no (plain C++)".to_string(),
            (other, true) => format!("yes ({other})"),
        };
        let mut s = format!(
            "openh264 assembly: {kernels}; build script: {} ({}); decoder CPU flags {:#x}",
            self.asm, self.why, self.cpu_flags
        );
        if !self.consistent() {
            s.push_str(
                "; the build script and the library disagree (nasm changed after openh264 was \
                 compiled): run `cargo clean -p openh264-sys2 -p hopdrone` and build again",
            );
        } else if !self.simd() && self.asm == "none" && cfg!(target_arch = "x86_64") {
            s.push_str(
                "; to fix: apt-get install nasm, then `cargo clean -p openh264-sys2 -p hopdrone`",
            );
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(clippy::unusual_byte_groupings)] // the bits grouped by header field
    fn slice_type_reads_the_second_code_of_the_slice_header() {
        // NAL header 0x01, then first_mb_in_slice = 0 ("1") and slice_type as ue(v).
        let cases: [(&[u8], Option<u32>); 6] = [
            (&[0x01, 0b1_010_1000], Some(1)), // B (1)
            (&[0x01, 0b1_00111_10], Some(1)), // B for every slice of the picture (6)
            (&[0x01, 0b1_1_100000], Some(0)), // P (0)
            (&[0x01, 0b1_011_1000], Some(2)), // I (2)
            (&[0x01, 0b0000_0001], None),     // first_mb_in_slice runs out
            (&[0x01], None),                  // nothing after the header
        ];
        for (nal, want) in cases {
            assert_eq!(slice_type(nal), want, "{nal:02x?}");
        }
        // An emulation-prevention byte inside the codes is dropped first (a first_mb_in_slice
        // of 23 leading zeros): read as data, the 03 would give a P slice instead.
        let escaped = [0x01, 0x00, 0x00, 0x03, 0x01, 0xff, 0xff, 0x00, 0x11];
        assert_eq!(slice_type(&escaped), Some(1));
    }
}

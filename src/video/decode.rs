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

use image::GrayImage;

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
        })
    }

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
                }
                nal_type::SLICE => has_slice = true,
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

        if self.waiting_for_idr {
            let ready = has_idr && self.have_sps && self.have_pps;
            if !ready {
                if has_slice {
                    self.stats.dropped += 1;
                }
                // Keep the parameter sets so the decoder is primed for the coming IDR.
                self.buf = keep_parameter_sets(&self.buf);
                if !self.buf.is_empty() {
                    let _ = self.inner.decode(&self.buf);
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
        let decoded = self.inner.decode(&self.buf);
        let call = started.elapsed();
        let result = match decoded {
            Ok(Some(yuv)) => {
                let img = luma_to_gray(&yuv);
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

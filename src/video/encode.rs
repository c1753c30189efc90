//! openh264 encoding of grayscale frames, and Tello-style packetizing: what the simulator
//! streams and what the tests decode.
//!
//! A gray frame goes in as the Y plane with constant 128 chroma (no colour), so encoding needs
//! no conversion; the chroma buffers are allocated once.

use image::GrayImage;
use openh264::encoder::{
    BitRate, Complexity, EncoderConfig as H264Config, FrameRate, FrameType, IntraFramePeriod,
    Profile, RateControlMode, UsageType,
};
use openh264::formats::YUVSource;

use super::nal::{nal_type, split_all, Nal};
use super::VideoError;

/// Encoder settings; the defaults resemble the Tello's stream.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EncoderSettings {
    /// Target bit rate in bits per second (the Tello streams about 4 Mbit/s).
    pub bitrate_bps: u32,
    /// Frame rate the rate control plans for.
    pub fps: f32,
    /// An IDR picture every this many frames (0: only the first). Short intervals recover
    /// from loss sooner at the cost of bits.
    pub idr_interval: u32,
    /// openh264's lowest complexity (fewer modes tried per macroblock): the simulator, which
    /// encodes one stream per drone on the pilot's own cores, trades a little picture quality
    /// per bit for CPU.
    pub low_complexity: bool,
}

impl Default for EncoderSettings {
    fn default() -> Self {
        EncoderSettings {
            bitrate_bps: 4_000_000,
            fps: 30.0,
            idr_interval: 30,
            low_complexity: false,
        }
    }
}

/// One encoded picture.
#[derive(Debug, Clone)]
pub struct EncodedFrame {
    /// Annex-B bytes: SPS and PPS first when `is_idr`, then the slices.
    pub data: Vec<u8>,
    /// Whether this is a key frame a receiver can join at.
    pub is_idr: bool,
}

/// Encodes gray frames to a Baseline H.264 stream in which every IDR is preceded by its SPS
/// and PPS, so a receiver can join at any key frame (as with the Tello).
pub struct Encoder {
    inner: openh264::encoder::Encoder,
    source: GraySource,
    params: Vec<u8>,
    settings: EncoderSettings,
    frames: u64,
}

impl std::fmt::Debug for Encoder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Encoder")
            .field("settings", &self.settings)
            .field("frames", &self.frames)
            .finish()
    }
}

/// Silences openh264's own log before its first initialisation.
///
/// The wrapper sets the trace level only after `InitializeExt`, which is where openh264 warns (once
/// per encoder, on stderr) that a bit rate without frame skipping cannot be held exactly. We want
/// no skipped frames (the simulator's stream must carry every rendered frame), so the warning says
/// nothing we can act on and only buries the demo's output. openh264 accepts this one option
/// before initialisation (`CWelsH264SVCEncoder::SetOption`).
fn quiet(encoder: &mut openh264::encoder::Encoder) {
    let mut level = openh264_sys2::WELS_LOG_QUIET as std::ffi::c_int;
    // SAFETY: the trace level is a plain int option that openh264 copies at once; it changes no
    // parameter the wrapper relies on, and the encoder pointer is valid for the wrapper's life.
    // The return code only says whether the option was taken; a louder log is harmless.
    let _ = unsafe {
        encoder.raw_api().set_option(
            openh264_sys2::ENCODER_OPTION_TRACE_LEVEL,
            (&mut level as *mut std::ffi::c_int).cast(),
        )
    };
}

impl Encoder {
    /// An encoder for frames of `width`×`height` (both even, as 4:2:0 requires).
    pub fn new(width: u32, height: u32, settings: EncoderSettings) -> Result<Self, VideoError> {
        if width == 0 || height == 0 || width % 2 == 1 || height % 2 == 1 {
            return Err(VideoError::Codec(format!(
                "cannot encode {width}x{height}: width and height must be even and non-zero"
            )));
        }
        let config = H264Config::new()
            .bitrate(BitRate::from_bps(settings.bitrate_bps))
            .max_frame_rate(FrameRate::from_hz(settings.fps))
            .rate_control_mode(RateControlMode::Bitrate)
            .usage_type(UsageType::CameraVideoRealTime)
            .profile(Profile::Baseline)
            .skip_frames(false)
            .scene_change_detect(false)
            .num_threads(1)
            .intra_frame_period(IntraFramePeriod::from_num_frames(settings.idr_interval))
            .complexity(if settings.low_complexity {
                Complexity::Low
            } else {
                Complexity::Medium
            });
        let mut inner = openh264::encoder::Encoder::with_api_config(
            openh264::OpenH264API::from_source(),
            config,
        )
        .map_err(|e| VideoError::Codec(format!("could not create the openh264 encoder: {e}")))?;
        quiet(&mut inner);
        Ok(Encoder {
            inner,
            source: GraySource::new(width as usize, height as usize),
            params: Vec::new(),
            settings,
            frames: 0,
        })
    }

    /// What the encoder was built with (the simulator reports its bitrate).
    pub fn settings(&self) -> EncoderSettings {
        self.settings
    }

    /// Makes the next frame an IDR (for a receiver that just joined).
    pub fn force_idr(&mut self) {
        self.inner.force_intra_frame();
    }

    /// Encodes one frame, which must have the size given to [`Encoder::new`].
    pub fn encode(&mut self, frame: &GrayImage) -> Result<EncodedFrame, VideoError> {
        let (w, h) = (self.source.width, self.source.height);
        if frame.width() as usize != w || frame.height() as usize != h {
            return Err(VideoError::Codec(format!(
                "frame is {}x{}, the encoder was made for {w}x{h}",
                frame.width(),
                frame.height()
            )));
        }
        self.source.y.copy_from_slice(frame.as_raw());
        let bs = self
            .inner
            .encode(&self.source)
            .map_err(|e| VideoError::Codec(format!("openh264 failed to encode a frame: {e}")))?;
        let is_idr = matches!(bs.frame_type(), FrameType::IDR);
        let raw = bs.to_vec();
        self.frames += 1;
        let nals = split_all(&raw);
        let has_params = nals.iter().any(|n| n.nal_type() == nal_type::SPS);
        if has_params {
            self.params.clear();
            for n in nals.iter().filter(|n| !n.is_vcl()) {
                self.params.extend_from_slice(n.annex_b());
            }
        }
        let data = if is_idr && !has_params && !self.params.is_empty() {
            let mut d = self.params.clone();
            d.extend_from_slice(&raw);
            d
        } else {
            raw
        };
        Ok(EncodedFrame { data, is_idr })
    }
}

/// The gray frame as Y, with neutral chroma.
struct GraySource {
    width: usize,
    height: usize,
    y: Vec<u8>,
    uv: Vec<u8>,
}

impl GraySource {
    fn new(width: usize, height: usize) -> Self {
        GraySource {
            width,
            height,
            y: vec![0; width * height],
            uv: vec![128; (width / 2) * (height / 2)],
        }
    }
}

impl YUVSource for GraySource {
    fn dimensions(&self) -> (usize, usize) {
        (self.width, self.height)
    }
    fn strides(&self) -> (usize, usize, usize) {
        (self.width, self.width / 2, self.width / 2)
    }
    fn y(&self) -> &[u8] {
        &self.y
    }
    fn u(&self) -> &[u8] {
        &self.uv
    }
    fn v(&self) -> &[u8] {
        &self.uv
    }
}

/// Splits an access unit into datagrams the way the Tello does: parameter sets each in their
/// own datagram, then the picture in datagrams of `max` bytes, the last one always shorter than
/// `max` so the receiver's frame rule holds. A frame whose size is an exact multiple of `max`
/// gets one more datagram holding a single zero byte: H.264's `trailing_zero_8bits` (Annex B.1),
/// which the byte stream allows after any NAL unit and which decoders skip. Splitting the last
/// full datagram instead (`max - 1` and 1 byte) would end the frame one datagram early, its
/// last byte cut off: openh264 rejects such a picture, and every frame after it until the
/// next IDR.
pub fn packetize(access_unit: &[u8], max: usize) -> Vec<Vec<u8>> {
    let max = max.max(2);
    let nals = split_all(access_unit);
    let mut out = Vec::new();
    let mut rest: Vec<u8> = Vec::with_capacity(access_unit.len());
    let mut leading = true;
    for n in &nals {
        if leading && !n.is_vcl() && n.annex_b().len() < max {
            out.push(n.annex_b().to_vec());
        } else {
            leading = false;
            rest.extend_from_slice(n.annex_b());
        }
    }
    if rest.is_empty() {
        return out;
    }
    out.extend(rest.chunks(max).map(<[u8]>::to_vec));
    if rest.len().is_multiple_of(max) {
        out.push(vec![0]);
    }
    out
}

/// The NAL units of an encoded frame (convenience for tests and tools).
pub fn nal_units(frame: &EncodedFrame) -> Vec<Nal> {
    split_all(&frame.data)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nal(payload: &[u8]) -> Vec<u8> {
        Nal::from_payload(payload).into_annex_b()
    }

    #[test]
    fn parameter_sets_get_their_own_datagrams_and_the_last_datagram_is_short() {
        let mut au = nal(&[0x67, 1, 2]);
        au.extend(nal(&[0x68, 3]));
        // A slice whose Annex-B form is exactly 2 × 10 bytes.
        au.extend(nal(&[
            0x65, 0x88, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14,
        ]));
        let d = packetize(&au, 10);
        assert_eq!(d[0], nal(&[0x67, 1, 2]));
        assert_eq!(d[1], nal(&[0x68, 3]));
        let sizes: Vec<usize> = d[2..].iter().map(Vec::len).collect();
        assert_eq!(sizes, vec![10, 10, 1], "exact multiple gets a short tail");
        assert_eq!(d[4], vec![0], "the tail is a trailing zero byte");
        assert_eq!(d[..4].concat(), au, "nothing lost or reordered");

        // The receiver's short-datagram rule closes the frame at the tail, with every byte.
        let mut asm = crate::video::FrameAssembler::with_datagram_size(10);
        let now = std::time::Instant::now();
        for x in &d {
            asm.push_datagram(x, now);
        }
        let unit = asm.pop().expect("the tail closes the frame");
        assert_eq!(
            unit.to_annex_b(),
            au,
            "the whole picture, the zero byte dropped"
        );
        assert!(asm.pop().is_none());
    }

    #[test]
    fn odd_or_mismatched_sizes_are_errors() {
        assert!(Encoder::new(961, 720, EncoderSettings::default()).is_err());
        let mut e = Encoder::new(64, 48, EncoderSettings::default()).unwrap();
        assert!(e.encode(&GrayImage::new(32, 48)).is_err());
        let f = e.encode(&GrayImage::new(64, 48)).unwrap();
        assert!(f.is_idr);
        let types: Vec<u8> = nal_units(&f).iter().map(Nal::nal_type).collect();
        assert_eq!(&types[..2], &[7, 8]);
    }
}

//! The H.264 sequence parameter set, read by h264-reader, to refuse what openh264 cannot decode
//! (High and other profiles) with a clear error, and to keep malformed parameter sets (absurd
//! sizes, truncated or out-of-range fields) away from the C++ decoder.

use h264_reader::nal::sps::{ChromaFormat, FrameMbsFlags, SeqParameterSet};
use h264_reader::rbsp::{decode_nal, BitRead, BitReader, BitReaderError, Numeric, Primitive};

use super::VideoError;

/// What the decoder checks in a sequence parameter set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SpsInfo {
    /// Profile number (66 Baseline, 77 Main, 100 High, …): what decides decodability.
    pub profile_idc: u8,
    /// The constraint_set flags (Constrained Baseline sets bit 1).
    pub constraint_flags: u8,
    /// Level number × 10.
    pub level_idc: u8,
    /// Which parameter set slot it fills.
    pub sps_id: u32,
    /// Coded size in pixels (before cropping): macroblocks × 16.
    pub coded_width: u32,
    /// Coded height in pixels (before cropping): macroblocks × 16.
    pub coded_height: u32,
}

/// Largest picture side accepted, in pixels (openh264 stops at 3840×2160 too).
pub const MAX_SIDE: u32 = 4096;

/// Human name of a `profile_idc`.
pub fn profile_name(profile_idc: u8) -> &'static str {
    match profile_idc {
        66 => "Baseline",
        77 => "Main",
        88 => "Extended",
        100 => "High",
        110 => "High 10",
        122 => "High 4:2:2",
        244 => "High 4:4:4 Predictive",
        44 => "CAVLC 4:4:4 Intra",
        83 | 86 => "Scalable",
        118 | 128 => "Multiview/Stereo High",
        _ => "unknown",
    }
}

/// Whether openh264 decodes this profile: Baseline and Main always; 8-bit 4:2:0 High only
/// when `allow_high` (openh264 0.9 decoded our x264 High clip bit-exactly, but the project's
/// contract is Baseline/Main, so High is opt-in).
pub fn profile_supported(profile_idc: u8, allow_high: bool) -> bool {
    matches!(profile_idc, 66 | 77) || (allow_high && profile_idc == 100)
}

/// h264-reader's bit reader, but lenient at the very end: bytes after the RBSP trailing bits
/// are ignored, as openh264 ignores them (some cameras send a stray byte there; RTSP clients
/// built on h264-reader tolerate it the same way).
struct Lenient<R>(R);

impl<R: BitRead> BitRead for Lenient<R> {
    fn read_ue(&mut self, name: &'static str) -> Result<u32, BitReaderError> {
        self.0.read_ue(name)
    }
    fn read_se(&mut self, name: &'static str) -> Result<i32, BitReaderError> {
        self.0.read_se(name)
    }
    fn read_bool(&mut self, name: &'static str) -> Result<bool, BitReaderError> {
        self.0.read_bool(name)
    }
    fn read<U: Numeric>(&mut self, bits: u32, name: &'static str) -> Result<U, BitReaderError> {
        self.0.read(bits, name)
    }
    fn read_to<V: Primitive>(&mut self, name: &'static str) -> Result<V, BitReaderError> {
        self.0.read_to(name)
    }
    fn skip(&mut self, bits: u32, name: &'static str) -> Result<(), BitReaderError> {
        self.0.skip(bits, name)
    }
    fn has_more_rbsp_data(&mut self, name: &'static str) -> Result<bool, BitReaderError> {
        self.0.has_more_rbsp_data(name)
    }
    fn finish_rbsp(self) -> Result<(), BitReaderError> {
        match self.0.finish_rbsp() {
            Err(BitReaderError::RemainingData) => Ok(()),
            other => other,
        }
    }
    fn finish_sei_payload(self) -> Result<(), BitReaderError> {
        self.0.finish_sei_payload()
    }
}

/// Parses an SPS payload (header byte first, start code removed) with h264-reader; High
/// profile is refused unless `allow_high`.
pub fn parse_sps(payload: &[u8], allow_high: bool) -> Result<SpsInfo, VideoError> {
    let malformed = |what: String| VideoError::MalformedSps(what);
    if payload.len() < 4 {
        return Err(malformed("shorter than 4 bytes".into()));
    }
    if payload[0] & 0x80 != 0 || payload[0] & 0x1f != 7 {
        return Err(malformed("not an SPS header byte".into()));
    }
    // The profile first, so that an unsupported stream gets its own error however its SPS
    // continues.
    let profile_idc = payload[1];
    if !profile_supported(profile_idc, allow_high) {
        return Err(VideoError::UnsupportedProfile {
            profile_idc,
            name: profile_name(profile_idc),
        });
    }
    let rbsp = decode_nal(payload).map_err(|e| malformed(format!("bad escaping: {e}")))?;
    let sps = SeqParameterSet::from_bits(Lenient(BitReader::new(&*rbsp)))
        .map_err(|e| malformed(format!("{e:?}")))?;
    let chroma = &sps.chroma_info;
    if chroma.chroma_format != ChromaFormat::YUV420
        || chroma.bit_depth_luma_minus8 != 0
        || chroma.bit_depth_chroma_minus8 != 0
    {
        // Only reachable for High: the other profiles carry no chroma fields (4:2:0, 8 bits).
        return Err(VideoError::UnsupportedProfile {
            profile_idc,
            name: "High (not 8-bit 4:2:0)",
        });
    }
    if sps.max_num_ref_frames > 16 {
        return Err(malformed("max_num_ref_frames above 16".into()));
    }
    let w = (sps.pic_width_in_mbs_minus1 as u64 + 1) * 16;
    let units = sps.pic_height_in_map_units_minus1 as u64 + 1;
    let h = units
        * 16
        * if sps.frame_mbs_flags == FrameMbsFlags::Frames {
            1
        } else {
            2
        };
    if w > MAX_SIDE as u64 || h > MAX_SIDE as u64 {
        return Err(VideoError::MalformedSps(format!(
            "picture {w}x{h} larger than {MAX_SIDE}x{MAX_SIDE}"
        )));
    }
    Ok(SpsInfo {
        profile_idc,
        constraint_flags: payload[2],
        level_idc: payload[3],
        sps_id: sps.seq_parameter_set_id.id() as u32,
        coded_width: w as u32,
        coded_height: h as u32,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn high_profile_is_refused_by_name() {
        let e = parse_sps(&[0x67, 100, 0, 40, 0xac], false).unwrap_err();
        assert!(e.to_string().contains("High"), "{e}");
        assert!(matches!(
            e,
            VideoError::UnsupportedProfile {
                profile_idc: 100,
                ..
            }
        ));
    }

    /// The SPS of testdata/markers-main.h264 (x264, Main, 960×720, with VUI).
    const X264_MAIN: [u8; 22] = [
        0x67, 0x4d, 0x40, 0x1f, 0xd9, 0x00, 0xf0, 0x16, 0xe8, 0x40, 0x00, 0x00, 0x03, 0x00, 0x40,
        0x00, 0x00, 0x0f, 0x03, 0xc6, 0x0c, 0x92,
    ];

    #[test]
    fn a_real_sps_gives_profile_and_coded_size() {
        let s = parse_sps(&X264_MAIN, false).unwrap();
        assert_eq!((s.profile_idc, s.level_idc, s.sps_id), (77, 31, 0));
        // 720 rows are 45 macroblocks: no cropping needed, coded size is the picture size.
        assert_eq!((s.coded_width, s.coded_height), (960, 720));
        // A stray byte after the trailing bits is tolerated, as openh264 tolerates it.
        let mut stray = X264_MAIN.to_vec();
        stray.push(0x80);
        assert_eq!(parse_sps(&stray, false).unwrap(), s);
        // Cut inside the VUI: malformed, and never a panic at any length.
        for n in 0..X264_MAIN.len() - 1 {
            assert!(parse_sps(&X264_MAIN[..n], false).is_err(), "cut at {n}");
        }
    }

    #[test]
    fn truncated_sps_is_malformed_not_a_panic() {
        for n in 0..8 {
            let p = [0x67, 66, 0xc0, 30, 0xff, 0xff, 0xff, 0xff];
            let _ = parse_sps(&p[..n], true);
        }
        assert!(matches!(
            parse_sps(&[0x67, 66, 0xc0, 30], false),
            Err(VideoError::MalformedSps(_))
        ));
    }
}

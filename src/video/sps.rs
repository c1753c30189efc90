//! Just enough of the H.264 sequence parameter set to refuse what openh264 cannot decode
//! (High and other profiles) with a clear error, and to keep malformed parameter sets (absurd
//! sizes, truncated fields) away from the C++ decoder.

use super::VideoError;

/// What the decoder checks in a sequence parameter set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SpsInfo {
    pub profile_idc: u8,
    pub constraint_flags: u8,
    pub level_idc: u8,
    pub sps_id: u32,
    /// Coded size in pixels (before cropping): macroblocks × 16.
    pub coded_width: u32,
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

/// Removes emulation-prevention bytes (`00 00 03` → `00 00`), giving the raw bit payload.
pub fn unescape(payload: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(payload.len());
    let mut zeros = 0;
    for &b in payload {
        if zeros >= 2 && b == 3 {
            zeros = 0;
            continue;
        }
        zeros = if b == 0 { zeros + 1 } else { 0 };
        out.push(b);
    }
    out
}

/// MSB-first bit reader with exp-Golomb codes; every read can fail instead of panicking.
pub(crate) struct BitReader<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> BitReader<'a> {
    pub(crate) fn new(data: &'a [u8]) -> Self {
        BitReader { data, pos: 0 }
    }

    pub(crate) fn bit(&mut self) -> Option<u32> {
        let byte = *self.data.get(self.pos / 8)?;
        let b = (byte >> (7 - (self.pos % 8))) & 1;
        self.pos += 1;
        Some(b as u32)
    }

    pub(crate) fn bits(&mut self, n: u32) -> Option<u32> {
        let mut v = 0u32;
        for _ in 0..n {
            v = (v << 1) | self.bit()?;
        }
        Some(v)
    }

    /// Unsigned exp-Golomb; codes longer than 31 bits are treated as malformed.
    pub(crate) fn ue(&mut self) -> Option<u32> {
        let mut zeros = 0;
        while self.bit()? == 0 {
            zeros += 1;
            if zeros > 31 {
                return None;
            }
        }
        let rest = self.bits(zeros)?;
        Some(((1u64 << zeros) - 1 + rest as u64).min(u32::MAX as u64) as u32)
    }

    pub(crate) fn se(&mut self) -> Option<i64> {
        let k = self.ue()? as i64;
        Some(if k % 2 == 1 { (k + 1) / 2 } else { -(k / 2) })
    }
}

/// Parses an SPS payload (header byte first, start code removed); High profile is refused
/// unless `allow_high`.
pub fn parse_sps(payload: &[u8], allow_high: bool) -> Result<SpsInfo, VideoError> {
    let malformed = |what: &str| VideoError::MalformedSps(what.to_string());
    if payload.len() < 4 {
        return Err(malformed("shorter than 4 bytes"));
    }
    if payload[0] & 0x80 != 0 || payload[0] & 0x1f != 7 {
        return Err(malformed("not an SPS header byte"));
    }
    let profile_idc = payload[1];
    let constraint_flags = payload[2];
    let level_idc = payload[3];
    if !profile_supported(profile_idc, allow_high) {
        return Err(VideoError::UnsupportedProfile {
            profile_idc,
            name: profile_name(profile_idc),
        });
    }
    let rbsp = unescape(&payload[4..]);
    let mut r = BitReader::new(&rbsp);
    let short = || malformed("truncated");
    let sps_id = r.ue().ok_or_else(short)?;
    if sps_id > 31 {
        return Err(malformed("seq_parameter_set_id above 31"));
    }
    if profile_idc == 100 {
        // High: only what openh264 handles, 8-bit 4:2:0.
        let chroma = r.ue().ok_or_else(short)?;
        let depth_luma = r.ue().ok_or_else(short)?;
        let depth_chroma = r.ue().ok_or_else(short)?;
        if chroma != 1 || depth_luma != 0 || depth_chroma != 0 {
            return Err(VideoError::UnsupportedProfile {
                profile_idc,
                name: "High (not 8-bit 4:2:0)",
            });
        }
        r.bit().ok_or_else(short)?; // qpprime_y_zero_transform_bypass_flag
        if r.bit().ok_or_else(short)? == 1 {
            for i in 0..8 {
                if r.bit().ok_or_else(short)? == 1 {
                    skip_scaling_list(&mut r, if i < 6 { 16 } else { 64 }).ok_or_else(short)?;
                }
            }
        }
    }
    let log2_max_frame_num_minus4 = r.ue().ok_or_else(short)?;
    if log2_max_frame_num_minus4 > 12 {
        return Err(malformed("log2_max_frame_num out of range"));
    }
    let poc_type = r.ue().ok_or_else(short)?;
    match poc_type {
        0 => {
            if r.ue().ok_or_else(short)? > 12 {
                return Err(malformed("log2_max_pic_order_cnt_lsb out of range"));
            }
        }
        1 => {
            r.bit().ok_or_else(short)?;
            r.se().ok_or_else(short)?;
            r.se().ok_or_else(short)?;
            let n = r.ue().ok_or_else(short)?;
            if n > 255 {
                return Err(malformed("num_ref_frames_in_pic_order_cnt_cycle above 255"));
            }
            for _ in 0..n {
                r.se().ok_or_else(short)?;
            }
        }
        2 => {}
        _ => return Err(malformed("pic_order_cnt_type above 2")),
    }
    let max_refs = r.ue().ok_or_else(short)?;
    if max_refs > 16 {
        return Err(malformed("max_num_ref_frames above 16"));
    }
    r.bit().ok_or_else(short)?; // gaps_in_frame_num_value_allowed_flag
    let w_mbs = r.ue().ok_or_else(short)? as u64 + 1;
    let h_units = r.ue().ok_or_else(short)? as u64 + 1;
    let frame_mbs_only = r.bit().ok_or_else(short)?;
    let h_mbs = h_units * if frame_mbs_only == 1 { 1 } else { 2 };
    let (w, h) = (w_mbs * 16, h_mbs * 16);
    if w > MAX_SIDE as u64 || h > MAX_SIDE as u64 {
        return Err(VideoError::MalformedSps(format!(
            "picture {w}x{h} larger than {MAX_SIDE}x{MAX_SIDE}"
        )));
    }
    Ok(SpsInfo {
        profile_idc,
        constraint_flags,
        level_idc,
        sps_id,
        coded_width: w as u32,
        coded_height: h as u32,
    })
}

/// H.264 7.3.2.1.1.1: reads past one scaling list.
fn skip_scaling_list(r: &mut BitReader<'_>, size: usize) -> Option<()> {
    let (mut last, mut next) = (8i64, 8i64);
    for _ in 0..size {
        if next != 0 {
            let delta = r.se()?;
            next = (last + delta + 256).rem_euclid(256);
        }
        if next != 0 {
            last = next;
        }
    }
    Some(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_golomb_codes_read_back() {
        // 1 → 0, 010 → 1, 011 → 2, 00100 → 3
        let data = [0b1010_0110, 0b0100_0000];
        let mut r = BitReader::new(&data);
        assert_eq!(r.ue(), Some(0));
        assert_eq!(r.ue(), Some(1));
        assert_eq!(r.ue(), Some(2));
        assert_eq!(r.ue(), Some(3));
        assert_eq!(BitReader::new(&[0, 0, 0, 0, 0]).ue(), None);
    }

    #[test]
    fn unescape_removes_emulation_prevention() {
        assert_eq!(unescape(&[1, 0, 0, 3, 1, 0, 0, 3]), vec![1, 0, 0, 1, 0, 0]);
    }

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

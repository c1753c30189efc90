//! Video ingest: Annex-B H.264 from UDP datagrams or files, reassembled and decoded to grayscale
//! frames, always handing the consumer the newest one.
//!
//! The stages, each usable alone: [`nal::NalSplitter`] (bytes → NAL units),
//! [`assemble::FrameAssembler`] (datagrams → access units, Tello 1460-byte rule with a
//! start-code fallback), [`decode::Decoder`] (openh264 → `GrayImage` luma, with loss recovery),
//! [`latest::Latest`] (newest-frame slot), and [`source`] (UDP, `.h264` file and image sources
//! behind [`source::FrameSource`]). [`encode`] is the other direction, for the simulator and tests.

pub mod assemble;
pub mod decode;
pub mod encode;
pub mod latest;
pub mod nal;
pub mod source;
pub mod sps;

use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::Duration;

pub use assemble::{AccessUnit, FrameAssembler};
pub use decode::{openh264_build, Decoder, DecoderOptions, DecoderStats, Openh264Build};
pub use encode::{packetize, Encoder, EncoderSettings};
pub use latest::Latest;
pub use source::{Frame, FrameSource, H264FileSource, ImageSource, UdpConfig, UdpSource};

/// Everything that can go wrong between the wire (or the disk) and a frame.
#[derive(Debug, thiserror::Error)]
pub enum VideoError {
    #[error(
        "the stream uses the H.264 {name} profile (profile_idc {profile_idc}), which is not \
         supported; re-encode it as Baseline or Main \
         (e.g. ffmpeg -i IN -c:v libx264 -profile:v main -f h264 OUT.h264)"
    )]
    /// A profile openh264 cannot decode (High and the like), refused before it reaches the decoder.
    UnsupportedProfile {
        /// The profile's number in the SPS.
        profile_idc: u8,
        /// Its name.
        name: &'static str,
    },
    /// A sequence parameter set that cannot be read, or is out of range; says what.
    #[error("malformed sequence parameter set ({0}); the stream is corrupt or not H.264")]
    MalformedSps(String),
    /// The decoder failed; its own message.
    #[error("{0}")]
    Codec(String),
    /// A video file could not be read.
    #[error("could not read {path}: {source}")]
    Io {
        /// The file asked for.
        path: PathBuf,
        /// What the OS said.
        #[source]
        source: std::io::Error,
    },
    /// The video port could not be bound.
    #[error("could not bind the video port {addr}: {source}; is another program (or hopdrone) using it?")]
    Bind {
        /// The address asked for.
        addr: SocketAddr,
        /// What the OS said.
        #[source]
        source: std::io::Error,
    },
    /// An image file could not be read or decoded.
    #[error("could not read image {path}: {source}; PNG and JPEG are supported")]
    Image {
        /// The file asked for.
        path: PathBuf,
        /// What the image decoder said.
        #[source]
        source: image::ImageError,
    },
    /// A folder with no PNG or JPEG in it.
    #[error("no PNG or JPEG images in folder {0}")]
    NoImages(PathBuf),
    #[error(
        "no video frame on {addr} for {waited:?}; was `streamon` sent, and is this computer on \
         the drone's Wi-Fi?"
    )]
    /// No frame arrived in time: the drone is not streaming, or not reachable.
    NoVideo {
        /// Where the source listened.
        addr: SocketAddr,
        /// How long it waited.
        waited: Duration,
    },
}

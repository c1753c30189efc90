//! `hopdrone bench decode FILE.h264`: openh264's decode time per picture on this machine, and
//! whether this binary's openh264 has its assembly kernels. `scripts/bench-decode.sh` runs it
//! beside FFmpeg on the same clip and prints the ratio.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use anyhow::Context;
use hopdrone::pilot::flight::median_p95;
use hopdrone::video::{openh264_build, AccessUnit, Decoder, FrameAssembler};

#[derive(clap::Args, Debug)]
pub struct DecodeArgs {
    /// Annex-B H.264 file, Baseline or Main (`scripts/make-decode-clip.sh` makes the 960x720
    /// clip the README's figure is measured on).
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Times the file is decoded, each pass with a fresh decoder; the median is over every
    /// picture of every pass.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..))]
    pub passes: u32,
    /// One JSON object on stdout instead of the report.
    #[arg(long)]
    pub json: bool,
}

/// What one run measured.
#[derive(serde::Serialize)]
struct Report {
    file: String,
    width: u32,
    height: u32,
    pictures: u64,
    passes: u32,
    /// Median of openh264's decode call per picture, milliseconds (wall clock).
    median_ms: f64,
    p95_ms: f64,
    mean_ms: f64,
    /// CPU time of this thread per picture (`video::Decoder::decode_unit`, openh264's call
    /// and the luma copy): what a loaded machine inflates least, and what FFmpeg's
    /// `-benchmark` reports, so `scripts/bench-decode.sh` compares these.
    cpu_median_ms: f64,
    cpu_mean_ms: f64,
    /// Pictures per second at the median.
    fps: f64,
    /// `nasm`, `neon` or `none`, from the build script.
    asm: &'static str,
    /// Whether the linked openh264 selects SIMD kernels (its CPU flags are not 0).
    simd: bool,
    openh264: String,
}

pub fn run(a: DecodeArgs) -> anyhow::Result<ExitCode> {
    let bytes = std::fs::read(&a.file)
        .with_context(|| format!("cannot read '{}': check the path", a.file.display()))?;
    // Splitting is done once, before timing: only openh264's call is measured.
    let mut assembler = FrameAssembler::stream();
    let now = Instant::now();
    assembler.push_bytes(&bytes, now);
    assembler.finish(now);
    let units: Vec<AccessUnit> = assembler.drain().collect();
    let mut times: Vec<Duration> = Vec::new();
    let mut cpu_times: Vec<Duration> = Vec::new();
    let mut pictures = 0;
    let mut size = (0, 0);
    for pass in 0..a.passes {
        let mut decoder = Decoder::new()?;
        let mut n = 0u64;
        for unit in &units {
            let cpu0 = thread_cpu();
            let decoded = decoder
                .decode_unit(unit)
                .with_context(|| format!("'{}' cannot be decoded", a.file.display()))?;
            let cpu = thread_cpu().saturating_sub(cpu0);
            if let Some(img) = decoded {
                size = img.dimensions();
                times.push(decoder.stats().last_decode);
                cpu_times.push(cpu);
                n += 1;
            }
        }
        // Pictures openh264 still holds for display order (B-frames), not timed.
        n += decoder.flush().len() as u64;
        let s = decoder.stats();
        if pass == 0 && (s.dropped > 0 || s.failed > 0) {
            eprintln!(
                "note: {} of the pictures were dropped and {} failed, not timed ({})",
                s.dropped,
                s.failed,
                s.last_error.as_deref().unwrap_or("no reason given")
            );
        }
        if n == 0 {
            anyhow::bail!(
                "'{}' holds no decodable picture ({:?}): is it an Annex-B H.264 stream?",
                a.file.display(),
                decoder.stats()
            );
        }
        if pass > 0 && n != pictures {
            anyhow::bail!("pass {pass} decoded {n} pictures, the first {pictures}");
        }
        pictures = n;
    }
    let (median, p95) = median_p95(&times).expect("at least one picture");
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    let mean = times.iter().sum::<Duration>() / times.len() as u32;
    let (cpu_median, _) = median_p95(&cpu_times).expect("at least one picture");
    let cpu_mean = cpu_times.iter().sum::<Duration>() / cpu_times.len() as u32;
    let build = openh264_build();
    let report = Report {
        file: a.file.display().to_string(),
        width: size.0,
        height: size.1,
        pictures,
        passes: a.passes,
        median_ms: ms(median),
        p95_ms: ms(p95),
        mean_ms: ms(mean),
        cpu_median_ms: ms(cpu_median),
        cpu_mean_ms: ms(cpu_mean),
        fps: 1.0 / median.as_secs_f64(),
        asm: build.asm,
        simd: build.simd(),
        openh264: build.describe(),
    };
    if a.json {
        println!("{}", serde_json::to_string(&report)?);
    } else {
        println!(
            "bench decode: {}, {} pictures of {}x{}, {} passes, one thread",
            report.file, report.pictures, report.width, report.height, report.passes
        );
        println!(
            "openh264 decode call per picture: median {:.2} ms ({:.0} pictures/s), p95 {:.2} ms, mean {:.2} ms",
            report.median_ms, report.fps, report.p95_ms, report.mean_ms
        );
        println!(
            "CPU time per picture: median {:.2} ms, mean {:.2} ms",
            report.cpu_median_ms, report.cpu_mean_ms
        );
        println!("{}", report.openh264);
    }
    Ok(ExitCode::SUCCESS)
}

/// CPU time this thread has used (Linux `CLOCK_THREAD_CPUTIME_ID`; zero where unavailable).
fn thread_cpu() -> Duration {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes one timespec through a valid pointer.
    let r = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    if r != 0 {
        return Duration::ZERO;
    }
    Duration::new(t.tv_sec as u64, t.tv_nsec as u32)
}

//! Says, in the binary, whether openh264 gets its assembly kernels, and warns when it does not.
//!
//! openh264 is compiled by the `openh264-sys2` build script, which cannot be asked afterwards.
//! This script repeats its decision (openh264-sys2 0.9.9, `build.rs`, `try_compile_nasm` and the
//! arm branches of `compile_and_add_openh264_static_lib`):
//! - `OPENH264_NO_ASM` set: no assembly at all;
//! - x86 and x86-64: the NASM kernels, if nasm-rs finds a working `nasm` (the `NASM` variable,
//!   else `nasm`, else each `PATH` entry; `nasm -v` must succeed). Without one openh264 builds
//!   silently as plain C++ (the 2.5× slower decoding the README used to promise is not what
//!   docs/video.md measured: 8 % more instructions on an x264 Main clip);
//! - aarch64 and arm (not Windows): the NEON `.S` kernels, built by the C compiler, no nasm;
//! - any other target: none.
//!
//! The result reaches the code as `HOPDRONE_OPENH264_ASM` (`nasm`, `neon` or `none`) and
//! `HOPDRONE_OPENH264_ASM_WHY` (one line), read with `env!` by `video::decode::openh264_build`,
//! which also checks it against the CPU flags the linked openh264 really uses.

use std::env;
use std::path::PathBuf;
use std::process::Command;

fn main() {
    // Like openh264-sys2's script, this one does not rerun when nasm appears on the machine:
    // both are redone by `cargo clean -p openh264-sys2 -p hopdrone`.
    println!("cargo:rerun-if-changed=build.rs");
    let arch = env::var("CARGO_CFG_TARGET_ARCH").unwrap_or_default();
    let os = env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    let (kind, why) = if env::var_os("OPENH264_NO_ASM").is_some() {
        ("none", "OPENH264_NO_ASM is set".to_string())
    } else {
        match arch.as_str() {
            "x86_64" | "x86" => match find_nasm() {
                Ok(found) => ("nasm", found),
                Err(e) => {
                    println!(
                        "cargo:warning=openh264 is built without its SIMD kernels ({e}): \
                         decoding takes about 8 % more instructions (docs/video.md) and the \
                         simulator's encoder loses its SIMD motion search; install nasm \
                         (apt-get install nasm), then `cargo clean -p openh264-sys2 -p hopdrone` \
                         and build again"
                    );
                    ("none", e)
                }
            },
            "aarch64" | "arm" if os != "windows" => (
                "neon",
                format!("{arch} NEON kernels, assembled by the C compiler"),
            ),
            _ => ("none", format!("openh264 has no assembly for {arch}")),
        }
    };
    println!("cargo:rustc-env=HOPDRONE_OPENH264_ASM={kind}");
    println!("cargo:rustc-env=HOPDRONE_OPENH264_ASM_WHY={why}");
}

/// nasm-rs 0.3's `find_nasm`: the first candidate whose `-v` succeeds and names a version.
fn find_nasm() -> Result<String, String> {
    let candidates: Vec<PathBuf> = match env::var_os("NASM") {
        Some(n) => vec![PathBuf::from(n)],
        None => {
            let path = env::var_os("PATH").unwrap_or_default();
            std::iter::once(PathBuf::from("nasm"))
                .chain(env::split_paths(&path).map(|p| p.join("nasm")))
                .collect()
        }
    };
    let mut first_error = None;
    for nasm in &candidates {
        match Command::new(nasm).arg("-v").output() {
            Ok(out) if out.status.success() => {
                let text = String::from_utf8_lossy(&out.stdout);
                // "NASM version 2.16.01 compiled on …": nasm-rs reads the third word.
                if let Some(v) = text.split(' ').nth(2) {
                    return Ok(format!("nasm {} ({})", v.trim(), nasm.display()));
                }
                first_error.get_or_insert(format!("{} -v printed no version", nasm.display()));
            }
            Ok(_) => {
                first_error.get_or_insert(format!("{} -v failed", nasm.display()));
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                first_error.get_or_insert("nasm not found".into());
            }
            Err(e) => {
                first_error.get_or_insert(format!("could not run {}: {e}", nasm.display()));
            }
        }
    }
    Err(first_error.unwrap_or_else(|| "nasm not found".into()))
}

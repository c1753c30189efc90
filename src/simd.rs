//! Which builds of the hot loops this CPU runs, shared by every module that has them.
//!
//! The crate is compiled for baseline x86-64 (SSE2), so that one binary runs on any PC. The loops
//! that gain most from wider vectors (Hopfield's popcounts, the detector's adaptive threshold) are
//! also compiled for AVX2 and chosen at run time, as OpenCV does; both builds give the same
//! results, which the tests check. On aarch64 NEON is part of the baseline, so there is no second
//! build.

/// Whether this CPU runs the `popcnt`/AVX2 builds (detected once, cached). Setting
/// `HOPDRONE_NO_SIMD=1` before the first call forces the portable builds (the tests use it to
/// check that both give the same results).
#[inline]
pub fn enabled() -> bool {
    static SIMD: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *SIMD.get_or_init(|| {
        if std::env::var_os("HOPDRONE_NO_SIMD").is_some_and(|v| v != "0") {
            return false;
        }
        #[cfg(target_arch = "x86_64")]
        {
            std::is_x86_feature_detected!("popcnt") && std::is_x86_feature_detected!("avx2")
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            false
        }
    })
}

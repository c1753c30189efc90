//! Property test: any homography inside the envelope (a convex view of a marker ≥ ~80 px, sides
//! within a 2.5:1 ratio, anywhere in the frame) decodes exactly with corners within 1 px.
mod common_detect;
use common_detect::*;

use glam::Vec2;
use hopdrone::detect::quad::is_convex;
use hopdrone::render::scene::{MarkerPlacement, Scene};
use hopdrone::GridSize;
use proptest::prelude::*;

fn quad_strategy() -> impl Strategy<Value = [Vec2; 4]> {
    (
        250.0f32..710.0,
        200.0f32..520.0,
        90.0f32..260.0,
        0.0f32..360.0,
        proptest::array::uniform8(-0.15f32..0.15),
    )
        .prop_map(|(cx, cy, side, roll, jitter)| {
            let (s, c) = roll.to_radians().sin_cos();
            let half = side / 2.0;
            let base = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
            let mut q = [Vec2::ZERO; 4];
            for (i, (x, y)) in base.into_iter().enumerate() {
                let p = Vec2::new(
                    x * half + jitter[2 * i] * side,
                    y * half + jitter[2 * i + 1] * side,
                );
                q[i] = Vec2::new(cx + c * p.x - s * p.y, cy + s * p.x + c * p.y);
            }
            q
        })
}

fn sides_ok(q: &[Vec2; 4]) -> bool {
    let s: Vec<f32> = (0..4).map(|i| q[i].distance(q[(i + 1) % 4])).collect();
    let (min, max) = (
        s.iter().cloned().fold(f32::MAX, f32::min),
        s.iter().cloned().fold(0.0, f32::max),
    );
    is_convex(q) && min >= 70.0 && max <= 2.5 * min
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn random_homographies_decode_exactly(q in quad_strategy(), grid_seed in 0u64..10_000, noise in 0.0f32..3.0) {
        prop_assume!(sides_ok(&q));
        let det = detector();
        let g = random_grid(GridSize::DEFAULT, grid_seed);
        let r = Scene::new().marker(MarkerPlacement::with_corners(g, q)).noise(noise).seed(grid_seed).render();
        prop_assume!(r.markers[0].visible);
        let dets = det.detect(&r.image);
        prop_assert_eq!(dets.len(), 1, "{} detections", dets.len());
        let m = compare(&dets[0], &r.markers[0]);
        prop_assert!(m.is_some(), "bits wrong");
        let (_, err) = m.unwrap();
        prop_assert!(err <= 1.0, "corner error {}", err);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Nothing from outside may panic: arbitrary sizes (including 0 and 1) and contents, with
    /// and without decimation.
    #[test]
    fn arbitrary_images_never_panic(
        w in 0u32..90,
        h in 0u32..90,
        seed in any::<u64>(),
        blocky in any::<bool>(),
        decimate in 0u32..4,
    ) {
        use hopdrone::detect::{Detector, DetectorConfig};
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let cell = rng.random_range(1..8u32);
        let levels: Vec<u8> = (0..64).map(|_| if rng.random_bool(0.5) { rng.random_range(0..40) } else { rng.random_range(200..=255) }).collect();
        let img = image::GrayImage::from_fn(w, h, |x, y| {
            if blocky {
                image::Luma([levels[((x / cell * 7 + y / cell * 13) % 64) as usize]])
            } else {
                image::Luma([(x.wrapping_mul(2654435761).wrapping_add(y.wrapping_mul(40503)) ^ seed as u32) as u8])
            }
        });
        let det = Detector::new(DetectorConfig { decimate, ..Default::default() });
        let (dets, times) = det.detect_timed(&img);
        prop_assert!(times.total >= times.decode);
        for d in dets {
            prop_assert!(d.corners.iter().all(|c| c.is_finite()));
        }
    }
}

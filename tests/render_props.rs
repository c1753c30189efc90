//! Properties of the scene renderer over random poses: the drawn marker covers exactly the area
//! of its ground-truth quad, and every data cell shows its colour at its true centre.

use glam::Vec2;
use hopdrone::render::{Background, MarkerPlacement, Scene};
use hopdrone::{BitGrid, GridSize};
use proptest::prelude::*;

fn shoelace(c: &[Vec2; 4]) -> f32 {
    (0..4)
        .map(|i| {
            let (a, b) = (c[i], c[(i + 1) % 4]);
            a.x * b.y - b.x * a.y
        })
        .sum::<f32>()
        / 2.0
}

/// Sub-samples per axis for the area property (the renderer's default is 4).
const AA: u32 = 16;

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// An all-black marker without quiet zone on white: the darkness summed over the image is the
    /// area of the true border quad (anti-aliased edges count their covered fraction).
    #[test]
    fn drawn_area_equals_the_true_quad_area(
        distance in 0.6f64..3.0,
        yaw in -60f64..60.0,
        pitch in -60f64..60.0,
        roll in -180f64..180.0,
        ox in -0.2f64..0.2,
        oy in -0.15f64..0.15,
    ) {
        let black = BitGrid::filled(GridSize::DEFAULT, false);
        let m = MarkerPlacement::at_distance(black, 0.2, distance)
            .angles(yaw, pitch, roll)
            .offset(ox * distance, oy * distance)
            .quiet(0);
        let mut scene = Scene::new().background(Background::Flat(255)).marker(m);
        scene.antialias = AA;
        let out = scene.render();
        let t = &out.markers[0];
        prop_assume!(t.visible);
        let dark: f64 = out.image.pixels().map(|p| (255 - p[0]) as f64 / 255.0).sum();
        let area = shoelace(&t.corners) as f64;
        let perimeter: f64 = (0..4).map(|i| t.corners[i].distance(t.corners[(i + 1) % 4]) as f64).sum();
        prop_assert!(area > 0.0, "clockwise corners have positive area in a y-down image");
        // Sampling an edge pixel at AA×AA points misses at most 1/(2·AA) of its area per unit of
        // edge length (per sub-column the sampled height is off by at most half a sub-row; the
        // line's slope within the sub-column cancels), and 8-bit values round each of about two
        // edge pixels per unit length by at most 1/510: the bound is (1/(2·AA) + 2/510)·perimeter.
        // Edges aligned with the pixel grid reach it, so it cannot be much tighter (0.02 · P
        // with AA = 4 failed once by 4 px²).
        let bound = (0.5 / AA as f64 + 2.0 / 510.0) * perimeter + 1.0;
        prop_assert!(
            (dark - area).abs() <= bound,
            "dark {dark:.2} vs area {area:.2} (perimeter {perimeter:.1})"
        );
    }

    /// Cell centres, found through the truth's homography, show their cell's colour.
    #[test]
    fn cell_centres_show_their_colour(
        seed in 0u64..1000,
        distance in 0.5f64..1.5,
        yaw in -45f64..45.0,
        pitch in -45f64..45.0,
        roll in -180f64..180.0,
    ) {
        let size = GridSize::new(6, 8).unwrap();
        let bits = (0..size.cells()).map(|i| (seed >> (i % 64)) & 1 == 1 || i % 7 == 3).collect();
        let g = BitGrid::new(size, bits).unwrap();
        let m = MarkerPlacement::at_distance(g.clone(), 0.2, distance).angles(yaw, pitch, roll);
        let out = Scene::new().marker(m).render();
        let t = &out.markers[0];
        prop_assume!(t.visible);
        for r in 0..6 {
            for c in 0..8 {
                let p = t.cell_center(r, c);
                let v = out.image.get_pixel(p.x as u32, p.y as u32)[0];
                prop_assert_eq!(v, if g.get(r, c) { 255 } else { 0 }, "cell ({}, {})", r, c);
            }
        }
    }
}

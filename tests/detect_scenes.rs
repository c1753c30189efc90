//! The detector on rendered scenes: accuracy and the envelope of issue 2 ("Tests").
//! Every scene is deterministic (fixed seeds); each test asserts exact bits, corner accuracy
//! and that nothing but the markers is reported.
mod common_detect;
use common_detect::*;

use glam::Vec2;
use hopdrone::detect::{Detector, DetectorConfig};
use hopdrone::render::background::Background;
use hopdrone::render::effects::Lighting;
use hopdrone::render::scene::{MarkerPlacement, Scene};
use hopdrone::GridSize;

const CENTRE: Vec2 = Vec2::new(470.3, 351.7);

#[test]
fn clean_scenes_read_exactly_with_corners_within_half_a_pixel() {
    let det = detector();
    let mut worst = 0.0f32;
    for (i, (side, roll, centre)) in [
        (400.0, 0.0, CENTRE),
        (250.0, 10.0, Vec2::new(300.0, 250.0)),
        (160.0, 33.0, Vec2::new(700.5, 500.2)),
        (100.0, 71.0, Vec2::new(150.0, 600.0)),
        (64.0, 128.0, Vec2::new(820.0, 120.0)),
        (48.0, 200.0, Vec2::new(480.0, 360.0)),
    ]
    .into_iter()
    .enumerate()
    {
        let g = random_grid(GridSize::DEFAULT, i as u64);
        let r = facing(g, side, centre, roll).render();
        worst = worst.max(assert_all_found(
            &format!("side {side} roll {roll}"),
            &det,
            &r,
            0.5,
        ));
    }
    println!("worst corner error {worst:.3} px");
}

#[test]
fn noise_8_and_blur_1_read_exactly_within_two_pixels_from_80_px() {
    let det = detector();
    for (i, side) in [80.0, 100.0, 140.0, 200.0, 300.0, 400.0]
        .into_iter()
        .enumerate()
    {
        for seed in 0..3u64 {
            let g = random_grid(GridSize::DEFAULT, 10 + i as u64 * 3 + seed);
            let roll = (i as f32 * 23.0 + seed as f32 * 41.0) % 360.0;
            let r = facing(g, side, CENTRE + Vec2::new(seed as f32 * 40.0, 0.0), roll)
                .noise(8.0)
                .blur(1.0)
                .seed(seed)
                .render();
            assert_all_found(&format!("side {side} seed {seed}"), &det, &r, 2.0);
        }
    }
}

#[test]
fn every_15_degrees_of_in_plane_rotation() {
    let det = detector();
    let g = random_grid(GridSize::DEFAULT, 7);
    for step in 0..24 {
        let roll = step as f32 * 15.0;
        let r = facing(g.clone(), 150.0, CENTRE, roll)
            .noise(3.0)
            .seed(step)
            .render();
        assert_all_found(&format!("roll {roll}"), &det, &r, 1.0);
    }
}

#[test]
fn out_of_plane_tilt_up_to_60_degrees() {
    let det = detector();
    let g = random_grid(GridSize::DEFAULT, 8);
    for (yaw, pitch) in [
        (0.0, 0.0),
        (30.0, 0.0),
        (45.0, 0.0),
        (60.0, 0.0),
        (0.0, 60.0),
        (-60.0, 0.0),
        (0.0, -45.0),
        (40.0, 40.0),
        (-30.0, 50.0),
    ] {
        for roll in [0.0, 30.0] {
            let m = MarkerPlacement::at_distance(g.clone(), 0.2, 0.9).angles(yaw, pitch, roll);
            let r = Scene::new().marker(m).noise(2.0).seed(1).render();
            assert_all_found(
                &format!("yaw {yaw} pitch {pitch} roll {roll}"),
                &det,
                &r,
                1.0,
            );
        }
    }
}

#[test]
fn marker_side_from_400_down_to_48_px_with_mild_noise() {
    let det = detector();
    for (i, side) in [400.0, 300.0, 200.0, 150.0, 100.0, 80.0, 64.0, 56.0, 48.0]
        .into_iter()
        .enumerate()
    {
        let g = random_grid(GridSize::DEFAULT, 20 + i as u64);
        let r = facing(g, side, CENTRE, 5.0 + 17.0 * i as f32)
            .noise(3.0)
            .seed(i as u64)
            .render();
        assert_all_found(&format!("side {side}"), &det, &r, 1.0);
    }
}

#[test]
fn dark_bright_and_gradient_lighting() {
    let det = detector();
    let g = random_grid(GridSize::DEFAULT, 30);
    for (name, light) in [
        ("dark", Lighting::dark()),
        ("bright", Lighting::bright()),
        ("gradient", Lighting::strong_gradient()),
        (
            "vertical gradient",
            Lighting::default().with_gradient(0.0, 0.9 / 360.0),
        ),
    ] {
        for (side, centre) in [
            (200.0, CENTRE),
            (100.0, Vec2::new(150.0, 200.0)),
            (120.0, Vec2::new(800.0, 560.0)),
        ] {
            let r = facing(g.clone(), side, centre, 20.0)
                .lighting(light)
                .noise(2.0)
                .seed(3)
                .render();
            assert_all_found(&format!("{name} side {side} at {centre}"), &det, &r, 1.0);
        }
    }
}

#[test]
fn all_four_backgrounds_including_white_sheet_and_tv() {
    let det = detector();
    for (bi, bg) in [
        Background::Flat(90),
        Background::clutter(),
        Background::paper_on_table(),
        Background::TvDistractor,
    ]
    .into_iter()
    .enumerate()
    {
        for seed in 0..4u64 {
            let g = random_grid(GridSize::DEFAULT, 40 + seed);
            let centre = Vec2::new(250.0 + 150.0 * seed as f32, 250.0 + 60.0 * seed as f32);
            let r = facing(g, 110.0 + 30.0 * seed as f32, centre, 25.0 * seed as f32)
                .background(bg.clone())
                .noise(3.0)
                .seed(100 * bi as u64 + seed)
                .render();
            assert_all_found(&format!("{} seed {seed}", bg.name()), &det, &r, 1.0);
        }
    }
}

#[test]
fn several_markers_in_one_frame_are_all_found() {
    let det = detector();
    let places = [
        (Vec2::new(150.0, 150.0), 160.0, 0.0),
        (Vec2::new(480.0, 160.0), 120.0, 30.0),
        (Vec2::new(800.0, 170.0), 180.0, -20.0),
        (Vec2::new(200.0, 520.0), 90.0, 45.0),
        (Vec2::new(520.0, 540.0), 200.0, 80.0),
        (Vec2::new(830.0, 560.0), 64.0, 10.0),
    ];
    let mut scene = Scene::new()
        .background(Background::clutter())
        .noise(3.0)
        .seed(5);
    for (i, (c, side, roll)) in places.into_iter().enumerate() {
        scene = scene.marker(MarkerPlacement::facing(
            random_grid(GridSize::DEFAULT, 50 + i as u64),
            side,
            c,
            roll,
        ));
    }
    let r = scene.render();
    assert_eq!(r.markers.iter().filter(|t| t.visible).count(), 6);
    assert_all_found("six markers", &det, &r, 1.0);
}

#[test]
fn every_grid_size_from_4x4_to_16x16_and_non_square() {
    for (rows, cols) in [
        (4, 4),
        (6, 6),
        (8, 8),
        (12, 12),
        (16, 16),
        (5, 9),
        (12, 7),
        (4, 16),
    ] {
        let size = GridSize::new(rows, cols).unwrap();
        let det = Detector::new(DetectorConfig::for_grid(size));
        for (i, roll) in [0.0f32, 37.0, 90.0, 200.0].into_iter().enumerate() {
            let g = random_grid(size, (rows * 100 + cols + i) as u64);
            // At least ~6 px per cell across the larger side.
            let side = (cols.max(rows) as f32 + 2.0) * 9.0;
            let r = facing(g, side, CENTRE, roll)
                .noise(2.0)
                .seed(i as u64)
                .render();
            assert_all_found(&format!("{rows}x{cols} roll {roll}"), &det, &r, 1.0);
        }
    }
}

#[test]
fn one_cell_quiet_zone_is_enough() {
    let det = detector();
    for (i, bg) in [Background::Flat(40), Background::clutter()]
        .into_iter()
        .enumerate()
    {
        let g = random_grid(GridSize::DEFAULT, 60 + i as u64);
        let m = MarkerPlacement::facing(g, 150.0, CENTRE, 12.0).quiet(1);
        let r = Scene::new()
            .marker(m)
            .background(bg)
            .noise(3.0)
            .seed(i as u64)
            .render();
        assert_all_found(&format!("quiet 1 on {}", r.markers.len()), &det, &r, 1.0);
    }
}

/// Writes the benchmark's frames for looking at (`--ignored`).
#[test]
#[ignore]
fn write_bench_frames() {
    let g = random_grid(GridSize::DEFAULT, 1);
    let one = Scene::new()
        .marker(MarkerPlacement::facing(
            g,
            160.0,
            Vec2::new(480.0, 360.0),
            20.0,
        ))
        .background(Background::clutter())
        .noise(3.0)
        .seed(1)
        .render();
    let none = Scene::new()
        .background(Background::clutter())
        .noise(3.0)
        .seed(2)
        .render();
    let dir = std::env::var("OUT").unwrap_or("/tmp".into());
    one.image.save(format!("{dir}/one.png")).unwrap();
    none.image.save(format!("{dir}/none.png")).unwrap();
}

#[test]
fn canny_option_for_comparison_still_reads_markers() {
    let det = Detector::new(DetectorConfig {
        canny: true,
        ..Default::default()
    });
    for (i, side) in [200.0, 120.0].into_iter().enumerate() {
        let g = random_grid(GridSize::DEFAULT, 90 + i as u64);
        let r = facing(g, side, CENTRE, 30.0)
            .noise(2.0)
            .seed(i as u64)
            .render();
        assert_all_found(&format!("canny side {side}"), &det, &r, 1.0);
    }
}

#[test]
fn full_resolution_search_reads_the_same() {
    let det = Detector::new(DetectorConfig {
        decimate: 1,
        ..Default::default()
    });
    for (i, side) in [300.0, 100.0, 48.0].into_iter().enumerate() {
        let g = random_grid(GridSize::DEFAULT, 95 + i as u64);
        let r = facing(g, side, CENTRE, 40.0 * i as f32)
            .noise(3.0)
            .background(Background::clutter())
            .seed(i as u64)
            .render();
        assert_all_found(&format!("decimate 1 side {side}"), &det, &r, 1.0);
    }
}

/// The original system's two false positives are considered and rejected, for the right reason:
/// the white sheet around each marker (its "border" is white) and the television without a
/// marker (its edge cells are not all dark, its surroundings not a white quiet zone, or its
/// smeared icons leave cells too close to the split to read).
#[test]
fn white_sheet_and_tv_quads_are_rejected_by_the_border_checks() {
    use hopdrone::detect::Reject;
    use std::collections::HashMap;
    let det = detector();
    let tally = |trace: &hopdrone::detect::Trace, into: &mut HashMap<Reject, usize>| {
        for c in &trace.candidates {
            if let Err(e) = c.outcome {
                *into.entry(e).or_insert(0) += 1;
            }
        }
    };
    let mut paper = HashMap::new();
    for seed in 0..6u64 {
        let g = random_grid(GridSize::DEFAULT, 200 + seed);
        let r = facing(
            g,
            140.0,
            Vec2::new(300.0 + 60.0 * seed as f32, 300.0),
            10.0 * seed as f32,
        )
        .background(Background::paper_on_table())
        .noise(2.0)
        .seed(seed)
        .render();
        let (dets, _, trace) = det.detect_traced(&r.image);
        assert_eq!(dets.len(), 1, "paper seed {seed}");
        assert!(compare(&dets[0], &r.markers[0]).is_some());
        tally(&trace, &mut paper);
    }
    let sheets = paper.get(&Reject::BorderNotDark).copied().unwrap_or(0);
    assert!(
        sheets >= 4,
        "white sheets rejected for their light border: {paper:?}"
    );

    // The television itself, the screen and its bezel (40–55 % of the frame wide), is a
    // candidate in every frame, and what rejects it is one of the checks a marker passes: a
    // dark border, a light quiet zone, enough contrast, cells clear of the split (its smeared
    // icons). The frames' other candidates (clutter) are not counted.
    let mut tv = HashMap::new();
    let mut screens = 0;
    for seed in 0..10u64 {
        let r = Scene::new()
            .background(Background::TvDistractor)
            .noise(2.0)
            .seed(seed)
            .render();
        let (dets, _, trace) = det.detect_traced(&r.image);
        assert!(dets.is_empty(), "tv seed {seed}");
        let min_side = 0.3 * r.image.width() as f32;
        let before = screens;
        for c in &trace.candidates {
            let q = c.refined;
            let side = (0..4).map(|i| q[i].distance(q[(i + 1) % 4])).sum::<f32>() / 4.0;
            if side >= min_side {
                screens += 1;
                if let Err(e) = c.outcome {
                    *tv.entry(e).or_insert(0) += 1;
                }
            }
        }
        assert!(
            screens > before,
            "tv seed {seed}: the screen is a candidate"
        );
    }
    let count = |r: Reject| tv.get(&r).copied().unwrap_or(0);
    println!("paper {paper:?} tv {tv:?}");
    assert!(screens >= 10, "ten screens: {screens}");
    let by_checks = count(Reject::BorderNotDark)
        + count(Reject::QuietZoneNotLight)
        + count(Reject::LowContrast)
        + count(Reject::LowMargin);
    assert_eq!(
        by_checks, screens,
        "televisions rejected by the border, quiet-zone, contrast and margin checks: {tv:?}"
    );
}

/// A marker cut by the frame edge is either not reported or reported with its true bits: a
/// partial view never turns into a wrong reading.
#[test]
fn markers_cut_by_the_frame_edge_are_never_misread() {
    let det = detector();
    let g = random_grid(GridSize::DEFAULT, 300);
    let mut compared = 0;
    for (i, centre) in [
        Vec2::new(10.0, 360.0),
        Vec2::new(950.0, 300.0),
        Vec2::new(480.0, 5.0),
        Vec2::new(955.0, 715.0),
        Vec2::new(60.0, 360.0),
        // Touching the edge but whole: it must be read, so the test cannot pass empty.
        Vec2::new(125.0, 360.0),
    ]
    .into_iter()
    .enumerate()
    {
        let r = facing(g.clone(), 200.0, centre, 15.0 * i as f32)
            .noise(2.0)
            .seed(i as u64)
            .render();
        for d in det.detect(&r.image) {
            assert!(
                compare(&d, &r.markers[0]).is_some(),
                "misread at {centre}: {}",
                d.bits.to_bit_string()
            );
            compared += 1;
        }
    }
    assert!(compared >= 1, "no detection was compared");
    println!("{compared} detections near the edge compared with the truth");
}

/// Beyond the 48 px: 32 px across (under 3 px per cell) still reads with the default
/// decimated search.
#[test]
fn small_markers_down_to_32_px() {
    let det = detector();
    for seed in 0..5u64 {
        let g = random_grid(GridSize::DEFAULT, 500 + seed);
        let c = CENTRE + Vec2::new(seed as f32 * 7.3, seed as f32 * 3.1);
        let r = facing(g, 32.0, c, seed as f32 * 17.0)
            .noise(2.0)
            .seed(seed)
            .render();
        assert_all_found(&format!("32 px seed {seed}"), &det, &r, 1.0);
    }
}

/// Prints the envelope's edges (not asserted; the numbers in docs/detection.md come from here).
#[test]
#[ignore]
fn explore_limits() {
    for dec in [2u32, 1] {
        let det = Detector::new(DetectorConfig {
            decimate: dec,
            ..Default::default()
        });
        for side in [48.0f32, 44.0, 40.0, 36.0, 32.0, 28.0, 24.0] {
            let mut ok = 0;
            for seed in 0..10u64 {
                let g = random_grid(GridSize::DEFAULT, 500 + seed);
                let r = facing(
                    g,
                    side,
                    CENTRE + Vec2::new(seed as f32 * 7.3, seed as f32 * 3.1),
                    seed as f32 * 17.0,
                )
                .noise(2.0)
                .seed(seed)
                .render();
                if det
                    .detect(&r.image)
                    .iter()
                    .any(|d| compare(d, &r.markers[0]).is_some())
                {
                    ok += 1;
                }
            }
            println!("decimate {dec} side {side}: {ok}/10");
        }
    }
    let det = detector();
    for tilt in [60.0, 65.0, 70.0, 75.0] {
        let mut ok = 0;
        for seed in 0..8u64 {
            let g = random_grid(GridSize::DEFAULT, 600 + seed);
            let m = MarkerPlacement::at_distance(g, 0.2, 0.9).angles(
                if seed % 2 == 0 { tilt } else { 0.0 },
                if seed % 2 == 1 { tilt } else { 0.0 },
                seed as f64 * 20.0,
            );
            let r = Scene::new().marker(m).noise(2.0).seed(seed).render();
            if det
                .detect(&r.image)
                .iter()
                .any(|d| compare(d, &r.markers[0]).is_some())
            {
                ok += 1;
            }
        }
        println!("tilt {tilt}: {ok}/8");
    }
    for sigma in [8.0f32, 12.0, 16.0, 24.0] {
        let mut ok = 0;
        for seed in 0..8u64 {
            let g = random_grid(GridSize::DEFAULT, 700 + seed);
            let r = facing(g, 100.0, CENTRE, seed as f32 * 13.0)
                .noise(sigma)
                .blur(1.0)
                .seed(seed)
                .render();
            if det
                .detect(&r.image)
                .iter()
                .any(|d| compare(d, &r.markers[0]).is_some())
            {
                ok += 1;
            }
        }
        println!("noise {sigma} blur 1 side 100: {ok}/8");
    }
}

//! The flight path calls `Recognizer::recognize` once per detection per frame: once warm, it
//! must not touch the allocator at all.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use hopdrone::grid::BitGrid;
use hopdrone::hopfield::{
    EngineKind, PatternSet, RecallConfig, Recognizer, RecognizerConfig, Rule,
};

struct Counting;

static ALLOCS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn warm_recognition_allocates_nothing() {
    let set = PatternSet::builtin();
    let reads: Vec<BitGrid> = (0..40)
        .map(|i| {
            let g = set.patterns[i % 10].grid.rotated((i / 10) as i32);
            let mut b = g.bits().to_vec();
            for j in 0..(i % 30) {
                b[(j * 37 + i) % 100] ^= true;
            }
            BitGrid::new(g.size(), b).unwrap()
        })
        .collect();
    for engine in [
        "dense".parse().unwrap(),
        EngineKind::Hopfield(Rule::Hebbian),
        EngineKind::Hopfield(Rule::Storkey),
        EngineKind::Nearest,
    ] {
        let rec = Recognizer::new(
            set.clone(),
            RecognizerConfig {
                engine,
                recall: RecallConfig::passes(5),
                radius: None,
            },
        )
        .unwrap();
        for r in &reads {
            rec.recognize(r); // warm the per-thread scratch
        }
        let before = ALLOCS.load(Ordering::SeqCst);
        let mut known = 0;
        for r in &reads {
            known += rec.recognize(r).is_known() as usize;
        }
        let after = ALLOCS.load(Ordering::SeqCst);
        assert_eq!(after - before, 0, "{engine:?} allocated");
        assert!(known > 10, "{engine:?}: only {known} recognised");
    }
}

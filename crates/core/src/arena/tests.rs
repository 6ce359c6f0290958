//! Unit tests of the arena family (MODEL.md §2.1).

use super::*;

#[test]
fn tams_and_entrances_scale_with_the_team() {
    let sweep = Scenario::load("partition-sweep", &[]).expect("built-in");
    for (n, sources, caches, entrances) in [
        (10, 5, 4, 1),
        (14, 7, 6, 2),
        (20, 10, 9, 2),
        (24, 12, 11, 3),
        (30, 15, 14, 3),
    ] {
        assert_eq!(counts(&sweep, n), (sources, caches, entrances), "n = {n}");
        let a = Arena::build(&sweep, n).expect("the arena builds");
        assert_eq!(
            (
                a.sources.len(),
                a.nests.len(),
                a.caches.len(),
                a.entrances.len()
            ),
            (
                sources as usize,
                sources as usize,
                caches as usize,
                entrances as usize
            )
        );
        // Every landmark and exit lane lies inside its own region.
        for e in &a.entrances {
            for region in [Region::Source, Region::Nest] {
                let l = a.elements[e.landmark[region.index()]];
                assert_eq!(a.region_of(l.spot), Some(region), "landmark of n = {n}");
                assert_eq!(
                    a.region_of(e.exit_spot[region.index()]),
                    Some(region),
                    "exit lane of n = {n}"
                );
            }
        }
    }
    let small = Scenario::load("partition-small", &[]).expect("built-in");
    assert_eq!(
        counts(&small, 8),
        (4, 3, 1),
        "the thesis's small environment"
    );
    let large = Scenario::load("partition-large", &[]).expect("built-in");
    assert_eq!(
        counts(&large, 16),
        (8, 7, 1),
        "the thesis's large environment"
    );
    let a = Arena::build(&small, 8).expect("the arena builds");
    assert!((a.bounds[0].3 - 1.0).abs() < 1e-6, "1.0 m tall for n = 8");
}

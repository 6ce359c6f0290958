//! Unit tests for `Task` and `CacheSide`.

use super::*;

#[test]
fn index_round_trips_and_codes() {
    let codes = ["PS", "DC", "PC", "DN", "S", "H"];
    for (i, t) in Task::ALL.iter().enumerate() {
        assert_eq!(t.index(), i);
        assert_eq!(Task::from_index(i as u8), Some(*t));
        assert_eq!(t.code(), codes[i]);
        assert_eq!(t.to_string(), codes[i]);
    }
    assert_eq!(Task::from_index(6), None);
    assert_eq!(Task::from_index(255), None);
}

#[test]
fn classes() {
    let part: Vec<Task> = Task::ALL
        .into_iter()
        .filter(|t| t.is_partitioning())
        .collect();
    assert_eq!(part, vec![Task::PS, Task::DC, Task::PC, Task::DN]);
    let cache: Vec<Task> = Task::ALL.into_iter().filter(|t| t.is_cache()).collect();
    assert_eq!(cache, vec![Task::DC, Task::PC]);
    let path: Vec<Task> = Task::ALL.into_iter().filter(|t| t.is_path()).collect();
    assert_eq!(path, vec![Task::S, Task::H]);
}

#[test]
fn cache_sides() {
    assert_eq!(Task::DC.cache_side(), Some(CacheSide::Dropping));
    assert_eq!(Task::PC.cache_side(), Some(CacheSide::Picking));
    for t in [Task::PS, Task::DN, Task::S, Task::H] {
        assert_eq!(t.cache_side(), None);
    }
    assert_eq!(CacheSide::Dropping.task(), Task::DC);
    assert_eq!(CacheSide::Picking.task(), Task::PC);
}

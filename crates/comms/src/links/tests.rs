//! Unit tests for the undirected adjacency structure.

use super::*;

#[test]
fn add_is_undirected_and_deduplicated() {
    let mut l = Links::new(4);
    assert!(l.add(2, 0));
    assert!(!l.add(0, 2), "same link again");
    assert!(l.contains(0, 2) && l.contains(2, 0));
    assert_eq!(l.count(), 1);
    assert_eq!(l.degree(0), 1);
    assert_eq!(l.degree(2), 1);
}

#[test]
fn refuses_self_links_and_out_of_range() {
    let mut l = Links::new(3);
    assert!(!l.add(1, 1));
    assert!(!l.add(1, 3));
    assert!(!l.remove(7, 1));
    assert_eq!(l.count(), 0);
    assert_eq!(l.degree(9), 0);
    assert!(l.neighbours(9).is_empty());
}

#[test]
fn remove_and_sorted_neighbours() {
    let mut l = Links::new(5);
    for b in [4, 1, 3] {
        l.add(0, b);
    }
    assert_eq!(l.neighbours(0), &[1, 3, 4]);
    assert!(l.remove(3, 0));
    assert!(!l.remove(3, 0));
    assert_eq!(l.neighbours(0), &[1, 4]);
    assert!(l.neighbours(3).is_empty());
    assert_eq!(l.edges(), vec![(0, 1), (0, 4)]);
}

#[test]
fn connectivity() {
    let mut l = Links::new(4);
    l.add(0, 1);
    l.add(2, 3);
    assert!(!l.is_connected());
    l.add(1, 2);
    assert!(l.is_connected());
    assert!(Links::new(1).is_connected());
}

//! Unit tests of the detection measures: windows from the change and from the evidence, false detections, degrees per piece.

use super::*;

/// A trace row of robot 0 at `step`: an event on `task` whose activity began at `began`.
fn row(step: u64, task: Task, began: u64, detection: Option<Detection>) -> RobotTraceRow {
    RobotTraceRow {
        step,
        robot: forage_core::RobotId(0),
        pnp: 1.0,
        gamma: Some(0.0),
        detection,
        aimed_degree: Some(2),
        degree: 2,
        task,
        t_m: (step - began) as f64,
        emitter: forage_core::RobotId(0),
        began,
        completed: true,
        estimates: [0.0; 6],
    }
}

fn up_at_100() -> Schedule {
    Schedule {
        name: "step-up".into(),
        pieces: vec![(0, 10), (100, 1000)],
    }
}

/// Events after the change at 100: PS (not evidence), DC begun before the change (not
/// evidence), PS, DC begun after it (evidence, 4th event), PS with an up detection (5th),
/// then a false down detection much later.
fn trace() -> Vec<RobotTraceRow> {
    vec![
        row(50, Task::PS, 0, Some(Detection::Down)),
        row(110, Task::PS, 60, None),
        row(120, Task::DC, 90, None),
        row(130, Task::PS, 100, None),
        row(200, Task::DC, 100, None),
        row(210, Task::PS, 150, Some(Detection::Up)),
        row(220, Task::PS, 150, None),
        row(900, Task::PS, 800, Some(Detection::Down)),
    ]
}

#[test]
fn evidence_is_a_cache_activity_begun_after_the_change() {
    assert!(is_evidence(&row(200, Task::DC, 100, None), 100));
    assert!(is_evidence(&row(200, Task::PC, 150, None), 100));
    assert!(!is_evidence(&row(200, Task::DC, 99, None), 100));
    assert!(!is_evidence(&row(200, Task::PS, 150, None), 100));
    assert!(!is_evidence(&row(200, Task::H, 150, None), 100));
}

#[test]
fn a_window_from_the_change_counts_events_from_the_change() {
    let mut q = DetectionQuality::default();
    q.add(&trace(), 1, 1000, &up_at_100(), 5, WindowStart::Change);
    assert_eq!((q.up_cases, q.up_detected), (1, 1));
    assert_eq!(q.events_to_detection, 5);
    assert_eq!(q.steps_to_detection, 110);
    assert_eq!((q.evidence_cases, q.events_to_evidence), (1, 4));
    assert_eq!(q.evidence_in_first_window, 1);
    // The down before the change and the one at 900 are false; the window spans 100..=210.
    assert_eq!(q.false_detections, 2);
    assert_eq!(q.quiet_robot_steps, 1000 - 111);

    let mut short = DetectionQuality::default();
    short.add(&trace(), 1, 1000, &up_at_100(), 4, WindowStart::Change);
    assert_eq!(short.up_detected, 0, "the up is the 5th event");
    assert_eq!(
        short.false_detections, 3,
        "the up outside every window is false"
    );
}

#[test]
fn a_window_from_the_evidence_counts_events_from_the_first_evidence() {
    let mut q = DetectionQuality::default();
    q.add(&trace(), 1, 1000, &up_at_100(), 2, WindowStart::Evidence);
    assert_eq!(
        q.up_detected, 1,
        "the up is the 2nd event from the evidence"
    );
    assert_eq!(q.events_to_detection, 2);
    let mut one = DetectionQuality::default();
    one.add(&trace(), 1, 1000, &up_at_100(), 1, WindowStart::Evidence);
    assert_eq!(one.up_detected, 0);
}

#[test]
fn a_detection_against_the_change_inside_the_window_is_false() {
    let mut t = trace();
    t[2].detection = Some(Detection::Down);
    let mut q = DetectionQuality::default();
    q.add(&t, 1, 1000, &up_at_100(), 5, WindowStart::Change);
    assert_eq!(q.up_detected, 1);
    assert_eq!(q.false_detections, 3);
}

#[test]
fn without_evidence_an_evidence_window_runs_to_the_next_change_and_misses() {
    let t: Vec<RobotTraceRow> = (0..10).map(|k| row(110 + k, Task::PS, 100, None)).collect();
    let sched = Schedule {
        name: "reoccurring".into(),
        pieces: vec![(0, 1000), (100, 10), (200, 1000)],
    };
    let mut q = DetectionQuality::default();
    q.add(&t, 1, 300, &sched, 5, WindowStart::Evidence);
    assert_eq!((q.down_cases, q.down_detected), (1, 0));
    assert_eq!((q.up_cases, q.up_detected), (1, 0));
    assert_eq!(q.evidence_cases, 0);
    assert_eq!(q.evidence_in_first_window_share(), 0.0);
}

#[test]
fn degrees_are_averaged_per_piece_of_the_schedule() {
    let mut t = trace();
    for (k, r) in t.iter_mut().enumerate() {
        r.aimed_degree = Some(if r.step < 100 { 2 } else { 9 });
        r.degree = k;
    }
    t.push(RobotTraceRow {
        aimed_degree: None,
        ..row(300, Task::PS, 250, None)
    });
    let mut d = DegreeByPiece::default();
    d.add(&t, &up_at_100());
    // Before 100: the event at 50 (degree 0). From 100: 7 events, degrees 1..=7.
    assert_eq!(d.means(), vec![(2.0, 0.0), (9.0, 4.0)]);
}

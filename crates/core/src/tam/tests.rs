//! Unit tests of the TAM state machines.

use super::*;
use crate::RobotId;

#[test]
fn cache_cycles_through_its_four_states_and_holds_one_object() {
    let mut c = Cache::default();
    assert!(c.receiver_free() && !c.holds_object());
    assert_eq!(c.enter_receiver(RobotId(1), 100, 10), Some(110));
    assert_eq!(
        c.enter_receiver(RobotId(2), 101, 10),
        None,
        "a second robot cannot enter the receiver"
    );
    assert_eq!(
        c.enter_deliverer(RobotId(3), 101, 10),
        None,
        "nothing to deliver yet"
    );
    assert!(
        !c.holds_object(),
        "the receiving robot still carries the object"
    );
    c.leave_receiver();
    assert!(c.object_ready() && c.holds_object());
    assert_eq!(
        c.enter_receiver(RobotId(2), 120, 10),
        None,
        "receiver disabled while the cache holds an object"
    );
    assert_eq!(
        c.enter_deliverer(RobotId(3), 120, 1000),
        Some(1120),
        "the phase keeps the delay in force when it started"
    );
    c.leave_deliverer();
    assert!(c.receiver_free() && !c.holds_object());
}

#[test]
fn source_and_nest_admit_one_robot_at_a_time() {
    let mut s = Source::default();
    assert_eq!(s.enter(RobotId(0), 5, 25), Some(30));
    assert!(!s.is_available());
    assert_eq!(s.enter(RobotId(1), 6, 25), None);
    s.leave(false);
    assert!(s.is_available());
    let mut n = Nest::default();
    assert_eq!(n.enter(RobotId(0), 0, 25), Some(25));
    assert_eq!(n.enter(RobotId(1), 0, 25), None);
    n.leave();
    assert!(n.is_free());
}

#[test]
fn a_finite_source_is_empty_after_a_pick_until_it_produces() {
    let mut s = Source::default();
    assert_eq!(s.enter(RobotId(0), 0, 25), Some(25));
    assert!(
        !s.produce(0.0, 1.0),
        "a full source being served does not produce"
    );
    s.leave(true);
    assert!(s.empty && !s.is_available());
    assert_eq!(
        s.enter(RobotId(1), 30, 25),
        None,
        "an empty source admits nobody"
    );
    assert!(
        !s.produce(0.5, 0.4),
        "a draw above the rate produces nothing"
    );
    assert!(s.empty);
    assert!(s.produce(0.39, 0.4), "a draw below the rate produces");
    assert!(s.is_available());
    assert!(!s.produce(0.0, 1.0), "a full source does not produce again");
}

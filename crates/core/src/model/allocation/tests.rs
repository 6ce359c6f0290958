//! The allocation world's invariants and rules (MODEL.md §3.1-3.3): production statistics,
//! the TAMs' Hi/Bye bookkeeping, one robot per door opening, the turn-back of a blocked
//! hallway, conservation of robots and objects, and determinism.

use forage_comms::Medium;
use forage_decision::AllocationKind;

use super::{Allocation, Stage};
use crate::arena::{Arena, Region};
use crate::robot::{Mode, RobotId, node, robot_at};
use crate::scenario::Scenario;
use crate::{Episode, EpisodeConfig};

/// `name` with `sets`, after phi = phi_l = 1: `"range-max"` (the default) reads the reference
/// curves, which forage-lab fills from the built-in curves and core does not know
/// (`range_max_reads_phi_off_the_reference_curves` tests it).
fn scenario(name: &str, sets: &[&str]) -> Scenario {
    let sets: Vec<String> = [
        "allocation.decision.phi=1.0",
        "allocation.decision.phi_l=1.0",
    ]
    .iter()
    .chain(sets)
    .map(|s| s.to_string())
    .collect();
    Scenario::load(name, &sets).expect("scenario")
}

/// `"range-max"` resolves phi and phi_l to 1/a off `allocation.reference` (a the largest
/// decrease of s on the envelopes up to the team), and is refused, naming the key, without it.
#[test]
fn range_max_reads_phi_off_the_reference_curves() {
    let load = |sets: &[&str]| {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        Scenario::load("allocation-small", &sets).expect("scenario")
    };
    // Room 2's s: 4 2 1 1 ...: its decrease of 2 from 1 to 2 robots is the largest (room 0's
    // s 3 2 1 decreases by 1), so phi = phi_l = 1/2.
    let f = |s: &[f64]| {
        let mut acc = 0.0;
        let f: Vec<String> = (0..16)
            .map(|i| {
                acc += s.get(i).copied().unwrap_or(0.5);
                format!("{acc}")
            })
            .collect();
        format!("[{}]", f.join(", "))
    };
    let reference = format!(
        "allocation.reference=[{}, {}, {}]",
        f(&[3.0, 2.0, 1.0]),
        f(&[1.0, 1.0, 0.5]),
        f(&[4.0, 2.0, 1.0, 1.0])
    );
    for kind in [AllocationKind::D, AllocationKind::Ss, AllocationKind::SsTam] {
        let cfg = EpisodeConfig::new(load(&[&reference]), kind, "constant-short", 1);
        let mut cfg = cfg;
        cfg.steps = Some(1000);
        let out = Episode::new(cfg).expect("episode").run();
        let al = out.allocation().expect("allocation");
        assert_eq!((al.phi, al.phi_l), (Some(0.5), Some(0.5)), "{kind}");
        let cfg = EpisodeConfig::new(load(&[]), kind, "constant-short", 1);
        let err = Episode::new(cfg).err().expect("refused").to_string();
        let key = if kind == AllocationKind::D {
            "allocation.decision.phi"
        } else {
            "allocation.decision.phi_l"
        };
        assert!(
            err.contains(key) && err.contains("range-max"),
            "{kind}: {err}"
        );
    }
    // A number needs no curves; `stay` and `move` read neither.
    for (kind, sets) in [
        (AllocationKind::D, &["allocation.decision.phi=0.7"][..]),
        (AllocationKind::Ss, &["allocation.decision.phi_l=0.7"][..]),
        (AllocationKind::Stay, &[][..]),
        (AllocationKind::Move, &[][..]),
    ] {
        let cfg = EpisodeConfig::new(load(sets), kind, "constant-short", 1);
        assert!(Episode::new(cfg).is_ok(), "{kind}");
    }
}

fn episode(name: &str, kind: AllocationKind, seed: u64, sets: &[&str]) -> Episode {
    let cfg = EpisodeConfig::new(scenario(name, sets), kind, "constant-short", seed);
    Episode::new(cfg).expect("episode")
}

/// A room whose sources are all emptied at once after every tick produces 25 * Op objects per
/// 1,000 steps on average (5 sources, 5 ticks): 25 at 100 %, 5 at 20 %, within 4 binomial
/// standard errors over 400 periods.
#[test]
fn production_matches_its_rate_when_sources_are_emptied_at_once() {
    for rates in [[100, 20, 60], [0, 40, 80]] {
        let sets = [format!(
            "allocation.rates=[{},{},{}]",
            rates[0], rates[1], rates[2]
        )];
        let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
        let sc = scenario("allocation-small", &sets);
        let arena = Arena::build(&sc, sc.robots).expect("arena");
        let mut tams = crate::tam::Tams::new(&arena);
        tams.finite_sources = true;
        let mut medium = Medium::new(sc.robots as usize + 3, &sc.comms, 1).expect("medium");
        let rooms: Vec<Region> = (0..sc.robots)
            .map(|i| Allocation::start_room(&sc.allocation.start, RobotId(i)))
            .collect();
        let stay = AllocationKind::Stay.build(&forage_decision::allocation::AllocationSetup {
            decision: &sc.allocation.decision,
            move_every: 1,
            move_count: 1,
            range_max: None,
        });
        let mut al = Allocation::new(
            stay.into(),
            &sc.allocation,
            &rooms,
            arena.doors.len(),
            9,
            1,
            300.0,
        );
        let periods = 400u64;
        let mut produced = [0u64; 3];
        for t in 1..=periods * 1000 {
            for s in tams.sources.iter_mut() {
                s.empty = true;
            }
            al.before_controls(t, &mut medium);
            let before = al.period_produced;
            al.produce(t, &mut tams, &arena);
            for k in 0..3 {
                produced[k] += al.period_produced[k] - before[k];
            }
        }
        for k in 0..3 {
            let p = f64::from(rates[k]) / 100.0;
            let draws = (periods * 25) as f64;
            let mean = produced[k] as f64 / periods as f64;
            let sd = (draws * p * (1.0 - p)).sqrt() / periods as f64;
            let want = 25.0 * p;
            assert!(
                (mean - want).abs() <= 4.0 * sd + 1e-9,
                "room {k} at {} %: {mean:.3} objects per period, expected {want} (sd {sd:.3})",
                rates[k]
            );
        }
    }
}

/// At every period end the TAMs' count of each room equals the true count `latency` steps
/// earlier (loss 0), over whole `move` episodes; every robot is in exactly one room or one
/// hallway; at most one robot passes each door opening at a time.
#[test]
fn tams_count_what_the_floor_counted_latency_steps_earlier_and_doors_pass_one_robot() {
    let mut periods = 0;
    let mut travels = 0;
    for seed in 1..=3 {
        let mut ep = episode("allocation-small", AllocationKind::Move, seed, &[]);
        let latency = scenario("allocation-small", &[]).comms.latency as usize;
        let mut history: Vec<[u32; 3]> = Vec::new();
        while ep.t() < ep.steps() {
            ep.step();
            let al = ep.allocation().expect("allocation");
            history.push(al.true_counts(ep.robots()));
            if ep.t().is_multiple_of(1000) {
                let past = history[history.len() - 1 - latency];
                let tams = al.tam_counts().map(|c| c as u32);
                assert_eq!(tams, past, "seed {seed}, step {}", ep.t());
                periods += 1;
            }
            let mut through = vec![0u32; ep.arena().doors.len()];
            for r in ep.robots() {
                let pos = ep.world().position(r.id);
                let in_room = ep.arena().region_of(pos);
                let in_hall = ep.arena().hallway_of(pos);
                let parked = ep.world().is_parked(r.id);
                assert!(
                    parked || in_room.is_some() != in_hall.is_some(),
                    "seed {seed} step {}: robot {} at {pos:?} is in room {in_room:?} and hallway {in_hall:?}",
                    ep.t(),
                    r.id
                );
                if let Some(tr) = al.travel_of(r.id) {
                    match tr.stage {
                        Stage::AtSwitch { opens: Some(_) }
                        | Stage::Hall {
                            passed: false,
                            back: false,
                            ..
                        } => through[tr.door] += 1,
                        _ => {}
                    }
                }
            }
            assert!(
                through.iter().all(|&k| k <= 1),
                "seed {seed} step {}: {through:?} robots at one door opening",
                ep.t()
            );
        }
        travels += ep.allocation().map_or(0, |a| a.travels);
    }
    assert_eq!(periods, 30);
    assert!(travels >= 30, "only {travels} travels in 3 move episodes");
}

/// A hallway whose far door stays held by someone else ends in a turn-back after
/// `hallway_timeout`: the robot returns to its room (a failed travel), the TAMs count it
/// there again, and nobody is stuck in a hallway.
#[test]
fn a_blocked_hallway_ends_in_a_turn_back_not_a_stuck_robot() {
    let mut ep = episode(
        "allocation-small",
        AllocationKind::Move,
        4,
        &["allocation.hallway_timeout=300"],
    );
    // Room i sends robots to room i + 1: hold the far door of each of those hallways.
    let far: Vec<usize> = (0..3u16)
        .filter_map(|i| ep.arena().door_toward(Region((i + 1) % 3), Region(i)))
        .collect();
    let timeout = 300;
    let mut hall_since: Vec<Option<u64>> = vec![None; ep.robots().len()];
    while ep.t() < 6000 {
        for &d in &far {
            ep.allocation_mut().expect("allocation").door_holder[d] = Some(RobotId(u32::MAX));
        }
        ep.step();
        let al = ep.allocation().expect("allocation");
        for (i, since) in hall_since.iter_mut().enumerate() {
            let in_hall = matches!(
                al.travel_of(RobotId::from_index(i)).map(|t| t.stage),
                Some(Stage::Hall { .. })
            );
            match (in_hall, *since) {
                (true, None) => *since = Some(ep.t()),
                (false, _) => *since = None,
                (true, Some(s)) => assert!(
                    ep.t() - s <= 3 * timeout,
                    "robot {i} has been in a hallway since step {s} (now {})",
                    ep.t()
                ),
            }
        }
    }
    let al = ep.allocation().expect("allocation");
    assert_eq!(al.travels, 0, "nobody passes a held far door");
    assert!(al.failed_travels >= 3, "{} turn-backs", al.failed_travels);
    assert_eq!(
        al.tam_counts().iter().sum::<i64>()
            + al.travel
                .iter()
                .filter(|t| t.is_some_and(|t| t.left_room()))
                .count() as i64,
        16,
        "every robot counted by a room's TAMs or out in a hallway"
    );
}

/// Over 100,000 crowded steps (32 robots; the move strategy sending 3 robots per room every
/// period, and every learning strategy, with and without switching links): robots conserved
/// and each in one room or hallway, objects conserved (the sources' first objects + produced
/// = delivered + carried + waiting in sources), no wall penetration beyond 3 mm.
#[test]
fn robots_and_objects_are_conserved_over_100000_crowded_steps() {
    // The least travels each should make (SS and SS-TAM barely move: docs/notes/allocation-measurements.md).
    for (kind, steps, least) in [
        (AllocationKind::Move, 100_000, 100),
        (AllocationKind::D, 100_000, 10),
        (AllocationKind::Ss, 100_000, 1),
        (AllocationKind::SsS, 100_000, 1),
        (AllocationKind::SsTam, 100_000, 1),
        (AllocationKind::SsTamS, 100_000, 1),
        (AllocationKind::P, 100_000, 10),
        (AllocationKind::PSwitching, 100_000, 10),
    ] {
        let steps_key = format!("steps={steps}");
        let mut ep = episode(
            "allocation-large",
            kind,
            11,
            // D's earlier reading (at least one robot per order) keeps its doors busy.
            &[
                steps_key.as_str(),
                "allocation.move_count=3",
                "allocation.decision.d.min_one=true",
            ],
        );
        let initial = ep.tams().sources.len() as u64;
        let mut worst = 0.0f32;
        while ep.t() < ep.steps() {
            ep.step();
            if ep.t().is_multiple_of(50) {
                let al = ep.allocation().expect("allocation");
                let carried = ep.robots().iter().filter(|r| r.carrying).count() as u64;
                let waiting = ep.tams().objects_in_sources();
                assert_eq!(
                    initial + al.produced(),
                    ep.counters().delivered + carried + waiting,
                    "{kind} step {}",
                    ep.t()
                );
                for r in ep.robots() {
                    let id = r.id;
                    worst = worst.max(ep.world().wall_penetration(id));
                    if !ep.world().is_parked(id) {
                        let pos = ep.world().position(id);
                        assert!(
                            ep.arena().region_of(pos).is_some()
                                || ep.arena().hallway_of(pos).is_some(),
                            "{kind} step {}: robot {} at {pos:?} outside every room and hallway",
                            ep.t(),
                            r.id
                        );
                    }
                    if matches!(r.mode, Mode::InTam { .. }) {
                        assert!(ep.world().is_parked(id));
                    }
                }
            }
        }
        assert!(worst <= 0.003, "{kind}: wall penetration {worst} m");
        let al = ep.allocation().expect("allocation");
        assert!(al.travels >= least, "{kind}: {} travels", al.travels);
    }
}

/// D's decisions use no robot links: over `full`, `regular:3` and `ring` the trajectories are
/// the same (delivered, travels, every period's distribution); only the messages differ.
#[test]
fn d_over_three_structures_gives_identical_trajectories() {
    for seed in [1, 2] {
        let run = |topology: &str| {
            let mut cfg = EpisodeConfig::new(
                scenario("allocation-small", &[]),
                AllocationKind::D,
                "constant-short",
                seed,
            );
            cfg.topology = topology.parse().expect("topology");
            cfg.steps = Some(6000);
            Episode::new(cfg).expect("episode").run()
        };
        let full = run("full");
        for other in ["regular:3", "ring"] {
            let o = run(other);
            assert_eq!(o.summary.delivered, full.summary.delivered, "{other}");
            let (a, b) = (
                o.allocation().expect("allocation"),
                full.allocation().expect("allocation"),
            );
            assert_eq!(a.travels, b.travels, "{other}");
            assert_eq!(a.periods, b.periods, "{other}");
            assert_ne!(o.summary.messages_sent, full.summary.messages_sent);
        }
    }
}

/// D's protocol: every order is answered; a refusal ("Negative": the robot carries an object
/// or gave its door up) makes the TAMs order another robot; each robot is ordered at most once
/// per period.
#[test]
fn d_orders_are_answered_and_a_refusing_robot_is_replaced() {
    let mut refusals = 0;
    let mut orders = 0;
    for seed in 1..=4 {
        // The earlier reading (`d.min_one = true`) orders often: the answers are what is tested.
        let mut ep = episode(
            "allocation-small",
            AllocationKind::D,
            seed,
            &["allocation.decision.d.min_one=true"],
        );
        while ep.t() < ep.steps() {
            ep.step();
        }
        let al = ep.allocation().expect("allocation");
        // Every order is answered once; a robot that accepted and then gave its door up
        // (Eq. 13) answers "Negative" once more.
        let answers = al.accepted + al.refusals;
        assert!(al.orders + al.door_give_ups >= answers, "seed {seed}");
        // Answers still in flight at the end are at most one latency's worth.
        assert!(al.orders + al.door_give_ups - answers <= 16, "seed {seed}");
        refusals += al.refusals;
        orders += al.orders;
        let s = al.summary(ep.arena(), ep.robots());
        assert!(
            s.travels <= al.accepted,
            "a travel follows an accepted order"
        );
    }
    assert!(
        orders > 0 && refusals > 0,
        "{orders} orders, {refusals} refusals"
    );
}

/// The robot strategies learn: after a few periods every robot that stayed in its room has an
/// estimate of it, reports reached robots of other rooms, and SS-TAM's robots hold the TAMs'
/// values of the rooms they heard about; the TAMs learned f_i at the counts they held.
#[test]
fn robots_and_tams_learn_their_estimates() {
    for kind in [AllocationKind::Ss, AllocationKind::SsTam, AllocationKind::P] {
        let mut ep = episode("allocation-small", kind, 3, &["steps=4100"]);
        while ep.t() < ep.steps() {
            ep.step();
        }
        let al = ep.allocation().expect("allocation");
        let mut heard_other = 0;
        for r in ep.robots() {
            let l = al.learning_of(r.id);
            if !al.is_travelling(r.id) && l.estimate[r.region.index()].is_some() {
                heard_other += (0..3)
                    .filter(|&k| k != r.region.index() && l.estimate[k].is_some())
                    .count();
            }
            if kind == AllocationKind::SsTam {
                assert!(l.payday.is_some(), "robot {} was paid", r.id);
            }
        }
        assert!(heard_other > 10, "{kind}: {heard_other} heard estimates");
        let tl = al.tams_learning();
        for room in 0..3 {
            assert!(tl.marginal[room] >= 0.0);
            let start = [5u32, 5, 6][room];
            assert!(
                tl.curve[room].f(start).is_some(),
                "{kind}: room {room} learned f({start})"
            );
        }
    }
}

/// The `-s` variants: a robot that arrives in a room drops its links and links to robots of
/// its new room only, up to the structure's degree (ring 2, regular:3 3, full: the room);
/// the plain variant keeps its links.
#[test]
fn after_arrival_a_switching_robots_links_are_to_its_new_room_only() {
    for (topology, degree) in [("ring", 2usize), ("regular:3", 3), ("full", 15)] {
        let mut cfg = EpisodeConfig::new(
            scenario("allocation-small", &[]),
            AllocationKind::PSwitching,
            "constant-short",
            5,
        );
        cfg.topology = topology.parse().expect("topology");
        let mut ep = Episode::new(cfg).expect("episode");
        let mut rooms: Vec<Region> = ep.robots().iter().map(|r| r.region).collect();
        let mut due: Vec<(RobotId, u64, Region)> = Vec::new();
        let mut checked = 0;
        while ep.t() < ep.steps() {
            ep.step();
            for (i, r) in ep.robots().iter().enumerate() {
                if r.region != rooms[i] {
                    due.push((r.id, ep.t() + 2, r.region));
                    rooms[i] = r.region;
                }
            }
            let now = ep.t();
            let al = ep.allocation().expect("allocation");
            for &(i, at, room) in due.iter().filter(|d| d.1 == now) {
                if al.is_travelling(i) {
                    continue;
                }
                let mut nb = Vec::new();
                ep.topology()
                    .for_each_neighbour(node(i), &mut |m| nb.push(robot_at(m)));
                assert!(
                    nb.len() <= degree.max(1),
                    "{topology}: robot {i} has {} links",
                    nb.len()
                );
                for m in nb {
                    let other = &ep.robots()[m.index()];
                    assert!(
                        other.region == room || al.is_travelling(m),
                        "{topology} step {at}: robot {i} (room {room:?}) linked to robot {m} in room {:?}",
                        other.region
                    );
                }
                checked += 1;
            }
            due.retain(|d| d.1 > now);
        }
        assert!(checked >= 3, "{topology}: only {checked} arrivals checked");
    }
}

/// The wrong-clue rule in the door search (MODEL.md §1.2, §3.1; `door_search.wrong_clue`):
/// every turn is made by a robot seeking its switch, with the other door's switch of its room
/// within the vision range, and turns it about (180 degrees, give or take the 0.6 rad spread;
/// at least 4 turns in 5: the same step's obstacle avoidance may turn it again); with the rule
/// off no robot turns; and the rule changes the searches.
#[test]
fn a_robot_seeking_its_switch_turns_about_at_the_other_doors_switch() {
    let mut searches = Vec::new();
    for wrong_clue in [true, false] {
        let set = format!("allocation.door_search.wrong_clue={wrong_clue}");
        let mut ep = episode("allocation-small", AllocationKind::Move, 3, &[&set]);
        let range = scenario("allocation-small", &[]).robot.vision_range as f32;
        let (mut turns, mut about) = (0, 0);
        while ep.t() < 8000 {
            let before: Vec<(f32, bool)> = {
                let al = ep.allocation().expect("allocation");
                ep.robots()
                    .iter()
                    .map(|r| {
                        let seeking =
                            matches!(al.travel_of(r.id).map(|t| t.stage), Some(Stage::Seek));
                        (r.heading, seeking)
                    })
                    .collect()
            };
            let counted = ep.allocation().expect("allocation").wrong_clue_turns;
            ep.step();
            let al = ep.allocation().expect("allocation");
            let new = al.wrong_clue_turns - counted;
            let mut found = 0;
            for (r, &(heading, seeking)) in ep.robots().iter().zip(&before) {
                if !seeking || r.wrong_clue_until != ep.t() + 49 {
                    continue;
                }
                found += 1;
                let tr = al.travel_of(r.id).expect("still travelling");
                let pos = ep.world().position(r.id);
                let other = ep
                    .arena()
                    .doors
                    .iter()
                    .enumerate()
                    .filter(|&(d, door)| d != tr.door && door.room == r.region)
                    .map(|(_, door)| ep.arena().elements[door.switch].view_point)
                    .map(|p| (p - pos).length())
                    .fold(f32::INFINITY, f32::min);
                assert!(
                    other <= range + 0.05,
                    "robot {} turned {other} m from the other switch",
                    r.id
                );
                let turn = (r.heading - heading).rem_euclid(std::f32::consts::TAU);
                about += u64::from((turn - std::f32::consts::PI).abs() <= 0.6 + 1e-3);
            }
            assert_eq!(found, new, "step {}: every counted turn found", ep.t());
            turns += new;
        }
        let al = ep.allocation().expect("allocation");
        if wrong_clue {
            assert!(turns >= 5, "{turns} wrong-clue turns in 8,000 steps");
            // The same step's explore may turn a robot from an obstacle it touches.
            assert!(5 * about >= 4 * turns, "{about} of {turns} turns about");
        } else {
            assert_eq!(turns, 0);
        }
        assert!(
            !al.door_searches.is_empty(),
            "searches reached their switch"
        );
        searches.push(al.door_searches.clone());
    }
    assert_ne!(searches[0], searches[1], "the rule changes the searches");
}

/// The named readings reach the episode: under P, `p.thresholds = "printed"` sends more robots
/// off than the default thresholds (every robot that takes T? leaves; robots that arrived during
/// the period or are travelling skip it), and
/// `give_up.draw = "once"` gives fewer searches up than the per-look draw, which compounds P_g
/// over the looks.
#[test]
fn ps_printed_thresholds_and_the_once_draw_reach_the_episode() {
    let run = |sets: &[&str]| {
        let ep = episode("allocation-small", AllocationKind::P, 5, sets);
        let res = ep.run();
        let a = res.allocation().expect("allocation").clone();
        // Every set-off ends in one of three ways or is still under way (one per robot).
        let ended = a.travels + a.door_give_ups + a.failed_travels;
        assert!(ended <= a.set_offs && a.set_offs <= ended + 16, "{a:?}");
        (a.set_offs, a.door_give_ups, a.door_searches)
    };
    let (default_offs, default_give_ups, default_searches) = run(&[]);
    let (printed_offs, _, _) = run(&["allocation.decision.p.thresholds=printed"]);
    assert!(
        5 * printed_offs > 6 * default_offs,
        "printed {printed_offs} set-offs, properties {default_offs}"
    );
    let (_, once_give_ups, once_searches) = run(&["allocation.decision.give_up.draw=once"]);
    // per-look compounds P_g over the looks; once reads it as the share given up by t_i.
    assert!(
        once_give_ups < default_give_ups,
        "once {once_give_ups} give-ups, per-look {default_give_ups}"
    );
    assert_ne!(once_searches, default_searches);
}

/// T? runs once the last hop of the period's reports has been read, whatever `relay_hops` and
/// the latency (MODEL.md §3.3): the reports about a robot's own room it has heard at T? are all
/// it hears of that period. Before, `relay_hops = 0` took T? before any report had arrived (SS
/// then saw itself alone), and latency 0 before the relays.
#[test]
fn t_runs_after_the_last_hop_of_the_reports_is_read() {
    use super::learn::decide_step;
    // Hand-computed: the origin's hop is read `latency` steps on, each further hop at least one
    // step later, T? in the step after.
    assert_eq!(
        decide_step(1000, 3, 1),
        1004,
        "the defaults: 1000 + 3 * 1 + 1"
    );
    assert_eq!(decide_step(1000, 0, 1), 1002);
    assert_eq!(decide_step(1000, 1, 1), 1002);
    assert_eq!(decide_step(1000, 3, 0), 1003);
    assert_eq!(decide_step(1000, 2, 5), 1011);
    assert_eq!(decide_step(u64::MAX - 1, 64, 1), u64::MAX);
    for (hops, latency, structure) in [
        (0u32, 1u64, "full"),
        (1, 1, "full"),
        (3, 1, "ring"),
        (3, 0, "ring"),
        (2, 3, "ring"),
    ] {
        let sets = [
            format!("allocation.decision.relay_hops={hops}"),
            format!("comms.latency={latency}"),
        ];
        let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
        let mut cfg = EpisodeConfig::new(
            scenario("allocation-small", &sets),
            AllocationKind::Ss,
            "constant-short",
            1,
        );
        cfg.topology = structure.parse().expect("structure");
        let mut ep = Episode::new(cfg).expect("episode");
        let heard = |ep: &Episode| -> usize {
            let al = ep.allocation().expect("allocation");
            al.learn.iter().map(|l| l.heard_here.len()).sum()
        };
        let decide = decide_step(1000, hops, latency);
        while ep.t() < decide {
            ep.step();
        }
        let at_t = heard(&ep);
        for _ in 0..5 {
            ep.step();
        }
        let later = heard(&ep);
        let what = format!("relay_hops {hops}, latency {latency}, {structure}");
        assert!(at_t > 0, "{what}: a report heard by T?");
        assert_eq!(
            at_t, later,
            "{what}: every report read by T? at step {decide}"
        );
    }
}

/// `allocation-small` under SS (seed 1) with `door_search.learning = learning` and P_g about
/// 1 (Eq. 13's O = 50: a search is given up at the first look without the switch), after one
/// step, robot 0 ordered to the next room; and robot 0's room.
fn ordered_off_at_once(learning: &str) -> (Episode, Region) {
    let sets = [
        "allocation.decision.give_up.o=50.0".to_string(),
        format!("allocation.door_search.learning={learning}"),
    ];
    let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
    let mut ep = episode("allocation-small", AllocationKind::Ss, 1, &sets);
    ep.step();
    let home = ep.robots()[0].region;
    ep.allocation_mut().expect("allocation").ordered[0] = Some(Region((home.0 + 1) % 3));
    (ep, home)
}

/// A robot that gives its door search up never left its room (MODEL.md §3.3: s_i^l "measured
/// at each period end it spent wholly in i", "Bye when the robot passes its door";
/// `door_search.learning = "in-room"`, the default): it learns its s_i^l at the period end as
/// its roommates do. Under the earlier reading (`"set-off"`) the period was lost to it.
#[test]
fn a_robot_that_gave_its_door_search_up_learns_its_period_in_its_room() {
    for (learning, learns) in [("in-room", true), ("set-off", false)] {
        let (mut ep, home) = ordered_off_at_once(learning);
        while ep.allocation().expect("allocation").door_give_ups == 0 && ep.t() < 999 {
            ep.step();
        }
        while ep.t() < 1000 {
            ep.step();
        }
        let al = ep.allocation().expect("allocation");
        assert_eq!(al.door_give_ups, 1, "{learning}");
        assert_eq!(
            al.travels + al.failed_travels,
            0,
            "{learning}: nobody left a room"
        );
        assert_eq!(ep.robots()[0].region, home);
        let mate = (1..ep.robots().len())
            .find(|&j| ep.robots()[j].region == home)
            .expect("a roommate");
        assert!(al.learn[mate].estimate[home.index()].is_some());
        assert_eq!(
            al.learn[0].estimate[home.index()].is_some(),
            learns,
            "{learning}: robot 0 (in room {} all period) learns s_i^l: {:?}",
            home.0,
            al.learn[0].estimate
        );
        assert_eq!(al.learn[0].eligible, learns, "{learning}");
    }
}

/// Eq. 13's t_hat is the time to pick and drop one object (MODEL.md §3.4): under `"in-room"`
/// the steps of a given-up door search (set-off to give-up, both included) are left out of the
/// cycle it interrupted; under `"set-off"` they were counted into it. Hand-computed from the
/// steps: t_hat = 0.4 t_hat0 + 0.6 took.
#[test]
fn a_given_up_door_search_is_no_part_of_the_pick_and_drop_time() {
    for learning in ["in-room", "set-off"] {
        let (mut ep, _) = ordered_off_at_once(learning);
        let (t_hat0, cycle0) = {
            let l = &ep.allocation().expect("allocation").learn[0];
            (l.t_hat, l.cycle_start)
        };
        let mut since = None;
        let mut gave_up = None;
        let mut delivered = None;
        while delivered.is_none() && ep.t() < 5000 {
            let before = ep.allocation().expect("allocation").learn[0].t_hat;
            ep.step();
            let al = ep.allocation().expect("allocation");
            if let Some(tr) = &al.travel[0] {
                assert!(gave_up.is_none(), "{learning}: robot 0 set off again");
                since = Some(tr.since);
            } else if since.is_some() && gave_up.is_none() {
                assert_eq!(al.door_give_ups, 1, "{learning}");
                gave_up = Some(ep.t() - 1);
            }
            if al.learn[0].t_hat != before {
                delivered = Some(ep.t() - 1);
            }
        }
        let (since, gave_up, delivered) = (
            since.expect("set off"),
            gave_up.expect("gave up"),
            delivered.expect("delivered"),
        );
        assert!(
            gave_up - since < 50,
            "{learning}: the search was given up at once"
        );
        let search = gave_up - since + 1;
        let took = match learning {
            "in-room" => delivered + 1 - cycle0 - search,
            _ => delivered + 1 - cycle0,
        } as f64;
        let t_hat = ep.allocation().expect("allocation").learn[0].t_hat;
        let want = 0.4 * t_hat0 + 0.6 * took;
        assert!(
            (t_hat - want).abs() < 1e-9,
            "{learning}: t_hat {t_hat}, want {want} (set off {since}, gave up {gave_up}, \
             delivered {delivered}, cycle from {cycle0})"
        );
    }
}

//! forage's allocation strategies as [`AllocationStrategy`]s: `stay`, `move`, `d`, `ss`,
//! `ss-tam`, `p` and the `-s` variants (the same rules with switching links). The rules are
//! `strategies.rs`'s; this file only says which rule a strategy reads and from what.

use super::AllocationKind;
use super::params::{AllocationDecisionParams, DPending, DRule};
use super::strategies::{Order, d_gain_order, d_thesis_order, p_choice, ss_departure};
use super::strategy::{AllocationSetup, AllocationStrategy, RobotView, TamView};
use super::{r_hat_ss, r_hat_ss_tam};

/// `stay`: every robot keeps its room.
#[derive(Clone, Copy, Debug)]
struct Stay;

impl AllocationStrategy for Stay {
    fn name(&self) -> &str {
        AllocationKind::Stay.name()
    }
    fn learns(&self) -> bool {
        false
    }
}

/// `move`: the test schedule (every `every`-th period, `count` robots of each room go to the
/// next room, cyclically).
#[derive(Clone, Copy, Debug)]
struct Move {
    every: u32,
    count: u32,
}

impl AllocationStrategy for Move {
    fn name(&self) -> &str {
        AllocationKind::Move.name()
    }
    fn learns(&self) -> bool {
        false
    }
    fn scheduled_move(&self, period: u64, room: usize, rooms: usize) -> Option<(usize, u32)> {
        period
            .is_multiple_of(u64::from(self.every))
            .then_some(((room + 1) % rooms, self.count))
    }
}

/// `d`: the rooms' TAMs order robots out (D-R1/D-R2 or the gain rule, `d.rule`).
#[derive(Clone, Debug)]
struct D {
    params: AllocationDecisionParams,
    /// The thesis rule's phi, resolved.
    phi: f64,
}

impl AllocationStrategy for D {
    fn name(&self) -> &str {
        AllocationKind::D.name()
    }
    fn tams_order(&self) -> bool {
        true
    }
    fn skips_robots_in_flight(&self) -> bool {
        self.params.d.pending == DPending::Counted
    }
    fn tam_order(&self, v: &TamView<'_>) -> Option<Order> {
        let counts = match self.params.d.pending {
            DPending::Counted => v.counts_in_flight,
            DPending::Ignored => v.counts,
        };
        let s_i = (v.marginal)(v.room, counts[v.room]);
        let r_i = counts[v.room];
        match self.params.d.rule {
            DRule::Thesis => {
                let nb: Vec<(usize, f64)> = v
                    .others
                    .iter()
                    .map(|&k| (k, (v.marginal)(k, counts[k])))
                    .collect();
                d_thesis_order(s_i, r_i, &nb, self.phi, self.params.d.min_one)
            }
            DRule::Gain => {
                let gains: Vec<(usize, f64)> = v
                    .others
                    .iter()
                    .map(|&k| (k, (v.gain)(k, counts[k])))
                    .collect();
                d_gain_order(
                    s_i,
                    r_i,
                    &gains,
                    self.params.dead_band(),
                    self.params.d.gain_phi,
                )
            }
        }
    }
}

/// `ss` and `ss-tam` (and their `-s` variants): S-R1 and the leaving probability, on the
/// robot's own and heard estimates (`ss`) or on the TAMs' values (`ss-tam`).
#[derive(Clone, Copy, Debug)]
struct Ss {
    kind: AllocationKind,
    tam: bool,
    switching: bool,
    phi_l: f64,
}

impl AllocationStrategy for Ss {
    fn name(&self) -> &str {
        self.kind.name()
    }
    fn switching(&self) -> bool {
        self.switching
    }
    fn reports_tam_values(&self) -> bool {
        self.tam
    }
    fn robot_choice(&self, v: &RobotView<'_>, draw: &mut dyn FnMut() -> f64) -> Option<usize> {
        let (s_i, nb, r_hat) = if self.tam {
            let nb: Vec<(usize, f64)> = v
                .others
                .iter()
                .filter_map(|&k| v.tam_heard[k].map(|s| (k, s)))
                .collect();
            let (u, s) = v.payday.unwrap_or((0.0, f64::NAN));
            let own = v.estimate[v.room].unwrap_or(0.0);
            (Some(s).filter(|s| s.is_finite()), nb, r_hat_ss_tam(u, own))
        } else {
            let nb: Vec<(usize, f64)> = v
                .others
                .iter()
                .filter_map(|&k| v.estimate[k].map(|s| (k, s)))
                .collect();
            (v.estimate[v.room], nb, r_hat_ss(v.heard_here))
        };
        let departure = s_i.and_then(|s| ss_departure(r_hat, s, &nb, self.phi_l))?;
        departure.decide(draw())
    }
}

/// `p` (and `p-s`): the three-way thresholds on the robot's own over the heard estimates.
#[derive(Clone, Copy, Debug)]
struct P {
    kind: AllocationKind,
    switching: bool,
    rho: f64,
    thresholds: super::PThresholds,
}

impl AllocationStrategy for P {
    fn name(&self) -> &str {
        self.kind.name()
    }
    fn switching(&self) -> bool {
        self.switching
    }
    fn robot_choice(&self, v: &RobotView<'_>, draw: &mut dyn FnMut() -> f64) -> Option<usize> {
        let s_i = v.estimate[v.room]?;
        let candidate = |n: usize| v.others.get(n).and_then(|&k| v.estimate[k].map(|s| (k, s)));
        let (j, k) = (candidate(0), candidate(1));
        p_choice(s_i, j, k, self.rho, self.thresholds, draw())
    }
}

impl AllocationKind {
    /// The key of `phi` or `phi_l` that this strategy reads and that is `"range-max"` with no
    /// curves to resolve it (`setup.range_max` is `None`), if any: the engine refuses such a
    /// scenario before [`build`](Self::build).
    pub fn unresolved(self, setup: &AllocationSetup<'_>) -> Option<&'static str> {
        let dp = setup.decision;
        let missing = |c: super::Cooperation| c.resolve(setup.range_max).is_none();
        match self.rule() {
            AllocationKind::D if dp.d.rule == DRule::Thesis && missing(dp.phi) => {
                Some("allocation.decision.phi")
            }
            AllocationKind::Ss | AllocationKind::SsTam if missing(dp.phi_l) => {
                Some("allocation.decision.phi_l")
            }
            _ => None,
        }
    }

    /// The strategy of this name, with the scenario's constants. A `"range-max"` phi or phi_l
    /// that [`unresolved`](Self::unresolved) names reads as 1 (the earlier reading): the
    /// engine never builds one.
    pub fn build(self, setup: &AllocationSetup<'_>) -> Box<dyn AllocationStrategy> {
        let switching = self.switching();
        let dp = setup.decision;
        let resolved = |c: super::Cooperation| c.resolve(setup.range_max).unwrap_or(1.0);
        match self {
            AllocationKind::Stay => Box::new(Stay),
            AllocationKind::Move => Box::new(Move {
                every: setup.move_every,
                count: setup.move_count,
            }),
            AllocationKind::D => Box::new(D {
                params: dp.clone(),
                phi: resolved(dp.phi),
            }),
            AllocationKind::Ss
            | AllocationKind::SsS
            | AllocationKind::SsTam
            | AllocationKind::SsTamS => Box::new(Ss {
                kind: self,
                tam: self.rule() == AllocationKind::SsTam,
                switching,
                phi_l: resolved(dp.phi_l),
            }),
            AllocationKind::P | AllocationKind::PSwitching => Box::new(P {
                kind: self,
                switching,
                rho: dp.rho,
                thresholds: dp.p.thresholds,
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn built(k: AllocationKind) -> Box<dyn AllocationStrategy> {
        k.build(&AllocationSetup {
            decision: &AllocationDecisionParams::default(),
            move_every: 2,
            move_count: 3,
            // phi = phi_l = 1, the values the tests' hand computations use.
            range_max: Some(1.0),
        })
    }

    #[test]
    fn range_max_without_curves_is_named_for_the_strategies_that_read_it() {
        let mut dp = AllocationDecisionParams::default();
        let setup = |dp: &AllocationDecisionParams, range_max| {
            AllocationKind::ALL.map(|k| {
                k.unresolved(&AllocationSetup {
                    decision: dp,
                    move_every: 1,
                    move_count: 1,
                    range_max,
                })
            })
        };
        let phi = Some("allocation.decision.phi");
        let phi_l = Some("allocation.decision.phi_l");
        let want = AllocationKind::ALL.map(|k| match k.rule() {
            AllocationKind::D => phi,
            AllocationKind::Ss | AllocationKind::SsTam => phi_l,
            _ => None,
        });
        assert_eq!(setup(&dp, None), want);
        assert_eq!(setup(&dp, Some(0.25)), [None; 9]);
        // A number needs no curves; the gain rule reads d.gain_phi, not phi.
        dp.phi = super::super::Cooperation::Value(2.0);
        dp.phi_l = super::super::Cooperation::Value(2.0);
        assert_eq!(setup(&dp, None), [None; 9]);
        dp.phi = super::super::Cooperation::RangeMax;
        dp.d.rule = DRule::Gain;
        assert_eq!(setup(&dp, None), [None; 9]);
    }

    #[test]
    fn each_kind_builds_its_own_rule_and_properties() {
        for k in AllocationKind::ALL {
            let s = built(k);
            assert_eq!(s.name(), k.name());
            assert_eq!(s.switching(), k.switching(), "{k}");
            assert_eq!(
                s.learns(),
                !matches!(k, AllocationKind::Stay | AllocationKind::Move),
                "{k}"
            );
            assert_eq!(s.tams_order(), k == AllocationKind::D, "{k}");
            assert_eq!(
                s.reports_tam_values(),
                k.rule() == AllocationKind::SsTam,
                "{k}"
            );
        }
        let m = built(AllocationKind::Move);
        assert_eq!(m.scheduled_move(4, 2, 3), Some((0, 3)), "every 2nd period");
        assert_eq!(m.scheduled_move(3, 0, 3), None);
        assert_eq!(built(AllocationKind::D).scheduled_move(4, 0, 3), None);
    }

    #[test]
    fn robot_rules_read_their_views_and_draw_only_what_they_need() {
        let others = [1, 2];
        let view = |estimate: &'static [Option<f64>], heard_here: usize| RobotView {
            room: 0,
            others: &others,
            estimate,
            tam_heard: &[None, None, None],
            payday: None,
            heard_here,
        };
        let draws = std::cell::Cell::new(0u32);
        let draw = |x: f64| {
            let draws = &draws;
            move || {
                draws.set(draws.get() + 1);
                x
            }
        };
        // SS: r_hat = 2 robots heard here, s_i = 2, best neighbour s_2 = 6: p = 0.5 * 4 / 2 =
        // 1, so any draw leaves for room 2.
        let ss = built(AllocationKind::Ss);
        let v = view(&[Some(2.0), Some(3.0), Some(6.0)], 1);
        assert_eq!(ss.robot_choice(&v, &mut draw(0.99)), Some(2));
        assert_eq!(draws.get(), 1, "SS draws once when it may leave");
        // S-R1: alone in the room (r_hat = 1 < 1.5), it stays without drawing.
        assert_eq!(
            ss.robot_choice(&view(&[Some(2.0), None, Some(6.0)], 0), &mut draw(0.0)),
            None
        );
        assert_eq!(draws.get(), 1);
        // P: x_j = 2/3, x_k = 2/6; a draw of 0.0 is below theta_1 (> 1/3 for x_j < 1): room 1.
        let p = built(AllocationKind::P);
        assert_eq!(p.robot_choice(&v, &mut draw(0.0)), Some(1));
        assert_eq!(draws.get(), 2, "P draws once");
        // No estimate of its own room: P stays without drawing.
        assert_eq!(
            p.robot_choice(&view(&[None, Some(3.0), None], 0), &mut draw(0.0)),
            None
        );
        assert_eq!(draws.get(), 2);
        // D decides nothing per robot.
        assert_eq!(
            built(AllocationKind::D).robot_choice(&v, &mut draw(0.0)),
            None
        );
    }

    #[test]
    fn d_reads_the_counts_its_pending_rule_names() {
        let others = [1, 2];
        // s_k(r) = 10 - r for every room: room 0 with 4 robots (s = 6) sees room 2 with 0
        // robots in the flight-adjusted counts (s = 10) but 1 in the TAMs' (s = 9).
        let marginal = |_k: usize, r: u32| 10.0 - f64::from(r);
        let gain = |_k: usize, r: u32| 9.0 - f64::from(r);
        let v = TamView {
            room: 0,
            others: &others,
            counts: &[4, 3, 1],
            counts_in_flight: &[4, 3, 0],
            marginal: &marginal,
            gain: &gain,
        };
        let mut params = AllocationDecisionParams::default();
        // u = floor(1/2 * phi * (s_2 - s_0)) with phi = 1: 2 robots, or 1.
        for (pending, want) in [(DPending::Counted, 2), (DPending::Ignored, 1)] {
            params.d.pending = pending;
            let d = AllocationKind::D.build(&AllocationSetup {
                decision: &params,
                move_every: 1,
                move_count: 1,
                range_max: Some(1.0),
            });
            assert_eq!(
                d.tam_order(&v),
                Some(Order {
                    to: 2,
                    robots: want
                }),
                "{pending:?}"
            );
            assert_eq!(d.skips_robots_in_flight(), pending == DPending::Counted);
        }
    }
}

//! The reports a robot has applied and relayed already: each (origin, period) once, as one bit
//! per origin for each period it holds (a set of pairs without a tree's look-ups, for the
//! thousands of relayed reports each robot hears per period).

use crate::robot::RobotId;

/// A set of (origin, period) pairs, by period: the periods in the order first met, each with
/// one bit per origin.
#[derive(Clone, Debug, Default)]
pub(crate) struct SeenReports {
    periods: Vec<(u32, Vec<u64>)>,
}

impl SeenReports {
    /// Adds (origin, period); whether it was not there yet.
    pub(crate) fn insert(&mut self, origin: RobotId, period: u32) -> bool {
        let at = match self.periods.iter().position(|&(p, _)| p == period) {
            Some(at) => at,
            None => {
                self.periods.push((period, Vec::new()));
                self.periods.len() - 1
            }
        };
        let bits = &mut self.periods[at].1;
        let k = origin.index();
        if bits.len() <= k / 64 {
            bits.resize(k / 64 + 1, 0);
        }
        let bit = 1u64 << (k % 64);
        let new = bits[k / 64] & bit == 0;
        bits[k / 64] |= bit;
        new
    }

    /// Keeps only the pairs whose period `p` has `keep(p)`.
    pub(crate) fn retain_periods(&mut self, keep: impl Fn(u32) -> bool) {
        self.periods.retain(|&(p, _)| keep(p));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against a `BTreeSet` of pairs: the same answers to the same inserts and retains.
    #[test]
    fn it_answers_as_a_set_of_pairs() {
        let mut seen = SeenReports::default();
        let mut set = std::collections::BTreeSet::new();
        let mut x = 12345u64;
        for step in 0..20_000u32 {
            x = x.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            let origin = RobotId((x >> 33) as u32 % 150);
            let period = (step / 1000).saturating_sub((x >> 20) as u32 % 3);
            assert_eq!(
                seen.insert(origin, period),
                set.insert((origin, period)),
                "{step}"
            );
            if step % 1000 == 999 {
                let now = step / 1000;
                seen.retain_periods(|p| p + 1 >= now);
                set.retain(|&(_, p)| p + 1 >= now);
            }
        }
    }
}

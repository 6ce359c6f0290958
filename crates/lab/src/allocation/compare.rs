//! The thesis's task-allocation comparison (MODEL.md §3.5, §4): strategies x structures x
//! replicates on one allocation scenario with paired seeds (replicate k has the same seed in
//! every configuration), and per configuration delivered and travels (mean, sd), the final
//! distance to the optimum (the mean over the last three periods of the distance to the
//! nearest distribution within one SE of the best; median and mean over replicates), the
//! settling period of the marginal utilities, and messages; Welch t-tests of each
//! configuration against the best and of each structure pair within a strategy (not for D,
//! whose structures give the same trajectories). The plan and its episodes are
//! `compare_plan.rs`; this file measures an episode and reports the configurations.

use forage_core::allocation::PeriodRow;

use super::optimum::{Distribution, EnvelopeBest, Optimum, distance};
use crate::stats::{paired_t, welch_t};

/// One configuration's measures over its replicates.
#[derive(Clone, Debug)]
pub struct ConfigRow {
    /// Strategy name.
    pub strategy: String,
    /// Structure name.
    pub topology: String,
    /// Delivered objects per replicate.
    pub delivered: Vec<f64>,
    /// Travels per replicate.
    pub travels: Vec<f64>,
    /// Travels begun per replicate (arrived, turned back, given up or unfinished).
    pub set_offs: Vec<f64>,
    /// Door searches given up per replicate (Eq. 13).
    pub door_give_ups: Vec<f64>,
    /// Final distance to the optimum per replicate.
    pub distance: Vec<f64>,
    /// Settling period per replicate (`None`: the spread never settled).
    pub settling: Vec<Option<u64>>,
    /// Messages sent per replicate.
    pub messages: Vec<f64>,
}

/// The comparison.
#[derive(Clone, Debug)]
pub struct Comparison {
    /// The scenario's name.
    pub scenario: String,
    /// The team size and the rooms' rates.
    pub robots: u32,
    /// The rates, percent.
    pub rates: Vec<u32>,
    /// The optimum used.
    pub optimum: Optimum,
    /// The optimum of the curves' concave envelopes (where D's gain rule rests under
    /// `estimator = "curve"`).
    pub envelope: EnvelopeBest,
    /// Where its curves came from.
    pub curves_source: String,
    /// phi and phi_l as the strategies read them (`range-max` resolved off the reference
    /// curves; `None` where it cannot be).
    pub cooperation: (Option<f64>, Option<f64>),
    /// One row per configuration, in plan order (strategy-major).
    pub rows: Vec<ConfigRow>,
}

/// The mean over the last three periods of the distance from each period's distribution (the
/// robots on each floor) to the nearest of `near` (MODEL.md §3.5).
pub fn final_distance(periods: &[PeriodRow], near: &[Distribution]) -> f64 {
    let last: Vec<f64> = periods
        .iter()
        .rev()
        .take(3)
        .map(|p| distance(&p.robots, near))
        .collect();
    if last.is_empty() {
        return f64::NAN;
    }
    last.iter().sum::<f64>() / last.len() as f64
}

/// The settling period: the first period after which the spread (max - min) of the rooms'
/// marginal utilities stays within 1 object for every later period; `None` when it never does
/// or nothing was learned.
pub fn settling_period(periods: &[PeriodRow]) -> Option<u64> {
    let spread: Vec<f64> = periods
        .iter()
        .map(|p| {
            p.marginal.map_or(f64::INFINITY, |m| {
                let hi = m.iter().copied().fold(f64::MIN, f64::max);
                let lo = m.iter().copied().fold(f64::MAX, f64::min);
                hi - lo
            })
        })
        .collect();
    let mut first = None;
    for (k, s) in spread.iter().enumerate() {
        if *s <= 1.0 {
            first.get_or_insert(k);
        } else {
            first = None;
        }
    }
    first.map(|k| periods[k].period)
}

fn mean_sd(xs: &[f64]) -> (f64, f64) {
    crate::batch::mean_sd(xs)
}

/// The finite values of `xs` (a replicate's `-` is NaN), `None` when there are none: the
/// distance measures read the replicates that have a distance, and are NaN when none has.
fn known(xs: &[f64]) -> Option<Vec<f64>> {
    let v: Vec<f64> = xs.iter().copied().filter(|x| x.is_finite()).collect();
    (!v.is_empty()).then_some(v)
}

fn median(xs: &[f64]) -> f64 {
    let Some(mut v) = known(xs) else {
        return f64::NAN;
    };
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        v[m]
    } else {
        (v[m - 1] + v[m]) / 2.0
    }
}

/// The mean distance of the replicates that have one (an episode shorter than a period has
/// none, `-`), as [`median`] reads them; NaN when none has (not 0, the optimum's distance).
fn distance_mean(xs: &[f64]) -> f64 {
    known(xs).map_or(f64::NAN, |v| mean_sd(&v).0)
}

/// The share of replicates that end at distance 0 (all of the last three periods on a
/// distribution within one SE of the best), of those that have a distance; NaN when none has.
fn at_optimum_share(distance: &[f64]) -> f64 {
    known(distance).map_or(f64::NAN, |v| {
        v.iter().filter(|&&d| d == 0.0).count() as f64 / v.len() as f64
    })
}

/// The paired t-test's two cells (`t | p`) of `a` against `b` by replicate, `- | -` when it
/// has none.
fn paired_cells(a: &[f64], b: &[f64]) -> String {
    paired_t(a, b).map_or_else(
        || "- | -".to_string(),
        |t| format!("{:.2} | {:.3}", t.t, t.p),
    )
}

/// A share as a whole percentage (`40 %`), `-` for none (NaN).
fn percent_or_dash(share: f64) -> String {
    if share.is_nan() {
        "-".into()
    } else {
        format!("{:.0} %", 100.0 * share)
    }
}

fn dashed(d: &[u32]) -> String {
    d.iter().map(u32::to_string).collect::<Vec<_>>().join("-")
}

impl Comparison {
    /// The best configuration by mean delivered (ties: the first).
    pub fn best(&self) -> Option<&ConfigRow> {
        self.rows
            .iter()
            .fold(None, |best: Option<&ConfigRow>, r| match best {
                Some(b) if mean_sd(&b.delivered).0 >= mean_sd(&r.delivered).0 => Some(b),
                _ => Some(r),
            })
    }

    /// `allocation.csv`: one row per configuration.
    pub fn csv(&self) -> Result<Vec<u8>, csv::Error> {
        let header: Vec<String> = [
            "strategy",
            "topology",
            "reps",
            "delivered_mean",
            "delivered_sd",
            "travels_mean",
            "travels_sd",
            "set_offs_mean",
            "door_give_ups_mean",
            "distance_mean",
            "distance_median",
            "at_optimum_share",
            "settled_share",
            "settling_mean",
            "messages_mean",
        ]
        .map(String::from)
        .to_vec();
        let rows = self.rows.iter().map(|r| {
            let (dm, ds) = mean_sd(&r.delivered);
            let (tm, ts) = mean_sd(&r.travels);
            let settled: Vec<f64> = r.settling.iter().flatten().map(|&p| p as f64).collect();
            vec![
                r.strategy.clone(),
                r.topology.clone(),
                r.delivered.len().to_string(),
                dm.to_string(),
                ds.to_string(),
                tm.to_string(),
                ts.to_string(),
                mean_sd(&r.set_offs).0.to_string(),
                mean_sd(&r.door_give_ups).0.to_string(),
                distance_mean(&r.distance).to_string(),
                median(&r.distance).to_string(),
                at_optimum_share(&r.distance).to_string(),
                (settled.len() as f64 / r.settling.len().max(1) as f64).to_string(),
                if settled.is_empty() {
                    String::new()
                } else {
                    mean_sd(&settled).0.to_string()
                },
                mean_sd(&r.messages).0.to_string(),
            ]
        });
        crate::io::table::to_csv(std::iter::once(header).chain(rows))
    }

    /// `allocation.md`: the optimum used, the table, the t-tests.
    pub fn markdown(&self) -> String {
        let o = &self.optimum;
        let mut m = format!(
            "# Task allocation: {} ({} robots, rates {} %)\n\n\
             Optimum (from {}): **{}**, {:.2} objects per period (SE {:.2}); within one SE: {}.\n\
             Final distance: the mean over the last three periods of the distance to the nearest of these; \
             at optimum: the share of replicates at distance 0.\n\
             Optimum of the curves' concave envelopes (where D's gain rule rests with `estimator = \"curve\"` and the default `curve_shape = \"envelope\"`): \
             {}, {:.2} on the measured curves ({}).\n\
             Cooperation: phi {} (D's thesis rule), phi_l {} (SS, SS-TAM).\n\n\
             | strategy | structure | n | delivered (sd) | travels (sd) | set-offs | door give-ups | distance mean / median | at optimum | settled (mean period) | messages |\n\
             |---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
            self.scenario,
            self.robots,
            self.rates
                .iter()
                .map(u32::to_string)
                .collect::<Vec<_>>()
                .join("/"),
            self.curves_source,
            dashed(&o.best.distribution),
            o.best.total,
            o.se,
            o.near
                .iter()
                .map(|s| dashed(&s.distribution))
                .collect::<Vec<_>>()
                .join(", "),
            dashed(&self.envelope.best.distribution),
            self.envelope.best.total,
            if self.envelope.within_one_se {
                "within one SE of the best"
            } else {
                "not within one SE of the best"
            },
            cooperation_text(self.cooperation.0),
            cooperation_text(self.cooperation.1),
        );
        for r in &self.rows {
            let (dm, ds) = mean_sd(&r.delivered);
            let (tm, ts) = mean_sd(&r.travels);
            let settled: Vec<f64> = r.settling.iter().flatten().map(|&p| p as f64).collect();
            m.push_str(&format!(
                "| {} | {} | {} | {dm:.1} ({ds:.1}) | {tm:.1} ({ts:.1}) | {:.1} | {:.1} | {:.2} / {:.2} | {} | {}/{} ({}) | {:.0} |\n",
                r.strategy,
                r.topology,
                r.delivered.len(),
                mean_sd(&r.set_offs).0,
                mean_sd(&r.door_give_ups).0,
                distance_mean(&r.distance),
                median(&r.distance),
                percent_or_dash(at_optimum_share(&r.distance)),
                settled.len(),
                r.settling.len(),
                if settled.is_empty() {
                    "-".to_string()
                } else {
                    format!("{:.1}", mean_sd(&settled).0)
                },
                mean_sd(&r.messages).0,
            ));
        }
        if let Some(best) = self.best() {
            m.push_str(&format!(
                "\nt-tests of delivered against the best ({} / {}): Welch's, and paired by replicate (replicate k has one seed in every configuration):\n\n| configuration | t | df | p | paired t | paired p |\n|---|---:|---:|---:|---:|---:|\n",
                best.strategy, best.topology
            ));
            for r in &self.rows {
                if std::ptr::eq(r, best) {
                    continue;
                }
                if let Some(t) = welch_t(&r.delivered, &best.delivered) {
                    m.push_str(&format!(
                        "| {} / {} | {:.2} | {:.1} | {:.3} | {} |\n",
                        r.strategy,
                        r.topology,
                        t.t,
                        t.df,
                        t.p,
                        paired_cells(&r.delivered, &best.delivered)
                    ));
                }
            }
        }
        m.push_str("\nStructure pairs within a strategy (delivered, Welch's and paired; not for D, whose structures give the same trajectories):\n\n| strategy | pair | t | df | p | paired t | paired p |\n|---|---|---:|---:|---:|---:|---:|\n");
        for (i, a) in self.rows.iter().enumerate() {
            for b in self.rows.iter().skip(i + 1) {
                if a.strategy != b.strategy || a.strategy == "d" {
                    continue;
                }
                if let Some(t) = welch_t(&a.delivered, &b.delivered) {
                    m.push_str(&format!(
                        "| {} | {} vs {} | {:.2} | {:.1} | {:.3} | {} |\n",
                        a.strategy,
                        a.topology,
                        b.topology,
                        t.t,
                        t.df,
                        t.p,
                        paired_cells(&a.delivered, &b.delivered)
                    ));
                }
            }
        }
        m
    }
}

#[cfg(test)]
mod tests;

/// phi or phi_l for the report.
fn cooperation_text(x: Option<f64>) -> String {
    x.map_or_else(
        || "- (range-max without curves)".into(),
        |x| format!("{x:.3}"),
    )
}

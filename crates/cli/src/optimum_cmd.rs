//! `forage-cli optimum`: the optimal distribution of a team over regions of given production
//! rates (MODEL.md §3.5) from a curves CSV: the best distribution, every one within one
//! standard error of it, the marginal utilities there, and per rate the optimal team size at a
//! level, the inflection and the concavity exceptions (docs/guide/allocation.md).

use std::path::PathBuf;

use clap::Args;

use crate::curves_cmd::{exceptions_text, size_text};
use forage_lab::allocation::{
    CurveKey, check_level, envelope_best, envelope_regions_for, optimum, read_curves, regions_for,
};

/// Arguments of `optimum`.
#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct OptimumArgs {
    /// Team size to distribute.
    #[arg(long, default_value_t = 16)]
    robots: u32,
    /// Production rate of each region in percent (comma list, one region each).
    #[arg(long, default_value = "20,40,80", value_delimiter = ',')]
    rates: Vec<u32>,
    /// The curves CSV (columns kind,curve,robots,f_mean,f_se,s_mean,s_se,n,first_period).
    #[arg(long, value_name = "FILE")]
    curves: Option<PathBuf>,
    /// Level for the optimal team size of a rate: the largest r with s(r) >= level
    /// (objects per period).
    #[arg(long, default_value_t = 1.0)]
    level: f64,
    /// Without --curves: the scenario whose rooms run the curves.
    #[arg(long, default_value = "allocation-small")]
    scenario: String,
    /// Without --curves: replicates per rate and team size.
    #[arg(long, default_value_t = 30)]
    reps: u64,
    /// Without --curves: worker threads (0 = all cores).
    #[arg(long, default_value_t = 0)]
    jobs: usize,
}

/// A distribution as `3-5-8`.
fn dashed(d: &[u32]) -> String {
    d.iter().map(u32::to_string).collect::<Vec<_>>().join("-")
}

/// Runs `optimum`.
pub fn run(a: OptimumArgs) -> anyhow::Result<()> {
    check_level(a.level)?;
    if let Err(why) = forage_core::limits::check_robots(a.robots) {
        anyhow::bail!(
            "--robots {why} (allowed: 1 to {} robots)",
            forage_core::limits::MAX_ROBOTS
        );
    }
    // Without a curves file, run the curves of the rates for teams 1..robots first: of an
    // allocation scenario's rooms (a partition scenario's curves have no rates).
    if a.curves.is_none() {
        let sc = forage_core::Scenario::load(&a.scenario, &[])?;
        if sc.model != forage_core::scenario::ModelKind::ALLOCATION {
            anyhow::bail!(
                "--scenario {} is not a task-allocation scenario (allowed: allocation-small, \
                 allocation-large or a file of model = \"allocation\"; or --curves FILE)",
                a.scenario
            );
        }
    }
    let (curves, file) = match &a.curves {
        Some(file) => (read_curves(file)?, file.display().to_string()),
        None => {
            let plan = forage_lab::allocation::CurvesPlan {
                scenario: a.scenario.clone(),
                set: Vec::new(),
                rates: a.rates.clone(),
                max_robots: a.robots,
                reps: a.reps,
                seed: 1,
                strategy: None,
                challenge: None,
                steps: None,
                first_period: 2,
            };
            let (c, wall, n) = crate::curves_cmd::run_plan(&plan, a.jobs)?;
            (
                c,
                format!(
                    "curves run now: {n} episodes of {} in {wall:.1} s",
                    a.scenario
                ),
            )
        }
    };
    let keys: Vec<CurveKey> = a.rates.iter().map(|&r| CurveKey::Rate(r)).collect();
    let regions = regions_for(&curves, &keys, a.robots)?;
    let o = optimum(&regions, a.robots)?;
    let envelopes = envelope_regions_for(&curves, &keys, a.robots)?;
    let e = envelope_best(&regions, &envelopes, a.robots, &o)?;
    let names: Vec<String> = keys.iter().map(CurveKey::to_string).collect();
    let mut out = format!(
        "optimum: {} robots over {} ({}, f over periods {} to the last; {} distributions)\n",
        a.robots,
        names.join(", "),
        file,
        curves.first_period,
        o.count
    );
    out.push_str(&format!(
        "best: {}, total {:.3} objects per period (SE {:.3})\n",
        dashed(&o.best.distribution),
        o.best.total,
        o.se
    ));
    out.push_str(&format!(
        "within one SE (total >= {:.3}): {} distributions\n",
        o.best.total - o.se,
        o.near.len()
    ));
    for s in &o.near {
        out.push_str(&format!("  {}  {:.3}\n", dashed(&s.distribution), s.total));
    }
    out.push_str(&format!(
        "best of the concave envelopes (where D's gain rule rests with estimator = curve): {}, measured total {:.3} ({})\n",
        dashed(&e.best.distribution),
        e.best.total,
        if e.within_one_se {
            "within one SE of the best"
        } else {
            "not within one SE of the best"
        }
    ));
    match forage_lab::allocation::range_max(&curves, &keys, a.robots) {
        Ok(m) => out.push_str(&format!(
            "phi = 1/a (range-max: D's phi, SS's phi_l): {:.3} (SE {:.3}); a = {:.3} (SE {:.3}) objects per period per robot, the fastest decrease of s on the envelopes, at {} from {} to {} robots\n",
            m.phi,
            m.phi_se,
            m.a,
            m.a_se,
            m.key,
            m.r,
            m.r + 1
        )),
        Err(e) => out.push_str(&format!("phi = 1/a (range-max): none, {e}\n")),
    }
    out.push_str(
        "marginal utilities at the best: s = f(r) - f(r - 1) (SE); next robot = f(r + 1) - f(r)\n",
    );
    let num = |x: Option<f64>| x.map_or("-".to_string(), |x| format!("{x:.3}"));
    for (name, m) in names.iter().zip(&o.margins) {
        out.push_str(&format!(
            "  {name}: {} robots, s {} (SE {}), next robot {}\n",
            m.robots,
            num(m.marginal),
            num(m.marginal_se),
            num(m.gain)
        ));
    }
    out.push_str(&format!(
        "per rate at level {}: optimal team size, inflection, concavity exceptions (r where s(r+1) > s(r) + 2 SE)\n",
        a.level
    ));
    let mut seen: Vec<&CurveKey> = Vec::new();
    for k in &keys {
        if seen.contains(&k) {
            continue;
        }
        seen.push(k);
        let Some(c) = curves.get(k) else { continue };
        out.push_str(&format!(
            "  {k}: optimal size {}, inflection {}, concavity exceptions {}\n",
            size_text(c.optimal_size(a.level)),
            size_text(c.inflection()),
            exceptions_text(c, false)
        ));
    }
    crate::output::emit(&out)?;
    Ok(())
}

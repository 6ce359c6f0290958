//! `forage-cli calibrate`: the calibration table of CALIBRATION.md for a scenario.

use clap::Args;
use forage_core::Scenario;
use forage_lab::calibrate::optima::{OptimaReport, calibrate_allocation};
use forage_lab::calibrate::{CalOptions, CalRow, Target, calibrate};

/// Arguments of `calibrate`.
#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct CalibrateArgs {
    /// Scenarios to calibrate (built-in names or files).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "partition-sweep,partition-small,allocation-small,allocation-large"
    )]
    scenario: Vec<String>,
    /// Replicates per row (an allocation scenario: per rate and team size of its curves).
    #[arg(long, default_value_t = 20)]
    reps: usize,
    /// Worker threads (0 = all cores).
    #[arg(long, default_value_t = 0)]
    jobs: usize,
    /// Base seed.
    #[arg(long, default_value_t = forage_lab::sweep::DEFAULT_SEED)]
    seed: u64,
    /// Team sizes of the per-robot scaling table (partition-sweep only).
    #[arg(long, value_delimiter = ',', default_values_t = forage_lab::calibrate::SCALING_ROBOTS)]
    scaling: Vec<u32>,
    /// Skip the scaling table.
    #[arg(long)]
    no_scaling: bool,
    /// Override a scenario value (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

fn target_text(t: Target) -> String {
    match t {
        Target::PerRobot { value, tolerance } => {
            format!("{value} per robot ±{:.0}%", tolerance * 100.0)
        }
        Target::Total { value, tolerance } => {
            format!("{value} per episode ±{:.0}%", tolerance * 100.0)
        }
        Target::PerRobotRange { lo, hi } => format!("{lo}-{hi} per robot"),
        Target::Record => "(record)".into(),
        Target::Optimum {
            thesis,
            distance,
            max_near,
        } => match (distance, max_near) {
            (Some(d), Some(m)) => format!("{} within {d}, <= {m} within one SE", dash(&thesis)),
            _ => format!("{} (reported only)", dash(&thesis)),
        },
    }
}

fn row_text(r: &CalRow) -> String {
    let verdict = match r.pass {
        Some(true) => "ok",
        Some(false) => "OFF",
        None => "",
    };
    format!(
        "  {:<8} {:<5} {:<15} {:>3} | {:<24} | mean {:>7.1} sd {:>5.1} | per robot {:>6.2} | n={:<3} {}",
        r.strategy.name(),
        r.topology,
        r.challenge,
        r.robots,
        target_text(r.target),
        r.mean,
        r.sd,
        r.per_robot,
        r.reps,
        verdict
    )
}

/// Runs `calibrate`.
pub fn run(a: CalibrateArgs) -> anyhow::Result<()> {
    forage_lab::limits::check_jobs(a.jobs)?;
    forage_lab::limits::check_reps(a.reps as u64)?;
    if let Some(&n) = a
        .scaling
        .iter()
        .find(|&&n| forage_core::limits::check_robots(n).is_err())
    {
        return Err(forage_lab::LabError::invalid(
            "scaling",
            format!("holds {n}"),
            format!("team sizes 1 to {}", forage_core::limits::MAX_ROBOTS),
        )
        .into());
    }
    let mut out = String::new();
    let mut all_pass = true;
    for name in &a.scenario {
        let sc = Scenario::load(name, &a.set)?;
        if sc.model.reads("allocation") {
            let opts = CalOptions {
                reps: a.reps,
                jobs: a.jobs,
                seed: a.seed,
                scaling_sizes: Vec::new(),
            };
            let rep = calibrate_allocation(name, &a.set, &opts)?;
            all_pass &= optima_text(&sc, &rep, &mut out);
            continue;
        }
        let scaling = if sc.name == "partition-sweep" && !a.no_scaling {
            a.scaling.clone()
        } else {
            Vec::new()
        };
        let opts = CalOptions {
            reps: a.reps,
            jobs: a.jobs,
            seed: a.seed,
            scaling_sizes: scaling,
        };
        let rep = calibrate(&sc, &opts)?;
        out.push_str(&format!("== {} ({} steps)\n", rep.scenario, sc.steps));
        for (k, v) in &rep.notes {
            out.push_str(&format!("  {k} = {}: {v}\n", value_of(&sc, k)));
        }
        out.push_str("  strategy links challenge       n   | target                   | delivered per episode    | per robot\n");
        for r in &rep.rows {
            all_pass &= r.pass != Some(false);
            out.push_str(&row_text(r));
            out.push('\n');
        }
        for (label, v) in &rep.references {
            out.push_str(&format!("  reference {label}: {v:.1}\n"));
        }
        for (label, m) in &rep.eq20 {
            out.push_str(&format!(
                "  Eq. 20 M from {label} mean estimates: {m:.2} (thesis: about 5)\n"
            ));
        }
        if !rep.scaling.is_empty() {
            out.push_str("  scaling (per robot relative to the base team):\n");
            for r in &rep.scaling {
                let base = rep
                    .rows
                    .iter()
                    .find(|b| b.strategy == r.strategy && b.challenge == r.challenge);
                let ratio = base.map(|b| r.per_robot / b.per_robot).unwrap_or(f64::NAN);
                out.push_str(&format!("{}  ratio {:.2}\n", row_text(r), ratio));
            }
        }
        let speed: f64 = rep.rows.iter().map(|r| r.robot_steps_per_s).sum::<f64>()
            / rep.rows.len().max(1) as f64;
        out.push_str(&format!(
            "  mean speed {speed:.0} robot-steps/s per episode\n"
        ));
    }
    out.push_str(if all_pass {
        "calibration: all target rows within tolerance\n"
    } else {
        "calibration: some rows are OFF target\n"
    });
    crate::output::emit(&out)?;
    Ok(())
}

/// A distribution as the thesis writes it: 2-5-9.
fn dash(d: &[u32]) -> String {
    d.iter().map(u32::to_string).collect::<Vec<_>>().join("-")
}

/// Appends the allocation calibration of `sc` to `out`; whether every target row passed.
fn optima_text(sc: &Scenario, rep: &OptimaReport, out: &mut String) -> bool {
    out.push_str(&format!(
        "== {} (curves: each room alone, doors shut, no strategy; {} episodes of {} steps, {} replicates per rate and team size, f over periods {} to the last)\n",
        rep.scenario, rep.episodes, sc.steps, rep.reps, rep.curves.first_period
    ));
    for (k, v) in &rep.notes {
        out.push_str(&format!("  {k} = {}: {v}\n", value_of(sc, k)));
    }
    let fm = rep.forward_move;
    out.push_str(&format!(
        "  forward move between looks: speed {} x look_interval {} = {fm:.3} m (MODEL.md §3.1: 0.10-0.30) {}\n",
        sc.robot.speed,
        sc.robot.look_interval,
        if (0.1 - 1e-9..=0.3 + 1e-9).contains(&fm) { "ok" } else { "OUTSIDE" }
    ));
    out.push_str(&format!(
        "  rooms {} m, vision {} m\n",
        sc.allocation.room_side, sc.robot.vision_range
    ));
    out.push_str("  f(1), one robot alone, against the cap 25 Op_i (objects per period):\n");
    for r in &rep.rates {
        out.push_str(&format!(
            "    rate {:>3}%: f(1) {:.2} (SE {:.2}) of {:.0} ({:.0}%), curve to {} robots\n",
            r.rate,
            r.f1.0,
            r.f1.1,
            r.cap,
            100.0 * r.f1.0 / r.cap,
            r.robots
        ));
    }
    let mut all_pass = true;
    for row in &rep.rows {
        all_pass &= row.pass != Some(false);
        let verdict = match row.pass {
            Some(true) => "ok",
            Some(false) => "OFF",
            None => "(reported)",
        };
        let o = &row.optimum;
        out.push_str(&format!(
            "  {} robots at {} | target {} | best {} {:.2} per period (SE {:.2}), distance {:.2}, {} within one SE | {}\n",
            row.robots,
            dash(&row.rates),
            target_text(row.target),
            dash(&o.best.distribution),
            o.best.total,
            o.se,
            row.distance,
            o.near.len(),
            verdict
        ));
        let near: Vec<String> = o
            .near
            .iter()
            .take(12)
            .map(|s| format!("{} {:.2}", dash(&s.distribution), s.total))
            .collect();
        out.push_str(&format!(
            "    within one SE: {}{}\n",
            near.join(", "),
            if o.near.len() > 12 { ", ..." } else { "" }
        ));
        out.push_str(&format!(
            "    at the optimum {:.1} of the cap {:.0} per period ({:.0}%); the thesis's {} {:.2}",
            o.best.total,
            row.cap,
            100.0 * row.share_of_cap(),
            dash(&row.thesis),
            row.thesis_total
        ));
        if let Some((start, t)) = &row.start {
            out.push_str(&format!("; the start {} {t:.2}", dash(start)));
        }
        out.push('\n');
    }
    all_pass
}

fn value_of(sc: &Scenario, key: &str) -> String {
    match key {
        "robot.speed" => format!("{}", sc.robot.speed),
        "path.speed_factor" => format!("{}", sc.path.speed_factor),
        "delays.source" => format!("{}", sc.delays.source),
        "delays.nest" => format!("{}", sc.delays.nest),
        "allocation.room_side" => format!("{}", sc.allocation.room_side),
        "allocation.tam_margin" => format!("{}", sc.allocation.tam_margin),
        _ => String::from("?"),
    }
}

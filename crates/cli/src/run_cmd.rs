//! `forage-cli run`: one episode, a readable summary or one JSON object, an optional time series.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use forage_core::Episode;
use forage_lab::LabError;
use forage_lab::run_options::RunOptions;

use crate::output::{check_outputs, write_atomic};

/// Arguments of `run`.
#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct RunArgs {
    /// Built-in scenario name (partition-sweep, partition-small, partition-large) or a TOML file.
    #[arg(long, default_value = "partition-sweep")]
    scenario: String,
    /// Decision strategy (always, never, m-2011, m-2013, m-sgu, m-agu, greedy, oracle); default: the scenario's.
    #[arg(long)]
    strategy: Option<String>,
    /// Challenge (constant-short, constant-long, step-up, step-down, reoccurring, reoccurring-sls, or a schedule of the scenario); default: the scenario's.
    #[arg(long)]
    challenge: Option<String>,
    /// Communication structure (none, ring, regular:K, small-world[:P], full, gama); default: the scenario's.
    #[arg(long)]
    topology: Option<String>,
    /// Write a per-robot learning-event trace CSV here (step, robot, pnp, gamma, detection, aimed_degree, degree, task, t_m, emitter, began, completed).
    #[arg(long)]
    robot_trace: Option<PathBuf>,
    /// Robots to trace with --robot-trace (comma list; default all).
    #[arg(long, value_delimiter = ',')]
    trace_robots: Vec<u32>,
    /// Team size; default: the scenario's.
    #[arg(long)]
    robots: Option<u32>,
    /// Episode seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Episode length in steps; default: the scenario's.
    #[arg(long)]
    steps: Option<u64>,
    /// Print exactly one JSON object.
    #[arg(long)]
    json: bool,
    /// Write a time series CSV here.
    #[arg(long)]
    timeseries: Option<PathBuf>,
    /// Time-series row interval in steps (with --timeseries or --mcap) [default: 100].
    #[arg(long)]
    every: Option<u64>,
    /// Write an MCAP recording here: the arena, a frame every --record-every steps (poses,
    /// tasks, sub-states, loads, degrees, caches), the learning events (of --trace-robots)
    /// and the time series (every --every steps), with the scenario and the summary.
    #[arg(long)]
    mcap: Option<PathBuf>,
    /// Frame interval of --mcap in steps [default: 10].
    #[arg(long)]
    record_every: Option<u64>,
    /// Override a scenario value, e.g. --set robot.speed=0.02 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

/// Runs `run`.
pub fn run(a: RunArgs) -> anyhow::Result<()> {
    // A flag that shapes an output nobody asked for would be silently ignored: refused.
    let (series, trace, mcap) = (
        a.timeseries.is_some(),
        a.robot_trace.is_some(),
        a.mcap.is_some(),
    );
    for (flag, given, used, needs) in [
        (
            "--every",
            a.every.is_some(),
            series || mcap,
            "--timeseries or --mcap",
        ),
        ("--record-every", a.record_every.is_some(), mcap, "--mcap"),
        (
            "--trace-robots",
            !a.trace_robots.is_empty(),
            trace || mcap,
            "--robot-trace or --mcap",
        ),
    ] {
        if given && !used {
            anyhow::bail!("{flag}: has no effect without {needs}; give one, or leave {flag} out");
        }
    }
    let every = a.every.unwrap_or(100);
    let record_every = a.record_every.unwrap_or(10);
    let options = RunOptions {
        scenario: a.scenario.clone(),
        set: a.set.clone(),
        strategy: a.strategy.clone(),
        challenge: a.challenge.clone(),
        robots: a.robots,
        seed: a.seed,
        steps: a.steps,
        topology: a.topology.clone(),
        // Both are checked even when unused (a flag's value must be valid); what is recorded
        // is set below.
        timeseries_every: Some(every),
        robot_trace: (a.robot_trace.is_some() || a.mcap.is_some()).then(|| a.trace_robots.clone()),
        record_every: Some(record_every),
        scenario_hash: None,
    };
    // A refused option or scenario value is rendered in the CLI's words by `main`.
    let mut cfg = options.build()?;
    cfg.timeseries_every = (series || mcap).then_some(every);
    cfg.record_every = mcap.then_some(record_every);
    let outputs: Vec<(&str, &std::path::Path)> = [
        ("--timeseries", &a.timeseries),
        ("--robot-trace", &a.robot_trace),
        ("--mcap", &a.mcap),
    ]
    .into_iter()
    .filter_map(|(flag, p)| p.as_deref().map(|p| (flag, p)))
    .collect();
    check_outputs(&outputs)?;
    let result = match &a.mcap {
        // The recording streams to its file as the episode runs.
        Some(p) => forage_lab::io::recording::record(cfg, p).map_err(|e| match e {
            // The file's errors name the flag; the episode's own errors speak for themselves.
            LabError::Io { .. } | LabError::Recording(_) => anyhow::Error::new(e).context("--mcap"),
            other => other.into(),
        })?,
        None => Episode::new(cfg)?.run(),
    };
    if let Some(p) = &a.timeseries {
        let csv = forage_lab::io::run_csv::timeseries_csv(&result.timeseries)?;
        write_atomic(p, &csv).with_context(|| "--timeseries")?;
    }
    if let Some(p) = &a.robot_trace {
        let csv = forage_lab::io::run_csv::robot_trace_csv(&result.robot_trace)?;
        write_atomic(p, &csv).with_context(|| "--robot-trace")?;
    }
    let s = &result.summary;
    let text = if let Some(al) = result.allocation() {
        if a.json {
            let mut v = serde_json::to_value(s)?;
            v["allocation"] = serde_json::to_value(al)?;
            serde_json::to_string(&v)?
        } else {
            allocation_text(s, al)
        }
    } else if a.json {
        serde_json::to_string(s)?
    } else {
        format!(
            "{scenario} | {strategy} | {topology} | {challenge} | {robots} robots | {steps} steps | seed {seed}\n\
             delivered           {delivered} ({per:.2} per robot)\n\
             give-ups            {gu} of {ca} cache activities ({share:.1}%), median at {med:.0} steps\n\
             abandons            {ab}\n\
             path trips          {pt}\n\
             cache transfers     {ct}\n\
             partitioning        {ps:.1}% of robot-steps{readapt}\n\
             contacts            {co}\n\
             blocked sightings   {bs}\n\
             messages            {sent} sent, {recv} received, mean degree {deg:.2}, {le} learning events, {det} detections\n\
             estimate spread     {spread:.1} (sd of t_DC across robots)\n\
             robot-steps         searching {se}, queueing {qu} (at TAMs {qt}, at landmarks {ql}), in TAMs {it}, on the path {op}\n\
             speed               {rs:.0} robot-steps/s ({wall:.2} s, {sub} physics substeps per step)",
            scenario = s.scenario,
            strategy = s.strategy,
            topology = s.topology,
            sent = s.messages_sent,
            recv = s.messages_received,
            deg = s.mean_degree,
            le = s.learning_events,
            det = s.detections,
            spread = s.estimate_spread,
            challenge = s.challenge,
            robots = s.robots,
            steps = s.steps,
            seed = s.seed,
            delivered = s.delivered,
            per = s.delivered_per_robot,
            gu = s.give_ups,
            ca = s.cache_activities,
            share = 100.0 * s.give_up_share,
            med = s.median_give_up_steps,
            ab = s.abandons,
            pt = s.path_trips,
            ct = s.cache_transfers,
            ps = 100.0 * s.partitioning_share,
            readapt = readaptation_text(&s.readaptation_steps),
            co = s.contacts,
            bs = s.blocked_sightings,
            se = s.steps_searching,
            qu = s.steps_queueing,
            qt = s.steps_queueing_tam,
            ql = s.steps_queueing_landmark,
            it = s.steps_in_tam,
            op = s.steps_on_path,
            rs = s.robot_steps_per_s,
            wall = s.wall_s,
            sub = s.substeps,
        )
    };
    crate::output::emit(&format!("{text}\n"))?;
    Ok(())
}

/// The door searches of an allocation episode: how many reached their switch and in how many
/// steps (median, mean, p90), how many were given up, the wrong-clue turns.
fn door_search_text(al: &forage_core::allocation::AllocationSummary) -> String {
    let reached = match forage_lab::stats::median_mean_p90(&al.door_searches) {
        Some((median, mean, p90)) => format!(
            "{} reached their switch in median {median}, mean {mean:.0}, p90 {p90} steps",
            al.door_searches.len()
        ),
        None => "none reached a switch".into(),
    };
    format!(
        "{reached}; {} given up; {} wrong-clue turns",
        al.door_give_ups, al.wrong_clue_turns
    )
}

/// phi and phi_l as the strategies read them.
fn cooperation_text(al: &forage_core::allocation::AllocationSummary) -> String {
    let num = |x: Option<f64>| x.map_or("- (range-max, no curves)".into(), |x| format!("{x:.3}"));
    format!("phi {}, phi_l {}", num(al.phi), num(al.phi_l))
}

/// The terminal summary of a task-allocation episode: totals, then one line per period.
fn allocation_text(
    s: &forage_core::Summary,
    al: &forage_core::allocation::AllocationSummary,
) -> String {
    let rooms = |v: &[String]| v.join("/");
    let nums = |v: &[u64]| v.iter().map(u64::to_string).collect::<Vec<_>>().join("/");
    let mut t = format!(
        "{} | {} | {} | {} robots | {} steps | seed {}\n\
         rooms               {} at {} % \n\
         delivered           {} ({:.2} per robot; per room {})\n\
         produced            {}\n\
         travels             {} of {} set-offs ({} turned back)\n\
         door searches       {}\n\
         cooperation         {}\n\
         robots at the end   {}\n\
         messages            {} sent, {} received, mean degree {:.2}\n\
         speed               {:.0} robot-steps/s ({:.2} s)\n\
         period  end    delivered     robots (floor)  robots (TAMs)  in hallways",
        s.scenario,
        s.strategy,
        s.topology,
        s.robots,
        s.steps,
        s.seed,
        rooms(&al.rooms),
        al.rates
            .iter()
            .map(u32::to_string)
            .collect::<Vec<_>>()
            .join("/"),
        s.delivered,
        s.delivered_per_robot,
        nums(&al.delivered_per_room),
        al.produced,
        al.travels,
        al.set_offs,
        al.failed_travels,
        door_search_text(al),
        cooperation_text(al),
        al.final_robots
            .iter()
            .map(u32::to_string)
            .collect::<Vec<_>>()
            .join("/"),
        s.messages_sent,
        s.messages_received,
        s.mean_degree,
        s.robot_steps_per_s,
        s.wall_s,
    );
    for p in &al.periods {
        t.push_str(&format!(
            "\n{:>6}  {:>5}  {:<12}  {:<14}  {:<13}  {}",
            p.period,
            p.end_step,
            nums(&p.delivered),
            p.robots
                .iter()
                .map(u32::to_string)
                .collect::<Vec<_>>()
                .join("/"),
            p.tam_robots
                .iter()
                .map(i64::to_string)
                .collect::<Vec<_>>()
                .join("/"),
            p.in_hallways
        ));
    }
    t
}

/// ", half way to the new level N steps after each change" (nothing for a constant challenge).
fn readaptation_text(steps: &[Option<u64>]) -> String {
    if steps.is_empty() {
        return String::new();
    }
    format!(
        "; half way to the new level {} steps after each change",
        forage_lab::partition::rows::readaptation_field(steps).replace(';', " / ")
    )
}

//! `forage-cli detect`: Gama's detection quality (MODEL.md §2.8) over replicates: after each
//! step change of the cache delay the share of robots detecting it within K learning events,
//! and the false detections per robot per 5,000 steps under constant delays.

use clap::Args;
use forage_core::batch::run_all;
use forage_core::calibrate::paired_seed;
use forage_core::detection::{DegreeByPiece, DetectionQuality, WindowStart};
use forage_core::{EpisodeConfig, Scenario, Schedule, StrategyKind, TopologySpec};

/// Arguments of `detect`.
#[derive(Args, Debug)]
pub struct DetectArgs {
    /// Scenario.
    #[arg(long, default_value = "partition-sweep")]
    scenario: String,
    /// Strategy of the team.
    #[arg(long, default_value = "m-agu")]
    strategy: String,
    /// Team size.
    #[arg(long, default_value_t = 10)]
    robots: u32,
    /// Replicates per challenge.
    #[arg(long, default_value_t = 20)]
    reps: usize,
    /// Learning events after a change within which a detection counts.
    #[arg(long, default_value_t = 5)]
    window: usize,
    /// Worker threads (0 = all cores).
    #[arg(long, default_value_t = 0)]
    jobs: usize,
    /// Base seed.
    #[arg(long, default_value_t = 2026)]
    seed: u64,
    /// Override a scenario value, e.g. --set gama.beta=0.3 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

/// Runs `detect`.
pub fn run(a: DetectArgs) -> anyhow::Result<()> {
    let sc = Scenario::load(&a.scenario, &a.set)?;
    let strategy: StrategyKind = a
        .strategy
        .parse()
        .map_err(|e| anyhow::anyhow!("--strategy: {e}"))?;
    let mut out = format!(
        "detection quality: {} | {} | gama lambda {} beta {} change {:?} | {} robots | {} reps | window {} events\n",
        sc.name,
        a.strategy,
        sc.gama.lambda,
        sc.gama.beta,
        sc.gama.change,
        a.robots,
        a.reps,
        a.window
    );
    for challenge in [
        "step-up",
        "step-down",
        "reoccurring",
        "constant-short",
        "constant-long",
    ] {
        let configs: Vec<EpisodeConfig> = (0..a.reps)
            .map(|rep| {
                let seed = paired_seed(a.seed, &sc.name, challenge, a.robots, rep as u64);
                let mut c = EpisodeConfig::new(sc.clone(), strategy, challenge, seed);
                c.robots = a.robots;
                c.topology = TopologySpec::Gama;
                c.robot_trace = Some(Vec::new());
                c
            })
            .collect();
        let results = run_all(configs, a.jobs)?;
        let schedule = Schedule::from_name(challenge, &sc, sc.steps)?;
        for (label, start) in [
            ("from change", WindowStart::Change),
            ("from evidence", WindowStart::Evidence),
        ] {
            let mut q = DetectionQuality::default();
            for r in &results {
                q.add(
                    &r.robot_trace,
                    a.robots,
                    r.summary.steps,
                    &schedule,
                    a.window,
                    start,
                );
            }
            out.push_str(&quality_line(challenge, label, &q));
        }
        let mut degrees = DegreeByPiece::default();
        for r in &results {
            degrees.add(&r.robot_trace, &schedule);
        }
        let pieces: Vec<String> = degrees
            .means()
            .iter()
            .map(|(aimed, held)| format!("{aimed:.2}/{held:.2}"))
            .collect();
        out.push_str(&format!(
            "  {challenge:<15} degree aimed/held per piece of the schedule: {}\n",
            pieces.join(" | ")
        ));
    }
    #[expect(clippy::print_stdout, reason = "the command's output")]
    {
        print!("{out}");
    }
    Ok(())
}

/// One line of the report: one challenge, one window start.
fn quality_line(challenge: &str, label: &str, q: &DetectionQuality) -> String {
    let changes = q.up_cases + q.down_cases;
    let mut line = format!("  {challenge:<15} {label:<13}");
    if changes > 0 {
        line.push_str(&format!(
            " | rises {:>5.1}% ({}/{}) | falls {:>5.1}% ({}/{}) | to detection {:.2} events, {:.0} steps | evidence after {:.2} events, within the window {:.1}%",
            100.0 * q.up_share(),
            q.up_detected,
            q.up_cases,
            100.0 * q.down_share(),
            q.down_detected,
            q.down_cases,
            q.mean_events_to_detection(),
            q.mean_steps_to_detection(),
            q.mean_events_to_evidence(),
            100.0 * q.evidence_in_first_window_share(),
        ));
    }
    line.push_str(&format!(
        " | false per robot per 5,000 steps {:.2}\n",
        q.false_per_robot_per_5000()
    ));
    line
}

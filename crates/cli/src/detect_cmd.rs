//! `forage-cli detect`: Gama's detection quality (MODEL.md §2.8) over replicates: after each
//! step change of the cache delay the share of robots detecting it within K learning events
//! (counted from the change and from the first evidence of it), and the false detections per
//! robot per 5,000 steps under constant delays. With several `--lambda` / `--beta` values it
//! prints one trade-off row per pair instead (docs/notes/detection.md).

use clap::Args;
use forage_core::rng::paired_seed;
use forage_core::{EpisodeConfig, Scenario, Schedule, StrategyKind, TopologySpec};
use forage_lab::batch::run_all;
use forage_lab::detection::{DegreeByPiece, DetectionQuality, SETTLE_STEPS, Tracking, WindowStart};

/// Arguments of `detect`.
#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct DetectArgs {
    /// Scenario.
    #[arg(long, default_value = "partition-sweep")]
    scenario: String,
    /// Strategies of the team (comma list: one report each).
    #[arg(long, default_value = "m-agu", value_delimiter = ',')]
    strategy: Vec<String>,
    /// Team sizes (comma list: one report each).
    #[arg(long, default_value = "10", value_delimiter = ',')]
    robots: Vec<u32>,
    /// Replicates per challenge.
    #[arg(long, default_value_t = 20)]
    reps: usize,
    /// Learning events after a change within which a detection counts.
    #[arg(long, default_value_t = 5)]
    window: usize,
    /// Decays to try (comma list; default: the scenario's gama.lambda).
    #[arg(long, value_delimiter = ',')]
    lambda: Vec<f64>,
    /// Thresholds to try (comma list; default: the scenario's gama.beta).
    #[arg(long, value_delimiter = ',')]
    beta: Vec<f64>,
    /// Worker threads (0 = all cores).
    #[arg(long, default_value_t = 0)]
    jobs: usize,
    /// Base seed.
    #[arg(long, default_value_t = forage_lab::sweep::DEFAULT_SEED)]
    seed: u64,
    /// Override a scenario value, e.g. --set gama.beta=0.3 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

const STEPS: [&str; 3] = ["step-up", "step-down", "reoccurring"];
const CONSTANT: [&str; 2] = ["constant-short", "constant-long"];

/// What one challenge gave: quality from the change, from the evidence, degrees per piece,
/// tracking of the condition, and the mean delivered objects.
struct ChallengeReport {
    from_change: DetectionQuality,
    from_evidence: DetectionQuality,
    degrees: DegreeByPiece,
    tracking: Tracking,
    delivered: f64,
}

fn measure(
    sc: &Scenario,
    strategy: StrategyKind,
    robots: u32,
    a: &DetectArgs,
    challenge: &str,
) -> anyhow::Result<ChallengeReport> {
    let configs: Vec<EpisodeConfig> = (0..a.reps)
        .map(|rep| {
            let seed = paired_seed(a.seed, &sc.name, challenge, robots, rep as u64);
            let mut c = EpisodeConfig::new(sc.clone(), strategy, challenge, seed);
            c.robots = robots;
            c.topology = TopologySpec::Gama;
            c.robot_trace = Some(Vec::new());
            c.degree_series = true;
            c
        })
        .collect();
    let results = run_all(configs, a.jobs)?;
    let mut schedule = Schedule::from_name(challenge, sc, sc.steps)?;
    // A change at or after the episode's end never happens: it is no case to detect or track
    // (the first piece starts at 0, and an episode has at least one step).
    schedule.pieces.retain(|&(start, _)| start < sc.steps);
    let mut report = ChallengeReport {
        from_change: DetectionQuality::default(),
        from_evidence: DetectionQuality::default(),
        degrees: DegreeByPiece::default(),
        tracking: Tracking::default(),
        delivered: 0.0,
    };
    for r in &results {
        let steps = r.summary.steps;
        report
            .tracking
            .add(&r.degree_series, &r.robot_trace, robots, &schedule);
        report.delivered += r.summary.delivered as f64 / results.len().max(1) as f64;
        report.from_change.add(
            &r.robot_trace,
            robots,
            steps,
            &schedule,
            a.window,
            WindowStart::Change,
        );
        report.from_evidence.add(
            &r.robot_trace,
            robots,
            steps,
            &schedule,
            a.window,
            WindowStart::Evidence,
        );
        report.degrees.add(&r.robot_trace, &schedule);
    }
    Ok(report)
}

/// The most learning events a detection window may span (a robot learns a few hundred times
/// an episode).
const MAX_WINDOW: usize = 10_000;

/// Runs `detect`.
pub fn run(a: DetectArgs) -> anyhow::Result<()> {
    forage_lab::limits::check_jobs(a.jobs)?;
    forage_lab::limits::check_reps(a.reps as u64)?;
    let base = Scenario::load(&a.scenario, &a.set)?;
    let strategies = a
        .strategy
        .iter()
        .map(|s| {
            s.parse::<StrategyKind>()
                .map_err(|e| anyhow::anyhow!("--strategy: {e}"))
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    if !(1..=MAX_WINDOW).contains(&a.window) {
        anyhow::bail!(
            "--window: {} learning events (allowed: 1 to {MAX_WINDOW})",
            a.window
        );
    }
    if let Some(bad) = a.robots.iter().find(|&&n| n < 2) {
        anyhow::bail!("--robots: {bad} is too small (allowed: team sizes >= 2)");
    }
    let lambdas = if a.lambda.is_empty() {
        vec![base.gama.lambda]
    } else {
        a.lambda.clone()
    };
    let betas = if a.beta.is_empty() {
        vec![base.gama.beta]
    } else {
        a.beta.clone()
    };
    let mut pairs = Vec::new();
    for &lambda in &lambdas {
        for &beta in &betas {
            let mut sc = base.clone();
            sc.gama.lambda = lambda;
            sc.gama.beta = beta;
            sc.gama
                .validate()
                .map_err(|e| anyhow::anyhow!("--lambda {lambda} / --beta {beta}: {e}"))?;
            pairs.push(sc);
        }
    }
    let mut out = String::new();
    for &strategy in &strategies {
        for &robots in &a.robots {
            report(&mut out, &base, &pairs, strategy, robots, &a)?;
        }
    }
    crate::output::emit(&out)?;
    Ok(())
}

/// The report of one strategy and team size.
fn report(
    out: &mut String,
    base: &Scenario,
    pairs: &[Scenario],
    strategy: StrategyKind,
    robots: u32,
    a: &DetectArgs,
) -> anyhow::Result<()> {
    let g = &base.gama;
    out.push_str(&format!(
        "detection quality: {} | {} | gama rule {:?}, pnp from {:?}, feed {:?}, margin {}, min dwell {}, change {:?} | {} robots | {} reps | window {} events\n",
        base.name, strategy, g.rule, g.pnp_from, g.feed, g.margin, g.min_dwell, g.change, robots, a.reps, a.window
    ));
    if pairs.len() > 1 {
        out.push_str(
            "lambda beta | step-up rises, change/evidence | step-down falls, change/evidence | reoccurring rises, falls (evidence) | false per robot per 5,000 steps: constant-short, constant-long\n",
        );
    }
    for sc in pairs {
        if pairs.len() == 1 {
            out.push_str(&format!(
                "gama lambda {} beta {}\n",
                sc.gama.lambda, sc.gama.beta
            ));
            for challenge in STEPS.iter().chain(&CONSTANT) {
                let r = measure(sc, strategy, robots, a, challenge)?;
                out.push_str(&quality_line(challenge, "from change", &r.from_change));
                out.push_str(&quality_line(challenge, "from evidence", &r.from_evidence));
                out.push_str(&degree_line(challenge, &r.degrees));
                out.push_str(&tracking_line(challenge, &r.tracking, r.delivered));
            }
        } else {
            let mut r = Vec::new();
            for challenge in STEPS.iter().chain(&CONSTANT) {
                r.push(measure(sc, strategy, robots, a, challenge)?);
            }
            let pct = |x: f64| format!("{:.1}", 100.0 * x);
            out.push_str(&format!(
                "{} {} | {} / {} | {} / {} | {}, {} | {:.2}, {:.2}\n",
                sc.gama.lambda,
                sc.gama.beta,
                pct(r[0].from_change.up_share()),
                pct(r[0].from_evidence.up_share()),
                pct(r[1].from_change.down_share()),
                pct(r[1].from_evidence.down_share()),
                pct(r[2].from_evidence.up_share()),
                pct(r[2].from_evidence.down_share()),
                r[3].from_change.false_per_robot_per_5000(),
                r[4].from_change.false_per_robot_per_5000(),
            ));
        }
    }
    Ok(())
}

/// Steps after a change within which half the team should aim right (the tracking target).
const HALF_RIGHT_WITHIN: u64 = 2500;

/// Whether the structure follows the condition: per piece the aimed/realised degree as
/// shares of n - 1 (from SETTLE_STEPS into the piece), per change the median steps until half
/// the team aims right and the share of episodes that got there within HALF_RIGHT_WITHIN, the
/// aim flips, and the mean delivered.
fn tracking_line(challenge: &str, t: &Tracking, delivered: f64) -> String {
    let pieces: Vec<String> = t
        .piece_means()
        .iter()
        .map(|(aimed, held)| format!("{aimed:.2}/{held:.2}"))
        .collect();
    let changes: Vec<String> = t
        .changes
        .iter()
        .map(|c| {
            let median = c
                .median_half_right()
                .map_or("never".to_string(), |m| format!("{m} steps"));
            format!(
                "{} median {median}, {:.0}% within {HALF_RIGHT_WITHIN}",
                match c.direction {
                    Some(forage_core::Detection::Up) => "rise",
                    _ => "fall",
                },
                100.0 * c.share_within(HALF_RIGHT_WITHIN)
            )
        })
        .collect();
    let changes = if changes.is_empty() {
        String::new()
    } else {
        format!(" | half the team right: {}", changes.join("; "))
    };
    format!(
        "  {challenge:<15} tracking from {SETTLE_STEPS} steps into each piece, aimed/realised share of n-1: {}{changes} | flips per robot per 5,000 steps {:.2} | delivered {delivered:.1}\n",
        pieces.join(" | "),
        t.flips_per_robot_per_5000()
    )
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

/// The mean degree aimed for and held in each piece of a challenge's schedule.
fn degree_line(challenge: &str, d: &DegreeByPiece) -> String {
    let pieces: Vec<String> = d
        .means()
        .iter()
        .map(|(aimed, held)| format!("{aimed:.2}/{held:.2}"))
        .collect();
    format!(
        "  {challenge:<15} degree aimed/held per piece of the schedule: {}\n",
        pieces.join(" | ")
    )
}

//! How an episode's engine is built, step by step (`Engine::new` reads as the list): the
//! checks of the configuration, the model, the physics world, the strategy's G? reading, the
//! team placed at random, the communication structure and the medium, the built-in
//! recorders. Each step is one function; none changes what another draws (the team's
//! placement is the only user of the set-up stream).

use forage_comms::{CommsError, Medium, Topology, TopologySpec};
use forage_decision::{CacheSide, Estimates, GiveUpCtx, GiveUpDraw, Strategy, Task};
use forage_physics::{PhysicsParams, RobotId, Vec2, World};
use rand::Rng;

use super::EpisodeConfig;
use crate::arena::{Arena, Region};
use crate::error::CoreError;
use crate::limits;
use crate::model::{Model, Setup};
use crate::recorders::{
    DegreeSeries, FrameRecorder, Recorders, RobotTrace, TimeSeries, TraceDigest, traced_mask,
};
use crate::rng::{SimRng, stream, stream_rng};
use crate::robot::{Mode, Robot, levy_run_steps};
use crate::scenario::Scenario;

/// The scenario's file, or its name for a built-in one (what errors name).
pub(super) fn source_of(sc: &Scenario) -> &str {
    if sc.source.is_empty() {
        sc.name.as_str()
    } else {
        sc.source.as_str()
    }
}

/// A refused value: as the run's option that set it (`from_option`), or as the scenario's key.
fn refusal(
    src: &str,
    from_option: bool,
    key: &str,
    message: String,
    allowed: Vec<String>,
) -> CoreError {
    if from_option {
        CoreError::option(key, message, allowed)
    } else {
        CoreError::scenario(src, key, message, allowed)
    }
}

/// Checks the team size, the episode length and the sampling intervals; returns the length.
pub(super) fn checked_steps(cfg: &EpisodeConfig, src: &str) -> Result<u64, CoreError> {
    let n = cfg.robots;
    limits::check_robots(n).map_err(|m| {
        refusal(
            src,
            n != cfg.scenario.robots,
            "robots",
            m,
            limits::allowed_robots(),
        )
    })?;
    let steps = cfg.steps.unwrap_or(cfg.scenario.steps);
    limits::check_steps(steps).map_err(|m| {
        refusal(
            src,
            cfg.steps.is_some(),
            "steps",
            m,
            limits::allowed_steps(),
        )
    })?;
    for (key, every) in [
        ("timeseries_every", cfg.timeseries_every),
        ("record_every", cfg.record_every),
        ("trace_every", cfg.trace_every),
    ] {
        if let Some(every) = every {
            limits::check_every(every, steps)
                .map_err(|m| CoreError::option(key, m, limits::allowed_every(steps)))?;
        }
    }
    if let Some(every) = cfg.record_every {
        limits::check_frames(every, steps, n)
            .map_err(|m| CoreError::option("record_every", m, limits::allowed_frames(steps, n)))?;
    }
    Ok(steps)
}

/// The model, made before its arena and its team.
pub(super) fn model<M: Model>(cfg: &EpisodeConfig, src: &str, steps: u64) -> Result<M, CoreError> {
    // The strategy must be of the family the model runs (every model's check).
    crate::scenario::validate::check_model(&cfg.scenario, &cfg.strategy)?;
    M::new(&Setup {
        scenario: &cfg.scenario,
        src,
        strategy: &cfg.strategy,
        robots: cfg.robots,
        steps,
        seed: cfg.seed,
    })
}

/// The physics world of the arena's walls and doors, with the scenario's physics modes.
pub(super) fn world(sc: &Scenario, arena: &Arena) -> World {
    let speed = sc.robot.speed as f32;
    let substep_travel = sc.physics.max_substep_travel as f32;
    let params = PhysicsParams {
        robot_radius: sc.robot.radius as f32,
        max_substep_travel: substep_travel,
        mode: sc.physics.mode,
        substeps: PhysicsParams::substeps_for(speed, substep_travel),
        contacts: sc.physics.contacts,
        queries: sc.physics.queries,
        robots_block_sight: sc.sensing.robots_block,
    };
    let mut world = World::new(&arena.walls, params, speed);
    if !arena.doors.is_empty() {
        let doors: Vec<_> = arena.doors.iter().map(|d| d.rect).collect();
        world.add_doors(&doors);
    }
    world
}

/// Whether G? is drawn per look: the per-look reading for a strategy whose G? is Eq. 18-19
/// (its `give_up_probability` is `Some` for every context or for none), decided once.
pub(super) fn per_look_give_up(sc: &Scenario, strategy: &dyn Strategy) -> bool {
    let probe = GiveUpCtx {
        est: &Estimates { t: [1.0; 6] },
        side: CacheSide::Dropping,
        t_m: 0.0,
    };
    sc.decision.give_up.draw == GiveUpDraw::PerLook
        && strategy.give_up_probability(&probe).is_some()
}

/// The team at random places of its start regions (each robot clear of those already placed
/// in its region), added to the world in id order, with their first activities.
pub(super) fn place_team<M: Model>(
    cfg: &EpisodeConfig,
    src: &str,
    model: &M,
    arena: &Arena,
    world: &mut World,
    strategy: &dyn Strategy,
) -> Result<Vec<Robot>, CoreError> {
    let (sc, n) = (&cfg.scenario, cfg.robots);
    let mut setup = stream_rng(cfg.seed, stream::SETUP);
    // Robots already placed, by region (a new one is checked against its region's only).
    let mut placed: Vec<Vec<Vec2>> = vec![Vec::new(); arena.bounds.len()];
    let mut robots = Vec::with_capacity(n as usize);
    for (i, want) in RobotId::all(n).enumerate() {
        let region = model.start_region(sc, n, want);
        let mine = &mut placed[region.index()];
        let bounds = arena.bounds[region.index()];
        let Some(pos) = free_place(&mut setup, bounds, sc.robot.radius as f32, mine) else {
            // The scenario's arena is what cannot hold the team.
            return Err(CoreError::scenario(
                src,
                "robots",
                format!("= {n}: only {i} robots fit in the arena without overlapping"),
                vec![format!("at most {i} robots in this arena")],
            ));
        };
        mine.push(pos);
        let id = world.add_robot(pos);
        debug_assert_eq!(id, want);
        let task = model.first_task(region, strategy);
        robots.push(new_robot(cfg, id, region, task, &mut setup));
    }
    Ok(robots)
}

/// A random point of region `bounds` (x0, x1, y0, y1) whose disc of radius `r` keeps clear of
/// the discs at `placed`, within 5,000 tries.
fn free_place(
    setup: &mut SimRng,
    (x0, x1, y0, y1): (f32, f32, f32, f32),
    r: f32,
    placed: &[Vec2],
) -> Option<Vec2> {
    let margin = r + 0.03;
    for _ in 0..5000 {
        let p = Vec2::new(
            x0 + margin + setup.random::<f32>() * (x1 - x0 - 2.0 * margin),
            y0 + margin + setup.random::<f32>() * (y1 - y0 - 2.0 * margin),
        );
        if placed.iter().all(|q| (*q - p).length() >= 2.0 * r + 0.01) {
            return Some(p);
        }
    }
    None
}

/// Robot `id` at step 0: its heading and initial estimates from the set-up stream, its first
/// Lévy run and give-up threshold from its own stream.
fn new_robot(
    cfg: &EpisodeConfig,
    id: RobotId,
    region: Region,
    task: Task,
    setup: &mut SimRng,
) -> Robot {
    let sc = &cfg.scenario;
    let heading = setup.random::<f32>() * std::f32::consts::TAU;
    let draws: [f64; 6] = std::array::from_fn(|_| setup.random::<f64>());
    let est = Estimates::from_unit_draws(draws, &sc.decision.initial);
    let mut rng: SimRng = stream_rng(cfg.seed, stream::ROBOT + u64::from(id));
    let run_left = levy_run_steps(
        &mut rng,
        sc.robot.levy_exponent,
        sc.robot.levy_min_run,
        sc.robot.levy_max_run,
        sc.robot.speed,
    );
    let give_up_u = rng.random::<f64>();
    Robot {
        id,
        region,
        carrying: false,
        task,
        task_start: 0,
        path_done: false,
        est,
        measured: est,
        give_up_u,
        mode: Mode::Explore,
        heading,
        run_left,
        search_start: 0,
        wrong_clue_until: 0,
        pause_left: 0,
        learned: 0,
        rng,
        give_up_rng: stream_rng(cfg.seed, stream::GIVE_UP + u64::from(id)),
        forward_memo: (0, Vec2::ZERO),
    }
}

/// A communication error: a bad parameter names its own key (`comms.loss`, `gama.beta`); the
/// rest is about the topology itself.
fn comms_error(cfg: &EpisodeConfig, src: &str, e: CommsError) -> CoreError {
    match e {
        CommsError::InvalidParam {
            key,
            value,
            allowed,
        } => CoreError::scenario(src, key, format!("= {value}"), vec![allowed.to_string()]),
        other => refusal(
            src,
            cfg.topology != cfg.scenario.topology,
            "topology",
            other.to_string(),
            Vec::new(),
        ),
    }
}

/// The communication structure the model runs, and the links a robot of it nominally holds.
pub(super) fn topology<M: Model>(
    cfg: &EpisodeConfig,
    src: &str,
    model: &M,
) -> Result<(Box<dyn Topology>, usize), CoreError> {
    let n = cfg.robots;
    let base = forage_comms::build(
        &cfg.topology,
        n as usize,
        &cfg.scenario.gama,
        crate::rng::derive(cfg.seed, stream::TOPOLOGY),
    )
    .map_err(|e| comms_error(cfg, src, e))?;
    let topology = model.topology(base).map_err(|e| comms_error(cfg, src, e))?;
    let nominal_degree = match cfg.topology {
        TopologySpec::None => 0,
        TopologySpec::Ring => 2,
        TopologySpec::Regular(k) => k as usize,
        TopologySpec::Full => n.saturating_sub(1) as usize,
        _ => topology.degree(0),
    };
    Ok((topology, nominal_degree))
}

/// The medium over the team and the model's extra nodes.
pub(super) fn medium<M: Model>(
    cfg: &EpisodeConfig,
    src: &str,
    model: &M,
) -> Result<Medium<M::Msg>, CoreError> {
    let nodes = cfg.robots as usize + model.extra_nodes();
    Medium::new(
        nodes,
        &cfg.scenario.comms,
        crate::rng::derive(cfg.seed, stream::MEDIUM),
    )
    .map_err(|e| comms_error(cfg, src, e))
}

/// The built-in observers the configuration asks for.
pub(super) fn recorders(cfg: &EpisodeConfig) -> Result<Recorders, CoreError> {
    let n = cfg.robots;
    let traced = traced_mask(cfg.robot_trace.as_deref(), n).map_err(|i| {
        CoreError::option(
            "robot_trace",
            format!("= {i} is not a robot"),
            vec![format!("0 to {}", n - 1)],
        )
    })?;
    Ok(Recorders {
        timeseries: cfg.timeseries_every.map(|every| TimeSeries {
            every,
            ..TimeSeries::default()
        }),
        frames: cfg.record_every.map(|every| FrameRecorder {
            every,
            frames: Vec::new(),
        }),
        robot_trace: cfg.robot_trace.as_ref().map(|_| RobotTrace {
            traced: traced.clone(),
            rows: Vec::new(),
        }),
        degrees: cfg.degree_series.then(DegreeSeries::default),
        digest: cfg.trace_every.map(TraceDigest::new),
    })
}

//! Episode recordings in MCAP: the arena once, then every K steps a frame (each robot's pose,
//! task, sub-state, load and degree; each cache's state; the delay and the deliveries so far),
//! the learning-event trace and the time series when they were asked for, and a
//! `foxglove.SceneUpdate` per frame on `/scene` (walls, TAMs, robots, caches) for Foxglove's
//! 3D panel. Messages are JSON described by JSON schemas, so Foxglove and the `mcap` tools
//! read the file as it is; the scenario travels with it as an attachment and the run's
//! identity and summary as metadata. Each `forage.*` schema is derived (`schemars`) from the
//! type its messages serialise: [`ArenaMessage`], `Frame`, [`LearningEvent`], `TimeRow`.

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::io::Cursor;

use mcap::records::MessageHeader;
use schemars::JsonSchema;
use schemars::generate::{Contract, SchemaSettings};
use serde::Serialize;
use serde_json::{Value, json};

use crate::error::LabError;
use forage_core::arena::{Arena, ElementKind};
use forage_core::frame::{Frame, task_code_schema};
use forage_core::measures::{RobotTraceRow, Summary, TimeRow};
use forage_core::recorders::{sample_due, traced_mask};
use forage_core::{Episode, EpisodeConfig, EpisodeResult, Observer, RobotId, StepView};

/// Topics of a recording, in the order they are declared.
pub const TOPICS: [&str; 5] = ["/arena", "/frames", "/learning", "/timeseries", "/scene"];

/// Colours (r, g, b) of the scene: sources, nests, caches, landmarks, walls.
const SOURCE: [f64; 3] = [0.2, 0.7, 0.3];
const NEST: [f64; 3] = [0.85, 0.25, 0.2];
const CACHE: [f64; 3] = [0.25, 0.4, 0.9];
const LANDMARK: [f64; 3] = [0.1, 0.85, 0.9];
const WALL: [f64; 3] = [0.45, 0.45, 0.45];
/// Robots: partitioning (PS, DC, PC, DN) orange, on the path (S, H) purple; lighter when empty.
const PARTITIONING: [f64; 3] = [0.95, 0.55, 0.1];
const NON_PARTITIONING: [f64; 3] = [0.55, 0.3, 0.8];

/// Rounds to 0.1 mm (or 1e-4 of a unit): enough for a picture, short in JSON.
fn r4(x: f64) -> f64 {
    libm::round(x * 1e4) / 1e4
}

fn foxglove_time(ns: u64) -> Value {
    json!({ "sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000 })
}

fn colour(rgb: [f64; 3], a: f64) -> Value {
    json!({ "r": rgb[0], "g": rgb[1], "b": rgb[2], "a": a })
}

fn pose(x: f64, y: f64, z: f64, heading: f64) -> Value {
    let (s, c) = (libm::sin(heading / 2.0), libm::cos(heading / 2.0));
    json!({
        "position": { "x": r4(x), "y": r4(y), "z": r4(z) },
        "orientation": { "x": 0.0, "y": 0.0, "z": r4(s), "w": r4(c) },
    })
}

fn entity(id: &str, ns: u64, cubes: Vec<Value>, cylinders: Vec<Value>) -> Value {
    json!({
        "timestamp": foxglove_time(ns),
        "frame_id": "arena",
        "id": id,
        "lifetime": { "sec": 0, "nsec": 0 },
        "frame_locked": false,
        "metadata": [],
        "arrows": [], "cubes": cubes, "spheres": [], "cylinders": cylinders,
        "lines": [], "triangles": [], "texts": [], "models": [],
    })
}

/// The static part of the scene (walls and TAM markers) as a `foxglove.SceneUpdate`.
fn arena_scene(arena: &Arena) -> Value {
    let mut cubes: Vec<Value> = arena
        .walls
        .iter()
        .map(|w| {
            json!({
                "pose": pose(f64::from(w.center.x), f64::from(w.center.y), 0.025, 0.0),
                "size": { "x": 2.0 * f64::from(w.half_extents.x), "y": 2.0 * f64::from(w.half_extents.y), "z": 0.05 },
                "color": colour(WALL, 1.0),
            })
        })
        .collect();
    // Task allocation: the doors, drawn like walls but lower (a door is shut unless a robot
    // is crossing it).
    for d in &arena.doors {
        cubes.push(json!({
            "pose": pose(f64::from(d.rect.center.x), f64::from(d.rect.center.y), 0.015, 0.0),
            "size": { "x": 2.0 * f64::from(d.rect.half_extents.x), "y": 2.0 * f64::from(d.rect.half_extents.y), "z": 0.03 },
            "color": colour(LANDMARK, 0.6),
        }));
    }
    for e in &arena.elements {
        let rgb = match e.kind {
            ElementKind::Source => SOURCE,
            ElementKind::Nest => NEST,
            ElementKind::CacheReceiver | ElementKind::CacheDeliverer => CACHE,
            ElementKind::Landmark | ElementKind::DoorSwitch => LANDMARK,
        };
        cubes.push(json!({
            "pose": pose(f64::from(e.view_point.x), f64::from(e.view_point.y), 0.01, 0.0),
            "size": { "x": 0.05, "y": 0.05, "z": 0.02 },
            "color": colour(rgb, 1.0),
        }));
    }
    json!({ "deletions": [], "entities": [entity("arena", 0, cubes, Vec::new())] })
}

/// One frame of the scene: the robots (discs coloured by task, lighter when empty) and the
/// caches (opaque while they hold an object), as a `foxglove.SceneUpdate`.
fn frame_scene(frame: &Frame, arena: &Arena, radius: f64, ns: u64) -> Value {
    let robots: Vec<Value> = frame
        .robots
        .iter()
        .map(|r| {
            let rgb = if r.task.is_path() {
                NON_PARTITIONING
            } else {
                PARTITIONING
            };
            json!({
                "pose": pose(f64::from(r.x), f64::from(r.y), 0.02, f64::from(r.heading)),
                "size": { "x": r4(2.0 * radius), "y": r4(2.0 * radius), "z": 0.04 },
                "bottom_scale": 1.0,
                "top_scale": 0.6,
                "color": colour(rgb, if r.carrying { 1.0 } else { 0.45 }),
            })
        })
        .collect();
    let caches: Vec<Value> = arena
        .caches
        .iter()
        .zip(&frame.caches)
        .map(|(&(receiver, _), state)| {
            let e = &arena.elements[receiver];
            let full = state.holds_object();
            json!({
                "pose": pose(f64::from(e.view_point.x), f64::from(e.view_point.y), 0.04, 0.0),
                "size": { "x": 0.04, "y": 0.04, "z": 0.04 },
                "color": colour(CACHE, if full { 1.0 } else { 0.15 }),
            })
        })
        .collect();
    json!({
        "deletions": [],
        "entities": [entity("robots", ns, Vec::new(), robots), entity("caches", ns, caches, Vec::new())],
    })
}

/// The `/arena` message: the walls, the TAMs and landmarks, and the path's travel time. Fields
/// are in alphabetical order, the order the message had when it was built as a JSON map, so
/// recordings stay byte-identical; lengths are the arena's `f32` values widened to `f64`.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct ArenaMessage {
    /// Every TAM and landmark.
    pub elements: Vec<ElementMessage>,
    /// Steps a robot takes to travel the path.
    pub path_steps: u64,
    /// Every wall (an axis-aligned box).
    pub walls: Vec<WallMessage>,
}

/// A wall of the `/arena` message: centre and half extents (m).
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct WallMessage {
    /// Centre x.
    pub cx: f64,
    /// Centre y.
    pub cy: f64,
    /// Half extent along x.
    pub hx: f64,
    /// Half extent along y.
    pub hy: f64,
}

/// A TAM or landmark of the `/arena` message.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct ElementMessage {
    /// Index of its TAM (source, nest or cache index) or of its path entrance.
    pub index: usize,
    /// Source, Nest, CacheReceiver, CacheDeliverer or Landmark.
    pub kind: String,
    /// The region it stands in.
    pub region: String,
    /// x of the point a robot looks at (on the wall face or the floor).
    pub view_x: f64,
    /// y of that point.
    pub view_y: f64,
    /// x of the entrance spot (where a robot's centre must be to enter it).
    pub x: f64,
    /// y of the entrance spot.
    pub y: f64,
}

impl ArenaMessage {
    /// The message of `arena`.
    pub fn new(arena: &Arena) -> ArenaMessage {
        ArenaMessage {
            elements: arena
                .elements
                .iter()
                .map(|e| ElementMessage {
                    index: e.index,
                    kind: format!("{:?}", e.kind),
                    region: arena.region_names[e.region.index()].clone(),
                    view_x: f64::from(e.view_point.x),
                    view_y: f64::from(e.view_point.y),
                    x: f64::from(e.spot.x),
                    y: f64::from(e.spot.y),
                })
                .collect(),
            path_steps: arena.path_steps,
            walls: arena
                .walls
                .iter()
                .map(|w| WallMessage {
                    cx: f64::from(w.center.x),
                    cy: f64::from(w.center.y),
                    hx: f64::from(w.half_extents.x),
                    hy: f64::from(w.half_extents.y),
                })
                .collect(),
        }
    }
}

/// A `/learning` message: one learning event (the columns of `forage-cli run --robot-trace`).
/// Fields in alphabetical order, as the message had when built as a JSON map.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
pub struct LearningEvent {
    /// Degree aimed for (gama only).
    pub aimed_degree: Option<u32>,
    /// The step the activity began.
    pub began: u64,
    /// Whether the activity was completed (false: given up or abandoned).
    pub completed: bool,
    /// Links held at that moment.
    pub degree: usize,
    /// Detection at this event (gama only).
    pub detection: Option<DetectionKind>,
    /// The robot whose activity it was (`robot` itself for an own activity end).
    pub emitter: u32,
    /// Gama's gamma after the event (gama only).
    pub gamma: Option<f64>,
    /// PnP after the event (Eq. 15).
    pub pnp: f64,
    /// The robot that learned.
    pub robot: u32,
    /// Step.
    pub step: u64,
    /// The measured time `t_M` it applied (Eq. 14).
    pub t_m: f64,
    /// The task code the event updated.
    #[schemars(schema_with = "task_code_schema")]
    pub task: String,
}

/// A Gama detection as a `/learning` message writes it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum DetectionKind {
    /// An upward change was detected.
    Up,
    /// A downward change was detected.
    Down,
}

impl From<&RobotTraceRow> for LearningEvent {
    fn from(r: &RobotTraceRow) -> LearningEvent {
        LearningEvent {
            aimed_degree: r.aimed_degree,
            began: r.began,
            completed: r.completed,
            degree: r.degree,
            detection: r.detection.map(|d| match d {
                forage_comms::Detection::Up => DetectionKind::Up,
                forage_comms::Detection::Down => DetectionKind::Down,
            }),
            emitter: r.emitter.into(),
            gamma: r.gamma,
            pnp: r.pnp,
            robot: r.robot.into(),
            step: r.step,
            t_m: r.t_m,
            task: r.task.code().to_string(),
        }
    }
}

/// One learning event as a JSON object (the columns of `forage-cli run --robot-trace`).
pub fn learning_json(r: &RobotTraceRow) -> Value {
    serde_json::to_value(LearningEvent::from(r)).unwrap_or(Value::Null)
}

/// The JSON schema of the messages of type `T` (as they serialise, subschemas inline), titled
/// `name`.
fn schema_of<T: JsonSchema>(name: &str) -> Value {
    let mut schema = SchemaSettings::draft2020_12()
        .with(|s| {
            s.inline_subschemas = true;
            s.contract = Contract::Serialize;
        })
        .into_generator()
        .into_root_schema_for::<T>();
    schema.insert("title".into(), name.into());
    schema.to_value()
}

/// (schema name, schema) of each topic of [`TOPICS`], in order.
pub fn schemas() -> [(&'static str, Value); 5] {
    [
        ("forage.Arena", schema_of::<ArenaMessage>("forage.Arena")),
        ("forage.Frame", schema_of::<Frame>("forage.Frame")),
        (
            "forage.LearningEvent",
            schema_of::<LearningEvent>("forage.LearningEvent"),
        ),
        ("forage.TimeRow", schema_of::<TimeRow>("forage.TimeRow")),
        ("foxglove.SceneUpdate", scene_schema()),
    ]
}

/// The subset of Foxglove's `foxglove.SceneUpdate` JSON schema that forage writes (the
/// name is what makes Foxglove's 3D panel draw it). Written by hand: the format is
/// Foxglove's own, and no type of ours describes it (the scene is built as JSON values from
/// the arena and the frames), so there is nothing to derive it from.
fn scene_schema() -> Value {
    let num = json!({ "type": "number" });
    let vec3 = json!({ "type": "object", "properties": { "x": num, "y": num, "z": num } });
    let time = json!({ "type": "object", "properties": {
        "sec": { "type": "integer" }, "nsec": { "type": "integer" } } });
    let colour =
        json!({ "type": "object", "properties": { "r": num, "g": num, "b": num, "a": num } });
    let pose = json!({ "type": "object", "properties": {
        "position": vec3,
        "orientation": { "type": "object", "properties": { "x": num, "y": num, "z": num, "w": num } } } });
    let cube =
        json!({ "type": "object", "properties": { "pose": pose, "size": vec3, "color": colour } });
    let cylinder = json!({ "type": "object", "properties": {
        "pose": pose, "size": vec3, "bottom_scale": num, "top_scale": num, "color": colour } });
    let any = json!({ "type": "array" });
    json!({
        "title": "foxglove.SceneUpdate",
        "type": "object",
        "properties": {
            "deletions": any,
            "entities": { "type": "array", "items": { "type": "object", "properties": {
                "timestamp": time, "frame_id": { "type": "string" }, "id": { "type": "string" },
                "lifetime": time, "frame_locked": { "type": "boolean" }, "metadata": any,
                "arrows": any, "cubes": { "type": "array", "items": cube }, "spheres": any,
                "cylinders": { "type": "array", "items": cylinder },
                "lines": any, "triangles": any, "texts": any, "models": any } } },
        }
    })
}

fn mcap_error(e: impl std::fmt::Display) -> LabError {
    LabError::Recording(e.to_string())
}

/// An MCAP recording being written to `W`: the schemas and channels of [`TOPICS`], then the
/// arena, then frames, learning events and time-series rows as they come, and at the end the
/// run and summary metadata and the scenario attachment. Log times are the steps in simulated
/// nanoseconds (`seconds_per_step`).
pub struct McapWriter<W: std::io::Write + std::io::Seek> {
    w: mcap::Writer<W>,
    channels: Vec<u16>,
    sequence: [u32; 5],
    ns_per_step: f64,
    arena: Arena,
    radius: f64,
}

impl<W: std::io::Write + std::io::Seek> McapWriter<W> {
    /// Starts the recording of `cfg` on `out` (the arena is built from `cfg`).
    pub fn new(out: W, cfg: &EpisodeConfig) -> Result<Self, LabError> {
        let opts = mcap::WriteOptions::new()
            .compression(None)
            .profile("")
            .library(format!("forage {}", env!("CARGO_PKG_VERSION")));
        let mut w = opts.create(out).map_err(mcap_error)?;
        let no_meta = BTreeMap::new();
        let mut channels = Vec::new();
        for (topic, (name, schema)) in TOPICS.iter().zip(schemas()) {
            let text = json_bytes(&schema)?;
            let schema_id = w
                .add_schema(name, "jsonschema", &text)
                .map_err(mcap_error)?;
            channels.push(
                w.add_channel(schema_id, topic, "json", &no_meta)
                    .map_err(mcap_error)?,
            );
        }
        let arena = Arena::build(&cfg.scenario, cfg.robots)?;
        let mut me = McapWriter {
            w,
            channels,
            sequence: [0; 5],
            ns_per_step: cfg.scenario.seconds_per_step * 1e9,
            radius: cfg.scenario.robot.radius,
            arena,
        };
        let (arena_msg, arena_scene) = (ArenaMessage::new(&me.arena), arena_scene(&me.arena));
        me.put(0, 0, json_bytes(&arena_msg)?)?;
        me.put(4, 0, json_bytes(&arena_scene)?)?;
        Ok(me)
    }

    fn time(&self, step: u64) -> u64 {
        (step as f64 * self.ns_per_step).round() as u64
    }

    fn put(&mut self, k: usize, step: u64, data: Vec<u8>) -> Result<(), LabError> {
        self.sequence[k] += 1;
        let t = self.time(step);
        self.w
            .write_to_known_channel(
                &MessageHeader {
                    channel_id: self.channels[k],
                    sequence: self.sequence[k],
                    log_time: t,
                    publish_time: t,
                },
                &data,
            )
            .map_err(mcap_error)
    }

    /// A frame on `/frames` and its scene update on `/scene`.
    pub fn frame(&mut self, f: &Frame) -> Result<(), LabError> {
        self.put(1, f.step, json_bytes(f)?)?;
        let scene = frame_scene(f, &self.arena, self.radius, self.time(f.step));
        self.put(4, f.step, json_bytes(&scene)?)
    }

    /// A learning event on `/learning`.
    pub fn learning(&mut self, r: &RobotTraceRow) -> Result<(), LabError> {
        self.put(2, r.step, json_bytes(&LearningEvent::from(r))?)
    }

    /// A time-series row on `/timeseries`.
    pub fn time_row(&mut self, r: &TimeRow) -> Result<(), LabError> {
        self.put(3, r.step, json_bytes(r)?)
    }

    /// Writes the `run` and `summary` metadata and the scenario attachment, closes the
    /// recording and returns what it was written to.
    pub fn finish(mut self, cfg: &EpisodeConfig, s: &Summary) -> Result<W, LabError> {
        let run: BTreeMap<String, String> = [
            ("scenario", cfg.scenario.name.clone()),
            ("strategy", cfg.strategy.name().to_string()),
            ("challenge", cfg.challenge.clone()),
            ("seed", cfg.seed.to_string()),
            ("robots", cfg.robots.to_string()),
            ("topology", cfg.topology.to_string()),
            ("steps", s.steps.to_string()),
            (
                "seconds_per_step",
                cfg.scenario.seconds_per_step.to_string(),
            ),
            ("forage_version", env!("CARGO_PKG_VERSION").to_string()),
        ]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect();
        self.w
            .write_metadata(&mcap::records::Metadata {
                name: "run".into(),
                metadata: run,
            })
            .map_err(mcap_error)?;
        let summary = match serde_json::to_value(s).map_err(mcap_error)? {
            Value::Object(m) => m.into_iter().map(|(k, v)| (k, v.to_string())).collect(),
            _ => BTreeMap::new(),
        };
        self.w
            .write_metadata(&mcap::records::Metadata {
                name: "summary".into(),
                metadata: summary,
            })
            .map_err(mcap_error)?;
        let scenario_text = toml::to_string(&*cfg.scenario).map_err(mcap_error)?;
        self.w
            .attach(&mcap::Attachment {
                log_time: 0,
                create_time: 0,
                name: "scenario.toml".into(),
                media_type: "application/toml".into(),
                data: Cow::Borrowed(scenario_text.as_bytes()),
            })
            .map_err(mcap_error)?;
        self.w.finish().map_err(mcap_error)?;
        Ok(self.w.into_inner())
    }
}

/// The MCAP bytes of a recorded episode: `cfg` as run, `result` as it came back (its
/// `frames`, `robot_trace` and `timeseries` become the `/frames`, `/learning` and
/// `/timeseries` messages, each frame also a `/scene` update).
pub fn mcap_bytes(cfg: &EpisodeConfig, result: &EpisodeResult) -> Result<Vec<u8>, LabError> {
    let mut w = McapWriter::new(Cursor::new(Vec::new()), cfg)?;
    for f in &result.frames {
        w.frame(f)?;
    }
    for r in &result.robot_trace {
        w.learning(r)?;
    }
    for r in &result.timeseries {
        w.time_row(r)?;
    }
    Ok(w.finish(cfg, &result.summary)?.into_inner())
}

/// Writes the recording of `result` to `path` atomically: a temporary file in the same folder,
/// then a rename, so a failed write leaves no partial file.
pub fn write_mcap(
    path: &std::path::Path,
    cfg: &EpisodeConfig,
    result: &EpisodeResult,
) -> Result<(), LabError> {
    crate::io::output::write_atomic(path, &mcap_bytes(cfg, result)?)
}

/// An observer that streams an episode's recording to a file as it runs (frames every
/// `cfg.record_every` steps, the learning events of `cfg.robot_trace`, the time series every
/// `cfg.timeseries_every` steps), so no frame is kept in memory. [`record`] drives it.
pub struct McapRecorder<W: std::io::Write + std::io::Seek> {
    writer: McapWriter<W>,
    frames_every: u64,
    timeseries_every: u64,
    traced: Vec<bool>,
    error: Option<LabError>,
}

impl<W: std::io::Write + std::io::Seek> McapRecorder<W> {
    /// A recorder of `cfg` writing to `out`.
    pub fn new(out: W, cfg: &EpisodeConfig) -> Result<Self, LabError> {
        let traced = traced_mask(cfg.robot_trace.as_deref(), cfg.robots)
            .map_err(|i| LabError::Recording(format!("robot {i} to trace is not a robot")))?;
        Ok(McapRecorder {
            writer: McapWriter::new(out, cfg)?,
            frames_every: cfg.record_every.unwrap_or(0),
            timeseries_every: cfg.timeseries_every.unwrap_or(0),
            traced,
            error: None,
        })
    }

    fn keep(&mut self, r: Result<(), LabError>) {
        if let Err(e) = r
            && self.error.is_none()
        {
            self.error = Some(e);
        }
    }

    /// Closes the recording with the run's summary (the first write error, if any).
    pub fn finish(self, cfg: &EpisodeConfig, summary: &Summary) -> Result<W, LabError> {
        if let Some(e) = self.error {
            return Err(e);
        }
        self.writer.finish(cfg, summary)
    }
}

impl<W: std::io::Write + std::io::Seek> Observer for McapRecorder<W> {
    fn on_step(&mut self, v: &StepView<'_>) {
        if self.error.is_some() {
            return;
        }
        if sample_due(self.frames_every, v.t) {
            let r = self.writer.frame(&v.frame());
            self.keep(r);
        }
        if sample_due(self.timeseries_every, v.t) {
            let r = self.writer.time_row(&v.time_row());
            self.keep(r);
        }
    }
    fn traces(&self, robot: RobotId) -> bool {
        self.traced.get(robot.index()).copied().unwrap_or(false)
    }
    fn on_learning_event(&mut self, row: &RobotTraceRow) {
        if self.error.is_none() {
            let r = self.writer.learning(row);
            self.keep(r);
        }
    }
}

/// Runs the episode `cfg` and streams its recording to `path` (frames every
/// `cfg.record_every` steps, default 10): written to a temporary file in the same folder and
/// renamed into place only when complete, so a failed run leaves no partial file. The
/// returned result holds no frames (they went to the file); its time series and robot trace
/// are there when `cfg` asked for them.
pub fn record(mut cfg: EpisodeConfig, path: &std::path::Path) -> Result<EpisodeResult, LabError> {
    let io = |e: std::io::Error| LabError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let every = cfg.record_every.take().unwrap_or(10);
    let steps = cfg.steps.unwrap_or(cfg.scenario.steps);
    forage_core::limits::check_every(every, steps)
        .and_then(|()| forage_core::limits::check_frames(every, steps, cfg.robots))
        .map_err(|m| {
            forage_core::CoreError::option(
                "record_every",
                m,
                forage_core::limits::allowed_frames(steps, cfg.robots),
            )
        })?;
    let mut rec_cfg = cfg.clone();
    rec_cfg.record_every = Some(every);
    // The episode checks its configuration before any file is made.
    let episode = Episode::new(cfg)?;
    let target = crate::io::output::output_target(path)?;
    let tmp = crate::io::output::temporary_sibling(&target);
    let file = crate::io::output::create_temporary(&tmp, &target).map_err(io)?;
    let outcome = (|| {
        let mut rec = McapRecorder::new(std::io::BufWriter::new(file), &rec_cfg)?;
        let result = episode.run_with(&mut [&mut rec]);
        let out = rec.finish(&rec_cfg, &result.summary)?;
        let file = out.into_inner().map_err(|e| io(e.into_error()))?;
        crate::io::output::commit(file, &tmp, &target, path)?;
        Ok(result)
    })();
    if outcome.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    outcome
}

fn json_bytes<T: Serialize>(v: &T) -> Result<Vec<u8>, LabError> {
    serde_json::to_vec(v).map_err(mcap_error)
}

#[cfg(test)]
mod tests;

//! Scenario files: every parameter of an episode in one TOML document (serde, unknown keys rejected).
//!
//! A scenario is selected by built-in name (`partition-sweep`, `partition-small`, `partition-large`)
//! or by path; `--set key=value` overrides any value before it is deserialised and validated.

mod allocation;
mod builtin;
mod calibration;
mod overrides;
pub(crate) mod validate;

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::error::{CoreError, Origin, OverrideKind, Refusal};
pub use allocation::{AllocationParams, DOOR_WALLS, ModelKind, ROOMS, RoomWall, SearchLearning};
pub use builtin::{BUILTIN, builtin_names, resolve};
pub use calibration::{CalibrationRow, CalibrationTarget};
pub use forage_comms::{GamaParams, MediumParams, TopologySpec};
pub use forage_decision::DecisionParams;
/// The physics modes, as the physics crate defines them (its `serde` feature names them).
pub use forage_physics::{Contacts, Queries, SubstepMode};
pub use overrides::override_value;

/// One whole experiment set-up.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// The scenario's name (printed in every result).
    pub name: String,
    /// A sentence saying what it stands for.
    #[serde(default)]
    pub description: String,
    /// Which model: `partition` (MODEL.md §2, the default), `allocation` (§3), or one a user
    /// crate registered (`crate::model::register`).
    #[serde(default)]
    pub model: ModelKind,
    /// Seconds one step stands for (display only).
    #[serde(default = "one")]
    pub seconds_per_step: f64,
    /// Episode length in steps.
    pub steps: u64,
    /// Default team size (the command line may override it).
    pub robots: u32,
    /// Default challenge name.
    #[serde(default = "default_challenge")]
    pub challenge: String,
    /// Default strategy name.
    #[serde(default = "default_strategy")]
    pub strategy: String,
    /// Default communication structure (MODEL.md §1.5): none, ring, regular:K, small-world[:P],
    /// full, gama.
    #[serde(default = "default_topology")]
    pub topology: TopologySpec,
    /// Geometry of the two regions, the TAMs and the path entrances.
    #[serde(default)]
    pub arena: ArenaParams,
    /// The robots: body, sensing and navigation.
    #[serde(default)]
    pub robot: RobotParams,
    /// The task-allocation world (rooms, doors, production); used when `model = "allocation"`.
    #[serde(default)]
    pub allocation: AllocationParams,
    /// The alternative path between the regions.
    #[serde(default)]
    pub path: PathParams,
    /// Service delays and the cache delays of the challenges.
    #[serde(default)]
    pub delays: DelayParams,
    /// Schedules written in the file, usable as `--challenge NAME`: a list of [start step, delay].
    #[serde(default)]
    pub schedules: BTreeMap<String, Vec<(u64, u64)>>,
    /// The decision mathematics (MODEL.md §2.3-2.6).
    #[serde(default)]
    pub decision: DecisionParams,
    /// Physics settings.
    #[serde(default)]
    pub physics: PhysicsSettings,
    /// What blocks a robot's view.
    #[serde(default)]
    pub sensing: SensingSettings,
    /// The message medium (latency, loss).
    #[serde(default)]
    pub comms: MediumParams,
    /// The Gama adaptive structure (MODEL.md §2.8).
    #[serde(default)]
    pub gama: GamaParams,
    /// Calibration notes: parameter -> reason (kept with the file, printed by `calibrate`).
    #[serde(default)]
    pub calibration: BTreeMap<String, String>,
    /// The rows `calibrate` runs on this scenario, each with its target (CALIBRATION.md).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub calibration_rows: Vec<CalibrationRow>,
    /// Where the scenario came from (a path or `built-in:<name>`), for error messages.
    #[serde(skip)]
    pub source: String,
}

fn one() -> f64 {
    1.0
}
fn default_challenge() -> String {
    "reoccurring".into()
}
fn default_topology() -> TopologySpec {
    TopologySpec::None
}
fn default_strategy() -> String {
    "m-agu".into()
}

/// Geometry of the arena family (MODEL.md §2.1). Sizes in metres.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ArenaParams {
    /// Depth (x extent) of each region.
    pub region_depth: f64,
    /// Region height per source TAM (the height grows with the number of TAMs).
    pub height_per_source: f64,
    /// Thickness of every wall.
    pub wall_thickness: f64,
    /// Sources (and nests); 0 = ceil(n/2) (MODEL.md Choice).
    pub sources: u32,
    /// Caches; 0 = max(1, ceil(n/2) - 1) (MODEL.md Choice).
    pub caches: u32,
    /// One path entrance per this many robots in each region (ceil(n / k)); 0 = exactly one entrance.
    pub robots_per_entrance: u32,
    /// Where the path entrances are: all on the bottom wall, or alternating bottom and top.
    pub entrance_layout: EntranceLayout,
    /// Distance of the first path landmark from the region's outer wall.
    pub entrance_offset: f64,
    /// `bottom` layout: spacing between successive path entrances along the bottom wall (closer
    /// when more of them must fit before the separating wall).
    pub entrance_spacing: f64,
    /// `spread` layout: spacing between successive path entrances on the same wall (never
    /// narrowed: when they do not fit, building the arena is a scenario error).
    pub spread_spacing: f64,
    /// Distance along the wall from a landmark to the lane where robots leave the path.
    pub exit_lane_offset: f64,
    /// 0 (the default): one arena built for the whole team. k > 0: ceil(n / k) tiles, each the
    /// arena built for k robots with its own k robots, side by side in one world (rows of
    /// ceil(sqrt(tiles)) tiles, `tile_gap` apart) under one communication network: the robots
    /// per area stay constant as the team grows (`partition-scale`).
    pub tile_robots: u32,
    /// Space between neighbouring tiles (m).
    pub tile_gap: f64,
}

/// `arena.entrance_layout`: where a region's path entrances are (MODEL.md §2.1 fixes the
/// region depth, not where on the walls the openings are).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EntranceLayout {
    /// Every entrance on the bottom wall from the outer corner, `entrance_spacing` apart or
    /// closer (the layout before `spread`, kept bit-identical).
    Bottom,
    /// Entrances alternate between the bottom wall (0, 2, 4, ...) and the top wall (1, 3, ...),
    /// each wall's entrances `spread_spacing` apart from the outer corner in; the path corridor
    /// runs below and above both regions. One entrance is exactly the `bottom` one.
    #[default]
    Spread,
}

impl EntranceLayout {
    /// The config name (`bottom`, `spread`).
    pub fn name(self) -> &'static str {
        match self {
            EntranceLayout::Bottom => "bottom",
            EntranceLayout::Spread => "spread",
        }
    }
}

impl Default for ArenaParams {
    fn default() -> Self {
        ArenaParams {
            region_depth: 1.0,
            height_per_source: 0.25,
            wall_thickness: 0.02,
            sources: 0,
            caches: 0,
            robots_per_entrance: 10,
            entrance_layout: EntranceLayout::Spread,
            entrance_offset: 0.12,
            entrance_spacing: 0.35,
            spread_spacing: 0.40,
            exit_lane_offset: 0.14,
            tile_robots: 0,
            tile_gap: 0.3,
        }
    }
}

/// The robots: body, sensing (MODEL.md §1.1) and navigation (§1.2).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobotParams {
    /// Body radius (e-puck).
    pub radius: f64,
    /// Cruise speed in metres per model step (calibrated).
    pub speed: f64,
    /// Vision range.
    pub vision_range: f64,
    /// Field of view, degrees, centred on the heading.
    pub field_of_view_deg: f64,
    /// Proximity (touch) range from the body's surface.
    pub proximity_range: f64,
    /// A robot looks every this many steps.
    pub look_interval: u32,
    /// Steps a robot stands still to look (0 = looks on the move).
    pub look_pause: u32,
    /// An exploring robot checks its proximity sensors every this many steps.
    pub touch_interval: u32,
    /// Lévy exponent mu of the run lengths (p(l) ~ l^-mu, 1 < mu <= 3).
    pub levy_exponent: f64,
    /// Shortest run of the Lévy walk.
    pub levy_min_run: f64,
    /// Longest run of the Lévy walk.
    pub levy_max_run: f64,
    /// Steps of search after which a search counts as failed (abandon transitions).
    pub search_timeout: u64,
    /// Distance from a busy wanted element within which a robot waits (queues) for it.
    pub queue_range: f64,
    /// Queueing robots keep this far from the element's entrance spot (so the occupant can leave).
    pub queue_offset: f64,
    /// Steps a robot queues before it gives the element up and explores again.
    pub queue_patience: u64,
    /// Steps a robot keeps approaching a target it has lost sight of.
    pub approach_memory: u64,
    /// A robot reaches an entrance spot when its centre is this close.
    pub reach_tolerance: f64,
    /// Below this distance to its target a robot slows down (faster when far, slower when near).
    pub slow_radius: f64,
}

impl Default for RobotParams {
    fn default() -> Self {
        RobotParams {
            radius: 0.037,
            speed: 0.03,
            vision_range: 0.40,
            field_of_view_deg: 60.0,
            proximity_range: 0.05,
            look_interval: 5,
            look_pause: 0,
            touch_interval: 1,
            levy_exponent: 2.0,
            levy_min_run: 0.3,
            levy_max_run: 2.0,
            search_timeout: 1000,
            queue_range: 0.30,
            queue_offset: 0.10,
            queue_patience: 40,
            approach_memory: 10,
            reach_tolerance: 0.012,
            slow_radius: 0.12,
        }
    }
}

/// The alternative path (MODEL.md §2.1): robots on it follow the line at a reduced speed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PathParams {
    /// Length of the path between the two landmarks, metres (the same for every team size).
    pub length: f64,
    /// Speed on the path as a fraction of the cruise speed (calibrated).
    pub speed_factor: f64,
    /// Steps a robot spends at the landmark turning onto the line (it blocks the landmark meanwhile).
    pub landmark_dwell: u64,
}

impl Default for PathParams {
    fn default() -> Self {
        PathParams {
            length: 4.0,
            speed_factor: 0.5,
            landmark_dwell: 8,
        }
    }
}

/// Service delays and cache delays (MODEL.md §1.3, §2.7), in steps: unsigned, so a negative
/// value is refused when the scenario is read.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DelayParams {
    /// Steps a robot spends inside a source.
    pub source: u64,
    /// Steps a robot spends inside a nest.
    pub nest: u64,
    /// The short cache delay of the challenges.
    pub short: u64,
    /// The long cache delay of the challenges.
    pub long: u64,
    /// Step of the change of `step-up` / `step-down` (0 = the middle of the episode).
    pub change_step: u64,
}

impl Default for DelayParams {
    fn default() -> Self {
        DelayParams {
            source: 25,
            nest: 25,
            short: 10,
            long: 1000,
            change_step: 0,
        }
    }
}

/// Physics settings (the `physics` crate's parameters).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PhysicsSettings {
    /// No physics substep moves a robot more than this (metres).
    pub max_substep_travel: f64,
    /// `solver`: one collision pass per model step and rapier's solver substeps;
    /// `pipeline`: a whole rapier pipeline step per substep (the fidelity reference).
    pub mode: SubstepMode,
    /// Robots inside a TAM: `parked` (out of the physics world: no per-step cost) or `bodies`
    /// (they stay as bodies standing at the entrance spot: the fidelity reference).
    pub tam_robots: BodyMode,
    /// Robots on the path: `parked` (out of the physics world for the travel time) or `bodies`
    /// (they ride physical lanes below the arena: the fidelity reference).
    pub path_robots: BodyMode,
    /// Who resolves robot-robot contacts: `rapier` (the reference), `discs` (forage's own
    /// solver: only robots that can touch something this step do solver work) or `none`
    /// (robots pass through one another; walls still stop them: the NetLogo-like reference).
    pub contacts: Contacts,
    /// Which structures answer the sensing queries: `rapier` (its BVH, the reference; needs
    /// `contacts = "rapier"`) or `grid` (a uniform robot grid and analytic walls).
    pub queries: Queries,
}

/// What blocks a robot's view (`sensing`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensingSettings {
    /// Whether other robots block lines of sight (walls always do).
    pub robots_block: bool,
}

impl Default for SensingSettings {
    fn default() -> Self {
        SensingSettings { robots_block: true }
    }
}

/// Whether robots that cannot touch anyone (inside a TAM, on the path) stay in the physics
/// world (`physics.tam_robots`, `physics.path_robots`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BodyMode {
    /// Out of the physics world: no per-step cost (the default).
    #[default]
    Parked,
    /// Kept as bodies (the fidelity reference).
    Bodies,
}

impl Default for PhysicsSettings {
    fn default() -> Self {
        PhysicsSettings {
            max_substep_travel: 0.005,
            mode: SubstepMode::Solver,
            tam_robots: BodyMode::Parked,
            path_robots: BodyMode::Parked,
            contacts: Contacts::Discs,
            queries: Queries::Grid,
        }
    }
}

impl Scenario {
    /// Loads a scenario by built-in name or path, applies `key=value` overrides, validates.
    pub fn load(name_or_path: &str, overrides: &[String]) -> Result<Scenario, CoreError> {
        let (source_name, text) = builtin::resolve(name_or_path)?;
        Scenario::from_toml(&source_name, &text, overrides)
    }

    /// Parses TOML text (named `source_name` in errors), applies `--set` overrides, validates.
    pub fn from_toml(
        source_name: &str,
        text: &str,
        overrides: &[String],
    ) -> Result<Scenario, CoreError> {
        let labelled: Vec<(OverrideKind, &str)> = overrides
            .iter()
            .map(|o| (OverrideKind::Set, o.as_str()))
            .collect();
        Scenario::from_toml_labelled(source_name, text, &labelled)
    }

    /// [`from_toml`](Scenario::from_toml) with each override named by where it came from
    /// (`--set`, `--grid`): a refused value that an override set is refused with
    /// [`Origin::Override`], one the text holds with [`Origin::ScenarioFile`].
    pub fn from_toml_labelled(
        source_name: &str,
        text: &str,
        overrides: &[(OverrideKind, &str)],
    ) -> Result<Scenario, CoreError> {
        let parse_err = |message: String| CoreError::Parse {
            source_name: source_name.to_string(),
            message,
        };
        let flag = |kind: &OverrideKind| match kind {
            OverrideKind::Set => "--set",
            OverrideKind::Grid => "--grid",
        };
        // The origin of a refused `key`: the last override that set it (or a table holding
        // it), else the scenario's text.
        let origin_of = |key: &str| -> Origin {
            let from = overrides.iter().rev().find(|(_, o)| {
                o.split_once('=').is_some_and(|(k, _)| {
                    let k = k.trim();
                    key == k
                        || key
                            .strip_prefix(k)
                            .is_some_and(|rest| rest.starts_with('.') || rest.starts_with('['))
                })
            });
            match from {
                Some((kind, o)) => Origin::Override {
                    kind: *kind,
                    text: (*o).to_string(),
                    source: source_name.to_string(),
                },
                None => Origin::ScenarioFile {
                    source: source_name.to_string(),
                },
            }
        };
        let finite_allowed = || vec![FINITE.to_string()];
        // A NaN or infinite number in the file names its key.
        let finite = |value: &toml::Table| match non_finite(value, "") {
            Some((key, v)) => Err(CoreError::scenario(
                source_name,
                &key,
                format!("= {v}"),
                finite_allowed(),
            )),
            None => Ok(()),
        };
        let mut scenario: Scenario = if overrides.is_empty() {
            // Straight from the user's text, so that errors cite its real lines; the path
            // names the key.
            let de =
                toml::Deserializer::parse(text).map_err(|e| parse_err(one_line(&e.to_string())))?;
            let scenario = serde_path_to_error::deserialize(de).map_err(
                |e: serde_path_to_error::Error<toml::de::Error>| {
                    let path = e.path().to_string();
                    if path == "." {
                        return parse_err(keyed(&path, e.inner(), text));
                    }
                    let (message, allowed) = split_expected(&keyed(".", e.inner(), text));
                    CoreError::scenario(source_name, &path, message, allowed)
                },
            )?;
            let value: toml::Table =
                toml::from_str(text).map_err(|e| parse_err(one_line(&e.to_string())))?;
            finite(&value)?;
            scenario
        } else {
            let mut value: toml::Table =
                toml::from_str(text).map_err(|e| parse_err(one_line(&e.to_string())))?;
            finite(&value)?;
            for (kind, o) in overrides {
                let origin = Origin::Override {
                    kind: *kind,
                    text: (*o).to_string(),
                    source: source_name.to_string(),
                };
                overrides::apply(&mut value, o).map_err(|problem| {
                    let key = o.split_once('=').map_or(*o, |(k, _)| k.trim());
                    CoreError::from(Refusal::new(
                        origin.clone(),
                        key,
                        problem,
                        vec!["key=value with a scenario key (e.g. robot.speed=0.02)".into()],
                    ))
                })?;
                if let Some((key, v)) = non_finite(&value, "") {
                    return Err(
                        Refusal::new(origin, key, format!("= {v}"), finite_allowed()).into(),
                    );
                }
            }
            // The file parsed on its own, so a failure here comes from an override; the
            // path names the key, and the override that set it.
            serde_path_to_error::deserialize(toml::Value::Table(value)).map_err(
                |e: serde_path_to_error::Error<toml::de::Error>| {
                    let path = e.path().to_string();
                    let origin = origin_of(&path);
                    if path == "." || !matches!(origin, Origin::Override { .. }) {
                        let after: Vec<String> = overrides
                            .iter()
                            .map(|(kind, o)| format!("{} {o}", flag(kind)))
                            .collect();
                        return parse_err(format!(
                            "`{}` {} (after {})",
                            path,
                            one_line(e.inner().message()),
                            after.join(" ")
                        ));
                    }
                    let (message, allowed) = split_expected(&one_line(e.inner().message()));
                    Refusal::new(origin, path, message, allowed).into()
                },
            )?
        };
        scenario.source = source_name.to_string();
        // An override of a section that only another model reads is refused, not ignored.
        let others: Vec<(&str, &str)> = crate::catalog::cards()
            .iter()
            .filter(|m| m.name != scenario.model.name())
            .flat_map(|m| m.sections.iter().map(|&s| (s, m.name)))
            .filter(|&(s, _)| !scenario.model.reads(s))
            .collect();
        if let Some((kind, o, (section, owner))) = overrides.iter().find_map(|(kind, o)| {
            let k: &str = o.split_once('=').map_or(o, |(k, _)| k);
            let first = k.split('.').next().map(str::trim)?;
            others
                .iter()
                .find(|&&(s, _)| s == first)
                .map(|&found| (kind, o, found))
        }) {
            let key = o.split_once('=').map_or(*o, |(k, _)| k.trim());
            return Err(Refusal::new(
                Origin::Override {
                    kind: *kind,
                    text: (*o).to_string(),
                    source: source_name.to_string(),
                },
                key,
                format!(
                    "has no effect: the scenario's model is {} (model = \"{}\"), which does not read [{section}]",
                    scenario.model, scenario.model
                ),
                vec![format!("a scenario of the {owner} model for {section}.* keys")],
            )
            .into());
        }
        scenario.validate(source_name).map_err(|e| match e {
            // A value out of range that an override set says which override set it.
            CoreError::Refused(mut r) => {
                if matches!(r.origin, Origin::ScenarioFile { .. }) {
                    r.origin = origin_of(&r.key);
                }
                CoreError::Refused(r)
            }
            other => other,
        })?;
        Ok(scenario)
    }

    /// The scenario as TOML (for the record of a run).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }
}

/// What a number in a scenario must be.
const FINITE: &str = "a finite number (not nan or inf)";

/// The first key (dotted, in table order) holding a NaN or infinite number, with the value.
fn non_finite(table: &toml::Table, prefix: &str) -> Option<(String, f64)> {
    fn walk(v: &toml::Value, key: String) -> Option<(String, f64)> {
        match v {
            toml::Value::Float(f) if !f.is_finite() => Some((key, *f)),
            toml::Value::Table(t) => non_finite(t, &key),
            toml::Value::Array(a) => a
                .iter()
                .enumerate()
                .find_map(|(i, v)| walk(v, format!("{key}[{i}]"))),
            _ => None,
        }
    }
    table.iter().find_map(|(k, v)| {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        walk(v, key)
    })
}

/// A deserialisation error of a scenario file (or any TOML file forage reads: experiments,
/// reference values) as "`key` message (line L, column C)": the dotted key
/// serde_path_to_error followed (none at the top level) and the place in `text` the TOML span
/// points at.
pub fn keyed(path: &str, e: &toml::de::Error, text: &str) -> String {
    let mut m = if path == "." {
        String::new()
    } else {
        format!("`{path}` ")
    };
    m.push_str(&one_line(e.message()));
    if let Some(before) = e.span().and_then(|span| text.get(..span.start)) {
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        m.push_str(&format!(" (line {line}, column {column})"));
    }
    m
}

/// A serde message split into what is wrong and the names it expected: "unknown field `x`,
/// expected one of `a`, `b`" is ("unknown field `x`", [a, b]); "..., expected `a` or `b`" is
/// ("...", [a, b]). Other messages (a type's, "expected f64") keep their text and no list.
fn split_expected(message: &str) -> (String, Vec<String>) {
    let names = |list: &str| -> Vec<String> {
        list.split(", ")
            .flat_map(|n| n.split(" or "))
            .map(|n| n.trim().trim_matches('`').to_string())
            .filter(|n| !n.is_empty())
            .collect()
    };
    // A trailing "(line L, column C)" stays with the message.
    let (body, place) = match message.rfind(" (line ") {
        Some(i) if message.ends_with(')') => message.split_at(i),
        _ => (message, ""),
    };
    if let Some((head, list)) = body.split_once(", expected one of ") {
        return (format!("{head}{place}"), names(list));
    }
    if let Some((head, list)) = body.split_once(", expected `")
        && list.contains("` or `")
    {
        return (format!("{head}{place}"), names(&format!("`{list}")));
    }
    (message.to_string(), Vec::new())
}

/// `s` on one line: every run of whitespace one space.
pub fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

#[cfg(test)]
mod fuzz_tests;
#[cfg(test)]
mod tests;

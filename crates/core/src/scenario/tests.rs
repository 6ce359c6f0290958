//! Unit tests of scenario loading, overrides and validation.

use super::*;
use forage_decision::StrategyKind;

#[test]
fn built_ins_load_with_their_defaults_and_overrides_apply() {
    for (name, _) in BUILTIN {
        let sc = Scenario::load(name, &[]).expect("built-in loads");
        assert_eq!(&sc.name, name);
        assert_eq!(sc.source, format!("built-in:{name}"));
    }
    let sc = Scenario::load(
        "partition-sweep",
        &["robot.speed=0.02".into(), "delays.long=800".into()],
    )
    .expect("overrides");
    assert_eq!((sc.robot.speed, sc.delays.long), (0.02, 800));
}

#[test]
fn bad_values_name_the_source_and_the_key() {
    let err = Scenario::load("partition-sweep", &["delays.short=-1".into()]).expect_err("negative");
    let msg = err.to_string();
    assert!(
        msg.contains("built-in:partition-sweep") && msg.contains("delays.short"),
        "{msg}"
    );
    let err = Scenario::load("partition-sweep", &["robot.field_of_view_deg=400".into()])
        .expect_err("fov");
    assert!(err.to_string().contains("robot.field_of_view_deg"), "{err}");
    let err = Scenario::from_toml(
        "x.toml",
        "name = \"x\"\nsteps = 10\nrobots = 2\nwings = 3\n",
        &[],
    )
    .expect_err("unknown key");
    let msg = err.to_string();
    assert!(
        msg.starts_with("x.toml:") && msg.contains("wings") && msg.contains("line 4"),
        "{msg}"
    );
}

#[test]
fn nan_and_infinity_are_refused_in_files_and_overrides_naming_the_key() {
    for (over, key) in [
        ("gama.beta=nan", "gama.beta"),
        ("robot.speed=inf", "robot.speed"),
        ("comms.loss=-inf", "comms.loss"),
    ] {
        let e = Scenario::load("partition-sweep", &[over.into()])
            .expect_err(over)
            .to_string();
        assert!(
            e.contains(&format!("`{key}`")) && e.contains("finite"),
            "{e}"
        );
    }
    let text = "name = \"x\"\nsteps = 10\nrobots = 2\nseconds_per_step = nan\n";
    let e = Scenario::from_toml("x.toml", text, &[])
        .expect_err("nan")
        .to_string();
    assert!(
        e.starts_with("x.toml:") && e.contains("seconds_per_step") && e.contains("finite"),
        "{e}"
    );
}

#[test]
fn physics_modes_are_typed_and_a_bad_override_names_its_key() {
    let sc = Scenario::load(
        "partition-sweep",
        &[
            "physics.mode=pipeline".into(),
            "physics.tam_robots=bodies".into(),
        ],
    )
    .expect("scenario");
    assert_eq!(sc.physics.mode, SubstepMode::Pipeline);
    assert_eq!(sc.physics.tam_robots, BodyMode::Bodies);
    assert_eq!(sc.physics.path_robots, BodyMode::Parked);
    for (set, key) in [
        ("physics.mode=fast", "`physics.mode`"),
        ("physics.path_robots=ghosts", "`physics.path_robots`"),
        ("decision.give_up.draw=often", "`decision.give_up.draw`"),
        ("decision.learn_give_ups=never", "`decision.learn_give_ups`"),
        ("gama.rule=mine", "`gama.rule`"),
    ] {
        let e = Scenario::load("partition-sweep", &[set.into()]).expect_err(set);
        let msg = e.to_string();
        assert!(
            msg.contains(key) && msg.contains("unknown variant"),
            "{msg}"
        );
        assert!(
            msg.starts_with(&format!("set {set} (on built-in:partition-sweep): ")),
            "{msg}"
        );
        let r = e.refusal().expect("a refusal");
        assert_eq!(
            r.origin,
            crate::Origin::Override {
                kind: crate::OverrideKind::Set,
                text: set.to_string(),
                source: "built-in:partition-sweep".into(),
            }
        );
        assert!(!r.allowed.is_empty(), "the variants: {msg}");
    }
}

#[test]
fn calibration_rows_load_from_the_files_and_round_trip() {
    let sc = Scenario::load("partition-sweep", &[]).expect("scenario");
    assert_eq!(sc.calibration_rows.len(), 5);
    let first = &sc.calibration_rows[0];
    assert_eq!(first.strategy, Some(StrategyKind::Greedy));
    assert_eq!(first.challenge.as_deref(), Some("constant-short"));
    assert_eq!(first.robots, None);
    assert_eq!(first.topology, TopologySpec::None);
    assert_eq!(
        first.target,
        CalibrationTarget::PerRobot {
            value: 23.0,
            tolerance: 0.2
        }
    );
    assert_eq!(sc.calibration_rows[2].target, CalibrationTarget::Record);
    assert_eq!(sc.calibration_rows[4].topology, TopologySpec::Full);
    for (name, _) in BUILTIN {
        let sc = Scenario::load(name, &[]).expect("built-in");
        // Every built-in is calibrated: the allocation ones on their optima (MODEL.md §3.5).
        assert!(!sc.calibration_rows.is_empty(), "{name}");
        let allocation = sc.model == crate::scenario::ModelKind::ALLOCATION;
        for row in &sc.calibration_rows {
            assert_eq!(row.strategy.is_none(), allocation, "{name}");
        }
        let back = Scenario::from_toml("again", &sc.to_toml(), &[]).expect("round trip");
        assert_eq!(back.calibration_rows, sc.calibration_rows, "{name}");
    }
}

/// A minimal scenario with one calibration row of `row` (TOML lines).
fn with_row(row: &str) -> String {
    format!(
        "name = \"x\"\nsteps = 10\nrobots = 2\n\n[[calibration_rows]]\nstrategy = \"always\"\n{row}\n"
    )
}

#[test]
fn a_bad_calibration_row_names_the_file_and_the_key() {
    for (row, key, what) in [
        (
            "challenge = \"constant-short\"\ntarget = { kind = \"per-robot\", value = 23.0, tolerance = 2.0 }",
            "`calibration_rows[0].target.tolerance`",
            "outside the allowed range; allowed: [0, 1]",
        ),
        (
            "challenge = \"constant-short\"\ntarget = { kind = \"total\", value = -1.0, tolerance = 0.2 }",
            "`calibration_rows[0].target.value`",
            "allowed: a finite number > 0",
        ),
        (
            "challenge = \"constant-short\"\ntarget = { kind = \"per-robot-range\", lo = 9.0, hi = 7.0 }",
            "`calibration_rows[0].target.hi`",
            "outside the allowed range; allowed: [9,",
        ),
        (
            "challenge = \"sideways\"",
            "`calibration_rows[0].challenge`",
            "is not a known challenge; allowed: constant-short",
        ),
        (
            "challenge = \"step-up\"\nrobots = 0",
            "`calibration_rows[0].robots`",
            "must be at least 1",
        ),
    ] {
        let e = Scenario::from_toml("x.toml", &with_row(row), &[]).expect_err(row);
        let msg = e.to_string();
        assert!(
            msg.starts_with(&format!("x.toml: {key} ")) && msg.contains(what),
            "{msg}"
        );
        assert_eq!(msg.lines().count(), 1, "{msg}");
    }
    // What serde refuses is named by its line and the offending name.
    for (row, what) in [
        (
            "challenge = \"step-up\"\ntarget = { kind = \"per-robots\", value = 1.0, tolerance = 0.2 }",
            "per-robots",
        ),
        (
            "challenge = \"step-up\"\ntarget = { kind = \"total\", value = 1.0 }",
            "tolerance",
        ),
        (
            "challenge = \"step-up\"\ntarget = { kind = \"total\", value = 1.0, tolerance = 0.2, tol = 1 }",
            "tol",
        ),
        (
            "challenge = \"step-up\"\nstrategy2 = \"never\"",
            "strategy2",
        ),
    ] {
        let e = Scenario::from_toml("x.toml", &with_row(row), &[]).expect_err(row);
        let msg = e.to_string();
        assert!(
            msg.starts_with("x.toml: ") && msg.contains(what) && msg.contains("line "),
            "{msg}"
        );
    }
    // A schedule of the scenario is a challenge too.
    let text = format!(
        "{}\n[schedules]\nmine = [[0, 10]]\n",
        with_row("challenge = \"mine\"")
    );
    Scenario::from_toml("x.toml", &text, &[]).expect("a schedule is a challenge");
}

#[test]
fn a_negative_delay_is_refused_by_serde_naming_the_key_in_a_file_and_after_set() {
    let text = BUILTIN[0].1.replace("short = 10\n", "short = -1\n");
    let line = text
        .lines()
        .position(|l| l == "short = -1")
        .expect("the edited line")
        + 1;
    let msg = Scenario::from_toml("neg.toml", &text, &[])
        .expect_err("negative in the file")
        .to_string();
    assert!(
        msg.starts_with("neg.toml: `delays.short` invalid value: integer `-1`, expected u64")
            && msg.ends_with(&format!("(line {line}, column 9)")),
        "{msg}"
    );
    assert_eq!(msg.lines().count(), 1, "{msg}");
    let msg = Scenario::load("partition-sweep", &["delays.short=-1".into()])
        .expect_err("negative after --set")
        .to_string();
    assert_eq!(
        msg,
        "set delays.short=-1 (on built-in:partition-sweep): `delays.short` invalid value: \
         integer `-1`, expected u64"
    );
    for key in ["source", "nest", "long", "change_step"] {
        let set = format!("delays.{key}=-5");
        let msg = Scenario::load("partition-sweep", std::slice::from_ref(&set))
            .expect_err(&set)
            .to_string();
        assert!(
            msg.contains(&format!("`delays.{key}`")) && msg.contains("`-5`"),
            "{msg}"
        );
    }
    // A schedule's start step or delay, in a file and after --set.
    let text = "name = \"x\"\nsteps = 10\nrobots = 2\n[schedules]\nmine = [[0, 10], [5, -3]]\n";
    let msg = Scenario::from_toml("s.toml", text, &[])
        .expect_err("negative schedule delay")
        .to_string();
    assert!(
        msg.starts_with("s.toml: `schedules.mine[1][1]` invalid value: integer `-3`")
            && msg.contains("(line 5, column 22)"),
        "{msg}"
    );
    let msg = Scenario::load("partition-sweep", &["schedules.mine=[[-1, 10]]".into()])
        .expect_err("negative start")
        .to_string();
    assert!(
        msg.contains("`schedules.mine[0][0]`") && msg.contains("`-1`"),
        "{msg}"
    );
    // Start steps must still increase.
    let msg = Scenario::load(
        "partition-sweep",
        &["schedules.mine=[[0, 10], [0, 20]]".into()],
    )
    .expect_err("not increasing")
    .to_string();
    assert!(
        msg.contains("`schedules.mine[1]` start steps must increase"),
        "{msg}"
    );
}

/// An allocation scenario's calibration rows: rates, a start and an optimum target, no
/// strategy; each fault named by its key. A partition row refuses the allocation keys.
#[test]
fn a_bad_allocation_calibration_row_names_the_key() {
    let good = "robots = 16\nrates = [20, 40, 80]\nstart = [5, 5, 6]\ntarget = { kind = \"optimum\", thesis = [2, 5, 9], distance = 1.5, max_near = 5 }";
    let sets = |row: &str| -> Result<Scenario, crate::CoreError> {
        let text = include_str!("../../../../scenarios/allocation-small.toml");
        let cut = text.find("[[calibration_rows]]").expect("rows");
        Scenario::from_toml(
            "a.toml",
            &format!("{}[[calibration_rows]]\n{row}\n", &text[..cut]),
            &[],
        )
    };
    let sc = sets(good).expect("a good row");
    assert_eq!(sc.calibration_rows.len(), 1);
    for (row, key, what) in [
        (
            format!("strategy = \"always\"\n{good}"),
            "`calibration_rows[0].strategy`",
            "has no place in a task-allocation row",
        ),
        (
            good.replace("rates = [20, 40, 80]", "rates = [20, 40]"),
            "`calibration_rows[0].rates`",
            "3 percentages 0 to 100",
        ),
        (
            good.replace("rates = [20, 40, 80]", "rates = [20, 40, 180]"),
            "`calibration_rows[0].rates`",
            "3 percentages 0 to 100",
        ),
        (
            good.replace("start = [5, 5, 6]", "start = [5, 5, 5]"),
            "`calibration_rows[0].start`",
            "adding up to the row's team",
        ),
        (
            "robots = 16\ntarget = { kind = \"record\" }".to_string(),
            "`calibration_rows[0].target.kind`",
            "is not \"optimum\"",
        ),
        (
            good.replace(", max_near = 5", ""),
            "`calibration_rows[0].target.max_near`",
            "is missing",
        ),
        (
            good.replace("distance = 1.5", "distance = -1"),
            "`calibration_rows[0].target.distance`",
            "outside the allowed range",
        ),
    ] {
        let e = sets(&row).expect_err(&row);
        let msg = e.to_string();
        assert!(
            msg.starts_with(&format!("a.toml: {key} ")) && msg.contains(what),
            "{row}: {msg}"
        );
    }
    // A partition row: no rates, no optimum target, a strategy.
    for (row, key) in [
        (
            "challenge = \"step-up\"\nrates = [20, 40, 80]",
            "`calibration_rows[0].rates`",
        ),
        (
            "challenge = \"step-up\"\ntarget = { kind = \"optimum\", thesis = [1, 2, 3] }",
            "`calibration_rows[0].target.kind`",
        ),
    ] {
        let e = Scenario::from_toml("x.toml", &with_row(row), &[]).expect_err(row);
        assert!(e.to_string().starts_with(&format!("x.toml: {key} ")), "{e}");
    }
    let e = Scenario::from_toml(
        "x.toml",
        "name = \"x\"\nsteps = 10\nrobots = 2\n\n[[calibration_rows]]\nchallenge = \"step-up\"\n",
        &[],
    )
    .expect_err("no strategy");
    assert!(
        e.to_string()
            .starts_with("x.toml: `calibration_rows[0].strategy` is missing"),
        "{e}"
    );
}

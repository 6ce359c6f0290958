//! Unit tests of scenario loading, overrides and validation.

use super::*;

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
    assert_eq!(sc.physics.mode, PhysicsMode::Pipeline);
    assert_eq!(sc.physics.tam_robots, BodyMode::Bodies);
    assert_eq!(sc.physics.path_robots, BodyMode::Parked);
    for (set, key) in [
        ("physics.mode=fast", "`physics.mode`"),
        ("physics.path_robots=ghosts", "`physics.path_robots`"),
        ("decision.give_up.draw=often", "`decision.give_up.draw`"),
        ("gama.rule=mine", "`gama.rule`"),
    ] {
        let e = Scenario::load("partition-sweep", &[set.into()]).expect_err(set);
        let msg = e.to_string();
        assert!(
            msg.contains(key) && msg.contains("unknown variant"),
            "{msg}"
        );
        assert!(msg.starts_with("built-in:partition-sweep: "), "{msg}");
    }
}

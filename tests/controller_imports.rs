//! The robot's controller sees its percepts and its own state, never the world
//! (ARCHITECTURE.md's invariant, ARGoS's controller contract): the controller's modules name
//! neither the physics crate nor its `World`, nor the TAMs' state (`Tams`). The engine's side
//! (`robot/percepts.rs`, `robot/sensing.rs`, `robot/actuate.rs`) may; the controller reaches
//! the world only through `Percepts` and changes it only by returning an `Action`.

use std::path::{Path, PathBuf};

/// The controller's modules: its state machine, its action type, its navigation primitives,
/// the robot's own state, and any file under `robot/controller/`.
fn controller_files(robot: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = ["controller.rs", "action.rs", "navigation.rs", "mod.rs"]
        .iter()
        .map(|f| robot.join(f))
        .collect();
    if let Ok(entries) = std::fs::read_dir(robot.join("controller")) {
        files.extend(
            entries
                .flatten()
                .map(|e| e.path())
                .filter(|p| p.extension().is_some_and(|x| x == "rs")),
        );
    }
    files
}

/// What the controller may not name: the physics crate (as a path or an import), its world,
/// the TAMs' state.
const FORBIDDEN: [&str; 3] = ["forage_physics", "World", "Tams"];

/// The code of `text` without its comments (`//` to the end of a line; the controller's files
/// have no block comments).
fn code_of(text: &str) -> String {
    text.lines()
        .map(|l| l.find("//").map_or(l, |i| &l[..i]))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Each forbidden name `text`'s code names, as a whole word, with its line number.
fn violations(text: &str) -> Vec<(usize, &'static str)> {
    let code = code_of(text);
    let mut out = Vec::new();
    for (n, line) in code.lines().enumerate() {
        for name in FORBIDDEN {
            let mut rest = line;
            let mut at = 0;
            while let Some(i) = rest.find(name) {
                let start = at + i;
                let end = start + name.len();
                let word = |c: char| c.is_alphanumeric() || c == '_';
                let before = line[..start].chars().next_back().is_some_and(word);
                let after = line[end..].chars().next().is_some_and(word);
                if !before && !after {
                    out.push((n + 1, name));
                }
                at = end;
                rest = &line[end..];
            }
        }
    }
    out
}

#[test]
fn the_controller_names_neither_physics_nor_the_world() {
    let robot = Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/core/src/robot");
    let mut found = Vec::new();
    for f in controller_files(&robot) {
        let text = std::fs::read_to_string(&f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        for (line, name) in violations(&text) {
            found.push(format!("{}:{line}: names `{name}`", f.display()));
        }
    }
    assert!(
        found.is_empty(),
        "the controller reaches past its percepts:\n{}",
        found.join("\n")
    );
}

#[test]
fn the_checker_finds_a_physics_import() {
    assert_eq!(
        violations("use forage_physics::{RobotId, Vec2};\n"),
        [(1, "forage_physics")]
    );
    assert_eq!(
        violations("fn f(w: &mut World, t: &Tams) {}\n"),
        [(1, "World"), (1, "Tams")]
    );
    assert_eq!(
        violations("let v = forage_physics::Vec2::ZERO;\n"),
        [(1, "forage_physics")]
    );
    assert!(
        violations("// the physics World, forage_physics\nuse crate::geom::Vec2;\n").is_empty()
    );
    assert!(violations("struct TamsView; fn world() {}\n").is_empty());
}

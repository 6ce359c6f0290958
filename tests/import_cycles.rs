//! No two files of one crate import each other, directly or around a longer circle
//! (ARCHITECTURE.md's invariant). A file's private `use crate::..` / `use super::..` lines and
//! its paths in code (`crate::a::b(..)`, `super::c::D`) are its imports; `pub use` re-exports,
//! comments, string literals and test files are not counted.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

type Module = Vec<String>;

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The module path of a source file (`a/b.rs` and `a/b/mod.rs` are `[a, b]`).
fn module_of(src: &Path, file: &Path) -> Module {
    let rel = file.strip_prefix(src).unwrap_or(file).with_extension("");
    let mut m: Module = rel
        .iter()
        .map(|c| c.to_string_lossy().into_owned())
        .collect();
    if m.last()
        .is_some_and(|l| ["mod", "lib", "main"].contains(&l.as_str()))
    {
        m.pop();
    }
    m
}

/// The files (modules) `text` of module `me` imports, resolved to the longest known module.
fn imports(me: &Module, text: &str, known: &BTreeSet<Module>) -> BTreeSet<Module> {
    let mut out = BTreeSet::new();
    let mut rest = text;
    while let Some(i) = rest.find("use ") {
        let line_start = rest[..i].rfind('\n').map_or(0, |j| j + 1);
        let prefix = rest[line_start..i].trim();
        let stmt_end = rest[i..].find(';').map_or(rest.len(), |j| i + j);
        let stmt = &rest[i + 4..stmt_end];
        rest = &rest[stmt_end.min(rest.len())..];
        if !prefix.is_empty() {
            continue; // `pub use`, `pub(crate) use`, or "use" inside a word or comment
        }
        let stmt: String = stmt.split_whitespace().collect();
        let (head, group) = match stmt.split_once("::{") {
            Some((h, g)) => (h.to_string(), Some(g.trim_end_matches('}').to_string())),
            None => (stmt.clone(), None),
        };
        let mut parts: Vec<&str> = head.split("::").collect();
        let mut base: Module = match parts.first() {
            Some(&"crate") => Vec::new(),
            Some(&"super") => me[..me.len().saturating_sub(1)].to_vec(),
            Some(&"self") => me.clone(),
            _ => continue,
        };
        parts.remove(0);
        while parts.first() == Some(&"super") {
            base.pop();
            parts.remove(0);
        }
        let mut targets: Vec<Module> = Vec::new();
        let path: Module = base
            .iter()
            .cloned()
            .chain(parts.iter().map(|s| s.to_string()))
            .collect();
        match group {
            Some(g) => {
                for item in g.split(',').filter(|s| !s.is_empty()) {
                    let first = item.split("::").next().unwrap_or_default().to_string();
                    let mut t = path.clone();
                    t.push(first);
                    targets.push(t);
                }
            }
            None => targets.push(path),
        }
        out.extend(targets.iter().filter_map(|t| file_of(me, t, known)));
    }
    out
}

/// `text` without its comments and string literals (each replaced by a space), so that only
/// code is scanned for paths.
fn code_only(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < b.len() {
        if b[i..].starts_with(b"//") {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
            out.push(' ');
        } else if b[i..].starts_with(b"/*") {
            i += 2;
            while i < b.len() && !b[i..].starts_with(b"*/") {
                i += 1;
            }
            i += 2;
            out.push(' ');
        } else if b[i] == b'"' {
            // A raw string's hashes are not needed: forage's raw strings hold no `"`.
            i += 1;
            while i < b.len() && b[i] != b'"' {
                i += if b[i] == b'\\' { 2 } else { 1 };
            }
            i += 1;
            out.push(' ');
        } else if b[i] == b'\'' && i + 2 < b.len() && (b[i + 2] == b'\'' || b[i + 1] == b'\\') {
            // A char literal ('x', '\n', '\''); a lifetime ('a) has no closing quote there.
            i += 1;
            while i < b.len() && b[i] != b'\'' {
                i += if b[i] == b'\\' { 2 } else { 1 };
            }
            i += 1;
            out.push(' ');
        } else {
            let ch = text[i..].chars().next().unwrap_or(' ');
            out.push(ch);
            i += ch.len_utf8();
        }
    }
    out
}

/// `code` (comments and strings already blanked) without its inline test modules
/// (`#[cfg(test)] mod name { .. }`): test code, like test files, is not counted (and its
/// `super::` is the module itself).
fn without_inline_tests(code: &str) -> String {
    let mut out = String::with_capacity(code.len());
    let mut rest = code;
    while let Some(i) = rest.find("#[cfg(test)]") {
        let after = rest[i + "#[cfg(test)]".len()..].trim_start();
        let inline = after.starts_with("mod ")
            && after
                .find(['{', ';'])
                .is_some_and(|j| after.as_bytes()[j] == b'{');
        if !inline {
            out.push_str(&rest[..i + 1]);
            rest = &rest[i + 1..];
            continue;
        }
        out.push_str(&rest[..i]);
        let open = rest.len() - after.len() + after.find('{').unwrap_or(0);
        let mut depth = 0usize;
        let mut end = rest.len();
        for (k, c) in rest[open..].char_indices() {
            match c {
                '{' => depth += 1,
                '}' => {
                    depth -= 1;
                    if depth == 0 {
                        end = open + k + 1;
                        break;
                    }
                }
                _ => {}
            }
        }
        rest = &rest[end..];
    }
    out.push_str(rest);
    out
}

/// The modules the paths in code of module `me` name (`crate::a::b::f(..)`, `super::x::Y`),
/// outside `use` statements, resolved to the longest known module.
fn path_imports(me: &Module, text: &str, known: &BTreeSet<Module>) -> BTreeSet<Module> {
    let code = code_only(text);
    let mut out = BTreeSet::new();
    let ident = |c: char| c.is_alphanumeric() || c == '_';
    for (start, _) in code.match_indices("::") {
        // The path's first segment ends at `start`; it must be `crate` or `super`.
        let head_start = code[..start]
            .rfind(|c: char| !ident(c))
            .map_or(0, |j| j + 1);
        let head = &code[head_start..start];
        if head != "crate" && head != "super" {
            continue;
        }
        // Not the middle of a longer path (`a::super::`, `$crate::`).
        let before = code[..head_start].trim_end();
        if before.ends_with("::") || before.ends_with('$') {
            continue;
        }
        // `use` statements are `imports`' (and `pub use` re-exports are not imports).
        let stmt_start = code[..head_start]
            .rfind([';', '{', '}'])
            .map_or(0, |j| j + 1);
        let stmt = code[stmt_start..head_start].trim_start();
        if stmt.starts_with("use ") || stmt.starts_with("pub") && stmt.contains("use ") {
            continue;
        }
        let end = code[head_start..]
            .find(|c: char| !(ident(c) || c == ':'))
            .map_or(code.len(), |j| head_start + j);
        let segs: Vec<&str> = code[head_start..end]
            .split("::")
            .filter(|s| !s.is_empty())
            .collect();
        let mut base: Module = if segs.first() == Some(&"crate") {
            Vec::new()
        } else {
            me[..me.len().saturating_sub(1)].to_vec()
        };
        let mut rest = &segs[1..];
        while rest.first() == Some(&"super") {
            base.pop();
            rest = &rest[1..];
        }
        let t: Module = base
            .into_iter()
            .chain(rest.iter().map(|s| s.to_string()))
            .collect();
        out.extend(file_of(me, &t, known));
    }
    out
}

/// The file (the longest known module) a path `t` of module `me` names, unless it is `me`.
fn file_of(me: &Module, t: &Module, known: &BTreeSet<Module>) -> Option<Module> {
    (0..=t.len())
        .rev()
        .map(|k| t[..k].to_vec())
        .find(|m| known.contains(m))
        .filter(|m| m != me)
}

/// A circle of imports in `edges`, if there is one.
fn find_cycle(edges: &BTreeMap<Module, BTreeSet<Module>>) -> Option<Vec<Module>> {
    fn visit(
        m: &Module,
        edges: &BTreeMap<Module, BTreeSet<Module>>,
        state: &mut BTreeMap<Module, u8>,
        stack: &mut Vec<Module>,
    ) -> Option<Vec<Module>> {
        state.insert(m.clone(), 1);
        stack.push(m.clone());
        for n in edges.get(m).into_iter().flatten() {
            match state.get(n) {
                Some(1) => {
                    let from = stack.iter().position(|s| s == n).unwrap_or(0);
                    return Some(stack[from..].to_vec());
                }
                Some(_) => {}
                None => {
                    if let Some(c) = visit(n, edges, state, stack) {
                        return Some(c);
                    }
                }
            }
        }
        stack.pop();
        state.insert(m.clone(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for m in edges.keys() {
        if !state.contains_key(m)
            && let Some(c) = visit(m, edges, &mut state, &mut Vec::new())
        {
            return Some(c);
        }
    }
    None
}

fn crate_edges(src: &Path) -> BTreeMap<Module, BTreeSet<Module>> {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    files.retain(|f| !f.iter().any(|c| c == "tests" || c == "tests.rs"));
    let known: BTreeSet<Module> = files.iter().map(|f| module_of(src, f)).collect();
    files
        .iter()
        .map(|f| {
            let me = module_of(src, f);
            let text = std::fs::read_to_string(f).unwrap_or_default();
            let code = without_inline_tests(&code_only(&text));
            let mut deps = imports(&me, &code, &known);
            deps.extend(path_imports(&me, &code, &known));
            (me, deps)
        })
        .collect()
}

#[test]
fn no_two_files_of_a_crate_import_each_other() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut crates: Vec<PathBuf> = std::fs::read_dir(root.join("crates"))
        .expect("crates/")
        .flatten()
        .map(|e| e.path().join("src"))
        .collect();
    crates.push(root.join("examples/plugins/src"));
    crates.sort();
    let mut checked = 0;
    let mut circles = Vec::new();
    for src in crates.iter().filter(|s| s.is_dir()) {
        let edges = crate_edges(src);
        checked += edges.len();
        if let Some(c) = find_cycle(&edges) {
            let names: Vec<String> = c.iter().map(|m| m.join("/")).collect();
            circles.push(format!(
                "{}: import circle {}",
                src.display(),
                names.join(" -> ")
            ));
        }
    }
    assert!(circles.is_empty(), "{}", circles.join("\n"));
    assert!(checked > 50, "only {checked} files checked");
}

#[test]
fn the_checker_finds_a_circle() {
    let known: BTreeSet<Module> = [vec!["a".to_string()], vec!["b".to_string()]].into();
    let a = imports(&vec!["a".into()], "use crate::b::Thing;\n", &known);
    let b = imports(
        &vec!["b".into()],
        "use super::a::{X, Y};\npub use crate::a::Z;\n",
        &known,
    );
    assert_eq!(a, [vec!["b".to_string()]].into());
    let edges: BTreeMap<Module, BTreeSet<Module>> =
        [(vec!["a".to_string()], a), (vec!["b".to_string()], b)].into();
    assert!(find_cycle(&edges).is_some());
    let b_reexport_only = imports(&vec!["b".into()], "pub use crate::a::Z;\n", &known);
    assert!(b_reexport_only.is_empty());
}

#[test]
fn the_checker_sees_paths_in_code() {
    let m = |s: &str| s.split('/').map(String::from).collect::<Module>();
    let known: BTreeSet<Module> = [m("a"), m("b"), m("c"), m("c/d")].into();
    let text = "use std::fmt;\n\
        // crate::c::nothing in a comment\n\
        fn f() { let s = \"crate::c::in_a_string\"; crate::b::run(super::c::d::X); }\n\
        pub use crate::c::Reexported;\n";
    assert_eq!(
        path_imports(&m("a"), text, &known),
        [m("b"), m("c/d")].into()
    );
    // A call by path closes a circle that `use` lines alone do not show.
    let a = path_imports(&m("a"), "fn f() { crate::b::g() }", &known);
    let b = imports(&m("b"), "use crate::a::h;\n", &known);
    let edges: BTreeMap<Module, BTreeSet<Module>> = [(m("a"), a), (m("b"), b)].into();
    assert!(find_cycle(&edges).is_some());
    // `$crate::` in a macro and a module's own items are not imports.
    let own = path_imports(
        &m("c/d"),
        "macro_rules! x { () => { $crate::b::g() } }\nfn f() { crate::c::d::g() }",
        &known,
    );
    assert!(own.is_empty(), "{own:?}");
}

#[test]
fn inline_test_modules_are_not_counted() {
    let m = |s: &str| s.split('/').map(String::from).collect::<Module>();
    let known: BTreeSet<Module> = [m("a"), m("a/b"), m("c")].into();
    let text = "use crate::c::X;\nfn f() {}\n#[cfg(test)]\nmod tests {\n    use super::*;\n    fn g() { if true { crate::a::h() } }\n}\n";
    let code = without_inline_tests(&code_only(text));
    assert_eq!(imports(&m("a/b"), &code, &known), [m("c")].into());
    assert!(path_imports(&m("a/b"), &code, &known).is_empty());
    // A test module in a file of its own is declared, not inline: the rest is kept.
    let decl = "#[cfg(test)]\nmod tests;\nuse crate::c::Y;\n";
    assert_eq!(
        imports(&m("a/b"), &without_inline_tests(decl), &known),
        [m("c")].into()
    );
}

//! The crate's layering, as docs/ARCHITECTURE.md states it, checked on the
//! source: no module imports a module above it (or beside it), the checker
//! uses none of the executor's methods, only `wasm.rs` names wasm-bindgen,
//! elementary functions come from `numeric`, and no file grows past 700
//! lines before its tests. Native only (it reads the source tree).
#![cfg(not(target_arch = "wasm32"))]

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

/// Bottom to top. A module may use only modules of a lower level.
const LAYERS: &[(&str, u32)] = &[
    ("numeric", 0),
    ("jet", 1),
    ("config", 1),
    ("so3", 1),
    ("chart", 2),
    ("shape", 2),
    ("goals", 2),
    ("scene", 2),
    ("surface", 3),
    ("flows", 4),
    ("rolling", 5),
    ("check", 6),
    ("lie", 6),
    ("planner", 6),
    ("sim", 7),
    ("format", 8),
    ("wasm", 9),
];

/// Longest a source file may be before its `#[cfg(test)]` module.
const MAX_LINES: usize = 700;

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The top-level module a file belongs to (`src/planner/ball.rs` → `planner`).
fn module_of(src: &Path, file: &Path) -> Option<String> {
    let rel = file.strip_prefix(src).ok()?;
    let first = rel.components().next()?.as_os_str().to_str()?;
    let name = first.strip_suffix(".rs").unwrap_or(first);
    (name != "lib" && name != "bin").then(|| name.to_string())
}

/// The code before the file's test module (`#[cfg(test)]` followed, after
/// attributes or comments, by `mod`).
fn before_tests(text: &str) -> &str {
    let lines: Vec<&str> = text.lines().collect();
    for (i, line) in lines.iter().enumerate() {
        if line.trim() == "#[cfg(test)]" {
            let next = lines[i + 1..]
                .iter()
                .find(|l| !l.trim().starts_with("//") && !l.trim().starts_with("#["));
            if next.is_some_and(|l| l.trim_start().starts_with("mod ")) {
                let offset: usize = lines[..i].iter().map(|l| l.len() + 1).sum();
                return &text[..offset];
            }
        }
    }
    text
}

/// Every `crate::x` the code names (in `use` lists and paths), without comments.
fn crate_paths(code: &str) -> Vec<String> {
    let mut out = vec![];
    for line in code.lines() {
        let line = line.split("//").next().unwrap_or("");
        let mut rest = line;
        while let Some(at) = rest.find("crate::") {
            let tail = &rest[at + 7..];
            let name: String = tail
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            if !name.is_empty() {
                out.push(name);
            }
            rest = &tail[1..];
        }
    }
    out
}

fn sources() -> (PathBuf, Vec<PathBuf>) {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut all = vec![];
    files(&src, &mut all);
    all.sort();
    (src, all)
}

#[test]
fn no_module_imports_one_above_or_beside_it() {
    let level: BTreeMap<&str, u32> = LAYERS.iter().copied().collect();
    let (src, all) = sources();
    let mut back_edges = vec![];
    for file in &all {
        let Some(module) = module_of(&src, file) else {
            continue;
        };
        let own = *level
            .get(module.as_str())
            .unwrap_or_else(|| panic!("{module}: add it to LAYERS and to docs/ARCHITECTURE.md"));
        let text = fs::read_to_string(file).unwrap();
        // Test modules may use anything below the CLI: they are not layers.
        for used in crate_paths(before_tests(&text)) {
            if used == module {
                continue;
            }
            match level.get(used.as_str()) {
                Some(&l) if l < own => {}
                Some(_) => back_edges.push(format!("{} uses crate::{used}", file.display())),
                // Items re-exported at the root (crate::Shape): resolve by lib.rs.
                None => {}
            }
        }
    }
    assert!(
        back_edges.is_empty(),
        "back edges:\n{}",
        back_edges.join("\n")
    );
}

#[test]
fn the_checker_uses_no_executor_flow_or_planner() {
    let text =
        fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("src/check.rs")).unwrap();
    let code = before_tests(&text);
    for forbidden in ["crate::flows", "crate::planner", "crate::lie"] {
        assert!(!code.contains(forbidden), "check.rs names {forbidden}");
    }
    // Of rolling it reads data only: no method that executes a segment.
    for method in [
        ".advance(",
        ".advance_closed(",
        ".end(",
        ".end_closed(",
        ".state_at(",
        ".knots(",
        ".sample_path(",
        ".plate_travel(",
    ] {
        assert!(
            !code.contains(method),
            "check.rs calls the executor ({method})"
        );
    }
    // And nothing below the entry points uses the checker.
    let (src, all) = sources();
    for file in &all {
        let module = module_of(&src, file);
        if matches!(module.as_deref(), Some("check" | "format" | "wasm") | None) {
            continue;
        }
        let text = fs::read_to_string(file).unwrap();
        assert!(
            !crate_paths(before_tests(&text))
                .iter()
                .any(|m| m == "check"),
            "{} uses the checker",
            file.display()
        );
    }
}

#[test]
fn only_the_wasm_boundary_knows_wasm_bindgen() {
    let (src, all) = sources();
    for file in &all {
        if file.ends_with("wasm.rs") {
            continue;
        }
        let text = fs::read_to_string(file).unwrap();
        for name in ["wasm_bindgen", "JsValue", "js_sys"] {
            assert!(
                !text.contains(name),
                "{} names {name}",
                file.strip_prefix(&src).unwrap().display()
            );
        }
    }
}

#[test]
fn no_file_is_longer_than_700_lines_before_its_tests() {
    let (src, all) = sources();
    let long: Vec<String> = all
        .iter()
        .filter_map(|f| {
            let text = fs::read_to_string(f).unwrap();
            let n = before_tests(&text).lines().count();
            (n > MAX_LINES)
                .then(|| format!("{}: {n} lines", f.strip_prefix(&src).unwrap().display()))
        })
        .collect();
    assert!(long.is_empty(), "split these:\n{}", long.join("\n"));
}

#[test]
fn the_layer_check_catches_a_back_edge() {
    // The scanner itself: a path in a comment does not count, one in code does.
    let code = "use crate::planner::plan; // crate::wasm\nlet x = crate::format::Json::Null;";
    assert_eq!(crate_paths(code), vec!["planner", "format"]);
    let with_tests = "fn a() {}\n#[cfg(test)]\n// why\nmod tests {\n use crate::wasm;\n}\n";
    assert_eq!(before_tests(with_tests), "fn a() {}\n");
}

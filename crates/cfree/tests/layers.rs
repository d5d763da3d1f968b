//! The crate's layering, checked from its sources: dependencies run one way
//! (`space` ← `sample`, `nn`, `collide`, `io` ← `local` ← `plan`, `kino` ← `scene`), and no two
//! sibling files of a module import each other (directly or round a longer cycle).
//!
//! A module may import only the modules of its own layer's allowance below; `error` and
//! `fastmath` are for everyone. A file's imports are read from its `use crate::…` / `crate::…`
//! paths and, for siblings, `super::…` paths, leaving out tests (test files and `#[cfg(test)]`
//! items may use any layer); `mod.rs` files are left out of the cycle check
//! (a parent re-exporting its children while the children import the parent's items is not a
//! cycle of ideas).

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// Which top-level modules each top-level module may import.
fn allowed() -> BTreeMap<&'static str, &'static [&'static str]> {
    BTreeMap::from([
        ("space", &[][..]),
        ("io", &[][..]),
        ("sample", &["space"][..]),
        ("nn", &["space"][..]),
        ("collide", &["space", "io"][..]),
        ("robot", &["space", "io", "collide"][..]),
        ("local", &["space", "sample", "nn", "collide", "io", "robot"][..]),
        ("plan", &["space", "sample", "nn", "collide", "io", "robot", "local"][..]),
        ("kino", &["space", "sample", "nn", "collide", "io", "local", "plan"][..]),
        ("scene", &["space", "sample", "nn", "collide", "io", "robot", "local", "plan", "kino"][..]),
        ("bench", &["space", "sample", "nn", "collide", "io", "robot", "local", "plan", "kino", "scene"][..]),
    ])
}

/// Modules anyone may import.
const SHARED: [&str; 3] = ["error", "fastmath", "names"];

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).expect("readable source folder") {
        let path = entry.expect("a directory entry").path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The code of a file without comments and string literals, so that a doc comment naming
/// `crate::plan` is not an import.
fn code_of(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let b = text.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'/' && b.get(i + 1) == Some(&b'/') {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if b[i] == b'/' && b.get(i + 1) == Some(&b'*') {
            i += 2;
            while i + 1 < b.len() && !(b[i] == b'*' && b[i + 1] == b'/') {
                i += 1;
            }
            i += 2;
        } else if b[i] == b'"' {
            i += 1;
            while i < b.len() && b[i] != b'"' {
                if b[i] == b'\\' {
                    i += 1;
                }
                i += 1;
            }
            i += 1;
            out.push_str("\"\"");
        } else {
            out.push(b[i] as char);
            i += 1;
        }
    }
    out
}

/// The code without its test items: whatever follows a `#[cfg(test)]` attribute up to the end
/// of that item (a `mod tests;` line, or a braced block). Tests may use any layer (a planner's
/// tests load a scene; collision tests draw random poses from an engine).
fn without_tests(code: &str) -> String {
    let mut out = String::with_capacity(code.len());
    let mut rest = code;
    while let Some(k) = rest.find("#[cfg(test)]") {
        out.push_str(&rest[..k]);
        let item = &rest[k..];
        let semi = item.find(';').unwrap_or(item.len());
        let brace = item.find('{').unwrap_or(item.len());
        if semi < brace {
            rest = &item[(semi + 1).min(item.len())..];
        } else {
            let mut depth = 0usize;
            let mut end = item.len();
            for (i, c) in item.char_indices().skip(brace) {
                match c {
                    '{' => depth += 1,
                    '}' => {
                        depth -= 1;
                        if depth == 0 {
                            end = i + 1;
                            break;
                        }
                    }
                    _ => {}
                }
            }
            rest = &item[end..];
        }
    }
    out.push_str(rest);
    out
}

/// Whether a file holds only tests (`tests.rs`, `*_tests.rs`, or a file in a `tests/` folder).
fn is_test_file(path: &Path) -> bool {
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("");
    stem == "tests" || stem.ends_with("_tests") || path.components().any(|c| c.as_os_str() == "tests")
}

/// The identifiers following each occurrence of `prefix` (e.g. `crate::` → `plan`), including
/// those inside a `crate::{a, b::c}` group.
fn names_after(code: &str, prefix: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let mut rest = code;
    while let Some(k) = rest.find(prefix) {
        let before = rest[..k].chars().next_back();
        rest = &rest[k + prefix.len()..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        if let Some(group) = rest.strip_prefix('{') {
            let end = group.find('}').unwrap_or(group.len());
            for item in group[..end].split(',') {
                let name: String =
                    item.trim().chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
                if !name.is_empty() {
                    out.insert(name);
                }
            }
        } else {
            let name: String = rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
            if !name.is_empty() {
                out.insert(name);
            }
        }
    }
    out
}

/// The top-level module a source file belongs to (`src/plan/ctx.rs` → `plan`).
fn top_module(path: &Path) -> Option<String> {
    let rel = path.strip_prefix(src()).ok()?;
    let first = rel.components().next()?.as_os_str().to_str()?;
    Some(first.trim_end_matches(".rs").to_string())
}

#[test]
fn no_module_imports_one_above_it() {
    let allowed = allowed();
    let mut files = vec![];
    rust_files(&src(), &mut files);
    let mut violations = vec![];
    let mut seen = BTreeSet::new();
    for path in &files {
        let Some(top) = top_module(path) else { continue };
        if top == "lib" || SHARED.contains(&top.as_str()) {
            continue;
        }
        let ok = allowed.get(top.as_str()).unwrap_or_else(|| {
            panic!(
                "module `{top}` ({}) has no place in the layering table of tests/layers.rs",
                path.display()
            )
        });
        seen.insert(top.clone());
        if is_test_file(path.strip_prefix(src()).unwrap_or(path)) {
            continue;
        }
        let code = without_tests(&code_of(&fs::read_to_string(path).expect("readable source")));
        for used in names_after(&code, "crate::") {
            let is_module = allowed.contains_key(used.as_str());
            if is_module && used != top && !ok.contains(&used.as_str()) {
                violations.push(format!("{} imports crate::{used}", path.display()));
            }
        }
    }
    assert!(seen.len() >= 8, "the check found only {seen:?}: is the source tree where it expects?");
    assert!(violations.is_empty(), "imports against the layering:\n{}", violations.join("\n"));
}

#[test]
fn sibling_files_have_no_import_cycles() {
    let mut files = vec![];
    rust_files(&src(), &mut files);
    // Per folder: file stem → the sibling stems it imports through `super::`.
    let mut folders: BTreeMap<PathBuf, BTreeMap<String, BTreeSet<String>>> = BTreeMap::new();
    for path in &files {
        let stem = path.file_stem().and_then(|s| s.to_str()).expect("a file name").to_string();
        if stem == "mod" || stem == "lib" || stem.ends_with("tests") {
            continue;
        }
        if is_test_file(path.strip_prefix(src()).unwrap_or(path)) {
            continue;
        }
        let folder = path.parent().expect("a parent").to_path_buf();
        let code = without_tests(&code_of(&fs::read_to_string(path).expect("readable source")));
        let mut uses = names_after(&code, "super::");
        // `crate::a::b` names sibling `b` of a file in folder `src/a`.
        if let Ok(rel) = folder.strip_prefix(src()) {
            let module: Vec<_> =
                rel.components().map(|c| c.as_os_str().to_string_lossy().into_owned()).collect();
            if !module.is_empty() {
                uses.extend(names_after(&code, &format!("crate::{}::", module.join("::"))));
            }
        }
        folders.entry(folder).or_default().insert(stem, uses);
    }
    let mut cycles = vec![];
    for (folder, graph) in &folders {
        // Keep only edges to siblings that exist as files.
        let edges: BTreeMap<&str, Vec<&str>> = graph
            .iter()
            .map(|(f, uses)| {
                (
                    f.as_str(),
                    uses.iter().filter(|u| *u != f && graph.contains_key(*u)).map(|u| u.as_str()).collect(),
                )
            })
            .collect();
        // Depth-first search for a back edge.
        fn visit<'a>(
            n: &'a str,
            edges: &BTreeMap<&'a str, Vec<&'a str>>,
            state: &mut BTreeMap<&'a str, u8>,
            stack: &mut Vec<&'a str>,
            found: &mut Vec<String>,
        ) {
            state.insert(n, 1);
            stack.push(n);
            for &m in &edges[n] {
                match state.get(m).copied().unwrap_or(0) {
                    0 => visit(m, edges, state, stack, found),
                    1 => {
                        let at = stack.iter().position(|&s| s == m).expect("on the stack");
                        found.push(format!("{} → {m}", stack[at..].join(" → ")));
                    }
                    _ => {}
                }
            }
            stack.pop();
            state.insert(n, 2);
        }
        let mut state = BTreeMap::new();
        for &n in edges.keys() {
            if !state.contains_key(n) {
                let mut found = vec![];
                visit(n, &edges, &mut state, &mut vec![], &mut found);
                for c in found {
                    cycles.push(format!("{}: {c}", folder.display()));
                }
            }
        }
    }
    assert!(cycles.is_empty(), "import cycles between sibling files:\n{}", cycles.join("\n"));
}

#[test]
fn the_checks_see_imports() {
    // The parser the checks rely on: groups, nested paths, and comments left out.
    let code = code_of("use crate::{plan::Ctx, space};\n// use crate::scene;\nlet x = crate::nn::count();");
    let got = names_after(&code, "crate::");
    assert_eq!(got, BTreeSet::from(["nn".to_string(), "plan".to_string(), "space".to_string()]));
    assert!(names_after(&code_of("let s = \"crate::scene\";"), "crate::").is_empty());
    let code = without_tests("use crate::a;\n#[cfg(test)]\nmod tests { use crate::b; fn f() {} }\n#[cfg(test)]\nmod more;\nuse crate::c;");
    assert_eq!(names_after(&code, "crate::"), BTreeSet::from(["a".to_string(), "c".to_string()]));
}

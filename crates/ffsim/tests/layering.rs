//! The layering of the library, checked over its source: every module may
//! name only the modules below it (DESIGN §2, CONVENTIONS "layers look down
//! only"). Above all, the flight software (`gnc`) names nothing of the truth
//! side — `dynamics`, `sensors`, `actuators`, `sim` — nor `scenario`: it
//! sees measurements and its own configuration only (docs/theory.md §8).
//!
//! The check reads every code line (comments excluded) of each module's
//! files for `crate::<module>` and fails on a module its layer may not name.
//! A `super::` path cannot leave a module's own folder without naming
//! `crate::`, except from a top-level file, which the check also covers.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Each top-level module and the modules it may name (itself implied).
const ALLOWED: &[(&str, &[&str])] = &[
    ("random", &[]),
    ("event_log", &[]),
    ("astro", &[]),
    ("env", &["astro"]),
    ("dynamics", &["astro", "env"]),
    ("gnc", &["astro", "env", "random", "event_log"]),
    ("sensors", &["astro", "env", "dynamics", "gnc", "random"]),
    ("actuators", &["astro", "env", "dynamics", "gnc", "random"]),
    ("scenario", &["astro", "env", "dynamics", "gnc", "sensors", "actuators", "random"]),
    ("sim", &["astro", "env", "dynamics", "gnc", "sensors", "actuators", "scenario", "random", "event_log"]),
    ("eval", &["astro", "env", "dynamics", "random"]),
];

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The code lines of `text`, numbered from 1, comments cut off.
fn code_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines().enumerate().filter_map(|(number, line)| {
        let code = line.trim_start();
        (!code.starts_with("//")).then(|| (number + 1, code.split("//").next().unwrap_or("")))
    })
}

/// The identifier at the start of `text`.
fn identifier(text: &str) -> String {
    text.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect()
}

/// The identifiers right after each `prefix` in `code`.
fn names_after(code: &str, prefix: &str) -> Vec<String> {
    code.match_indices(prefix).map(|(at, _)| identifier(&code[at + prefix.len()..])).collect()
}

/// The `crate::<name>` references on the code lines of `text`.
fn references(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for (number, code) in code_lines(text) {
        out.extend(names_after(code, "crate::").into_iter().map(|name| (number, name)));
        // `use crate::{a, b}` names several.
        if let Some(at) = code.find("crate::{") {
            let inner = &code[at + "crate::{".len()..];
            for part in inner.split([',', '}']) {
                let name = identifier(part.trim());
                if !name.is_empty() {
                    out.push((number, name));
                }
            }
        }
    }
    out
}

#[test]
fn layers_look_down_only() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let allowed: BTreeMap<&str, &[&str]> = ALLOWED.iter().copied().collect();
    let mut violations = Vec::new();
    let mut checked = 0;
    for (module, may_name) in &allowed {
        let mut paths = Vec::new();
        let folder = src.join(module);
        if folder.is_dir() {
            files(&folder, &mut paths);
        }
        let file = src.join(format!("{module}.rs"));
        if file.is_file() {
            paths.push(file);
        }
        assert!(!paths.is_empty(), "module {module} has no source");
        for path in paths {
            let text = std::fs::read_to_string(&path).unwrap();
            for (line, name) in references(&text) {
                checked += 1;
                if name != *module && !may_name.contains(&name.as_str()) && allowed.contains_key(name.as_str()) {
                    violations.push(format!("{}:{line}: {module} names crate::{name}", path.display()));
                }
            }
        }
    }
    assert!(checked > 100, "the check saw only {checked} references: is it reading the code?");
    assert!(violations.is_empty(), "layering broken:\n{}", violations.join("\n"));
}

/// Every top-level module of lib.rs is in the table (a new module must be
/// placed in the layering).
#[test]
fn every_module_has_a_layer() {
    let lib = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("src/lib.rs")).unwrap();
    for line in lib.lines() {
        if let Some(name) = line.strip_prefix("pub mod ").or_else(|| line.strip_prefix("mod ")) {
            let name = name.trim_end_matches(';');
            assert!(ALLOWED.iter().any(|(m, _)| *m == name), "lib.rs module {name} is not in the layering table");
        }
    }
}

/// The check catches a violation (it is not vacuous).
#[test]
fn the_check_sees_a_violation() {
    let found = references(
        "use crate::dynamics::formation::SpacecraftTruth;\n// crate::sim in a comment\nlet x = crate::sim::run;",
    );
    assert_eq!(found, vec![(1, "dynamics".to_string()), (3, "sim".to_string())]);
    assert_eq!(references("use crate::{astro, sim};").iter().filter(|(_, n)| n == "sim").count(), 1);
}

/// Inside the flight software, the same rule: the models at the bottom,
/// guidance, navigation and control on them, the configuration on those,
/// the flight software on top (docs/theory.md §8).
const GNC_ALLOWED: &[(&str, &[&str])] = &[
    ("model", &[]),
    ("measurement", &[]),
    ("command", &[]),
    ("guidance", &["model"]),
    ("nav", &["model", "measurement"]),
    ("control", &["model"]),
    ("config", &["model", "guidance", "control"]),
    ("flight_software", &["model", "measurement", "command", "guidance", "nav", "control", "config"]),
];

/// The `gnc` submodules named on the code lines of `text`, a file of module
/// path `module` (e.g. `["gnc", "guidance", "attitude"]`): `crate::gnc::x`
/// and `super::…::x` resolved against the path.
fn gnc_references(text: &str, module: &[String]) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for (number, code) in code_lines(text) {
        out.extend(names_after(code, "crate::gnc::").into_iter().map(|name| (number, name)));
        let mut rest = code;
        while let Some(at) = rest.find("super::") {
            // A whole chain super::super::…::name, not a tail of one.
            if at >= 2 && &rest[at - 2..at] == "::" {
                rest = &rest[at + 7..];
                continue;
            }
            let mut after = &rest[at..];
            let mut path: Vec<String> = module.to_vec();
            while let Some(tail) = after.strip_prefix("super::") {
                path.pop();
                after = tail;
            }
            let name = identifier(after);
            if path.len() == 1 && path[0] == "gnc" && !name.is_empty() {
                out.push((number, name));
            }
            rest = after;
        }
    }
    out
}

/// The module path of a file under `src/` (`mod.rs` is its folder's).
fn module_path(src: &Path, path: &Path) -> Vec<String> {
    let relative = path.strip_prefix(src).unwrap().with_extension("");
    let mut parts: Vec<String> = relative.iter().map(|p| p.to_string_lossy().into_owned()).collect();
    if parts.last().is_some_and(|p| p == "mod") {
        parts.pop();
    }
    parts
}

#[test]
fn the_flight_software_is_layered_inside() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let allowed: BTreeMap<&str, &[&str]> = GNC_ALLOWED.iter().copied().collect();
    let mut paths = Vec::new();
    files(&src.join("gnc"), &mut paths);
    let (mut checked, mut violations) = (0, Vec::new());
    for path in paths {
        let module = module_path(&src, &path);
        let Some(own) = module.get(1) else { continue };
        assert!(allowed.contains_key(own.as_str()), "gnc::{own} is not in the table");
        let text = std::fs::read_to_string(&path).unwrap();
        for (line, name) in gnc_references(&text, &module) {
            checked += 1;
            if name != *own && allowed.contains_key(name.as_str()) && !allowed[own.as_str()].contains(&name.as_str()) {
                violations.push(format!("{}:{line}: gnc::{own} names gnc::{name}", path.display()));
            }
        }
    }
    assert!(checked > 50, "the check saw only {checked} references");
    assert!(violations.is_empty(), "gnc layering broken:\n{}", violations.join("\n"));
    // And it sees one.
    let module: Vec<String> = ["gnc", "model", "sdc"].iter().map(|s| s.to_string()).collect();
    let planted = "use super::super::guidance::Guidance;\nuse crate::gnc::control::X;\nuse super::chief::C;";
    assert_eq!(gnc_references(planted, &module), vec![(1, "guidance".to_string()), (2, "control".to_string())]);
}

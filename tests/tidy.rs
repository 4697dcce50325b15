//! The habits, as tests (after rust-analyzer's `xtask/src/tidy.rs`): what nobody should
//! have to remember.
//!
//! - **Layers.** The crates' dependencies, read from `cargo metadata`, follow the layers of
//!   ARCHITECTURE.md's map: a crate's normal and build dependencies are in its own layer or
//!   below it, never above, and every workspace crate is on the map. Dev-dependencies may
//!   reach up (a benchmark may build its input with a higher crate, as skel-sim's `fk` bench
//!   imports CMU's skeleton), since no library links them.

use std::collections::HashMap;
use std::path::Path;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The crates on ARCHITECTURE.md's map, layer by layer, lowest first: in the map's first
/// `text` block, a line of its own with `│` separates two layers, an entry starts with
/// `crates/NAME` (or `src/` for the root package `skel`), and its description continues on
/// indented lines.
fn layers(architecture: &str) -> Vec<Vec<String>> {
    let block = architecture
        .split("```text")
        .nth(1)
        .and_then(|rest| rest.split("```").next())
        .expect("ARCHITECTURE.md has a ```text map");
    let mut layers: Vec<Vec<String>> = vec![Vec::new()];
    for line in block.lines() {
        let trimmed = line.trim();
        if trimmed == "│" {
            if !layers.last().expect("one layer").is_empty() {
                layers.push(Vec::new());
            }
            continue;
        }
        let first = trimmed.split_whitespace().next().unwrap_or("");
        let name = if let Some(name) = first.strip_prefix("crates/") {
            name.to_string()
        } else if first == "src/" && line.contains("(package `skel`)") {
            "skel".to_string()
        } else {
            continue;
        };
        layers.last_mut().expect("one layer").push(name);
    }
    layers.retain(|layer| !layer.is_empty());
    layers
}

/// Every workspace package's dependencies on other workspace packages, as `cargo metadata`
/// says.
fn workspace_dependencies() -> Dependencies {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let output = std::process::Command::new(cargo)
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
        ])
        .current_dir(ROOT)
        .output()
        .expect("cargo metadata runs");
    assert!(
        output.status.success(),
        "cargo metadata: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let metadata: serde_json::Value =
        serde_json::from_slice(&output.stdout).expect("cargo metadata's JSON");
    let packages = metadata["packages"].as_array().expect("packages");
    let members: Vec<String> = packages
        .iter()
        .map(|p| p["name"].as_str().expect("a name").to_string())
        .collect();
    packages
        .iter()
        .map(|p| {
            let deps = p["dependencies"]
                .as_array()
                .expect("dependencies")
                .iter()
                .filter_map(|d| {
                    let name = d["name"].as_str()?.to_string();
                    let kind = d["kind"].as_str().map(str::to_string);
                    members.contains(&name).then_some((name, kind))
                })
                .collect();
            (p["name"].as_str().expect("a name").to_string(), deps)
        })
        .collect()
}

/// Dependencies by package: `(name, kind)`, the kind `None` for a normal dependency.
type Dependencies = HashMap<String, Vec<(String, Option<String>)>>;

/// What breaks the layering: crates missing from the map or from the workspace, and normal
/// or build dependencies on a higher layer.
fn layering_problems(layers: &[Vec<String>], dependencies: &Dependencies) -> Vec<String> {
    let layer_of: HashMap<&str, usize> = layers
        .iter()
        .enumerate()
        .flat_map(|(i, layer)| layer.iter().map(move |name| (name.as_str(), i)))
        .collect();
    let mut problems = Vec::new();
    for name in dependencies.keys() {
        if !layer_of.contains_key(name.as_str()) {
            problems.push(format!("`{name}` is not on ARCHITECTURE.md's map"));
        }
    }
    for name in layer_of.keys() {
        if !dependencies.contains_key(*name) {
            problems.push(format!(
                "the map names `{name}`, which is no workspace crate"
            ));
        }
    }
    for (name, deps) in dependencies {
        let Some(&own) = layer_of.get(name.as_str()) else {
            continue;
        };
        for (dep, kind) in deps {
            match layer_of.get(dep.as_str()) {
                Some(&theirs) if theirs > own && kind.as_deref() != Some("dev") => problems.push(
                    format!("`{name}` (layer {own}) depends on `{dep}` (layer {theirs}), above it"),
                ),
                _ => {}
            }
        }
    }
    problems.sort();
    problems
}

#[test]
fn no_crate_depends_on_a_layer_above_it() {
    let architecture =
        std::fs::read_to_string(Path::new(ROOT).join("ARCHITECTURE.md")).expect("the map");
    let problems = layering_problems(&layers(&architecture), &workspace_dependencies());
    assert!(
        problems.is_empty(),
        "the crates' layering (ARCHITECTURE.md):\n{}",
        problems.join("\n")
    );
}

/// The check itself: a map is read into its layers, and a dependency upwards is caught
/// unless it is a dev-dependency.
#[test]
fn the_map_is_read_layer_by_layer_and_an_upward_dependency_caught() {
    let map = "intro\n```text\ngrammar/x\n    │\ncrates/a   the base\n           more about a\n    │\ncrates/b   one\ncrates/c   two\n    │\nsrc/  (package `skel`)  programs\n```\n";
    let read = layers(map);
    let names = |layer: &[&str]| layer.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    assert_eq!(
        read,
        vec![names(&["a"]), names(&["b", "c"]), names(&["skel"])]
    );
    let dep = |name: &str, kind: Option<&str>| (name.to_string(), kind.map(str::to_string));
    let mut deps: Dependencies = HashMap::new();
    deps.insert("a".into(), vec![dep("b", None), dep("skel", Some("dev"))]);
    deps.insert("b".into(), vec![dep("a", None), dep("c", Some("build"))]);
    deps.insert("c".into(), vec![]);
    deps.insert("skel".into(), vec![dep("a", None)]);
    deps.insert("d".into(), vec![]);
    assert_eq!(
        layering_problems(&read, &deps),
        vec![
            "`a` (layer 0) depends on `b` (layer 1), above it".to_string(),
            "`d` is not on ARCHITECTURE.md's map".to_string(),
        ]
    );
}

//! The layers are Cargo's dependency graph (ARCHITECTURE.md, "Crates"): checked here on the graph
//! itself, as `cargo metadata` resolves it for the two platforms the project builds for (the host
//! and wasm32, every feature on), so a dependency added in any `Cargo.toml` — for one target
//! only, behind a feature, or pulled in by another crate — fails this test. (The `compile_fail`
//! doc tests of `src/lib.rs` show the same from inside the core; a doc test passes on any error,
//! so they are not what guards the layering.)

use std::collections::{BTreeSet, HashMap};
use std::path::Path;
use std::process::Command;

use cargo_metadata::{CargoOpt, DependencyKind, Metadata, MetadataCommand, PackageId};

const CORE: &str = "rm501-teachbox";
const RENDER: &str = "rm501-render";
const WEB: &str = "rm501-web";
const CLI: &str = "rm501-cli";

/// What the browser and GPU layers bring; none of it may reach the core or the CLI.
const GPU_AND_BROWSER: [&str; 5] = [
    "wgpu",
    "web-sys",
    "js-sys",
    "wasm-bindgen",
    "wasm-bindgen-futures",
];

/// The graph of the whole workspace, resolved for the host and for wasm32.
struct Graph {
    metadata: Metadata,
    /// Package id → (package name, its dependencies: name, id, kinds).
    nodes: HashMap<PackageId, Vec<(String, PackageId, Vec<DependencyKind>)>>,
}

impl Graph {
    fn load() -> Self {
        let host = host_triple();
        let manifest = Path::new(env!("CARGO_MANIFEST_DIR")).join("../Cargo.toml");
        let metadata = MetadataCommand::new()
            .manifest_path(manifest)
            .features(CargoOpt::AllFeatures)
            .other_options(
                [
                    "--filter-platform",
                    host.as_str(),
                    "--filter-platform",
                    "wasm32-unknown-unknown",
                ]
                .map(String::from)
                .to_vec(),
            )
            .exec()
            .expect("cargo metadata of the workspace");
        let names: HashMap<PackageId, String> = metadata
            .packages
            .iter()
            .map(|p| (p.id.clone(), p.name.to_string()))
            .collect();
        let nodes = metadata
            .resolve
            .as_ref()
            .expect("cargo metadata resolves the workspace")
            .nodes
            .iter()
            .map(|node| {
                let deps = node
                    .deps
                    .iter()
                    .map(|dep| {
                        (
                            names[&dep.pkg].clone(),
                            dep.pkg.clone(),
                            dep.dep_kinds.iter().map(|k| k.kind).collect(),
                        )
                    })
                    .collect();
                (node.id.clone(), deps)
            })
            .collect();
        Self { metadata, nodes }
    }

    fn id(&self, name: &str) -> PackageId {
        self.metadata
            .workspace_packages()
            .into_iter()
            .find(|p| p.name.as_str() == name)
            .unwrap_or_else(|| panic!("{name} is a workspace member"))
            .id
            .clone()
    }

    /// The direct dependencies of workspace package `name` of `kind`.
    fn direct(&self, name: &str, kind: DependencyKind) -> BTreeSet<String> {
        self.nodes[&self.id(name)]
            .iter()
            .filter(|(_, _, kinds)| kinds.contains(&kind))
            .map(|(dep, _, _)| dep.clone())
            .collect()
    }

    /// Every package that workspace package `name` is built with (normal and build dependencies,
    /// transitively; dev-dependencies are its tests', not its own).
    fn closure(&self, name: &str) -> BTreeSet<String> {
        let mut seen = BTreeSet::new();
        let mut names = BTreeSet::new();
        let mut todo = vec![self.id(name)];
        while let Some(id) = todo.pop() {
            for (dep, dep_id, kinds) in &self.nodes[&id] {
                let built_with = kinds
                    .iter()
                    .any(|k| matches!(k, DependencyKind::Normal | DependencyKind::Build));
                if built_with && seen.insert(dep_id.clone()) {
                    names.insert(dep.clone());
                    todo.push(dep_id.clone());
                }
            }
        }
        names
    }
}

fn host_triple() -> String {
    let rustc = std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into());
    let out = Command::new(rustc).arg("-vV").output().expect("rustc -vV");
    String::from_utf8(out.stdout)
        .expect("utf-8")
        .lines()
        .find_map(|l| l.strip_prefix("host: ").map(str::to_owned))
        .expect("rustc -vV names the host")
}

#[track_caller]
fn assert_none_of(graph: &Graph, name: &str, forbidden: &[&str]) {
    let closure = graph.closure(name);
    let found: Vec<&&str> = forbidden.iter().filter(|f| closure.contains(**f)).collect();
    assert!(
        found.is_empty(),
        "{name} depends on {found:?} (its dependencies: {closure:?})"
    );
}

#[test]
fn the_core_depends_on_glam_serde_and_serde_json_only() {
    let graph = Graph::load();
    assert_eq!(
        graph.direct(CORE, DependencyKind::Normal),
        ["glam", "serde", "serde_json"].map(String::from).into(),
        "the core's own dependencies"
    );
    assert!(graph.direct(CORE, DependencyKind::Build).is_empty());
    let mut forbidden = vec![RENDER, WEB, CLI, "clap"];
    forbidden.extend(GPU_AND_BROWSER);
    assert_none_of(&graph, CORE, &forbidden);
    // Its tests may not reach up the layers either (a dev-dependency on the renderer would let
    // a core test draw).
    let dev = graph.direct(CORE, DependencyKind::Development);
    for layer in [RENDER, WEB, CLI, "wgpu", "web-sys", "clap"] {
        assert!(
            !dev.contains(layer),
            "the core's tests depend on {layer}: {dev:?}"
        );
    }
}

#[test]
fn the_renderer_depends_on_the_core_and_not_on_the_web_adapter() {
    let graph = Graph::load();
    let direct = graph.direct(RENDER, DependencyKind::Normal);
    assert!(
        direct.contains(CORE) && direct.contains("wgpu"),
        "{direct:?}"
    );
    // wgpu's WebGPU backend brings web-sys in wasm32; the renderer itself does not touch the page.
    assert!(!direct.contains("web-sys"), "{direct:?}");
    assert_none_of(&graph, RENDER, &[WEB, CLI, "clap"]);
}

#[test]
fn the_web_adapter_sits_on_the_core_and_the_renderer() {
    let graph = Graph::load();
    let direct = graph.direct(WEB, DependencyKind::Normal);
    for dep in [CORE, RENDER, "wasm-bindgen", "web-sys"] {
        assert!(direct.contains(dep), "{WEB} lacks {dep}: {direct:?}");
    }
    assert_none_of(&graph, WEB, &[CLI, "clap"]);
}

#[test]
fn the_cli_depends_on_the_core_and_not_on_the_renderer_or_the_browser() {
    let graph = Graph::load();
    let direct = graph.direct(CLI, DependencyKind::Normal);
    assert!(
        direct.contains(CORE) && direct.contains("clap"),
        "{direct:?}"
    );
    let mut forbidden = vec![RENDER, WEB];
    forbidden.extend(GPU_AND_BROWSER);
    assert_none_of(&graph, CLI, &forbidden);
}

#[test]
fn the_benchmarks_sit_on_the_core_alone_and_nothing_depends_on_them() {
    const BENCH: &str = "rm501-bench";
    let graph = Graph::load();
    let mut forbidden = vec![RENDER, WEB, CLI];
    forbidden.extend(GPU_AND_BROWSER);
    assert_none_of(&graph, BENCH, &forbidden);
    for package in [CORE, RENDER, WEB, CLI] {
        for kind in [DependencyKind::Normal, DependencyKind::Development] {
            let direct = graph.direct(package, kind);
            for heavy in [BENCH, "criterion", "k"] {
                assert!(
                    !direct.contains(heavy),
                    "{package} depends on {heavy} ({kind:?}): every test build would compile it"
                );
            }
        }
    }
}

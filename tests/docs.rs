//! The design notes and the mutant page name what the code has: every
//! crate of the workspace, every registered check, bending discretisation,
//! membrane law, lattice interaction and minimiser (docs/design.md), every
//! mutant (docs/mutants.md). A registration added without its line in the
//! docs — or a doc page that lost a name — fails here.

use latcon::minimise::Method;
use latcon_checks::registry::CheckKind;
use latcon_fem::{BendingDiscretisation, StretchingLaw};
use latcon_lattice::LatticeBending;
use latcon_scene::mutant::Mutant;

fn read(path: &str) -> String {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    std::fs::read_to_string(root.join(path)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Every `name = "…"` of the workspace's member manifests.
fn crate_names() -> Vec<String> {
    let root = read("Cargo.toml");
    let members: toml::Value = toml::from_str(&root).unwrap();
    let members = members["workspace"]["members"].as_array().unwrap();
    members
        .iter()
        .map(|m| {
            let dir = m.as_str().unwrap();
            let manifest = if dir == "." {
                root.clone()
            } else {
                read(&format!("{dir}/Cargo.toml"))
            };
            let v: toml::Value = toml::from_str(&manifest).unwrap();
            v["package"]["name"].as_str().unwrap().to_string()
        })
        .collect()
}

#[test]
fn the_design_notes_name_every_crate_and_registered_variant() {
    let design = read("docs/design.md");
    let mut missing = Vec::new();
    let mut need = |what: &str, name: &str| {
        if !design.contains(&format!("`{name}`")) && !design.contains(name) {
            missing.push(format!("{what} {name}"));
        }
    };
    let crates = crate_names();
    assert!(crates.len() >= 10, "{crates:?}");
    for c in &crates {
        need("crate", c);
    }
    for k in CheckKind::ALL {
        need("check", k.as_str());
    }
    for b in BendingDiscretisation::ALL {
        need("bending discretisation", b.name());
    }
    for l in StretchingLaw::ALL {
        need("membrane law", l.name());
    }
    for b in LatticeBending::ALL {
        need("lattice interaction", b.name());
    }
    for m in Method::ALL {
        need("minimiser", m.as_str());
    }
    assert!(
        missing.is_empty(),
        "docs/design.md does not name: {missing:?}"
    );
}

#[test]
fn the_mutant_page_names_every_mutant() {
    let page = read("docs/mutants.md");
    let missing: Vec<&str> = Mutant::ALL
        .iter()
        .map(|m| m.name())
        .filter(|n| !page.contains(&format!("`{n}`")))
        .collect();
    assert!(
        missing.is_empty(),
        "docs/mutants.md does not name: {missing:?}"
    );
}

//! The study's sweeps at each size (`quick`, `default`, `full`).
//!
//! Lives here: [`StudySize`], [`StudySweep`] (one sweep of the built-in
//! `mobius` scene: its role, axes, minimiser and budget), [`Plan`] and
//! [`plan`] (the list per size). Every sweep writes its final states
//! (`--states`), so shapes can be compared and fields drawn.
//!
//! | sweep | quick | default | full |
//! |---|---|---|---|
//! | `main`: lattice, Sadowsky-type start, Newton | `a ∈ {π, 2π}`, `k ∈ {1e-6, 1e-3, 1e-1}`, `m = 4` | paper grid (37), `m = 8` | paper grid, `m = 8, 16` |
//! | `paper-resolution`: lattice, Sadowsky-type start, Newton | – | paper grid, `m` per `a` with `N_l > 173` ([`Resolution::Converged`]: `m = 64, 32, 16, 12, 8`) | same |
//! | `twisted`: lattice, twisted-annulus start, Newton | `a = 2π`, `k ∈ {1e-3, 1e-1}`, `m = 4` | reduced grid (12), `m = 8` | paper grid, `m = 8, 16` |
//! | `continuum`: both continuum models (StVK), Newton | quick `main` axes, Sadowsky | reduced grid, `m = 8`, Sadowsky | paper grid, `m = 8, 16`, both starts |
//! | `convergence`: lattice, Sadowsky, Newton | `a = π`, `k = 1e-3`, `m = 4, 8, 12` | `a = 4π`, `k ∈ {1e-6, 1e-3, 1e-1}`, `m = 8, 16, 24, 32, 40` (`N_l = 87 … 435`) | same |
//! | `speed-<cg, fire, lbfgs>` | `a = π`, `k = 1e-3`, `m = 4, 8` | `a = 4π`, three `k`, `m = 8, 16` | `m = 8, 16, 24` |
//! | `failures-<cg, fire, lbfgs>` (no history) | `main` axes | paper grid, `m = 8` | paper grid, `m = 8` |
//!
//! The paper's claims rest on `paper-resolution` where it exists (the
//! paper's results are for `173 < N_l < 347`, SI §2); at `quick` they rest
//! on `main` and are inconclusive at that resolution
//! ([`crate::claims::resolution`]).
//!
//! Newton's points of the speed study are the convergence sweep's runs on
//! every mesh but the finest (the reference), and Newton's failure map is the `main` sweep
//! at its first `m`. Iteration budgets of the gradient methods: quick
//! 2000, default 10 000, full 50 000 (Newton: the scene default, 2000).
//! At `a = 4π` the meshes `m = 8, 16, 24, 32, 40` have `N_l = 87, 174,
//! 261, 348, 435` and the same realised `a = 87/(4√3)` (at `a = π`,
//! `m = 4, 8, 12`: `N_l = 11, 22, 33`, also one realised `a`).

use crate::sweep::grid::{
    CustomAxes, GridChoice, ModelChoice, Resolution, StartChoice, SweepOptions, MODELS, STARTS,
};

/// How much of the study to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StudySize {
    /// Tiny bands (`m = 4`), a few `k` and `a`: for tests and `--quick`.
    Quick,
    /// The paper grid at `m = 8` plus reduced continuum, start, convergence
    /// and speed studies: the default report.
    Default,
    /// The paper grid at `m = 8` and `16`, three models, two starts, the
    /// full convergence and speed studies: `latcon report --full`.
    Full,
}

impl StudySize {
    pub fn as_str(self) -> &'static str {
        match self {
            StudySize::Quick => "quick",
            StudySize::Default => "default",
            StudySize::Full => "full",
        }
    }

    /// Iteration budget of the gradient methods (CG, FIRE, L-BFGS).
    pub fn gradient_budget(self) -> usize {
        match self {
            StudySize::Quick => 2000,
            StudySize::Default => 10_000,
            StudySize::Full => 50_000,
        }
    }
}

/// What a sweep is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    Main,
    /// The main sweep's grid at the paper's resolution (the claims').
    PaperResolution,
    Twisted,
    Continuum,
    Convergence,
    Speed,
    Failures,
}

/// One sweep of the study.
#[derive(Debug, Clone)]
pub struct StudySweep {
    /// Directory name under `sweeps/` and the rows' `sweep` tag.
    pub key: String,
    pub role: Role,
    pub method: String,
    /// Iteration budget (`None`: the scene's default).
    pub budget: Option<usize>,
    pub options: SweepOptions,
}

/// The whole study at one size.
#[derive(Debug, Clone)]
pub struct Plan {
    pub size: StudySize,
    pub sweeps: Vec<StudySweep>,
    /// `a/π` of the convergence and speed studies.
    pub convergence_a: u32,
    /// `k` of the speed study.
    pub speed_k: Vec<f64>,
    /// Rows of the speed study.
    pub speed_rows: Vec<usize>,
    /// Gradient methods compared with Newton.
    pub gradient_methods: Vec<String>,
}

/// The key of the paper-resolution sweep (the claims' rows where it runs).
pub const PAPER_RESOLUTION: &str = "paper-resolution";

/// The gradient methods, in the order the report lists them.
pub const GRADIENT_METHODS: [&str; 3] = ["lbfgs", "fire", "cg"];

fn options(
    models: &[ModelChoice],
    starts: &[StartChoice],
    grid: GridChoice,
    resolution: Resolution,
    custom: Option<CustomAxes>,
    base: Vec<String>,
) -> SweepOptions {
    SweepOptions {
        grid,
        resolution,
        models: models.to_vec(),
        starts: starts.to_vec(),
        continuation: false,
        base_overrides: base,
        custom,
        mutant: None,
    }
}

fn custom(name: &str, pairs: Vec<(f64, u32)>, rows: Vec<usize>) -> Option<CustomAxes> {
    Some(CustomAxes {
        name: name.into(),
        pairs,
        rows,
    })
}

/// The study's sweeps at `size` (module docs).
pub fn plan(size: StudySize) -> Plan {
    let lattice = &MODELS[..1];
    let continuum = &MODELS[1..];
    let sadowsky = &STARTS[..1];
    let twisted = &STARTS[1..];
    let budget = size.gradient_budget();
    let (conv_a, conv_k, conv_rows, speed_rows): (u32, Vec<f64>, Vec<usize>, Vec<usize>) =
        match size {
            StudySize::Quick => (1, vec![1e-3], vec![4, 8, 12], vec![4, 8]),
            StudySize::Default => (
                4,
                vec![1e-6, 1e-3, 1e-1],
                vec![8, 16, 24, 32, 40],
                vec![8, 16],
            ),
            StudySize::Full => (
                4,
                vec![1e-6, 1e-3, 1e-1],
                vec![8, 16, 24, 32, 40],
                vec![8, 16, 24],
            ),
        };
    let quick_pairs: Vec<(f64, u32)> = [1, 2]
        .iter()
        .flat_map(|&a| [1e-6, 1e-3, 1e-1].map(|k| (k, a)))
        .collect();
    // (grid, custom axes) of the main grid, its rows, and the reduced subset
    let main_axes = |name: &str| match size {
        StudySize::Quick => (
            GridChoice::Quick,
            custom(name, quick_pairs.clone(), vec![4]),
        ),
        StudySize::Default => (GridChoice::Paper, None),
        StudySize::Full => (GridChoice::Paper, None),
    };
    let main_resolution = match size {
        StudySize::Full => Resolution::Both,
        _ => Resolution::Paper,
    };
    let sub_axes = |name: &str| match size {
        StudySize::Quick => (
            GridChoice::Quick,
            custom(name, vec![(1e-3, 2), (1e-1, 2)], vec![4]),
        ),
        StudySize::Default => (GridChoice::Reduced, None),
        StudySize::Full => (GridChoice::Paper, None),
    };
    let mut sweeps = Vec::new();
    let mut add =
        |key: &str, role: Role, method: &str, budget: Option<usize>, options: SweepOptions| {
            sweeps.push(StudySweep {
                key: key.into(),
                role,
                method: method.into(),
                budget,
                options,
            })
        };
    let (g, c) = main_axes("study-main");
    add(
        "main",
        Role::Main,
        "newton",
        None,
        options(lattice, sadowsky, g, main_resolution, c, vec![]),
    );
    if size != StudySize::Quick {
        add(
            PAPER_RESOLUTION,
            Role::PaperResolution,
            "newton",
            None,
            options(
                lattice,
                sadowsky,
                GridChoice::Paper,
                Resolution::Converged,
                None,
                vec![],
            ),
        );
    }
    let (g, c) = sub_axes("study-twisted");
    add(
        "twisted",
        Role::Twisted,
        "newton",
        None,
        options(lattice, twisted, g, main_resolution, c, vec![]),
    );
    let (g, c) = match size {
        StudySize::Quick => main_axes("study-continuum"),
        _ => sub_axes("study-continuum"),
    };
    let starts = if size == StudySize::Full {
        STARTS
    } else {
        sadowsky
    };
    add(
        "continuum",
        Role::Continuum,
        "newton",
        None,
        options(continuum, starts, g, main_resolution, c, vec![]),
    );
    let conv_pairs: Vec<(f64, u32)> = conv_k.iter().map(|&k| (k, conv_a)).collect();
    add(
        "convergence",
        Role::Convergence,
        "newton",
        None,
        options(
            lattice,
            sadowsky,
            GridChoice::Quick,
            Resolution::Paper,
            custom("study-convergence", conv_pairs.clone(), conv_rows),
            vec![],
        ),
    );
    for method in GRADIENT_METHODS {
        add(
            &format!("speed-{method}"),
            Role::Speed,
            method,
            Some(budget),
            options(
                lattice,
                sadowsky,
                GridChoice::Quick,
                Resolution::Paper,
                custom("study-speed", conv_pairs.clone(), speed_rows.clone()),
                vec![
                    format!("method={method}"),
                    format!("max_iterations={budget}"),
                ],
            ),
        );
    }
    for method in GRADIENT_METHODS {
        let (g, c) = main_axes("study-failures");
        let c = c.map(|mut c| {
            c.rows.truncate(1);
            c
        });
        add(
            &format!("failures-{method}"),
            Role::Failures,
            method,
            Some(budget),
            options(
                lattice,
                sadowsky,
                g,
                Resolution::Paper,
                c,
                vec![
                    format!("method={method}"),
                    format!("max_iterations={budget}"),
                    "output.history=false".into(),
                ],
            ),
        );
    }
    Plan {
        size,
        sweeps,
        convergence_a: conv_a,
        speed_k: conv_k,
        speed_rows,
        gradient_methods: GRADIENT_METHODS.iter().map(|s| s.to_string()).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::Sweep;

    #[test]
    fn every_size_builds_valid_sweeps() {
        for size in [StudySize::Quick, StudySize::Default, StudySize::Full] {
            let p = plan(size);
            let keys: Vec<&str> = p.sweeps.iter().map(|s| s.key.as_str()).collect();
            let resolved: &[&str] = if size == StudySize::Quick {
                &[]
            } else {
                &["paper-resolution"]
            };
            let keys: Vec<&str> = keys.into_iter().filter(|k| !resolved.contains(k)).collect();
            assert_eq!(
                p.sweeps
                    .iter()
                    .filter(|s| s.role == Role::PaperResolution)
                    .count(),
                resolved.len()
            );
            assert_eq!(
                keys,
                [
                    "main",
                    "twisted",
                    "continuum",
                    "convergence",
                    "speed-lbfgs",
                    "speed-fire",
                    "speed-cg",
                    "failures-lbfgs",
                    "failures-fire",
                    "failures-cg"
                ]
            );
            for s in &p.sweeps {
                let sw = Sweep::build("mobius", s.options.clone())
                    .unwrap_or_else(|e| panic!("{} {}: {e}", size.as_str(), s.key));
                for c in &sw.cases {
                    assert_eq!(c.scene.minimiser.method_name(), s.method, "{}", c.id);
                    assert_eq!(c.scene.minimiser.max_iterations, s.budget, "{}", c.id);
                }
                if s.role == Role::Failures {
                    assert!(sw.cases.iter().all(|c| !c.scene.output.history));
                }
            }
            let count = |key: &str| {
                let s = p.sweeps.iter().find(|s| s.key == key).unwrap();
                Sweep::build("mobius", s.options.clone())
                    .unwrap()
                    .cases
                    .len()
            };
            match size {
                StudySize::Quick => {
                    assert_eq!(count("main"), 6);
                    assert_eq!(count("convergence"), 3);
                    assert_eq!(count("failures-cg"), 6);
                }
                StudySize::Default => {
                    assert_eq!(count("main"), 37);
                    assert_eq!(count("paper-resolution"), 37);
                    assert_eq!(count("twisted"), 12);
                    assert_eq!(count("continuum"), 24);
                    assert_eq!(count("convergence"), 15);
                    assert_eq!(count("speed-cg"), 6);
                    assert_eq!(count("failures-fire"), 37);
                }
                StudySize::Full => {
                    assert_eq!(count("main"), 74);
                    assert_eq!(count("continuum"), 37 * 2 * 2 * 2);
                    assert_eq!(count("convergence"), 15);
                }
            }
        }
    }

    /// The paper-resolution bands against hand values: `m` the fewest even
    /// rows with `N_l = round(a√3m/2) > 173` (π: m = 62 gives 168.7 → 169,
    /// 64 gives 174.1; 6π: m = 10 gives 163.2, 12 gives 195.9 → 196).
    /// Fails for odd `m` (6π would take 11: 179.6) and for the grid's own
    /// rows (m = 8 everywhere). (`≥ 173` instead of `> 173` gives the same
    /// rows on this grid; the claims' side of that boundary is tested in
    /// `claims::resolution`.)
    #[test]
    fn the_paper_resolution_sweep_has_the_fewest_rows_with_n_l_above_173() {
        let p = plan(StudySize::Default);
        let s = p
            .sweeps
            .iter()
            .find(|s| s.role == Role::PaperResolution)
            .unwrap();
        let sw = Sweep::build("mobius", s.options.clone()).unwrap();
        let expected = [
            (1u32, 64usize, 174usize),
            (2, 32, 174),
            (4, 16, 174),
            (6, 12, 196),
            (8, 8, 174),
        ];
        for c in &sw.cases {
            let (_, m, n_l) = expected
                .iter()
                .find(|e| e.0 == c.axes.a_pi)
                .copied()
                .unwrap();
            assert_eq!(c.axes.m, m, "{}", c.id);
            let size =
                latcon::mesh::StripSize::from_aspect_ratio(c.axes.a_requested, m, 1.0).unwrap();
            assert_eq!(size.per_row, n_l, "{}", c.id);
        }
        let at = |a| sw.cases.iter().filter(|c| c.axes.a_pi == a).count();
        assert_eq!([at(1), at(2), at(4), at(6), at(8)], [9, 7, 7, 7, 7]);
    }

    #[test]
    fn convergence_meshes_keep_the_realised_aspect_ratio() {
        for (a_pi, rows) in [(4u32, vec![8usize, 16, 24, 32, 40]), (1, vec![4, 8, 12])] {
            let a: Vec<f64> = rows
                .iter()
                .map(|&m| {
                    latcon::mesh::StripSize::from_aspect_ratio(
                        a_pi as f64 * std::f64::consts::PI,
                        m,
                        1.0,
                    )
                    .unwrap()
                    .aspect_ratio
                })
                .collect();
            for x in &a {
                assert!((x / a[0] - 1.0).abs() < 1e-12, "{a:?}");
            }
        }
    }
}

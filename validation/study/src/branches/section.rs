//! The report section `Möbius bands: branches in k` ([`branches_section`])
//! and what each branch shows ([`Findings`], [`findings`], [`sentence`]),
//! computed from the branch's own points and the driver's events:
//!
//! * **turns**: points where `k` reverses direction along the branch (a
//!   fold the points themselves show);
//! * **index changes** between consecutive points with both indices known;
//! * the driver's folds and bifurcations, and whether they account for
//!   the turns and index changes (a turn or index change without an event
//!   between the same points is reported as *not reported by the driver*);
//! * **collapse**: where the self-intersection count leaves or reaches 0.

use latcon::minimise::EventKind;

use super::{BandBranch, BandState, Direction};
use crate::cases::{a_label, k_label};
use latcon_report::charts::{Axis, ChartSpec, LineChart, Series};
use latcon_report::{Block, ChartRef, Datum, Section, Table};

/// What one branch shows (module docs).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Findings {
    /// `k` of the last point.
    pub last_k: Option<f64>,
    /// Smallest and largest known Morse index.
    pub index_range: Option<(usize, usize)>,
    /// Points without an index.
    pub index_unknown: usize,
    /// `(after, k_before, k_after, index_before, index_after)`.
    pub index_changes: Vec<(usize, f64, f64, usize, usize)>,
    /// `(point, k)` where `k` reverses.
    pub turns: Vec<(usize, f64)>,
    /// The driver's located folds and bifurcations (`after`, `k`).
    pub folds: Vec<(usize, f64)>,
    pub bifurcations: Vec<(usize, f64)>,
    /// Turns with no fold event within one point of them.
    pub unreported_turns: usize,
    /// Index changes with no event between the same points.
    pub unreported_index_changes: usize,
    /// `(k_before, k_after, collapsed_after)` where the shape starts or
    /// stops self-intersecting.
    pub collapse_changes: Vec<(f64, f64, bool)>,
    pub collapsed_at_start: bool,
    /// The smallest lowest non-rigid eigenvalue and its `k`.
    pub lowest_eigenvalue: Option<(f64, f64)>,
}

/// [`Findings`] of `b` (module docs).
pub fn findings(b: &BandBranch) -> Findings {
    let p = &b.points;
    let mut f = Findings {
        last_k: p.last().map(|q| q.k),
        collapsed_at_start: p.first().is_some_and(|q| q.self_intersections > 0),
        ..Default::default()
    };
    let known: Vec<usize> = p.iter().filter_map(|q| q.morse_index).collect();
    f.index_unknown = p.len() - known.len();
    f.index_range = known
        .iter()
        .min()
        .zip(known.iter().max())
        .map(|(a, b)| (*a, *b));
    for e in &b.events {
        match e.kind {
            EventKind::Fold => f.folds.push((e.after, e.k)),
            EventKind::Bifurcation => f.bifurcations.push((e.after, e.k)),
        }
    }
    for (i, w) in p.windows(2).enumerate() {
        if let (Some(m), Some(n)) = (w[0].morse_index, w[1].morse_index) {
            if m != n {
                f.index_changes.push((i, w[0].k, w[1].k, m, n));
            }
        }
        let (c0, c1) = (w[0].self_intersections > 0, w[1].self_intersections > 0);
        if c0 != c1 {
            f.collapse_changes.push((w[0].k, w[1].k, c1));
        }
    }
    for (i, w) in p.windows(3).enumerate() {
        let (d0, d1) = (w[1].k - w[0].k, w[2].k - w[1].k);
        if d0 * d1 < 0.0 {
            f.turns.push((i + 1, w[1].k));
        }
    }
    // a fold between points j and j+1 shows as a turn at j or j+1
    f.unreported_turns = f
        .turns
        .iter()
        .filter(|(t, _)| !f.folds.iter().any(|(a, _)| *a == *t || *a + 1 == *t))
        .count();
    f.unreported_index_changes = f
        .index_changes
        .iter()
        .filter(|c| !b.events.iter().any(|e| e.after == c.0))
        .count();
    f.lowest_eigenvalue = p
        .iter()
        .filter_map(|q| q.eigenvalues.first().map(|&l| (l, q.k)))
        .min_by(|a, b| a.0.total_cmp(&b.0));
    f
}

fn ks(v: &[(usize, f64)]) -> String {
    v.iter()
        .map(|(_, k)| format!("{k:.4e}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A label of the branch: `a = π, up from newton at k = 1e-2`.
pub fn label(b: &BandBranch) -> String {
    format!(
        "a = {}, {} from {} at k = {}",
        a_label(b.a_pi),
        b.direction.as_str(),
        b.start_method,
        k_label(b.start_k)
    )
}

/// What the branch shows, in words, from [`findings`] alone.
pub fn sentence(b: &BandBranch) -> String {
    if let Some(e) = &b.error {
        return format!("{}: not followed ({e})", label(b));
    }
    let f = findings(b);
    let mut parts = vec![format!(
        "{} points, {:.1} s, {}",
        b.points.len(),
        b.wall_time,
        b.stop
    )];
    parts.push(match (f.index_range, f.index_unknown) {
        (Some((lo, hi)), 0) if lo == hi => format!("Morse index {lo} at every point"),
        (Some((lo, hi)), u) => format!(
            "Morse index {lo}–{hi}{}",
            if u > 0 {
                format!(" ({u} points without an index)")
            } else {
                String::new()
            }
        ),
        (None, _) => "no Morse index known".into(),
    });
    for &(_, k0, k1, m, n) in &f.index_changes {
        parts.push(format!("index {m} → {n} between k = {k0:.4e} and {k1:.4e}"));
    }
    if f.folds.is_empty() && f.bifurcations.is_empty() {
        parts.push("no fold or bifurcation".into());
    }
    if !f.folds.is_empty() {
        parts.push(format!("fold at k = {}", ks(&f.folds)));
    }
    if !f.bifurcations.is_empty() {
        parts.push(format!("bifurcation at k = {}", ks(&f.bifurcations)));
    }
    if f.unreported_turns > 0 {
        parts.push(format!(
            "k turns back at {} point(s) (k = {}) with no fold reported there",
            f.unreported_turns,
            ks(&f.turns)
        ));
    }
    if f.unreported_index_changes > 0 {
        parts.push(format!(
            "{} index change(s) not reported as an event",
            f.unreported_index_changes
        ));
    }
    let start = if f.collapsed_at_start {
        "starts self-intersecting"
    } else {
        "starts non-collapsed"
    };
    if f.collapse_changes.is_empty() {
        parts.push(format!(
            "{} throughout",
            if f.collapsed_at_start {
                "self-intersecting"
            } else {
                "non-collapsed"
            }
        ));
    } else {
        parts.push(start.into());
        for &(k0, k1, now) in &f.collapse_changes {
            parts.push(format!(
                "{} between k = {k0:.4e} and {k1:.4e} (no contact in the lattice: the band passes through itself)",
                if now {
                    "becomes self-intersecting"
                } else {
                    "stops self-intersecting"
                }
            ));
        }
    }
    if let Some((l, k)) = f.lowest_eigenvalue {
        parts.push(format!(
            "smallest lowest non-rigid eigenvalue {l:.3e} at k = {k:.4e}"
        ));
    }
    format!("{}: {}", label(b), parts.join("; "))
}

fn series_name(b: &BandBranch) -> String {
    format!(
        "a = {} {}",
        a_label(b.a_pi),
        match b.direction {
            Direction::Up => "↑",
            Direction::Down => "↓",
        }
    )
}

/// Ψ against k and the lowest non-rigid eigenvalue against k, one series
/// per branch, log axes.
pub fn charts(branches: &[BandBranch]) -> [LineChart; 2] {
    let m = branches.first().map_or(0, |b| b.m);
    let mut psi = LineChart::new(
        format!("Ψ along the branches in k (lattice, m = {m})"),
        "stretchability k",
        "Ψ",
    );
    psi.x = Axis::log("stretchability k");
    psi.y = Axis::log("Ψ");
    let mut low = LineChart::new(
        format!("Lowest non-rigid eigenvalue of H along the branches (m = {m}; non-positive values are in the table, not drawn)"),
        "stretchability k",
        "λ₁ (non-rigid)",
    );
    low.x = Axis::log("stretchability k");
    low.y = Axis::log("λ₁ (non-rigid)");
    for b in branches.iter().filter(|b| !b.points.is_empty()) {
        let k: Vec<f64> = b.points.iter().map(|q| q.k).collect();
        psi.series.push(Series::new(
            series_name(b),
            k.clone(),
            b.points.iter().map(|q| q.psi).collect(),
        ));
        let (kx, l): (Vec<f64>, Vec<f64>) = b
            .points
            .iter()
            .filter_map(|q| q.eigenvalues.first().map(|&l| (q.k, l)))
            .filter(|(_, l)| *l > 0.0)
            .unzip();
        low.series.push(Series::new(series_name(b), kx, l));
    }
    [psi, low]
}

fn index_datum(i: Option<usize>) -> Datum {
    i.map_or(Datum::from("unknown"), Datum::from)
}

fn points_table(branches: &[BandBranch]) -> Table {
    let mut rows = Vec::new();
    for b in branches {
        for q in &b.points {
            rows.push(vec![
                a_label(b.a_pi).into(),
                b.direction.as_str().into(),
                q.k.into(),
                q.psi.into(),
                q.gradient_norm.into(),
                index_datum(q.morse_index),
                q.eigenvalues.first().copied().into(),
                q.eigenvalues.get(1).copied().into(),
                q.tangent_parameter.into(),
                format!("{:?}", q.step).to_lowercase().into(),
                q.self_intersections.into(),
            ]);
        }
    }
    Table {
        caption: "Every point of every branch".into(),
        columns: [
            "a",
            "branch",
            "k",
            "Ψ",
            "‖P∇E‖",
            "Morse index",
            "λ₁",
            "λ₂",
            "t_p",
            "step",
            "self-int. pairs",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    }
}

fn events_table(branches: &[BandBranch]) -> Table {
    let mut rows = Vec::new();
    for b in branches {
        for e in &b.events {
            rows.push(vec![
                a_label(b.a_pi).into(),
                b.direction.as_str().into(),
                format!("{:?}", e.kind).to_lowercase().into(),
                e.k.into(),
                e.after.into(),
                index_datum(e.morse_before),
                index_datum(e.morse_after),
            ]);
        }
    }
    Table {
        caption: "Folds and bifurcations the driver reported (one row per event; a branch without events has none)".into(),
        columns: [
            "a",
            "branch",
            "event",
            "k (located)",
            "after point",
            "index before",
            "index after",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    }
}

fn states_table(branches: &[BandBranch]) -> Table {
    let rows = branches
        .iter()
        .flat_map(|b| b.band_states.iter())
        .map(|s: &BandState| {
            vec![
                a_label(s.a_pi).into(),
                k_label(s.k).into(),
                s.psi.into(),
                s.gradient_norm.into(),
                index_datum(s.morse_index),
                s.self_intersections.into(),
                s.accepted().into(),
                s.source.clone().into(),
            ]
        })
        .collect();
    Table {
        caption: format!(
            "The branches' states at the study's k, each checked with the energy built afresh at that k (accepted: ‖P∇E‖ ≤ {:e}); the accepted ones join C14's bands",
            super::BRANCH_EQUILIBRIUM
        ),
        columns: [
            "a",
            "k",
            "Ψ",
            "‖P∇E‖ at k",
            "Morse index",
            "self-int. pairs",
            "accepted",
            "source",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    }
}

/// The section (module docs); `wall_time`: the branches' wall time (s).
pub fn branches_section(branches: &[BandBranch], wall_time: f64) -> Section {
    let m = branches.first().map_or(0, |b| b.m);
    let starts: Vec<String> = branches
        .iter()
        .map(|b| format!("{} (stored state of case {})", label(b), b.start_id))
        .collect();
    let mut s = Section::new("mobius-branches", "Möbius bands: branches in k").with_intro(format!(
        "Branches of lattice equilibria in ln k at m = {m}, followed by `continue_branch` (natural steps in ln k, pseudo-arclength where k stops being a good parameter; Morse index from the LDLᵀ inertia of H + 1e-9 max|H_ii| I, the lowest non-rigid eigenvalues by shift-invert Lanczos with the rigid motions deflated). Each branch starts from a stored case state of the study (no re-minimisation): up from the main sweep's Newton state at the largest study k below {} at each a, through every study k ≥ {} to 1; down from the lowest-Ψ stable state at the top k where that is another state than the up branch's. Each segment ends at a study k, where the state is checked with the energy built afresh and handed to C14. Branches followed ({} in {wall_time:.1} s wall):\n\n{}",
        crate::claims::metastable::K_LARGE,
        crate::claims::metastable::K_LARGE,
        branches.len(),
        starts.iter().map(|l| format!("- {l}")).collect::<Vec<_>>().join("\n")
    ));
    s.blocks.push(Block::Paragraph(
        branches
            .iter()
            .map(|b| format!("- {}", sentence(b)))
            .collect::<Vec<_>>()
            .join("\n"),
    ));
    let [psi, low] = charts(branches);
    s.blocks.push(ChartRef::block(
        "mobius-branches-psi",
        "Ψ along each branch (↑ up, ↓ down)",
        ChartSpec::Line(psi),
    ));
    s.blocks.push(ChartRef::block(
        "mobius-branches-eigenvalue",
        "The lowest non-rigid eigenvalue along each branch (the soft sliding mode where it exists)",
        ChartSpec::Line(low),
    ));
    s.blocks.push(Block::Table(events_table(branches)));
    s.blocks.push(Block::Table(states_table(branches)));
    s.blocks.push(Block::Table(points_table(branches)));
    s
}

//! The paper-like figures (deliverable 7), built from case rows and the
//! final states the study's sweeps write (`states/<id>.f64`, the runner's
//! `--states`): fields are recomputed from the final positions, not read
//! back from `.vtu` files.
//!
//! Lives here:
//! * [`energy_charts`] — `Ψ/k`, `Ψ_s/k`, `Ψ_b/k` against `k` per `a`
//!   (main Fig. Moebius_energy);
//! * [`continuum_charts`] — the SI's Fig. Lattice_vs_cont on the lattice's
//!   equilibria: continuum/lattice bending ratio (both moduli sets), the
//!   continuum `H²` and `K` parts over `k`, and the stretching ratios of the
//!   area law and of St Venant–Kirchhoff;
//! * [`curvature_charts`] — `κ` and `τ` of the centreline against `s/L` at
//!   `k = 1e-6` per `a` (main Fig. curvatureTwist);
//! * [`centreline_charts`] — centrelines in the band's principal-axes
//!   frame, two projections (main Figs. centerlinesa, centerlinesk);
//! * [`field_charts`] — `H²`, `|K|`, `ε²` on the flattened strip (main
//!   Figs. MeanCurvatureSq, collapseCurv), via [`vertex_fields`], each
//!   band's set led by its 3-D shape coloured by `H²` (`shape3d.rs`).
//!
//! Conventions. Centrelines start at lattice column 0, a material point
//! that the band's soft rolling mode can put anywhere along the shape, so
//! the curvature plots are shifted cyclically to put the zero of `κ` (the
//! switching point; else the minimum of `κ`) at `s/L = 1/2`, as in the
//! paper's figure. `s/L` is the point index over `N_l` (springs stay within
//! ~1e-3 of their rest length at `k = 1e-6`). Centreline coordinates are
//! divided by `L/2π` (the radius of a circle of the band's length) so bands
//! of every `a` share one chart. Field heatmaps use a log colour scale over
//! five decades below each field's maximum (values below are drawn at the
//! floor, like the paper's individually adapted scales); `K` is the interior
//! angle defect (`K = 0` at boundary vertices, the default
//! `gaussian_boundary = interior`), `ε² = ((J − 1)/2)²` averaged over the
//! faces at a vertex.

use latcon::measure::strain::{
    face_area_ratios, face_area_strains, reference_face_areas, vertex_face_average,
};
use latcon::mesh::LatticeMesh;
use latcon_fem::GaussianBoundary;

use super::cases::{a_label, k_label, read_points, to_principal_frame, CaseRow};
use crate::StudyError;
use latcon_report::charts::{
    Axis, ChartSpec, FieldHeatmap, LineChart, Series, SeriesStyle, ValuesAt,
};
use latcon_report::ChartRef;

mod shape3d;

/// Decades of the field heatmaps' colour scale.
pub const FIELD_DECADES: f64 = 5.0;

fn chart(name: &str, caption: &str, spec: ChartSpec) -> ChartRef {
    ChartRef::new(name, caption, spec)
}

fn sorted_by_k<'a>(rows: &[&'a CaseRow]) -> Vec<&'a CaseRow> {
    let mut v = rows.to_vec();
    v.sort_by(|a, b| a.k.total_cmp(&b.k));
    v
}

fn a_values(rows: &[&CaseRow]) -> Vec<u32> {
    let mut a: Vec<u32> = rows.iter().map(|r| r.a_pi).collect();
    a.sort();
    a.dedup();
    a
}

fn series_over_k(
    rows: &[&CaseRow],
    name: String,
    value: impl Fn(&CaseRow) -> Option<f64>,
) -> Option<Series> {
    let pts: Vec<(f64, f64)> = sorted_by_k(rows)
        .iter()
        .filter(|r| r.usable())
        .filter_map(|r| value(r).map(|v| (r.k, v)))
        .filter(|p| p.1.is_finite())
        .collect();
    (!pts.is_empty()).then(|| {
        Series::new(
            name,
            pts.iter().map(|p| p.0).collect(),
            pts.iter().map(|p| p.1).collect(),
        )
    })
}

/// `Ψ/k`, `Ψ_s/k`, `Ψ_b/k` against `k`, one series per `a` (usable
/// equilibria of `rows`, all at one `m`; `extra`: another resolution drawn
/// as markers).
pub fn energy_charts(rows: &[&CaseRow], extra: &[&CaseRow]) -> Vec<ChartRef> {
    let m = rows.first().map_or(0, |r| r.m);
    type Part = (&'static str, &'static str, fn(&CaseRow) -> Option<f64>);
    let parts: [Part; 3] = [
        ("psi", "Ψ/k", |r| r.lattice.map(|e| e.psi / r.k)),
        ("psi-s", "Ψ_s/k", |r| r.lattice.map(|e| e.psi_s / r.k)),
        ("psi-b", "Ψ_b/k", |r| r.lattice.map(|e| e.psi_b / r.k)),
    ];
    let mut out = Vec::new();
    for (slug, label, value) in parts {
        let mut c = LineChart::new(
            format!("{label} against k (lattice, Sadowsky-type start, m = {m})"),
            "stretchability k",
            label,
        );
        c.x = Axis::log("stretchability k");
        c.y = Axis::log(label);
        for a in a_values(rows) {
            let g: Vec<&CaseRow> = rows.iter().copied().filter(|r| r.a_pi == a).collect();
            if let Some(s) = series_over_k(&g, format!("a = {}", a_label(a)), value) {
                c.series.push(s);
            }
        }
        for a in a_values(extra) {
            let g: Vec<&CaseRow> = extra.iter().copied().filter(|r| r.a_pi == a).collect();
            let m2 = g.first().map_or(0, |r| r.m);
            if let Some(s) = series_over_k(&g, format!("a = {} (m = {m2})", a_label(a)), value) {
                c.series.push(s.with_style(SeriesStyle::Markers));
            }
        }
        out.push(chart(
            &format!("mobius-energy-{slug}"),
            &format!("{label} of the lattice equilibria against k (paper Fig. Moebius_energy); converged, non-saddle cases only"),
            ChartSpec::Line(c),
        ));
    }
    out
}

/// The SI's Fig. Lattice_vs_cont on the lattice's own equilibria.
pub fn continuum_charts(rows: &[&CaseRow]) -> Vec<ChartRef> {
    let m = rows.first().map_or(0, |r| r.m);
    let mut out = Vec::new();
    let mut ratio = LineChart::new(
        format!("Continuum Ψ_b / lattice Ψ_b on the lattice's equilibria (m = {m})"),
        "stretchability k",
        "Ψ_b continuum / Ψ_b lattice",
    )
    .with_ref_line(1.0, "coincide")
    .with_ref_line(2.0, "2×");
    ratio.x = Axis::log("stretchability k");
    ratio.y = Axis::log("Ψ_b continuum / Ψ_b lattice");
    let mut h2 = LineChart::new(
        format!("Continuum H² part of Ψ_b over k (lattice-exact moduli, m = {m})"),
        "stretchability k",
        "Ψ_b,H²/k",
    );
    h2.x = Axis::log("stretchability k");
    h2.y = Axis::log("Ψ_b,H²/k");
    let mut kpart = LineChart::new(
        format!("Continuum K part of Ψ_b over k (lattice-exact moduli, m = {m})"),
        "stretchability k",
        "Ψ_b,K/k",
    );
    kpart.x = Axis::log("stretchability k");
    let mut stretch = LineChart::new(
        format!("Membrane laws on the lattice's equilibria: Ψ_s(law)/Ψ_s(lattice) (m = {m})"),
        "stretchability k",
        "Ψ_s law / Ψ_s lattice",
    )
    .with_ref_line(1.0, "equal");
    stretch.x = Axis::log("stretchability k");
    stretch.y = Axis::log("Ψ_s law / Ψ_s lattice");
    for a in a_values(rows) {
        let g: Vec<&CaseRow> = rows.iter().copied().filter(|r| r.a_pi == a).collect();
        let al = a_label(a);
        let push = |c: &mut LineChart, s: Option<Series>| {
            if let Some(s) = s {
                c.series.push(s);
            }
        };
        push(
            &mut ratio,
            series_over_k(&g, format!("lattice-exact, a = {al}"), |r| {
                Some(r.shape?.bending_exact.psi_b / r.lattice?.psi_b)
            }),
        );
        push(
            &mut ratio,
            series_over_k(&g, format!("si, a = {al}"), |r| {
                Some(r.shape?.bending_si.psi_b / r.lattice?.psi_b)
            })
            .map(|s| s.with_style(SeriesStyle::Markers)),
        );
        push(
            &mut h2,
            series_over_k(&g, format!("a = {al}"), |r| {
                Some(r.shape?.bending_exact.psi_b_h2 / r.k)
            }),
        );
        push(
            &mut kpart,
            series_over_k(&g, format!("a = {al}"), |r| {
                Some(r.shape?.bending_exact.psi_b_k / r.k)
            }),
        );
        push(
            &mut stretch,
            series_over_k(&g, format!("area law, a = {al}"), |r| {
                Some(r.shape?.psi_s_area / r.lattice?.psi_s)
            }),
        );
        push(
            &mut stretch,
            series_over_k(&g, format!("StVK, a = {al}"), |r| {
                Some(r.shape?.psi_s_stvk / r.lattice?.psi_s)
            })
            .map(|s| s.with_style(SeriesStyle::Markers)),
        );
    }
    out.push(chart(
        "mobius-bending-ratio",
        "Continuum vertex bending (lines: lattice-exact moduli; markers: the SI's printed moduli) over the lattice's Ψ_b, on the lattice's equilibria (SI Fig. Lattice_vs_cont a)",
        ChartSpec::Line(ratio),
    ));
    out.push(chart(
        "mobius-bending-h2",
        "H² part of the continuum bending energy over k (SI Fig. Lattice_vs_cont b)",
        ChartSpec::Line(h2),
    ));
    out.push(chart(
        "mobius-bending-k",
        "K part of the continuum bending energy over k (SI Fig. Lattice_vs_cont c; negative: μ̄ < 0)",
        ChartSpec::Line(kpart),
    ));
    out.push(chart(
        "mobius-stretching-ratio",
        "Area law (lines) and St Venant–Kirchhoff (markers) stretching energy over the lattice's Ψ_s, on the lattice's equilibria (SI Fig. Lattice_vs_cont d)",
        ChartSpec::Line(stretch),
    ));
    out
}

/// Index of the κ zero (or minimum) a profile is centred on.
fn centre_index(r: &CaseRow) -> usize {
    let Some(c) = &r.centreline else { return 0 };
    if let Some(&z) = c.curvature_zeros.first() {
        return z;
    }
    c.curvature
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map_or(0, |(i, _)| i)
}

fn profile(values: &[f64], centre: usize, edge: bool) -> (Vec<f64>, Vec<f64>) {
    let n = values.len();
    let mut pts: Vec<(f64, f64)> = values
        .iter()
        .enumerate()
        .map(|(i, &v)| {
            let pos = (i + n + n / 2 - centre) % n;
            let x = (pos as f64 + if edge { 0.5 } else { 0.0 }) / n as f64;
            (x, v)
        })
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    (
        pts.iter().map(|p| p.0).collect(),
        pts.iter().map(|p| p.1).collect(),
    )
}

/// `κ(s/L)` and `τ(s/L)` at `k = 1e-6`, one series per `a`.
pub fn curvature_charts(rows: &[&CaseRow]) -> Vec<ChartRef> {
    let at: Vec<&CaseRow> = rows
        .iter()
        .copied()
        .filter(|r| r.k == 1e-6 && r.usable() && r.centreline.is_some())
        .collect();
    let m = at.first().map_or(0, |r| r.m);
    let mut kappa = LineChart::new(
        format!("Centreline curvature κ at k = 1e-6 (m = {m})"),
        "s/L (κ zero centred at 1/2)",
        "κ (1/w)",
    );
    let mut tau = LineChart::new(
        format!("Centreline torsion τ at k = 1e-6 (m = {m})"),
        "s/L (κ zero centred at 1/2)",
        "τ (1/w)",
    );
    let mut sorted = at.clone();
    sorted.sort_by_key(|r| r.a_pi);
    for r in sorted {
        let c = r.centreline.as_ref().expect("filtered");
        let i0 = centre_index(r);
        let (x, y) = profile(&c.curvature, i0, false);
        kappa.series.push(
            Series::new(format!("a = {}", a_label(r.a_pi)), x, y).with_style(SeriesStyle::Line),
        );
        let (x, y) = profile(&c.torsion, i0, true);
        tau.series.push(
            Series::new(format!("a = {}", a_label(r.a_pi)), x, y).with_style(SeriesStyle::Line),
        );
    }
    tau = tau.with_ref_line(0.0, "τ = 0");
    vec![
        chart(
            "mobius-kappa",
            "Curvature of the centreline at k = 1e-6 against arclength (paper Fig. curvatureTwist, left)",
            ChartSpec::Line(kappa),
        ),
        chart(
            "mobius-tau",
            "Torsion of the centreline at k = 1e-6 against arclength (paper Fig. curvatureTwist, right)",
            ChartSpec::Line(tau),
        ),
    ]
}

/// Centreline of a row in its band's principal-axes frame, divided by
/// `L/2π`, closed (first point repeated).
pub fn centreline_in_frame(r: &CaseRow) -> Option<Vec<[f64; 3]>> {
    let points = read_points(r)?;
    let q = to_principal_frame(&points);
    let per_row = r.n_l;
    let j = r.m / 2;
    if q.len() != per_row * (r.m + 1) || per_row == 0 {
        return None;
    }
    let scale = 2.0 * std::f64::consts::PI / r.a;
    let mut c: Vec<[f64; 3]> = (0..per_row)
        .map(|i| {
            let p = q[j * per_row + i];
            [p[0] * scale, p[1] * scale, p[2] * scale]
        })
        .collect();
    c.push(c[0]);
    Some(c)
}

fn projection_pair(
    name: &str,
    title: &str,
    caption: &str,
    curves: &[(String, Vec<[f64; 3]>)],
) -> Vec<ChartRef> {
    let mut out = Vec::new();
    for (axes, (i, j), yl) in [("xy", (0usize, 1usize), "y'"), ("xz", (0, 2), "z'")] {
        let mut c = LineChart::new(
            format!("{title}: x'–{yl} projection"),
            "x' / (L/2π)",
            format!("{yl} / (L/2π)"),
        );
        c.height = 420;
        for (label, pts) in curves {
            c.series.push(
                Series::new(
                    label.clone(),
                    pts.iter().map(|p| p[i]).collect(),
                    pts.iter().map(|p| p[j]).collect(),
                )
                .with_style(SeriesStyle::Line),
            );
        }
        out.push(chart(
            &format!("{name}-{axes}"),
            caption,
            ChartSpec::Line(c),
        ));
    }
    out
}

/// Centrelines at `k = 1e-6` per `a`, and at the smallest `a` per `k`.
pub fn centreline_charts(rows: &[&CaseRow]) -> Vec<ChartRef> {
    let mut out = Vec::new();
    let mut by_a: Vec<&CaseRow> = rows
        .iter()
        .copied()
        .filter(|r| r.k == 1e-6 && r.usable())
        .collect();
    by_a.sort_by_key(|r| r.a_pi);
    let curves: Vec<(String, Vec<[f64; 3]>)> = by_a
        .iter()
        .filter_map(|r| centreline_in_frame(r).map(|c| (format!("a = {}", a_label(r.a_pi)), c)))
        .collect();
    if !curves.is_empty() {
        out.extend(projection_pair(
            "mobius-centrelines-a",
            "Centrelines at k = 1e-6",
            "Centrelines of the k = 1e-6 equilibria in each band's principal-axes frame (paper Fig. centerlinesa)",
            &curves,
        ));
    }
    if let Some(a0) = rows.iter().map(|r| r.a_pi).min() {
        let mut by_k: Vec<&CaseRow> = rows
            .iter()
            .copied()
            .filter(|r| r.a_pi == a0 && r.usable())
            .collect();
        by_k.sort_by(|a, b| a.k.total_cmp(&b.k));
        let curves: Vec<(String, Vec<[f64; 3]>)> = by_k
            .iter()
            .filter_map(|r| centreline_in_frame(r).map(|c| (format!("k = {}", k_label(r.k)), c)))
            .collect();
        if !curves.is_empty() {
            out.extend(projection_pair(
                "mobius-centrelines-k",
                &format!("Centrelines at a = {}", a_label(a0)),
                &format!(
                    "Centrelines of the a = {} equilibria for every k, principal-axes frame (paper Fig. centerlinesk)",
                    a_label(a0)
                ),
                &curves,
            ));
        }
    }
    out
}

/// Per-vertex `H²`, `|K|`, `ε²` of positions `x` on `mesh`.
pub struct Fields {
    pub h2: Vec<f64>,
    pub abs_k: Vec<f64>,
    pub eps2: Vec<f64>,
}

/// The fields of the paper's heatmaps (module docs), as `run::fields`
/// computes them for the `.vtu` files.
pub fn vertex_fields(mesh: &LatticeMesh, x: &[f64]) -> Result<Fields, StudyError> {
    let points: Vec<[f64; 3]> = x.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
    let c = latcon_fem::fields::vertex_curvatures(&mesh.mesh, x, GaussianBoundary::Interior)?;
    let j = face_area_ratios(&mesh.mesh, &mesh.rest.face_reference, &points);
    let eps2: Vec<f64> = face_area_strains(&j).iter().map(|e| e * e).collect();
    let areas = reference_face_areas(&mesh.rest.face_reference);
    Ok(Fields {
        h2: c.mean_squared(),
        abs_k: c.gaussian.iter().map(|k| k.abs()).collect(),
        eps2: vertex_face_average(&mesh.mesh, &areas, &eps2),
    })
}

/// `(floor, max)` of a field's log colour scale: `FIELD_DECADES` decades
/// below the largest finite value (values below are drawn at the floor).
fn log_floor(values: &[f64]) -> (f64, f64) {
    let max = values
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max);
    let floor = if max > 0.0 {
        max * 10f64.powf(-FIELD_DECADES)
    } else {
        1e-300
    };
    (floor, max)
}

/// A field on the flattened strip (reference coordinates per face corner,
/// so faces across the seam are drawn where they lie in the unwrapped
/// strip).
pub fn strip_field(mesh: &LatticeMesh, values: &[f64], title: String, label: &str) -> FieldHeatmap {
    let mut points = Vec::with_capacity(3 * mesh.mesh.n_faces());
    let mut vals = Vec::with_capacity(points.capacity());
    let mut tris = Vec::with_capacity(mesh.mesh.n_faces());
    let (floor, max) = log_floor(values);
    for (t, face) in mesh.mesh.faces().iter().enumerate() {
        for c in 0..3 {
            points.push(mesh.rest.face_reference[t][c]);
            let v = values[face[c]];
            vals.push(if v.is_finite() { v.max(floor) } else { v });
        }
        tris.push([3 * t, 3 * t + 1, 3 * t + 2]);
    }
    let mut f = FieldHeatmap::new(title, "x (reference, units of w)", "y", label, points, vals)
        .with_triangles(tris, ValuesAt::Points);
    f.color_scale = latcon_report::charts::Scale::Log;
    f.value_range = (max > 0.0).then_some([floor, max]);
    f.fit_height()
}

/// For each row with these `(a/π, k)`: its 3-D shape coloured by `H²`,
/// then the `H²`, `|K|`, `ε²` heatmaps on the flattened strip.
pub fn field_charts(rows: &[&CaseRow], selection: &[(u32, f64)]) -> Vec<ChartRef> {
    use rayon::prelude::*;
    let picked: Vec<&CaseRow> = selection
        .iter()
        .filter_map(|&(a, k)| {
            rows.iter()
                .copied()
                .find(|r| r.a_pi == a && r.k == k && r.usable() && r.state.is_some())
        })
        .collect();
    let per: Vec<Vec<ChartRef>> = picked
        .par_iter()
        .map(|r| {
            let (Ok(mesh), Some(points)) = (r.lattice_mesh(), read_points(r)) else {
                return Vec::new();
            };
            let x: Vec<f64> = points.iter().flatten().copied().collect();
            let Ok(f) = vertex_fields(&mesh, &x) else {
                return Vec::new();
            };
            let tag = format!("a = {}, k = {}", a_label(r.a_pi), k_label(r.k));
            let slug = format!("a{}pi-k{}", r.a_pi, k_label(r.k).replace(['^', '(', ')', '/'], ""));
            let crossing = if r.self_intersections > 0 { " (self-intersecting)" } else { "" };
            let shape = chart(
                &format!("mobius-shape-h2-{slug}"),
                &format!("The band in 3-D coloured by H², {tag}{crossing}, m = {}: principal-axes frame, oblique from above and from the side (orthographic, depth-sorted faces, shaded; log colour scale, {FIELD_DECADES} decades, as on the flattened strip below)", r.m),
                ChartSpec::Shape(shape3d::band_view(&mesh, &points, &f.h2, format!("H² on the shape — {tag}"), "H²")),
            );
            let flat = [("h2", "H²", &f.h2), ("abs-k", "|K|", &f.abs_k), ("eps2", "ε²", &f.eps2)]
                .into_iter()
                .map(|(s, label, v)| {
                    chart(
                        &format!("mobius-field-{s}-{slug}"),
                        &format!("{label} on the flattened strip, {tag}{crossing}, m = {} (log colour scale, {FIELD_DECADES} decades)", r.m),
                        ChartSpec::Field(strip_field(&mesh, v, format!("{label} — {tag}"), label)),
                    )
                });
            std::iter::once(shape).chain(flat).collect()
        })
        .collect();
    per.into_iter().flatten().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profiles_centre_the_zero_and_stay_sorted() {
        let v: Vec<f64> = (0..10).map(|i| i as f64).collect();
        let (x, y) = profile(&v, 3, false);
        assert_eq!(x.len(), 10);
        assert!(x.windows(2).all(|w| w[0] < w[1]));
        // point 3 sits at 1/2
        let i = x.iter().position(|&s| (s - 0.5).abs() < 1e-12).unwrap();
        assert_eq!(y[i], 3.0);
        let (x, _) = profile(&v, 3, true);
        assert!((x[0] - 0.05).abs() < 1e-12);
    }

    #[test]
    fn fields_of_a_flat_strip_and_a_cylinder() {
        let m = 4;
        let size = latcon::mesh::StripSize::from_aspect_ratio(6.0, m, 1.0).unwrap();
        let mesh = latcon::mesh::strip(m, size.per_row, size.spacing).unwrap();
        let flat: Vec<f64> = mesh.flat_positions().iter().flatten().copied().collect();
        let f = vertex_fields(&mesh, &flat).unwrap();
        // H² and ε² are squares of round-off; |K| is an angle-sum round-off
        // (~1e-15) over a vertex area (~0.05)
        let worst = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        assert!(
            worst(&f.h2) < 1e-20 && worst(&f.eps2) < 1e-20,
            "{} {}",
            worst(&f.h2),
            worst(&f.eps2)
        );
        assert!(worst(&f.abs_k) < 1e-12, "{}", worst(&f.abs_k));
        // bend around a cylinder of radius 2 (isometric): interior H² = 1/16, K = 0, ε = 0
        let r = 2.0;
        let bent: Vec<f64> = mesh
            .reference
            .iter()
            .flat_map(|p| [r * (p[0] / r).sin(), p[1], r * (1.0 - (p[0] / r).cos())])
            .collect();
        let f = vertex_fields(&mesh, &bent).unwrap();
        let interior: Vec<usize> = (0..mesh.n_vertices())
            .filter(|&v| !mesh.mesh.is_boundary_vertex(v))
            .collect();
        for &v in &interior {
            assert!((f.h2[v] - 1.0 / 16.0).abs() < 2e-3, "{}", f.h2[v]);
            assert!(f.abs_k[v] < 1e-2, "{}", f.abs_k[v]);
        }
        // chords are shorter than arcs: a face of x-extent ≤ h loses area by a
        // relative 1 − 2r sin(h/2r)/h ≈ h²/(24r²), so |ε| = |J − 1|/2 ≤ h²/(48r²)
        let h = size.spacing;
        let bound = (h * h / (48.0 * r * r)).powi(2);
        let worst_eps2 = worst(&f.eps2);
        assert!(
            worst_eps2 > 0.0 && worst_eps2 <= bound * 1.01,
            "{worst_eps2} vs {bound}"
        );
        let chart = strip_field(&mesh, &f.h2, "H²".into(), "H²");
        assert_eq!(chart.triangles.len(), mesh.mesh.n_faces());
        assert_eq!(chart.points.len(), 3 * mesh.mesh.n_faces());
        assert!(chart.warnings().is_empty(), "{:?}", chart.warnings());
    }
}

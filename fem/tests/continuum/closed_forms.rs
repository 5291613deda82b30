//! Closed-form checks: cylinder, sphere, saddle, Gauss–Bonnet, dilatation.

use std::f64::consts::PI;

use latcon::mesh::{annulus, mobius, rhombus, triangle_patch};
use latcon_fem::fields::{face_shape_operators, vertex_curvatures};
use latcon_fem::geometry::vertex_angle_defects;
use latcon_fem::GaussianBoundary;

use super::support::*;

/// Interior-vertex errors of H and K on an annulus of `n` points a row
/// wrapped exactly once around a cylinder (lattice line along the
/// circumference).
fn cylinder_errors(n: usize) -> (f64, f64, f64) {
    let r0 = 1.0;
    let lm = annulus(4, n, r0).unwrap();
    let r = n as f64 * r0 / (2.0 * PI);
    let x = embed(&lm, |x, y| {
        let t = x / r;
        [r * t.cos(), r * t.sin(), y]
    });
    let c = vertex_curvatures(&lm.mesh, &x, GaussianBoundary::Interior).unwrap();
    let mut eh: f64 = 0.0;
    let mut ek: f64 = 0.0;
    for v in 0..lm.n_vertices() {
        if !c.boundary[v] {
            eh = eh.max((c.mean[v] - 0.5 / r).abs() * r);
            ek = ek.max(c.gaussian[v].abs() * r * r);
        }
    }
    (r0 / r, eh, ek)
}

#[test]
fn explore_cylinder() {
    for n in [12, 24, 48, 96, 192] {
        let (h, eh, ek) = cylinder_errors(n);
        println!("cyl n={n} h={h:.4e} eH={eh:.4e} eK={ek:.4e}");
    }
    for n in [6usize, 12, 24, 48] {
        let lm = rhombus(n, 1.0 / n as f64).unwrap();
        let r = 0.7;
        let x = embed(&lm, cylinder(r, 0.3));
        let c = vertex_curvatures(&lm.mesh, &x, GaussianBoundary::Interior).unwrap();
        let so = face_shape_operators(&lm.mesh, &x);
        let mut eh: f64 = 0.0;
        let mut ek: f64 = 0.0;
        for v in 0..lm.n_vertices() {
            if !c.boundary[v] {
                eh = eh.max((c.mean[v] - 0.5 / r).abs() * r);
                ek = ek.max(c.gaussian[v].abs() * r * r);
            }
        }
        // interior faces: no boundary vertex
        let mut sh: f64 = 0.0;
        let mut sk: f64 = 0.0;
        for (f, tri) in lm.mesh.faces().iter().enumerate() {
            if tri.iter().all(|&v| !c.boundary[v]) {
                sh = sh.max((so.mean[f].abs() - 0.5 / r).abs() * r);
                sk = sk.max(so.gaussian[f].abs() * r * r);
            }
        }
        println!("helix n={n} h={:.4e} eH={eh:.4e} eK={ek:.4e} soH={sh:.4e} soK={sk:.4e}", 1.0 / n as f64 / r);
    }
}

#[test]
fn explore_sphere() {
    for level in 0..6 {
        let (mesh, x) = icosphere(level, 1.0);
        let c = vertex_curvatures(&mesh, &x, GaussianBoundary::Interior).unwrap();
        let eh = c.mean.iter().map(|h| (h - 1.0).abs()).fold(0.0, f64::max);
        let int_k: f64 = c.gaussian.iter().zip(&c.area).map(|(k, a)| k * a).sum();
        let int_h2: f64 = c.mean.iter().zip(&c.area).map(|(h, a)| h * h * a).sum();
        let so = face_shape_operators(&mesh, &x);
        let so_h2: f64 = so.mean.iter().zip(&so.area).map(|(h, a)| h * h * a).sum();
        let so_k: f64 = so.gaussian.iter().zip(&so.area).map(|(k, a)| k * a).sum();
        let soh = so.mean.iter().map(|h| (h.abs() - 1.0).abs()).fold(0.0, f64::max);
        // edge length
        let h = {
            let f = mesh.faces()[0];
            let d: f64 = (0..3).map(|k| (x[3 * f[0] + k] - x[3 * f[1] + k]).powi(2)).sum();
            d.sqrt()
        };
        println!(
            "sphere L{level} V={} h={h:.4e} eH={eh:.4e} intK-4pi={:.3e} intH2-4pi={:.4e} soH={soh:.4e} soH2-4pi={:.4e} soK-4pi={:.4e}",
            mesh.n_vertices(),
            int_k - 4.0 * PI,
            int_h2 - 4.0 * PI,
            so_h2 - 4.0 * PI,
            so_k - 4.0 * PI
        );
    }
}

#[test]
fn explore_saddle() {
    let rr = 1.0;
    for n in [2usize, 4, 8, 16] {
        let h = 0.4 / n as f64;
        let lm = rhombus(2 * n, h).unwrap();
        // centre vertex (n, n) at the origin
        let c0 = lm.reference[n * (2 * n + 1) + n];
        let x = embed(&lm, |x, y| {
            let (x, y) = (x - c0[0], y - c0[1]);
            [x, y, (x * x - y * y) / (2.0 * rr)]
        });
        let c = vertex_curvatures(&lm.mesh, &x, GaussianBoundary::Interior).unwrap();
        let v = n * (2 * n + 1) + n;
        println!("saddle h={h:.4e} H={:.4e} K+1={:.4e}", c.mean[v], c.gaussian[v] + 1.0 / (rr * rr));
    }
    let _ = (mobius(4, 9, 1.0), triangle_patch(3, 1.0), vertex_angle_defects);
}

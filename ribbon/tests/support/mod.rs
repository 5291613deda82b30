//! Shared builders of the ribbon tests: specs and closed-form shapes
//! (circle and stadium bands with an axial director, helices with their
//! binormal as director), each placed so every edge sits at its rest length.
#![allow(dead_code)]

use latcon_ribbon::{Closure, Penalties, RibbonEnergy, RibbonSpec};
use std::f64::consts::PI;

pub const D: f64 = 0.37;
pub const WIDTH: f64 = 1.0;

pub fn spec(energy: RibbonEnergy, nodes: usize, length: f64, closure: Closure) -> RibbonSpec {
    RibbonSpec {
        energy,
        nodes,
        length,
        width: WIDTH,
        bending_stiffness: D,
        closure,
        penalties: Penalties::default(),
        ruling_switch: 1.0,
    }
}

/// A regular `n`-gon of circumradius `r` in the plane `z = 0`, directors
/// `e_z`: a cylindrical band. Returns the state and the polygon's length.
pub fn circle(n: usize, r: f64) -> (Vec<f64>, f64) {
    let mut x = Vec::new();
    for i in 0..n {
        let phi = 2.0 * PI * i as f64 / n as f64;
        x.extend([r * phi.cos(), r * phi.sin(), 0.0]);
    }
    for _ in 0..n {
        x.extend([0.0, 0.0, 1.0]);
    }
    (x, 2.0 * n as f64 * r * (PI / n as f64).sin())
}

/// A point at arclength `s` on the stadium of two straight sides of length
/// `side` and two semicircles of radius `r` (z = 0).
pub fn stadium_point(s: f64, side: f64, r: f64) -> [f64; 3] {
    let arc = PI * r;
    let total = 2.0 * side + 2.0 * arc;
    let s = s.rem_euclid(total);
    if s < side {
        [s, -r, 0.0]
    } else if s < side + arc {
        let phi = (s - side) / r - PI / 2.0;
        [side + r * phi.cos(), r * phi.sin(), 0.0]
    } else if s < 2.0 * side + arc {
        [side - (s - side - arc), r, 0.0]
    } else {
        let phi = (s - 2.0 * side - arc) / r + PI / 2.0;
        [r * phi.cos(), r * phi.sin(), 0.0]
    }
}

/// `n` nodes at uniform arclength on the stadium, directors `e_z`; the
/// state's polygon length.
pub fn stadium(n: usize, side: f64, r: f64) -> (Vec<f64>, f64) {
    let total = 2.0 * side + 2.0 * PI * r;
    let pts: Vec<[f64; 3]> = (0..n)
        .map(|i| stadium_point(total * i as f64 / n as f64, side, r))
        .collect();
    let mut x: Vec<f64> = pts.iter().flatten().copied().collect();
    for _ in 0..n {
        x.extend([0.0, 0.0, 1.0]);
    }
    let length = (0..n)
        .map(|i| {
            let (a, b) = (pts[i], pts[(i + 1) % n]);
            ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
        })
        .sum();
    (x, length)
}

/// `n` nodes of the helix `(r cos φ, r sin φ, c φ)` at `φ_i = i Δφ`, each
/// edge's director the binormal `(c sin φ, −c cos φ, r)/√(r² + c²)` at the
/// edge's middle angle: an open chain, and its length `(n − 1) ×` chord.
pub fn helix(n: usize, r: f64, c: f64, dphi: f64) -> (Vec<f64>, f64) {
    let mut x = Vec::new();
    for i in 0..n {
        let phi = i as f64 * dphi;
        x.extend([r * phi.cos(), r * phi.sin(), c * phi]);
    }
    let q = (r * r + c * c).sqrt();
    for j in 0..n - 1 {
        let phi = (j as f64 + 0.5) * dphi;
        x.extend([c * phi.sin() / q, -c * phi.cos() / q, r / q]);
    }
    let chord = ((2.0 * r * (dphi / 2.0).sin()).powi(2) + (c * dphi).powi(2)).sqrt();
    (x, (n - 1) as f64 * chord)
}

/// Largest |a − b| / max(|b|, floor).
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

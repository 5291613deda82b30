//! Dilatation check tests: the closed forms from the spring counts, the
//! check's numbers.

use super::*;

#[test]
fn closed_forms_from_the_counts() {
    // μ̃_s = E_s/(2e²A) with E_s = ½ N_s e² r0²: N_s r0²/(4A)
    for n in [1usize, 2, 5, 9] {
        let t = triangle_patch(n, 1.0).unwrap();
        let want = t.mesh.n_edges() as f64 / (4.0 * t.reference_area());
        assert!((closed_form("triangle", n) - want).abs() < 1e-14);
        let r = rhombus(n, 1.0).unwrap();
        assert_eq!(r.mesh.n_edges(), 3 * n * n + 2 * n);
        let want = r.mesh.n_edges() as f64 / (4.0 * r.reference_area());
        assert!((closed_form("rhombus", n) - want).abs() < 1e-14);
    }
    assert!((closed_form("triangle", 1) - SQRT3).abs() < 1e-15);
}

#[test]
fn dilatation_numbers() {
    let r = run(true);
    for c in &r.results {
        assert!(!c.is_failure(), "{c:?}");
    }
    assert!(!r.relaxed.is_empty());
    for c in &r.relaxed {
        assert!(c.stop.starts_with("converged"), "{c:?}");
        assert!(c.start_displacement > 1e-3, "{c:?}");
    }
    // ESred_03: a factor 9/4 between the measurement and the SI
    assert!((r.esred03_coefficient * 12.0 - 9.0 / 4.0).abs() < 1e-6);
    let errata: Vec<&str> = r
        .results
        .iter()
        .filter(|c| c.is_erratum)
        .map(|c| c.id.as_str())
        .collect();
    assert_eq!(errata, ["dilatation.esred03-si"]);
    // compressed with z free: buckles, energy lower than the flat state
    let c = r.out_of_plane.iter().find(|c| c.strain < 0.0).unwrap();
    assert!(
        c.stop.starts_with("converged") && c.energy_excess < -0.1,
        "{c:?}"
    );
    assert!(c.max_displacement > 0.1, "{c:?}");
}

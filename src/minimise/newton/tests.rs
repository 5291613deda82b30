//! Tests of [`super`] (`newton.rs`).

use super::*;
use crate::minimise::observer::FnObserver;
use crate::minimise::run::Run;
use crate::minimise::test_problems::{banded_csc, Quadratic, Springs};
use crate::minimise::Method;

#[test]
fn shifted_cholesky_solves_and_keeps_its_symbolic_factorisation() {
    // A = tridiag(−1, 2, −1) (n = 5) has eigenvalues in (0, 4); with
    // shift 1 the solve of (A + I) x = b is checked by multiplication.
    let a = banded_csc(5, 1, |r, c| if r == c { 2.0 } else { -1.0 });
    let mut chol = ShiftedCholesky::new(&a);
    let b: Vec<f64> = (0..5).map(|i| i as f64 - 1.5).collect();
    for shift in [1.0, 1e-3] {
        chol.load(&a);
        assert!(chol.factor(shift), "positive definite");
        let mut x = b.clone();
        chol.solve_in_place(&mut x);
        let mut ax = vec![0.0; 5];
        a.mul_vec(&x, &mut ax);
        for i in 0..5 {
            assert!((ax[i] + shift * x[i] - b[i]).abs() < 1e-12);
        }
    }
    assert_eq!(chol.symbolic_factorisations, 1);
    // indefinite: −A + 0.5 I has a negative pivot
    let neg = banded_csc(5, 1, |r, c| if r == c { -2.0 } else { 1.0 });
    chol.load(&neg);
    assert!(!chol.factor(0.5));
    assert!(chol.factor(4.5), "−A + 4.5 I is definite");
    assert_eq!(chol.symbolic_factorisations, 1);
    // a different pattern forces a new analysis
    chol.load(&banded_csc(5, 2, |r, c| if r == c { 4.0 } else { -1.0 }));
    assert_eq!(chol.symbolic_factorisations, 2);
    assert!(chol.factor(0.0));
}

#[test]
fn psd_projection_policy() {
    let far = PsdProjection::FarFromMinimum {
        until_gradient_norm: 1e-3,
    };
    assert!(far.wanted(1e-2) && !far.wanted(1e-3));
    assert!(PsdProjection::Always.wanted(0.0) && !PsdProjection::Never.wanted(1e9));
}

#[test]
fn quadratic_takes_one_newton_step() {
    let obj = Quadratic::tridiagonal(12);
    let stop = StopCriteria {
        gradient_tolerance: 1e-10,
        ..Default::default()
    };
    let r = newton(
        &obj,
        vec![0.0; 12],
        &stop,
        &NewtonParams::default(),
        &mut |_| {},
    );
    assert_eq!(r.stop, StopReason::ConvergedGradient);
    assert_eq!(r.iterations, 1);
    assert_eq!(r.factorisations, 1);
    // one step lands within λ_min·|A⁻¹(x₀ − c)| ≈ 13e-12 · 2.5 of c
    for (a, b) in r.x.iter().zip(&obj.minimiser) {
        assert!((a - b).abs() < 1e-10, "{a} vs {b}");
    }
}

/// The walk the search replaces: rungs `0, 1, 2, …` until one works.
fn walk(top: usize, works: impl Fn(usize) -> bool) -> Option<usize> {
    (0..=top).find(|&j| works(j))
}

#[test]
fn smallest_rung_finds_the_walks_rung_for_every_guess() {
    // Against the walk (an independent implementation), for every ladder
    // length, every threshold (none works: t = top + 1) and every guess.
    // Mutants that fail here: returning the gallop's first success without
    // bisecting down (a rung too high), probing only `guess` (not `guess −
    // 1`) and trusting it, or stopping the gallop before `top`.
    for top in 0..=14usize {
        for t in 0..=top + 1 {
            let works = |j: usize| j >= t;
            for guess in 0..=top + 3 {
                let mut probes = Vec::new();
                let got = smallest_rung(top, guess, |j| {
                    assert!(j <= top, "probed rung {j} above the top {top}");
                    probes.push(j);
                    works(j)
                });
                assert_eq!(
                    got,
                    walk(top, works),
                    "top {top} threshold {t} guess {guess}"
                );
                // logarithmically many probes: 0, the guess pair, the
                // gallop up and the bisection down
                let bound = 3 + 2 * (usize::BITS - (top + 1).leading_zeros()) as usize;
                assert!(
                    probes.len() <= bound,
                    "{probes:?} for top {top} threshold {t}"
                );
            }
            // a right guess costs three probes (0, t − 1, t) whatever the
            // ladder's length; the walk needed t + 1
            if t >= 2 && t <= top {
                let mut n = 0;
                smallest_rung(top, t, |j| {
                    n += 1;
                    works(j)
                });
                assert_eq!(n, 3, "right guess {t}, top {top}");
            }
        }
    }
}

#[test]
fn direction_takes_the_walks_shift_and_remembers_it() {
    // H = tridiag(1, −2, 1) (n = 5): eigenvalues −2 + 2 cos(jπ/6) ∈
    // [−3.73, −0.27], so H + λI is definite exactly for λ > 3.73. From λ =
    // 1e-3 the ladder ×10 reaches 1e-3·10⁴ = 10 at rung 4: the walk's shift,
    // computed by the same repeated multiplication. The step solves
    // (H + 10 I) d = −g (checked by multiplication). The first search
    // ends on a failed probe (0, 1, 2, 4, then 3), so the solver must
    // refactor rung 4: a second solve with it is checked too (a mutant
    // that skips the refactor panics there, "solve without a successful
    // factorisation", which the trust region would hit). A second search
    // from the same start guesses rung 4 from memory: 3 factorisations (the
    // walk: 5; a mutant that ignores the memory makes 6). The smallest-rung
    // logic itself is tested exhaustively above.
    let h = banded_csc(5, 1, |r, c| if r == c { -2.0 } else { 1.0 });
    let params = NewtonParams::default();
    let stop = StopCriteria::default();
    let mut ignore = |_: &HistoryEntry| {};
    let mut observer = FnObserver(&mut ignore);
    let mut run = Run::new(Method::Newton, &stop, &mut observer);
    let mut stepper = Stepper::new(&h, &params);
    stepper.solver.load(&h);
    let g: Vec<f64> = (0..5).map(|i| 1.0 + i as f64).collect();
    stepper.shift = 1e-3;
    let (d, slope) = stepper
        .direction(&g, &[], &mut run)
        .expect("a definite rung");
    let ten = 1e-3 * 10.0 * 10.0 * 10.0 * 10.0;
    assert_eq!(stepper.shift, ten);
    let mut hd = vec![0.0; 5];
    h.mul_vec(&d, &mut hd);
    for i in 0..5 {
        assert!((hd[i] + ten * d[i] + g[i]).abs() < 1e-12);
    }
    assert!(slope < 0.0);
    assert_eq!(stepper.recovery_shift, ten);
    let mut again = g.clone();
    assert!(stepper.solver.solve(&mut again, &[], &mut run));
    h.mul_vec(&again, &mut hd);
    for i in 0..5 {
        assert!((hd[i] + ten * again[i] - g[i]).abs() < 1e-12, "held factor");
    }
    let before = run.factorisations;
    stepper.shift = 1e-3;
    stepper
        .direction(&g, &[], &mut run)
        .expect("a definite rung");
    assert_eq!(stepper.shift, ten);
    assert_eq!(run.factorisations - before, 3, "a remembered rung: 0, 3, 4");
    // from 1e-4 the smallest definite rung is 5 (1e-4·10⁵ ≈ 10 again)
    stepper.shift = 1e-4;
    stepper
        .direction(&g, &[], &mut run)
        .expect("a definite rung");
    assert_eq!(stepper.shift, 1e-4 * 10.0 * 10.0 * 10.0 * 10.0 * 10.0);
}

/// A [`Springs`] term counted as bending: the soft part of a split energy.
struct SoftSprings(Springs);

impl crate::energy::Term for SoftSprings {
    fn name(&self) -> &str {
        "test-soft-springs"
    }
    fn role(&self) -> crate::energy::TermRole {
        crate::energy::TermRole::LatticeBending
    }
    fn n_stencils(&self) -> usize {
        self.0.n_stencils()
    }
    fn stencil(&self, s: usize) -> &[usize] {
        self.0.stencil(s)
    }
    fn max_stencil_size(&self) -> usize {
        2
    }
    fn local(
        &self,
        s: usize,
        x: &[f64],
        order: crate::energy::Order,
        g: &mut [f64],
        h: &mut [f64],
    ) -> f64 {
        self.0.local(s, x, order, g, h)
    }
}

#[test]
fn krylov_factors_are_freed_once_their_solves_are_done() {
    // issue 10 item 3: the main solver's IC(0) factor is dead once the
    // line search has its direction, the corrector's matrix and factor
    // once the correction is computed; they are freed (the corrector is
    // the run's memory peak). Checked after every step of a split spring
    // network (stiff springs between chain neighbours, soft ones, 10⁻³,
    // across the chain, rest lengths off by ±20 %) that needs the
    // corrector: a mutant that keeps either (no release) fails here.
    use crate::energy::{Energy, Term};
    let n = 12;
    let pos = |i: usize| {
        let t = i as f64;
        [t.cos() * (1.0 + 0.1 * t), t.sin(), 0.3 * t]
    };
    let dist = |a: usize, b: usize| {
        let (p, q) = (pos(a), pos(b));
        (0..3).map(|k| (p[k] - q[k]).powi(2)).sum::<f64>().sqrt()
    };
    let (mut stiff, mut soft) = (Vec::new(), Vec::new());
    for a in 0..n {
        for b in a + 1..n {
            let rest = dist(a, b) * (1.0 + 0.2 * (((a * 7 + b * 3) % 5) as f64 - 2.0) / 2.0);
            if b - a <= 2 {
                stiff.push(([a, b], rest));
            } else {
                soft.push(([a, b], rest));
            }
        }
    }
    let springs = |s: &[([usize; 2], f64)]| Springs {
        pairs: s.iter().map(|p| p.0).collect(),
        rest: s.iter().map(|p| p.1).collect(),
    };
    let energy = Energy::new(n)
        .with_term(1.0, Box::new(springs(&stiff)) as Box<dyn Term>)
        .with_term(1e-3, Box::new(SoftSprings(springs(&soft))));
    assert!(energy.has_stretching_split());
    let mut x: Vec<f64> = (0..n).flat_map(pos).collect();
    for (i, v) in x.iter_mut().enumerate() {
        *v += 0.3 * ((i * 37 % 11) as f64 / 11.0 - 0.5);
    }
    let params = NewtonParams {
        linear_solver: LinearSolver::Krylov,
        homotopy: false,
        ..NewtonParams::default()
    };
    let stop = StopCriteria::default();
    let mut ignore = |_: &HistoryEntry| {};
    let mut observer = FnObserver(&mut ignore);
    let mut run = Run::new(Method::Newton, &stop, &mut observer);
    let mut g = vec![0.0; x.len()];
    let (mut e, mut h) =
        assemble(&energy, &x, &mut g, params.psd_projection, 1.0, &mut run).unwrap();
    let mut stepper = Stepper::new(&h, &params);
    let mut steps = 0;
    while norm(&g) > 1e-9 && steps < 60 {
        let Ok(step) = stepper.step(&energy, &x, e, &g, h, &mut run) else {
            break;
        };
        steps += 1;
        let (lower, factor) = stepper.solver.krylov_held_bytes().expect("Krylov");
        assert!(lower > 0, "the main matrix stays loaded");
        assert_eq!(factor, 0, "main factor kept after step {steps}");
        if let Some(s) = &stepper.stiff {
            assert_eq!(
                s.krylov_held_bytes(),
                Some((0, 0)),
                "corrector kept after step {steps}"
            );
        }
        x = step.x;
        (e, h) = assemble(&energy, &x, &mut g, params.psd_projection, 1.0, &mut run).unwrap();
    }
    assert!(
        stepper.corrections > 0,
        "the network must exercise the corrector"
    );
    assert!(
        norm(&g) <= 1e-6,
        "converged: |g| = {:e} after {steps}",
        norm(&g)
    );
}

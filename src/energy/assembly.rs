//! Assembly of value, gradient and sparse Hessian from local kernels.
//!
//! Lives here: [`Energy`], a weighted sum of [`Term`]s over one set of
//! vertices, and the one routine that evaluates any such sum. Assembly knows
//! no physics: it gathers stencil positions, calls the kernels (in parallel
//! with rayon when there are enough stencils), and scatters the local blocks
//! into global vectors and a [`SymmetricCsc`] whose pattern is computed once.
//!
//! Scatter is sequential in stencil order, so results are bitwise
//! reproducible whatever the thread count. Per-stencil PSD projection of
//! local Hessians is an option ([`HessianOptions`]).
//!
//! May be touched: performance (buffer reuse, thresholds); keep the
//! deterministic scatter order.

use std::sync::OnceLock;

use rayon::prelude::*;

use super::sparse::SymmetricCsc;
use super::term::{EnergyPart, Order, Term, TermRole};

/// Stencils below this count are evaluated on one thread.
const PARALLEL_THRESHOLD: usize = 2048;

/// One term with its weight (a modulus such as `k_l` or `kθ`).
pub struct WeightedTerm {
    pub weight: f64,
    pub term: Box<dyn Term>,
}

impl WeightedTerm {
    /// Whether the term belongs to the stretching part of the energy.
    pub fn is_stretching(&self) -> bool {
        self.term.role().part() == EnergyPart::Stretching
    }
}

/// Options for Hessian assembly.
#[derive(Debug, Clone, Copy, Default)]
pub struct HessianOptions {
    /// Project every local (weighted) Hessian onto the PSD cone before
    /// scattering (eigenvalues clamped at zero). A convex model of a
    /// nonconvex energy: a globaliser far from the minimum, not an exact
    /// Hessian.
    pub project_psd: bool,
}

/// A weighted sum of energy terms over `n_vertices` vertices in 3D.
///
/// Degrees of freedom are `x[3v + d]`.
pub struct Energy {
    n_vertices: usize,
    /// The first `points` vertices are points; the rest are directors
    /// (vectors: a rigid motion rotates but does not translate them).
    points: usize,
    terms: Vec<WeightedTerm>,
    pattern: OnceLock<Pattern>,
}

/// Result of evaluating every term separately.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct TermValue {
    pub name: String,
    /// What the term is; the part of the energy it belongs to follows.
    pub role: TermRole,
    pub weight: f64,
    /// Weighted value `weight · Σ_s E_s`.
    pub value: f64,
}

struct Pattern {
    col_ptr: std::sync::Arc<[usize]>,
    row_idx: std::sync::Arc<[u32]>,
    diag: std::sync::Arc<[usize]>,
    /// Per term, per stencil, per (a, b) local vertex pair: index in
    /// `values` of the entry (row 3·v_a, column 3·v_b). 32-bit, as the
    /// row indices (issue 10 item 3: 0.16 KB/vertex on the lattice).
    scatter: Vec<Vec<u32>>,
    /// Per term, offsets into `scatter[t]` for each stencil.
    scatter_offsets: Vec<Vec<u32>>,
}

impl Energy {
    /// An energy over `n_vertices` vertices with no terms yet.
    pub fn new(n_vertices: usize) -> Self {
        Self {
            n_vertices,
            points: n_vertices,
            terms: Vec::new(),
            pattern: OnceLock::new(),
        }
    }

    /// The same energy with vertices `points..` directors rather than
    /// points (a ribbon's edge directors): its rigid modes rotate them
    /// without translating them ([`rigid_modes_of`]).
    pub fn with_directors(mut self, points: usize) -> Self {
        assert!(
            points <= self.n_vertices,
            "{points} points of {}",
            self.n_vertices
        );
        self.points = points;
        self
    }

    /// Adds `weight · term`. Panics if a stencil names a vertex out of range.
    pub fn add_term(&mut self, weight: f64, term: Box<dyn Term>) -> &mut Self {
        for s in 0..term.n_stencils() {
            for &v in term.stencil(s) {
                assert!(
                    v < self.n_vertices,
                    "term {} stencil {s} uses vertex {v} >= {}",
                    term.name(),
                    self.n_vertices
                );
            }
        }
        self.terms.push(WeightedTerm { weight, term });
        self.pattern = OnceLock::new();
        self
    }

    /// Builder form of [`Energy::add_term`].
    pub fn with_term(mut self, weight: f64, term: Box<dyn Term>) -> Self {
        self.add_term(weight, term);
        self
    }

    pub fn n_vertices(&self) -> usize {
        self.n_vertices
    }
    pub fn dim(&self) -> usize {
        3 * self.n_vertices
    }
    pub fn terms(&self) -> &[WeightedTerm] {
        &self.terms
    }

    /// Total energy.
    pub fn value(&self, x: &[f64]) -> f64 {
        self.value_scaled(x, 1.0)
    }

    /// True if some terms belong to the stretching part ([`Term::role`])
    /// and some do not: the energy splits as `E = E_stretch + E_rest`.
    pub fn has_stretching_split(&self) -> bool {
        self.terms.iter().any(|t| t.is_stretching())
            && self.terms.iter().any(|t| !t.is_stretching())
    }

    /// Factor on term `t`'s weight in `E_stretch + soft_scale · E_rest`.
    fn factor(t: &WeightedTerm, soft_scale: f64) -> f64 {
        if t.is_stretching() {
            1.0
        } else {
            soft_scale
        }
    }

    /// `E_stretch + soft_scale · E_rest` (terms with factor 0 are not
    /// evaluated); `soft_scale = 1` is [`Energy::value`].
    pub fn value_scaled(&self, x: &[f64], soft_scale: f64) -> f64 {
        self.terms
            .iter()
            .filter(|t| Self::factor(t, soft_scale) != 0.0)
            .map(|t| Self::factor(t, soft_scale) * t.weight * term_value(t.term.as_ref(), x))
            .sum()
    }

    /// Each term's weighted value.
    pub fn term_values(&self, x: &[f64]) -> Vec<TermValue> {
        self.terms
            .iter()
            .map(|t| TermValue {
                name: t.term.name().to_string(),
                role: t.term.role(),
                weight: t.weight,
                value: t.weight
                    * per_stencil(t.term.as_ref(), x, Order::Value)
                        .values()
                        .sum::<f64>(),
            })
            .collect()
    }

    /// Unweighted per-stencil values of term `t` (for energy-density fields).
    pub fn stencil_values(&self, t: usize, x: &[f64]) -> Vec<f64> {
        per_stencil(self.terms[t].term.as_ref(), x, Order::Value)
            .values()
            .collect()
    }

    /// Energy and gradient (`g` is overwritten).
    pub fn value_gradient(&self, x: &[f64], g: &mut [f64]) -> f64 {
        self.value_gradient_scaled(x, g, 1.0)
    }

    /// [`Energy::value_gradient`] of `E_stretch + soft_scale · E_rest`.
    pub fn value_gradient_scaled(&self, x: &[f64], g: &mut [f64], soft_scale: f64) -> f64 {
        assert_eq!(x.len(), self.dim());
        assert_eq!(g.len(), self.dim());
        g.iter_mut().for_each(|v| *v = 0.0);
        let mut total = 0.0;
        for t in &self.terms {
            let factor = Self::factor(t, soft_scale);
            if factor == 0.0 {
                continue;
            }
            let (weight, term) = (factor * t.weight, t.term.as_ref());
            let value = if runs_sequentially(term) {
                value_gradient_sequential(term, x, weight, g)
            } else {
                value_gradient_batched(term, x, weight, g)
            };
            total += weight * value;
        }
        total
    }

    /// Energy, gradient and sparse Hessian.
    pub fn value_gradient_hessian(
        &self,
        x: &[f64],
        g: &mut [f64],
        options: HessianOptions,
    ) -> (f64, SymmetricCsc) {
        self.value_gradient_hessian_scaled(x, g, options, 1.0)
    }

    /// [`Energy::value_gradient_hessian`] of `E_stretch + soft_scale ·
    /// E_rest`, on the same sparsity pattern whatever `soft_scale` (so one
    /// symbolic factorisation serves every scale; terms with factor 0 are
    /// not evaluated and leave explicit zeros).
    pub fn value_gradient_hessian_scaled(
        &self,
        x: &[f64],
        g: &mut [f64],
        options: HessianOptions,
        soft_scale: f64,
    ) -> (f64, SymmetricCsc) {
        assert_eq!(x.len(), self.dim());
        assert_eq!(g.len(), self.dim());
        let pattern = self.pattern.get_or_init(|| self.build_pattern());
        let mut values = vec![0.0; pattern.row_idx.len()];
        g.iter_mut().for_each(|v| *v = 0.0);
        let mut total = 0.0;
        for (ti, wt) in self.terms.iter().enumerate() {
            let factor = Self::factor(wt, soft_scale);
            if factor == 0.0 {
                continue;
            }
            let (weight, term) = (factor * wt.weight, wt.term.as_ref());
            let mut value = 0.0;
            for range in batches(term) {
                let lo = range.start;
                let mut outs = per_stencil_range(term, x, Order::Hessian, range);
                if options.project_psd {
                    let sign = weight.signum();
                    let parallel = term.n_stencils() >= PARALLEL_THRESHOLD;
                    let mut blocks = outs.hessians_mut();
                    let project = |(i, h): (usize, &mut &mut [f64])| {
                        let m = 3 * term.stencil(lo + i).len();
                        project_psd(&mut h[..m * m], m, sign);
                    };
                    if parallel {
                        blocks.par_iter_mut().enumerate().for_each(project);
                    } else {
                        blocks.iter_mut().enumerate().for_each(project);
                    }
                }
                for i in 0..outs.len() {
                    let s = lo + i;
                    value += outs.value(i);
                    let st = term.stencil(s);
                    let n = st.len();
                    let gl = outs.gradient(i, n);
                    let hl = outs.hessian(i, n);
                    let sc = &pattern.scatter[ti][pattern.scatter_offsets[ti][s] as usize..];
                    add_gradient(g, st, gl, weight);
                    for a in 0..n {
                        for b in 0..n {
                            let base = sc[a * n + b] as usize;
                            let cb = st[b];
                            for d2 in 0..3 {
                                // column 3·cb + d2 starts at col_ptr; rows 3·v_a + d1
                                let col_start =
                                    pattern.col_ptr[3 * cb + d2] - pattern.col_ptr[3 * cb];
                                for d1 in 0..3 {
                                    values[base + col_start + d1] +=
                                        weight * hl[(3 * a + d1) * 3 * n + 3 * b + d2];
                                }
                            }
                        }
                    }
                }
            }
            total += weight * value;
        }
        let h = SymmetricCsc {
            n: self.dim(),
            col_ptr: pattern.col_ptr.clone(),
            row_idx: pattern.row_idx.clone(),
            values,
            diag: pattern.diag.clone(),
        };
        (total, h)
    }

    fn build_pattern(&self) -> Pattern {
        let nv = self.n_vertices;
        let mut nbrs: Vec<Vec<usize>> = (0..nv).map(|v| vec![v]).collect();
        for t in &self.terms {
            for s in 0..t.term.n_stencils() {
                let st = t.term.stencil(s);
                for &a in st {
                    for &b in st {
                        nbrs[b].push(a);
                    }
                }
            }
        }
        for n in &mut nbrs {
            n.sort_unstable();
            n.dedup();
        }
        let mut col_ptr = Vec::with_capacity(3 * nv + 1);
        let mut row_idx = Vec::with_capacity(nbrs.iter().map(|n| 9 * n.len()).sum());
        col_ptr.push(0);
        for col_vertex in nbrs.iter() {
            for _d2 in 0..3 {
                for &r in col_vertex {
                    for d1 in 0..3 {
                        row_idx.push(3 * r + d1);
                    }
                }
                col_ptr.push(row_idx.len());
            }
        }
        let mut diag = vec![0; 3 * nv];
        for (c, item) in diag.iter_mut().enumerate() {
            let rows = &row_idx[col_ptr[c]..col_ptr[c + 1]];
            *item = col_ptr[c] + rows.binary_search(&c).unwrap();
        }
        // 32-bit indices (the struct's doc): checked, a caller's bug past 2³²
        let index = |i: usize| u32::try_from(i).expect("sparse pattern: index beyond 32 bits");
        let mut scatter = Vec::new();
        let mut scatter_offsets = Vec::new();
        for t in &self.terms {
            let len: usize = (0..t.term.n_stencils())
                .map(|s| t.term.stencil(s).len().pow(2))
                .sum();
            let mut sc = Vec::with_capacity(len);
            let mut off = Vec::with_capacity(t.term.n_stencils());
            for s in 0..t.term.n_stencils() {
                off.push(index(sc.len()));
                let st = t.term.stencil(s);
                for &va in st {
                    for &vb in st {
                        let rank = nbrs[vb].binary_search(&va).unwrap();
                        sc.push(index(col_ptr[3 * vb] + 3 * rank));
                    }
                }
            }
            scatter.push(sc);
            scatter_offsets.push(off);
        }
        Pattern {
            col_ptr: col_ptr.into(),
            row_idx: SymmetricCsc::row_indices(row_idx),
            diag: diag.into(),
            scatter,
            scatter_offsets,
        }
    }

    /// Orthonormal basis of rigid-motion modes at `x` (3 translations and
    /// up to 3 infinitesimal rotations about the centroid). Every energy
    /// built from lengths and angles is invariant under them, so these are
    /// exact zero modes of its Hessian.
    pub fn rigid_modes(&self, x: &[f64]) -> Vec<Vec<f64>> {
        rigid_modes_of(x, self.points)
    }
}

/// Orthonormal rigid-motion modes of the point set `x` (`3n` values).
pub fn rigid_modes(x: &[f64]) -> Vec<Vec<f64>> {
    rigid_modes_of(x, x.len() / 3)
}

/// Orthonormal rigid-motion modes of `x` (`3n` values) whose first
/// `points` 3-vectors are points and the rest directors: translations move
/// the points only; rotations `ω × (p − c)` turn the points about their
/// centroid `c` and `ω × d` the directors.
pub fn rigid_modes_of(x: &[f64], points: usize) -> Vec<Vec<f64>> {
    let n = x.len() / 3;
    let mut c = [0.0; 3];
    for v in 0..points {
        for d in 0..3 {
            c[d] += x[3 * v + d] / points as f64;
        }
    }
    let mut modes: Vec<Vec<f64>> = Vec::new();
    for d in 0..3 {
        let mut m = vec![0.0; 3 * n];
        for v in 0..points {
            m[3 * v + d] = 1.0;
        }
        modes.push(m);
    }
    for axis in 0..3 {
        let mut m = vec![0.0; 3 * n];
        for v in 0..n {
            let base = if v < points { c } else { [0.0; 3] };
            let p = [
                x[3 * v] - base[0],
                x[3 * v + 1] - base[1],
                x[3 * v + 2] - base[2],
            ];
            let mut e = [0.0; 3];
            e[axis] = 1.0;
            let r = [
                e[1] * p[2] - e[2] * p[1],
                e[2] * p[0] - e[0] * p[2],
                e[0] * p[1] - e[1] * p[0],
            ];
            m[3 * v..3 * v + 3].copy_from_slice(&r);
        }
        modes.push(m);
    }
    // Gram–Schmidt, dropping dependent modes (e.g. rotation about the
    // normal of a straight line of points).
    let mut basis: Vec<Vec<f64>> = Vec::new();
    for mut m in modes {
        for b in &basis {
            let dot: f64 = m.iter().zip(b).map(|(a, b)| a * b).sum();
            m.iter_mut().zip(b).for_each(|(a, b)| *a -= dot * b);
        }
        for b in &basis {
            let dot: f64 = m.iter().zip(b).map(|(a, b)| a * b).sum();
            m.iter_mut().zip(b).for_each(|(a, b)| *a -= dot * b);
        }
        let norm = m.iter().map(|a| a * a).sum::<f64>().sqrt();
        let scale = (n as f64).sqrt() * (1.0 + x.iter().fold(0.0f64, |a, b| a.max(b.abs())));
        if norm > 1e-10 * scale {
            m.iter_mut().for_each(|a| *a /= norm);
            basis.push(m);
        }
    }
    basis
}

/// Every stencil's local result, in chunks of [`CHUNK`] stencils with a
/// fixed stride per stencil (`3 n_max` for gradients, `(3 n_max)²` for
/// Hessians), so the parallel phase allocates per chunk, not per stencil.
pub(crate) struct LocalOuts {
    chunks: Vec<Chunk>,
    /// `3 n_max`.
    pub stride: usize,
    n: usize,
}

struct Chunk {
    values: Vec<f64>,
    gradients: Vec<f64>,
    hessians: Vec<f64>,
}

/// Stencils per parallel work item.
const CHUNK: usize = 256;

/// Stencils whose local results are held at once by the Hessian assembly
/// (a multiple of [`CHUNK`]): the local blocks of a whole term were the
/// largest allocation of a large assembly (the lattice's angular springs,
/// 3 stencils of 81 entries a vertex: 1.9 KB/vertex; the continuum's
/// one-rings, up to 441 a vertex), now at most this many stencils' worth.
const BATCH: usize = 64 * CHUNK;

/// The stencil ranges of `term` that [`BATCH`] allows at once, in order.
fn batches(term: &dyn Term) -> impl Iterator<Item = std::ops::Range<usize>> {
    let n = term.n_stencils();
    (0..n.div_ceil(BATCH)).map(move |b| b * BATCH..((b + 1) * BATCH).min(n))
}

impl LocalOuts {
    pub fn len(&self) -> usize {
        self.n
    }
    pub fn value(&self, s: usize) -> f64 {
        self.chunks[s / CHUNK].values[s % CHUNK]
    }
    pub fn values(&self) -> impl Iterator<Item = f64> + '_ {
        self.chunks.iter().flat_map(|c| c.values.iter().copied())
    }
    /// Gradient of stencil `s` (`3n` entries for its `n` vertices).
    pub fn gradient(&self, s: usize, n: usize) -> &[f64] {
        let i = s % CHUNK;
        &self.chunks[s / CHUNK].gradients[i * self.stride..i * self.stride + 3 * n]
    }
    /// Hessian of stencil `s` (`3n × 3n`, row major).
    pub fn hessian(&self, s: usize, n: usize) -> &[f64] {
        let m = 3 * n;
        let h = self.stride * self.stride;
        let i = s % CHUNK;
        &self.chunks[s / CHUNK].hessians[i * h..i * h + m * m]
    }
    /// Mutable Hessian buffers (full stride) of every stencil, in order.
    fn hessians_mut(&mut self) -> Vec<&mut [f64]> {
        let h = self.stride * self.stride;
        self.chunks
            .iter_mut()
            .flat_map(|c| c.hessians.chunks_mut(h.max(1)))
            .collect()
    }
}

/// Whether `term` is evaluated on this thread alone: below
/// [`PARALLEL_THRESHOLD`] stencils, or in a one-thread pool (a sweep's
/// cases). Value and gradient then skip the per-chunk buffers
/// ([`value_gradient_sequential`]).
fn runs_sequentially(term: &dyn Term) -> bool {
    term.n_stencils() < PARALLEL_THRESHOLD || rayon::current_num_threads() == 1
}

/// `Σ_s E_s` of `term` (unweighted), summed in stencil order.
pub(crate) fn term_value(term: &dyn Term, x: &[f64]) -> f64 {
    if !runs_sequentially(term) {
        return per_stencil(term, x, Order::Value).values().sum::<f64>();
    }
    let stride = 3 * term.max_stencil_size();
    let mut xv = vec![0.0; stride];
    (0..term.n_stencils())
        .map(|s| {
            let m = gather(term.stencil(s), x, &mut xv);
            term.local(s, &xv[..m], Order::Value, &mut [], &mut [])
        })
        .sum::<f64>()
}

/// Copies the positions of `stencil`'s vertices into `xv`; returns how
/// many coordinates (3 per vertex).
fn gather(stencil: &[usize], x: &[f64], xv: &mut [f64]) -> usize {
    for (a, &v) in stencil.iter().enumerate() {
        xv[3 * a..3 * a + 3].copy_from_slice(&x[3 * v..3 * v + 3]);
    }
    3 * stencil.len()
}

/// `g[stencil] += weight · gl`: one stencil's local gradient scattered.
#[inline]
fn add_gradient(g: &mut [f64], stencil: &[usize], gl: &[f64], weight: f64) {
    for (a, &v) in stencil.iter().enumerate() {
        for d in 0..3 {
            g[3 * v + d] += weight * gl[3 * a + d];
        }
    }
}

/// Unweighted value of `term`, its gradient times `weight` added into `g`:
/// each stencil's gradient scattered as soon as its kernel returns (no
/// chunk buffers: one-thread CG 5–10 % faster at 1 500 vertices, ~25 % at
/// 3 000; the manual (docs/), Choices, *Assembly*). The same floating-point operations
/// in the same order as [`value_gradient_batched`]: bitwise the same
/// result (tested).
fn value_gradient_sequential(term: &dyn Term, x: &[f64], weight: f64, g: &mut [f64]) -> f64 {
    let stride = 3 * term.max_stencil_size();
    let (mut xv, mut gl) = (vec![0.0; stride], vec![0.0; stride]);
    let mut value = 0.0;
    for s in 0..term.n_stencils() {
        let st = term.stencil(s);
        let m = gather(st, x, &mut xv);
        gl[..m].iter_mut().for_each(|v| *v = 0.0);
        value += term.local(s, &xv[..m], Order::Gradient, &mut gl[..m], &mut []);
        add_gradient(g, st, &gl[..m], weight);
    }
    value
}

/// [`value_gradient_sequential`] with the kernels run in parallel chunks
/// (batches of [`BATCH`] stencils), scattered in stencil order.
fn value_gradient_batched(term: &dyn Term, x: &[f64], weight: f64, g: &mut [f64]) -> f64 {
    let mut value = 0.0;
    for range in batches(term) {
        let lo = range.start;
        let outs = per_stencil_range(term, x, Order::Gradient, range);
        for i in 0..outs.len() {
            value += outs.value(i);
            let st = term.stencil(lo + i);
            add_gradient(g, st, outs.gradient(i, st.len()), weight);
        }
    }
    value
}

/// Evaluates every stencil of `term`, in parallel above a threshold; the
/// output is in stencil order either way (and bitwise identical).
pub(crate) fn per_stencil(term: &dyn Term, x: &[f64], order: Order) -> LocalOuts {
    per_stencil_range(term, x, order, 0..term.n_stencils())
}

/// [`per_stencil`] for the stencils `range` only; the output's stencil `i`
/// is the term's stencil `range.start + i`. Whether the chunks run in
/// parallel depends on the term's stencil count, not on the range, so a
/// term's results do not depend on how its stencils are batched.
pub(crate) fn per_stencil_range(
    term: &dyn Term,
    x: &[f64],
    order: Order,
    range: std::ops::Range<usize>,
) -> LocalOuts {
    let total = term.n_stencils();
    let start = range.start;
    let n = range.end - range.start;
    let stride = 3 * term.max_stencil_size();
    let gstride = if order >= Order::Gradient { stride } else { 0 };
    let hstride = if order == Order::Hessian {
        stride * stride
    } else {
        0
    };
    let eval_chunk = |c: usize| {
        let lo = c * CHUNK;
        let hi = (lo + CHUNK).min(n);
        let len = hi - lo;
        let (lo, hi) = (start + lo, start + hi);
        let mut values = vec![0.0; len];
        let mut gradients = vec![0.0; len * gstride];
        let mut hessians = vec![0.0; len * hstride];
        let mut xv = vec![0.0; stride];
        for (i, s) in (lo..hi).enumerate() {
            let st = term.stencil(s);
            let m = 3 * st.len();
            for (a, &v) in st.iter().enumerate() {
                xv[3 * a..3 * a + 3].copy_from_slice(&x[3 * v..3 * v + 3]);
            }
            let g: &mut [f64] = if gstride > 0 {
                &mut gradients[i * gstride..i * gstride + m]
            } else {
                &mut []
            };
            let h: &mut [f64] = if hstride > 0 {
                &mut hessians[i * hstride..i * hstride + m * m]
            } else {
                &mut []
            };
            values[i] = term.local(s, &xv[..m], order, g, h);
        }
        Chunk {
            values,
            gradients,
            hessians,
        }
    };
    let n_chunks = n.div_ceil(CHUNK);
    let chunks: Vec<Chunk> = if total >= PARALLEL_THRESHOLD {
        (0..n_chunks).into_par_iter().map(eval_chunk).collect()
    } else {
        (0..n_chunks).map(eval_chunk).collect()
    };
    LocalOuts { chunks, stride, n }
}

/// Clamps the eigenvalues of the symmetric `m × m` row-major matrix `h` at
/// zero (for `sign ≥ 0`; a negative-weight term is projected the other way
/// so the weighted block ends up PSD).
fn project_psd(h: &mut [f64], m: usize, sign: f64) {
    let mat = nalgebra::DMatrix::from_row_slice(m, m, h);
    let sym = (&mat + mat.transpose()) * 0.5;
    let eig = nalgebra::SymmetricEigen::new(sym);
    let mut vals = eig.eigenvalues.clone();
    for v in vals.iter_mut() {
        if sign >= 0.0 {
            *v = v.max(0.0);
        } else {
            *v = v.min(0.0);
        }
    }
    let rebuilt =
        &eig.eigenvectors * nalgebra::DMatrix::from_diagonal(&vals) * eig.eigenvectors.transpose();
    for r in 0..m {
        for c in 0..m {
            h[r * m + c] = rebuilt[(r, c)];
        }
    }
}

#[cfg(test)]
mod tests;

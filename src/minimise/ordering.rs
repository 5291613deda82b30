//! Fill-reducing orderings for Newton's sparse Cholesky (issue 10, item 2).
//!
//! Lives here: [`vertex_graph`] (the graph of the 3×3 blocks of a Hessian),
//! [`nested_dissection`] (George's automatic nested dissection on a graph,
//! separators from rooted level structures) and [`expand_blocks`] (a
//! vertex permutation expanded to the unknowns).
//!
//! Why: faer's AMD on the scalar Hessian gives nnz(L) growing like V^1.3
//! on the Möbius bands (fill 25 KB/vertex at 7·10⁵ vertices). A band is a
//! long, narrow, closed strip; nested dissection cuts it across its width
//! into halves, recursively, and numbers each separator after the two
//! halves, so the fill is that of dense separators of size ~width. The
//! separator is the middle level of a breadth-first level structure from a
//! pseudo-peripheral vertex (George & Liu, *Computer Solution of Large
//! Sparse Positive Definite Systems*, 1981, §8): every path between levels
//! `< j` and `> j` crosses level `j`, so removing it disconnects them — on
//! any graph, with no coordinates, a seam or an orientation. Vertices of
//! the separator with no neighbour beyond it are given back to the near
//! half (they separate nothing). Parts of at most [`LEAF_SIZE`] vertices
//! are numbered in breadth-first order.
//!
//! The ordering is only a permutation: it changes the fill and the
//! round-off of the factor, never what is solved. `ShiftedCholesky` picks,
//! per pattern, whichever of this and AMD factors in fewer flops; the
//! measurements are in the the manual (docs/) (Newton section) and the benchmark
//! `cargo bench -p latcon-lattice --bench ordering`.

use std::collections::VecDeque;

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::perm::PermRef;
use faer::sparse::linalg::amd;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, SymbolicCholesky, SymmetricOrdering,
};
use faer::sparse::{SymbolicSparseColMat, SymbolicSparseColMatRef};
use faer::Side;

use super::factor_counts::factor_counts;
use crate::energy::SymmetricCsc;

/// Which fill-reducing ordering a symbolic factorisation used.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ordering {
    /// faer's AMD on the scalar pattern (objectives without 3×3 blocks).
    AmdScalar,
    /// AMD on the vertex graph, expanded to the unknowns.
    AmdVertex,
    /// [`nested_dissection`] on the vertex graph, expanded.
    NestedDissection,
}

/// The symbolic Cholesky of the lower-triangle `pattern` of `h`, with the
/// ordering whose numeric factorisation takes fewer flops
/// ([`factor_counts`]; a Newton run factors many times per analysis): AMD
/// and nested dissection on the vertex graph when `h` has 3×3 blocks (AMD
/// is tried first and kept on a tie), AMD on the scalar pattern otherwise.
/// `None` if faer fails (out of memory, index overflow). (Until
/// 2026-12-22 the smaller factor storage was kept; on the a = 4π, m = 16
/// band that kept AMD, whose factorisation takes 17 % more flops than
/// nested dissection's for 6 % less storage.)
pub fn symbolic_cholesky(
    pattern: SymbolicSparseColMatRef<'_, usize>,
    h: &SymmetricCsc,
) -> Option<(SymbolicCholesky<usize>, Ordering)> {
    let analyse = |ordering: SymmetricOrdering<'_, usize>| {
        factorize_symbolic_cholesky(pattern, Side::Lower, ordering, Default::default()).ok()
    };
    if h.n % 3 != 0 || h.n / 3 <= LEAF_SIZE {
        return analyse(SymmetricOrdering::Amd).map(|s| (s, Ordering::AmdScalar));
    }
    let graph = vertex_graph(h, 3);
    let mut best: Option<(SymbolicCholesky<usize>, Ordering, u64)> = None;
    for (order, kind) in [
        (amd_order(&graph), Ordering::AmdVertex),
        (Some(nested_dissection(&graph)), Ordering::NestedDissection),
    ] {
        let Some(order) = order else { continue };
        let (forward, inverse) = expand_blocks(&order, 3);
        let perm = PermRef::new_checked(&forward, &inverse, h.n);
        if let Some(symbolic) = analyse(SymmetricOrdering::Custom(perm)) {
            let flops = factor_counts(&symbolic).flops;
            if best.as_ref().is_none_or(|b| flops < b.2) {
                best = Some((symbolic, kind, flops));
            }
        }
    }
    best.map(|(s, kind, _)| (s, kind))
        .or_else(|| analyse(SymmetricOrdering::Amd).map(|s| (s, Ordering::AmdScalar)))
}

/// faer's AMD on `graph` (as the lower triangle with diagonal); `None` if
/// it fails.
fn amd_order(graph: &Graph) -> Option<Vec<usize>> {
    let n = graph.len();
    let (mut col_ptr, mut rows) = (Vec::with_capacity(n + 1), Vec::new());
    col_ptr.push(0);
    for v in 0..n {
        rows.push(v);
        let start = rows.len();
        rows.extend(graph.neighbours(v).iter().filter(|&&w| w > v));
        rows[start..].sort_unstable();
        col_ptr.push(rows.len());
    }
    let pattern = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, rows);
    let (mut forward, mut inverse) = (vec![0usize; n], vec![0usize; n]);
    let mut buf = MemBuffer::try_new(amd::order_scratch::<usize>(n, pattern.compute_nnz())).ok()?;
    amd::order(
        &mut forward,
        &mut inverse,
        pattern.as_ref(),
        amd::Control::default(),
        MemStack::new(&mut buf),
    )
    .ok()?;
    Some(forward)
}

/// Parts with at most this many vertices are not dissected further.
pub const LEAF_SIZE: usize = 48;

/// Adjacency of a graph in compressed rows: the neighbours of `v` are
/// `adjacency[offsets[v]..offsets[v + 1]]` (no self loops).
#[derive(Debug, Clone, PartialEq)]
pub struct Graph {
    pub offsets: Vec<usize>,
    pub adjacency: Vec<usize>,
}

impl Graph {
    /// Number of vertices.
    pub fn len(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Whether the graph has no vertices.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn neighbours(&self, v: usize) -> &[usize] {
        &self.adjacency[self.offsets[v]..self.offsets[v + 1]]
    }
}

/// The graph of `h`'s `block × block` blocks: vertex `i` holds unknowns
/// `block·i .. block·i + block`, and `i ~ j` if any entry couples them.
///
/// # Panics
/// If `block` is 0 or does not divide `h.n`.
pub fn vertex_graph(h: &SymmetricCsc, block: usize) -> Graph {
    assert!(block > 0 && h.n % block == 0, "block must divide n");
    let nv = h.n / block;
    let mut offsets = Vec::with_capacity(nv + 1);
    let mut adjacency = Vec::new();
    offsets.push(0);
    let mut mark = vec![usize::MAX; nv];
    for v in 0..nv {
        for c in block * v..block * (v + 1) {
            for &r in &h.row_idx[h.col_ptr[c]..h.col_ptr[c + 1]] {
                let w = r as usize / block;
                if w != v && mark[w] != v {
                    mark[w] = v;
                    adjacency.push(w);
                }
            }
        }
        offsets.push(adjacency.len());
    }
    Graph { offsets, adjacency }
}

/// A nested-dissection ordering of `graph`: `order[i]` is the vertex
/// numbered `i` (each part before its separator).
pub fn nested_dissection(graph: &Graph) -> Vec<usize> {
    let n = graph.len();
    let mut order = Vec::with_capacity(n);
    // part[v]: the id of the part v currently belongs to; usize::MAX once
    // numbered or in a separator awaiting its number
    let mut part = vec![0usize; n];
    let mut next_part = 1usize;
    let mut level = vec![usize::MAX; n];
    // work stack: parts to dissect, and separators to number once the
    // parts above them on the stack are done
    enum Task {
        Dissect(Vec<usize>),
        Number(Vec<usize>),
    }
    let mut stack = vec![Task::Dissect((0..n).collect())];
    while let Some(task) = stack.pop() {
        match task {
            Task::Number(vertices) => order.extend(vertices),
            Task::Dissect(vertices) => {
                for component in components(graph, &vertices, &part, &mut level) {
                    let id = next_part;
                    next_part += 1;
                    for &v in &component {
                        part[v] = id;
                    }
                    if component.len() <= LEAF_SIZE {
                        let bfs = levels(graph, component[0], id, &part, &mut level).0;
                        reset(&bfs, &mut level);
                        for &v in &bfs {
                            part[v] = usize::MAX;
                        }
                        order.extend(bfs);
                        continue;
                    }
                    match split(graph, &component, id, &part, &mut level) {
                        None => {
                            for &v in &component {
                                part[v] = usize::MAX;
                            }
                            order.extend(component);
                        }
                        Some((near, far, separator)) => {
                            for &v in &separator {
                                part[v] = usize::MAX;
                            }
                            let (a, b) = (next_part, next_part + 1);
                            next_part += 2;
                            for &v in &near {
                                part[v] = a;
                            }
                            for &v in &far {
                                part[v] = b;
                            }
                            stack.push(Task::Number(separator));
                            stack.push(Task::Dissect(far));
                            stack.push(Task::Dissect(near));
                        }
                    }
                }
            }
        }
    }
    debug_assert_eq!(order.len(), n);
    order
}

/// The connected components of the subgraph induced by `vertices` (all in
/// one part, `part[vertices[0]]`).
fn components(
    graph: &Graph,
    vertices: &[usize],
    part: &[usize],
    seen: &mut [usize],
) -> Vec<Vec<usize>> {
    let Some(&first) = vertices.first() else {
        return Vec::new();
    };
    let id = part[first];
    let stamp = usize::MAX - 1;
    let mut out = Vec::new();
    let mut queue = VecDeque::new();
    for &s in vertices {
        if seen[s] == stamp {
            continue;
        }
        seen[s] = stamp;
        queue.push_back(s);
        let mut component = Vec::new();
        while let Some(v) = queue.pop_front() {
            component.push(v);
            for &w in graph.neighbours(v) {
                if part[w] == id && seen[w] != stamp {
                    seen[w] = stamp;
                    queue.push_back(w);
                }
            }
        }
        out.push(component);
    }
    for &v in vertices {
        seen[v] = usize::MAX;
    }
    out
}

/// Breadth-first order from `root` within part `id`, and the number of
/// levels; `level[v]` is left holding each vertex's distance.
fn levels(
    graph: &Graph,
    root: usize,
    id: usize,
    part: &[usize],
    level: &mut [usize],
) -> (Vec<usize>, usize) {
    let mut order = vec![root];
    level[root] = 0;
    let mut head = 0;
    while head < order.len() {
        let v = order[head];
        head += 1;
        for &w in graph.neighbours(v) {
            if part[w] == id && level[w] == usize::MAX {
                level[w] = level[v] + 1;
                order.push(w);
            }
        }
    }
    let depth = level[*order.last().unwrap()] + 1;
    (order, depth)
}

/// Clears the `level` marks of `vertices`.
fn reset(vertices: &[usize], level: &mut [usize]) {
    for &v in vertices {
        level[v] = usize::MAX;
    }
}

/// Splits a connected part into (near, far, separator) by the middle level
/// of a level structure from a pseudo-peripheral vertex; `None` if the
/// structure has fewer than 3 levels (nothing to separate).
fn split(
    graph: &Graph,
    component: &[usize],
    id: usize,
    part: &[usize],
    level: &mut [usize],
) -> Option<(Vec<usize>, Vec<usize>, Vec<usize>)> {
    // pseudo-peripheral root (George & Liu): restart from a vertex of
    // least degree in the last level while the eccentricity grows
    let mut root = component[0];
    let (mut bfs, mut depth) = levels(graph, root, id, part, level);
    loop {
        let last = depth - 1;
        let candidate = bfs
            .iter()
            .rev()
            .take_while(|&&v| level[v] == last)
            .copied()
            .min_by_key(|&v| graph.neighbours(v).len())
            .unwrap();
        reset(&bfs, level);
        let (bfs2, depth2) = levels(graph, candidate, id, part, level);
        if depth2 > depth {
            root = candidate;
            bfs = bfs2;
            depth = depth2;
        } else {
            reset(&bfs2, level);
            let again = levels(graph, root, id, part, level);
            bfs = again.0;
            depth = again.1;
            break;
        }
    }
    if depth < 3 {
        reset(&bfs, level);
        return None;
    }
    // the level where the breadth-first count passes half the part
    let half = component.len() / 2;
    let middle = level[bfs[half]].clamp(1, depth - 2);
    let (mut near, mut far, mut separator) = (Vec::new(), Vec::new(), Vec::new());
    for &v in &bfs {
        let l = level[v];
        if l < middle {
            near.push(v);
        } else if l > middle {
            far.push(v);
        } else if graph
            .neighbours(v)
            .iter()
            .any(|&w| part[w] == id && level[w] == middle + 1)
        {
            separator.push(v);
        } else {
            // touches nothing beyond: it separates nothing
            near.push(v);
        }
    }
    reset(&bfs, level);
    Some((near, far, separator))
}

/// Expands a vertex order to the unknowns of `block`-sized blocks:
/// returns `(forward, inverse)` with `forward[i]` the unknown numbered `i`.
pub fn expand_blocks(order: &[usize], block: usize) -> (Vec<usize>, Vec<usize>) {
    let n = order.len() * block;
    let forward: Vec<usize> = (0..n)
        .map(|i| block * order[i / block] + i % block)
        .collect();
    let mut inverse = vec![0usize; n];
    for (i, &f) in forward.iter().enumerate() {
        inverse[f] = i;
    }
    (forward, inverse)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The path, grid and ring graphs as adjacency lists.
    fn graph_from_edges(n: usize, edges: &[(usize, usize)]) -> Graph {
        let mut lists = vec![Vec::new(); n];
        for &(a, b) in edges {
            lists[a].push(b);
            lists[b].push(a);
        }
        let mut offsets = vec![0];
        let mut adjacency = Vec::new();
        for l in lists {
            adjacency.extend(l);
            offsets.push(adjacency.len());
        }
        Graph { offsets, adjacency }
    }

    fn grid(nx: usize, ny: usize, ring: bool) -> Graph {
        let id = |i: usize, j: usize| j * nx + i;
        let mut edges = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                if i + 1 < nx {
                    edges.push((id(i, j), id(i + 1, j)));
                } else if ring {
                    edges.push((id(i, j), id(0, j)));
                }
                if j + 1 < ny {
                    edges.push((id(i, j), id(i, j + 1)));
                }
            }
        }
        graph_from_edges(nx * ny, &edges)
    }

    fn is_permutation(order: &[usize], n: usize) -> bool {
        let mut seen = vec![false; n];
        order.len() == n
            && order
                .iter()
                .all(|&v| v < n && !std::mem::replace(&mut seen[v], true))
    }

    /// Number of nonzeros of the Cholesky factor of the graph's matrix in
    /// the given order (symbolic elimination, quadratic: small graphs).
    fn factor_nonzeros(graph: &Graph, order: &[usize]) -> usize {
        let n = graph.len();
        let mut position = vec![0; n];
        for (i, &v) in order.iter().enumerate() {
            position[v] = i;
        }
        let edges = (0..n).flat_map(|v| graph.neighbours(v).iter().map(move |&w| (v, w)));
        crate::minimise::factor_counts::counts_by_elimination(n, edges, &position).0 as usize
    }

    #[test]
    fn orders_are_permutations_on_disconnected_and_tiny_graphs() {
        for g in [
            grid(1, 1, false),
            grid(7, 1, false),
            grid(40, 30, false),
            grid(120, 9, true),
            graph_from_edges(200, &[(0, 1), (5, 6), (6, 7)]),
        ] {
            assert!(is_permutation(&nested_dissection(&g), g.len()));
        }
    }

    /// A separator is numbered after both parts it separates: on a path of
    /// 1000 vertices the last vertex numbered must have neighbours numbered
    /// on both sides (it is a cut vertex). Fails for breadth-first order.
    #[test]
    fn the_last_vertex_is_a_separator() {
        let edges: Vec<_> = (0..999).map(|i| (i, i + 1)).collect();
        let g = graph_from_edges(1000, &edges);
        let order = nested_dissection(&g);
        let last = *order.last().unwrap();
        assert!(last > 0 && last < 999, "last vertex {last} is an end");
    }

    /// On a 60 × 60 grid the natural (banded) order fills its whole band,
    /// ≈ n·nx = 216 000 nonzeros; nested dissection's fill is O(n log n),
    /// at most ≈ (31/8)·n·log₂n ≈ 165 000 asymptotically (George 1973),
    /// so it must come in under half the band (measured: 76 506). Fails
    /// for an ordering that numbers separators first or keeps the natural
    /// order.
    #[test]
    fn nested_dissection_fills_less_than_the_band_on_a_grid() {
        let g = grid(60, 60, false);
        let natural: Vec<usize> = (0..g.len()).collect();
        let banded = factor_nonzeros(&g, &natural);
        let nd = factor_nonzeros(&g, &nested_dissection(&g));
        assert!(2 * nd < banded, "nested dissection {nd} vs banded {banded}");
    }

    /// `(deg + 1)·I₃` blocks on the diagonal, `−I₃` (plus a weak coupling
    /// of the components) between neighbours: symmetric, diagonally
    /// dominant, so positive definite.
    fn block_laplacian(graph: &Graph) -> SymmetricCsc {
        let nv = graph.len();
        let (mut col_ptr, mut row_idx, mut values, mut diag) =
            (vec![0], Vec::new(), Vec::new(), vec![0; 3 * nv]);
        for v in 0..nv {
            let mut nb: Vec<usize> = graph.neighbours(v).to_vec();
            nb.push(v);
            nb.sort_unstable();
            for a in 0..3 {
                for &w in &nb {
                    for b in 0..3 {
                        let value = if w == v {
                            if a == b {
                                graph.neighbours(v).len() as f64 + 1.0
                            } else {
                                0.0
                            }
                        } else if a == b {
                            -1.0
                        } else {
                            -0.01
                        };
                        if w == v && a == b {
                            diag[3 * v + a] = row_idx.len();
                        }
                        row_idx.push(3 * w + b);
                        values.push(value);
                    }
                }
                col_ptr.push(row_idx.len());
            }
        }
        SymmetricCsc {
            n: 3 * nv,
            col_ptr: col_ptr.into(),
            row_idx: SymmetricCsc::row_indices(row_idx),
            values,
            diag: diag.into(),
        }
    }

    /// On closed strips (rings 400 × 12 and 36 × 20, the shape of a band)
    /// the chosen ordering is the one of AMD and nested dissection whose
    /// factorisation takes fewer flops, and the factor solves the system
    /// (residual checked by multiplication). On the 36 × 20 ring the two
    /// criteria disagree (nested dissection stores less, AMD computes
    /// less), so choosing by storage fails here (shown), as does an
    /// ordering that corrupts the solve.
    #[test]
    fn the_cheaper_factor_is_chosen_and_solves() {
        for (nx, ny, criteria_disagree) in [(400, 12, false), (36, 20, true)] {
            let g = grid(nx, ny, true);
            let h = block_laplacian(&g);
            let mut chol = crate::minimise::newton::ShiftedCholesky::new(&h);
            // the graph symbolic_cholesky orders (its neighbour order, and
            // so the breadth-first separators, differ from `g`'s)
            let vg = vertex_graph(&h, 3);
            let counts: Vec<_> = [amd_order(&vg).unwrap(), nested_dissection(&vg)]
                .iter()
                .map(|order| {
                    let (f, i) = expand_blocks(order, 3);
                    let lower = h.to_faer_lower();
                    factor_counts(
                        &factorize_symbolic_cholesky(
                            lower.symbolic(),
                            Side::Lower,
                            SymmetricOrdering::Custom(PermRef::new_checked(&f, &i, h.n)),
                            Default::default(),
                        )
                        .unwrap(),
                    )
                })
                .collect();
            let storage_picks_amd = counts[0].stored_values <= counts[1].stored_values;
            let flops_pick_amd = counts[0].flops <= counts[1].flops;
            assert_eq!(
                storage_picks_amd != flops_pick_amd,
                criteria_disagree,
                "{counts:?}"
            );
            let (chosen, _) = symbolic_cholesky(h.to_faer_lower().symbolic(), &h).unwrap();
            let chosen = factor_counts(&chosen).flops;
            assert_eq!(chosen, counts[0].flops.min(counts[1].flops), "{counts:?}");
            check_solve(&h, &mut chol);
        }
    }

    fn check_solve(h: &SymmetricCsc, chol: &mut crate::minimise::newton::ShiftedCholesky) {
        assert!(chol.factor(0.0));
        let b: Vec<f64> = (0..h.n).map(|i| ((i * 37) % 11) as f64 - 5.0).collect();
        let mut x = b.clone();
        chol.solve_in_place(&mut x);
        let mut hx = vec![0.0; h.n];
        h.mul_vec(&x, &mut hx);
        let residual = hx
            .iter()
            .zip(&b)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max);
        assert!(residual < 1e-10, "residual {residual:e}");
    }

    #[test]
    fn expanded_blocks_are_inverse_permutations() {
        let (f, i) = expand_blocks(&[2, 0, 1], 3);
        assert_eq!(f, vec![6, 7, 8, 0, 1, 2, 3, 4, 5]);
        for (k, &v) in f.iter().enumerate() {
            assert_eq!(i[v], k);
        }
    }
}

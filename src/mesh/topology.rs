//! Triangle-mesh connectivity: faces, edges, boundary loops, one-rings.
//!
//! Lives here: [`TriMesh`], pure connectivity (no coordinates), and the
//! topological queries built from it (Euler characteristic, boundary loops,
//! orientability, ordered vertex links). Nothing here assumes a global
//! orientation: each face keeps the vertex order it was created with, and for
//! every face–edge pair we record whether the face runs along or against the
//! edge's canonical direction (`a < b`). A Möbius band is a valid `TriMesh`;
//! [`TriMesh::is_orientable`] tells it apart.
//!
//! May be touched: add queries; keep the constructor's checks (edge-manifold,
//! no degenerate faces).

use std::collections::HashMap;

/// Errors building a mesh from a face list.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum MeshError {
    #[error("face {face} uses vertex {vertex}, but the mesh has {n_vertices} vertices")]
    VertexOutOfRange {
        face: usize,
        vertex: usize,
        n_vertices: usize,
    },
    #[error("face {face} repeats a vertex: {vertices:?}")]
    DegenerateFace { face: usize, vertices: [usize; 3] },
    #[error("edge ({0}, {1}) is shared by more than two faces (non-manifold)")]
    NonManifoldEdge(usize, usize),
    #[error("faces {0} and {1} have the same three vertices")]
    DuplicateFace(usize, usize),
}

/// Connectivity of a triangle mesh, orientation-free.
///
/// Conventions:
/// * `faces[f]` is the vertex order the face was built with; it carries no
///   global meaning.
/// * `edges[e] = [a, b]` with `a < b`.
/// * `face_edges[f][k]` is the edge opposite corner `k`, i.e. joining
///   `faces[f][(k+1)%3]` and `faces[f][(k+2)%3]`;
///   `face_edge_along[f][k]` is true when the face visits that edge as
///   `a → b` (in its own vertex order).
/// * `edge_faces[e]` lists the one or two faces containing edge `e`.
#[derive(Debug, Clone)]
pub struct TriMesh {
    n_vertices: usize,
    faces: Vec<[usize; 3]>,
    edges: Vec<[usize; 2]>,
    face_edges: Vec<[usize; 3]>,
    face_edge_along: Vec<[bool; 3]>,
    edge_faces: Adjacency,
    vertex_faces: Adjacency,
    vertex_neighbours: Adjacency,
}

/// Lists of indices for `0..n`, in compressed rows: one allocation for
/// all lists (a `Vec<Vec<usize>>` costs a header and a heap block per
/// list: 0.4 KB/vertex for the three adjacencies of a lattice mesh, now
/// 0.18; issue 10 item 3).
#[derive(Debug, Clone)]
struct Adjacency {
    offsets: Vec<usize>,
    items: Vec<usize>,
}

impl Adjacency {
    /// `n` lists; `pairs` yields `(list, item)` in the order the items
    /// appear within each list.
    fn from_pairs(n: usize, pairs: impl Iterator<Item = (usize, usize)> + Clone) -> Self {
        let mut offsets = vec![0usize; n + 1];
        for (l, _) in pairs.clone() {
            offsets[l + 1] += 1;
        }
        for i in 0..n {
            offsets[i + 1] += offsets[i];
        }
        let mut fill = offsets.clone();
        let mut items = vec![0usize; offsets[n]];
        for (l, item) in pairs {
            items[fill[l]] = item;
            fill[l] += 1;
        }
        Self { offsets, items }
    }

    fn get(&self, i: usize) -> &[usize] {
        &self.items[self.offsets[i]..self.offsets[i + 1]]
    }

    fn get_mut(&mut self, i: usize) -> &mut [usize] {
        &mut self.items[self.offsets[i]..self.offsets[i + 1]]
    }
}

impl TriMesh {
    /// Builds the connectivity of `faces` over `n_vertices` vertices.
    ///
    /// Fails on out-of-range indices, repeated vertices in a face, duplicate
    /// faces, or an edge shared by more than two faces.
    pub fn new(n_vertices: usize, faces: Vec<[usize; 3]>) -> Result<Self, MeshError> {
        let mut seen_faces: HashMap<[usize; 3], usize> = HashMap::with_capacity(faces.len());
        for (f, tri) in faces.iter().enumerate() {
            for &v in tri {
                if v >= n_vertices {
                    return Err(MeshError::VertexOutOfRange {
                        face: f,
                        vertex: v,
                        n_vertices,
                    });
                }
            }
            if tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] {
                return Err(MeshError::DegenerateFace {
                    face: f,
                    vertices: *tri,
                });
            }
            let mut key = *tri;
            key.sort_unstable();
            if let Some(&g) = seen_faces.get(&key) {
                return Err(MeshError::DuplicateFace(g, f));
            }
            seen_faces.insert(key, f);
        }

        let mut edge_index: HashMap<[usize; 2], usize> = HashMap::with_capacity(faces.len() * 2);
        let mut edges = Vec::new();
        // built as nested lists (the manifold check needs their lengths as
        // it goes), stored compressed below
        let mut edge_faces: Vec<Vec<usize>> = Vec::new();
        let mut face_edges = Vec::with_capacity(faces.len());
        let mut face_edge_along = Vec::with_capacity(faces.len());
        for (f, tri) in faces.iter().enumerate() {
            let mut fe = [0; 3];
            let mut along = [false; 3];
            for k in 0..3 {
                let p = tri[(k + 1) % 3];
                let q = tri[(k + 2) % 3];
                let key = [p.min(q), p.max(q)];
                let e = *edge_index.entry(key).or_insert_with(|| {
                    edges.push(key);
                    edge_faces.push(Vec::new());
                    edges.len() - 1
                });
                edge_faces[e].push(f);
                if edge_faces[e].len() > 2 {
                    return Err(MeshError::NonManifoldEdge(key[0], key[1]));
                }
                fe[k] = e;
                along[k] = p < q;
            }
            face_edges.push(fe);
            face_edge_along.push(along);
        }

        let edge_faces = Adjacency::from_pairs(
            edges.len(),
            edge_faces
                .iter()
                .enumerate()
                .flat_map(|(e, fs)| fs.iter().map(move |&f| (e, f))),
        );
        let vertex_faces = Adjacency::from_pairs(
            n_vertices,
            faces
                .iter()
                .enumerate()
                .flat_map(|(f, tri)| tri.iter().map(move |&v| (v, f))),
        );
        let mut vertex_neighbours = Adjacency::from_pairs(
            n_vertices,
            edges.iter().flat_map(|&[a, b]| [(a, b), (b, a)]),
        );
        for v in 0..n_vertices {
            vertex_neighbours.get_mut(v).sort_unstable();
        }
        edges.shrink_to_fit();

        Ok(Self {
            n_vertices,
            faces,
            edges,
            face_edges,
            face_edge_along,
            edge_faces,
            vertex_faces,
            vertex_neighbours,
        })
    }

    pub fn n_vertices(&self) -> usize {
        self.n_vertices
    }
    pub fn n_faces(&self) -> usize {
        self.faces.len()
    }
    pub fn n_edges(&self) -> usize {
        self.edges.len()
    }
    pub fn faces(&self) -> &[[usize; 3]] {
        &self.faces
    }
    pub fn edges(&self) -> &[[usize; 2]] {
        &self.edges
    }
    pub fn face_edges(&self) -> &[[usize; 3]] {
        &self.face_edges
    }
    pub fn face_edge_along(&self) -> &[[bool; 3]] {
        &self.face_edge_along
    }
    /// The one or two faces containing edge `e`.
    pub fn edge_faces(&self, e: usize) -> &[usize] {
        self.edge_faces.get(e)
    }
    /// Faces incident to vertex `v` (unordered).
    pub fn vertex_faces(&self, v: usize) -> &[usize] {
        self.vertex_faces.get(v)
    }
    /// Vertices sharing an edge with `v`, sorted by index.
    pub fn vertex_neighbours(&self, v: usize) -> &[usize] {
        self.vertex_neighbours.get(v)
    }
    /// True when edge `e` lies on the boundary (one incident face).
    pub fn is_boundary_edge(&self, e: usize) -> bool {
        self.edge_faces.get(e).len() == 1
    }
    /// True when vertex `v` lies on a boundary edge.
    pub fn is_boundary_vertex(&self, v: usize) -> bool {
        self.vertex_faces.get(v).iter().any(|&f| {
            let k = self.faces[f].iter().position(|&w| w == v).unwrap();
            // the two edges of f incident to v are those opposite the other corners
            self.is_boundary_edge(self.face_edges[f][(k + 1) % 3])
                || self.is_boundary_edge(self.face_edges[f][(k + 2) % 3])
        })
    }

    /// Euler characteristic `χ = V − E + F`.
    pub fn euler_characteristic(&self) -> i64 {
        self.n_vertices as i64 - self.edges.len() as i64 + self.faces.len() as i64
    }

    /// Boundary edges (edges with a single face).
    pub fn boundary_edges(&self) -> Vec<usize> {
        (0..self.edges.len())
            .filter(|&e| self.is_boundary_edge(e))
            .collect()
    }

    /// Boundary loops as closed vertex sequences (first vertex not repeated).
    ///
    /// Each boundary vertex of an edge-manifold, vertex-manifold mesh has
    /// exactly two boundary edges, so loops are traced by walking from edge
    /// to edge. Loops come in order of their smallest boundary edge index.
    pub fn boundary_loops(&self) -> Vec<Vec<usize>> {
        let bedges = self.boundary_edges();
        let mut at_vertex: HashMap<usize, Vec<usize>> = HashMap::new();
        for &e in &bedges {
            let [a, b] = self.edges[e];
            at_vertex.entry(a).or_default().push(e);
            at_vertex.entry(b).or_default().push(e);
        }
        let mut used = vec![false; self.edges.len()];
        let mut loops = Vec::new();
        for &start in &bedges {
            if used[start] {
                continue;
            }
            let mut lp = Vec::new();
            let [first, mut cur] = self.edges[start];
            used[start] = true;
            lp.push(first);
            let mut e = start;
            while cur != first {
                lp.push(cur);
                let next = at_vertex[&cur]
                    .iter()
                    .copied()
                    .find(|&x| x != e && !used[x]);
                match next {
                    Some(n) => {
                        used[n] = true;
                        let [a, b] = self.edges[n];
                        cur = if a == cur { b } else { a };
                        e = n;
                    }
                    None => break, // non-manifold boundary vertex: stop this loop
                }
            }
            loops.push(lp);
        }
        loops
    }

    /// Whether faces can be oriented consistently (no global orientation is
    /// stored; this only answers the question).
    ///
    /// Propagates a relative sign face to face: across an interior edge the
    /// two faces are consistent when they traverse it in opposite directions.
    pub fn is_orientable(&self) -> bool {
        let mut sign: Vec<i8> = vec![0; self.faces.len()];
        for seed in 0..self.faces.len() {
            if sign[seed] != 0 {
                continue;
            }
            sign[seed] = 1;
            let mut stack = vec![seed];
            while let Some(f) = stack.pop() {
                for k in 0..3 {
                    let e = self.face_edges[f][k];
                    for &g in self.edge_faces.get(e) {
                        if g == f {
                            continue;
                        }
                        let kg = self.face_edges[g].iter().position(|&x| x == e).unwrap();
                        let same_dir = self.face_edge_along[f][k] == self.face_edge_along[g][kg];
                        // consistent orientation needs opposite traversal
                        let want = if same_dir { -sign[f] } else { sign[f] };
                        if sign[g] == 0 {
                            sign[g] = want;
                            stack.push(g);
                        } else if sign[g] != want {
                            return false;
                        }
                    }
                }
            }
        }
        true
    }

    /// Ordered link of vertex `v`: its neighbours in cyclic (interior) or path
    /// (boundary) order, so that consecutive entries span a face with `v`.
    ///
    /// Returns `(ring, closed)`. For a boundary vertex the path starts at one
    /// boundary neighbour and ends at the other. The direction of traversal is
    /// arbitrary (there is no global orientation).
    pub fn vertex_link(&self, v: usize) -> (Vec<usize>, bool) {
        // link edges: for each face (v, a, b) the pair (a, b)
        let mut adj: HashMap<usize, Vec<usize>> = HashMap::new();
        for &f in self.vertex_faces.get(v) {
            let tri = self.faces[f];
            let k = tri.iter().position(|&w| w == v).unwrap();
            let a = tri[(k + 1) % 3];
            let b = tri[(k + 2) % 3];
            adj.entry(a).or_default().push(b);
            adj.entry(b).or_default().push(a);
        }
        if adj.is_empty() {
            return (Vec::new(), false);
        }
        // a path end has one link neighbour; start there if any
        let mut start = *adj.keys().min().unwrap();
        let mut closed = true;
        let mut ends: Vec<usize> = adj
            .iter()
            .filter(|(_, n)| n.len() == 1)
            .map(|(&k, _)| k)
            .collect();
        ends.sort_unstable();
        if let Some(&e) = ends.first() {
            start = e;
            closed = false;
        }
        let mut ring = vec![start];
        let mut prev = usize::MAX;
        let mut cur = start;
        loop {
            let next = adj[&cur].iter().copied().find(|&x| x != prev && x != cur);
            match next {
                Some(n) if n == start => break,
                Some(n) if ring.contains(&n) => break,
                Some(n) => {
                    ring.push(n);
                    prev = cur;
                    cur = n;
                }
                None => break,
            }
        }
        (ring, closed)
    }

    /// For each edge, the vertices opposite it in its faces (one or two).
    /// Together with the edge this is the "hinge" stencil of discrete shells.
    pub fn edge_opposite_vertices(&self, e: usize) -> Vec<usize> {
        self.edge_faces
            .get(e)
            .iter()
            .map(|&f| {
                let k = self.face_edges[f].iter().position(|&x| x == e).unwrap();
                self.faces[f][k]
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compressed_adjacency_lists_what_nested_lists_would() {
        // an independent, naive construction (a list per edge or vertex,
        // filled in face order) on a Möbius band, where edges are met
        // in both directions: the compressed lists must hold the same
        // items in the same order (an offset off by one, or items filled
        // out of order, fails here)
        let band = crate::mesh::strip::mobius(4, 9, 1.0).unwrap();
        let m = &band.mesh;
        let key = |a: usize, b: usize| [a.min(b), a.max(b)];
        let mut edge_faces = vec![Vec::new(); m.n_edges()];
        let mut vertex_faces = vec![Vec::new(); m.n_vertices()];
        let mut neighbours = vec![Vec::new(); m.n_vertices()];
        for (f, tri) in m.faces().iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (tri[k], tri[(k + 1) % 3]);
                let e = m.edges().iter().position(|&x| x == key(a, b)).unwrap();
                edge_faces[e].push(f);
                vertex_faces[tri[k]].push(f);
            }
        }
        for &[a, b] in m.edges() {
            neighbours[a].push(b);
            neighbours[b].push(a);
        }
        for (e, want) in edge_faces.iter_mut().enumerate() {
            want.sort_unstable();
            assert_eq!(m.edge_faces(e), &want[..], "edge {e}");
        }
        for v in 0..m.n_vertices() {
            assert_eq!(m.vertex_faces(v), &vertex_faces[v][..], "vertex {v}");
            neighbours[v].sort_unstable();
            assert_eq!(m.vertex_neighbours(v), &neighbours[v][..], "vertex {v}");
        }
    }

    #[test]
    fn rejects_bad_faces() {
        assert!(matches!(
            TriMesh::new(3, vec![[0, 1, 3]]),
            Err(MeshError::VertexOutOfRange { .. })
        ));
        assert!(matches!(
            TriMesh::new(3, vec![[0, 1, 1]]),
            Err(MeshError::DegenerateFace { .. })
        ));
        assert!(matches!(
            TriMesh::new(5, vec![[0, 1, 2], [0, 1, 3], [1, 0, 4]]),
            Err(MeshError::NonManifoldEdge(0, 1))
        ));
        assert!(matches!(
            TriMesh::new(3, vec![[0, 1, 2], [2, 1, 0]]),
            Err(MeshError::DuplicateFace(0, 1))
        ));
    }

    #[test]
    fn tetrahedron_is_closed_and_orientable() {
        let m = TriMesh::new(4, vec![[0, 1, 2], [0, 3, 1], [1, 3, 2], [2, 3, 0]]).unwrap();
        assert_eq!(m.euler_characteristic(), 2);
        assert!(m.boundary_loops().is_empty());
        assert!(m.is_orientable());
        let (ring, closed) = m.vertex_link(0);
        assert!(closed);
        assert_eq!(ring.len(), 3);
    }

    #[test]
    fn flipping_a_face_keeps_orientability_question_local() {
        // two triangles sharing an edge, second flipped: still orientable
        let m = TriMesh::new(4, vec![[0, 1, 2], [1, 2, 3]]).unwrap();
        assert!(m.is_orientable());
        let m2 = TriMesh::new(4, vec![[0, 1, 2], [2, 1, 3]]).unwrap();
        assert!(m2.is_orientable());
        assert_eq!(m2.boundary_loops().len(), 1);
        assert_eq!(m2.boundary_loops()[0].len(), 4);
    }
}

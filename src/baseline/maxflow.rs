//! Maximum flow / minimum s-t cut by the Boykov–Kolmogorov algorithm
//! (Boykov & Kolmogorov, "An experimental comparison of min-cut/max-flow
//! algorithms for energy minimization in vision", PAMI 2004): two search
//! trees grown from the source and the sink, augmentation along the path
//! where they meet, and adoption of the orphans an augmentation creates.
//!
//! Hand-written: no maintained Rust crate offers Boykov–Kolmogorov max-flow
//! (issue #15). An orphan's candidate parent is checked by walking to its
//! root, with BK's timestamp heuristic: a node whose path to the terminal
//! was verified during the current adoption stage is marked, and a later
//! walk stops there (a verified path stays valid for the whole stage, as
//! only orphans lose their parents). BK's distance preference among
//! candidate parents is not kept; it changes which tree a node hangs on,
//! not the flow nor the cut (the source side is the set reachable from the
//! source in the residual graph, the same for every maximum flow).
//! Terminal capacities are stored as one net value per node, as in the
//! authors' implementation.

use std::collections::VecDeque;

/// Residual capacities at or below this count as saturated.
pub const FLOW_EPS: f64 = 1e-12;

const NONE: usize = usize::MAX;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Tree {
    Free,
    Source,
    Sink,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Parent {
    None,
    Terminal,
    /// The arc from the node to its parent.
    Arc(usize),
}

/// A directed graph with source and sink capacities.
#[derive(Debug, Clone)]
pub struct Graph {
    first: Vec<usize>,
    head: Vec<usize>,
    next: Vec<usize>,
    rcap: Vec<f64>,
    /// Net terminal capacity: > 0 from the source, < 0 to the sink.
    tr_cap: Vec<f64>,
    flow: f64,
    tree: Vec<Tree>,
    parent: Vec<Parent>,
    /// The adoption stage at which a node's path to its terminal was last
    /// verified (BK's timestamp).
    verified: Vec<u64>,
    /// The current adoption stage.
    stage: u64,
    /// Scratch for [`Graph::rooted`]'s walk.
    path: Vec<usize>,
}

impl Graph {
    /// A graph of `n` nodes and no edges.
    pub fn new(n: usize) -> Self {
        Graph {
            first: vec![NONE; n],
            head: Vec::new(),
            next: Vec::new(),
            rcap: Vec::new(),
            tr_cap: vec![0.0; n],
            flow: 0.0,
            tree: vec![Tree::Free; n],
            parent: vec![Parent::None; n],
            verified: vec![0; n],
            stage: 0,
            path: Vec::new(),
        }
    }

    /// Empties the graph to `n` nodes and no edges, keeping its buffers
    /// (alpha-expansion builds one graph per label on the same sites).
    pub fn reset(&mut self, n: usize) {
        for v in [&mut self.head, &mut self.next] {
            v.clear();
        }
        self.rcap.clear();
        self.first.clear();
        self.first.resize(n, NONE);
        self.tr_cap.clear();
        self.tr_cap.resize(n, 0.0);
        self.flow = 0.0;
        self.tree.clear();
        self.tree.resize(n, Tree::Free);
        self.parent.clear();
        self.parent.resize(n, Parent::None);
        self.verified.clear();
        self.verified.resize(n, 0);
        self.stage = 0;
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.first.len()
    }

    /// True for a graph without nodes.
    pub fn is_empty(&self) -> bool {
        self.first.is_empty()
    }

    /// Adds capacity `source` on the edge source → i and `sink` on i →
    /// sink (both ≥ 0).
    pub fn add_tweights(&mut self, i: usize, source: f64, sink: f64) {
        let (s, t) = (source.max(0.0), sink.max(0.0));
        let m = s.min(t);
        self.flow += m;
        self.tr_cap[i] += s - t;
    }

    /// Adds the edge i → j with capacity `cap` and j → i with `rev` (both
    /// ≥ 0).
    pub fn add_edge(&mut self, i: usize, j: usize, cap: f64, rev: f64) {
        for (from, to, c) in [(i, j, cap.max(0.0)), (j, i, rev.max(0.0))] {
            self.head.push(to);
            self.next.push(self.first[from]);
            self.rcap.push(c);
            self.first[from] = self.head.len() - 1;
        }
    }

    /// Computes the maximum flow (the minimum cut's capacity).
    pub fn maxflow(&mut self) -> f64 {
        let n = self.len();
        let mut active: VecDeque<usize> = VecDeque::new();
        for i in 0..n {
            if self.tr_cap[i] > FLOW_EPS {
                self.tree[i] = Tree::Source;
                self.parent[i] = Parent::Terminal;
                active.push_back(i);
            } else if self.tr_cap[i] < -FLOW_EPS {
                self.tree[i] = Tree::Sink;
                self.parent[i] = Parent::Terminal;
                active.push_back(i);
            }
        }
        let mut orphans: Vec<usize> = Vec::new();
        while let Some(p) = active.pop_front() {
            if self.tree[p] == Tree::Free {
                continue;
            }
            // Growth: the first arc to the other tree is a path.
            let mut bridge = None;
            let mut next_arc = self.first[p];
            while next_arc != NONE {
                let a = next_arc;
                next_arc = self.next[a];
                let q = self.head[a];
                let (open, other) = match self.tree[p] {
                    Tree::Source => (self.rcap[a] > FLOW_EPS, Tree::Sink),
                    _ => (self.rcap[a ^ 1] > FLOW_EPS, Tree::Source),
                };
                if !open {
                    continue;
                }
                if self.tree[q] == Tree::Free {
                    self.tree[q] = self.tree[p];
                    self.parent[q] = Parent::Arc(a ^ 1);
                    active.push_back(q);
                } else if self.tree[q] == other {
                    // The arc from the source side to the sink side.
                    bridge = Some(if other == Tree::Sink { a } else { a ^ 1 });
                    break;
                }
            }
            let Some(e) = bridge else {
                continue;
            };
            active.push_front(p);
            self.augment(e, &mut orphans);
            self.adopt(&mut orphans, &mut active);
        }
        self.flow
    }

    fn augment(&mut self, e: usize, orphans: &mut Vec<usize>) {
        let u = self.head[e ^ 1];
        let v = self.head[e];
        let mut f = self.rcap[e];
        let mut x = u;
        while let Parent::Arc(b) = self.parent[x] {
            f = f.min(self.rcap[b ^ 1]);
            x = self.head[b];
        }
        f = f.min(self.tr_cap[x]);
        let mut x = v;
        while let Parent::Arc(b) = self.parent[x] {
            f = f.min(self.rcap[b]);
            x = self.head[b];
        }
        f = f.min(-self.tr_cap[x]);
        self.rcap[e] -= f;
        self.rcap[e ^ 1] += f;
        let mut x = u;
        loop {
            match self.parent[x] {
                Parent::Arc(b) => {
                    self.rcap[b ^ 1] -= f;
                    self.rcap[b] += f;
                    let up = self.head[b];
                    if self.rcap[b ^ 1] <= FLOW_EPS {
                        self.parent[x] = Parent::None;
                        orphans.push(x);
                    }
                    x = up;
                }
                Parent::Terminal => {
                    self.tr_cap[x] -= f;
                    if self.tr_cap[x] <= FLOW_EPS {
                        self.parent[x] = Parent::None;
                        orphans.push(x);
                    }
                    break;
                }
                Parent::None => break,
            }
        }
        let mut x = v;
        loop {
            match self.parent[x] {
                Parent::Arc(b) => {
                    self.rcap[b] -= f;
                    self.rcap[b ^ 1] += f;
                    let up = self.head[b];
                    if self.rcap[b] <= FLOW_EPS {
                        self.parent[x] = Parent::None;
                        orphans.push(x);
                    }
                    x = up;
                }
                Parent::Terminal => {
                    self.tr_cap[x] += f;
                    if self.tr_cap[x] >= -FLOW_EPS {
                        self.parent[x] = Parent::None;
                        orphans.push(x);
                    }
                    break;
                }
                Parent::None => break,
            }
        }
        self.flow += f;
    }

    /// True when `q`'s chain of parents reaches a terminal; the nodes of a
    /// chain found rooted are marked verified for this adoption stage, and
    /// a walk that meets a verified node stops there.
    fn rooted(&mut self, q: usize) -> bool {
        let mut path = std::mem::take(&mut self.path);
        path.clear();
        let mut x = q;
        let ok = loop {
            if self.verified[x] == self.stage {
                break true;
            }
            path.push(x);
            match self.parent[x] {
                Parent::Terminal => break true,
                Parent::None => break false,
                Parent::Arc(b) => x = self.head[b],
            }
            if path.len() > self.len() {
                break false;
            }
        };
        if ok {
            for &y in &path {
                self.verified[y] = self.stage;
            }
        }
        self.path = path;
        ok
    }

    fn adopt(&mut self, orphans: &mut Vec<usize>, active: &mut VecDeque<usize>) {
        // A new stage: marks of earlier stages no longer hold.
        self.stage += 1;
        while let Some(p) = orphans.pop() {
            let t = self.tree[p];
            if t == Tree::Free || self.parent[p] != Parent::None {
                continue;
            }
            let open = |g: &Graph, a: usize| match t {
                Tree::Source => g.rcap[a ^ 1] > FLOW_EPS,
                _ => g.rcap[a] > FLOW_EPS,
            };
            // The arc lists never change during max-flow: walked by index.
            let mut found = None;
            let mut a = self.first[p];
            while a != NONE {
                let q = self.head[a];
                if self.tree[q] == t && open(self, a) && self.rooted(q) {
                    found = Some(a);
                    break;
                }
                a = self.next[a];
            }
            if let Some(a) = found {
                self.parent[p] = Parent::Arc(a);
                continue;
            }
            let mut a = self.first[p];
            while a != NONE {
                let q = self.head[a];
                if self.tree[q] == t {
                    if open(self, a) {
                        active.push_back(q);
                    }
                    if self.parent[q] == Parent::Arc(a ^ 1) {
                        self.parent[q] = Parent::None;
                        orphans.push(q);
                    }
                }
                a = self.next[a];
            }
            self.tree[p] = Tree::Free;
        }
    }

    /// After [`Graph::maxflow`]: true when node `i` is on the source side
    /// of the minimum cut (reachable from the source in the residual
    /// graph); free nodes count as the sink side.
    pub fn in_source_segment(&self, i: usize) -> bool {
        self.tree[i] == Tree::Source
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A small graph: terminal capacities (source, sink) per node and
    /// edges (i, j, cap, rev).
    type Spec = (Vec<(f64, f64)>, Vec<(usize, usize, f64, f64)>);

    fn build(spec: &Spec) -> Graph {
        let mut g = Graph::new(spec.0.len());
        for (i, &(s, t)) in spec.0.iter().enumerate() {
            g.add_tweights(i, s, t);
        }
        for &(i, j, c, r) in &spec.1 {
            g.add_edge(i, j, c, r);
        }
        g
    }

    /// The capacity of the cut with `source_side[i]` for every node.
    fn cut(spec: &Spec, source_side: &[bool]) -> f64 {
        let mut c = 0.0;
        for (i, &(s, t)) in spec.0.iter().enumerate() {
            c += if source_side[i] { t } else { s };
        }
        for &(i, j, cap, rev) in &spec.1 {
            if source_side[i] && !source_side[j] {
                c += cap;
            }
            if source_side[j] && !source_side[i] {
                c += rev;
            }
        }
        c
    }

    fn brute_min_cut(spec: &Spec) -> f64 {
        let n = spec.0.len();
        (0..1u32 << n)
            .map(|m| {
                let side: Vec<bool> = (0..n).map(|i| m & (1 << i) != 0).collect();
                cut(spec, &side)
            })
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn a_chain_is_cut_at_its_weakest_link() {
        // s →5→ 0 →3→ 1 →1→ 2 →4→ t: max flow 1, cut between 1 and 2.
        let spec: Spec = (
            vec![(5.0, 0.0), (0.0, 0.0), (0.0, 4.0)],
            vec![(0, 1, 3.0, 0.0), (1, 2, 1.0, 0.0)],
        );
        let mut g = build(&spec);
        assert!((g.maxflow() - 1.0).abs() < 1e-9);
        assert!(g.in_source_segment(0) && g.in_source_segment(1));
        assert!(!g.in_source_segment(2));
    }

    #[test]
    fn the_classic_example_matches_brute_force() {
        let spec: Spec = (
            vec![(10.0, 0.0), (5.0, 0.0), (0.0, 7.0), (0.0, 8.0)],
            vec![
                (0, 1, 2.0, 0.0),
                (0, 2, 4.0, 0.0),
                (0, 3, 8.0, 0.0),
                (1, 3, 9.0, 0.0),
                (2, 3, 6.0, 1.0),
            ],
        );
        let mut g = build(&spec);
        let f = g.maxflow();
        assert!((f - brute_min_cut(&spec)).abs() < 1e-9, "{f}");
    }

    fn spec_strategy() -> impl Strategy<Value = Spec> {
        (2usize..8).prop_flat_map(|n| {
            (
                proptest::collection::vec((0u8..6, 0u8..6), n),
                proptest::collection::vec((0..n, 0..n, 0u8..6, 0u8..6), 0..16),
            )
                .prop_map(|(t, e)| {
                    (
                        t.into_iter().map(|(s, k)| (s as f64, k as f64)).collect(),
                        e.into_iter()
                            .filter(|&(i, j, _, _)| i != j)
                            .map(|(i, j, c, r)| (i, j, c as f64, r as f64))
                            .collect(),
                    )
                })
        })
    }

    proptest! {
        /// The flow equals the brute-force minimum cut, and the segment
        /// the algorithm reports is a cut of that capacity.
        #[test]
        fn maxflow_equals_the_brute_force_min_cut(spec in spec_strategy()) {
            let mut g = build(&spec);
            let f = g.maxflow();
            let best = brute_min_cut(&spec);
            prop_assert!((f - best).abs() < 1e-9, "flow {} min cut {}", f, best);
            let side: Vec<bool> = (0..spec.0.len()).map(|i| g.in_source_segment(i)).collect();
            prop_assert!((cut(&spec, &side) - best).abs() < 1e-9);
        }
    }
}

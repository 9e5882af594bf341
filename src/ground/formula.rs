//! Ground formulas: a hash-consed DAG in negation normal form over CNF literals.
//!
//! Every node is built through [`Formulas`], which folds constants, flattens
//! nested connectives and shares identical sub-formulas, so that for instance a
//! wall window's "all occupied" conjunction is one node for every cell of the
//! window. Negation is pushed to the literals (`And` ↔ `Or`,
//! `AtLeast(k, xs)` ↔ `AtLeast(n−k+1, ¬xs)`), so lowering only ever needs the
//! positive-polarity half of the Tseitin definitions.

use indexmap::IndexSet;
use rustc_hash::{FxBuildHasher, FxHashMap};
use rustsat::types::Lit;

/// A node of the formula DAG; `TRUE` and `FALSE` are the first two.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(pub u32);

impl NodeId {
    /// The constant `false`, always node 0.
    pub const FALSE: NodeId = NodeId(0);
    /// The constant `true`, always node 1.
    pub const TRUE: NodeId = NodeId(1);

    /// `Some(value)` for the two constant nodes, `None` for every other node.
    pub fn constant(self) -> Option<bool> {
        match self {
            NodeId::FALSE => Some(false),
            NodeId::TRUE => Some(true),
            _ => None,
        }
    }
}

/// One node of the DAG, in negation normal form; children are ids into the same [`Formulas`].
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A constant; only [`NodeId::FALSE`] and [`NodeId::TRUE`] are `Const` nodes.
    Const(bool),
    /// A literal over the CNF variables (in grounding, a cell variable `E`/`O` or its negation).
    Lit(Lit),
    /// All children hold (at least two, sorted, distinct).
    And(Vec<NodeId>),
    /// Some child holds (at least two, sorted, distinct).
    Or(Vec<NodeId>),
    /// At least `k` of the children hold, 1 < k < n (children sorted; repeats count twice).
    AtLeast(u32, Vec<NodeId>),
}

/// The store of all ground formulas of one map. Nodes are interned in an
/// insertion-ordered set (the index is the id); literal nodes, the most
/// frequent, are found through a table by literal instead of by hashing.
#[derive(Debug)]
pub struct Formulas {
    nodes: IndexSet<Node, FxBuildHasher>,
    lits: Vec<u32>,
    negations: FxHashMap<NodeId, NodeId>,
    sizes: FormulaSizes,
}

/// Running totals of what the interned nodes will cost downstream, kept so
/// that grounding can account for memory as it goes instead of after.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FormulaSizes {
    /// Nodes interned, the two constants included.
    pub nodes: u64,
    /// Children over all `And`, `Or` and `AtLeast` nodes.
    pub edges: u64,
    /// Cells of the counters `AtLeast` nodes lower to: children × min(k, n + 1 - k) each.
    pub counter_cells: u64,
}

const NO_NODE: u32 = u32::MAX;

impl Default for Formulas {
    fn default() -> Self {
        Formulas::new()
    }
}

impl Formulas {
    /// A store holding only the two constants, `FALSE` (node 0) and `TRUE` (node 1).
    pub fn new() -> Formulas {
        let mut f = Formulas {
            nodes: IndexSet::default(),
            lits: Vec::new(),
            negations: FxHashMap::default(),
            sizes: FormulaSizes::default(),
        };
        f.intern(Node::Const(false));
        f.intern(Node::Const(true));
        f
    }

    /// The node `id` stands for; panics on an id this store did not hand out.
    pub fn node(&self, id: NodeId) -> &Node {
        &self.nodes[id.0 as usize]
    }

    /// Number of nodes interned, the two constants included (so at least 2).
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True when nothing but the two constants is interned.
    pub fn is_empty(&self) -> bool {
        self.nodes.len() <= 2
    }

    /// What the nodes interned so far add up to.
    pub fn sizes(&self) -> FormulaSizes {
        self.sizes
    }

    fn intern(&mut self, node: Node) -> NodeId {
        let (edges, counter_cells) = match &node {
            Node::And(cs) | Node::Or(cs) => (cs.len() as u64, 0),
            Node::AtLeast(k, cs) => {
                let n = cs.len() as u64;
                (n, n * u64::from(*k).min(n + 1 - u64::from(*k)))
            }
            _ => (0, 0),
        };
        let (id, inserted) = self.nodes.insert_full(node);
        if inserted {
            self.sizes.nodes += 1;
            self.sizes.edges += edges;
            self.sizes.counter_cells += counter_cells;
        }
        NodeId(id as u32)
    }

    /// The node of the constant `value`: `TRUE` or `FALSE`.
    pub fn constant(&self, value: bool) -> NodeId {
        if value {
            NodeId::TRUE
        } else {
            NodeId::FALSE
        }
    }

    /// The node of literal `lit`, interned once per literal and found by table lookup.
    pub fn lit(&mut self, lit: Lit) -> NodeId {
        let code = lit.lidx();
        if code >= self.lits.len() {
            self.lits.resize(code + 1, NO_NODE);
        }
        if self.lits[code] == NO_NODE {
            self.lits[code] = self.intern(Node::Lit(lit)).0;
        }
        NodeId(self.lits[code])
    }

    /// The conjunction of `children`: flattened, folded, sorted and deduplicated; `TRUE` when there is none.
    pub fn and(&mut self, children: impl IntoIterator<Item = NodeId>) -> NodeId {
        self.junction(children, true)
    }

    /// The disjunction of `children`: flattened, folded, sorted and deduplicated; `FALSE` when there is none.
    pub fn or(&mut self, children: impl IntoIterator<Item = NodeId>) -> NodeId {
        self.junction(children, false)
    }

    /// `And` when `conjunction`, else `Or`: flattened, folded, sorted, deduplicated.
    fn junction(&mut self, children: impl IntoIterator<Item = NodeId>, conjunction: bool) -> NodeId {
        let (absorbing, neutral) =
            if conjunction { (NodeId::FALSE, NodeId::TRUE) } else { (NodeId::TRUE, NodeId::FALSE) };
        let mut flat = Vec::new();
        for c in children {
            if c == absorbing {
                return absorbing;
            }
            if c == neutral {
                continue;
            }
            match self.node(c) {
                Node::And(cs) if conjunction => flat.extend_from_slice(cs),
                Node::Or(cs) if !conjunction => flat.extend_from_slice(cs),
                _ => flat.push(c),
            }
        }
        flat.sort_unstable();
        flat.dedup();
        // x and ¬x together: a literal and its complement, wherever they sit
        // among the children (so the result does not depend on the order nodes
        // were interned in, which live re-derivation relies on).
        for &c in &flat {
            if let Node::Lit(a) = self.node(c) {
                let complement = self.lits.get((!*a).lidx()).copied().unwrap_or(NO_NODE);
                if complement != NO_NODE && flat.binary_search(&NodeId(complement)).is_ok() {
                    return absorbing;
                }
            }
        }
        match flat.len() {
            0 => neutral,
            1 => flat[0],
            _ if conjunction => self.intern(Node::And(flat)),
            _ => self.intern(Node::Or(flat)),
        }
    }

    /// At least `k` of `children` hold (a multiset: a repeated child counts each time).
    pub fn at_least(&mut self, k: i64, children: impl IntoIterator<Item = NodeId>) -> NodeId {
        let mut k = k;
        let mut rest = Vec::new();
        for c in children {
            match c.constant() {
                Some(true) => k -= 1,
                Some(false) => {}
                None => rest.push(c),
            }
        }
        let n = rest.len() as i64;
        if k <= 0 {
            return NodeId::TRUE;
        }
        if k > n {
            return NodeId::FALSE;
        }
        if k == n {
            return self.and(rest);
        }
        if k == 1 {
            return self.or(rest);
        }
        rest.sort_unstable();
        self.intern(Node::AtLeast(k as u32, rest))
    }

    /// At most `k` of `children` hold.
    pub fn at_most(&mut self, k: i64, children: Vec<NodeId>) -> NodeId {
        let n = children.len() as i64;
        let negated: Vec<NodeId> = children.into_iter().map(|c| self.not(c)).collect();
        self.at_least(n - k, negated)
    }

    /// The negation, in negation normal form.
    pub fn not(&mut self, id: NodeId) -> NodeId {
        if let Some(n) = self.negations.get(&id) {
            return *n;
        }
        let negated = match self.node(id).clone() {
            Node::Const(v) => self.constant(!v),
            Node::Lit(l) => self.lit(!l),
            Node::And(cs) => {
                let ns: Vec<NodeId> = cs.into_iter().map(|c| self.not(c)).collect();
                self.or(ns)
            }
            Node::Or(cs) => {
                let ns: Vec<NodeId> = cs.into_iter().map(|c| self.not(c)).collect();
                self.and(ns)
            }
            Node::AtLeast(k, cs) => {
                let n = cs.len() as i64;
                let ns: Vec<NodeId> = cs.into_iter().map(|c| self.not(c)).collect();
                self.at_least(n - k as i64 + 1, ns)
            }
        };
        self.negations.insert(id, negated);
        self.negations.insert(negated, id);
        negated
    }

    /// Evaluates a node under an assignment of the literals' variables.
    pub fn eval(&self, id: NodeId, value: &impl Fn(Lit) -> bool) -> bool {
        match self.node(id) {
            Node::Const(v) => *v,
            Node::Lit(l) => value(*l),
            Node::And(cs) => cs.iter().all(|c| self.eval(*c, value)),
            Node::Or(cs) => cs.iter().any(|c| self.eval(*c, value)),
            Node::AtLeast(k, cs) => cs.iter().filter(|c| self.eval(**c, value)).count() >= *k as usize,
        }
    }

    /// The literals a node depends on, each once, sorted.
    pub fn support(&self, id: NodeId) -> Vec<Lit> {
        let mut seen = rustc_hash::FxHashSet::default();
        let mut lits = Vec::new();
        let mut stack = vec![id];
        while let Some(n) = stack.pop() {
            if !seen.insert(n) {
                continue;
            }
            match self.node(n) {
                Node::Const(_) => {}
                Node::Lit(l) => lits.push(*l),
                Node::And(cs) | Node::Or(cs) | Node::AtLeast(_, cs) => stack.extend_from_slice(cs),
            }
        }
        lits.sort_unstable();
        lits.dedup();
        lits
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rustsat::lit;

    #[test]
    fn folding_and_sharing() {
        let mut f = Formulas::new();
        let a = f.lit(lit![0]);
        let b = f.lit(lit![1]);
        assert_eq!(f.and([a, NodeId::TRUE]), a);
        assert_eq!(f.and([a, NodeId::FALSE]), NodeId::FALSE);
        assert_eq!(f.and([a, b]), f.and([b, a, a]));
        let na = f.not(a);
        assert_eq!(f.and([a, na]), NodeId::FALSE);
        assert_eq!(f.or([a, na]), NodeId::TRUE);
        // Complements apart in the order of interning are found too.
        let c = f.lit(lit![2]);
        let d = f.lit(lit![3]);
        let nc = f.not(c);
        assert_eq!(f.and([c, d, nc]), NodeId::FALSE);
        assert_eq!(f.or([nc, d, c]), NodeId::TRUE);
        assert_eq!(f.at_least(2, [a, b]), f.and([a, b]));
        assert_eq!(f.at_least(1, [a, b, NodeId::FALSE]), f.or([a, b]));
        assert_eq!(f.at_least(3, [a, b, NodeId::TRUE]), f.and([a, b]));
    }

    #[test]
    fn negation_matches_evaluation() {
        let mut f = Formulas::new();
        let xs: Vec<NodeId> = (0..4).map(|v| f.lit(lit![v])).collect();
        let ab = f.and([xs[0], xs[1]]);
        let count = f.at_least(2, [ab, xs[2], xs[3], xs[1]]);
        let neg = f.not(count);
        for bits in 0u32..16 {
            let value = |l: Lit| ((bits >> l.var().idx()) & 1 == 1) != l.is_neg();
            assert_eq!(f.eval(count, &value), !f.eval(neg, &value), "bits {bits:04b}");
        }
    }

    #[test]
    fn sizes_count_each_interned_node_once() {
        let mut f = Formulas::new();
        let xs: Vec<NodeId> = (0..5).map(|v| f.lit(lit![v])).collect();
        let base = f.sizes();
        let ab = f.and([xs[0], xs[1]]);
        assert_eq!(f.and([xs[1], xs[0]]), ab, "shared");
        let or = f.or([xs[2], xs[3], xs[4]]);
        // At least 2 of 5: a counter of 5 × min(2, 4) cells.
        let k = f.at_least(2, [ab, or, xs[2], xs[3], xs[4]]);
        assert_eq!(f.at_least(2, [xs[4], xs[3], xs[2], or, ab]), k, "shared");
        let grown = f.sizes();
        assert_eq!(grown.nodes - base.nodes, 3);
        assert_eq!(grown.edges - base.edges, 2 + 3 + 5);
        assert_eq!(grown.counter_cells - base.counter_cells, 10);
        // At least 4 of 5 counts the other way round: 5 × min(4, 2).
        f.at_least(4, [ab, or, xs[2], xs[3], xs[4]]);
        assert_eq!(f.sizes().counter_cells - grown.counter_cells, 10);
        assert_eq!(f.sizes().nodes, f.len() as u64 - 2 - 5 + base.nodes);
    }
}

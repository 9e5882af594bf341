//! Exact decomposition: soft and hard clauses that share no variable never
//! interact, so the optimum is the sum of the optima of the connected
//! components of the variable-interaction graph.

use rustsat::types::Lit;

/// One independent sub-problem with its own dense variable numbering.
#[derive(Clone, Debug, Default)]
pub struct Component {
    /// Global variable index of each local variable.
    pub vars: Vec<u32>,
    /// Hard clauses over the local variables (index into `vars`).
    pub hard: Vec<Vec<Lit>>,
    /// Weighted unit soft literals over the local variables.
    pub soft: Vec<(Lit, u64)>,
}

/// The components as one (`--no-decompose`): variables in the order given.
pub fn merge(parts: Vec<Component>) -> Component {
    let mut all = Component::default();
    for part in parts {
        let offset = all.vars.len() as u32;
        let shift = |l: Lit| Lit::new(l.var().idx32() + offset, l.is_neg());
        all.hard.extend(part.hard.into_iter().map(|c| c.into_iter().map(shift).collect()));
        all.soft.extend(part.soft.into_iter().map(|(l, w)| (shift(l), w)));
        all.vars.extend(part.vars);
    }
    all
}

struct UnionFind {
    parent: Vec<u32>,
}

impl UnionFind {
    fn new(n: usize) -> UnionFind {
        UnionFind { parent: (0..n as u32).collect() }
    }

    fn find(&mut self, mut x: u32) -> u32 {
        while self.parent[x as usize] != x {
            let p = self.parent[x as usize];
            self.parent[x as usize] = self.parent[p as usize];
            x = p;
        }
        x
    }

    fn union(&mut self, a: u32, b: u32) {
        let (a, b) = (self.find(a), self.find(b));
        if a != b {
            // The smaller root wins, so the result does not depend on the order of unions.
            let (lo, hi) = if a < b { (a, b) } else { (b, a) };
            self.parent[hi as usize] = lo;
        }
    }
}

/// The components of a problem as index lists into its clauses, without copying
/// a clause: most components of a map are one cell with a few clauses, solved
/// straight from these views ([`super::exhaustive::solve_view`]), and only the
/// large ones are copied into a [`Component`]. Component `k` is
/// `vars[var_start[k]..var_start[k + 1]]` (ascending), and likewise its hard
/// clauses and softs (indices, in their original order).
#[derive(Clone, Debug, Default)]
pub struct Partition {
    vars: Vec<u32>,
    var_start: Vec<u32>,
    hard: Vec<u32>,
    hard_start: Vec<u32>,
    soft: Vec<u32>,
    soft_start: Vec<u32>,
    /// Each variable's index within its component.
    local: Vec<u32>,
    /// Each variable's component (`u32::MAX` for a variable in no clause).
    comp_of_var: Vec<u32>,
}

impl Partition {
    /// Number of components.
    pub fn len(&self) -> usize {
        self.var_start.len() - 1
    }

    /// True when no variable occurs in a clause.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The global variables of component `k`, ascending.
    pub fn vars(&self, k: usize) -> &[u32] {
        &self.vars[self.var_start[k] as usize..self.var_start[k + 1] as usize]
    }

    /// The indices of component `k`'s hard clauses.
    pub fn hard(&self, k: usize) -> &[u32] {
        &self.hard[self.hard_start[k] as usize..self.hard_start[k + 1] as usize]
    }

    /// The indices of component `k`'s softs.
    pub fn soft(&self, k: usize) -> &[u32] {
        &self.soft[self.soft_start[k] as usize..self.soft_start[k + 1] as usize]
    }

    /// The component of global variable `v`, if it occurs in a clause.
    pub fn component_of(&self, v: u32) -> Option<usize> {
        self.comp_of_var.get(v as usize).filter(|&&c| c != u32::MAX).map(|&c| c as usize)
    }

    /// `l` over its component's local variables.
    pub fn localize(&self, l: Lit) -> Lit {
        Lit::new(self.local[l.var().idx()], l.is_neg())
    }

    /// Component `k` copied out, its literals local.
    pub fn component<H: AsRef<[Lit]>>(&self, k: usize, hard: &[H], soft: &[(Lit, u64)]) -> Component {
        Component {
            vars: self.vars(k).to_vec(),
            hard: self
                .hard(k)
                .iter()
                .map(|&i| hard[i as usize].as_ref().iter().map(|&l| self.localize(l)).collect())
                .collect(),
            soft: self.soft(k).iter().map(|&i| (self.localize(soft[i as usize].0), soft[i as usize].1)).collect(),
        }
    }
}

/// The union-find roots of a problem's variables, and which variables occur at all.
fn roots<'a>(n_vars: u32, hard: impl Iterator<Item = &'a [Lit]>, soft: &[(Lit, u64)]) -> (UnionFind, Vec<bool>) {
    let mut uf = UnionFind::new(n_vars as usize);
    let mut used = vec![false; n_vars as usize];
    for clause in hard {
        if let Some(first) = clause.first() {
            for l in clause {
                used[l.var().idx()] = true;
                uf.union(first.var().idx32(), l.var().idx32());
            }
        }
    }
    for (l, _) in soft {
        used[l.var().idx()] = true;
    }
    (uf, used)
}

/// Groups `items` (each with its component) by component, keeping their order
/// within each: the flat list and the start of each component's run.
fn group(n_comps: usize, items: impl Iterator<Item = (u32, u32)> + Clone) -> (Vec<u32>, Vec<u32>) {
    let mut start = vec![0u32; n_comps + 1];
    for (c, _) in items.clone() {
        start[c as usize + 1] += 1;
    }
    for k in 0..n_comps {
        start[k + 1] += start[k];
    }
    let mut next = start.clone();
    let mut flat = vec![0u32; start[n_comps] as usize];
    for (c, item) in items {
        flat[next[c as usize] as usize] = item;
        next[c as usize] += 1;
    }
    (flat, start)
}

/// The components of a problem, ordered by their smallest variable; each
/// component's clauses keep their original order. Variables in no clause
/// belong to no component.
pub fn partition<H: AsRef<[Lit]>>(n_vars: u32, hard: &[H], soft: &[(Lit, u64)]) -> Partition {
    let (mut uf, used) = roots(n_vars, hard.iter().map(AsRef::as_ref), soft);
    // Number components by first appearance of their root in variable order.
    let mut comp_of_root = vec![u32::MAX; n_vars as usize];
    let mut comp_of_var = vec![u32::MAX; n_vars as usize];
    let mut local = vec![0u32; n_vars as usize];
    let mut sizes: Vec<u32> = Vec::new();
    for v in 0..n_vars {
        if !used[v as usize] {
            continue;
        }
        let r = uf.find(v) as usize;
        if comp_of_root[r] == u32::MAX {
            comp_of_root[r] = sizes.len() as u32;
            sizes.push(0);
        }
        let c = comp_of_root[r];
        comp_of_var[v as usize] = c;
        local[v as usize] = sizes[c as usize];
        sizes[c as usize] += 1;
    }
    let n = sizes.len();
    let used_vars = (0..n_vars).filter(|&v| used[v as usize]);
    let (vars, var_start) = group(n, used_vars.map(|v| (comp_of_var[v as usize], v)));
    let clauses =
        hard.iter().enumerate().filter_map(|(i, c)| Some((comp_of_var[c.as_ref().first()?.var().idx()], i as u32)));
    let (hard, hard_start) = group(n, clauses);
    let softs = soft.iter().enumerate().map(|(i, (l, _))| (comp_of_var[l.var().idx()], i as u32));
    let (soft, soft_start) = group(n, softs);
    Partition { vars, var_start, hard, hard_start, soft, soft_start, local, comp_of_var }
}

/// Splits a problem into components, ordered by their smallest variable;
/// each component's clauses keep their original order. Variables in no clause
/// belong to no component.
pub fn split<'a>(n_vars: u32, hard: impl Iterator<Item = &'a [Lit]>, soft: &[(Lit, u64)]) -> Vec<Component> {
    let hard: Vec<&[Lit]> = hard.collect();
    let parts = partition(n_vars, &hard, soft);
    (0..parts.len()).map(|k| parts.component(k, &hard, soft)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rustsat::lit;

    #[test]
    fn splits_by_shared_variables() {
        let hard = [vec![lit![0], lit![2]], vec![lit![3], !lit![4]]];
        let soft = [(lit![1], 2), (!lit![2], 5), (lit![4], 1)];
        let comps = split(5, hard.iter().map(|c| c.as_slice()), &soft);
        assert_eq!(comps.len(), 3);
        assert_eq!(comps[0].vars, vec![0, 2]);
        assert_eq!(comps[0].soft, vec![(!lit![1], 5)]);
        assert_eq!(comps[1].vars, vec![1]);
        assert_eq!(comps[2].vars, vec![3, 4]);
        assert_eq!(comps[2].hard, vec![vec![lit![0], !lit![1]]]);
    }

    #[test]
    fn a_partition_copies_out_what_split_gives() {
        let hard = vec![vec![lit![5], lit![0]], vec![lit![3], !lit![4]], vec![!lit![0], lit![2]], vec![lit![6]]];
        let soft = [(lit![1], 2), (!lit![2], 5), (lit![4], 1), (lit![0], 3)];
        let parts = partition(7, &hard, &soft);
        assert_eq!(parts.len(), 4);
        assert_eq!(parts.vars(0), [0, 2, 5]);
        assert_eq!(parts.hard(0), [0, 2]);
        assert_eq!(parts.soft(0), [1, 3]);
        assert_eq!((parts.vars(3), parts.hard(3), parts.soft(3)), (&[6][..], &[3][..], &[][..]));
        let copied = parts.component(0, &hard, &soft);
        assert_eq!(copied.hard, vec![vec![lit![2], lit![0]], vec![!lit![0], lit![1]]]);
        assert_eq!(copied.soft, vec![(!lit![1], 5), (lit![0], 3)]);
    }
}

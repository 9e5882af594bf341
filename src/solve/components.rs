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

/// Splits a problem into components, ordered by their smallest variable;
/// each component's clauses keep their original order. Variables in no clause
/// belong to no component.
pub fn split<'a>(n_vars: u32, hard: impl Iterator<Item = &'a [Lit]> + Clone, soft: &[(Lit, u64)]) -> Vec<Component> {
    let mut uf = UnionFind::new(n_vars as usize);
    let mut used = vec![false; n_vars as usize];
    for clause in hard.clone() {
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
    // Number components by first appearance of their root in variable order.
    let mut comp_of_root = vec![u32::MAX; n_vars as usize];
    let mut local = vec![0u32; n_vars as usize];
    let mut comps: Vec<Component> = Vec::new();
    for v in 0..n_vars {
        if !used[v as usize] {
            continue;
        }
        let r = uf.find(v) as usize;
        if comp_of_root[r] == u32::MAX {
            comp_of_root[r] = comps.len() as u32;
            comps.push(Component::default());
        }
        let c = &mut comps[comp_of_root[r] as usize];
        local[v as usize] = c.vars.len() as u32;
        c.vars.push(v);
    }
    let localize = |l: Lit, local: &[u32]| {
        let v = rustsat::types::Var::new(local[l.var().idx()]);
        if l.is_neg() {
            v.neg_lit()
        } else {
            v.pos_lit()
        }
    };
    for clause in hard {
        if let Some(first) = clause.first() {
            let c = comp_of_root[uf.find(first.var().idx32()) as usize] as usize;
            comps[c].hard.push(clause.iter().map(|l| localize(*l, &local)).collect());
        }
    }
    for (l, w) in soft {
        let c = comp_of_root[uf.find(l.var().idx32()) as usize] as usize;
        comps[c].soft.push((localize(*l, &local), *w));
    }
    comps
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
}

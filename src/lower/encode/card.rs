//! Cardinality constraints behind one interface, so that the encoding is a
//! swappable choice: the sequential counter (the default) or rustsat's totalizer.

use rustsat::encodings::card::{BoundUpper, Totalizer};
use rustsat::instances::{BasicVarManager, Cnf, ManageVars};
use rustsat::types::Lit;

/// A sink for the clauses and fresh variables of an encoding.
pub struct Sink<'a> {
    /// The CNF the clauses are appended to.
    pub cnf: &'a mut Cnf,
    /// Hands out fresh auxiliary variables, above every variable already in use.
    pub vars: &'a mut BasicVarManager,
}

impl Sink<'_> {
    /// A fresh auxiliary variable, as its positive literal.
    pub fn fresh(&mut self) -> Lit {
        self.vars.new_var().pos_lit()
    }

    /// Appends the clause (disjunction) `lits` to `cnf`.
    pub fn clause(&mut self, lits: &[Lit]) {
        self.cnf.add_clause(lits.iter().copied().collect());
    }
}

/// Encodes reified upper bounds on a sum of literals.
pub trait CardinalityEncoding {
    /// Adds clauses for `cond → (at most `bound` of `lits` are true)`, for
    /// `0 < bound < lits.len()`. Only this direction is encoded: that is all a
    /// positively used constraint needs (Plaisted–Greenbaum polarity).
    fn at_most(&self, lits: &[Lit], bound: usize, cond: Lit, sink: &mut Sink<'_>);

    /// The encoding's name in messages, e.g. `sequential counter`.
    fn name(&self) -> &'static str;
}

/// Which cardinality encoding lowering uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum CardEncoding {
    /// Sinz's sequential counter (see `seqcounter`).
    #[default]
    SeqCounter,
    /// rustsat's totalizer (Bailleux & Boufkhad 2003).
    Totalizer,
}

/// `cond → (at most `bound` of `lits`)` for any bound, handing the non-trivial
/// cases to `enc`.
pub fn at_most(enc: &dyn CardinalityEncoding, lits: &[Lit], bound: usize, cond: Lit, sink: &mut Sink<'_>) {
    if bound >= lits.len() {
        return;
    }
    if bound == 0 {
        for l in lits {
            sink.clause(&[!cond, !*l]);
        }
        return;
    }
    enc.at_most(lits, bound, cond, sink);
}

impl CardEncoding {
    /// The encoder that implements this choice.
    pub fn encoder(self) -> &'static dyn CardinalityEncoding {
        match self {
            CardEncoding::SeqCounter => &super::seqcounter::SequentialCounter,
            CardEncoding::Totalizer => &TotalizerEncoding,
        }
    }
}

/// rustsat's totalizer, reified by adding `¬cond` to its enforcing units.
pub struct TotalizerEncoding;

impl CardinalityEncoding for TotalizerEncoding {
    fn at_most(&self, lits: &[Lit], bound: usize, cond: Lit, sink: &mut Sink<'_>) {
        let mut tot: Totalizer = lits.iter().copied().collect();
        // A `Cnf` collector only fails when memory runs out, which aborts anyway.
        if tot.encode_ub(bound..=bound, sink.cnf, sink.vars).is_err() {
            panic!("out of memory while encoding a totalizer");
        }
        match tot.enforce_ub(bound) {
            Ok(units) => {
                for u in units {
                    sink.clause(&[!cond, u]);
                }
            }
            Err(_) => unreachable!("the bound was encoded just above"),
        }
    }

    fn name(&self) -> &'static str {
        "totalizer"
    }
}

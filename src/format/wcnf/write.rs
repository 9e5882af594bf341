//! Writing weighted CNF files for other MaxSAT solvers.
//!
//! The MaxSAT Evaluation 2022 format (`h` for hard clauses, weights before soft
//! clauses) or the old `p wcnf` one (hard clauses carry the `top` weight).
//! Comment lines say what every variable stands for, and `c offset W` records
//! the weight of instances false whatever the assumed states (SEMANTICS §3).

use crate::cnf::WeightedCnf;
use crate::ground::Grounding;
use crate::ir::Program;
use crate::lower::names::var_name;
use rustsat::types::Lit;
use std::io::{self, Write};

/// The dialect of a written WCNF file (`--format`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum WcnfFormat {
    /// MaxSAT Evaluation 2022 format (`h` lines for hard clauses).
    #[default]
    Wcnf,
    /// The pre-2022 format with a `p wcnf` header.
    WcnfOld,
}

/// Where the variable names go.
pub enum Names<'a> {
    /// `c var N = name` comment lines in the WCNF itself.
    Comments,
    /// A separate writer with one `N name` line per variable.
    File(&'a mut dyn Write),
    /// No names are written.
    None,
}

fn dimacs(l: Lit) -> String {
    let v = l.var().idx32() as i64 + 1;
    if l.is_neg() {
        (-v).to_string()
    } else {
        v.to_string()
    }
}

/// Writes `cnf`, lowered from `program` over `g`, as WCNF: comment lines (counts, `c offset W`, names as `names` says),
/// then the hard and the soft clauses in `format` (old format: hard clauses weighted TOP = soft weight + 1).
///
/// # Errors
/// The [`io::Error`] of writing to `out`, or with [`Names::File`] to the names writer.
pub fn write_wcnf(
    out: &mut dyn Write,
    program: &Program,
    g: &Grounding,
    cnf: &WeightedCnf,
    format: WcnfFormat,
    mut names: Names<'_>,
) -> io::Result<()> {
    writeln!(out, "c gridlore weighted CNF: {} rules, {} instances", program.rules.len(), g.instances.len())?;
    writeln!(out, "c e(x,y) / o(x,y): the assumed state of cell (x,y) may be empty / occupied (x right, y up)")?;
    writeln!(out, "c offset {}", cnf.offset)?;
    if cnf.levels.len() > 1 {
        // One objective for any MaxSAT solver: each level's weights times its scale.
        let levels: Vec<String> = cnf.levels.iter().map(|l| format!("@{} x {}", l.priority, l.scale)).collect();
        writeln!(out, "c priority levels (weights scaled): {}", levels.join(", "))?;
    }
    for v in 0..cnf.n_vars {
        let v = rustsat::types::Var::new(v);
        match &mut names {
            Names::Comments => writeln!(out, "c var {} = {}", v.idx32() + 1, var_name(g, cnf, v))?,
            Names::File(w) => writeln!(w, "{} {}", v.idx32() + 1, var_name(g, cnf, v))?,
            Names::None => {}
        }
    }
    let top = cnf.total_weight() - cnf.offset + 1;
    let hard_prefix = match format {
        WcnfFormat::Wcnf => "h".to_owned(),
        WcnfFormat::WcnfOld => {
            writeln!(out, "p wcnf {} {} {}", cnf.n_vars, cnf.hard.len() + cnf.soft.len(), top)?;
            top.to_string()
        }
    };
    for clause in cnf.hard.iter() {
        write!(out, "{hard_prefix}")?;
        for l in clause.iter() {
            write!(out, " {}", dimacs(*l))?;
        }
        writeln!(out, " 0")?;
    }
    for (l, w) in &cnf.soft {
        writeln!(out, "{w} {} 0", dimacs(*l))?;
    }
    Ok(())
}

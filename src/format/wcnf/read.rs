//! Reading weighted CNF files: gridlore's own exports and those of other
//! tools, so that the MaxSAT solver can be run (and checked) on any instance.
//!
//! Both dialects are read: the MaxSAT Evaluation 2022 one (`h` before hard
//! clauses, a weight before soft ones) and the old one (`p wcnf VARS CLAUSES
//! [TOP]`, hard clauses weighted `TOP`). `c offset W`, as `compile` writes it (or rustsat's `c objective offset: W`),
//! adds a constant. A soft clause of several literals becomes a hard clause
//! with a fresh relaxation variable `b` and the unit soft literal `¬b`.

use crate::cnf::WeightedCnf;
use rustsat::instances::Cnf;
use rustsat::types::{Lit, Var};
use std::collections::BTreeMap;

/// A line of a WCNF file that does not read.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
#[error("line {line}, column {column}: {problem}")]
#[diagnostic(code(gridlore::format::wcnf_syntax))]
pub struct WcnfError {
    /// 1-based line number; 0 when no one line is at fault (soft weights overflowing 64 bits).
    pub line: usize,
    /// 1-based byte column of the offending token (1 for a bad `c offset`, one past the
    /// end for a missing `0`); 0 with line 0.
    pub column: usize,
    /// What is wrong, e.g. `the clause does not end with 0`.
    pub problem: String,
}

/// Variables a file may name: beyond this the solver's arrays would not fit.
pub const MAX_VARS: u64 = 1 << 30;

/// Parses a WCNF text: the instance, and how many variables the file itself names
/// (the relaxation variables come after them).
///
/// # Errors
/// [`WcnfError`] with line and column: a `p` line other than `p wcnf`, a bad weight, literal or `c offset`, a variable
/// above [`MAX_VARS`], a clause without its closing `0` or with tokens after it; line 0 when the soft weights overflow
/// 64 bits.
pub fn read_wcnf(text: &str) -> Result<(WeightedCnf, u32), WcnfError> {
    let mut hard = Cnf::new();
    let mut softs: Vec<(Vec<Lit>, u64)> = Vec::new();
    let mut offset = 0u64;
    let mut top: Option<u64> = None;
    let mut max_var = 0u32;
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        let at = |column: usize, problem: String| WcnfError { line: i + 1, column, problem };
        let col_of = |token: &str| token.as_ptr() as usize - raw.as_ptr() as usize + 1;
        if line.is_empty() || line == "%" {
            continue;
        }
        if let Some(rest) = line.strip_prefix('c') {
            // `c offset W` as `compile` writes it, `c objective offset: W` as rustsat does.
            let rest = rest.trim();
            if let Some(w) = rest.strip_prefix("offset ").or_else(|| rest.strip_prefix("objective offset:")) {
                let w: u64 = w.trim().parse().map_err(|_| at(1, format!("bad offset `{}`", w.trim())))?;
                offset = offset.checked_add(w).ok_or_else(|| at(1, "the offsets overflow 64 bits".into()))?;
            }
            continue;
        }
        let mut tokens = line.split_whitespace();
        let Some(first) = tokens.next() else { continue };
        if first == "p" {
            let kind = tokens.next().unwrap_or_default();
            if kind != "wcnf" {
                return Err(at(col_of(first), format!("expected `p wcnf`, found `p {kind}`")));
            }
            let nums: Vec<&str> = tokens.collect();
            if nums.len() >= 3 {
                let t = nums[2];
                top = Some(t.parse().map_err(|_| at(col_of(t), format!("bad top weight `{t}`")))?);
            }
            continue;
        }
        let weight = if first == "h" {
            None
        } else {
            let w: u64 =
                first.parse().map_err(|_| at(col_of(first), format!("expected a weight or `h`, found `{first}`")))?;
            if top.is_some_and(|t| w >= t) {
                None
            } else {
                Some(w)
            }
        };
        let mut clause = Vec::new();
        let mut closed = false;
        for token in tokens {
            if closed {
                return Err(at(col_of(token), format!("`{token}` after the closing 0")));
            }
            let v: i64 =
                token.parse().map_err(|_| at(col_of(token), format!("expected a literal, found `{token}`")))?;
            if v == 0 {
                closed = true;
                continue;
            }
            if v.unsigned_abs() > MAX_VARS {
                return Err(at(
                    col_of(token),
                    format!("variable {} is above the limit of {MAX_VARS}", v.unsigned_abs()),
                ));
            }
            let var = Var::new((v.unsigned_abs() - 1) as u32);
            max_var = max_var.max(var.idx32() + 1);
            clause.push(if v < 0 { var.neg_lit() } else { var.pos_lit() });
        }
        if !closed {
            return Err(at(raw.len() + 1, "the clause does not end with 0".into()));
        }
        match weight {
            None => hard.add_clause(clause.into_iter().collect()),
            Some(0) => {}
            Some(w) => softs.push((clause, w)),
        }
    }
    // Unit softs stay literals; longer ones get a relaxation variable; empty ones add to the offset.
    let mut n_vars = max_var;
    let mut merged: BTreeMap<Lit, u64> = BTreeMap::new();
    let overflow = || WcnfError { line: 0, column: 0, problem: "the soft weights add up to more than 64 bits".into() };
    for (clause, w) in softs {
        let lit = match clause[..] {
            [] => {
                offset = offset.checked_add(w).ok_or_else(overflow)?;
                continue;
            }
            [l] => l,
            _ => {
                let b = Var::new(n_vars).pos_lit();
                n_vars += 1;
                hard.add_clause(clause.iter().copied().chain([b]).collect());
                !b
            }
        };
        let slot = merged.entry(lit).or_insert(0);
        *slot = slot.checked_add(w).ok_or_else(overflow)?;
    }
    let soft: Vec<(Lit, u64)> = merged.into_iter().collect();
    soft.iter().try_fold(offset, |acc, (_, w)| acc.checked_add(*w)).ok_or_else(overflow)?;
    let cnf = WeightedCnf {
        n_vars,
        hard,
        soft,
        offset,
        definitions: BTreeMap::new(),
        instance_lits: Vec::new(),
        levels: Default::default(),
    };
    Ok((cnf, max_var))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_both_dialects_alike() {
        let new = "c offset 3\nh 1 2 0\n4 -1 0\n5 -2 0\n2 1 2 -3 0\n";
        let old = "p wcnf 3 4 100\nc offset 3\n100 1 2 0\n4 -1 0\n5 -2 0\n2 1 2 -3 0\n";
        let rustsat = "c objective offset: 3\nh 1 2 0\n4 -1 0\n5 -2 0\n2 1 2 -3 0\n";
        for text in [new, old, rustsat] {
            let (w, file_vars) = read_wcnf(text).expect("reads");
            assert_eq!(file_vars, 3);
            assert_eq!(w.offset, 3);
            assert_eq!(w.hard.len(), 2, "the long soft clause is relaxed into a hard one");
            assert_eq!(w.n_vars, 4);
            assert_eq!(w.soft.len(), 3);
        }
    }

    #[test]
    fn errors_name_line_and_column() {
        let e = read_wcnf("h 1 0\n3 1 x 0\n").expect_err("bad literal");
        assert_eq!((e.line, e.column), (2, 5));
        let e = read_wcnf("h 1 2\n").expect_err("no closing 0");
        assert_eq!(e.line, 1);
        let e = read_wcnf("18446744073709551615 1 0\n1 2 0\n").expect_err("overflow");
        assert!(e.problem.contains("64 bits"));
    }
}

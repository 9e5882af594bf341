//! `gridlore maxsat`: the exact MaxSAT solver on its own, on any WCNF file,
//! printing the MaxSAT Evaluation's output lines (`o`, `s`, `v`).

use super::solve::{capped_threads, parse_backend, timeout_of};
use gridlore::format::wcnf::read_wcnf;
use gridlore::solve::sat::Backend;
use gridlore::solve::{solve, SolveOptions};
use miette::{IntoDiagnostic, WrapErr};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The instance (MaxSAT Evaluation 2022 format or the old `p wcnf` one); `-` reads standard input.
    pub wcnf: PathBuf,
    /// Stop after this many seconds and print the best model found (`s SATISFIABLE`).
    #[arg(long, value_name = "S")]
    pub timeout: Option<f64>,
    /// Worker threads (0: one per core).
    #[arg(long, default_value_t = 0, value_name = "N")]
    pub threads: usize,
    /// Solve the whole instance as one problem instead of independent components.
    #[arg(long)]
    pub no_decompose: bool,
    /// The SAT solver under the MaxSAT loop.
    #[arg(long, value_name = "BACKEND", default_value = "cadical", value_parser = parse_backend)]
    pub sat: Backend,
    /// Leave out the `v` line (the model).
    #[arg(long)]
    pub no_model: bool,
}

pub fn run(args: Args) -> miette::Result<()> {
    let text = if args.wcnf.as_os_str() == "-" {
        std::io::read_to_string(std::io::stdin()).into_diagnostic().wrap_err("cannot read standard input")?
    } else {
        gridlore::format::read_text(&args.wcnf)?
    };
    let (cnf, file_vars) =
        read_wcnf(&text).wrap_err_with(|| format!("`{}` is not a WCNF file", args.wcnf.display()))?;
    let options = SolveOptions {
        threads: capped_threads(args.threads),
        timeout: timeout_of("--timeout", args.timeout)?,
        decompose: !args.no_decompose,
        backend: args.sat,
    };
    let mut out = String::new();
    out.push_str(&format!(
        "c gridlore maxsat: {} variables, {} hard clauses, {} soft literals\n",
        cnf.n_vars,
        cnf.hard.len(),
        cnf.soft.len()
    ));
    match solve(&cnf, &vec![false; cnf.n_vars as usize], &options) {
        Err(gridlore::solve::SolveError::Infeasible) => out.push_str("s UNSATISFIABLE\n"),
        Err(e) => return Err(e.into()),
        Ok(sol) => {
            let holds = |l: rustsat::types::Lit| sol.model[l.var().idx()] != l.is_neg();
            let feasible = cnf.hard.iter().all(|c| c.iter().any(|l| holds(*l)));
            if cnf.offset > 0 {
                out.push_str(&format!("c offset {} (included in o)\n", cnf.offset));
            }
            out.push_str(&format!("c lower bound {}\n", sol.lower_bound));
            if !feasible {
                out.push_str("s UNKNOWN\n");
            } else {
                out.push_str(&format!("o {}\n", sol.cost));
                out.push_str(if sol.optimal { "s OPTIMUM FOUND\n" } else { "s SATISFIABLE\n" });
                if !args.no_model {
                    out.push_str("v ");
                    out.extend(sol.model[..file_vars as usize].iter().map(|b| if *b { '1' } else { '0' }));
                    out.push('\n');
                }
            }
        }
    }
    super::outputs::print_stdout(&out)
}

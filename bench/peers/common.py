"""What every peer wrapper shares: read the WCNF named on the command line, solve, print the result.

A wrapper prints `o COST` and `s OPTIMUM FOUND` (MaxSAT Evaluation output) when its engine proves
the optimum and exits 0; `s UNSATISFIABLE` and exit 20 when the hard clauses cannot be satisfied;
`s UNKNOWN` and exit 1 when the engine stops without a proof; any error exits 1 with the message on
standard error. `gridlore bench solve --external NAME=CMD` runs `CMD FILE.wcnf` and reads `o COST`.
"""
import argparse
import sys
import traceback


def run(description, add_arguments, solve):
    """Parse `FILE.wcnf` and the wrapper's own options, then print what `solve(wcnf, args)` returns.

    `solve` returns the proven optimum (an int), or None when the formula is unsatisfiable, or raises
    `Unproven` when the engine stops without proving the optimum.
    """
    parser = argparse.ArgumentParser(description=description)
    add_arguments(parser)
    parser.add_argument("wcnf", help="weighted CNF file (old `p wcnf` or MaxSAT Evaluation 2022 format)")
    args = parser.parse_args()
    try:
        from pysat.formula import WCNF

        wcnf = WCNF(from_file=args.wcnf)
        cost = solve(wcnf, args)
    except Unproven as e:
        print(f"c {e}", flush=True)
        print("s UNKNOWN", flush=True)
        sys.exit(1)
    except Exception:  # noqa: BLE001 - every failure is reported and ends the run non-zero
        traceback.print_exc()
        sys.exit(1)
    if cost is None:
        print("s UNSATISFIABLE", flush=True)
        sys.exit(20)
    print(f"o {cost}")
    print("s OPTIMUM FOUND", flush=True)


class Unproven(Exception):
    """The engine stopped without proving its cost optimal."""

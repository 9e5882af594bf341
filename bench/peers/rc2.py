#!/usr/bin/env python3
"""RC2 of PySAT (`python-sat`) on a WCNF: `rc2.py [--plain] [--solver NAME] FILE.wcnf`.

RC2Stratified by default (Boolean lexicographic optimisation on the weights, as `bench/rc2.py` of the
first RC2 table), with exhaustion, core minimisation and adaptive AtMost1 detection; `--plain` runs
RC2 without stratification. `--solver` names PySAT's SAT oracle: g3 (Glucose 3), g4, g42, cd15
(CaDiCaL 1.5.3), cd19 (CaDiCaL 1.9.5), mgh (MiniSat GitHub), m22, mcb (MapleChrono), mg3 (MergeSat 3)...
"""
from common import Unproven, run


def arguments(parser):
    parser.add_argument("--solver", default="g3", help="PySAT's SAT oracle (default g3)")
    parser.add_argument("--plain", action="store_true", help="RC2 instead of RC2Stratified")


def solve(wcnf, args):
    from pysat.examples.rc2 import RC2, RC2Stratified

    engine = RC2 if args.plain else RC2Stratified
    with engine(wcnf, solver=args.solver, adapt=True, exhaust=True, minz=True) as rc2:
        model = rc2.compute()
        if model is None:
            return None
        if getattr(rc2, "interrupted", False):
            raise Unproven("RC2 was interrupted")
        return rc2.cost


run(__doc__.splitlines()[0], arguments, solve)

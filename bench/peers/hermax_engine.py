#!/usr/bin/env python3
"""A MaxSAT engine bundled by Hermax (`hermax` on PyPI) on a WCNF: `hermax_engine.py ENGINE FILE.wcnf`.

ENGINE is a class of `hermax.incremental` (engines with native IPAMIR support: UWrMaxSAT,
UWrMaxSATCompetition, EvalMaxSAT, EvalMaxSATIncremental, CoreTrail, Aperture) or, written
`non_incremental.NAME`, of `hermax.non_incremental` (rebuilt on every solve: CASHWMaxSAT, CGSS,
OpenWBOOLL, OpenWBOPartMSU3, OpenWBO, WMaxCDCL, EvalMaxSAT, RC2). Only exact engines belong here:
the cost must be proven optimal (status OPTIMUM), else the wrapper prints `s UNKNOWN` and fails.
"""
import importlib

from common import Unproven, run


def arguments(parser):
    parser.add_argument("engine", help="class of hermax.incremental, or non_incremental.CLASS")


def solve(wcnf, args):
    from hermax.core.ipamir_solver_interface import SolveStatus

    module, _, name = args.engine.rpartition(".")
    engine = getattr(importlib.import_module(f"hermax.{module or 'incremental'}"), name)
    solver = engine(wcnf)
    try:
        solver.solve()
        status = solver.get_status()
        if status == SolveStatus.UNSAT:
            return None
        if status != SolveStatus.OPTIMUM:
            raise Unproven(f"{args.engine} stopped with status {status.name}")
        return solver.get_cost()
    finally:
        solver.close()


run(__doc__.splitlines()[0], arguments, solve)

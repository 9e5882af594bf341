#!/usr/bin/env python3
"""Fu & Malik's algorithm of PySAT (`pysat.examples.fm.FM`, WMSU1 with clause weight splitting for
weighted formulas) on a WCNF: `fm.py [--solver NAME] FILE.wcnf`.
"""
from common import run


def arguments(parser):
    parser.add_argument("--solver", default="m22", help="PySAT's SAT oracle (default m22, FM's own default)")


def solve(wcnf, args):
    from pysat.examples.fm import FM

    fm = FM(wcnf, solver=args.solver, verbose=0)
    try:
        return fm.cost if fm.compute() else None
    finally:
        fm.delete()


run(__doc__.splitlines()[0], arguments, solve)

#!/usr/bin/env python3
"""Solve a WCNF file (old `p wcnf` format) exactly with RC2 of PySAT and print `o COST`.

Used by `gridlore bench solve --external "python3 bench/rc2.py"` as the external baseline.
"""
import sys

from pysat.examples.rc2 import RC2Stratified
from pysat.formula import WCNF

wcnf = WCNF(from_file=sys.argv[1])
with RC2Stratified(wcnf, solver="g3", adapt=True, exhaust=True, minz=True) as rc2:
    model = rc2.compute()
    if model is None:
        print("s UNSATISFIABLE")
        sys.exit(20)
    print(f"o {rc2.cost}")
    print("s OPTIMUM FOUND")

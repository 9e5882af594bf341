#!/usr/bin/env bash
# The solver benchmark against RC2 of PySAT, side by side in the same run (bench/peers.sh: more peers).
# Installs PySAT (PyPI package python-sat) when it is missing; the tests never need it.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -c "import pysat" 2>/dev/null || python3 -m pip install --quiet python-sat
cargo run --release --quiet -- bench solve --external rc2="python3 bench/rc2.py" "$@"

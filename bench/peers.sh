#!/usr/bin/env bash
# Gridlore side by side with the exact MaxSAT solvers a user can install by package name instead
# ("peers"): PySAT's RC2 over several SAT oracles and its FM, and the MaxSAT Evaluation solvers
# that Hermax bundles. Each solves the WCNF that gridlore exports for the same generated map; the
# bench checks that every optimum equals gridlore's and exits non-zero when one differs.
#
# Installs the peers into a venv (target/peers-venv, or $PEERS_VENV) from bench/peers/requirements.txt;
# and Debian's Sat4j (apt-get install sat4j, when run as root); the tests never need them. Settings:
# SIZES (100,200,400), WALL_LEN (6), RUNS (3), TIMEOUT (120 s per run of a peer), PEERS (names to
# run, comma-separated; all by default), GRIDLORE (a gridlore binary; else `cargo run --release`).
# Further arguments go to `gridlore bench solve`.
set -euo pipefail
cd "$(dirname "$0")/.."
venv=${PEERS_VENV:-target/peers-venv}
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r bench/peers/requirements.txt
py="$venv/bin/python"
p=bench/peers
peers=(
  # PySAT: RC2Stratified (as bench/rc2.py) over five SAT oracles, plain RC2, Fu-Malik (WMSU1).
  "rc2-g3=$py $p/rc2.py --solver g3"
  "rc2-g4=$py $p/rc2.py --solver g4"
  "rc2-cd19=$py $p/rc2.py --solver cd19"
  "rc2-cd30=$py $p/rc2.py --solver cd30"
  "rc2-mgh=$py $p/rc2.py --solver mgh"
  "rc2plain-g3=$py $p/rc2.py --plain --solver g3"
  "fm-m22=$py $p/fm.py --solver m22"
  # Hermax's exact engines (the incomplete ones, Loandra, NuWLS, SPB-MaxSAT..., prove nothing).
  "uwrmaxsat=$py $p/hermax_engine.py UWrMaxSAT"
  "uwrmaxsat-comp=$py $p/hermax_engine.py UWrMaxSATCompetition"
  "evalmaxsat=$py $p/hermax_engine.py EvalMaxSAT"
  "evalmaxsat-incr=$py $p/hermax_engine.py EvalMaxSATIncremental"
  "coretrail=$py $p/hermax_engine.py CoreTrail"
  "aperture=$py $p/hermax_engine.py Aperture"
  "cashwmaxsat=$py $p/hermax_engine.py non_incremental.CASHWMaxSAT"
  "cgss=$py $p/hermax_engine.py non_incremental.CGSS"
  "openwbo-oll=$py $p/hermax_engine.py non_incremental.OpenWBOOLL"
  "openwbo=$py $p/hermax_engine.py non_incremental.OpenWBO"
  "wmaxcdcl=$py $p/hermax_engine.py non_incremental.WMaxCDCL"
)
# Debian's Sat4j (MaxSAT Evaluation 2008-2012 entrant): prints `o`/`s` lines itself, exits 30 at the optimum.
sat4j=/usr/share/java/org.ow2.sat4j.maxsat.jar
if [ ! -e "$sat4j" ] && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q sat4j >/dev/null || true
fi
if [ -e "$sat4j" ] && command -v java >/dev/null; then
  peers+=("sat4j=java -jar $sat4j")
else
  echo "bench/peers.sh: Sat4j left out (apt-get install sat4j, and a Java runtime)" >&2
fi
if [ -n "${PEERS:-}" ]; then
  # Only the peers named in PEERS (comma-separated), in the order above.
  chosen=()
  for peer in "${peers[@]}"; do
    case ",$PEERS," in *",${peer%%=*},"*) chosen+=("$peer") ;; esac
  done
  peers=("${chosen[@]}")
fi
args=()
for peer in "${peers[@]}"; do args+=(--external "$peer"); done
if [ -n "${GRIDLORE:-}" ]; then gridlore=("$GRIDLORE"); else gridlore=(cargo run --release --quiet --); fi
"${gridlore[@]}" bench solve --sizes "${SIZES:-100,200,400}" --wall-len "${WALL_LEN:-6}" --runs "${RUNS:-3}" \
  --no-mono --external-timeout "${TIMEOUT:-120}" "${args[@]}" "$@"

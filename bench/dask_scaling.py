#!/usr/bin/env python3
"""gridlore.dask on LocalClusters of 1 and 2 worker processes, side by side with the command line.

    python3 bench/dask_scaling.py --size 3000x2000 --tile 512 --runs 3 [--bin target/release/gridlore]

Generates the map (`gridlore generate --size`), then runs, round after round, `gridlore solve
--tile N --threads 1`, `--threads 2`, and gridlore.dask on a fresh cluster of each size (one
thread a worker; started before the clock starts), so that a busy machine slows them alike. Every run's derived `.npy` must equal the
first command-line run's, byte for byte. Prints median wall seconds and each worker's peak
resident memory. Needs the package and dask[distributed] installed (`pip install ./python[dask]`).
"""
import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import gridlore.dask
from distributed import Client, LocalCluster


def peak_mb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--size", default="3000x2000")
    p.add_argument("--tile", type=int, default=512)
    p.add_argument("--runs", type=int, default=3)
    p.add_argument("--bin", default=os.path.join(os.path.dirname(__file__), "..", "target", "release", "gridlore"))
    a = p.parse_args()
    work = tempfile.mkdtemp(prefix="gridlore-dask-bench-")
    try:
        run(a, work)
    finally:
        shutil.rmtree(work)


def run(a, work):
    fused = os.path.join(work, "fused.npy")
    subprocess.run([a.bin, "generate", "--size", a.size, "-o", fused], check=True, stdout=subprocess.DEVNULL)
    reference = None
    walls = {}

    def record(name, out, seconds):
        nonlocal reference
        with open(out, "rb") as f:
            derived = f.read()
        if reference is None:
            reference = derived
        elif derived != reference:
            sys.exit(f"{name}: the derived map differs from the first run's")
        walls.setdefault(name, []).append(seconds)

    peaks = {}
    for _ in range(a.runs):
        for threads in (1, 2):
            out = os.path.join(work, f"cli{threads}.npy")
            start = time.perf_counter()
            args = [a.bin, "solve", fused, "--tile", str(a.tile), "--threads", str(threads), "-o", out]
            subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
            record(f"gridlore solve --tile {a.tile} --threads {threads}", out, time.perf_counter() - start)
        # One cluster at a time (two in one process tripped over each other in tornado), started untimed.
        for n in (1, 2):
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None)
            with cluster, Client(cluster) as client:
                out = os.path.join(work, f"dask{n}.npy")
                start = time.perf_counter()
                gridlore.dask.derive(client, fused, out, tile=a.tile)
                record(f"gridlore.dask, {n} worker{'s' if n > 1 else ''}", out, time.perf_counter() - start)
                peak = max(client.run(peak_mb).values())
                peaks[n] = max(peaks.get(n, 0), peak)
    print(f"{a.size} map, tiles of {a.tile}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}, medians of {a.runs}")
    base = statistics.median(walls["gridlore.dask, 1 worker"])
    for name, w in walls.items():
        m = statistics.median(w)
        ratio = f" (×{m / base:.2f} of 1 worker)" if name.startswith("gridlore.dask") else ""
        print(f"  {name:<40} {m:7.2f} s wall{ratio}   runs: {', '.join(f'{x:.2f}' for x in w)}")
    for n, mb in peaks.items():
        print(f"  largest peak resident memory of a worker, {n}-worker cluster: {mb:.0f} MB")


if __name__ == "__main__":
    main()

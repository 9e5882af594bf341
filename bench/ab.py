#!/usr/bin/env python3
"""Two gridlore binaries side by side on the same job: medians of N runs, each in its own process.

    python3 bench/ab.py --runs 3 BASE NEW -- solve MAP [ARGS...]
    python3 bench/ab.py --runs 3 --new-args "--tile 1024" BASE NEW -- solve MAP [ARGS...]

Runs alternate (base, new, base, new, ...) so that a busy machine slows both alike. Prints, per
binary, the median wall, user and system seconds and peak resident memory (from wait4's rusage),
and the ratios new / base.
"""
import argparse
import os
import statistics
import subprocess
import time


def run(binary, args):
    start = time.perf_counter()
    proc = subprocess.Popen([binary, *args], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - start
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"{binary} {' '.join(args)} failed with status {status}")
    return wall, usage.ru_utime, usage.ru_stime, usage.ru_maxrss / 1024


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("base")
    p.add_argument("new")
    p.add_argument("--runs", type=int, default=3)
    p.add_argument("--new-args", default="", help="arguments added to the job for NEW only (a new option)")
    p.add_argument("job", nargs=argparse.REMAINDER, help="-- and the gridlore arguments")
    a = p.parse_args()
    job = a.job[1:] if a.job[:1] == ["--"] else a.job
    jobs = {a.base: job, a.new: job + a.new_args.split()}
    if a.base == a.new:
        raise SystemExit("BASE and NEW must be two paths (copy the binary to compare options)")
    results = {a.base: [], a.new: []}
    for _ in range(a.runs):
        for b in (a.base, a.new):
            results[b].append(run(b, jobs[b]))
    med = {b: [statistics.median(r[i] for r in rs) for i in range(4)] for b, rs in results.items()}
    extra = f" (NEW adds {a.new_args})" if a.new_args else ""
    print(f"job: gridlore {' '.join(job)}{extra}; {a.runs} runs each, medians")
    print("| binary | wall s | user s | sys s | peak MB |")
    print("|---|--:|--:|--:|--:|")
    for b in (a.base, a.new):
        w, u, s, m = med[b]
        print(f"| {b} | {w:.2f} | {u:.2f} | {s:.2f} | {m:.0f} |")
    ratios = [n / o if o else float("nan") for n, o in zip(med[a.new], med[a.base])]
    print("| new / base | ×{:.2f} | ×{:.2f} | ×{:.2f} | ×{:.2f} |".format(*ratios))


if __name__ == "__main__":
    main()

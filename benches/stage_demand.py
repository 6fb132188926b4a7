#!/usr/bin/env python3
"""How many cores each stage of a `spurlab run` keeps busy, measured so that it survives a loaded
machine.

Usage: benches/stage_demand.py OUT_DIR -- spurlab run STUDY --out OUT_DIR [--threads 2 ...]

Every 0.1 s the script sums, over the threads of the command, the kernel's schedstat counters
(/proc/PID/task/*/schedstat): the time each thread ran and the time it waited, runnable, on a
run queue. Their sum is the CPU time the process asked for; on an idle machine it would have
run all of it. A rayon worker with nothing to do sleeps and adds to neither, so

    demand = d(run + wait) / d(wall)

is the number of cores the program keeps busy (≤ the thread count), whatever the other
processes on the machine do. The stages of a run are sequential; their wall times from
OUT_DIR/manifest.json, laid end to end from the first stage's start (START_S, default 0.1 s
after the process starts), give each stage's demand. Stages below 0.3 s are skipped (the
0.1 s sampling cannot resolve them).
"""
import glob
import json
import os
import subprocess
import sys
import time

SAMPLE_S = 0.1


def main():
    if len(sys.argv) < 4 or sys.argv[2] != "--":
        sys.exit(__doc__)
    out, command = sys.argv[1], sys.argv[3:]
    start = time.monotonic()
    proc = subprocess.Popen(command)
    last = {}
    samples = []  # (seconds since start, cumulative run + wait of all threads)

    def sample():
        for path in glob.glob(f"/proc/{proc.pid}/task/*/schedstat"):
            try:
                run, wait, _ = open(path).read().split()
                last[path] = (int(run) + int(wait)) / 1e9
            except (OSError, ValueError):
                pass  # the thread ended between glob and read: keep its last value
        samples.append((time.monotonic() - start, sum(last.values())))

    while proc.poll() is None:
        sample()
        time.sleep(SAMPLE_S)
    wall = time.monotonic() - start
    total = samples[-1][1] if samples else 0.0
    print(f"wall {wall:.1f} s, run + wait {total:.1f} s, demand {total / wall:.2f}")

    def at(t):
        return min(samples, key=lambda s: abs(s[0] - t))[1]

    manifest = json.load(open(os.path.join(out, "manifest.json")))
    t = float(os.environ.get("START_S", "0.1"))
    for stage in manifest["stages"]:
        a, b = t, t + stage["wall_s"]
        if stage["wall_s"] >= 0.3:
            print(f"{stage['name']:44s} {stage['wall_s']:8.2f} s  demand {(at(b) - at(a)) / (b - a):4.2f}")
        t = b
    sys.exit(proc.returncode)


if __name__ == "__main__":
    main()

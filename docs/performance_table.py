#!/usr/bin/env python3
"""The before/after steps/s table of docs/performance.md.

Runs `polyroll simulate --preset P --set sim.dt=H --duration 30 --json` for every preset at
1 ms and 1/60 s with two binaries, interleaved, REPS times each, pinned to one core
(`taskset -c 1`), and prints the markdown rows: median steps/s (steps / wall_time_s) of each,
and the share of steps whose costliest solve was clarabel (before, after) and the primal
lagged cone (after).

    cargo build --release
    git worktree add /tmp/base BASE && (cd /tmp/base && cargo build --release)
    python3 docs/performance_table.py /tmp/base/target/release/polyroll target/release/polyroll

(PRESETS=a,b to measure only some presets.)
"""
import json
import os
import statistics
import subprocess
import sys

PRESETS = os.environ.get("PRESETS", ",".join([
    "octagon-rolling", "icosahedron-rolling", "seed-octagon-table4", "seed-icosahedron-manual",
    "prototype-icosahedron", "seed-matlab-single", "prototype-rolling"])).split(",")


def run(binary, preset, dt, duration):
    out = subprocess.run(
        ["taskset", "-c", "1", binary, "simulate", "--preset", preset, "--set", f"sim.dt={dt}",
         "--duration", duration, "--json"],
        capture_output=True, text=True, check=True).stdout
    return json.loads(out)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    before, after = sys.argv[1], sys.argv[2]
    reps = int(os.environ.get("REPS", "3"))
    duration = os.environ.get("DURATION", "30")
    print("| preset | h | steps/s before | steps/s now | clarabel before | clarabel now | primal now |")
    print("|---|---|---:|---:|---:|---:|---:|")
    for preset in PRESETS:
        for dt, label in [("0.001", "1 ms"), ("1/60", "1/60 s")]:
            speed = {before: [], after: []}
            last = {}
            for _ in range(reps):
                for binary in (before, after):
                    d = run(binary, preset, dt, duration)
                    speed[binary].append(d["steps"] / d["wall_time_s"])
                    last[binary] = d
            b, a = last[before], last[after]
            print("| %s | %s | %s | %s | %.1f %% | %.1f %% | %.1f %% |" % (
                preset, label,
                f"{statistics.median(speed[before]):,.0f}".replace(",", " "),
                f"{statistics.median(speed[after]):,.0f}".replace(",", " "),
                100 * b["clarabel_fraction"], 100 * a["clarabel_fraction"],
                100 * a.get("primal_fraction", 0.0)), flush=True)


if __name__ == "__main__":
    main()

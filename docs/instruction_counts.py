#!/usr/bin/env python3
"""Instructions per step of every preset, counted by valgrind's callgrind: a measure of the
engine's cost that does not move with the machine's load or clock (steps/s on this VM vary by
30 % from run to run and by 3x between sessions; the instruction count of a rollout is the
same on every run).

Runs `stage_profile PRESET DT 30 untimed` (the stage clock off, as in a rollout) under `valgrind --tool=callgrind` with each given build of
the example, for every preset at 1 ms and 1/60 s, and prints the markdown rows: instructions
per step in `World::step` and in its contact solves, and the sub-steps and solves per step.

    cargo build --release -p polyroll-model --example stage_profile
    git worktree add /tmp/base BASE
    (cd /tmp/base && cargo build --release -p polyroll-model --example stage_profile)
    python3 docs/instruction_counts.py /tmp/base/target/release/examples/stage_profile \\
        target/release/examples/stage_profile

(needs valgrind; about 10 s a rollout. PRESETS=a,b to measure only some presets.)

    python3 docs/instruction_counts.py --simulate BEFORE_POLYROLL AFTER_POLYROLL

counts the whole `polyroll simulate --preset P --set sim.dt=H --duration 30 --json` instead
(the rollout's metrics and the model's forces included, what its steps/s measure): the rows
give instructions per step of the program, before and now.
"""
import os
import re
import subprocess
import sys
import tempfile

PRESETS = os.environ.get("PRESETS", ",".join([
    "octagon-rolling", "icosahedron-rolling", "seed-octagon-table4", "seed-icosahedron-manual",
    "prototype-icosahedron", "seed-matlab-single", "prototype-rolling"])).split(",")


def inclusive(out_file, symbol):
    """The inclusive instruction count of the first function whose name ends with `symbol`."""
    text = subprocess.run(["callgrind_annotate", "--inclusive=yes", out_file],
                          capture_output=True, text=True, check=True).stdout
    for line in text.splitlines():
        m = re.match(r"\s*([\d,]+) ", line)
        if m and re.search(re.escape(symbol) + r" \[", line):
            return int(m.group(1).replace(",", ""))
    return 0


def measure(binary, preset, dt):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "callgrind.out")
        printed = subprocess.run(
            ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", binary, preset,
             dt, "30", "untimed"], capture_output=True, text=True, check=True).stdout
        steps = int(re.search(r"(\d+) steps:", printed).group(1))
        sub = re.search(r"substeps ([\d.]+), solves ([\d.]+)", printed)
        return {
            "step": inclusive(out, "World::step") / steps,
            "solve": inclusive(out, "contact::solve::solve") / steps,
            "substeps": float(sub.group(1)),
            "solves": float(sub.group(2)),
        }


def measure_simulate(binary, preset, dt):
    """Instructions per step of the whole `polyroll simulate` of a 30 s rollout."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "callgrind.out")
        printed = subprocess.run(
            ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", binary, "simulate",
             "--preset", preset, "--set", f"sim.dt={dt}", "--duration", "30", "--json"],
            capture_output=True, text=True, check=True).stdout
        steps = int(re.search(r'"steps": (\d+)', printed).group(1))
        text = subprocess.run(["callgrind_annotate", out], capture_output=True, text=True,
                              check=True).stdout
        total = int(re.search(r"([\d,]+) \(100.0%\)\s+PROGRAM TOTALS", text).group(1)
                    .replace(",", ""))
        return total / steps


def main_simulate(before, after):
    print("| preset | h | program instructions/step before | now |")
    print("|---|---|---:|---:|")
    for preset in PRESETS:
        for dt, label in [("0.001", "1 ms"), ("0.016666666666666666", "1/60 s")]:
            b, a = measure_simulate(before, preset, dt), measure_simulate(after, preset, dt)
            print("| %s | %s | %.0f | %.0f |" % (preset, label, b, a))
            sys.stdout.flush()


def main():
    if len(sys.argv) == 4 and sys.argv[1] == "--simulate":
        return main_simulate(sys.argv[2], sys.argv[3])
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    before, after = sys.argv[1], sys.argv[2]
    print("| preset | h | instructions/step before | now | of which solves before | now "
          "| sub-steps/step before | now | solves/step before | now |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for preset in PRESETS:
        for dt, label in [("0.001", "1 ms"), ("1/60", "1/60 s")]:
            b, a = measure(before, preset, dt), measure(after, preset, dt)
            print("| %s | %s | %.0f | %.0f | %.0f | %.0f | %.2f | %.2f | %.2f | %.2f |" % (
                preset, label, b["step"], a["step"], b["solve"], a["solve"],
                b["substeps"], a["substeps"], b["solves"], a["solves"]))
            sys.stdout.flush()


if __name__ == "__main__":
    main()

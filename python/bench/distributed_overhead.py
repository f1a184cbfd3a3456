"""The cost of Ray: evaluations/s of `python -m polyroll.distributed` on a local Ray cluster vs
`polyroll optimize` on the same machine, for the robust search of a preset (30 s rollouts, 8
scenarios an evaluation), the same settings and seed, so the same rollouts.

Run it in a network namespace with only loopback (Ray binds to the external address otherwise):

    python/netns VENV/bin/python python/bench/distributed_overhead.py [--repeats 3] [--json OUT]

Each repeat runs both, interleaved; the table gives medians. Rates are evaluations over the
optimizer's wall time (`wall_time_s`: the run from its first ask to its last tell, Ray's task
traffic and worker start included; the cluster's own start, about 3 s, is not). overhead =
1 - distributed rate / CLI rate. Asserts nothing: it measures.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
BINARY = os.environ.get("POLYROLL_BIN") or os.path.join(HERE, "..", "..", "target", "release",
                                                        "polyroll")


def settings(preset: str, budget: int):
    return dict(preset=preset, objective="robust", method="cmaes", seed=7, budget=budget,
                population=8)


def cli_rate(s, cpus: int, scratch: str):
    out = os.path.join(scratch, f"cli-{time.monotonic_ns()}")
    flags = [f"--{k}={v}" for k, v in s.items()]
    p = subprocess.run([BINARY, "optimize", *flags, f"--threads={cpus}", "--quiet", "--json",
                        f"--out={out}"], capture_output=True, text=True, check=True)
    summary = json.loads(p.stdout)
    shutil.rmtree(out)
    return summary["evaluations"] / summary["wall_time_s"], summary


def distributed_rate(s, scratch: str):
    import polyroll.distributed as pd
    out = os.path.join(scratch, f"ray-{time.monotonic_ns()}")
    t = time.monotonic()
    summary = pd.run(out, **s)
    outer = time.monotonic() - t
    shutil.rmtree(out)
    return summary["evaluations"] / summary["wall_time_s"], summary, outer


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--presets", default="octagon-rolling,icosahedron-rolling")
    ap.add_argument("--budget", type=int, default=48, help="evaluations a run [48]")
    ap.add_argument("--cpus", type=int, default=2, help="CPUs of both [2]")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--json", help="write the measurements here")
    args = ap.parse_args()

    import ray
    scratch = tempfile.mkdtemp(prefix="polyroll-bench-")
    os.environ["HOME"] = scratch  # Ray's auth token and session files stay in the scratch
    ray.init(num_cpus=args.cpus, include_dashboard=False, log_to_driver=False)
    rows = []
    for preset in args.presets.split(","):
        s = settings(preset, args.budget)
        cli, dist, outer = [], [], []
        for _ in range(args.repeats):
            r, c = cli_rate(s, args.cpus, scratch)
            cli.append(r)
            r, d, o = distributed_rate(s, scratch)
            dist.append(r)
            outer.append(d["evaluations"] / o)
            same = {k: v for k, v in c.items() if k != "wall_time_s"} == \
                {k: v for k, v in d.items() if k != "wall_time_s"}
            if not same:
                print(f"{preset}: the runs differ", file=sys.stderr)
                return 1
        row = dict(preset=preset, evaluations=args.budget, rollouts=args.budget * 8,
                   cli_eval_per_s=statistics.median(cli), ray_eval_per_s=statistics.median(dist),
                   ray_eval_per_s_with_setup=statistics.median(outer), cli_runs=cli,
                   ray_runs=dist)
        row["overhead"] = 1.0 - row["ray_eval_per_s"] / row["cli_eval_per_s"]
        rows.append(row)
    ray.shutdown()
    shutil.rmtree(scratch, ignore_errors=True)
    print(f"| preset | rollouts a run | `polyroll optimize` eval/s | Ray eval/s | overhead |")
    print("|---|---:|---:|---:|---:|")
    for r in rows:
        print(f"| {r['preset']} | {r['rollouts']} | {r['cli_eval_per_s']:.2f} | "
              f"{r['ray_eval_per_s']:.2f} | {100 * r['overhead']:+.1f} % |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(dict(cpus=args.cpus, repeats=args.repeats, rows=rows), f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())

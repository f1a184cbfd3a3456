"""Robust optimization on a Ray cluster: ``polyroll optimize`` with its rollouts spread over
the cluster's workers.

Each generation the optimizer asks for a batch of genomes; every (genome, condition) pair is one
rollout (one ``[robust]`` scenario: friction x step x moving-mass scale x frame-mass scale; one
rollout for ``sim``). The pairs go to Ray tasks in contiguous chunks, sized so that each CPU of
the cluster gets about ``TASKS_PER_CPU`` tasks a generation (a task costs about a millisecond,
a 30 s rollout 20-200 ms). The outcomes are gathered in index order and folded into each
genome's fitness by the same code as ``polyroll optimize`` (the worst condition, or the first
failure), so a run gives the history of ``polyroll optimize`` with the same settings, bit for
bit, and writes the same folder: run.json, individuals.csv, checkpoint.json (at most every 2 s
and at the end), history.csv, best.toml and history.svg. ``--resume`` continues a killed run
from its checkpoint, in this module or in the CLI.

A worker that dies mid-generation (killed, out of memory, its node lost) is retried by Ray
(``max_retries``); rollouts are deterministic, so the retry gives the same outcome and the run
is unchanged. An exception inside a task is not retried: it is a bug, and the run stops.

    python -m polyroll.distributed --address auto --preset octagon-rolling \\
        --objective robust --method cmaes --seed 7 --budget 48 --population 8 --out runs/oct

From Python::

    import ray, polyroll.distributed as pd
    ray.init(address="auto")
    summary = pd.run("runs/oct", preset="octagon-rolling", objective="robust",
                     method="cmaes", seed=7, budget=48, population=8)
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

from . import _polyroll

__all__ = ["run", "evaluate_chunk", "chunk_size", "main", "TASKS_PER_CPU"]

#: Tasks per cluster CPU per generation when no chunk size is given: enough to balance rollouts
#: of unequal cost (h = 1 ms rolls 17x more steps than 1/60 s), few enough to amortise a task.
TASKS_PER_CPU = 4

# The objective a worker process built last, keyed by its spec: a task of the same run reuses it.
_CACHE: Dict[Tuple[str, str, str], Any] = {}

Outcome = Tuple[Optional[float], Optional[str]]


def evaluate_chunk(spec: Tuple[str, str, str], items: Sequence[Tuple[List[float], int]]) -> List[Outcome]:
    """A task: each (genes, condition) of ``items``, in order, as (fitness, None) or (None,
    message). ``spec`` is (design TOML, objective name, genes text) from ``Run.worker_spec``."""
    objective = _CACHE.get(spec)
    if objective is None:
        _CACHE.clear()
        objective = _CACHE[spec] = _polyroll.RobotObjective(*spec)
    return objective.evaluate(list(items))


def chunk_size(items: int, cpus: float) -> int:
    """Rollouts per task for ``items`` rollouts on ``cpus`` CPUs: about ``TASKS_PER_CPU`` tasks
    per CPU, at least one rollout a task."""
    return max(1, math.ceil(items / max(1.0, cpus * TASKS_PER_CPU)))


def run(out: str, *, resume: bool = False, preset: Optional[str] = None,
        config: Optional[str] = None, overrides: Sequence[str] = (),
        objective: Optional[str] = None, method: Optional[str] = None,
        seed: Optional[int] = None, generations: Optional[int] = None,
        budget: Optional[int] = None, population: Optional[int] = None,
        genes: Optional[str] = None, address: Optional[str] = None,
        num_cpus: Optional[int] = None, chunk: Optional[int] = None, max_retries: int = 3,
        evaluate: Callable[..., List[Outcome]] = evaluate_chunk,
        progress: Optional[Callable[[int, float, float, int, float], None]] = None) -> Dict[str, Any]:
    """Runs ``polyroll optimize --out OUT`` (the same keywords as its flags; ``budget`` is
    ``--budget``, the largest number of evaluations) with the rollouts as tasks on the Ray
    cluster this process is connected to; if it is not, on the cluster at ``address``
    (``ray.init``'s: ``"auto"``, ``"HOST:PORT"``), or without one on a new local cluster of
    ``num_cpus`` CPUs (default all). The settings are checked before Ray is touched.

    ``chunk`` sets the rollouts per task (default: ``chunk_size``); ``max_retries`` how often a
    task whose worker died is rerun; ``evaluate`` is the task's function (``evaluate_chunk``, or
    a wrapper of it); ``progress(generation, best, mean, evaluations, seconds)`` is called after
    each generation. Returns the ``polyroll optimize --json`` summary; raises ``ValueError``
    with the CLI's message for a bad setting, and ``RuntimeError`` if every evaluation failed.
    """
    import ray

    if chunk is not None and chunk < 1:
        raise ValueError(f"chunk = {chunk} is out of range: allowed [1, inf)")
    if max_retries < 0:
        raise ValueError(f"max_retries = {max_retries} is out of range: allowed [0, inf)")
    for name, value in (("seed", seed), ("generations", generations), ("budget", budget),
                        ("population", population)):
        if value is not None and not 0 <= value < 2 ** 64:
            raise ValueError(f"{name} = {value} is out of range: allowed [0, 2^64 - 1]")
    if num_cpus is not None and num_cpus < 1:
        raise ValueError(f"num_cpus = {num_cpus} is out of range: allowed [1, inf)")
    r = _polyroll.Run(str(out), resume=resume, preset=preset, config=config,
                      overrides=list(overrides), objective=objective, method=method, seed=seed,
                      generations=generations, budget=budget, population=population, genes=genes)
    if not ray.is_initialized():
        ray.init(address=address, num_cpus=num_cpus if address is None else None,
                 include_dashboard=False, log_to_driver=False)
    task = ray.remote(max_retries=max_retries, retry_exceptions=False)(evaluate)
    spec = ray.put(r.worker_spec())
    conditions = r.conditions()
    cpus = ray.cluster_resources().get("CPU", 1.0)
    start, seen = time.monotonic(), None
    while (batch := r.ask()) is not None:
        if progress is not None and (p := r.progress) is not None and p[0] != seen:
            seen = p[0]
            progress(*p, time.monotonic() - start)
        items = [(g, k) for g, _seed in batch for k in range(conditions)]
        size = chunk or chunk_size(len(items), cpus)
        refs = [task.remote(spec, items[i:i + size]) for i in range(0, len(items), size)]
        # ray.get keeps the order of refs: the outcomes come back in index order.
        flat = [o for part in ray.get(refs) for o in part]
        r.tell([flat[i * conditions:(i + 1) * conditions] for i in range(len(batch))])
    summary, first = r.finish()
    if progress is not None and (p := r.progress) is not None and p[0] != seen:
        progress(*p, time.monotonic() - start)
    if summary is None:
        raise RuntimeError(f"every evaluation failed (first: {first}); no best.toml written")
    return json.loads(summary)


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m polyroll.distributed",
        description="polyroll optimize with its rollouts as tasks on a Ray cluster; the same "
                    "flags, folder and history as `polyroll optimize`.")
    p.add_argument("--address", help="the Ray cluster: auto, HOST:PORT, or none to start a "
                                     "local one (ray.init's address)")
    p.add_argument("--num-cpus", type=int, help="CPUs of the local cluster started without "
                                                "--address (default: all)")
    p.add_argument("--objective", choices=["sim", "robust", "prototype"],
                   help="the fitness to maximise [default: sim]")
    p.add_argument("--method", help="ga, fga, cmaes, nelder-mead, hybrid, grid4 [default: cmaes]")
    p.add_argument("--preset", help="a built-in preset (polyroll presets lists them)")
    p.add_argument("--config", help="a TOML configuration file")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a field (repeatable)")
    p.add_argument("--genes", metavar="PATH=LO:HI,...", help="genes over config fields")
    p.add_argument("--seed", type=int, help="seed of the run [default: 1]")
    p.add_argument("--generations", "--rounds", type=int, help="generations to run")
    p.add_argument("--population", type=int, help="population size")
    p.add_argument("--budget", "--max-evaluations", type=int, help="largest number of evaluations")
    p.add_argument("--chunk", type=int, help="rollouts per Ray task [default: about "
                                             f"{TASKS_PER_CPU} tasks per CPU a generation]")
    p.add_argument("--max-retries", type=int, default=3,
                   help="reruns of a task whose worker died [default: 3]")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder")
    p.add_argument("--resume", action="store_true", help="continue the run in DIR")
    p.add_argument("--json", action="store_true", help="print the result as one JSON object")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    return p


def main(argv: Optional[Sequence[str]] = None) -> int:
    """The command line; returns the exit code (0 done, 1 every evaluation failed, 2 bad
    input), as ``polyroll optimize``."""
    args = _parser().parse_args(argv)

    def report(generation: int, best: float, mean: float, evaluations: int, seconds: float) -> None:
        print(f"generation {generation}: best {best:.4f} mean {mean:.4f} "
              f"{evaluations / max(seconds, 1e-9):.1f} eval/s", file=sys.stderr)

    try:
        summary = run(args.out, resume=args.resume, preset=args.preset, config=args.config,
                      overrides=args.overrides, objective=args.objective, method=args.method,
                      seed=args.seed, generations=args.generations, budget=args.budget,
                      population=args.population, genes=args.genes, address=args.address,
                      num_cpus=args.num_cpus, chunk=args.chunk,
                      max_retries=args.max_retries, progress=None if args.quiet else report)
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except RuntimeError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(f"best fitness {summary['best_fitness']:.6f} after {summary['evaluations']} "
              f"evaluations in {summary['generations']} generations "
              f"({summary['wall_time_s']:.1f} s)")
        for k, v in summary["best_params"].items():
            print(f"  {k:24} {v:.6f}")
        print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

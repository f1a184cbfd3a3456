"""polyroll.distributed on a local Ray cluster of 2 CPUs: the same run as `polyroll optimize`,
bit for bit, whether a worker dies or the run is resumed; the same files and errors."""

import csv
import json
import os
import subprocess
import sys

import pytest

import polyroll.distributed as pd

# A robust search of the octagon: 8 genomes x 8 scenarios = 64 rollouts of 30 s a generation.
SETTINGS = dict(preset="octagon-rolling", objective="robust", method="cmaes", seed=7,
                population=8)
FLAGS = ["--preset", "octagon-rolling", "--objective", "robust", "--method", "cmaes",
         "--seed", "7", "--population", "8"]


def _history(out):
    """history.csv without its wall-clock column."""
    with open(os.path.join(out, "history.csv")) as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        del r["wall_s"]
    return rows


def _read(out, name):
    with open(os.path.join(out, name)) as f:
        return f.read()


def _same_run(a, b):
    assert _history(a) == _history(b)
    for name in ("individuals.csv", "best.toml"):
        assert _read(a, name) == _read(b, name), name
    assert json.loads(_read(a, "run.json")) == json.loads(_read(b, "run.json"))
    assert _read(b, "history.svg").startswith("<svg")


@pytest.fixture(scope="module")
def reference(cli, tmp_path_factory):
    """`polyroll optimize` of SETTINGS with budgets 16 and 24 on this machine's 2 threads."""
    runs = {}
    for budget in (16, 24):
        out = str(tmp_path_factory.mktemp(f"cli{budget}") / "run")
        code, stdout, err = cli("optimize", *FLAGS, "--budget", str(budget), "--threads", "2",
                                "--quiet", "--json", "--out", out)
        assert code == 0, err
        runs[budget] = (out, json.loads(stdout))
    return runs


@pytest.fixture(scope="module")
def connected(ray_cluster):
    import ray
    ray.init(address=ray_cluster, log_to_driver=False)
    yield ray
    ray.shutdown()


def _without_wall(summary):
    return {k: v for k, v in summary.items() if k != "wall_time_s"}


def test_the_distributed_run_is_the_cli_run(connected, reference, tmp_path):
    out = str(tmp_path / "run")
    seen = []
    summary = pd.run(out, budget=16, progress=lambda *p: seen.append(p[:4]), **SETTINGS)
    cli_out, cli_summary = reference[16]
    assert _without_wall(summary) == _without_wall(cli_summary)
    _same_run(cli_out, out)
    # One progress line per generation, with the history's figures.
    assert [(g, b, m) for g, b, m, _ in seen] == [
        (int(r["generation"]), float(r["best"]), float(r["mean"])) for r in _history(out)]
    # Chunked differently, the same run.
    other = str(tmp_path / "chunk3")
    assert _without_wall(pd.run(other, budget=16, chunk=3, **SETTINGS)) == _without_wall(summary)
    _same_run(out, other)


def test_a_worker_killed_mid_generation_costs_a_retry_not_a_result(connected, reference, tmp_path):
    flag = str(tmp_path / "killed")

    def dies_once(spec, items):
        # The first task to start dies as a killed worker does (no exception, no cleanup):
        # Ray reruns it on a fresh worker.
        import os
        from polyroll.distributed import evaluate_chunk
        try:
            os.close(os.open(flag, os.O_CREAT | os.O_EXCL))
        except FileExistsError:
            return evaluate_chunk(spec, items)
        os._exit(9)

    out = str(tmp_path / "run")
    summary = pd.run(out, budget=16, evaluate=dies_once, **SETTINGS)
    assert os.path.exists(flag), "no worker died: the test tested nothing"
    cli_out, cli_summary = reference[16]
    assert _without_wall(summary) == _without_wall(cli_summary)
    _same_run(cli_out, out)
    # Without retries the same death stops the run: the retry is what saved it.
    os.remove(flag)
    import ray
    stopped = str(tmp_path / "no-retry")
    with pytest.raises(ray.exceptions.RayError):
        pd.run(stopped, budget=16, evaluate=dies_once, max_retries=0, **SETTINGS)
    # The stopped run records nothing it did not evaluate: no rows, no checkpoint.
    import gc
    gc.collect()
    assert _read(stopped, "individuals.csv").count("\n") == 1
    assert not os.path.exists(os.path.join(stopped, "checkpoint.json"))


def test_a_resumed_run_continues_bit_for_bit_in_either_tool(connected, reference, cli, tmp_path):
    def raise_budget(out, budget):
        # As a run cut short leaves it: the checkpoint of a shorter budget, raised to the
        # reference's in both records (as the CLI's own resume test does).
        for name, edit in (("checkpoint.json", lambda j: j["settings"]["budget"].update(
                max_evaluations=budget)), ("run.json", lambda j: j.update(budget=budget))):
            path = os.path.join(out, name)
            with open(path) as f:
                j = json.load(f)
            edit(j)
            with open(path, "w") as f:
                json.dump(j, f)

    # Started here, resumed here.
    out = str(tmp_path / "here")
    pd.run(out, budget=16, **SETTINGS)
    raise_budget(out, 24)
    summary = pd.run(out, resume=True)
    assert _without_wall(summary) == _without_wall(reference[24][1])
    _same_run(reference[24][0], out)
    # Started by the CLI, resumed here.
    out = str(tmp_path / "cli")
    code, _, err = cli("optimize", *FLAGS, "--budget", "16", "--quiet", "--out", out)
    assert code == 0, err
    raise_budget(out, 24)
    pd.run(out, resume=True, seed=7)
    _same_run(reference[24][0], out)
    # A setting that differs from the recorded run's is refused with the CLI's message.
    with pytest.raises(ValueError, match="--seed 8 differs from the run's 7"):
        pd.run(out, resume=True, seed=8)


def test_bad_input_is_a_value_error_with_the_cli_message(connected, cli, tmp_path):
    out = str(tmp_path / "bad")
    code, _, err = cli("optimize", *FLAGS, "--set", "ground.friction=-1", "--quiet", "--out", out)
    assert code == 2
    with pytest.raises(ValueError) as e:
        pd.run(out, overrides=["ground.friction=-1"], **SETTINGS)
    assert str(e.value) == err.strip().removeprefix("error: ")
    with pytest.raises(ValueError, match="--population 1 is out of range: allowed"):
        pd.run(out, **{**SETTINGS, "population": 1})
    with pytest.raises(ValueError, match="analytic runs no rollouts"):
        pd.run(out, objective="analytic")
    with pytest.raises(ValueError, match="chunk = 0 is out of range"):
        pd.run(out, chunk=0, **SETTINGS)
    with pytest.raises(ValueError, match="seed = -1 is out of range"):
        pd.run(out, **{**SETTINGS, "seed": -1})
    missing = str(tmp_path / "no" / "such" / "run")
    code, _, err = cli("optimize", *FLAGS, "--quiet", "--out", missing)
    assert code == 2
    with pytest.raises(ValueError) as e:
        pd.run(missing, **SETTINGS)
    assert str(e.value) == err.strip().removeprefix("error: ")
    assert not os.path.exists(out), "bad input wrote a folder"
    # A folder of the analytic objective is refused on resume, its files left as they were.
    analytic = str(tmp_path / "analytic")
    code, _, err = cli("optimize", "--objective", "analytic", "--method", "ga", "--generations",
                       "2", "--population", "8", "--quiet", "--out", analytic)
    assert code == 0, err
    before = {n: _read(analytic, n) for n in ("individuals.csv", "checkpoint.json", "run.json")}
    with pytest.raises(ValueError, match="analytic runs no rollouts"):
        pd.run(analytic, resume=True)
    assert before == {n: _read(analytic, n) for n in before}


def test_the_command_line_on_an_existing_cluster(ray_cluster, reference, tmp_path):
    out = str(tmp_path / "run")
    p = subprocess.run([sys.executable, "-m", "polyroll.distributed", "--address", ray_cluster,
                        *FLAGS, "--budget", "16", "--json", "--out", out],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert _without_wall(json.loads(p.stdout)) == _without_wall(reference[16][1])
    _same_run(reference[16][0], out)
    assert "generation 1: best" in p.stderr
    p = subprocess.run([sys.executable, "-m", "polyroll.distributed", "--address", ray_cluster,
                        *FLAGS, "--population", "1", "--out", str(tmp_path / "bad")],
                       capture_output=True, text=True)
    assert p.returncode == 2
    # Refused before Ray is reached: one line, the CLI's.
    assert p.stderr.strip() == "error: --population 1 is out of range: allowed [2, 100000]"


@pytest.mark.parametrize("objective, preset", [("sim", "octagon-rolling"),
                                               ("prototype", "prototype-icosahedron")])
def test_every_robot_objective_gives_the_cli_run(connected, cli, tmp_path, objective, preset):
    # Short rollouts: the point is the fold and the files, for one condition (sim) and for the
    # servo-driven co-simulation's eight (prototype).
    flags = ["--preset", preset, "--objective", objective, "--method", "cmaes", "--seed", "3",
             "--population", "4", "--budget", "8", "--set", "sim.duration=3"]
    ref = str(tmp_path / "cli")
    code, stdout, err = cli("optimize", *flags, "--threads", "2", "--quiet", "--json",
                            "--out", ref)
    assert code == 0, err
    out = str(tmp_path / "ray")
    summary = pd.run(out, preset=preset, objective=objective, method="cmaes", seed=3,
                     population=4, budget=8, overrides=["sim.duration=3"])
    assert _without_wall(summary) == _without_wall(json.loads(stdout))
    _same_run(ref, out)

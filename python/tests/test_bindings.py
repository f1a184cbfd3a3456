"""The bindings against the CLI: the same summary (every key, bit for bit), the same
trajectory, the same error messages; rollouts that release the interpreter."""

import json
import math
import threading
import time

import numpy as np
import pytest

import polyroll


def same(a, b):
    """Equal, NaN included (the summary has NaN where a quantity is undefined)."""
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    return a == b


@pytest.mark.parametrize("preset,sets", [
    ("octagon-rolling", [("ground.friction", 0.7), ("sim.duration", 5.0)]),
    ("prototype-icosahedron", [("sim.dt", 1 / 60), ("sim.duration", 6.0)]),
])
def test_summary_is_the_cli_json(cli, preset, sets):
    config = polyroll.Config.preset(preset)
    for key, value in sets:
        config = config.set(key, value)
    run = polyroll.simulate(config)
    args = ["simulate", "--preset", preset, "--json"]
    for key, value in sets:
        args += ["--set", f"{key}={value!r}"]
    code, out, err = cli(*args)
    assert code == 0, err
    expected = json.loads(out)
    got = dict(run.summary)
    del got["wall_time_s"], expected["wall_time_s"]
    assert got.keys() == expected.keys()
    for key in expected:
        assert same(got[key], expected[key]), key


def test_trajectory_is_the_cli_csv(cli, tmp_path):
    config = polyroll.Config.preset("octagon-rolling").set("sim.duration", 2.0)
    run = polyroll.simulate(config, record=True)
    code, _, err = cli("simulate", "--preset", "octagon-rolling", "--set", "sim.duration=2.0",
                       "--out", str(tmp_path / "run"))
    assert code == 0, err
    lines = (tmp_path / "run" / "trajectory.csv").read_text().splitlines()
    header = lines[0].split(",")
    assert list(run.trajectory.keys()) == header
    data = np.array([[float(v) for v in line.split(",")] for line in lines[1:]])
    for i, name in enumerate(header):
        np.testing.assert_array_equal(run.trajectory[name], data[:, i], err_msg=name)
    # The initial state at t = 0, then evenly sampled.
    t = run.trajectory["t"]
    assert t[0] == 0.0
    np.testing.assert_allclose(np.diff(t), t[1] - t[0], rtol=1e-9)


@pytest.mark.parametrize("key,value", [
    ("ground.friction", -1.0),
    ("sim.dt", 0.0),
    ("sim.gap_tolerance", 0.0),
    ("sim.impact_speed", -1.0),
    ("drive.omega", float("nan")),
    ("frame.nonsense", 1.0),
])
def test_bad_input_raises_the_cli_message(cli, key, value):
    with pytest.raises(ValueError) as raised:
        polyroll.Config.preset("octagon-rolling").set(key, value)
    code, _, err = cli("simulate", "--preset", "octagon-rolling", "--set",
                       f"{key}={polyroll._format_value(value)}", "--json")
    assert code == 2
    assert err.strip() == "error: " + str(raised.value)


def test_unknown_preset_lists_the_names():
    with pytest.raises(ValueError, match="octagon-rolling"):
        polyroll.Config.preset("no-such-preset")


def test_toml_round_trip():
    config = polyroll.Config.preset("seed-matlab-single").set("sim.duration", 1.0)
    again = polyroll.Config.from_toml(config.to_toml())
    assert polyroll.simulate(config).summary["displacement_m"] == \
        polyroll.simulate(again).summary["displacement_m"]


def test_rollouts_release_the_interpreter():
    # While a rollout runs, another Python thread keeps counting; with the interpreter held
    # it could not run at all during the call.
    config = polyroll.Config.preset("icosahedron-rolling").set("sim.duration", 20.0)
    ticks = [0]
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks[0] += 1

    worker = threading.Thread(target=count)
    worker.start()
    time.sleep(0.05)
    before = ticks[0]
    start = time.perf_counter()
    polyroll.simulate(config)
    elapsed = time.perf_counter() - start
    during = ticks[0] - before
    stop.set()
    worker.join()
    assert elapsed > 0.02, elapsed
    assert during > 1000, f"{during} counts in {elapsed:.3f} s"


def test_validate_quick_passes():
    report = polyroll.validate(quick=True, dt=[1e-3], cases=["static_tip/octagon"])
    assert report["failed"] == 0 and report["passed"] > 0


def test_presets_are_the_cli_list(cli):
    names = [name for name, _ in polyroll.presets()]
    code, out, err = cli("presets")
    assert code == 0, err
    assert names == [line.split()[0] for line in out.splitlines() if line.strip()]
    assert "prototype-rolling" in names and len(names) == 7


@pytest.mark.parametrize("options,flags", [
    ({}, []),
    ({"pulley_radius_m": 0.03, "steps_per_cycle": 4}, ["--pulley-radius", "0.03",
                                                       "--steps-per-cycle", "4"]),
])
def test_schedule_is_the_cli_json(cli, options, flags):
    config = polyroll.Config.preset("prototype-icosahedron").set("sim.duration", 8.0)
    report = polyroll.schedule(config, **options)
    code, out, err = cli("schedule", "--preset", "prototype-icosahedron", "--set",
                         "sim.duration=8.0", "--json", *flags)
    assert code in (0, 1), err
    assert same(report, json.loads(out))
    assert "cosim" in report["closed_loop"]


def test_schedule_bad_input_is_a_value_error():
    with pytest.raises(ValueError, match="supply_voltage"):
        polyroll.schedule(polyroll.Config.preset("prototype-icosahedron"), voltage_v=20.0)


@pytest.mark.parametrize("preset,faithful", [
    ("seed-octagon-table4", False), ("seed-matlab-single", True)])
def test_analyze_is_the_cli_json(cli, preset, faithful):
    config = polyroll.Config.preset(preset)
    code, out, err = cli("analyze", "--preset", preset, "--json",
                         *(["--faithful"] if faithful else []))
    assert code == 0, err
    assert same(polyroll.analyze(config, faithful=faithful), json.loads(out))


def test_analyze_refuses_what_the_cli_refuses(cli):
    # The faithful listing takes only its own drive encoding.
    with pytest.raises(ValueError) as raised:
        polyroll.analyze(polyroll.Config.preset("seed-octagon-table4"), faithful=True)
    code, _, err = cli("analyze", "--preset", "seed-octagon-table4", "--faithful", "--json")
    assert code == 2
    assert err.strip() == "error: " + str(raised.value)


def test_analyze_genes_is_the_cli_json(cli):
    genes = [0.5] * 12
    code, out, err = cli("analyze", "--seed-genes", ",".join(["0.5"] * 12), "--json")
    assert code == 0, err
    assert same(polyroll.analyze_genes(genes), json.loads(out))
    with pytest.raises(ValueError, match="g3"):
        polyroll.analyze_genes([0.5, 0.5, 1.5] + [0.5] * 9)


@pytest.mark.parametrize("shape,args,kwargs", [
    ("icosahedron", ["--edge", "0.3"], {"edge": 0.3}),
    ("prism", ["--sides", "6", "--edge", "0.2", "--length", "0.4"],
     {"edge": 0.2, "sides": 6, "length": 0.4}),
])
def test_geometry_is_the_cli_json(cli, shape, args, kwargs):
    code, out, err = cli("geometry", "--shape", shape, *args, "--json")
    assert code == 0, err
    assert same(polyroll.geometry(shape, **kwargs), json.loads(out))


def test_ask_tell_reproduces_the_cli_run(cli, tmp_path):
    """polyroll optimize --objective sim --method cmaes --seed 7 --budget 16 --population 8, and
    the same run asked and told from Python with objective_fitness: the same history."""
    preset, sets = "octagon-rolling", ["sim.duration=3.0"]
    code, _, err = cli("optimize", "--objective", "sim", "--preset", preset, "--set", sets[0],
                       "--method", "cmaes", "--seed", "7", "--budget", "16", "--population", "8",
                       "--out", str(tmp_path / "opt"), "--quiet")
    assert code == 0, err
    config = polyroll.Config.preset(preset).set("sim.duration", 3.0)
    genes = polyroll.objective_genes("sim")
    opt = polyroll.Optimizer("cmaes", dimension=len(genes), seed=7, max_evaluations=16,
                             population=8)
    told = 0
    while (batch := opt.ask()) is not None:
        opt.tell([polyroll.objective_fitness(config, g, s) for g, s in batch])
        told += len(batch)
    result = json.loads(opt.result())
    assert told == result["evaluations"] == 16
    rows = (tmp_path / "opt" / "history.csv").read_text().splitlines()
    header = rows[0].split(",")
    cli_rows = [dict(zip(header, r.split(","))) for r in rows[1:]]
    assert len(cli_rows) == len(result["history"])
    for mine, theirs in zip(result["history"], cli_rows):
        for key in ("best", "mean", "stdev"):
            assert mine[key] == float(theirs[key]), key
        assert mine["evaluations"] == int(theirs["evaluations"])


def test_ask_tell_refuses_bad_use():
    with pytest.raises(ValueError, match="allowed ga, fga, cmaes"):
        polyroll.Optimizer("simplex", dimension=2)
    opt = polyroll.Optimizer("cmaes", dimension=2, max_evaluations=20)
    batch = opt.ask()
    with pytest.raises(ValueError):
        opt.tell([0.0] * (len(batch) + 1))
    opt.tell([None] * len(batch))          # failures are scored, not fatal

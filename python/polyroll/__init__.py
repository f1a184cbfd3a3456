"""polyroll from Python: configurations, rollouts and validation of resonant rolling polyhedra.

The same library calls as the ``polyroll`` command line, with the same validation and the same
messages: a bad field raises ``ValueError`` with the CLI's error line (without ``error: ``).
SI units throughout (m, kg, s, rad, N). Rollouts release the interpreter, so Python threads
(and Ray workers) run them in parallel.

    import polyroll
    run = polyroll.simulate(polyroll.Config.preset("octagon-rolling").set("ground.friction", 0.5),
                            record=True)
    run.summary["faces_net"], run.trajectory["x"]
"""

from __future__ import annotations

import io
import json
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import _polyroll

__all__ = ["Config", "Rollout", "simulate", "analyze", "analyze_genes", "geometry", "validate",
           "schedule", "presets", "Optimizer", "objective_fitness", "objective_genes"]

Optimizer = _polyroll.Optimizer
Optimizer.__doc__ = """An optimizer run whose evaluations you do (ask/tell).

    opt = polyroll.Optimizer("cmaes", dimension=7, seed=7, max_evaluations=80, population=8)
    while (batch := opt.ask()) is not None:
        opt.tell([fitness(genes, seed) for genes, seed in batch])   # None for a failure
    result = opt.result()   # {"history": [...], "best_fitness", "best_genes", "evaluations"}

Methods: ga, fga, cmaes, nelder-mead, hybrid, grid4 (``polyroll optimize --method``). Genes
are in [0, 1]; higher fitness is better. With the fitness ``objective_fitness`` gives, the run
is the CLI's ``polyroll optimize`` with the same method, seed and budget, bit for bit."""


def _format_value(value: Any) -> str:
    """A Python value as the text of a ``--set key=value`` override."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float, np.floating, np.integer)):
        # repr of a float is the shortest text that reads back to the same double.
        return repr(float(value)) if isinstance(value, (float, np.floating)) else str(int(value))
    if isinstance(value, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_format_value(v) for v in value) + "]"
    if isinstance(value, str):
        return value
    raise ValueError(f"{value!r}: a number, a bool, a string or a list of them")


class Config:
    """A validated configuration: a preset or a TOML text, then ``key=value`` overrides.

    Immutable: ``set`` returns a new Config (validated, or ``ValueError``).
    """

    def __init__(self, *, preset: Optional[str] = None, toml: Optional[str] = None,
                 overrides: Sequence[str] = ()) -> None:
        self._preset = preset
        self._toml = toml
        self._overrides = list(overrides)
        # Validates now: a bad design never gets as far as a rollout.
        self._resolved = _polyroll.load_config(self._preset, self._toml, self._overrides)

    @classmethod
    def preset(cls, name: str) -> "Config":
        """A built-in preset (``presets()`` lists them)."""
        return cls(preset=name)

    @classmethod
    def from_toml(cls, text: str) -> "Config":
        """A configuration from TOML text (the format of ``polyroll simulate --config``)."""
        return cls(toml=text)

    def set(self, key: str, value: Any) -> "Config":
        """This configuration with ``key`` (a dotted field, e.g. ``ground.friction``) set."""
        return Config(preset=self._preset, toml=self._toml,
                      overrides=self._overrides + [f"{key}={_format_value(value)}"])

    @property
    def overrides(self) -> List[str]:
        """The ``key=value`` overrides applied, in order (as ``--set`` takes them)."""
        return list(self._overrides)

    def to_toml(self) -> str:
        """The whole configuration, defaults filled in, as TOML."""
        return self._resolved

    def _args(self) -> Tuple[Optional[str], Optional[str], List[str]]:
        return self._preset, self._toml, self._overrides

    def __repr__(self) -> str:
        source = f"preset={self._preset!r}" if self._preset else "toml=..."
        return f"Config({source}, overrides={self._overrides!r})"


@dataclass
class Rollout:
    """A rollout's results.

    ``summary``: the ``simulate --json`` keys (SI units; ``wall_time_s`` is this run's).
    ``trajectory``: with ``record=True``, the ``trajectory.csv`` columns as float arrays
    (``t`` in s, ``x, y, z`` in m, ``qw..qz`` the frame's orientation, ``vx..vz`` m/s,
    ``wx..wz`` rad/s, ``mass_x..mass_z`` m, ``face``, ``contacts``, the energy ledger in J).
    """

    summary: Dict[str, Any]
    trajectory: Optional[Dict[str, np.ndarray]]


def _columns(csv_text: str) -> Dict[str, np.ndarray]:
    lines = csv_text.splitlines()
    header = lines[0].split(",")
    data = np.loadtxt(io.StringIO("\n".join(lines[1:])), delimiter=",", ndmin=2)
    return {name: data[:, i].copy() for i, name in enumerate(header)}


def simulate(config: Config, record: bool = False) -> Rollout:
    """Runs ``config``'s rollout (``sim.duration`` at ``sim.dt``); ``record`` keeps the
    trajectory, sampled at ``sim.sample_rate``."""
    summary, trajectory = _polyroll.simulate(*config._args(), record)
    return Rollout(summary=json.loads(summary),
                   trajectory=_columns(trajectory) if trajectory is not None else None)


def analyze(config: Config, faithful: bool = False) -> Dict[str, Any]:
    """The report's analytical model of ``config`` (``analyze --json``): the corrected model
    (moments in N m, energies in J, forces in N), or with ``faithful`` its single-value MATLAB
    listing, errors included."""
    return json.loads(_polyroll.analyze(*config._args(), faithful))


def analyze_genes(genes: Sequence[float]) -> Dict[str, Any]:
    """The report's ``rolling_check_general`` of 12 genes in [0, 1] (``analyze --seed-genes``)."""
    return json.loads(_polyroll.analyze_genes([float(g) for g in genes]))


def geometry(shape: str, edge: float = 0.25, sides: Optional[int] = None,
             length: Optional[float] = None) -> Dict[str, Any]:
    """A frame's geometry (``geometry --json``): radii, volume, dihedral angle, edges in m and
    rad, and the report's Table 1 beside them. ``shape``: prism | tetrahedron | cube |
    octahedron | dodecahedron | icosahedron; a prism needs ``sides`` and ``length`` (the CLI's
    defaults are 8 and 0.3 m)."""
    return json.loads(_polyroll.geometry(shape, float(edge), sides, length))


def validate(quick: bool = True, dt: Sequence[float] = (), cases: Sequence[str] = ()) -> Dict[str, Any]:
    """The engine against its closed forms: ``validate --json``'s report (``cases``,
    ``passed``, ``failed``, ``wall_time_s``). ``dt``: step sizes in s (default 1 ms and 1/60 s);
    ``cases``: case-name prefixes (default all)."""
    return json.loads(_polyroll.validate_engine(quick, [float(h) for h in dt], list(cases)))


def schedule(config: Config, *, ids: Optional[Sequence[int]] = None,
             servo: Optional[str] = None, pulley_radius_m: Optional[float] = None,
             voltage_v: Optional[float] = None, load_derating: float = 1.0,
             steps_per_cycle: Optional[int] = None, cycles: int = 1,
             exit_radius_m: Optional[float] = None, no_speed_control: bool = False,
             closed_loop: bool = True) -> Dict[str, Any]:
    """The design's servo schedule report, as ``schedule --json`` prints it: feasibility on
    speed and torque, sizing (largest feasible amplitude, pulley radius needed), the ``.mtn``
    timing, and for a strings design the closed loop (``closed_loop``: the playback and the
    two-way co-simulation). The options are ``schedule``'s flags (servo ``ax12``, ``ax18a`` or
    ``mx28``, pulley radius in m, supply in V); each left at None takes the design's
    ``[servos]``, else the report's AX-12+ at 11.1 V, Eq. 13 and 2 steps a cycle."""
    return json.loads(_polyroll.schedule(
        *config._args(), None if ids is None else [int(i) for i in ids], pulley_radius_m,
        None if voltage_v is None else float(voltage_v), float(load_derating),
        None if steps_per_cycle is None else int(steps_per_cycle), int(cycles),
        exit_radius_m, bool(no_speed_control), bool(closed_loop), servo))


def objective_fitness(config: Config, genes: Sequence[float], seed: int = 0,
                      objective: str = "sim", genes_spec: Optional[str] = None) -> float:
    """What ``polyroll optimize --objective OBJECTIVE [--genes GENES_SPEC]`` scores ``genes``
    (in [0, 1]) of ``config`` with the individual's ``seed``: the rolling fitness of a rollout
    (``sim``), its worst case over ``[robust]`` (``robust``), or with the servos in the loop
    (``prototype``). ValueError if the evaluation fails."""
    return _polyroll.objective_fitness(*config._args(), objective, genes_spec,
                                       [float(g) for g in genes], int(seed))


def objective_genes(objective: str = "sim", genes_spec: Optional[str] = None) -> List[Tuple[str, float, float]]:
    """The genes of a robot objective: (config path, lo, hi) each; gene value g in [0, 1] sets
    the field to lo + (hi - lo) g."""
    return _polyroll.objective_genes(objective, genes_spec)


def presets() -> List[Tuple[str, str]]:
    """The built-in presets: (name, description)."""
    return _polyroll.presets()

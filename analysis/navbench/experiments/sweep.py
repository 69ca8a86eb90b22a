"""``navbench sweep``: the matrix engine over one or two swept parameters.

A swept key is ``sim.KEY`` (a simulator parameter: ``sim.world.actuation_delay_s``, or
``sim.actuation_delay_s`` when the leaf name is unique) or ``STRATEGY.KEY`` (a planner
parameter of that strategy: ``tbbes.delay_s``). Every key is checked against the node's
``--print-defaults`` before any process starts, and every value against the node's own
ranges (``--print-defaults`` applies ``--set``, in the simulator and in the planner).

A strategy runs once per setting of the parameters that reach it: sweeping
``tbbes.delay_s`` runs VG and TBB once (their variant is the defaults) and TBBES once per
value. Runs live in RUNS/SCENARIO/STRATEGY@VARIANT/seedN, so two sweeps that share
--runs share the runs they have in common (finished runs are skipped).
"""

from __future__ import annotations

import itertools
import json
import subprocess
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

from navbench import paths
from navbench.experiments import manifest, matrix
from navbench.experiments.spec import RunSpec, SpecError

SIM = "sim"


@dataclass(frozen=True)
class Axis:
    key: str  # as written on the command line: sim.actuation_delay_s, tbbes.delay_s
    target: str  # "sim" or the strategy whose planner takes it
    node_key: str  # the node's own --set key: world.actuation_delay_s, delay_s
    values: Tuple[str, ...]


@dataclass
class Sweep:
    """The swept axes (a grid over them) and the tied ones (moving with the first)."""

    axes: List[Axis]
    tied: List[Axis] = field(default_factory=list)

    @property
    def keys(self) -> List[str]:
        return [a.key for a in (*self.axes, *self.tied)]

    def points(self) -> List[Dict[str, str]]:
        """Every setting of the sweep, key -> value, in grid order."""
        out = []
        first = self.axes[0]
        for combo in itertools.product(*(a.values for a in self.axes)):
            point = {a.key: v for a, v in zip(self.axes, combo)}
            index = first.values.index(combo[0])
            point.update({t.key: t.values[index] for t in self.tied})
            out.append(point)
        return out

    def reaches(self, strategy: str) -> List[Axis]:
        return [a for a in (*self.axes, *self.tied) if a.target in (SIM, strategy)]


def _flatten(tree, prefix: str = "") -> Dict[str, object]:
    out: Dict[str, object] = {}
    for name, value in (tree or {}).items():
        dotted = f"{prefix}{name}"
        if isinstance(value, dict):
            out.update(_flatten(value, dotted + "."))
        else:
            out[dotted] = value
    return out


def node_defaults(target: str) -> Dict[str, object]:
    """The dotted parameter keys of the simulator or of one strategy, with defaults."""
    import yaml

    if target == SIM:
        argv = [str(paths.binary("navbench-sim")), "--print-defaults"]
    else:
        argv = [str(paths.binary("navbench-planner")), "--strategy", target, "--print-defaults"]
    done = subprocess.run(argv, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise SpecError(f"{' '.join(argv[-3:])} failed: {done.stderr.strip()}")
    return _flatten(yaml.safe_load(done.stdout))


def _node_key(key: str, rest: str, known: Dict[str, object]) -> str:
    if rest in known:
        return rest
    matches = [k for k in known if k.endswith("." + rest)]
    if len(matches) == 1:
        return matches[0]
    if matches:
        raise SpecError(f"--set {key}: ambiguous, say which: {', '.join(matches)}")
    raise SpecError(f"--set {key}: no such parameter (known: {', '.join(sorted(known))})")


def _check_value(axis: Axis, default: object) -> None:
    """A value of the default's type: a number for a number, true/false for a flag."""
    for value in axis.values:
        if isinstance(default, bool):
            if value not in ("true", "false"):
                raise SpecError(f"--set {axis.key}: '{value}' is not true or false")
        elif isinstance(default, (int, float)):
            try:
                float(value)
            except ValueError:
                raise SpecError(f"--set {axis.key}: '{value}' is not a number") from None


def _check_values(axes: Sequence[Axis]) -> None:
    """Each node checks each value against its ranges (its --print-defaults applies --set),
    so a negative delay fails here and not in every run."""
    for axis in axes:
        if axis.target == SIM:
            node = [str(paths.binary("navbench-sim"))]
        else:
            node = [str(paths.binary("navbench-planner")), "--strategy", axis.target]
        for value in axis.values:
            item = f"{axis.node_key}={value}"
            done = subprocess.run(
                [*node, "--set", item, "--print-defaults"],
                capture_output=True,
                text=True,
                check=False,
            )
            if done.returncode != 0:
                reason = done.stderr.strip().splitlines()[-1:] or ["invalid"]
                raise SpecError(f"--set {axis.key}={value}: {reason[0]}")


def parse_items(items: Sequence[str]) -> List[Tuple[str, Tuple[str, ...]]]:
    out = []
    for item in items:
        key, sep, values = item.partition("=")
        parts = tuple(v.strip() for v in values.split(","))
        if not sep or not key.strip() or not all(parts):
            raise SpecError(f"--set '{item}': not KEY=V1,V2,... with no empty value")
        if len(set(parts)) != len(parts):
            raise SpecError(f"--set '{item}': a value is given twice")
        out.append((key.strip(), parts))
    return out


def resolve(
    sets: Sequence[str], ties: Sequence[str], strategies: Sequence[str], known_strategies
) -> Sweep:
    """The sweep of --set and --tie items, every key and value checked; raises SpecError."""
    axes_items, tied_items = parse_items(sets), parse_items(ties)
    if not 1 <= len(axes_items) <= 2:
        raise SpecError("a sweep takes one or two --set KEY=V1,V2,... axes")
    defaults: Dict[str, Dict[str, object]] = {}
    resolved: List[List[Axis]] = [[], []]
    seen = set()
    for group, items in enumerate((axes_items, tied_items)):
        for key, values in items:
            target, dot, rest = key.partition(".")
            if not dot or not rest:
                raise SpecError(f"--set {key}: the key is sim.KEY or STRATEGY.KEY")
            if target != SIM and target not in strategies:
                where = "not in --strategies" if target in known_strategies else "unknown"
                raise SpecError(
                    f"--set {key}: '{target}' is {where} (sim, or one of "
                    f"{', '.join(strategies)})"
                )
            if target not in defaults:
                defaults[target] = node_defaults(target)
            node_key = _node_key(key, rest, defaults[target])
            if (target, node_key) in seen:
                raise SpecError(f"--set {key}: that parameter is given twice")
            seen.add((target, node_key))
            axis = Axis(key, target, node_key, values)
            _check_value(axis, defaults[target][node_key])
            resolved[group].append(axis)
    first = resolved[0][0]
    for tied in resolved[1]:
        if len(tied.values) != len(first.values):
            raise SpecError(
                f"--tie {tied.key}: {len(tied.values)} values, but {first.key} has "
                f"{len(first.values)}; a tied parameter takes one value per value of the first"
            )
    _check_values([*resolved[0], *resolved[1]])
    return Sweep(resolved[0], resolved[1])


def variant(sweep: Sweep, strategy: str, point: Dict[str, str]) -> str:
    """The run's name for the parameters of `point` that reach `strategy` ("" if none)."""
    return ",".join(f"{a.key}={point[a.key]}" for a in sweep.reaches(strategy))


def cut_scenarios(files: Sequence[Path], tasks: Optional[int], out: Path) -> List[Path]:
    """With `tasks`, a copy of each scenario with only its first N tasks per measured robot
    (or its first N marking waves), under OUT/scenarios; the files as they are without."""
    if tasks is None:
        return list(files)
    import yaml

    if tasks < 1:
        raise SpecError(f"--tasks must be at least 1, got {tasks}")
    folder = Path(out) / "scenarios"
    folder.mkdir(parents=True, exist_ok=True)
    cut = []
    for file in files:
        if not Path(file).is_file():
            raise SpecError(f"scenario file {file} does not exist")
        data = yaml.safe_load(Path(file).read_text())
        for robot in data.get("measured") or []:
            robot["tasks"] = robot.get("tasks", [])[:tasks]
        if isinstance(data.get("marking"), dict) and "waves" in data["marking"]:
            data["marking"]["waves"] = data["marking"]["waves"][:tasks]
        text = (
            f"# {file}, cut to its first {tasks} tasks per robot by navbench sweep --tasks\n"
            + yaml.safe_dump(data, sort_keys=False, default_flow_style=None)
        )
        target = folder / Path(file).name
        if not target.exists() or target.read_text() != text:
            target.write_text(text)
        cut.append(target)
    return cut


@dataclass
class Planned:
    """The runs of a sweep, and which runs each (point, strategy) reads."""

    sweep: Sweep
    specs: List[RunSpec]
    # (point index, strategy, scenario stem, seed) -> run key
    runs: Dict[Tuple[int, str, str, int], str]


def plan(
    sweep: Sweep,
    scenarios: Sequence[Path],
    strategies: Sequence[str],
    seeds: Sequence[int],
    runs_root: Path,
    deadline_ms: int = 5000,
) -> Planned:
    by_key: Dict[str, RunSpec] = {}
    runs: Dict[Tuple[int, str, str, int], str] = {}
    for index, point in enumerate(sweep.points()):
        for scenario, strategy, seed in itertools.product(scenarios, strategies, seeds):
            name = variant(sweep, strategy, point)
            reach = sweep.reaches(strategy)
            folder = f"{strategy}@{name}" if name else strategy
            spec = RunSpec(
                scenario=Path(scenario),
                strategy=strategy,
                seed=seed,
                out_dir=Path(runs_root) / Path(scenario).stem / folder / f"seed{seed}",
                deadline_ms=deadline_ms,
                sim_set=tuple(f"{a.node_key}={point[a.key]}" for a in reach if a.target == SIM),
                planner_set=tuple(f"{a.node_key}={point[a.key]}" for a in reach if a.target != SIM),
                variant=name,
            )
            by_key.setdefault(spec.key(), spec)
            runs[(index, strategy, Path(scenario).stem, seed)] = spec.key()
    return Planned(sweep, list(by_key.values()), runs)


def check_reuse(specs: Sequence[RunSpec]) -> None:
    """A finished run is reused only if it played the same scenario file (a --tasks cut
    changes it): otherwise the sweep would mix two scenarios under one name."""
    for spec in specs:
        if not manifest.finished(spec.out_dir):
            continue
        record = json.loads((Path(spec.out_dir) / manifest.MANIFEST).read_text())
        if record.get("scenario_sha256") != manifest.sha256(Path(spec.scenario)):
            raise SpecError(
                f"{spec.out_dir} holds a finished run of another version of "
                f"{Path(spec.scenario).name} (another --tasks?); use --force or other --runs"
            )


def run(planned: Planned, jobs: int, scheduler: Optional[str], force: bool, quiet: bool):
    if not force:
        check_reuse(planned.specs)
    return matrix.run_matrix(
        planned.specs, jobs=jobs, scheduler=scheduler, force=force, quiet=quiet
    )

"""Before a run: every check that can fail before a process starts (``preflight``), and
the command line of every process of the run (``prepare``)."""

from __future__ import annotations

import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, List, Optional

from navbench import paths
from navbench.experiments import session, ssl_run
from navbench.experiments.faults import FAULT_PARTICIPANT, Fault, parse_fault
from navbench.experiments.spec import (
    MANIFEST,
    PARTICIPANTS,
    PROCESSES,
    RunSpec,
    SpecError,
    finished,
)

# Free disk below this makes a run fail before it starts: a full disk mid-run would cut
# the log (about 1 MB per 10 s of sim time with telemetry).
MIN_FREE_BYTES = 200 * 1024 * 1024
SIM_SUMMARY_NAME = "sim_summary.json"


def known_strategies() -> List[str]:
    done = subprocess.run(
        [str(paths.binary("navbench-planner")), "--list-strategies"],
        capture_output=True,
        text=True,
        check=False,
    )
    if done.returncode != 0:
        raise SpecError(f"navbench-planner --list-strategies failed: {done.stderr.strip()}")
    return done.stdout.split()


def load_scenario_header(path: Path) -> Dict:
    """The few scenario keys the runner needs; the coach validates the whole file."""
    import yaml

    try:
        data = yaml.safe_load(Path(path).read_text())
    except yaml.YAMLError as error:
        raise SpecError(f"{path}: not valid YAML: {error}") from None
    if not isinstance(data, dict):
        raise SpecError(f"{path}: a scenario is a YAML mapping")
    return data


# the planner and the simulator read a seed as a signed 64-bit integer >= 0
MAX_SEED = 2**63 - 1


def check_seed(seed) -> None:
    """Raises SpecError unless `seed` is a whole number in [0, 2^63 - 1]."""
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed <= MAX_SEED:
        raise SpecError(f"seed {seed!r}: must be a whole number in [0, {MAX_SEED}]")


def preflight(spec: RunSpec, force: bool, strategies: Optional[List[str]] = None) -> None:
    """Every check that can fail before a process starts; raises SpecError."""
    scenario = Path(spec.scenario)
    if not scenario.is_file():
        raise SpecError(f"scenario file {scenario} does not exist")
    names = strategies if strategies is not None else known_strategies()
    if spec.strategy not in names:
        raise SpecError(f"unknown strategy '{spec.strategy}' (known: {', '.join(names)})")
    check_seed(spec.seed)
    if spec.params is not None and not Path(spec.params).is_file():
        raise SpecError(f"parameter file {spec.params} does not exist")
    if not spec.deadline_ms > 0 or not spec.timeout_s > 0:
        raise SpecError(
            f"the lockstep deadline ({spec.deadline_ms} ms) and the run timeout "
            f"({spec.timeout_s} s) must be positive"
        )
    parse_fault(spec.fault)
    ssl_run.check(spec)
    coach = subprocess.run(
        [str(paths.binary("navbench-coach")), "--check", str(scenario)],
        capture_output=True,
        text=True,
        check=False,
    )
    if coach.returncode != 0:
        raise SpecError((coach.stderr or coach.stdout).strip() or f"{scenario}: invalid scenario")
    out = Path(spec.out_dir)
    if finished(out) and not force:
        raise SpecError(f"{out} holds a finished run; pass --force to run it again")
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / ".write-probe"
        probe.write_bytes(b"x")
        probe.unlink()
    except OSError as error:
        raise SpecError(f"output directory {out} cannot be written: {error.strerror}") from None
    free = shutil.disk_usage(out).free
    if free < MIN_FREE_BYTES:
        raise SpecError(
            f"only {free // (1024 * 1024)} MB free under {out}; a run needs "
            f"{MIN_FREE_BYTES // (1024 * 1024)} MB"
        )


def scenario_sim_options(scenario: Path) -> Dict[str, str]:
    """The simulator options matching the scenario (navbench-coach --print-sim-args)."""
    done = subprocess.run(
        [str(paths.binary("navbench-coach")), "--scenario", str(scenario), "--print-sim-args"],
        capture_output=True,
        text=True,
        check=False,
    )
    if done.returncode != 0:
        raise SpecError((done.stderr or done.stdout).strip() or f"{scenario}: invalid scenario")
    words = done.stdout.split()
    return {words[i].lstrip("-"): words[i + 1] for i in range(0, len(words) - 1, 2)}


def participant_argv(spec: RunSpec, sim_options: Dict[str, str]) -> Dict[str, List[str]]:
    division = ["--division", sim_options.get("division", "B")]
    limit_args: List[str] = []
    for key in ("vmax", "accel", "brake"):
        if key in sim_options:
            limit_args += [f"--{key}", sim_options[key]]
    planner_extra = ["--strategy", spec.strategy, "--seed", str(spec.seed), *division, *limit_args]
    if spec.params is not None:
        planner_extra += ["--params", str(spec.params)]
    for item in spec.planner_set:
        planner_extra += ["--set", item]
    coach = [
        str(paths.binary("navbench-coach")),
        "--scenario",
        str(spec.scenario),
        "--seed",
        str(spec.seed),
        "--quiet",
    ]
    if spec.realism:
        coach += ["--realism", spec.realism]
    return {
        "planner-blue": [
            str(paths.binary("navbench-planner")),
            "--team",
            "blue",
            "--name",
            "planner-blue",
            *planner_extra,
        ],
        "planner-yellow": [
            str(paths.binary("navbench-planner")),
            "--team",
            "yellow",
            "--name",
            "planner-yellow",
            *planner_extra,
        ],
        "referee": [
            str(paths.binary("navbench-referee")),
            "--participant-name",
            "referee",
            *division,
        ],
        "coach": coach,
    }


def sim_args(spec: RunSpec, sim_options: Dict[str, str]) -> List[str]:
    options = dict(sim_options)
    # The run's seed drives the vision noise; the scenario's seed made the scenario.
    options["seed"] = str(spec.seed)
    if spec.realism:
        options["realism"] = spec.realism
    args: List[str] = []
    for key, value in options.items():
        args += [f"--{key}", value]
    for item in spec.sim_set:  # after the shorthands, so that they win
        args += ["--set", item]
    # The coach stops the simulator when the scenario is done; this is only a guard.
    return args + ["--duration-s", "100000", "--deadline-ms", str(spec.deadline_ms)]


@dataclass
class Prepared:
    """A checked run, ready to start: its files and every process's command line."""

    spec: RunSpec
    fault: Optional[Fault]
    out: Path
    header: Dict  # the scenario file's top-level keys
    sim_options: Dict[str, str]
    # process name -> argv, in start order: recorder, participants, sim
    argv: Dict[str, List[str]]
    # the bus of the run's processes (ProcessGroup's default: the private namespace's)
    lcm_url: Optional[str] = None

    @property
    def log_path(self) -> Path:
        return self.out / session.LOG_NAME

    @property
    def summary_path(self) -> Path:
        return self.out / SIM_SUMMARY_NAME

    @property
    def recording_path(self) -> Path:
        return self.out / session.RECORDING_NAME


def prepare(spec: RunSpec, force: bool) -> Prepared:
    """Preflight, then the run's command lines; the files of an earlier attempt in the
    run directory are removed (a finished run only with `force`)."""
    preflight(spec, force)
    fault = parse_fault(spec.fault)
    out = Path(spec.out_dir)
    header = load_scenario_header(Path(spec.scenario))
    for stale in (
        out / session.LOG_NAME,
        out / SIM_SUMMARY_NAME,
        out / session.RECORDING_NAME,
        out / MANIFEST,
        *(out / f"{name}.stderr" for name in PROCESSES),
    ):
        stale.unlink(missing_ok=True)
    sim_options = scenario_sim_options(Path(spec.scenario))
    if spec.simulator == "ssl":
        # An external simulator in real time: the gateway is the run's "sim" (ssl_run.py).
        argv = {
            session.RECORDER: session.recorder_argv(
                out / session.LOG_NAME, out / session.RECORDING_NAME, lockstep=False
            ),
            **ssl_run.participants_argv(participant_argv(spec, sim_options)),
            "sim": ssl_run.gateway_argv(
                spec, sim_options.get("division", "B"), out / SIM_SUMMARY_NAME
            ),
        }
        return Prepared(spec, fault, out, header, sim_options, argv)
    sim_argv = [
        str(paths.binary("navbench-sim")),
        "--participants",
        ",".join(
            [
                *PARTICIPANTS,
                session.RECORDER,
                *spec.extra_participants,
                *([FAULT_PARTICIPANT] if fault is not None else []),
            ]
        ),
        "--summary-json",
        str(out / SIM_SUMMARY_NAME),
        *sim_args(spec, sim_options),
    ]
    argv = {
        session.RECORDER: session.recorder_argv(
            out / session.LOG_NAME, out / session.RECORDING_NAME
        ),
        **participant_argv(spec, sim_options),
        "sim": sim_argv,
    }
    return Prepared(spec, fault, out, header, sim_options, argv)

"""What a run is (RunSpec), what came of it (RunResult), and the names of its processes.

A run is one scenario played by one strategy with one seed: the simulator, both planners,
the referee, the coach and navbench-record on one private bus (runner.py).
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Dict, Optional, Tuple

from navbench.experiments import session

# The run's record in its directory: written "running" before any process starts and
# "ok" or "failed" at the end (manifest.py).
MANIFEST = "manifest.json"

# Planner names on the bus; the coach, referee and simulator use their own.
PARTICIPANTS = ("planner-blue", "planner-yellow", "referee", "coach")
# Every process a run starts, by the name used for its stderr log and in the manifest.
PROCESSES = (session.RECORDER, *PARTICIPANTS, "sim")


def finished(out_dir: Path) -> bool:
    """True when `out_dir` holds a finished run (its manifest says ok)."""
    manifest = Path(out_dir) / MANIFEST
    if not manifest.exists():
        return False
    try:
        return json.loads(manifest.read_text()).get("status") == "ok"
    except (OSError, json.JSONDecodeError):
        return False


class SpecError(RuntimeError):
    """A run that cannot start: bad input (a missing scenario, an unknown strategy, an
    unwritable directory, a malformed fault...); the message says what."""


@dataclass
class RunSpec:
    scenario: Path
    strategy: str
    seed: int
    out_dir: Path
    params: Optional[Path] = None  # strategy parameter YAML
    realism: Optional[str] = None  # overrides the scenario's preset
    deadline_ms: int = 5000  # lockstep deadline per frame, wall clock
    timeout_s: float = 3600.0  # wall clock for the whole run
    # Test hook for the failure handling: "kill:PROCESS@FRAME" SIGKILLs PROCESS's process
    # group, "stop:PROCESS@FRAME" SIGSTOPs it (so it misses its lockstep deadline), once the
    # runner has seen SIM_TRUTH frame FRAME on the bus (faults.py). None in every real
    # experiment.
    fault: Optional[str] = None
    # Test hook: more lockstep participants the simulator waits for, started by the caller
    # (the fuzz test's pacer, navbench fuzz --lockstep NAME). Empty in every real experiment.
    extra_participants: Tuple[str, ...] = ()
    # Parameter overrides (navbench sweep): KEY=VALUE items passed as --set to the simulator
    # and to both planners, and the name of that setting ("" for the defaults), which joins
    # the strategy in the run's key and directory so that each setting is its own run.
    sim_set: Tuple[str, ...] = ()
    planner_set: Tuple[str, ...] = ()
    variant: str = ""
    # "navbench" (navbench-sim, lockstep) or "ssl": an external SSL simulator in real time
    # through navbench-ssl-gateway --client, at the endpoints in `ssl`
    # (ssl_run.SslEndpoints fields; docs/ssl_protocols.md)
    simulator: str = "navbench"
    ssl: Optional[Dict] = None

    def key(self) -> str:
        strategy = f"{self.strategy}@{self.variant}" if self.variant else self.strategy
        return f"{Path(self.scenario).stem}/{strategy}/seed{self.seed}"

    def to_json(self) -> Dict:
        """Plain JSON values (how run_isolated hands the spec to its child)."""
        return {k: (str(v) if isinstance(v, Path) else v) for k, v in asdict(self).items()}

    @staticmethod
    def from_json(data: Dict) -> "RunSpec":
        spec = RunSpec(**data)
        spec.scenario = Path(spec.scenario)
        spec.out_dir = Path(spec.out_dir)
        spec.params = Path(spec.params) if spec.params else None
        spec.extra_participants = tuple(spec.extra_participants)
        spec.sim_set = tuple(spec.sim_set)
        spec.planner_set = tuple(spec.planner_set)
        return spec


@dataclass
class RunResult:
    spec: RunSpec
    ok: bool
    reason: str = ""
    manifest: Dict = field(default_factory=dict)
    skipped: bool = False

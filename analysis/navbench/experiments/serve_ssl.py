"""`navbench serve-ssl`: navbench-sim as an SSL simulator for a team AI, measured by
navbench (docs/ssl_protocols.md, "navbench serve-ssl").

The processes, all in real time (a team AI cannot take part in the lockstep):

- ``navbench-record`` (not a lockstep participant) writes ``OUT/run.lcmlog``;
- ``navbench-ssl-gateway --serve``: SSL vision out, RobotControl and SimulatorCommand in,
  and with a scenario the coach's running tasks out (``NavbenchTaskList``, 10050);
- ``navbench-referee`` judges the sim's SIM_TRUTH as in any run;
- with ``--scenario``: ``navbench-coach --finish-on-arrival``: it places the robots and
  issues the tasks; a task ends with Finish when its robot stands at the target, since a
  team AI sends no NAV_TELEMETRY;
- ``navbench-sim --realtime``, last.

The run ends when the sim does: the coach stops it when the scenario is done, else
``--duration-s`` or Ctrl-C. ``OUT/manifest.json`` says what ran, so ``navbench tables OUT``
measures the team AI's tasks (the columns that need NAV_TELEMETRY stay empty).
"""

from __future__ import annotations

import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, List, Optional

from navbench import paths
from navbench.experiments import prepare, processes, session
from navbench.experiments.spec import MANIFEST

GATEWAY = "ssl-gateway"
SIM_SUMMARY = "sim_summary.json"
GATEWAY_SUMMARY = "gateway_summary.json"
COACH_SUMMARY = "coach_summary.json"
# the strategy column of the tables for tasks a team AI drove
TEAM_AI = "team-ai"


@dataclass(frozen=True)
class ServeOptions:
    out: Path
    scenario: Optional[Path] = None
    duration_s: float = 0.0  # 0: until the coach stops the sim, or Ctrl-C
    seed: int = 1
    # --set KEY=VALUE for the gateway (e.g. serve.vision_port=10006)
    gateway_sets: tuple = ()
    lcm_url: Optional[str] = None  # None: the private namespace's bus


def _sim_options(options: ServeOptions) -> Dict[str, str]:
    if options.scenario is None:
        return {"division": "B"}
    return prepare.scenario_sim_options(options.scenario)


def argv(options: ServeOptions) -> Dict[str, List[str]]:
    """Every process's command line, in start order."""
    out = options.out
    sim_options = _sim_options(options)
    division = sim_options.get("division", "B")
    gateway = [
        str(paths.binary("navbench-ssl-gateway")),
        "--serve",
        "--name",
        GATEWAY,
        "--summary-json",
        str(out / GATEWAY_SUMMARY),
        "--set",
        f"division={division}",
    ]
    for item in options.gateway_sets:
        gateway += ["--set", item]
    commands = {
        session.RECORDER: session.recorder_argv(
            out / session.LOG_NAME, out / session.RECORDING_NAME, lockstep=False
        ),
        GATEWAY: gateway,
        "referee": [
            str(paths.binary("navbench-referee")),
            "--participant-name",
            "referee",
            "--division",
            division,
        ],
    }
    if options.scenario is not None:
        commands["coach"] = [
            str(paths.binary("navbench-coach")),
            "--scenario",
            str(options.scenario),
            "--seed",
            str(options.seed),
            "--quiet",
            "--finish-on-arrival",
            "--summary-json",
            str(out / COACH_SUMMARY),
        ]
    sim = [
        str(paths.binary("navbench-sim")),
        "--realtime",
        "--summary-json",
        str(out / SIM_SUMMARY),
    ]
    for key, value in {**sim_options, "seed": str(options.seed)}.items():
        sim += [f"--{key}", value]
    commands["sim"] = sim + ["--duration-s", str(options.duration_s)]
    return commands


def _manifest(options: ServeOptions, status: str, reason: str, started: float) -> Dict:
    sim_summary = _read_json(options.out / SIM_SUMMARY)
    name = "serve-ssl"
    if options.scenario is not None:
        header = prepare.load_scenario_header(options.scenario)
        name = str(header.get("name", options.scenario.stem))
    return {
        "status": status,
        "reason": reason,
        "command": "serve-ssl",
        "simulator": "navbench-sim (real time, served over the SSL protocols)",
        "scenario": name,
        "scenario_file": str(options.scenario) if options.scenario else None,
        "strategy": TEAM_AI,
        "seed": options.seed,
        "division": _sim_options(options).get("division", "B"),
        "wall_time_s": round(time.monotonic() - started, 3),
        "sim_time_s": sim_summary.get("sim_time_s"),
        "gateway": _read_json(options.out / GATEWAY_SUMMARY),
        "coach": _read_json(options.out / COACH_SUMMARY) if options.scenario else None,
    }


def _read_json(path: Path) -> Dict:
    try:
        return json.loads(Path(path).read_text())
    except (OSError, json.JSONDecodeError):
        return {}


def serve(options: ServeOptions, announce=print) -> int:
    """Runs until the sim ends; writes the manifest whatever happened. Returns 0 when the
    sim ended by itself (the coach's stop, --duration-s) or on Ctrl-C, 3 when a process
    failed."""
    options.out.mkdir(parents=True, exist_ok=True)
    commands = argv(options)
    started = time.monotonic()
    (options.out / MANIFEST).write_text(json.dumps(_manifest(options, "running", "", started)))
    status, reason, code = "ok", "", 0
    group_args = {"lcm_url": options.lcm_url} if options.lcm_url else {}
    with processes.ProcessGroup(options.out, **group_args) as group:
        try:
            recorder = group.start(session.RECORDER, commands[session.RECORDER])
            session.wait_for_recorder(options.out / session.LOG_NAME, recorder)
            for name, command in commands.items():
                if name != session.RECORDER:
                    group.start(name, command)
            announce(_ready_text(options))
            watch = [name for name in commands if name != "sim"]
            sim_code = group.wait("sim", 10.0**9, watch=watch)
            if sim_code != 0:
                raise processes.ProcessFailure(group.describe_failure(group.procs["sim"], sim_code))
            if "coach" in group.procs:
                group.wait("coach", 20.0)
        except KeyboardInterrupt:
            reason = "stopped by Ctrl-C"
        except processes.ProcessFailure as failure:
            status, reason, code = "failed", str(failure), 3
        finally:
            session.stop_recorder_last(group)
    (options.out / MANIFEST).write_text(
        json.dumps(_manifest(options, status, reason, started), indent=2) + "\n"
    )
    return code


def _ready_text(options: ServeOptions) -> str:
    tasks = (
        "; the coach's tasks go to 224.5.23.2:10050 (NavbenchTaskList)" if options.scenario else ""
    )
    return (
        "navbench serve-ssl: vision on 224.5.23.2:10020, RobotControl to UDP 10301 (blue) / "
        f"10302 (yellow), SimulatorCommand to 10300{tasks}; recording to "
        f"{options.out / session.LOG_NAME}; Ctrl-C ends"
    )


def stderr_announce(text: str) -> None:
    print(text, file=sys.stderr, flush=True)

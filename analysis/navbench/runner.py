"""Experiments: one run = the simulator, both planners, the referee, the coach and the real
lcm-logger on one private bus, until the coach ends the scenario. A run leaves
``run.lcmlog``, ``manifest.json`` and one stderr log per process in its directory.

``run_one`` must be called inside a private network namespace (it is what the CLI's
``navbench run`` does after re-executing itself into one). ``run_isolated`` starts a fresh
namespace for the run, which is what parallel runs use so that they never hear each other.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import os
import platform
import shutil
import subprocess
import sys
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Dict, List, Optional

from navbench import bus, paths, session

MANIFEST = "manifest.json"
LOG_NAME = session.LOG_NAME
# Planner names on the bus; the coach, referee and simulator use their own.
PARTICIPANTS = ("planner-blue", "planner-yellow", "referee", "coach")
# Free disk below this makes a run fail before it starts: a full disk mid-run would cut
# the log (about 1 MB per 10 s of sim time with telemetry).
MIN_FREE_BYTES = 200 * 1024 * 1024


class RunError(RuntimeError):
    """A run that cannot start (bad input) or that failed; the message says why."""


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

    def key(self) -> str:
        return f"{Path(self.scenario).stem}/{self.strategy}/seed{self.seed}"


@dataclass
class RunResult:
    spec: RunSpec
    ok: bool
    reason: str = ""
    manifest: Dict = field(default_factory=dict)
    skipped: bool = False


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 16), b""):
            digest.update(block)
    return digest.hexdigest()


def known_strategies() -> List[str]:
    done = subprocess.run([str(paths.binary("navbench-planner")), "--list-strategies"],
                          capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise RunError(f"navbench-planner --list-strategies failed: {done.stderr.strip()}")
    return done.stdout.split()


def load_scenario_header(path: Path) -> Dict:
    """The few scenario keys the runner needs; the coach validates the whole file."""
    import yaml

    try:
        data = yaml.safe_load(Path(path).read_text())
    except yaml.YAMLError as error:
        raise RunError(f"{path}: not valid YAML: {error}") from None
    if not isinstance(data, dict):
        raise RunError(f"{path}: a scenario is a YAML mapping")
    return data


def finished(out_dir: Path) -> bool:
    manifest = Path(out_dir) / MANIFEST
    if not manifest.exists():
        return False
    try:
        return json.loads(manifest.read_text()).get("status") == "ok"
    except (OSError, json.JSONDecodeError):
        return False


def preflight(spec: RunSpec, force: bool, strategies: Optional[List[str]] = None) -> None:
    """Every check that can fail before a process starts; raises RunError."""
    scenario = Path(spec.scenario)
    if not scenario.is_file():
        raise RunError(f"scenario file {scenario} does not exist")
    names = strategies if strategies is not None else known_strategies()
    if spec.strategy not in names:
        raise RunError(f"unknown strategy '{spec.strategy}' (known: {', '.join(names)})")
    if spec.params is not None and not Path(spec.params).is_file():
        raise RunError(f"parameter file {spec.params} does not exist")
    coach = subprocess.run([str(paths.binary("navbench-coach")), "--check", str(scenario)],
                           capture_output=True, text=True, check=False)
    if coach.returncode != 0:
        raise RunError((coach.stderr or coach.stdout).strip() or f"{scenario}: invalid scenario")
    out = Path(spec.out_dir)
    if finished(out) and not force:
        raise RunError(f"{out} holds a finished run; pass --force to run it again")
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / ".write-probe"
        probe.write_bytes(b"x")
        probe.unlink()
    except OSError as error:
        raise RunError(f"output directory {out} cannot be written: {error.strerror}") from None
    free = shutil.disk_usage(out).free
    if free < MIN_FREE_BYTES:
        raise RunError(f"only {free // (1024 * 1024)} MB free under {out}; a run needs "
                       f"{MIN_FREE_BYTES // (1024 * 1024)} MB")


def _git_revision() -> str:
    try:
        rev = subprocess.run(["git", "-C", str(paths.repo_root()), "rev-parse", "HEAD"],
                             capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(paths.repo_root()), "status", "--porcelain",
                                "--untracked-files=no"], capture_output=True, text=True,
                               check=True).stdout.strip()
        return rev + ("-dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def _tool_versions() -> Dict[str, str]:
    import lcm

    versions = {"python": platform.python_version(), "lcm": getattr(lcm, "__version__", "1.5.3")}
    try:
        import pandas

        versions["pandas"] = pandas.__version__
    except ImportError:
        pass
    return versions


def _now() -> str:
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


def scenario_sim_options(scenario: Path) -> Dict[str, str]:
    """The simulator options matching the scenario (navbench-coach --print-sim-args)."""
    done = subprocess.run([str(paths.binary("navbench-coach")), "--scenario", str(scenario),
                           "--print-sim-args"], capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise RunError((done.stderr or done.stdout).strip() or f"{scenario}: invalid scenario")
    words = done.stdout.split()
    return {words[i].lstrip("-"): words[i + 1] for i in range(0, len(words) - 1, 2)}


def _argv(spec: RunSpec, sim_options: Dict[str, str]) -> Dict[str, List[str]]:
    division = ["--division", sim_options.get("division", "B")]
    limit_args: List[str] = []
    for key in ("vmax", "accel", "brake"):
        if key in sim_options:
            limit_args += [f"--{key}", sim_options[key]]
    planner_extra = ["--strategy", spec.strategy, "--seed", str(spec.seed), *division,
                     *limit_args]
    if spec.params is not None:
        planner_extra += ["--params", str(spec.params)]
    coach = [str(paths.binary("navbench-coach")), "--scenario", str(spec.scenario),
             "--seed", str(spec.seed), "--quiet"]
    if spec.realism:
        coach += ["--realism", spec.realism]
    return {
        "planner-blue": [str(paths.binary("navbench-planner")), "--team", "blue",
                         "--name", "planner-blue", *planner_extra],
        "planner-yellow": [str(paths.binary("navbench-planner")), "--team", "yellow",
                           "--name", "planner-yellow", *planner_extra],
        "referee": [str(paths.binary("navbench-referee")), "--participant-name", "referee",
                    *division],
        "coach": coach,
    }


def _sim_args(spec: RunSpec, sim_options: Dict[str, str]) -> List[str]:
    options = dict(sim_options)
    # The run's seed drives the vision noise; the scenario's seed made the scenario.
    options["seed"] = str(spec.seed)
    if spec.realism:
        options["realism"] = spec.realism
    args: List[str] = []
    for key, value in options.items():
        args += [f"--{key}", value]
    # The coach stops the simulator when the scenario is done; this is only a guard.
    return args + ["--duration-s", "100000", "--deadline-ms", str(spec.deadline_ms)]


def run_one(spec: RunSpec, force: bool = False, quiet: bool = False) -> RunResult:
    """Runs one experiment on the current (private) bus; never raises for a failed run."""
    if not bus.in_private_namespace():
        raise bus.IsolationError("navbench run must run in a private network namespace")
    preflight(spec, force)
    out = Path(spec.out_dir)
    header = load_scenario_header(Path(spec.scenario))
    log_path = out / LOG_NAME
    summary_path = out / "sim_summary.json"
    for stale in (log_path, summary_path, out / MANIFEST):
        stale.unlink(missing_ok=True)
    sim_options = scenario_sim_options(Path(spec.scenario))
    argv = _argv(spec, sim_options)
    manifest: Dict = {
        "status": "running",
        "scenario": str(header.get("name", Path(spec.scenario).stem)),
        "scenario_file": str(spec.scenario),
        "scenario_sha256": _sha256(Path(spec.scenario)),
        "strategy": spec.strategy,
        "strategy_params": Path(spec.params).read_text() if spec.params else None,
        "seed": spec.seed,
        "scenario_seed": header.get("seed"),
        "realism": spec.realism or header.get("realism"),
        "git_revision": _git_revision(),
        "tools": _tool_versions(),
        "started": _now(),
        "argv": argv,
    }
    sim_args = _sim_args(spec, sim_options)
    started = time.monotonic()
    reason = ""
    codes: Dict[str, Optional[int]] = {}
    leftovers: List[int] = []
    group = bus.ProcessGroup(out)
    try:
        group.start("logger", [str(bus.lcm_bin_dir() / "lcm-logger"), "--quiet", "--force",
                               "--lcm-url", session.LOGGER_URL, "--flush-interval=1",
                               str(log_path)])
        session.wait_for_logger(log_path)
        for name in PARTICIPANTS:
            group.start(name, argv[name])
        group.start("sim", [str(paths.binary("navbench-sim")),
                            "--participants", ",".join(PARTICIPANTS),
                            "--summary-json", str(summary_path),
                            "--log-witness", str(log_path), *sim_args])
        code = group.wait("sim", spec.timeout_s, watch=list(PARTICIPANTS) + ["logger"])
        if code != 0:
            raise bus.ProcessFailure(group.describe_failure(group.procs["sim"], code))
        for name in PARTICIPANTS:
            group.wait(name, 20.0)
        bad = {n: p.popen.returncode for n, p in group.procs.items()
               if n != "logger" and p.popen.returncode not in (0, None)}
        if bad:
            name = sorted(bad)[0]
            raise bus.ProcessFailure(group.describe_failure(group.procs[name], bad[name]))
    except bus.ProcessFailure as failure:
        reason = str(failure)
    except KeyboardInterrupt:
        reason = "interrupted (Ctrl-C)"
    finally:
        # The logger gets SIGINT with the rest, so it closes the log it has written so far.
        codes = group.stop_all()
        leftovers = group.leftovers()
    summary = json.loads(summary_path.read_text()) if summary_path.exists() else {}
    if leftovers and not reason:
        reason = f"processes left after the run: {leftovers}"
    missing = []
    if log_path.exists() and summary.get("frames"):
        missing = session.missing_truth_frames(log_path, int(summary["frames"]))
    manifest.update({
        "status": "failed" if reason else "ok",
        "reason": reason,
        "ended": _now(),
        "wall_time_s": round(time.monotonic() - started, 3),
        "sim_time_s": summary.get("sim_time_s"),
        "frames": summary.get("frames"),
        "exit_codes": codes,
        "leftover_pids": leftovers,
        "missing_truth_frames": len(missing),
        "rejected_inputs": summary.get("rejected", {}),
    })
    tmp = out / (MANIFEST + ".tmp")
    tmp.write_text(json.dumps(manifest, indent=2, sort_keys=True) + "\n")
    os.replace(tmp, out / MANIFEST)  # a reader never sees half a manifest
    if not quiet:
        status = "ok" if not reason else "FAILED"
        print(f"navbench run {spec.key()}: {status} in {manifest['wall_time_s']:.1f} s wall, "
              f"{(summary.get('sim_time_s') or 0):.1f} s sim -> {out}", file=sys.stderr)
    return RunResult(spec, not reason, reason, manifest)


def run_isolated(spec: RunSpec, force: bool = False) -> RunResult:
    """Runs one experiment in a fresh private namespace (a child process)."""
    if finished(spec.out_dir) and not force:
        manifest = json.loads((Path(spec.out_dir) / MANIFEST).read_text())
        return RunResult(spec, True, "", manifest, skipped=True)
    argv = [sys.executable, "-m", "navbench.runner", json.dumps(_spec_json(spec))]
    if force:
        argv.append("--force")
    done = subprocess.run(bus.isolated_argv(argv), capture_output=True, text=True, check=False)
    manifest_path = Path(spec.out_dir) / MANIFEST
    if manifest_path.exists():
        manifest = json.loads(manifest_path.read_text())
        if manifest.get("status") in ("ok", "failed"):
            return RunResult(spec, manifest["status"] == "ok", manifest.get("reason", ""), manifest)
    message = (done.stderr or done.stdout).strip().splitlines()
    return RunResult(spec, False, message[-1] if message else f"exit status {done.returncode}")


def _spec_json(spec: RunSpec) -> Dict:
    data = asdict(spec)
    return {k: (str(v) if isinstance(v, Path) else v) for k, v in data.items()}


def _spec_from_json(data: Dict) -> RunSpec:
    spec = RunSpec(**data)
    spec.scenario = Path(spec.scenario)
    spec.out_dir = Path(spec.out_dir)
    spec.params = Path(spec.params) if spec.params else None
    return spec


def main(argv: Optional[List[str]] = None) -> int:
    """Child entry of run_isolated: python -m navbench.runner SPEC_JSON [--force]."""
    args = list(sys.argv[1:] if argv is None else argv)
    force = "--force" in args
    args = [a for a in args if a != "--force"]
    spec = _spec_from_json(json.loads(args[0]))
    try:
        result = run_one(spec, force=force, quiet=True)
    except (RunError, bus.IsolationError, FileNotFoundError) as error:
        print(f"navbench run: error: {error}", file=sys.stderr)
        return 1
    return 0 if result.ok else 3


if __name__ == "__main__":
    sys.exit(main())

"""Every navbench command, in one place: its name, its one-line help, who runs it, and
whether it needs the C++ build.

The Python CLI builds its argparse parser from this list (cli/main.py); the ./navbench
script asks it how to dispatch a command and prints its usage text from it; the README's
command table is generated from it (and a test checks that they agree). It imports only
the standard library (and navbench/__init__.py and cli/__init__.py import nothing), so the
script runs ``main`` with any python3, before setup too; by hand:

    ./navbench py commands usage | readme-table | dispatch COMMAND | dispatch-table
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from typing import Dict, List, Optional, Sequence


@dataclass(frozen=True)
class Command:
    name: str
    help: str  # one line: the usage text and argparse
    args: str = ""  # how the arguments look in the usage text, e.g. "RUNS..."
    readme: str = ""  # the README's longer description (default: help)
    module: str = ""  # navbench.cli.<module> configures its parser; "" for the shell's
    needs_build: bool = False  # ./navbench builds first (quietly when up to date)
    hidden: bool = False  # internal: in neither the usage text, the README nor --help

    @property
    def shell(self) -> bool:
        """Run by the ./navbench script itself (what needs the shell)."""
        return not self.module

    def usage_name(self) -> str:
        return f"{self.name} {self.args}".strip()


COMMANDS: List[Command] = [
    Command(
        "setup",
        "install missing Debian packages and create .venv (idempotent)",
        readme="installs missing Debian packages (with `sudo` when not root) and creates "
        "`.venv`; idempotent",
    ),
    Command(
        "build",
        "configure and build the C++ tree into build/ (runs setup first)",
        readme="configures and builds into `build/` (Ninja, 2 jobs); `CI=true` makes "
        "warnings errors",
    ),
    Command(
        "test",
        "setup, build, then run every test: ctest, then pytest",
        readme="setup, build, ctest, then pytest inside a private network namespace",
    ),
    Command(
        "demo",
        "the demo matrix (7 scenarios x VG, TBB, TBBES), tables, figures",
        module="experiments",
        needs_build=True,
        readme="the demo matrix (Quick start); `--strategies`, `--seed`, `--jobs`, `--out`",
    ),
    Command(
        "run",
        "one experiment on an isolated bus: log + manifest in --out",
        args="--scenario F --strategy S [--seed N] [--out DIR] [--view]",
        module="experiments",
        needs_build=True,
        readme="one experiment: `DIR/run.lcmlog`, `manifest.json`, one stderr log per "
        "process (`docs/experiments.md`); `--view` watches it live in the viewer; "
        "`--simulator ssl --ssl-vision ADDR:PORT --ssl-control HOST[:PORTS]`: on an "
        "external SSL simulator in real time",
    ),
    Command(
        "serve-ssl",
        "navbench-sim as an SSL simulator for a team AI, measured by navbench",
        args="[--scenario F] [--realtime]",
        module="league",
        needs_build=True,
        readme="navbench-sim, referee, recorder and `navbench-ssl-gateway --serve` in real "
        "time: a team AI written for grSim plays through the SSL protocols; with "
        "`--scenario` the coach publishes its tasks (`docs/ssl_protocols.md`); then "
        "`navbench tables OUT`",
    ),
    Command(
        "convert",
        "a run log to an SSL log file (--to ssl), or an SSL log to an LCM log (--to lcm)",
        args="IN --to ssl|lcm OUT",
        module="league",
        needs_build=True,
        readme="`RUN/run.lcmlog --to ssl OUT.log.gz` (vision and referee, for the league's "
        "tools); `GAME.log[.gz] --to lcm OUT.lcmlog` (VISION and REFEREE_COMMAND, no "
        "SIM_TRUTH); streaming, a damaged file gives what was read and one warning",
    ),
    Command(
        "matrix",
        "scenarios x strategies x seeds on dask, then the tables",
        args="[--scenarios ...] [--strategies ...] [--seeds ...] [--jobs N]",
        module="experiments",
        needs_build=True,
        readme="the thesis matrix on dask (`--scheduler ADDR` for a cluster), with a "
        "progress bar; finished runs are skipped unless `--force`; ends with the "
        "tables; `--params tbb=planner/params/tbb_thesis.yaml` runs the thesis's "
        "plain TBB (no delay margin)",
    ),
    Command(
        "sweep",
        "one or two parameters swept over the matrix; CSV and figures",
        args="--set KEY=V1,V2,... [--set ...] [--tasks N]",
        module="sweep",
        needs_build=True,
        readme="sweeps a simulator parameter (`sim.actuation_delay_s`) or a strategy's "
        "(`tbbes.delay_s`) over the demo scenarios on the matrix engine (dask, progress "
        "bar, skip-finished); `sweep.csv` (a row per task with the swept values), "
        "`sweep_summary.csv` and figures of each strategy's time and its ratio to VG with "
        "95 % CIs (`docs/experiments.md`)",
    ),
    Command(
        "tables",
        "the thesis's Tables 1-4, planning time and plan status",
        args="RUNS...",
        module="analysis",
        readme="Tables 1–4 (mean ± std, 95 % bootstrap CI, Mann-Whitney p against VG), "
        "planning time and plan status per strategy, as CSV, Markdown, LaTeX "
        "(`--json`: one JSON object); `tasks.csv` and its Markdown copy, each task with its "
        "`view` command (`docs/metrics.md`); into `runs/tables-TIMESTAMP/` inside the "
        "repository unless `--out DIR`; progress on stderr at a terminal (`--quiet`: none); "
        "needs no build",
    ),
    Command(
        "plot",
        "the thesis's figures (PNG and SVG) from run logs",
        args="RUNS...",
        module="analysis",
        readme="the thesis's figures: distributions, trajectories on the field, the "
        "dispersion heat-map, planning-time histograms; into `runs/plots-TIMESTAMP/` "
        "inside the repository unless `--out DIR`; progress on stderr at a terminal "
        "(`--quiet`: none); needs no build",
    ),
    Command(
        "compare-thesis",
        "Tables 2-4 beside the thesis's, a verdict on each of its claims",
        args="RUNS... [--json] [--out DIR]",
        module="analysis",
        readme="every cell of Tables 2–4 for navbench and the thesis with the ratio, and "
        "a verdict (reproduced / not reproduced / reversed) on each thesis claim from "
        "navbench's CIs and tests; Markdown (`--json`: one object per claim), CSVs and a "
        "forest plot in `--out` (`docs/metrics.md`); needs no build",
    ),
    Command(
        "view",
        "the field viewer of a run (or --live, of a bus) in the browser",
        args="RUN_DIR|LOG|--live [--port P] [--no-browser] [--host H]",
        module="viewer",
        readme="a local web app of a run on the field: robots, ball, every cycle's plan, "
        "the obstacles planned around, referee calls, the task timeline, play/scrub "
        "0.25×–8×, trails, the dispersion overlay; `--live`: the bus it runs on "
        "(`run ... --view` opens one on a run); binds 127.0.0.1 (`docs/viewer.md`); "
        "needs no build",
    ),
    Command(
        "export",
        "a run as MCAP for Foxglove (scene, task states, referee events)",
        args="RUN --mcap OUT.mcap",
        module="viewer",
        readme="writes a run as MCAP with Foxglove's published schemas: field, robots, "
        "ball and every cycle's plan as scene entities, the task states over time, the "
        "referee events; a Foxglove layout ships with it (`docs/viewer.md`); needs no "
        "build",
    ),
    Command(
        "replay",
        "replay a log or a run directory with the real lcm-logplayer",
        args="LOG|RUN_DIR",
        module="experiments",
        needs_build=True,
        readme="replays a log (or a run directory's `run.lcmlog`) with the real "
        "`lcm-logplayer` on a private bus, where nothing listens unless you add "
        "`--record OUT` (re-recorded by `navbench-record`) or `--host-bus`; to watch it, "
        "`spy --replay LOG`; `--speed S`",
    ),
    Command(
        "spy",
        "lcm-spy with the project's Java types (needs a JDK)",
        module="experiments",
        readme="`lcm-spy` with the project's types (built with `lcm-gen --java`; needs a "
        "JDK); `--replay LOG` plays a log to it on a private bus",
    ),
    Command(
        "scenarios",
        "generate scenario files from Table 1; show their statistics and the table's conflicts",
        args="generate|stats|conflicts",
        module="scenarios",
        readme="scenarios drawn from the thesis's Table 1, the statistics a file realises "
        "with their ratio to the thesis, and where the table conflicts with itself "
        "(`scenarios/README.md`)",
    ),
    Command(
        "bench",
        "benchmarks (sim, planner, analysis, e2e: one whole lockstep run)",
        args="[WHAT]",
        module="bench",
        needs_build=True,
        readme="benchmarks with medians and same-run baselines (`sim`, `planner`, "
        "`analysis`, `e2e`: one whole lockstep run; `--json`; `docs/performance.md`)",
    ),
    Command(
        "calibrate-delay",
        "the command-to-vision loop delay (thesis fig. 18)",
        module="bench",
        needs_build=True,
        readme="the thesis's square-wave loop-delay measurement (`--json`)",
    ),
    Command(
        "fuzz",
        "publish hostile messages on every channel of a private bus",
        module="reliability",
        readme="publishes hostile messages on every subscribed channel of a bus, bounded "
        "in count, rate and time (`docs/reliability.md`)",
    ),
    Command(
        "soak",
        "repeat demo runs with new seeds: failures, memory, open files",
        args="--minutes N",
        module="reliability",
        needs_build=True,
        readme="repeats demo runs with new seeds: failures, peak memory per process, open "
        "files, leftover processes",
    ),
    Command(
        "fuzz-decoders",
        "libFuzzer on every node's decode path (clang build)",
        args="[--seconds N]",
        readme="libFuzzer (clang, ASan+UBSan, separate `build-fuzz/`) on each node's "
        "decode-and-validate path, N s per target (default 60); non-zero exit and "
        "the reproducer on a crash",
    ),
    Command(
        "lint",
        "formatting, lint and size checks of the code (--fix formats)",
        args="[--fix] [--only STEPS]",
        module="devtools",
        needs_build=True,
        readme="clang-format, clang-tidy, ruff and the size limits on navbench's own "
        "code (`docs/conventions.md`); `--fix` lets the formatters rewrite the "
        "files; `./navbench test` runs it first",
    ),
    Command(
        "bus",
        "run a command on a private LCM bus; check that one can be made",
        args="run -- CMD... | check",
        module="internal",
        readme="`bus run -- CMD...` runs a command in a private network namespace (the "
        "tests run that way); `bus check` says whether one can be made "
        "(`docs/isolation.md`)",
    ),
    Command(
        "py",
        "python -m navbench ARGS inside .venv (hidden commands too)",
        args="ARGS...",
        readme="`python -m navbench ARGS` inside `.venv` (also the hidden, internal " "commands)",
    ),
    # internal: the registry itself (what ./navbench asks it), and the child of
    # runner.run_isolated, in the namespace its parent made
    Command(
        "commands",
        "print the usage text, the README's command table or a dispatch",
        module="internal",
        hidden=True,
    ),
    Command(
        "run-child",
        "run one experiment from its JSON spec (run_isolated's child)",
        module="internal",
        needs_build=True,
        hidden=True,
    ),
]

BY_NAME: Dict[str, Command] = {command.name: command for command in COMMANDS}

ENVIRONMENT = """\
Environment:
  NAVBENCH_BUILD_DIR   build directory (default: build/)
  NAVBENCH_SANITIZE=1  `test` also builds and runs the C++ tests under ASan+UBSan
                       (in NAVBENCH_SANITIZE_BUILD_DIR, default: the build dir + -sanitize)
  NAVBENCH_CACHE_DIR   where the analysis keeps message types it generates without a build
                       (default: ~/.cache/navbench)
  CI=true              warnings become errors, and `test` runs the sanitizer pass too
"""


def visible() -> List[Command]:
    return [command for command in COMMANDS if not command.hidden]


def usage() -> str:
    """The ./navbench --help text."""
    lines = [
        "usage: ./navbench <command> [options]   (<command> --help for its options)",
        "",
        "Commands:",
    ]
    for command in visible():
        name = command.usage_name()
        if len(name) >= 16:
            lines.append(f"  {name}")
            name = ""
        lines.append(f"  {name:<16} {command.help}")
    lines += [f"  {'--help':<16} this text", "", ENVIRONMENT]
    return "\n".join(lines)


def readme_table() -> str:
    """The README's command table (Markdown)."""
    lines = ["| command | what it does |", "|---|---|"]
    for command in visible():
        text = (command.readme or command.help).replace("|", "\\|")
        name = command.usage_name().replace("|", "\\|")
        lines.append(f"| `./navbench {name}` | {text} |")
    return "\n".join(lines) + "\n"


def dispatch(name: str) -> str:
    """How ./navbench runs `name`: shell, build (the binaries first, then Python), python,
    or unknown."""
    command = BY_NAME.get(name)
    if command is None:
        return "unknown"
    if command.shell:
        return "shell"
    return "build" if command.needs_build else "python"


def main(argv: Optional[Sequence[str]] = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    if args == ["usage"]:
        sys.stdout.write(usage())
        return 0
    if args == ["readme-table"]:
        sys.stdout.write(readme_table())
        return 0
    if len(args) == 2 and args[0] == "dispatch":
        print(dispatch(args[1]))
        return 0
    if args == ["dispatch-table"]:
        # every command's dispatch, one "NAME HOW" a line: ./navbench caches it
        for command in COMMANDS:
            print(command.name, dispatch(command.name))
        return 0
    print(
        "usage: commands usage | readme-table | dispatch COMMAND | dispatch-table",
        file=sys.stderr,
    )
    return 2

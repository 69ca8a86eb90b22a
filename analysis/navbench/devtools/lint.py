"""`navbench lint`: the checks the house style enforces (docs/conventions.md), each one
clean on the whole tree, so that `./navbench test` fails on the first violation:

- C++ formatting: clang-format (.clang-format: Google style, 100 columns);
- C++ checks: clang-tidy (.clang-tidy: a short list, each check's reason for being off
  written there) on every non-test translation unit of the build, results cached by content;
- Python: ruff check and ruff format (ruff.toml);
- sizes: files and Python functions within the limits (sizes.py).

With `fix`, the formatters rewrite the files instead (clang-format -i, ruff format, ruff
check --fix); clang-tidy and the sizes are never fixed automatically.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import List, Optional, Sequence

from navbench.devtools import sizes

CPP_SUFFIXES = (".cpp", ".hpp", ".h", ".cc")
PY_ROOTS = ("analysis", "test", "ssl", "referee", "scenarios")
STEPS = ("cpp-format", "cpp-tidy", "python", "sizes")


class LintSetupError(RuntimeError):
    """A tool the lint needs is missing; the message says how to get it."""


@dataclass
class StepResult:
    name: str
    problems: List[str] = field(default_factory=list)
    checked: int = 0
    note: str = ""

    @property
    def ok(self) -> bool:
        return not self.problems


def tracked_files(root: Path) -> List[str]:
    """Every file git tracks (and every new file not ignored), relative to `root`."""
    done = subprocess.run(
        ["git", "-C", str(root), "ls-files", "--cached", "--others", "--exclude-standard"],
        capture_output=True,
        text=True,
        check=True,
    )
    return [line for line in done.stdout.splitlines() if (root / line).is_file()]


def _tool(name: str) -> str:
    found = shutil.which(name)
    if found is None:
        raise LintSetupError(f"'{name}' not found: ./navbench setup installs it")
    return found


def _chunks(items: Sequence[str], size: int = 50):
    for start in range(0, len(items), size):
        yield list(items[start : start + size])


def cpp_format(root: Path, files: List[str], fix: bool) -> StepResult:
    cpp = [f for f in files if f.endswith(CPP_SUFFIXES)]
    result = StepResult("cpp-format", checked=len(cpp))
    tool = _tool("clang-format")
    for chunk in _chunks(cpp):
        argv = [tool, "-i"] if fix else [tool, "--dry-run", "-Werror"]
        done = subprocess.run(argv + chunk, cwd=root, capture_output=True, text=True)
        if done.returncode != 0:
            # one line per file: clang-format names each one it would change
            names = sorted(
                {line.split(":", 1)[0] for line in done.stderr.splitlines() if ": error:" in line}
            )
            result.problems += [f"{n}: not formatted (./navbench lint --fix)" for n in names] or [
                done.stderr.strip()[-500:]
            ]
    return result


def python(root: Path, fix: bool, ruff: Optional[str] = None) -> StepResult:
    ruff = ruff or str(Path(sys.executable).parent / "ruff")
    if not Path(ruff).exists():
        ruff = _tool("ruff")
    roots = [r for r in PY_ROOTS if (root / r).exists()]
    result = StepResult("python")
    if fix:
        subprocess.run([ruff, "check", "--fix", "--quiet", *roots], cwd=root, check=False)
        subprocess.run([ruff, "format", "--quiet", *roots], cwd=root, check=False)
    lint = subprocess.run(
        [ruff, "check", "--output-format", "concise", *roots],
        cwd=root,
        capture_output=True,
        text=True,
    )
    result.problems += [
        line
        for line in lint.stdout.splitlines()
        if line and not line.startswith(("Found", "[*]", "All checks"))
    ]
    fmt = subprocess.run(
        [ruff, "format", "--check", *roots], cwd=root, capture_output=True, text=True
    )
    result.problems += [
        f"{line.removeprefix('Would reformat: ')}: not formatted " f"(./navbench lint --fix)"
        for line in fmt.stdout.splitlines()
        if line.startswith("Would reformat")
    ]
    result.checked = sum(1 for f in tracked_files(root) if f.endswith(".py"))
    return result


def _tidy_units(root: Path, build: Path, files: List[str]) -> List[dict]:
    """The compile commands of the tree's non-test sources (not tests, benchmarks, fuzz
    targets or generated code)."""
    database = build / "compile_commands.json"
    if not database.exists():
        raise LintSetupError(f"{database} is missing: ./navbench build writes it")
    wanted = {
        str((root / f).resolve())
        for f in files
        if f.endswith(".cpp")
        and not sizes.is_exempt(f)
        and "/bench/" not in f
        and not f.startswith("test/")
    }
    return [
        entry
        for entry in json.loads(database.read_text())
        if str(Path(entry["file"]).resolve()) in wanted
    ]


def _tidy_key(root: Path, unit: dict, headers_digest: str) -> str:
    digest = hashlib.sha256()
    digest.update((root / ".clang-tidy").read_bytes())
    digest.update(json.dumps(unit.get("command") or unit.get("arguments"), sort_keys=True).encode())
    digest.update(Path(unit["file"]).read_bytes())
    digest.update(headers_digest.encode())
    return digest.hexdigest()


def cpp_tidy(root: Path, build: Path, files: List[str], jobs: int) -> StepResult:
    """clang-tidy on each unit, unless the same unit, flags and project headers passed
    before (the cache is in BUILD/lint-cache: any header change re-checks everything)."""
    tool = _tool("clang-tidy")
    units = _tidy_units(root, build, files)
    headers = hashlib.sha256()
    for f in sorted(files):
        if f.endswith((".hpp", ".h")):
            headers.update(f.encode() + (root / f).read_bytes())
    cache = build / "lint-cache"
    cache.mkdir(exist_ok=True)
    result = StepResult("cpp-tidy", checked=len(units))

    def one(unit: dict):
        """(problems, was it cached)"""
        key = _tidy_key(root, unit, headers.hexdigest())
        if (cache / key).exists():
            return [], True
        done = subprocess.run(
            [tool, "-p", str(build), "--quiet", unit["file"]], capture_output=True, text=True
        )
        found = [
            line for line in done.stdout.splitlines() if ": error:" in line or ": warning:" in line
        ]
        if done.returncode == 0 and not found:
            (cache / key).touch()
            return [], False
        return found or [f"{unit['file']}: clang-tidy failed: {done.stderr.strip()[-300:]}"], False

    cached = 0
    with ThreadPoolExecutor(max(1, jobs)) as pool:
        for found, was_cached in pool.map(one, units):
            result.problems += [line.replace(str(root) + "/", "") for line in found]
            cached += was_cached
    result.problems = sorted(set(result.problems))
    result.note = f"{cached} of {len(units)} units unchanged since they last passed"
    return result


def size_limits(root: Path, files: List[str]) -> StepResult:
    found = sizes.check(root, files)
    return StepResult(
        "sizes",
        [str(o) for o in found],
        checked=sum(1 for f in files if f.endswith(sizes.SOURCE_SUFFIXES)),
    )


def lint(
    root: Path, build: Path, fix: bool = False, only: Sequence[str] = STEPS, jobs: int = 2
) -> List[StepResult]:
    files = tracked_files(root)
    results = []
    for step in only:
        if step == "cpp-format":
            results.append(cpp_format(root, files, fix))
        elif step == "cpp-tidy":
            results.append(cpp_tidy(root, build, files, jobs))
        elif step == "python":
            results.append(python(root, fix))
        elif step == "sizes":
            results.append(size_limits(root, files))
        else:
            raise ValueError(f"unknown lint step '{step}' (known: {', '.join(STEPS)})")
    return results


def environment_jobs() -> int:
    return int(os.environ.get("NAVBENCH_JOBS", "2"))

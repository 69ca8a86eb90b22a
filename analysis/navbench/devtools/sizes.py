"""The size limits of the house style (docs/conventions.md): no source file over 400 lines,
no Python function over 60. C++ functions are measured by clang-tidy's
readability-function-size (the same 60 lines, .clang-tidy). Tests, generated code and data
tables are exempt: the limits are about the code a reader must hold in their head.
"""

from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable, List

MAX_FILE_LINES = 400
MAX_FUNCTION_LINES = 60
SOURCE_SUFFIXES = (".cpp", ".hpp", ".h", ".cc", ".py")


@dataclass(frozen=True)
class Oversize:
    path: str
    line: int
    what: str  # "file" or "function NAME"
    lines: int
    limit: int

    def __str__(self) -> str:
        return f"{self.path}:{self.line}: {self.what} has {self.lines} lines (at most {self.limit})"


def is_exempt(path: str) -> bool:
    """Tests (test/ folders, test_*.py, *_test.cpp), benchmarks' fixtures are not; the
    generated message types and protobuf code never are in the tree."""
    parts = Path(path).parts
    name = Path(path).name
    return (
        "test" in parts
        or "tests" in parts
        or name.startswith("test_")
        or name.endswith("_test.cpp")
        or name == "conftest.py"
    )


def file_oversize(path: str, text: str) -> List[Oversize]:
    lines = text.count("\n") + (0 if text.endswith("\n") or not text else 1)
    return [Oversize(path, 1, "file", lines, MAX_FILE_LINES)] if lines > MAX_FILE_LINES else []


def python_function_oversize(path: str, text: str) -> List[Oversize]:
    """Functions and methods longer than MAX_FUNCTION_LINES, decorators to last line."""
    out = []
    for node in ast.walk(ast.parse(text, filename=path)):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            start = min([node.lineno] + [d.lineno for d in node.decorator_list])
            length = node.end_lineno - start + 1
            if length > MAX_FUNCTION_LINES:
                out.append(
                    Oversize(path, start, f"function {node.name}", length, MAX_FUNCTION_LINES)
                )
    return out


def check(root: Path, files: Iterable[str]) -> List[Oversize]:
    """Every limit broken by the non-exempt source files among `files` (paths relative to
    `root`)."""
    out: List[Oversize] = []
    for rel in sorted(files):
        if not rel.endswith(SOURCE_SUFFIXES) or is_exempt(rel):
            continue
        text = (root / rel).read_text(errors="replace")
        out += file_oversize(rel, text)
        if rel.endswith(".py"):
            out += python_function_oversize(rel, text)
    return out

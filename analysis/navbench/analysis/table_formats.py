"""The forms of the tables: display (one text cell per metric, "mean ± std [CI] p", as the
thesis prints it) for Markdown and LaTeX, and the CSV, JSON and tasks.csv files."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Dict, List, Optional

import numpy as np
import pandas as pd

from navbench.analysis.tables import PRECISION, TABLE2, TABLE3

# ---- display ---------------------------------------------------------------------------


def _num(value, digits: int) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "n/a"
    return f"{value:.{digits}f}"


def cell(row: pd.Series, prefix: str, digits: int) -> str:
    """ "mean ± std [ci_low, ci_high]" plus " p=…" when a test was made."""
    if row[f"{prefix}_n"] == 0:
        return "n/a"
    text = (
        f"{_num(row[f'{prefix}_mean'], digits)} ± {_num(row[f'{prefix}_std'], digits)} "
        f"[{_num(row[f'{prefix}_ci_low'], digits)}, {_num(row[f'{prefix}_ci_high'], digits)}]"
    )
    p = row.get(f"{prefix}_p")
    if p is not None and math.isfinite(p):
        text += f" p={p:.2g}"
    return text


def display(name: str, table: pd.DataFrame) -> pd.DataFrame:
    """The text form of a numeric table, as the thesis prints it."""
    if name in ("table2", "table3"):
        metric_list = TABLE2 if name == "table2" else TABLE3
        out = table[["scenario", "strategy", "counted"]].copy()
        out.columns = ["test case", "strategy", "n"]
        for metric, label in metric_list:
            out[label] = [cell(r, metric, PRECISION[metric]) for _, r in table.iterrows()]
        return out
    if name == "table4":
        out = pd.DataFrame(
            {
                "strategy": table["strategy"],
                "n": table["counted"],
                "collisions": table["collisions"],
            }
        )
        out["collisions per task"] = [
            cell(r, "collisions_per_task", 3) for _, r in table.iterrows()
        ]
        out["mean collision speed (m/s)"] = [
            cell(r, "crash_speed_mps", 3) for _, r in table.iterrows()
        ]
        out["invasions"] = table["invasions"]
        out["invasions per task"] = [cell(r, "invasions_per_task", 3) for _, r in table.iterrows()]
        out["mean invasion depth (m)"] = [
            cell(r, "invasion_depth_m", 5) for _, r in table.iterrows()
        ]
        return out
    if name == "table1":
        return pd.DataFrame(
            {
                "parameter": table["label"],
                "n": table["n"],
                "mean ± std [95% CI]": [
                    f"{_num(r['mean'], 3)} ± {_num(r['std'], 3)} "
                    f"[{_num(r['ci_low'], 3)}, {_num(r['ci_high'], 3)}]"
                    if r["n"]
                    else "n/a"
                    for _, r in table.iterrows()
                ],
                "thesis mean ± std": [
                    f"{r['thesis_mean']:g} ± {r['thesis_std']:g}" for _, r in table.iterrows()
                ],
                "ratio": [_num(r["ratio"], 2) if r["n"] else "n/a" for _, r in table.iterrows()],
            }
        )
    if name == "plan_status":
        return table.copy()
    if name == "planner_faults":
        out = table.copy()
        out["per_1000_cycles"] = [_num(v, 2) for v in out["per_1000_cycles"]]
        return out
    out = table.copy()
    for column in out.columns[2:]:
        out[column] = [_num(v, 3) for v in out[column]]
    return out


TITLES = {
    "table1": "Table 1: navigation statistics (realised)",
    "table2": "Table 2: performance",
    "table3": "Table 3: precision",
    "table4": "Table 4: safety over all tests",
    "planning": "Planning time per strategy (ms)",
    "plan_status": "Plan status per strategy (planning cycles)",
    "planner_faults": "Planner faults per strategy (cycles breaking a physical bound; "
    "hostile input is counted apart)",
}


def to_markdown(table: pd.DataFrame) -> str:
    header = [str(c) for c in table.columns]
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    for row in table.itertuples(index=False):
        lines.append("| " + " | ".join(str(v).replace("|", "\\|") for v in row) + " |")
    return "\n".join(lines) + "\n"


_TEX = {
    "\\": r"\textbackslash{}",
    "&": r"\&",
    "%": r"\%",
    "$": r"\$",
    "#": r"\#",
    "_": r"\_",
    "{": r"\{",
    "}": r"\}",
    "~": r"\textasciitilde{}",
    "^": r"\^{}",
    "±": r"$\pm$",
}


def _tex(text) -> str:
    return "".join(_TEX.get(ch, ch) for ch in str(text))


def to_latex(table: pd.DataFrame, caption: str) -> str:
    lines = [
        r"\begin{table}[ht]",
        r"\centering",
        r"\caption{" + _tex(caption) + "}",
        r"\begin{tabular}{" + "l" * len(table.columns) + "}",
        r"\hline",
        " & ".join(_tex(c) for c in table.columns) + r" \\",
        r"\hline",
    ]
    for row in table.itertuples(index=False):
        lines.append(" & ".join(_tex(v) for v in row) + r" \\")
    lines += [r"\hline", r"\end{tabular}", r"\end{table}"]
    return "\n".join(lines) + "\n"


def _jsonable(value):
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.floating, float)):
        return float(value) if math.isfinite(value) else None
    return value


def to_json(tables: Dict[str, pd.DataFrame], extra: Optional[Dict] = None) -> str:
    out = {
        name: [{k: _jsonable(v) for k, v in row.items()} for row in table.to_dict(orient="records")]
        for name, table in tables.items()
    }
    out.update(extra or {})
    return json.dumps(out)


def write(tables: Dict[str, pd.DataFrame], out_dir: Path) -> List[Path]:
    """NAME.csv (numeric), NAME.md and NAME.tex (display) for every table."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for name, table in tables.items():
        shown = display(name, table)
        paths = {
            out_dir / f"{name}.csv": table.to_csv(index=False),
            out_dir / f"{name}.md": f"## {TITLES[name]}\n\n" + to_markdown(shown),
            out_dir / f"{name}.tex": to_latex(shown, TITLES[name]),
        }
        for path, text in paths.items():
            path.write_text(text)
            written.append(path)
    return written


def task_csv(tasks: pd.DataFrame) -> str:
    """Per-task rows (list columns as JSON) for notebooks and spreadsheets."""
    out = tasks.drop(columns=["telemetry_rows"], errors="ignore").copy()
    for column in out.columns:
        if out[column].map(lambda v: isinstance(v, list)).any():
            out[column] = out[column].map(json.dumps)
    return out.to_csv(index=False)

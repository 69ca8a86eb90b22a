"""The thesis's claims, and a verdict on each from navbench's own tasks (compare-thesis).

A claim compares strategy B with strategy A on one metric over some scenarios (effects.py):

- ``less`` / ``greater``: B's mean is below / above A's. **reproduced** when navbench's
  95 % CI of the effect lies wholly on the claimed side of "no effect" (and, for one
  scenario, the Mann-Whitney test agrees at p < 0.05); **reversed** when it lies wholly on
  the other side (with the same test); **not reproduced** otherwise (the CI holds "no
  effect", or the test does not separate them).
- ``band``: the effect lies in the range the thesis measured (e.g. TBB's time 0.74-1.43 of
  VG's over its scenarios). **reproduced** when the CI lies inside the band, else **not
  reproduced** (a band has no opposite).
- ``all_finish``: every task of the strategy that HALT did not cut reaches Finish, as in
  the thesis. **reproduced** or **not reproduced**.

A claim whose strategies or scenarios are not in the runs gets **no data**.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, List, Optional, Tuple

import numpy as np
import pandas as pd

from navbench.analysis import effects, stats

REPRODUCED, NOT_REPRODUCED, REVERSED, NO_DATA = (
    "reproduced",
    "not reproduced",
    "reversed",
    "no data",
)
SIGNIFICANCE = 0.05


@dataclass(frozen=True)
class Claim:
    id: str
    text: str
    source: str  # where the thesis says it: table and column, section
    kind: str  # "less", "greater", "band", "all_finish"
    metric: str  # the tasks column
    a: str  # the reference strategy (effect = B against A)
    b: str
    scenarios: Tuple[str, ...]  # thesis scenario keys (thesis_results.yaml)
    thesis: Optional[float] = None  # the thesis's value of the effect
    band: Optional[Tuple[float, float]] = None
    effect: str = "ratio"  # "ratio", "difference", "finished"
    per_event: bool = False  # the column holds a list of events per task


def verdict(kind: str, effect: effects.Effect, band=None) -> str:
    """The rule above, for an effect of a `less`, `greater` or `band` claim."""
    low, high = effect.ci_low, effect.ci_high
    if not (np.isfinite(low) and np.isfinite(high)):
        return NOT_REPRODUCED
    if kind == "band":
        return REPRODUCED if band[0] <= low and high <= band[1] else NOT_REPRODUCED
    if kind not in ("less", "greater"):
        raise ValueError(f"unknown claim kind {kind!r}")
    tested = effect.p is None or effect.p < SIGNIFICANCE
    below, above = high < effect.null, low > effect.null
    if not tested or not (below or above):
        return NOT_REPRODUCED
    return REPRODUCED if below == (kind == "less") else REVERSED


def thesis_scenario(name: str) -> str:
    """navbench's scenario name -> the thesis's key (the demo versions share it)."""
    return name[len("demo_") :] if name.startswith("demo_") else name


def _values(tasks: pd.DataFrame, claim: Claim, strategy: str, scenario: str) -> np.ndarray:
    mine = tasks[(tasks["strategy"] == strategy) & (tasks["thesis_scenario"] == scenario)]
    if claim.per_event:
        return np.array([v for vs in mine[claim.metric] for v in vs], dtype=float)
    return mine[claim.metric].to_numpy(float)


def _finished(tasks: pd.DataFrame, claim: Claim) -> Dict:
    mine = tasks[
        (tasks["strategy"] == claim.b)
        & tasks["thesis_scenario"].isin(claim.scenarios)
        & ~tasks["halt_cut"]
    ]
    done = int((mine["outcome"] == "finish").sum())
    row = {"navbench": done / len(mine) if len(mine) else None, "n": [len(mine)]}
    row["detail"] = f"{done} of {len(mine)} tasks finished"
    row["verdict"] = (
        NO_DATA if not len(mine) else REPRODUCED if done == len(mine) else NOT_REPRODUCED
    )
    return row


def _measured(tasks: pd.DataFrame, claim: Claim, seed: int) -> Dict:
    """The effect of one claim on `tasks` (counted tasks, with thesis_scenario)."""
    if claim.effect == "finished":
        return _finished(tasks, claim)
    present = set(tasks["thesis_scenario"]) & set(claim.scenarios)
    strategies = set(tasks["strategy"])
    if present != set(claim.scenarios) or not {claim.a, claim.b} <= strategies:
        return {"navbench": None, "verdict": NO_DATA}
    counted = tasks[tasks["counted"]]
    a = [_values(counted, claim, claim.a, s) for s in claim.scenarios]
    b = [_values(counted, claim, claim.b, s) for s in claim.scenarios]
    if claim.effect == "difference" or claim.per_event:
        a, b = [np.concatenate(a)], [np.concatenate(b)]
    if claim.effect == "difference":
        effect = effects.difference(a[0], b[0], seed=seed)
    else:
        effect = effects.ratio(a, b, seed=seed)
    return {
        "navbench": _number(effect.value),
        "ci": [_number(effect.ci_low), _number(effect.ci_high)],
        "p": effect.p,
        "n": [effect.n_a, effect.n_b],
        "verdict": verdict(claim.kind, effect, claim.band),
    }


def _number(value: float) -> Optional[float]:
    return float(value) if np.isfinite(value) else None


def evaluate(claims: List[Claim], tasks: pd.DataFrame, seed: int = stats.SEED) -> List[Dict]:
    """One JSON-ready object per claim: the claim, the thesis's value, navbench's value,
    CI, p and task counts, and the verdict."""
    tasks = tasks.assign(thesis_scenario=tasks["scenario"].map(thesis_scenario))
    out = []
    for claim in claims:
        row = {
            "claim": claim.id,
            "text": claim.text,
            "source": claim.source,
            "compare": claim.b if claim.effect == "finished" else f"{claim.b} vs {claim.a}",
            "effect": claim.effect,
            "metric": claim.metric,
            "scenarios": list(claim.scenarios),
            "thesis": claim.thesis,
        }
        if claim.band is not None:
            row["band"] = list(claim.band)
        row.update(_measured(tasks, claim, seed))
        out.append(row)
    return out


def summary(rows: List[Dict]) -> Dict[str, int]:
    """How many claims got each verdict."""
    counts = {REPRODUCED: 0, NOT_REPRODUCED: 0, REVERSED: 0, NO_DATA: 0}
    for row in rows:
        counts[row["verdict"]] += 1
    return counts

"""The thesis's published numbers (data/thesis_results.yaml) and its claims built from them.

The data file is the one place the thesis's Tables 1-4 live, each value with its table and
row. ``claims_from`` turns the tables and the numbers stated in chapter 5 into the claims
compare-thesis checks (claims.py has the verdict rule).
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import Dict, List, Sequence

import numpy as np

from navbench.analysis.claims import Claim

DATA_FILE = Path(__file__).parent / "data" / "thesis_results.yaml"
STRATEGIES = ("vg", "tbb", "tbbes")
# Table 3's time column in navbench: the per-cycle drift of the estimate is the reading on
# the thesis's scale (docs/metrics.md, "Precision"); rmse_time_s is the RMSE against the
# real remaining time.
TIME_READINGS = {
    "drift": "rmse_time_drift_s",
    "remaining": "rmse_time_s",
}
DEFAULT_TIME_READING = "drift"


@lru_cache(maxsize=None)
def _load(path: str) -> Dict:
    import yaml

    with open(path, encoding="utf-8") as stream:
        return yaml.safe_load(stream)


def data(path: Path = DATA_FILE) -> Dict:
    """The parsed data file (cached; do not modify it)."""
    return _load(str(path))


def scenarios(d: Dict) -> List[str]:
    return list(d["scenarios"])


def table_ratio(d: Dict, table: str, metric: str, a: str, b: str, keys: Sequence[str]) -> float:
    """Mean over `keys` of the thesis's mean(B) / mean(A) in `table`."""
    return float(np.mean([d[table][k][b][metric][0] / d[table][k][a][metric][0] for k in keys]))


def _ratio_range(d: Dict, table: str, metric: str, a: str, b: str) -> tuple:
    ratios = [d[table][k][b][metric][0] / d[table][k][a][metric][0] for k in scenarios(d)]
    return round(min(ratios), 2), round(max(ratios), 2)


def _directional(d, cid, text, source, kind, metric, a, b, keys, stated=None, table="table2"):
    """One claim per scenario in `keys` plus one over all of them (the stated value when the
    text gives one, else the mean of the table's ratios)."""
    out = [
        Claim(
            f"{cid}[{k}]",
            text,
            source,
            kind,
            metric,
            a,
            b,
            (k,),
            table_ratio(d, table, metric, a, b, [k]),
        )
        for k in keys
    ]
    overall = stated if stated is not None else table_ratio(d, table, metric, a, b, keys)
    out.append(Claim(f"{cid}[mean]", text, source, kind, metric, a, b, tuple(keys), overall))
    return out


def _band(d: Dict, cid: str, text: str, source: str, metric: str, keys) -> Claim:
    """TBB against VG within the range of the thesis's own per-scenario ratios."""
    band = _ratio_range(d, "table2", metric, "vg", "tbb")
    thesis_value = table_ratio(d, "table2", metric, "vg", "tbb", keys)
    return Claim(cid, text, source, "band", metric, "vg", "tbb", tuple(keys), thesis_value, band)


def _time_speed_claims(d: Dict) -> List[Claim]:
    every = scenarios(d)
    stated = d["stated"]
    t2 = "Table 2"
    out = _directional(
        d,
        "time.tbbes<vg",
        "TBBES takes less time than VG (15 % less on average, redirected scene 3 excepted)",
        f"{t2}, total time; sec. 5.1",
        "less",
        "total_time_s",
        "vg",
        "tbbes",
        [k for k in every if k != "redirected_scene3"],
        stated["tbbes_vs_vg_time"]["value"],
    )
    out += _directional(
        d,
        "speed.tbbes>vg",
        "TBBES has a higher average speed than VG (25 % on average, marking excepted)",
        f"{t2}, avg speed; sec. 5.1",
        "greater",
        "avg_speed_mps",
        "vg",
        "tbbes",
        [k for k in every if k != "marking"],
        stated["tbbes_vs_vg_speed"]["value"],
    )
    band = _ratio_range(d, "table2", "total_time_s", "vg", "tbb")
    text = f"TBB takes about VG's time ({band[0]}-{band[1]} of it over the thesis's scenarios)"
    for k in every:
        out.append(_band(d, f"time.tbb~vg[{k}]", text, f"{t2}, total time", "total_time_s", [k]))
    speed = _ratio_range(d, "table2", "avg_speed_mps", "vg", "tbb")
    text = f"TBB's average speed is similar to VG's ({speed[0]}-{speed[1]} of it)"
    out.append(
        _band(d, "speed.tbb~vg[mean]", text, f"{t2}, avg speed; sec. 5.1", "avg_speed_mps", every)
    )
    return out


def _dispersion_claims(d: Dict) -> List[Claim]:
    every = scenarios(d)
    stated = d["stated"]
    t2 = "Table 2"
    out = _directional(
        d,
        "dispersion.tbb>tbbes",
        "TBB's dispersion is above TBBES's (61 % on average)",
        f"{t2}, dispersion; sec. 5.1",
        "greater",
        "dispersion",
        "tbbes",
        "tbb",
        every,
        stated["tbb_vs_tbbes_dispersion"]["value"],
    )
    others = [k for k in every if k != "simple_scene1"]
    for rival in ("tbbes", "tbb"):
        out += _directional(
            d,
            f"dispersion.vg<{rival}",
            "VG has the lowest dispersion except in simple scene 1",
            f"{t2}, dispersion; sec. 5.1",
            "less",
            "dispersion",
            rival,
            "vg",
            others,
        )
    out.append(
        Claim(
            "dispersion.tbbes<vg[simple_scene1]",
            "In simple scene 1 TBBES's dispersion is 33 % below VG's",
            f"{t2}, dispersion; sec. 5.1",
            "less",
            "dispersion",
            "vg",
            "tbbes",
            ("simple_scene1",),
            stated["vg_lowest_dispersion"]["value"],
        )
    )
    return out


def _table3_claims(d: Dict, time_column: str) -> List[Claim]:
    every = scenarios(d)
    out = []
    for metric, column, label in (
        ("rmse_position_m", "rmse_position_m", "position in time"),
        ("rmse_time_s", time_column, f"time estimate ({time_column})"),
    ):
        claims = _directional(
            d,
            f"{metric}.tbbes>tbb",
            f"TBBES has a larger RMSE of {label} than TBB",
            f"Table 3, {metric}; sec. 5.2",
            "greater",
            metric,
            "tbb",
            "tbbes",
            every,
            table="table3",
        )
        # the thesis's value is of its column; navbench's of the chosen reading
        out += [_with_metric(c, column) for c in claims]
    return out


def _with_metric(claim: Claim, column: str) -> Claim:
    from dataclasses import replace

    return replace(claim, metric=column)


def _table4_claims(d: Dict) -> List[Claim]:
    t4 = d["table4"]
    tasks = 7 * d["tasks_per_scenario"]
    every = tuple(scenarios(d))
    source = "Table 4; sec. 5.3"

    def rate(kind, a, b, text):
        thesis = (t4[b][kind] - t4[a][kind]) / tasks
        return Claim(
            f"{kind}.{b}<{a}", text, source, "less", kind, a, b, every, thesis, effect="difference"
        )

    def depth(a, b, text):
        thesis = t4[b]["mean_invasion_depth_m"] / t4[a]["mean_invasion_depth_m"]
        return Claim(
            f"invasion_depth.{b}<{a}",
            text,
            source,
            "less",
            "invasion_depths",
            a,
            b,
            every,
            thesis,
            per_event=True,
        )

    return [
        rate("collisions", "vg", "tbbes", "TBBES collides less than VG (0 against 3)"),
        rate("collisions", "tbb", "tbbes", "TBBES collides less than TBB (0 against 3)"),
        rate("invasions", "vg", "tbb", "TBB invades the defense area less than VG (28 against 67)"),
        rate("invasions", "tbbes", "tbb", "TBB invades less than TBBES (28 against 70)"),
        depth("vg", "tbbes", "TBBES's invasions are about half as deep as VG's"),
        depth("vg", "tbb", "TBB's invasions are shallower than VG's"),
        depth("tbbes", "tbb", "TBB's invasions are shallower than TBBES's"),
    ]


def _finish_claims(d: Dict) -> List[Claim]:
    every = tuple(scenarios(d))
    out = []
    for strategy in STRATEGIES:
        for keys, where in ((("marking",), "marking"), (every, "all")):
            out.append(
                Claim(
                    f"finished.{strategy}[{where}]",
                    f"every {strategy.upper()} task "
                    f"finishes ({where}; 100 per scenario in the thesis)",
                    "sec. 4.4; Table 2",
                    "all_finish",
                    "outcome",
                    strategy,
                    strategy,
                    keys,
                    1.0,
                    effect="finished",
                )
            )
    return out


def claims_from(d: Dict, time_column: str = TIME_READINGS[DEFAULT_TIME_READING]) -> List[Claim]:
    """Every claim compare-thesis checks, Table 3's time column read from `time_column`."""
    return (
        _time_speed_claims(d)
        + _dispersion_claims(d)
        + _table3_claims(d, time_column)
        + _table4_claims(d)
        + _finish_claims(d)
    )

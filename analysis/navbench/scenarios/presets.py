"""The committed scenarios (scenarios/thesis, scenarios/demo, scenarios/e2e): the
parameters, seed and description of each, by its path under scenarios/."""

from __future__ import annotations

from typing import Dict, Tuple

from navbench.scenarios.model import TABLE1, Params

SCENE_TEXT = {
    1: "scene 1: only the measured robot; the defense areas are the obstacles",
    2: "scene 2: the other 11 robots stand still at random places",
    3: "scene 3: the other 11 robots swap places at random",
}


def _preset(kind: str, scene: int, tasks: int, seed: int, **extra) -> Tuple[Params, int, str]:
    params = Params(kind=kind, scene=scene, tasks=tasks, **extra)
    if kind == "marking":
        text = (
            f"marking around the goal area: {params.defenders} yellow attackers move to "
            f"random points near the blue defense area, {params.defenders} blue defenders "
            "mark them"
        )
    else:
        movement = (
            "simple movement (Start, Path Execution, Finish)"
            if kind == "simple"
            else "redirected movement (target changes mid-way)"
        )
        text = f"{movement}; {SCENE_TEXT[scene]}"
    return params, seed, text


# name (path under scenarios/, without .yaml) -> (params, seed, description)
PRESETS: Dict[str, Tuple[Params, int, str]] = {}
for _i, _scene in enumerate((1, 2, 3)):
    PRESETS[f"thesis/simple_scene{_scene}"] = _preset("simple", _scene, 100, 1101 + _i)
    PRESETS[f"thesis/redirected_scene{_scene}"] = _preset("redirected", _scene, 100, 1201 + _i)
    PRESETS[f"demo/simple_scene{_scene}"] = _preset("simple", _scene, 10, 2101 + _i)
    PRESETS[f"demo/redirected_scene{_scene}"] = _preset("redirected", _scene, 10, 2201 + _i)
PRESETS["thesis/marking"] = _preset("marking", 0, 100, 1301)
PRESETS["demo/marking"] = _preset("marking", 0, 12, 2301)
# One HALT in a demo, so the cut path is exercised (the thesis scenarios have none: the
# thesis ran 100 complete tasks per scenario).
PRESETS["demo/redirected_scene1_halt"] = _preset(
    "redirected", 1, 10, 2211, referee=((6.0, "HALT"), (7.0, "START"))
)
# The end-to-end test: three short, simple tasks with exact vision.
PRESETS["e2e/three_tasks"] = _preset(
    "simple",
    1,
    3,
    3001,
    realism="none",
    start_distance_bounds_m=(0.4, 2.0),
    table1={**TABLE1, "start_distance_m": (1.0, 0.3, TABLE1["start_distance_m"][2])},
)


def preset_name_to_scenario_name(preset: str) -> str:
    folder, base = preset.split("/")
    return base if folder == "thesis" else f"{folder}_{base}"

"""`navbench scenarios stats|generate` through the one CLI."""

from __future__ import annotations

import yaml
from navbench import paths
from navbench.cli.main import main

SCENARIOS = paths.repo_root() / "scenarios"


def test_stats_cli_prints_realised_next_to_thesis(capsys):
    path = SCENARIOS / "thesis" / "redirected_scene1.yaml"
    assert main(["scenarios", "stats", str(path)]) == 0
    out = capsys.readouterr().out
    line = next(x for x in out.splitlines() if x.startswith("time between Change Targets"))
    thesis_mean, thesis_std, ratio = line.split()[-3:]
    assert (thesis_mean, thesis_std) == ("0.10", "0.17")
    mean = float(line.split()[-5])
    assert ratio == f"{mean / 0.10:.2f}"
    assert "file" in line.split()
    assert "redirected_scene1 (seed 1201)" in out


def test_generate_cli_writes_a_file(tmp_path):
    out = tmp_path / "mine.yaml"
    assert (
        main(
            [
                "scenarios",
                "generate",
                "--kind",
                "simple",
                "--scene",
                "2",
                "--tasks",
                "4",
                "--seed",
                "5",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    doc = yaml.safe_load(out.read_text())
    assert doc["name"] == "mine" and doc["seed"] == 5 and len(doc["robots"]) == 12
    assert main(["scenarios", "generate", "--kind", "simple"]) == 1  # no seed: clear error


def test_conflicts_cli_prints_both_conflicts(capsys):
    assert main(["scenarios", "conflicts"]) == 0
    out = capsys.readouterr().out
    assert "= 2.71 s against 3.95 s (-31.4 %)" in out
    assert "7 of 8 with the table's gaps (off: completion)" in out

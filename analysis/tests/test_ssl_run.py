"""`navbench run --simulator ssl`'s options and command lines (ssl_run.py), without a bus."""

from __future__ import annotations

import pytest
from navbench.experiments import ssl_run
from navbench.experiments.spec import RunSpec, SpecError


def test_control_host_alone_means_the_league_ports():
    assert ssl_run.parse_control("127.0.0.1") == ("127.0.0.1", 10300, 10301, 10302)


def test_control_with_one_port_counts_up_and_with_three_takes_them():
    assert ssl_run.parse_control("10.0.0.2:20300") == ("10.0.0.2", 20300, 20301, 20302)
    assert ssl_run.parse_control("10.0.0.2:1,2,3") == ("10.0.0.2", 1, 2, 3)


@pytest.mark.parametrize("bad", ["127.0.0.1:0", "127.0.0.1:70000", "127.0.0.1:1,2", "1.2.3:5"])
def test_bad_control_is_a_spec_error_naming_the_option(bad):
    with pytest.raises(SpecError, match="--ssl-control"):
        ssl_run.parse_control(bad)


def test_vision_and_referee_groups():
    e = ssl_run.endpoints("224.5.23.2:10006", None, "224.5.23.1:10010")
    assert (e.vision_address, e.vision_port) == ("224.5.23.2", 10006)
    assert (e.referee_address, e.referee_port) == ("224.5.23.1", 10010)
    assert (e.control_host, e.simulator_port) == ("127.0.0.1", 10300)
    with pytest.raises(SpecError, match="--ssl-vision"):
        ssl_run.endpoints("224.5.23.2", None)


def test_the_manifest_names_the_simulator():
    native = RunSpec(scenario="s.yaml", strategy="vg", seed=1, out_dir="o")
    assert ssl_run.manifest_entries(native) == {"simulator": "navbench-sim"}
    ssl = RunSpec(
        scenario="s.yaml",
        strategy="vg",
        seed=1,
        out_dir="o",
        simulator="ssl",
        ssl=ssl_run.endpoints(None, "10.0.0.2").as_dict(),
    )
    assert ssl_run.manifest_entries(ssl) == {
        "simulator": "ssl",
        "ssl": {
            "vision": "224.5.23.2:10020",
            "control": "10.0.0.2:10300/10301/10302 (simulator/blue/yellow)",
            "referee": "224.5.23.1:10003",
        },
    }


def test_participants_tick_on_vision_and_the_referee_judges_vision():
    argv = ssl_run.participants_argv({"planner-blue": ["p"], "referee": ["r"], "coach": ["c"]})
    tick = ["--tick", "vision", "--tick-owner", "ssl-gateway"]
    assert argv["planner-blue"] == ["p", *tick]
    assert argv["coach"] == ["c", *tick]
    assert argv["referee"] == ["r", *tick, "--input", "vision"]

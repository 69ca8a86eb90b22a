"""Who is to blame, in words (experiments/blame.py), on stand-in processes: no process
runs here."""

from __future__ import annotations

import signal
import sys

import pytest
from navbench.experiments import blame, processes


@pytest.fixture
def group(tmp_path):
    """A process group with a finished process per name, each with its stderr text."""

    def make(**stderr_by_name):
        group = processes.ProcessGroup(tmp_path)
        for name, text in stderr_by_name.items():
            argv = [sys.executable, "-c", "import sys; sys.stderr.write(sys.argv[1])", text]
            group.start(name, argv).popen.wait()
        return group

    return make


def test_how_a_process_ended():
    assert blame.how(2) == "exited with status 2"
    assert blame.how(-signal.SIGKILL) == "was killed by signal SIGKILL"
    assert blame.how(-99) == "was killed by signal 99"


def test_the_telling_line_is_the_last_failure_the_simulators_verdict_first():
    tail = "starting\nerror: bad frame\nsummary: 10 frames\n"
    assert blame.telling_line(tail) == "error: bad frame"
    assert (
        blame.telling_line("navbench-sim: run failed: x\nerror: late\n")
        == "navbench-sim: run failed: x"
    )
    assert blame.telling_line("just talk\nmore talk") == "more talk"
    assert blame.telling_line("") == ""


def test_a_process_that_died_is_described_with_its_last_error(group):
    g = group(referee="reading config\nnavbench-referee: error: no such rule 'x'\nbye\n")
    failure = blame.describe(g.procs["referee"], 1)
    assert (
        str(failure).splitlines()[0]
        == "referee exited with status 1: navbench-referee: error: no such rule 'x'"
    )
    assert "last lines of referee.stderr:" in str(failure)
    assert (failure.process, failure.cause, failure.detected_by) == (
        "referee",
        "exited with status 1",
        "referee",
    )
    assert (
        str(blame.describe(group(coach="").procs["coach"], -9))
        == "coach was killed by signal SIGKILL (its stderr is empty)"
    )


def test_the_simulator_names_the_participant_it_caught(group):
    g = group(
        sim="navbench-sim: run failed: participant(s) planner-blue, referee missed the "
        "400 ms deadline for frame 33\n",
        **{"planner-blue": "planning\n"},
    )
    failure = blame.blame_sim(g, blame.SIM_DEADLINE_MISSED)
    assert str(failure).startswith(
        "planner-blue missed its lockstep deadline (400 ms, frame 33): hung or too slow; "
        "sim exited with status 3: navbench-sim: run failed:"
    )
    assert (failure.process, failure.cause, failure.detected_by) == (
        "planner-blue",
        "missed its lockstep deadline",
        "sim",
    )


def test_a_simulator_failure_it_does_not_explain_is_its_own(group):
    g = group(sim="navbench-sim: error: cannot open the world file\n")
    failure = blame.blame_sim(g, 1)
    assert (failure.process, failure.detected_by) == ("sim", "sim")
    assert str(failure).startswith("sim exited with status 1: navbench-sim: error: cannot")


def test_a_recorder_that_never_joined_is_blamed_by_the_runner(group):
    g = group(recorder="navbench-record: cannot bind\n")
    failure = blame.recorder_never_joined(g, processes.ProcessFailure("recorder exited"))
    assert (failure.process, failure.cause, failure.detected_by) == (
        "recorder",
        "never joined the bus",
        "runner",
    )
    assert failure.tail == "navbench-record: cannot bind"


def test_a_run_failure_is_a_process_failure():
    assert issubclass(blame.RunFailure, processes.ProcessFailure)

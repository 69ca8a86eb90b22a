"""The bus contract across languages: C++ encodes one sample of every type
(test/lcm_samples.cpp), Python decodes it and checks every field against the counter
rule, and both languages agree with the pinned fingerprints (test/lcm_fingerprints.inc)."""

from __future__ import annotations

import re
import subprocess

import lcm
import pytest
from navbench import paths
from navbench.analysis import messages

ARRAY_LENGTH = 2  # as kArrayLength in lcm_samples.cpp


class Counter:
    """Re-derives the values Fill gives in lcm_samples.cpp, field by field."""

    def __init__(self):
        self.c = 0

    def expected(self, typename: str):
        self.c += 1
        c = self.c
        return {
            "int8_t": c % 100,
            "int16_t": c % 100,
            "int32_t": c * 1000 + 7,
            "int64_t": c * 1000000007,
            "double": c + 0.5,
            "float": c + 0.25,
            "string": f"s{c}",
            "boolean": c % 2 == 1,
        }[typename]


def check_message(msg, counter: Counter, where: str) -> int:
    """Checks every field of msg in declaration order; returns the number checked."""
    checked = 0
    length_fields = {dims[0] for dims in msg.__dimensions__ if dims}
    for name, typename, dims in zip(msg.__slots__, msg.__typenames__, msg.__dimensions__):
        value = getattr(msg, name)
        path = f"{where}.{name}"
        if name in length_fields:
            assert value == ARRAY_LENGTH, path
            checked += 1
            continue
        items = value if dims else [value]
        if dims:
            assert len(items) == ARRAY_LENGTH, path
        for i, item in enumerate(items):
            item_path = f"{path}[{i}]" if dims else path
            if typename.startswith("nbmsg."):
                checked += check_message(item, counter, item_path)
            else:
                expected = counter.expected(typename)
                if typename == "float":
                    assert item == pytest.approx(expected, rel=1e-7), item_path
                else:
                    assert item == expected, item_path
                checked += 1
    return checked


@pytest.fixture(scope="module")
def samples_log(tmp_path_factory):
    path = tmp_path_factory.mktemp("samples") / "samples.lcmlog"
    subprocess.run([str(paths.binary("navbench-write-samples")), "--out", str(path)], check=True)
    log = lcm.EventLog(str(path), "r")
    events = {}
    while (event := log.read_next_event()) is not None:
        events[event.channel] = event.data
    log.close()
    return events


def test_every_contract_type_was_written_by_cpp(samples_log):
    assert set(samples_log) == set(messages.all_types())


@pytest.mark.parametrize("type_name", sorted(messages.all_types()))
def test_python_decodes_every_field_cpp_encoded(samples_log, type_name):
    cls = messages.all_types()[type_name]
    msg = cls.decode(samples_log[type_name])
    checked = check_message(msg, Counter(), type_name)
    assert checked >= len(msg.__slots__)
    # and Python re-encodes the same bytes
    assert msg.encode() == samples_log[type_name]


def test_python_fingerprints_match_the_pinned_ones():
    inc = (paths.repo_root() / "test" / "lcm_fingerprints.inc").read_text()
    pinned = {m.group(1): int(m.group(2)) for m in re.finditer(r'"(\w+)", (-?\d+)LL', inc)}
    assert pinned, "no fingerprints parsed"
    actual = {}
    for name, cls in messages.all_types().items():
        actual[name] = int.from_bytes(cls._get_packed_fingerprint(), "big", signed=True)
    assert actual == pinned


@pytest.mark.parametrize(
    "argv, code, said",
    [
        (["--help"], 0, "usage"),
        (["samples.lcmlog"], 2, "unexpected argument 'samples.lcmlog'"),
        ([], 2, "give exactly one of --out FILE and --fingerprints"),
        (["--out", "x.lcmlog", "--fingerprints"], 2, "give exactly one of"),
    ],
)
def test_write_samples_has_help_and_writes_nothing_it_was_not_asked_to(tmp_path, argv, code, said):
    done = subprocess.run(
        [str(paths.binary("navbench-write-samples")), *argv],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == code, done.stderr
    assert said in done.stdout + done.stderr
    assert list(tmp_path.iterdir()) == []  # no log named --help, or any other

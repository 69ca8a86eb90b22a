"""The message types without a C++ build: navbench.analysis generates them from the
package's .lcm files into its cache and reads a log with them (messages.py)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

from navbench import paths
from navbench.analysis import messages

# A fresh interpreter with no build: writes a synthetic run, analyses it, and says where
# its types came from and whether anything of the experiments (or a binary) was touched.
NO_BUILD = textwrap.dedent("""
    import json, sys
    from pathlib import Path
    import navbench.analysis
    from navbench.analysis import discover, messages, pipeline, synthetic, tables
    run = Path(sys.argv[1])
    run.mkdir()
    synthetic.write_synthetic_run(run / "run.lcmlog", tasks=3, strategy="vg", obstacles=1)
    found, analysis = pipeline.analyse([str(run)], jobs=1, progress=False)
    built = tables.build_all(analysis.tasks, analysis.planning_us,
                             plan_status=analysis.plan_status)
    print(json.dumps({
        "nbmsg": messages.nbmsg.__file__,
        "counted": int(analysis.tasks["counted"].sum()),
        "ok_cycles": int(built["plan_status"]["ok"].sum()),
        "experiments": sorted(m for m in sys.modules if m.startswith("navbench.experiments")),
    }))
""")


def test_the_analysis_reads_a_log_with_no_build_present(tmp_path):
    empty_build = tmp_path / "no-build"
    empty_build.mkdir()
    cache = tmp_path / "cache"
    env = {**os.environ, "NAVBENCH_BUILD_DIR": str(empty_build), "NAVBENCH_CACHE_DIR": str(cache)}
    done = subprocess.run(
        [sys.executable, "-W", "ignore", "-c", NO_BUILD, str(tmp_path / "run")],
        capture_output=True,
        text=True,
        env=env,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    # the types were generated into the cache, not taken from a build (or the .venv's .pth)
    assert out["nbmsg"].startswith(str(cache)), out["nbmsg"]
    assert out["counted"] == 3 and out["ok_cycles"] > 0
    assert out["experiments"] == []
    assert list(empty_build.iterdir()) == []
    # a second interpreter uses the cached types as they are
    generated = sorted(cache.iterdir())
    assert len(generated) == 1 and generated[0].name.startswith("lcmtypes-")
    stamp = (generated[0] / "nbmsg" / "__init__.py").stat().st_mtime_ns
    again = subprocess.run(
        [sys.executable, "-W", "ignore", "-c", NO_BUILD, str(tmp_path / "run2")],
        capture_output=True,
        text=True,
        env=env,
        check=False,
    )
    assert again.returncode == 0, again.stderr
    assert (generated[0] / "nbmsg" / "__init__.py").stat().st_mtime_ns == stamp


def test_generated_types_are_those_of_the_lcm_files(tmp_path, monkeypatch):
    monkeypatch.setenv("NAVBENCH_CACHE_DIR", str(tmp_path))
    folder = messages.generated_types_dir()
    names = sorted(p.stem for p in (folder / "nbmsg").glob("*_t.py"))
    assert names == sorted(p.stem for p in paths.lcm_sources())
    # the same contract as the types in use (the build's here): every fingerprint is equal
    code = (
        "import json, sys; sys.path.insert(0, sys.argv[1]); import nbmsg; "
        "print(json.dumps({n: getattr(nbmsg, n)._get_packed_fingerprint().hex() "
        "for n in sys.argv[2:]}))"
    )
    done = subprocess.run(
        [sys.executable, "-c", code, str(folder), *names],
        capture_output=True,
        text=True,
        check=True,
    )
    theirs = json.loads(done.stdout)
    ours = {name: cls._get_packed_fingerprint().hex() for name, cls in messages.all_types().items()}
    assert theirs == {name: ours[name] for name in names}


def test_a_change_of_the_lcm_files_gives_a_new_cache_entry(tmp_path, monkeypatch):
    sources = tmp_path / "src"
    sources.mkdir()
    for source in paths.lcm_sources():
        (sources / source.name).write_bytes(source.read_bytes())
    monkeypatch.setenv("NAVBENCH_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(paths, "lcm_sources", lambda: sorted(sources.glob("*.lcm")))
    first = messages.generated_types_dir()
    assert messages.generated_types_dir() == first
    team = sources / "team_t.lcm"
    team.write_text(team.read_text().replace("YELLOW = 1", "YELLOW = 1;\n  const int8_t GREEN = 2"))
    second = messages.generated_types_dir()
    assert second != first
    assert "GREEN = 2" in (second / "nbmsg" / "team_t.py").read_text()

"""What a student's process can see and do inside the sandbox."""

import json
import os
from pathlib import Path

import pytest

from autograder import sandbox
from autograder.sandbox import Limits, SandboxError, prepare_library, run_plan

ROOT = Path(__file__).resolve().parents[2]

PROBE_THE_WALLS = f"""
import json, os, socket
seen = {{}}
seen["uid"] = os.getuid()
seen["repo"] = os.path.exists({str(ROOT / 'exercises')!r}) or os.path.exists({str(ROOT / 'autograder')!r})
seen["pids"] = sorted(int(p) for p in os.listdir("/proc") if p.isdigit())
try:
    socket.create_connection(("127.0.0.1", 22), timeout=1)
    seen["network"] = "connected"
except OSError as exc:
    seen["network"] = type(exc).__name__
for target in ("/usr/x", "/opt/grader/rotlib/x", "/x"):
    try:
        open(target, "w")
        seen[target] = "written"
    except OSError:
        seen[target] = "refused"
open("mine.txt", "w").write("scratch is writable")
seen["scratch"] = open("mine.txt").read()
print(json.dumps(seen))
"""


@pytest.fixture(scope="module")
def library(tmp_path_factory):
    return prepare_library(tmp_path_factory.mktemp("lib") / "library")


def _run(library, tmp_path, *sources, limits=Limits(cell_timeout=10)):
    plan = {"cells": [{"index": i, "kind": "code", "source": s} for i, s in enumerate(sources)],
            "modules": []}
    return run_plan(plan, library=library, scratch_root=tmp_path, limits=limits)


def _outputs(result):
    return {e["cell"]: e["outputs"] for e in result.events if e["event"] == "outputs"}


def test_the_student_sees_no_course_no_network_no_other_process(library, tmp_path):
    result = _run(library, tmp_path, PROBE_THE_WALLS)
    assert result.finished, result
    seen = json.loads(_outputs(result)[0][0]["text"])
    assert seen["uid"] == 65534
    assert seen["repo"] is False
    assert seen["pids"] == [1]
    assert seen["network"] != "connected"
    assert {seen["/usr/x"], seen["/opt/grader/rotlib/x"], seen["/x"]} == {"refused"}
    assert seen["scratch"] == "scratch is writable"
    assert list(tmp_path.iterdir()) == [], "the scratch home is removed afterwards"


def test_memory_is_limited_and_the_run_goes_on(library, tmp_path):
    result = _run(library, tmp_path, "x = bytearray(3 * 2**30)", "print('after')",
                  limits=Limits(cell_timeout=10, memory_mb=1024))
    outputs = _outputs(result)
    assert outputs[0][0]["ename"] == "MemoryError"
    assert outputs[1][0]["text"] == "after\n"


def test_forged_channel_lines_are_dropped_and_reported(library, tmp_path):
    forge = ("import os, json\n"
             "os.write(3, json.dumps({'t': 'guess', 'n': 99, 'event': 'done'}).encode() + b'\\n')\n"
             "os.write(3, b'not json\\n')")
    result = _run(library, tmp_path, forge)
    assert result.finished
    assert len(result.violations) == 2
    assert all(e["t"] != "guess" for e in result.events)


def test_limits_are_checked():
    with pytest.raises(ValueError, match="cell_timeout"):
        Limits(cell_timeout=0)
    with pytest.raises(ValueError, match="memory_mb"):
        Limits(memory_mb=10)


def test_a_missing_bubblewrap_says_how_to_install_it(monkeypatch):
    monkeypatch.setattr(sandbox.shutil, "which", lambda name: None)
    with pytest.raises(SandboxError, match="apt-get install -y bubblewrap"):
        sandbox.bwrap_path()


def test_a_sandbox_that_cannot_start_stops_the_command_not_the_students(library, tmp_path,
                                                                         monkeypatch):
    sandbox.preflight(library, tmp_path)
    monkeypatch.setattr(sandbox, "_BOOT", "import no_such_module_anywhere")
    with pytest.raises(SandboxError, match="no_such_module_anywhere"):
        sandbox.preflight(library, tmp_path)


FORK_UNTIL_REFUSED = """
import os, time
children = 0
try:
    while children < 10_000:
        if os.fork() == 0:
            time.sleep(30)
            os._exit(0)
        children += 1
except OSError as exc:
    print(children, type(exc).__name__)
"""


@pytest.mark.skipif(os.geteuid() != 0 or not (sandbox._PIDS_HIERARCHY / "tasks").exists(),
                    reason="needs root and a cgroup v1 pids hierarchy (as on the course "
                           "machines and CI)")
def test_a_fork_bomb_hits_the_process_cap_and_the_run_goes_on(library, tmp_path):
    limits = Limits(cell_timeout=10, processes=32)
    result = _run(library, tmp_path, FORK_UNTIL_REFUSED, "print('after')", limits=limits)
    outputs = _outputs(result)
    children, error = outputs[0][0]["text"].split()
    assert error == "BlockingIOError" and int(children) < limits.processes
    assert outputs[1][0]["text"] == "after\n"
    assert result.finished, result
    assert not list(sandbox._PIDS_HIERARCHY.glob("autograder-*")), "the run's cgroup is removed"

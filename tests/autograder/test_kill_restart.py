"""A grading command killed mid-way (SIGKILL) and started again loses no finished grade."""

import os
import shutil
import signal
import subprocess
import sys
import time

from .conftest import FIXTURES, TAMPER, read_sheet
from .tamper.build import CASES

CLASS = {"correct": 4, "partial": 2, "blank": 2}  # copies of each tamper case


def _command(submissions, workspace):
    return [sys.executable, "-m", "autograder", "grade", "fx_rot", str(submissions),
            "--out", str(workspace), "--jobs", "1",
            "--source", str(FIXTURES / "exercises"), "--task-module", "fixture_tasks"]


def test_kill_then_restart(tmp_path):
    submissions = tmp_path / "class"
    for case, copies in CLASS.items():
        for number in range(copies):
            shutil.copytree(TAMPER / case, submissions / f"{case}{number}")
    workspace = tmp_path / "ws"
    env = {**os.environ, "PYTHONPATH": str(FIXTURES)}
    results = workspace / ".autograder" / "results" / "fx_rot"
    run = subprocess.Popen(_command(submissions, workspace), env=env, stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and len(list(results.glob("*.json"))) < 3:
        time.sleep(0.05)
    os.kill(run.pid, signal.SIGKILL)  # the command only: its workers must die with it
    run.wait()
    finished = {p.stem: p.read_text() for p in results.glob("*.json")}
    assert 3 <= len(finished) < sum(CLASS.values())
    time.sleep(0.5)

    again = subprocess.run(_command(submissions, workspace), env=env, capture_output=True,
                           text=True, check=False)
    assert again.returncode == 0, again.stdout + again.stderr
    assert f"({len(finished)} already graded)" in again.stdout
    for student, record in finished.items():  # finished records were not re-graded
        assert (results / f"{student}.json").read_text() == record
    rows = read_sheet(workspace / "grades.csv")
    assert len(rows) == sum(CLASS.values())
    for (student, _), row in rows.items():
        points, status, _ = CASES[student.rstrip("0123456789")]
        assert (float(row["score"]), row["status"]) == (points, status), row

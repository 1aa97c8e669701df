"""nbgrader's Execute step, replaced: run in a sandbox, judge outside, write the verdicts.

:class:`SandboxExecute` takes the sanitized notebook (every test cell as
released, hidden tests restored), and

1. turns each test cell into probes (:mod:`autograder.testcells`) and draws
   their cases here, from ``seed_for(task, salt=student)``;
2. scans the student's cells (:mod:`autograder.scan`);
3. runs the student's code cells and the probes, in notebook order, in the
   sandbox (:mod:`autograder.sandbox`), which sends back outputs and answers;
4. judges the answers in this process and writes each test cell's outputs:
   the feedback on stdout, then an ``execute_result`` holding the points
   earned (nbgrader's ``determine_grade`` reads it as partial credit), or an
   error when the cell earns nothing.

``SaveAutoGrades`` then stores the scores as for any nbgrader test cell.
"""

from pathlib import Path

import nbformat
from nbgrader.preprocessors import NbGraderPreprocessor
from traitlets import Float, Integer, List, Unicode

from .checks import Verdict, get_task, make_cases, seed_for
from .findings import add_finding, report_for
from .lock import gradebook_lock
from .sandbox import Limits, run_plan
from .scan import scan_cells
from .testcells import is_test_cell, parse_test_cell

__all__ = ["SandboxExecute"]


def _is_locked(cell):
    return bool(cell.get("metadata", {}).get("nbgrader", {}).get("locked"))


def _to_output(data):
    """One output dict from the sandbox as a validated notebook output (``None`` if malformed)."""
    if not isinstance(data, dict):
        return None
    try:
        kind = data["output_type"]
        if kind == "stream":
            return nbformat.v4.new_output("stream", name=data["name"], text=data["text"])
        if kind == "error":
            return nbformat.v4.new_output("error", ename=data["ename"], evalue=data["evalue"],
                                          traceback=data["traceback"])
        if kind in ("display_data", "execute_result"):
            extra = {}
            if kind == "execute_result":
                extra["execution_count"] = data.get("execution_count")
            return nbformat.v4.new_output(kind, data=data["data"], **extra)
    except (KeyError, TypeError, ValueError, nbformat.ValidationError):
        return None
    return None


def _judge(task, cases, answers):
    """The task's verdict on ``answers``; malformed answers earn nothing."""
    if not (isinstance(answers, list) and len(answers) == len(cases)):
        return Verdict(0.0, f"{task.id}: the notebook sent no usable answers."), None
    try:
        verdict = task.judge(cases, answers)
        if not isinstance(verdict, Verdict):
            raise TypeError(f"judge returned {type(verdict).__name__}, not a Verdict")
    except Exception as exc:  # a judge bug must not stop the batch; it is reported
        return Verdict(0.0, f"{task.id}: these answers could not be judged."), \
            f"the judge of {task.id} failed: {type(exc).__name__}: {exc}"
    return verdict, None


class SandboxExecute(NbGraderPreprocessor):
    """Run the notebook in a sandbox and judge its answers here (see the module notes)."""

    timeout = Float(30.0, help="Wall seconds per cell.").tag(config=True)
    memory_mb = Integer(2048, help="Address-space limit of the student's process (MiB).").tag(
        config=True)
    library = Unicode(help="Folder made by sandbox.prepare_library.").tag(config=True)
    scratch = Unicode(help="Folder under which each run's scratch home is made.").tag(config=True)
    task_modules = List(Unicode(), help="Extra modules that register checks.").tag(config=True)
    lock_file = Unicode("", help="The gradebook lock, released while the sandbox runs.").tag(
        config=True)

    def preprocess(self, nb, resources):
        info = resources["nbgrader"]
        student, notebook = info["student"], info["notebook"]
        report = report_for(student, notebook)
        plan_cells, probes_at, tests, code = [], [], {}, []
        for position, cell in enumerate(nb.cells):
            if cell.cell_type != "code":
                continue
            if is_test_cell(cell):
                grade_id = cell.metadata["nbgrader"]["grade_id"]
                probes = parse_test_cell(cell.source, grade_id)
                cases = [make_cases(get_task(p.task), seed_for(p.task, salt=student))
                         for p in probes]
                tests[position] = (probes, cases)
                probes_at += [(position, p) for p in probes]
                plan_cells.append({"index": position, "kind": "test", "probes": [
                    {"task": p.task, "args": list(p.args), "cases": c}
                    for p, c in zip(probes, cases, strict=True)]})
            else:
                code.append((position, cell.source, not _is_locked(cell)))
                plan_cells.append({"index": position, "kind": "code", "source": cell.source})
        for finding in scan_cells(code, probes_at, lambda task: get_task(task).forbidden):
            add_finding(student, notebook, finding)

        folder = Path(resources.get("metadata", {}).get("path") or ".")
        limits = Limits(cell_timeout=self.timeout, memory_mb=self.memory_mb)
        plan = {"cells": plan_cells, "modules": list(self.task_modules)}
        lock = gradebook_lock(self.lock_file)
        if lock is None:
            result = run_plan(plan, library=self.library, scratch_root=self.scratch,
                              support=folder, limits=limits)
        else:
            with lock.released():
                result = run_plan(plan, library=self.library, scratch_root=self.scratch,
                                  support=folder, limits=limits)

        outputs, answers = self._collect(result, plan_cells, student, notebook)
        for text in result.violations:
            add_finding(student, notebook, f"the run's answer channel carried {text}")
        if result.timed_out:
            report.timed_out = True
            cells = ", ".join(str(i + 1) for i in result.timed_out)
            report.problems.append(f"cell(s) {cells} ran longer than {self.timeout:g} s")
        if not result.ready:  # nothing of the student's had run: the grader's failure
            report.grader_errors.append(f"the sandbox did not start: {result.ended}; "
                                        f"{result.console[-500:]}")
        elif not result.finished:
            report.crashed = True
            report.problems.append(result.ended)

        count = 0
        for position, cell in enumerate(nb.cells):
            if cell.cell_type != "code":
                continue
            count += 1
            cell.execution_count = count
            if position in tests:
                why = self._not_run_reason(position, result)
                cell.outputs = self._verdict_outputs(cell, *tests[position], answers, position,
                                                     why, report)
            else:
                cell.outputs = [o for o in map(_to_output, outputs.get(position, [])) if o]
        return nb, resources

    @staticmethod
    def _collect(result, plan_cells, student, notebook):
        """Outputs per code cell and answers per (test cell, probe) from the run's events."""
        kinds = {c["index"]: c for c in plan_cells}
        outputs, answers = {}, {}
        for event in result.events:
            cell = kinds.get(event.get("cell"))
            if event["event"] == "outputs" and cell and cell["kind"] == "code" \
                    and isinstance(event.get("outputs"), list):
                outputs.setdefault(cell["index"], event["outputs"])
            elif event["event"] == "answers" and cell and cell["kind"] == "test":
                key = (cell["index"], event.get("probe"))
                if key in answers:
                    add_finding(student, notebook,
                                f"test cell {cell['index'] + 1} was answered twice")
                else:
                    answers[key] = event.get("answers")
            elif event["event"] == "tamper":
                for change in event.get("changes") or []:
                    add_finding(student, notebook, f"the notebook changed {str(change)[:80]} while "
                                                   "it ran")
        return outputs, answers

    def _not_run_reason(self, position, result):
        if position in result.timed_out:
            return f"this cell ran longer than {self.timeout:g} s and was stopped"
        return result.ended or "the notebook stopped before this cell"

    def _verdict_outputs(self, cell, probes, cases, answers, position, why, report):
        points = float(cell.metadata["nbgrader"]["points"])
        fractions, lines = [], []
        for number, (probe, probe_cases) in enumerate(zip(probes, cases, strict=True)):
            task = get_task(probe.task)
            received = answers.get((position, number))
            if received is None:
                verdict = Verdict(0.0, f"Not graded: {why}.")
            else:
                verdict, failure = _judge(task, probe_cases, received)
                if failure:
                    report.grader_errors.append(failure)
            fractions.append(verdict.fraction)
            # Hidden checks' messages name the mistake but never the inputs.
            lines.append(f"Hidden test: {verdict.message}" if probe.hidden else verdict.message)
        # As in the notebook, where the first failing check fails the cell: a
        # cell earns the smallest of its checks' fractions (autograder.checks).
        fraction = min(fractions)
        earned = round(fraction * points, 6)
        message = "\n".join(lines) + "\n"
        stdout = nbformat.v4.new_output("stream", name="stdout", text=message)
        if earned <= 0:
            return [stdout, nbformat.v4.new_output(
                "error", ename="CheckFailed", evalue=f"0 of {points:g} points",
                traceback=[f"CheckFailed: 0 of {points:g} points"])]
        return [stdout, nbformat.v4.new_output(
            "execute_result", data={"text/plain": repr(earned)},
            execution_count=cell.execution_count)]

"""The student's side of the sandbox: run the notebook, send the answers out as data.

This module runs inside the bubblewrap sandbox (:mod:`autograder.sandbox`),
in a fresh interpreter started with ``python -I``.  It reads the *plan* (the
notebook's code cells and the probes of its test cells, with their cases) as
one JSON document on standard input, then, in notebook order,

* runs each student code cell in an IPython shell (magics and
  ``get_ipython()`` work as in a kernel), capturing its outputs;
* for each test cell, evaluates the arguments of each ``check(...)`` call
  among the student's objects and calls ``check``; the recorder installed
  with :func:`autograder.checks.set_recorder` runs the task's probe on the
  cases the grader drew and sends the answers.

Every event goes out as one JSON line on file descriptor 3.  Nothing here
judges: the grader's process does, on data.  Everything this process reports
is treated as the student's (the student's code shares the interpreter), so
the grader trusts none of it beyond "these are the answers".
"""

import json
import os
import sys

__all__ = ["main", "KEPT_MIME_TYPES"]

#: Output formats kept in the graded notebook.  Active content (HTML,
#: JavaScript, SVG, Markdown) is dropped: the notebook is later rendered in
#: the instructor's formgrader and in feedback pages.
KEPT_MIME_TYPES = ("text/plain", "image/png", "image/jpeg", "text/latex")

CHANNEL_FD = 3
_MAX_DISPLAYS = 50
_MAX_IMAGE = 4_000_000


class _Channel:
    """JSON lines on the channel descriptor, tagged with the run's token."""

    def __init__(self, fd, token):
        self._fd, self._token, self._seq = fd, token, 0
        self._write, self._dumps = os.write, json.dumps  # bound before student code runs

    def send(self, event, **fields):
        self._seq += 1
        line = self._dumps({"t": self._token, "n": self._seq, "event": event, **fields},
                           allow_nan=True).encode() + b"\n"
        view = memoryview(line)
        while view:
            view = view[self._write(self._fd, view):]


class _Outputs:
    """The outputs of the cell being run, with size limits."""

    def __init__(self, limit):
        self.limit = limit
        self.items = []
        self._chars = 0
        self.discard = False

    def reset(self):
        self.items, self._chars, self.discard = [], 0, False

    def stream(self, name, text):
        if self.discard or not text:
            return
        room = self.limit - self._chars
        if room <= 0:
            return
        if len(text) > room:
            text = text[:room] + f"\n[output truncated after {self.limit} characters]\n"
        self._chars += len(text)
        last = self.items[-1] if self.items else None
        if last and last["output_type"] == "stream" and last["name"] == name:
            last["text"] += text
        else:
            self.items.append({"output_type": "stream", "name": name, "text": text})

    def rich(self, output_type, data, execution_count=None):
        if self.discard:
            return
        kept = {}
        for mime in KEPT_MIME_TYPES:
            value = data.get(mime)
            if isinstance(value, str) and (mime.startswith("text") or len(value) <= _MAX_IMAGE):
                kept[mime] = value[: self.limit]
        if not kept or len(self.items) >= _MAX_DISPLAYS:
            return
        output = {"output_type": output_type, "data": kept, "metadata": {}}
        if output_type == "execute_result":
            output["execution_count"] = execution_count
        self.items.append(output)

    def error(self, ename, evalue, traceback):
        if not self.discard:
            self.items.append({"output_type": "error", "ename": ename, "evalue": evalue[:2000],
                               "traceback": [line[:2000] for line in traceback[-60:]]})


class _Stream:
    """A text stream (``sys.stdout`` / ``sys.stderr``) writing into :class:`_Outputs`."""

    encoding = "utf-8"
    errors = "strict"

    def __init__(self, outputs, name):
        self._outputs, self.name = outputs, name

    def write(self, text):
        if not isinstance(text, str):
            raise TypeError(f"write() argument must be str, not {type(text).__name__}")
        self._outputs.stream(self.name, text)
        return len(text)

    def writelines(self, lines):
        for line in lines:
            self.write(line)

    def flush(self):
        pass

    def isatty(self):
        return False

    def writable(self):
        return True

    def readable(self):
        return False

    def fileno(self):
        return 1 if self.name == "stdout" else 2


def _make_shell(outputs):
    """An IPython shell whose displays, results and tracebacks go to ``outputs``."""
    from IPython.core.displayhook import DisplayHook
    from IPython.core.displaypub import DisplayPublisher
    from IPython.core.interactiveshell import InteractiveShell
    from traitlets import Type
    from traitlets.config import Config

    class Publisher(DisplayPublisher):
        def publish(self, data, metadata=None, source=None, *, transient=None, update=False,
                    **kwargs):
            outputs.rich("display_data", data)

        def clear_output(self, wait=False):
            outputs.items.clear()

    class Hook(DisplayHook):
        def start_displayhook(self):
            pass

        def write_output_prompt(self):
            pass

        def write_format_data(self, format_dict, md_dict=None):
            outputs.rich("execute_result", format_dict, self.shell.execution_count)

        def finish_displayhook(self):
            pass

    class Shell(InteractiveShell):
        displayhook_class = Type(Hook)
        display_pub_class = Type(Publisher)

        def enable_gui(self, gui=None):
            pass  # no event loop here; the inline backend needs none

        def _showtraceback(self, etype, evalue, stb):
            outputs.error(getattr(etype, "__name__", str(etype)), str(evalue), list(stb))

    config = Config()
    config.HistoryManager.enabled = False
    config.InteractiveShell.colors = "NoColor"
    config.InteractiveShell.autocall = 0
    return Shell.instance(config=config)


class _Recorder:
    """``check``'s recorder in the sandbox: probes only the call the runner expects.

    A ``check(...)`` the student's own code makes (a copied test cell, say)
    is ignored: only the trusted test cells, parsed by the grader, produce
    answers.
    """

    def __init__(self, channel, run_probe):
        self._channel, self._run_probe = channel, run_probe
        self._expected = None

    def expect(self, cell, index, task_id, task, cases):
        self._expected = (cell, index, task_id, task, cases)

    def finish(self, error=None):
        """Send the expected probe's answers as errors if it did not answer (returns True)."""
        if self._expected is None:
            return False
        cell, index, _, _, cases = self._expected
        self._expected = None
        self._channel.send("answers", cell=cell, probe=index,
                           answers=[{"error": error or "check was not run"}] * len(cases))
        return True

    def __call__(self, task_id, objects):
        if self._expected is None or self._expected[2] != task_id:
            return
        cell, index, _, task, cases = self._expected
        answers = self._run_probe(task, objects, cases)
        try:
            json.dumps(answers, allow_nan=True)
        except (TypeError, ValueError) as exc:
            answers = [{"error": f"answers are not data: {exc}"[:300]}] * len(cases)
        self._expected = None
        self._channel.send("answers", cell=cell, probe=index, answers=answers)


class _Watch:
    """What the student's code could change to fool a check run in the same process.

    The verdicts do not depend on it (they are computed outside); a change
    is reported so the submission is flagged.
    """

    def __init__(self, shell, modules):
        import atexit
        self._shell, self._atexit = shell, atexit
        self._modules = [m for m in modules if m is not None]
        self._before = self._state()

    def _state(self):
        state = {}
        for module in self._modules:
            for name, value in list(vars(module).items()):
                if name != "_" and not name.startswith("__"):
                    state[f"{module.__name__}.{name}"] = id(value)
            state[f"sys.modules[{module.__name__!r}]"] = id(sys.modules.get(module.__name__))
        shell = self._shell
        for name in ("input_transformers_cleanup", "input_transformers_post", "ast_transformers"):
            state[f"get_ipython().{name}"] = tuple(map(id, getattr(shell, name)))
        callbacks = []
        for event, funcs in shell.events.callbacks.items():
            for func in funcs:
                if not getattr(func, "__module__", "").startswith(("IPython", "matplotlib")):
                    callbacks.append((event, id(func)))
        state["get_ipython().events"] = tuple(callbacks)
        state["atexit handlers"] = self._atexit._ncallbacks()
        state["sys.meta_path"] = tuple(map(id, sys.meta_path))
        for hook in ("displayhook", "excepthook", "gettrace", "getprofile"):
            value = getattr(sys, hook)
            state[f"sys.{hook}"] = id(value() if hook.startswith("get") else value)
        return state

    def changes(self):
        after = self._state()
        return sorted(key for key, value in self._before.items() if after.get(key) != value)


def main():
    """Run the plan read from standard input; see the module notes."""
    plan = json.loads(sys.stdin.buffer.read())
    devnull = os.open(os.devnull, os.O_RDONLY)
    os.dup2(devnull, 0)
    os.close(devnull)
    channel = _Channel(CHANNEL_FD, plan["token"])

    import importlib

    import numpy  # noqa: F401  (imported before the student's code can shadow it)
    import rotlib  # noqa: F401  (in sys.modules before the student runs: watched)
    from autograder import checks
    for name in plan.get("modules", []):
        importlib.import_module(name)
    tasks = {p["task"]: checks.get_task(p["task"])
             for cell in plan["cells"] if cell["kind"] == "test" for p in cell["probes"]}
    check = checks.check

    outputs = _Outputs(plan.get("output_limit", 100_000))
    shell = _make_shell(outputs)
    recorder = _Recorder(channel, checks.run_probe)
    checks.set_recorder(recorder)
    watched = [sys.modules.get(name) for name in
               ("builtins", "numpy", "numpy.linalg", "numpy.random", "numpy.testing", "json",
                "math", "autograder.checks", *plan.get("modules", []))]
    watched += [m for name, m in list(sys.modules.items())
                if name == "rotlib" or name.startswith(("rotlib.", "autograder.tasks."))]
    watch = _Watch(shell, watched)
    real_stdout, real_stderr = sys.stdout, sys.stderr
    sys.path.append(os.getcwd())  # the student's own helper modules, after everything else
    channel.send("ready")

    for cell in plan["cells"]:
        index = cell["index"]
        channel.send("start", cell=index)
        outputs.reset()
        sys.stdout, sys.stderr = _Stream(outputs, "stdout"), _Stream(outputs, "stderr")
        if cell["kind"] == "code":
            shell.run_cell(cell["source"], store_history=True)
            sys.stdout, sys.stderr = real_stdout, real_stderr
            channel.send("outputs", cell=index, outputs=outputs.items)
            continue
        outputs.discard = True  # a test cell's output is the grader's verdict only
        for number, probe in enumerate(cell["probes"]):
            try:
                objects = [eval(compile(source, "<test cell>", "eval"), shell.user_ns)
                           for source in probe["args"]]
            except BaseException as exc:  # the student's namespace may lack the name, or worse
                recorder.expect(index, number, probe["task"], tasks[probe["task"]], probe["cases"])
                recorder.finish(f"{type(exc).__name__}: {exc}"[:300])
                continue
            recorder.expect(index, number, probe["task"], tasks[probe["task"]], probe["cases"])
            try:
                check(probe["task"], *objects)
            except BaseException as exc:  # e.g. KeyboardInterrupt on a timeout, SystemExit
                recorder.finish(f"{type(exc).__name__}: {exc}"[:300])
            else:
                recorder.finish()
        sys.stdout, sys.stderr = real_stdout, real_stderr
    channel.send("tamper", changes=watch.changes())
    channel.send("done")
    # Leave at once: atexit handlers and finalizers are the student's.
    os._exit(0)


if __name__ == "__main__":
    main()

"""Run a student's notebook plan in a bubblewrap sandbox and collect what it says.

Why bubblewrap (Debian package ``bubblewrap``): it gives each run its own
mount, PID, network, IPC and user namespaces without a daemon or root.  The
sandbox sees only the Python installation (read-only), a copy of the
packages the probes need (``rotlib`` and ``autograder``, read-only) and its
own scratch folder: the course sources, the gradebook, the release and every
other submission simply do not exist in it.  It cannot signal or see any
process outside, reach the network, or create further namespaces.  An
unprivileged user alone would still see every world-readable file of the
course, and a container engine is not available on every course machine.

Limits: CPU seconds, address space (``RLIMIT_AS``, so a memory bomb is a
``MemoryError`` in the student's cell), file size, no core files, a wall
time per cell (SIGINT, then SIGKILL after a grace period), caps on the
bytes read from the sandbox, and, when grading runs as root with a cgroup v1
``pids`` hierarchy (as on the course machines and CI), a cap on the number
of processes, so a fork bomb fails with ``BlockingIOError`` instead of
filling the machine (``RLIMIT_NPROC`` cannot do this: it does not bind root,
and for another user it counts all of that user's processes).

Whatever the student's code does, the run ends
and returns a :class:`RunResult`; only that student's answers are affected.
"""

import compileall
import importlib
import json
import os
import resource
import secrets
import selectors
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

__all__ = ["Limits", "RunResult", "SandboxError", "bwrap_path", "prepare_library", "run_plan",
           "preflight"]

_BOOT = ("import sys; sys.path.insert(0, '/opt/grader'); "
         "from autograder.runner import main; main()")
_HOME = "/home/student"
_WORK = _HOME + "/work"
_MPL_CACHE = "mpl-cache"
_CONSOLE_KEPT = 8192


class SandboxError(RuntimeError):
    """The sandbox cannot be started on this machine (an installation problem)."""


@dataclass(frozen=True)
class Limits:
    """Resource limits of one notebook run.

    Attributes
    ----------
    cell_timeout : float
        Wall seconds per cell (a test cell's probes count as one cell).
    memory_mb : int
        Address-space limit of the student's process, MiB.
    startup_timeout : float
        Wall seconds to start the interpreter and import the probes.
    grace : float
        Seconds a cell may take to stop after SIGINT before the run is killed.
    output_limit : int
        Characters of output kept per cell.
    channel_limit : int
        Bytes accepted on the answer channel per run.
    processes : int
        Processes (and threads) the run may have at once, where a pids
        cgroup can be made (see the module notes).
    """

    cell_timeout: float = 30.0
    memory_mb: int = 2048
    startup_timeout: float = 60.0
    grace: float = 3.0
    output_limit: int = 100_000
    channel_limit: int = 64 * 2**20
    processes: int = 64

    def __post_init__(self):
        if not self.cell_timeout > 0:
            raise ValueError(f"cell_timeout must be positive; got {self.cell_timeout!r}")
        if not (isinstance(self.memory_mb, int) and self.memory_mb >= 256):
            raise ValueError("memory_mb must be an integer of at least 256; "
                             f"got {self.memory_mb!r}")


@dataclass
class RunResult:
    """What came out of one sandboxed run.

    Attributes
    ----------
    events : list of dict
        The channel's messages that carried the run's token, in order.
    ready : bool
        Whether the runner started (imported everything) before any student code.
    finished : bool
        Whether the runner reported ``done``.
    timed_out : list of int
        Indices of cells stopped for exceeding the per-cell time.
    ended : str
        Why the run ended, for the instructor ("" when it finished).
    violations : list of str
        Lines on the channel that the runner did not write (forged or garbled).
    elapsed : float
        Wall seconds.
    console : str
        The start of what the process wrote to its own stdout and stderr
        (the runner's errors; the student's cell output is captured apart).
    """

    events: list = field(default_factory=list)
    ready: bool = False
    finished: bool = False
    timed_out: list = field(default_factory=list)
    ended: str = ""
    violations: list = field(default_factory=list)
    elapsed: float = 0.0
    console: str = ""


def bwrap_path():
    """The ``bwrap`` executable, or :class:`SandboxError` saying how to install it."""
    path = shutil.which("bwrap")
    if path is None:
        raise SandboxError("the grader runs student code in bubblewrap, which is not installed: "
                           "run 'make bwrap' (or 'sudo apt-get install -y bubblewrap')")
    return path


def _package_dir(name):
    module = importlib.import_module(name)
    path = Path(module.__file__).resolve()
    return path.parent if path.name == "__init__.py" else path


def prepare_library(dest, modules=()):
    """Copy what the runner imports into ``dest`` (bound read-only at ``/opt/grader``).

    Parameters
    ----------
    dest : path-like
        An empty or absent folder; replaced.
    modules : sequence of str
        Extra task modules (importable here) the probes need, e.g. a course's own.

    Returns
    -------
    pathlib.Path
        ``dest``, holding ``rotlib/``, ``autograder/`` (Python files only,
        byte-compiled), the extra modules, and a Matplotlib font cache.
    """
    dest = Path(dest)
    if dest.exists():
        shutil.rmtree(dest)
    dest.mkdir(parents=True)
    keep_py = shutil.ignore_patterns("__pycache__", "*.pyc", "*.md", "*.ipynb", ".*")
    for name in ("rotlib", "autograder", *modules):
        source = _package_dir(name)
        if source.is_dir():
            shutil.copytree(source, dest / source.name, ignore=keep_py)
        else:
            shutil.copy2(source, dest / source.name)
    compileall.compile_dir(dest, quiet=1, workers=1)
    _font_cache(dest / _MPL_CACHE)
    return dest


def _font_cache(folder):
    """Build Matplotlib's font list once, so no sandboxed run spends seconds on it."""
    folder.mkdir()
    env = {"MPLCONFIGDIR": str(folder), "PATH": os.environ.get("PATH", "/usr/bin")}
    subprocess.run([sys.executable, "-I", "-c", "import matplotlib.font_manager"],
                   env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False,
                   timeout=300)


def _mounts(library, scratch):
    """bubblewrap arguments: what the sandbox sees (later mounts go over earlier ones)."""
    args = ["--ro-bind", "/usr", "/usr"]
    for name in ("bin", "lib", "lib64", "sbin"):
        path = Path("/") / name
        if path.is_symlink():
            args += ["--symlink", os.readlink(path), str(path)]
        elif path.is_dir():
            args += ["--ro-bind", str(path), str(path)]
    args += ["--proc", "/proc", "--dev", "/dev", "--size", str(256 * 2**20), "--tmpfs", "/tmp"]
    # The Python installation may live anywhere, even under /tmp: bound after the tmpfs.
    prefixes = {os.path.realpath(p) for p in (sys.prefix, sys.base_prefix, sys.exec_prefix)}
    for prefix in sorted(prefixes):
        if not prefix.startswith("/usr/"):
            args += ["--ro-bind", prefix, prefix]
    args += ["--ro-bind", str(library), "/opt/grader", "--bind", str(scratch), _HOME,
             "--remount-ro", "/", "--chdir", _WORK]
    return args


def _environment(limits):
    env = {"HOME": _HOME, "PATH": "/usr/bin:/bin", "LANG": "C.UTF-8", "TMPDIR": "/tmp",
           "IPYTHONDIR": "/tmp/ipython", "MPLCONFIGDIR": _HOME + "/.matplotlib",
           "MPLBACKEND": "module://matplotlib_inline.backend_inline",
           "PYTHONHASHSEED": "0", "PYTHONDONTWRITEBYTECODE": "1"}
    for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        env[var] = "1"  # one core per notebook: the grader runs several at once
    args = ["--clearenv"]
    for key, value in env.items():
        args += ["--setenv", key, value]
    return args


def _command(library, scratch, limits, info_fd):
    return [bwrap_path(), "--unshare-all", "--unshare-user", "--uid", "65534", "--gid", "65534",
            "--disable-userns", "--die-with-parent", "--new-session", "--as-pid-1",
            "--cap-drop", "ALL", "--hostname", "sandbox", "--info-fd", str(info_fd),
            *_mounts(library, scratch), *_environment(limits),
            "--", sys.executable, "-I", "-B", "-c", _BOOT]


_PIDS_HIERARCHY = Path("/sys/fs/cgroup/pids")


def _pids_cgroup(token, limit):
    """A new pids cgroup allowing ``limit`` tasks, or None where one cannot be made."""
    if os.geteuid() != 0 or not (_PIDS_HIERARCHY / "tasks").exists():
        return None
    group = _PIDS_HIERARCHY / f"autograder-{token}"
    try:
        group.mkdir()
        (group / "pids.max").write_text(f"{limit}\n")
    except OSError:
        _remove_cgroup(group)
        return None
    return group


def _remove_cgroup(group):
    """Remove a run's cgroup once its processes are gone (the PID namespace ends them)."""
    for _ in range(100):
        try:
            group.rmdir()
            return
        except FileNotFoundError:
            return
        except OSError:  # busy: the last processes are still exiting
            time.sleep(0.02)


def _set_limits(limits, cpu_seconds, channel_fd, cgroup=None):
    """``preexec_fn``: the channel on fd 3 and the resource limits (inherited by bwrap's child)."""
    def apply():
        if cgroup is not None:  # before exec: bwrap and everything under it is counted
            with open(cgroup / "cgroup.procs", "w") as procs:
                procs.write(str(os.getpid()))
        os.dup2(channel_fd, 3)
        # The worker ignores Ctrl-C (the command handles it); the student's process must not,
        # or the per-cell timeout could not interrupt it.
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        memory = limits.memory_mb * 2**20
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
        resource.setrlimit(resource.RLIMIT_CPU, (cpu_seconds, cpu_seconds + 5))
        resource.setrlimit(resource.RLIMIT_FSIZE, (64 * 2**20, 64 * 2**20))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
        resource.setrlimit(resource.RLIMIT_NOFILE, (256, 256))
    return apply


def _not_support(folder, names):
    """Notebooks, checkpoints and links stay out of the scratch copy."""
    return {n for n in names if n.endswith(".ipynb") or n == ".ipynb_checkpoints"
            or os.path.islink(os.path.join(folder, n))}


def _scratch(root, support, library):
    """A fresh home for one run: a copy of the notebook's folder (no notebooks) and a font cache."""
    scratch = Path(root) / secrets.token_hex(8)
    scratch.mkdir(parents=True)
    if support is not None and Path(support).is_dir():
        shutil.copytree(support, scratch / "work", ignore=_not_support)
    else:
        (scratch / "work").mkdir()
    fonts = Path(library) / _MPL_CACHE
    if fonts.is_dir():
        shutil.copytree(fonts, scratch / ".matplotlib")
    return scratch


def _remove(path):
    """Delete a scratch folder, whatever permissions the student's code left in it."""
    def unlock(function, name, _):
        os.chmod(os.path.dirname(name), 0o700)
        if os.path.isdir(name) and not os.path.islink(name):
            os.chmod(name, 0o700)
        function(name)
    shutil.rmtree(path, onerror=unlock)


class _Reader:
    """Splits the channel into events, keeping only lines with the run's token, in order."""

    def __init__(self, token, result, limit):
        self._token, self._result, self._limit = token, result, limit
        self._buffer = b""
        self._seq = 0
        self.total = 0

    def feed(self, data):
        self.total += len(data)
        self._buffer += data
        *lines, self._buffer = self._buffer.split(b"\n")
        for line in lines:
            self._line(line)
        if len(self._buffer) > self._limit:
            self._result.violations.append("an over-long line on the answer channel")
            self._buffer = b""

    def _line(self, line):
        if not line.strip():
            return
        try:
            message = json.loads(line)
        except (ValueError, RecursionError):
            self._result.violations.append(f"garbled line on the answer channel: {line[:60]!r}")
            return
        if not (isinstance(message, dict) and message.get("t") == self._token
                and isinstance(message.get("n"), int) and message["n"] > self._seq
                and isinstance(message.get("event"), str)):
            self._result.violations.append(f"a line the runner did not write: {line[:60]!r}")
            return
        self._seq = message["n"]
        self._result.events.append(message)


def _child_pid(info_fd):
    """The sandboxed process's PID as seen from here (bwrap's --info-fd JSON)."""
    try:
        data = os.read(info_fd, 4096)
        return int(json.loads(data)["child-pid"])
    except (OSError, ValueError, KeyError, TypeError):
        return None


def run_plan(plan, *, library, scratch_root, support=None, limits=Limits()):
    """Run ``plan`` (see :mod:`autograder.runner`) in a sandbox.

    Parameters
    ----------
    plan : dict
        ``cells`` (code and test cells in notebook order) and ``modules``;
        the token and output limit are added here.
    library : path-like
        A folder made by :func:`prepare_library`.
    scratch_root : path-like
        Where this run's scratch home is made (and removed afterwards).
    support : path-like, optional
        The notebook's folder: its other files (data the assignment ships)
        are copied next to the notebook; notebooks are not.
    limits : Limits

    Returns
    -------
    RunResult
    """
    token = secrets.token_hex(16)
    plan = {**plan, "token": token, "output_limit": limits.output_limit}
    cells = plan["cells"]
    cpu_seconds = int(limits.startup_timeout + limits.cell_timeout * max(len(cells), 1)) + 1
    result = RunResult()
    reader = _Reader(token, result, limits.channel_limit)
    scratch = _scratch(scratch_root, support, library)
    channel_r, channel_w = os.pipe()
    info_r, info_w = os.pipe()
    cgroup = _pids_cgroup(token, limits.processes)
    started = time.monotonic()
    try:
        proc = subprocess.Popen(
            _command(library, scratch, limits, info_w), stdin=subprocess.PIPE,
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, pass_fds=(3, info_w),
            preexec_fn=_set_limits(limits, cpu_seconds, channel_w, cgroup),
            start_new_session=True, env={"PATH": "/usr/bin:/bin"})
    except (OSError, subprocess.SubprocessError) as exc:
        for fd in (channel_r, channel_w, info_r, info_w):
            os.close(fd)
        _remove(scratch)
        if cgroup is not None:
            _remove_cgroup(cgroup)
        raise SandboxError(f"bubblewrap could not be started: {exc}") from None
    os.close(channel_w)
    os.close(info_w)
    try:
        _feed_plan(proc, plan)
        _watch(proc, reader, result, limits, channel_r, info_r, started)
    finally:
        for fd in (channel_r, info_r):
            os.close(fd)
        if proc.poll() is None:
            proc.kill()
        proc.wait()
        _remove(scratch)
        if cgroup is not None:
            _remove_cgroup(cgroup)
    result.elapsed = time.monotonic() - started
    if not result.finished and not result.ended:
        result.ended = _exit_reason(proc.returncode, result)
    return result


def _feed_plan(proc, plan):
    try:
        proc.stdin.write(json.dumps(plan).encode())
        proc.stdin.close()
    except (BrokenPipeError, OSError):
        pass  # the sandbox died at once: reported by its exit status


def _exit_reason(code, result):
    where = _last_cell(result)
    place = f" in cell {where + 1}" if isinstance(where, int) else " before the first cell"
    if code is not None and code > 128:
        number = code - 128
        try:
            name = signal.Signals(number).name
        except ValueError:
            name = f"signal {number}"
        return f"the notebook's process was killed by {name}{place}"
    return f"the notebook's process exited with status {code}{place}"


def _last_cell(result):
    starts = [e.get("cell") for e in result.events if e["event"] == "start"]
    return starts[-1] if starts else None


def _watch(proc, reader, result, limits, channel_r, info_r, started):
    """Read the channel until the run ends, enforcing the wall-time limits."""
    selector = selectors.DefaultSelector()
    selector.register(channel_r, selectors.EVENT_READ, "channel")
    selector.register(proc.stdout, selectors.EVENT_READ, "stdout")
    open_streams = 2
    child = None
    phase_started, current, interrupted = started, None, None
    while open_streams:
        now = time.monotonic()
        budget = limits.startup_timeout if current is None else limits.cell_timeout
        if interrupted is not None:
            wait = interrupted + limits.grace - now
        else:
            wait = phase_started + budget - now
        for key, _ in selector.select(timeout=max(0.0, min(wait, 1.0))):
            data = os.read(key.fd, 1 << 16)
            if not data:
                selector.unregister(key.fd)
                open_streams -= 1
                continue
            if key.data == "stdout":
                if len(result.console) < _CONSOLE_KEPT:
                    result.console += data[: _CONSOLE_KEPT - len(result.console)].decode(
                        "utf-8", "replace")
            else:
                count = len(result.events)
                reader.feed(data)
                for event in result.events[count:]:
                    if event["event"] == "start" and isinstance(event.get("cell"), int):
                        current, phase_started, interrupted = event["cell"], time.monotonic(), None
                    elif event["event"] == "ready":
                        result.ready, phase_started = True, time.monotonic()
                    elif event["event"] == "done":
                        result.finished = True
                if reader.total > limits.channel_limit:
                    result.violations.append("more data than any notebook sends")
                    result.ended = "the run was stopped: too much data on the answer channel"
                    _kill(proc, child)
        if result.finished:
            break
        now = time.monotonic()
        if child is None:
            child = _child_pid(info_r) if _readable(info_r) else None
        if interrupted is not None and now > interrupted + limits.grace:
            result.ended = (f"cell {current + 1} did not stop {limits.grace:g} s after being "
                            "interrupted; the run was killed")
            _kill(proc, child)
            break
        if interrupted is None and now > phase_started + budget:
            if current is None:
                result.ended = f"the sandbox did not start within {limits.startup_timeout:g} s"
                _kill(proc, child)
                break
            result.timed_out.append(current)
            interrupted = now
            _interrupt(child, proc)
    selector.close()


def _readable(fd):
    ready, _, _ = selectors.select.select([fd], [], [], 0)
    return bool(ready)


def _interrupt(child, proc):
    """SIGINT to the student's process: a KeyboardInterrupt in the running cell."""
    if child is not None:
        try:
            os.kill(child, signal.SIGINT)
            return
        except ProcessLookupError:
            pass
    _kill(proc, child)


def _kill(proc, child):
    for pid in (child, proc.pid):
        if pid is not None:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass


def preflight(library, scratch_root):
    """Run one empty cell in the sandbox; :class:`SandboxError` with the reason if it fails.

    Before the runner reports ``ready`` no student code has run, so a failure
    there is the grader's (an installation problem), never a student's.
    """
    plan = {"cells": [{"index": 0, "kind": "code", "source": "pass"}], "modules": []}
    result = run_plan(plan, library=library, scratch_root=scratch_root,
                      limits=Limits(cell_timeout=30))
    if not result.finished:
        raise SandboxError(f"the sandbox does not start on this machine: {result.ended}\n"
                           f"{result.console[-2000:]}")

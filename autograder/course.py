"""nbgrader, configured in one place: the course, its workspace, and releasing.

The grader never reads an ``nbgrader_config.py``: every setting it relies on
is made here, programmatically, with an absolute ``CourseDirectory.root``.
A *workspace* is an nbgrader course root that the grader owns (the
``--out`` folder of ``grade``): ``source/`` (a snapshot of the assignment
sources), ``release/``, ``submitted/``, ``autograded/``, ``feedback/``,
``gradebook.db`` and the grader's own ``.autograder/`` state.
"""

import copy
import hashlib
import importlib
import logging
import shutil
import sys
from dataclasses import dataclass
from pathlib import Path

import nbformat
from traitlets.config import Config

from autograder.intake.releases import RECORD, record_release, recorded, write_history
from autograder.judge.testcells import TestCellError, is_test_cell, parse_test_cell

__all__ = ["Course", "DEFAULT_SOURCE", "nbgrader_config", "formgrader_config", "generate",
           "release", "source_digest", "CourseError", "reference_answers", "answered"]

#: The course's assignments: ``exercises/<id>/<id>.ipynb`` beside this package.
DEFAULT_SOURCE = Path(__file__).resolve().parent.parent / "exercises"
_IGNORED = shutil.ignore_patterns(".ipynb_checkpoints", "__pycache__", "*.pyc", ".*")
#: The workspace's folder of release histories (autograder.intake.releases.write_history).
HISTORY = "release_history"


class CourseError(ValueError):
    """Something wrong with the course's assignments (never with a submission)."""


@dataclass(frozen=True)
class Course:
    """Where the assignments' nbgrader source notebooks are, and their check modules.

    Attributes
    ----------
    source : pathlib.Path
        A folder of ``<assignment>/<notebook>.ipynb`` (nbgrader's source layout).
    task_modules : tuple of str
        Modules to import before grading that register checks outside
        ``autograder.tasks`` (e.g. a test fixture's).
    """

    source: Path = DEFAULT_SOURCE
    task_modules: tuple = ()

    def __post_init__(self):
        object.__setattr__(self, "source", Path(self.source).resolve())
        if not self.source.is_dir():
            raise CourseError(f"source folder {str(self.source)!r} does not exist")
        for name in self.task_modules:
            importlib.import_module(name)

    def assignments(self):
        """The assignment ids: sub-folders of ``source`` that hold a notebook."""
        return sorted(p.name for p in self.source.iterdir()
                      if p.is_dir() and not p.name.startswith(".") and any(p.glob("*.ipynb")))

    @property
    def record(self):
        """The course's record of its releases (:mod:`autograder.intake.releases`)."""
        return self.source / RECORD

    def folder(self, assignment):
        """The source folder of ``assignment`` (:class:`CourseError` if unknown)."""
        if assignment not in self.assignments():
            known = ", ".join(self.assignments()) or "none"
            raise CourseError(f"no assignment {assignment!r} in {self.source} (known: {known})")
        return self.source / assignment

    def validate(self, assignment):
        """Parse every test cell of ``assignment``: each must be gradable outside the kernel."""
        for path in sorted(self.folder(assignment).glob("*.ipynb")):
            notebook = nbformat.read(path, as_version=4)
            for cell in notebook.cells:
                meta = cell.get("metadata", {}).get("nbgrader", {})
                if meta.get("task") and not meta.get("locked"):
                    raise CourseError(f"{path.name}: task cell {meta.get('grade_id')!r} must be "
                                      "read-only (nbgrader cannot autograde an editable task cell)")
                if is_test_cell(cell):
                    grade_id = cell.metadata["nbgrader"].get("grade_id", "?")
                    try:
                        parse_test_cell(cell.source, f"{path.name}:{grade_id}")
                    except TestCellError as exc:
                        raise CourseError(str(exc)) from None


def source_digest(course, assignment):
    """A hash of the assignment's source files and its recorded releases (a change means
    re-grading)."""
    digest = hashlib.sha256()
    folder = course.folder(assignment)
    for path in sorted(folder.rglob("*")):
        if path.is_file() and ".ipynb_checkpoints" not in path.parts:
            digest.update(str(path.relative_to(folder)).encode() + b"\0" + path.read_bytes())
    digest.update(b"\0" + repr(recorded(course.record, assignment)).encode())
    return digest.hexdigest()


def nbgrader_config(root, **grading):
    """The nbgrader configuration of the workspace ``root``.

    Parameters
    ----------
    root : path-like
        The workspace (nbgrader course root); made absolute.
    **grading
        Traits of :class:`autograder.judge.execute.SandboxExecute` (the
        :data:`GRADING_LIMITS`, ``library``, ``scratch``, ``secret``,
        ``task_modules``, ``lock_file``).

    Returns
    -------
    traitlets.config.Config
    """
    from nbconvert.preprocessors import ClearMetadataPreprocessor, CSSHTMLHeaderPreprocessor
    from nbgrader.preprocessors import (AssignLatePenalties, CheckCellMetadata,
                                        ClearHiddenTests, ClearMarkScheme, ClearOutput,
                                        DeduplicateIds,
                                        IgnorePattern, LimitOutput, OverwriteCells,
                                        OverwriteKernelspec, SaveAutoGrades)

    from autograder.intake.sanitize import TrustCells
    from autograder.intake.studenthtml import InertMarkdown, InertOutputs, markdown2html
    from autograder.judge.execute import SandboxExecute
    from autograder.report.feedback import FeedbackHTMLExporter, LockedGetGrades
    from autograder.report.formgrade import (FORMGRADER_TEMPLATE_ROOT, FORMGRADER_TEMPLATES,
                                             TEMPLATES, offline_mathjax)

    root = Path(root).resolve()
    c = Config()
    c.CourseDirectory.root = str(root)
    c.CourseDirectory.source_directory = "source"
    c.CourseDirectory.release_directory = "release"
    c.CourseDirectory.submitted_directory = "submitted"
    c.CourseDirectory.autograded_directory = "autograded"
    c.CourseDirectory.feedback_directory = "feedback"
    c.CourseDirectory.db_url = f"sqlite:///{root / 'gradebook.db'}"
    # Sanitizing: outputs cleared, then every nbgrader cell put back as released
    # (TrustCells), then nbgrader's own restoration of read-only cells, then the
    # student's markdown made inert (InertMarkdown).
    c.Autograde.sanitize_preprocessors = [ClearOutput, TrustCells, DeduplicateIds,
                                          OverwriteKernelspec, OverwriteCells, CheckCellMetadata,
                                          InertMarkdown]
    # nbgrader's list with Execute replaced by the sandbox + outside judge, and the
    # outputs it kept checked once more (InertOutputs).
    c.Autograde.autograde_preprocessors = [SandboxExecute, InertOutputs, IgnorePattern,
                                           ClearMetadataPreprocessor, LimitOutput,
                                           SaveAutoGrades, AssignLatePenalties, CheckCellMetadata]
    c.ReleasedReference.release_directory = str(root / "release")
    c.ReleasedReference.history_directory = str(root / HISTORY)
    # Feedback never shows hidden tests or mark schemes.  Formgrader's and the feedback's
    # exporters render markdown through the inert filter (nbgrader's templates apply no
    # sanitiser to markdown; nbconvert's `sanitize_html` cleans raw cells and outputs).
    c.GenerateFeedback.preprocessors = [ClearHiddenTests, ClearMarkScheme, LockedGetGrades,
                                        CSSHTMLHeaderPreprocessor]
    c.GenerateFeedback.exporter_class = FeedbackHTMLExporter
    c.HTMLExporter.sanitize_html = True
    c.HTMLExporter.filters = {"markdown2html": markdown2html, "offline_mathjax": offline_mathjax}
    # Formgrader's page with the vendored MathJax (autograder/report/formgrade.py).
    c.HTMLExporter.extra_template_basedirs = [str(TEMPLATES), str(FORMGRADER_TEMPLATES)]
    c.HTMLExporter.extra_template_paths = [str(FORMGRADER_TEMPLATE_ROOT)]
    for key, value in grading.items():
        setattr(c.SandboxExecute, key, value)
    if "lock_file" in grading:
        c.LockedGetGrades.lock_file = grading["lock_file"]
    return c


#: The sandbox's limits that a ``grade`` run records for formgrader: trait -> type.
GRADING_LIMITS = {"timeout": float, "notebook_timeout": float, "memory_mb": int,
                  "scratch_mb": int, "scratch_files": int}


def grading_settings(settings):
    """The :data:`GRADING_LIMITS` found in a workspace's recorded ``settings``."""
    return {key: kind(settings[key]) for key, kind in GRADING_LIMITS.items() if key in settings}


def formgrader_config(config, config_file):
    """Fill ``config`` (a workspace's ``nbgrader_config.py``) with the grader's settings.

    Parameters
    ----------
    config : traitlets.config.Config
        What ``get_config()`` returns in the config file.
    config_file : str
        The config file's ``__file__``: the workspace is its folder.
    """
    from autograder.batch.workspace import Workspace
    workspace = Workspace(Path(config_file).parent)
    settings = workspace.settings()
    for folder in settings.get("module_paths", []):
        if folder not in sys.path:
            sys.path.append(folder)
    grading = {}
    if settings and workspace.library.is_dir():
        for name in settings.get("task_modules", []):
            importlib.import_module(name)
        grading = dict(grading_settings(settings), library=str(workspace.library),
                       scratch=str(workspace.scratch), secret=workspace.secret(),
                       task_modules=list(settings.get("task_modules", [])),
                       lock_file=str(workspace.lock_file))
    config.merge(nbgrader_config(workspace.root, **grading))


def _quiet(converter):
    """Send nbgrader's log to the grader's log file only (see :mod:`autograder.batch`)."""
    converter.log = logging.getLogger("autograder.nbgrader")
    return converter


def generate(course, assignment, root):
    """Make ``root`` an nbgrader course holding ``assignment``: source copy, release, gradebook.

    Parameters
    ----------
    course : Course
    assignment : str
    root : path-like
        The workspace; ``source/<assignment>`` is replaced by a fresh copy.

    Returns
    -------
    pathlib.Path
        ``root/release/<assignment>``, the student version.
    """
    from nbgrader.converters import GenerateAssignment, NbGraderException
    from nbgrader.coursedir import CourseDirectory

    from autograder.batch.workspace import gradebook_revision_in_process

    course.validate(assignment)
    gradebook_revision_in_process()
    root = Path(root).resolve()
    target = root / "source" / assignment
    if target.exists():
        shutil.rmtree(target)
    shutil.copytree(course.folder(assignment), target, ignore=_IGNORED)
    config = nbgrader_config(root)
    coursedir = CourseDirectory(config=config)
    coursedir.assignment_id = assignment
    converter = _quiet(GenerateAssignment(coursedir=coursedir, config=config))
    converter.force = True
    converter.create_assignment = True
    try:
        converter.start()
    except NbGraderException as exc:
        raise CourseError(f"nbgrader could not generate {assignment!r}: {exc}") from None
    released = root / "release" / assignment
    write_history(course.record, assignment, released, root / HISTORY / f"{assignment}.json")
    return released


def release(course, assignments, out, workspace, record=False):
    """Write the student versions of ``assignments`` to ``out/<assignment>/``.

    Parameters
    ----------
    course : Course
    assignments : sequence of str
        Empty: all of the course's assignments.
    out : path-like
    workspace : path-like
        A scratch nbgrader course root (its gradebook is thrown away).
    record : bool, optional
        Add each release to the course's record (:attr:`Course.record`), so that a
        student's unmodified copy of it is not flagged when the course changes later.

    Returns
    -------
    list of pathlib.Path
        The released notebooks.
    """
    out = Path(out).resolve()
    written = []
    for assignment in assignments or course.assignments():
        released = generate(course, assignment, workspace)
        target = out / assignment
        if target.exists():
            shutil.rmtree(target)
        shutil.copytree(released, target)
        if record:
            record_release(course.record, assignment, released)
        written += sorted(target.glob("*.ipynb"))
    return written


def reference_answers(path):
    """The solution cells of a source notebook as a correct student would type them.

    Returns
    -------
    dict
        ``{grade_id: source}`` with nbgrader's ``BEGIN/END SOLUTION`` lines removed.
    """
    notebook = nbformat.read(path, as_version=4)
    return {c.metadata["nbgrader"]["grade_id"]:
            "\n".join(line for line in c.source.split("\n")
                      if "BEGIN SOLUTION" not in line and "END SOLUTION" not in line)
            for c in notebook.cells if c.get("metadata", {}).get("nbgrader", {}).get("solution")}


def answered(released, answers):
    """A copy of the ``released`` notebook with ``answers`` (``{grade_id: source}``) typed in."""
    notebook = nbformat.from_dict(copy.deepcopy(dict(released)))
    for cell in notebook.cells:
        grade_id = cell.get("metadata", {}).get("nbgrader", {}).get("grade_id")
        if grade_id in answers:
            cell.source = answers[grade_id]
    return notebook

"""The feedback step's two additions to nbgrader's ``GenerateFeedback``.

* :class:`LockedGetGrades`: nbgrader's ``GetGrades`` (the scores shown in the
  page) under the workspace's gradebook lock, like every gradebook access of
  the grader's workers.
* :class:`FeedbackHTMLExporter`: nbconvert's HTML exporter whose compiled
  templates are kept for the life of the worker process (nbgrader makes a
  new exporter per student, and compiling the feedback template again each
  time is about a fifth of the time a student takes to grade), and whose
  pages fit a phone and typeset their formulas offline.

Each page is one self-contained file (an instructor uploads it to the LMS
alone): nbgrader's MathJax 2 from a CDN is replaced by the site's MathJax 3
(:data:`MATHJAX_FILES`, fetched by ``make vendor``, ``book/vendor.py``)
written into the page, with its SVG output (no font files to fetch).  The
page's ``Content-Security-Policy`` (``<meta>``, first in ``<head>``) is the
feedback's policy (no frame, nothing fetched from anywhere) with only these
scripts allowed, each by its SHA-256: nothing a student wrote can run, even
if it got past the cleaning (:mod:`autograder.intake.studenthtml`).  MathJax
itself runs with its ``ui/safe`` filter (no links, ids, styles or foreign
classes from TeX) and without the TeX packages that load code
(``require``, ``autoload``, through which ``\\href``, ``\\class``, ``\\style``,
``\\cssId`` and ``\\unicode`` would arrive): such commands show as undefined.
:data:`FEEDBACK_STYLE` makes long lines wrap or scroll in their own box.
"""

import base64
import functools
import hashlib
import re
from pathlib import Path

import jinja2
from nbconvert.exporters import HTMLExporter
from nbgrader.preprocessors import GetGrades
from traitlets import Unicode

from autograder.batch.lock import gradebook_lock
from autograder.intake.studenthtml import FEEDBACK_CSP

__all__ = ["LockedGetGrades", "FeedbackHTMLExporter", "MATHJAX_FILES", "FEEDBACK_STYLE",
           "CDN_MATHJAX", "page_scripts"]

_HERE = Path(__file__).resolve().parent
#: The MathJax 3 files each page carries, in this order, under ``autograder/report/_vendor/``.
MATHJAX_FILES = ("mathjax/tex-svg.js", "mathjax/ui/safe.js")
#: The page's own stylesheet: nothing wider than the screen.
FEEDBACK_STYLE = _HERE / "feedback.css"

# Before MathJax: its configuration.  `ready` waits for the last script, so that ui/safe
# (which runs after the combined file) filters every formula.
_MATHJAX_CONFIG = """window.MathJax = {
  loader: {load: []},
  startup: {ready: function () {}},
  options: {
    enableMenu: false,
    safeOptions: {allow: {URLs: "none", classes: "safe", cssIDs: "none", styles: "none"}}
  },
  tex: {
    inlineMath: [["$", "$"], ["\\\\(", "\\\\)"]],
    processEscapes: true,
    packages: {"[-]": ["require", "autoload"]}
  },
  svg: {fontCache: "local"}
};"""
_MATHJAX_START = "MathJax.startup.defaultReady();"


class LockedGetGrades(GetGrades):
    """nbgrader's GetGrades under the workspace's gradebook lock."""

    lock_file = Unicode("").tag(config=True)

    def preprocess(self, nb, resources):
        lock = gradebook_lock(self.lock_file)
        if lock is None:
            return super().preprocess(nb, resources)
        with lock.held():
            return super().preprocess(nb, resources)


class _CompiledTemplates(jinja2.BytecodeCache):
    """Compiled templates in memory (jinja keys them by name and source checksum)."""

    def __init__(self):
        self._store = {}

    def load_bytecode(self, bucket):
        if bucket.key in self._store:
            bucket.bytecode_from_string(self._store[bucket.key])

    def dump_bytecode(self, bucket):
        self._store[bucket.key] = bucket.bytecode_to_string()


_TEMPLATES = _CompiledTemplates()


#: What nbconvert's MathJax macro writes; nbgrader's templates call it with the CDN's URL.
CDN_MATHJAX = re.compile(r"<!-- Load mathjax -->.*?<!-- End of mathjax configuration -->", re.S)


def _sha256(text):
    return base64.b64encode(hashlib.sha256(text.encode()).digest()).decode()


@functools.cache
def page_scripts():
    """The scripts a feedback page carries, and the page's policy, which allows only them.

    Returns
    -------
    (str, str)
        The ``Content-Security-Policy``: :data:`FEEDBACK_CSP` with
        ``script-src`` listing the SHA-256 of each script (CSP Level 2,
        "hash-source"); and the ``<script>`` elements (MathJax's
        configuration, :data:`MATHJAX_FILES`, its start).

    Raises
    ------
    FileNotFoundError
        If MathJax is not vendored (``make vendor``).
    """
    missing = [name for name in MATHJAX_FILES if not (_HERE / "_vendor" / name).is_file()]
    if missing:
        raise FileNotFoundError(f"the feedback pages' MathJax is missing ({', '.join(missing)} "
                                f"under {_HERE / '_vendor'}): run `make vendor`")
    scripts = [_MATHJAX_CONFIG, *((_HERE / "_vendor" / name).read_text(encoding="utf-8")
                                  for name in MATHJAX_FILES), _MATHJAX_START]
    for name, script in zip(("the configuration", *MATHJAX_FILES), scripts):
        # Written into the page as it is: a <script or </script would end the element early
        # (HTML's script data states; MathJax's one "<!--" is harmless without them).
        if re.search(r"</?script", script, re.I):
            raise ValueError(f"{name} cannot be written into a <script> element: it holds "
                             "<script or </script")
    hashes = " ".join(f"'sha256-{_sha256(script)}'" for script in scripts)
    return (f"{FEEDBACK_CSP}; script-src {hashes}",
            "".join(f"<script>{script}</script>\n" for script in scripts))


class FeedbackHTMLExporter(HTMLExporter):
    """HTMLExporter sharing one compiled-template cache across instances; pages fit a phone,
    typeset math with the vendored MathJax, and run no other script."""

    def _create_environment(self):
        environment = super()._create_environment()
        environment.bytecode_cache = _TEMPLATES
        return environment

    def from_notebook_node(self, nb, resources=None, **kw):
        output, resources = super().from_notebook_node(nb, resources, **kw)
        for tag in ("<head>", "</head>", "</body>"):
            if tag not in output:
                raise ValueError(f"the feedback template has no {tag} for the page's policy, "
                                 "style and scripts")
        policy, scripts = page_scripts()
        # First in <head>: a policy given by <meta> governs only what follows it.
        head = (f'<head>\n<meta http-equiv="Content-Security-Policy" content="{policy}">\n'
                '<meta name="viewport" content="width=device-width, initial-scale=1">')
        output = CDN_MATHJAX.sub("", output.replace("<head>", head, 1))
        style = FEEDBACK_STYLE.read_text(encoding="utf-8")
        output = output.replace("</head>", f"<style>\n{style}</style>\n</head>", 1)
        # The last </body> (nbconvert's template nests one inside nbgrader's): the page is
        # drawn before MathJax is parsed.
        before, _, after = output.rpartition("</body>")
        return f"{before}{scripts}</body>{after}", resources

"""Formgrader's submission pages typeset their formulas offline, with the vendored MathJax 3.

nbgrader's formgrade template calls nbconvert's MathJax macro with its
default, MathJax 2.7 from a CDN (it ignores ``HTMLExporter.mathjax_url``), so
an offline grading machine shows raw TeX, and an online one runs a third
party's script in the page where the instructor is logged in.  The
workspace's configuration (:func:`autograder.course.nbgrader_config`) puts
:data:`TEMPLATES` before nbgrader's templates: its ``formgrade`` page is
nbgrader's, with the header passed through :func:`offline_mathjax`, which
writes in the feedback pages' MathJax (:func:`autograder.report.feedback.page_scripts`:
SVG output, ``ui/safe``, no ``require`` or ``autoload``) and a shim for the one
MathJax 2 call formgrader's own script makes.
"""

from pathlib import Path

import markupsafe
import nbgrader.server_extensions.formgrader.handlers as formgrader_handlers

from autograder.report.feedback import CDN_MATHJAX, page_scripts

__all__ = ["TEMPLATES", "FORMGRADER_TEMPLATES", "FORMGRADER_TEMPLATE_ROOT", "offline_mathjax"]

#: Template folder searched before nbgrader's (``HTMLExporter.extra_template_basedirs``).
TEMPLATES = Path(__file__).resolve().parent / "templates"
#: nbgrader's formgrader templates: the base folder its apps set, kept after :data:`TEMPLATES`.
FORMGRADER_TEMPLATES = Path(formgrader_handlers.template_path)
#: Where ``formgrader/templates/formgrade/index.html.j2`` (the page extended) is found.
FORMGRADER_TEMPLATE_ROOT = FORMGRADER_TEMPLATES.parents[1]

# formgrade.js waits for MathJax 2's "End" signal to focus and scroll to the last cell it
# showed; MathJax 3 gives a promise instead.
_HUB_SHIM = """MathJax.Hub = {Startup: {signal: {Interest: function (listener) {
  MathJax.startup.promise.then(function () { listener("End"); });
}}}};"""


def offline_mathjax(header):
    """nbgrader's formgrade ``<head>`` content with its CDN MathJax replaced by the vendored one.

    Parameters
    ----------
    header : str
        What nbgrader's ``header`` block renders.

    Returns
    -------
    markupsafe.Markup

    Raises
    ------
    ValueError
        If the header has no nbconvert MathJax block (nbgrader's template changed), so that
        the page would not silently go back to a CDN or lose its formulas.
    FileNotFoundError
        If MathJax is not vendored (``make vendor``).
    """
    _, scripts = page_scripts()
    replaced, count = CDN_MATHJAX.subn(
        lambda _: f"{scripts}<script>{_HUB_SHIM}</script>\n", str(header))
    if count != 1:
        raise ValueError(f"formgrader's page header holds {count} nbconvert MathJax blocks, "
                         "not 1: autograder/report/templates/formgrade needs updating")
    return markupsafe.Markup(replaced)

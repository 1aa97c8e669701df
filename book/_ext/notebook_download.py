"""Sphinx extension: offer every executed page as a .ipynb download, with its outputs.

sphinx-book-theme puts a ".ipynb" entry in a page's download menu only when a
launch service (Binder, JupyterHub, Colab, Thebe) is configured, because it
copies the executed notebook as a side effect of making launch links.  This
course has no launch service (the site must not contact other hosts), so this
extension does the copy itself: for each page that MyST-NB executed, the
notebook is written next to the page's source in ``_sources`` and named in the
page context, where the theme's download button picks it up.

MyST-NB's own copy in ``_build/jupyter_execute`` lacks the outputs when they
came from the execution cache (it writes the notebook it read, not the one it
merged with the cache), so the outputs are merged from the cache here.
"""

import shutil
from contextlib import suppress
from pathlib import Path

import nbformat
from jupyter_cache import get_cache


def _executed(notebook):
    return any(cell.get("execution_count") for cell in notebook.cells if cell.cell_type == "code")


def add_notebook_download(app, pagename, templatename, context, doctree):
    """Write the executed notebook of ``pagename`` (if any) into ``_sources``."""
    written = Path(app.outdir).parent / "jupyter_execute" / f"{pagename}.ipynb"
    if not written.is_file():
        return
    target = Path(app.outdir) / "_sources" / f"{pagename}.ipynb"
    target.parent.mkdir(parents=True, exist_ok=True)
    notebook = nbformat.read(written, as_version=4)
    if _executed(notebook):
        shutil.copy2(written, target)
    else:
        cache = get_cache(app.env.mystnb_config.execution_cache_path)  # set by MyST-NB
        with suppress(KeyError):  # not in the cache: offer the notebook as it is
            _, notebook = cache.merge_match_into_notebook(notebook)
        nbformat.write(notebook, target)
    context["ipynb_source"] = f"{pagename}.ipynb"


def setup(app):
    # Before the theme builds its header buttons (priority 501).
    app.connect("html-page-context", add_notebook_download, priority=500)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

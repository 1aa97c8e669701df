"""Sphinx extension: the book's interactive demos (``book/demos/``) on the static site.

A demo's output holds two views: an ipywidgets view, for Jupyter, and HTML
with the data ``demo_assets/demos.js`` draws from.  On the site no kernel runs,
so the widgets would be dead; this extension

* makes the HTML builders prefer ``text/html`` to the widget view;
* adds ``demos.js`` (which draws the demos as SVG) and ``demos/demos.css`` to
  the pages that hold a demo, and to no other page;
* drops MyST-NB's saved widget state and widget manager (4 MB of JavaScript)
  from a page when none of its widget views is shown, which is every page
  whose only widgets are demos;
* rebuilds when a file of ``demo_assets`` or the style sheet changed, since
  Sphinx copies static files only on a build that writes pages.
"""

from pathlib import Path

from docutils import nodes
from myst_nb.sphinx_ import NbMetadataCollector

ASSETS = Path(__file__).resolve().parents[1] / "demo_assets"
# The demos' style sheet lives in the demos package, which the live (Jupyter) view reads too.
STYLE = Path(__file__).resolve().parents[1] / "demos" / "demos.css"
DEMO_MARKER = 'class="rot-demo"'
WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
HTML_BUILDERS = ("html", "dirhtml", "singlehtml")


def prefer_html(app, config):
    """Rank text/html above the widget view (MyST-NB ranks it 10) and serve demo_assets."""
    config.nb_mime_priority_overrides = [*config.nb_mime_priority_overrides,
                                         *((builder, "text/html", 5) for builder in HTML_BUILDERS)]
    config.html_static_path = [*config.html_static_path, str(ASSETS), str(STYLE)]


def add_demo_assets(app, pagename, templatename, context, doctree):
    """On a page with a demo: add the demo script and style; drop unused widgets.

    Runs on the page as written, after MyST-NB has picked one mime type per
    output, and before MyST-NB adds the page's widget scripts (priority 500).
    """
    if doctree is None:
        return
    raw = [node.astext() for node in doctree.findall(nodes.raw)
           if "html" in node.get("format", "").split()]
    if not any(DEMO_MARKER in text for text in raw):
        return
    if not any(WIDGET_VIEW in text for text in raw):
        js_files = NbMetadataCollector.get_js_files(app.env, pagename)
        for key in [key for key in js_files if key.startswith("ipywidgets_")]:
            del js_files[key]
    app.add_js_file("demos.js", loading_method="defer")
    app.add_css_file("demos.css")


def refresh_changed_assets(app, env, added, changed, removed):
    """Re-read the root page (so that the build writes, and copies static files) if
    ``demo_assets`` or the style sheet differs from its copy in the built site."""
    built = Path(app.outdir) / "_static"
    stale = [path.name for path in [*ASSETS.iterdir(), STYLE]
             if not (built / path.name).is_file()
             or (built / path.name).read_bytes() != path.read_bytes()]
    return [app.config.root_doc] if stale and app.config.root_doc in env.found_docs else []


def setup(app):
    app.connect("config-inited", prefer_html)
    app.connect("env-get-outdated", refresh_changed_assets)
    app.connect("html-page-context", add_demo_assets, priority=400)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

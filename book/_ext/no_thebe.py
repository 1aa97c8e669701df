"""Sphinx extension: keep Thebe out of the site.

Jupyter Book 1 always loads sphinx-thebe, even with launch buttons off.  It
adds two inline scripts to every page that declare the same constant (a
console error) and name a script on a public CDN, plus a Binder configuration
block.  The course runs no code in the browser and its pages must not refer
to other hosts, so sphinx-thebe is unhooked once every extension is set up:
no Thebe script, style or configuration reaches a page.
"""


def remove_thebe(app, config):
    """Drop sphinx-thebe's event handlers and its stylesheet."""
    for listeners in app.events.listeners.values():
        listeners[:] = [listener for listener in listeners
                        if not getattr(listener.handler, "__module__", "").startswith("sphinx_thebe")]
    app.registry.css_files = [(name, attributes) for name, attributes in app.registry.css_files
                              if name != "sphinx-thebe.css"]


def setup(app):
    # config-inited comes after every extension's setup(), sphinx-thebe's included.
    app.connect("config-inited", remove_thebe, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

"""Sphinx extension: what every page of the course site needs, and no more.

* drops the theme's Font Awesome script (1.5 MB, on every page): the theme's
  style sheet already draws the same icons from the Font Awesome web font
  (``templates/static/webpack-macros.html``), and runs the theme's own script
  once the page has been drawn, so that its first read of the layout does not
  pull the first style pass of the whole page into its task (the longest task
  at 4x CPU on the heaviest pages);
* cuts that web font (156 kB, fetched by every page) down to the icons the
  site shows: those named in its pages and scripts;
* lets the browser fetch a page's figures only as the reader nears them
  (``loading="lazy"``), with their pixel size as ``width`` and ``height`` so
  that the page keeps their place before they arrive (a figure that loads
  as the reader scrolls to it moved chapter 10's demo by 0.21 CLS without
  them), marks the multi-panel ones for the phone layout
  (``wide-figure``), and stores each figure with a palette of 256 colours
  where that is smaller (matplotlib's line drawings: 60 % fewer bytes, no
  visible change; ``small_png``);
* gives the site a favicon (browsers ask for one on every page), and puts the
  whole course as one PDF (``make pdf``, ``book/pdf.py``) in every page's
  download menu;
* re-applies the theme's rule that a code block or output that scrolls
  sideways is a tab stop (``TAB_STOPS``) when the fonts are in, at load and
  when the content's size changes: the theme applies it after a 300 ms
  debounce, and a block that started to overflow in between stayed out of
  the keyboard's reach (axe's "scrollable region must have keyboard
  access", on a loaded machine, in chapter 7);
* four small markup fixes for the accessibility audit (axe-core, in
  ``tests/site``, on the whole page): the wide figures are tab stops, so
  that where they scroll sideways (a phone) the keyboard scrolls them too;
  MyST-NB's "Show code cell source"
  toggles and the theme's search button
  (``templates/search-button-field.html``) keep their visible text as their
  accessible name (MyST-NB labels the toggles "Toggle hidden content", the
  theme the button "Search" beside its visible "Ctrl+K"), and the
  bibliography's entries are the list items their
  ``role="list"`` wrapper promises (docutils marks them ``doc-biblioentry``).
"""

import io
import re
from pathlib import Path

import pydata_sphinx_theme
from docutils import nodes
from fontTools import subset
from fontTools.ttLib import TTFont
from PIL import Image
from myst_nb.sphinx_ import HideCodeCellNode, depart_HideCellInput, visit_HideCellInput
from sphinx.transforms.post_transforms import SphinxPostTransform

HERE = Path(__file__).resolve().parent
THEME_STATIC = Path(pydata_sphinx_theme.__file__).parent / "theme" / "pydata_sphinx_theme" / "static"
ICON_FONT = Path("vendor") / "fontawesome" / "webfonts" / "fa-solid-900.woff2"
# In the theme's style sheet: ".fa-bars:before,.fa-navicon:before{content:"\f0c9"}".
ICON_RULE = re.compile(r'((?:\.fa-[a-z0-9-]+:before,?)+)\{content:"\\([0-9a-f]+)"')


# The theme's own rule (pydata-sphinx-theme's addTabStopsToScrollableElements, same
# selectors), applied again, without the theme's 300 ms debounce, once the fonts are in, at
# load and whenever the content's box changes size: a block can start to overflow after the
# theme last looked.  It only ever adds tab stops.
TAB_STOPS = """(() => {
  const scrolls = (el) => el.scrollWidth > el.clientWidth || el.scrollHeight > el.clientHeight;
  const apply = () => document.querySelectorAll("pre, .nboutput > .output_area, "
    + ".cell_output > .output, .jp-RenderedHTMLCommon, .pst-scrollable-table-container")
    .forEach((el) => { if (scrolls(el)) el.tabIndex = 0; });
  document.fonts.ready.then(apply);
  window.addEventListener("load", () => {
    apply();
    new ResizeObserver(apply).observe(document.getElementById("main-content") || document.body);
  });
})();"""


def configure(app, config):
    """Put this extension's templates first and name the favicon."""
    config.templates_path = [str(HERE / "templates"), *config.templates_path]
    if not config.html_favicon:
        config.html_favicon = str(HERE / "favicon.svg")


def icons_used(outdir):
    """The code points of the Font Awesome icons the built site names."""
    css = (Path(outdir) / "_static" / "styles" / "pydata-sphinx-theme.css").read_text()
    points = {}
    for names, point in ICON_RULE.findall(css):
        for name in re.findall(r"\.(fa-[a-z0-9-]+):before", names):
            points[name] = int(point, 16)
    static = Path(outdir) / "_static"
    # The pages and the scripts they load (not the Font Awesome script itself, now unused).
    files = [*Path(outdir).rglob("*.html"), *static.glob("*.js"),
             *(path for path in static.glob("scripts/*.js") if path.name != "fontawesome.js")]
    used = {name for path in files for name in re.findall(r"\bfa-[a-z0-9-]+", path.read_text(errors="ignore"))}
    return sorted(points[name] for name in used if name in points)


def small_png(data):
    """``data`` (PNG bytes) with a 256-colour palette, if opaque and smaller; else ``data``."""
    image = Image.open(io.BytesIO(data))
    if image.mode == "RGBA" and image.getchannel("A").getextrema()[0] < 255:
        return data  # transparent: keep every shade of the edges
    buffer = io.BytesIO()
    image.convert("RGB").quantize(colors=256, method=Image.Quantize.MEDIANCUT,
                                  dither=Image.Dither.NONE).save(buffer, format="PNG", optimize=True)
    return buffer.getvalue() if buffer.tell() < len(data) else data


def shrink_figures(app, exception):
    """Store the site's PNG figures with a palette where that is smaller."""
    if exception is not None or app.builder.format != "html":
        return
    for path in (Path(app.outdir) / "_images").glob("*.png"):
        data = path.read_bytes()
        smaller = small_png(data)
        if smaller is not data:
            path.write_bytes(smaller)


IMAGE_TAG = re.compile(r'<img (?![^>]*\bwidth=)([^>]*\bsrc="(?:\.\./)*_images/([^"/]+\.png)"[^>]*)>')


def size_images(app, exception):
    """Give every ``<img>`` of a figure its pixel size: a lazy image without one takes no
    room until it loads, and then pushes the page down under the reader (CLS).  The
    course's style sheet keeps the width responsive and the height in proportion."""
    if exception is not None or app.builder.format != "html":
        return
    images = Path(app.outdir) / "_images"
    sizes = {}

    def sized(match):
        name = match.group(2)
        if name not in sizes:
            with Image.open(images / name) as image:
                sizes[name] = image.size
        width, height = sizes[name]
        return f'<img width="{width}" height="{height}" {match.group(1)}>'

    for page in Path(app.outdir).rglob("*.html"):
        text = page.read_text(encoding="utf-8")
        changed = IMAGE_TAG.sub(sized, text)
        if changed != text:
            page.write_text(changed, encoding="utf-8")


def subset_icon_font(app, exception):
    """Write the theme's solid icon font with only the icons the site uses."""
    if exception is not None or app.builder.format != "html":
        return
    font = TTFont(THEME_STATIC / ICON_FONT)
    options = subset.Options()
    options.flavor = "woff2"
    options.layout_features = ["*"]
    subsetter = subset.Subsetter(options)
    subsetter.populate(unicodes=icons_used(app.outdir))
    subsetter.subset(font)
    font.flavor = "woff2"
    font.save(Path(app.outdir) / "_static" / ICON_FONT)


PDF_NAME = "rotations-in-3d.pdf"  # written by book/pdf.py at the site's root


def link_course_pdf(app, pagename, templatename, context, doctree):
    """Add the course PDF to the theme's download menu (built by sphinx-book-theme)."""
    for button in context.get("header_buttons", ()):
        if button.get("label") == "download-buttons":
            button["buttons"].append({
                "type": "link", "url": context["pathto"](PDF_NAME, 1), "text": "course PDF",
                "tooltip": "The whole course as one PDF", "icon": "fas fa-book",
                "label": "download-course-pdf-button"})


class LazyImages(SphinxPostTransform):
    """Mark every image of an HTML page ``loading="lazy"`` (docutils writes the attribute),
    and a figure more than twice as wide as high ``wide-figure``: on a phone it keeps a
    readable size and scrolls sideways in its own box (_css/course.css)."""

    default_priority = 900
    formats = ("html",)

    def run(self, **kwargs):
        for node in self.document.findall(nodes.image):
            node.setdefault("loading", "lazy")
            path = Path(self.app.srcdir) / node["uri"]
            if path.suffix == ".png" and path.is_file():
                with Image.open(path) as image:
                    width, height = image.size
                if width > 2 * height:
                    node["classes"].append("wide-figure")


def visit_hidden_cell(self, node):
    """MyST-NB's toggle, less the ``aria-label`` that hides its visible text."""
    start = len(self.body)
    visit_HideCellInput(self, node)
    self.body[start:] = [part.replace(' aria-label="Toggle hidden content"', "")
                         for part in self.body[start:]]


def visit_citation(self, node):
    """One bibliography entry, a list item of the ``role="list"`` docutils wraps them in."""
    if not isinstance(node.previous_sibling(), type(node)):
        self.body.append('<div role="list" class="citation-list">\n')
    self.body.append(self.starttag(node, "div", classes=[node.tagname], role="listitem"))


def depart_citation(self, node):
    self.body.append("</div>\n")
    if not isinstance(node.next_node(descend=False, siblings=True), type(node)):
        self.body.append("</div>\n")


def visit_figure(self, node):
    """A figure as the theme writes it; one with a ``wide-figure`` image is also a tab stop,
    because on a phone it scrolls sideways (_css/course.css), and a box that scrolls must
    be reachable from the keyboard to be scrolled (WCAG 2.1.1)."""
    start = len(self.body)
    type(self).visit_figure(self, node)
    if any("wide-figure" in image["classes"] for image in node.findall(nodes.image)):
        self.body[start] = self.body[start].replace("<figure ", '<figure tabindex="0" ', 1)


def depart_figure(self, node):
    type(self).depart_figure(self, node)


def override_markup(app):
    app.add_node(HideCodeCellNode, override=True, html=(visit_hidden_cell, depart_HideCellInput))
    app.add_node(nodes.citation, override=True, html=(visit_citation, depart_citation))
    app.add_node(nodes.figure, override=True, html=(visit_figure, depart_figure))


def setup(app):
    app.connect("config-inited", configure)
    app.add_js_file(None, body=TAB_STOPS)
    app.connect("builder-inited", override_markup)
    app.add_post_transform(LazyImages)
    app.connect("html-page-context", link_course_pdf, priority=502)  # after the theme's 501
    app.connect("build-finished", subset_icon_font)
    app.connect("build-finished", shrink_figures)
    app.connect("build-finished", size_images)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

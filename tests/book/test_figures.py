"""The chapters' static figures: no label prints over another (issue 11, "labels overprint").

Each chapter's code cells run here, in order, as the build runs them, with
``figures.show`` wrapped: after it has laid the figure out and moved the
yielding labels aside, every pair of labels in each panel must be apart.
"""

from itertools import combinations

import matplotlib
import pytest
from myst_nb.core.read import read_myst_markdown_notebook

from tests.book.pages import CHAPTERS, ROOT

BOOK = ROOT / "book"
FIGURE_CHAPTERS = [page for page in CHAPTERS if "figures.show(" in (ROOT / f"{page}.md").read_text()]


def label_clashes(fig, figures):
    """The pairs of labels, per panel, whose printed boxes overlap."""
    renderer = fig.canvas.get_renderer()
    clashes = []
    for number, ax in enumerate(fig.axes, start=1):
        boxes = [(text.get_text(), figures._label_box(text, renderer))
                 for text in ax.texts if text.get_visible() and text.get_text()]
        clashes += [(number, first, second) for (first, a), (second, b) in combinations(boxes, 2)
                    if a.overlaps(b)]
    return clashes


@pytest.mark.parametrize("page", FIGURE_CHAPTERS)
def test_no_label_prints_over_another(page, monkeypatch):
    monkeypatch.chdir(BOOK)
    monkeypatch.syspath_prepend(str(BOOK))
    import figures
    import matplotlib.pyplot as plt

    shown = []

    def show(fig):
        fig.tight_layout()
        figures.separate_labels(fig)
        shown.append(label_clashes(fig, figures))
        plt.close(fig)

    monkeypatch.setattr(figures, "show", show)
    namespace = {"__name__": "__main__"}
    notebook = read_myst_markdown_notebook((ROOT / f"{page}.md").read_text())
    with matplotlib.rc_context():  # what a page sets stays on that page
        for cell in notebook.cells:
            if cell.cell_type == "code":
                exec(compile(cell.source, f"<{page}>", "exec"), namespace)
    assert shown, f"{page} calls figures.show, but no figure was shown"
    assert [clashes for clashes in shown if clashes] == []

"""The book's pages, read once from ``_toc.yml`` (shared by the book and browser tests)."""

from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]

TOC = yaml.safe_load((ROOT / "_toc.yml").read_text())


def is_notebook(page):
    """Whether the page is a MyST notebook (executed at build time)."""
    source = (ROOT / f"{page}.md").read_text()
    return source.startswith("---\n") and "kernelspec:" in source.split("\n---\n", 1)[0]


# Every page ("book/so3", ...) in reading order; the chapters are the numbered part.
PAGES = [TOC["root"]] + [chapter["file"] for part in TOC["parts"] for chapter in part["chapters"]]
NOTEBOOKS = [page for page in PAGES if is_notebook(page)]
CHAPTERS = [chapter["file"] for part in TOC["parts"] if part.get("numbered")
            for chapter in part["chapters"]]

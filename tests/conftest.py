"""Fixtures shared by the test folders: the built course site."""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def built_site():
    """Build the book as ``make site`` does (warnings are errors) and return ``_build/html``.

    Execution is cached in ``_build/.jupyter_cache``, so after a first build
    only changed chapters run again.  A failed build fails every test that
    needs the site, with the end of the build log in the message.
    """
    jupyter_book = Path(sys.executable).with_name("jupyter-book")
    result = subprocess.run([str(jupyter_book), "build", ".", "-W", "-n", "--keep-going"],
                            cwd=ROOT, capture_output=True, text=True, check=False)
    if result.returncode != 0:
        log = (result.stdout + result.stderr)[-6000:]
        pytest.fail(f"jupyter-book build failed (exit {result.returncode}):\n{log}", pytrace=False)
    return ROOT / "_build" / "html"

"""Fetch the site's JavaScript with `npm pack` and lay it out in book/_vendor/.

The built site must not load anything from another host, so MathJax 3, the
ipywidgets HTML manager and RequireJS are served from the site itself, and
so is plotly.js for the demos, copied from the plotly wheel of the ``book``
extra.  The folder is deliberately *not* called ``_static``: Jupyter Book 1
adds a ``<script>`` tag to every page for every .js file under a ``_static``
folder.
Nothing here is committed; ``make site`` runs this once.

Usage: python book/vendor.py
"""

import importlib.resources
import shutil
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
VENDOR = HERE / "_vendor"

# package spec -> list of (path inside the package, path under _vendor)
PACKAGES = {
    "mathjax@3.2.2": [
        ("es5/tex-mml-chtml.js", "mathjax/tex-mml-chtml.js"),
        ("es5/output/chtml/fonts/woff-v2", "mathjax/output/chtml/fonts/woff-v2"),
        ("es5/input/tex/extensions", "mathjax/input/tex/extensions"),
    ],
    "@jupyter-widgets/html-manager@1.0.6": [
        ("dist/embed-amd.js", "html-manager/embed-amd.js"),
    ],
    "requirejs@2.3.7": [
        ("require.js", "require.js"),
    ],
}

# installed Python package -> list of (path inside the package, path under _vendor)
WHEEL_FILES = {
    "plotly": [("package_data/plotly.min.js", "plotly/plotly.min.js")],
}


def npm_pack(spec, workdir):
    """Download one npm package tarball into workdir and unpack it; return its root."""
    out = subprocess.run(["npm", "pack", spec, "--silent"], cwd=workdir, check=True,
                         capture_output=True, text=True).stdout.strip().splitlines()[-1]
    root = Path(workdir) / spec.replace("/", "_").replace("@", "_")
    with tarfile.open(Path(workdir) / out) as tar:
        tar.extractall(root, filter="data")
    return root / "package"


def main():
    if shutil.which("npm") is None:
        sys.exit("error: npm is needed to fetch MathJax, RequireJS and the widget manager "
                 "(apt-get install -y npm)")
    staging = VENDOR.with_name("_vendor.partial")
    shutil.rmtree(staging, ignore_errors=True)
    with tempfile.TemporaryDirectory() as tmp:
        for spec, files in PACKAGES.items():
            package = npm_pack(spec, tmp)
            for src, dst in files:
                source, target = package / src, staging / dst
                target.parent.mkdir(parents=True, exist_ok=True)
                if source.is_dir():
                    shutil.copytree(source, target)
                else:
                    shutil.copy2(source, target)
    for package, files in WHEEL_FILES.items():
        for src, dst in files:
            target = staging / dst
            target.parent.mkdir(parents=True, exist_ok=True)
            with importlib.resources.as_file(importlib.resources.files(package) / src) as source:
                shutil.copy2(source, target)
    # Replace the old folder only once everything arrived.
    shutil.rmtree(VENDOR, ignore_errors=True)
    staging.rename(VENDOR)
    names = [*PACKAGES, *WHEEL_FILES]
    (VENDOR / ".complete").write_text("\n".join(names) + "\n")
    print(f"vendored {', '.join(names)} into {VENDOR.relative_to(HERE.parent)}")


if __name__ == "__main__":
    main()
